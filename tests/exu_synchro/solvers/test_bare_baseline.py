"""The benchmarks' bare Exudyn baselines: the model's items, Exudyn's own loop, no Python callback.

A mass ``x`` starts at ``v0`` beside a resting mass ``y``. Phase "push" has a
Python force, which the bare run leaves out, so ``x`` coasts: ``x = v0 t``.
Phase "tied" switches on the tie ``x - y = const``, which the bare run starts
where the coordinates are: the pair then shares the momentum and moves at
``v0 m_x / (m_x + m_y)`` (index-3 generalized-alpha holds the tie on positions
from the first step, so the velocity jump is spread over that step).
"""

import numpy as np
import pytest

from exu_synchro.models.phases import Constraint, Event, Phase, PhaseModel
from exu_synchro.solvers.exudyn_adapter import ExudynSystem
from exu_synchro.solvers.settings import SolverSettings

MASS_X, MASS_Y, SPEED = 2.0, 1.0, 0.5
TIE_TIME, END_TIME, STEP = 0.05, 0.1, 1e-4


def coast_and_tie_model():
    def push(t, q, v):
        return np.array([10.0, 0.0])

    phases = {
        "push": Phase("push", (), push, (Event("tie", lambda s: s.t - TIE_TIME, "tied"),)),
        "tied": Phase("tied", ("tie",), None, (Event("done", lambda s: s.t - END_TIME, None),)),
    }
    return PhaseModel(
        ["x", "y"],
        np.diag([MASS_X, MASS_Y]),
        [0.0, 0.0],
        [SPEED, 0.0],
        {"tie": Constraint("tie", [1.0, -1.0])},
        phases,
        "push",
        END_TIME,
    )


def test_the_phase_by_phase_bare_run_switches_the_items_and_calls_no_python():
    system = ExudynSystem(coast_and_tie_model(), SolverSettings(step_size=STEP), with_user_function=False)
    steps = system.solve_phases_bare([("push", 0.0, TIE_TIME), ("tied", TIE_TIME, END_TIME)])
    assert steps == round(END_TIME / STEP)
    assert system.force_calls == 0
    # nor a function called before or after each step (the fast path's observer is a PostStep function)
    assert system.mbs.GetPreStepUserFunction() == 0 and system.mbs.GetPostStepUserFunction() == 0
    x, y = system.positions()
    # coasting x reaches v0 * TIE_TIME, then the tie keeps the gap that x had there
    assert x - y == pytest.approx(SPEED * TIE_TIME, rel=1e-9)
    shared_speed = SPEED * MASS_X / (MASS_X + MASS_Y)
    assert system.velocities() == pytest.approx([shared_speed, shared_speed], rel=1e-6)


@pytest.mark.parametrize("reads", [False, True])
def test_the_bare_run_coasts_and_its_state_reads_change_nothing(reads):
    """``solve_steps_bare`` enters no phase: ``x`` coasts at ``v0`` over the whole span. With a step
    function that reads the state (the benchmarks' floor of an observer) the run is the same, to the bit."""
    system = ExudynSystem(coast_and_tie_model(), SolverSettings(step_size=STEP), with_user_function=False)
    steps = system.solve_steps_bare(END_TIME, read_state_each_step=reads)
    assert steps == round(END_TIME / STEP)
    assert (system.mbs.GetPostStepUserFunction() != 0) == reads
    x, y = system.positions()
    assert (x, y) == (pytest.approx(SPEED * END_TIME, rel=1e-9), 0.0)
    unread = ExudynSystem(coast_and_tie_model(), SolverSettings(step_size=STEP), with_user_function=False)
    unread.solve_steps_bare(END_TIME)
    assert np.array_equal(system.positions(), unread.positions())
    assert np.array_equal(system.velocities(), unread.velocities())
