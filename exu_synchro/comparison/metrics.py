"""The comparison metrics of one run, the exact groove kinematics of a case, and seed 003's conclusion.

The metrics are SI (times in s, forces in N, speeds in m/s, work in J)
except ``phase_durations_ms``; the wear measures are those of
:mod:`exu_synchro.results.wear`. A whole gear change (kind ``gear_change``)
has its own: the run's quantities of :mod:`exu_synchro.gear_change.result`
(the largest over the changes, and the ``_total`` sums), the per-change table
and the wear of every groove flank (:data:`GEAR_CHANGE_DEFINITIONS`).
"""

from __future__ import annotations

from ..gear_change.result import RUN_QUANTITIES, change_quantities
from ..models.gearshift import GROOVE_KINEMATICS_UNITS
from .verdicts import PER_CHANGE_GAP, percent

__all__ = ["case_metrics", "CAM_DRIVE_METRICS", "GROOVE_KINEMATICS", "GEAR_CHANGE_DEFINITIONS", "seed_003_check"]

#: what comparison.json's definitions add for whole gear changes
GEAR_CHANGE_DEFINITIONS = {
    "torque_gap": "clutch command to clutch closed again; its parts (disengagement, neutral, free push, "
    "synchronization, meshing, clutch closing) add up to it (docs/barrel_cam.md)",
    "gear_change run quantities": "a run of several changes gives the largest value over its changes (the worst "
    "change); the _total keys are sums over the changes; per change: changes and torque_gap[a->b]",
    "flank_wear": "Reye friction work on the pin with wear constant 1, per groove and flank (plus: pushes the pin "
    "towards +x), summed over the changes; only ratios between cases are physical",
    "cam_work": "integral of cam torque x cam speed over both strokes of a change",
}


def case_metrics(result) -> dict[str, object]:
    """The comparison metrics of one result (SI units; wear as in the module docstring)."""
    m = result.metrics
    if result.kind == "gear_change":
        return _gear_change_metrics(m)
    metrics: dict[str, object] = {
        "kind": result.kind,
        "shift_time": float(m["shift_time"]),
        "synchronization_time": float(m["synchronization_time"]),
        "phase_durations_ms": dict(m["phase_durations_ms"]),
        "peak_shift_force": float(m["peak_shift_force"]),
        "friction_work": float(m["friction_work"]),
        "energy_balance_error": float(m["energy_balance_error"]),
        "wall_time": float(m["wall_time"]),
    }
    if result.kind == "self_energizing":  # the shift-effort measures of seed 001 (docs/self_energizing.md)
        metrics.update({key: float(m[key]) for key in ("time_synchronization_integral", "peak_boost_force")})
    if result.kind == "gearshift":
        speeds = [abs(float(impact["relative_speed"])) for impact in m["impacts"]]
        metrics.update(
            {
                "profile": m["profile"],
                "shift": m["shift"],
                "impact_count": len(speeds),
                "impact_speeds": speeds,
                "max_impact_speed": max(speeds) if speeds else 0.0,
                "peak_pin_force": float(m["peak_pin_force"]),
                "pin_force_at_ring_contact": float(m["pin_force_at_ring_contact"]),
            }
        )
        metrics.update({key: m[key] for key in GROOVE_KINEMATICS if key in m})
        metrics.update({key: m[key] for key in ("cam_drive",) + CAM_DRIVE_METRICS if key in m})
        metrics.update(result.wear.measures())
    return metrics


def _gear_change_metrics(m: dict) -> dict[str, object]:
    """A whole gear change's metrics: the run's quantities, totals, flank wear, the per-change table."""
    changes = [{"change": change["change"], **change_quantities(change)} for change in m["changes"]]
    metrics: dict[str, object] = {
        "kind": "gear_change",
        "profile": m["rise_law"],
        "shift": "->".join(str(gear) for gear in m["sequence"]),
        **{key: m[key] for key in RUN_QUANTITIES},
        **{key: m[key] for key in ("torque_gap_total", "cam_work_total", "flank_wear_total", "flank_wear")},
        "changes": changes,
        "wall_time": float(m["wall_time"]),
    }
    if len(changes) > 1:
        metrics.update({PER_CHANGE_GAP.format(change["change"]): change["torque_gap"] for change in changes})
    return metrics


#: the cam drive's keys a gearshift result brings into the comparison (all but the first only when a
#: motor drives the cam)
CAM_DRIVE_METRICS = (
    "peak_cam_torque",
    "motor_work",
    "cam_speed_min",
    "cam_speed_at_ring_contact",
    "cam_speed_drop_in_synchronization",
)


#: the exact kinematic keys of a gearshift result (:func:`exu_synchro.models.gearshift.groove_kinematics`)
#: and the peak groove speed reached during the shift
GROOVE_KINEMATICS = (*GROOVE_KINEMATICS_UNITS, "peak_groove_speed")


def seed_003_check(cases: dict[str, dict[str, object]]) -> dict | None:
    """Seed 003's conclusion tested on a cycloidal / constant-speed pair of the same shift.

    Seed 003: the cycloidal groove is dynamically smoother but wears the groove
    a few percent more. "Smoother" is taken as the law's kinematics (exact, no
    numerical uncertainty): no velocity step at the ends of the rise (the
    constant-speed groove has one, an impulse on the pin), i.e. a higher
    continuity; "wears the groove more" as a higher peak groove wear per
    degree. The other changes are reported beside them. None without such a pair.
    """
    pair = {}
    for name, metrics in cases.items():
        if metrics.get("kind") == "gearshift" and metrics.get("profile") in ("cycloidal", "constant_speed"):
            pair.setdefault((metrics["shift"], metrics["profile"]), name)
    shifts = [shift for shift, profile in pair if profile == "cycloidal" and (shift, "constant_speed") in pair]
    if not shifts:
        return None
    shift = shifts[0]
    cycloidal, constant = pair[(shift, "cycloidal")], pair[(shift, "constant_speed")]
    cyc, con = cases[cycloidal], cases[constant]
    keys = (
        "peak_groove_speed",
        "peak_pin_force",
        "max_impact_speed",
        "shift_time",
        "wear_groove_peak",
        "wear_groove_mean",
        "wear_pin_peak",
        "wear_total",
    )
    change = {key: percent(cyc[key] - con[key], con[key]) for key in keys if key in cyc and key in con}
    smoother = cyc.get("law_continuity", -1) > con.get("law_continuity", -1) and cyc.get(
        "groove_velocity_step", 0.0
    ) < con.get("groove_velocity_step", 0.0)
    more_groove_wear = cyc["wear_groove_peak"] > con["wear_groove_peak"]
    return {
        "shift": shift,
        "cycloidal": cycloidal,
        "constant_speed": constant,
        "cycloidal_minus_constant_speed_percent": change,
        "cycloidal_smoother": bool(smoother),
        "cycloidal_wears_groove_more": bool(more_groove_wear),
        "reproduced": bool(smoother and more_groove_wear),
        "criteria": "smoother: higher continuity of the lift law and no velocity step at the ends of the "
        "rise; wears the groove more: higher peak groove wear per degree",
    }
