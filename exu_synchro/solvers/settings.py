"""The settings of the Exudyn integrator (plain data: choosing them needs no Exudyn import)."""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = ["SolverSettings"]


@dataclass(frozen=True)
class SolverSettings:
    """Settings of Exudyn's implicit generalized-alpha integrator.

    Parameters
    ----------
    step_size : float
        Fixed step [s]; Exudyn's implicit solvers have no error control, so the
        choice is checked by step-halving tests.
    spectral_radius : float
        Generalized-alpha numerical damping at infinite frequency (1 = none).
    newton_relative_tolerance, newton_absolute_tolerance : float
        Newton tolerances. The absolute one must be scaled to the residual
        size of the model (measured on Exudyn 1.13: the default 1e-10 stalls at
        round-off on stiff FE parts and the solver then silently shrinks the step).
    modified_newton : bool
        Reuse the Jacobian between steps (refreshed at every switch).
    contact_switch_tolerance : float
        Guide contacts: a contact that opens or closes in a step makes Exudyn
        solve the step again with the new contact state, unless the spring
        force it changes is below this [N] (Exudyn's default 1 N; the state is
        then corrected for the next step). A step whose contact states do not
        settle within ``maxIterations`` fails, and the integrator halves it.
    ramp_up_halvings : int
        On entering a phase that watches impacts the step grows from
        ``step_size / 2**n`` to ``step_size`` (n + 1 extra steps), so that a
        strike right after the entry is resolved; 0 starts at the full step.
    contact_step_size : float or None
        Models with guide contacts: the step [s] at every change of contact
        state (a contact opening or closing), smaller than ``step_size``, which
        steps the stretches in which none changes
        (:mod:`exu_synchro.solvers.contact_steps`); ``None``: ``step_size``
        throughout.
    contact_step_phases : tuple of str or None
        The phases in which the contact step is taken; the others are stepped
        at ``step_size`` throughout. ``None``: every phase. (A pin handed over
        still rattling resolves its rattle in the first phase only:
        :mod:`exu_synchro.gear_change.runner`.)
    """

    step_size: float = 1e-4
    spectral_radius: float = 0.9
    newton_relative_tolerance: float = 1e-10
    newton_absolute_tolerance: float = 1e-10
    modified_newton: bool = True
    contact_switch_tolerance: float = 1.0
    ramp_up_halvings: int = 6
    contact_step_size: float | None = None
    contact_step_phases: tuple[str, ...] | None = None

    def halved(self, times: int) -> SolverSettings:
        """These settings with every step size halved ``times`` times."""
        factor = 2.0**-times
        contact = None if self.contact_step_size is None else self.contact_step_size * factor
        return replace(self, step_size=self.step_size * factor, contact_step_size=contact)
