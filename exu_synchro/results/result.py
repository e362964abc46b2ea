"""Result objects: named arrays, the phase log, the summary, CSV and plots.

A result is made from the history of a run and the series its model
declared (:class:`~exu_synchro.models.phases.OutputSeries`); it carries the
validated case and, for a gearshift, the pin loads and the wear as typed
fields, so that comparisons and reports need nothing else.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..report.files import atomic_write
from ..report.run_figures import RUN_FIGURES, plot_result, save_figures

__all__ = ["ShiftResult", "GearshiftResult", "PhaseInterval", "trapezoid_integral", "plain", "evaluate_outputs"]


@dataclass(frozen=True)
class PhaseInterval:
    """One phase of a run: name, start and end [s], and the event that ended it."""

    name: str
    start: float
    end: float
    end_event: str

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass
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
        The scalar results written to summary.json (DESIGN contract keys and more).
    history : RawHistory or None
        The integrator's raw history (dropped when results travel between processes).
    coordinate_names : tuple of str
        Names of the model's generalized coordinates (the columns of the history).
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

    @property
    def kind(self) -> str:
        return self.case.kind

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
        """The summary.json content: DESIGN contract keys first, then extra metrics."""
        summary = {
            "kind": self.kind,
            "case": self.name,
            "integrator": self.integrator,
            "phases": [{"name": p.name, "start": p.start, "end": p.end, "end_event": p.end_event} for p in self.phases],
        }
        summary.update(self.metrics)
        return plain(summary)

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
        names = list(self.series)
        with atomic_write(path, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(["t [s]"] + [f"{name} [{self.units.get(name, '-')}]" for name in names])
            for i, t in enumerate(self.time):
                row = [f"{t:.9g}"]
                for name in names:
                    value = self.series[name][i]
                    row.append(value if isinstance(value, str) else f"{value:.9g}")
                writer.writerow(row)
        return path

    def save_summary(self, path) -> Path:
        """Write :meth:`summary` as JSON, atomically."""
        path = Path(path)
        with atomic_write(path, "w") as handle:
            handle.write(json.dumps(self.summary(), indent=2) + "\n")
        return path

    def plot(self, path: str | None = None):
        """Performance diagram of the run (matplotlib figure; saved when ``path`` is given)."""
        return plot_result(self, path)

    def save(self, out_dir, figures: bool = True) -> dict[str, Path]:
        """Write timeseries.csv, the figures (unless ``figures`` is false) and, last, summary.json into ``out_dir``.

        Every file is written atomically and an earlier summary.json is removed
        first, so a summary.json in the folder means the other files are
        complete and of the same run.
        """
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").unlink(missing_ok=True)
        files = {"timeseries": self.to_csv(out / "timeseries.csv")}
        if figures:
            files.update(save_figures(self, out))
        else:  # figures of an earlier run would not match these files
            for name in RUN_FIGURES.values():
                (out / name).unlink(missing_ok=True)
        files["summary"] = self.save_summary(out / "summary.json")
        return files


def trapezoid_integral(values, t) -> float:
    """Trapezoidal integral of sampled ``values`` over the times ``t`` (0 for fewer than two samples)."""
    values, t = np.asarray(values, dtype=float), np.asarray(t, dtype=float)
    if t.size < 2:
        return 0.0
    return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(t)))


@dataclass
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
