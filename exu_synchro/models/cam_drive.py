"""How the barrel cam turns: at constant speed (seed 003), or driven by a DC motor through its inertia.

Both drives give the groove centre ``s = h(theta)`` and its speed
``s' = h'(theta) theta'`` (:mod:`cam_fem.motion_laws`; held at the lift after
the rise, the dwell) to the flank law of the pin, and the end-of-rise
condition to the phase events.

:class:`ConstantSpeedCam`
    ``theta = omega t``: the cam is a kinematic input and adds no coordinate.
:class:`MotorDrivenCam`
    ``theta`` is one more generalized coordinate with the cam-side inertia
    ``J`` (cam + gears + motor rotor reflected through the reduction)::

        J theta'' = T(theta') - h'(theta) sum_i F_i,
        T(theta') = T_stall (1 - theta' / omega_no_load)

    where ``F_i`` are the flank forces on the pin nodes (+w, towards the gear).
    The reaction follows from the flank potential, which depends on
    ``s - w_i`` only: the flank force on the pin is ``F_i = -dV/dw_i`` and its
    generalized force on ``theta`` is ``-dV/dtheta = -h'(theta) sum_i F_i``,
    so the flank power on the pin, ``sum F_i w_i'``, and on the cam,
    ``-sum F_i s'``, cancel up to the flank contact's own storage and damping.
    The groove is a guide moved by ``theta`` (:meth:`MotorDrivenCam.motion`,
    the guide contacts' ``driver``, which react on it) and the torque line a
    compiled force (:meth:`MotorDrivenCam.compiled_forces`).
"""

from __future__ import annotations

import numpy as np

from cam_fem import motion_laws

from .phases import CompiledForce, Event

__all__ = ["ConstantSpeedCam", "MotorDrivenCam", "cam_drive"]


class ConstantSpeedCam:
    """The cam turning at a constant speed ``omega`` from ``theta = 0`` at ``t = 0`` (seed 003).

    Parameters
    ----------
    law : cam_fem.motion_laws.MotionLaw
        Groove lift over the rise.
    speed : float
        Cam speed [rad/s].
    """

    #: generalized coordinates the drive adds to the model, and their names
    coordinates = 0
    coordinate_names = ()
    #: the coordinate that moves the groove (none: time does)
    guide_driver = None

    def __init__(self, law, speed: float):
        self.law = law
        self.speed = float(speed)
        self.rise_time = law.rise_angle / self.speed

    def angles(self, t, q):
        """Cam angle [rad] at the times ``t`` (``q`` unused: the angle is prescribed)."""
        return self.speed * np.asarray(t, dtype=float)

    def speeds(self, t, v):
        """Cam speed [rad/s] at the times ``t``."""
        return np.full(np.shape(t), self.speed)

    def groove(self, t, q, v) -> tuple[float, float]:
        """Groove centre position and speed ``(s, s')`` at time ``t`` (held after the rise; ``t`` may be an array)."""
        return self.motion(t)[:2]

    def motion(self, t, ops=None):
        """Groove centre ``(s, s', s'')`` at ``t``: a :data:`~exu_synchro.models.guide_contacts.GuideMotion`.

        One formula for floats, arrays and compiled expressions (:class:`cam_fem.motion_laws.Operations`).
        """
        if ops is None:
            ops = motion_laws.SCALAR_OPS if isinstance(t, (int, float)) else motion_laws.ARRAY_OPS
        theta = self.speed * t
        lift, velocity, acceleration = self.law.kinematics(ops.maximum(theta, 0.0), ops)
        held = theta >= self.law.rise_angle
        return (
            ops.where(held, self.law.lift_total, lift),
            ops.where(held, 0.0, self.speed * velocity),
            ops.where(held, 0.0, self.speed**2 * acceleration),
        )

    def rise_progress(self, state) -> float:
        """Event function: negative during the rise, zero when it ends."""
        return state.t - self.rise_time

    def failure_events(self) -> tuple:
        return ()

    def compiled_forces(self, phases) -> tuple:
        """A prescribed cam applies no force of its own."""
        return ()

    def add_mass(self, mass: np.ndarray) -> None:
        """A prescribed cam adds no inertia to the model."""

    def set_initial_velocity(self, velocities: np.ndarray) -> None:
        """A prescribed cam has no velocity coordinate."""


