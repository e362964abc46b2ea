"""A step redone from a saved state is the step first taken.

The Exudyn path redoes steps from saved states: every trial of an event
location, the short steps of a ramp-up, a steady step redone at the contact
step. Generalized-alpha (spectral radius 0.9) carries algorithmic
accelerations besides the state's own; a redone step that restarted them from
accelerations consistent with the state would land elsewhere than the step it
replaces (measured on this oscillator: 7e-7 of the velocity amplitude, and
1e-9 to 3e-6 relative on the shifts' event times). The oscillator is linear,
so Newton solves each step in one iteration, and the two land on the same
state to round-off: measured 0 and 1.4e-17 of the amplitude; the tests allow
1e-12, a hundred-thousandth of the difference with consistent accelerations.
"""

import math

import numpy as np

from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers.exudyn_adapter import ExudynSystem
from exu_synchro.solvers.settings import SolverSettings

MASS, STIFFNESS, DAMPING, STEP = 1.0, 4.0e4, 2.0, 1e-4
SPEED = 1.0  # initial velocity [m/s]: amplitude SPEED / omega
STEPS_BEFORE = 37  # steps run before the state is saved (a few tenths of the period of 31 ms)
ROUND_OFF = 1e-12
#: the amplitudes of position and velocity
SCALE = np.array([SPEED / math.sqrt(STIFFNESS / MASS), SPEED])


def oscillator_model():
    phases = {"free": Phase("free", (), None, (Event("done", lambda s: s.t - 1.0, None),))}
    return PhaseModel(
        ["x"],
        np.array([[MASS]]),
        [0.0],
        [SPEED],
        {},
        phases,
        "free",
        1.0,
        stiffness_matrix=np.array([[STIFFNESS]]),
        damping_matrix=np.array([[DAMPING]]),
    )


def _state(system):
    return np.concatenate([system.positions(), system.velocities()])


def _run_steps(system, t, count):
    """``count`` steps of Exudyn's own loop from ``t``; the system stays at the last one."""
    seen = []

    def observer(t_state):
        seen.append(t_state)
        return len(seen) <= count  # the first call sees the start state

    system.run(t, 1.0, observer)
    return t + count * STEP


def _system():
    system = ExudynSystem(oscillator_model(), SolverSettings(step_size=STEP))
    system.activate("free", 0.0, {})
    return system


def _uninterrupted(count):
    system = _system()
    _run_steps(system, 0.0, count)
    return _state(system)


def test_a_step_redone_from_a_saved_state_is_the_step_the_run_would_take():
    system = _system()
    t = _run_steps(system, 0.0, STEPS_BEFORE)
    saved = system.save()
    assert system.step(t, STEP)
    system.restore(saved)
    assert system.step(t, STEP)
    assert np.all(np.abs(_state(system) - _uninterrupted(STEPS_BEFORE + 1)) <= ROUND_OFF * SCALE)


def test_a_run_interrupted_and_redone_from_its_step_start_is_the_run_uninterrupted():
    """The observer's snapshot of the start of the step it looks at (an event location starts there) leads back to
    the state the run reached, and a run that goes on where another stopped continues its recursion."""
    system = _system()
    t = _run_steps(system, 0.0, STEPS_BEFORE)
    step_start = system.saved_step_start(t - STEP)
    reached = _state(system)
    system.restore(step_start)
    assert system.step(t - STEP, STEP)
    assert np.all(np.abs(_state(system) - reached) <= ROUND_OFF * SCALE)
    _run_steps(system, t, STEPS_BEFORE)
    assert np.all(np.abs(_state(system) - _uninterrupted(2 * STEPS_BEFORE)) <= ROUND_OFF * SCALE)
