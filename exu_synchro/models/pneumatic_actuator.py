"""A pneumatic shift cylinder as a part of a phase model: the piston force and the chamber pressure state.

:class:`PneumaticDrive` adds to a :class:`~exu_synchro.models.phases.PhaseModel`
the force of a single-acting cylinder on one mechanical coordinate (the
piston, ``+x`` extending) and the first-order law of its chamber pressure,
carried as the velocity of a state coordinate (``M_ii = 1``, its applied
"force" is the rate; see ``PhaseModel.state_coordinates``)::

    V = V_0 + A (x - x_0)
    p' = n / V (R T_s m'(t, p) - p A x')                       (Richer & Hurmuzlu 2000)
    F  = (p - p_amb) A - (F_0 + k (x - x_0)) - F_s (1 - exp(-|x'|/v0)) sign(x') - c x'
    m'(t, p) = s(t) m'_valve(p_s, p),   s = clip((t - t_delay) / t_open, 0, 1)

The state's velocity is the pressure in bar (:data:`PRESSURE_SCALE` Pa per
unit), so that its Newton increments are of the size of the mechanical ones;
concept models read the pressure only through :meth:`PneumaticDrive.pressure`.

Simplified (docs/pneumatic_actuator.md): one chamber filled from the supply,
no exhaust (the release of a shift is not modelled); no end stops (the
concept model keeps the piston within ``[x_0, x_0 + stroke]``, where the
volume stays positive); polytropic chamber without a heat-transfer law.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..cases.pneumatics import PneumaticActuator
from ..physics import pneumatics
from ..units import BAR
from .phases import OutputSeries

__all__ = ["PRESSURE_SCALE", "PneumaticDrive"]

#: Pa per unit of the pressure state's velocity (the state is the pressure in bar)
PRESSURE_SCALE = BAR


@dataclass(frozen=True)
class PneumaticDrive:
    """The cylinder of a validated :class:`PneumaticActuator` acting on coordinate ``piston``.

    Parameters
    ----------
    actuator : PneumaticActuator
        The case section.
    piston : int
        Mechanical coordinate the piston force acts on (``+x`` extends the cylinder).
    pressure_state : int
        State coordinate whose velocity is the chamber pressure / :data:`PRESSURE_SCALE`.
    piston_origin : float
        Piston coordinate [m] at which the chamber holds its dead volume (the spring its preload).
    """

    actuator: PneumaticActuator
    piston: int
    pressure_state: int
    piston_origin: float = 0.0

    def __post_init__(self):
        # the SI values as plain floats: the laws run at every Newton iteration
        object.__setattr__(self, "_cylinder", _Cylinder.of(self.actuator))

    # -- the laws --------------------------------------------------------------------------------------------

    def initial_state(self) -> float:
        """Velocity of the pressure state at ``t = 0``: the chamber holds ambient air."""
        return self.actuator.ambient_pressure / PRESSURE_SCALE

    def pressure(self, v):
        """Chamber absolute pressure [Pa] from the velocities ``v`` (a vector, or an (n, N) stack)."""
        return PRESSURE_SCALE * v[self.pressure_state]

    def valve_opening(self, t):
        """Fraction of the valve's conductance open at ``t`` (0 before the delay, linear to 1)."""
        delay, opening = self._cylinder.valve_delay, self._cylinder.valve_opening_time
        if opening <= 0.0:
            return np.where(np.asarray(t) >= delay, 1.0, 0.0) if np.ndim(t) else float(t >= delay)
        if np.ndim(t):
            return np.clip((np.asarray(t, float) - delay) / opening, 0.0, 1.0)
        return min(max((t - delay) / opening, 0.0), 1.0)

    def mass_flow(self, t, pressure):
        """Mass flow [kg/s] from the supply into the chamber at chamber pressure ``pressure`` [Pa]."""
        return self.valve_opening(t) * self._valve_flow(pressure)

    def _valve_flow(self, pressure):
        """Mass flow [kg/s] of the fully open valve at the chamber pressure."""
        cylinder = self._cylinder
        return cylinder.flow_law(cylinder.supply_pressure, pressure, *cylinder.flow_parameters)

    def _valve_slope(self, pressure) -> float:
        """``d m'_valve / d p`` at the chamber pressure (fully open valve)."""
        cylinder = self._cylinder
        return cylinder.flow_slopes(cylinder.supply_pressure, pressure, *cylinder.flow_parameters)[1]

    def _chamber(self, q, v):
        """``(travel, speed, pressure, volume)`` of the piston and chamber."""
        travel = q[self.piston] - self.piston_origin
        return travel, v[self.piston], self.pressure(v), self._cylinder.dead_volume + self._cylinder.area * travel

    def _rate(self, t, pressure, volume, speed):
        """The chamber pressure's rate [Pa/s]."""
        cylinder = self._cylinder
        return pneumatics.chamber_pressure_rate(
            pressure,
            volume,
            cylinder.area * speed,
            self.mass_flow(t, pressure),
            cylinder.supply_temperature,
            cylinder.exponent,
        )

    def force(self, q, v):
        """Net piston force [N] along ``+x`` (pressure, return spring, seal friction)."""
        travel, speed, pressure, _ = self._chamber(q, v)
        return self._force(pressure, travel, speed)

    def _force(self, pressure, travel, speed):
        cylinder = self._cylinder
        return pneumatics.piston_force(
            pressure,
            cylinder.ambient_pressure,
            cylinder.area,
            travel,
            speed,
            cylinder.spring_rate,
            cylinder.spring_preload,
            cylinder.seal_friction,
            cylinder.viscous_friction,
            cylinder.seal_speed,
        )

    # -- the PhaseModel interface ------------------------------------------------------------------------

    def add_force(self, t, q, v, total):
        """Add the piston force and the pressure state's rate to ``total`` (a vector, or an (n, N) stack)."""
        travel, speed, pressure, volume = self._chamber(q, v)
        total[self.piston] += self._force(pressure, travel, speed)
        total[self.pressure_state] += self._rate(t, pressure, volume, speed) / PRESSURE_SCALE
        return total

    def add_jacobian(self, t, q, v, d_q, d_v):
        """Add the analytic derivatives of :meth:`add_force` (one state) to the (n, n) matrices."""
        cylinder = self._cylinder
        area, n, gas_constant = cylinder.area, cylinder.exponent, pneumatics.AIR.gas_constant
        travel, speed, pressure, volume = self._chamber(q, v)
        rate = self._rate(t, pressure, volume, speed)
        d_force_d_p, d_force_d_x, d_force_d_v = pneumatics.piston_force_slopes(
            speed, area, cylinder.spring_rate, cylinder.seal_friction, cylinder.viscous_friction, cylinder.seal_speed
        )
        piston, state = self.piston, self.pressure_state
        d_q[piston, piston] += d_force_d_x
        d_v[piston, piston] += d_force_d_v
        d_v[piston, state] += d_force_d_p * PRESSURE_SCALE
        flow_slope = self.valve_opening(t) * self._valve_slope(pressure)
        # p' = n / V (R T m' - p A x'): the state's velocity is p / S, so d(p'/S)/d(p/S) = dp'/dp
        d_v[state, state] += n / volume * (gas_constant * cylinder.supply_temperature * flow_slope - area * speed)
        d_q[state, piston] += -area / volume * rate / PRESSURE_SCALE
        d_v[state, piston] += -n * pressure * area / volume / PRESSURE_SCALE

    def powers(self, t, q, v) -> dict:
        """Mechanical powers [W] of the cylinder on the piston (vectors, or (n, N) stacks).

        ``actuator``: the gauge pressure force times the piston speed;
        ``actuator_spring``: the return spring's; ``actuator_seal``: the seal
        friction's (negative). Their sum is the net force times the speed.
        """
        cylinder = self._cylinder
        travel, speed, pressure, _ = self._chamber(q, v)
        pressure_force = (pressure - cylinder.ambient_pressure) * cylinder.area
        spring = -(cylinder.spring_preload + cylinder.spring_rate * travel)
        seal = self._force(pressure, travel, speed) - pressure_force - spring
        return {"actuator": pressure_force * speed, "actuator_spring": spring * speed, "actuator_seal": seal * speed}

    def _history_states(self, history):
        q, v = history.positions.T, history.velocities.T
        return history.time, q, v

    def outputs(self) -> tuple:
        """Series of the chamber pressure [Pa], the net piston force [N] and the mass flow into the chamber [kg/s]."""

        def chamber_pressure(history):
            return self.pressure(history.velocities.T)

        def actuator_force(history):
            _, q, v = self._history_states(history)
            return self.force(q, v)

        def mass_flow(history):
            t, _, v = self._history_states(history)
            return self.mass_flow(t, self.pressure(v))

        return (
            OutputSeries("chamber_pressure", "Pa", chamber_pressure, "absolute pressure in the cylinder chamber"),
            OutputSeries("actuator_force", "N", actuator_force, "net piston force: pressure, spring and seal"),
            OutputSeries("mass_flow", "kg/s", mass_flow, "air mass flow from the supply into the chamber"),
        )

    def gas_energy(self, history) -> dict:
        """The energy balance [J] of the chamber's gas over a run, from its recorded samples.

        ``enthalpy_in`` (``cp T_s m'`` integrated), ``pdv_work`` (``p V'``
        integrated: the gas's work on the piston and atmosphere),
        ``heat_to_walls`` (the heat that makes the change polytropic,
        :func:`~exu_synchro.physics.pneumatics.heat_to_walls_rate`), and
        ``internal_energy_change`` (``p V / (gamma - 1)`` at the end less at the
        start, from the states); ``error`` = change - (enthalpy - work - heat).
        The integrals are trapezoidal over the samples.
        """
        t, q, v = self._history_states(history)
        cylinder = self._cylinder
        travel, speed, pressure, volume = self._chamber(q, v)
        flow = self.mass_flow(t, pressure)
        volume_rate = cylinder.area * speed
        enthalpy = float(np.trapezoid(pneumatics.AIR.cp * cylinder.supply_temperature * flow, t))
        work = float(np.trapezoid(pressure * volume_rate, t))
        heat_rate = pneumatics.heat_to_walls_rate(
            pressure, volume_rate, flow, cylinder.supply_temperature, cylinder.exponent
        )
        heat = float(np.trapezoid(heat_rate, t))
        energy = pneumatics.internal_energy(pressure, volume)
        change = float(energy[-1] - energy[0])
        return {
            "enthalpy_in": enthalpy,
            "internal_energy_change": change,
            "pdv_work": work,
            "heat_to_walls": heat,
            "error": change - (enthalpy - work - heat),
        }