class MotorDrivenCam:
    """The cam as a coordinate ``theta`` turned by a DC motor through the cam-side inertia.

    Parameters
    ----------
    law : cam_fem.motion_laws.MotionLaw
        Groove lift over the rise.
    index : int
        Position of ``theta`` among the generalized coordinates.
    inertia : float
        Cam-side inertia ``J`` [kg m^2]: cam, gears, and the rotor times the
        square of the reduction ratio.
    stall_torque : float
        Motor torque at zero speed, at the cam [N m].
    no_load_speed : float
        Cam speed at which the motor torque vanishes [rad/s].
    initial_speed : float
        Cam speed at the start of the shift [rad/s] (0: from rest).
    """

    coordinates = 1
    coordinate_names = ("theta_cam",)

    def __init__(
        self, law, index: int, inertia: float, stall_torque: float, no_load_speed: float, initial_speed: float
    ):
        self.law = law
        self.index = int(index)
        self.inertia = float(inertia)
        self.stall_torque = float(stall_torque)
        self.no_load_speed = float(no_load_speed)
        self.initial_speed = float(initial_speed)
        #: slope dT/dtheta' of the torque-speed line [N m s]
        self.torque_slope = -self.stall_torque / self.no_load_speed
        #: the cam angle moves the groove
        self.guide_driver = self.index

    def torque(self, speed):
        """Motor torque at the cam [N m] at cam speed ``speed`` (braking above the no-load speed)."""
        return self.stall_torque + self.torque_slope * np.asarray(speed, dtype=float)

    def angles(self, t, q):
        """Cam angle [rad] from the coordinates (one row per sample, or one state)."""
        return np.asarray(q, dtype=float)[..., self.index]

    def speeds(self, t, v):
        """Cam speed [rad/s] from the velocities."""
        return np.asarray(v, dtype=float)[..., self.index]

    def groove(self, t, q, v) -> tuple[float, float]:
        """``(h(theta), h'(theta) theta')``; the law holds 0 before and the lift after the rise.

        ``q``, ``v`` are state vectors or transposed histories (one column per sample).
        """
        theta = q[self.index]
        return self.law.lift(theta), self.law.velocity(theta) * v[self.index]

    def motion(self, theta, ops=None):
        """Groove centre over the cam angle, ``(h, h', h'')`` at ``theta``: the guide motion of the flanks.

        Derivatives in ``theta``; held at 0 before and at the lift after the rise. One formula for floats,
        arrays and compiled expressions (:class:`cam_fem.motion_laws.Operations`).
        """
        if ops is None:
            ops = motion_laws.SCALAR_OPS if isinstance(theta, (int, float)) else motion_laws.ARRAY_OPS
        return self.law.kinematics(theta, ops)

    def compiled_forces(self, phases) -> tuple:
        """The motor's torque line on ``theta`` in every one of ``phases``, as a compiled force named ``motor``."""

        def torque_line(q, v, ops=None):
            return (self.stall_torque + self.torque_slope * v[0],)

        return (CompiledForce((self.index,), torque_line, tuple(phases), "motor"),)

    def rise_progress(self, state) -> float:
        """Event function: the cam angle past the rise angle."""
        return float(state.q[self.index]) - self.law.rise_angle

    def failure_events(self) -> tuple:
        """The cam stalls when its speed falls through zero: the groove load beat the stall torque.

        Only a crossing counts (``check_at_entry=False``): a cam starting from
        rest has zero speed at the first phase's entry.
        """
        return (
            Event(
                "cam stalled",
                lambda state: -float(state.v[self.index]),
                None,
                check_at_entry=False,
                failure=f"the cam stalled: its speed fell to zero because the groove load torque "
                f"h'(theta) F on the cam exceeded the motor's stall torque of "
                f"{self.stall_torque:g} N m (a stronger motor or a larger reduction ratio is "
                f"needed)",
            ),
        )

    def add_mass(self, mass: np.ndarray) -> None:
        mass[self.index, self.index] = self.inertia

    def set_initial_velocity(self, velocities: np.ndarray) -> None:
        velocities[self.index] = self.initial_speed


def cam_drive(case, law, index: int):
    """The drive of a validated gearshift case; ``index`` is where ``theta`` goes if it is a coordinate."""
    cam = case.cam
    if cam.drive == "motor":
        motor = cam.motor
        return MotorDrivenCam(law, index, motor.inertia, motor.stall_torque, motor.no_load_speed, motor.initial_speed)
    return ConstantSpeedCam(law, cam.speed)
