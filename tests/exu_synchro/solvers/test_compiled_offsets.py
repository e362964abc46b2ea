"""A constant-rate constraint target on one coordinate: its offset compiled into Exudyn, not written from Python.

Closed form: a mass ``y`` tied by a spring ``k`` to a free mass ``x`` is driven by ``g y = y_a + r (t - t_a)``
(``g = 2``, the constraint's row) from each activation ``t_a`` at the value ``y_a`` it has there; released in
between, it coasts. While driven, ``y' = r / g`` exactly and, ``y''`` being zero, the constraint force balances
the spring: ``lambda g = k (y - x)``.
"""

import numpy as np
import pytest

from exu_synchro.models.phases import ConstantRate, Constraint, Event, Phase, PhaseModel
from exu_synchro.solvers import integrate
from exu_synchro.solvers.exudyn_adapter import ExudynSystem
from exu_synchro.solvers.settings import SolverSettings

MASS_X, MASS_Y, SPRING, ROW, RATE = 1.0, 2.0, 1.0e3, 2.0, 0.4
#: driven over [0.01, 0.03] and [0.05, 0.07], released in between and before
SPANS = ((0.01, 0.03), (0.05, 0.07))
END = 0.08


def driven_model(target):
    names = ["rest", "driven", "released", "driven_again", "coast"]
    times = [SPANS[0][0], SPANS[0][1], SPANS[1][0], SPANS[1][1], END]
    phases = {}
    for name, t_end, following in zip(names, times, names[1:] + [None]):
        constraints = ("drive",) if name.startswith("driven") else ()
        phases[name] = Phase(
            name, constraints, None, (Event(f"{name} ends", lambda s, t_end=t_end: s.t - t_end, following),)
        )
    stiffness = SPRING * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return PhaseModel(
        ["x", "y"],
        np.diag([MASS_X, MASS_Y]),
        [0.0, 0.0],
        [0.3, -0.1],
        {"drive": Constraint("drive", [0.0, ROW], target)},
        phases,
        "rest",
        1.0,
        stiffness_matrix=stiffness,
    )


def python_written(rate):
    """The same target as a plain function: its offset is written before every step."""

    def target(t, t_activation, value_at_activation):
        return value_at_activation + rate * (t - t_activation), rate, 0.0

    return target


def test_a_constant_rate_on_one_coordinate_is_compiled_and_no_offset_is_written_before_a_step():
    system = ExudynSystem(driven_model(ConstantRate(RATE)), SolverSettings())
    system.activate("driven", 0.0, {"drive": 0.0})
    assert system.mbs.GetPreStepUserFunction() == 0
    written = ExudynSystem(driven_model(python_written(RATE)), SolverSettings())
    written.activate("driven", 0.0, {"drive": 0.0})
    assert written.mbs.GetPreStepUserFunction() != 0


def test_the_compiled_offset_follows_each_activation_and_its_force_balances_the_spring():
    history = integrate(driven_model(ConstantRate(RATE)), "exudyn", settings=SolverSettings(step_size=1e-4))
    x, y = history.positions.T
    for index in (1, 3):
        driven = history.phase_index == index
        start = history.phases[index].start
        first = np.flatnonzero(driven)[0]
        # g y from its value at this activation: exact to the Newton tolerance (residual 1e-10 on positions)
        expected = ROW * y[first] + RATE * (history.time[driven] - start)
        assert ROW * y[driven] == pytest.approx(expected, abs=1e-12)
        assert history.velocities[driven, 1] == pytest.approx(RATE / ROW, abs=1e-9)
        force = SPRING * (y[driven] - x[driven])
        # the multiplier is the force +lambda g on y: as for a vector constraint (tests of test_integrators.py)
        assert ROW * history.multipliers["drive"][driven] == pytest.approx(force, abs=1e-6 * np.ptp(force))
    # released, y coasts on the spring: the two drives start from different values
    assert history.positions[history.phase_index == 3][0, 1] != pytest.approx(y[history.phase_index == 1][-1])


def test_the_compiled_offset_and_the_python_written_one_give_the_same_run():
    settings = SolverSettings(step_size=1e-4)
    compiled = integrate(driven_model(ConstantRate(RATE)), "exudyn", settings=settings)
    written = integrate(driven_model(python_written(RATE)), "exudyn", settings=settings)
    np.testing.assert_array_equal(compiled.time, written.time)
    np.testing.assert_allclose(compiled.positions, written.positions, rtol=0.0, atol=1e-14)
    np.testing.assert_allclose(compiled.multipliers["drive"], written.multipliers["drive"], rtol=1e-12, atol=1e-9)
