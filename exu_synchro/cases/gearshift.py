"""Schema of ``kind = "gearshift"`` case files: the robotized shift of seed 003.

Barrel cam (motion law over a rise; constant speed, or driven by a DC motor
through its inertia, ``[cam] drive``) -> flexible pin in the groove (cam_fem) ->
beam/fork springs -> sleeve + fork mass -> synchronizer -> dog-teeth rebounds
(eqs. 22-28). The synchronizer section is chosen by its ``fidelity``:
``simple`` (lock-up and cone torque, seed 003 eqs. 20-21) or ``detailed`` (the
seed-000 phase machine with its ring, clearances, oil film, detent and blocker,
pressed by the fork). Units by suffix as in every case file; SI values by the
stem (:mod:`exu_synchro.cases.base`).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from cam_fem import motion_laws, polynomial_family

from ..physics import dog_teeth, friction
from ..physics.gearbox import Gearbox
from .base import CaseModel
from .limits import (
    CaseName,
    Description,
    InertiaKgm2,
    LubricatedFriction,
    SleeveMassKg,
    SlidingForceN,
    SplashNms,
    TravelMm,
    bounded,
)
from .sections import Blocker, CamSimulation, Clearances, Cone, ConeFriction, Detent, GearChange, Oil, RingBody

__all__ = ["GearshiftCase", "CamMotor"]


class GearboxSection(GearChange):
    preset: Literal["seed003"]
    wheel_radius_m: bounded(0.15, 0.8, "m", "rolling radii of small cars (0.25 m) to heavy trucks (0.55 m)")

    @property
    def sleeve_speed(self) -> float:
        """Output-shaft (sleeve) speed [rad/s] of the seed-003 gearbox at the vehicle speed."""
        return Gearbox.seed003().output_shaft_speed(self.vehicle_speed, self.wheel_radius)

    @property
    def speed_difference(self) -> float:
        """Sleeve minus gear speed before the shift [rad/s]: :meth:`Gearbox.speed_difference`."""
        return Gearbox.seed003().speed_difference(self.from_gear, self.to_gear, self.vehicle_speed, self.wheel_radius)


#: cam shaft speed [rpm]
_CamSpeedRpm = bounded(1.0, 5000.0, "rpm", "barrel cams turn part of a turn in 0.05-1 s: 10-1000 rpm")
#: engaged pin length [mm]
_PinLengthMm = bounded(0.5, 100.0, "mm", "a shift pin engages a few mm to a few cm of groove")


class CamMotor(CaseModel):
    """A DC motor with reduction gears turning the cam; every value is at the cam shaft.

    Torque-speed line ``T = T_stall (1 - omega / omega_no_load)`` (brushed DC
    motor at constant voltage, the reduction's losses folded into the line).
    """

    inertia_kgm2: InertiaKgm2
    stall_torque_Nm: bounded(0.01, 2000.0, "N m", "at the cam shaft after the reduction: 1-200 N m")
    no_load_speed_rpm: _CamSpeedRpm
    initial_speed_rpm: bounded(0.0, 5000.0, "rpm", "the cam starts at rest or below the no-load speed")

    @model_validator(mode="after")
    def _starts_below_no_load(self):
        if self.initial_speed_rpm > self.no_load_speed_rpm:
            raise ValueError("initial_speed_rpm: above no_load_speed_rpm: the motor line would drive the cam backwards")
        return self


#: one coefficient of the polynomial family of groove laws
_LawCoefficient = bounded(
    -polynomial_family.COEFFICIENT_BOUND,
    polynomial_family.COEFFICIENT_BOUND,
    "",
    "every monotone law of the family has its coefficients within +-379",
)
#: the coefficients ``c_0 .. c_{n-1}`` (their count is checked with the lift, giving the reason)
_LawCoefficients = Annotated[list[_LawCoefficient], Field(max_length=polynomial_family.MAX_COEFFICIENTS)]


class Cam(CaseModel):
    """The barrel cam: groove law, and how it turns (``drive``).

    ``drive = "constant_speed"`` (the default, seed 003) needs ``speed_rpm``;
    ``drive = "motor"`` needs a ``[cam.motor]`` table and no ``speed_rpm``
    (the motor and the load set the speed). ``motion_law = "polynomial_family"``
    needs ``law_coefficients`` (:class:`cam_fem.motion_laws.PolynomialFamily`:
    3-4-5 plus ``u^3 (1-u)^3 sum c_k P_k(2u - 1)``), and a non-decreasing lift;
    the other laws take none.
    """

    motion_law: Literal[
        "constant_speed", "cycloidal", "harmonic", "polynomial_345", "modified_trapezoid", "polynomial_family"
    ]
    law_coefficients: _LawCoefficients | None = None
    lift_mm: bounded(1.0, 50.0, "mm", "sleeve travel neutral -> engaged: 8-10 mm in cars, up to 25 mm in trucks")
    rise_angle_deg: bounded(5.0, 300.0, "deg", "a groove rises over part of a turn and dwells over the rest")
    drive: Literal["constant_speed", "motor"] = "constant_speed"
    speed_rpm: _CamSpeedRpm | None = None
    motor: CamMotor | None = None
    radius_mm: bounded(5.0, 300.0, "mm", "barrel cams of 20-200 mm diameter")
    groove_friction: LubricatedFriction

    @model_validator(mode="after")
    def _law_coefficients(self):
        families = motion_laws.FAMILY_NAMES
        if self.motion_law in families:
            if self.law_coefficients is None:
                raise ValueError(f'law_coefficients: required with motion_law = "{self.motion_law}"')
            try:
                polynomial_family.checked_coefficients(self.law_coefficients)
            except ValueError as error:
                raise ValueError(f"law_coefficients: {error}") from None
        elif self.law_coefficients is not None:
            raise ValueError(
                f'law_coefficients: not used by motion_law = "{self.motion_law}" (only by '
                f"{', '.join(families)}); remove it"
            )
        return self

    @model_validator(mode="after")
    def _drive_data(self):
        if self.drive == "constant_speed":
            if self.motor is not None:
                raise ValueError(
                    'a [cam.motor] table needs drive = "motor" (the default drive turns the cam at speed_rpm)'
                )
            if self.speed_rpm is None:
                raise ValueError('speed_rpm is required with drive = "constant_speed"')
        else:
            if self.motor is None:
                raise ValueError(
                    'drive = "motor" needs a [cam.motor] table (inertia_kgm2, stall_torque_Nm, '
                    "no_load_speed_rpm, initial_speed_rpm)"
                )
            if self.speed_rpm is not None:
                raise ValueError(
                    'speed_rpm is not used with drive = "motor" (the motor and the load set the '
                    "cam speed; give motor.initial_speed_rpm)"
                )
        return self


class Pin(CaseModel):
    radius_mm: bounded(0.5, 25.0, "mm", "shift pins are 3-20 mm in diameter")
    engaged_length_mm: _PinLengthMm
    free_length_mm: bounded(0.0, 200.0, "mm", "the shank between fork and groove: 0 to a few cm")
    n_elements: bounded(2, 200, "", "16 elements converge; more only cost time (2 DOF per node)", integer=True)
    n_free_elements: bounded(0, 100, "", "a few elements mesh the shank", integer=True)
    young_modulus_GPa: bounded(1.0, 500.0, "GPa", "E of gearbox steels, bronzes and polymers")
    poisson: bounded(0.05, 0.49, "", "Poisson ratios of solids are 0.2-0.45 (0.5 is incompressible)")
    density_kg_m3: bounded(500.0, 20000.0, "kg/m^3", "pin materials from polymers (1000) to steels (7850)")
    foundation: Literal["linear", "hertz_line"]
    synchronization_load_N: bounded(1.0, 50000.0, "N", "the pin carries the shift force: 50 N to 10 kN")
    backlash_mm: bounded(0.0, 1.0, "mm", "groove width minus pin diameter: a fit of 0-0.2 mm")
    rayleigh_beta_s: bounded(0.0, 1e-3, "s", "1e-7 s damps the pin modes by ~1 %; 1e-3 s overdamps all above 100 Hz")

    @model_validator(mode="after")
    def _mesh(self):
        if self.free_length_mm > 0.0 and self.n_free_elements < 1:
            raise ValueError("n_free_elements: a free shank (free_length_mm > 0) needs n_free_elements >= 1")
        if self.free_length_mm == 0.0 and self.n_free_elements > 0:
            raise ValueError("n_free_elements: there is no free shank to mesh (free_length_mm = 0); set 0")
        return self

    @model_validator(mode="after")
    def _line_contact(self):
        # the secant foundation of seed eq. 2 is a Lundberg line contact: its Hertz width must fit the pin
        # (cam_fem imported here: it brings scipy, which checking a case file needs nowhere else)
        from cam_fem import hertz

        e_star = hertz.effective_modulus(self.young_modulus, self.poisson, self.young_modulus, self.poisson)
        try:
            hertz.line_contact(self.synchronization_load_N, self.engaged_length, self.radius, e_star)
        except ValueError:
            raise ValueError(
                "synchronization_load_N: the Hertz contact at this load is wider than the engaged length "
                "(not a line contact: the pin is too soft or too short for the load)"
            ) from None
        return self


class Fork(CaseModel):
    mass_kg: SleeveMassKg
    axial_stiffness_N_m: bounded(1e3, 1e9, "N/m", "shift beams and forks: 1e4-1e8 N/m")
    axial_damping_Ns_m: bounded(0.0, 1e5, "N s/m", "a few % of critical damping: 10-5000 N s/m")
    torsional_stiffness_Nm_rad: bounded(1.0, 1e7, "N m/rad", "bending of the shift beam at the pin root")


class SimpleSynchronizer(CaseModel):
    """Seed 003's lock-up synchronizer: the sleeve stops on the ring, the cone torque brakes the gear."""

    fidelity: Literal["simple"]
    free_travel_mm: TravelMm
    cone: ConeFriction

    @model_validator(mode="after")
    def _regularized(self):
        if self.cone.regularization_speed_rpm <= 0.0:
            raise ValueError(
                "cone.regularization_speed_rpm: must be > 0 for the lock-up synchronizer (its cone "
                "law is compiled and differentiated; pure Coulomb friction has no slope at zero slip)"
            )
        return self


class DetailedSleeve(CaseModel):
    """The sleeve's own data; its mass is the fork section's lumped sleeve + fork mass."""

    inertia_kgm2: InertiaKgm2
    sliding_friction_N: SlidingForceN
    splash_coefficient_Nms: SplashNms


class DetailedGear(CaseModel):
    """The gear's splash drag; its inertia is the gearbox's reflected inertia."""

    splash_coefficient_Nms: SplashNms


class DetailedSynchronizer(CaseModel):
    """Seed-000 synchronizer driven by the fork (phases 1a-3b, then the dog-teeth meshing)."""

    fidelity: Literal["detailed"]
    sleeve: DetailedSleeve
    ring: RingBody  # starts at the sleeve speed (carried by the oil film, as in seed 000)
    gear: DetailedGear
    cone: Cone
    clearances: Clearances
    blocker: Blocker
    detent: Detent
    oil: Oil

    @model_validator(mode="after")
    def _blocks(self):
        index_lever, cone_lever = self.blocker.index_lever, self.cone.torque_lever
        if index_lever >= cone_lever:
            raise ValueError(
                f"blocker.chamfer_mean_radius_m: index lever (1 - mu tan b)/(mu + tan b) R_ch = {index_lever:.4f} m "
                f">= cone lever mu R/sin(alpha) = {cone_lever:.4f} m: the blocker gives way before synchronization "
                "(seed 000 eq. 3.24); steepen the chamfer or shrink R_ch"
            )
        return self

    @property
    def travel_to_cone_contact(self) -> float:
        """Sleeve travel until the cone closes [m]: the ring's axial travel plus the initial cone gap."""
        return self.clearances.ring_axial_travel + self.clearances.initial


class DogTeeth(CaseModel):
    n_teeth: bounded(2, 200, "", "dog clutches have 10-60 teeth", integer=True)
    impact_radius_mm: bounded(5.0, 500.0, "mm", "dog teeth of cars to trucks sit at radii of 20-150 mm")
    tip_angle_deg: bounded(10.0, 170.0, "deg", "roof angles gamma of dog teeth are 60-120 deg")
    backlash_mm: bounded(0.01, 20.0, "mm", "circumferential play of meshed dog teeth: 0.1-3 mm")
    restitution: bounded(0.0, 1.0, "", "energy restitution: 0 plastic, 1 elastic")
    gap_to_teeth_mm: TravelMm | None = Field(
        default=None,
        description="simple synchronizer only: travel after lock-up before the tips meet (the "
        "detailed one has the blocker's clearance_to_engaging_teeth_mm)",
    )
    initial_offset: Literal["face_to_face", "random", "given"]
    offset_fraction: bounded(0.0, 1.0, "", "a fraction of the tooth pitch", high_open=True)
    random_seed: bounded(0, 2**32 - 1, "", "numpy seeds are 32-bit unsigned integers", integer=True)
    max_impacts: bounded(1, 10000, "", "a meshing takes a few strikes; thousands are a clash", integer=True)
    contact: Literal["impulse", "kelvin_voigt"]
    contact_stiffness_N_m: bounded(1e5, 1e11, "N/m", "tooth-flank contact of steel teeth: 1e7-1e9 N/m")

    @property
    def pitch(self) -> float:
        """Tooth pitch at the impact radius [m]."""
        return dog_teeth.tooth_pitch(self.n_teeth, self.impact_radius)

    @property
    def roof_depth(self) -> float:
        """Axial travel from the tip plane to meshed [m]."""
        return dog_teeth.roof_depth(self.pitch, self.backlash, 0.5 * self.tip_angle)

    @model_validator(mode="after")
    def _fits(self):
        if not self.backlash < self.pitch:
            raise ValueError(
                f"backlash_mm: impossible geometry: backlash_mm {self.backlash_mm} must be smaller than the "
                f"tooth pitch {self.pitch * 1e3:.3f} mm (2 pi R_im / n_teeth)"
            )
        return self


class GearshiftCase(CaseModel):
    """A robotized gear shift (seed 003)."""

    kind: Literal["gearshift"]
    name: CaseName
    description: Description
    gearbox: GearboxSection
    cam: Cam
    pin: Pin
    fork: Fork
    synchronizer: SimpleSynchronizer | DetailedSynchronizer = Field(discriminator="fidelity")
    dog_teeth: DogTeeth
    simulation: CamSimulation

    @model_validator(mode="after")
    def _travel_fits_the_lift(self):
        sync = self.synchronizer
        if sync.fidelity == "simple":
            if self.dog_teeth.gap_to_teeth_mm is None:
                raise ValueError("dog_teeth.gap_to_teeth_mm: required with the simple synchronizer")
            before_teeth, what = sync.free_travel + self.dog_teeth.gap_to_teeth, "free travel + gap to teeth"
        else:
            if self.dog_teeth.gap_to_teeth_mm is not None:
                raise ValueError(
                    "dog_teeth.gap_to_teeth_mm: not used by the detailed synchronizer (the gap is "
                    "synchronizer.blocker.clearance_to_engaging_teeth_mm); remove it"
                )
            before_teeth = sync.travel_to_cone_contact + sync.blocker.clearance_to_engaging_teeth
            what = "ring travel + cone gap + clearance C"
        travel = before_teeth + self.dog_teeth.roof_depth
        if travel >= self.cam.lift:
            raise ValueError(
                f"cam.lift_mm: the sleeve must travel {travel * 1e3:.2f} mm to mesh ({what} + tooth "
                f"roof depth {self.dog_teeth.roof_depth * 1e3:.2f} mm), more than the cam lift "
                f"{self.cam.lift_mm} mm"
            )
        return self

    @model_validator(mode="after")
    def _can_synchronize(self):
        """The fork's largest force must hold the splash drag near zero slip, within the synchronized speed.

        Only the detailed fidelity has splash drag (the lock-up's cone torque meets no drag,
        its slip falls to zero). There the ring, splined to the gear, is braked by the
        ring's and the gear's splash ``(C_r + C_g) |omega_s|`` near synchronization, which
        opposes the approach in a downshift (the gear must speed up to the sleeve). The
        pressing force is bounded by the fork spring compressed by the whole lift and the
        pin backlash, ``k (lift + backlash)``: more than it can hold once the groove dwells
        (the sleeve then stands at the cone, short of the lift by its travel; the damper adds
        nothing at rest), so a refusal is certain.
        """
        sync = self.synchronizer
        sync.cone.warn_if_wedging("synchronizer.cone")
        if sync.fidelity != "detailed":
            return self
        sleeve_speed = self.gearbox.sleeve_speed
        if sleeve_speed * self.gearbox.speed_difference <= 0.0:
            return self  # an upshift: the drag helps the gear down to the sleeve speed
        largest_force = self.fork.axial_stiffness * (self.cam.lift + self.pin.backlash)
        capacity = sync.cone.torque_lever * largest_force
        drag = (sync.ring.splash_coefficient + sync.gear.splash_coefficient) * abs(sleeve_speed)
        stall = friction.regularized_stall_slip(capacity, drag, sync.cone.regularization_speed)
        if math.isinf(stall):
            raise ValueError(
                f"fork.axial_stiffness_N_m: the fork's largest force k (lift + backlash) = {largest_force:.4g} N "
                f"gives a cone torque of {capacity:.3g} N m, not more than the splash drag {drag:.3g} N m: "
                "the gear can never be synchronized"
            )
        sync.cone.require_synchronizing(stall, drag, "synchronizer.cone")
        return self

    @property
    def cam_speed(self) -> float:
        """Nominal cam speed [rad/s]: the constant speed, or the motor's no-load speed (its upper bound)."""
        if self.cam.drive == "motor":
            return self.cam.motor.no_load_speed
        return self.cam.speed
