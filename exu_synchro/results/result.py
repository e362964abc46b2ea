"""Result objects: named arrays, the phase log, the summary, tables (CSV, DataFrame, Parquet) and plots.

A result is made from the history of a run and the series its model
declared (:class:`~exu_synchro.models.phases.OutputSeries`); it carries the
validated case and, for a gearshift, the pin loads and the wear as typed
fields, so that comparisons and reports need nothing else. A run that failed
leaves a result too, on its :class:`~exu_synchro.solvers.SimulationError`: the
series up to the failure, ``status`` ``"failed"`` and the ``failure``, no metrics.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..report.files import atomic_write
from ..report.phase_interval import PhaseInterval
from ..report.result_figures import RUN_FIGURES, plot_result, save_figures
from .display import result_html, result_repr
from .provenance import provenance
from .tables import column_units, csv_header, to_dataframe, write_parquet

__all__ = [
    "ShiftResult",
    "GearshiftResult",
    "PhaseInterval",
    "RunSeries",
    "trapezoid_integral",
    "plain",
    "evaluate_outputs",
    "reported_phases",
    "reported_series",
    "TIMESERIES_PARQUET",
]

#: the Parquet copy of timeseries.csv that ``save(..., parquet=True)`` writes
TIMESERIES_PARQUET = "timeseries.parquet"


@dataclass(frozen=True)
class RunSeries:
    """The series of a run as a result holds them: the columns, their units, the reported phases, per-sample rows.

    ``rows`` are series of shape (N, k) (a gearshift's pin node loads), kept
    as typed fields of the result rather than columns.
    """

    series: dict[str, np.ndarray]
    units: dict[str, str]
    phases: list[PhaseInterval]
    rows: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass(repr=False)
class ShiftResult:
    """Result of one run.

    Attributes
    ----------
    case : CaseModel
        The validated case that was run (``case.name``, ``case.kind``).
    integrator : str
    time : (N,) array [s]
    series : dict of name -> (N,) array
        Named histories (``x_s``, ``omega_g``, ``shift_force`` ...), SI units
        given in ``units``. ``phase`` holds the phase name at every sample.
    units : dict of name -> str
    phases : list of PhaseInterval
    metrics : dict
        The scalar results written to summary.json (DESIGN contract keys and
        more); empty for a failed run.
    history : RawHistory or None
        The integrator's raw history (dropped when results travel between processes).
    coordinate_names : tuple of str
        Names of the model's generalized coordinates (the columns of the history).
    failure : dict or None
        ``{"phase", "time", "reason"}`` of a run that failed (its series end
        there); None for a run that succeeded.
    command : str or None
        The command that reproduces the run, recorded in summary.json (set by
        :func:`~exu_synchro.simulate` when the case is a file run unchanged,
        else None; ``save(..., command=...)`` records another).
    """

    case: object
    integrator: str
    time: np.ndarray
    series: dict[str, np.ndarray]
    units: dict[str, str]
    phases: list[PhaseInterval]
    metrics: dict[str, object]
    history: object | None = None
    coordinate_names: tuple = ()
    failure: dict | None = None
    command: str | None = None

    @property
    def kind(self) -> str:
        return self.case.kind

    @property
    def status(self) -> str:
        """``"ok"``, or ``"failed"`` for the partial result of a failed run."""
        return "ok" if self.failure is None else "failed"

    def __repr__(self) -> str:
        return result_repr(self)

    def _repr_html_(self) -> str:
        return result_html(self)

    @property
    def name(self) -> str:
        """The case name."""
        return self.case.name

    def __getitem__(self, name: str) -> np.ndarray:
        if name == "t":
            return self.time
        return self.series[name]

    def phase_durations(self) -> dict[str, float]:
        """Duration [s] of every phase, in order (a phase entered twice is summed)."""
        durations: dict[str, float] = {}
        for interval in self.phases:
            durations[interval.name] = durations.get(interval.name, 0.0) + interval.duration
        return durations

    def summary(self) -> dict[str, object]:
        """The outcome of the run: DESIGN contract keys first, the status (and failure), then extra metrics.

        summary.json holds this and the ``provenance`` block (:meth:`save_summary`).
        """
        summary = {"kind": self.kind, "case": self.name, "integrator": self.integrator, "status": self.status}
        if self.failure is not None:
            summary["failure"] = self.failure
        summary["phases"] = [
            {"name": p.name, "start": p.start, "end": p.end, "end_event": p.end_event} for p in self.phases
        ]
        summary.update(self.metrics)
        return plain(summary)

    def summary_file(self, command: str | None = None) -> dict[str, object]:
        """What summary.json holds: :meth:`summary` and its ``provenance`` (``command`` or :attr:`command`)."""
        return {**self.summary(), "provenance": provenance(self.case, command or self.command)}

    def phase_table(self) -> str:
        """Plain-text table of the phases (name, start, duration in ms, ending event)."""
        lines = [f"{'phase':<6} {'start ms':>9} {'duration ms':>12}  ended by"]
        for p in self.phases:
            lines.append(f"{p.name:<6} {p.start * 1e3:9.3f} {p.duration * 1e3:12.3f}  {p.end_event}")
        engine = self.metrics.get("engine_phases")
        if engine:
            lines.append("engine phases:")
            for p in engine:
                lines.append(
                    f"  {p['name']:<16} {p['start_ms']:9.3f} {p['end_ms'] - p['start_ms']:12.3f}  {p['ended_by']}"
                )
        return "\n".join(lines)

    def to_csv(self, path) -> Path:
        """Write all series to CSV (first column time [s]; unit in each header), atomically."""
        path = Path(path)
        # formatted column by column from Python floats (tolist): a numpy scalar formats several times slower
        columns = [[f"{t:.9g}" for t in np.asarray(self.time).tolist()]]
        for values in self.series.values():
            values = np.asarray(values).tolist()
            columns.append([value if isinstance(value, str) else f"{value:.9g}" for value in values])
        with atomic_write(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow([csv_header(name, unit) for name, unit in column_units(self).items()])
            writer.writerows(zip(*columns))
        return path

    def to_dataframe(self):
        """The time series as a :class:`pandas.DataFrame`: column ``t`` [s], then every series.

        The columns are those of timeseries.csv without the units, which are
        in ``frame.attrs["units"]`` (:mod:`exu_synchro.results.tables`;
        :func:`~exu_synchro.results.read_timeseries` reads the CSV back so).
        """
        return to_dataframe(self)

    def save_parquet(self, path, command: str | None = None) -> Path:
        """Write the time series to a Parquet file (units in the fields' metadata, summary.json in the file's)."""
        return write_parquet(self, path, self.summary_file(command))

    def save_summary(self, path, command: str | None = None) -> Path:
        """Write :meth:`summary_file` as JSON, atomically."""
        path = Path(path)
        with atomic_write(path, "w") as handle:
            handle.write(json.dumps(self.summary_file(command), indent=2) + "\n")
        return path

    def plot(self, path: str | None = None):
        """Performance diagram of the run (matplotlib figure; saved when ``path`` is given)."""
        return plot_result(self, path)

    def save(
        self,
        out_dir,
        figures: bool = True,
        parquet: bool = False,
        command: str | None = None,
        figure_worker=None,
    ) -> dict[str, Path]:
        """Write timeseries.csv, the figures, timeseries.parquet and, last, summary.json into ``out_dir``.

        Every file is written atomically and an earlier summary.json is removed
        first, so a summary.json in the folder means the other files are
        complete and of the same run.

        Parameters
        ----------
        out_dir : str or Path
        figures : bool
            Draw the figures (never for a failed run, whose series end early).
        parquet : bool
            Also write the series as timeseries.parquet (:meth:`save_parquet`).
        command : str, optional
            The command that made the run, recorded in the provenance
            (default :attr:`command`); the command line passes its own,
            ``--set`` overrides included.
        figure_worker : FigureWorker, optional
            Draws the figures (:class:`~exu_synchro.report.figure_worker.FigureWorker`,
            in a forked process) while this process writes the other files.
        """
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").unlink(missing_ok=True)
        drawing = figures and self.failure is None
        if drawing and figure_worker is not None:
            figure_worker.submit(self, out)
        files = {"timeseries": self.to_csv(out / "timeseries.csv")}
        if drawing:
            files.update(figure_worker.wait() if figure_worker is not None else save_figures(self, out))
        else:  # figures of an earlier run would not match these files
            for name in RUN_FIGURES.values():
                (out / name).unlink(missing_ok=True)
        (out / TIMESERIES_PARQUET).unlink(missing_ok=True)
        if parquet:
            files["parquet"] = self.save_parquet(out / TIMESERIES_PARQUET, command)
        files["summary"] = self.save_summary(out / "summary.json", command)
        return files


def trapezoid_integral(values, t) -> float:
    """Trapezoidal integral of sampled ``values`` over the times ``t`` as a float (0 for fewer than two samples)."""
    return float(np.trapezoid(np.asarray(values, dtype=float), np.asarray(t, dtype=float)))


@dataclass(repr=False)
class GearshiftResult(ShiftResult):
    """Result of a robotized shift: besides the series, the pin loads and the wear.

    Attributes
    ----------
    node_loads : (N, nn) array [N]
        Drive + return flank load of every engaged pin node at every sample.
    node_positions : (nn,) array [m]
        The engaged nodes' distances from the groove entrance.
    wear : ShiftWear
        The wear of the engaged nodes and of the groove (:mod:`exu_synchro.results.wear`).
    """

    node_loads: np.ndarray = None
    node_positions: np.ndarray = None
    wear: object = None


def evaluate_outputs(model, history) -> dict[str, np.ndarray]:
    """Evaluate every series the model declared on a history: name -> array."""
    return {output.name: np.asarray(output.function(history)) for output in model.outputs}


def reported_phases(model, history) -> list[PhaseInterval]:
    """The history's phases as the model reports them (``model.report_phase``), consecutive ones merged."""
    phases: list[PhaseInterval] = []
    for record in history.phases:
        name = model.report_phase(record.name)
        if phases and phases[-1].name == name:
            phases[-1] = PhaseInterval(name, phases[-1].start, float(record.end), record.end_event)
        else:
            phases.append(PhaseInterval(name, float(record.start), float(record.end), record.end_event))
    return phases


def reported_series(model, history, row_names=(), evaluated=None) -> RunSeries:
    """The declared series with the reported and the engine phase at every sample, and the reported phases.

    The declared series named in ``row_names`` (a row per sample, shape (N, k)) become the run's rows.
    ``evaluated``: the declared series already evaluated on this history (:func:`evaluate_outputs`), taken as
    they are instead of evaluating them again.
    """
    series = evaluate_outputs(model, history) if evaluated is None else dict(evaluated)
    rows = {name: series.pop(name) for name in row_names}
    engine_phase = history.phase_names().astype(str)
    # a few engine phases over thousands of samples: map each name once
    names, inverse = np.unique(engine_phase, return_inverse=True)
    series["phase"] = np.array([model.report_phase(name) for name in names])[inverse.reshape(-1)]
    series["engine_phase"] = engine_phase
    units = {output.name: output.unit for output in model.outputs if output.name not in rows}
    units.update(phase="-", engine_phase="-")
    return RunSeries(series, units, reported_phases(model, history), rows)


def plain(value):
    """Convert numpy scalars/arrays inside a structure to JSON-ready Python values; refuse NaN."""
    if isinstance(value, dict):
        return {key: plain(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(item) for item in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, (np.floating, float)):
        number = float(value)
        if not np.isfinite(number):
            raise ValueError("a result value is NaN or infinite; refusing to write it silently")
        return number
    if isinstance(value, np.integer):
        return int(value)
    return value
