"""Schema of ``kind = "self_energizing"`` case files: the self-energizing triple-cone synchronizer of seed 001.

Units by suffix, SI values by the stem (:mod:`exu_synchro.cases.base`). Every
field is required: the values live in ``cases/self_energizing_11to9.toml``
with their provenance. The sleeve is driven either by the pneumatic cylinder
(``[actuator]``, :class:`~exu_synchro.cases.pneumatics.PneumaticActuator`) or
by a force table (``[shift_force]``), exactly one of them. Refused besides the
ranges: a ramp angle whose boost loop self-locks, a disc spring that flattens
before the claw plate reaches its stop, a disc too steep for a unique travel,
a blocker that gives way before synchronization, and a drive too weak to pass
the plunger or to synchronize against the drag.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import model_validator

from ..physics import friction
from ..physics.disc_spring import MONOTONIC_HEIGHT_RATIO, DiscSpring, ramp_gain
from .base import CaseModel
from .limits import (
    CaseName,
    ChamferAngleDeg,
    ClearanceMm,
    Description,
    InertiaKgm2,
    LubricatedFriction,
    RingMassKg,
    ShaftSpeedRpm,
    SleeveMassKg,
    SlidingForceN,
    SynchronizerRadiusM,
    TravelMm,
    bounded,
)
from .pneumatics import PneumaticActuator
from .sections import Cone, Oil, Simulation
from .synchronizer import ShiftForceTable

__all__ = ["SelfEnergizingCase", "MIN_STEPS_PER_CONTACT_PERIOD"]

#: steps of the fixed Exudyn step per period of the sleeve on the gear-tooth contact stiffness: the bounces
#: of the double bump must be resolved (measured on the shipped case: 25 steps per period change the stage
#: durations by less than 0.1 ms against 50)
MIN_STEPS_PER_CONTACT_PERIOD = 20

_Count = bounded(1, 200, "", "synchronizer parts have 1 to about 100 teeth", integer=True)


class Sleeve(CaseModel):
    """Sleeve with fork (and piston rod): one rigid body moving axially (the hub is grounded)."""

    mass_kg: SleeveMassKg
    sliding_friction_N: SlidingForceN
    free_flight_mm: TravelMm
    plunger_release_force_N: bounded(1.0, 5000.0, "N", "plunger detents give way at 50-1000 N")
    plunger_travel_mm: TravelMm


class Rings(CaseModel):
    """The ring package (outer, intermediate, inner ring) moving axially, and the outer ring's inertia."""

    mass_kg: RingMassKg
    outer_inertia_kgm2: InertiaKgm2


class Clearances(CaseModel):
    """Film thickness of each cone pair when the sleeve meets the ring, and where mixed friction starts."""

    initial_mm: ClearanceMm
    mixed_mm: ClearanceMm

    @model_validator(mode="after")
    def _ordered(self):
        if not self.initial_mm > self.mixed_mm:
            raise ValueError(f"mixed_mm: must be below initial_mm = {self.initial_mm:g} (got {self.mixed_mm:g})")
        return self


class Blocker(CaseModel):
    """The outer ring's blocking teeth against the sleeve's boost teeth."""

    teeth: _Count
    chamfer_mean_radius_m: SynchronizerRadiusM
    chamfer_angle_deg: ChamferAngleDeg
    chamfer_friction: LubricatedFriction
    chamfer_travel_mm: TravelMm

    @property
    def index_lever(self) -> float:
        """Index torque per axial force [m] (seed 000 eq. 3.24)."""
        return friction.blocker_index_lever(self.chamfer_friction, self.chamfer_angle, self.chamfer_mean_radius)


class ClawPlate(CaseModel):
    """The claw plate: ramp teeth against the boost teeth, seated on the disc spring; ``boost = false`` removes it."""

    boost: bool
    teeth: _Count
    ramp_angle_deg: bounded(1.0, 80.0, "deg", "boost ramps have flank angles of 20-60 deg")
    ramp_radius_m: SynchronizerRadiusM
    largest_backward_travel_mm: bounded(0.01, 10.0, "mm", "a claw plate travels back 0.1-2 mm onto its spring")


