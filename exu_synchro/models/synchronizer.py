"""The generic cone synchronizer of seed 000 as a phase model.

Coordinates ``q = (x_s, phi_s, x_r, phi_r, phi_g)``: sleeve axial position and
angle, ring axial position and angle, gear angle; ``M = diag(m_s, J_s, m_r,
J_r, J_g)``. Layout as in the seed: the friction cone is between the sleeve
(the master, turning with the output shaft) and the ring; the ring is splined
to the gear with the angular clearance ``theta_ag`` and carries the blocker
chamfers that meet chamfers on the gear. ``+x`` points from neutral to the
gear, the axial cone gap is ``h = c_0 - (x_s - x_r)``.

The phases are those of seed 000's phase machine
(:mod:`exu_synchro.models.phase_machine`), the forces its laws
(:mod:`exu_synchro.models.synchronizer_laws`, where the simplifications are
stated; each phase's force is their sum as pair laws,
:mod:`exu_synchro.models.compiled_laws`, which the Exudyn path runs compiled);
this module adds the control problem: A, the shift force and the
sleeve speed given; B, the sleeve motion prescribed in phases 1, 3 and 4 and
the force in 2; C, as B with the slip prescribed to fall linearly to zero in
phase 2 (the force is then an output). An optional driveline vibration is
superposed on the prescribed sleeve speed in every phase
(:func:`sleeve_rotation_target`, docs/driveline_vibration.md).
"""

from __future__ import annotations

import math

import numpy as np

from .compiled_laws import ARRAY_OPS
from .jacobians import add_forward_difference_columns
from .phase_machine import PHASE_TABLE, SEQUENCE, seed000_phase_machine
from .phases import Constraint, OutputSeries, Phase, PhaseModel, constant_rate, once_per_history
from .synchronizer_laws import COORDINATES, PHIG, PHIR, PHIS, XR, XS, SynchronizerLaws

__all__ = ["build_synchronizer_model", "synchronizer_outputs", "sleeve_rotation_target", "sleeve_speed_at"]

#: the named powers of the phase laws (every one present in every phase, zero where it does not act)
POWER_NAMES = ("splash", "sliding", "shift_force", "cone")


def sleeve_speed_at(case, t: float) -> float:
    """Prescribed sleeve (output shaft) speed [rad/s]: ``omega_s0 + A sin(2 pi f t + phase)``."""
    vibration = case.driveline_vibration
    if vibration is None:
        return case.sleeve.speed
    return case.sleeve.speed + vibration.amplitude * math.sin(vibration.angular_frequency * t + vibration.phase)


def sleeve_rotation_target(case):
    """Target of the ``sleeve_rotation`` constraint: the sleeve angle of the prescribed speed.

    Without a vibration, the constant speed of seed 000 (``constant_rate``). With
    one, the integral of ``omega_s0 + A sin(W t + phase)`` from the activation time
    ``t_a``: ``phi_a + omega_s0 (t - t_a) + A/W (cos(W t_a + phase) - cos(W t + phase))``,
    its rate the speed and its acceleration ``A W cos(W t + phase)``. The vibration
    runs on the absolute time, so a constraint activated at any time continues it.
    """
    vibration = case.driveline_vibration
    if vibration is None:
        return constant_rate(case.sleeve.speed)
    mean_speed, amplitude = case.sleeve.speed, vibration.amplitude
    omega, phase = vibration.angular_frequency, vibration.phase

    def target(t, t_activation, value_at_activation):
        angle = omega * t + phase
        swing = amplitude / omega * (math.cos(omega * t_activation + phase) - math.cos(angle))
        value = value_at_activation + mean_speed * (t - t_activation) + swing
        return value, mean_speed + amplitude * math.sin(angle), amplitude * omega * math.cos(angle)

    return target


def _sleeve_prescribed(phase: str, problem: str) -> bool:
    return problem in ("B", "C") and phase not in ("1f", "2", "2s")


