"""Schema of ``kind = "synchronizer"`` case files: the generic cone synchronizer of seed 000.

Units by suffix, SI values by the stem (:mod:`exu_synchro.cases.base`).
Every field is required: the defaults live in
``cases/generic_synchronizer.toml`` with their provenance.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from ..physics import friction
from .base import CaseModel
from .limits import (
    MAX_END_TIME_MS,
    MAX_TABLE_POINTS,
    CaseName,
    ChamferAngleDeg,
    Description,
    DurationMs,
    InertiaKgm2,
    ShaftSpeedRpm,
    ShiftForceN,
    SleeveMassKg,
    SlidingForceN,
    SplashNms,
    SynchronizerRadiusM,
    TravelMm,
    bounded,
)
from .sections import Blocker, Clearances, Cone, Detent, Oil, RingBody, Simulation

__all__ = ["SynchronizerCase", "ShiftForceTable", "DrivelineVibration", "MIN_STEPS_PER_VIBRATION_PERIOD"]

#: Exudyn's fixed step must resolve the vibration. Measured (2026-12-18, generic synchronizer, 20 rpm at
#: 100 Hz): 20 steps per period put the synchronization time 1.7e-5 s (9e-5 relative) from 1000 steps
MIN_STEPS_PER_VIBRATION_PERIOD = 20


class Control(CaseModel):
    problem: Literal["A", "B", "C"] = Field(
        description="A: force and sleeve speed given; B: sleeve motion "
        "prescribed in phases 1, 3, 4 and force in 2; C: as B with the "
        "gear speed prescribed in phase 2"
    )
    sleeve_axial_speed_m_s: bounded(1e-3, 5.0, "m/s", "sleeves move at 0.05-0.5 m/s while shifting")
    synchronization_ramp_ms: DurationMs


class Sleeve(CaseModel):
    mass_kg: SleeveMassKg
    inertia_kgm2: InertiaKgm2
    speed_rpm: ShaftSpeedRpm
    sliding_friction_N: SlidingForceN
    splash_coefficient_Nms: SplashNms


class Ring(RingBody):
    initial_speed_rpm: ShaftSpeedRpm


class Gear(CaseModel):
    inertia_kgm2: InertiaKgm2
    speed_rpm: ShaftSpeedRpm
    splash_coefficient_Nms: SplashNms


class EngagingTeeth(CaseModel):
    mean_radius_m: SynchronizerRadiusM
    chamfer_angle_deg: ChamferAngleDeg
    chamfer_length_mm: TravelMm
    flank: Literal["post_synchronization", "desynchronization"]
    engagement_travel_mm: TravelMm


class DrivelineVibration(CaseModel):
    """Driveline vibration on the output shaft: ``omega_s(t) = omega_s0 + A sin(2 pi f t + phase)``.

    The sleeve turns with the output shaft (its rotation is prescribed), so the
    vibration is part of the prescribed motion (seed 000, s.5.3).
    """

    amplitude_rpm: bounded(
        0.0, 500.0, "rpm", "driveline torsional oscillations at the gearbox output are tens of rpm; 0 is none"
    )
    frequency_Hz: bounded(
        0.0, 1000.0, "Hz", "driveline shuffle is 2-10 Hz, engine orders and rattle reach hundreds of Hz", low_open=True
    )
    phase_rad: bounded(0.0, 2.0 * math.pi, "rad", "a phase angle lies in [0, 2 pi)", high_open=True)

    @property
    def frequency(self) -> float:
        """Frequency f [Hz] (SI already)."""
        return self.frequency_Hz

    @property
    def angular_frequency(self) -> float:
        """2 pi f [rad/s]."""
        return 2.0 * math.pi * self.frequency_Hz


#: a time of the shift-force table [ms]
_TableTimeMs = bounded(0.0, MAX_END_TIME_MS, "ms", "the table covers a shift: 0 to a minute")


class ShiftForceTable(CaseModel):
    """Piecewise-linear shift force F_s(t); held at the last value after the last point."""

    time_ms: list[_TableTimeMs] = Field(min_length=1, max_length=MAX_TABLE_POINTS)
    force_N: list[ShiftForceN] = Field(min_length=1, max_length=MAX_TABLE_POINTS)

    @model_validator(mode="after")
    def _consistent(self):
        if len(self.time_ms) != len(self.force_N):
            raise ValueError(f"force_N: {len(self.force_N)} forces for {len(self.time_ms)} times (one force per time)")
        if any(b <= a for a, b in zip(self.time_ms, self.time_ms[1:])):
            raise ValueError("time_ms: must be strictly increasing")
        if self.time_ms[0] != 0.0:
            raise ValueError("time_ms: must start at 0")
        return self


class SynchronizerCase(CaseModel):
    """A generic cone synchronizer run (seed 000)."""

    kind: Literal["synchronizer"]
    name: CaseName
    description: Description
    control: Control
    sleeve: Sleeve
    ring: Ring
    gear: Gear
    cone: Cone
    clearances: Clearances
    blocker: Blocker
    engaging_teeth: EngagingTeeth
    detent: Detent
    oil: Oil
    shift_force: ShiftForceTable
    simulation: Simulation
    driveline_vibration: DrivelineVibration | None = None

    @model_validator(mode="after")
    def _vibration_runs(self):
        """A vibration must keep the slip's sign before the cone acts, and the step must resolve it.

        The phase machine indexes the ring and loads the blocker on one side, ``d =
        sign(omega_s0 - omega_g0)``. An amplitude at least the initial speed difference would
        reverse the slip before the cone engages (the ring would index to the other side
        and back every period), which is outside the model; a smaller amplitude can reverse
        the slip only once the cone has reduced it, and the cone then locks when the slip
        crosses the synchronized band (docs/driveline_vibration.md).
        """
        vibration = self.driveline_vibration
        if vibration is None:
            return self
        difference_rpm = abs(self.sleeve.speed_rpm - self.gear.speed_rpm)
        if vibration.amplitude_rpm >= difference_rpm:
            raise ValueError(
                f"driveline_vibration.amplitude_rpm: {vibration.amplitude_rpm:g} rpm is not below the initial speed "
                f"difference |sleeve - gear| = {difference_rpm:g} rpm: the slip would reverse before the cone "
                "engages, so the ring has no index side (the model indexes on one side)"
            )
        steps_per_period = 1.0 / (vibration.frequency * self.simulation.step_size)
        if steps_per_period < MIN_STEPS_PER_VIBRATION_PERIOD:
            largest_step_ms = 1e3 / (MIN_STEPS_PER_VIBRATION_PERIOD * vibration.frequency)
            raise ValueError(
                f"driveline_vibration.frequency_Hz: {vibration.frequency:g} Hz gives {steps_per_period:.3g} steps "
                f"of simulation.step_size_ms per period, fewer than {MIN_STEPS_PER_VIBRATION_PERIOD}: the step "
                f"cannot resolve it; use step_size_ms <= {largest_step_ms:.3g}"
            )
        return self

    @model_validator(mode="after")
    def _can_synchronize(self):
        """The largest table force must hold the splash drag near zero slip, within the synchronized speed.

        In phase 2 the ring (splined to the gear) is driven by the regularized cone
        torque and braked by the ring's and the gear's splash drag, which near
        synchronization is ``(C_r + C_g) |omega_s|``; it opposes the approach when
        the gear must speed up in the direction it turns (``omega_s (omega_s -
        omega_g) > 0``). The largest force of the table is an upper bound of the
        pressing force, so a refusal is certain. Problem C prescribes the slip in
        phase 2: nothing to check.
        """
        if self.gear.speed_rpm == self.sleeve.speed_rpm:
            raise ValueError("gear.speed_rpm: equals sleeve.speed_rpm: nothing to synchronize")
        if abs(self.gear.speed_rpm - self.sleeve.speed_rpm) <= self.cone.synchronized_speed_rpm:
            # phase 2 watches the slip fall into the band, not being in it (it is re-entered at zero slip)
            raise ValueError(
                "gear.speed_rpm: within cone.synchronized_speed_rpm of sleeve.speed_rpm: already synchronized"
            )
        self.cone.warn_if_wedging("cone")
        if self.control.problem == "C":
            return self
        sleeve_speed, gear_speed = self.sleeve.speed, self.gear.speed
        if sleeve_speed * (sleeve_speed - gear_speed) <= 0.0:
            return self  # the drag helps the gear towards the sleeve speed
        capacity = self.cone.torque_lever * max(self.shift_force.force_N)
        drag = (self.gear.splash_coefficient + self.ring.splash_coefficient) * abs(sleeve_speed)
        stall = friction.regularized_stall_slip(capacity, drag, self.cone.regularization_speed)
        if stall == float("inf"):
            raise ValueError(
                f"shift_force.force_N: the largest force gives a cone torque of {capacity:.3g} N m, not more "
                f"than the splash drag {drag:.3g} N m at the sleeve speed: the gear can never be synchronized"
            )
        self.cone.require_synchronizing(stall, drag, "cone")
        return self
