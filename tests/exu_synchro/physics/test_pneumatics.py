"""Pneumatic laws against closed forms, their analytic slopes and the energy balance of the chamber gas."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from exu_synchro.physics import pneumatics as pn

SUPPLY, AMBIENT, TEMPERATURE = 7e5, 1e5, 293.15  # assumed: a 6 bar gauge shop supply at 20 degC
CONDUCTANCE, CRITICAL = 5e-9, 0.3  # assumed: C = 0.5 dm^3/(s bar), b = 0.3 (a small solenoid valve)
VOLUME = 5e-5  # assumed: a 50 cm^3 chamber


def _fill(exponent, initial, end):
    """Pressure of the fixed VOLUME filled from SUPPLY, integrated by RADAU5 at rtol 1e-10."""

    def rate(t, p):
        flow = pn.iso6358_mass_flow(SUPPLY, p[0], TEMPERATURE, CONDUCTANCE, CRITICAL)
        return [pn.chamber_pressure_rate(p[0], VOLUME, 0.0, flow, TEMPERATURE, exponent)]

    times = np.linspace(0.0, end, 21)
    solution = solve_ivp(rate, (0.0, end), [initial], method="Radau", t_eval=times, rtol=1e-10, atol=1e-6)
    return times, solution.y[0]


@pytest.mark.parametrize("exponent", [1.0, 1.4])
def test_choked_fill_of_a_closed_volume_is_the_straight_line(exponent):
    """Choked, the flow depends on the supply alone: p rises linearly, n times faster adiabatic."""
    slope = pn.choked_fill_pressure(1.0, 0.0, SUPPLY, VOLUME, TEMPERATURE, CONDUCTANCE, exponent)
    end = 0.99 * (CRITICAL * SUPPLY - AMBIENT) / slope  # stays choked
    times, pressure = _fill(exponent, AMBIENT, end)
    closed = pn.choked_fill_pressure(times, AMBIENT, SUPPLY, VOLUME, TEMPERATURE, CONDUCTANCE, exponent)
    # 1e-3 as asked; RADAU5 integrates a constant rate exactly (measured 3e-16)
    assert pressure == pytest.approx(closed, rel=1e-3)
    assert pressure[-1] > 1.5 * AMBIENT  # a real rise, not a flat line


@pytest.mark.parametrize("exponent", [1.0, 1.4])
def test_subsonic_fill_has_a_linear_arcsine(exponent):
    """From ``p_0 = b p_s`` the flow is subsonic: ``arcsin u`` grows linearly until the laminar ratio."""
    start = CRITICAL * SUPPLY
    u_laminar = (pn.LAMINAR_PRESSURE_RATIO - CRITICAL) / (1.0 - CRITICAL)
    slope = pn.choked_fill_pressure(1.0, 0.0, SUPPLY, VOLUME, TEMPERATURE, CONDUCTANCE, exponent)
    end = 0.98 * math.asin(u_laminar) * SUPPLY * (1.0 - CRITICAL) / slope
    times, pressure = _fill(exponent, start, end)
    args = (SUPPLY, VOLUME, TEMPERATURE, CONDUCTANCE, CRITICAL, exponent)
    closed = pn.subsonic_fill_pressure(times, start, *args)
    assert pressure == pytest.approx(closed, rel=1e-3)  # measured 2e-11 (RADAU5 at rtol 1e-10)
    u = (pressure / SUPPLY - CRITICAL) / (1.0 - CRITICAL)
    arcsine = np.arcsin(np.clip(u, -1.0, 1.0))
    assert np.diff(arcsine) == pytest.approx(np.full(times.size - 1, arcsine[1] - arcsine[0]), rel=1e-3)
    assert pressure[-1] > 0.95 * SUPPLY


def test_the_iso_law_is_continuous_signed_and_linear_near_equal_pressures():
    flow = pn.iso6358_mass_flow
    choked = CONDUCTANCE * pn.ISO_REFERENCE_DENSITY * SUPPLY  # at T = T0
    assert flow(SUPPLY, 0.2 * SUPPLY, pn.ISO_REFERENCE_TEMPERATURE, CONDUCTANCE, CRITICAL) == pytest.approx(choked)
    # reversed pressures reverse the flow
    assert flow(2e5, 5e5, TEMPERATURE, CONDUCTANCE, CRITICAL) == pytest.approx(
        -flow(5e5, 2e5, TEMPERATURE, CONDUCTANCE, CRITICAL)
    )
    assert flow(SUPPLY, SUPPLY, TEMPERATURE, CONDUCTANCE, CRITICAL) == 0.0
    ratio = pn.LAMINAR_PRESSURE_RATIO
    below, above = (
        flow(SUPPLY, r * SUPPLY, TEMPERATURE, CONDUCTANCE, CRITICAL) for r in (ratio - 1e-12, ratio + 1e-12)
    )
    assert below == pytest.approx(above, rel=1e-6)  # the laminar line meets the subsonic ellipse
    # linear in the laminar zone: half the pressure difference, half the flow
    near = [flow(SUPPLY, SUPPLY * (1.0 - d), TEMPERATURE, CONDUCTANCE, CRITICAL) for d in (4e-4, 2e-4)]
    assert near[1] == pytest.approx(0.5 * near[0], rel=1e-12)
    # arrays work and agree with scalars
    downstream = np.array([1e5, 3e5, 6.995e5, 8e5])
    values = flow(SUPPLY, downstream, TEMPERATURE, CONDUCTANCE, CRITICAL)
    assert values == pytest.approx([flow(SUPPLY, p, TEMPERATURE, CONDUCTANCE, CRITICAL) for p in downstream])
    slopes = pn.iso6358_mass_flow_slopes(SUPPLY, downstream, TEMPERATURE, CONDUCTANCE, CRITICAL)
    for i, p in enumerate(downstream):
        assert np.array(slopes)[:, i] == pytest.approx(
            pn.iso6358_mass_flow_slopes(SUPPLY, p, TEMPERATURE, CONDUCTANCE, CRITICAL)
        )


@pytest.mark.parametrize("downstream", [1e5, 2.5e5, 5e5, 6.9995e5, 7e5, 7.0003e5, 9e5])
def test_analytic_slopes_match_central_differences(downstream):
    """Choked, subsonic, laminar and reversed: the slopes used by the Jacobians are the laws' derivatives."""
    step = 1e-3  # Pa: central differences, error ~ step^2 f''' (the laminar zone is 700 Pa wide)
    args = (TEMPERATURE, CONDUCTANCE, CRITICAL)
    d_up, d_down = pn.iso6358_mass_flow_slopes(SUPPLY, downstream, *args)
    f = pn.iso6358_mass_flow
    up_fd = (f(SUPPLY + step, downstream, *args) - f(SUPPLY - step, downstream, *args)) / (2 * step)
    down_fd = (f(SUPPLY, downstream + step, *args) - f(SUPPLY, downstream - step, *args)) / (2 * step)
    scale = CONDUCTANCE * pn.ISO_REFERENCE_DENSITY / (1.0 - pn.LAMINAR_PRESSURE_RATIO)  # the steepest slope
    assert d_up == pytest.approx(up_fd, abs=1e-6 * scale)
    assert d_down == pytest.approx(down_fd, abs=1e-6 * scale)
    o_up, o_down = pn.orifice_mass_flow_slopes(SUPPLY, downstream, 1.225, 4.3e-6)
    g = pn.orifice_mass_flow
    assert o_down == pytest.approx(
        (g(SUPPLY, downstream + step, 1.225, 4.3e-6) - g(SUPPLY, downstream - step, 1.225, 4.3e-6)) / (2 * step),
        rel=1e-5,
    )
    assert o_up == -o_down


