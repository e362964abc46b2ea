"""Design-review figures: slip speed, the whole fork force, the meshing zoom, cam s-v-a-j, the schematic.

Like every figure of this layer they are ``Figure`` objects on their own Agg
canvas (:func:`~exu_synchro.report.run_figures.new_figure`), saved when a path
is given and returned.
"""

from __future__ import annotations

import numpy as np

from cam_fem.motion_laws import by_name, time_derivatives

from ..units import RPM_PER_RAD_S
from .engineering import slip_speed
from .files import save_figure
from .run_figures import DPI, decimate, fixed_margins, new_figure, plain_text

__all__ = ["slip_force_meshing", "cam_kinematics", "mechanism_schematic"]


def saved(figure, path):
    if path is not None:
        save_figure(figure, path, DPI)
    return figure


def slip_force_meshing(results, labels: dict[str, str], colours: dict[str, str], path=None):
    """Slip speed and fork (shift) force over the whole shift, and a zoom on the meshing of every case."""
    figure = new_figure(figsize=(11, 9.5))
    axes = figure.subplots(3, 1, gridspec_kw=fixed_margins(11, 9.5, top=0.45, hspace=0.35))
    slip_ax, force_ax, mesh_ax = axes
    force_key = "fork_force" if "fork_force" in results[0].series else "shift_force"
    starts, ends = [], []
    for result in results:
        t_ms = result.time * 1e3
        style = {"color": colours[result.name], "lw": 1.1, "label": plain_text(labels[result.name])}
        slip_ax.plot(*decimate(t_ms, slip_speed(result) * RPM_PER_RAD_S, 11 * DPI), **style)
        force_ax.plot(*decimate(t_ms, result.series[force_key], 11 * DPI), **style)
        meshing = [phase for phase in result.phases if phase.name in ("III", "4")]
        start = meshing[0].start if meshing else result.metrics["synchronization_time"]
        starts.append(start * 1e3)
        ends.append(result.phases[-1].end * 1e3)
        position = result.series["sleeve_position"] if "sleeve_position" in result.series else result.series["x_s"]
        mesh_ax.plot(t_ms, position * 1e3, **style)
        for impact in result.metrics.get("impacts", []):
            mesh_ax.axvline(impact["time"] * 1e3, color=colours[result.name], lw=0.5, ls=":")
    slip_ax.set_ylabel("slip speed, gear - sleeve [rpm]")
    slip_ax.set_title("Slip speed (the cone synchronizes it to zero) and shift force over the whole shift", fontsize=10)
    force_ax.set_ylabel(f"{'fork' if force_key == 'fork_force' else 'shift'} force on the sleeve [N]")
    low, high = min(starts) - 2.0, max(ends) + 2.0
    mesh_ax.set_xlim(low, high)
    inside = [
        result.series.get("sleeve_position", result.series.get("x_s"))[(result.time * 1e3 >= low)] * 1e3
        for result in results
    ]
    span = np.concatenate(inside)
    margin = 0.05 * (span.max() - span.min()) + 1e-3
    mesh_ax.set_ylim(span.min() - margin, span.max() + margin)
    mesh_ax.set_ylabel("sleeve displacement [mm]")
    mesh_ax.set_title("Meshing, zoomed (dotted: dog-teeth strikes)", fontsize=10)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.set_xlabel("time from the start of the shift [ms]")
    slip_ax.legend(fontsize=8, ncol=min(len(results), 5))
    return saved(figure, path)


def _law(case):
    cam = case.cam
    return by_name(cam.motion_law, cam.lift, cam.rise_angle, cam.law_coefficients)


def cam_kinematics(results, labels: dict[str, str], colours: dict[str, str], path=None):
    """The s-v-a-j diagrams of each case's groove law at its cam speed, over the rise angle."""
    figure = new_figure(figsize=(11, 8))
    axes = figure.subplots(2, 2, gridspec_kw=fixed_margins(11, 8, top=0.5, wspace=0.25, hspace=0.35)).ravel()
    names = ("lift s [mm]", "velocity v [m/s]", "acceleration a [m/s^2]", "jerk j [m/s^3]")
    scales = (1e3, 1.0, 1.0, 1.0)
    for result in results:
        law, speed = _law(result.case), result.case.cam_speed
        theta = np.linspace(0.0, law.rise_angle, 801)
        curves = time_derivatives(law, theta, speed)
        for ax, curve, scale in zip(axes, curves, scales):
            ax.plot(np.degrees(theta), curve * scale, color=colours[result.name], label=plain_text(labels[result.name]))
        jumps = law.velocity_jumps()
        if jumps:
            angle, jump = jumps[0]
            axes[2].annotate(
                f"{plain_text(labels[result.name])}: impulses at the rise ends (v step {abs(jump) * speed:.3g} m/s)",
                (np.degrees(angle), 0.0),
                xytext=(8, 12),
                textcoords="offset points",
                fontsize=7,
                color=colours[result.name],
            )
    for ax, name in zip(axes, names):
        ax.set_ylabel(name)
        ax.set_xlabel("cam angle in the rise [deg]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle(
        "Groove laws at each case's cam speed: s-v-a-j (regular parts; a velocity step is an impulse in a)",
        fontsize=10,
    )
    return saved(figure, path)


