"""The Exudyn items a phase model is assembled from, and the solver settings (Exudyn is imported here).

:class:`ItemBuilder` is the half of :class:`~exu_synchro.solvers.exudyn_adapter.system.ExudynSystem` that adds
items: a constraint object per constraint of the catalogue (its offset compiled for a constant rate on one
coordinate), a guide coordinate per :class:`~exu_synchro.models.guide_contacts.GuideContacts` (on a compiled motion
in time, or tied to its driver coordinate) with one limit-stop connector per contact (a spring-damper with the
compiled law when the contacts have a nonlinear one), a connector on a massless copy per
:class:`~exu_synchro.models.phases.CompiledForce`, and a phase's
:class:`~exu_synchro.models.compiled_laws.PhaseLaws` compiled into the body's force function. The body's matrices go
to Exudyn dense or as sparse triplets (:func:`is_sparse`), on one node per block of coordinates
(:func:`body_blocks`).
"""

from __future__ import annotations

import contextlib
import io
import warnings

import numpy as np

from ...models.compiled_laws import PairLaw, PhaseLaws
from ...models.phases import ConstantRate
from ..settings import SolverSettings
from ..symbolic_laws import record_phase_laws, symbolic_operations

_import_notes = io.StringIO()
with contextlib.redirect_stdout(_import_notes):
    import exudyn as exu
    import exudyn.itemInterface as items
    from exudyn.advancedUtilities import CreateSymbolicUserFunction
    from exudyn.itemInterface import userFunctionArgsDict

__all__ = [
    "COMPILED_BODY_SIZE",
    "ItemBuilder",
    "block_of",
    "body_blocks",
    "law_coordinates",
    "SPARSE_BODY_FILL",
    "SPARSE_BODY_SIZE",
    "is_sparse",
    "simulation_settings",
    "triplets",
    "exu",
    "items",
]

# EXUDYN_SUPPRESS_UI_WINDOW_OPEN's effect without its note and its switch of the user's matplotlib backend to Agg
exu.special.userInterface.SuppressAll(True)
for _note in _import_notes.getvalue().splitlines():
    if _note.strip() and "EXUDYN_SUPPRESS_UI_WINDOW_OPEN" not in _note:
        warnings.warn(f"Exudyn: {_note.strip().removeprefix('NOTE: ')}", stacklevel=1)


def law_coordinates(model, phases) -> list:
    """The coordinates the pair laws of the ``phases``' PhaseLaws act on, in ascending order."""
    return sorted(
        {index for name in phases for law in model.phases[name].force.pair_laws for pair in law.pairs for index in pair}
        - {None}
    )


def body_blocks(model) -> list[tuple[int, int]]:
    """Contiguous blocks ``(start, stop)`` of the body's coordinates, one Exudyn node each.

    A connector on a coordinate marker is differentiated by Exudyn over all the coordinates of the marker's
    node (17 limit stops on one 44-coordinate node: 130 us a Newton refresh), so every guide-contact coordinate
    begins a block of its own; a constraint row must lie within one block (its marker is one node's
    coordinates), so no block begins inside a row's span.
    """
    starts = {0} | {int(index) for contacts in model.contacts for index in contacts.coordinates}
    for constraint in model.constraints.values():
        used = np.flatnonzero(np.asarray(constraint.row, dtype=float))
        if used.size:
            starts -= set(range(int(used[0]) + 1, int(used[-1]) + 1))
    starts = sorted(starts)
    return list(zip(starts, starts[1:] + [model.size]))


def block_of(blocks, row: np.ndarray) -> int:
    """Index of the block that holds every coordinate ``row`` uses (:func:`body_blocks` keeps one)."""
    used = np.flatnonzero(row)
    first = int(used[0]) if used.size else 0
    return next(i for i, (start, stop) in enumerate(blocks) if start <= first < stop)


#: the body's matrices go to Exudyn as sparse triplets when at most this share of their entries is non-zero
SPARSE_BODY_FILL = 0.25
#: ... and the body has at least this many coordinates (a synchronizer's five run faster dense)
SPARSE_BODY_SIZE = 16


