"""Almen-László disc spring and the quasi-static ramp boost against hand derivations."""

import math

import numpy as np
import pytest

from exu_synchro.physics.disc_spring import DiscSpring, almen_laszlo_k1, ramp_boost_force, ramp_gain

#: the shipped case's disc: D_e 120, D_i 80, t 1.6, h_0 1.2 mm, spring steel
SPRING = DiscSpring(0.120, 0.080, 1.6e-3, 1.2e-3, 206e9, 0.3)


def din_force(spring: DiscSpring, travel: float) -> float:
    """DIN EN 16983 written in the dimensionless form (s/t, h_0/t) of the standard, for one disc."""
    delta = spring.outer_diameter / spring.inner_diameter
    k1 = (1.0 / math.pi) * ((delta - 1.0) / delta) ** 2 / ((delta + 1.0) / (delta - 1.0) - 2.0 / math.log(delta))
    t, h = spring.thickness, spring.free_height
    factor = 4.0 * spring.young_modulus / (1.0 - spring.poisson_ratio**2) * t**4 / (k1 * spring.outer_diameter**2)
    return factor * (travel / t) * ((h / t - travel / t) * (h / t - travel / (2.0 * t)) + 1.0)


def test_k1_of_a_diameter_ratio_of_two_is_the_tabulated_value():
    # Almen-Laszlo's K_1 is 0.69 at delta = 2 (the disc-spring handbooks' table, two digits)
    assert almen_laszlo_k1(2.0, 1.0) == pytest.approx(0.69, abs=5e-3)


@pytest.mark.parametrize("travel", [0.0, 1e-4, 4e-4, 8e-4, 1.2e-3])
def test_force_is_the_standard_form(travel):
    # the two algebraic forms of one law: equal to round-off
    assert SPRING.force(travel) == pytest.approx(din_force(SPRING, travel), rel=1e-12, abs=1e-12)


def test_flat_position_force_and_a_stack_in_series():
    t, h = SPRING.thickness, SPRING.free_height
    flat = SPRING.coefficient * h * t * t  # F(h_0) = A h_0 t^2 (the bracket's first term vanishes)
    assert SPRING.force(h) == pytest.approx(flat, rel=1e-12)
    stack = DiscSpring(0.120, 0.080, 1.6e-3, 1.2e-3, 206e9, 0.3, count=3)
    assert stack.force(3 * 5e-4) == pytest.approx(SPRING.force(5e-4), rel=1e-12)
    assert stack.flat_travel == pytest.approx(3 * h)


def test_stiffness_and_energy_are_the_derivative_and_integral_of_the_force():
    travels = np.linspace(0.0, 1.2e-3, 2001)
    # central differences of a cubic are exact up to the cubic term: 1e-6 relative at this step
    step = 1e-8
    numeric = (SPRING.force(travels + step) - SPRING.force(travels - step)) / (2 * step)
    assert np.allclose(SPRING.stiffness(travels), numeric, rtol=1e-6)
    forces = SPRING.force(travels)
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (forces[1:] + forces[:-1]) * np.diff(travels))))
    # trapezoidal rule at 2000 intervals: its error is below 1e-6 of the stored energy
    assert np.allclose(SPRING.energy(travels), integral, rtol=0.0, atol=1e-6 * integral[-1])


@pytest.mark.parametrize("travel", [1e-6, 2e-4, 7e-4, 1.19e-3])
def test_travel_inverts_the_force(travel):
    assert SPRING.travel(SPRING.force(travel)) == pytest.approx(travel, rel=1e-9)


def test_boost_below_the_preload_and_between_preload_and_stop():
    angle, radius, preload, stop = math.radians(24.0), 0.07, 3e-4, 5.5e-4
    gain = math.tan(angle) / radius
    assert ramp_gain(angle, radius) == pytest.approx(gain, rel=1e-15)
    # below the spring's installed force the claw plate stays on its seat: boost T tan(gamma)/r, no travel
    small = 0.5 * SPRING.force(preload) / gain
    boost, travel = ramp_boost_force(small, angle, radius, SPRING, preload, stop)
    assert boost == pytest.approx(small * gain, rel=1e-12) and travel == 0.0
    # hand-derived equilibrium: the ramp force equals the spring force at preload + travel
    torque = 40.0
    boost, travel = ramp_boost_force(-torque, angle, radius, SPRING, preload, stop)  # either turning sense
    assert boost == pytest.approx(torque * gain, rel=1e-12)
    assert SPRING.force(preload + travel) == pytest.approx(torque * gain, rel=1e-6)
    assert 0.0 < travel < stop


def test_boost_saturates_at_the_claw_plates_largest_travel():
    angle, radius, preload, stop = math.radians(24.0), 0.07, 3e-4, 5.5e-4
    limit = SPRING.force(preload + stop)
    for torque in (limit * radius / math.tan(angle) * 1.0001, 1e4):
        boost, travel = ramp_boost_force(torque, angle, radius, SPRING, preload, stop)
        assert boost == pytest.approx(limit, rel=1e-12) and travel == stop
