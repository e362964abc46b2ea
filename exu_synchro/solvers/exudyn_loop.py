"""The Exudyn path: generalized-alpha at a fixed step with located events.

Exudyn's implicit generalized-alpha (index 3) runs its own loop; after every
step (Exudyn's PostStep function) the events of the current phase are
evaluated; when one rises through zero the step is redone from the state it
started from (read from Exudyn's start-of-step configuration) with a shorter
step chosen by the Illinois variant of regula falsi until the crossing time is
bracketed to ``event_time_tolerance``. The phase then switches at that time
(:mod:`exu_synchro.solvers.switching`). A Newton failure is retried with
halved steps before it is reported.
"""

from __future__ import annotations

import time

import numpy as np

from ..models.phases import PhaseModel, StepState
from .contact_steps import ContactDrivenSteps
from .exudyn_adapter import ExudynSystem
from .history import IntegratorStats, RawHistory, Recorder, SimulationError
from .progress import Progress, throttled
from .settings import SolverSettings
from .switching import (
    any_crossed,
    call_entry_hook,
    count_switch,
    crossed,
    entry_multipliers,
    event_values,
    fire,
    fired_at_entry,
    project_velocities,
)

__all__ = ["integrate_exudyn", "MAX_STEP_HALVINGS", "FINITE_CHECK_STEPS"]

#: the newest recorded state is looked at for NaN and infinities every this many steps, and whenever a run of steps
#: stops (the history looks at every state: :meth:`~exu_synchro.solvers.history.Recorder.verify_finite`)
FINITE_CHECK_STEPS = 32


def integrate_exudyn(
    model: PhaseModel, settings=None, event_time_tolerance: float = 1e-7, progress: Progress | None = None
) -> RawHistory:
    """Integrate with Exudyn's generalized-alpha and located events.

    Parameters
    ----------
    model : PhaseModel
    settings : exu_synchro.solvers.settings.SolverSettings, optional
    event_time_tolerance : float
        Width [s] of the time bracket that locates an event.
    progress : callable, optional
        ``progress(t, end_time)`` [s], called at most ten times a second
        (:mod:`exu_synchro.solvers.progress`) from the steps of the main loop.
    """
    settings = settings or SolverSettings()
    tick = throttled(progress, model.end_time)
    start = time.perf_counter()
    system = ExudynSystem(model, settings)
    recorder = Recorder(model, "exudyn")
    stepper = ContactDrivenSteps(model, settings, [index for index, *_ in system.guides])
    t = 0.0
    steps = 0

    def enter(phase, t_now):
        """Activate the phase's constraints with an impulsive velocity jump; return the entry state."""
        q = system.positions()
        call_entry_hook(model, StepState(t_now, q, system.velocities(), {}, phase))
        activation = {name: float(np.dot(model.constraints[name].row, q)) for name in model.phases[phase].constraints}
        system.activate(phase, t_now, activation)
        names = system.active_constraints
        targets = system.constraint_targets(t_now)
        target_array = np.array([targets[name] for name in names], dtype=float).reshape(len(names), 3)
        before = system.velocities()
        after = project_velocities(model.mass_matrix, model.constraint_matrix(names), target_array[:, 1], before)
        if np.any(after != before):
            system.set_velocities(after)
        recorder.impulse(t_now, phase, before, after)
        recorder.begin_phase(phase, t_now)
        state = StepState(t_now, q, after, entry_multipliers(model, phase, t_now, q, after, names, target_array), phase)
        recorder.add(state, integrate_power=False)
        return state

    phase = model.initial_phase
    state = enter(phase, t)
    switches_here = 0
    while phase is not None:
        event = fired_at_entry(model, state)
        if event is not None:
            switches_here = count_switch(switches_here, phase, t)
            recorder.verify_finite()
            recorder.end_phase(t, event.name)
            phase, jump = fire(event, phase, t, state, recorder)
            if jump is not None:
                system.set_velocities(jump)
            if phase is not None:
                state = enter(phase, t)
            continue
        switches_here = 0
        events = model.phases[phase].events
        watch = _Watch(event_values(events, state), system.save(), t, state)
        stepper.begin(t, phase, model.phases[phase].contact_gaps)
        # a phase stepped at one step throughout asks nothing of the stepper
        judge = stepper if stepper.active else None

        def observe(t_state, phase=phase, events=events, watch=watch, judge=judge):
            if t_state == watch.t:
                return True  # the first call sees the start state
            if t_state > model.end_time:
                return False  # the run's last step went past the time limit: not part of the result
            accepted = _accept_step(system, watch, t_state, phase, events, recorder, judge)
            if accepted and tick is not None:
                tick(t_state)
            return accepted

        if settings.ramp_up_halvings and any(ev.action is not None for ev in events):
            _ramp_up(system, watch, stepper.current, settings.ramp_up_halvings, phase, events, recorder)
        while watch.crossing is None:
            converged = system.run(watch.t, model.end_time, observe, stepper.current)
            recorder.verify_finite()
            if watch.crossing is not None:
                break
            if watch.resize:
                # the loop stopped to redo a steady step at the contact step: go on from the state it started from
                watch.resize = False
                system.restore(watch.snapshot)
                continue
            if converged:
                raise SimulationError(
                    phase,
                    watch.t,
                    f"no end condition reached before the time limit of "
                    f"{model.end_time * 1e3:.0f} ms (force too small to synchronize, "
                    f"or a blocked mechanism?)",
                )
            if watch.snapshot is None:
                watch.snapshot = system.saved_step_start(watch.t)
            _shorter_step(system, watch, stepper.current, phase, events, recorder)
        steps += watch.steps
        t = watch.t
        values, crossing_state = watch.crossing
        h_event, state, index, extra_steps = _locate(
            system,
            watch.snapshot,
            t,
            crossing_state.t - t,
            events,
            watch.previous,
            values,
            crossing_state,
            event_time_tolerance,
            phase,
        )
        steps += extra_steps
        t += h_event
        recorder.add(state)
        recorder.verify_finite()
        recorder.end_phase(t, events[index].name)
        phase, jump = fire(events[index], phase, t, state, recorder)
        if jump is not None:
            system.set_velocities(jump)
        if phase is not None:
            state = enter(phase, t)
    return recorder.history(
        time.perf_counter() - start,
        steps,
        IntegratorStats(
            step_size=settings.step_size,
            force_calls=system.force_calls,
            contact_step_size=stepper.fine if stepper.enabled else None,
            steady_steps=stepper.steady_steps,
            redone_steps=stepper.redone_steps,
            largest_event_bracket=max(system.bracket_widths, default=0.0),
        ),
    )