def is_sparse(matrices) -> bool:
    """Whether the body's matrices are stored as triplets (:data:`SPARSE_BODY_FILL`, :data:`SPARSE_BODY_SIZE`).

    Exudyn multiplies a dense body matrix by a vector entry by entry, three times in every Newton residual
    (``M a``, ``K q``, ``D v``); a pin on a fork has an eighth of its 1600 entries non-zero, and the triplets
    take a fifth of the Exudyn run's time off (the 2->3 shift's bare model: 0.065 s against 0.082 s).
    """
    pattern = np.zeros(np.shape(matrices[0]), dtype=bool)
    for matrix in matrices:
        pattern |= np.asarray(matrix) != 0.0
    return len(pattern) >= SPARSE_BODY_SIZE and np.count_nonzero(pattern) <= SPARSE_BODY_FILL * pattern.size


def triplets(matrix) -> exu.MatrixContainer:
    """``matrix`` as an Exudyn matrix of sparse triplets (row, column, value of each non-zero entry)."""
    matrix = np.asarray(matrix, dtype=float)
    rows, columns = np.nonzero(matrix)
    container = exu.MatrixContainer()
    container.SetWithSparseMatrix(
        np.column_stack((rows, columns, matrix[rows, columns])), matrix.shape[0], matrix.shape[1], False
    )
    return container


#: the operations of guide motions and compiled laws as Exudyn symbolic expressions
_SYMBOLIC_OPS = symbolic_operations(exu.symbolic)


#: the longest coordinate vector of a compiled force on the body (longer symbolic vectors abort Exudyn)
COMPILED_BODY_SIZE = 6

#: modified Newton's Jacobian refresh threshold with guide contacts: Exudyn's 0.5 keeps a Jacobian from before a
#: limit stop changed its contact state (measured: 8 iterations at a contraction of 0.18 per step after a pin node
#: met a flank; the compiled Hertz connectors use it too); at 0.1 the strikes of a disengaging stroke still took 6
#: to 7 iterations at contractions of 0.03 to 0.1 (measured on the 1->6 run: 86,000 iterations and 5,400 Jacobians;
#: at 0.03, 59,000 and 7,200, and 5 % less time, the same at 0.01); models without guide contacts keep Exudyn's default
_GUIDE_CONTACT_JACOBIAN_REFRESH = 0.03


def simulation_settings(settings: SolverSettings, end_time: float, steps: int, guide_contacts: bool):
    """Exudyn simulation settings for ``steps`` generalized-alpha steps up to ``end_time``."""
    simulation = exu.SimulationSettings()
    integration = simulation.timeIntegration
    integration.verboseMode = 0
    integration.numberOfSteps = steps
    integration.startTime = 0.0
    integration.endTime = end_time
    integration.generalizedAlpha.spectralRadius = settings.spectral_radius
    integration.newton.relativeTolerance = settings.newton_relative_tolerance
    integration.newton.absoluteTolerance = settings.newton_absolute_tolerance
    integration.newton.useModifiedNewton = settings.modified_newton
    if guide_contacts:
        integration.newton.modifiedNewtonContractivity = _GUIDE_CONTACT_JACOBIAN_REFRESH
    # every marker is a coordinate marker: the derivative of its Jacobian is zero, but for a driven guide's
    # constraint s = h(x), whose -h''(x) lambda is ~1e-6 of the driver's inertia term in Newton's matrix
    # (measured on the motor-cam shift: the same results with Exudyn's numerical derivative of it)
    integration.newton.numericalDifferentiation.jacobianConnectorDerivative = False
    integration.discontinuous.iterationTolerance = settings.contact_switch_tolerance
    integration.discontinuous.ignoreMaxIterations = False
    integration.adaptiveStep = False
    simulation.solution.file.write = False
    return simulation