def build_synchronizer_model(case) -> PhaseModel:
    """Build the phase model of a validated :class:`~exu_synchro.cases.synchronizer.SynchronizerCase`."""
    laws = SynchronizerLaws(case)
    problem = case.control.problem
    direction = 1.0 if case.sleeve.speed > case.gear.speed else -1.0
    ramp = case.control.synchronization_ramp

    def cone_normal_force(state):
        """Axial cone load: the force table, or in problem C's phase 2 the force the prescribed slip needs."""
        if state.phase == "2" and problem == "C":
            return abs(state.multipliers["cone_slip_prescribed"]) / laws.cone_lever
        return laws.shift_force(state.t)

    machine = seed000_phase_machine(case, laws, problem, case.sleeve.speed, direction, cone_normal_force)
    marks = machine.marks

    def slip_ramp(t, t_activation, value_at_activation):
        """Problem C: slip angle whose rate falls linearly to zero over the ramp."""
        initial_slip = marks.slip_at_2
        tau = min(t - t_activation, ramp)
        value = value_at_activation + initial_slip * (tau - tau * tau / (2.0 * ramp))
        rate = initial_slip * (1.0 - tau / ramp)
        acceleration = -initial_slip / ramp if t - t_activation < ramp else 0.0
        return value, rate, acceleration

    constraints = dict(machine.constraints)
    if case.driveline_vibration is not None:
        constraints["sleeve_rotation"] = Constraint(
            "sleeve_rotation",
            machine.constraints["sleeve_rotation"].row,
            sleeve_rotation_target(case),
            "phi_s follows omega_s0 + A sin(2 pi f t + phase) (output shaft with driveline vibration)",
        )
    constraints["sleeve_axial"] = Constraint(
        "sleeve_axial",
        [1, 0, 0, 0, 0],
        constant_rate(case.control.sleeve_axial_speed),
        "x_s = x_s0 + v_s t (problems B, C)",
    )
    constraints["cone_slip_prescribed"] = Constraint(
        "cone_slip_prescribed",
        [0, 1, 0, -1, 0],
        slip_ramp,
        "phi_s - phi_r follows a slip falling linearly to 0 (problem C)",
    )
    active = dict(machine.active)
    if problem == "C":
        active["2"] = active["2"] + ("cone_slip_prescribed",)
    for phase in active:
        active[phase] = (
            ("sleeve_rotation",) + (("sleeve_axial",) if _sleeve_prescribed(phase, problem) else ()) + active[phase]
        )

    phase_laws = laws.phase_laws(problem, SEQUENCE)

    def jacobian_function(phase):
        """Forward differences of the phase's laws, for RADAU5 and for Exudyn's Newton when it refreshes its Jacobian
        (Exudyn's own differences are not mirror-symmetric). Measured: with the analytic
        :meth:`SynchronizerLaws.jacobian` (mirror-symmetric too) a mirrored RADAU5 run of problem A drifts from the
        original by 1e-8 relative, from round-off in its reduced coordinates (a null-space basis that mixes axial
        and angular coordinates); with these it stays within the 1e-9 of tests/.../test_mirror_symmetry.py."""

        def jacobian(t, q, v):
            d_q, d_v = np.zeros((5, 5)), np.zeros((5, 5))
            add_forward_difference_columns(
                lambda q_, v_: np.asarray(laws.force(phase, t, q_, v_, problem)), q, v, range(5), slice(None), d_q, d_v
            )
            return d_q, d_v

        return jacobian

    def newton_jacobian_function(phase):
        """The analytic :meth:`SynchronizerLaws.jacobian` for Exudyn's Newton: a refresh takes ~20 us instead of the
        forward differences' ~150 us (eleven evaluations of the laws), 8 % of the default case's run; the results
        move within Newton's tolerance, and a mirrored run stays mirrored (tests/.../test_mirror_symmetry.py)."""

        def jacobian(t, q, v):
            d_q, d_v, _ = laws.jacobian(phase, t, q, v, problem)
            return d_q, d_v

        return jacobian

    descriptions = {row[0]: row[1] for row in PHASE_TABLE}
    phases = {
        name: Phase(
            name,
            active[name],
            phase_laws[name],
            machine.events[name],
            descriptions[name],
            machine.entry_hooks.get(name),
            jacobian=jacobian_function(name),
            newton_jacobian=newton_jacobian_function(name),
        )
        for name in SEQUENCE
    }

    def power_terms(t, q, v, phase):
        return phase_laws[phase].powers(t, q, v, POWER_NAMES)

    mass = np.diag([case.sleeve.mass, case.sleeve.inertia, case.ring.mass, case.ring.inertia, case.gear.inertia])
    initial_velocities = np.array([0.0, sleeve_speed_at(case, 0.0), 0.0, case.ring.initial_speed, case.gear.speed])
    return PhaseModel(
        coordinate_names=COORDINATES,
        mass_matrix=mass,
        initial_positions=np.zeros(5),
        initial_velocities=initial_velocities,
        constraints=constraints,
        phases=phases,
        initial_phase="1a",
        end_time=case.simulation.end_time,
        power_terms=power_terms,
        stacked_power_terms=True,
        outputs=synchronizer_outputs(phases, laws, problem),
    )


