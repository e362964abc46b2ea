"""The analytic Jacobian of the seed-000 laws against central differences (stand-alone and detailed fidelity).

The forward differences the models used before (exu_synchro.models.jacobians,
step 1e-7 max(1, |x|)) agree to 1.3e-3 of the largest entry only: their
truncation error f'' h / 2 is 3 h / gap relative for the squeeze film's
``1 / gap^3``. Central differences have a
truncation error of (h / w)^2 for a law that changes over a width w, and a
round-off of eps |Q| / h. A step of 1e-8 max(1, |x|) (m, rad, m/s, rad/s;
w >= 0.05 mm for the gaps drawn, 1e-4 m/s for the sliding law's tanh) keeps
the truncation below 1e-7 of an entry; the round-off, 4 eps |Q| / h with |Q|
the largest force (a 300 N shift force: 3e-5), is allowed on top. So the
comparison is to 1e-5 of each matrix's largest entry plus that round-off: a
wrong sign, a missing chain term or a missed phase is off by the full size of
an entry.
"""

import warnings

import numpy as np
import pytest

from exu_synchro.cases import parse_case
from exu_synchro.models.detailed import DETAILED_SEQUENCE
from exu_synchro.models.gearshift import gearshift_parts
from exu_synchro.models.phase_machine import SEQUENCE
from exu_synchro.models.synchronizer import build_synchronizer_model
from exu_synchro.models.synchronizer_laws import SynchronizerLaws

TOLERANCE = 1e-5  # of the largest entry, see the module docstring
STEP = 1e-8  # relative to max(1, |x|), see the module docstring


def central_differences(force, q, v, columns, size):
    """``(dQ/dq, dQ/dv)`` of ``force(q, v)`` in ``columns`` by central differences (step: module docstring)."""
    d_q, d_v = np.zeros((size, size)), np.zeros((size, size))
    for state, target in ((q, d_q), (v, d_v)):
        for column in columns:
            step = STEP * max(1.0, abs(state[column]))
            plus, minus = np.array(state, dtype=float), np.array(state, dtype=float)
            plus[column] += step
            minus[column] -= step
            if state is q:
                target[:, column] = (force(plus, v) - force(minus, v)) / (2.0 * step)
            else:
                target[:, column] = (force(q, plus) - force(q, minus)) / (2.0 * step)
    return d_q, d_v


def make_case(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped cases' provenance warnings are tested elsewhere
        return parse_case(data)


def assert_close(analytic, numeric, force, label):
    """Within :data:`TOLERANCE` of the largest entry plus the differences' round-off (module docstring)."""
    round_off = 4.0 * np.finfo(float).eps * np.max(np.abs(force)) / STEP
    assert np.max(np.abs(analytic - numeric)) <= TOLERANCE * np.max(np.abs(numeric)) + round_off, label


def sync_states(generator, count):
    """States inside the cone clearance: gaps 0.05-1.95 mm (film, mixed and closed regimes), slips of rpm."""
    for _ in range(count):
        x_r = generator.uniform(0.0, 1e-3)
        x_s = x_r + 2e-3 - generator.uniform(5e-5, 1.95e-3)
        q = np.array([x_s, generator.normal(), x_r, generator.normal(), generator.normal()])
        v = generator.normal(0.0, [0.05, 100.0, 0.05, 100.0, 100.0])
        yield generator.uniform(0.0, 0.3), q, v


@pytest.mark.parametrize("problem", ["A", "B", "C"])
def test_stand_alone_jacobian_matches_forward_differences(case_data, problem):
    data = case_data()
    data["control"]["problem"] = problem
    laws = SynchronizerLaws(make_case(data))
    generator = np.random.default_rng(3)  # fixed seed: arbitrary but reproducible states
    for phase in SEQUENCE:
        for t, q, v in sync_states(generator, 4):
            d_q, d_v = central_differences(
                lambda q_, v_, phase=phase, t=t: np.asarray(laws.force(phase, t, q_, v_, problem)), q, v, range(5), 5
            )
            analytic_q, analytic_v, _ = laws.jacobian(phase, t, q, v, problem)
            force = laws.force(phase, t, q, v, problem)
            assert_close(analytic_q, d_q, force, f"dQ/dq in {phase}")
            assert_close(analytic_v, d_v, force, f"dQ/dv in {phase}")


@pytest.mark.parametrize("fork_pushes", [True, False])
def test_detailed_jacobian_matches_forward_differences(case_data, fork_pushes):
    """The detailed fidelity's block, with the fork force that presses the cone chained onto the pin root."""
    parts = gearshift_parts(make_case(case_data("robotized_2to3_cycloidal_detailed")))
    synchronizer, n = parts.synchronizer, parts.size
    generator = np.random.default_rng(5)  # fixed seed: arbitrary but reproducible states
    columns = [parts.root, *range(parts.xs, parts.xs + 5)]
    for phase in DETAILED_SEQUENCE:
        for t, sync_q, sync_v in sync_states(generator, 3):
            q, v = np.zeros(n), np.zeros(n)
            q[parts.xs : parts.xs + 5], v[parts.xs : parts.xs + 5] = sync_q, sync_v
            # the fork spring pushes (root ahead of the sleeve by 0.1 mm) or pulls back (the cone is not pressed)
            q[parts.root] = sync_q[0] + (1e-4 if fork_pushes else -1e-4)
            d_q, d_v = central_differences(
                lambda q_, v_, phase=phase, t=t: synchronizer.force(phase, t, q_, v_), q, v, columns, n
            )
            analytic_q, analytic_v = np.zeros((n, n)), np.zeros((n, n))
            synchronizer.add_jacobian(phase, t, q, v, analytic_q, analytic_v)
            force = synchronizer.force(phase, t, q, v)
            assert_close(analytic_q, d_q, force, f"dQ/dq in {phase}")
            assert_close(analytic_v, d_v, force, f"dQ/dv in {phase}")


def test_the_stand_alone_model_refreshes_exudyns_newton_with_the_analytic_jacobian(case_data):
    """Each phase hands the analytic derivatives to Exudyn's Newton (``newton_jacobian``) and keeps the forward
    differences as ``jacobian`` (RADAU5: they keep a mirrored run mirrored)."""
    case = make_case(case_data())
    model, laws = build_synchronizer_model(case), SynchronizerLaws(case)
    generator = np.random.default_rng(5)
    for name, phase in model.phases.items():
        for t, q, v in sync_states(generator, 2):
            analytic_q, analytic_v, _ = laws.jacobian(name, t, q, v, case.control.problem)
            newton_q, newton_v = phase.newton_jacobian(t, q, v)
            np.testing.assert_array_equal(newton_q, analytic_q)
            np.testing.assert_array_equal(newton_v, analytic_v)
            # RADAU5's forward differences: within their 1.3e-3 of the largest entry (module docstring)
            differences_q, differences_v = phase.jacobian(t, q, v)
            for analytic, differences in ((analytic_q, differences_q), (analytic_v, differences_v)):
                assert np.max(np.abs(differences - analytic)) <= 2e-3 * max(np.max(np.abs(analytic)), 1.0), name
