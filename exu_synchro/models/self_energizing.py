"""Seed 001's self-energizing synchronizer (11th -> 9th downshift) as a phase model.

The eight stages of seed 001 are reported phases (:data:`STAGES`); the engine
runs the finer phases of :data:`PHASE_TABLE`, each with its constraints and
located end events. The laws are those of
:mod:`exu_synchro.models.self_energizing_laws` (where the reading of the seed
and the simplifications are stated). The variant without self-energizing is
the same model with the boost path removed (``claw_plate.boost = false``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .jacobians import add_forward_difference_columns
from .phases import Constraint, Event, OutputSeries, OutputValue, Phase, PhaseModel, once_per_history
from .pneumatic_actuator import PneumaticDrive
from .self_energizing_laws import (
    COORDINATES,
    PHIG,
    PHIO,
    TOOTH_PHASES,
    XR,
    XS,
    SelfEnergizingLaws,
    drive_force,
)

__all__ = ["build_self_energizing_model", "PHASE_TABLE", "STAGES", "SEQUENCE"]

#: engine phase -> the seed's stage it belongs to
STAGES = {
    "ff1": "first_free_flight",
    "presync": "pre_synchronization",
    "boost": "boost_build_up",
    "boost_held": "boost_build_up",
    "boost_slide": "boost_build_up",
    "sync": "synchronization",
    "disengaged": "disengaged",
    "disengaged_slip": "disengaged",
    "ff2": "second_free_flight",
    "bump": "double_bump",
    "engage": "engagement",
}
SEQUENCE = tuple(STAGES)

#: (engine phase, what happens, constraints, applied forces, end event -> next phase)
PHASE_TABLE = (
    ("ff1", "first free flight", "x_r = 0; phi_o = 0", "drive, sliding, open film torque, drag",
     "x_s = free flight -> presync"),
    ("presync", "plunger pushes the rings, oil squeezed", "x_s - x_r = const; phi_o = 0",
     "drive, sliding, squeeze film, film torque, boost k|T|, drag", "h = h_mix -> boost"),
    ("boost", "mixed friction, boost rises", "as presync",
     "film blended to dry by s = 1 - h/h_mix; F_n = F_d + F_b; boost", "h = 0 (cone closed) -> boost_held"),
    ("boost_held", "cone closed, sleeve on the plunger", "x_s - x_r = const; x_r = const; phi_o = 0",
     "dry cone at F_n = F_d + F_b; boost; drag", "F_d + F_b >= plunger release force -> boost_slide"),
    ("boost_slide", "sleeve slides over the plunger", "x_r = const; phi_o = 0",
     "dry cone at F_n = F_release; boost; plunger force; drag", "blocking teeth reached -> sync"),
    ("sync", "synchronization against the blocking teeth", "x_s - x_r = const; x_r = const; phi_o = 0",
     "dry cone at F_n = F_d + F_b; boost; drag", "|slip| <= synchronized speed -> disengaged"),
    ("disengaged", "sleeve turns the outer ring and the stuck gear back", "x_r = const; phi_g - phi_o = const; "
     "phi_o + d x_s tan(beta)/R_ch = const", "drive, sliding, drag",
     "chamfer travel done -> ff2; stick torque > mu R F/sin(alpha) -> disengaged_slip"),
    ("disengaged_slip", "the outer ring slips back on the cone", "x_r = const; phi_o + d x_s tan(beta)/R_ch = const",
     "drive, sliding, drag, dry outer cone at the sleeve's push", "chamfer travel done -> ff2"),
    ("ff2", "second free flight", "x_r = const; phi_o = const", "drive, sliding, drag (gear free)",
     "x_s = tooth tips -> bump"),
    ("bump", "double bump on the gear-tooth chamfers", "x_r = const; phi_o = const",
     "drive, sliding, drag, Kelvin-Voigt tooth contact with friction", "chamfers passed -> engage"),
    ("engage", "engagement", "as bump", "as bump (tooth sides)", "engagement travel done -> end"),
)  # fmt: skip


@dataclass(slots=True)
class _Marks:
    """Positions remembered at phase entries: the sleeve on the plunger and at the blocker."""

    relative_at_slide: float = 0.0
    x_s_at_disengaged: float = 0.0


def build_self_energizing_model(case) -> PhaseModel:
    """Build the phase model of a validated :class:`~exu_synchro.cases.self_energizing.SelfEnergizingCase`."""
    laws = SelfEnergizingLaws(case)
    drive = laws.drive
    pneumatic = isinstance(drive, PneumaticDrive)
    size = 5 if pneumatic else 4
    direction = laws.direction
    marks = _Marks()

    def row(*pairs):
        full = np.zeros(size)
        for index, value in pairs:
            full[index] = value
        return full

    chamfer_ratio = np.tan(case.blocker.chamfer_angle) / case.blocker.chamfer_mean_radius
    constraints = {
        c.name: c
        for c in (
            Constraint("ring_axial", row((XR, 1)), description="x_r = const (ring at rest, or cone closed)"),
            Constraint("outer_ring_held", row((PHIO, 1)), description="phi_o = const (indexed on the sleeve)"),
            Constraint("sleeve_on_ring", row((XS, 1), (XR, -1)), description="x_s - x_r = const (plunger, blocker)"),
            Constraint("cone_stick", row((PHIG, 1), (PHIO, -1)), description="phi_g - phi_o = const (cone stuck)"),
            Constraint(
                "blocker_chamfer",
                row((PHIO, 1), (XS, direction * chamfer_ratio)),
                description="phi_o + d x_s tan(beta)/R_ch = const (the chamfer turns the ring back)",
            ),
        )
    }
    active = {
        "ff1": ("ring_axial", "outer_ring_held"),
        "presync": ("sleeve_on_ring", "outer_ring_held"),
        "boost": ("sleeve_on_ring", "outer_ring_held"),
        "boost_held": ("sleeve_on_ring", "ring_axial", "outer_ring_held"),
        "boost_slide": ("ring_axial", "outer_ring_held"),
        "sync": ("sleeve_on_ring", "ring_axial", "outer_ring_held"),
        "disengaged": ("ring_axial", "blocker_chamfer", "cone_stick"),
        "disengaged_slip": ("ring_axial", "blocker_chamfer"),
        "ff2": ("ring_axial", "outer_ring_held"),
        "bump": ("ring_axial", "outer_ring_held"),
        "engage": ("ring_axial", "outer_ring_held"),
    }
    tolerance = case.cone.synchronized_speed
    free_flight = case.sleeve.free_flight
    plunger_travel = case.sleeve.plunger_travel

    def axial_load(state):
        return laws.cone(state.phase, state.t, state.q, state.v)[3]

    def enter_slide(state):
        marks.relative_at_slide = state.q[XS] - state.q[XR]

    def enter_disengaged(state):
        # only the stuck phase has this hook: a slipping outer ring continues the same chamfer travel
        marks.x_s_at_disengaged = state.q[XS]

    through_blocker = Event(
        "sleeve through the blocker",
        lambda s: s.q[XS] - marks.x_s_at_disengaged - case.blocker.chamfer_travel,
        "ff2",
    )
    events = {
        "ff1": (Event("sleeve meets the ring", lambda s: s.q[XS] - free_flight, "presync"),),
        "presync": (Event("mixed-film clearance reached", lambda s: laws.h_mix - laws.gap(s.q), "boost"),),
        "boost": (Event("cone closed", lambda s: -laws.gap(s.q), "boost_held"),),
        "boost_held": (Event("plunger gives way", lambda s: axial_load(s) - laws.release_force, "boost_slide"),),
        "boost_slide": (
            Event(
                "blocking teeth reached",
                lambda s: s.q[XS] - s.q[XR] - marks.relative_at_slide - plunger_travel,
                "sync",
            ),
            Event(
                "sleeve stalls on the plunger",
                lambda s: -s.v[XS] - 1e-3,
                None,
                check_at_entry=False,
                failure="the sleeve stalls on the plunger: drive and boost fall below the release force",
            ),
        ),
        "sync": (Event("synchronized", lambda s: tolerance - direction * laws.slip(s.v), "disengaged"),),
        "disengaged": (
            through_blocker,
            Event(
                "the stuck cone slips",
                lambda s: abs(s.multipliers["cone_stick"]) - laws.cone_capacity(laws.pushing_force(s.t, s.q, s.v)),
                "disengaged_slip",
            ),
        ),
        "disengaged_slip": (through_blocker,),
        "ff2": (Event("sleeve teeth reach the gear teeth", lambda s: s.q[XS] - laws.tip, "bump"),),
        "bump": (Event("chamfers passed", lambda s: s.q[XS] - laws.tip - laws.chamfer_length, "engage"),),
        "engage": (Event("engaged", lambda s: s.q[XS] - laws.tip - case.clutch_gear.engagement_travel, None),),
    }
    hooks = {"boost_slide": enter_slide, "disengaged": enter_disengaged}

    def force_function(phase):
        def force(t, q, v):
            total = np.zeros(size)
            total[:4] = laws.force(phase, t, q, v)
            return drive.add_force(t, q, v, total)

        return force

    def jacobian_function(phase):
        """Forward differences of the phase's laws (mirror-symmetric steps) and the drive's analytic derivatives.

        The laws depend on the pressure state too (the cone load follows the drive force): every column.
        """

        def jacobian(t, q, v):
            d_q, d_v = np.zeros((size, size)), np.zeros((size, size))
            add_forward_difference_columns(
                lambda q_, v_: laws.force(phase, t, q_, v_), q, v, range(size), slice(0, 4), d_q, d_v
            )
            drive.add_jacobian(t, q, v, d_q, d_v)
            return d_q, d_v

        return jacobian

    descriptions = {entry[0]: entry[1] for entry in PHASE_TABLE}
    phases = {
        name: Phase(
            name,
            active[name],
            force_function(name),
            events[name],
            descriptions[name],
            hooks.get(name),
            jacobian=jacobian_function(name),
        )
        for name in SEQUENCE
    }

    def power_terms(t, q, v, phase):
        powers = laws.powers(phase, t, q, v)
        powers.update(drive.powers(t, q, v))
        return powers

    gear_speed = case.clutch_gear.initial_speed
    masses = [case.sleeve.mass, case.rings.mass, case.rings.outer_inertia, case.clutch_gear.inertia]
    velocities = [0.0, 0.0, 0.0, gear_speed]
    if pneumatic:
        masses.append(1.0)
        velocities.append(drive.initial_state())
    return PhaseModel(
        coordinate_names=COORDINATES + (("pressure_state",) if pneumatic else ()),
        mass_matrix=np.diag(masses),
        initial_positions=np.zeros(size),
        initial_velocities=np.array(velocities),
        constraints=constraints,
        phases=phases,
        initial_phase="ff1",
        end_time=case.simulation.end_time,
        power_terms=power_terms,
        outputs=self_energizing_outputs(laws) + drive.outputs(),
        values=(
            OutputValue("boost_gain", "-", case.boost_gain, "boost per cone load at full dry friction"),
            OutputValue("boost_limit", "N", case.boost_limit, "spring force at the claw plate's stop"),
            OutputValue("index_lever", "m", case.blocker.index_lever, "index torque per blocking force"),
        ),
        report_phases=STAGES,
        state_coordinates=(4,) if pneumatic else (),
    )


def self_energizing_outputs(laws: SelfEnergizingLaws) -> tuple:
    """The result series (functions of the history alone; the laws are evaluated at every sample)."""
    case = laws.case

    @once_per_history
    def sampled(history):
        """Per sample: drive force, outer and inner cone torque, cone load, boost, tooth force, penetration."""
        t, q, v, phases = history.time, history.positions, history.velocities, history.phase_names()
        rows = np.zeros((t.size, 7))
        for i in range(t.size):
            _, outer, inner, load, boost = laws.cone(phases[i], t[i], q[i], v[i])
            normal, depth = 0.0, 0.0
            if phases[i] in TOOTH_PHASES:
                normal, _, depth, _ = laws.tooth_contact(q[i], v[i])
            rows[i] = drive_force(laws.drive, t[i], q[i], v[i]), outer, inner, load, boost, normal, depth
        return rows

    def in_phases(history, names):
        return np.isin(history.phase_names(), names)

    def blocking_force(history):
        """Axial force on the blocking teeth: minus the sleeve-on-ring multiplier in synchronization."""
        return np.where(in_phases(history, ("sync",)), -history.multipliers["sleeve_on_ring"], 0.0)

    def plunger_force(history):
        held = in_phases(history, ("presync", "boost", "boost_held"))
        sliding = in_phases(history, ("boost_slide",))
        return np.where(held, -history.multipliers["sleeve_on_ring"], np.where(sliding, laws.release_force, 0.0))

    def cone_normal_force(history):
        """The cone's axial load: the ring's hold multiplier where the cone is closed, else the quasi-static load."""
        closed = in_phases(history, ("boost_held", "boost_slide", "sync"))
        return np.where(closed, -history.multipliers["ring_axial"], sampled(history)[:, 3])

    def outer_cone_torque(history):
        """Torque of the outer cone pair on the outer ring (the stuck cone's multiplier while it is stuck)."""
        stuck = in_phases(history, ("disengaged",))
        return np.where(stuck, -history.multipliers["cone_stick"], sampled(history)[:, 1])

    def travel(history):
        return np.array([laws.claw_plate_travel(boost) for boost in sampled(history)[:, 4]])

    index_lever = case.blocker.index_lever
    claw_teeth, blocker_teeth, sleeve_teeth = case.claw_plate.teeth, case.blocker.teeth, case.sleeve_teeth.teeth
    return (
        OutputSeries("x_s", "m", lambda h: h.positions[:, XS], "sleeve axial position"),
        OutputSeries("sleeve_speed", "m/s", lambda h: h.velocities[:, XS], "sleeve axial speed"),
        OutputSeries("x_r", "m", lambda h: h.positions[:, XR], "ring package axial position"),
        OutputSeries(
            "gear_relative_speed", "rad/s", lambda h: h.velocities[:, PHIG], "clutch gear speed (relative to the hub)"
        ),
        OutputSeries("omega_o", "rad/s", lambda h: h.velocities[:, PHIO], "outer ring speed"),
        OutputSeries("shift_force", "N", lambda h: sampled(h)[:, 0], "drive force on the sleeve"),
        OutputSeries(
            "cone_torque", "N m", lambda h: sampled(h)[:, 1] + sampled(h)[:, 2], "both cone pairs on the gear"
        ),
        OutputSeries("outer_cone_torque", "N m", outer_cone_torque, "the outer cone pair on the outer ring"),
        OutputSeries(
            "index_torque", "N m", lambda h: index_lever * blocking_force(h), "largest torque the blocker holds"
        ),
        OutputSeries("cone_normal_force", "N", cone_normal_force, "axial load of the cones"),
        OutputSeries("boost_force", "N", lambda h: sampled(h)[:, 4], "boost force on the sleeve (all claw teeth)"),
        OutputSeries(
            "boost_force_per_tooth", "N", lambda h: sampled(h)[:, 4] / claw_teeth, "boost force per claw-plate tooth"
        ),
        OutputSeries("claw_plate_travel", "m", travel, "claw plate's backward travel on its disc spring"),
        OutputSeries("blocking_force", "N", blocking_force, "axial force on the blocking teeth (all)"),
        OutputSeries(
            "blocking_force_per_tooth", "N", lambda h: blocking_force(h) / blocker_teeth, "per outer-ring tooth"
        ),
        OutputSeries("plunger_force", "N", plunger_force, "axial force through the plunger"),
        OutputSeries("tooth_contact_force", "N", lambda h: sampled(h)[:, 5], "sleeve-gear tooth normal force (all)"),
        OutputSeries(
            "tooth_contact_force_per_tooth", "N", lambda h: sampled(h)[:, 5] / sleeve_teeth, "per sleeve tooth"
        ),
        OutputSeries("tooth_penetration", "m", lambda h: sampled(h)[:, 6], "sleeve-gear tooth penetration"),
    )
