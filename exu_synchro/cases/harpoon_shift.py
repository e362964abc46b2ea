"""Schema of ``kind = "harpoon_shift"`` case files: the friction-less Harpoon-Shift synchronizer of seed 002.

Units by suffix, SI values by the stem (:mod:`exu_synchro.cases.base`).
Every field is required: the defaults live in ``cases/harpoon_shift_fig13.toml``
with their provenance (docs/harpoon_shift.md). Angles of the prong geometry
are angles of the sleeve relative to the guide ring or the dog gear, within
one prong pitch ``360 / prong_count`` degrees.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import model_validator

from .base import CaseModel
from .limits import CaseName, Description, InertiaKgm2, ShaftSpeedRpm, bounded
from .pneumatics import PneumaticActuator
from .sections import Simulation

__all__ = ["HarpoonShiftCase"]

_CouplingStiffness = bounded(1.0, 1e6, "N m/rad", "rubber-insert shaft couplings: 100-1e5 N m/rad")
_CouplingDamping = bounded(0.0, 100.0, "N m s/rad", "coupling inserts damp 0.01-10 N m s/rad")
_BearingDamping = bounded(0.0, 10.0, "N m s/rad", "bearing and seal drag of a shaft: 1e-4-0.1 N m s/rad")
_InertiaFactor = bounded(0.1, 1000.0, "", "the seed scales its motor inertias by 2.5 to 100")
_GeometryAngle = bounded(0.0, 45.0, "deg", "a feature of a prong pitch (8 prongs: 45 deg)")
_ChamferAngle = bounded(5.0, 85.0, "deg", "chamfers between 5 and 85 deg from the axial direction")
_ChamferFriction = bounded(0.0, 0.5, "", "lubricated steel on steel: 0.03-0.15")
_TravelMm = bounded(0.1, 100.0, "mm", "sleeve travels of a synchronizer: 1-30 mm")


class Drivetrain(CaseModel):
    """Inertias, couplings and drag of the rig model (seed 002 Fig. 3, eqs. 4-8, Appendix C)."""

    sleeve_inertia_kgm2: InertiaKgm2
    gearbox_inertia_kgm2: InertiaKgm2
    motor_2_inertia_kgm2: InertiaKgm2
    motor_2_inertia_factor: _InertiaFactor
    gearbox_ratio: bounded(1.0, 20.0, "", "a gearbox reduction between motor 2 and the output")
    dog_gear_inertia_kgm2: InertiaKgm2
    motor_1_inertia_kgm2: InertiaKgm2
    motor_1_inertia_factor: _InertiaFactor
    guide_ring_inertia_kgm2: InertiaKgm2
    sleeve_mass_kg: bounded(0.01, 20.0, "kg", "synchronizer sleeves weigh 0.1-3 kg")
    coupling_1_stiffness_Nm_rad: _CouplingStiffness
    coupling_1_damping_Nms: _CouplingDamping
    coupling_2_stiffness_Nm_rad: _CouplingStiffness
    coupling_2_damping_Nms: _CouplingDamping
    gearbox_damping_Nms: _BearingDamping
    dog_gear_damping_Nms: _BearingDamping
    motor_1_damping_Nms: _BearingDamping

    @property
    def equivalent_inertia(self) -> float:
        """``J_eq = J_gb + i_g^2 J_m2`` [kg m^2] on the gearbox output (seed 002, under eq. 10)."""
        return self.gearbox_inertia + self.gearbox_ratio**2 * self.motor_2_inertia * self.motor_2_inertia_factor

    @property
    def motor_1_total_inertia(self) -> float:
        """Motor 1 with coupling, scaled by the study factor [kg m^2]."""
        return self.motor_1_inertia * self.motor_1_inertia_factor


class Motors(CaseModel):
    """Motor 1 resists (a regularized Coulomb torque), motor 2 holds its speed (a proportional controller)."""

    motor_1_resistance_Nm: bounded(0.0, 100.0, "N m", "a DC load motor brakes with 0-20 N m")
    motor_1_regularization_rpm: bounded(
        0.01, 100.0, "rpm", "v0 is a numerical device, far below the slips of an engagement", low_open=True
    )
    motor_2_speed_gain_Nms: bounded(0.0, 1000.0, "N m s/rad", "a speed controller's gain; 0: no torque")


class Geometry(CaseModel):
    """Prongs, guide blocks, dog-gear grooves and the sleeve's axial stops (seed 002 Figs. 4-12, Appendix A)."""

    prong_count: bounded(1, 64, "", "dog clutches have 3-24 prongs", integer=True)
    guide_ring_face_mm: _TravelMm
    dog_gear_face_mm: _TravelMm
    groove_bottom_mm: _TravelMm
    contact_radius_mm: bounded(5.0, 200.0, "mm", "prongs of passenger-car synchronizers sit at 20-60 mm")
    block_face_deg: _GeometryAngle
    block_chamfer_deg: _GeometryAngle
    hole_deg: _GeometryAngle
    guide_chamfer_angle_deg: _ChamferAngle
    opening_angle_deg: _GeometryAngle
    groove_chamfer_deg: _GeometryAngle
    groove_chamfer_angle_deg: _ChamferAngle
    chamfer_friction: _ChamferFriction
    face_friction: _ChamferFriction
    friction_regularization_rpm: bounded(
        0.01, 100.0, "rpm", "v0 is a numerical device, far below the slips of an engagement", low_open=True
    )

    @property
    def pitch(self) -> float:
        """Angle of one prong pitch [rad]."""
        return 2.0 * math.pi / self.prong_count

    @property
    def approach_angle(self) -> float:
        """Relative angle from the start of a block face to the next block's flank [rad]."""
        return self.block_face + self.block_chamfer + self.hole

    @model_validator(mode="after")
    def _consistent(self):
        pitch_deg = 360.0 / self.prong_count
        if self.block_face_deg + self.block_chamfer_deg + self.hole_deg > pitch_deg:
            raise ValueError(
                f"hole_deg: block_face_deg + block_chamfer_deg + hole_deg = "
                f"{self.block_face_deg + self.block_chamfer_deg + self.hole_deg:g} exceeds the prong pitch "
                f"{pitch_deg:g} deg"
            )
        if self.hole_deg <= 0.0:
            raise ValueError("hole_deg: must be positive: the prong needs a hole between the guide blocks")
        if not self.guide_ring_face_mm < self.dog_gear_face_mm < self.groove_bottom_mm:
            raise ValueError(
                "dog_gear_face_mm: the stops must satisfy guide_ring_face_mm < dog_gear_face_mm < groove_bottom_mm "
                f"(got {self.guide_ring_face_mm:g}, {self.dog_gear_face_mm:g}, {self.groove_bottom_mm:g})"
            )
        chamfer_depth = self.block_chamfer * self.contact_radius / math.tan(self.guide_chamfer_angle)
        if chamfer_depth > self.dog_gear_face - self.guide_ring_face:
            raise ValueError(
                f"block_chamfer_deg: the guide chamfer is {chamfer_depth * 1e3:.3g} mm deep, more than the "
                f"{(self.dog_gear_face - self.guide_ring_face) * 1e3:.3g} mm between guide-ring face and dog-gear face"
            )
        groove_depth = self.groove_chamfer * self.contact_radius / math.tan(self.groove_chamfer_angle)
        if groove_depth >= self.groove_bottom - self.dog_gear_face:
            raise ValueError(
                f"groove_chamfer_deg: the groove chamfer is {groove_depth * 1e3:.3g} mm deep, not less than the "
                f"{(self.groove_bottom - self.dog_gear_face) * 1e3:.3g} mm from the dog-gear face to the groove bottom"
            )
        if self.opening_angle_deg <= 0.0:
            raise ValueError("opening_angle_deg: must be positive: the guide ring must turn to open the groove")
        return self


