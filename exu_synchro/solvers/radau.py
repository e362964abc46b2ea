"""The reference path: scipy's RADAU5 on the constraint-reduced ODE of each phase.

scipy's ``Radau`` (RADAU5 of Hairer & Wanner) integrates the reduced ODE of
each phase: the active linear constraints ``G q = y(t)`` are eliminated with
``q = G^+ y(t) + N z`` (``N`` an orthonormal null-space basis of ``G``),
``N^T M N z'' = N^T (Q - M G^+ y'')``; ``solve_ivp`` events locate the
switches. Error-controlled, so it is the reference for the fast path.

Its Jacobian is dense: the reduced mass's inverse couples every pin DOF
with every other, and so does Radau's Newton matrix. A sparse ``jac`` would
make scipy factor it with SuperLU (measured on a dense 78 x 78 matrix:
175/300 us real/complex against LAPACK's 90/180 us, once per step size). The
constraint forces a state carries are computed when first read (most event
functions never read them).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Mapping

import numpy as np

from ..models.phases import PhaseModel, StepState, hold
from .history import IntegratorStats, RawHistory, Recorder, SimulationError
from .progress import Progress, throttled
from .switching import call_entry_hook, check_finite, count_switch, fire, fired_at_entry, project_velocities

__all__ = ["integrate_radau"]


class _ReducedPhase:
    """The ODE of one phase with its active constraints eliminated (``q = G^+ y(t) + N z``).

    Everything constant over the phase is computed once: the bases, the
    reduced mass's inverse, and for held targets (``y`` constant, ``y' =
    y'' = 0``) the particular solution ``G^+ y``; a right-hand side then costs
    the model's applied force and four small products. A phase without a free
    coordinate (every coordinate constrained: the motion is the target's)
    integrates one dummy coordinate of zero rate, so that scipy steps through
    it and locates its events like any other (``solve_ivp`` jumps over an
    empty state to the end of the span in one step).
    """

    def __init__(self, model: PhaseModel, phase: str, activations: dict[str, tuple]):
        self.model = model
        self.phase = phase
        self.names = model.phases[phase].constraints
        self.activations = activations
        rows = model.constraint_matrix(self.names)
        self.rows = rows
        if rows.shape[0]:
            self.pseudo_inverse = np.linalg.pinv(rows)
            from scipy.linalg import null_space  # see integrate_radau

            self.basis = null_space(rows)
        else:
            self.pseudo_inverse = np.zeros((model.size, 0))
            self.basis = np.eye(model.size)
        self.free = self.basis.shape[1]
        #: no constraint: the reduced coordinates are the model's (``N = I``), and the products with ``N`` are skipped
        #: in the right-hand side and the Jacobian (``N z`` is ``z``, ``A N`` is ``A``: the shipped cases' results
        #: stayed bitwise the same)
        self._unreduced = not rows.shape[0]
        #: length of the integrated state: (z, z'), or the dummy coordinate
        self.size = max(2 * self.free, 1)
        self.reduced_mass = self.basis.T @ model.mass_matrix @ self.basis
        # constant per phase: factor once (the RHS is evaluated thousands of times)
        self._inverse_reduced_mass_nt = np.linalg.solve(self.reduced_mass, self.basis.T)
        self._multiplier_map = np.linalg.pinv(rows.T) if rows.shape[0] else np.zeros((0, model.size))
        self._held_offsets = None
        if all(model.constraints[name].target is hold for name in self.names):
            self._held_offsets = self._offsets(0.0)
        self._last = None

    def targets(self, t: float) -> np.ndarray:
        if not self.names:
            return np.zeros((0, 3))
        values = [self.model.constraints[name].target(t, *self.activations[name]) for name in self.names]
        return np.array(values, dtype=float).reshape(len(self.names), 3)

    def _offsets(self, t: float):
        """``(G^+ y, G^+ y', G^+ y'', M G^+ y'')`` at ``t``: the constrained part of the motion."""
        if self._held_offsets is not None:
            return self._held_offsets
        # one product per column, as the ODE was first written: the same rounding as the recorded references
        values, rates, accelerations = (self.pseudo_inverse @ column for column in self.targets(t).T)
        return values, rates, accelerations, self.model.mass_matrix @ accelerations

    def reduce(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        if not self.free:
            return np.zeros(1)
        offset_q, offset_v, _, _ = self._offsets(t)
        return np.concatenate([self.basis.T @ (q - offset_q), self.basis.T @ (v - offset_v)])

    def _positions_velocities(self, t: float, y: np.ndarray):
        offset_q, offset_v, offset_a, inertia = self._offsets(t)
        free = self.free
        if self._unreduced:
            return y[:free] + offset_q, y[free : 2 * free] + offset_v, offset_a, inertia
        return self.basis @ y[:free] + offset_q, self.basis @ y[free : 2 * free] + offset_v, offset_a, inertia

    def _accelerations(self, t: float, y: np.ndarray) -> np.ndarray:
        q, v, _, inertia = self._positions_velocities(t, y)
        return self._inverse_reduced_mass_nt @ (self.model.applied_force(self.phase, t, q, v) - inertia)

    def state(self, t: float, y: np.ndarray) -> StepState:
        """Full state at ``y``; its constraint forces are computed when first read (:class:`_Multipliers`)."""
        # every event function of a step asks for the same point: compute it once
        if self._last is not None and self._last[0] == t and np.array_equal(self._last[1], y):
            return self._last[2]
        q, v, _, _ = self._positions_velocities(t, y)
        state = StepState(t, q, v, _Multipliers(self, t, q, v) if self.names else {}, self.phase)
        self._last = (t, np.array(y), state)
        return state

    def multipliers(self, t: float, q: np.ndarray, v: np.ndarray) -> dict[str, float]:
        """Constraint forces ``lambda = G^+T (M a - Q)`` at a full state of the phase."""
        _, _, offset_a, inertia = self._offsets(t)
        force = self.model.applied_force(self.phase, t, q, v)
        acceleration = offset_a + self.basis @ (self._inverse_reduced_mass_nt @ (force - inertia))
        forces = self._multiplier_map @ (self.model.mass_matrix @ acceleration - force)
        return dict(zip(self.names, forces.tolist()))

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        if not self.free:
            return np.zeros(1)
        rate = np.empty(self.size)
        rate[: self.free] = y[self.free :]
        rate[self.free :] = self._accelerations(t, y)
        return rate

    def jacobian(self, t: float, y: np.ndarray) -> np.ndarray:
        """Analytic Jacobian of :meth:`rhs` from the phase's force derivatives."""
        free = self.free
        jacobian = np.zeros((self.size, self.size))
        if not free:
            return jacobian
        model = self.model
        q, v, _, _ = self._positions_velocities(t, y)
        d_q, d_v = model.force_jacobian(self.phase, t, q, v)
        jacobian[:free, free:] = np.eye(free)
        by_position = self._inverse_reduced_mass_nt @ (d_q - model.stiffness_matrix)
        by_velocity = self._inverse_reduced_mass_nt @ (d_v - model.damping_matrix)
        if not self._unreduced:
            by_position, by_velocity = by_position @ self.basis, by_velocity @ self.basis
        jacobian[free:, :free] = by_position
        jacobian[free:, free:] = by_velocity
        return jacobian


class _Multipliers(Mapping):
    """The constraint forces of a state, computed on first read: most event functions never read them."""

    def __init__(self, reduced: _ReducedPhase, t: float, q: np.ndarray, v: np.ndarray):
        self._reduced, self._point, self._forces = reduced, (t, q, v), None

    def _values(self) -> dict[str, float]:
        if self._forces is None:
            self._forces = self._reduced.multipliers(*self._point)
        return self._forces

    def __getitem__(self, name: str) -> float:
        return self._values()[name]

    def __iter__(self):
        return iter(self._reduced.names)

    def __len__(self) -> int:
        return len(self._reduced.names)


def _past_the_crossing(event_function, dense_output, t_root: float, y_root: np.ndarray):
    """The earliest time at or after the located root where the event function is positive, and the state there.

    scipy's root of the event function lies within a few ulps of the crossing,
    on either side of it. A phase re-entered by its own event without a
    velocity jump (a compliant dog-tooth contact onset re-enters ``III``)
    watches the same function; resumed a hair before the crossing, it would
    see the rise again at once (the strike counted again, up to a false tooth
    clash) and its first step would straddle the contact's force jump
    (``c p_n'``), which no step size resolves (the step collapses). It resumes
    where the event has happened, as Exudyn's location takes the right end of
    its bracket. (An impact with a velocity jump turns the function away, and
    other switches enter other phases: those keep the located root.) The
    search doubles an offset from one ulp up to the end of the integration
    step that crossed (``dense_output`` ends at the root; the polynomial of
    that step holds to the step's end).
    """
    step_polynomial = dense_output.interpolants[-1]
    t_now, y_now = t_root, y_root
    offset = np.spacing(t_root)
    while event_function(t_now, y_now) <= 0.0 and t_now < step_polynomial.t:
        t_now = min(t_root + offset, step_polynomial.t)
        y_now = step_polynomial(t_now)
        offset *= 2.0
    return t_now, y_now


def _progress_event(tick) -> list:
    """``[g]`` that hands every accepted step's time to ``tick`` (``[]`` without one).

    scipy evaluates each event function once per accepted step; this one is
    constant, so it never fires, and it comes after the phase's events, whose
    indices in ``t_events`` it leaves alone.
    """
    if tick is None:
        return []

    def g(time_now, y):
        tick(time_now)
        return 1.0

    return [g]


@functools.cache
def _radau_with_direct_lapack():
    """scipy's ``Radau`` whose Newton matrices are factored and solved by LAPACK's ``getrf``/``getrs`` directly.

    scipy's own ``lu_factor``/``lu_solve`` run the same two routines behind an
    array-API dispatcher, a finiteness check of every operand and a dtype
    lookup: 20 to 40 us a call, and a 2->3 shift's reference makes about
    12,000 of them (measured: 15 % of its CPU time). Here the lookup is done
    once and each call checks only the operand that can turn non-finite (the
    matrix to factor, the right-hand side to solve for), raising scipy's
    ``ValueError`` so that a non-finite state stops the run as before. The
    results are bitwise those of scipy's Radau (the same LAPACK calls on the
    same arrays), which ``tests/exu_synchro/solvers/test_integrators.py`` checks.
    It replaces the solver's ``lu`` and ``solve_lu`` attributes, which scipy's
    Radau has called for every factorization and solve since scipy 1.0; that
    test would catch a release that stopped doing so.
    """
    from scipy.integrate import Radau  # see integrate_radau
    from scipy.linalg import lapack

    factor = {np.dtype(float): lapack.dgetrf, np.dtype(complex): lapack.zgetrf}
    solve = {np.dtype(float): lapack.dgetrs, np.dtype(complex): lapack.zgetrs}

    def finite(array):
        if not np.isfinite(array).all():
            raise ValueError("array must not contain infs or NaNs")

    class DirectLapackRadau(Radau):
        def __init__(self, *args, **kwargs):
            # the Jacobian is dense (module docstring), so are the Newton matrices
            super().__init__(*args, **kwargs)

            def lu(matrix):
                self.nlu += 1
                finite(matrix)
                # a singular matrix (LAPACK's info > 0, on which scipy only warns) solves to inf: Newton does not
                # converge and Radau shrinks the step, as with scipy's (its solve checks the factors: finite)
                factors, pivots, _ = factor[matrix.dtype](matrix, overwrite_a=True)
                return factors, pivots

            def solve_lu(lu_and_pivots, rhs):
                finite(rhs)
                factors, pivots = lu_and_pivots
                solution, _ = solve[factors.dtype](factors, pivots, rhs, overwrite_b=True)
                return solution

            self.lu, self.solve_lu = lu, solve_lu

    return DirectLapackRadau


def integrate_radau(
    model: PhaseModel,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    velocity_atol: float = None,
    max_step: float = 1e-3,
    output_interval: float = 1e-4,
    record_steps: bool = False,
    progress: Progress | None = None,
) -> RawHistory:
    """Integrate phase by phase with scipy's Radau on the constraint-reduced ODE.

    ``atol`` applies to the reduced positions, ``velocity_atol`` (default
    ``atol``) to the reduced velocities: stiff FE parts carry velocity noise
    of their unresolved modes that need not be tracked to position accuracy.
    The history holds a sample every ``output_interval`` and at every phase
    switch; ``record_steps`` adds every accepted step, for laws that act
    within a few output intervals (a compliant dog-tooth contact lasts about
    0.5 ms: five samples of its power on the grid leave a trapezoidal error of
    a few 1e-3 of the energy throughput, the step-resolved integral 1e-4).
    ``progress(t, end_time)`` [s] is called at most ten times a second
    (:mod:`exu_synchro.solvers.progress`) from the accepted steps.
    """
    from scipy.integrate import solve_ivp  # here, not at the top: an Exudyn run needs no scipy.integrate

    tick = throttled(progress, model.end_time)
    start = time.perf_counter()
    recorder = Recorder(model, "radau")
    q = model.initial_positions.copy()
    v = model.initial_velocities.copy()
    t = 0.0
    phase = model.initial_phase
    activations: dict[str, tuple] = {}
    steps = 0
    switches_here = 0
    while phase is not None:
        names = model.phases[phase].constraints
        call_entry_hook(model, StepState(t, q, v, {}, phase))
        activations = {
            name: activations.get(name, (t, float(np.dot(model.constraints[name].row, q)))) for name in names
        }
        reduced = _ReducedPhase(model, phase, activations)
        rates = reduced.targets(t)[:, 1]
        v_after = project_velocities(model.mass_matrix, reduced.rows, rates, v)
        recorder.impulse(t, phase, v, v_after)
        v = v_after
        recorder.begin_phase(phase, t)
        state = reduced.state(t, reduced.reduce(t, q, v))
        recorder.add(state, integrate_power=False)
        event = fired_at_entry(model, state)
        if event is None:
            switches_here = 0
            events = model.phases[phase].events
            event_functions = []
            for ev in events:

                def g(time_now, y, ev=ev, reduced=reduced):
                    return ev.function(reduced.state(time_now, y))

                g.terminal = True
                g.direction = 1.0
                event_functions.append(g)
            jacobian = reduced.jacobian if model.has_jacobians(phase) else None
            tolerances = np.full(reduced.size, atol)
            tolerances[reduced.free : 2 * reduced.free] = atol if velocity_atol is None else velocity_atol
            try:
                solution = solve_ivp(
                    reduced.rhs,
                    (t, model.end_time),
                    reduced.reduce(t, q, v),
                    method=_radau_with_direct_lapack(),
                    rtol=rtol,
                    atol=tolerances,
                    max_step=max_step,
                    events=event_functions + _progress_event(tick),
                    dense_output=True,
                    jac=jacobian,
                )
            except (ValueError, ArithmeticError, np.linalg.LinAlgError) as error:
                # a non-finite state or a singular Newton matrix inside scipy's step
                raise SimulationError(
                    phase, t, f"RADAU5 stopped: {error} (a stiffness, mass or speed at the edge of its range?)"
                ) from error
            steps += solution.t.size - 1
            if solution.status == -1:
                t_failed, y_failed = float(solution.t[-1]), solution.y[:, -1]
                finite = np.all(np.isfinite(reduced.rhs(t_failed + max_step, y_failed)))
                likely = "" if finite else " (the forces are not finite there: a law evaluated outside its domain)"
                raise SimulationError(phase, t_failed, f"RADAU5 failed: {solution.message}{likely}")
            t_end = float(solution.t[-1])
            sample_times = np.arange(t + output_interval, t_end, output_interval)
            if record_steps:
                # the steps between the phase's start and its end (both recorded on their own)
                sample_times = np.union1d(sample_times, solution.t[1:-1])
            for t_sample in sample_times:
                sample = reduced.state(t_sample, solution.sol(t_sample))
                check_finite(sample)
                recorder.add(sample)
            fired = [i for i, times in enumerate(solution.t_events) if times.size]
            if not fired:
                raise SimulationError(
                    phase,
                    t_end,
                    f"no end condition reached before the time limit of "
                    f"{model.end_time * 1e3:.0f} ms (force too small to synchronize, "
                    f"or a blocked mechanism?)",
                )
            y_root = solution.y_events[fired[0]][0]
            state = reduced.state(t_end, y_root)
            recorder.add(state)
            event = events[fired[0]]
            crossing = (event_functions[fired[0]], solution.sol, t_end, y_root)
            t, q, v = t_end, state.q, state.v
        else:
            crossing = None
            switches_here = count_switch(switches_here, phase, t)
        recorder.end_phase(t, event.name)
        phase, jump = fire(event, phase, t, state, recorder)
        if jump is not None:
            v = jump
        if crossing is not None and phase == state.phase and np.array_equal(v, state.v):
            # re-entered by its own event without a velocity jump: resume where the event has happened
            t, y_resumed = _past_the_crossing(*crossing)
            resumed = reduced.state(t, y_resumed)
            q, v = resumed.q, resumed.v
        if phase is not None:
            activations = {
                name: value for name, value in activations.items() if name in model.phases[phase].constraints
            }
    return recorder.history(time.perf_counter() - start, steps, IntegratorStats(rtol=rtol, atol=atol))
