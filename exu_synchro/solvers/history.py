"""What an integrator hands back: the phase log, the sampled states and the energy bookkeeping.

Both integrators (:mod:`exu_synchro.solvers.exudyn_loop` and
:mod:`exu_synchro.solvers.radau`) fill a :class:`Recorder` and return the
same :class:`RawHistory`, so every result can be computed by two independent
integrators and compared. A run that fails raises :class:`SimulationError`;
inside :func:`failures_carry_history` the error carries the history recorded up
to the failure (:attr:`SimulationError.history`).
"""

from __future__ import annotations

import contextlib
import contextvars
import itertools
import math
import operator
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..models.phases import PhaseModel, StepState

__all__ = [
    "SimulationError",
    "PhaseRecord",
    "IntegratorStats",
    "WorkSegment",
    "RawHistory",
    "Recorder",
    "failures_carry_history",
    "FAILED_EVENT",
]

#: the end event of the phase a failed run stopped in (the last phase of a partial history)
FAILED_EVENT = "run failed"


class SimulationError(RuntimeError):
    """A simulation that failed; names the phase, the time and the likely cause.

    Attributes
    ----------
    phase, time, cause
        Where [s] and why the run failed.
    history : RawHistory or None
        The samples recorded up to the failure (set by
        :func:`failures_carry_history`; None when nothing was recorded).
    result : ShiftResult or None
        The series of that history, marked failed (set by
        :func:`exu_synchro.simulate`; None when there is no history).
    """

    def __init__(self, phase: str, time_s: float, cause: str):
        self.phase = phase
        self.time = time_s
        self.cause = cause
        self.history = None
        self.result = None
        super().__init__(f"simulation failed in phase {phase} at t = {time_s * 1e3:.3f} ms: {cause}")

    def __reduce__(self):  # the message is made from the arguments: pickle those (not the partial history)
        return type(self), (self.phase, self.time, self.cause)


#: the recorders made inside the innermost :func:`failures_carry_history` of this thread or task
_RECORDERS: contextvars.ContextVar[list | None] = contextvars.ContextVar("recorders", default=None)


@contextlib.contextmanager
def failures_carry_history():
    """A :class:`SimulationError` raised inside gets the history its run recorded up to the failure.

    The history is that of the last :class:`Recorder` made inside the block
    (one integration: the one that failed), its last phase closed at its last
    sample with the end event :data:`FAILED_EVENT`; its energy bookkeeping is
    not integrated (``supplied_work`` empty). An error that already carries a
    history keeps it.
    """
    token = _RECORDERS.set([])
    try:
        yield
    except SimulationError as error:
        recorders = _RECORDERS.get()
        if error.history is None and recorders and recorders[-1].time:
            error.history = recorders[-1].partial_history()
        raise
    finally:
        _RECORDERS.reset(token)


@dataclass
class PhaseRecord:
    """One entry of the phase log."""

    name: str
    start: float
    end: float
    end_event: str


@dataclass(frozen=True)
class IntegratorStats:
    """How an integrator ran: its own settings and counts (fields that do not apply are ``None``)."""

    step_size: float | None = None
    force_calls: int | None = None
    largest_event_bracket: float | None = None
    #: Exudyn with a contact step: the steps taken at ``step_size``, and those redone at the contact step
    contact_step_size: float | None = None
    steady_steps: int | None = None
    redone_steps: int | None = None
    rtol: float | None = None
    atol: float | None = None


@dataclass(frozen=True)
class WorkSegment:
    """One integral of the powers: samples ``start:stop`` of phase record ``record`` and the work done [J]."""

    record: int
    start: int
    stop: int
    work: float


@dataclass
class RawHistory:
    """Histories produced by an integrator (one row per accepted step or sample)."""

    integrator: str
    coordinate_names: tuple
    time: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    multipliers: dict[str, np.ndarray]
    phase_index: np.ndarray
    phases: list[PhaseRecord]
    impulsive_energy_loss: float
    impulses: list[dict]
    supplied_work: dict[str, float]
    events: list[dict]
    wall_time: float
    steps: int
    stats: IntegratorStats = field(default_factory=IntegratorStats)
    work_segments: list[WorkSegment] = field(default_factory=list)

    def phase_names(self) -> np.ndarray:
        """Name of the phase at every sample."""
        names = np.array([record.name for record in self.phases], dtype=object)
        return names[self.phase_index]


