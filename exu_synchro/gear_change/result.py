"""What a whole gear change gives: the timeline, the torque gap and its parts, forces and wear per groove and flank.

Times are from the clutch command of each change. The torque gap is the time
from the command until the clutch has closed again; its parts add up to it:

``disengagement``   command -> old sleeve out of gear (clutch opening, the sleeve held by the back-taper, pull-out)
``neutral``         out of gear -> the new groove's rise begins (the rest of the rise, neutral dwell, hand-over)
``free_push``       -> the new sleeve meets the synchronizer ring (phase I)
``synchronization`` -> zero slip (phase II)
``meshing``         -> in gear (phase III)
``clutch_closing``  in gear -> clutch closed

Flanks are named by the drum's axis: the ``plus`` flank of a groove pushes its
pin towards ``+x`` (towards the higher gear of the sleeve), the ``minus``
flank towards ``-x``; a stroke's drive flank (the one pushing the pin along
the stroke) is ``plus`` when the stroke moves towards ``+x``. Wear is the
Reye friction work ``sum f p v dt`` (:func:`cam_fem.wear.accumulate_wear`, wear
constant 1) of the flank's node loads on the pin.

Whole run
    The summary's top-level quantities of a run (what a comparison ranks and a
    study reads, :data:`RUN_QUANTITIES`) are, for a run of several changes, the
    largest value over its changes (the worst change); only the ``_total``
    keys are sums over the changes (``torque_gap_total``, ``cam_work_total``,
    ``flank_wear_total``). For a single change they are that change's values.
    The cam work is ``integral T_cam omega_cam dt`` over both strokes.
:class:`GearChangeRecord` is the result as plain data (the summary, the
per-change table and the traces the comparison figures draw): the full
result holds models that cannot be pickled, the record travels between
processes and is kept on disk by a comparison.
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from cam_fem import wear

from ..physics import back_taper
from ..report.files import atomic_write
from ..results.energy import energy_residual
from ..results.result import evaluate_outputs, plain

__all__ = ["Stroke", "ChangeRun", "GearChangeResult", "GearChangeRecord", "TORQUE_GAP_PARTS", "RUN_QUANTITIES"]

#: the parts of the torque gap, in order (module docstring)
TORQUE_GAP_PARTS = ("disengagement", "neutral", "free_push", "synchronization", "meshing", "clutch_closing")
#: a run's top-level quantities (SI), each the largest over its changes (module docstring)
RUN_QUANTITIES = (
    "torque_gap",
    *(f"{part}_duration" for part in TORQUE_GAP_PARTS),
    "pull_out_force",
    "release_dog_torque",
    "peak_pull_force",
    "peak_pin_force_out",
    "peak_pin_force_in",
    "peak_flank_force",
    "peak_flank_wear",
    "peak_cam_torque",
    "cam_work",
    "strike_count",
    "energy_balance_error",
)
#: the traces of a stroke the comparison figures draw (:meth:`GearChangeResult.record`), and of timeseries.csv
TRACE_COLUMNS = ("time_ms", "cam_angle_deg", "sleeve_mm", "pin_force_N", "cam_torque_Nm")


@dataclass
class Stroke:
    """One stroke of a change: the drum's stroke, its groove's name, gearshift case, model, history, start [s]."""

    drum_stroke: object
    groove_name: str
    case: object
    model: object
    history: object
    start: float
    series: dict = field(init=False)

    def __post_init__(self):
        self.series = evaluate_outputs(self.model, self.history)

    @property
    def time(self) -> np.ndarray:
        """Times from the clutch command [s]."""
        return self.start + self.history.time

    @property
    def throughput(self) -> float:
        """Energy throughput [J]: every supplied or removed work once."""
        return sum(abs(w) for w in self.history.supplied_work.values()) + abs(self.history.impulsive_energy_loss)

    def entry(self, phase: str) -> float | None:
        """Global time [s] the stroke first entered the engine ``phase`` (None if never)."""
        return next((self.start + p.start for p in self.history.phases if p.name == phase), None)

    def drum_angle(self, direction: float) -> np.ndarray:
        """The cam angle on the drum [rad] (the stroke's start plus its local angle, ``direction`` the drum's turn)."""
        return self.drum_stroke.start + direction * self.series["cam_angle"]

    def sleeve_position(self) -> np.ndarray:
        """The sleeve's position on the drum's axis [m] (a stroke out of gear starts at ``-direction * lift``)."""
        stroke = self.drum_stroke
        origin = 0.0 if stroke.from_gear == 0 else -stroke.direction * self.case.cam.lift
        return origin + stroke.direction * self.series["sleeve_position"]

    def flank_summary(self) -> dict:
        """Peak load [N] and friction work [J] of the ``plus`` and ``minus`` flanks over the stroke."""
        t, angle = self.history.time, self.series["cam_angle_in_rise"]
        named = {}
        for local in ("drive", "return"):
            loads = self.series[f"{local}_flank_node_loads"]
            work = wear.accumulate_wear(
                t, angle, loads, self.series["pin_sliding_speeds"], self.case.cam.groove_friction
            )
            pushes_plus = (self.drum_stroke.direction > 0) == (local == "drive")
            named["plus" if pushes_plus else "minus"] = {
                "peak_force": float(np.max(np.sum(loads, axis=1))),
                "wear": float(work.pin.sum()),
            }
        return named


@dataclass
class ChangeRun:
    """One gear change: its two strokes, the engagement's gearshift result, the stage data."""

    old: int
    new: int
    stage: object
    out: Stroke
    into: Stroke
    engagement: object

    @property
    def label(self) -> str:
        return f"{self.old}->{self.new}"

    @property
    def strokes(self) -> tuple[Stroke, Stroke]:
        return self.out, self.into

    @property
    def cam_direction(self) -> float:
        """+1 when the drum turns forward in this change (an upshift), -1 backward."""
        return 1.0 if self.new > self.old else -1.0

    @property
    def energy_balance_error(self) -> float:
        """Sum of the strokes' absolute residuals over the sum of their throughputs."""
        residual = sum(abs(energy_residual(s.model, s.history)) for s in self.strokes)
        throughput = sum(s.throughput for s in self.strokes)
        return residual / throughput if throughput > 0.0 else 0.0

    @cached_property
    def timeline(self) -> dict:
        """Times [s] from the clutch command (module docstring)."""
        engagement = {p.name: p for p in self.engagement.phases}
        start = self.into.start
        in_gear = start + self.engagement.metrics["shift_time"]
        return {
            "clutch_command": 0.0,
            "clutch_open": self.stage.clutch.opening_time,
            "old_groove_rises": self.out.start,
            "sleeve_released": self.out.entry("pulling_out"),
            "out_of_gear": self.out.entry("neutral_travel"),
            "neutral": self.out.start + self.out.drum_stroke.law.rise_angle / self.out.case.cam.speed,
            "new_groove_rises": start,
            "ring_contact": start + engagement["II"].start,
            "synchronized": start + engagement["II"].end,
            "in_gear": in_gear,
            "clutch_closed": in_gear + self.stage.clutch.closing_time,
        }

    @property
    def torque_gap_parts(self) -> dict:
        """Durations [s] of :data:`TORQUE_GAP_PARTS`; they add up to the torque gap."""
        times = self.timeline
        marks = [0.0, times["out_of_gear"], times["new_groove_rises"], times["ring_contact"]]
        marks += [times["synchronized"], times["in_gear"], times["clutch_closed"]]
        return {name: marks[i + 1] - marks[i] for i, name in enumerate(TORQUE_GAP_PARTS)}

    def release(self) -> dict:
        """Fork force, dog torque and the closed-form pull-out force at the release of the old sleeve."""
        released = next(p for p in self.out.history.phases if p.name == "pulling_out")
        sample = int(np.searchsorted(self.out.history.time, released.start))
        torque = float(self.stage.dog_torque(released.start))
        closed_form = back_taper.pull_out_force(
            torque, self.stage.mean_diameter, self.stage.back_taper_angle, self.stage.flank_friction
        )
        return {
            "pull_out_force": float(self.out.series["fork_force"][sample]),
            "pull_out_force_closed_form": float(closed_form),
            "release_dog_torque": torque,
            "peak_pull_force": float(np.max(self.out.series["fork_force"])),
        }

    @cached_property
    def metrics(self) -> dict:
        times = self.timeline
        engagement = self.engagement.metrics
        grooves = {}
        for stroke in self.strokes:
            entry = grooves.setdefault(stroke.groove_name, {"peak_pin_force": 0.0, "flanks": {}})
            entry["peak_pin_force"] = max(
                entry["peak_pin_force"], float(np.max(np.abs(stroke.series["pin_contact_force"])))
            )
            for flank, values in stroke.flank_summary().items():
                total = entry["flanks"].setdefault(flank, {"peak_force": 0.0, "wear": 0.0})
                total["peak_force"] = max(total["peak_force"], values["peak_force"])
                total["wear"] += values["wear"]
        cam_torque = np.concatenate([s.series["cam_load_torque"] for s in self.strokes])
        cam_work = sum(
            np.trapezoid(s.series["cam_load_torque"] * s.series["cam_speed"], s.history.time) for s in self.strokes
        )
        return {
            "change": self.label,
            "timeline_ms": {key: None if value is None else value * 1e3 for key, value in times.items()},
            "torque_gap": times["clutch_closed"],
            "torque_gap_parts_ms": {key: value * 1e3 for key, value in self.torque_gap_parts.items()},
            **self.release(),
            "peak_pin_force_out": float(np.max(np.abs(self.out.series["pin_contact_force"]))),
            "peak_pin_force_in": engagement["peak_pin_force"],
            "synchronization_time": engagement["synchronization_time"],
            "shift_time": engagement["shift_time"],
            "strike_count": engagement["strike_count"],
            "grooves": grooves,
            "peak_cam_torque": float(np.max(np.abs(cam_torque))),
            "cam_work": float(cam_work),
            "energy_balance_error": self.energy_balance_error,
            "wall_time": sum(float(s.history.wall_time) for s in self.strokes),
            "wall_time_engagement": float(self.into.history.wall_time),
        }


