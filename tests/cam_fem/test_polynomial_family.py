"""The polynomial family of rise laws: ends, derivatives, the 3-4-5 member, monotonicity, the cycloidal fit."""

import numpy as np
import pytest
from scipy.optimize import linprog

from cam_fem import motion_laws as ml
from cam_fem import polynomial_family as pf

H = 9e-3
BETA = np.radians(100.0)


def _admissible_coefficients(count, seed, spread=4.0):
    """Random coefficient vectors of ``count`` entries that give a monotone lift (the others are skipped)."""
    rng = np.random.default_rng(seed)
    found = []
    while len(found) < 20:
        candidate = rng.normal(0.0, spread, count)
        if pf.velocity_margin(candidate)[0] > 0.0:
            found.append(tuple(candidate))
    return found


RANDOM_LAWS = [
    ml.PolynomialFamily(H, BETA, c) for count in (1, 2, 4, 6) for c in _admissible_coefficients(count, seed=count)[:5]
]


@pytest.mark.parametrize("law", RANDOM_LAWS, ids=repr)
def test_every_member_keeps_the_dwell_conditions(law):
    """y(0) = 0, y(1) = 1, zero velocity and acceleration at both ends, to 1e-12 of their scales."""
    scales = (H, H / BETA, H / BETA**2)
    for f, scale in zip((law.lift, law.velocity, law.acceleration), scales):
        assert abs(f(0.0)) <= 1e-12 * scale
    assert abs(law.lift(BETA) - H) <= 1e-12 * H
    for f, scale in zip((law.velocity, law.acceleration), scales[1:]):
        assert abs(f(BETA)) <= 1e-12 * scale
    # the jerk jumps to the values of end_jerks (the first derivative the family leaves free)
    start, end = pf.end_jerks(law.coefficients)
    assert law.jerk(0.0) == pytest.approx(start * H / BETA**3, rel=1e-10, abs=1e-12 * 60 * H / BETA**3)
    assert law.jerk(BETA) == pytest.approx(end * H / BETA**3, rel=1e-10, abs=1e-12 * 60 * H / BETA**3)


@pytest.mark.parametrize("law", RANDOM_LAWS, ids=repr)
def test_velocity_acceleration_and_jerk_are_the_derivatives_of_the_lift(law, assert_derivatives_of_the_lift):
    assert_derivatives_of_the_lift(law, BETA)


@pytest.mark.parametrize("law", RANDOM_LAWS[::4], ids=repr)
def test_one_formula_for_floats_and_arrays(law):
    theta = np.concatenate([np.linspace(-0.2, BETA + 0.2, 301), [0.0, BETA]])
    expected = (law.lift(theta), law.velocity(theta), law.acceleration(theta))
    arrays = law.kinematics(theta, ml.ARRAY_OPS)
    scalars = np.array([law.kinematics(float(angle)) for angle in theta]).T
    for exact, array, scalar in zip(expected, arrays, scalars):
        assert np.array_equal(array, exact)
        assert np.allclose(scalar, exact, rtol=1e-14, atol=1e-14 * H)


@pytest.mark.parametrize("coefficients", [(0.0,), (0.0, 0.0, 0.0, 0.0)])
def test_zero_coefficients_are_the_345_polynomial_to_the_last_bit(coefficients):
    family = ml.PolynomialFamily(H, BETA, coefficients)
    reference = ml.Polynomial345(H, BETA)
    theta = np.linspace(-0.1, BETA + 0.1, 2001)
    for name in ("lift", "velocity", "acceleration", "jerk"):
        assert np.array_equal(getattr(family, name)(theta), getattr(reference, name)(theta)), name
    assert family.continuity == reference.continuity == 2
    assert family.velocity_jumps() == ()


def test_the_velocity_margin_is_the_minimum_over_a_fine_grid():
    """Exact minimum of the velocity ratio to 3-4-5 (roots of r') against a fine grid, for any c.

    At the ends both velocities vanish like u^2 and the ratio is their jerk ratio, y'''(end) / 60.
    """
    u = np.linspace(1e-3, 1.0 - 1e-3, 200001)
    reference = ml.Polynomial345(1.0, 1.0).velocity(u)
    rng = np.random.default_rng(7)
    for count in range(1, pf.MAX_COEFFICIENTS + 1):
        for _ in range(10):
            coefficients = rng.normal(0.0, 8.0, count)
            margin, where = pf.velocity_margin(coefficients)
            law = _Unchecked(coefficients)
            ratio = ml.PolynomialFamily._shape(law, u, ml.ARRAY_OPS)[1] / reference
            ends = [ml.PolynomialFamily._shape(law, end, ml.SCALAR_OPS)[3] / 60.0 for end in (0.0, 1.0)]
            lowest = min(ratio.min(), *ends)
            assert margin <= lowest + 1e-9  # no dip missed
            assert margin == pytest.approx(lowest, abs=1e-6 * max(1.0, abs(margin)))
            assert 0.0 <= where <= 1.0


