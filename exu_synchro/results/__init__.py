"""Results of runs: the result objects, per-kind post-processing, energy balance, wear, tables and provenance.

:data:`RESULTS` maps a case kind to the function that makes its result from
the model and the history of a run; :func:`failed_result` makes the partial
result of a run that failed; :func:`read_timeseries` reads a written time
series (CSV or Parquet) back into the DataFrame of ``result.to_dataframe()``.
"""

from ..lazy import LazyRegistry
from .failed import failed_result
from .provenance import case_sha256
from .result import GearshiftResult, PhaseInterval, RunSeries, ShiftResult, plain, trapezoid_integral
from .tables import read_timeseries

__all__ = [
    "RESULTS",
    "ShiftResult",
    "GearshiftResult",
    "PhaseInterval",
    "RunSeries",
    "failed_result",
    "read_timeseries",
    "case_sha256",
    "plain",
    "trapezoid_integral",
]

#: case kind -> function(case, model, history) -> ShiftResult (imported when a run of that kind ends)
RESULTS = LazyRegistry(
    __package__,
    {
        "synchronizer": "synchronizer:synchronizer_result",
        "gearshift": "gearshift:gearshift_result",
        "harpoon_shift": "harpoon_shift:harpoon_shift_result",
        "self_energizing": "self_energizing:self_energizing_result",
    },
)