@dataclass(frozen=True)
class _Cylinder:
    """The SI values of a :class:`PneumaticActuator` as plain floats (see its fields for their meaning)."""

    area: float
    supply_pressure: float
    ambient_pressure: float
    supply_temperature: float
    dead_volume: float
    exponent: float
    valve_delay: float
    valve_opening_time: float
    flow_law: Callable  # ``law(supply_pressure, chamber_pressure, *flow_parameters)`` of the valve's flow law
    flow_slopes: Callable  # its slopes (d/d supply, d/d chamber pressure), same arguments
    flow_parameters: tuple
    spring_rate: float
    spring_preload: float
    seal_friction: float
    seal_speed: float
    viscous_friction: float

    @classmethod
    def of(cls, actuator: PneumaticActuator) -> _Cylinder:
        valve = actuator.valve
        if valve.flow_law == "iso6358":
            laws = pneumatics.iso6358_mass_flow, pneumatics.iso6358_mass_flow_slopes
            parameters = (actuator.supply_temperature, valve.sonic_conductance, valve.critical_pressure_ratio)
        else:
            laws = pneumatics.orifice_mass_flow, pneumatics.orifice_mass_flow_slopes
            parameters = (valve.air_density_kg_m3, valve.discharge_area)
        return cls(
            area=actuator.piston_area,
            supply_pressure=actuator.supply_pressure,
            ambient_pressure=actuator.ambient_pressure,
            supply_temperature=actuator.supply_temperature,
            dead_volume=actuator.dead_volume,
            exponent=actuator.polytropic_exponent,
            valve_delay=actuator.valve_delay,
            valve_opening_time=actuator.valve_opening_time,
            flow_law=laws[0],
            flow_slopes=laws[1],
            flow_parameters=parameters,
            spring_rate=actuator.spring_rate,
            spring_preload=actuator.spring_preload,
            seal_friction=actuator.seal_friction,
            seal_speed=actuator.seal_regularization_speed,
            viscous_friction=actuator.viscous_friction,
        )
