"""The robotized gear shift of seed 003 as one phase model, for either synchronizer fidelity.

:func:`build_gearshift_model` assembles the shared parts
(:class:`~exu_synchro.models.gearshift_parts.GearshiftParts`), the fidelity's
phases before the dog teeth (:data:`FIDELITIES`), the meshing phases
(:mod:`exu_synchro.models.meshing`) and the cam drive's failure events, and
declares the series and constants its results are made of
(:func:`gearshift_outputs`), so that the post-processing never calls back
into the builder.
"""

from __future__ import annotations

import numpy as np

from cam_fem import wear

from .detailed import Seed000Synchronizer
from .gearshift_parts import GearshiftParts, force_phase
from .lockup import LockupSynchronizer
from .meshing import MeshingState, add_cam_failures, initial_tooth_offset, meshing_phases
from .phases import OutputSeries, OutputValue, PhaseModel, once_per_history

__all__ = [
    "FIDELITIES",
    "gearshift_parts",
    "build_gearshift_model",
    "gearshift_outputs",
    "groove_kinematics",
    "GROOVE_KINEMATICS_UNITS",
]

#: ``synchronizer.fidelity`` -> the synchronizer part of the shift
FIDELITIES = {"simple": LockupSynchronizer, "detailed": Seed000Synchronizer}


def gearshift_parts(case) -> GearshiftParts:
    """The parts of a validated gearshift case, with the synchronizer of its fidelity."""
    return GearshiftParts(case, FIDELITIES[case.synchronizer.fidelity])


def build_gearshift_model(case, parts: GearshiftParts | None = None) -> PhaseModel:
    """Build the phase model of a validated :class:`~exu_synchro.cases.gearshift.GearshiftCase` (from its
    ``parts`` if already built: :func:`gearshift_parts`)."""
    parts = parts or gearshift_parts(case)
    synchronizer = parts.synchronizer
    n = parts.size
    marks = MeshingState()
    rise_over = parts.cam.rise_progress
    force_function, jacobian_function = parts.phase_laws(marks)
    constraints, phases = meshing_phases(parts, marks, force_function, jacobian_function, rise_over)
    synchronizer.add_phases(constraints, phases, marks, force_function, jacobian_function, rise_over)
    add_cam_failures(phases, parts)
    mass, stiffness, damping = parts.matrices()
    initial_velocities = np.zeros(n)
    synchronizer.initial_velocities(initial_velocities)
    parts.cam.set_initial_velocity(initial_velocities)
    names = (
        [f"pin_{i}" for i in range(parts.n_pin)]
        + list(synchronizer.coordinate_names)
        + list(parts.cam.coordinate_names)
    )
    outputs, values = gearshift_outputs(parts)
    return PhaseModel(
        coordinate_names=names,
        mass_matrix=mass,
        initial_positions=np.zeros(n),
        initial_velocities=initial_velocities,
        constraints=constraints,
        phases=phases,
        initial_phase=synchronizer.initial_phase,
        end_time=case.simulation.end_time,
        stiffness_matrix=stiffness,
        damping_matrix=damping,
        contacts=parts.flank_contacts(),
        compiled_forces=synchronizer.compiled_forces() + parts.compiled_cam_forces(phases),
        power_terms=lambda t, q, v, phase: parts.powers(force_phase(phase), t, q, v, marks),
        stacked_power_terms=parts.stacked_power_terms,
        outputs=outputs,
        values=values,
        report_phases=synchronizer.report_phases,
    )


def groove_kinematics(law, cam_speed: float) -> dict:
    """Exact kinematics of a groove law at a cam speed (no simulation).

    Parameters
    ----------
    law : cam_fem.motion_laws.MotionLaw
    cam_speed : float
        [rad/s]; a motor-driven cam is taken at its no-load speed, the most it
        reaches (:attr:`~exu_synchro.cases.gearshift.GearshiftCase.cam_speed`).

    Returns
    -------
    dict
        ``law_continuity`` (highest continuous derivative of the lift: 0 for
        the constant-speed law, whose velocity steps at both ends of the rise),
        ``groove_velocity_step`` (largest of those steps [m/s]; 0 for C1 and
        smoother laws) and ``peak_groove_acceleration`` [m/s^2] over the rise
        (regular part; a velocity step adds an impulse on top).
    """
    steps = [abs(jump) for _, jump in law.velocity_jumps()]
    return {
        "law_continuity": int(law.continuity),
        "groove_velocity_step": cam_speed * max(steps, default=0.0),
        "peak_groove_acceleration": cam_speed**2 * law.peak_acceleration,
    }


#: the keys of :func:`groove_kinematics` and their units
GROOVE_KINEMATICS_UNITS = {"law_continuity": "-", "groove_velocity_step": "m/s", "peak_groove_acceleration": "m/s^2"}


def _schematic_geometry(parts: GearshiftParts) -> dict:
    """The sizes :mod:`exu_synchro.report.shift_scene` draws the mechanism with [m, rad]."""
    case, teeth = parts.case, parts.teeth
    return {
        "cam_radius": case.cam.radius,
        "pin_radius": case.pin.radius,
        "pin_backlash": case.pin.backlash,
        "pin_free_length": case.pin.free_length,
        "pin_engaged_length": case.pin.engaged_length,
        "tooth_pitch": teeth.pitch_m,
        "tooth_backlash": teeth.backlash_m,
        "tip_angle": teeth.tip_angle_rad,
        "impact_radius": teeth.impact_radius_m,
        "tooth_offset_at_meshing": initial_tooth_offset(case, teeth.pitch_m),
    }


