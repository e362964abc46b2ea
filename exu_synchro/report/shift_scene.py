"""One frame of the shift animation: a schematic of cam, pin, fork, sleeve, ring and dog teeth, and the traces.

The schematic is drawn in the axial coordinate of the run (mm from neutral,
positive towards the target gear) from the recorded series alone:

- the unrolled cam: the groove centre ``groove_lift`` over ``cam_angle``
  slides past the pin as the cam turns (arc length at the cam radius);
- the side view: the groove cut, the pin (its node displacements
  ``pin_w_<k>`` relative to the fork end, scaled and labelled), the beam/fork
  spring from the pin root to the sleeve collar (its length changes by
  ``pin root - sleeve_position``), the sleeve, the ring (highlighted while the
  cone slips, phase II) and the gear;
- the developed dog teeth at the impact radius: the gear teeth move past the
  sleeve teeth by the integral of ``gear_relative_speed``, so that the offset
  of the sleeve tip from the nearest gear tip at the entry of phase III is the
  model's (``geometry.tooth_offset_at_meshing``).

The sizes come from the ``geometry`` block of ``summary.json``
(:data:`GEOMETRY_KEYS`, SI). Where the block or a column is missing, the
quantity is derived from the history where it can be (ring contact: the sleeve
position at the end of phase I; the tooth tip plane: at the first strike) and
otherwise drawn to schematic proportions of the stroke, and the frame says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..cases.base import CaseError
from ..units import RPM_PER_RAD_S
from .run_figures import plain_text

__all__ = ["ShiftGeometry", "ShiftScene", "GEOMETRY_KEYS", "PHASE_LABELS"]

MM = 1e3
#: summary.json ``geometry`` keys the schematic reads (SI: m, rad)
GEOMETRY_KEYS = (
    "cam_radius",
    "pin_radius",
    "pin_backlash",
    "pin_free_length",
    "pin_engaged_length",
    "tooth_pitch",
    "tooth_backlash",
    "tip_angle",
    "impact_radius",
    "tooth_offset_at_meshing",
)
#: what a reader is told the gearshift phase is doing
PHASE_LABELS = {
    "I": "phase I: free travel to the ring",
    "II": "phase II: synchronizing, the sleeve held on the ring while the cone slips",
    "III": "phase III: the dog teeth mesh",
}
PHASE_COLOURS = {"I": "#e8f0fa", "II": "#fbeee0", "III": "#e6f4e6"}
STEEL, BRASS, SLEEVE, GEAR = "#8c96a0", "#d9a441", "#5b7fb3", "#6f9e6f"


def _cumulative_integral(values, t) -> np.ndarray:
    """Trapezoidal running integral from the first sample (0 there)."""
    steps = 0.5 * (values[1:] + values[:-1]) * np.diff(t)
    return np.concatenate([[0.0], np.cumsum(steps)])


def _corner_note(axes, text: str, fontsize: int = 7, color: str = "#303030"):
    """A note right-aligned above the top right corner of a panel (the text artist, to update it)."""
    return axes.text(1.0, 1.02, text, fontsize=fontsize, ha="right", va="bottom", transform=axes.transAxes, color=color)


def _nice_scale(wanted: float) -> float:
    """The 1-2-5 number nearest below ``wanted`` (a drawing magnification)."""
    if not wanted > 1.0:
        return 1.0
    decade = 10.0 ** math.floor(math.log10(wanted))
    return max(step * decade for step in (1.0, 2.0, 5.0) if step * decade <= wanted)


def _first_tooth_contact(summary) -> tuple[float, str] | None:
    """Time [s] and flank of the first dog-teeth contact: a strike or the start of a flank slide (None: none)."""
    contacts = [(impact["time"], impact["flank"]) for impact in summary.get("impacts") or []]
    contacts += [
        (phase["start_ms"] / MM, phase["name"].rpartition("_")[2])
        for phase in summary.get("engine_phases") or []
        if phase["name"].startswith("III_slide_")
    ]
    return min(contacts, default=None)


@dataclass(frozen=True)
class ShiftGeometry:
    """Sizes of the schematic [m, rad] and the tooth offset over the run.

    The :data:`GEOMETRY_KEYS` come from the summary's ``geometry`` block or,
    missing there, are drawn to proportions of the stroke (named in
    ``schematic``). Derived from the history: ``ring_contact_position`` (the
    sleeve at the end of phase I), ``tooth_offset`` (circumferential offset of
    the sleeve tip above the nearest gear tip, from ``tooth_offset_at_meshing``
    on the entry of phase III and the integral of ``gear_relative_speed``) and
    ``tip_plane_position`` (where the first tooth contact starts with no
    penetration of the struck flank). Without ``tooth_offset_at_meshing`` the
    tips are drawn to meet at the first contact, and without a contact the
    tip plane is the sleeve's position on the entry of phase III (both named
    in ``schematic``).
    """

    cam_radius: float
    pin_radius: float
    pin_backlash: float
    pin_free_length: float
    pin_engaged_length: float
    tooth_pitch: float
    tooth_backlash: float
    tip_angle: float
    impact_radius: float
    tooth_offset_at_meshing: float
    ring_contact_position: float
    tip_plane_position: float
    tooth_offset: np.ndarray
    schematic: tuple

    @classmethod
    def of_run(cls, record) -> ShiftGeometry:
        summary, series, t = record.summary, record.series, record.time
        stroke = float(np.max(np.abs(series["groove_lift"]))) or 1e-3
        proportions = {
            "cam_radius": 4.0 * stroke,
            "pin_radius": 0.5 * stroke,
            "pin_backlash": 0.0,
            "pin_free_length": 0.35 * stroke,
            "pin_engaged_length": stroke,
            "tooth_pitch": stroke,
            "tooth_backlash": 0.2 * stroke,
            "tip_angle": math.radians(90.0),
            "impact_radius": 4.5 * stroke,
            "tooth_offset_at_meshing": 0.0,
        }
        given = {key: float(value) for key, value in (summary.get("geometry") or {}).items() if key in GEOMETRY_KEYS}
        sizes = {**proportions, **given}
        schematic = [key for key in GEOMETRY_KEYS if key not in given]
        sleeve = series["sleeve_position"]
        phase_start = {p["name"]: p["start"] for p in reversed(summary["phases"])}
        phase_end = {p["name"]: p["end"] for p in summary["phases"]}
        meshing = phase_start.get("III", float(t[-1]))
        angle = _cumulative_integral(series["gear_relative_speed"], t)
        travel = -sizes["impact_radius"] * (angle - np.interp(meshing, t, angle))  # sleeve tip along the gear
        pitch = sizes["tooth_pitch"]
        contact = _first_tooth_contact(summary)
        if contact is None:
            tip_plane = float(np.interp(meshing, t, sleeve))
            schematic.append("tip_plane_position")
        elif "tooth_offset_at_meshing" in given:  # the contact starts with no penetration of the struck flank
            time, flank = contact
            offset = (sizes["tooth_offset_at_meshing"] + float(np.interp(time, t, travel))) % pitch
            gap = offset if flank == "right" else pitch - offset
            tip_plane = float(np.interp(time, t, sleeve)) - gap / math.tan(0.5 * sizes["tip_angle"])
        else:  # the offset is not known: the tips drawn to meet at the first contact
            time, _ = contact
            sizes["tooth_offset_at_meshing"] = -float(np.interp(time, t, travel))
            tip_plane = float(np.interp(time, t, sleeve))
            schematic.append("tip_plane_position")
        unwrapped = sizes["tooth_offset_at_meshing"] + travel
        return cls(
            **sizes,
            ring_contact_position=float(np.interp(phase_end.get("I", meshing), t, sleeve)),
            tip_plane_position=tip_plane,
            tooth_offset=unwrapped,
            schematic=tuple(schematic),
        )


class _Pin:
    """The pin's node displacements over the run: recorded (``pin_w_<k>``) or the pin taken as rigid."""

    def __init__(self, record, geometry: ShiftGeometry):
        series = record.series
        columns = sorted((name for name in series if name.startswith("pin_w_")), key=lambda n: int(n[6:]))
        engaged = len(record.summary.get("pin_node_positions") or ())
        self.recorded = bool(columns) and 0 < engaged <= len(columns)
        if self.recorded:
            self.w = np.column_stack([series[name] for name in columns])
            free = len(columns) - engaged
            shank = [-geometry.pin_free_length * (free - j) / free for j in range(free)]
            self.stations = np.array(shank + list(record.summary["pin_node_positions"]))
            self.entrance = free
        else:  # the first engaged node's position, the pin drawn straight
            position = _cumulative_integral(series["pin_speed"], record.time)
            self.w = np.column_stack([position, position])
            self.stations = np.array([-geometry.pin_free_length, geometry.pin_engaged_length])
            self.entrance = 1
        in_groove = self.w[:, self.entrance]
        deflection = np.max(np.abs(self.w - in_groove[:, None]))
        self.scale = _nice_scale(0.8 * geometry.pin_radius / deflection) if deflection > 0 else 1.0
        #: the fork end as drawn: the groove entrance plus its magnified lag [m]
        self.drawn_root = in_groove + self.scale * (self.w[:, 0] - in_groove)

    def at(self, t, time) -> np.ndarray:
        """Node displacements [m] at the simulated time ``t`` (``time``: the samples)."""
        return np.array([np.interp(t, time, self.w[:, k]) for k in range(self.w.shape[1])])


