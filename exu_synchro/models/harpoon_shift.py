"""The Harpoon-Shift of seed 002 as a phase model: seven engagement stages as located events.

Coordinates and forces: :mod:`exu_synchro.models.harpoon_shift_laws`. The
stages (seed 002 s.3, Figs. 5-12) are phases; the engine splits three of them
where the axial state of the sleeve changes (``report_phases`` maps them back):

====== ===== ================================================ ==============================================
engine stage  constraints                                      ends when
====== ===== ================================================ ==============================================
1      1     -                                                x_s = x_t: by the prong's angle -> 1b, 2 or 1c
1b     1     x_s held (prong on a guide block's front face)   the prong reaches the block chamfer -> 2
1c     1     - (prong in the hole between blocks)             x_s = dog-gear face -> 3; block flank met -> 4f
2      2     x_s - R cot(b1) (th_s - th_r) held (guide chamfer) chamfer passed -> 2c; dog-gear face -> 3
2c     2     - (prong past the chamfer, in the hole)          x_s = dog-gear face -> 3; block flank met -> 4f
3      3     x_s held (prong on the dog gear's head face)     prong flank meets the next guide block -> 4;
                                                              slip below the friction's v0 -> not engaged
4f     4     -; IMPACT on the block flank, x_s free           x_s = dog-gear face -> 4; as 4
4      4     x_s held; IMPACT on the block flank              th_s - th_g reaches the opened groove -> 5;
                                                              relative speed reverses -> not engaged
5      5     x_s - R cot(b2) (th_s - th_g) held (groove ch.)  chamfer ends at the groove flank -> 6;
                                                              relative speed reverses -> not engaged
6      6     -; IMPACT on the groove flank                    groove bottom -> 6b; speeds equal -> 7a
6b     6     x_s held at the groove bottom                    speeds equal -> 7
7a     7     th_s - th_g held (locked), x_s free              groove bottom -> 7
7      7     locked, x_s held                                 the post-lock-up window has passed (end)
====== ===== ================================================ ==============================================

Every switch onto a constraint with a relative velocity is a perfectly
plastic impact (the integrators' momentum-consistent projection, its loss
booked). Lock-up (stage 7) is declared at the located instant the speeds of
sleeve and dog gear are equal after the groove-flank collision, so the lock
itself is impulse-free; the guide ring keeps its spring and its contact.
The alignment of the prongs to the guide blocks, the prong's angle past
the start of a block face when it reaches the guide ring (``psi``), is drawn
from the case's seed (``initial.alignment = "random"``) or given
(``"fixed"``): any initial alignment leads to some arrival angle, and the
arrival angle is what decides the stages.

Simplified (docs/harpoon_shift.md): one prong stands for all ``N`` (the
contact torques are ``N`` times one prong's), the blocks' and grooves'
geometry is the one set of angles of the case (the seed's alpha_1..alpha_4
are not given), the chamfer friction uses the quasi-static normal force.
"""

from __future__ import annotations

import math

import numpy as np

from ..units import RPM_PER_RAD_S
from .harpoon_shift_laws import COORDINATES, PRESSURE, THG, THGB, THM1, THR, THS, XS, HarpoonLaws, Marks
from .phases import Constraint, Event, OutputSeries, OutputValue, Phase, PhaseModel

__all__ = ["build_harpoon_shift_model", "REPORTED_STAGE", "initial_alignment"]

#: engine phase -> the seed's stage it belongs to
REPORTED_STAGE = {
    "1": "1",
    "1b": "1",
    "1c": "1",
    "2": "2",
    "2c": "2",
    "3": "3",
    "4f": "4",
    "4": "4",
    "5": "5",
    "6": "6",
    "6b": "6",
    "7a": "7",
    "7": "7",
}