def gearshift_outputs(parts: GearshiftParts):
    """The result series and constants of a gearshift model: ``(outputs, values)``.

    Every series is a function of the history alone (:class:`~exu_synchro.models.phases.OutputSeries`).
    """
    pin, cam, law = parts.pin, parts.cam, parts.law
    engaged = pin.engaged_nodes
    first_engaged = pin.dof_index(int(engaged[0]), "w")
    radii = pin.node_radii(parts.case.cam.radius)

    groove, node_loads = parts.history_groove, parts.history_node_loads

    @once_per_history
    def total_loads(history):
        drive, back = node_loads(history)
        return drive + back

    @once_per_history
    def contact_force(history):
        drive, back = node_loads(history)
        return drive.sum(axis=1) - back.sum(axis=1)

    @once_per_history
    def cam_speed(history):
        return cam.speeds(history.time, history.velocities)

    @once_per_history
    def rise_angle(history):
        """Cam angle held in the rise (the groove point in contact stays at the end of the rise after it)."""
        return np.clip(cam.angles(history.time, history.positions), 0.0, law.rise_angle)

    def cone_torque(history):
        synchronizer = parts.synchronizer
        t, q, v = history.time, history.positions, history.velocities
        torque = np.zeros(t.size)
        # the samples of each engine phase, by the index of its records (comparing names sample by sample costs more)
        records = {}
        for index, record in enumerate(history.phases):
            records.setdefault(record.name, []).append(index)
        for name, indices in records.items():
            rows = np.flatnonzero(np.isin(history.phase_index, indices))
            if not rows.size:
                continue  # a phase of zero duration has no sample
            if synchronizer.stacked_laws:
                torque[rows] = synchronizer.cone_torque_on_gear(force_phase(name), t[rows], q[rows].T, v[rows].T)
            else:
                torque[rows] = [synchronizer.cone_torque_on_gear(force_phase(name), t[i], q[i], v[i]) for i in rows]
        return torque

    outputs = [
        OutputSeries("cam_angle", "rad", lambda h: cam.angles(h.time, h.positions)),
        OutputSeries("cam_speed", "rad/s", cam_speed),
        OutputSeries("groove_lift", "m", lambda h: groove(h)[0]),
        OutputSeries("groove_speed", "m/s", lambda h: groove(h)[1]),
        # torque the groove load puts on the cam, h'(theta) sum F (what a drive must deliver)
        OutputSeries("cam_load_torque", "N m", lambda h: law.velocity(rise_angle(h)) * contact_force(h)),
        OutputSeries(
            "pin_speed", "m/s", lambda h: h.velocities[:, first_engaged], "speed of the first engaged pin node"
        ),
        OutputSeries("sleeve_position", "m", lambda h: h.positions[:, parts.xs]),
        OutputSeries("sleeve_speed", "m/s", lambda h: h.velocities[:, parts.xs]),
        OutputSeries("pin_contact_force", "N", contact_force, "drive-flank minus return-flank load"),
        OutputSeries("fork_force", "N", lambda h: parts.fork_force(h.positions.T, h.velocities.T)),
        OutputSeries("gear_relative_speed", "rad/s", lambda h: parts.relative_gear_speed(h.velocities)),
        OutputSeries("cone_torque", "N m", cone_torque),
        OutputSeries(
            "node_loads",
            "N",
            lambda h: total_loads(h)[:, engaged],
            "drive + return flank load per engaged node, shape (N, nodes)",
        ),
        OutputSeries(
            "pin_line_loads",
            "N/m",
            lambda h: pin.line_loads(np.maximum(total_loads(h), 0.0)),
            "line load per pin node, shape (N, all nodes); the momentary pull of a flank damper as a "
            "node leaves it presses nothing",
        ),
        OutputSeries(
            "pin_sliding_speeds",
            "m/s",
            lambda h: wear.sliding_speed(law, rise_angle(h), cam_speed(h), radii),
            "sliding speed of every pin node on the groove, shape (N, all nodes)",
        ),
        OutputSeries("cam_angle_in_rise", "rad", rise_angle),
        *(
            OutputSeries(
                f"pin_w_{node}",
                "m",
                lambda h, dof=dof: h.positions[:, dof],
                f"axial displacement of pin node {node} (0: the fork end; the animation draws the pin's bending)",
            )
            for node, dof in enumerate(pin.w_dofs)
        ),
    ]
    if parts.case.cam.drive == "motor":
        outputs.append(OutputSeries("motor_torque", "N m", lambda h: cam.torque(cam_speed(h))))
    kinematics = groove_kinematics(law, parts.case.cam_speed)
    values = (
        OutputValue("engaged_nodes", "-", engaged, "indices of the engaged pin nodes"),
        OutputValue(
            "node_positions", "m", pin.node_positions()[engaged], "engaged nodes' distances from the groove entrance"
        ),
        OutputValue(
            "speed_difference", "rad/s", float(parts.speed_difference), "gear minus sleeve speed before the shift"
        ),
        OutputValue("reflected_inertia", "kg m^2", float(parts.gear_inertia)),
        OutputValue("geometry", "m, rad", _schematic_geometry(parts), "sizes of the animation's schematic"),
    ) + tuple(
        OutputValue(key, GROOVE_KINEMATICS_UNITS[key], value, "exact kinematics of the groove law")
        for key, value in kinematics.items()
    )
    return tuple(outputs), values
