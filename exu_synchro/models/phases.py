"""Plain description of a phase-switching mechanical system.

A model is a set of generalized coordinates ``q`` with a constant mass matrix
``M`` and constant stiffness/damping matrices ``K``, ``D``, a catalogue of
linear constraints ``g_i . q = target_i(t)``, optional guide contacts and a
list of phases. Each phase declares which constraints are active, which
applied generalized forces act, and which events end it::

    M q'' + D q' + K q = Q_phase + Q_guide + Q_compiled + G_A^T lambda,   G_A q = target_A(t)

where ``G_A`` stacks the rows of the active constraints and ``lambda`` are the
constraint forces (positive ``lambda_i`` pushes the coordinates along ``+g_i``).

``Q_guide`` comes from :class:`~exu_synchro.models.guide_contacts.GuideContacts`: coordinates running between the
two flanks of a guide whose centre follows a prescribed motion (a cam
groove), or a coordinate of the model (a cam turned by a motor, which then
takes the flanks' reaction). They are declared as data with one fixed law, so that an integrator
can realise them with a compiled element (the Exudyn adapter: limit-stop
connectors to a guide coordinate whose motion is a compiled expression; no
Python call per step) while another evaluates the same law in Python
(``GuideContacts.forces``, used by RADAU5 and the energy bookkeeping).
``Q_compiled`` comes from :class:`CompiledForce`: a force law on up to three
coordinates written once against an operator namespace, acting in given
phases, which the Exudyn adapter compiles to C++ in the same way; a
:class:`TimeLoad` is such a law of time alone on one coordinate.

Events are scalar functions of the step result that end the phase when they
rise through zero; they are located in time by the integrators (see
:mod:`exu_synchro.solvers`), not taken at step granularity. Nothing here
knows about Exudyn: the Exudyn adapter and the RADAU5 reference both consume
this description.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..physics.operations import ARRAY_OPS, SCALAR_OPS
from .guide_contacts import GuideContacts
from .jacobians import add_forward_difference_columns

__all__ = [
    "CompiledForce",
    "TimeLoad",
    "ConstraintTarget",
    "hold",
    "ConstantRate",
    "constant_rate",
    "Constraint",
    "StepState",
    "Event",
    "Phase",
    "OutputSeries",
    "OutputValue",
    "once_per_history",
    "PhaseModel",
]


@dataclass(frozen=True)
class CompiledForce:
    """A force on up to three coordinates whose law is written once, for Python and for compiling.

    ``law(q, v, ops=None) -> forces``: ``q`` and ``v`` hold the values of the
    ``coordinates`` in their order (``q[0]`` is the first one's; floats, or
    arrays of samples), the result the generalized forces on them. Without
    ``ops`` the law evaluates numerically; with ``ops`` (a namespace of
    ``exp``, ``abs``, ``sign``, ``maximum`` and arithmetic on its values) it
    builds the formula in that medium: the Exudyn adapter compiles it to C++.
    The force acts in the listed ``phases`` only.

    Parameters
    ----------
    coordinates : tuple of int
        One to three coordinate indices.
    law : callable
        See above.
    phases : tuple of str
        Phases in which the force acts.
    name : str
        Key of its power in the energy bookkeeping.
    """

    coordinates: tuple
    law: Callable
    phases: tuple
    name: str

    def __post_init__(self):
        if not 1 <= len(self.coordinates) <= 3:
            raise ValueError("a compiled force acts on one to three coordinates")
        object.__setattr__(self, "_index", np.asarray(self.coordinates, dtype=int))

    def forces(self, q, v) -> np.ndarray:
        """Forces on the coordinates from full state vectors ``q``, ``v`` (or (n, N) stacks, columns = samples)."""
        q, v = np.asarray(q), np.asarray(v)
        forces = self.law(q[self._index], v[self._index])
        if q.ndim == 1:
            # one state: the law's forces are numbers (RADAU5's right-hand side: broadcasting them costs 5 us a call)
            return np.array(forces, dtype=float)
        return np.array(np.broadcast_arrays(*forces), dtype=float)

    def add_force(self, q, v, total: np.ndarray) -> np.ndarray:
        """Add the generalized forces to ``total`` (length n) and return it."""
        total[self._index] += self.forces(q, v)
        return total

    def add_jacobian(self, q, v, d_q: np.ndarray, d_v: np.ndarray):
        """Add ``dQ/dq``, ``dQ/dq'`` by forward differences (:mod:`exu_synchro.models.jacobians`)."""
        add_forward_difference_columns(self.forces, q, v, self._index, self._index, d_q, d_v)

    def power(self, q, v) -> np.ndarray:
        """Power [W] of the force at stacked samples ``q``, ``v`` of shape (N, n)."""
        q, v = np.asarray(q), np.asarray(v)
        return np.sum(self.forces(q.T, v.T) * v.T[self._index], axis=0)


