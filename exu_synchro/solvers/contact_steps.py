"""A step size driven by the guide contacts: fine where a contact opens or closes, coarse where none does.

A pin in its groove backlash with no load to carry (the disengaging stroke of
a gear change, docs/barrel_cam.md section 4) rests on a flank or flies across
the backlash most of the time and strikes a flank now and then: a contact of
~10 us and a few bounces within half a millisecond, once per half period of
the fork mode. Resting and flying are smooth (the fork's vibration; a stiff
contact that keeps its state is linear), and generalized-alpha steps them
coarsely; a change of contact state needs a fine step. With a contact step
set (:class:`~exu_synchro.solvers.settings.SolverSettings`) the Exudyn path
takes it as the fine step and ``step_size`` as the steady one:

- it runs at the steady step while no contact would change its state within
  :data:`HORIZON_STEPS` steady steps at its present relative rate (an open
  contact reaching the flank it moves towards, a touching one receding out of
  its penetration: a linear prediction);
- it goes to the fine step before a predicted change, and redoes at the fine step
  a steady step in which a contact changed (what the prediction missed);
- it returns to the steady step once no change has been near for
  :data:`HOLD_STEPS` steady steps, looking at the contacts once per steady
  step meanwhile (a strike's bounces follow within a fraction of a millisecond).

Every change of contact state is therefore stepped as at a fixed fine step,
in the phases the settings name (``contact_step_phases``; every phase by
default); the others are stepped at the steady step throughout.
A phase whose Python force acts through contacts of its own (compliant dog
teeth: :attr:`~exu_synchro.models.phases.Phase.contact_gaps`) has their
penetrations and rates looked at in the same way.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ContactDrivenSteps", "HORIZON_STEPS", "HOLD_STEPS"]

#: a contact predicted to change state within this many steady steps switches to the fine step
HORIZON_STEPS = 2
#: steady steps without a near change before the step grows again
HOLD_STEPS = 2


class ContactDrivenSteps:
    """The step the next stretch of steps takes, chosen from the guide contacts.

    Parameters
    ----------
    model : PhaseModel
    settings : SolverSettings
    guide_indices : list of int
        Index of each guide contacts' guide coordinate among the integrator's
        coordinates (which begin with the model's).
    """

    def __init__(self, model, settings, guide_indices):
        self.steady = settings.step_size
        fine = settings.contact_step_size
        self.enabled = fine is not None and fine < self.steady and bool(model.contacts)
        self.fine = fine if self.enabled else self.steady
        self.current = self.fine
        phases = settings.contact_step_phases
        unknown = sorted(set(phases or ()) - set(model.phases))
        if unknown:
            raise ValueError(f"contact_step_phases: {unknown} are not phases of the model ({sorted(model.phases)})")
        self._phases = None if phases is None else frozenset(phases)
        #: whether the present phase takes the contact step
        self._active = self.enabled
        #: (contact coordinates then the guide coordinate, half backlash) per guide contacts
        self._groups = [
            (np.asarray((*contacts.coordinates, guide), dtype=int), 0.5 * contacts.backlash)
            for contacts, guide in zip(model.contacts, guide_indices)
        ]
        self._last_near = self._last_look = 0.0
        #: the contact states at the last look (``None``: not yet looked at in this phase)
        self._touching = None
        #: the phase's own contacts, ``(t, q, v) -> [(penetration, rate)]`` of the model's coordinates (``None``: none)
        self._phase_gaps = None
        self._size = model.size
        #: steps taken at the steady step, and steady steps redone at the fine one
        self.steady_steps = 0
        self.redone_steps = 0

    def begin(self, t: float, phase: str, phase_gaps=None):
        """Phase ``phase`` begins at ``t``: start fine if it takes the contact step (a switch may come with a
        strike), else steady throughout; ``phase_gaps`` are its own contacts'
        (:attr:`~exu_synchro.models.phases.Phase.contact_gaps`)."""
        self._active = self.enabled and (self._phases is None or phase in self._phases)
        self.current = self.fine if self._active else self.steady
        self._last_near = self._last_look = t
        self._touching = None
        self._phase_gaps = phase_gaps

    @property
    def active(self) -> bool:
        """Whether the present phase takes the contact step (:meth:`judge` keeps every step of the others)."""
        return self._active

    def _outlook(self, t, positions, velocities):
        """Contact states and the time until the first would change at the present rates (linear).

        Plain floats: on the ~20 contacts of a pin a loop is faster than numpy's per-call overhead (a
        vectorized look measured 1.5 times slower; one ``take`` of the contacts and their guide, 0.5 us
        faster than subtracting in numpy), and comparisons instead of ``min`` and ``abs`` calls (the same
        numbers: ``|g| - b/2 > 0`` exactly when ``|g| > b/2``).
        """
        touching, soonest = [], float("inf")
        touches = touching.append
        for coordinates, half in self._groups:
            *contact_positions, guide_position = positions.take(coordinates).tolist()
            *contact_rates, guide_rate = velocities.take(coordinates).tolist()
            for contact_position, contact_rate in zip(contact_positions, contact_rates):
                gap, rate = contact_position - guide_position, contact_rate - guide_rate
                if gap > half or gap < -half:
                    touches(True)
                    # touching: the penetration, if receding
                    if gap * rate < 0.0:
                        time_to_change = (gap - half if gap > 0.0 else -gap - half) / (rate if rate > 0.0 else -rate)
                        if time_to_change < soonest:
                            soonest = time_to_change
                else:
                    touches(False)
                    # open: the distance to the flank it moves towards
                    if rate > 0.0:
                        time_to_change = (half - gap) / rate
                    elif rate < 0.0:
                        time_to_change = (half + gap) / -rate
                    else:
                        continue
                    if time_to_change < soonest:
                        soonest = time_to_change
        if self._phase_gaps is not None:
            n = self._size
            for penetration, rate in self._phase_gaps(t, positions[:n], velocities[:n]):
                touching.append(penetration > 0.0)
                if penetration > 0.0:
                    soonest = 0.0
                elif rate > 0.0:
                    soonest = min(soonest, -penetration / rate)
        return touching, soonest

    def judge(self, t: float, positions, velocities) -> tuple[bool, bool]:
        """``(keep, switch)`` for the step that reached time ``t`` (the integrator's full coordinate arrays).

        ``keep`` is ``False`` for a steady step in which a contact opened or
        closed (to redo at the fine step); ``switch`` says the next stretch
        takes the other step.
        """
        if not self._active:
            return True, False
        if self.current == self.fine:
            # at the fine step the contacts are looked at once per steady step (looking at every step
            # costs a sixth of a step)
            if t - self._last_look < self.steady:
                return True, False
            self._last_look = t
        touching, time_to_change = self._outlook(t, positions, velocities)
        changed = touching != self._touching
        near = changed or time_to_change < HORIZON_STEPS * self.steady
        if self.current == self.steady and changed:
            self.redone_steps += 1
            self._switch(self.fine, t)
            return False, True
        self._touching = touching
        if self.current == self.steady:
            self.steady_steps += 1
            if near:
                self._switch(self.fine, t)
                return True, True
        elif near:
            self._last_near = t
        elif t - self._last_near >= HOLD_STEPS * self.steady:
            self._switch(self.steady, t)
            return True, True
        return True, False

    def _switch(self, step: float, t: float):
        self.current = step
        self._last_near = self._last_look = t