def synchronizer_outputs(phases, laws: SynchronizerLaws, problem: str) -> tuple:
    """The result series of a synchronizer model (functions of the history alone).

    ``shift_force`` is the actuator force: the multiplier of the prescribed
    sleeve motion where it is prescribed, the force derived from the cone
    torque in problem C's phase 2, and the case's force table elsewhere.
    ``cone_torque`` is the torque the cone applies to the ring (applied law
    or, where the cone sticks or its slip is prescribed, the multiplier).
    """

    @once_per_history
    def table_force(history):
        return laws.shift_force(history.time, ARRAY_OPS)

    @once_per_history
    def in_prescribed_slip(history):
        return (history.phase_names() == "2") & (problem == "C")

    def derived_force(history):
        return np.abs(history.multipliers["cone_slip_prescribed"]) / laws.cone_lever

    @once_per_history
    def normal_force(history):
        return np.where(in_prescribed_slip(history), derived_force(history), table_force(history))

    def shift_force(history):
        prescribed = np.array([("sleeve_axial" in phases[p].constraints) for p in history.phase_names()])
        return np.where(prescribed, history.multipliers["sleeve_axial"], normal_force(history))

    def cone_torque(history):
        names = history.phase_names()
        torque = np.zeros_like(history.time)
        for name in np.unique(names):
            samples = names == name
            q, v = history.positions[samples].T, history.velocities[samples].T
            for law in phases[name].force.pair_laws:
                if law.name == "cone":
                    # the law's second pair is (phi_s, phi_r): the ring takes minus its force
                    torque[samples] -= law.forces(history.time[samples], q, v)[0][1]
        return torque + history.multipliers["cone_stick"] - history.multipliers["cone_slip_prescribed"]

    def prescribed_slip_power(history):
        v = history.velocities
        power = np.abs(history.multipliers["cone_slip_prescribed"] * (v[:, PHIS] - v[:, PHIR]))
        return np.where(in_prescribed_slip(history), power, 0.0)

    return (
        OutputSeries("x_s", "m", lambda h: h.positions[:, XS], "sleeve axial position"),
        OutputSeries("x_r", "m", lambda h: h.positions[:, XR], "ring axial position"),
        OutputSeries("omega_s", "rad/s", lambda h: h.velocities[:, PHIS], "sleeve speed"),
        OutputSeries("omega_r", "rad/s", lambda h: h.velocities[:, PHIR], "ring speed"),
        OutputSeries("omega_g", "rad/s", lambda h: h.velocities[:, PHIG], "gear speed"),
        OutputSeries("shift_force", "N", shift_force, "actuator force on the sleeve"),
        OutputSeries("cone_normal_force", "N", lambda h: -h.multipliers["sleeve_ring_axial"]),
        OutputSeries("cone_torque", "N m", cone_torque, "torque of the cone on the ring"),
        OutputSeries(
            "index_torque",
            "N m",
            lambda h: laws.index_lever * normal_force(h),
            "largest torque the blocker chamfers hold",
        ),
        OutputSeries(
            "prescribed_slip_power", "W", prescribed_slip_power, "dissipation of problem C's prescribed cone slip"
        ),
    )
