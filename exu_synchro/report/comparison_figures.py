"""Figures of gearshift runs and comparisons (``Figure`` objects on their own Agg canvas, pyplot untouched).

Every function takes results (or the comparison data), draws one figure,
saves it as PNG when a path is given and returns the figure; the caller closes
it. Cases keep one colour across all figures (:func:`case_colours`). As for
the run figures, time series are drawn decimated to their extrema per pixel
column and grids of panels have fixed margins; the figures whose labels are
case or metric names of any length (timeline, metrics, duty-cycle shares) keep
matplotlib's constrained layout.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..units import RPM_PER_RAD_S
from .files import save_figure
from .run_figures import DPI, decimate, fixed_margins, new_figure, plain_text

__all__ = [
    "case_colours",
    "phase_timeline",
    "time_history_overlays",
    "pin_load_heat_map",
    "pin_wear_vs_node",
    "groove_wear_vs_angle",
    "metrics_relative_to_reference",
    "duty_cycle_wear",
    "duty_cycle_shares",
    "figure_and_axes",
    "saved",
    "plain_labels",
    "DPI",
]

PHASE_COLOURS = {"I": "#9ecae1", "II": "#fdae6b", "III": "#a1d99b"}
PHASE_MEANING = {"I": "free push", "II": "synchronization", "III": "meshing"}

#: per result kind: (series, panel label, scale to the plotted unit)
OVERLAYS = {
    "gearshift": (
        ("pin_speed", "pin speed at the groove entrance [m/s]", 1.0),
        ("sleeve_position", "sleeve displacement [mm]", 1e3),
        ("pin_contact_force", "pin contact force [N]", 1.0),
    ),
    "harpoon_shift": (
        ("x_s", "sleeve displacement [mm]", 1e3),
        ("speed_dog_gear", "dog gear speed [rpm]", 1.0),
        ("coupling_2_torque", "coupling 2 torque [N m]", 1.0),
    ),
    "synchronizer": (
        ("x_s", "sleeve displacement [mm]", 1e3),
        ("slip", "sleeve - gear speed [rpm]", RPM_PER_RAD_S),
        ("shift_force", "shift force [N]", 1.0),
    ),
    "self_energizing": (
        ("x_s", "sleeve displacement [mm]", 1e3),
        ("gear_relative_speed", "clutch gear relative speed [rpm]", RPM_PER_RAD_S),
        ("shift_force", "shift force [N]", 1.0),
        ("boost_force", "boost force [N]", 1.0),
    ),
}


#: the overlays' y-limits come from each series' running median over this time [s]: the chatter of the
#: constant-speed groove's velocity steps (a few kHz) stays out of them, a peak of the shift stays in
ROBUST_WINDOW = 1e-3


def figure_and_axes(*grid, figsize, constrained_layout: bool = False, **options):
    """``(figure, axes)`` like ``pyplot.subplots``, on a figure of its own (:func:`new_figure`)."""
    figure = new_figure(figsize=figsize, layout="constrained" if constrained_layout else None)
    return figure, figure.subplots(*grid, **options)


def _colour_map(name: str):
    import matplotlib

    return matplotlib.colormaps[name]


def saved(figure, path):
    """``figure``, written to ``path`` first when one is given."""
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def plain_labels(labels: dict[str, str]) -> dict[str, str]:
    """The case labels as figure text (:func:`~exu_synchro.report.run_figures.plain_text`)."""
    return {name: plain_text(label) for name, label in labels.items()}


def case_colours(names: Sequence[str]) -> dict[str, str]:
    """One colour per case (matplotlib's tab10 cycle, in the given order)."""
    palette = (
        "tab:blue",
        "tab:orange",
        "tab:green",
        "tab:red",
        "tab:purple",
        "tab:brown",
        "tab:pink",
        "tab:gray",
        "tab:olive",
        "tab:cyan",
    )
    return {name: palette[i % len(palette)] for i, name in enumerate(names)}


def _series(result, name: str) -> np.ndarray:
    if name == "slip":
        return result.series["omega_s"] - result.series["omega_g"]
    return np.asarray(result.series[name], dtype=float)


def phase_timeline(results, labels: dict[str, str], path=None):
    """Gantt chart of the phases of every case, dog-teeth strikes marked, durations written in the bars."""
    labels = plain_labels(labels)
    figure, axes = figure_and_axes(figsize=(11, 0.75 * len(results) + 1.6), constrained_layout=True)
    cycle = _colour_map("tab20").colors
    others = [name for name in dict.fromkeys(p.name for r in results for p in r.phases) if name not in PHASE_COLOURS]
    colours = {**PHASE_COLOURS, **{name: cycle[k % len(cycle)] for k, name in enumerate(others)}}
    seen: dict[str, object] = {}
    end = max(result.phases[-1].end for result in results) * 1e3
    for row, result in enumerate(results):
        for phase in result.phases:
            colour = colours[phase.name]
            start, width = phase.start * 1e3, phase.duration * 1e3
            bar = axes.barh(row, width, left=start, height=0.6, color=colour, edgecolor="0.3", lw=0.6)
            seen.setdefault(phase.name, bar)
            if width > 0.06 * end:
                axes.text(
                    start + width / 2, row, f"{phase.name}\n{width:.1f} ms", ha="center", va="center", fontsize=7.5
                )
        impacts = [impact["time"] * 1e3 for impact in result.metrics.get("impacts", [])]
        if impacts:
            strikes = axes.plot(impacts, [row + 0.38] * len(impacts), "v", color="tab:red", ms=6)
            seen.setdefault("dog-teeth strike", strikes[0])
        axes.text(
            result.phases[-1].end * 1e3 + 0.01 * end,
            row,
            f"{result.metrics['shift_time'] * 1e3:.1f} ms",
            va="center",
            fontsize=8,
        )
    axes.set_yticks(range(len(results)), [labels[result.name] for result in results])
    axes.invert_yaxis()
    axes.set_xlim(0.0, end * 1.1)
    axes.set_xlabel("time from the start of the shift [ms]")
    axes.grid(axis="x", alpha=0.3)
    names = [f"{name}: {PHASE_MEANING[name]}" if name in PHASE_MEANING else name for name in seen]
    axes.legend(list(seen.values()), names, fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axes.set_title("Phase timeline per case (the number at the right end is the shift time)", fontsize=10)
    return saved(figure, path)


def time_history_overlays(results, labels: dict[str, str], colours: dict[str, str], path=None):
    """Overlays of pin speed, sleeve displacement and pin contact force (synchronizer runs: their own series).

    All results must be of one kind. The end of synchronization of each case
    is marked by a dotted line in its colour.
    """
    labels = plain_labels(labels)
    kind = results[0].kind
    panels = OVERLAYS[kind]
    height = 3.0 * len(panels)
    figure, axes = figure_and_axes(
        len(panels),
        1,
        figsize=(11, height),
        sharex=True,
        gridspec_kw=fixed_margins(11, height, right=2.1, top=0.4, hspace=0.1),
    )
    for result in results:
        t_ms = result.time * 1e3
        sync_ms = result.metrics["synchronization_time"] * 1e3
        for ax, (name, _, scale) in zip(axes, panels):
            ax.plot(
                *decimate(t_ms, _series(result, name) * scale, 11 * DPI),
                color=colours[result.name],
                lw=1.2,
                label=labels[result.name],
            )
            ax.axvline(sync_ms, color=colours[result.name], ls=":", lw=0.9)
    for ax, (name, ylabel, scale) in zip(axes, panels):
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        _robust_limits(ax, results, name, scale, colours)
    axes[0].legend(fontsize=8, ncol=min(len(results), 5), loc="best")
    axes[-1].set_xlabel("time from the start of the shift [ms]")
    what = (
        "pin speed, sleeve displacement, pin contact force"
        if kind == "gearshift"
        else "sleeve displacement, slip speed, shift force"
    )
    axes[0].set_title(
        f"Time histories overlaid: {what} (dotted: end of synchronization);\n"
        "y-limits of the running median (the start-up chatter clipped), the full range at the right",
        fontsize=9,
    )
    return saved(figure, path)


def _robust_limits(ax, results, name: str, scale: float, colours: dict[str, str]) -> None:
    """y-limits from the running median of each series; the full range in a panel at the right when they clip."""
    from scipy.ndimage import median_filter

    smooth, full = [], []
    for result in results:
        values = _series(result, name) * scale
        step = float(np.median(np.diff(result.time))) or ROBUST_WINDOW
        smooth.append(median_filter(values, size=max(1, int(ROBUST_WINDOW / step)) | 1, mode="nearest"))
        full.append(values)
    smooth_values, all_values = np.concatenate(smooth), np.concatenate(full)
    low, high = float(smooth_values.min()), float(smooth_values.max())
    pad = 0.08 * (high - low) or 0.05 * max(abs(high), 1e-12)
    ax.set_ylim(low - pad, high + pad)
    if all_values.min() >= low - pad and all_values.max() <= high + pad:
        return
    inset = ax.inset_axes((1.03, 0.08, 0.17, 0.84))
    for result, values in zip(results, full):
        inset.plot(*decimate(result.time * 1e3, values, 200), color=colours[result.name], lw=0.7)
    inset.set_title("full range", fontsize=7, pad=2)
    inset.tick_params(labelsize=6)
    inset.grid(alpha=0.3)


def pin_load_heat_map(results, labels: dict[str, str], path=None):
    """Node load over pin node x time, one panel per case on a shared colour scale, phases marked."""
    labels = plain_labels(labels)
    height = 2.3 * len(results) + 0.8
    figure, axes = figure_and_axes(
        len(results), 1, figsize=(11, height), sharex=True, squeeze=False, gridspec_kw=fixed_margins(11, height)
    )
    peak = max(float(np.max(result.node_loads)) for result in results)
    image = None
    for ax, result in zip(axes[:, 0], results):
        loads = np.asarray(result.node_loads, dtype=float)
        positions_mm = np.asarray(result.node_positions, dtype=float) * 1e3
        t_ms = result.time * 1e3
        keep = np.concatenate([[True], np.diff(result.time) > 0.0])  # event restarts repeat a time
        image = ax.pcolormesh(
            t_ms[keep],
            positions_mm,
            loads[keep].T,
            shading="nearest",
            cmap="YlOrRd",
            vmin=0.0,
            vmax=peak,
            rasterized=True,
        )
        for phase in result.phases[1:]:
            ax.axvline(phase.start * 1e3, color="0.2", ls="--", lw=0.8)
        for phase in result.phases:
            ax.text(
                (phase.start + 0.5 * phase.duration) * 1e3,
                positions_mm[-1],
                phase.name,
                color="0.1",
                ha="center",
                va="top",
                fontsize=8,
            )
        ax.set_facecolor("0.55")  # no data after this case meshed
        ax.set_ylabel("pin node [mm]")
        ax.set_title(f"{labels[result.name]}: peak node load {loads.max():.0f} N", fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("time from the start of the shift [ms]")
    figure.colorbar(image, ax=axes[:, 0], label="node load (drive + return flank) [N]", shrink=0.9)
    figure.suptitle(
        "Load over the pin nodes and time (node position from the groove entrance; dark grey: after meshing)",
        fontsize=10,
    )
    return saved(figure, path)


def pin_wear_vs_node(wears, labels: dict[str, str], path=None, angle_step_deg: float = 20.0):
    """Seed 003 Fig. 14: wear % along the pin with the cam angle as parameter, one panel per case.

    ``wears`` maps case name -> :class:`~exu_synchro.results.wear.ShiftWear`. Wear %
    is the cumulative wear up to the cam angle over the largest final node
    wear among all cases, so panels compare directly.
    """
    labels = plain_labels(labels)
    names = list(wears)
    columns = min(3, len(names))
    rows = int(np.ceil(len(names) / columns))
    width, height = 4.2 * columns, 3.4 * rows + 0.6
    figure, axes = figure_and_axes(
        rows, columns, figsize=(width, height), sharey=True, squeeze=False, gridspec_kw=fixed_margins(width, height)
    )
    reference = max(float(wear.pin.max()) for wear in wears.values()) or 1.0
    colour_map = _colour_map("viridis")
    for ax, name in zip(axes.ravel(), names):
        wear = wears[name]
        angles_deg = np.degrees(wear.cam_angle)
        final_deg = float(min(angles_deg[-1], np.degrees(wear.groove_edges[-1])))
        parameters = list(np.arange(angle_step_deg, final_deg - 0.25 * angle_step_deg, angle_step_deg)) + [final_deg]
        for k, angle in enumerate(parameters):
            index = min(int(np.searchsorted(angles_deg, angle)), angles_deg.size - 1)
            colour = colour_map(k / max(1, len(parameters) - 1))
            ax.plot(
                wear.node_positions * 1e3,
                100.0 * wear.pin_history[index] / reference,
                marker="o",
                ms=2.5,
                color=colour,
                label=f"{angle:.0f} deg" + (" (end)" if k == len(parameters) - 1 else ""),
            )
        ax.set_title(f"{labels[name]} (peak {100.0 * wear.pin.max() / reference:.1f} %)", fontsize=9)
        ax.set_xlabel("pin node from the groove entrance [mm]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, title="cam angle", title_fontsize=7)
    for ax in axes[:, 0]:
        ax.set_ylabel("pin wear [% of the largest]")
    for ax in axes.ravel()[len(names) :]:
        ax.set_visible(False)
    figure.suptitle("Pin wear along the engaged length, cam angle as parameter (like seed 003 Fig. 14)", fontsize=10)
    return saved(figure, path)


def groove_wear_vs_angle(wears, labels: dict[str, str], colours: dict[str, str], path=None):
    """Seed 003 Fig. 13: groove wear per degree vs groove angle, all cases on one scale."""
    labels = plain_labels(labels)
    figure, axes = figure_and_axes(figsize=(11, 4.4), gridspec_kw=fixed_margins(11, 4.4, top=0.45))
    reference = max(float(wear.groove_density.max()) for wear in wears.values()) or 1.0
    for name, wear in wears.items():
        density = 100.0 * wear.groove_density / reference
        edges_deg = np.degrees(wear.groove_edges)
        axes.stairs(
            density,
            edges_deg,
            color=colours[name],
            lw=1.4,
            label=f"{labels[name]} (peak {density.max():.1f} %, mean {density.mean():.1f} %)",
        )
    axes.set_xlabel("groove angle along the rise [deg]")
    axes.set_ylabel("groove wear per degree [% of the largest]")
    axes.set_xlim(left=0.0)
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    axes.set_title("Groove wear along the cam angle (like seed 003 Fig. 13)", fontsize=10)
    return saved(figure, path)


def metrics_relative_to_reference(
    verdict_rows: list[dict],
    reference: str,
    labels: dict[str, str],
    colours: dict[str, str],
    path=None,
    clip_percent: float = 40.0,
):
    """Horizontal bars: every verdict metric of every other case relative to the reference [%].

    Bars are clipped at ``clip_percent`` (the true value is written at the
    bar end); the text is green where the case is better than the reference,
    red where it is worse.
    """
    labels = plain_labels(labels)
    rows = [row for row in verdict_rows if row["values"].get(reference) not in (None, 0.0) and len(row["values"]) > 1]
    others = [name for name in labels if name != reference]
    figure, axes = figure_and_axes(
        figsize=(11, 0.34 * len(rows) * max(1, len(others)) ** 0.6 + 1.4), constrained_layout=True
    )
    height = 0.8 / max(1, len(others))
    for k, name in enumerate(others):
        for i, row in enumerate(rows):
            if name not in row["values"]:
                continue
            change = 100.0 * (row["values"][name] / row["values"][reference] - 1.0)
            shown = float(np.clip(change, -clip_percent, clip_percent))
            y = i + (k - 0.5 * (len(others) - 1)) * height
            axes.barh(y, shown, height=height, color=colours[name], label=labels[name] if i == 0 else None)
            better = change < 0.0 if row["better"] == "lower" else change > 0.0
            colour = "0.4" if abs(change) < 0.05 else ("tab:green" if better else "tab:red")
            axes.text(
                shown + (1.0 if shown >= 0 else -1.0),
                y,
                f"{change:+.1f} %" + (" >" if shown != change else ""),
                va="center",
                ha="left" if shown >= 0 else "right",
                fontsize=7,
                color=colour,
            )
    axes.set_yticks(
        range(len(rows)),
        [f"{row['label']} ({'higher' if row['better'] == 'higher' else 'lower'} is better)" for row in rows],
        fontsize=8,
    )
    axes.invert_yaxis()
    axes.set_xlim(-1.35 * clip_percent, 1.35 * clip_percent)
    axes.axvline(0.0, color="k", lw=0.8)
    axes.set_xlabel(
        f"change relative to {labels[reference]} [%] (bars clipped at +-{clip_percent:.0f} %; "
        "green text: better than the reference, red: worse)"
    )
    axes.grid(axis="x", alpha=0.3)
    axes.legend(fontsize=8, loc="lower right")
    axes.set_title(f"Metrics relative to the reference case {labels[reference]}", fontsize=10)
    return saved(figure, path)


def duty_cycle_wear(tracks_by_case, labels: dict[str, str], colours: dict[str, str], basis: str, path=None):
    """Wear accumulated over the duty cycle per engaged gear: pin along its length, groove along the rise."""
    labels, basis = plain_labels(labels), plain_text(basis)
    gears = sorted({gear for tracks in tracks_by_case.values() for gear in tracks})
    height = 2.4 * len(gears) + 0.8
    figure, axes = figure_and_axes(
        len(gears), 2, figsize=(11, height), squeeze=False, gridspec_kw=fixed_margins(11, height, left=0.9, wspace=0.3)
    )
    for row, gear in enumerate(gears):
        pin_ax, groove_ax = axes[row]
        engagements = None
        for name, tracks in tracks_by_case.items():
            track = tracks.get(gear)
            if track is None:
                continue
            engagements = track.engagements
            pin_ax.plot(
                track.node_positions * 1e3, track.pin, marker="o", ms=2.5, color=colours[name], label=labels[name]
            )
            groove_ax.stairs(track.groove_density, track.groove_edges_deg, color=colours[name], label=labels[name])
        pin_ax.set_ylabel(f"gear {gear}\npin wear [c_w]")
        groove_ax.set_ylabel("groove wear\n[c_w / deg]")
        pin_ax.set_title(f"engaging gear {gear}: {engagements} shifts {basis}", fontsize=9, loc="left")
        for ax in (pin_ax, groove_ax):
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    axes[0, 0].legend(fontsize=7)
    axes[-1, 0].set_xlabel("pin node from the groove entrance [mm]")
    axes[-1, 1].set_xlabel("groove angle along the rise [deg]")
    figure.suptitle(
        "Wear accumulated over the duty cycle, per engaged gear (its pin face and groove rise)", fontsize=10
    )
    return saved(figure, path)


def duty_cycle_shares(
    duty_cases: dict[str, dict], labels: dict[str, str], colours: dict[str, str], basis: str, path=None
):
    """Grouped bars: how much each scheduled shift contributes to the duty-cycle wear of every case."""
    labels, basis = plain_labels(labels), plain_text(basis)
    names = [name for name, data in duty_cases.items() if data["status"] == "ok"]
    shifts = [entry["shift"] for entry in duty_cases[names[0]]["per_shift"]]
    figure, axes = figure_and_axes(figsize=(11, 4.2), constrained_layout=True)
    width = 0.8 / len(names)
    for k, name in enumerate(names):
        contributions = [entry["contribution"] for entry in duty_cases[name]["per_shift"]]
        axes.bar(
            np.arange(len(shifts)) + (k - 0.5 * (len(names) - 1)) * width,
            contributions,
            width=width,
            color=colours[name],
            label=f"{labels[name]} (total {duty_cases[name]['wear_total']:.4g})",
        )
    axes.set_xticks(range(len(shifts)), shifts)
    axes.set_xlabel("scheduled shift")
    axes.set_ylabel("count x wear per shift [c_w]")
    axes.grid(axis="y", alpha=0.3)
    axes.legend(fontsize=8)
    axes.set_title(f"Contribution of each shift to the duty-cycle wear (counts {basis})", fontsize=10)
    return saved(figure, path)
