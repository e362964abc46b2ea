"""Phase switching shared by both integrators: impulsive velocity projection, entry events, entry forces.

At a switch the newly active constraints may have a non-zero relative
velocity; the velocities then jump as for a perfectly plastic impulsive
contact (momentum-consistent projection)::

    v+ = v- - M^-1 G^T (G M^-1 G^T)^-1 (G v- - y'(t))

and the kinetic energy this removes is booked as impulsive loss.
"""

from __future__ import annotations

import math

import numpy as np

from ..models.phases import PhaseModel, StepState
from .history import SimulationError

__all__ = [
    "MAX_SWITCHES_AT_ONE_TIME",
    "project_velocities",
    "fired_at_entry",
    "fire",
    "count_switch",
    "call_entry_hook",
    "event_values",
    "any_crossed",
    "crossed",
    "entry_multipliers",
    "check_finite",
]

MAX_SWITCHES_AT_ONE_TIME = 20


def project_velocities(
    mass_matrix: np.ndarray, constraint_matrix: np.ndarray, target_rates: np.ndarray, velocities: np.ndarray
) -> np.ndarray:
    """Momentum-consistent velocities after an impulsive constraint activation."""
    if constraint_matrix.shape[0] == 0:
        return velocities.copy()
    inverse_mass_gt = np.linalg.solve(mass_matrix, constraint_matrix.T)
    violation = constraint_matrix @ velocities - target_rates
    impulse = np.linalg.solve(constraint_matrix @ inverse_mass_gt, violation)
    return velocities - inverse_mass_gt @ impulse


def fired_at_entry(model: PhaseModel, state: StepState):
    """The first event of the phase that already holds when the phase is entered."""
    for event in model.phases[state.phase].events:
        if event.check_at_entry and event.function(state) >= 0.0:
            return event
    return None


def fire(event, phase: str, t: float, state: StepState, recorder):
    """Raise for a failure event; apply an impulsive action; return the next phase (``None`` ends).

    Returns ``(next_phase, velocities)``; ``velocities`` is ``None`` unless the
    event's action made them jump (the caller writes them into its state).
    """
    if event.failure:
        raise SimulationError(phase, t, event.failure)
    if event.action is None:
        return event.next_phase, None
    velocities, next_phase, record = event.action(state)
    velocities = np.asarray(velocities, dtype=float)
    recorder.impulse(t, phase, np.asarray(state.v, dtype=float), velocities)
    recorder.events.append({"time": t, "phase": phase, "event": event.name, **record})
    return next_phase, velocities


def count_switch(switches_here: int, phase: str, t: float) -> int:
    """Count a zero-duration phase; fail if phases keep switching at the same instant."""
    if switches_here + 1 > MAX_SWITCHES_AT_ONE_TIME:
        raise SimulationError(phase, t, "phases switch back and forth without advancing in time")
    return switches_here + 1


def call_entry_hook(model: PhaseModel, state: StepState):
    """Run the phase's entry hook on the state just before its constraints switch on."""
    hook = model.phases[state.phase].on_entry
    if hook is not None:
        hook(state)


def event_values(events, state: StepState) -> list:
    """Values of the event functions at ``state``."""
    return [event.function(state) for event in events]


def crossed(values: list, previous: list) -> list:
    """Indices of events that rose from negative to non-negative over a step."""
    return [i for i in range(len(values)) if values[i] >= 0.0 and previous[i] < 0.0]


def any_crossed(values: list, previous: list) -> bool:
    """Whether an event rose from negative to non-negative over a step (the per-step test of the Exudyn path)."""
    # on most steps every event is still negative: one max in C answers (a NaN value never rises, either way)
    if not values or max(values) < 0.0:
        return False
    for value, before in zip(values, previous):
        if value >= 0.0 > before:
            return True
    return False


def entry_multipliers(
    model: PhaseModel, phase: str, t: float, q: np.ndarray, v: np.ndarray, names, targets: np.ndarray
) -> dict[str, float]:
    """Constraint forces consistent with the new constraint set at a phase entry.

    Solves the index-1 system ``M a - G^T lambda = Q``, ``G a = y''`` (the
    integrator's own multipliers at that instant still belong to the old set).
    """
    if not names:
        return {}
    rows = model.constraint_matrix(names)
    force = model.applied_force(phase, t, q, v)
    inverse_mass_gt = np.linalg.solve(model.mass_matrix, rows.T)
    unconstrained = np.linalg.solve(model.mass_matrix, force)
    forces = np.linalg.solve(rows @ inverse_mass_gt, targets[:, 2] - rows @ unconstrained)
    return dict(zip(names, forces.tolist()))


def check_finite(state: StepState):
    """Raise :class:`SimulationError` if ``state`` is not finite (RADAU5, every sample; the Exudyn path looks at its
    newest sample every few dozen steps and at every sample when the history is stacked,
    :meth:`~exu_synchro.solvers.history.Recorder.verify_finite`)."""
    # q . v is NaN or infinite as soon as one entry of q or v is (or beyond 1e154, a failure too);
    # ndarray.dot takes half the time of @ on a few entries (measured: 2.6 against 5.8 us)
    total = float(state.q.dot(state.v)) + sum(state.multipliers.values())
    if not math.isfinite(total):
        raise SimulationError(
            state.phase, state.t, "the state became NaN or infinite (step too large for a stiff law?)"
        )
