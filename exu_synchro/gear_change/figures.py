"""Figures of a gear-change run: the unrolled drum with the pins' positions, the timeline with the torque gap."""

from __future__ import annotations

import math

import numpy as np

from ..report.files import save_figure
from ..report.run_figures import DPI, new_figure

__all__ = ["drum_figure", "timeline_figure", "save_figures", "FIGURES"]

#: figure -> file name
FIGURES = {"drum": "drum.png", "timeline": "timeline.png"}


def drum_figure(result):
    """The unrolled drum: every groove's sleeve position over the cam angle (gear positions marked), with the
    simulated sleeve positions over the cam angle (left) and over time (right)."""
    drum = result.case.drum.drum
    grooves = result.case.drum.grooves
    figure = new_figure(figsize=(11.0, 2.3 * len(grooves) + 0.8))
    axes = figure.subplots(len(grooves), 2, squeeze=False, sharex="col")
    figure.subplots_adjust(hspace=0.25, wspace=0.3)
    angle = np.linspace(0.0, drum.span, 2000)
    for g, groove in enumerate(grooves):
        left, right = axes[g]
        left.plot(np.degrees(angle), drum.kinematics(g, angle)[0] * 1e3, color="0.6", lw=2.5, label="groove")
        for gear, gear_angle in enumerate(drum.gear_angles, start=1):
            left.axvline(math.degrees(gear_angle), color="0.8", ls="--", lw=0.8)
            if g == 0:
                left.annotate(f"{gear}", (math.degrees(gear_angle), 1.0), xycoords=("data", "axes fraction"),
                              ha="center", va="bottom", fontsize=8)  # fmt: skip
        for run in result.changes:
            for stroke in run.strokes:
                if stroke.drum_stroke.groove != g:
                    continue
                position = stroke.sleeve_position() * 1e3
                left.plot(np.degrees(stroke.drum_angle(run.cam_direction)), position, lw=1.0)
                right.plot(stroke.time * 1e3 + _offset(result, run), position, lw=1.0, label=run.label)
        left.set_ylabel(f"groove {groove.name}\nsleeve [mm]")
        right.set_ylabel("sleeve [mm]")
    axes[-1][0].set_xlabel("cam angle [deg] (gear positions dashed)")
    axes[-1][1].set_xlabel("time of the run [ms] (changes one after another)")
    figure.suptitle(f"{result.case.name}: unrolled drum and simulated sleeve positions")
    return figure


def _offset(result, run) -> float:
    """Start [ms] of a change on the run's clock: the changes one after another, each to its clutch closing."""
    offset = 0.0
    for earlier in result.changes:
        if earlier is run:
            return offset
        offset += earlier.timeline["clutch_closed"] * 1e3
    return offset


def timeline_figure(result):
    """Per change: the clutch and dog-teeth torques, the cam torque of both strokes, the timeline and the torque gap."""
    figure = new_figure(figsize=(10.0, 2.4 * len(result.changes) + 1.4))
    axes = figure.subplots(len(result.changes), 1, squeeze=False)[:, 0]
    figure.subplots_adjust(hspace=0.55)
    for axis, run in zip(axes, result.changes):
        times = run.timeline
        clutch = run.stage.clutch
        t = np.linspace(0.0, times["clutch_closed"] * 1.05, 800)
        torque = np.where(t < times["in_gear"], clutch.opening(t), clutch.closing(t, times["in_gear"]))
        axis.plot(t * 1e3, torque, label="clutch torque [N m]")
        axis.plot(run.out.time * 1e3, run.stage.dog_torque(run.out.history.time), label="old gear's dog torque [N m]")
        axis.axvspan(0.0, times["clutch_closed"] * 1e3, color="0.93", zorder=0)
        for name, value in times.items():
            if value is not None and name != "clutch_command":
                axis.axvline(value * 1e3, color="0.5", lw=0.6)
                axis.annotate(name.replace("_", " "), (value * 1e3, 0.98), xycoords=("data", "axes fraction"),
                              rotation=90, va="top", ha="right", fontsize=7)  # fmt: skip
        cam = axis.twinx()
        for stroke in run.strokes:
            cam.plot(stroke.time * 1e3, stroke.series["cam_load_torque"], color="tab:green", lw=0.8)
        cam.set_ylabel("cam torque [N m] (green)", fontsize=8)
        axis.set_title(f"{run.label}: torque gap {times['clutch_closed'] * 1e3:.1f} ms (shaded)", fontsize=9)
        axis.set_ylabel("torque [N m]")
        axis.legend(fontsize=7, loc="center right")
    axes[-1].set_xlabel("time from the clutch command [ms]")
    return figure


def save_figures(result, out_dir) -> dict:
    """Write :data:`FIGURES` into ``out_dir``; ``{name: path}``."""
    files = {}
    for name, make in (("drum", drum_figure), ("timeline", timeline_figure)):
        files[name] = save_figure(make(result), out_dir / FIGURES[name], DPI)
    return files
