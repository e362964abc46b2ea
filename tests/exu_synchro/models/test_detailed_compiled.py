"""The detailed fidelity's seed-000 laws as pair laws: the same forces in Python, and compiled on a law copy.

In a gearshift with linear flanks and impulsive dog teeth the seed-000 laws are the whole phase
force. Written as pair laws pressed by the fork (``SynchronizerLaws.phase_laws(..., fork=...)``)
they must equal :meth:`Seed000Synchronizer.force`; the Exudyn path compiles them as the force
function of a massless copy of the six coordinates they act on (the pin root, ``x_s``, ``phi_s``,
``x_r``, ``phi_r``, ``phi_g``), and the right-hand side Exudyn assembles must be the model's.
"""

import dataclasses
import warnings

import numpy as np
import pytest

from exu_synchro.cases import parse_case
from exu_synchro.models.compiled_laws import PhaseLaws
from exu_synchro.models.detailed import DETAILED_SEQUENCE
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts
from exu_synchro.solvers import SolverSettings
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

CASE = "robotized_2to3_cycloidal_detailed"
FORCE_PHASES = DETAILED_SEQUENCE + ("III",)


def make_case(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped cases' provenance warnings are tested elsewhere
        return parse_case(data)


def shift_states(parts, count, seed):
    """States with the cone gap in 0.05-1.95 mm, slips of hundreds of rpm, the fork pushing or pulling back."""
    generator = np.random.default_rng(seed)  # fixed seed: arbitrary but reproducible
    synchronizer = parts.synchronizer
    for k in range(count):
        q = generator.normal(0.0, 1e-6, parts.size)
        v = generator.normal(0.0, 1e-3, parts.size)
        x_r = generator.uniform(0.0, 1e-3)
        q[synchronizer.xr] = x_r
        q[parts.xs] = x_r + 2e-3 - generator.uniform(5e-5, 1.95e-3)
        # the fork pushes in the even states, pulls back (the cone is not pressed) in the odd ones
        q[parts.root] = q[parts.xs] + (1e-4 if k % 2 == 0 else -1e-4)
        for index in (synchronizer.phis, synchronizer.phir, synchronizer.phig):
            q[index], v[index] = generator.normal(), generator.normal(0.0, 100.0)
        v[parts.xs], v[synchronizer.xr] = generator.normal(0.0, 0.05, 2)
        yield generator.uniform(0.0, 0.3), q, v


def test_pair_laws_are_the_seed000_laws_pressed_by_the_fork(case_data):
    """Every force phase's pair laws equal the detailed fidelity's Python force (round-off)."""
    parts = gearshift_parts(make_case(case_data(CASE)))
    synchronizer = parts.synchronizer
    for phase in FORCE_PHASES:
        laws = synchronizer.phase_laws(phase)
        assert isinstance(laws, PhaseLaws) and laws.size == parts.size
        for t, q, v in shift_states(parts, 6, 7):
            expected = synchronizer.force(phase, t, q, v)
            assert np.allclose(laws(t, q, v), expected, rtol=1e-13, atol=1e-12), phase


def test_the_shift_calls_no_python_force(case_data, run_case):
    """The whole detailed shift runs without a Python force call (Python computes only the Jacobian at refreshes)."""
    result = run_case(case_data(CASE))
    assert result.history.stats.force_calls == 0
    assert result.metrics["energy_balance_error"] < 1e-5


def test_exudyn_assembles_the_laws_on_the_law_copy(case_data):
    """Exudyn's right-hand side with the laws on the law copy is the model's applied force.

    Compared on the six coordinates the laws act on (the flanks' guide is not moved to the states' time):
    the compiled laws and the Python ones are the same formulas in another order of a few operations
    (Walther's viscosity through exp and log): 1e-12 relative.
    """
    case = make_case(case_data(CASE))
    model, parts = build_gearshift_model(case), gearshift_parts(case)
    synchronizer = parts.synchronizer
    assert all(isinstance(model.phases[name].force, PhaseLaws) for name in FORCE_PHASES)
    acting = [parts.root, parts.xs, synchronizer.phis, synchronizer.xr, synchronizer.phir, synchronizer.phig]
    for t, q, v in shift_states(parts, 4, 3):
        system = ExudynSystem(dataclasses.replace(model, initial_positions=q, initial_velocities=v), SolverSettings())
        system.mbs.systemData.SetTime(t)
        for phase in FORCE_PHASES:
            system.activate(phase, t, {name: 0.0 for name in model.phases[phase].constraints})
            exudyn = system.generalized_forces()[acting]
            python = model.applied_force(phase, t, q, v)[acting]
            assert np.allclose(exudyn, python, rtol=1e-12, atol=1e-9), phase


@pytest.mark.parametrize("teeth", ["kelvin_voigt"])
def test_compliant_teeth_keep_the_python_force(case_data, teeth):
    """With compliant dog teeth the meshing force is Python, and so is every phase's force (one law per phase)."""
    data = case_data(CASE)
    data["dog_teeth"]["contact"] = teeth
    model = build_gearshift_model(make_case(data))
    assert not any(isinstance(phase.force, PhaseLaws) for phase in model.phases.values())
