"""The phase engine on problems with closed-form answers, for both integrators.

A mass m_x pushed by a constant force F reaches x = d at t* = sqrt(2 d m_x / F);
there it is tied plastically to a resting mass m_y (momentum conserved, kinetic
energy lost m_x m_y v^2 / (2 (m_x + m_y))), after which both accelerate at
F / (m_x + m_y) and the tie carries lambda = -F m_y / (m_x + m_y) along its row
[1, -1].
"""

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from exu_synchro import simulate
from exu_synchro.cases import parse_case, read_case_data
from exu_synchro.models.phases import Constraint, Event, Phase, PhaseModel
from exu_synchro.solvers import SimulationError, integrate
from exu_synchro.solvers.radau import _past_the_crossing, _radau_with_direct_lapack
from exu_synchro.solvers.switching import project_velocities

FORCE, MASS_X, MASS_Y, DISTANCE = 10.0, 2.0, 1.0, 0.01


def push_and_tie_model(end_time=1.0, tie_phase_end=0.1):
    def force(t, q, v):
        return np.array([FORCE, 0.0])

    phases = {
        "push": Phase("push", (), force, (Event("reach", lambda s: s.q[0] - DISTANCE, "tied"),)),
        "tied": Phase("tied", ("tie",), force, (Event("done", lambda s: s.t - tie_phase_end, None),)),
    }
    return PhaseModel(
        ["x", "y"],
        np.diag([MASS_X, MASS_Y]),
        [0.0, 0.0],
        [0.0, 0.0],
        {"tie": Constraint("tie", [1.0, -1.0])},
        phases,
        "push",
        end_time,
        power_terms=lambda t, q, v, phase: {"push": FORCE * v[0]},
    )


# Exudyn: generalized-alpha at 0.1 ms locates the crossing to the 1e-7 s bracket, but its
# position error O(h^2) shifts the crossing by ~1e-8 s; RADAU5 at rtol 1e-8 is exact to round-off.
@pytest.mark.parametrize("integrator, time_tolerance", [("exudyn", 5e-8), ("radau", 1e-10)])
def test_event_time_momentum_jump_and_multiplier(integrator, time_tolerance):
    history = integrate(push_and_tie_model(), integrator)
    reach_time = np.sqrt(2.0 * DISTANCE * MASS_X / FORCE)
    assert [p.name for p in history.phases] == ["push", "tied"]
    assert history.phases[0].end == pytest.approx(reach_time, abs=time_tolerance)
    speed = FORCE / MASS_X * reach_time
    expected_loss = MASS_X * MASS_Y * speed**2 / (2.0 * (MASS_X + MASS_Y))
    assert history.impulsive_energy_loss == pytest.approx(expected_loss, rel=1e-5)
    tied = history.phase_index == 1
    assert np.allclose(history.multipliers["tie"][tied], -FORCE * MASS_Y / (MASS_X + MASS_Y), rtol=1e-6)
    final_speed = speed * MASS_X / (MASS_X + MASS_Y) + FORCE / (MASS_X + MASS_Y) * (0.1 - reach_time)
    assert history.velocities[-1] == pytest.approx([final_speed, final_speed], rel=1e-6)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_energy_bookkeeping_closes(integrator):
    history = integrate(push_and_tie_model(), integrator)
    mass = np.diag([MASS_X, MASS_Y])
    kinetic = 0.5 * history.velocities[-1] @ mass @ history.velocities[-1]
    supplied = sum(history.supplied_work.values())
    # trapezoidal quadrature of a linear-in-time power is exact; what is left is round-off
    assert kinetic + history.impulsive_energy_loss == pytest.approx(supplied, rel=1e-7)


def test_projection_is_momentum_consistent():
    mass = np.diag([2.0, 3.0, 5.0])
    rows = np.array([[1.0, -1.0, 0.0]])
    before = np.array([1.0, -2.0, 0.5])
    after = project_velocities(mass, rows, np.zeros(1), before)
    assert rows @ after == pytest.approx([0.0], abs=1e-14)
    # the impulse acts along the constraint row only, so momentum along the null space is kept
    assert (mass @ (after - before))[2] == pytest.approx(0.0, abs=1e-14)
    assert np.sum(mass @ after) == pytest.approx(np.sum(mass @ before), rel=1e-14)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_time_limit_is_a_clear_failure(integrator):
    model = push_and_tie_model(end_time=0.05)  # the push needs 63 ms
    with pytest.raises(SimulationError, match="phase push .*time limit"):
        integrate(model, integrator)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_failure_event_names_phase_and_time(integrator):
    model = push_and_tie_model()
    model.phases["tied"] = Phase(
        "tied",
        ("tie",),
        model.phases["tied"].force,
        (Event("jam", lambda s: s.t - 0.08, None, failure="the mechanism jammed"),),
    )
    with pytest.raises(SimulationError) as error:
        integrate(model, integrator)
    assert error.value.phase == "tied"
    assert error.value.time == pytest.approx(0.08, abs=1e-6)
    assert "jammed" in str(error.value)


