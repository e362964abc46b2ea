"""The stand-alone synchronizer's laws compiled for Exudyn: the same numbers as in Python, no Python per step.

The phase forces are pair laws (exu_synchro.models.compiled_laws) written once;
Python evaluates them for RADAU5 and the energy bookkeeping, Exudyn evaluates
their compiled expression. Both must be the seed-000 laws of SynchronizerLaws.
"""

import dataclasses
import warnings

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case
from exu_synchro.models.compiled_laws import ARRAY_OPS, PairLaw, PhaseLaws
from exu_synchro.models.phase_machine import SEQUENCE
from exu_synchro.models.phases import Event, Phase, PhaseModel, StepState
from exu_synchro.models.synchronizer import POWER_NAMES, build_synchronizer_model
from exu_synchro.models.synchronizer_laws import OilViscosity, SynchronizerLaws
from exu_synchro.solvers import SolverSettings
from exu_synchro.solvers.exudyn_adapter import ExudynSystem
from exu_synchro.solvers.switching import call_entry_hook


def make_case(data, problem="B"):
    data["control"]["problem"] = problem
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the seed's Table 1 cone wedges; the warning is tested elsewhere
        return parse_case(data)


def random_states(count, seed):
    """Arbitrary states around the synchronizer's working range: gaps inside the 2 mm clearance, slips of rpm."""
    generator = np.random.default_rng(seed)  # fixed seed: arbitrary but reproducible
    for _ in range(count):
        q = generator.normal(0.0, [3e-4, 1.0, 3e-4, 1.0, 1.0])
        v = generator.normal(0.0, [0.05, 100.0, 0.05, 100.0, 100.0])
        yield generator.uniform(0.0, 0.3), q, v


@pytest.mark.parametrize("problem", ["A", "B", "C"])
def test_phase_laws_are_the_seed000_laws(case_data, problem):
    """Force and named powers of every phase's pair laws equal SynchronizerLaws.force and .powers (round-off)."""
    case = make_case(case_data(), problem)
    laws = SynchronizerLaws(case)
    phase_laws = laws.phase_laws(problem, SEQUENCE)
    for phase in SEQUENCE:
        for t, q, v in random_states(5, 11):
            assert np.allclose(phase_laws[phase](t, q, v), laws.force(phase, t, q, v, problem), rtol=1e-13, atol=1e-13)
            powers = phase_laws[phase].powers(t, q, v, POWER_NAMES)
            for name, power in laws.powers(phase, t, q, v, problem).items():
                assert powers[name] == pytest.approx(power, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("problem", ["A", "B", "C"])
def test_compiled_phase_forces_equal_the_python_laws(case_data, problem):
    """Exudyn's right-hand side with a phase's compiled laws is the Python force of that phase.

    Compiled and Python laws are the same formulas in another order of a few
    operations (Walther's viscosity through exp and log): 1e-12 relative.
    """
    case = make_case(case_data(), problem)
    model = build_synchronizer_model(case)
    for t, q, v in random_states(3, 5):
        system = ExudynSystem(dataclasses.replace(model, initial_positions=q, initial_velocities=v), SolverSettings())
        system.mbs.systemData.SetTime(t)
        for phase in SEQUENCE:
            call_entry_hook(model, StepState(t, q, v, {}, phase))  # problem C's slip ramp starts at entry
            system.activate(phase, t, {name: 0.0 for name in model.phases[phase].constraints})
            expected = model.applied_force(phase, t, q, v)
            assert np.allclose(system.generalized_forces(), expected, rtol=1e-12, atol=1e-12), phase


def test_compiled_viscosity_is_walthers_law(case_data):
    """The viscosity formula built for compiling (exp/log form) equals friction's Walther law over the rise."""
    viscosity = OilViscosity(make_case(case_data()).oil)
    times = np.linspace(0.0, 0.4, 41)  # across and beyond the 216.5 ms temperature rise
    assert np.allclose(viscosity.compiled(times, ARRAY_OPS), viscosity(times), rtol=1e-13, atol=0.0)
    assert [viscosity(float(t)) for t in times] == pytest.approx(viscosity(times), rel=1e-15)


def test_shift_force_table_in_every_medium(case_data):
    """The piecewise-linear table: held before and after, interpolated between (scalars and arrays alike)."""
    data = case_data()
    data["shift_force"] = {"time_ms": [0.0, 10.0, 30.0], "force_N": [0.0, 100.0, 300.0]}
    laws = SynchronizerLaws(make_case(data))
    times = np.array([-1e-3, 0.0, 5e-3, 10e-3, 20e-3, 30e-3, 0.1])
    expected = np.array([0.0, 0.0, 50.0, 100.0, 200.0, 300.0, 300.0])
    assert np.allclose(laws.shift_force(times, ARRAY_OPS), expected, rtol=1e-14, atol=1e-12)
    assert [laws.shift_force(float(t)) for t in times] == pytest.approx(expected, rel=1e-14, abs=1e-12)


def test_the_fast_path_calls_no_python_force(case_data):
    """Every phase of the default case runs its laws compiled: no Python force call in the whole run."""
    result = simulate(make_case(case_data()))
    assert result.history.stats.force_calls == 0
    assert result.history.steps > 2000


def test_a_body_too_long_to_compile_runs_its_pair_laws_as_a_python_force():
    """Beyond six coordinates (Exudyn's symbolic vectors abort) the same PhaseLaws is the Python force callback."""
    size = 7
    law = PairLaw(((0, 6),), lambda t, d, d_dot, ops: (-2.0 * d[0] - ops.tanh(d_dot[0]) * t,), "spring")
    phases = {"run": Phase("run", (), PhaseLaws(size, [law]), (Event("never", lambda s: -1.0, None),))}
    q, v = np.linspace(0.1, 0.7, size), np.linspace(-1.0, 1.0, size)
    model = PhaseModel([f"x{i}" for i in range(size)], np.eye(size), q, v, {}, phases, "run", 1.0)
    system = ExudynSystem(model, SolverSettings())
    system.activate("run", 0.0, {})
    assert system.generalized_forces() == pytest.approx(model.applied_force("run", 0.0, q, v), rel=1e-14, abs=1e-14)
    expected = -2.0 * (q[0] - q[6])
    assert model.applied_force("run", 0.0, q, v)[[0, 6]] == pytest.approx([expected, -expected], rel=1e-14)
