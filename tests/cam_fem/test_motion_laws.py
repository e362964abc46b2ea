"""Tests of cam_fem.motion_laws: end values, derivatives, continuity class."""

import numpy as np
import pytest

from cam_fem import motion_laws as ml

H = 9e-3
BETA = np.radians(100.0)
ALL = [ml.by_name(name, H, BETA) for name in ml.LAW_NAMES]
IDS = list(ml.LAW_NAMES)


@pytest.mark.parametrize("law", ALL, ids=IDS)
def test_end_values(law):
    # exact by construction: 0 and H to round-off (1e-15 relative)
    assert law.lift(0.0) == pytest.approx(0.0, abs=1e-18)
    assert law.lift(BETA) == pytest.approx(H, rel=1e-14)
    assert law.lift(-0.3) == 0.0
    assert law.lift(BETA + 0.3) == H
    for f in (law.velocity, law.acceleration, law.jerk):
        assert f(-0.1) == 0.0 and f(BETA + 0.1) == 0.0


@pytest.mark.parametrize("law", ALL, ids=IDS)
def test_derivatives_match_numerical_differentiation(law, assert_derivatives_of_the_lift):
    assert_derivatives_of_the_lift(law, BETA, floor=H / BETA**3 * 1e-3)


@pytest.mark.parametrize("law", ALL, ids=IDS)
def test_vectorised_and_scalar(law):
    theta = np.linspace(-0.2, BETA + 0.2, 12).reshape(3, 4)
    for f in (law.lift, law.velocity, law.acceleration, law.jerk):
        out = f(theta)
        assert out.shape == theta.shape
        assert np.allclose(out[1, 2], f(float(theta[1, 2])), rtol=0, atol=0)
        assert np.isscalar(f(0.3)) or np.ndim(f(0.3)) == 0


@pytest.mark.parametrize("law", ALL, ids=IDS)
def test_kinematics_is_lift_velocity_acceleration_in_one_evaluation(law):
    # the same formulas in every medium: equal to the last bit, dwells included
    theta = np.concatenate([np.linspace(-0.2, BETA + 0.2, 301), [0.0, 0.125 * BETA, 0.375 * BETA, BETA]])
    expected = (law.lift(theta), law.velocity(theta), law.acceleration(theta))
    arrays = law.kinematics(theta, ml.ARRAY_OPS)
    scalars = np.array([law.kinematics(float(angle)) for angle in theta]).T
    for exact, array, scalar in zip(expected, arrays, scalars):
        assert np.array_equal(np.broadcast_to(array, theta.shape), exact)
        assert np.array_equal(scalar, exact)


def _jumps(profile, angle, eps=1e-9):
    """Jumps of h, h', h'', h''' across ``angle`` (right minus left limit)."""
    fs = (profile.lift, profile.velocity, profile.acceleration, profile.jerk)
    return np.array([f(angle + eps) - f(angle - eps) for f in fs])


# theoretical jumps at the start of the rise (order of the first discontinuous
# derivative = continuity + 1, value of its jump)
EXPECTED_JUMP = {
    "constant_speed": (1, H / BETA),
    "harmonic": (2, np.pi**2 * H / (2 * BETA**2)),
    "cycloidal": (3, 4 * np.pi**2 * H / BETA**3),
    "polynomial_345": (3, 60 * H / BETA**3),
    "modified_trapezoid": (3, 4 * np.pi * ml.ModifiedTrapezoid.C_A * H / BETA**3),
}


@pytest.mark.parametrize("law", ALL, ids=IDS)
def test_continuity_class_at_dwell_junctions(law):
    profile = ml.DwellRiseDwell(law, dwell_before=0.5, dwell_after=0.7, theta_start=0.1)
    order, jump = EXPECTED_JUMP[law.name]
    assert law.continuity == order - 1
    for angle, sign in ((profile.rise_start, 1.0), (profile.rise_end, None)):
        j = _jumps(profile, angle)
        scales = [H, H / BETA, H / BETA**2, H / BETA**3]
        # derivatives below the class are continuous: jump ~ eps * next derivative
        for k in range(order):
            assert abs(j[k]) <= 1e-6 * scales[k], (k, j[k])
        # the first discontinuous one jumps by the theoretical amount
        # (sign at the end of the rise: -1 for odd orders of a symmetric law,
        # +1 for even, so compare magnitudes there)
        if sign is None:
            assert abs(j[order]) == pytest.approx(jump, rel=1e-6)
        else:
            assert j[order] == pytest.approx(jump, rel=1e-6)


def test_cycloidal_has_continuous_acceleration_constant_speed_does_not():
    cyc = ml.DwellRiseDwell(ml.cycloidal(H, BETA), 0.2, 0.2)
    cst = ml.DwellRiseDwell(ml.constant_speed(H, BETA), 0.2, 0.2)
    eps = 1e-9
    a = cyc.acceleration
    assert abs(a(0.2 + eps) - a(0.2 - eps)) < 1e-6 * H / BETA**2
    v = cst.velocity
    assert v(0.2 + eps) - v(0.2 - eps) == pytest.approx(H / BETA, rel=1e-12)


