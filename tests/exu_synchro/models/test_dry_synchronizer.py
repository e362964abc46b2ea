"""The shipped dry synchronizer against the closed form t_2 = J dw sin(alpha) / (mu F R) and its scaling."""

import math

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case


def dry_case(case_data, friction=None, force=None, half_angle_deg=None):
    data = case_data("dry_synchronizer")
    if friction is not None:
        data["cone"]["friction_coefficient"] = friction
    if force is not None:
        data["shift_force"]["force_N"] = [force]
    if half_angle_deg is not None:
        data["cone"]["half_angle_deg"] = half_angle_deg
    return parse_case(data)


def regularized_duration(case, slip_at_start):
    """Phase 2 of a constant cone torque ``T_c (1 - exp(-s/v0))`` on ring + gear, from ``slip_at_start`` to ``tol``.

    ``J ds/dt = -T_c (1 - exp(-s/v0))`` integrates to ``t_2 = J/T_c v0 ln((e^(s_2/v0) - 1)/(e^(tol/v0) - 1))``:
    the dry closed form ``J (s_2 - tol) sin(alpha)/(mu F R)`` plus the regularization's tail, still 1/(mu F).
    """
    inertia = case.ring.inertia + case.gear.inertia
    torque = case.cone.torque_lever * case.shift_force.force[0]
    v0, tolerance = case.cone.regularization_speed, case.cone.synchronized_speed
    effective_slip = (
        slip_at_start + v0 * math.log1p(-math.exp(-slip_at_start / v0)) - v0 * math.log(math.expm1(tolerance / v0))
    )
    return inertia * effective_slip / torque


# Against the exact regularized integral: RADAU5 within its error control (measured 2026-12-18: 7.8e-8
# relative at most), Exudyn within the O(h) error of its fixed 0.1 ms step in the stiff regularized tail
# (measured 4.2e-5 relative at most over the study's corners).
@pytest.mark.parametrize("integrator, tolerance", [("exudyn", 1e-4), ("radau", 1e-6)])
@pytest.mark.parametrize(
    "friction, force, half_angle_deg", [(0.1, 400.0, 7.0), (0.08, 200.0, 12.0), (0.12, 600.0, 7.0)]
)
def test_main_synchronization_matches_the_closed_form(
    case_data, integrator, tolerance, friction, force, half_angle_deg
):
    case = dry_case(case_data, friction, force, half_angle_deg)
    result = simulate(case, integrator)
    entry = int(np.flatnonzero(result["phase"] == "2")[0])
    slip_at_start = result["omega_s"][entry] - result["omega_r"][entry]
    duration = result.metrics["main_synchronization_duration"]
    assert duration == pytest.approx(regularized_duration(case, slip_at_start), rel=tolerance)
    assert not result.metrics["unsynchronized_engagement"]
    # the textbook form with the initial speeds: the ring enters at the sleeve speed, so J dw = J_g (w_s - w_g);
    # the regularized tail and the 0.33 ms of mixed film (1e) add 0.2 % (measured 2026-12-18: 0.17 %)
    textbook = (
        case.gear.inertia
        * (case.sleeve.speed - case.gear.speed)
        * math.sin(case.cone.half_angle)
        / (case.cone.friction_coefficient * force * case.cone.mean_radius)
    )
    assert duration == pytest.approx(textbook, rel=3e-3)


def _log_log_slope(values, durations):
    return float(np.polyfit(np.log(values), np.log(durations), 1)[0])


@pytest.mark.parametrize("parameter, values", [("friction", (0.08, 0.10, 0.12)), ("force", (200.0, 400.0, 600.0))])
def test_duration_scales_as_one_over_mu_f(case_data, parameter, values):
    """The study's acceptance: slope -1 within 1 %.

    Measured 2026-12-18: -1.0009 for both; the 0.33 ms mixed film of 1e takes a share proportional to
    mu F out of the slip before phase 2.
    """
    durations = [
        simulate(dry_case(case_data, **{parameter: value})).metrics["main_synchronization_duration"] for value in values
    ]
    assert _log_log_slope(values, durations) == pytest.approx(-1.0, abs=0.01)


def test_duration_grows_with_the_cone_angle_as_sin_alpha(case_data):
    angles = (6.0, 9.0, 12.0)
    durations = [
        simulate(dry_case(case_data, half_angle_deg=angle)).metrics["main_synchronization_duration"] for angle in angles
    ]
    assert np.all(np.diff(durations) > 0.0)
    ratios = np.array(durations) / durations[0]
    expected = np.sin(np.radians(angles)) / math.sin(math.radians(angles[0]))
    # the mixed film of 1e takes a share proportional to 1/sin(alpha) out of the slip before phase 2
    # (measured 2026-12-18: 5.2e-4)
    assert np.allclose(ratios, expected, rtol=1e-3)
