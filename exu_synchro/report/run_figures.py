"""Figures of a run: matplotlib ``Figure`` objects on their own Agg canvas, returned to the caller.

The figures never touch pyplot's state or the user's backend (no
``matplotlib.use``): :func:`new_figure` builds a ``Figure`` with an Agg canvas
of its own, so a notebook keeps its inline display and ``plt.show()`` its
window, and the returned figure shows itself in a notebook cell.

Saving is kept quick: a series is drawn decimated to its extrema per pixel
column (:func:`decimate`; the saved data are never touched), and the layout is
fixed margins, not matplotlib's constrained layout, which draws every text of
the figure once more to measure it.
"""

from __future__ import annotations

import numpy as np

from ..units import RPM_PER_RAD_S
from .files import save_figure

__all__ = [
    "new_figure",
    "plot_gearshift",
    "plot_synchronizer",
    "shade_phases",
    "plain_text",
    "decimate",
    "decimated_line",
    "fixed_margins",
]

DPI = 110


def new_figure(**options):
    """A matplotlib ``Figure`` (``options`` as for ``Figure``) on an Agg canvas of its own, unknown to pyplot."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    figure = Figure(**options)
    FigureCanvasAgg(figure)
    return figure


def plain_text(text) -> str:
    """User text (a case name) for a figure: shown as written, never as mathtext or a hidden legend entry.

    Every ``$`` is escaped (an even number of them would switch matplotlib to
    math mode, where ``a$^$b`` fails to parse), and a leading ``_``, which
    makes the legend skip an entry, is preceded by a space.
    """
    text = str(text).replace("$", r"\$")
    return f" {text}" if text.startswith("_") else text


def decimate(x, y, columns: int):
    """The points of a series to draw at ``columns`` pixel columns: the first and the last, each column's extrema.

    The range of ``x`` (ascending) is cut into ``columns`` equal bins and the
    smallest and the largest ``y`` of every bin are kept, in their order, so
    that every peak, dip and step stays where it is on the figure; a series
    with no more than two points per column is returned as it is.

    Parameters
    ----------
    x, y : (N,) array
    columns : int
        Width of the axes in pixels (an upper bound is fine).

    Returns
    -------
    x, y : (M,) arrays, M <= 2 columns + 2
    """
    x, y = np.asarray(x), np.asarray(y)
    if x.size <= 2 * columns + 2:
        return x, y
    edges = np.searchsorted(x, np.linspace(x[0], x[-1], columns + 1)[1:-1])
    starts = np.unique(np.concatenate(([0], edges)))
    starts = starts[starts < x.size]
    keep = [0, x.size - 1]
    for start, stop in zip(starts, np.append(starts[1:], x.size)):
        window = y[start:stop]
        keep += [start + int(np.argmin(window)), start + int(np.argmax(window))]
    keep = np.unique(keep)
    return x[keep], y[keep]


def decimated_line(axes, x, y, **style):
    """``axes.plot`` of a decimated series (:func:`decimate` at the width of ``axes`` in pixels)."""
    columns = int(axes.get_position().width * axes.figure.get_figwidth() * DPI) + 1
    return axes.plot(*decimate(x, y, columns), **style)


def fixed_margins(
    width: float,
    height: float,
    left: float = 0.8,
    right: float = 0.25,
    top: float = 0.8,
    wspace: float = 0.2,
    hspace: float = 0.4,
) -> dict[str, float]:
    """Grid parameters (``gridspec_kw``) of a ``width`` x ``height`` inch figure with fixed room for text.

    ``left``, ``right`` and ``top`` are inches (axis labels, a twin axis, a
    title and the phase names), the bottom keeps 0.6 inch for the time axis;
    ``wspace`` and ``hspace`` are fractions of an axes' size.
    """
    return {
        "left": left / width,
        "right": 1.0 - right / width,
        "bottom": 0.6 / height,
        "top": 1.0 - top / height,
        "wspace": wspace,
        "hspace": hspace,
    }


def shade_phases(axes, phases, label: bool = False):
    """Shade alternate phases on ``axes`` (time in ms) and optionally name them at the top."""
    for i, interval in enumerate(phases):
        if interval.duration <= 0.0:
            continue
        if i % 2 == 0:
            axes.axvspan(interval.start * 1e3, interval.end * 1e3, color="0.92", lw=0, zorder=0)
        if label:
            axes.text(
                0.5 * (interval.start + interval.end) * 1e3,
                1.01,
                interval.name,
                ha="center",
                va="bottom",
                fontsize=7,
                transform=axes.get_xaxis_transform(),
            )


def plot_gearshift(result, path=None):
    """Gear shift: pin speed with phases I-III, sleeve travel, pin contact force, node loads (seed 003 Figs. 9-12)."""
    t_ms = result.time * 1e3
    s = result.series
    m = result.metrics
    motor_driven = "motor_torque" in s
    if motor_driven:
        figure = new_figure(figsize=(12, 11))
        grid = figure.add_gridspec(3, 2, height_ratios=(1.0, 1.0, 0.8), **fixed_margins(12, 11, right=0.8))
        axes = np.array([[figure.add_subplot(grid[row, column]) for column in range(2)] for row in range(2)])
        _plot_cam_drive(figure.add_subplot(grid[2, :]), result)
    else:
        figure = new_figure(figsize=(12, 8))
        axes = figure.subplots(2, 2, gridspec_kw=fixed_margins(12, 8))
    speed, travel, force, loads = axes.ravel()
    decimated_line(speed, t_ms, s["pin_speed"], label="pin (groove entrance)")
    decimated_line(speed, t_ms, s["sleeve_speed"], label="sleeve", ls="--")
    speed.set_ylabel("axial speed [m/s]")
    decimated_line(travel, t_ms, s["sleeve_position"] * 1e3, label="sleeve")
    decimated_line(travel, t_ms, s["groove_lift"] * 1e3, label="groove lift h(theta)", ls=":")
    travel.set_ylabel("displacement [mm]")
    for impact in m["impacts"]:
        travel.axvline(impact["time"] * 1e3, color="tab:red", lw=0.6)
    sync = next(p for p in result.phases if p.name == "II")
    decimated_line(force, t_ms, s["pin_contact_force"], label="pin contact force")
    decimated_line(force, t_ms, s["fork_force"], label="fork force on the sleeve", ls="--")
    force.axvline(sync.start * 1e3, color="k", lw=0.6)
    force.set_ylabel("force [N]")
    force.set_title(f"whole shift; peak fork force {m['peak_shift_force']:.0f} N (inset: ring contact)", fontsize=9)
    window = (result.time >= sync.start - 5e-3) & (result.time <= sync.start + 10e-3)
    inset = force.inset_axes((0.05, 0.5, 0.38, 0.42))
    inset.plot(t_ms[window], s["pin_contact_force"][window], lw=0.8)
    inset.plot(t_ms[window], s["fork_force"][window], lw=0.8, ls="--")
    inset.axvline(sync.start * 1e3, color="k", lw=0.6)
    inset.tick_params(labelsize=6)
    inset.grid(alpha=0.3)
    node_loads = result.node_loads
    positions_mm = result.node_positions * 1e3
    for fraction in (0.25, 0.5, 0.75, 1.0):
        index = min(int(fraction * (result.time.size - 1)), result.time.size - 1)
        loads.plot(
            positions_mm,
            node_loads[index],
            marker="o",
            ms=3,
            label=f"t = {result.time[index] * 1e3:.0f} ms ({s['phase'][index]})",
        )
    loads.set_xlabel("position along the pin from the groove entrance [mm]")
    loads.set_ylabel("node load [N]")
    loads.set_title("load over the pin nodes", fontsize=9)
    for ax in (speed, travel, force):
        ax.set_xlabel("time [ms]")
    for ax in (speed, travel):
        shade_phases(ax, result.phases, label=True)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    figure.suptitle(
        f"{plain_text(result.name)}: {m['shift']} shift, {m['profile']} groove, {result.integrator} integrator; "
        f"synchronized at {m['synchronization_time'] * 1e3:.1f} ms, meshed at "
        f"{m['shift_time'] * 1e3:.1f} ms, {len(m['impacts'])} dog-teeth strikes",
        fontsize=10,
    )
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def _plot_cam_drive(axes, result):
    """Motor-driven cam: cam speed (left axis) and motor and groove load torques (right axis) vs time."""
    t_ms = result.time * 1e3
    s = result.series
    m = result.metrics
    decimated_line(axes, t_ms, s["cam_speed"] * RPM_PER_RAD_S, color="tab:blue", label="cam speed")
    axes.set_ylabel("cam speed [rpm]", color="tab:blue")
    axes.set_xlabel("time [ms]")
    torques = axes.twinx()
    decimated_line(torques, t_ms, s["motor_torque"], color="tab:red", ls="--", label="motor torque at the cam")
    decimated_line(
        torques, t_ms, s["cam_load_torque"], color="tab:green", ls=":", label="groove load torque h'(theta) F"
    )
    torques.set_ylabel("torque at the cam [N m]")
    shade_phases(axes, result.phases, label=True)
    axes.grid(alpha=0.3)
    lines = axes.get_lines() + torques.get_lines()
    axes.legend(lines, [line.get_label() for line in lines], fontsize=8, loc="center right")
    axes.set_title(
        f"motor-driven cam: {m['cam_speed_at_ring_contact'] * RPM_PER_RAD_S:.0f} rpm at ring contact, "
        f"lowest {m['cam_speed_min_in_synchronization'] * RPM_PER_RAD_S:.0f} rpm during synchronization "
        f"(drop {m['cam_speed_drop_in_synchronization'] * RPM_PER_RAD_S:.0f} rpm)",
        fontsize=9,
        pad=14,
    )


def plot_synchronizer(result, path=None):
    """Performance diagram (like seed 000 Fig. 29): speeds, forces, displacements, torques vs time."""
    t_ms = result.time * 1e3
    s = result.series
    figure = new_figure(figsize=(9, 10))
    axes = figure.subplots(4, 1, sharex=True, gridspec_kw=fixed_margins(9, 10))
    decimated_line(axes[0], t_ms, s["omega_s"] * RPM_PER_RAD_S, label="sleeve")
    decimated_line(axes[0], t_ms, s["omega_r"] * RPM_PER_RAD_S, label="ring", ls="--")
    decimated_line(axes[0], t_ms, s["omega_g"] * RPM_PER_RAD_S, label="gear")
    axes[0].set_ylabel("speed [rpm]")
    decimated_line(axes[1], t_ms, s["shift_force"], label="shift force")
    decimated_line(axes[1], t_ms, s["cone_normal_force"], label="cone normal force (multiplier)", ls="--")
    axes[1].set_ylabel("force [N]")
    decimated_line(axes[2], t_ms, s["x_s"] * 1e3, label="sleeve x_s")
    decimated_line(axes[2], t_ms, s["x_r"] * 1e3, label="ring x_r")
    axes[2].set_ylabel("displacement [mm]")
    decimated_line(axes[3], t_ms, s["cone_torque"], label="cone torque on ring")
    decimated_line(axes[3], t_ms, s["index_torque"], label="index torque (blocker capacity)", ls=":")
    axes[3].set_ylabel("torque [N m]")
    axes[3].set_xlabel("time [ms]")
    for i, ax in enumerate(axes):
        shade_phases(ax, result.phases, label=(i == 0))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    figure.suptitle(
        f"{plain_text(result.name)}: problem {result.metrics.get('control_problem', '')}, "
        f"{result.integrator} integrator, synchronized at "
        f"{result.metrics['synchronization_time'] * 1e3:.1f} ms, engaged at "
        f"{result.metrics['shift_time'] * 1e3:.1f} ms",
        fontsize=10,
    )
    if path is not None:
        save_figure(figure, path, DPI)
    return figure
