"""The bare baselines of the benchmarks: a phase model's Exudyn items run by Exudyn's own loop, no Python per step.

:class:`BareRuns` is mixed into :class:`~exu_synchro.solvers.exudyn_adapter.system.ExudynSystem`: the same items as
the fast path, at its step, without the observer, the event location and the Python laws. ``bench/shift.py`` and
``bench/synchronizer.py`` time the fast path against these runs (issue 11's "within 1.5x of its bare model").
"""

from __future__ import annotations

import numpy as np

from .items import simulation_settings

__all__ = ["BareRuns"]


class BareRuns:
    """Runs of the system's items by Exudyn's own loop (bench baselines).

    Mixed into :class:`~exu_synchro.solvers.exudyn_adapter.system.ExudynSystem`, whose attributes and methods they
    use: ``mbs``, ``model``, ``settings``, the solver and its settings, :meth:`activate`, the initialisation and
    Exudyn's ``SolveSteps``.
    """

    def solve_phases_bare(self, phases) -> int:
        """Run ``phases`` (``(name, start, end)`` each) in turn by Exudyn's own loop at the step size (bench baseline).

        Every phase gets its items as on the fast path (its constraints, compiled forces and compiled laws, the
        guide contacts throughout) but no Python callback at all: the phase starts at the given time whatever the
        state, its constraints start where the coordinates are, moving targets not compiled keep the offset of the
        phase's start (a compiled one moves: the synchronizer's sleeve turns), no velocity jump is applied, and a
        failing step is halved by Exudyn's own adaptive step. The result is the cost of the same items over the same
        spans, not a simulation. Returns the number of steps taken.
        """
        integration = self._simulation.timeIntegration
        integration.adaptiveStep = True
        steps = 0
        for name, start, end in phases:
            count = int(round((end - start) / self.settings.step_size))
            if count < 1:
                continue
            q = self.positions()
            values = {c: float(np.dot(self.model.constraints[c].row, q)) for c in self.model.phases[name].constraints}
            self.activate(name, start, values)
            self._without_step_callbacks()
            self._initialize_at(start, end, count)
            self._solve_steps(start)
            # the step index counts from 1 in every run
            steps += self._solver.it.currentStepIndex - 1
        return steps

    def _without_step_callbacks(self):
        """No Python call before or after a step (the bare baselines): moving targets not compiled keep their offset."""
        self.mbs.SetPreStepUserFunction(0)
        self.mbs.SetPostStepUserFunction(0)

    def solve_steps_bare(self, end_time: float, read_state_each_step: bool = False) -> int:
        """Run Exudyn's own ``SolveDynamic`` over ``end_time`` at the step size (benchmark baseline).

        A step that fails (Newton, or guide contacts that do not settle) is halved by Exudyn's own adaptive
        step, as the integrator would halve it. No phase is entered: the constraints stay off, and of the compiled
        forces only those that act in every phase are on (a motor's torque line: without it the cam would not
        turn). ``read_state_each_step``: a Python step function reads Exudyn's whole state after every step and
        does nothing else, the least any observer of every step does (the benchmarks' floor of the fast path's
        observer). Returns the number of steps taken.
        """
        for connector, compiled in self._compiled:
            if set(compiled.phases) >= set(self.model.phases):
                self.mbs.SetObjectParameter(connector, "activeConnector", True)
        steps = max(1, int(round(end_time / self.settings.step_size)))
        simulation = simulation_settings(self.settings, end_time, steps, bool(self.model.contacts))
        simulation.timeIntegration.adaptiveStep = True
        self._without_step_callbacks()
        if read_state_each_step:
            read = self._data.GetSystemState
            self.mbs.SetPostStepUserFunction(lambda mbs, t: bool(read()))
        self.mbs.SolveDynamic(simulation, storeSolver=True)
        # the step index counts from 1
        return self.mbs.sys["dynamicSolver"].it.currentStepIndex - 1