class DiscSpringSection(CaseModel):
    """The claw plate's disc spring (Almen-László), installed with a preload deflection."""

    outer_diameter_mm: bounded(5.0, 500.0, "mm", "disc springs of synchronizers are 50-250 mm across")
    inner_diameter_mm: bounded(2.0, 490.0, "mm", "the bore of the disc")
    thickness_mm: bounded(0.05, 20.0, "mm", "disc thicknesses are 0.2-6 mm")
    free_height_mm: bounded(0.01, 20.0, "mm", "free cone heights h_0 are 0.1-3 mm")
    young_modulus_GPa: bounded(50.0, 300.0, "GPa", "spring steels have 200-210 GPa")
    poisson_ratio: bounded(0.0, 0.5, "", "metals have 0.25-0.35", high_open=True)
    count_in_series: bounded(1, 20, "", "stacks of 1 to a few discs", integer=True)
    preload_travel_mm: bounded(0.0, 20.0, "mm", "installed deflection, below the flat travel")

    @model_validator(mode="after")
    def _shape(self):
        if self.inner_diameter_mm >= self.outer_diameter_mm:
            raise ValueError(f"inner_diameter_mm: must be below outer_diameter_mm = {self.outer_diameter_mm:g}")
        ratio = self.free_height_mm / self.thickness_mm
        if ratio >= MONOTONIC_HEIGHT_RATIO:
            raise ValueError(
                f"free_height_mm: h_0/t = {ratio:.3g} >= sqrt(2): the disc's force falls before it is flat, "
                "so the boost would have two travels"
            )
        return self

    @property
    def spring(self) -> DiscSpring:
        return DiscSpring(
            self.outer_diameter,
            self.inner_diameter,
            self.thickness,
            self.free_height,
            self.young_modulus,
            self.poisson_ratio,
            self.count_in_series,
        )


class ClutchGear(CaseModel):
    """The clutch gear at the relative speed (reflected inertia of the gear side) and its engaging teeth."""

    inertia_kgm2: InertiaKgm2
    initial_speed_rpm: ShaftSpeedRpm
    drag_torque_Nm: bounded(0.0, 200.0, "N m", "churning drag on a truck gear: 0.5-10 N m")
    teeth: _Count
    tooth_mean_radius_m: SynchronizerRadiusM
    tooth_half_width_mm: bounded(0.1, 20.0, "mm", "half the sleeve + gear tooth width: 1-5 mm")
    chamfer_angle_deg: ChamferAngleDeg
    initial_offset_deg: bounded(-180.0, 180.0, "deg", "a tooth position within the circle")
    tip_distance_mm: bounded(0.1, 50.0, "mm", "the gear's tooth tips are a few mm past the blocker")
    engagement_travel_mm: TravelMm


class SleeveTeeth(CaseModel):
    """Kelvin-Voigt contact of the sleeve teeth on the clutch-gear teeth (all teeth in parallel)."""

    teeth: _Count
    contact_stiffness_N_m: bounded(1e4, 1e10, "N/m", "tooth and fork compliance of a sleeve: 1e6-1e9 N/m")
    contact_damping_Ns_m: bounded(0.0, 1e6, "N s/m", "contact damping of a few percent of critical")
    friction_coefficient: LubricatedFriction
    friction_transition_speed_m_s: bounded(1e-5, 1.0, "m/s", "modified Coulomb reaches its plateau at mm/s")


