"""The common performance measures of synchronizer concepts, defined once; each concept maps its result to them.

Seed 000's conflicting performance measures (shift time, friction work, peak
shift force, second-bump magnitude) and those of seeds 001 and 002 (the time
synchronization integral, the driveline torque and its vibration) are named
here with their units (:data:`MEASURES`, every one smaller-is-better). A case
kind's mapping (:data:`MEASURES_OF_KIND`) says how its result gives each
measure it can give; :func:`measures_of` applies it. A measure a concept
cannot give (a driveline torque of a stand-alone synchronizer without a
driveline) is absent, never zero: a concept study that asks for it is refused.
"""

from __future__ import annotations

import math

import numpy as np

from ..cases.measures import MEASURES
from .result import trapezoid_integral

__all__ = ["MEASURES", "MEASURES_OF_KIND", "measures_of", "synchronizer_measures"]


def _after(result, time: float) -> np.ndarray:
    return result.time >= time


def synchronizer_measures(result) -> dict[str, float]:
    """The seed-000 cone synchronizer's measures.

    The friction area is the cone's, ``2 pi R b`` (mean radius, contact
    length); the synchronization of the shift-force integral is the main
    synchronization phase ``2``; the second bump is the largest shift force
    from the synchronization instant on.
    """
    m, case = result.metrics, result.case
    force = np.asarray(result.series["shift_force"], dtype=float)
    in_main = np.asarray(result.series["phase"]) == "2"
    area_mm2 = 2.0 * math.pi * case.cone.mean_radius * case.cone.contact_length * 1e6
    after = _after(result, m["synchronization_time"])
    return {
        "shift_time": float(m["shift_time"]),
        "synchronization_time": float(m["synchronization_time"]),
        "friction_work": float(m["friction_work"]),
        "specific_friction_work": float(m["friction_work"]) / area_mm2,
        "peak_shift_force": float(m["peak_shift_force"]),
        "shift_force_integral": trapezoid_integral(np.where(in_main, force, 0.0), result.time),
        "second_bump": float(force[after].max()) if np.any(after) else 0.0,
    }


#: case kind -> ``measures(result) -> {measure: value}`` (the measures the concept gives)
MEASURES_OF_KIND = {"synchronizer": synchronizer_measures}


def measures_of(result) -> dict[str, float]:
    """The common measures a result gives (:data:`MEASURES_OF_KIND` of its kind)."""
    if result.kind not in MEASURES_OF_KIND:
        raise ValueError(f"a {result.kind} result gives no concept measures (kinds: {sorted(MEASURES_OF_KIND)})")
    return MEASURES_OF_KIND[result.kind](result)
