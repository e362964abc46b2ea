"""The result of a synchronizer run: the model's declared series and the summary metrics."""

from __future__ import annotations

from ..solvers.history import RawHistory
from .energy import energy_balance_error, kinetic_energy_change
from .result import PhaseInterval, RunSeries, ShiftResult, evaluate_outputs, trapezoid_integral

__all__ = ["synchronizer_result", "synchronizer_series"]


def synchronizer_series(model, history: RawHistory) -> RunSeries:
    """The series as the model declared them and the phase at every sample; the phases as the history has them."""
    series = evaluate_outputs(model, history)
    series["phase"] = history.phase_names().astype(str)
    units = {output.name: output.unit for output in model.outputs}
    units["phase"] = "-"
    phases = [PhaseInterval(p.name, float(p.start), float(p.end), p.end_event) for p in history.phases]
    return RunSeries(series, units, phases)


def synchronizer_result(case, model, history: RawHistory) -> ShiftResult:
    """Named series and metrics of a synchronizer run (series as the model declared them)."""
    t = history.time
    run = synchronizer_series(model, history)
    series, phases = run.series, run.phases
    works = history.supplied_work
    sync_events = [p for p in history.phases if p.end_event in ("synchronized", "resynchronized")]
    if sync_events:
        synchronization_time = float(sync_events[0].end)
    else:
        # unsynchronized engagement: the speeds are equalised when the teeth lock (start of 4)
        synchronization_time = float(next(p.start for p in history.phases if p.name == "4"))
    metrics = {
        "control_problem": case.control.problem,
        "synchronization_time": synchronization_time,
        "main_synchronization_duration": sum(p.end - p.start for p in history.phases if p.name == "2"),
        "shift_time": float(history.phases[-1].end),
        "peak_shift_force": float(series["shift_force"].max()),
        "friction_work": float(-works.get("cone", 0.0) + trapezoid_integral(series["prescribed_slip_power"], t)),
        "splash_loss": float(-works.get("splash", 0.0)),
        "sliding_loss": float(-works.get("sliding", 0.0)),
        "impulsive_loss": float(history.impulsive_energy_loss),
        "energy_balance_error": energy_balance_error(model, history),
        "kinetic_energy_change": kinetic_energy_change(model, history),
        "supplied_work": {key: float(value) for key, value in works.items()},
        "phase_durations_ms": {p.name: (p.end - p.start) * 1e3 for p in phases},
        "unsynchronized_engagement": any(
            "unsynchronized" in p.end_event or "before synchronization" in p.end_event for p in history.phases
        ),
        "wall_time": float(history.wall_time),
        "steps": int(history.steps),
    }
    return ShiftResult(
        case, history.integrator, t, series, run.units, phases, metrics, history, tuple(model.coordinate_names)
    )
