"""The façade's gates: a result is finite and its energy balance closes, or the run fails naming the phase
and leaves its partial result (the series up to the failure, marked failed)."""

import math
import pickle
import sys
import types
import warnings
from pathlib import Path

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from exu_synchro import simulate
from exu_synchro import simulation as simulation_module
from exu_synchro.cases import parse_case
from exu_synchro.models import build_model
from exu_synchro.models.compiled_laws import SCALAR_OPS
from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.models.synchronizer_laws import SynchronizerLaws
from exu_synchro.results.energy import energy_residual, largest_phase_residual, phase_residuals
from exu_synchro.solvers import SimulationError, integrate
from exu_synchro.solvers.exudyn_adapter import ExudynSystem
from exu_synchro.solvers.history import failures_carry_history


def _case(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the seed's Table 1 cone wedges; the warning is tested elsewhere
        return parse_case(data)


def test_phase_residuals_add_up_to_the_residual(case_data):
    case = _case(case_data("generic_synchronizer"))
    model = build_model(case)
    history = integrate(model, "exudyn", **simulation_module.integrator_options(case, "exudyn"))
    residuals = phase_residuals(model, history)
    assert sum(residuals.values()) == pytest.approx(energy_residual(model, history), abs=1e-12)
    assert set(residuals) - {-1} <= set(range(len(history.phases)))
    phase, start, residual = largest_phase_residual(model, history)
    assert abs(residual) == max(abs(value) for value in residuals.values())
    assert phase == "the phase switches" or start in [record.start for record in history.phases]


def test_a_balance_that_closes_after_one_halving_is_a_result(case_data):
    """Without numerical damping (spectral radius 0) the shipped 2->3 step leaves 3.3e-3; half the step closes it."""
    data = case_data("robotized_2to3_cycloidal")
    data["simulation"]["spectral_radius"] = 0.0
    result = simulate(_case(data))
    assert result.metrics["step_halvings"] == 1
    assert result.metrics["energy_balance_error"] <= 1e-3


def test_the_shipped_case_needs_no_halving(case_data):
    result = simulate(_case(case_data("generic_synchronizer")))
    assert result.metrics["step_halvings"] == 0


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_a_balance_that_never_closes_fails_naming_the_phase(case_data, integrator):
    data = case_data("generic_synchronizer")
    data["simulation"]["energy_balance_tolerance"] = 1e-9  # below what either integrator reaches
    with pytest.raises(SimulationError) as failure:
        simulate(_case(data), integrator)
    message = str(failure.value)
    assert "energy balance does not close" in message
    assert "simulation.energy_balance_tolerance" in message
    assert failure.value.phase in message
    assert math.isfinite(failure.value.time)
    partial = failure.value.result  # the whole last run: it ended, but its balance is not to be trusted
    assert partial.status == "failed" and partial.metrics == {}
    assert partial.phases[-1].end_event == "engaged" and partial.time.size == failure.value.result.history.time.size


def test_a_non_finite_series_is_refused(case_data, monkeypatch):
    results = dict(simulation_module.RESULTS)

    def poisoned(case, model, history):
        result = results[case.kind](case, model, history)
        result.series["shift_force"] = np.where(result.time > 0.05, np.nan, result.series["shift_force"])
        return result

    monkeypatch.setattr(simulation_module, "RESULTS", {**results, "synchronizer": poisoned})
    with pytest.raises(SimulationError, match="shift_force is not finite") as failure:
        simulate(_case(case_data("generic_synchronizer")))
    assert failure.value.time == pytest.approx(0.05, abs=1e-3)
    partial = failure.value.result  # the rows before the first non-finite sample
    assert partial.status == "failed" and partial.time[-1] < failure.value.time
    assert partial.time.size == np.count_nonzero(partial.history.time < failure.value.time)
    assert np.all(np.isfinite(partial["shift_force"])) and partial.phases[-1].end_event == "run failed"


def _forced_fork_stiffness(case_data, value):
    """The 2->3 shift with a fork stiffness the schema refuses (forced past validation)."""
    case = _case(case_data("robotized_2to3_cycloidal"))
    return case.model_copy(update={"fork": case.fork.model_copy(update={"axial_stiffness_N_m": value})})


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_a_non_finite_model_is_a_failed_set_up_not_a_traceback(case_data, integrator):
    with pytest.raises(SimulationError, match="stiffness matrix is not finite") as failure:
        simulate(_forced_fork_stiffness(case_data, math.inf), integrator)
    assert failure.value.phase == "set-up"
    assert failure.value.result is None and failure.value.history is None  # no model, no series


def test_an_absurd_stiffness_is_a_failed_run_not_a_traceback(case_data):
    """A fork stiffness of 1e300 N/m: Newton fails at every halved step, and the message names the stiffness.

    (Until 2026-12-24 Exudyn differentiated the body numerically, and this stiffness made its Newton
    matrix singular in the first step; with the body's Jacobian given, Newton runs and fails to converge.)
    """
    with pytest.raises(SimulationError, match="did not converge.*stiffness at the edge of its range") as failure:
        simulate(_forced_fork_stiffness(case_data, 1e300), "exudyn")
    assert failure.value.phase == "I"


def test_an_error_raised_inside_exudyn_is_a_failed_run_not_a_traceback():
    """A law raising ValueError inside Exudyn's step (a Python force callback) stops the run with phase and time."""

    def force(t, q, v):
        if t > 0.01:
            raise ValueError("the law's table ends at 10 ms")
        return np.array([1.0])

    phases = {"push": Phase("push", (), force, (Event("far", lambda s: s.q[0] - 1.0, None),))}
    model = PhaseModel(["x"], np.eye(1), [0.0], [0.0], {}, phases, "push", 1.0)
    with pytest.raises(SimulationError, match="Exudyn stopped: .*table ends at 10 ms") as failure:
        integrate(model, "exudyn")
    assert failure.value.phase == "push"
    assert failure.value.time == pytest.approx(0.01, abs=1e-3)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_a_force_law_giving_nan_is_a_failed_run_not_a_traceback(case_data, integrator, monkeypatch):
    """A law that returns NaN mid-run (poisoned here) stops the run with the phase and the time.

    The film viscosity is poisoned in every medium its laws are built in (Python and compiled).
    """
    viscosity = SynchronizerLaws.dynamic_viscosity

    def poisoned(self, t, ops=SCALAR_OPS):
        return ops.where(t > 0.02, math.nan, viscosity(self, t, ops))

    monkeypatch.setattr(SynchronizerLaws, "dynamic_viscosity", poisoned)
    with pytest.raises(SimulationError, match="not finite there") as failure:
        simulate(_case(case_data("generic_synchronizer")), integrator)
    assert failure.value.time == pytest.approx(0.02, abs=2e-3)
    partial = failure.value.result  # what the integrator recorded before the law broke
    assert partial.status == "failed" and 0.0 < partial.time[-1] <= failure.value.time
    assert all(np.all(np.isfinite(values)) for values in partial.series.values() if values.dtype.kind == "f")


def test_a_failed_run_pickles_with_its_message_not_its_history(case_data):
    data = case_data("generic_synchronizer")
    data["simulation"]["end_time_ms"] = 20.0
    with pytest.raises(SimulationError) as failure:
        simulate(_case(data))
    assert failure.value.history is not None
    copy = pickle.loads(pickle.dumps(failure.value))
    assert (copy.phase, copy.time, copy.cause, str(copy)) == (
        failure.value.phase,
        failure.value.time,
        failure.value.cause,
        str(failure.value),
    )
    assert copy.history is None and copy.result is None


def test_blas_runs_on_one_thread_and_libraries_are_looked_for_again_after_an_import(monkeypatch):
    def blas_threads():
        return {info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"}

    with threadpool_limits(limits=2, user_api="blas"):
        callers = blas_threads()
        with simulation_module._one_blas_thread():
            assert blas_threads() == {1}
        controller = simulation_module._blas_libraries[0]
        with simulation_module._one_blas_thread():
            assert simulation_module._blas_libraries[0] is controller  # nothing imported since: the same libraries
        monkeypatch.setitem(sys.modules, "a_module_imported_since", types.ModuleType("a_module_imported_since"))
        with simulation_module._one_blas_thread():
            assert simulation_module._blas_libraries[0] is not controller
        assert blas_threads() == callers


def test_results_do_not_depend_on_the_callers_blas_threads(case_data):
    """RADAU5's Newton solves go through BLAS; simulate pins one thread, so the caller's setting is irrelevant."""
    case = _case(case_data("generic_synchronizer"))
    runs = []
    for threads in (1, 2):
        with threadpool_limits(limits=threads, user_api="blas"):
            runs.append(simulate(case, "radau"))
    np.testing.assert_array_equal(runs[0].time, runs[1].time)
    np.testing.assert_array_equal(runs[0]["omega_g"], runs[1]["omega_g"])
    assert {k: v for k, v in runs[0].summary().items() if k != "wall_time"} == {
        k: v for k, v in runs[1].summary().items() if k != "wall_time"
    }


GEARSHIFTS = sorted(path.stem for path in (Path(__file__).resolve().parents[2] / "cases").glob("robotized_*.toml"))


@pytest.mark.parametrize("name", ["robotized_1to2_constant_speed", "robotized_3to2_constant_speed"])
def test_compliant_teeth_are_stepped_at_the_contact_step_through_their_contact(case_data, name):
    """Kelvin-Voigt dog teeth on a constant-speed groove (steps 0.05 ms, contact step 0.01 ms): the contact-driven
    step holds the contact step through each 0.5 ms tooth contact (phase III's ``contact_gaps``), so the balance
    closes at the case's steps far inside the gate: measured 3.6e-7 and 3.5e-8, against 1.1e-3 and 1.3e-3 with
    the tooth contact at the steady step (one halving then)."""
    data = case_data(name)
    data["dog_teeth"]["contact"] = "kelvin_voigt"
    result = simulate(_case(data))
    assert result.metrics["step_halvings"] == 0
    assert result.metrics["energy_balance_error"] < 1e-5


@pytest.mark.slow
@pytest.mark.parametrize("variant", [("pin", "foundation", "hertz_line"), ("dog_teeth", "contact", "kelvin_voigt")])
@pytest.mark.parametrize("name", GEARSHIFTS)
def test_every_shipped_alternative_closes_the_balance(case_data, name, variant):
    """The shipped alternatives (Hertz line flanks, Kelvin-Voigt teeth) on every shipped shift, Exudyn.

    Measured 2026-12-18: all below 2e-4; the Hertz line law on the constant-speed grooves after one
    halving (2.5e-3 to 8.7e-3 at 0.05 ms) on the Python law; compiled (2026-12-24) it closes on every
    shift without one. Since the constant-speed cases step at 0.05 ms with the flank contacts at
    0.01 ms (2026-12-23), Kelvin-Voigt teeth there needed one halving on 1->2 and 3->2 (balances 1.1e-3
    and 1.3e-3, 4.8e-4 and 7.1e-4 on 2->3 and 3->4) until the contact-driven step held the contact step
    through the 0.5 ms compliant tooth contact as well, with Newton's absolute tolerance at 1e-8
    (2026-12-24: 3.6e-7, 3.5e-8, 4.2e-7 and 6.3e-6; at 1e-6 the pin chattered on its return flank
    on 3->4 over the long fine stretch, strikes to 585 N every 0.05 ms where RADAU5 shows it settling
    at 160 N). No halving anywhere. About 1 minute.
    """
    section, key, value = variant
    data = case_data(name)
    data[section][key] = value
    result = simulate(_case(data))
    assert result.metrics["energy_balance_error"] <= data["simulation"].get("energy_balance_tolerance", 1e-3)
    assert result.metrics["step_halvings"] == 0


def test_a_state_that_is_not_finite_fails_the_exudyn_run_at_its_own_time(monkeypatch):
    """The Exudyn path checks the recorded states in batches (every few dozen steps and when a run of steps
    stops): a state made NaN from 10 ms on fails the run at the first such state, not at the batch's end."""
    observed = ExudynSystem.observed_state

    def poisoned(system, t, phase):
        state, full = observed(system, t, phase)
        if t > 0.01:
            state.q = np.full_like(state.q, np.nan)
        return state, full

    monkeypatch.setattr(ExudynSystem, "observed_state", poisoned)
    phases = {"push": Phase("push", (), lambda t, q, v: np.array([1.0]), (Event("far", lambda s: s.q[0] - 1.0, None),))}
    model = PhaseModel(["x"], np.eye(1), [0.0], [0.0], {}, phases, "push", 0.1)
    step = 1e-4  # the settings' default step
    with pytest.raises(SimulationError, match="NaN or infinite") as failure, failures_carry_history():
        integrate(model, "exudyn")
    assert failure.value.phase == "push"
    assert failure.value.time == pytest.approx(0.01 + step, abs=0.5 * step)
    assert failure.value.history.time[-1] == pytest.approx(0.01, abs=0.5 * step)


def test_the_reference_tolerances_are_the_studies_and_a_caller_overrides_them(case_data):
    """RADAU5 on a gearshift with impulsive teeth: rtol and position atol by the rtol study (per fidelity), the
    velocity atol by the velocity study; unscaled for a run the velocity study did not cover; compliant teeth by
    their own study on the simple synchronizer, the tight set on the detailed one (not studied); an option passed
    to ``simulate`` wins."""
    tight = simulation_module.GEARSHIFT_REFERENCE_TOLERANCES
    velocity = simulation_module.MEASURED_VELOCITY_ATOL
    simple = _case(case_data("robotized_2to3_cycloidal"))
    assert simulation_module.reference_tolerances(simple) == pytest.approx(
        {"rtol": 100 * tight["rtol"], "atol": 100 * tight["atol"], "velocity_atol": velocity}
    )
    assert simulation_module.reference_tolerances(simple, measured_velocity_atol=False)[
        "velocity_atol"
    ] == pytest.approx(100 * tight["velocity_atol"])
    detailed = _case(case_data("robotized_2to3_cycloidal_detailed"))
    assert simulation_module.reference_tolerances(detailed) == pytest.approx(
        {"rtol": 10 * tight["rtol"], "atol": 10 * tight["atol"], "velocity_atol": velocity}
    )
    factor = simulation_module.MEASURED_COMPLIANT_LOOSENING["simple"]
    compliant = case_data("robotized_2to3_cycloidal")
    compliant["dog_teeth"]["contact"] = "kelvin_voigt"
    assert factor > 1.0
    assert simulation_module.reference_tolerances(_case(compliant)) == pytest.approx(
        {name: factor * value for name, value in tight.items()}
    )
    compliant_detailed = case_data("robotized_2to3_cycloidal_detailed")
    compliant_detailed["dog_teeth"]["contact"] = "kelvin_voigt"
    assert simulation_module.reference_tolerances(_case(compliant_detailed)) == tight
    options = simulation_module.integrator_options(simple, "radau", velocity_atol=1e-5)
    assert options["velocity_atol"] == 1e-5 and options["rtol"] == pytest.approx(100 * tight["rtol"])