class ShiftScene:
    """The figure of the animation; :meth:`frame` draws it at a simulated time and returns the pixels.

    Parameters
    ----------
    record : RunRecord
        A gearshift run (``summary["kind"] == "gearshift"``).
    size : (int, int)
        Frame width and height [px].
    """

    def __init__(self, record, size: tuple[int, int]):
        if record.summary.get("kind") != "gearshift":
            raise CaseError(
                str(record.source / "summary.json"),
                [
                    (
                        "kind",
                        f"the animation draws a cam-actuated gear shift; this run is {record.summary.get('kind')!r}",
                    )
                ],
            )
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        self.record, self.time, self.s = record, record.time, record.series
        self.geometry = ShiftGeometry.of_run(record)
        self.pin = _Pin(record, self.geometry)
        self.size = size
        self.figure = Figure(figsize=(size[0] / 100, size[1] / 100), dpi=100)
        self.canvas = FigureCanvasAgg(self.figure)
        self._animated = []
        self._lay_out()
        for caption in (self.phase_text, self.strike_text):
            caption.set_animated(True)  # drawn onto the background when they change, not on every frame
        self.canvas.draw()
        self._static = self.canvas.copy_from_bbox(self.figure.bbox)
        self._captions = None
        self._background = None

    # -- layout ----------------------------------------------------------------
    def _animate(self, artist):
        artist.set_animated(True)
        self._animated.append(artist)
        return artist

    def _lay_out(self):
        g, s = self.geometry, self.s
        stroke = float(np.max(s["groove_lift"]))
        stretch = self.pin.drawn_root - s["sleeve_position"]
        #: drawn offsets [m]: the collar behind the sleeve tip, the pin behind the collar by the spring's free length
        self.collar = -0.5 * stroke
        self.spring_free = 1.3 * max(float(np.max(stretch)), 0.0) + 0.25 * stroke
        self.pin_origin = self.collar - self.spring_free
        x_low = self.pin_origin - 2.5 * g.pin_radius
        x_high = g.tip_plane_position + 1.2 * stroke
        self._x_limits = (x_low * MM, x_high * MM)
        figure = self.figure
        summary = self.record.summary
        figure.text(
            0.012,
            0.962,
            plain_text(
                f"{summary.get('case', '')}: shift {summary.get('shift', '')}, "
                f"{summary.get('profile', '')} groove ({summary.get('integrator', '')})"
            ),
            fontsize=12,
            weight="bold",
            va="center",
        )
        self.phase_text = figure.text(0.012, 0.915, "", fontsize=11, va="center")
        self.time_text = self._animate(figure.text(0.56, 0.962, "", fontsize=12, weight="bold", va="center"))
        left, width = 0.045, 0.5
        self.cam_axes = figure.add_axes((left, 0.615, width, 0.255))
        self.side_axes = figure.add_axes((left, 0.335, width, 0.24))
        self.teeth_axes = figure.add_axes((left, 0.095, width, 0.2))
        for axes, title in (
            (self.cam_axes, "unrolled cam: the groove slides past the pin"),
            (self.side_axes, "side view: pin, fork spring, sleeve, ring, gear"),
            (self.teeth_axes, "dog teeth, developed at the impact radius"),
        ):
            axes.set_title(title, fontsize=9, loc="left", pad=3)
            axes.set_xlim(*self._x_limits)
            axes.tick_params(labelsize=7, labelbottom=axes is self.teeth_axes)
        self.side_axes.set_yticks([])  # its radial levels are not to scale
        self.teeth_axes.set_xlabel("axial position from neutral [mm]", fontsize=8)
        self._lay_out_cam()
        self._lay_out_side()
        self._lay_out_teeth()
        self._lay_out_traces()
        if g.schematic:
            figure.text(
                0.012,
                0.012,
                "drawn to schematic proportions (not in summary.json): " + ", ".join(g.schematic),
                fontsize=7,
                color="#805000",
            )

    def _lay_out_cam(self):
        from matplotlib.patches import Circle

        g, s, axes = self.geometry, self.s, self.cam_axes
        order = np.argsort(s["cam_angle"], kind="stable")
        theta, lift = s["cam_angle"][order], s["groove_lift"][order]
        box = axes.get_position()
        ratio = (box.height * self.size[1]) / (box.width * self.size[0])
        half_arc = 0.5 * (self._x_limits[1] - self._x_limits[0]) * ratio  # [mm]: circles stay round
        axes.set_ylim(-half_arc, half_arc)
        before = np.linspace(theta[0] - half_arc / MM / g.cam_radius, theta[0], 20, endpoint=False)
        self._groove_theta = np.concatenate([before, theta])
        self._groove_x = np.concatenate([np.full(before.size, lift[0]), lift]) + self.pin_origin
        self._groove_half = g.pin_radius + 0.5 * g.pin_backlash
        axes.set_facecolor("#b8c0c8")
        self.groove = self._animate(axes.fill_betweenx([0.0], [0.0], [0.0], color="#3a3a3a", lw=0))
        self.groove_centre = self._animate(axes.plot([], [], color="white", lw=0.8, ls="--")[0])
        self.pin_section = self._animate(axes.add_patch(Circle((0, 0), g.pin_radius * MM, fc=STEEL, ec="k")))
        axes.set_ylabel("cam arc [mm]", fontsize=8)
        _corner_note(axes, "groove drawn as far as the run turned the cam")

    def _lay_out_side(self):
        from matplotlib.patches import Polygon, Rectangle

        g, axes = self.geometry, self.side_axes
        stroke = float(np.max(self.s["groove_lift"]))
        # radial levels [m], not to scale with the axial ones: the cam surface at 0, the pin root below it
        self._groove_bottom = 1.05 * g.pin_engaged_length
        self._cam_top = self._groove_bottom + 0.3 * g.pin_engaged_length
        self._pin_root_y = -g.pin_free_length
        self._sleeve_top = self._pin_root_y - 0.4 * stroke
        self._sleeve_height = 0.8 * stroke
        self._sleeve_length = 1.6 * stroke
        low = self._sleeve_top - 1.9 * self._sleeve_height
        axes.set_ylim(low * MM, self._cam_top * MM)
        self.cam_cut = self._animate(axes.add_patch(Polygon(np.zeros((8, 2)), closed=True, fc="#b8c0c8", ec="k")))
        self.pin_body = self._animate(axes.add_patch(Polygon(np.zeros((4, 2)), closed=True, fc=STEEL, ec="k")))
        self.spring = self._animate(axes.plot([], [], color="k", lw=1.2)[0])
        self.fork = self._animate(axes.plot([], [], color="k", lw=3, solid_capstyle="butt")[0])
        ring_x, gear_x = g.ring_contact_position * MM, g.tip_plane_position * MM
        band_low, band_high = (self._sleeve_top - self._sleeve_height) * MM, self._sleeve_top * MM
        right = self._x_limits[1]
        axes.add_patch(
            Rectangle((gear_x, band_low), right - gear_x, band_high - band_low, fc="#cfe5cf", ec=GEAR, hatch="||")
        )
        axes.text(right - 0.3, band_high + 0.2, "gear dog teeth", fontsize=7, ha="right", va="bottom")
        self.sleeve = self._animate(axes.add_patch(Rectangle((0, 0), 1, 1, fc=SLEEVE, ec="k", alpha=0.9)))
        axes.add_patch(Rectangle((gear_x, low * MM), right - gear_x, band_low - low * MM, fc=GEAR, ec="k"))
        axes.text(right - 0.3, low * MM + 0.3, "gear", fontsize=7, color="white", ha="right")
        ring_height = 0.6 * (band_low - low * MM)
        self.ring = self._animate(
            axes.add_patch(
                Rectangle((ring_x, band_low - ring_height), max(gear_x - ring_x, 0.3), ring_height, fc=BRASS, ec="k")
            )
        )
        axes.text(ring_x - 0.2, band_low - 0.5 * ring_height, "ring", fontsize=7, ha="right", va="center")
        pin = self.pin
        largest = np.max(np.abs(pin.w[:, 0] - pin.w[:, pin.entrance]))
        _corner_note(
            axes,
            f"pin deflection drawn x{pin.scale:g} (up to {largest * 1e6:.1f} um)"
            if pin.recorded
            else "pin drawn rigid: timeseries.csv has no pin_w_<k> node columns",
        )

    def _lay_out_teeth(self):
        from matplotlib.collections import PolyCollection

        g, axes = self.geometry, self.teeth_axes
        axes.set_ylim(-1.25 * g.tooth_pitch * MM, 1.25 * g.tooth_pitch * MM)
        axes.set_ylabel("arc [mm]", fontsize=8)
        width = g.tooth_pitch - g.tooth_backlash
        self._tooth_half = 0.25 * width  # sleeve and gear teeth share the widened width of the contact model
        self._roof = self._tooth_half / math.tan(0.5 * g.tip_angle)
        axes.set_facecolor("#f4f4f4")
        self.gear_teeth = self._animate(axes.add_collection(PolyCollection([], facecolor=GEAR, edgecolor="k")))
        self.sleeve_teeth = self._animate(axes.add_collection(PolyCollection([], facecolor=SLEEVE, edgecolor="k")))
        self.strike_text = _corner_note(axes, "", fontsize=8, color="#a00000")

    def _lay_out_traces(self):
        s, t_ms = self.s, self.time * MM
        left, width = 0.63, 0.355
        traces = (
            ("force [N]", (("fork_force", "shift (fork) force", 1.0), ("pin_contact_force", "pin contact", 1.0))),
            ("slip speed [rpm]", (("gear_relative_speed", "gear - sleeve", RPM_PER_RAD_S),)),
            ("position [mm]", (("groove_lift", "groove", MM), ("sleeve_position", "sleeve", MM))),
        )
        self.cursors, self.markers = [], []
        for row, (label, lines) in enumerate(traces):
            axes = self.figure.add_axes((left, 0.66 - row * 0.29, width, 0.23))
            for phase in self.record.summary["phases"]:
                axes.axvspan(
                    phase["start"] * MM, phase["end"] * MM, color=PHASE_COLOURS.get(phase["name"], "#eee"), lw=0
                )
            for name, legend, factor in lines:
                line = axes.plot(t_ms, s[name] * factor, lw=1.0, label=legend)[0]
                self.markers.append(
                    (name, factor, self._animate(axes.plot([], [], "o", ms=4, color=line.get_color())[0]))
                )
            axes.set_xlim(t_ms[0], t_ms[-1])
            axes.set_ylabel(label, fontsize=8)
            axes.tick_params(labelsize=7)
            axes.legend(fontsize=7, loc="upper left", frameon=False)
            self.cursors.append(self._animate(axes.axvline(t_ms[0], color="#c00000", lw=1.0)))
            if row == len(traces) - 1:
                axes.set_xlabel("time [ms]", fontsize=8)

    # -- a frame ---------------------------------------------------------------
    def _value(self, name: str, t: float) -> float:
        return float(np.interp(t, self.time, self.s[name]))

    def _tooth_offset(self, t: float) -> float:
        """Offset of the sleeve tip above the nearest gear tip below it [m] (interpolated before the modulo)."""
        return float(np.interp(t, self.time, self.geometry.tooth_offset)) % self.geometry.tooth_pitch

    def frame(self, t: float) -> np.ndarray:
        """Draw the mechanism and the cursors at simulated time ``t`` [s].

        Returns
        -------
        (H, W, 4) uint8 array
            The RGBA pixels: a view of the canvas, overwritten by the next frame.
        """
        self._set_captions(t)
        self._update(t)
        self.canvas.restore_region(self._background)
        for artist in self._animated:
            self.figure.draw_artist(artist)
        return np.asarray(self.canvas.buffer_rgba())

    def _set_captions(self, t: float):
        """The phase and strike captions; they change a few times a run, so they are drawn into the background."""
        phase, engine_phase = self._phase(t)
        detail = "" if engine_phase == phase else f" ({engine_phase.replace('_', ' ')})"
        strikes = [impact for impact in self.record.summary.get("impacts") or [] if impact["time"] <= t]
        captions = (
            PHASE_LABELS.get(phase, phase) + detail,
            f"dog-teeth strikes {len(strikes)}: last {strikes[-1]['relative_speed']:.2f} m/s at "
            f"{strikes[-1]['time'] * MM:.1f} ms"
            if strikes
            else "",
        )
        if captions != self._captions:
            self._captions = captions
            self.phase_text.set_text(captions[0])
            self.strike_text.set_text(captions[1])
            self.canvas.restore_region(self._static)
            self.figure.draw_artist(self.phase_text)
            self.figure.draw_artist(self.strike_text)
            self._background = self.canvas.copy_from_bbox(self.figure.bbox)

    def _phase(self, t: float) -> tuple[str, str]:
        index = max(int(np.searchsorted(self.time, t, side="right")) - 1, 0)
        return str(self.s["phase"][index]), str(self.s["engine_phase"][index])

    def _update(self, t: float):
        phase, _ = self._phase(t)
        self.time_text.set_text(f"t = {t * MM:7.2f} ms")
        self._update_cam(t)
        self._update_side(t, phase)
        self._update_teeth(t)
        for cursor in self.cursors:
            cursor.set_xdata([t * MM, t * MM])
        for name, factor, marker in self.markers:
            marker.set_data([t * MM], [self._value(name, t) * factor])

    def _update_cam(self, t: float):
        g = self.geometry
        theta = self._value("cam_angle", t)
        y = (self._groove_theta - theta) * g.cam_radius * MM
        x = self._groove_x * MM
        half = self._groove_half * MM
        self.groove.set_verts(
            [np.column_stack([np.concatenate([x - half, (x + half)[::-1]]), np.concatenate([y, y[::-1]])])]
        )
        self.groove_centre.set_data(x, y)
        w = self.pin.at(t, self.time)
        self.pin_section.set_center(((self.pin_origin + w[self.pin.entrance]) * MM, 0.0))

    def _update_side(self, t: float, phase: str):
        g, pin = self.geometry, self.pin
        groove_x = self.pin_origin + self._value("groove_lift", t)
        half = self._groove_half
        x0, x1 = (value / MM for value in self._x_limits)
        top, bottom = self._cam_top, self._groove_bottom
        cam = [
            (x0, top),
            (x1, top),
            (x1, 0.0),
            (groove_x + half, 0.0),
            (groove_x + half, bottom),
            (groove_x - half, bottom),
            (groove_x - half, 0.0),
            (x0, 0.0),
        ]
        self.cam_cut.set_xy(np.array(cam) * MM)
        w = pin.at(t, self.time)
        anchor = w[pin.entrance]  # the part in the groove drawn where it is, the shank's lag magnified
        centre = self.pin_origin + anchor + pin.scale * (w - anchor)
        outline = np.concatenate(
            [
                np.column_stack([centre - g.pin_radius, pin.stations]),
                np.column_stack([centre + g.pin_radius, pin.stations])[::-1],
            ]
        )
        self.pin_body.set_xy(outline * MM)
        sleeve = self._value("sleeve_position", t)
        collar = sleeve + self.collar
        self._draw_spring(centre[0], collar, self._pin_root_y)
        self.fork.set_data([collar * MM, collar * MM], [self._pin_root_y * MM, self._sleeve_top * MM])
        self.sleeve.set_bounds(
            (sleeve - self._sleeve_length) * MM,
            (self._sleeve_top - self._sleeve_height) * MM,
            self._sleeve_length * MM,
            self._sleeve_height * MM,
        )
        self.ring.set_facecolor("#e0602a" if phase == "II" else BRASS)

    def _draw_spring(self, start: float, end: float, y: float, coils: int = 6):
        amplitude = 0.04 * (self._cam_top - self._sleeve_top)
        x = np.linspace(start, end, 2 * coils + 3)
        offsets = np.zeros(x.size)
        offsets[1:-1:2], offsets[2:-1:2] = amplitude, -amplitude
        offsets[1] = offsets[-2] = 0.0
        self.spring.set_data(x * MM, (y + offsets) * MM)

    def _update_teeth(self, t: float):
        g = self.geometry
        sleeve = self._value("sleeve_position", t)
        half, roof = self._tooth_half, self._roof
        depth = 3.0 * roof + 0.5 * g.tooth_pitch
        sleeve_teeth = [
            [
                (sleeve - depth, k * g.tooth_pitch + half),
                (sleeve - roof, k * g.tooth_pitch + half),
                (sleeve, k * g.tooth_pitch),
                (sleeve - roof, k * g.tooth_pitch - half),
                (sleeve - depth, k * g.tooth_pitch - half),
            ]
            for k in range(-2, 3)
        ]
        offset = self._tooth_offset(t)
        tip = g.tip_plane_position
        gear_teeth = [
            [
                (tip + depth, k * g.tooth_pitch - offset + half),
                (tip + roof, k * g.tooth_pitch - offset + half),
                (tip, k * g.tooth_pitch - offset),
                (tip + roof, k * g.tooth_pitch - offset - half),
                (tip + depth, k * g.tooth_pitch - offset - half),
            ]
            for k in range(-2, 4)
        ]
        self.sleeve_teeth.set_verts([np.array(tooth) * MM for tooth in sleeve_teeth])
        self.gear_teeth.set_verts([np.array(tooth) * MM for tooth in gear_teeth])
