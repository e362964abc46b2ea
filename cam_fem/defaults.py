"""Assumed default pin, cam and load values.

Every value below is *assumed*: Pennestrì et al. (2004, reference in
:mod:`cam_fem`) give none. The reasoning is in the field comments. Case files
should carry their own values with provenance; these defaults serve the docs,
the benchmark and the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PinCamDefaults", "DEFAULTS"]


@dataclass(frozen=True)
class PinCamDefaults:
    """Assumed geometry, material and load of a shift-cam pin (SI units)."""

    #: pin radius: a 9 mm pin, the usual 8-10 mm shift-fork pin/roller size
    pin_radius: float = 4.5e-3
    #: engaged length of the pin in the groove (about one pin diameter)
    engaged_length: float = 9.0e-3
    #: steel pin and cam
    young_modulus: float = 210e9
    poisson: float = 0.3
    density: float = 7850.0
    #: barrel-cam outer radius (a 70 mm barrel)
    cam_radius: float = 35.0e-3
    #: groove depth, slightly more than the engaged length (pin tip clearance)
    groove_depth: float = 10.0e-3
    #: follower lift = sleeve travel from neutral to engaged (8-10 mm typical)
    lift: float = 9.0e-3
    #: rise angle of the shift groove
    rise_angle: float = np.radians(100.0)
    #: synchronising force taken by the pin (500-1000 N range of car boxes)
    sync_force: float = 800.0
    #: cam speed: the 100 deg rise in about 60 ms (robotised shift ~0.1-0.2 s)
    cam_speed: float = np.radians(100.0) / 0.060
    #: backlash = groove width - pin diameter (a fit clearance of ~20 um)
    backlash: float = 20e-6
    #: fork + sleeve mass: the sleeve mass m_s = 1.5 kg of Table 1 of the KTH /
    #: Scania report on a generic synchronizer modelled with the Constrained
    #: Lagrangian Formalism
    follower_mass: float = 1.5
    #: axial stiffness of the fork/beam between pin and sleeve (lumped)
    link_stiffness: float = 2.0e7


#: the assumed values (one shared instance: the dataclass is frozen)
DEFAULTS = PinCamDefaults()