@dataclass(frozen=True)
class TimeLoad:
    """A force on one coordinate that depends on time only, written once for Python and for compiling.

    ``law(t, ops) -> force``: ``t`` a float (``ops`` :data:`~exu_synchro.physics.operations.SCALAR_OPS`), an
    array of sample times (:data:`~exu_synchro.physics.operations.ARRAY_OPS`) or Exudyn's symbolic time (the
    adapter's symbolic operations: a coordinate load whose load function is compiled to C++). It acts in the
    listed ``phases`` only and adds nothing to the Jacobian.

    Parameters
    ----------
    coordinate : int
        The coordinate it acts on.
    law : callable
        ``law(t, ops)``, above.
    phases : tuple of str
        The phases with the load on (off in all others).
    name : str
        The name its work is booked under.
    """

    coordinate: int
    law: Callable
    phases: tuple
    name: str

    def add_force(self, t: float, total: np.ndarray) -> np.ndarray:
        """Add the force at time ``t`` to ``total`` (length n) and return it."""
        total[self.coordinate] += self.law(t, SCALAR_OPS)
        return total

    def power(self, t: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Power [W] of the force at the sample times ``t`` (N,) with the velocities ``v`` (N, n)."""
        return self.law(np.asarray(t, dtype=float), ARRAY_OPS) * np.asarray(v)[:, self.coordinate]


ConstraintTarget = Callable[[float, float, float], tuple]
"""``target(t, t_activation, value_at_activation) -> (value, rate, acceleration)``."""


def hold(t: float, t_activation: float, value_at_activation: float) -> tuple:
    """Target that keeps the constrained combination at its activation value."""
    return value_at_activation, 0.0, 0.0


@dataclass(frozen=True)
class ConstantRate:
    """Target moving at a constant ``rate`` from its activation value: ``y0 + rate (t - t_a)`` (prescribed speed).

    A :data:`ConstraintTarget`. It is plain data, so the Exudyn adapter evaluates it in C++ (a compiled
    offset on the constraint) instead of writing the offset from Python before every step.
    """

    rate: float

    def __call__(self, t: float, t_activation: float, value_at_activation: float) -> tuple:
        return value_at_activation + self.rate * (t - t_activation), self.rate, 0.0


def constant_rate(rate: float) -> ConstantRate:
    """Target moving at a constant ``rate`` from its activation value (prescribed speed)."""
    return ConstantRate(float(rate))


@dataclass(frozen=True)
class Constraint:
    """A linear holonomic constraint ``row . q = target(t)``.

    Parameters
    ----------
    name : str
        Identifier used by phases and in the multiplier output.
    row : sequence of float
        Coefficients ``g`` over the generalized coordinates.
    target : callable, optional
        See :data:`ConstraintTarget`; default :func:`hold`.
    description : str
        The equation in words, for the phase table in the docs.
    """

    name: str
    row: Sequence[float]
    target: ConstraintTarget = hold
    description: str = ""


@dataclass(slots=True)
class StepState:
    """State at the end of a step, handed to event and output functions.

    ``multipliers`` maps each active constraint name to its force ``lambda``
    (generalized force ``+lambda * row`` on the coordinates). Slots: the
    Exudyn path makes one per step.
    """

    t: float
    q: np.ndarray
    v: np.ndarray
    multipliers: Mapping[str, float]
    phase: str


@dataclass(frozen=True)
class Event:
    """End condition of a phase: fires when ``function(state)`` rises through 0.

    Parameters
    ----------
    name : str
        What happened (shown in the phase log).
    function : callable
        ``function(state: StepState) -> float``; negative while the phase goes on.
    next_phase : str or None
        Phase entered when the event fires; ``None`` ends the simulation.
    check_at_entry : bool
        ``True`` (default): an event that already holds when the phase is
        entered fires at once (a phase of zero duration). ``False``: only a
        crossing from negative to non-negative during the phase counts (for
        conditions that hold trivially at entry, e.g. a slip that has just
        been zero).
    failure : str
        Non-empty: the event is a failure of the mechanism (a clash, a
        blocked sequence); the run stops with this message.
    action : callable, optional
        ``action(state) -> (velocities, next_phase, record)``: an impulsive
        event (an impact with a restitution law). The velocities jump to the
        returned vector before ``next_phase`` (which may override the event's
        own ``next_phase``, e.g. to slide instead of rebound) is entered;
        ``record`` (a dict, e.g. the approach speed of a strike) is added to
        the event's entry in the history's event log.
    """

    name: str
    function: Callable[[StepState], float]
    next_phase: str | None
    check_at_entry: bool = True
    failure: str = ""
    action: Callable[[StepState], tuple] | None = None


@dataclass(frozen=True)
class Phase:
    """One phase: active constraints, applied forces and end events.

    ``force(t, q, v) -> Q`` returns the applied generalized forces (length n)
    besides the model's guide contacts and linear parts; ``None`` when there
    are none (the Exudyn adapter then calls no Python in that phase).
    ``jacobian(t, q, v) -> (dQ/dq, dQ/dv)``, if given, their derivatives (the
    Exudyn adapter and RADAU5 then skip numerical differentiation; implied
    zero when ``force`` is ``None``).
    ``on_entry(state)``, if given, is called once when the phase is entered,
    with the state just before its constraints switch on (models use it to
    remember entry positions and speeds for travel-based events and targets).
    ``contact_gaps(t, q, v) -> [(penetration, rate), ...]``, if given, are the
    contacts the phase's Python force acts through (compliant dog teeth): an
    integrator with a contact step resolves the changes of their states as
    it does the guide contacts' (:mod:`exu_synchro.solvers.contact_steps`).
    ``newton_jacobian(t, q, v)``, if given with ``jacobian``, is what the
    Exudyn adapter's Newton refreshes with instead (the stand-alone
    synchronizer: its analytic derivatives, where RADAU5 keeps the forward
    differences that keep a mirrored run mirrored).
    """

    name: str
    constraints: tuple
    force: Callable[[float, np.ndarray, np.ndarray], np.ndarray] | None
    events: tuple
    description: str = ""
    on_entry: Callable[[StepState], None] | None = None
    jacobian: Callable[[float, np.ndarray, np.ndarray], tuple] | None = None
    contact_gaps: Callable[[float, np.ndarray, np.ndarray], list] | None = None
    newton_jacobian: Callable[[float, np.ndarray, np.ndarray], tuple] | None = None


@dataclass(frozen=True)
class OutputSeries:
    """A result series the model declares: a name, its unit and how it follows from the history.

    ``function(history) -> array`` receives the
    :class:`~exu_synchro.solvers.history.RawHistory` of a run (times,
    positions and velocities as (N, n) arrays, multipliers, phase log) and
    returns one value per sample, shape (N,), or a row per sample, (N, k).
    """

    name: str
    unit: str
    function: Callable
    description: str = ""


def once_per_history(function):
    """Decorate ``function(history)`` so that it computes once per history (outputs share intermediates).

    Remembers the last history by identity and its result.
    """
    last = [None, None]

    def once(history):
        if last[0] is not history:
            last[:] = history, function(history)
        return last[1]

    return once


@dataclass(frozen=True)
class OutputValue:
    """A constant the model declares for its results (a geometry, a derived input), with its unit."""

    name: str
    unit: str
    value: object
    description: str = ""


@dataclass
class PhaseModel:
    """A complete phase-switching model, consumed by the integrators.

    Parameters
    ----------
    coordinate_names : sequence of str
    mass_matrix : (n, n) array
    initial_positions, initial_velocities : (n,) arrays
    constraints : mapping name -> :class:`Constraint`
    phases : mapping name -> :class:`Phase`
    initial_phase : str
    end_time : float
        Safety limit [s]: a run still going at this time fails with a message.
    stiffness_matrix, damping_matrix : (n, n) arrays, optional
        Constant linear parts, kept in C++ by the Exudyn adapter.
    contacts : sequence of GuideContacts, optional
        Guide contacts acting in every phase.
    compiled_forces : sequence of CompiledForce, optional
        Forces acting in the phases each names.
    time_loads : sequence of TimeLoad, optional
        Forces of time alone acting in the phases each names.
    power_terms : callable, optional
        ``power_terms(t, q, v, phase) -> dict`` of named powers [W] of the
        phase forces, used for the energy balance (input power positive,
        dissipation negative); not called in phases without ``force``. The
        powers of the linear damping, the constraints and the guide contacts
        are added by the integrators.
    stacked_power_terms : bool
        ``power_terms`` takes all samples of a phase in one call: ``t`` of
        shape (N,), ``q`` and ``v`` of shape (n, N) (one column per sample, so
        that ``q[i]`` is coordinate i's history), and returns arrays (N,).
    potential_energy : callable, optional
        ``potential_energy(q) -> float`` of conservative applied forces that are
        not in ``stiffness_matrix``.
    outputs : sequence of OutputSeries
        The series a result is made of (evaluated on the history, never by
        calling back into the builder).
    values : sequence of OutputValue
        Constants the results need (geometry, derived inputs).
    report_phases : mapping, optional
        Engine phase -> the phase reported to the user (default: the same).
    state_coordinates : sequence of int, optional
        Coordinates that carry a non-mechanical state of a first-order law in
        their velocity (a pneumatic chamber's pressure: ``M_ii = 1`` and the
        applied "force" is the state's rate). They hold no kinetic energy:
        :attr:`energy_mass_matrix` leaves them out, and a model's
        ``power_terms`` books the mechanical work of the state (the pressure
        force on a piston), never the product of the rate and the state.
    """

    coordinate_names: Sequence[str]
    mass_matrix: np.ndarray
    initial_positions: np.ndarray
    initial_velocities: np.ndarray
    constraints: Mapping[str, Constraint]
    phases: Mapping[str, Phase]
    initial_phase: str
    end_time: float
    stiffness_matrix: np.ndarray | None = None
    damping_matrix: np.ndarray | None = None
    contacts: Sequence[GuideContacts] = ()
    compiled_forces: Sequence[CompiledForce] = ()
    time_loads: Sequence[TimeLoad] = ()
    power_terms: Callable | None = None
    stacked_power_terms: bool = False
    potential_energy: Callable | None = None
    outputs: Sequence[OutputSeries] = ()
    values: Sequence[OutputValue] = ()
    report_phases: Mapping[str, str] | None = None
    state_coordinates: Sequence[int] = ()

    def __post_init__(self):
        n = len(self.coordinate_names)
        self.mass_matrix = np.asarray(self.mass_matrix, dtype=float)
        if self.mass_matrix.shape != (n, n):
            raise ValueError(f"mass matrix must be {n}x{n}")
        for name in ("stiffness_matrix", "damping_matrix"):
            if getattr(self, name) is None:
                setattr(self, name, np.zeros((n, n)))
        self.initial_positions = np.asarray(self.initial_positions, dtype=float)
        self.initial_velocities = np.asarray(self.initial_velocities, dtype=float)
        for name in ("mass_matrix", "stiffness_matrix", "damping_matrix", "initial_positions", "initial_velocities"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise ValueError(f"the {name.replace('_', ' ')} is not finite (an input at the edge of its range?)")
        self.state_coordinates = tuple(int(index) for index in self.state_coordinates)
        if any(not 0 <= index < n for index in self.state_coordinates):
            raise ValueError(f"state coordinates {self.state_coordinates} outside 0..{n - 1}")
        if self.initial_phase not in self.phases:
            raise ValueError(f"initial phase {self.initial_phase!r} is not declared")
        for phase in self.phases.values():
            for constraint_name in phase.constraints:
                if constraint_name not in self.constraints:
                    raise ValueError(f"phase {phase.name!r} uses undeclared constraint {constraint_name!r}")
            for event in phase.events:
                if event.next_phase is not None and event.next_phase not in self.phases:
                    raise ValueError(
                        f"event {event.name!r} of phase {phase.name!r} leads to undeclared phase {event.next_phase!r}"
                    )

    @property
    def size(self) -> int:
        return len(self.coordinate_names)

    @property
    def energy_mass_matrix(self) -> np.ndarray:
        """The mass matrix of the kinetic energy: :attr:`mass_matrix` without the state coordinates."""
        if not self.state_coordinates:
            return self.mass_matrix
        mechanical = np.ones(self.size)
        mechanical[list(self.state_coordinates)] = 0.0
        return self.mass_matrix * np.outer(mechanical, mechanical)

    def value(self, name: str):
        """The declared :class:`OutputValue` of that name."""
        return next(value.value for value in self.values if value.name == name)

    def report_phase(self, engine_phase: str) -> str:
        """The phase reported for an engine phase."""
        return engine_phase if self.report_phases is None else self.report_phases[engine_phase]

    def constraint_matrix(self, names: Sequence[str]) -> np.ndarray:
        """Rows of the named constraints stacked as a (m, n) matrix."""
        if not names:
            return np.zeros((0, self.size))
        return np.array([self.constraints[name].row for name in names], dtype=float)

    def applied_force(self, phase: str, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Applied generalized force of ``phase`` including guide contacts, compiled forces, time loads and linear
        parts."""
        force = self.phases[phase].force
        total = np.zeros(self.size) if force is None else np.array(force(t, q, v), dtype=float)
        for contacts in self.contacts:
            contacts.add_force(t, q, v, total)
        for compiled in self.compiled_forces:
            if phase in compiled.phases:
                compiled.add_force(q, v, total)
        for load in self.time_loads:
            if phase in load.phases:
                load.add_force(t, total)
        return total - self.stiffness_matrix @ q - self.damping_matrix @ v

    def force_jacobian(self, phase: str, t: float, q: np.ndarray, v: np.ndarray):
        """``(dQ/dq, dQ/dv)`` of the phase forces, guide contacts and compiled forces (without the linear parts).

        Requires the phase's ``jacobian`` unless its ``force`` is ``None``.
        """
        current = self.phases[phase]
        if current.force is None:
            d_q, d_v = np.zeros((self.size, self.size)), np.zeros((self.size, self.size))
        else:
            d_q, d_v = (np.array(part, dtype=float) for part in current.jacobian(t, q, v))
        for contacts in self.contacts:
            contacts.add_jacobian(t, q, v, d_q, d_v)
        for compiled in self.compiled_forces:
            if phase in compiled.phases:
                compiled.add_jacobian(q, v, d_q, d_v)
        return d_q, d_v

    def has_jacobians(self, phase: str) -> bool:
        """Whether :meth:`force_jacobian` is available for ``phase``."""
        current = self.phases[phase]
        return current.force is None or current.jacobian is not None
