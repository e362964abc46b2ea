"""Seed 000's phase machine: the constraints, active sets, end events and entry hooks of phases 1a-4.

Every phase is a row of :data:`PHASE_TABLE` (constraints, forces, end
conditions); ``docs/synchronizer.md`` prints it beside the seed's equation
numbers. The machine covers a system whose five synchronizer coordinates start
at any offset, pressed by any normal force: the stand-alone synchronizer and
the gearshift's detailed fidelity build on the same one. Simplification:
chamfer sliding friction enters the index torque (the blocking condition) but
not the 1-ms blocker transition dynamics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .phases import Constraint, Event, constant_rate, hold
from .synchronizer_laws import SynchronizerLaws

__all__ = ["SEQUENCE", "PHASE_TABLE", "MachineMarks", "PhaseMachine", "seed000_phase_machine"]

SEQUENCE = ("1a", "1b", "1c", "1d", "1e", "1f", "2", "2s", "3a", "3b", "3c", "4")

#: Phase table: (phase, constraints, applied forces, end conditions, seed equations).
PHASE_TABLE = (
    (
        "1a",
        "angular indexing of the ring",
        "x_r = 0",
        "viscous film F_v, T_v; splash; sliding",
        "ring indexed: d (phi_r - phi_g) = theta_ag -> 1b",
        "3.9-3.11, A.1.1-A.1.5",
    ),
    (
        "1b",
        "free flight",
        "x_r = 0; phi_r - phi_g = theta_ag",
        "as 1a",
        "gap h = c_vis -> 1c",
        "3.12-3.13, A.1.6-A.1.8",
    ),
    (
        "1c",
        "axial indexing",
        "x_s - x_r = c_0 - c_vis; phi_r - phi_g = theta_ag",
        "as 1a",
        "x_r = x_ax (chamfers and detent touch) -> 1d",
        "3.14-3.15, A.1.9-A.1.11",
    ),
    (
        "1d",
        "viscous friction",
        "x_r = x_ax; phi_r - phi_g = theta_ag",
        "as 1a",
        "h = h_mix -> 1e",
        "3.16-3.17, A.1.12-A.1.14",
    ),
    (
        "1e",
        "mixed friction",
        "as 1d",
        "film F_v, T_v at h_mix blended to dry T_c by s = 1 - h/h_mix",
        "h = 0 (cone closed) -> 1f",
        "3.18-3.20, A.1.15-A.1.18",
    ),
    (
        "1f",
        "force build-up against the detent",
        "x_s - x_r = c_0; x_r = x_ax; phi_r - phi_g = theta_ag",
        "shift force; dry cone T_c; splash",
        "F_s >= detent release force -> 2",
        "3.21-3.23, A.1.19-A.1.22",
    ),
    (
        "2",
        "main synchronization",
        "as 1f",
        "shift force; dry cone T_c = mu_d R_c F_s / sin(alpha); splash",
        "slip |omega_s - omega_r| <= tolerance -> 2s; T_index >= T_c (blocker gives way early) -> 3a",
        "3.24-3.28, A.1.23-A.1.26",
    ),
    (
        "2s",
        "synchronized, blocker still loaded",
        "as 2 + phi_r - phi_s = const (cone sticks)",
        "shift force; splash",
        "T_index >= |T_cone| (the index torque turns the ring back) -> 3a; "
        "|T_cone| > mu R F/sin(alpha) (cone slips again): ahead (d T_cone > 0) -> 2, back -> 3a",
        "3.24",
    ),
    (
        "3a",
        "blocker transition, ring slides on the chamfer",
        "x_s - x_r = c_0; phi_g - phi_r - d x_r tan(beta)/R_ch = const",
        "dry cone T_c; splash",
        "slip back to zero -> 3b (synchronized); travel C closed first -> 3c (unsynchronized)",
        "3.29-3.31, A.1.27-A.1.30",
    ),
    (
        "3b",
        "ring through the blocker, cone stuck",
        "3a + phi_r - phi_s = const",
        "splash",
        "travel C since the first start of 3a -> 3c; |T_cone| > mu R F/sin(alpha) (cone slips again) -> 3a",
        "3.32-3.33, A.1.31-A.1.33",
    ),
    (
        "3c",
        "engaging-teeth chamfers (post-synchronization or desynchronization)",
        "x_s - x_r = c_0; phi_r - phi_g = const; phi_s - phi_g - d s_e x_s tan(gamma)/R_e = const",
        "splash",
        "engaging chamfer length x_eng travelled -> 4; sleeve pushed back (clash) -> failure",
        "3.34-3.37, A.1.34-A.1.39",
    ),
    (
        "4",
        "engagement",
        "x_s - x_r = c_0; phi_r - phi_s = const; phi_g - phi_s = const",
        "splash",
        "engagement travel done -> end",
        "3.38-3.39, A.1.40-A.1.42",
    ),
)


@dataclass(slots=True)
class MachineMarks:
    """What the phases remember when they are entered: slip at the start of 2, sleeve positions at 3, 3c, 4."""

    slip_at_2: float | None = None
    x_s_at_3: float | None = None
    x_s_at_3c: float | None = None
    x_s_at_4: float | None = None


@dataclass
class PhaseMachine:
    """The seed-000 constraints, active sets, end events and entry hooks of the phases 1a-4.

    Rows cover a system of ``size`` coordinates whose five synchronizer
    coordinates start at ``offset`` (0 for the stand-alone synchronizer; after
    the pin DOFs in a gearshift).
    """

    constraints: dict[str, Constraint]
    active: dict[str, tuple]
    events: dict[str, tuple]
    entry_hooks: dict[str, object]
    marks: MachineMarks


def seed000_phase_machine(
    case,
    laws: SynchronizerLaws,
    problem: str,
    sleeve_speed: float,
    direction: float,
    cone_normal_force,
    offset: int = 0,
    size: int = 5,
    after_blocker: str = "3c",
) -> PhaseMachine:
    """Build the seed-000 phase machine over a system of ``size`` coordinates.

    Parameters
    ----------
    case
        Supplies ``cone``, ``clearances``, ``blocker``, ``detent`` (and, for
        ``after_blocker = "3c"``, ``engaging_teeth``, ``control``).
    sleeve_speed : float
        Prescribed sleeve (output shaft) speed [rad/s].
    direction : float
        +1 if the sleeve turns faster than the gear, else -1.
    cone_normal_force : callable
        ``cone_normal_force(state) -> float`` [N]: the axial force pressing the
        cone (the case's table, problem C's derived force, or the fork).
    after_blocker : str
        Phase entered when the sleeve has travelled the clearance ``C`` past
        the blocker: ``"3c"`` (seed 000's engaging chamfers, then 4) or the
        gearshift's dog-teeth meshing ``"III"``.
    """
    xs, phis, xr, phir, phig = (offset + i for i in range(5))
    tolerance = case.cone.synchronized_speed
    clearance_c = case.blocker.clearance_to_engaging_teeth
    release_force = case.detent.release_force
    marks = MachineMarks()

    def row(*pairs):
        full = np.zeros(size)
        for index, value in pairs:
            full[index] = value
        return full

    def sync_coordinates(q):
        return q[offset : offset + 5]

    kb = laws.blocker_ratio
    constraints = {
        c.name: c
        for c in (
            Constraint(
                "sleeve_rotation",
                row((phis, 1)),
                constant_rate(sleeve_speed),
                "phi_s = phi_s0 + omega_s t (the sleeve turns with the output shaft)",
            ),
            Constraint("ring_axial", row((xr, 1)), hold, "x_r = const"),
            Constraint("ring_gear_spline", row((phir, 1), (phig, -1)), hold, "phi_r - phi_g = const (spline end)"),
            Constraint("sleeve_ring_axial", row((xs, 1), (xr, -1)), hold, "x_s - x_r = const"),
            Constraint(
                "blocker_chamfer",
                # the chamfer turns the ring back against its index direction d
                row((xr, -direction * kb), (phir, -1), (phig, 1)),
                hold,
                "phi_g - phi_r - d x_r tan(beta)/R_ch = const",
            ),
            Constraint("cone_stick", row((phis, -1), (phir, 1)), hold, "phi_r - phi_s = const"),
        )
    }
    active = {
        "1a": ("ring_axial",),
        "1b": ("ring_axial", "ring_gear_spline"),
        "1c": ("sleeve_ring_axial", "ring_gear_spline"),
        "1d": ("ring_axial", "ring_gear_spline"),
        "1e": ("ring_axial", "ring_gear_spline"),
        "1f": ("sleeve_ring_axial", "ring_axial", "ring_gear_spline"),
        "2": ("sleeve_ring_axial", "ring_axial", "ring_gear_spline"),
        "2s": ("sleeve_ring_axial", "ring_axial", "ring_gear_spline", "cone_stick"),
        "3a": ("sleeve_ring_axial", "blocker_chamfer"),
        "3b": ("sleeve_ring_axial", "blocker_chamfer", "cone_stick"),
    }

    def slip(state):
        return direction * (state.v[phis] - state.v[phir])

    def gap(state):
        return laws.gap(sync_coordinates(state.q))

    def cone_torque_capacity(state):
        """Torque the slipping cone transmits, without the regularization near zero slip.

        The blocking condition compares the index torque with the torque of the
        sliding cone; the regularized law's fall to zero at vanishing slip is a
        numerical device (seed 003: eq. 21 is not accurate near v = 0) and must
        not release the blocker.
        """
        return laws.cone_lever * cone_normal_force(state)

    def mark(name, fn):
        def on_entry(state):
            setattr(marks, name, fn(state))

        return on_entry

    def travel_past_blocker(state):
        return state.q[xs] - marks.x_s_at_3 - clearance_c

    def slips_again(ahead, back):
        """Ends of a stuck-cone phase when the cone cannot carry the torque the stick needs.

        A driveline vibration shakes the ring (and through the spline or the
        blocker the gear) with the sleeve: the stick torque on the ring,
        ``T_stick = (J_r + J_g) omega_s' +`` drag, can exceed the cone's
        ``mu R F / sin(alpha)``. The ring then lags and the cone slips with the
        sign of ``T_stick``: in the direction d (``ahead``) it presses the ring on
        the blocker again, against d (``back``) it turns the ring off its index
        position and opens the blocker. Problem C prescribes the slip of phase 2
        as a ramp to zero and cannot slip ahead again: a failure there.
        """

        def excess(sign):
            return lambda s: sign * direction * s.multipliers["cone_stick"] - cone_torque_capacity(s)

        if problem == "C" and ahead == "2":
            slipping_ahead = Event(
                "cone slips again",
                excess(1.0),
                None,
                failure="the synchronized cone slips again (its torque cannot shake the ring and gear with the "
                "sleeve's driveline vibration); problem C prescribes the slip and cannot follow: use problem B",
            )
        else:
            slipping_ahead = Event("cone slips again", excess(1.0), ahead)
        return slipping_ahead, Event("cone slips back", excess(-1.0), back)

    events = {
        "1a": (
            Event("ring indexed", lambda s: direction * (s.q[phir] - s.q[phig]) - laws.theta_ag, "1b"),
            Event(
                "gap closed before the ring indexed",
                lambda s: laws.c_vis - gap(s),
                None,
                failure="the cone gap reached the viscous clearance before the ring indexed "
                "(ring.initial_speed_rpm or the film drag too small?)",
            ),
        ),
        "1b": (Event("viscous clearance reached", lambda s: laws.c_vis - gap(s), "1c"),),
        "1c": (Event("chamfers touch", lambda s: s.q[xr] - laws.x_ax, "1d"),),
        "1d": (Event("mixed-film clearance reached", lambda s: laws.h_mix - gap(s), "1e"),),
        "1e": (Event("cone closed", lambda s: -gap(s), "1f"),),
        "1f": (Event("detent overcome", lambda s: cone_normal_force(s) - release_force, "2"),),
        "2": (
            # not checked at entry: phase 2 is entered again at zero slip when the stuck cone slips ahead again
            Event("synchronized", lambda s: tolerance - slip(s), "2s", check_at_entry=False),
            Event(
                "blocker released before synchronization",
                lambda s: laws.index_torque(cone_normal_force(s)) - cone_torque_capacity(s),
                "3a",
            ),
        ),
        "2s": (
            Event(
                "index torque exceeds the cone torque",
                lambda s: laws.index_torque(cone_normal_force(s)) - abs(s.multipliers["cone_stick"]),
                "3a",
            ),
            *slips_again(ahead="2", back="3a"),
        ),
        "3a": (
            Event("resynchronized", lambda s: tolerance - slip(s), "3b", check_at_entry=False),
            # a cone that slipped back (against d) resynchronizes from the other side of the band
            Event("resynchronized", lambda s: tolerance + slip(s), "3b", check_at_entry=False),
            Event(
                "clearance C closed before resynchronization (unsynchronized engagement)",
                travel_past_blocker,
                after_blocker,
            ),
        ),
        "3b": (Event("clearance C closed", travel_past_blocker, after_blocker), *slips_again(ahead="3a", back="3a")),
    }

    def enter_2(state):
        marks.slip_at_2 = state.v[phis] - state.v[phir]
        marks.x_s_at_3 = None  # 3a follows 2: its blocker travel is yet to start

    def enter_3a(state):
        # the blocker travel counts from the first entry of 3a (a cone slipping again in 3b re-enters it)
        if marks.x_s_at_3 is None:
            marks.x_s_at_3 = state.q[xs]

    entry_hooks = {"2": enter_2, "3a": enter_3a}
    if after_blocker == "3c":
        flank_sign = 1.0 if case.engaging_teeth.flank == "post_synchronization" else -1.0
        engaging_ratio = math.tan(case.engaging_teeth.chamfer_angle) / case.engaging_teeth.mean_radius
        chamfer_length = case.engaging_teeth.chamfer_length
        engagement_travel = case.engaging_teeth.engagement_travel
        constraints["engaging_chamfer"] = Constraint(
            "engaging_chamfer",
            row((xs, -direction * flank_sign * engaging_ratio), (phis, 1), (phig, -1)),
            hold,
            "phi_s - phi_g - d s_e x_s tan(gamma)/R_e = const",
        )
        constraints["gear_engaged"] = Constraint(
            "gear_engaged", row((phis, -1), (phig, 1)), hold, "phi_g - phi_s = const"
        )
        active["3c"] = ("sleeve_ring_axial", "ring_gear_spline", "engaging_chamfer")
        active["4"] = ("sleeve_ring_axial", "cone_stick", "gear_engaged")
        events["3c"] = (
            Event("engaging chamfers passed", lambda s: s.q[xs] - marks.x_s_at_3c - chamfer_length, "4"),
            Event(
                "tooth clash",
                lambda s: -s.v[xs],
                None,
                check_at_entry=False,
                failure="tooth clash: the engaging chamfers stop the sleeve (shift force too small "
                "to turn the gear through the chamfers)",
            ),
        )
        events["4"] = (Event("engaged", lambda s: s.q[xs] - marks.x_s_at_4 - engagement_travel, None),)
        entry_hooks["3c"] = mark("x_s_at_3c", lambda s: s.q[xs])
        entry_hooks["4"] = mark("x_s_at_4", lambda s: s.q[xs])
    return PhaseMachine(constraints, active, events, entry_hooks, marks)