_DESCRIPTIONS = {
    "1": "free travel to the guide ring",
    "1b": "prong on a guide block's front face",
    "1c": "prong through the hole between the guide blocks",
    "2": "prong slides on the guide-block chamfer",
    "2c": "prong past the guide chamfer",
    "3": "prong on the dog gear's head face",
    "4f": "prong turns the guide ring before it lands on the dog gear's face",
    "4": "prong turns the guide ring, springs compressed",
    "5": "prong slides on the groove chamfer",
    "6": "prong on the groove flank, sleeve to the groove bottom",
    "6b": "prong at the groove bottom, dog gear accelerated",
    "7a": "locked up, sleeve to the groove bottom",
    "7": "locked up",
}

NOT_ENGAGED = "relative speed reversed before the groove opened: not engaged"
#: the face friction has brought the dog gear to the sleeve's speed (within the friction's regularization)
STUCK = "prong stuck on the dog-gear face before the guide block: not engaged"


def initial_alignment(case) -> float:
    """The prong's angle past the start of a guide block's face when it reaches the guide ring [rad].

    Drawn uniformly over the blocks' period (face, chamfer, hole) from the case's seed, or given.
    """
    initial = case.initial
    if initial.alignment == "fixed":
        return math.radians(initial.alignment_deg)  # the stem "alignment" is the mode field
    return float(np.random.default_rng(initial.alignment_seed).uniform(0.0, case.geometry.approach_angle))


