"""Driveline vibration on the synchronizer's sleeve: exact limits, closed form, both integrators, refusals."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

from exu_synchro import simulate
from exu_synchro.cases import CaseError, parse_case
from exu_synchro.units import RPM

INTEGRATORS = ("exudyn", "radau")


def make_case(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the seed's Table 1 cone wedges; the warning is tested elsewhere
        return parse_case(data)


def vibrating(data, amplitude_rpm, frequency_hz, phase_rad):
    data["driveline_vibration"] = {"amplitude_rpm": amplitude_rpm, "frequency_Hz": frequency_hz, "phase_rad": phase_rad}
    return data


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_zero_amplitude_is_bit_for_bit_the_case_without_vibration(case_data, integrator):
    """A = 0 runs the vibrating target and speed (A/W terms multiply 0): the same floats, step by step."""
    plain = simulate(make_case(case_data()), integrator)
    still = simulate(make_case(vibrating(case_data(), 0.0, 37.0, 1.3)), integrator)
    plain_summary, still_summary = plain.summary(), still.summary()
    for summary in (plain_summary, still_summary):
        summary.pop("wall_time")  # the one key that measures the machine, not the model
    assert still_summary == plain_summary
    assert np.array_equal(still["omega_s"], plain["omega_s"])
    assert np.array_equal(still["cone_torque"], plain["cone_torque"])


def test_the_sleeve_follows_the_prescribed_vibration(case_data, run_case):
    result = run_case(vibrating(case_data(), 20.0, 10.0, 1.0), "radau")
    expected = 1000.0 * RPM + 20.0 * RPM * np.sin(2.0 * math.pi * 10.0 * result.time + 1.0)
    # RADAU5 eliminates the constraint: the sleeve speed is the target's rate, to round-off
    assert np.allclose(result["omega_s"], expected, rtol=1e-12, atol=0.0)


@pytest.mark.parametrize(
    "amplitude_rpm, frequency_hz, phase_rad", [(20.0, 10.0, 1.0), (10.0, 5.0, 4.0), (30.0, 8.0, 2.5)]
)
def test_exudyn_and_radau_agree_and_the_energy_balance_closes(case_data, amplitude_rpm, frequency_hz, phase_rad):
    """The shipped seed-000 run with a vibration: as tests/exu_synchro/models/test_synchronizer.py without one.

    Phase durations within 2e-5 s, the tolerance of the undisturbed comparison (measured 2026-12-18: at most
    1.3e-5 s here); the energy balances close within the case's gate with no step refinement.
    """
    data = vibrating(case_data(), amplitude_rpm, frequency_hz, phase_rad)
    fast, reference = (simulate(make_case(data), integrator) for integrator in INTEGRATORS)
    assert [p.name for p in fast.phases] == [p.name for p in reference.phases]
    for a, b in zip(fast.phases, reference.phases):
        assert abs(a.duration - b.duration) < 2e-5, a.name
    assert fast.metrics["synchronization_time"] == pytest.approx(reference.metrics["synchronization_time"], abs=2e-5)
    for result in (fast, reference):
        assert result.metrics["energy_balance_error"] < 1e-3
        assert result.metrics["step_halvings"] == 0


def _first_crossing(case, t_2, ring_speed_2):
    """Closed form of the synchronization instant under a vibration, pure Coulomb cone, no splash.

    From the start of phase 2 (``t_2``, ring and gear at ``ring_speed_2``) the cone's constant torque
    ``T_c`` turns ring + gear (``J``) at ``a = T_c / J``, while the sleeve turns at
    ``omega_s0 + A sin(W t + phase)``; phase 2 ends at the first root of
    ``omega_s(t) - omega_r(t) = tol`` (the slip crosses the synchronized band).
    """
    vibration = case.driveline_vibration
    omega, amplitude, phase = vibration.angular_frequency, vibration.amplitude, vibration.phase
    tolerance = case.cone.synchronized_speed

    def band_distance(t):
        ring = ring_speed_2 + _ring_acceleration(case) * (t - t_2)
        return case.sleeve.speed + amplitude * math.sin(omega * t + phase) - ring - tolerance

    grid = np.arange(t_2, t_2 + 0.5, 1e-5)
    values = np.array([band_distance(t) for t in grid])
    first = int(np.flatnonzero(values <= 0.0)[0])
    return brentq(band_distance, grid[first - 1], grid[first], xtol=1e-15)


def _ring_acceleration(case):
    """``a = T_c / (J_r + J_g)`` [rad/s^2] of the dry cone at the constant 300 N of these runs."""
    return case.cone.torque_lever * 300.0 / (case.ring.inertia + case.gear.inertia)


#: equally spaced phases of the phase average (the mean of a smooth periodic function: error falls
#: exponentially with their number, about (A W / a)^PHASES: 1e-11 s at 12 for the vibration below)
PHASES = 12


@pytest.fixture(scope="module", params=INTEGRATORS)
def first_crossings(request, case_data):
    """``(integrator, [(case, synchronization time, start of 2, ring speed there)])`` over :data:`PHASES` phases.

    10 rpm at 5 Hz, constant 300 N, pure Coulomb, no splash: the slip's vibration rate ``A W`` is a
    sixth of ``a``, so the slip falls monotonically and crosses the band once.
    """
    runs = []
    for k in range(PHASES):
        data = vibrating(case_data(), 10.0, 5.0, 2.0 * math.pi * k / PHASES)
        data["shift_force"] = {"time_ms": [0.0], "force_N": [300.0]}
        data["cone"]["regularization_speed_rpm"] = 0.0
        for body in ("sleeve", "ring", "gear"):
            data[body]["splash_coefficient_Nms"] = 0.0
        case = make_case(data)
        result = simulate(case, request.param)
        entry = int(np.flatnonzero(result["phase"] == "2")[0])
        runs.append((case, result.metrics["synchronization_time"], result.time[entry], result["omega_r"][entry]))
    return request.param, runs


# RADAU5 integrates the linear ring speed exactly and finds the root on its dense output (measured
# 2026-12-18: 6e-16 s). Exudyn locates the event within its 1e-7 s bracket (measured: 4e-8 s), except
# where a trial step of the location lands past zero slip on the pure Coulomb kink and Newton fails:
# the loop then takes the right end of its bracket, at most one 0.1 ms step late (measured: 9.75e-5 s
# in one phase of the 12).
TOLERANCE = {"exudyn": 1e-4, "radau": 1e-9}


def test_synchronization_is_the_first_crossing_of_the_band(first_crossings):
    """Each phase: the exact first-crossing instant, never earlier than ``A / a`` before the undisturbed one."""
    integrator, runs = first_crossings
    for case, synchronization_time, t_2, ring_speed_2 in runs:
        assert synchronization_time == pytest.approx(
            _first_crossing(case, t_2, ring_speed_2), abs=TOLERANCE[integrator]
        )
        undisturbed = t_2 + (case.sleeve.speed - ring_speed_2 - case.cone.synchronized_speed) / _ring_acceleration(case)
        assert synchronization_time >= undisturbed - case.driveline_vibration.amplitude / _ring_acceleration(case)


def test_phase_average_is_the_undisturbed_time(first_crossings):
    """While ``A W < a`` the slip crosses once, at ``t = t_0 + (A/a) sin(u)`` with ``u = W t + phase``.

    Over a uniform phase, ``d phase = (1 - (A W / a) cos u) du``, so the mean of ``sin u`` is 0 and
    of ``sin^2 u`` is 1/2: the mean synchronization time is the undisturbed ``t_0`` and its standard
    deviation ``A / (a sqrt 2)``, at any frequency below ``a / A``.
    """
    integrator, runs = first_crossings
    offsets = []
    for case, synchronization_time, t_2, ring_speed_2 in runs:
        undisturbed = t_2 + (case.sleeve.speed - ring_speed_2 - case.cone.synchronized_speed) / _ring_acceleration(case)
        offsets.append(synchronization_time - undisturbed)
    case = runs[0][0]
    spread = case.driveline_vibration.amplitude / (_ring_acceleration(case) * math.sqrt(2.0))
    # The phases' errors bound those of the mean and of the root mean square, the quadrature's are far
    # below; and the film drag of phase 1 feels the vibration, so that t_0 spans 2e-6 s over the phases
    # (the derivation holds it constant; measured 2026-12-18 with RADAU5: 7.8e-8 s on the mean).
    tolerance = max(TOLERANCE[integrator], 2e-7)
    assert np.mean(offsets) == pytest.approx(0.0, abs=tolerance)
    assert math.sqrt(np.mean(np.square(offsets))) == pytest.approx(spread, abs=tolerance)


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_a_cone_shaken_beyond_its_torque_slips_again(case_data, integrator):
    """20 rpm at 100 Hz needs (J_r + J_g) A W = 268 N m to shake ring and gear, the cone holds 42 N m."""
    result = simulate(make_case(vibrating(case_data(), 20.0, 100.0, 1.0)), integrator)
    ends = [p.end_event for p in result.phases]
    assert "synchronized" in ends
    assert "cone slips back" in ends
    assert result.metrics["unsynchronized_engagement"]


@pytest.mark.parametrize(
    "section, message",
    [
        (
            {"amplitude_rpm": 300.0, "frequency_Hz": 10.0, "phase_rad": 0.0},
            "driveline_vibration.amplitude_rpm: 300 rpm is not below the initial speed difference",
        ),
        (
            {"amplitude_rpm": 10.0, "frequency_Hz": 600.0, "phase_rad": 0.0},
            "driveline_vibration.frequency_Hz: 600 Hz gives 16.7 steps of simulation.step_size_ms per period",
        ),
        ({"amplitude_rpm": 10.0, "frequency_Hz": 10.0, "phase_rad": 2.0 * math.pi}, "driveline_vibration.phase_rad"),
        ({"amplitude_rpm": 10.0, "frequency_Hz": 0.0, "phase_rad": 0.0}, "driveline_vibration.frequency_Hz"),
        ({"amplitude_rpm": -1.0, "frequency_Hz": 10.0, "phase_rad": 0.0}, "driveline_vibration.amplitude_rpm"),
    ],
)
def test_a_vibration_the_model_cannot_run_is_refused(case_data, section, message):
    data = case_data()
    data["driveline_vibration"] = section
    with pytest.raises(CaseError, match=message.replace(".", r"\.")):
        make_case(data)


def test_a_speed_difference_within_the_synchronized_band_is_refused(case_data):
    data = case_data()
    data["gear"]["speed_rpm"] = 1000.01
    with pytest.raises(CaseError, match="already synchronized"):
        make_case(data)