MAX_STEP_HALVINGS = 12


class _Watch:
    """The integration of one phase since its last accepted state.

    ``previous`` are the event values, ``snapshot`` the solver state and
    ``state`` the model state at that time ``t``; ``crossing`` becomes the
    (values, state) of a step over which an event crossed, ``resize`` asks for
    the stretch to go on at another step size from the last accepted state (a
    steady step to redo at the contact step), ``steps`` counts the steps
    looked at. ``snapshot`` is ``None`` while the run goes on: the last
    accepted state is then read only when it is needed, from Exudyn's
    start-of-step state (a step crossed an event, was to be redone, or
    failed). A class with slots, not a dict: it is read and written once a
    step.
    """

    __slots__ = ("previous", "snapshot", "t", "state", "crossing", "resize", "steps")

    def __init__(self, previous, snapshot, t, state):
        self.previous, self.snapshot, self.t, self.state = previous, snapshot, t, state
        self.crossing, self.resize, self.steps = None, False, 0


def _trial_step(system, watch, h, phase, events, recorder) -> bool:
    """One step of length ``h`` from the last accepted state; record it or note the crossing.

    Returns ``False`` if Newton failed (the system is then in an undefined state).
    """
    start = watch.snapshot
    system.restore(start)
    if not system.step(watch.t, h):
        return False
    _accept_step(system, watch, watch.t + h, phase, events, recorder, start=start)
    if watch.snapshot is None:
        watch.snapshot = system.save()
    return True


def _accept_step(system, watch, t_state, phase, events, recorder, stepper=None, start=None) -> bool:
    """Look at the state a step reached at ``t_state``: record it, or note the event crossing.

    Returns ``True`` if the step was accepted (no event crossed and, with a
    ``stepper``, the step kept; :class:`ContactDrivenSteps`), after which it is
    the new start (``watch``'s previous values, time and state; its snapshot
    is read when needed); when the stepper switches between its steps the run
    goes on at the other one (:meth:`ExudynSystem.change_step`). A ``False``
    with ``watch.resize`` set asks for the stretch to go on at
    ``stepper.current`` from the last accepted state (a steady step redone).
    ``start`` is the snapshot the step started from if known (a single
    step), else Exudyn's start-of-step state is read.
    """
    watch.steps += 1
    state, full = system.observed_state(t_state, phase)
    # a steady step in which a contact changed is redone first: an event in it is then located at the fine step
    if stepper is None:
        switch = False
    else:
        keep, switch = stepper.judge(t_state, full[0], full[1])
        if not keep:
            watch.snapshot = start if start is not None else system.saved_step_start(watch.t)
            watch.resize = True
            return False
    values = event_values(events, state)
    if any_crossed(values, watch.previous):
        watch.snapshot = start if start is not None else system.saved_step_start(watch.t)
        watch.crossing = (values, state)
        return False
    recorder.add(state)
    if not watch.steps % FINITE_CHECK_STEPS:
        recorder.verify_finite()
    watch.previous, watch.snapshot, watch.t, watch.state = values, None, t_state, state
    if switch:
        system.change_step(t_state, stepper.current)
    return True


