"""The applied forces of the Harpoon-Shift model (seed 002): contacts, friction, motors, the pneumatic drive.

Coordinates ``q = (x_s, th_s, th_gb, th_g, th_m1, th_r, p)``: sleeve axial
position, sleeve-with-hub angle, gearbox output, dog gear, motor 1, guide
ring, and the cylinder's pressure state (its velocity is the chamber
pressure, :class:`~exu_synchro.models.pneumatic_actuator.PneumaticDrive`).
The couplings ``k1, c1`` (dog gear - motor 1) and ``k2, c2`` (sleeve -
gearbox output), the torque springs ``k_rg, c_rg`` (guide ring - dog gear) and
the bearing drag are constant linear parts (stiffness and damping matrices);
this module gives the rest, stage by stage:

* the cylinder force on ``x_s`` and the pressure rate (every stage);
* motor 1: a regularized Coulomb resistance ``-T_m1 s(w_m1)``; motor 2 on the
  gearbox output: ``-G (w_gb - w_gb0)``, a proportional speed controller;
* guide-ring chamfer (stage 2) and groove chamfer (stage 5): the kinematic
  chamfer constraint is a constraint of the phase; its friction ``mu F_N``
  opposes the sliding, with the normal force of the quasi-static axial
  balance ``F_N = F_a / (sin b + mu cos b)`` (seed 002 Appendix B, the
  sleeve's axial inertia left out there as in the seed);
* dog-gear head face (stages 3-4): friction torque ``mu_sg F_a R_m`` on the
  relative rotation of sleeve and dog gear (seed 002 eq. 19);
* IMPACT contacts (:func:`~exu_synchro.physics.impact_contact.impact_force`):
  prong flanks on the guide blocks (from the hole on) and on the groove's flat
  flank (from stage 6 on), ``T = N (K q^n + D(q) q')``, q the relative angle
  past first touch.

``F_a`` is the net cylinder force on the sleeve, floored at zero. Friction
signs are regularized (``1 - exp(-|v|/v0)``, :func:`~exu_synchro.physics.friction.regularized_coulomb`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics.friction import regularized_coulomb
from ..physics.impact_contact import impact_force
from ..units import RPM
from .jacobians import add_forward_difference_columns
from .pneumatic_actuator import PneumaticDrive

__all__ = ["COORDINATES", "XS", "THS", "THGB", "THG", "THM1", "THR", "PRESSURE", "Marks", "HarpoonLaws"]

COORDINATES = ("x_s", "theta_s", "theta_gb", "theta_g", "theta_m1", "theta_r", "pressure_state")
XS, THS, THGB, THG, THM1, THR, PRESSURE = range(7)

#: stages with the guide-block flank contact live (from the prong's first touch of a block flank on)
RING_CONTACT_PHASES = ("4f", "4", "5", "6", "6b", "7a", "7")
#: stages with the groove-flank contact live
GROOVE_CONTACT_PHASES = ("6", "6b", "7a", "7")
#: stages in which the prong rubs on the dog gear's head face
FACE_PHASES = ("3", "4")


@dataclass
class Marks:
    """Geometry fixed during a run: where the prong met the guide ring, and the lock-up time.

    ``ring_offset`` [rad]: the sleeve-to-ring angle at which a block face starts
    before the prong (``psi = th_s - th_r - ring_offset``), fixed when the prong
    reaches the guide ring; ``lockup_time`` [s].
    """

    ring_offset: float = 0.0
    lockup_time: float | None = None


class HarpoonLaws:
    """The applied forces of a validated :class:`~exu_synchro.cases.harpoon_shift.HarpoonShiftCase`."""

    def __init__(self, case, marks: Marks):
        self.case, self.marks = case, marks
        geometry = case.geometry
        self.drive = PneumaticDrive(case.actuator, piston=XS, pressure_state=PRESSURE)
        self.radius = geometry.contact_radius
        self.prongs = geometry.prong_count
        self.approach = geometry.approach_angle
        self.guide_slope = self.radius / math.tan(geometry.guide_chamfer_angle)
        self.groove_slope = self.radius / math.tan(geometry.groove_chamfer_angle)
        self.gearbox_speed = case.initial.sleeve_speed
        self.friction_speed = geometry.friction_regularization_rpm * RPM
        motors = case.motors
        self.motor_1 = (motors.motor_1_resistance_Nm, motors.motor_1_regularization_rpm * RPM)
        self.motor_2_gain = motors.motor_2_speed_gain_Nms
        # (K, n, c_max, q_1, law) of each IMPACT contact, the arguments of impact_force
        self.ring_law, self.groove_law = (
            (
                contact.stiffness_Nm_rad,
                contact.exponent,
                contact.max_damping_Nms,
                contact.full_damping_penetration,
                contact.damping_law,
            )
            for contact in (case.sleeve_ring_contact, case.sleeve_groove_contact)
        )

    # -- geometry -------------------------------------------------------------------------------------------

    def ring_angle(self, q) -> float:
        """``psi``: the prong's angle relative to the guide ring within the pitch where it met the ring [rad]."""
        return q[THS] - q[THR] - self.marks.ring_offset

    def groove_start(self) -> float:
        """Sleeve-to-gear angle at which the groove chamfer begins: the ring turned by the opening angle."""
        return self.marks.ring_offset + self.approach + self.case.geometry.opening_angle

    def groove_flank(self) -> float:
        """Sleeve-to-gear angle of first touch of the groove's flat flank."""
        return self.groove_start() + self.case.geometry.groove_chamfer

    # -- forces ---------------------------------------------------------------------------------------------

    def pressing_force(self, q, v) -> float:
        """``F_a``: the net cylinder force on the sleeve [N], floored at zero."""
        return max(float(self.drive.force(q, v)), 0.0)

    def _contact_torque(self, law, penetration, rate):
        return self.prongs * impact_force(float(penetration), float(rate), *law)[0]

    def components(self, phase: str, t: float, q, v) -> dict:
        """Generalized forces of every law acting in ``phase``, by name (7-vectors; without the drive)."""
        case, parts = self.case, {}
        motor = np.zeros(7)
        motor[THM1] = -regularized_coulomb(self.motor_1[0], float(v[THM1]), self.motor_1[1])
        parts["motor_1"] = motor
        controller = np.zeros(7)
        controller[THGB] = -self.motor_2_gain * (v[THGB] - self.gearbox_speed)
        parts["motor_2"] = controller
        mu = case.geometry.chamfer_friction
        if phase in ("2", "5"):
            if phase == "2":
                angle, other = case.geometry.guide_chamfer_angle, THR
            else:
                angle, other = case.geometry.groove_chamfer_angle, THG
            normal = self.pressing_force(q, v) / (math.sin(angle) + mu * math.cos(angle))
            sliding = regularized_coulomb(mu, float(v[THS] - v[other]), self.friction_speed) * normal
            chamfer = np.zeros(7)
            chamfer[XS] = -sliding * math.cos(angle)
            chamfer[THS] = -sliding * math.sin(angle) * self.radius
            chamfer[other] = sliding * math.sin(angle) * self.radius
            parts["chamfer_friction"] = chamfer
        if phase in FACE_PHASES:
            mu_face = case.geometry.face_friction
            torque = regularized_coulomb(mu_face, float(v[THS] - v[THG]), self.friction_speed)
            torque *= self.pressing_force(q, v) * self.radius
            face = np.zeros(7)
            face[THS], face[THG] = -torque, torque
            parts["face_friction"] = face
        if phase in RING_CONTACT_PHASES:
            torque = self._contact_torque(self.ring_law, self.ring_angle(q) - self.approach, v[THS] - v[THR])
            ring = np.zeros(7)
            ring[THS], ring[THR] = -torque, torque
            parts["ring_contact"] = ring
        if phase in GROOVE_CONTACT_PHASES:
            torque = self._contact_torque(self.groove_law, q[THS] - q[THG] - self.groove_flank(), v[THS] - v[THG])
            groove = np.zeros(7)
            groove[THS], groove[THG] = -torque, torque
            parts["groove_contact"] = groove
        return parts

    def mechanical_force(self, phase: str, t: float, q, v) -> np.ndarray:
        """Sum of :meth:`components` (everything but the cylinder)."""
        return sum(self.components(phase, t, q, v).values())

    def force(self, phase: str, t: float, q, v) -> np.ndarray:
        """All applied forces of ``phase``, the cylinder's force and the pressure rate included."""
        return self.drive.add_force(t, q, v, self.mechanical_force(phase, t, q, v))

    def jacobian(self, phase: str, t: float, q, v):
        """``(dQ/dq, dQ/dv)``: the cylinder's analytic part plus forward differences of the contacts and friction."""
        d_q, d_v = np.zeros((7, 7)), np.zeros((7, 7))
        self.drive.add_jacobian(t, q, v, d_q, d_v)
        add_forward_difference_columns(
            lambda q_, v_: self.mechanical_force(phase, t, q_, v_), q, v, range(7), slice(None), d_q, d_v
        )
        return d_q, d_v

    def powers(self, phase: str, t: float, q, v) -> dict:
        """Named powers [W] of the applied forces; contacts split into elastic and damping parts."""
        powers = {key: float(value) for key, value in self.drive.powers(t, q, v).items()}
        for name, force in self.components(phase, t, q, v).items():
            powers[name] = float(force @ v)
        for name, law, penetration, rate in self._contact_states(phase, q, v):
            elastic = -self.prongs * law[0] * max(penetration, 0.0) ** law[1] * rate
            powers[name + "_damping"] = powers.pop(name) - elastic
            powers[name + "_elastic"] = elastic
        return powers

    def _contact_states(self, phase, q, v):
        if phase in RING_CONTACT_PHASES:
            yield "ring_contact", self.ring_law, self.ring_angle(q) - self.approach, v[THS] - v[THR]
        if phase in GROOVE_CONTACT_PHASES:
            yield (
                "groove_contact",
                self.groove_law,
                q[THS] - q[THG] - self.groove_flank(),
                v[THS] - v[THG],
            )

    def contact_torques(self, phase: str, q, v) -> tuple[float, float]:
        """``(ring, groove)``: the IMPACT torques of the prongs on the guide ring and on the dog gear [N m]."""
        torques = {
            name: self._contact_torque(law, depth, rate) for name, law, depth, rate in self._contact_states(phase, q, v)
        }
        return torques.get("ring_contact", 0.0), torques.get("groove_contact", 0.0)