def test_modified_trapezoid_interior_joints_are_smooth():
    law = ml.modified_trapezoid(H, BETA)
    eps = 1e-10 * BETA
    for frac in (0.125, 0.375, 0.5, 0.625, 0.875):
        th = frac * BETA
        for f, scale in ((law.acceleration, H / BETA**2), (law.jerk, H / BETA**3)):
            assert abs(f(th + eps) - f(th - eps)) < 1e-6 * scale
    # Norton's coefficients: peak acceleration 4.888 H/beta^2, velocity 2 H/beta
    assert law.peak_acceleration == pytest.approx(4.8881 * H / BETA**2, rel=1e-4)
    assert law.peak_velocity == pytest.approx(2.0 * H / BETA, rel=1e-6)


def test_peak_values_of_model_notes():
    # docs/sources.md section 2.2: constant speed H/beta; cycloidal 2H/beta, 2 pi H/beta^2
    # (sampled peaks on 20001 points: sampling error < 1e-7 relative)
    assert ml.constant_speed(H, BETA).peak_velocity == pytest.approx(H / BETA, rel=1e-12)
    cyc = ml.cycloidal(H, BETA)
    assert cyc.peak_velocity == pytest.approx(2 * H / BETA, rel=1e-9)
    assert cyc.peak_acceleration == pytest.approx(2 * np.pi * H / BETA**2, rel=1e-7)
    assert ml.harmonic(H, BETA).peak_velocity == pytest.approx(np.pi * H / (2 * BETA), rel=1e-9)
    assert ml.polynomial_345(H, BETA).peak_acceleration == pytest.approx(10 * np.sqrt(3) / 3 * H / BETA**2, rel=1e-6)


def test_constant_speed_impulses_are_reported():
    law = ml.constant_speed(H, BETA)
    assert law.acceleration(0.5 * BETA) == 0.0
    (a0, j0), (a1, j1) = law.velocity_jumps()
    assert (a0, a1) == (0.0, BETA)
    assert j0 == pytest.approx(H / BETA) and j1 == pytest.approx(-H / BETA)
    # impulses integrate the acceleration: v(end) - v(start) = sum of regular
    # part (0) and of the jumps
    assert sum(j for _, j in law.velocity_jumps()) == pytest.approx(0.0, abs=1e-18)
    profile = ml.DwellRiseDwell(law, 0.3, 0.1)
    assert [a for a, _ in profile.velocity_jumps()] == [pytest.approx(0.3), pytest.approx(0.3 + BETA)]
    assert ml.cycloidal(H, BETA).velocity_jumps() == ()


def test_dwell_rise_dwell_profile():
    law = ml.cycloidal(H, BETA)
    p = ml.DwellRiseDwell(law, dwell_before=0.4, dwell_after=0.6, theta_start=0.2)
    assert p.rise_start == pytest.approx(0.6)
    assert p.rise_end == pytest.approx(0.6 + BETA)
    assert p.total_angle == pytest.approx(1.0 + BETA)
    theta = np.linspace(0.0, 3.0, 50)
    # rise_start = 0.2 + 0.4 carries one ulp of round-off
    assert np.allclose(p.lift(theta), law.lift(theta - 0.6), rtol=1e-12, atol=1e-15)
    assert p.lift(0.5) == 0.0 and p.lift(p.rise_end + 0.1) == H
    assert p.lift_total == H and p.rise_angle == BETA
    assert "cycloidal" in p.name
    with pytest.raises(ValueError):
        ml.DwellRiseDwell(law, -0.1, 0.0)


def test_by_name_and_validation():
    for name in ml.LAW_NAMES:
        law = ml.by_name(name, H, BETA)
        assert law.name == name and law.lift_total == H and law.rise_angle == BETA
    with pytest.raises(ValueError) as err:
        ml.by_name("parabolic", H, BETA)
    for name in ml.LAW_NAMES:
        assert name in str(err.value)
    with pytest.raises(ValueError):
        ml.cycloidal(-1.0, BETA)
    with pytest.raises(ValueError):
        ml.cycloidal(H, 0.0)


def test_by_name_takes_coefficients_for_a_family_only():
    law = ml.by_name("polynomial_family", H, BETA, [0.0, 3.89])
    assert isinstance(law, ml.PolynomialFamily) and law.coefficients == (0.0, 3.89)
    assert ml.FAMILY_NAMES == ("polynomial_family",) and "polynomial_family" not in ml.LAW_NAMES
    with pytest.raises(ValueError, match="needs its coefficients"):
        ml.by_name("polynomial_family", H, BETA)
    with pytest.raises(ValueError, match="'cycloidal' takes no coefficients"):
        ml.by_name("cycloidal", H, BETA, [0.0])
    with pytest.raises(ValueError, match="polynomial_family"):
        ml.by_name("parabolic", H, BETA)


def test_time_derivatives_scale_with_cam_speed():
    law = ml.polynomial_345(H, BETA)
    omega = 30.0
    theta = np.linspace(0.1, 1.5, 7)
    s, v, a, j = ml.time_derivatives(law, theta, omega)
    assert np.allclose(v, omega * law.velocity(theta))
    assert np.allclose(a, omega**2 * law.acceleration(theta))
    assert np.allclose(j, omega**3 * law.jerk(theta))
    # and they are the time derivatives of s(t) = h(omega t): check numerically
    t = theta / omega
    dt = 1e-7
    s_num = (law.lift(omega * (t + dt)) - law.lift(omega * (t - dt))) / (2 * dt)
    assert np.allclose(s_num, v, rtol=1e-7)
