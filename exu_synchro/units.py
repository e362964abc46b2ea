"""Unit conversion constants and the case-file unit suffixes.

Inside the code every quantity is SI. Case files give values in the units an
engineer reads off a drawing (``radius_mm``, ``speed_rpm``); the key's suffix
names the unit, and the schemas convert once, at the boundary
(:class:`exu_synchro.cases.base.CaseModel`): a field ``radius_mm`` is read by
the models as ``radius`` in metres. :data:`SUFFIX_TO_SI` is that one table.

Suffix spelling: juxtaposed symbols multiply, an underscore divides
(``kgm2`` = kg m^2, ``N_m`` = N/m, ``Nm`` = N m, ``Ns_m`` = N s/m, ``m_s`` =
m/s, ``kg_m3`` = kg/m^3, ``N_mm`` = N/mm, ``l_s_bar`` = dm^3/(s bar), the
sonic conductance of a pneumatic valve). docs/conventions.md lists every suffix.
"""

from __future__ import annotations

import math

__all__ = ["RPM", "RPM_PER_RAD_S", "MM", "MS", "BAR", "SUFFIX_TO_SI", "split_suffix", "unit_label"]

#: rad/s per rpm
RPM = 2.0 * math.pi / 60.0
#: rpm per rad/s
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)
#: m per mm
MM = 1e-3
#: s per ms
MS = 1e-3
#: Pa per bar
BAR = 1e5


def _scaled(factor):
    return lambda value: value * factor


#: unit suffix of a case key -> (conversion to SI, SI unit); the suffixes of SI units convert as they are
SUFFIX_TO_SI = {
    "mm": (_scaled(MM), "m"),
    "m": (float, "m"),
    "deg": (math.radians, "rad"),
    "rad": (float, "rad"),
    "rad_s": (float, "rad/s"),
    "rpm": (_scaled(RPM), "rad/s"),
    "ms": (_scaled(MS), "s"),
    "s": (float, "s"),
    "kmh": (lambda value: value / 3.6, "m/s"),
    "m_s": (float, "m/s"),
    "kg": (float, "kg"),
    "kgm2": (float, "kg m^2"),
    "kg_m3": (float, "kg/m^3"),
    "N": (float, "N"),
    "N_m": (float, "N/m"),
    "Ns_m": (float, "N s/m"),
    "Nm": (float, "N m"),
    "Nm_rad": (float, "N m/rad"),
    "Nms": (float, "N m s/rad"),
    "GPa": (_scaled(1e9), "Pa"),
    "MPa": (_scaled(1e6), "Pa"),
    "kPa": (_scaled(1e3), "Pa"),
    "Pa": (float, "Pa"),
    "bar": (_scaled(BAR), "Pa"),
    "K": (float, "K"),
    "mm_s": (_scaled(MM), "m/s"),
    "N_mm": (_scaled(1.0 / MM), "N/m"),
    "mm2": (_scaled(MM**2), "m^2"),
    "cm3": (_scaled(1e-6), "m^3"),
    "m3": (float, "m^3"),
    "l_s_bar": (_scaled(1e-3 / BAR), "m^3/(s Pa)"),
}


def split_suffix(key: str):
    """``"radius_mm"`` -> ``("radius", "mm")``; ``(key, None)`` when the key has no unit suffix.

    The longest matching suffix wins (``stiffness_Nm_rad`` is N m/rad, not rad).
    """
    for suffix in _BY_LENGTH:
        ending = "_" + suffix
        if key.endswith(ending) and len(key) > len(ending):
            return key[: -len(ending)], suffix
    return key, None


_BY_LENGTH = sorted(SUFFIX_TO_SI, key=len, reverse=True)

#: how an axis or a table writes the unit of a suffix that is not SI as it stands
_LABELS = {
    "kmh": "km/h",
    "mm_s": "mm/s",
    "N_mm": "N/mm",
    "mm2": "mm^2",
    "cm3": "cm^3",
    "l_s_bar": "dm^3/(s bar)",
}


def unit_label(suffix: str) -> str:
    """The unit of a key suffix as an engineer writes it: ``"N_m"`` -> ``"N/m"``, ``"mm"`` -> ``"mm"``.

    A suffix that converts as it is (an SI unit) reads as its SI unit; a
    scaled one as its own symbol (``rpm``, ``deg``, ``bar``).
    """
    if suffix in _LABELS:
        return _LABELS[suffix]
    convert, si_unit = SUFFIX_TO_SI[suffix]
    return si_unit if convert is float else suffix
