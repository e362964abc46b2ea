"""Unit tests of :mod:`exu_synchro.physics.friction` against hand computations.

Every expected value is worked out by hand in the comments beside it, never by calling the
function under test another way.

Tolerances:
* ``rel=1e-12`` for pure arithmetic (a handful of floating-point operations, round-off
  ~1e-15; a wrong factor, power or sign is off by O(1));
* ``rel=1e-12`` also for the Walther law on exactly representable hand points: its
  log-log round trip amplifies round-off by ~10 only;
* ``rel=1e-2`` for the viscosities quoted to two or three digits in the shipped case file;
* ``rel=1e-8`` for the slope against a central difference (truncation ~h^2 f'''/6 ~ 1e-12,
  round-off ~eps f / h ~ 1e-11 relative, at h = 1e-6 m/s);
* decisions (wedging, clipping) are exact comparisons.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from exu_synchro.physics import friction

ROUND_OFF = 1e-12


# ----------------------------------------------------------------------------- Walther viscosity
def test_walther_returns_the_reference_viscosity_at_the_reference_temperature():
    # T = T_ref: log log (nu + 0.7) = A - B log T_ref = log log (nu_ref + 0.7) -> nu = nu_ref
    for nu_ref, t_ref, slope in ((15.0, 90.0, 3.4), (220.0, 40.0, 3.9), (4.0, 100.0, 2.0)):
        assert friction.kinematic_viscosity_walther(t_ref, nu_ref, t_ref, slope) == pytest.approx(nu_ref, rel=ROUND_OFF)


def test_walther_second_point_by_hand():
    # nu_ref = 99.3 mm^2/s at 40 C (313.15 K), B = 4: log10 log10 (99.3 + 0.7) = log10 2.
    # At T = 2^(1/4) 313.15 K: B log10(T / T_ref) = 4 (1/4) log10 2 = log10 2, so
    # log10 log10 (nu + 0.7) = log10 2 - log10 2 = 0 -> log10 (nu + 0.7) = 1 -> nu = 10 - 0.7 = 9.3.
    temperature_c = 313.15 * 2.0**0.25 - 273.15  # 99.25 C
    nu = friction.kinematic_viscosity_walther(temperature_c, 99.3, 40.0, 4.0)
    assert nu == pytest.approx(9.3, rel=ROUND_OFF)


def test_walther_reproduces_the_case_file_comment_and_takes_arrays():
    # cases/generic_synchronizer.toml: 15 mm^2/s at 90 C with B = 3.4 gives "95 mm^2/s at 40 C,
    # 11.6 at 100 C" (two and three digits); the law falls with temperature.
    nu = friction.kinematic_viscosity_walther(np.array([40.0, 90.0, 100.0]), 15.0, 90.0, 3.4)
    assert nu.shape == (3,)
    assert nu[0] == pytest.approx(95.0, rel=1e-2)
    assert nu[1] == pytest.approx(15.0, rel=ROUND_OFF)
    assert nu[2] == pytest.approx(11.6, rel=1e-2)
    assert nu[0] > nu[1] > nu[2]


# ------------------------------------------------------------------------- Paffoni oil film laws
# State: eta = 0.01 Pa s, R_c = 0.1 m, alpha = 30 deg (sin = 1/2), b = 5 mm, h = 0.5 mm (b/h = 10)
ETA, RADIUS, ALPHA, LENGTH, FILM = 0.01, 0.1, math.radians(30.0), 5e-3, 0.5e-3


def test_squeeze_film_force_by_hand():
    # F_v = C_gr 16 pi eta x' sin(alpha) R_c (b/h)^3
    #     = 0.1 * 16 pi * 0.01 * 0.1 * 0.5 * 0.1 * 10^3 = 16 pi * 5e-3 = 0.08 pi N  (x' = 0.1 m/s)
    force = friction.squeeze_film_force(ETA, 0.1, ALPHA, RADIUS, LENGTH, FILM, 0.1)
    assert force == pytest.approx(0.08 * math.pi, rel=ROUND_OFF)
    # it opposes the motion: an opening gap (x' < 0) gives the opposite force
    assert friction.squeeze_film_force(ETA, -0.1, ALPHA, RADIUS, LENGTH, FILM, 0.1) == pytest.approx(
        -0.08 * math.pi, rel=ROUND_OFF
    )
    # (b/h)^3: halving the film multiplies the force by 8; ungrooved cone (C_gr = 1): 10 times
    assert friction.squeeze_film_force(ETA, 0.1, ALPHA, RADIUS, LENGTH, FILM / 2, 0.1) == pytest.approx(
        0.64 * math.pi, rel=ROUND_OFF
    )
    assert friction.squeeze_film_force(ETA, 0.1, ALPHA, RADIUS, LENGTH, FILM, 1.0) == pytest.approx(
        0.8 * math.pi, rel=ROUND_OFF
    )


def test_viscous_drag_torque_by_hand():
    # T_v = 4 pi eta R_c^3 (b/h) dw = 4 pi * 0.01 * 1e-3 * 10 * 100 = 0.04 pi N m  (dw = 100 rad/s)
    assert friction.viscous_drag_torque(ETA, RADIUS, LENGTH, FILM, 100.0) == pytest.approx(
        0.04 * math.pi, rel=ROUND_OFF
    )
    # sign of the slip; linear in 1/h (h = 1 mm: half the torque)
    assert friction.viscous_drag_torque(ETA, RADIUS, LENGTH, FILM, -100.0) == pytest.approx(
        -0.04 * math.pi, rel=ROUND_OFF
    )
    assert friction.viscous_drag_torque(ETA, RADIUS, LENGTH, 2 * FILM, 100.0) == pytest.approx(
        0.02 * math.pi, rel=ROUND_OFF
    )


def test_film_laws_broadcast_over_arrays():
    # the synchronizer evaluates them on histories: x' = [0, 0.1, 0.2] -> [0, 0.08 pi, 0.16 pi]
    force = friction.squeeze_film_force(ETA, np.array([0.0, 0.1, 0.2]), ALPHA, RADIUS, LENGTH, FILM, 0.1)
    np.testing.assert_allclose(force, [0.0, 0.08 * math.pi, 0.16 * math.pi], rtol=ROUND_OFF, atol=0.0)


# ------------------------------------------------------------------------ regularized Coulomb law
MU, V0 = 0.1, 0.5


def test_regularized_coulomb_takes_the_sign_of_the_slip():
    assert friction.regularized_coulomb(MU, 2.0, V0) > 0.0
    assert friction.regularized_coulomb(MU, -2.0, V0) < 0.0
    assert friction.regularized_coulomb(MU, 0.0, V0) == 0.0
    # odd in v: mu_d(-v) = -mu_d(v) exactly (same operations on |v|)
    assert friction.regularized_coulomb(MU, -0.3, V0) == -friction.regularized_coulomb(MU, 0.3, V0)


def test_regularized_coulomb_at_the_regularization_speed():
    # v = v0: mu (1 - e^-1) = 0.1 * (1 - 0.36787944117144233) = 0.06321205588285577
    assert friction.regularized_coulomb(MU, V0, V0) == pytest.approx(0.06321205588285577, rel=ROUND_OFF)
    assert friction.regularized_coulomb(MU, -V0, V0) == pytest.approx(-0.06321205588285577, rel=ROUND_OFF)
    # far beyond v0 it tends to mu: 1 - e^-100 rounds to 1
    assert friction.regularized_coulomb(MU, 100 * V0, V0) == pytest.approx(MU, rel=ROUND_OFF)


def test_pure_coulomb_limit():
    # v0 = 0: mu sign(v), and 0 at exactly zero slip
    assert friction.regularized_coulomb(MU, 1e-9, 0.0) == MU
    assert friction.regularized_coulomb(MU, -3.0, 0.0) == -MU
    assert friction.regularized_coulomb(MU, 0.0, 0.0) == 0.0
    np.testing.assert_array_equal(friction.regularized_coulomb(MU, np.array([-1.0, 0.0, 1.0]), 0.0), [-MU, 0.0, MU])


def test_regularized_coulomb_array_and_scalar_paths_agree():
    speeds = np.array([-2.0, -0.5, -1e-3, 0.0, 1e-3, 0.5, 2.0])
    for v0 in (V0, 0.0):
        on_array = friction.regularized_coulomb(MU, speeds, v0)
        assert isinstance(on_array, np.ndarray) and on_array.shape == speeds.shape
        on_floats = [friction.regularized_coulomb(MU, float(v), v0) for v in speeds]
        assert all(isinstance(value, float) for value in on_floats)
        # math.exp and np.exp may differ in the last bit
        np.testing.assert_allclose(on_array, on_floats, rtol=ROUND_OFF, atol=0.0)


def test_regularized_coulomb_builds_its_formula_from_the_given_ops():
    # A namespace of plain Python functions that records what it is asked for, as a compiled-
    # expression medium would: the law must use exactly exp, abs and sign from it.
    calls = []

    def record(name, function):
        def wrapped(value):
            calls.append(name)
            return function(value)

        return wrapped

    ops = SimpleNamespace(
        exp=record("exp", math.exp),
        abs=record("abs", abs),
        sign=record("sign", lambda value: (value > 0) - (value < 0)),
    )
    # v = -v0: mu (1 - e^-1) * (-1) = -0.06321205588285577
    value = friction.regularized_coulomb(MU, -V0, V0, ops=ops)
    assert value == pytest.approx(-0.06321205588285577, rel=ROUND_OFF)
    assert sorted(calls) == ["abs", "exp", "sign"]
    # pure Coulomb through the same medium needs the sign only: mu * (+1)
    calls.clear()
    assert friction.regularized_coulomb(MU, 2.0, 0.0, ops=ops) == MU
    assert calls == ["sign"]


def test_regularized_coulomb_slope_against_a_central_difference():
    # d/dv [mu (1 - exp(-|v|/v0)) sign v] = mu / v0 exp(-|v| / v0), even in v
    # at v = 0.3: 0.1 / 0.5 * e^-0.6 = 0.2 * 0.5488116360940264 = 0.10976232721880529
    assert friction.regularized_coulomb_slope(MU, 0.3, V0) == pytest.approx(0.10976232721880529, rel=ROUND_OFF)
    assert friction.regularized_coulomb_slope(MU, -0.3, V0) == pytest.approx(0.10976232721880529, rel=ROUND_OFF)
    # at v = 0 the largest slope, mu / v0 = 0.2 1/(m/s)
    assert friction.regularized_coulomb_slope(MU, 0.0, V0) == pytest.approx(0.2, rel=ROUND_OFF)
    step = 1e-6
    for v in (-1.2, -0.3, 0.05, 0.3, 1.2):
        difference = (
            friction.regularized_coulomb(MU, v + step, V0) - friction.regularized_coulomb(MU, v - step, V0)
        ) / (2 * step)
        assert friction.regularized_coulomb_slope(MU, v, V0) == pytest.approx(difference, rel=1e-8)
    # pure Coulomb: the law is flat away from 0, the Jacobian gets no slope
    assert friction.regularized_coulomb_slope(MU, 0.3, 0.0) == 0.0


def test_regularized_stall_slip_against_the_closed_form():
    # T_c (1 - exp(-s/v0)) = T_d: with T_d / T_c = 1 - 1/e the slip is v0 exactly; with T_d / T_c = 1/2
    # it is v0 ln 2 = 0.5 * 0.6931471805599453 = 0.34657359027997264
    assert friction.regularized_stall_slip(10.0, 10.0 * (1.0 - math.exp(-1.0)), V0) == pytest.approx(V0, rel=ROUND_OFF)
    assert friction.regularized_stall_slip(10.0, 5.0, V0) == pytest.approx(0.34657359027997264, rel=ROUND_OFF)
    # the regularized law at that slip gives back the drag
    slip = friction.regularized_stall_slip(40.0, 0.7, V0)
    assert 40.0 * friction.regularized_coulomb(1.0, slip, V0) == pytest.approx(0.7, rel=ROUND_OFF)


def test_regularized_stall_slip_limits():
    assert friction.regularized_stall_slip(10.0, 0.0, V0) == 0.0  # no drag: the slip goes to zero
    assert friction.regularized_stall_slip(10.0, 3.0, 0.0) == 0.0  # pure Coulomb holds T_c down to zero slip
    assert friction.regularized_stall_slip(10.0, 10.0, V0) == math.inf  # the drag eats the whole cone torque
    assert friction.regularized_stall_slip(10.0, 12.0, 0.0) == math.inf


# --------------------------------------------------------------------------- dry cone and levers
def test_dry_cone_torque_by_hand():
    # T_c = mu R_c F / sin(alpha) = 0.1 * 0.1 * 300 / 0.5 = 6 N m  (alpha = 30 deg)
    assert friction.dry_cone_torque(0.1, 0.1, ALPHA, 300.0) == pytest.approx(6.0, rel=ROUND_OFF)
    # a negative axial force gives the opposite torque (linear in F)
    assert friction.dry_cone_torque(0.1, 0.1, ALPHA, -300.0) == pytest.approx(-6.0, rel=ROUND_OFF)


def test_cone_torque_lever_by_hand():
    # mu R_c / sin(alpha) = 0.1 * 0.1 / 0.5 = 0.02 m
    assert friction.cone_torque_lever(0.1, 0.1, ALPHA) == pytest.approx(0.02, rel=ROUND_OFF)
    # seed 000 Table 1: 0.17 * 0.1 / sin(7 deg) = 0.017 / 0.12186934340514748 = 0.13949365381812634 m
    # ("T_c = 0.1395 m F" in tests/exu_synchro/models/test_synchronizer.py)
    assert friction.cone_torque_lever(0.17, 0.1, math.radians(7.0)) == pytest.approx(0.13949365381812634, rel=ROUND_OFF)


def test_blocker_index_lever_by_hand():
    # beta = 45 deg (tan = 1), mu = 0.1, R_ch = 0.07 m: (1 - 0.1) / (0.1 + 1) * 0.07 = 0.063 / 1.1
    #     = 0.05727272727272727 m
    assert friction.blocker_index_lever(0.1, math.radians(45.0), 0.07) == pytest.approx(0.063 / 1.1, rel=ROUND_OFF)
    # frictionless chamfer: R_ch / tan(beta); beta = 60 deg: 0.07 / sqrt(3) = 0.04041451884327381 m
    assert friction.blocker_index_lever(0.0, math.radians(60.0), 0.07) == pytest.approx(
        0.04041451884327381, rel=ROUND_OFF
    )
    # seed 000 Table 1 (mu_ch = 0.09, beta = 60 deg, R_ch = 0.07 m):
    # (1 - 0.09 * 1.7320508075688772) / (0.09 + 1.7320508075688772) * 0.07
    #     = 0.8441154273188011 / 1.8220508075688772 * 0.07 = 0.032429435922896155 m,
    # well below the cone lever 0.1395 m, so the blocker holds
    assert friction.blocker_index_lever(0.09, math.radians(60.0), 0.07) == pytest.approx(
        0.032429435922896155, rel=ROUND_OFF
    )


def test_mixed_friction_share():
    h_mix = 0.1e-3
    # 1 - h / h_mix: 0 at h_mix, 1 at contact, 1/2 half way
    assert friction.mixed_friction_share(h_mix, h_mix) == 0.0
    assert friction.mixed_friction_share(0.0, h_mix) == 1.0
    assert friction.mixed_friction_share(0.5 * h_mix, h_mix) == pytest.approx(0.5, rel=ROUND_OFF)
    assert friction.mixed_friction_share(0.25 * h_mix, h_mix) == pytest.approx(0.75, rel=ROUND_OFF)
    # clipped outside [0, h_mix]: full film above, full contact for an overclosed gap
    assert friction.mixed_friction_share(3.0 * h_mix, h_mix) == 0.0
    assert friction.mixed_friction_share(-0.5 * h_mix, h_mix) == 1.0
    assert isinstance(friction.mixed_friction_share(0.5 * h_mix, h_mix), float)


def test_cone_wedges_at_tan_alpha():
    # alpha = 7 deg: tan = 0.1227845609029046
    alpha = math.radians(7.0)
    tan_alpha = 0.1227845609029046
    assert not friction.cone_wedges(tan_alpha * (1 - 1e-9), alpha)
    assert friction.cone_wedges(tan_alpha * (1 + 1e-9), alpha)
    # seed 000 Table 1: mu = 0.17 >= 0.123 wedges; a typical 0.10 does not
    assert friction.cone_wedges(0.17, alpha)
    assert not friction.cone_wedges(0.10, alpha)