def _finite_values(mapping) -> bool:
    """Whether every value of ``mapping`` (a sample's multipliers) is finite."""
    return all(map(math.isfinite, mapping.values()))


def _finite_sample(positions: np.ndarray, velocities: np.ndarray, multipliers) -> bool:
    """Whether one recorded sample is finite in every field."""
    return bool(np.isfinite(positions).all() and np.isfinite(velocities).all() and _finite_values(multipliers))


class Recorder:
    """Collects samples, phase log and energy bookkeeping for both integrators.

    The powers are integrated once, when the history is made: per phase, the
    trapezoidal rule over the samples of that phase (the entry sample starts
    a new integral, as the velocities may have jumped there). The linear
    damping, the constraints, the guide contacts and the compiled forces are
    evaluated for all samples of a phase at once, the model's own
    ``power_terms`` too if it
    takes stacks (else sample by sample), in the phases that have applied
    forces.
    """

    def __init__(self, model: PhaseModel, integrator: str):
        self.model = model
        self.integrator = integrator
        self.started = time.perf_counter()
        # the samples' fields, not the StepStates: floats, arrays and dicts of floats are not tracked by the cyclic
        # garbage collector, which then does not traverse thousands of samples at every collection
        self.time: list[float] = []
        self.positions: list[np.ndarray] = []
        self.velocities: list[np.ndarray] = []
        self.multipliers: list[dict[str, float]] = []
        self.phases: list[PhaseRecord] = []
        #: number of samples recorded when each phase of ``phases`` began
        self._phase_starts: list[int] = []
        self.impulses: list[dict] = []
        self.events: list[dict] = []
        self.impulsive_loss = 0.0
        # sample indices at which an integral of the powers starts (phase entries)
        self._integral_starts: list[int] = []
        #: number of samples when :meth:`verify_finite` last looked
        self._looked_at = 0
        self._has_damping = bool(np.any(model.damping_matrix))
        self._rows = {name: np.asarray(c.row, dtype=float) for name, c in model.constraints.items()}
        recorders = _RECORDERS.get()
        if recorders is not None:
            recorders.append(self)

    def _powers(
        self,
        t: np.ndarray,
        q: np.ndarray,
        v: np.ndarray,
        multipliers: list[dict[str, float]],
        phase: str,
        columns: dict[str, np.ndarray],
    ) -> dict[str, np.ndarray]:
        """Power supplied by every named source at the samples ``t`` of one phase [W].

        ``multipliers`` are the samples' multipliers, ``columns`` the same per constraint
        (:meth:`_multiplier_columns`).
        """
        model = self.model
        powers: dict[str, np.ndarray] = {}
        if model.power_terms is not None and model.phases[phase].force is not None:
            if model.stacked_power_terms:
                for key, power in model.power_terms(t, q.T, v.T, phase).items():
                    powers[key] = np.broadcast_to(np.asarray(power, dtype=float), t.shape)
            else:
                samples = [model.power_terms(t[i], q[i], v[i], phase) for i in range(t.size)]
                # sorted: the same keys in the same order (and the same sums) on every run
                for key in sorted(set().union(*samples)):
                    powers[key] = np.array([sample.get(key, 0.0) for sample in samples])
        if self._has_damping:
            powers["linear_damping"] = -np.sum((v @ model.damping_matrix) * v, axis=1)
        for contacts in model.contacts:
            powers[contacts.name] = powers.get(contacts.name, 0.0) + contacts.power(t, q, v)
        for compiled in model.compiled_forces:
            if phase in compiled.phases:
                powers[compiled.name] = powers.get(compiled.name, 0.0) + compiled.power(q, v)
        for load in model.time_loads:
            if phase in load.phases:
                powers[load.name] = powers.get(load.name, 0.0) + load.power(t, v)
        constraints = np.zeros(t.size)
        for name in sorted(set().union(*multipliers)):
            constraints += columns[name] * (v @ self._rows[name])
        powers["constraints"] = constraints
        return powers

    def supplied_work(
        self, t: np.ndarray, q: np.ndarray, v: np.ndarray, columns: dict[str, np.ndarray]
    ) -> tuple[dict[str, float], list]:
        """Work [J] of every named source: the trapezoidal integral of its power over each phase.

        ``t``, ``q``, ``v`` are the recorded samples stacked, ``columns`` their
        multipliers per constraint (:meth:`_multiplier_columns`). Also returns
        the :class:`WorkSegment` of every integral, so that the energy balance
        can be closed phase by phase.
        """
        work: dict[str, float] = {}
        segments = []
        bounds = self._integral_starts + [t.size]
        phase_index = self.phase_index
        for start, stop in zip(bounds[:-1], bounds[1:]):
            if stop - start < 2:
                continue
            record = int(phase_index[start])
            part = slice(start, stop)
            powers = self._powers(
                t[part],
                q[part],
                v[part],
                self.multipliers[part],
                self.phases[record].name,
                {name: column[part] for name, column in columns.items()},
            )
            dt = np.diff(t[part])
            segment_work = 0.0
            for key, power in powers.items():
                value = float(np.sum(0.5 * dt * (power[1:] + power[:-1])))
                work[key] = work.get(key, 0.0) + value
                segment_work += value
            segments.append(WorkSegment(record, start, stop, segment_work))
        return dict(sorted(work.items())), segments

    def begin_phase(self, name: str, t: float):
        self.phases.append(PhaseRecord(name, t, t, ""))
        self._phase_starts.append(len(self.time))

    def end_phase(self, t: float, event: str):
        self.phases[-1].end = t
        self.phases[-1].end_event = event

    def add(self, state: StepState, integrate_power: bool = True):
        """Append a sample; ``integrate_power=False`` starts a new integral of the powers there.

        The state's arrays are kept, not copied: both integrators hand over fresh ones.
        """
        if not integrate_power:
            self._integral_starts.append(len(self.time))
        self.time.append(state.t)
        self.positions.append(state.q)
        self.velocities.append(state.v)
        self.multipliers.append(state.multipliers)

    def verify_finite(self):
        """Raise :class:`SimulationError` if the last sample is not finite, at the first sample that is not.

        The Exudyn path calls it every few dozen steps and whenever a run of
        steps stops. It looks at the newest sample only: a state that is not
        finite does not turn finite again (the steps after it start from it,
        and Exudyn's Newton does not converge on it), so the newest sample
        answers for those before it, at the cost of one sample instead of a
        few dozen (looking at every sample of a batch was 0.7 us a step, an
        eighth of the observer's Python). :meth:`history` looks at every
        sample once more when it stacks them, so a run whose samples are not
        all finite fails in any case. The error names the phase and the time
        of the first sample that is not finite, which is dropped with the
        samples after it: the partial history ends at the last finite state.
        """
        count = len(self.time)
        if count == self._looked_at:
            return
        self._looked_at = count
        if not _finite_sample(self.positions[-1], self.velocities[-1], self.multipliers[-1]):
            self._fail_at_first_non_finite()

    def _fail_at_first_non_finite(self):
        """Drop the samples from the first one that is not finite on, and raise :class:`SimulationError` there."""
        first = next(
            index
            for index in range(len(self.time))
            if not _finite_sample(self.positions[index], self.velocities[index], self.multipliers[index])
        )
        phase, time_s = self.phases[int(self.phase_index[first])].name, self.time[first]
        for samples in (self.time, self.positions, self.velocities, self.multipliers):
            del samples[first:]
        self._looked_at = first
        raise SimulationError(phase, time_s, "the state became NaN or infinite (step too large for a stiff law?)")

    @property
    def phase_index(self) -> np.ndarray:
        """Index into ``phases`` of every sample: the last phase begun before it was recorded."""
        counts = np.arange(len(self.time))
        return np.searchsorted(np.asarray(self._phase_starts, dtype=int), counts, side="right") - 1

    def _stacked(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Times, positions and velocities of the samples, stacked."""
        # one concatenation of the rows: 2.3 times faster than np.array on a list of thousands of short arrays
        count = len(self.time)
        return (
            np.array(self.time),
            np.concatenate(self.positions).reshape(count, -1),
            np.concatenate(self.velocities).reshape(count, -1),
        )

    def impulse(self, t: float, phase: str, before: np.ndarray, after: np.ndarray):
        mass = self.model.energy_mass_matrix
        loss = 0.5 * (before @ mass @ before - after @ mass @ after)
        if abs(loss) > 0.0 or np.any(before != after):
            self.impulses.append(
                {"time": t, "phase": phase, "energy_loss": float(loss), "velocity_jump": (after - before).tolist()}
            )
        self.impulsive_loss += float(loss)

    def history(self, wall_time: float, steps: int, stats: IntegratorStats) -> RawHistory:
        """The recorded run, its powers integrated (:meth:`supplied_work`); a sample not finite fails it
        (:meth:`verify_finite`)."""
        t, q, v = self._stacked()
        columns = self._multiplier_columns()
        if not (np.isfinite(q).all() and np.isfinite(v).all() and all(np.isfinite(c).all() for c in columns.values())):
            self._fail_at_first_non_finite()
        work, segments = self.supplied_work(t, q, v, columns)
        return self._history((t, q, v), self.phases, wall_time, steps, stats, work, segments, columns)

    def partial_history(self) -> RawHistory:
        """What was recorded so far, the open phase closed at the last sample with :data:`FAILED_EVENT`.

        The powers are not integrated (the states near a failure may not be
        finite): ``supplied_work`` and ``work_segments`` are empty; ``steps``
        counts the samples.
        """
        phases = [replace(record) for record in self.phases]
        if phases and not phases[-1].end_event:
            phases[-1].end, phases[-1].end_event = self.time[-1], FAILED_EVENT
        wall_time = time.perf_counter() - self.started
        return self._history(self._stacked(), phases, wall_time, len(self.time), IntegratorStats(), {}, [])

    def _multiplier_columns(self) -> dict[str, np.ndarray]:
        """Every constraint's multiplier over the samples, 0 where it is not active.

        The samples of a phase have the same active constraints: each run of
        samples with the same ones is read into an array at once, the values
        taken by name (the order in which a sample names them may differ).
        Keys views, ``itemgetter`` and ``fromiter`` compare and read in C: less
        than half the time of a tuple of names and a list of values per sample.
        """
        rows = self.multipliers
        count = len(rows)
        columns = {name: np.zeros(count) for name in self.model.constraints}
        start = 0
        while start < count:
            names = rows[start].keys()
            stop = start + 1
            while stop < count and rows[stop].keys() == names:
                stop += 1
            if len(names) == 1:
                (name,) = names
                columns[name][start:stop] = np.fromiter(map(operator.itemgetter(name), rows[start:stop]), float)
            elif names:
                names = tuple(names)
                values = itertools.chain.from_iterable(map(operator.itemgetter(*names), rows[start:stop]))
                values = np.fromiter(values, float, (stop - start) * len(names)).reshape(stop - start, len(names))
                for index, name in enumerate(names):
                    columns[name][start:stop] = values[:, index]
            start = stop
        return columns

    def _history(self, samples, phases, wall_time, steps, stats, work, segments, columns=None) -> RawHistory:
        t, q, v = samples
        multipliers = self._multiplier_columns() if columns is None else columns
        return RawHistory(
            integrator=self.integrator,
            coordinate_names=tuple(self.model.coordinate_names),
            time=t,
            positions=q,
            velocities=v,
            multipliers=multipliers,
            phase_index=self.phase_index,
            phases=phases,
            impulsive_energy_loss=self.impulsive_loss,
            impulses=self.impulses,
            supplied_work=work,
            work_segments=segments,
            events=self.events,
            wall_time=wall_time,
            steps=steps,
            stats=stats,
        )
