"""The result a failed run leaves: its series up to the failure, marked failed, without metrics.

Written like any result (``save``: timeseries.csv with the rows up to the
failure, summary.json with ``"status": "failed"`` and the ``failure``), so
that a run that fails still shows how far it got.
"""

from __future__ import annotations

from ..lazy import LazyRegistry
from ..solvers.history import FAILED_EVENT
from .result import PhaseInterval, ShiftResult

__all__ = ["failed_result", "SERIES"]

#: case kind -> function(model, history) -> RunSeries (imported when a run of that kind fails)
SERIES = LazyRegistry(
    __package__,
    {
        "synchronizer": "synchronizer:synchronizer_series",
        "gearshift": "gearshift:gearshift_series",
        "harpoon_shift": "result:reported_series",
        "self_energizing": "result:reported_series",
    },
)


def failed_result(case, model, history, error, samples: int | None = None) -> ShiftResult:
    """The series of ``history`` (its first ``samples``, default all), marked failed by ``error``.

    Parameters
    ----------
    case : CaseModel
    model : PhaseModel
        The model the history was integrated on.
    history : RawHistory
        The history up to the failure (a partial one, see
        :func:`~exu_synchro.solvers.history.failures_carry_history`) or a whole
        run that is not a result (its energy balance did not close).
    error : SimulationError
        Why the run failed: its phase, time and cause become ``failure``.
    samples : int, optional
        Keep only the first samples (those before a non-finite one); the
        phases are cut there too, the last one ending at the last kept sample.
    """
    run = SERIES[case.kind](model, history)
    stop = len(history.time) if samples is None else samples
    time = history.time[:stop]
    phases = run.phases if samples is None else _phases_until(run.phases, time)
    return ShiftResult(
        case,
        history.integrator,
        time,
        {name: values[:stop] for name, values in run.series.items()},
        run.units,
        phases,
        {},
        history,
        tuple(model.coordinate_names),
        failure={"phase": error.phase, "time": float(error.time), "reason": error.cause},
    )


def _phases_until(phases: list[PhaseInterval], time) -> list[PhaseInterval]:
    """The phases that began by the last of ``time``, the last one cut there (ended by the failure)."""
    if len(time) == 0:
        return []
    end = float(time[-1])
    kept = [p for p in phases if p.start <= end]
    last = kept[-1]
    return kept[:-1] + [PhaseInterval(last.name, last.start, min(last.end, end), FAILED_EVENT)]
