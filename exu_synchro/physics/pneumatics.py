"""Pneumatic laws of a shift cylinder: orifice mass flow, chamber pressure, piston force (SI, scalars or arrays).

The chamber is an ideal gas changing polytropically (``n = 1`` isothermal,
``n = gamma`` adiabatic). Its pressure follows the energy equation of a
control volume in the form of E. Richer and Y. Hurmuzlu, "A high performance
pneumatic force actuator system: Part I - Nonlinear mathematical model",
ASME J. Dyn. Syst. Meas. Control 122 (2000)::

    p' = n / V (R T_in m' - p V')

The mass flow through the valve is the ISO 6358-1:2013 law of a pneumatic
component with sonic conductance ``C`` and critical pressure ratio ``b``
(choked below ``b``, elliptic subsonic above), or the incompressible orifice
law ``Q = Cd A0 sqrt(2 |dp| / rho) sign(dp)`` of the Harpoon-Shift paper
(seed 002). Both have an infinite slope at equal pressures; both are made
linear there (the laminar part of ISO 6358-3:2014 above a pressure ratio of
:data:`LAMINAR_PRESSURE_RATIO`) so that Newton iterations and RADAU5 see a
finite Jacobian.

Simplifications (docs/pneumatic_actuator.md): reverse flow (out of the
chamber into the supply) uses the supply temperature in the ISO law; no heat
transfer law, the exponent ``n`` stands for it; the orifice law assumes a
constant density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .friction import regularized_coulomb, regularized_coulomb_slope

__all__ = [
    "Gas",
    "AIR",
    "ISO_REFERENCE_DENSITY",
    "ISO_REFERENCE_TEMPERATURE",
    "LAMINAR_PRESSURE_RATIO",
    "LAMINAR_PRESSURE_DIFFERENCE",
    "iso6358_mass_flow",
    "iso6358_mass_flow_slopes",
    "orifice_mass_flow",
    "orifice_mass_flow_slopes",
    "chamber_pressure_rate",
    "heat_to_walls_rate",
    "internal_energy",
    "choked_fill_pressure",
    "subsonic_fill_pressure",
    "piston_force",
    "piston_force_slopes",
]


@dataclass(frozen=True)
class Gas:
    """An ideal gas: specific gas constant ``R`` [J/(kg K)] and heat-capacity ratio ``gamma``."""

    gas_constant: float
    heat_capacity_ratio: float

    @property
    def cp(self) -> float:
        """Specific heat at constant pressure [J/(kg K)]: gamma R / (gamma - 1)."""
        return self.heat_capacity_ratio * self.gas_constant / (self.heat_capacity_ratio - 1.0)


#: Dry air: R = 287.05 J/(kg K) (molar mass 28.9647 g/mol of the ICAO/ISO 2533 standard atmosphere), and
#: gamma = 1.4 (diatomic ideal gas, the value of Richer & Hurmuzlu 2000 and of ISO 6358).
AIR = Gas(287.05, 1.4)
#: ISO 6358-1 / ISO 8778 standard reference atmosphere: density 1.185 kg/m^3 at 20 degC, 100 kPa, 65 % RH
ISO_REFERENCE_DENSITY = 1.185
#: ISO 6358-1 / ISO 8778 reference temperature [K] (20 degC)
ISO_REFERENCE_TEMPERATURE = 293.15
#: ISO 6358-3:2014: above this downstream/upstream pressure ratio the flow is taken laminar (linear in dp)
LAMINAR_PRESSURE_RATIO = 0.999
#: the orifice law is linear below this pressure difference [Pa]: 1e-3 of an atmosphere, as the ISO ratio
LAMINAR_PRESSURE_DIFFERENCE = 100.0


def _iso6358_per_scale(upstream, downstream, b):
    """``(g, dg/dp_up, dg/dp_down)`` of the signed ISO law per unit ``C rho0 sqrt(T0/T)``, for floats.

    Written for one state (the Jacobian of a step calls it at every Newton
    iteration); arrays go through :data:`_ISO6358_ARRAYS`.
    """
    forward = upstream >= downstream
    high, low = (upstream, downstream) if forward else (downstream, upstream)
    ratio = low / high
    if ratio <= b:  # choked: the flow depends on the upstream pressure alone
        flow, d_high, d_low = high, 1.0, 0.0
    elif ratio > LAMINAR_PRESSURE_RATIO:  # the straight line of ISO 6358-3 that meets the ellipse at r_l
        laminar_u = (LAMINAR_PRESSURE_RATIO - b) / (1.0 - b)
        gain = math.sqrt(1.0 - laminar_u**2) / (1.0 - LAMINAR_PRESSURE_RATIO)
        flow, d_high, d_low = gain * (high - low), gain, -gain
    else:
        u = (ratio - b) / (1.0 - b)
        root = math.sqrt(1.0 - u**2)
        flow, d_high, d_low = high * root, root + u * ratio / ((1.0 - b) * root), -u / ((1.0 - b) * root)
    # backwards, the upstream pressure is the low one and the flow's sign flips
    return (flow, d_high, d_low) if forward else (-flow, -d_low, -d_high)


_ISO6358_ARRAYS = np.vectorize(_iso6358_per_scale, otypes=[float, float, float])


def _iso6358(upstream_pressure, downstream_pressure, upstream_temperature, sonic_conductance, b):
    """``(m', dm'/dp_up, dm'/dp_down)`` of the ISO law, floats or arrays."""
    scalar = np.ndim(upstream_pressure) == 0 and np.ndim(downstream_pressure) == 0
    law = _iso6358_per_scale if scalar else _ISO6358_ARRAYS
    flow, d_up, d_down = law(upstream_pressure, downstream_pressure, b)
    scale = _iso6358_scale(upstream_temperature, sonic_conductance)
    return scale * flow, scale * d_up, scale * d_down


def _iso6358_scale(upstream_temperature, sonic_conductance):
    return sonic_conductance * ISO_REFERENCE_DENSITY * math.sqrt(ISO_REFERENCE_TEMPERATURE / upstream_temperature)


def _signed(value):
    return float(value) if np.ndim(value) == 0 else value


def iso6358_mass_flow(
    upstream_pressure, downstream_pressure, upstream_temperature, sonic_conductance, critical_pressure_ratio
):
    """Mass flow [kg/s] of ISO 6358-1:2013 through a component, signed (negative when it runs backwards).

    With ``r = p_low / p_high`` and ``K = C rho0 sqrt(T0 / T)`` (ISO reference
    :data:`ISO_REFERENCE_DENSITY`, :data:`ISO_REFERENCE_TEMPERATURE`)::

        m' = K p_high                                       r <= b       (choked)
        m' = K p_high sqrt(1 - ((r - b) / (1 - b))^2)       b < r <= r_l (subsonic)
        m' = K (p_high - p_low) sqrt(1 - u_l^2) / (1 - r_l) r > r_l      (laminar, ISO 6358-3:2014)

    ``r_l`` = :data:`LAMINAR_PRESSURE_RATIO`, ``u_l = (r_l - b) / (1 - b)``: the
    laminar part is the straight line that meets the subsonic law at ``r_l``, so
    the flow is continuous and its slope finite at equal pressures (where the
    subsonic law's is infinite). The temperature is that of the upstream gas as
    given, also for a reversed flow (a simplification).

    Parameters
    ----------
    upstream_pressure, downstream_pressure : float or array
        Absolute pressures [Pa].
    upstream_temperature : float
        [K].
    sonic_conductance : float
        ``C`` [m^3/(s Pa)].
    critical_pressure_ratio : float
        ``b`` in [0, r_l).
    """
    args = upstream_temperature, sonic_conductance, critical_pressure_ratio
    return _signed(_iso6358(upstream_pressure, downstream_pressure, *args)[0])


def iso6358_mass_flow_slopes(
    upstream_pressure, downstream_pressure, upstream_temperature, sonic_conductance, critical_pressure_ratio
):
    """``(d m'/d p_up, d m'/d p_down)`` of :func:`iso6358_mass_flow` [kg/(s Pa)] (analytic, for Jacobians)."""
    args = upstream_temperature, sonic_conductance, critical_pressure_ratio
    _, d_up, d_down = _iso6358(upstream_pressure, downstream_pressure, *args)
    return _signed(d_up), _signed(d_down)


def orifice_mass_flow(
    upstream_pressure, downstream_pressure, density, discharge_area, laminar_pressure_difference=None
):
    """Mass flow [kg/s] of the incompressible orifice law (seed 002): ``rho Cd A0 sqrt(2 |dp| / rho) sign(dp)``.

    ``discharge_area`` is ``Cd A0`` [m^2], ``density`` [kg/m^3] the (constant)
    air density. Below ``|dp| = dp_l`` (default
    :data:`LAMINAR_PRESSURE_DIFFERENCE`) the flow is the straight line
    ``Cd A0 sqrt(2 rho dp_l) dp / dp_l`` that meets the square-root law at
    ``dp_l``: finite slope at ``dp = 0``.
    """
    limit = LAMINAR_PRESSURE_DIFFERENCE if laminar_pressure_difference is None else laminar_pressure_difference
    difference = np.asarray(upstream_pressure, float) - np.asarray(downstream_pressure, float)
    size = np.abs(difference)
    gain = discharge_area * np.sqrt(2.0 * density)
    flow = gain * np.where(size > limit, np.sqrt(size), size / math.sqrt(limit)) * np.sign(difference)
    return _signed(flow)


def orifice_mass_flow_slopes(
    upstream_pressure, downstream_pressure, density, discharge_area, laminar_pressure_difference=None
):
    """``(d m'/d p_up, d m'/d p_down)`` of :func:`orifice_mass_flow` [kg/(s Pa)]."""
    limit = LAMINAR_PRESSURE_DIFFERENCE if laminar_pressure_difference is None else laminar_pressure_difference
    size = np.abs(np.asarray(upstream_pressure, float) - np.asarray(downstream_pressure, float))
    slope = discharge_area * np.sqrt(2.0 * density) / np.sqrt(np.maximum(size, limit)) * np.where(size > limit, 0.5, 1)
    return _signed(slope), _signed(-slope)


def chamber_pressure_rate(
    pressure, volume, volume_rate, mass_flow, inflow_temperature, polytropic_exponent, gas: Gas = AIR
):
    """``p' = n / V (R T_in m' - p V')`` [Pa/s] of a chamber (Richer & Hurmuzlu 2000, their polytropic form)."""
    return polytropic_exponent / volume * (gas.gas_constant * inflow_temperature * mass_flow - pressure * volume_rate)


def heat_to_walls_rate(pressure, volume_rate, mass_flow, inflow_temperature, polytropic_exponent, gas: Gas = AIR):
    """Heat flow [W] from the gas to the walls that makes the chamber polytropic with exponent ``n``.

    The energy balance ``U' = cp T_in m' - p V' - Q'`` with ``U = p V / (gamma - 1)``
    and :func:`chamber_pressure_rate` gives
    ``Q' = (gamma - n) / (gamma - 1) (R T_in m' - p V')``: zero when adiabatic.
    """
    gamma = gas.heat_capacity_ratio
    return (
        (gamma - polytropic_exponent)
        / (gamma - 1.0)
        * (gas.gas_constant * inflow_temperature * mass_flow - pressure * volume_rate)
    )


def internal_energy(pressure, volume, gas: Gas = AIR):
    """Internal energy [J] of an ideal gas with constant heat capacities: ``p V / (gamma - 1)``."""
    return pressure * volume / (gas.heat_capacity_ratio - 1.0)


def _fill_rate_scale(volume, supply_pressure, supply_temperature, sonic_conductance, polytropic_exponent, gas):
    """``n R T_s K p_s / V`` [Pa/s]: the pressure rate of a closed volume filled choked."""
    scale = _iso6358_scale(supply_temperature, sonic_conductance)
    return polytropic_exponent * gas.gas_constant * supply_temperature * scale * supply_pressure / volume


def choked_fill_pressure(
    t,
    initial_pressure,
    supply_pressure,
    volume,
    supply_temperature,
    sonic_conductance,
    polytropic_exponent,
    gas: Gas = AIR,
):
    """Pressure [Pa] of a fixed volume filled through a choked ISO 6358 component: a straight line in time.

    The choked flow depends on the supply alone, so ``p = p_0 + n R T_s C rho0
    sqrt(T0/T_s) p_s t / V``, valid while ``p <= b p_s``.
    """
    rate = _fill_rate_scale(volume, supply_pressure, supply_temperature, sonic_conductance, polytropic_exponent, gas)
    return initial_pressure + rate * np.asarray(t, float)


def subsonic_fill_pressure(
    t,
    initial_pressure,
    supply_pressure,
    volume,
    supply_temperature,
    sonic_conductance,
    critical_pressure_ratio,
    polytropic_exponent,
    gas: Gas = AIR,
):
    """Pressure [Pa] of a fixed volume filled through a subsonic ISO 6358 component (closed form).

    With ``u = (p / p_s - b) / (1 - b)``, ``u' = k sqrt(1 - u^2)`` and
    ``k = n R T_s C rho0 sqrt(T0/T_s) / (V (1 - b))``, so ``arcsin u`` grows
    linearly: ``u = sin(arcsin u_0 + k t)``. Valid from ``p_0 >= b p_s`` while the
    ratio stays below :data:`LAMINAR_PRESSURE_RATIO`.
    """
    b = critical_pressure_ratio
    rate = _fill_rate_scale(volume, supply_pressure, supply_temperature, sonic_conductance, polytropic_exponent, gas)
    u0 = (initial_pressure / supply_pressure - b) / (1.0 - b)
    u = np.sin(np.arcsin(u0) + rate / (supply_pressure * (1.0 - b)) * np.asarray(t, float))
    return supply_pressure * (b + (1.0 - b) * u)


def piston_force(
    pressure,
    ambient_pressure,
    area,
    travel,
    speed,
    spring_rate,
    spring_preload,
    seal_friction,
    viscous_friction,
    friction_regularization_speed,
):
    """Net force [N] of a single-acting cylinder on its rod, along the extension.

    ``F = (p - p_amb) A - (F_0 + k x) - F_s (1 - exp(-|v|/v0)) sign(v) - c v``:
    the gauge pressure on the piston, the return spring (preload ``F_0`` at
    ``x = 0``, rate ``k``), the seal's Coulomb friction regularized as
    :func:`~exu_synchro.physics.friction.regularized_coulomb`, and viscous friction.
    """
    seal = regularized_coulomb(seal_friction, speed, friction_regularization_speed)
    spring = spring_preload + spring_rate * travel
    return (pressure - ambient_pressure) * area - spring - seal - viscous_friction * speed


def piston_force_slopes(speed, area, spring_rate, seal_friction, viscous_friction, friction_regularization_speed):
    """``(dF/dp, dF/dx, dF/dv)`` of :func:`piston_force` at a (scalar) speed."""
    seal_slope = regularized_coulomb_slope(seal_friction, float(speed), friction_regularization_speed)
    return area, -spring_rate, -seal_slope - viscous_friction
