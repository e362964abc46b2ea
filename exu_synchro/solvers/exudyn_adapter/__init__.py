"""The only package that builds Exudyn items (Exudyn's camelCase stays here).

:class:`ExudynSystem` realises a :class:`~exu_synchro.models.phases.PhaseModel` as

- ``NodeGenericODE2`` nodes holding the generalized coordinates in contiguous blocks (every guide-contact
  coordinate begins a block, no constraint row spans two) and one ``ObjectGenericODE2`` on them with the constant
  mass, stiffness and damping matrices (sparse triplets for a body of 16 coordinates or more whose matrices are at
  most a quarter non-zero, a pin on a fork: Exudyn multiplies dense ones entry by entry); its
  ``forceUserFunction`` is, per phase, none, the phase's
  :class:`~exu_synchro.models.compiled_laws.PhaseLaws` compiled to an Exudyn symbolic expression (models of up to
  six coordinates: longer symbolic vectors abort Exudyn) or a Python callback of the phase's ``force``; a longer
  model whose PhaseLaws act on six coordinates or fewer gets them compiled on a massless copy of those coordinates
  (a ``NodeGenericODE2`` tied to them by ``CoordinateConstraint`` objects),
- one ``CoordinateVectorConstraint`` per constraint of the catalogue, switched with ``activeConnector`` and driven
  through its ``offset``; a constraint on one coordinate whose target is a
  :class:`~exu_synchro.models.phases.ConstantRate` (the synchronizer's sleeve speed) is a ``CoordinateConstraint``
  whose offset is compiled, its activation time and value symbolic variables set at each activation,
- per :class:`~exu_synchro.models.guide_contacts.GuideContacts`: a guide coordinate (its own node) held on the guide
  motion by a ``CoordinateConstraint`` whose offset is the motion compiled to a symbolic expression (a guide moved by a
  driver coordinate: on a massless link node, tied to the driver by ``s = h(x)``, a nonlinear
  ``ObjectConnectorCoordinateVector`` whose law and Jacobian are small Python functions), and one
  ``CoordinateSpringDamperExt`` with limit stops at ``-/+ backlash/2`` per contact (its data node holds the contact
  state, which Exudyn updates after each Newton solve and iterates on when it changed), or, for a nonlinear law
  (the Hertz line contact), one ``CoordinateSpringDamper`` per contact whose spring force is the law compiled,
- per :class:`~exu_synchro.models.phases.CompiledForce`: a massless copy of its coordinates (a ``NodePoint`` tied
  to them by ``CoordinateConstraint`` objects) and a ``CartesianSpringDamper`` on the copy whose spring force is the
  compiled law, active in the force's phases (a law on the 40-coordinate body could not be compiled),
- per :class:`~exu_synchro.models.phases.TimeLoad`: a ``LoadCoordinate`` on its body coordinate whose load function
  is the law of time compiled, times the load's value (1 in the load's phases, 0 elsewhere).

Compiled items call no Python per step (the driven guide's constraint functions excepted). Exudyn's notes printed
on import are kept out of the user's output (a setting that changes a run is passed on as a warning), and no window
is ever opened. Exudyn's ``SolveDynamic`` cannot stop at an event, so the adapter exposes single steps of its
generalized-alpha solver
(``MainSolverImplicitSecondOrder``) plus save/restore of the full state; the event location lives in
:mod:`exu_synchro.solvers.exudyn_loop`.

Measured pitfalls of Exudyn 1.13 (docs/gearshift.md, docs/synchronizer.md): the time handed to the solver for a step
is its end time, so rheonomic offsets that are not compiled are set for ``t + h`` before the step; the Jacobian is
refreshed at every constraint switch (``solverSignalJacobianUpdate``), else modified Newton converges to a wrong
solution. Exudyn's consistent initial accelerations leave out the prescribed accelerations of rheonomic constraints
and guides: they are written in (tests/exu_synchro/solvers/test_switch_restarts.py). Without a
``jacobianUserFunction`` Exudyn differentiates an ``ObjectGenericODE2`` numerically, one column per coordinate, even
when it has only constant matrices: the body always gets one (a constant zero block where no law acts on it, Exudyn
adding K and D). A connector on a coordinate marker is differentiated over all the coordinates of the marker's node
(17 limit stops on the 44-coordinate node: about 130 us a Newton refresh), hence the blocks.

The package has three modules: :mod:`.items` imports Exudyn and assembles a model's items
(:class:`~.items.ItemBuilder`: guides, compiled forces, compiled phase laws; the solver settings),
:mod:`.system` is :class:`ExudynSystem`: its state, the constraint switching and the stepping, and
:mod:`.bare_runs` holds the benchmarks' bare baselines (:class:`~.bare_runs.BareRuns`: the same items
run by Exudyn's own loop, no Python per step).
"""

from .system import ExudynSystem, SolverSettings

__all__ = ["ExudynSystem", "SolverSettings"]