def test_unknown_integrator():
    with pytest.raises(ValueError, match="unknown integrator"):
        integrate(push_and_tie_model(), "euler")


@pytest.mark.parametrize("integrator, tolerance", [("exudyn", 1e-6), ("radau", 1e-9)])
def test_impulsive_action_bouncing_ball(integrator, tolerance):
    """Ball dropped from 0.1 m under g with restitution 0.5: bounce k at t1 + sum 2 e^j v1 / g."""
    gravity, height, restitution = 9.81, 0.1, 0.5

    def bounce(state):
        return np.array([-restitution * state.v[0]]), "fall", {"approach_speed": float(-state.v[0])}

    def force(t, q, v):
        return np.array([-1.0 * gravity])

    phases = {
        "fall": Phase(
            "fall",
            (),
            force,
            (
                Event("bounce", lambda s: -s.q[0], "fall", check_at_entry=False, action=bounce),
                Event("done", lambda s: s.t - 0.40, None),
            ),
        )
    }
    model = PhaseModel(["z"], np.eye(1), [height], [0.0], {}, phases, "fall", 1.0)
    history = integrate(model, integrator)
    bounce_times = [record.end for record in history.phases if record.end_event == "bounce"]
    first = np.sqrt(2.0 * height / gravity)
    expected = [
        first + sum(2.0 * restitution**j * gravity * first / gravity for j in range(1, k + 1))
        for k in range(len(bounce_times))
    ]
    assert len(bounce_times) == 4  # 0.143, 0.286, 0.357, 0.393 s (the series converges at 0.428 s)
    assert bounce_times == pytest.approx(expected, abs=tolerance)
    losses = [impulse["energy_loss"] for impulse in history.impulses]
    speed = gravity * first
    assert losses[0] == pytest.approx(0.5 * speed**2 * (1.0 - restitution**2), rel=1e-5)
    # the action's record goes into the event log
    assert [event["event"] for event in history.events] == ["bounce"] * 4
    assert history.events[0]["approach_speed"] == pytest.approx(speed, rel=1e-5)


def test_a_phase_without_forces_calls_no_python():
    """A phase with ``force=None`` runs without the Python force callback and integrates the same motion."""

    def push(t, q, v):
        return np.array([FORCE, 0.0])

    def model(coast_force):
        phases = {
            "push": Phase("push", (), push, (Event("reach", lambda s: s.q[0] - DISTANCE, "coast"),)),
            "coast": Phase("coast", (), coast_force, (Event("done", lambda s: s.t - 0.1, None),)),
        }
        return PhaseModel(["x", "y"], np.diag([MASS_X, MASS_Y]), [0.0, 0.0], [0.0, 0.0], {}, phases, "push", 1.0)

    silent = integrate(model(None), "exudyn")
    called = integrate(model(lambda t, q, v: np.zeros(2)), "exudyn")
    assert silent.positions[-1] == pytest.approx(called.positions[-1], rel=1e-12)
    coasting = np.sum(called.phase_index == 1)
    assert called.stats.force_calls - silent.stats.force_calls >= coasting


def test_radau_resumes_a_re_entered_phase_past_the_crossing():
    """A root found a hair before the crossing is moved to where the event function is positive."""

    def rising(t, y):
        return y[0] - 1e-3

    rising.terminal, rising.direction = True, 1.0
    solution = solve_ivp(
        lambda t, y: [1.0 + 0.0 * t], (0.0, 1.0), [0.0], method="Radau", events=rising, dense_output=True
    )
    root = float(solution.t_events[0][0])
    early = root - 8 * np.spacing(root)  # on the side scipy's root may land on
    t_resumed, y_resumed = _past_the_crossing(rising, solution.sol, early, solution.sol(early))
    assert rising(early, solution.sol(early)) < 0.0 < rising(t_resumed, y_resumed)
    assert t_resumed - early < 64 * np.spacing(root)


def _stiff_duffing(t, y):
    """A stiff, damped Duffing oscillator driven at its step's time: real and complex Newton matrices change."""
    return [y[1], -4.0e6 * y[0] - 2.0e2 * y[1] - 1.0e9 * y[0] ** 3 + 1.0e3 * np.sin(300.0 * t)]


def _stiff_duffing_jacobian(t, y):
    return [[0.0, 1.0], [-4.0e6 - 3.0e9 * y[0] ** 2, -2.0e2]]


@pytest.mark.parametrize("jacobian", [None, _stiff_duffing_jacobian])
def test_radau_on_direct_lapack_is_bitwise_scipys(jacobian):
    """The reference's Radau factors with LAPACK directly: the same steps, the same bits, the same LU count."""
    runs = [
        solve_ivp(_stiff_duffing, (0.0, 0.05), [1e-3, 0.0], method=method, rtol=1e-6, atol=1e-10, jac=jacobian)
        for method in ("Radau", _radau_with_direct_lapack())
    ]
    scipys, direct = runs
    assert scipys.t.size > 100
    assert np.array_equal(scipys.t, direct.t) and np.array_equal(scipys.y, direct.y)
    assert (scipys.nfev, scipys.njev, scipys.nlu) == (direct.nfev, direct.njev, direct.nlu)