def build_harpoon_shift_model(case) -> PhaseModel:
    """Build the phase model of a validated :class:`~exu_synchro.cases.harpoon_shift.HarpoonShiftCase`."""
    marks = Marks()
    laws = HarpoonLaws(case, marks)
    geometry, drivetrain = case.geometry, case.drivetrain

    def row(entries: dict) -> np.ndarray:
        values = np.zeros(7)
        for index, value in entries.items():
            values[index] = value
        return values

    constraints = {
        "axial_hold": Constraint("axial_hold", row({XS: 1.0}), description="x_s held (an axial stop)"),
        "ring_stop": Constraint(
            "ring_stop",
            row({THR: 1.0, THG: -1.0}),
            description="th_r - th_g held (the springs hold the guide ring on the dog gear's stop)",
        ),
        "guide_chamfer": Constraint(
            "guide_chamfer",
            row({XS: 1.0, THS: -laws.guide_slope, THR: laws.guide_slope}),
            description="x_s - R cot(b1) (th_s - th_r) held (prong on the guide-block chamfer)",
        ),
        "groove_chamfer": Constraint(
            "groove_chamfer",
            row({XS: 1.0, THS: -laws.groove_slope, THG: laws.groove_slope}),
            description="x_s - R cot(b2) (th_s - th_g) held (prong on the groove chamfer)",
        ),
        "locked": Constraint("locked", row({THS: 1.0, THG: -1.0}), description="th_s - th_g held (locked up)"),
    }

    alignment = initial_alignment(case)

    def at_guide_ring(state):
        """The prong meets the guide ring at the case's alignment: picks face, chamfer or hole."""
        marks.ring_offset = state.q[THS] - state.q[THR] - alignment
        if alignment < geometry.block_face:
            next_phase = "1b"
        elif alignment < geometry.block_face + geometry.block_chamfer:
            next_phase = "2"
        else:
            next_phase = "1c"
        return state.v, next_phase, {"prong_angle_at_ring_deg": math.degrees(alignment)}

    def psi_past(angle):
        return lambda s: laws.ring_angle(s.q) - angle

    def relative_speed(s):
        return s.v[THS] - s.v[THG]

    def reached(position):
        return lambda s: s.q[XS] - position

    def speeds_equal(s):
        return -relative_speed(s)

    def lock(state):
        if marks.lockup_time is None:
            marks.lockup_time = state.t

    face, bottom = geometry.dog_gear_face, geometry.groove_bottom
    chamfer_end = geometry.block_face + geometry.block_chamfer
    after_lockup = case.engagement.after_lockup
    flank_met = Event("guide-block flank met in the hole", psi_past(geometry.approach_angle), "4f")
    table = {
        "1": (
            ("ring_stop",),
            (Event("guide-ring face reached", reached(geometry.guide_ring_face), "1b", action=at_guide_ring),),
        ),
        "1b": (("axial_hold", "ring_stop"), (Event("block face passed", psi_past(geometry.block_face), "2"),)),
        "1c": (("ring_stop",), (Event("dog-gear face reached", reached(face), "3"), flank_met)),
        "2": (
            ("guide_chamfer", "ring_stop"),
            (
                Event("guide chamfer passed", psi_past(chamfer_end), "2c"),
                Event("dog-gear face reached", reached(face), "3"),
            ),
        ),
        "2c": (("ring_stop",), (Event("dog-gear face reached", reached(face), "3"), flank_met)),
        "3": (
            ("axial_hold", "ring_stop"),
            (
                Event("guide-block flank met", psi_past(geometry.approach_angle), "4"),
                Event(STUCK, lambda s: laws.friction_speed - relative_speed(s), None),
            ),
        ),
        "4f": (
            (),
            (
                Event("dog-gear face reached", reached(face), "4"),
                Event(NOT_ENGAGED, speeds_equal, None, check_at_entry=False),
            ),
        ),
        "4": (
            ("axial_hold",),
            (
                Event("groove opened", lambda s: s.q[THS] - s.q[THG] - laws.groove_start(), "5"),
                Event(NOT_ENGAGED, speeds_equal, None, check_at_entry=False),
            ),
        ),
        "5": (
            ("groove_chamfer",),
            (
                Event("groove flank met", lambda s: s.q[THS] - s.q[THG] - laws.groove_flank(), "6"),
                Event(NOT_ENGAGED, speeds_equal, None, check_at_entry=False),
            ),
        ),
        "6": (
            (),
            (
                Event("groove bottom reached", reached(bottom), "6b"),
                Event("speeds equal: locked up", speeds_equal, "7a", check_at_entry=False),
            ),
        ),
        "6b": (("axial_hold",), (Event("speeds equal: locked up", speeds_equal, "7", check_at_entry=False),)),
        "7a": (("locked",), (Event("groove bottom reached", reached(bottom), "7"),)),
        "7": (
            ("locked", "axial_hold"),
            (Event("post-lock-up window passed", lambda s: s.t - marks.lockup_time - after_lockup, None),),
        ),
    }

    def force_function(phase):
        return lambda t, q, v: laws.force(phase, t, q, v)

    def jacobian_function(phase):
        return lambda t, q, v: laws.jacobian(phase, t, q, v)

    phases = {
        name: Phase(
            name,
            active,
            force_function(name),
            events,
            _DESCRIPTIONS[name],
            lock if name in ("7a", "7") else None,
            jacobian=jacobian_function(name),
        )
        for name, (active, events) in table.items()
    }

    springs = case.torque_springs
    stiffness, damping = np.zeros((7, 7)), np.zeros((7, 7))
    for (a, b), k, c in (
        ((THS, THGB), drivetrain.coupling_2_stiffness_Nm_rad, drivetrain.coupling_2_damping_Nms),
        ((THG, THM1), drivetrain.coupling_1_stiffness_Nm_rad, drivetrain.coupling_1_damping_Nms),
        ((THR, THG), springs.torsional_rate, springs.damping_Nms),
    ):
        for matrix, value in ((stiffness, k), (damping, c)):
            matrix[a, a] += value
            matrix[b, b] += value
            matrix[a, b] -= value
            matrix[b, a] -= value
    for index, value in (
        (THGB, drivetrain.gearbox_damping_Nms),
        (THG, drivetrain.dog_gear_damping_Nms),
        (THM1, drivetrain.motor_1_damping_Nms),
    ):
        damping[index, index] += value

    mass = np.diag(
        [
            drivetrain.sleeve_mass,
            drivetrain.sleeve_inertia,
            drivetrain.equivalent_inertia,
            drivetrain.dog_gear_inertia,
            drivetrain.motor_1_total_inertia,
            drivetrain.guide_ring_inertia,
            1.0,
        ]
    )
    positions = np.zeros(7)
    sleeve, gear = case.initial.sleeve_speed, case.initial.gear_speed
    velocities = np.array([0.0, sleeve, sleeve, gear, gear, gear, laws.drive.initial_state()])

    def power_terms(t, q, v, phase):
        return laws.powers(phase, t, q, v)

    return PhaseModel(
        coordinate_names=COORDINATES,
        mass_matrix=mass,
        initial_positions=positions,
        initial_velocities=velocities,
        constraints=constraints,
        phases=phases,
        initial_phase="1",
        end_time=case.simulation.end_time,
        stiffness_matrix=stiffness,
        damping_matrix=damping,
        power_terms=power_terms,
        outputs=harpoon_outputs(case, laws),
        values=(
            OutputValue("alignment", "rad", alignment, "prong angle past a block face's start at the guide ring"),
            OutputValue("alignment_seed", "-", case.initial.alignment_seed, "seed of the random alignment"),
        ),
        report_phases=REPORTED_STAGE,
        state_coordinates=(PRESSURE,),
    )


