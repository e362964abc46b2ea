"""The applied-force laws of seed 001's self-energizing synchronizer: films, cones, boost, plunger, teeth, drive.

Coordinates ``q = (x_s, x_r, phi_o, phi_g[, pressure state])``: sleeve (with
fork and piston) axial position, ring-package axial position, outer-ring
angle, clutch-gear angle (the hub is grounded, so the gear turns at the
relative speed, seed 001); with the pneumatic cylinder, a pressure state whose
velocity is the chamber pressure (:mod:`exu_synchro.models.pneumatic_actuator`).

Reading of the seed (its equations were lost; docs/self_energizing.md):

* two cone pairs (outer/intermediate, intermediate/inner) of equal geometry
  under the same axial force ``F_n``; each carries ``T`` between the gear and
  its ring, both brake the gear (``-2T``); the outer ring's ``T`` is held by
  the blocking teeth, the inner ring's turns the claw plate, whose ramps give
  the boost ``F_b = k |T|`` (``k = tan(gamma)/r``) up to the spring force at
  the claw plate's stop (:func:`~exu_synchro.physics.disc_spring.ramp_boost_force`);
  once synchronized, the sleeve turns the outer ring back and the gear follows
  on the stuck cone (or the outer cone slips, if it must carry more than it
  can), the inner ring following freely (the ramps bear one way); the boost is
  then zero;
* the films of the two pairs are in series: each has the gap ``h = h_0 -
  x_r/2`` and closes at ``x_r'/2``; Paffoni's squeeze force and shear torque
  (:mod:`exu_synchro.physics.friction`), mixed friction blended by
  ``s = 1 - h/h_mix`` as in seed 000;
* quasi-static cone load in the mixed and dry regimes: ``F_n = F_d + F_b``
  with the drive force ``F_d`` (the seed-000 simplification: exact where the
  sleeve and rings are held, as in synchronization). With ``F_b = k ((1 - s)
  |T_v| + s c |mu| F_n)``, ``c = R / sin(alpha)``, the loop solves to ``F_n =
  (F_d + k (1 - s) |T_v|) / (1 - k s c |mu|)`` (capped boost: ``F_d + F_b,max``);
* the plunger holds the sleeve on the ring until the cone has closed and the
  force through it reaches its release force; while the sleeve slides over it
  the plunger presses the ring with that force and resists the sleeve with it;
* the sleeve teeth meet the clutch-gear teeth through one equivalent
  Kelvin-Voigt contact with modified Coulomb friction (all teeth in parallel,
  :mod:`exu_synchro.physics.tooth_contact`), the gear's roof of chamfers
  against the sleeve tooth's centre point (the two teeth's widths summed);
* rigid fork; the blocking and ramp teeth are rigid (constraints and the
  quasi-static boost); no ring inertia besides the outer ring's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..physics import friction
from ..physics.disc_spring import ramp_boost_force, ramp_gain
from ..physics.tooth_contact import kelvin_voigt_force, modified_coulomb, pointed_tooth_penetration
from .pneumatic_actuator import PneumaticDrive
from .synchronizer_laws import OilViscosity

__all__ = [
    "COORDINATES",
    "XS",
    "XR",
    "PHIO",
    "PHIG",
    "PRESSURE",
    "TableDrive",
    "make_drive",
    "drive_force",
    "SelfEnergizingLaws",
    "CONE_REGIME",
]

COORDINATES = ("x_s", "x_r", "phi_o", "phi_g")
XS, XR, PHIO, PHIG, PRESSURE = range(5)
#: tanh width [m/s] of the sleeve's axial Coulomb sliding friction (as seed 000's sliding laws)
SLIDING_REGULARIZATION_M_S = 1e-4
#: the cone's regime in each engine phase: "" (no load), "film", "mixed", "dry"
CONE_REGIME = {
    "ff1": "film",
    "presync": "film",
    "boost": "mixed",
    "boost_held": "dry",
    "boost_slide": "dry",
    "sync": "dry",
    "disengaged_slip": "release",
}
#: engine phases in which the boost teeth bear on the claw plate (the sleeve is past its first free flight)
BOOST_PHASES = ("presync", "boost", "boost_held", "boost_slide", "sync")
#: engine phases in which the sleeve teeth can touch the clutch-gear teeth
TOOTH_PHASES = ("bump", "engage")


@dataclass(frozen=True)
class TableDrive:
    """A shift force ``F(t)`` from a table (piecewise linear, held after its last point) on the sleeve."""

    times: tuple
    forces: tuple
    piston: int = XS

    def force(self, t, q=None, v=None):
        """The table force [N] at ``t`` (float or array)."""
        value = np.interp(t, self.times, self.forces)
        return float(value) if np.ndim(value) == 0 else value

    def add_force(self, t, q, v, total):
        total[self.piston] += self.force(t)
        return total

    def add_jacobian(self, t, q, v, d_q, d_v):
        """The force depends on time only."""

    def powers(self, t, q, v) -> dict:
        return {"shift_force": self.force(t) * v[self.piston]}

    def outputs(self) -> tuple:
        return ()


def make_drive(case):
    """The sleeve's drive of a case: its pneumatic cylinder (on ``x_s``, pressure state 4) or its force table."""
    if case.actuator is not None:
        return PneumaticDrive(case.actuator, XS, PRESSURE)
    return TableDrive(tuple(case.shift_force.time), tuple(case.shift_force.force_N))