def _turns_nan(t, y):
    return [y[1], np.nan if t > 1e-3 else -y[0]]


def _nan_jacobian(t, y):
    return [[0.0, 1.0], [np.nan if t > 1e-3 else -1.0, 0.0]]


def test_radau_on_direct_lapack_meets_a_non_finite_state_as_scipy_does():
    """A right-hand side that turns NaN ends the run where scipy's does (``integrate_radau`` names the phase and
    the likely cause); a NaN Newton matrix raises scipy's ``ValueError`` (which it turns into a SimulationError)."""
    ends = [solve_ivp(_turns_nan, (0.0, 1.0), [1.0, 0.0], method=m) for m in ("Radau", _radau_with_direct_lapack())]
    scipys, direct = ((end.status, end.message, end.t[-1]) for end in ends)
    assert scipys == direct and scipys[0] == -1 and scipys[2] == pytest.approx(1e-3, abs=1e-6)
    for method in ("Radau", _radau_with_direct_lapack()):
        with pytest.raises(ValueError, match="infs or NaNs"):
            solve_ivp(lambda t, y: [y[1], -y[0]], (0.0, 1.0), [1.0, 0.0], method=method, jac=_nan_jacobian)


def _kelvin_voigt_runs(case_name):
    path = Path(__file__).parents[3] / "cases" / f"{case_name}.toml"
    data = read_case_data(path)
    data["dog_teeth"]["contact"] = "kelvin_voigt"
    case = parse_case(data)
    return simulate(case, "exudyn").metrics, simulate(case, "radau").metrics


def _assert_kelvin_voigt_agreement(exudyn, radau):
    def phases(metrics):
        return [(phase["name"], phase["ended_by"]) for phase in metrics["engine_phases"]]

    assert phases(radau) == phases(exudyn)
    assert len(radau["impacts"]) == len(exudyn["impacts"])
    for name in ("shift_time", "synchronization_time"):
        assert radau[name] == pytest.approx(exudyn[name], rel=5e-3)
    assert radau["peak_pin_force"] == pytest.approx(exudyn["peak_pin_force"], rel=2e-2)
    assert radau["energy_balance_error"] < 1e-3 and exudyn["energy_balance_error"] < 1e-3


def test_kelvin_voigt_teeth_agree_on_both_integrators():
    """Compliant dog teeth: RADAU5 (each contact onset resumed past its crossing) checks the fast path."""
    _assert_kelvin_voigt_agreement(*_kelvin_voigt_runs("robotized_2to3_cycloidal"))


@pytest.mark.slow
@pytest.mark.parametrize(
    "case_name",
    [
        "robotized_1to2_constant_speed",
        "robotized_1to2_cycloidal",
        "robotized_2to3_constant_speed",
        "robotized_2to3_cycloidal_detailed",
        "robotized_2to3_cycloidal_motor",
        "robotized_2to3_harmonic",
        "robotized_2to3_modified_trapezoid",
        "robotized_2to3_polynomial_345",
        "robotized_3to2_constant_speed",
        "robotized_3to2_cycloidal",
        "robotized_3to4_constant_speed",
        "robotized_3to4_cycloidal",
    ],
)
def test_kelvin_voigt_teeth_agree_on_every_shipped_shift(case_name):
    _assert_kelvin_voigt_agreement(*_kelvin_voigt_runs(case_name))


def test_exudyns_newton_refreshes_with_the_newton_jacobian_when_a_phase_gives_one():
    """A cubic spring ``Q = -k x^3``: Exudyn's Newton takes ``newton_jacobian`` (here the exact one) instead of
    ``jacobian`` (here one that must not be called); RADAU5 takes ``jacobian``. The released mass reaches
    the spring's centre in the closed-form time ``T/4 = 1.8541 / (a sqrt(k/m))`` for amplitude ``a``."""
    stiffness, amplitude = 1.0e6, 0.01

    def force(t, q, v):
        return np.array([-stiffness * q[0] ** 3])

    def newton_jacobian(t, q, v):
        return np.array([[-3.0 * stiffness * q[0] ** 2]]), np.zeros((1, 1))

    def not_for_exudyn(t, q, v):
        raise AssertionError("Exudyn's Newton must refresh with newton_jacobian")

    centre = Event("centre", lambda s: -s.q[0], None)
    phases = {"swing": Phase("swing", (), force, (centre,), jacobian=not_for_exudyn, newton_jacobian=newton_jacobian)}
    model = PhaseModel(["x"], np.eye(1), [amplitude], [0.0], {}, phases, "swing", 1.0)
    # energy k a^4 / 4: T/4 = sqrt(2/k) / a * integral_0^1 du / sqrt(1 - u^4) = K(1/sqrt 2) / (a sqrt k)
    quarter_period = 1.8540746773013719 / (amplitude * np.sqrt(stiffness))
    history = integrate(model, "exudyn")
    assert history.time[-1] == pytest.approx(quarter_period, rel=1e-4)  # 185 steps of the default 0.1 ms
