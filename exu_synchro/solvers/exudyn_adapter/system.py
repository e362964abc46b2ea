"""The Exudyn system of a phase model: state, constraint switching, single steps and runs with an observer.

See the package docstring (:mod:`exu_synchro.solvers.exudyn_adapter`) for the realisation and the measured
pitfalls it works around.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from ...models.compiled_laws import PhaseLaws
from ...models.phases import StepState, hold
from ..history import SimulationError
from ..settings import SolverSettings
from ..switching import project_velocities
from .bare_runs import BareRuns
from .items import (
    COMPILED_BODY_SIZE,
    ItemBuilder,
    body_blocks,
    exu,
    is_sparse,
    items,
    law_coordinates,
    simulation_settings,
    triplets,
)

__all__ = ["ExudynSystem", "SolverSettings"]


class _Snapshot(NamedTuple):
    """A saved solver state: Exudyn's system state, the accelerations, the time, how the next step starts (a "restart"
    or a "reinit", :meth:`ExudynSystem._initialize_at`), generalized-alpha's algorithmic accelerations."""

    state: list
    accelerations: np.ndarray
    time: float
    mode: str
    algorithmic: np.ndarray


class ExudynSystem(ItemBuilder, BareRuns):
    """Exudyn realisation of a phase model with single-step control.

    Parameters
    ----------
    model : PhaseModel
    settings : SolverSettings
    with_user_function : bool
        ``False``: no Python callback, neither a force nor a Jacobian (the bare baseline of the benchmarks);
        compiled items stay, and Exudyn differentiates them itself.
    """

    def __init__(self, model, settings: SolverSettings, with_user_function: bool = True):
        self.model = model
        self.settings = settings
        self.phase: str | None = None
        self._active: dict[str, tuple] = {}
        self._active_ae: list[tuple[str, int]] = []
        self._offsets_written: dict[str, float | None] = {}
        n = self._size = model.size
        self._container = exu.SystemContainer()
        mbs = self._container.AddSystem()
        self.mbs = mbs
        blocks = body_blocks(model)
        #: the body's nodes, one per block of coordinates, added first: their coordinates are Exudyn's first n
        self._body_nodes = [
            mbs.AddNode(
                items.NodeGenericODE2(
                    numberOfODE2Coordinates=stop - start,
                    referenceCoordinates=[0.0] * (stop - start),
                    initialCoordinates=list(model.initial_positions[start:stop]),
                    initialCoordinates_t=list(model.initial_velocities[start:stop]),
                )
            )
            for start, stop in blocks
        ]
        #: (body node, coordinate in it) of every body coordinate
        self._coordinate_nodes = [
            (node, index - start)
            for node, (start, stop) in zip(self._body_nodes, blocks)
            for index in range(start, stop)
        ]
        ground = mbs.AddNode(items.NodePointGround())
        ground_marker = mbs.AddMarker(items.MarkerNodeCoordinates(nodeNumber=ground))
        matrices = (model.mass_matrix, model.stiffness_matrix, model.damping_matrix)
        #: the body's matrices are sparse triplets (its Jacobian callbacks then return triplets too)
        self._sparse_body = is_sparse(matrices)
        body_matrix = triplets if self._sparse_body else np.asarray
        self._body = mbs.AddObject(
            items.ObjectGenericODE2(
                nodeNumbers=self._body_nodes,
                massMatrix=body_matrix(model.mass_matrix),
                stiffnessMatrix=body_matrix(model.stiffness_matrix),
                dampingMatrix=body_matrix(model.damping_matrix),
            )
        )
        self._with_user_function = with_user_function
        #: the (force, Jacobian) callbacks attached to each object that carries them (None = none)
        self._callbacks = {}
        #: what the body's Jacobian callback returns when no law of the phase acts on it (K and D are Exudyn's)
        self._no_force_jacobian = body_matrix(np.zeros((n, n)))
        self._phase_force = None
        self.guides = []  # (node, coordinate, motion, timed) until Assemble assigns the indices
        # the compiled expressions must live as long as the items that evaluate them
        self._symbolic_functions = []
        self._guide_functions = []
        ground_coordinate = mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
        #: name -> (activation time, activation value) symbolic variables of the constraints with a compiled offset
        self._compiled_offsets = {}
        block_markers = [mbs.AddMarker(items.MarkerNodeCoordinates(nodeNumber=node)) for node in self._body_nodes]
        self._constraint_objects = {
            name: self._add_constraint(name, constraint, blocks, block_markers, ground_coordinate, ground_marker)
            for name, constraint in model.constraints.items()
        }
        #: (link node, driver) per guide moved by a coordinate, until Assemble assigns the copy's index
        self._driven_links = []
        for contacts in model.contacts:
            self._add_guide(contacts, ground_coordinate, ground_marker)
        #: (body coordinates, node) of every massless copy of coordinates; the copy's ODE2 indices once assembled
        self._copies = []
        #: (CartesianSpringDamper object, its force) per CompiledForce
        self._compiled = [
            self._add_compiled_force(compiled, ground, ground_coordinate) for compiled in model.compiled_forces
        ]
        #: (load item, its TimeLoad) per time load
        self._time_loads = [(self._add_time_load(load), load) for load in model.time_loads]
        with_phase_laws = [name for name, phase in model.phases.items() if isinstance(phase.force, PhaseLaws)]
        #: the object whose force function carries the compiled phase laws: the body, or (a longer model) a massless
        #: copy of the coordinates the laws act on (their indices ``_law_coordinates``, matrix block ``_law_block``)
        self._force_object, self._law_coordinates, self._law_block = self._body, None, None
        laws_on = law_coordinates(model, with_phase_laws)
        if n > COMPILED_BODY_SIZE and with_phase_laws and len(laws_on) <= COMPILED_BODY_SIZE:
            self._force_object, self._law_coordinates = self._add_law_copy(laws_on), laws_on
            self._law_block = np.ix_(laws_on, laws_on)
        #: phase -> its PhaseLaws compiled into the force object's force function (laws on up to six coordinates)
        self._compiled_phase_forces = {}
        if n <= COMPILED_BODY_SIZE or self._law_coordinates is not None:
            self._compiled_phase_forces = {
                name: self._compile_phase_laws(model.phases[name].force, self._law_coordinates)
                for name in with_phase_laws
            }
        mbs.Assemble()
        #: Exudyn's system data, read once a step (an attribute of the MainSystem costs a lookup each time)
        self._data = mbs.systemData
        self._ae_index = {name: mbs.systemData.GetObjectLTGAE(obj)[0] for name, obj in self._constraint_objects.items()}
        #: (ODE2 index of the guide coordinate, guide motion, whether time moves it) per realised GuideContacts
        self.guides = [
            (mbs.systemData.GetNodeLTGODE2(guide)[coordinate], motion, timed)
            for guide, coordinate, motion, timed in self.guides
        ]
        #: (ODE2 index of the driver's copy, of the guide coordinate, the driver, the guide motion) per driven guide
        self._driven = [
            (*mbs.systemData.GetNodeLTGODE2(link)[:2], driver, motion) for link, driver, motion in self._driven_links
        ]
        self._copies = [
            (list(coordinates), list(mbs.systemData.GetNodeLTGODE2(node)[: len(coordinates)]))
            for coordinates, node in self._copies
        ]
        simulation = simulation_settings(settings, end_time=0.0, steps=1, guide_contacts=bool(model.contacts))
        self._simulation = simulation
        self._solver = exu.MainSolverImplicitSecondOrder()
        self.force_calls = 0
        #: width [s] of every event bracket (the located time's uncertainty)
        self.bracket_widths = []
        self._mode = "restart"
        #: the snapshot just restored, until the next initialisation (:meth:`_initialize_at`)
        self._restored = None
        #: (constraint object, target, activation time, activation value) of the active moving targets not compiled
        self._moving = []
        self._observer = None
        # the observer looks at each step's state after the step (PostStep: Exudyn's start-of-step state is then
        # still the previous step's, and a stop there leaves the system at the observed state); moving constraint
        # targets not compiled are written before each step, with the step's end time (PreStep, set while one is active)
        mbs.SetPostStepUserFunction(self._post_step)
        self._solver.InitializeSolver(mbs, simulation)

    # ----------------------------------------------------------------- forces
    def _force_callback(self, mbs, t, item_number, q, q_t):
        self.force_calls += 1
        # Exudyn converts a returned list faster than an array (measured: 2-4 of a call's 6-10 us)
        n = self.model.size
        force = self._phase_force(t, np.fromiter(q, float, n), np.fromiter(q_t, float, n))
        return force.tolist() if isinstance(force, np.ndarray) else force

    def _jacobian_callback(self, mbs, t, item_number, q, q_t, factor_q, factor_v):
        # the derivative of the left-hand side (-Q) scaled by the two factors; Exudyn adds K and D itself
        current = self.model.phases[self.phase]
        n, jacobian = self.model.size, current.newton_jacobian or current.jacobian
        coordinates = self._law_coordinates
        if coordinates is None or self.phase not in self._compiled_phase_forces:
            # the body's own Jacobian, in the body's format
            d_q, d_v = jacobian(t, np.fromiter(q, float, n), np.fromiter(q_t, float, n))
            body_jacobian = -(factor_q * d_q + factor_v * d_v)
            return triplets(body_jacobian) if self._sparse_body else body_jacobian
        # the law copy's block of the model's Jacobian, at the copy's coordinates in the present iterate
        data = self.mbs.systemData
        positions, velocities = data.GetODE2Coordinates()[:n], data.GetODE2Coordinates_t()[:n]
        positions[coordinates], velocities[coordinates] = list(q), list(q_t)
        d_q, d_v = jacobian(t, positions, velocities)
        return -(factor_q * d_q[self._law_block] + factor_v * d_v[self._law_block])

    def _constant_jacobian(self, mbs, t, item_number, q, q_t, factor_q, factor_v):
        # without a callback Exudyn differentiates the whole body numerically, one column per coordinate (measured
        # at 44 coordinates: 150-200 us a refresh against 22 us with this callback); its own K and D come on top
        return self._no_force_jacobian

    def _attach_callbacks(self, phase: str):
        """Attach the Python force (and Jacobian) callback only while ``phase`` has applied forces.

        The body always gets a Jacobian callback on the fast path: the phase's, or :meth:`_constant_jacobian`
        where no law of the phase acts on it, so that Exudyn never differentiates it numerically.
        """
        current = self.model.phases[phase]
        # None = no callback (Exudyn's 0); compared by identity: a compiled function does not compare with ==
        wanted = (None, None)
        jacobian = self._jacobian_callback if current.jacobian is not None and self._with_user_function else None
        if phase in self._compiled_phase_forces:
            # the model's Jacobian, called only when Newton refreshes it: Exudyn's own differences of the compiled
            # force are not mirror-symmetric (tests/exu_synchro/models/test_mirror_symmetry.py)
            wanted = (self._compiled_phase_forces[phase], jacobian)
        elif self._with_user_function and current.force is not None:
            wanted = (self._force_callback, jacobian)
        self._phase_force = current.force
        # a Python force always acts on the body, compiled laws on the force object (the body or the law copy)
        carrier = self._force_object if phase in self._compiled_phase_forces else self._body
        constant = self._constant_jacobian if self._with_user_function else None
        for item in (self._body,) if self._force_object is self._body else (self._body, self._force_object):
            force, jacobian = wanted if item is carrier else (None, None)
            if item is self._body and force is None:
                jacobian = constant
            attached = self._callbacks.get(item, (None, None))
            if attached[0] is not force or attached[1] is not jacobian:
                self.mbs.SetObjectParameter(item, "forceUserFunction", 0 if force is None else force)
                self.mbs.SetObjectParameter(item, "jacobianUserFunction", 0 if jacobian is None else jacobian)
                self._callbacks[item] = (force, jacobian)

    # ------------------------------------------------------------ constraints
    def activate(self, phase: str, t: float, activation_values: dict[str, float]):
        """Switch to ``phase``: new constraints start at the given values; staying ones keep theirs (motions go on)."""
        wanted = self.model.phases[phase].constraints
        for name, obj in self._constraint_objects.items():
            is_wanted = name in wanted
            if is_wanted and name not in self._active:
                self._active[name] = (t, activation_values[name])
                # a compiled offset reads its activation from its symbolic variables: written once, here
                for variable, value in zip(self._compiled_offsets.get(name, ()), self._active[name]):
                    variable.SetValue(value)
            elif not is_wanted:
                self._active.pop(name, None)
                self._offsets_written.pop(name, None)
            self.mbs.SetObjectParameter(obj, "activeConnector", is_wanted)
        self.phase = phase
        #: (name, index among Exudyn's algebraic coordinates) of the active constraints, to read their multipliers
        self._active_ae = [(name, self._ae_index[name]) for name in self._active]
        self._attach_callbacks(phase)
        for connector, compiled in self._compiled:
            self.mbs.SetObjectParameter(connector, "activeConnector", phase in compiled.phases)
        for item, load in self._time_loads:
            self.mbs.SetLoadParameter(item, "load", 1.0 if phase in load.phases else 0.0)
        # only a moving target that is not compiled needs its offset written before every step
        constraints = self.model.constraints
        self._moving = [
            (self._constraint_objects[name], constraints[name].target, *start)
            for name, start in self._active.items()
            if constraints[name].target is not hold and name not in self._compiled_offsets
        ]
        self.mbs.SetPreStepUserFunction(self._pre_step if self._moving else 0)
        self.set_offsets(t)
        self.restart()

    @property
    def active_constraints(self) -> Sequence[str]:
        return tuple(self._active)

    def constraint_targets(self, t: float) -> dict[str, tuple]:
        """(value, rate, acceleration) of every active constraint at time ``t``."""
        return {name: self.model.constraints[name].target(t, t0, y0) for name, (t0, y0) in self._active.items()}

    def set_offsets(self, t: float):
        # Exudyn's equation is row.q + offset = 0: offset = -target; a held one keeps its activation offset
        for name, (t0, y0) in self._active.items():
            target = self.model.constraints[name].target
            if name in self._compiled_offsets:
                continue  # Exudyn evaluates it (its activation written by :meth:`activate`)
            if target is hold and self._offsets_written.get(name) == y0:
                continue
            value = target(t, t0, y0)[0]
            self.mbs.SetObjectParameter(self._constraint_objects[name], "offset", [-value])
            self._offsets_written[name] = y0 if target is hold else None

    # ------------------------------------------------------------------ state
    def positions(self) -> np.ndarray:
        return self.mbs.systemData.GetODE2Coordinates()[: self.model.size]

    def velocities(self) -> np.ndarray:
        return self.mbs.systemData.GetODE2Coordinates_t()[: self.model.size]

    def multipliers(self) -> dict[str, float]:
        """Constraint forces of the active constraints (force ``+lambda*row`` on q)."""
        return self._multipliers(self.mbs.systemData.GetAECoordinates())

    def _multipliers(self, algebraic) -> dict[str, float]:
        # with row.q + offset = 0 the multiplier is the reaction along +row (tests/.../test_integrators.py)
        if not self._active_ae:
            return {}
        values = algebraic.tolist()
        return {name: values[index] for name, index in self._active_ae}

    def generalized_forces(self) -> np.ndarray:
        """``Q - K q - D q'`` as Exudyn computes it now, for the model's coordinates (the phase's force function, the
        guide contacts and the compiled forces and laws, read from their copies): to compare with ``applied_force``."""
        self._solver.ComputeODE2RHS(self.mbs)
        residual = np.array(self._solver.GetSystemResidual())
        forces = residual[: self.model.size]
        for coordinates, indices in self._copies:
            forces[coordinates] += residual[indices]
        return forces

    def guide_positions(self, t: float) -> list:
        """Positions of the guide coordinates at ``t`` from their compiled expressions."""
        return [function.Evaluate(self.mbs, t, 0, 0.0) for function in self._guide_functions]

    def save(self) -> _Snapshot:
        """Snapshot of the complete state (coordinates, velocities, accelerations, multipliers, contact states)."""
        data, restored = self.mbs.systemData, self._restored
        # a restored state not yet stepped from: the solver's recursion still holds the state before the restore
        algorithmic = self._solver.GetAAlgorithmic() if restored is None else restored.algorithmic
        # Exudyn's getters return fresh arrays: nothing to copy
        return _Snapshot(data.GetSystemState(), data.GetODE2Coordinates_tt(), data.GetTime(), self._mode, algorithmic)

    def observed_state(self, t: float, phase: str) -> tuple[StepState, list]:
        """The model state reached at ``t`` and Exudyn's whole state (one read: the observer's, once a step)."""
        n = self._size
        state = self._data.GetSystemState()
        return StepState(t, state[0][:n], state[1][:n], self._multipliers(state[3]), phase), state

    def saved_step_start(self, t: float) -> _Snapshot:
        """Snapshot of the state the present step started from, at time ``t``.

        Inside the observer that is the state of the step before the observed
        one; after a Newton failure, that of the step before the failed one.
        """
        data, start = self._data, exu.ConfigurationType.StartOfStep
        algorithmic = self._solver.GetStartOfStepStateAAlgorithmic()
        return _Snapshot(data.GetSystemState(start), data.GetODE2Coordinates_tt(start), t, self._mode, algorithmic)

    def restore(self, snapshot: _Snapshot):
        data = self.mbs.systemData
        for configuration in (exu.ConfigurationType.Current, exu.ConfigurationType.Initial):
            data.SetSystemState(snapshot.state, configuration)
        data.SetODE2Coordinates_tt(snapshot.accelerations)
        data.SetTime(snapshot.time)
        # the solver's internal step data no longer match: re-initialise at the next step
        self._mode = snapshot.mode
        self._restored = snapshot

    def set_velocities(self, velocities: np.ndarray):
        """Overwrite the velocities (impulsive jump at a switch); accelerations restart from 0."""
        data = self.mbs.systemData
        full = data.GetODE2Coordinates_t()
        full[: self.model.size] = velocities
        self._move_copies(full)
        self._move_driven(full)
        for configuration in (exu.ConfigurationType.Current, exu.ConfigurationType.Initial):
            data.SetODE2Coordinates_t(full, configuration)
        self.restart()

    def restart(self):
        """Forget the acceleration history (after a switch: forces and constraints change, the recursion would not)."""
        self._mode = "restart"
        self.mbs.solverSignalJacobianUpdate = True

    # ------------------------------------------------------------------- step
    def _initialize_at(self, t: float, end_time: float, steps: int):
        """Re-initialise the solver at ``t`` for ``steps`` steps up to ``end_time``.

        After a restore, or to go on where the last run stopped, the generalized-alpha recursion goes on from the
        state's own accelerations and algorithmic accelerations (the snapshot's, or the solver's): the step size may
        change, the recursion does not depend on it. After a switch ("restart") it starts from accelerations
        consistent with the state, with what Exudyn's leave out written in (:meth:`_write_prescribed_accelerations`).
        """
        data = self.mbs.systemData
        integration = self._simulation.timeIntegration
        integration.startTime = t
        integration.endTime = end_time
        integration.numberOfSteps = steps
        self.set_offsets(t)
        restored, self._restored = self._restored, None
        if self._mode == "reinit":
            accelerations = data.GetODE2Coordinates_tt()
            # a step redone from a saved state is then the step first taken (to Newton's tolerance), and nothing is
            # solved for (consistent accelerations cost 70-200 us on a shift)
            algorithmic = restored.algorithmic if restored is not None else self._solver.GetAAlgorithmic()
            self._initialize_from(algorithmic)
            data.SetODE2Coordinates_tt(accelerations)
            return
        # a switch: the recursion restarts from accelerations consistent with the new forces and constraints
        integration.generalizedAlpha.computeInitialAccelerations = True
        self._solver.InitializeSolverInitialConditions(self.mbs, self._simulation)
        consistent = data.GetODE2Coordinates_tt()
        if self._write_prescribed_accelerations(t, consistent):
            self._initialize_from(consistent)
            data.SetODE2Coordinates_tt(consistent)
        self._mode = "reinit"

    def _initialize_from(self, accelerations: np.ndarray):
        """Initialise the solver with the generalized-alpha recursion starting from ``accelerations``.

        Without computing accelerations Exudyn starts the recursion from those of the initial configuration.
        """
        self._simulation.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
        self.mbs.systemData.SetODE2Coordinates_tt(accelerations, exu.ConfigurationType.Initial)
        self._solver.InitializeSolverInitialConditions(self.mbs, self._simulation)

    def _write_prescribed_accelerations(self, t: float, accelerations: np.ndarray) -> bool:
        """Write into ``accelerations`` what Exudyn's consistent ones leave out; whether there was any.

        The guides get their motion's acceleration; with accelerating constraint targets ``y''`` the model's part
        is moved along ``M^-1 G^T`` onto ``G a = y''`` (:func:`project_velocities`), so that ``M a = Q + G^T
        lambda`` holds with the entry multipliers, and the copies of compiled forces follow their coordinates.
        """
        for index, motion, timed in self.guides:
            if timed:
                accelerations[index] = motion(t)[2]
        self._move_driven(accelerations, second_derivative=True)
        targets = self.constraint_targets(t) if self._moving else {}
        prescribed = np.array([target[2] for target in targets.values()], dtype=float)
        if not np.any(prescribed):
            return bool(self.guides)
        n, rows = self.model.size, self.model.constraint_matrix(tuple(targets))
        accelerations[:n] = project_velocities(self.model.mass_matrix, rows, prescribed, accelerations[:n])
        self._move_copies(accelerations)
        return True

    def _move_copies(self, full: np.ndarray):
        """The copies of coordinates move with them: copy theirs in ``full`` (all ODE2 entries)."""
        for coordinates, indices in self._copies:
            full[indices] = full[coordinates]

    def _move_driven(self, full: np.ndarray, second_derivative: bool = False):
        """A driven guide and its driver's copy follow the driver: write their rates (or accelerations) in ``full``.

        ``s' = h'(x) x'``; ``s'' = h''(x) x'^2 + h'(x) x''``.
        """
        if not self._driven:
            return
        data = self.mbs.systemData
        positions, rates = data.GetODE2Coordinates(), data.GetODE2Coordinates_t()
        for copy, guide, driver, motion in self._driven:
            _, slope, curvature = motion(float(positions[driver]))
            full[copy] = full[driver]
            full[guide] = slope * full[driver] + (curvature * rates[driver] ** 2 if second_derivative else 0.0)

    def _pre_step(self, mbs, t_end):
        # Exudyn calls this before every step with the step's END time
        for constraint, target, t_activation, value_at_activation in self._moving:
            self.mbs.SetObjectParameter(constraint, "offset", [-target(t_end, t_activation, value_at_activation)[0]])
        return True

    def _post_step(self, mbs, t):
        # Exudyn calls this after every step (and once as the run begins) with the time of the state now readable;
        # its start-of-step configuration still holds the step before; returning False stops the run there
        return True if self._observer is None else self._observer(t)

    def change_step(self, t: float, h: float):
        """From inside a run (the observer at ``t``): the steps from now on are ``h`` long.

        Exudyn's fixed step puts the end of step ``k`` at ``start + k h``: the run goes on as if it had started
        at ``t`` (the same times as a new run from there), and the generalized-alpha recursion goes on. The
        largest step is ``h`` too: Exudyn sets the step to it after every ten easy steps, adaptive or not.
        """
        iteration = self._solver.it
        iteration.startTime, iteration.currentStepIndex = t, 0
        iteration.currentStepSize = iteration.maxStepSize = h
        # the Newton matrix M/(beta h^2) + ... depends on h
        self.mbs.solverSignalJacobianUpdate = True

    def step(self, t: float, h: float) -> bool:
        """One generalized-alpha step from ``t`` to ``t + h``; ``False`` if Newton failed.

        A failed modified-Newton step is retried once with full Newton from the same start: contact forces
        that switch inside the iteration (a pin rattling in the groove backlash) defeat a reused Jacobian.
        """
        start = self.save()
        converged = self._single_step(t, h)
        newton = self._simulation.timeIntegration.newton
        if not converged and newton.useModifiedNewton:
            self.restore(start)
            newton.useModifiedNewton = False
            try:
                converged = self._single_step(t, h)
            finally:
                newton.useModifiedNewton = True
        return converged

    def _single_step(self, t: float, h: float) -> bool:
        self._initialize_at(t, t + h, 1)
        self.mbs.SetRenderEngineStopFlag(False)
        # the Newton matrix M/(beta h^2) + ... depends on h: a reused one diverges for short steps
        self.mbs.solverSignalJacobianUpdate = True
        converged = self._solve_steps(t)
        self.mbs.systemData.SetSystemState(self.mbs.systemData.GetSystemState(), exu.ConfigurationType.Initial)
        return bool(converged)

    def _solve_steps(self, t: float) -> bool:
        """Exudyn's ``SolveSteps``: a singular Jacobian or a law's ``ValueError``/``ArithmeticError`` in a
        callback is a failed run (:class:`SimulationError`); any other callback exception is a bug, re-raised."""
        try:
            return self._solver.SolveSteps(self.mbs, self._simulation)
        except exu.ExudynError as error:
            cause = error.__cause__
            if cause is not None and not isinstance(cause, (ValueError, ArithmeticError)):
                raise cause from error
            detail = str(cause) if cause is not None else str(error).strip().splitlines()[0]
            cause = f"Exudyn stopped: {detail} (a stiffness, mass or step at the edge of its range?)"
            # the step that failed ends at Exudyn's present time; it began one step earlier
            failed_at = max(t, self.mbs.systemData.GetTime() - self._solver.it.currentStepSize)
            raise SimulationError(self.phase or "(start)", failed_at, cause) from error

    def run(self, t: float, end_time: float, observer, step_size: float | None = None) -> bool:
        """Step at ``step_size`` (default: the settings' one) from ``t`` towards ``end_time`` inside Exudyn's loop.

        ``observer(t_state)`` is called once per step with the time of the state now readable (the first call
        sees the start state); returning ``False`` stops the loop, and the system stays at the observed state
        (:meth:`saved_step_start` there is the step before). Returns ``False`` if Newton failed.
        """
        step_size = step_size or self.settings.step_size
        steps = max(1, int(math.ceil((end_time - t) / step_size - 1e-9)))
        self._initialize_at(t, t + steps * step_size, steps)
        self._observer = observer
        # a step function returning False raises Exudyn's stop flag, which would end every later run at once
        self.mbs.SetRenderEngineStopFlag(False)
        try:
            converged = self._solve_steps(t)
        finally:
            self._observer = None
        self.mbs.systemData.SetSystemState(self.mbs.systemData.GetSystemState(), exu.ConfigurationType.Initial)
        return bool(converged)
