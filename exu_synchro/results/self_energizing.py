"""The result of a self-energizing synchronizer run: the seed's eight stages, its objective measures, the balance.

The reported phases are the stages of seed 001 (consecutive engine phases of
one stage merged, :data:`~exu_synchro.models.self_energizing.STAGES`); the
engine phases are kept in ``engine_phases``. The metrics (summary.json) are
listed in docs/self_energizing.md.
"""

from __future__ import annotations

import numpy as np

from ..models.self_energizing_laws import make_drive
from ..solvers.history import RawHistory
from .energy import energy_balance_error, kinetic_energy_change
from .result import ShiftResult, reported_series, trapezoid_integral

__all__ = ["self_energizing_result", "contact_count"]


def contact_count(force: np.ndarray) -> int:
    """Number of separate intervals in which ``force`` is positive (the bumps of the sleeve on the gear)."""
    touching = np.asarray(force) > 0.0
    return int(np.count_nonzero(touching[1:] & ~touching[:-1]) + touching[0])


def self_energizing_result(case, model, history: RawHistory) -> ShiftResult:
    """Series and metrics of a run (see the module docstring)."""
    t = history.time
    run = reported_series(model, history)
    series, stages = run.series, run.phases
    works = history.supplied_work
    synchronization = next(p for p in stages if p.name == "synchronization")
    in_sync = series["phase"] == "synchronization"
    applied = series["shift_force"] + series["boost_force"]
    window = (t >= synchronization.start) & (t <= synchronization.end)
    ratio = series["blocking_force"][in_sync] / applied[in_sync] if np.any(in_sync) else np.array([1.0])
    metrics = {
        "boost": bool(case.claw_plate.boost),
        "drive": "pneumatic" if case.actuator is not None else "force_table",
        "synchronization_time": float(synchronization.end),
        "synchronization_duration": float(synchronization.duration),
        "shift_time": float(stages[-1].end),
        "time_synchronization_integral": trapezoid_integral(series["shift_force"][window], t[window]),
        "peak_shift_force": float(series["shift_force"].max()),
        "peak_boost_force": float(series["boost_force"].max()),
        "peak_blocking_force": float(series["blocking_force"].max()),
        "peak_tooth_contact_force": float(series["tooth_contact_force"].max()),
        "tooth_contacts": contact_count(series["tooth_contact_force"]),
        "blocking_to_applied_force": [float(ratio.min()), float(ratio.max())],
        "peak_claw_plate_travel": float(series["claw_plate_travel"].max()),
        "friction_work": float(-works.get("cone", 0.0)),
        "film_squeeze_loss": float(-works.get("film_squeeze", 0.0)),
        "tooth_contact_loss": float(-works.get("tooth_contact", 0.0)),
        "drag_work": float(works.get("drag", 0.0)),
        "impulsive_loss": float(history.impulsive_energy_loss),
        "energy_balance_error": energy_balance_error(model, history),
        "kinetic_energy_change": kinetic_energy_change(model, history),
        "supplied_work": {key: float(value) for key, value in works.items()},
        "phase_durations_ms": {p.name: p.duration * 1e3 for p in stages},
        "engine_phases": [
            {"name": p.name, "start_ms": p.start * 1e3, "end_ms": p.end * 1e3, "ended_by": p.end_event}
            for p in history.phases
        ],
        "wall_time": float(history.wall_time),
        "steps": int(history.steps),
    }
    if case.actuator is not None:
        # the chamber's own balance: enthalpy in = internal energy change + p dV work + heat to the walls
        metrics["gas_energy"] = make_drive(case).gas_energy(history)
    return ShiftResult(
        case, history.integrator, t, series, run.units, stages, metrics, history, tuple(model.coordinate_names)
    )