def mechanism_schematic(path=None):
    """A static drawing of the mechanism: cam groove (unrolled), pin, fork, sleeve, synchronizer ring, dog teeth."""
    figure = new_figure(figsize=(11, 4.6))
    ax = figure.add_axes((0.01, 0.02, 0.98, 0.9))
    ax.set_xlim(0, 22)
    ax.set_ylim(0, 9)
    ax.set_aspect("equal")
    ax.axis("off")
    # unrolled barrel cam with its groove: dwell, rise (the motion law), dwell
    ax.add_patch(_rectangle(0.5, 5.2, 7.5, 3.2, "#e8eef6"))
    u = np.linspace(0.0, 1.0, 200)
    x = 1.0 + 6.5 * u
    lift = 5.8 + 1.6 * np.clip((u - 0.2) / 0.6 - np.sin(2 * np.pi * np.clip((u - 0.2) / 0.6, 0, 1)) / (2 * np.pi), 0, 1)
    ax.plot(x, lift, color="#33557f", lw=9, solid_capstyle="round", alpha=0.35)
    ax.plot(x, lift, color="#33557f", lw=1)
    ax.text(4.2, 8.55, "barrel cam, unrolled: groove = dwell, rise h(theta), dwell", ha="center", fontsize=8)
    pin_x, pin_y = 4.25, float(np.interp(4.25, x, lift))
    ax.add_patch(_circle(pin_x, pin_y, 0.22, "#c0392b"))
    ax.text(pin_x + 0.35, pin_y + 0.35, "pin (flexible beam\non a Hertz foundation)", fontsize=7.5)
    # fork from the pin down to the sleeve
    ax.plot([pin_x, pin_x, 12.3], [pin_y, 4.2, 4.2], color="#555", lw=3)
    ax.plot([12.3, 12.3], [4.2, 3.3], color="#555", lw=3)
    ax.text(8.0, 4.4, "fork (axial spring k, damper c)", fontsize=7.5)
    # shaft, sleeve, ring, gear with dog teeth
    ax.plot([0.5, 21.5], [1.4, 1.4], color="#999", lw=6)
    ax.text(0.6, 0.6, "output shaft", fontsize=7.5)
    ax.add_patch(_rectangle(11.3, 1.7, 2.0, 1.6, "#f5c26b"))
    ax.text(12.3, 2.5, "sleeve", ha="center", va="center", fontsize=8)
    for k in range(3):
        ax.add_patch(_polygon([(13.3, 1.9 + 0.45 * k), (13.7, 2.1 + 0.45 * k), (13.3, 2.3 + 0.45 * k)], "#d39a32"))
    ax.add_patch(_polygon([(14.5, 1.7), (15.3, 1.7), (15.7, 3.2), (14.5, 3.2)], "#b5a642"))
    ax.text(15.05, 3.45, "ring (cone)", ha="center", fontsize=7.5)
    ax.add_patch(_rectangle(16.4, 1.7, 3.6, 4.0, "#c9d7c3"))
    ax.text(18.2, 4.9, "gear of the\ntarget ratio", ha="center", fontsize=8)
    for k in range(3):
        ax.add_patch(_polygon([(16.4, 1.9 + 0.45 * k), (16.0, 2.1 + 0.45 * k), (16.4, 2.3 + 0.45 * k)], "#7f9f74"))
    ax.text(14.85, 0.65, "dog teeth of sleeve and gear", ha="center", fontsize=7.5)
    ax.annotate("", xy=(14.0, 3.9), xytext=(11.6, 3.9), arrowprops={"arrowstyle": "->", "lw": 1.2})
    ax.text(12.8, 3.95, "+x", fontsize=8, va="bottom")
    ax.set_title(
        "The mechanism: the groove drives the pin, the fork pushes the sleeve onto the ring cone (synchronization), "
        "then the dog teeth mesh",
        fontsize=9,
    )
    return saved(figure, path)


def _rectangle(x, y, width, height, colour):
    from matplotlib.patches import Rectangle

    return Rectangle((x, y), width, height, facecolor=colour, edgecolor="0.3", lw=0.8)


def _circle(x, y, radius, colour):
    from matplotlib.patches import Circle

    return Circle((x, y), radius, facecolor=colour, edgecolor="0.2", lw=0.8)


def _polygon(points, colour):
    from matplotlib.patches import Polygon

    return Polygon(points, closed=True, facecolor=colour, edgecolor="0.3", lw=0.8)