def harpoon_outputs(case, laws: HarpoonLaws) -> tuple:
    """The result series of a Harpoon-Shift model (functions of the history alone)."""
    drivetrain, springs = case.drivetrain, case.torque_springs

    def coupling(a, b, k, c):
        return lambda h: k * (h.positions[:, a] - h.positions[:, b]) + c * (h.velocities[:, a] - h.velocities[:, b])

    def contact_torques(h):
        phases = h.phase_names()
        return np.array([laws.contact_torques(phases[i], h.positions[i], h.velocities[i]) for i in range(h.time.size)])

    def speed(index):
        return lambda h: h.velocities[:, index] * RPM_PER_RAD_S

    return (
        OutputSeries("x_s", "m", lambda h: h.positions[:, XS], "sleeve axial position"),
        OutputSeries("speed_sleeve", "rpm", speed(THS), "sleeve (with hub) speed"),
        OutputSeries("speed_gearbox", "rpm", speed(THGB), "gearbox output speed"),
        OutputSeries("speed_dog_gear", "rpm", speed(THG), "dog gear speed"),
        OutputSeries("speed_motor_1", "rpm", speed(THM1), "motor 1 speed"),
        OutputSeries("speed_guide_ring", "rpm", speed(THR), "guide ring speed"),
        OutputSeries(
            "coupling_2_torque",
            "N m",
            coupling(THS, THGB, drivetrain.coupling_2_stiffness_Nm_rad, drivetrain.coupling_2_damping_Nms),
            "torque of coupling 2 (the input shaft, seed Figs. 14, 16-18), positive when the sleeve leads",
        ),
        OutputSeries(
            "coupling_1_torque",
            "N m",
            coupling(THG, THM1, drivetrain.coupling_1_stiffness_Nm_rad, drivetrain.coupling_1_damping_Nms),
            "torque of coupling 1 (dog gear to motor 1)",
        ),
        OutputSeries(
            "spring_deflection", "rad", lambda h: h.positions[:, THR] - h.positions[:, THG], "guide ring - dog gear"
        ),
        OutputSeries(
            "spring_torque",
            "N m",
            coupling(THR, THG, springs.torsional_rate, springs.damping_Nms),
            "torque of the torque springs on the dog gear",
        ),
        OutputSeries(
            "spring_compression_rate",
            "m/s",
            lambda h: springs.mean_radius * (h.velocities[:, THR] - h.velocities[:, THG]),
            "spring compression speed at the spring radius (seed Fig. 20)",
        ),
        OutputSeries(
            "gear_relative_speed",
            "rad/s",
            lambda h: h.velocities[:, THG] - h.velocities[:, THS],
            "dog gear - sleeve speed (the slip the springs absorb)",
        ),
        OutputSeries(
            "shift_force",
            "N",
            lambda h: laws.drive.force(h.positions.T, h.velocities.T),
            "cylinder force on the sleeve",
        ),
        OutputSeries("ring_contact_torque", "N m", lambda h: contact_torques(h)[:, 0], "prongs on the guide blocks"),
        OutputSeries("groove_contact_torque", "N m", lambda h: contact_torques(h)[:, 1], "prongs on the groove flanks"),
        *laws.drive.outputs(),
    )
