"""Case sections shared by several kinds: cone, clearances, blocker, detent, oil, ring, simulation.

Field names carry their unit where it is not SI base (``_deg``, ``_rpm``,
``_mm``, ``_ms``, ``_mm2s``); attribute access by the stem gives SI values
(:class:`~exu_synchro.cases.base.CaseModel`). Every field is required: the
defaults live in the shipped case files with their provenance.
"""

from __future__ import annotations

import math
import warnings
from typing import Literal

from pydantic import model_validator

from ..physics import friction
from ..units import RPM_PER_RAD_S
from .base import CaseModel
from .limits import (
    MAX_END_TIME_MS,
    MAX_STEPS,
    ChamferAngleDeg,
    ClearanceMm,
    DurationMs,
    GearNumber,
    InertiaKgm2,
    LubricatedFriction,
    RingMassKg,
    SlidingForceN,
    SplashNms,
    SynchronizerRadiusM,
    TravelMm,
    VehicleSpeedKmh,
    bounded,
    limits_of,
)

__all__ = [
    "ConeHalfAngleDeg",
    "GearChange",
    "ConeWedgingWarning",
    "ConeFriction",
    "Cone",
    "Clearances",
    "Blocker",
    "Detent",
    "Oil",
    "RingBody",
    "Simulation",
    "CamSimulation",
    "ContactStepMs",
    "check_contact_step",
]

#: a cone half angle [deg]
ConeHalfAngleDeg = bounded(
    2.0, 30.0, "deg", "synchronizer cones have 5-10 deg; steeper ones lose the torque lever mu R / sin(alpha)"
)


class ConeWedgingWarning(UserWarning):
    """The cone would self-lock (mu >= tan alpha): it holds after the force is removed."""


class ConeFriction(CaseModel):
    """The friction cone as every synchronizer fidelity sees it: geometry and dry friction.

    A cone with ``mu >= tan(alpha)`` wedges (self-locks) and is refused unless
    ``allow_wedging``: the one wedging check of every case kind. The case that
    holds the cone warns of an allowed wedging cone with the cone's full path
    (:meth:`warn_if_wedging`).
    """

    mean_radius_m: SynchronizerRadiusM
    half_angle_deg: ConeHalfAngleDeg
    friction_coefficient: bounded(
        0.01, 0.5, "", "oil-lubricated cone linings (brass, molybdenum, carbon) run at 0.05-0.2"
    )
    regularization_speed_rpm: bounded(
        0.0, 100.0, "rpm", "v0 is a numerical device, far below the slip of a shift (100-3000 rpm)"
    )
    synchronized_speed_rpm: bounded(
        1e-4, 10.0, "rpm", "the slip counted as synchronized is a tiny part of a shift's slip"
    )
    allow_wedging: bool

    @property
    def torque_lever(self) -> float:
        """Dry cone torque per axial force [m]: mu R / sin(alpha)."""
        return friction.cone_torque_lever(self.friction_coefficient, self.mean_radius, self.half_angle)

    def _wedging_reason(self) -> str:
        return (
            f"mu = {self.friction_coefficient} >= tan(alpha) = {math.tan(self.half_angle):.3f}: "
            "the cone wedges (self-locks) and will not release"
        )

    @model_validator(mode="after")
    def _wedging(self):
        if friction.cone_wedges(self.friction_coefficient, self.half_angle) and not self.allow_wedging:
            raise ValueError(
                f"friction_coefficient: {self._wedging_reason()}; set allow_wedging = true to run it anyway"
            )
        return self

    def require_synchronizing(self, stall_slip: float, drag: float, path: str) -> None:
        """ValueError naming ``{path}.regularization_speed_rpm`` if the stall slip is above the synchronized speed.

        ``stall_slip`` [rad/s] is :func:`~exu_synchro.physics.friction.regularized_stall_slip` of the
        case's largest cone torque and its drag ``drag`` [N m]: below it the slip never falls, so
        the run would end at its time limit unsynchronized. The slip grows with ``v0``: the
        message gives the largest regularization speed that still synchronizes.
        """
        if stall_slip <= self.synchronized_speed:
            return
        stall_rpm = stall_slip * RPM_PER_RAD_S
        largest = self.regularization_speed_rpm * self.synchronized_speed_rpm / stall_rpm
        raise ValueError(
            f"{path}.regularization_speed_rpm: against the splash drag of {drag:.3g} N m the regularized cone "
            f"stalls at a slip of {stall_rpm:.3g} rpm > synchronized_speed_rpm {self.synchronized_speed_rpm:g}: "
            f"it never synchronizes; use at most {largest:.3g} rpm"
        )

    def warn_if_wedging(self, path: str) -> None:
        """Warn (:class:`ConeWedgingWarning`) of an allowed wedging cone; ``path`` is the cone's table in the file."""
        if friction.cone_wedges(self.friction_coefficient, self.half_angle):
            warnings.warn(f"{path}.friction_coefficient: {self._wedging_reason()}", ConeWedgingWarning, stacklevel=2)