class TorqueSprings(CaseModel):
    """The springs between guide ring and dog gear (seed 002 Table 3; ``k_rg = n_s k_s1 R_s^2``)."""

    count: bounded(1, 32, "", "the prototype has 2 springs", integer=True)
    linear_rate_N_m: bounded(1.0, 1e6, "N/m", "the seed's specimens: 1000-8000 N/m")
    mean_radius_mm: bounded(5.0, 200.0, "mm", "the springs lie in the dog gear's internal groove: 10-60 mm")
    damping_Nms: bounded(0.0, 10.0, "N m s/rad", "spring and ring drag: 1e-4-0.1 N m s/rad")

    @property
    def torsional_rate(self) -> float:
        """``k_rg = n_s k_s1 R_s^2`` [N m/rad]."""
        return self.count * self.linear_rate * self.mean_radius**2


class ImpactContact(CaseModel):
    """An IMPACT contact ``T = N (K q^n + D(q) q')`` of the prongs (seed 002 eqs. 25-27)."""

    stiffness_Nm_rad: bounded(1.0, 1e9, "N m/rad^n", "the seed's 768.3; steel flanks are far stiffer")
    exponent: bounded(1.0, 3.0, "", "1 linear, 1.5 Hertz, 2.2 the seed's")
    max_damping_Nms: bounded(0.0, 1e4, "N m s/rad", "the seed's c_max: 0.05-0.15")
    full_damping_penetration_deg: bounded(1e-4, 10.0, "deg", "q_1 of the step damping: a fraction of a degree")
    damping_law: Literal["step", "hunt_crossley"]