class GearChangeResult:
    """The result of a gear-change case: one :class:`ChangeRun` per change, the summary and the files."""

    kind = "gear_change"

    def __init__(self, case, integrator: str, changes, wall_time: float):
        self.case = case
        self.integrator = integrator
        self.changes = list(changes)
        self.wall_time = wall_time

    @cached_property
    def metrics(self) -> dict:
        changes = [run.metrics for run in self.changes]
        quantities = [change_quantities(change) for change in changes]
        flank_wear: dict[str, dict[str, float]] = {}
        for change in changes:
            for groove, entry in change["grooves"].items():
                for flank, values in entry["flanks"].items():
                    worn = flank_wear.setdefault(groove, {})
                    worn[flank] = worn.get(flank, 0.0) + values["wear"]
        return {
            "kind": self.kind,
            "name": self.case.name,
            "integrator": self.integrator,
            "rise_law": self.case.drum.rise_law,
            "sequence": list(self.case.sequence),
            "changes": changes,
            **{key: max(q[key] for q in quantities) for key in RUN_QUANTITIES},
            "torque_gap_total": sum(q["torque_gap"] for q in quantities),
            "cam_work_total": sum(q["cam_work"] for q in quantities),
            "flank_wear": flank_wear,
            "flank_wear_total": sum(w for flanks in flank_wear.values() for w in flanks.values()),
            "wall_time": self.wall_time,
        }

    def record(self) -> GearChangeRecord:
        """The result as plain data (module docstring): the summary, the table, the traces of every stroke."""
        drum, grooves = self.case.drum.drum, self.case.drum.grooves
        angle = np.linspace(0.0, drum.span, 1000)
        changes = []
        for run in self.changes:
            strokes = []
            for role, stroke in zip(("out", "in"), run.strokes):
                traces = {
                    "time_ms": stroke.time * 1e3,
                    "cam_angle_deg": np.degrees(stroke.drum_angle(run.cam_direction)),
                    "sleeve_mm": stroke.sleeve_position() * 1e3,
                    "pin_force_N": np.abs(stroke.series["pin_contact_force"]),
                    "cam_torque_Nm": stroke.series["cam_load_torque"],
                }
                strokes.append({"role": role, "groove": stroke.groove_name, **traces})
            changes.append({"change": run.label, "parts_ms": run.metrics["torque_gap_parts_ms"], "strokes": strokes})
        figure_data = {
            "grooves": [
                {"name": groove.name, "angle_deg": np.degrees(angle), "position_mm": drum.kinematics(g, angle)[0] * 1e3}
                for g, groove in enumerate(grooves)
            ],
            "gear_angles_deg": [float(np.degrees(a)) for a in drum.gear_angles],
            "changes": changes,
        }
        return GearChangeRecord(self.case, self.integrator, self.metrics, self.table(), figure_data, self.wall_time)

    def table(self) -> list[dict]:
        """The per-change table (one row per change): the torque gap and its parts, forces, energy."""
        rows = []
        for change in self.metrics["changes"]:
            row = {"change": change["change"], "torque_gap_ms": change["torque_gap"] * 1e3}
            row.update({f"{k}_ms": v for k, v in change["torque_gap_parts_ms"].items()})
            row.update(
                pull_out_force_N=change["pull_out_force"],
                release_dog_torque_Nm=change["release_dog_torque"],
                peak_pin_force_out_N=change["peak_pin_force_out"],
                peak_pin_force_in_N=change["peak_pin_force_in"],
                peak_cam_torque_Nm=change["peak_cam_torque"],
                strikes=change["strike_count"],
                energy_balance_error=change["energy_balance_error"],
            )
            rows.append(row)
        return rows

    def save(self, out_dir, figures: bool = True) -> dict[str, Path]:
        """Write ``changes.csv`` (the per-change table), the figures and, last, ``summary.json``."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        (out / "summary.json").unlink(missing_ok=True)
        files = {"changes": _write_rows(out / "changes.csv", self.table())}
        if figures:
            from .figures import save_figures

            files.update(save_figures(self, out))
        files["summary"] = _write_summary(out / "summary.json", self.metrics)
        return files


def change_quantities(change: dict) -> dict[str, float]:
    """The :data:`RUN_QUANTITIES` of one change's metrics (SI; the torque-gap parts in s)."""
    flanks = [values for entry in change["grooves"].values() for values in entry["flanks"].values()]
    parts = {f"{part}_duration": value * 1e-3 for part, value in change["torque_gap_parts_ms"].items()}
    found = {
        **change,
        **parts,
        "peak_flank_force": max(values["peak_force"] for values in flanks),
        "peak_flank_wear": max(values["wear"] for values in flanks),
    }
    return {key: float(found[key]) for key in RUN_QUANTITIES}


