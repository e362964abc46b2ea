"""The case section of a pneumatic shift cylinder: supply, chamber, valve, piston, spring and seal.

A single-acting cylinder fed from a supply through a valve that opens after
a delay over an opening time (its conductance grows linearly from 0). The
valve's flow law is a table chosen by its ``flow_law``: ``"iso6358"`` (sonic
conductance and critical pressure ratio, ISO 6358-1:2013) or ``"orifice"``
(the incompressible orifice of the Harpoon-Shift paper, seed 002: effective
area ``Cd A0`` and air density). docs/pneumatic_actuator.md gives the laws.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import CaseModel
from .limits import bounded

__all__ = ["Iso6358Valve", "OrificeValve", "PneumaticActuator"]

#: absolute pressures of the chamber's surroundings [bar]
AmbientPressureBar = bounded(0.5, 1.1, "bar", "the atmosphere from 5000 m altitude to sea level: 0.55-1.05 bar")


class Iso6358Valve(CaseModel):
    """A valve characterised by ISO 6358-1:2013: sonic conductance ``C`` and critical pressure ratio ``b``."""

    flow_law: Literal["iso6358"]
    sonic_conductance_l_s_bar: bounded(
        1e-4, 100.0, "dm^3/(s bar)", "shift valves have C of 0.01-5 dm^3/(s bar)", low_open=True
    )
    critical_pressure_ratio: bounded(
        0.0, 0.95, "", "ISO 6358 b of valves is 0.1-0.5; at 1 the subsonic law degenerates"
    )


class OrificeValve(CaseModel):
    """A sharp orifice with the incompressible law of seed 002: effective area ``Cd A0`` and air density."""

    flow_law: Literal["orifice"]
    discharge_area_mm2: bounded(
        1e-3, 500.0, "mm^2", "Cd A0 of shift valves: 0.1-50 mm^2 (seed 002: 0.61 x 7.07 mm^2)", low_open=True
    )
    air_density_kg_m3: bounded(0.5, 20.0, "kg/m^3", "air from altitude (0.7) to 15 bar (18 kg/m^3)")


class PneumaticActuator(CaseModel):
    """A single-acting pneumatic shift cylinder with a return spring; pressures are absolute.

    Refused: a supply at or below ambient (the piston never moves), and a
    supply whose blocked force ``(p_s - p_amb) A`` does not exceed the spring
    preload (it never leaves its rest position).
    """

    supply_pressure_bar: bounded(1.0, 25.0, "bar", "shop and truck air systems supply 4-13 bar absolute")
    ambient_pressure_bar: AmbientPressureBar
    supply_temperature_K: bounded(230.0, 400.0, "K", "supply air between -40 degC and 125 degC")
    piston_diameter_mm: bounded(5.0, 250.0, "mm", "shift cylinders have bores of 10-100 mm")
    dead_volume_cm3: bounded(
        1e-3, 2000.0, "cm^3", "the chamber volume at rest (ports, clearance): 0.1-100 cm^3", low_open=True
    )
    stroke_mm: bounded(0.1, 200.0, "mm", "shift strokes are 5-40 mm")
    polytropic_exponent: bounded(1.0, 1.4, "", "between isothermal (1) and adiabatic (gamma = 1.4) air")
    valve: Annotated[Iso6358Valve | OrificeValve, Field(discriminator="flow_law")]
    valve_delay_ms: bounded(0.0, 1000.0, "ms", "solenoid valves switch within 2-30 ms")
    valve_opening_time_ms: bounded(0.0, 1000.0, "ms", "a valve opens fully within a few ms (0: at once)")
    spring_rate_N_mm: bounded(0.0, 1000.0, "N/mm", "return springs of shift cylinders: 0-50 N/mm")
    spring_preload_N: bounded(0.0, 10000.0, "N", "return-spring preloads: 0-500 N")
    seal_friction_N: bounded(0.0, 2000.0, "N", "seal friction is a few percent of the full force: 5-100 N")
    seal_regularization_speed_mm_s: bounded(
        1e-3, 100.0, "mm/s", "v0 is a numerical device, far below piston speeds (0.1-1 m/s)", low_open=True
    )
    viscous_friction_Ns_m: bounded(0.0, 1e4, "N s/m", "viscous seal friction: 0-500 N s/m")

    @property
    def piston_area(self) -> float:
        """Piston area [m^2]."""
        return 0.25 * math.pi * self.piston_diameter**2

    @property
    def blocked_force(self) -> float:
        """Force [N] on a blocked piston at rest (travel 0) at full supply: ``(p_s - p_amb) A - F_0``."""
        return (self.supply_pressure - self.ambient_pressure) * self.piston_area - self.spring_preload

    @model_validator(mode="after")
    def _moves(self):
        if self.supply_pressure_bar <= self.ambient_pressure_bar:
            raise ValueError(
                f"supply_pressure_bar: must exceed ambient_pressure_bar = {self.ambient_pressure_bar:g} bar "
                f"(got {self.supply_pressure_bar:g}): a supply at or below ambient never moves the piston"
            )
        if self.blocked_force <= 0.0:
            raise ValueError(
                f"spring_preload_N: must be below the supply's force on the piston "
                f"{self.blocked_force + self.spring_preload:.4g} N (got {self.spring_preload_N:g}): "
                "the piston would never leave its rest position"
            )
        return self