class Initial(CaseModel):
    """The speeds at the start and the alignment of prongs and guide blocks.

    ``alignment_deg`` is the prong's angle past the start of a guide block's
    face when the prong reaches the guide ring (``"fixed"``); ``"random"`` draws
    it from ``alignment_seed``.
    """

    sleeve_speed_rpm: ShaftSpeedRpm
    gear_speed_rpm: ShaftSpeedRpm
    alignment: Literal["random", "fixed"]
    alignment_seed: bounded(0, 2**31 - 1, "", "a seed of numpy's default generator", integer=True)
    alignment_deg: _GeometryAngle

    @model_validator(mode="after")
    def _faster_sleeve(self):
        if self.sleeve_speed_rpm <= self.gear_speed_rpm:
            raise ValueError(
                f"sleeve_speed_rpm: must exceed gear_speed_rpm = {self.gear_speed_rpm:g} rpm "
                f"(got {self.sleeve_speed_rpm:g}): the Harpoon-Shift engages only a hub faster than its gear"
            )
        return self


class Engagement(CaseModel):
    """How long the run goes on after lock-up (the post-lock-up vibration)."""

    after_lockup_ms: bounded(0.0, 5000.0, "ms", "the post-lock-up vibration decays within 50-500 ms")


class HarpoonShiftCase(CaseModel):
    """A Harpoon-Shift engagement (seed 002)."""

    kind: Literal["harpoon_shift"]
    name: CaseName
    description: Description
    drivetrain: Drivetrain
    motors: Motors
    geometry: Geometry
    torque_springs: TorqueSprings
    sleeve_ring_contact: ImpactContact
    sleeve_groove_contact: ImpactContact
    initial: Initial
    actuator: PneumaticActuator
    engagement: Engagement
    simulation: Simulation

    @model_validator(mode="after")
    def _within_stroke(self):
        if self.geometry.groove_bottom > self.actuator.stroke:
            raise ValueError(
                f"actuator.stroke_mm: {self.actuator.stroke_mm:g} mm is shorter than the sleeve's travel to the "
                f"groove bottom geometry.groove_bottom_mm = {self.geometry.groove_bottom_mm:g} mm"
            )
        approach_deg = self.geometry.block_face_deg + self.geometry.block_chamfer_deg + self.geometry.hole_deg
        if self.initial.alignment == "fixed" and self.initial.alignment_deg >= approach_deg:
            raise ValueError(
                f"initial.alignment_deg: {self.initial.alignment_deg:g} deg is not below block_face_deg + "
                f"block_chamfer_deg + hole_deg = {approach_deg:g} deg (the next block's flank)"
            )
        return self