def test_the_orifice_law_is_seed_002s_square_root_and_linear_near_zero():
    density, area = 1.225, 0.61 * 7.07e-6  # seed 002 Appendix C: rho_air, C_d, A_0
    dp = 5e5
    volume_flow = area * math.sqrt(2.0 * dp / density)
    assert pn.orifice_mass_flow(6e5, 1e5, density, area) == pytest.approx(density * volume_flow, rel=1e-12)
    assert pn.orifice_mass_flow(1e5, 6e5, density, area) == pytest.approx(-density * volume_flow, rel=1e-12)
    limit = pn.LAMINAR_PRESSURE_DIFFERENCE
    edge = pn.orifice_mass_flow(1e5 + limit, 1e5, density, area)
    assert pn.orifice_mass_flow(1e5 + 0.5 * limit, 1e5, density, area) == pytest.approx(0.5 * edge, rel=1e-12)
    assert edge == pytest.approx(area * math.sqrt(2.0 * density * limit), rel=1e-12)


@pytest.mark.parametrize("exponent", [1.0, 1.2, 1.4])
def test_the_gas_energy_closes_with_a_moving_piston(exponent):
    """Chamber filling while its volume grows: ``U(end) - U(0) = H_in - W_pdV - Q_walls`` to 1e-3.

    The enthalpy, work and heat are integrated alongside the pressure; the
    internal energy comes from the states, ``p V / (gamma - 1)``. Adiabatic,
    the heat is zero, so the balance checks the pressure law itself.
    """
    area, stroke, period = 5e-4, 0.02, 0.05

    def volume(t):
        return VOLUME + area * 0.5 * stroke * (1.0 - math.cos(math.pi * t / period)), area * 0.5 * stroke * (
            math.pi / period
        ) * math.sin(math.pi * t / period)

    def rate(t, y):
        v, v_rate = volume(t)
        flow = pn.iso6358_mass_flow(SUPPLY, y[0], TEMPERATURE, CONDUCTANCE, CRITICAL)
        return [
            pn.chamber_pressure_rate(y[0], v, v_rate, flow, TEMPERATURE, exponent),
            pn.AIR.cp * TEMPERATURE * flow,
            y[0] * v_rate,
            pn.heat_to_walls_rate(y[0], v_rate, flow, TEMPERATURE, exponent),
        ]

    solution = solve_ivp(rate, (0.0, period), [AMBIENT, 0.0, 0.0, 0.0], method="Radau", rtol=1e-10, atol=1e-9)
    pressure, enthalpy, work, heat = solution.y[:, -1]
    change = pn.internal_energy(pressure, volume(period)[0]) - pn.internal_energy(AMBIENT, VOLUME)
    assert change == pytest.approx(enthalpy - work - heat, rel=1e-3)
    assert work > 0.02 * enthalpy  # the piston does take work (measured 4.5 % isothermal)
    if exponent == 1.4:
        assert heat == 0.0
    else:
        assert heat > 0.0  # a slower-than-adiabatic rise: the walls take heat


def test_a_blocked_piston_gives_the_supply_force():
    area = 5e-4
    force = pn.piston_force(SUPPLY, AMBIENT, area, 0.01, 0.0, 2e3, 50.0, 20.0, 10.0, 1e-3)
    assert force == pytest.approx((SUPPLY - AMBIENT) * area - 50.0 - 2e3 * 0.01, rel=1e-12)
    # sliding, the seal and the viscous friction oppose the motion
    moving = pn.piston_force(SUPPLY, AMBIENT, area, 0.01, 0.5, 2e3, 50.0, 20.0, 10.0, 1e-3)
    assert moving == pytest.approx(force - 20.0 - 5.0, rel=1e-9)
