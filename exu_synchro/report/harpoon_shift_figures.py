"""Figures of Harpoon-Shift runs, like seed 002 Figs. 13-20: speeds and stages, input-shaft torque, sleeve travel.

:func:`plot_harpoon_shift` is a run's main figure (``report.result_figures.PLOTS``);
:func:`plot_torque_overlay` draws the coupling torque of several runs over
the time from the first guide-ring contact (seed Figs. 16-18);
:func:`plot_minimum_speed` the engaged/not-engaged map of a sweep of speed
difference and spring rate with the energy criterion (seed Fig. 25, eqs. 1-3).
"""

from __future__ import annotations

import numpy as np

from .files import save_figure
from .run_figures import DPI, decimated_line, fixed_margins, new_figure, plain_text, shade_phases

__all__ = ["plot_harpoon_shift", "plot_torque_overlay", "plot_minimum_speed"]


def plot_harpoon_shift(result, path=None):
    """Speeds (Fig. 13), input-shaft torque (Fig. 14), sleeve travel and cylinder (Fig. 19), springs (Fig. 20)."""
    t_ms = result.time * 1e3
    s = result.series
    figure = new_figure(figsize=(9, 11))
    axes = figure.subplots(4, 1, sharex=True, gridspec_kw=fixed_margins(9, 11, right=0.9))
    for name, label, style in (
        ("speed_sleeve", "sleeve", "-"),
        ("speed_gearbox", "gearbox output", ":"),
        ("speed_dog_gear", "dog gear", "-"),
        ("speed_guide_ring", "guide ring", "--"),
        ("speed_motor_1", "motor 1", "-."),
    ):
        decimated_line(axes[0], t_ms, s[name], label=label, ls=style)
    axes[0].set_ylabel("speed [rpm]")
    decimated_line(axes[1], t_ms, s["coupling_2_torque"], label="coupling 2 (input shaft)")
    decimated_line(axes[1], t_ms, s["coupling_1_torque"], label="coupling 1 (motor 1)", ls="--")
    decimated_line(axes[1], t_ms, s["spring_torque"], label="torque springs", ls=":")
    axes[1].set_ylabel("torque [N m]")
    decimated_line(axes[2], t_ms, s["x_s"] * 1e3, label="sleeve x_s")
    axes[2].set_ylabel("sleeve travel [mm]")
    twin = axes[2].twinx()
    decimated_line(twin, t_ms, s["actuator_force"], label="cylinder force", color="C3", ls="--")
    twin.set_ylabel("cylinder force [N]")
    decimated_line(axes[3], t_ms, s["spring_compression_rate"], label="spring compression rate")
    axes[3].set_ylabel("compression rate [m/s]")
    axes[3].set_xlabel("time [ms]")
    for i, ax in enumerate(axes):
        shade_phases(ax, result.phases, label=(i == 0))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    metrics = result.metrics
    outcome = (
        f"locked up at {metrics['engagement_duration'] * 1e3:.1f} ms"
        if metrics.get("engaged")
        else f"not engaged (stage {metrics.get('end_stage', '?')})"
    )
    figure.suptitle(f"{plain_text(result.name)}: {result.integrator} integrator, {outcome}", fontsize=10)
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def plot_torque_overlay(results, labels, path=None):
    """Coupling-2 torque of several runs from their first guide-ring contact (stage 4), like seed Figs. 16-18."""
    figure = new_figure(figsize=(8, 4.5))
    axes = figure.subplots(1, 1, gridspec_kw=fixed_margins(8, 4.5))
    for result, label in zip(results, labels):
        stages = result.series["phase"]
        start = result.time[np.argmax(stages == "4")] if np.any(stages == "4") else 0.0
        decimated_line(axes, (result.time - start) * 1e3, result.series["coupling_2_torque"], label=plain_text(label))
    axes.set_xlabel("time from the guide-ring contact [ms]")
    axes.set_ylabel("coupling 2 torque [N m]")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8)
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def plot_minimum_speed(points, criteria, path=None, thresholds=(), factor_label="spring rate k_s1 [N/m]"):
    """Engaged (circles) and not engaged (crosses) runs over a factor and the speed difference, with eqs. 1-3.

    Parameters
    ----------
    points : sequence of (factor value, speed difference [rpm], engaged)
    criteria : dict of label -> sequence of (factor value, minimum speed [rpm])
        The energy criterion's curves (the ideal one, the one with friction).
    thresholds : sequence of (factor value, highest not engaged, lowest engaged) [rpm]
        The brackets of the minimum engagement speed, drawn as vertical bars.
    factor_label : str
        The x axis label.
    """
    figure = new_figure(figsize=(9, 4.5))
    axes = figure.subplots(1, 1, gridspec_kw=fixed_margins(9, 4.5, right=2.9, top=0.3))
    values, speeds, engaged = (np.asarray(column) for column in zip(*points))
    engaged = engaged.astype(bool)
    axes.plot(values[engaged], speeds[engaged], "o", mfc="none", color="C2", label="engaged")
    axes.plot(values[~engaged], speeds[~engaged], "x", color="C3", label="not engaged")
    for (label, curve), style in zip(criteria.items(), ("-", "--", ":")):
        axes.plot(*zip(*curve), style, color="0.3", label=plain_text(label))
    for index, (value, low, high) in enumerate(thresholds):
        label = "minimum engagement speed (bracket)" if index == 0 else None
        axes.plot([value, value], [low, high], "-", color="C0", lw=4, alpha=0.5, label=label)
    axes.set_xlabel(plain_text(factor_label))
    axes.set_ylabel("speed difference [rpm]")
    axes.grid(alpha=0.3)
    axes.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    if path is not None:
        save_figure(figure, path, DPI)
    return figure
