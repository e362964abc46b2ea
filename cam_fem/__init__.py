"""Finite-element model of the barrel-cam pin (numpy/scipy only).

The shift pin as a Timoshenko beam on a Hertz elastic foundation formed by
the groove flanks, the cam motion laws, the groove flank geometry and Reye
wear, after Pennestrì et al. (2004). Submodules:

- :mod:`cam_fem.motion_laws` - rise laws and dwell-rise-dwell profiles
- :mod:`cam_fem.polynomial_family` - the shape term, monotonicity margin and fit of the polynomial law family
- :mod:`cam_fem.timoshenko` - element matrices, assembly, boundary conditions
- :mod:`cam_fem.hertz` - relative curvatures, elliptical/line contact, foundation modulus
- :mod:`cam_fem.groove` - groove flank surface and curvatures, stiffness vs cam angle
- :mod:`cam_fem.flank_laws` - force-penetration laws of one flank (linear, Hertz point/line)
- :mod:`cam_fem.pin` - pin on the flanks: mesh, matrices, flank forces, statics
- :mod:`cam_fem.follower` - stand-alone pin + follower dynamics (verification model)
- :mod:`cam_fem.wear` - Reye wear per pin node and per groove angle, uniformity
- :mod:`cam_fem.defaults` - assumed default pin/cam/load values

Equation, figure and table numbers quoted as "eq.", "Fig." or "the paper" in
the submodules refer to Pennestrì et al. (2004).

References
----------
E. Pennestrì, R. Stefanelli, P. P. Valentini, L. Vita, "A dynamic simulation
of cam actuated robotized gearbox", Proceedings of the ASME 2004 Design
Engineering Technical Conferences (DETC'04), Salt Lake City, 2004, paper
DETC04/DAC-57322.
"""

import importlib

#: public name -> the submodule defining it; submodules are imported on first use (PEP 562), so that
#: ``import cam_fem`` (which validating a case needs) does not import scipy's sparse and ODE solvers
_SUBMODULE_OF = {
    **{name: "defaults" for name in ("DEFAULTS", "PinCamDefaults")},
    **{name: "flank_laws" for name in ("FlankLaw", "HertzLineFlankLaw", "HertzPointFlankLaw", "LinearFlankLaw")},
    **{name: "follower" for name in ("DynamicResult", "FollowerSystem")},
    **{
        name: "groove"
        for name in ("ContactGeometry", "GrooveFlank", "ParametricSurface", "contact_geometry", "contact_stiffness")
    },
    **{
        name: "hertz"
        for name in (
            "EllipticalContact",
            "LineContact",
            "effective_modulus",
            "elliptical_contact",
            "line_contact",
            "relative_curvatures",
            "secant_foundation_modulus",
        )
    },
    **{name: "motion_laws" for name in ("DwellRiseDwell", "MotionLaw", "PolynomialFamily")},
    **{name: "pin" for name in ("PinModel", "PinSection", "StaticResult")},
    **{name: "timoshenko" for name in ("assemble", "element_matrices", "shear_coefficient_circle")},
    **{name: "wear" for name in ("WearResult", "accumulate_wear", "sliding_speed", "uniformity_index")},
}
_SUBMODULES = (
    "defaults",
    "flank_laws",
    "follower",
    "groove",
    "hertz",
    "motion_laws",
    "pin",
    "polynomial_family",
    "timoshenko",
    "wear",
)
__all__ = [*_SUBMODULES, *_SUBMODULE_OF]


def __getattr__(name: str):
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    if name in _SUBMODULE_OF:
        return getattr(importlib.import_module(f".{_SUBMODULE_OF[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(__all__)