class _Unchecked:
    """A family member without the monotonicity check, to evaluate refused coefficients too."""

    def __init__(self, coefficients):
        self._series = pf.shape_series(coefficients)


def test_a_lift_that_turns_back_is_refused_with_its_place():
    with pytest.raises(ValueError, match=r"the lift decreases near u = 0\.000 of the rise.*pull the sleeve back"):
        ml.PolynomialFamily(H, BETA, (0.0, 20.0))
    with pytest.raises(ValueError, match=r"decreases near u = 1\.000"):
        ml.PolynomialFamily(H, BETA, (10.0 + 1e-6,))
    with pytest.raises(ValueError, match=r"decreases near u = 0\.[0-9]{3}"):
        ml.PolynomialFamily(H, BETA, (0.0, -70.0))  # c_1 within [-60, 10] with two coefficients
    # the edge of the monotone set is a shift law (the velocity touches zero at the start)
    assert pf.velocity_margin((-10.0,)) == (0.0, 0.0)
    ml.PolynomialFamily(H, BETA, (-10.0,))


@pytest.mark.parametrize(
    "coefficients, message",
    [
        ((), "needs 1 to 6 coefficients, got 0"),
        ((0.0,) * 7, "needs 1 to 6 coefficients, got 7"),
        ((0.0, float("nan")), "finite"),
        ((0.0, 401.0), r"coefficient 1 is beyond \+-400"),
    ],
)
def test_count_finiteness_and_bound_are_checked(coefficients, message):
    with pytest.raises(ValueError, match=message):
        ml.PolynomialFamily(H, BETA, coefficients)


@pytest.mark.parametrize("count", range(1, pf.MAX_COEFFICIENTS + 1))
def test_the_bound_holds_every_monotone_law(count):
    """The monotone set's bounding box (linear program on r(u) >= 0 at 2001 points) lies inside the bound."""
    u = np.linspace(0.0, 1.0, 2001)
    columns = []
    for k in range(count):
        unit = np.eye(count)[k]
        q = np.polynomial.legendre.legval(2 * u - 1, unit)
        dq = 2 * np.polynomial.legendre.legval(2 * u - 1, np.polynomial.legendre.legder(unit))
        columns.append(3 * (1 - 2 * u) * q + u * (1 - u) * dq)
    r_of_c = np.stack(columns, axis=1)  # r(u) = 30 + r_of_c @ c
    extremes = []
    for k in range(count):
        for sign in (1.0, -1.0):
            solution = linprog(sign * np.eye(count)[k], A_ub=-r_of_c, b_ub=np.full(u.size, 30.0), bounds=(None, None))
            assert solution.status == 0  # bounded: a large coefficient makes the velocity negative somewhere
            extremes.append(abs(solution.x[k]))
    assert max(extremes) < pf.COEFFICIENT_BOUND
    if count == pf.MAX_COEFFICIENTS:
        assert max(extremes) == pytest.approx(378.9, abs=0.5)  # the +-379 of the schema's reason


def test_the_cycloidal_law_is_two_or_four_coefficients():
    """Least-squares fits of the cycloidal lift; odd coefficients only (both laws are point symmetric)."""
    cycloidal = ml.Cycloidal(H, BETA)
    theta = np.linspace(0.0, BETA, 4001)
    # peak errors relative to the cycloidal peaks (lift, velocity, acceleration), measured
    expected = {2: (3.0e-4, 2.0e-3, 9.0e-3), 4: (5.1e-6, 4.8e-5, 3.5e-4), 6: (7e-8, 9e-7, 9e-6)}
    for count, bounds in expected.items():
        coefficients = pf.fit_coefficients(ml.Cycloidal(1.0, 1.0).lift, count)
        assert np.allclose(coefficients[::2], 0.0, atol=1e-12)
        family = ml.PolynomialFamily(H, BETA, coefficients)
        for name, bound in zip(("lift", "velocity", "acceleration"), bounds):
            exact = getattr(cycloidal, name)(theta)
            error = np.abs(getattr(family, name)(theta) - exact).max() / np.abs(exact).max()
            assert error < bound, (count, name, error)
    assert pf.fit_coefficients(ml.Cycloidal(1.0, 1.0).lift, 2)[1] == pytest.approx(3.8903, abs=1e-4)


def test_a_member_without_jerk_jumps_is_c3():
    """c = (0, 10): q(0) = -10 and q(1) = 10 cancel the 3-4-5 jerk at both ends."""
    profile = ml.DwellRiseDwell(ml.PolynomialFamily(H, BETA, (0.0, 10.0)), 0.3, 0.3)
    assert profile.continuity == 3 and ml.PolynomialFamily(H, BETA, (0.0, 9.0)).continuity == 2
    eps = 1e-9
    for angle in (profile.rise_start, profile.rise_end):
        for f, scale in ((profile.acceleration, H / BETA**2), (profile.jerk, H / BETA**3)):
            assert abs(f(angle + eps) - f(angle - eps)) <= 1e-6 * scale
