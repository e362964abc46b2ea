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

__all__ = [
    "MEASURES",
    "MEASURES_OF_KIND",
    "measures_of",
    "synchronizer_measures",
    "self_energizing_measures",
    "harpoon_shift_measures",
    "engaged",
]


def _second_bump(result, force_series: str = "shift_force") -> float:
    """The largest shift force from the synchronization instant on (0 for a run that ends there)."""
    force = np.asarray(result.series[force_series], dtype=float)
    after = result.time >= result.metrics["synchronization_time"]
    return float(force[after].max()) if np.any(after) else 0.0


def _cone_area_mm2(cone, surfaces: int = 1) -> float:
    """Friction area of ``surfaces`` cone surfaces of mean radius R and contact length b: ``2 pi R b`` each."""
    return surfaces * 2.0 * math.pi * cone.mean_radius * cone.contact_length * 1e6


def _common(result, area_mm2: float) -> dict[str, float]:
    m = result.metrics
    return {
        "shift_time": float(m["shift_time"]),
        "synchronization_time": float(m["synchronization_time"]),
        "friction_work": float(m["friction_work"]),
        "specific_friction_work": float(m["friction_work"]) / area_mm2,
        "peak_shift_force": float(m["peak_shift_force"]),
        "second_bump": _second_bump(result),
    }


def synchronizer_measures(result) -> dict[str, float]:
    """The seed-000 cone synchronizer's measures.

    The friction area is the cone's, ``2 pi R b`` (mean radius, contact
    length); the synchronization of the shift-force integral is the main
    synchronization phase ``2``; the second bump is the largest shift force
    from the synchronization instant on.
    """
    force = np.asarray(result.series["shift_force"], dtype=float)
    in_main = np.asarray(result.series["phase"]) == "2"
    return {
        **_common(result, _cone_area_mm2(result.case.cone)),
        "shift_force_integral": trapezoid_integral(np.where(in_main, force, 0.0), result.time),
    }


def self_energizing_measures(result) -> dict[str, float]:
    """The seed-001 self-energizing synchronizer's measures.

    The friction area is that of its two cone pairs (outer/intermediate and
    intermediate/inner, the same geometry); the shift-force integral is the
    seed's time synchronization integral.
    """
    return {
        **_common(result, _cone_area_mm2(result.case.cone, surfaces=2)),
        "shift_force_integral": float(result.metrics["time_synchronization_integral"]),
    }


def harpoon_shift_measures(result) -> dict[str, float]:
    """The seed-002 Harpoon-Shift's measures (only for a run that engaged: its summary's ``engaged``).

    It has no friction cone: no specific friction work; its friction work is
    what its contacts, chamfers and dampers dissipate. The shift force is the
    pneumatic actuator's; its integral runs over the stages in which the
    speeds are matched (4 to 6: guide ring turned, prong on the groove
    chamfer, locking). The driveline torque is coupling 2's (gearbox output),
    its vibration the peak-to-peak after lock-up.
    """
    m = result.metrics
    force = np.asarray(result.series["actuator_force"], dtype=float)
    matching = np.isin(np.asarray(result.series["phase"]), ("4", "5", "6"))
    return {
        "shift_time": float(m["shift_time"]),
        "synchronization_time": float(m["synchronization_time"]),
        "friction_work": float(m["friction_work"]),
        "peak_shift_force": float(m["peak_shift_force"]),
        "shift_force_integral": trapezoid_integral(np.where(matching, force, 0.0), result.time),
        "second_bump": _second_bump(result, "actuator_force"),
        "peak_driveline_torque": float(m["peak_coupling_torque"]),
        "driveline_torque_vibration": float(m["vibration_locked"]["peak_to_peak"]),
    }


#: case kind -> ``measures(result) -> {measure: value}`` (the measures the concept gives)
MEASURES_OF_KIND = {
    "synchronizer": synchronizer_measures,
    "self_energizing": self_energizing_measures,
    "harpoon_shift": harpoon_shift_measures,
}


def engaged(result) -> bool:
    """Whether the run ended in gear: a concept whose summary has ``engaged`` says so, the others fail otherwise."""
    return result.metrics.get("engaged", True) is not False


def measures_of(result) -> dict[str, float]:
    """The common measures a result gives (:data:`MEASURES_OF_KIND` of its kind); a run that did not engage has none.

    Raises
    ------
    ValueError
        For a kind without measures, and for a run that did not engage (naming where it stopped).
    """
    if not engaged(result):
        stopped = result.metrics.get("end_stage", "?")
        raise ValueError(f"no engagement: the run stopped in stage {stopped} ({result.metrics.get('end_event', '')})")
    if result.kind not in MEASURES_OF_KIND:
        raise ValueError(f"a {result.kind} result gives no concept measures (kinds: {sorted(MEASURES_OF_KIND)})")
    return MEASURES_OF_KIND[result.kind](result)