def _write_rows(path: Path, rows: list[dict]) -> Path:
    with atomic_write(path, "w") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(plain(rows))
    return path


def _write_summary(path: Path, metrics: dict) -> Path:
    with atomic_write(path, "w") as handle:
        handle.write(json.dumps(plain(metrics), indent=2) + "\n")
    return path


@dataclass
class GearChangeRecord:
    """A gear-change run as plain data (module docstring): what a comparison and a study keep of it.

    Attributes
    ----------
    case : GearChangeCase
    integrator : str
    metrics : dict
        The summary (:attr:`GearChangeResult.metrics`).
    rows : list of dict
        The per-change table (:meth:`GearChangeResult.table`).
    figure_data : dict
        ``grooves`` (name, cam angle [deg], sleeve position [mm] of the drum's groove),
        ``gear_angles_deg``, and per change its ``parts_ms`` and the :data:`TRACE_COLUMNS` of
        its ``strokes`` (``role`` out or in, ``groove``; the cam angle on the drum, the pin force's magnitude).
    wall_time : float
    history : None
        No integrator history travels with a record (the attribute a comparison clears).
    """

    case: object
    integrator: str
    metrics: dict
    rows: list
    figure_data: dict
    wall_time: float
    history: object = None

    kind = "gear_change"

    @property
    def name(self) -> str:
        return self.case.name

    def table(self) -> list[dict]:
        return self.rows

    def to_csv(self, path) -> Path:
        """Every stroke's traces, one after another: change, stroke, groove, then :data:`TRACE_COLUMNS`."""
        rows = [
            {
                "change": change["change"],
                "stroke": stroke["role"],
                "groove": stroke["groove"],
                **dict(zip(TRACE_COLUMNS, values)),
            }
            for change in self.figure_data["changes"]
            for stroke in change["strokes"]
            for values in zip(*(stroke[column] for column in TRACE_COLUMNS))
        ]
        return _write_rows(Path(path), rows)

    def save_summary(self, path) -> Path:
        return _write_summary(Path(path), self.metrics)
