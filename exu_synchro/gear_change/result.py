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

__all__ = ["Stroke", "ChangeRun", "GearChangeResult", "TORQUE_GAP_PARTS"]

#: the parts of the torque gap, in order (module docstring)
TORQUE_GAP_PARTS = ("disengagement", "neutral", "free_push", "synchronization", "meshing", "clutch_closing")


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
        return {
            "kind": self.kind,
            "name": self.case.name,
            "integrator": self.integrator,
            "rise_law": self.case.drum.rise_law,
            "sequence": list(self.case.sequence),
            "changes": changes,
            "torque_gap_total": sum(c["torque_gap"] for c in changes),
            "energy_balance_error": max(c["energy_balance_error"] for c in changes),
            "wall_time": self.wall_time,
        }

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
        rows = self.table()
        files = {"changes": out / "changes.csv"}
        with atomic_write(files["changes"], "w") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
            writer.writeheader()
            writer.writerows(plain(rows))
        if figures:
            from .figures import save_figures

            files.update(save_figures(self, out))
        files["summary"] = out / "summary.json"
        with atomic_write(files["summary"], "w") as handle:
            handle.write(json.dumps(plain(self.metrics), indent=2) + "\n")
        return files
