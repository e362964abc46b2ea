"""The result of a robotized shift: the model's declared series, pin node loads, wear and the summary."""

from __future__ import annotations

import numpy as np

from cam_fem import wear

from ..models.gearshift import GROOVE_KINEMATICS_UNITS
from ..models.meshing import STRIKE
from ..solvers.history import RawHistory
from .energy import energy_balance_error
from .result import GearshiftResult, RunSeries, reported_series, trapezoid_integral
from .wear import ShiftWear

__all__ = ["gearshift_result", "gearshift_series", "PER_SAMPLE_ROWS"]

#: declared series with a row per sample (arrays of shape (N, k)): typed fields of the result, not columns
PER_SAMPLE_ROWS = ("node_loads", "pin_line_loads", "pin_sliding_speeds")


def _motor_metrics(cam_angle, cam_speed, seed_phase, works) -> dict:
    """Cam deceleration under load: speeds at the start, at ring contact, lowest, at the end [rad/s]."""
    synchronizing = seed_phase == "II"
    at_ring = float(cam_speed[np.flatnonzero(synchronizing)[0]])
    lowest_in_synchronization = float(np.min(cam_speed[synchronizing]))
    return {
        "motor_work": float(works["motor"]),
        "cam_speed_initial": float(cam_speed[0]),
        "cam_speed_min": float(np.min(cam_speed)),
        "cam_speed_at_ring_contact": at_ring,
        "cam_speed_min_in_synchronization": lowest_in_synchronization,
        "cam_speed_drop_in_synchronization": at_ring - lowest_in_synchronization,
        "cam_speed_at_shift_end": float(cam_speed[-1]),
        "cam_angle_at_shift_end": float(cam_angle[-1]),
    }


def gearshift_series(model, history: RawHistory, evaluated=None) -> RunSeries:
    """The declared series, the reported and the engine phase at every sample, the reported phases, the pin rows
    (``evaluated``: as in :func:`~exu_synchro.results.result.reported_series`)."""
    return reported_series(model, history, PER_SAMPLE_ROWS, evaluated)


def gearshift_result(case, model, history: RawHistory, evaluated=None) -> GearshiftResult:
    """Named series, pin node loads, wear and the summary metrics of a gearshift run.

    ``evaluated``: the model's declared series already evaluated on ``history`` (a gear change's engaging
    stroke has them), not evaluated again.
    """
    t = history.time
    run = gearshift_series(model, history, evaluated)
    series, phases, rows = run.series, run.phases, run.rows
    node_loads = rows["node_loads"]
    contact = series["pin_contact_force"]
    engaged = model.value("engaged_nodes")
    wear_result = wear.accumulate_wear(
        t, series["cam_angle_in_rise"], rows["pin_line_loads"], rows["pin_sliding_speeds"], case.cam.groove_friction
    )
    shift_wear = ShiftWear.from_wear(wear_result, engaged, model.value("node_positions"), series["cam_angle"])
    pin_wear = shift_wear.pin
    works = history.supplied_work
    strikes = [event for event in history.events if event["event"] == STRIKE]
    synchronization = next(p for p in phases if p.name == "II")
    metrics = {
        "profile": case.cam.motion_law,
        "law_coefficients": list(case.cam.law_coefficients or ()),
        "synchronizer_fidelity": case.synchronizer.fidelity,
        "shift": f"{case.gearbox.from_gear}->{case.gearbox.to_gear}",
        "speed_difference": model.value("speed_difference"),
        "reflected_inertia": model.value("reflected_inertia"),
        "synchronization_time": float(synchronization.end),
        "shift_time": float(phases[-1].end),
        # how much of the rise the shift used: the meshing must complete within it
        "rise_fraction_at_shift_end": float(series["cam_angle"][-1] / case.cam.rise_angle),
        "phase_durations_ms": {p.name: (p.end - p.start) * 1e3 for p in phases},
        "engine_phases": [
            {
                "name": record.name,
                "start_ms": record.start * 1e3,
                "end_ms": record.end * 1e3,
                "ended_by": record.end_event,
            }
            for record in history.phases
        ],
        "peak_shift_force": float(np.max(series["fork_force"])),
        "peak_pin_force": float(np.max(np.abs(contact))),
        "pin_force_at_ring_contact": float(
            np.max(np.abs(contact[(t >= synchronization.start) & (t <= synchronization.start + 2e-3)]))
        ),
        "pin_node_positions": model.value("node_positions"),
        "geometry": model.value("geometry"),
        "pin_node_peak_loads": node_loads.max(axis=0),
        "wear_pin": wear.normalised(pin_wear),
        "wear_pin_uniformity": wear.uniformity_index(pin_wear)[0],
        "wear_groove_uniformity": shift_wear.measures()["groove_uniformity_index"],
        "wear_groove": {"theta_deg": np.degrees(wear_result.groove_theta), "wear": wear.normalised(wear_result.groove)},
        "wear_total": float(pin_wear.sum()),
        "impacts": [
            {"time": float(s["time"]), "relative_speed": float(s["relative_speed"]), "flank": s["flank"]}
            for s in strikes
        ],
        "strike_count": len(strikes),
        "peak_strike_speed": max((abs(float(s["relative_speed"])) for s in strikes), default=0.0),
        "friction_work": float(-works.get("cone", 0.0)),
        "cam_work": trapezoid_integral(contact * series["groove_speed"], t),
        "impulsive_loss": float(history.impulsive_energy_loss),
        "energy_balance_error": energy_balance_error(model, history),
        "peak_groove_speed": float(np.max(np.abs(series["groove_speed"]))),
        **{key: model.value(key) for key in GROOVE_KINEMATICS_UNITS},
        "cam_drive": case.cam.drive,
        "peak_cam_torque": float(np.max(series["cam_load_torque"])),
        "wall_time": float(history.wall_time),
        "steps": int(history.steps),
    }
    if case.cam.drive == "motor":
        metrics.update(_motor_metrics(series["cam_angle"], series["cam_speed"], series["phase"], works))
    return GearshiftResult(
        case,
        history.integrator,
        t,
        series,
        run.units,
        phases,
        metrics,
        history,
        tuple(model.coordinate_names),
        node_loads=node_loads,
        node_positions=model.value("node_positions"),
        wear=shift_wear,
    )