def _contact_spring_force(contacts, contact: int):
    """The spring force of contact ``contact``'s connector: minus its ``Q_i`` (the connector applies minus its
    spring force to its second marker, the contact coordinate; its displacement and velocity are ``r_i``, ``r_i'``)."""

    def spring_force(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
        return -contacts.law_force(displacement, velocity, _SYMBOLIC_OPS, contact)

    return spring_force


class ItemBuilder:
    """Adds the items of a model's guides, compiled forces and compiled phase laws to ``self.mbs``.

    Mixed into :class:`~exu_synchro.solvers.exudyn_adapter.system.ExudynSystem`, whose constructor sets what these
    methods read (``mbs``, ``model``, the body's ``_coordinate_nodes``, the force object ``_force_object``) and
    the lists they fill (``guides``, ``_copies``, ``_driven_links``, ``_symbolic_functions``, ``_guide_functions``,
    ``_compiled_offsets``).
    """

    def _add_constraint(self, name, constraint, blocks, block_markers, ground_coordinate, ground_coordinates):
        """The constraint ``row . q = target(t)`` of the body's coordinates, inactive; returns its object.

        On one coordinate with a :class:`~exu_synchro.models.phases.ConstantRate` target it is a coordinate
        constraint whose offset ``-(y0 + rate (t - t_a))`` is compiled, its activation time and value symbolic
        variables (``_compiled_offsets``, set at each activation): no offset is written before a step. Any other
        is a vector constraint on its block, whose offset is written from Python.
        """
        mbs = self.mbs
        row = np.asarray(constraint.row, dtype=float)
        (nonzero,) = np.nonzero(row)
        if isinstance(constraint.target, ConstantRate) and nonzero.size == 1:
            index = int(nonzero[0])
            # Exudyn's equation is f1 q - q_ground = offset: f1 = -g makes its multiplier the vector constraint's
            # (``g q + offset = 0``, the force +lambda g on q)
            item = mbs.AddObject(
                items.CoordinateConstraint(
                    markerNumbers=[ground_coordinate, self._body_coordinate_marker(index)],
                    factor1=float(-row[index]),
                    activeConnector=False,
                )
            )
            start_time, start_value = exu.symbolic.Real(f"{name}_t_a", 0.0), exu.symbolic.Real(f"{name}_y_a", 0.0)
            rate = constraint.target.rate

            def offset(mbs, t, itemNumber, lOffset):
                # the operations of ConstantRate.__call__, in its order
                return -(start_value + rate * (t - start_time))

            function = CreateSymbolicUserFunction(mbs, offset, "offsetUserFunction", item)
            mbs.SetObjectParameter(item, "offsetUserFunction", function)
            self._symbolic_functions.append(function)
            self._compiled_offsets[name] = (start_time, start_value)
            return item
        block = block_of(blocks, row)
        start, stop = blocks[block]
        return mbs.AddObject(
            items.CoordinateVectorConstraint(
                markerNumbers=[block_markers[block], ground_coordinates],
                scalingMarker0=np.atleast_2d(row[start:stop]),
                scalingMarker1=np.zeros((1, 0)),
                offset=[0.0],
                activeConnector=False,
            )
        )

    def _add_guide(self, contacts, ground_coordinate, ground_coordinates):
        """Guide coordinate on the guide motion and one connector per contact (limit stops, or the compiled law)."""
        if contacts.driver is None:
            guide_marker = self._add_timed_guide(contacts, ground_coordinate)
        else:
            guide_marker = self._add_driven_guide(contacts, ground_coordinates)
        if contacts.law is None:
            self._add_limit_stops(contacts, guide_marker)
        else:
            self._add_law_contacts(contacts, guide_marker)

    def _add_law_contacts(self, contacts, guide_marker):
        """One coordinate spring-damper per contact whose force is the contacts' nonlinear law, compiled."""
        mbs = self.mbs
        for contact, coordinate in enumerate(contacts.coordinates):
            connector = mbs.AddObject(
                items.ObjectConnectorCoordinateSpringDamper(
                    markerNumbers=[guide_marker, self._body_coordinate_marker(int(coordinate))]
                )
            )
            function = CreateSymbolicUserFunction(
                mbs, _contact_spring_force(contacts, contact), "springForceUserFunction", connector
            )
            mbs.SetObjectParameter(connector, "springForceUserFunction", function)
            self._symbolic_functions.append(function)

    def _add_limit_stops(self, contacts, guide_marker):
        """One limit-stop connector per contact of the linear flanks."""
        mbs = self.mbs
        gaps, _ = contacts.relative(0.0, self.model.initial_positions, self.model.initial_velocities)
        half = 0.5 * contacts.backlash
        for coordinate, stiffness, damping, gap in zip(
            contacts.coordinates, contacts.stiffness, contacts.damping, gaps
        ):
            # data coordinate 2 is the contact state: the penetration beyond a stop (signed), 0 if free
            state = gap - half if gap > half else (gap + half if gap < -half else 0.0)
            contact_state = mbs.AddNode(
                items.NodeGenericData(numberOfDataCoordinates=3, initialCoordinates=[0.0, 0.0, state])
            )
            coordinate_marker = self._body_coordinate_marker(int(coordinate))
            mbs.AddObject(
                items.ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[guide_marker, coordinate_marker],
                    nodeNumber=contact_state,
                    useLimitStops=True,
                    limitStopsUpper=half,
                    limitStopsLower=-half,
                    limitStopsStiffness=float(stiffness),
                    limitStopsDamping=float(damping),
                )
            )

    def _add_timed_guide(self, contacts, ground_coordinate):
        """A guide coordinate held on the guide motion over time, compiled; returns its marker."""
        mbs = self.mbs
        s0, s0_dot, _ = contacts.motion(0.0)
        guide = mbs.AddNode(
            items.NodeGenericODE2(
                numberOfODE2Coordinates=1,
                referenceCoordinates=[0.0],
                initialCoordinates=[s0],
                initialCoordinates_t=[s0_dot],
            )
        )
        # the constraint prescribes the guide's motion; its mass only has to keep the Newton
        # matrix well scaled: the mass of the coordinates it carries
        mass = float(np.sum(np.diag(self.model.mass_matrix)[list(contacts.coordinates)]))
        mbs.AddObject(
            items.ObjectGenericODE2(
                nodeNumbers=[guide], massMatrix=[[mass]], stiffnessMatrix=[[0.0]], dampingMatrix=[[0.0]]
            )
        )
        guide_marker = mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=guide, coordinate=0))
        motion = mbs.AddObject(items.CoordinateConstraint(markerNumbers=[ground_coordinate, guide_marker]))

        def offset(mbs, t, itemNumber, lOffset):
            return contacts.motion(t, _SYMBOLIC_OPS)[0]

        function = CreateSymbolicUserFunction(mbs, offset, "offsetUserFunction", motion)
        mbs.SetObjectParameter(motion, "offsetUserFunction", function)
        self._symbolic_functions.append(function)
        self._guide_functions.append(function)
        self.guides.append((guide, 0, contacts.motion, True))
        return guide_marker

    def _add_driven_guide(self, contacts, ground_coordinates):
        """A guide coordinate tied to its driver coordinate by ``s = h(x)``; returns its marker.

        A massless link node holds a copy of the driver ``x`` and the guide ``s``: the flanks' reaction reaches
        the driver through the constraint, and the link adds no inertia. Exudyn's nonlinear coordinate
        constraint takes its law and Jacobian as Python functions of the link's two coordinates (its symbolic
        form does not take the constraint's arguments): two small calls per Newton iteration, against a Python
        force law on the whole body.
        """
        mbs, driver, motion = self.mbs, contacts.driver, contacts.motion
        x0, x0_dot = float(self.model.initial_positions[driver]), float(self.model.initial_velocities[driver])
        s0, slope0, _ = motion(x0)
        link = mbs.AddNode(
            items.NodeGenericODE2(
                numberOfODE2Coordinates=2,
                referenceCoordinates=[0.0, 0.0],
                initialCoordinates=[x0, s0],
                initialCoordinates_t=[x0_dot, slope0 * x0_dot],
            )
        )
        mbs.AddObject(items.ObjectGenericODE2(nodeNumbers=[link], massMatrix=np.zeros((2, 2))))
        self._tie_to_body(driver, link, 0)

        def guide_law(mbs, t, itemNumber, q, q_t, velocityLevel):
            return [q[1] - motion(q[0])[0]]

        def guide_jacobian(mbs, t, itemNumber, q, q_t, velocityLevel):
            return [[-motion(q[0])[1], 1.0]]

        mbs.AddObject(
            items.ObjectConnectorCoordinateVector(
                markerNumbers=[mbs.AddMarker(items.MarkerNodeCoordinates(nodeNumber=link)), ground_coordinates],
                scalingMarker0=np.zeros((1, 2)),
                scalingMarker1=np.zeros((1, 0)),
                constraintUserFunction=guide_law,
                jacobianUserFunction=guide_jacobian,
            )
        )
        self._driven_links.append((link, driver, motion))
        self.guides.append((link, 1, motion, False))
        return mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=link, coordinate=1))

    def _add_compiled_force(self, compiled, ground, ground_coordinate):
        """Massless copy of the force's coordinates and the connector that applies the compiled law to it."""
        mbs = self.mbs
        count = len(compiled.coordinates)
        values = [
            list(self.model.initial_positions[list(compiled.coordinates)]),
            list(self.model.initial_velocities[list(compiled.coordinates)]),
        ]
        copy = mbs.AddNode(
            items.NodePoint(
                referenceCoordinates=[0.0] * 3,
                initialCoordinates=values[0] + [0.0] * (3 - count),
                initialVelocities=values[1] + [0.0] * (3 - count),
            )
        )
        # no mass of its own: the constraints make the copy move with the coordinates
        mbs.AddObject(items.MassPoint(nodeNumber=copy, mass=0.0))
        for component in range(3):
            if component < count:
                self._tie_to_body(compiled.coordinates[component], copy, component)
            else:
                copy_marker = mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=copy, coordinate=component))
                mbs.AddObject(items.CoordinateConstraint(markerNumbers=[ground_coordinate, copy_marker]))
        self._copies.append((compiled.coordinates, copy))
        connector = mbs.AddObject(
            items.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[
                    mbs.AddMarker(items.MarkerNodePosition(nodeNumber=ground)),
                    mbs.AddMarker(items.MarkerNodePosition(nodeNumber=copy)),
                ],
                activeConnector=False,
            )
        )

        def spring_force(mbs, t, itemNumber, displacement, velocity, stiffness, damping, offset):
            # the connector applies minus its spring force to the copy: hand it minus the law
            forces = list(compiled.law(displacement, velocity, _SYMBOLIC_OPS)) + [0.0] * (3 - count)
            return [-_SYMBOLIC_OPS.real(force) for force in forces]

        function = CreateSymbolicUserFunction(mbs, spring_force, "springForceUserFunction", connector)
        mbs.SetObjectParameter(connector, "springForceUserFunction", function)
        self._symbolic_functions.append(function)
        return connector, compiled

    def _compile_phase_laws(self, laws: PhaseLaws, coordinates=None):
        """The force object's force function summing a phase's pair laws, compiled (no Python called in the phase).

        ``coordinates``: the body coordinates of the law copy, in its order (``None``: the laws act on the body).
        """
        size = self.model.size
        if coordinates is not None:
            local = {index: position for position, index in enumerate(coordinates)}
            size = len(coordinates)
            laws = PhaseLaws(
                size,
                [
                    PairLaw(tuple((local[i], None if j is None else local[j]) for i, j in law.pairs), law.law, law.name)
                    for law in laws.pair_laws
                ],
            )
        interface = userFunctionArgsDict["ObjectGenericODE2,forceUserFunction"]
        record = record_phase_laws(exu.symbolic, _SYMBOLIC_OPS, laws, size, self.mbs, interface)
        function = exu.symbolic.UserFunction()
        function.SetUserFunctionFromDict(self.mbs, record, "forceUserFunction", self._force_object, "None")
        self._symbolic_functions.append(function)
        return function

    def _add_law_copy(self, coordinates):
        """A massless copy of the body ``coordinates`` (up to six) that takes a long model's compiled phase laws.

        Exudyn's symbolic vectors abort beyond six entries, so the laws cannot be the 40-coordinate body's own
        force function; on a copy tied to the coordinates by one ``CoordinateConstraint`` each, they act on the
        body through the constraints. Returns the copy's object.
        """
        mbs, count = self.mbs, len(coordinates)
        node = mbs.AddNode(
            items.NodeGenericODE2(
                numberOfODE2Coordinates=count,
                referenceCoordinates=[0.0] * count,
                initialCoordinates=list(self.model.initial_positions[list(coordinates)]),
                initialCoordinates_t=list(self.model.initial_velocities[list(coordinates)]),
            )
        )
        copy = mbs.AddObject(items.ObjectGenericODE2(nodeNumbers=[node], massMatrix=np.zeros((count, count))))
        for position, index in enumerate(coordinates):
            self._tie_to_body(index, node, position)
        self._copies.append((coordinates, node))
        return copy

    def _add_time_load(self, load):
        """A coordinate load whose compiled load function is the law of time: ``load * law(t)``, the load parameter
        1 in the load's phases and 0 elsewhere (:meth:`ExudynSystem.activate`); returns the load item."""
        mbs = self.mbs
        item = mbs.AddLoad(items.LoadCoordinate(markerNumber=self._body_coordinate_marker(load.coordinate), load=0.0))

        def load_function(mbs, t, load_value):
            return load_value * load.law(t, _SYMBOLIC_OPS)

        function = CreateSymbolicUserFunction(mbs, load_function, "loadUserFunction", item)
        mbs.SetLoadParameter(item, "loadUserFunction", function)
        self._symbolic_functions.append(function)
        return item

    def _body_coordinate_marker(self, index: int):
        """A marker on body coordinate ``index`` (on the body node that holds it)."""
        node, coordinate = self._coordinate_nodes[index]
        return self.mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))

    def _tie_to_body(self, index, node, coordinate):
        """A ``CoordinateConstraint`` that makes ``coordinate`` of a copy ``node`` follow body coordinate ``index``."""
        mbs = self.mbs
        body_marker = self._body_coordinate_marker(int(index))
        copy_marker = mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
        mbs.AddObject(items.CoordinateConstraint(markerNumbers=[body_marker, copy_marker]))