def drive_force(drive, t, q, v) -> float:
    """The net force [N] the drive puts on the sleeve."""
    if isinstance(drive, PneumaticDrive):
        return drive.force(q, v)
    return drive.force(t)


@dataclass
class SelfEnergizingLaws:
    """The laws of one case in SI, shared by all phases; ``direction`` is the sign of the initial gear speed."""

    case: object
    drive: object = None
    direction: float = field(init=False)

    def __post_init__(self):
        case = self.case
        if self.drive is None:
            self.drive = make_drive(case)
        self.direction = math.copysign(1.0, case.clutch_gear.initial_speed)
        cone = case.cone
        self.radius, self.alpha, self.mu, self.v0 = (
            cone.mean_radius,
            cone.half_angle,
            cone.friction_coefficient,
            cone.regularization_speed,
        )
        self.h0, self.h_mix = case.clearances.initial, case.clearances.mixed
        self.film_force_coefficient = float(
            friction.squeeze_film_force(1.0, 1.0, self.alpha, self.radius, cone.contact_length, 1.0, cone.groove_factor)
        )
        self.film_torque_coefficient = float(
            friction.viscous_drag_torque(1.0, self.radius, cone.contact_length, 1.0, 1.0)
        )
        claw = case.claw_plate
        self.boost = claw.boost
        self.ramp = ramp_gain(claw.ramp_angle, claw.ramp_radius) if claw.boost else 0.0
        self.boost_limit = case.boost_limit
        self.spring = case.disc_spring.spring
        self.sliding = case.sleeve.sliding_friction
        self.release_force = case.sleeve.plunger_release_force
        gear = case.clutch_gear
        self.drag = self.direction * gear.drag_torque
        self.tooth_radius = gear.tooth_mean_radius
        self.pitch = 2.0 * math.pi * gear.tooth_mean_radius / gear.teeth
        self.half_width = gear.tooth_half_width
        self.tooth_chamfer = gear.chamfer_angle
        self.tip = gear.tip_distance
        self.chamfer_length = gear.tooth_half_width / math.tan(gear.chamfer_angle)
        self.offset0 = self.direction * gear.initial_offset * gear.tooth_mean_radius
        teeth = case.sleeve_teeth
        self.contact = (teeth.contact_stiffness, teeth.contact_damping, teeth.friction_coefficient)
        self.transition = teeth.friction_transition_speed
        self._viscosity = OilViscosity(self.case.oil)

    # -- oil and films --------------------------------------------------------------------------------------
    def dynamic_viscosity(self, t: float) -> float:
        """Oil dynamic viscosity [Pa s]; the temperature rises linearly over the stated time (Walther's law)."""
        return self._viscosity(t)

    def gap(self, q) -> float:
        """Film thickness of each cone pair [m]: the two films in series close by half the package travel each."""
        return self.h0 - 0.5 * q[XR]

    def slip(self, v) -> float:
        """Slip of the cones [rad/s]: gear against outer ring (the inner ring is held by the claw plate)."""
        return v[PHIG] - v[PHIO]

    def dry_lever(self, slip: float) -> float:
        """``|mu(slip)| R / sin(alpha)`` [m] with the regularized Coulomb law of seed 003 eq. 21."""
        return abs(friction.regularized_coulomb(self.mu, slip, self.v0)) * self.radius / math.sin(self.alpha)

    # -- the cone package -------------------------------------------------------------------------------------
    def cone(self, phase: str, t: float, q, v) -> tuple:
        """``(film force on the ring [N], outer-pair torque, inner-pair torque [N m], cone load [N], boost [N])``.

        A pair's torque has the sign of its slip (it brakes the gear); the
        boost is 0 outside :data:`BOOST_PHASES` and without boost. Until the
        outer ring is turned back both pairs slip alike. Turned back
        (disengaged), the gear follows the outer ring on the stuck cone (a
        constraint), or, when that needs more than the cone carries (regime
        ``"release"``), the outer pair slips under the sleeve's push on the
        chamfers; the inner ring then turns freely with the gear (the claw
        plate's ramps bear one way only), so the inner pair carries nothing.
        """
        regime = CONE_REGIME.get(phase, "")
        if not regime:
            return 0.0, 0.0, 0.0, 0.0, 0.0
        if regime == "release":
            load = self.pushing_force(t, q, v)
            return 0.0, self.dry_torque(self.slip(v), load), 0.0, load, 0.0
        slip = self.slip(v)
        eta = self.dynamic_viscosity(t)
        boosting = self.boost and phase in BOOST_PHASES
        if regime == "film":
            gap = self.gap(q)
            film = self.film_force_coefficient * eta * 0.5 * v[XR] / gap**3
            torque = self.film_torque_coefficient * eta * slip / gap
            return film, torque, torque, 0.0, self.boost_force(torque) if boosting else 0.0
        share = friction.mixed_friction_share(self.gap(q), self.h_mix) if regime == "mixed" else 1.0
        film = (1.0 - share) * self.film_force_coefficient * eta * 0.5 * v[XR] / self.h_mix**3
        viscous = (1.0 - share) * self.film_torque_coefficient * eta * slip / self.h_mix
        lever = self.dry_lever(slip)
        if phase == "boost_slide":
            # the plunger presses the ring with its release force while the sleeve slides over it
            load = self.release_force
            torque = viscous + math.copysign(share * lever * load, slip)
            return film, torque, torque, load, self.boost_force(torque) if boosting else 0.0
        pushing = self.pushing_force(t, q, v)
        gain = self.ramp if boosting else 0.0
        load = (pushing + gain * abs(viscous)) / (1.0 - gain * share * lever)
        boost = load - pushing
        if boost > self.boost_limit:
            boost, load = self.boost_limit, pushing + self.boost_limit
        torque = viscous + math.copysign(share * lever * load, slip)
        return film, torque, torque, load, boost

    def pushing_force(self, t: float, q, v) -> float:
        """The drive's push on the sleeve less its sliding friction [N] (not below 0)."""
        sliding = self.sliding * math.tanh(v[XS] / SLIDING_REGULARIZATION_M_S)
        return max(drive_force(self.drive, t, q, v) - sliding, 0.0)

    def cone_capacity(self, load: float) -> float:
        """Largest torque one dry cone pair carries under ``load`` [N m]: ``mu R F / sin(alpha)``."""
        return self.mu * self.radius * load / math.sin(self.alpha)

    def dry_torque(self, slip: float, load: float) -> float:
        """Dry torque of one cone pair [N m] with the sign of its slip (regularized Coulomb)."""
        return friction.regularized_coulomb(self.mu, slip, self.v0) * self.radius * load / math.sin(self.alpha)

    def boost_force(self, torque: float) -> float:
        """Quasi-static boost [N] of a claw-plate torque (0 without boost)."""
        if not self.boost:
            return 0.0
        return min(abs(torque) * self.ramp, self.boost_limit)

    def claw_plate_travel(self, boost: float) -> float:
        """Backward travel [m] of the claw plate at a boost force (0 while the spring's preload holds it)."""
        case = self.case
        if not self.boost:
            return 0.0
        return ramp_boost_force(
            boost / self.ramp,
            case.claw_plate.ramp_angle,
            case.claw_plate.ramp_radius,
            self.spring,
            case.disc_spring.preload_travel,
            case.claw_plate.largest_backward_travel,
        )[1]

    # -- the teeth --------------------------------------------------------------------------------------------
    def tooth_offset(self, q) -> float:
        """Tangential distance [m] of a sleeve tooth from the nearest gear tooth's centre line."""
        position = self.offset0 - self.tooth_radius * q[PHIG]
        return (position + 0.5 * self.pitch) % self.pitch - 0.5 * self.pitch

    def tooth_contact(self, q, v) -> tuple:
        """``(normal force, friction force, penetration, (Q_xs, Q_phig))`` of the sleeve teeth on the gear."""
        depth, d_axial, d_offset = pointed_tooth_penetration(
            q[XS] - self.tip, self.tooth_offset(q), self.half_width, self.tooth_chamfer
        )
        if depth <= 0.0:
            return 0.0, 0.0, 0.0, (0.0, 0.0)
        stiffness, damping, mu = self.contact
        offset_rate = -self.tooth_radius * v[PHIG]
        rate = d_axial * v[XS] + d_offset * offset_rate
        normal = kelvin_voigt_force(depth, rate, stiffness, damping)[0]
        # tangent of the face: the normal turned by 90 degrees
        tangent_axial, tangent_offset = d_offset, -d_axial
        sliding = tangent_axial * v[XS] + tangent_offset * offset_rate
        friction_force = -modified_coulomb(sliding, mu, self.transition) * normal
        axial = -normal * d_axial + friction_force * tangent_axial
        offset_force = -normal * d_offset + friction_force * tangent_offset
        return normal, friction_force, depth, (axial, -self.tooth_radius * offset_force)

    # -- generalized forces and powers ------------------------------------------------------------------------
    def components(self, phase: str, t: float, q, v) -> dict:
        """Named generalized forces on ``(x_s, x_r, phi_o, phi_g)`` besides the drive; they sum to :meth:`force`."""
        film, outer, inner, _, boost = self.cone(phase, t, q, v)
        plunger = self.release_force if phase == "boost_slide" else 0.0
        contact = self.tooth_contact(q, v)[3] if phase in TOOTH_PHASES else (0.0, 0.0)
        return {
            "sliding": (-self.sliding * math.tanh(v[XS] / SLIDING_REGULARIZATION_M_S), 0.0, 0.0, 0.0),
            "film_squeeze": (0.0, -film, 0.0, 0.0),
            "cone": (0.0, 0.0, outer, -outer - inner),
            "boost": (boost, 0.0, 0.0, 0.0),
            "plunger": (-plunger, plunger, 0.0, 0.0),
            "drag": (0.0, 0.0, 0.0, self.drag),
            "tooth_contact": (contact[0], 0.0, 0.0, contact[1]),
        }

    def force(self, phase: str, t: float, q, v) -> np.ndarray:
        """Generalized forces on the four mechanical coordinates (without the drive)."""
        return np.sum(np.array(list(self.components(phase, t, q, v).values())), axis=0)

    def powers(self, phase: str, t: float, q, v) -> dict:
        """Power [W] of every force group (``components . v``); the drive's are added by the model."""
        speeds = np.asarray(v[:4], dtype=float)
        return {name: float(np.dot(forces, speeds)) for name, forces in self.components(phase, t, q, v).items()}