class Cone(ConeFriction):
    """The cone with the oil film of seed 000 (Paffoni's laws need its contact length and grooving)."""

    contact_length_mm: bounded(1.0, 50.0, "mm", "cone friction widths b are 3-20 mm")
    groove_factor: bounded(0.01, 1.0, "", "Paffoni's C_gr: 1 for a smooth cone, about 0.1 for a grooved one")


class Clearances(CaseModel):
    initial_mm: ClearanceMm
    viscous_mm: ClearanceMm
    mixed_mm: ClearanceMm
    angular_deg: bounded(0.1, 30.0, "deg", "the ring's indexing play is about half a blocker tooth pitch (2-10 deg)")
    ring_axial_travel_mm: TravelMm

    @model_validator(mode="after")
    def _ordered(self):
        # the film phases close the gap from c_0 through c_vis to h_mix (1b -> 1d -> 1e) in this order
        if not self.initial_mm > self.viscous_mm > self.mixed_mm:
            raise ValueError(
                "viscous_mm: clearances must satisfy initial_mm > viscous_mm > mixed_mm "
                f"(got {self.initial_mm}, {self.viscous_mm}, {self.mixed_mm})"
            )
        return self


class Blocker(CaseModel):
    chamfer_mean_radius_m: SynchronizerRadiusM
    chamfer_angle_deg: ChamferAngleDeg
    chamfer_friction: LubricatedFriction
    clearance_to_engaging_teeth_mm: TravelMm

    @property
    def index_lever(self) -> float:
        """Index torque per axial force [m]: (1 - mu tan b)/(mu + tan b) R_ch (seed 000 eq. 3.24)."""
        return friction.blocker_index_lever(self.chamfer_friction, self.chamfer_angle, self.chamfer_mean_radius)

    @model_validator(mode="after")
    def _chamfer_slides(self):
        # mu tan(beta) >= 1: the chamfer is self-locking, the index lever is not positive
        if self.index_lever <= 0.0:
            raise ValueError(
                f"chamfer_friction: mu tan(beta) = {self.chamfer_friction * math.tan(self.chamfer_angle):.3f} "
                ">= 1: the chamfer self-locks and never turns the ring back"
            )
        return self


class Detent(CaseModel):
    spring_force_N: bounded(0.0, 2000.0, "N", "detents hold 20-300 N; 0 is no detent")
    angle_deg: bounded(1.0, 80.0, "deg", "detent grooves have flank angles of 10-60 deg")
    friction: LubricatedFriction
    release_law: Literal["spring_force", "groove_wedge"]

    @model_validator(mode="after")
    def _releasable(self):
        # the groove-wedge release force (tan + mu) / (1 - mu tan) is finite only while mu tan < 1
        if self.release_law == "groove_wedge" and self.friction * math.tan(math.radians(self.angle_deg)) >= 1.0:
            raise ValueError("friction: mu tan(angle) >= 1: the groove wedges and no force releases the detent")
        return self

    @property
    def release_force(self) -> float:
        """Axial force [N] that overcomes the detent."""
        if self.release_law == "spring_force":
            return self.spring_force_N
        tangent = math.tan(math.radians(self.angle_deg))
        return self.spring_force_N * (tangent + self.friction) / (1.0 - self.friction * tangent)


#: oil temperature [deg C]
_OIL_TEMPERATURE = bounded(-40.0, 150.0, "deg C", "gear-oil service range: cold start -40 C to a 150 C sump")


