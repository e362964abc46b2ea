"""Comparison figures of whole gear changes: the torque gap's parts, the pin force of every stroke, the drums.

Each function takes plain data per case (a gear-change record's
``figure_data``: ``grooves``, ``gear_angles_deg``, and per change its
``parts_ms`` and the traces of its ``strokes``; see
:class:`~exu_synchro.gear_change.result.GearChangeRecord`), the case labels and
colours, draws one figure, saves it when a path is given and returns it.
"""

from __future__ import annotations

import numpy as np

from .comparison_figures import figure_and_axes, plain_labels, saved
from .run_figures import DPI, decimate

__all__ = ["torque_gap_bars", "stroke_pin_forces", "unrolled_drums", "PART_COLOURS"]

#: the parts of the torque gap (in order) and their colours
PART_COLOURS = {
    "disengagement": "#6baed6",
    "neutral": "#d9d9d9",
    "free_push": "#9ecae1",
    "synchronization": "#fdae6b",
    "meshing": "#a1d99b",
    "clutch_closing": "#bcbddc",
}
STROKE_TITLES = {"out": "old sleeve out (disengaging stroke)", "in": "new sleeve in (engaging stroke)"}


def _change_labels(runs: dict) -> list[str]:
    """Every change of the cases, in the order they first appear."""
    return list(dict.fromkeys(change["change"] for data in runs.values() for change in data["changes"]))


def torque_gap_bars(runs: dict, labels: dict[str, str], path=None):
    """Stacked bars of the torque gap's parts: one bar per case and change, the cases side by side in each change."""
    labels = plain_labels(labels)
    rows = [(change["change"], name, change["parts_ms"]) for name, data in runs.items() for change in data["changes"]]
    order = {label: i for i, label in enumerate(_change_labels(runs))}
    rows.sort(key=lambda row: order[row[0]])  # stable: the cases in their order within a change
    figure, axes = figure_and_axes(figsize=(11, 0.42 * len(rows) + 1.7), constrained_layout=True)
    for y, (_, _, parts) in enumerate(rows):
        left = 0.0
        for part, colour in PART_COLOURS.items():
            width = parts[part]
            axes.barh(y, width, left=left, color=colour, edgecolor="0.3", lw=0.5, label=part if y == 0 else None)
            if width > 25.0:
                axes.text(left + width / 2, y, f"{width:.0f}", ha="center", va="center", fontsize=7)
            left += width
        axes.text(left + 3.0, y, f"{left:.1f} ms", va="center", fontsize=8)
    axes.set_yticks(range(len(rows)), [f"{change}  {labels[name]}" for change, name, _ in rows], fontsize=8)
    axes.invert_yaxis()
    axes.set_xlabel("time from the clutch command [ms] (the bar's end: the torque gap)")
    axes.set_xlim(0.0, 1.12 * max(sum(parts.values()) for _, _, parts in rows))
    axes.legend(fontsize=7, ncol=len(PART_COLOURS), loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    axes.grid(axis="x", alpha=0.3)
    return saved(figure, path)


def stroke_pin_forces(runs: dict, labels: dict[str, str], colours: dict[str, str], path=None):
    """The pin contact force over time of every stroke, cases overlaid: a row per change, out and in side by side."""
    labels = plain_labels(labels)
    changes = _change_labels(runs)
    figure, axes = figure_and_axes(
        len(changes), 2, figsize=(11, 2.4 * len(changes) + 1.0), squeeze=False, constrained_layout=True
    )
    for name, data in runs.items():
        for change in data["changes"]:
            row = axes[changes.index(change["change"])]
            for stroke in change["strokes"]:
                axis = row[0 if stroke["role"] == "out" else 1]
                trace = decimate(np.asarray(stroke["time_ms"]), np.asarray(stroke["pin_force_N"]), 5 * DPI)
                axis.plot(*trace, color=colours[name], lw=0.9, label=f"{labels[name]} (groove {stroke['groove']})")
    for label, (out, into) in zip(changes, axes):
        for axis, role in ((out, "out"), (into, "in")):
            axis.set_title(f"{label}: {STROKE_TITLES[role]}", fontsize=9)
            axis.set_ylabel("pin force [N]")
            axis.grid(alpha=0.3)
            axis.legend(fontsize=7)
    for axis in axes[-1]:
        axis.set_xlabel("time from the clutch command [ms]")
    return saved(figure, path)


def unrolled_drums(runs: dict, labels: dict[str, str], colours: dict[str, str], path=None):
    """Every groove's sleeve position over the cam angle (thin) and the simulated sleeves (thick), cases overlaid."""
    labels = plain_labels(labels)
    grooves = list(dict.fromkeys(groove["name"] for data in runs.values() for groove in data["grooves"]))
    figure, axes = figure_and_axes(
        len(grooves), 1, figsize=(11, 2.2 * len(grooves) + 0.9), squeeze=False, sharex=True, constrained_layout=True
    )
    axes = axes[:, 0]
    for name, data in runs.items():
        colour = colours[name]
        for groove in data["grooves"]:
            axis = axes[grooves.index(groove["name"])]
            axis.plot(groove["angle_deg"], groove["position_mm"], color=colour, lw=0.8, ls="--", alpha=0.8)
        for change in data["changes"]:
            for stroke in change["strokes"]:
                axis = axes[grooves.index(stroke["groove"])]
                axis.plot(stroke["cam_angle_deg"], stroke["sleeve_mm"], color=colour, lw=2.0, alpha=0.7)
        axes[0].plot([], [], color=colour, lw=2.0, label=labels[name])
    first = next(iter(runs.values()))
    for gear, angle in enumerate(first["gear_angles_deg"], start=1):
        for axis in axes:
            axis.axvline(angle, color="0.75", lw=0.6, ls=":")
        axes[0].annotate(str(gear), (angle, 1.0), xycoords=("data", "axes fraction"), ha="center", va="bottom")
    for axis, groove in zip(axes, grooves):
        axis.set_ylabel(f"groove {groove}\nsleeve [mm]")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("cam angle [deg] (dashed: the groove; thick: the simulated sleeve; dotted: gear positions)")
    return saved(figure, path)
