"""Figures of the self-energizing synchronizer: a run (seed 001 Figs. 11-17) and a pair with/without boost (18-19)."""

from __future__ import annotations

from ..units import RPM_PER_RAD_S
from .files import save_figure
from .run_figures import DPI, decimated_line, fixed_margins, new_figure, plain_text, shade_phases

__all__ = ["plot_self_energizing", "plot_boost_comparison", "STAGE_NUMBERS"]

#: the seed's stage numbers (its Fig. 3 a-h), written above the shaded stages
STAGE_NUMBERS = {
    "first_free_flight": "1",
    "pre_synchronization": "2",
    "boost_build_up": "3",
    "synchronization": "4",
    "disengaged": "5",
    "second_free_flight": "6",
    "double_bump": "7",
    "engagement": "8",
}


def _stages(axes, result, label: bool):
    shade_phases(axes, result.phases)
    if not label:
        return
    for interval in result.phases:
        axes.text(
            0.5 * (interval.start + interval.end) * 1e3,
            1.01,
            STAGE_NUMBERS.get(interval.name, interval.name),
            ha="center",
            va="bottom",
            fontsize=7,
            transform=axes.get_xaxis_transform(),
        )


def plot_self_energizing(result, path=None):
    """Sleeve travel, forces, relative speed, cone and index torque, tooth contact force against time.

    Seed 001 Figs. 11 (sleeve travel), 12, 15, 16 (shift, boost and blocking
    forces), 13 (relative speed), 14 (cone and index torque) and 17 (sleeve-gear
    tooth forces); stages numbered as the seed's Fig. 3 (1 first free flight ...
    8 engagement).
    """
    t_ms = result.time * 1e3
    s = result.series
    figure = new_figure(figsize=(9, 12))
    axes = figure.subplots(5, 1, sharex=True, gridspec_kw=fixed_margins(9, 12, top=1.1))
    decimated_line(axes[0], t_ms, s["x_s"] * 1e3, label="sleeve")
    decimated_line(axes[0], t_ms, s["x_r"] * 1e3, label="ring package", ls="--")
    axes[0].set_ylabel("displacement [mm]")
    decimated_line(axes[1], t_ms, s["shift_force"], label="shift force")
    decimated_line(axes[1], t_ms, s["boost_force"], label="boost force (claw plate)")
    decimated_line(axes[1], t_ms, s["blocking_force"], label="blocking-teeth force", ls="--")
    axes[1].set_ylabel("force [N]")
    decimated_line(axes[2], t_ms, s["gear_relative_speed"] * RPM_PER_RAD_S, label="clutch gear (relative)")
    axes[2].set_ylabel("speed [rpm]")
    decimated_line(axes[3], t_ms, s["outer_cone_torque"], label="cone torque on the outer ring")
    decimated_line(axes[3], t_ms, s["index_torque"], label="index torque", ls=":")
    axes[3].set_ylabel("torque [N m]")
    decimated_line(axes[4], t_ms, s["tooth_contact_force"], label="sleeve-gear teeth (all)")
    axes[4].set_ylabel("contact force [N]")
    axes[4].set_xlabel("time [ms]")
    for i, ax in enumerate(axes):
        _stages(ax, result, label=(i == 0))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    boost = "with" if result.metrics.get("boost", True) else "without"
    figure.suptitle(
        f"{plain_text(result.name)} ({boost} self-energizing, {result.integrator}): synchronized at "
        f"{result.metrics['synchronization_time'] * 1e3:.1f} ms, engaged at {result.metrics['shift_time'] * 1e3:.1f} ms"
        "\nstages: 1 free flight, 2 pre-synchronization, 3 boost built up, 4 synchronization,"
        "\n5 disengaged, 6 second free flight, 7 double bump, 8 engagement",
        fontsize=9,
    )
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def plot_boost_comparison(with_boost, without_boost, path=None):
    """Sleeve travel and shift force of a pair (seed 001 Figs. 18-19), the synchronization integrals shaded."""
    figure = new_figure(figsize=(9, 6.5))
    axes = figure.subplots(2, 1, sharex=True, gridspec_kw=fixed_margins(9, 6.5, top=0.5))
    for result, colour, label in ((with_boost, "C0", "with self-energizing"), (without_boost, "C3", "without")):
        t_ms = result.time * 1e3
        decimated_line(axes[0], t_ms, result.series["x_s"] * 1e3, color=colour, label=label)
        decimated_line(axes[1], t_ms, result.series["shift_force"], color=colour, label=label)
        sync = next(p for p in result.phases if p.name == "synchronization")
        inside = (result.time >= sync.start) & (result.time <= sync.end)
        integral = result.metrics["time_synchronization_integral"]
        axes[1].fill_between(
            t_ms[inside], result.series["shift_force"][inside], color=colour, alpha=0.2,
            label=f"time synchronization integral {integral:.0f} N s",
        )  # fmt: skip
    axes[0].set_ylabel("sleeve displacement [mm]")
    axes[1].set_ylabel("shift force [N]")
    axes[1].set_xlabel("time [ms]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    if path is not None:
        save_figure(figure, path, DPI)
    return figure