class SelfEnergizingCase(CaseModel):
    """A shift with the self-energizing synchronizer of seed 001 (boost on or removed)."""

    kind: Literal["self_energizing"]
    name: CaseName
    description: Description
    sleeve: Sleeve
    rings: Rings
    cone: Cone
    clearances: Clearances
    blocker: Blocker
    claw_plate: ClawPlate
    disc_spring: DiscSpringSection
    clutch_gear: ClutchGear
    sleeve_teeth: SleeveTeeth
    oil: Oil
    actuator: PneumaticActuator | None = None
    shift_force: ShiftForceTable | None = None
    simulation: Simulation

    @property
    def boost_gain(self) -> float:
        """Boost force per axial cone force at full dry friction: ``tan(gamma)/r mu R/sin(alpha)`` (0 without boost)."""
        if not self.claw_plate.boost:
            return 0.0
        return ramp_gain(self.claw_plate.ramp_angle, self.claw_plate.ramp_radius) * self.cone.torque_lever

    @property
    def boost_limit(self) -> float:
        """Largest boost force [N]: the spring force at the claw plate's stop (0 without boost)."""
        if not self.claw_plate.boost:
            return 0.0
        spring = self.disc_spring
        return spring.spring.force(spring.preload_travel + self.claw_plate.largest_backward_travel)

    @property
    def largest_drive_force(self) -> float:
        """Largest force [N] the drive gives: the table's largest, or the blocked cylinder's at supply."""
        if self.actuator is not None:
            return self.actuator.blocked_force
        return max(self.shift_force.force_N)

    def _drive_field(self) -> str:
        return "actuator.supply_pressure_bar" if self.actuator is not None else "shift_force.force_N"

    @model_validator(mode="after")
    def _one_drive(self):
        if (self.actuator is None) == (self.shift_force is None):
            raise ValueError(
                "actuator: give exactly one drive, [actuator] (the pneumatic cylinder) or [shift_force] (a table)"
            )
        return self

    @model_validator(mode="after")
    def _boost_consistent(self):
        """The ramp loop must not self-lock, and the disc spring must reach the claw plate's stop before flat."""
        if self.boost_gain >= 1.0:
            raise ValueError(
                f"claw_plate.ramp_angle_deg: the boost loop gain tan(gamma)/r mu R/sin(alpha) = {self.boost_gain:.3g} "
                ">= 1: the ramps self-lock (the boost sustains itself and the rings never release)"
            )
        spring = self.disc_spring
        needed = spring.preload_travel_mm + self.claw_plate.largest_backward_travel_mm
        flat = spring.count_in_series * spring.free_height_mm
        if needed > flat:
            raise ValueError(
                f"disc_spring.free_height_mm: the spring stack is flat after {flat:.4g} mm, below the preload plus "
                f"the claw plate's largest backward travel {needed:.4g} mm (the boost clearance)"
            )
        return self

    @model_validator(mode="after")
    def _geometry(self):
        blocker_end = self.sleeve.free_flight_mm + self.sleeve.plunger_travel_mm + self.blocker.chamfer_travel_mm
        if self.clutch_gear.tip_distance_mm <= blocker_end:
            raise ValueError(
                f"clutch_gear.tip_distance_mm: the gear's tooth tips must lie past the blocker, beyond "
                f"free flight + plunger travel + blocker chamfer travel = {blocker_end:.4g} mm"
            )
        gear = self.clutch_gear
        pitch = math.pi * gear.tooth_mean_radius_m * 1e3 / gear.teeth
        if gear.tooth_half_width_mm >= pitch:
            raise ValueError(
                f"clutch_gear.tooth_half_width_mm: must be below half the tooth pitch {pitch:.4g} mm "
                "(else the sleeve teeth find no gap)"
            )
        chamfer_length = gear.tooth_half_width_mm / math.tan(gear.chamfer_angle)
        if gear.engagement_travel_mm <= chamfer_length:
            raise ValueError(
                f"clutch_gear.engagement_travel_mm: must exceed the axial length of the tooth chamfers "
                f"{chamfer_length:.4g} mm (the engagement follows the double bump on them)"
            )
        travel = gear.tip_distance_mm + gear.engagement_travel_mm
        if self.actuator is not None and self.actuator.stroke_mm < travel:
            raise ValueError(
                f"actuator.stroke_mm: shorter than the sleeve's travel to engagement {travel:.4g} mm "
                "(tooth tips + engagement travel)"
            )
        return self

    @model_validator(mode="after")
    def _synchronizes(self):
        """The blocker must hold, and the drive must pass the plunger and synchronize against the drag."""
        if self.clutch_gear.initial_speed_rpm == 0.0 or abs(self.clutch_gear.initial_speed_rpm) <= (
            self.cone.synchronized_speed_rpm
        ):
            raise ValueError("clutch_gear.initial_speed_rpm: within cone.synchronized_speed_rpm of 0: nothing to do")
        if self.blocker.index_lever >= self.cone.torque_lever:
            raise ValueError(
                f"blocker.chamfer_angle_deg: the index lever {self.blocker.index_lever:.4g} m is not below the cone "
                f"torque lever mu R/sin(alpha) = {self.cone.torque_lever:.4g} m: the blocker gives way before "
                "synchronization"
            )
        drive = self.largest_drive_force
        # the quasi-static axial force of the dry cone: the boost loop, capped at the claw plate's stop
        axial = min(drive / (1.0 - self.boost_gain), drive + self.boost_limit)
        if axial <= self.sleeve.plunger_release_force_N:
            raise ValueError(
                f"{self._drive_field()}: the largest drive force {drive:.4g} N with its boost never reaches the "
                f"plunger's release force {self.sleeve.plunger_release_force_N:g} N: the sleeve never synchronizes"
            )
        # two cone pairs brake the gear; the drag opposes the synchronization in a downshift
        capacity = 2.0 * self.cone.torque_lever * axial
        drag = self.clutch_gear.drag_torque_Nm
        stall = friction.regularized_stall_slip(capacity, drag, self.cone.regularization_speed)
        if stall == math.inf:
            raise ValueError(
                f"{self._drive_field()}: the largest drive force gives a cone torque of {capacity:.4g} N m, not more "
                f"than the drag {drag:g} N m: the gear can never be synchronized"
            )
        self.cone.require_synchronizing(stall, drag, "cone")
        return self

    @model_validator(mode="after")
    def _step_resolves_contact(self):
        period = 2.0 * math.pi * math.sqrt(self.sleeve.mass_kg / self.sleeve_teeth.contact_stiffness_N_m)
        steps = period / self.simulation.step_size
        if steps < MIN_STEPS_PER_CONTACT_PERIOD:
            raise ValueError(
                f"simulation.step_size_ms: {steps:.3g} steps per period of the sleeve on the tooth contact "
                f"({period * 1e3:.3g} ms), fewer than {MIN_STEPS_PER_CONTACT_PERIOD}: use step_size_ms <= "
                f"{period * 1e3 / MIN_STEPS_PER_CONTACT_PERIOD:.3g}"
            )
        return self