class Oil(CaseModel):
    """Gear oil; viscosity and temperatures stay in mm^2/s and deg C, the units Walther's law is written in."""

    # Walther's equation (ASTM D341), used to follow the temperature, holds from 2 mm^2/s up
    viscosity_mm2s: bounded(2.0, 20000.0, "mm^2/s", "Walther's law holds from 2; gear oils at cold start reach 1e4")
    temperature_C: _OIL_TEMPERATURE
    temperature_rise_C: bounded(0.0, 100.0, "K", "a shift heats the cone film by tens of kelvin at most")
    temperature_rise_time_ms: DurationMs
    density_kg_m3: bounded(600.0, 1200.0, "kg/m^3", "mineral and synthetic gear oils: 800-1000 kg/m^3")
    walther_slope: bounded(1.0, 10.0, "", "ASTM D341 slopes of mineral and synthetic oils are 2-5")

    @model_validator(mode="after")
    def _final_temperature(self):
        if not limits_of(_OIL_TEMPERATURE).contains(self.temperature_C + self.temperature_rise_C):
            raise ValueError(
                f"temperature_rise_C: the oil would end at {self.temperature_C + self.temperature_rise_C:g} C, "
                "above the 150 C of a gear-oil sump"
            )
        return self


class RingBody(CaseModel):
    """The synchronizer ring's mass, inertia and losses (shared by the generic and the detailed synchronizer)."""

    mass_kg: RingMassKg
    inertia_kgm2: InertiaKgm2
    sliding_friction_N: SlidingForceN
    splash_coefficient_Nms: SplashNms


class Simulation(CaseModel):
    """Step size, end time (a safety limit: a run still going fails with a message) and numerical damping.

    The estimated step count ``end_time / step_size`` is limited to
    :data:`~exu_synchro.cases.limits.MAX_STEPS` (every step is recorded: memory and wall time).
    """

    step_size_ms: bounded(1e-5, 10.0, "ms", "events and pin modes need steps below 1 ms; 1e-5 ms is 10 ns")
    end_time_ms: bounded(0.01, MAX_END_TIME_MS, "ms", "a gear shift lasts 0.1-1 s; a minute is beyond any shift")
    spectral_radius: bounded(0.0, 1.0, "", "generalized-alpha's numerical damping: 1 none, 0 the most")
    #: a run whose energy balance error exceeds this is retried with halved steps, then fails (1e-3 by default)
    energy_balance_tolerance: bounded(
        1e-9, 0.1, "", "relative residual of the energy balance; a run above 10 % is no result"
    ) = 1e-3

    @model_validator(mode="after")
    def _affordable(self):
        if self.step_size_ms >= self.end_time_ms:
            raise ValueError("step_size_ms: must be smaller than end_time_ms")
        steps = self.end_time_ms / self.step_size_ms
        if steps > MAX_STEPS:
            raise ValueError(
                f"step_size_ms: end_time_ms / step_size_ms = {steps:.3g} steps, more than {MAX_STEPS:.0e}: every "
                f"step is recorded (memory and wall time); use a step of at least "
                f"{self.end_time_ms / MAX_STEPS:.3g} ms or a shorter end time"
            )
        return self


#: the step at a change of flank contact state, below the run's step
ContactStepMs = bounded(1e-5, 1.0, "ms", "a pin striking its groove flank is in contact for ~10 us")


def check_contact_step(section):
    """Refuse a ``contact_step_size_ms`` that is not below the section's ``step_size_ms`` (it would never be taken)."""
    contact = section.contact_step_size_ms
    if contact is not None and contact >= section.step_size_ms:
        raise ValueError(
            f"contact_step_size_ms: must be smaller than step_size_ms ({section.step_size_ms:g} ms), which steps "
            "the stretches in which no flank contact opens or closes"
        )
    return section


class CamSimulation(Simulation):
    """:class:`Simulation` of a model with a pin in a cam groove, which may step its flank strikes finer.

    ``contact_step_size_ms`` (optional) is the step at every change of flank contact state (a pin node
    meeting or leaving a flank); ``step_size_ms`` then steps the rest
    (:mod:`exu_synchro.solvers.contact_steps`). Without it ``step_size_ms`` steps everything.
    """

    contact_step_size_ms: ContactStepMs | None = None

    @model_validator(mode="after")
    def _contact_step_below_step(self):
        return check_contact_step(self)


class GearChange(CaseModel):
    """The gears and vehicle speed of one shift (a gearshift case's gearbox, a duty-cycle line)."""

    from_gear: GearNumber
    to_gear: GearNumber
    vehicle_speed_kmh: VehicleSpeedKmh

    @model_validator(mode="after")
    def _different_gears(self):
        if self.from_gear == self.to_gear:
            raise ValueError("to_gear: must differ from from_gear")
        return self

    @property
    def label(self) -> str:
        return f"{self.from_gear}->{self.to_gear}"