def _ramp_up(system, watch, step_size, halvings, phase, events, recorder):
    """Grow the step from ``step_size / 2**halvings`` to ``step_size`` on entering an impact phase.

    Impact events (those with an action) can open and close within one step
    right after the phase begins: a dog-tooth tip entering the tip plane while
    the gear still turns meets a flank within a microsecond and leaves the
    penetration window within the next few; short first steps resolve them.
    Other events are conditions that, once true, stay true over a step. A
    failed step hands over to the main loop's Newton recovery.
    """
    lengths = [step_size / 2**halvings] + [step_size / 2**k for k in range(halvings, 0, -1)]
    for h in lengths:
        if not _trial_step(system, watch, h, phase, events, recorder):
            system.restore(watch.snapshot)
            return
        if watch.crossing is not None:
            return


def _shorter_step(system, watch, step_size, phase, events, recorder):
    """After a Newton failure: retry from the last accepted state with halved steps.

    A force law that is discontinuous in the state (pure Coulomb friction at
    zero slip) makes Newton fail in the step that crosses the discontinuity;
    the shorter step either stops short of it (accepted) or shows the event
    crossing that ends the phase there (handed to the event location).
    """
    trial = step_size
    for _ in range(MAX_STEP_HALVINGS):
        trial *= 0.5
        if _trial_step(system, watch, trial, phase, events, recorder):
            return
    state = watch.state
    if not np.all(np.isfinite(system.model.applied_force(phase, state.t + trial, state.q, state.v))):
        likely = "the applied forces are not finite there: a law evaluated outside its domain"
    else:
        likely = "a force law discontinuous in the state, a locked mechanism, or a stiffness at the edge of its range"
    raise SimulationError(
        phase, watch.t, f"Newton iteration did not converge even at a step of {trial:.1e} s ({likely})"
    )


def _locate(system, snapshot, t, h, events, previous, values, right_state, tolerance, phase):
    """Illinois regula falsi on the step length for the earliest crossing event.

    ``snapshot`` is the state at ``t``, ``right_state`` the observed state at
    ``t + h`` where ``values`` crossed. Returns the located step length, the
    state after it, the index of the event that fired and the number of extra
    steps taken; the system is left at the located state.
    """
    candidates = crossed(values, previous)
    # earliest crossing by linear interpolation of each candidate
    fractions = {i: previous[i] / (previous[i] - values[i]) for i in candidates}
    index = min(fractions, key=fractions.get)
    left, right = 0.0, h
    g_left, g_right = previous[index], values[index]
    extra_steps = 0
    side = 0
    system_at_right = False  # the system has run one step beyond the observed state
    while right - left > tolerance:
        trial = left + (right - left) * g_left / (g_left - g_right)
        # keep the trial strictly inside the bracket so that it always shrinks
        trial = min(max(trial, left + 0.1 * tolerance), right - 0.1 * tolerance)
        system.restore(snapshot)
        if not system.step(t, trial):
            # the trial lands on a kink of a force law (a contact switching) where Newton has
            # no solution: keep the bracket found so far and take its right end
            system_at_right = False
            break
        extra_steps += 1
        state = StepState(t + trial, system.positions(), system.velocities(), system.multipliers(), phase)
        trial_values = event_values(events, state)
        crossed_now = crossed(trial_values, previous)
        system_at_right = bool(crossed_now)
        if crossed_now:
            if index not in crossed_now:
                index = crossed_now[0]
                g_left = previous[index]
            right, g_right, right_state = trial, trial_values[index], state
            if side == 1:
                g_left *= 0.5
            side = 1
        else:
            left, g_left = trial, trial_values[index]
            if side == -1:
                g_right *= 0.5
            side = -1
    if not system_at_right:
        system.restore(snapshot)
        if not system.step(t, right):
            raise SimulationError(phase, t + right, "Newton failed while locating an event")
        extra_steps += 1
        if right == h:
            right_state = StepState(t + h, system.positions(), system.velocities(), system.multipliers(), phase)
    system.bracket_widths.append(right - left)
    return right, right_state, index, extra_steps
