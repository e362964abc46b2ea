"""The façade a Python user and the command line share: ``simulate(case) -> ShiftResult``.

A run is a result only if its numbers are finite and its energy balance
closes (``simulation.energy_balance_tolerance``, 1e-3 by default): a run that
misses the tolerance is repeated with the step halved (Exudyn) or the
tolerances divided by 32 (RADAU5, fifth order: the error of a halved step),
at most :data:`MAX_STEP_HALVINGS` times, and otherwise fails naming the phase
where the balance opened.

A run that fails after its model was built raises a :class:`SimulationError`
whose ``result`` is the partial result (:func:`~exu_synchro.results.failed_result`):
the series up to the failure (up to the first non-finite sample; the whole
run for an energy balance that does not close), marked failed, ready to be
saved like any result. A result records the command that reproduces it
(``result.command``) when its case is a file run unchanged: ``exu-synchro run
FILE --integrator NAME``.
"""

from __future__ import annotations

import contextlib
import inspect
import math
import shlex
import sys
import warnings

import numpy as np
from threadpoolctl import ThreadpoolController

from .cases import CaseError, load_case
from .cases.loader import case_source, is_its_file_unchanged
from .models import build_model
from .results import RESULTS, case_sha256, failed_result
from .results.energy import largest_phase_residual
from .solvers import INTEGRATORS, SimulationError, SolverSettings, integrate
from .solvers.history import failures_carry_history

__all__ = [
    "simulate",
    "exudyn_settings",
    "integrator_options",
    "integrator_settings",
    "reference_tolerances",
    "reproducing_command",
    "MAX_STEP_HALVINGS",
    "refined_options",
    "OBSERVING_OPTIONS",
    "with_coarse_steady_step",
    "STUDY_STEADY_STEP_MS",
    "STUDY_KEY_RESULTS",
]

#: how often a run whose energy balance does not close is repeated with a refined step
MAX_STEP_HALVINGS = 2
#: RADAU5 is of order 5: halving its steps divides its local error by 2**5
_RADAU_TOLERANCE_FACTOR = 2.0**-5
#: integrator options that watch a run without changing it (the progress callback of the command line)
OBSERVING_OPTIONS = ("progress",)


def exudyn_settings(case) -> SolverSettings:
    """The Exudyn solver settings :func:`simulate` uses for ``case`` (also the benchmarks' baseline)."""
    step = dict(step_size=case.simulation.step_size, spectral_radius=case.simulation.spectral_radius)
    if case.kind == "gearshift":
        step["contact_step_size"] = case.simulation.contact_step_size
        # residuals are forces of ~1e3 N on stiffnesses of ~1e9 N/m: Exudyn's default absolute Newton
        # tolerance (1e-10) stalls at round-off and silently shrinks the step, so it is scaled to the problem
        absolute = 1e-6
        if case.pin.foundation == "hertz_line" or case.dog_teeth.contact == "kelvin_voigt":
            # modified Newton converges linearly on the stiffening Hertz connectors (a numerical Jacobian) and
            # on the compliant teeth (a Python law whose Jacobian is refreshed now and then); at 1e-6 it stops
            # early at the pin's flank strikes (measured, 2->3 harmonic on the Hertz law: peak pin force 1251 N
            # against RADAU5's 1057 N, energy balance 5.8e-3; at 1e-8: 1056.7 N, 7.8e-5) and lets the pin
            # chatter on its flank over a long fine stretch (3->4 constant speed, Kelvin-Voigt teeth: strikes
            # to 585 N where RADAU5 settles at 160 N; at 1e-8: 162 N)
            absolute = 1e-8
        return SolverSettings(**step, newton_relative_tolerance=1e-8, newton_absolute_tolerance=absolute)
    return SolverSettings(**step)


#: the steady step [ms] of the design studies' recipe (:func:`with_coarse_steady_step`)
STUDY_STEADY_STEP_MS = 0.1
#: the results whose change the recipe's accuracy is stated on (docs/gearshift.md)
STUDY_KEY_RESULTS = (
    "synchronization_time",
    "shift_time",
    "peak_pin_force",
    "peak_shift_force",
    "peak_strike_speed",
    "cam_work",
    "friction_work",
    "wear_total",
)


def with_coarse_steady_step(case, steady_step_ms: float = STUDY_STEADY_STEP_MS):
    """A robotized shift stepped at ``steady_step_ms`` [ms] except where a groove contact opens or closes.

    The design studies' recipe (docs/gearshift.md, "A coarse steady step for
    design studies"): ``simulation.step_size_ms`` becomes the steady step and
    ``simulation.contact_step_size_ms`` the case's finest step (its contact
    step if it has one, else its step), which the contact-driven step takes
    around every change of a flank contact. A study file gets the same from
    ``[fixed.simulation]``. The case's other values are kept.

    Raises
    ------
    ValueError
        If the case is not a robotized shift (only its model has the groove
        contacts the contact step follows).
    """
    if case.kind != "gearshift":
        raise ValueError(f"a coarse steady step needs a robotized shift (kind 'gearshift'), not kind {case.kind!r}")
    simulation = case.simulation
    fine = simulation.contact_step_size_ms or simulation.step_size_ms
    return case.updated({"simulation.step_size_ms": steady_step_ms, "simulation.contact_step_size_ms": fine})


def integrator_options(case, integrator: str, **options) -> dict:
    """The options :func:`simulate` hands to the integrator: the case's defaults, overridden by ``options``."""
    if integrator == "exudyn" and "settings" not in options:
        options["settings"] = exudyn_settings(case)
    if integrator == "radau" and case.kind == "gearshift":
        # a compliant tooth contact lasts ~0.5 ms, five samples of the output grid: its power is
        # integrated over every accepted step instead (measured: 3.2e-3 of the throughput missed otherwise)
        record_steps = case.dog_teeth.contact == "kelvin_voigt"
        options = {**reference_tolerances(case), "record_steps": record_steps, **options}
    return options


#: RADAU5's tolerances on a gearshift: rtol, atol on positions [m] and on velocities [m/s]. The pin deflects
#: ~1e-6 m; the unresolved pin modes' velocity noise need not be tracked (measured: 1909 instead of 26714
#: steps in phase I at a velocity atol of 1e-6 instead of 1e-9)
GEARSHIFT_REFERENCE_TOLERANCES = {"rtol": 1e-5, "atol": 1e-9, "velocity_atol": 1e-6}
#: the factor on those per synchronizer fidelity, with impulsive teeth: the loosest decade at which the
#: tolerance study (bench/radau_tolerance.py, docs/gearshift.md) found every shipped shift of that fidelity
#: accurate with a tenfold margin while the position tolerance stays a tenth of the pin's deflection or less
#: (simple: rtol 1e-3; the study found 1e-2 and 1e-1 accurate too, at position tolerances as large as the
#: deflection itself; detailed: rtol 1e-4, measured against rtol 1e-5: 1e-3 deviates by 0.26 %)
MEASURED_LOOSENING = {"simple": 1e2, "detailed": 1e1}
#: RADAU5's velocity atol [m/s] on a gearshift with impulsive teeth, both fidelities: the loosest decade at which
#: the velocity study (``bench/radau_tolerance.py --velocity-factors``, docs/gearshift.md) found every shipped
#: shift accurate with a tenfold margin at its rtol and position atol (times within 1.7e-4, peak pin force 3.0e-4;
#: 2.5-2.9x fewer steps than at the scaled 1e-4, 5.6x on the detailed shift against its 1e-5; at 1e-1 the 2->3
#: shift's times deviate by 1.8e-3, outside the margin). It sets the step after a strike, where the pin's
#: unresolved modes ring: their velocities need not be tracked, their displacements keep the position atol.
MEASURED_VELOCITY_ATOL = 1e-2
#: with compliant (Kelvin-Voigt) teeth: the factor on the whole tight set per synchronizer fidelity studied, the
#: loosest decade the rtol study (``bench/radau_tolerance.py --compliant-teeth``, docs/gearshift.md) found accurate
#: with a tenfold margin on every shipped shift made compliant (simple: at 100 the 3->4 cycloidal shift's balance
#: needs a refinement). The velocity atol stays scaled: a looser one met the criteria at 1e-3 m/s, but with the
#: 3->2 constant-speed balance at 9.0e-4 against the gate's 1e-3. The detailed synchronizer was not studied.
MEASURED_COMPLIANT_LOOSENING = {"simple": 1e1}


def reference_tolerances(case, measured_velocity_atol: bool = True) -> dict:
    """RADAU5's default tolerances for a gearshift ``case``.

    Where the studies measured them: with impulsive dog teeth :data:`GEARSHIFT_REFERENCE_TOLERANCES` times the
    :data:`MEASURED_LOOSENING` of the case's synchronizer fidelity, the velocity atol
    :data:`MEASURED_VELOCITY_ATOL`; with compliant (Kelvin-Voigt) teeth the tight set times
    :data:`MEASURED_COMPLIANT_LOOSENING`. ``measured_velocity_atol=False`` scales the velocity atol with the rest,
    for a run the velocity study did not cover: a disengaging stroke, whose unloaded pin strikes its flanks for
    ~11 us (measured on the 2->3 changes: its peak pin force moves by 0.4-0.9 % from 1e-4 to 1e-2 m/s, by 0.2-0.4 %
    from 1e-4 to 1e-5). A combination no study covered (compliant teeth on the detailed synchronizer) keeps the
    tight tolerances.
    """
    fidelity = case.synchronizer.fidelity
    impulsive = case.dog_teeth.contact == "impulse"
    factor = MEASURED_LOOSENING[fidelity] if impulsive else MEASURED_COMPLIANT_LOOSENING.get(fidelity, 1.0)
    tolerances = {name: value * factor for name, value in GEARSHIFT_REFERENCE_TOLERANCES.items()}
    if impulsive and measured_velocity_atol:
        tolerances["velocity_atol"] = MEASURED_VELOCITY_ATOL
    return tolerances


def integrator_settings(integrator: str, options: dict) -> dict:
    """The settings a run's numbers depend on, as summary.json records them (steps [s], tolerances).

    Exudyn: the step and the contact step (``None`` without one); RADAU5: rtol and the absolute tolerances
    on positions and velocities (``None``: the integrator's default, or ``atol`` for the velocities).
    """
    if integrator == "exudyn":
        settings = options["settings"]
        return {"step_size": settings.step_size, "contact_step_size": settings.contact_step_size}
    defaults = _radau_defaults()
    return {name: options.get(name, defaults[name]) for name in ("rtol", "atol", "velocity_atol")}


def _radau_defaults() -> dict:
    """The defaults of the RADAU5 integrator's keyword arguments."""
    return {name: parameter.default for name, parameter in inspect.signature(INTEGRATORS["radau"]).parameters.items()}


def refined_options(integrator: str, options: dict, halvings: int) -> dict:
    """``options`` with the step halved ``halvings`` times (RADAU5: the tolerances that correspond)."""
    if halvings == 0:
        return options
    if integrator == "exudyn":
        settings = options["settings"]
        return {**options, "settings": settings.halved(halvings)}
    defaults = _radau_defaults()
    factor = _RADAU_TOLERANCE_FACTOR**halvings
    refined = dict(options)
    for name in ("rtol", "atol", "velocity_atol"):
        value = options.get(name, defaults[name])
        if value is not None:
            refined[name] = value * factor
    return refined


@contextlib.contextmanager
def _failing_as(stage: str, time: float, what: str):
    """Numerical errors of the FE statics and laws (cam_fem, physics) become a :class:`SimulationError`."""
    try:
        yield
    except CaseError:
        raise  # bad input found while building: exit 2, not a failed run
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as error:
        raise SimulationError(stage, time, f"{what}: {error}") from error


def _first_non_finite(result) -> tuple[str, int] | None:
    """``(what, sample)`` of the first non-finite series sample, or of a summary value (the last sample), or None."""
    for name, values in result.series.items():
        values = np.asarray(values)
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            return f"the series {name}", int(np.flatnonzero(~np.isfinite(values))[0])
    for path, value in _numbers(result.metrics):
        if not math.isfinite(value):
            return f"the summary value {path}", len(result.time) - 1
    return None


def _numbers(value, path=""):
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _numbers(item, f"{path}.{key}" if path else str(key))
    elif isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            yield from _numbers(item, f"{path}[{index}]")
    elif isinstance(value, np.ndarray) and value.dtype.kind == "f":
        for item in value.ravel():
            yield path, float(item)
    elif isinstance(value, (float, np.floating)):
        yield path, float(value)


def _phase_at(result, time: float) -> str:
    names = result.history.phase_names()
    index = min(int(np.searchsorted(result.history.time, time)), len(names) - 1)
    return str(names[index])


def _with_partial_result(error: SimulationError, case, model, history, samples: int | None = None):
    """``error`` with its partial result (:func:`failed_result`) attached; a partial result that cannot
    be made is a note on the error, never a second error hiding the first."""
    try:
        error.result = failed_result(case, model, history, error, samples)
    except Exception as reason:  # the states near a failure may break a series: the failure itself must show
        error.add_note(f"no partial result: {type(reason).__name__}: {reason}")
    return error


#: the BLAS libraries found, and the number of imported modules when they were looked for (:func:`_one_blas_thread`)
_blas_libraries: tuple[ThreadpoolController | None, int] = (None, 0)


def _one_blas_thread():
    """A context that runs the BLAS libraries on one thread.

    Finding the loaded libraries takes ~1 ms (threadpoolctl walks every
    shared object of the process), a percent of a shift on the fast path:
    they are looked for again only when modules were imported since (a
    library such as scipy's BLAS is loaded by an import).
    """
    global _blas_libraries
    controller, modules = _blas_libraries
    if controller is None or modules != len(sys.modules):
        controller = ThreadpoolController()
        _blas_libraries = controller, len(sys.modules)
    return controller.limit(limits=1, user_api="blas")


def reproducing_command(case, integrator: str) -> str | None:
    """``exu-synchro run FILE --integrator NAME`` when the case is its file unchanged (same digest), else None."""
    source = case_source(case)
    unchanged = is_its_file_unchanged(case)
    if unchanged is None:  # not known without reading the file again
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the file's warnings were shown when it was read
                unchanged = case_sha256(load_case(source)) == case_sha256(case)
        except (CaseError, OSError, ValueError):  # built in Python, changed, or no longer readable
            return None
    return shlex.join(["exu-synchro", "run", source, "--integrator", integrator]) if unchanged else None


def simulate(case, integrator: str = "exudyn", **options):
    """Run a validated case with the named integrator and return its :class:`~exu_synchro.results.ShiftResult`.

    Parameters
    ----------
    case : SynchronizerCase or GearshiftCase
        From :func:`exu_synchro.load_case`.
    integrator : {"exudyn", "radau"}
        Exudyn generalized-alpha with located events (fast path) or scipy's
        RADAU5 on the constraint-reduced phases (reference).
    **options
        Passed to the integrator (e.g. ``settings`` for Exudyn, ``rtol`` for RADAU5).

    Raises
    ------
    SimulationError
        If the run fails, gives a non-finite number, or its energy balance
        does not close within the case's tolerance after
        :data:`MAX_STEP_HALVINGS` refinements (module docstring). Its
        ``result`` is the partial result (None when the model could not be built).
    """
    if integrator not in INTEGRATORS:
        raise ValueError(f"unknown integrator {integrator!r}; choose one of {tuple(INTEGRATORS)}")
    # integrator options the command line cannot give: no command reproduces the run
    changing = set(options) - set(OBSERVING_OPTIONS)
    command = None if changing else reproducing_command(case, integrator)
    # one BLAS thread: a multithreaded BLAS sums in an order that depends on the thread count
    try:
        with _one_blas_thread():
            result = _simulate_until_balanced(case, integrator, options)
    except SimulationError as error:
        if error.result is not None:
            error.result.command = command
        raise
    result.command = command
    return result


def _simulate_until_balanced(case, integrator: str, options: dict):
    """The runs of :func:`simulate`: refined until the energy balance closes (module docstring)."""
    tolerance = case.simulation.energy_balance_tolerance
    base_options = integrator_options(case, integrator, **options)
    for halvings in range(MAX_STEP_HALVINGS + 1):
        with _failing_as("set-up", 0.0, "the model cannot be built"):
            model = build_model(case)  # a built model keeps its run state: one model per integration
        run_options = refined_options(integrator, base_options, halvings)
        try:
            with failures_carry_history():
                history = integrate(model, integrator, **run_options)
        except SimulationError as error:
            if error.history is not None:
                _with_partial_result(error, case, model, error.history)
            raise
        try:
            with _failing_as("evaluation", float(history.time[-1]), "the results cannot be evaluated"):
                result = RESULTS[case.kind](case, model, history)
        except SimulationError as error:
            _with_partial_result(error, case, model, history)
            raise
        non_finite = _first_non_finite(result)
        if non_finite is not None:
            what, sample = non_finite
            time = float(result.time[sample])
            failure = SimulationError(
                _phase_at(result, time),
                time,
                f"{what} is not finite (an input at the edge of its range, or a law evaluated outside its domain)",
            )
            raise _with_partial_result(failure, case, model, history, sample)
        error = result.metrics["energy_balance_error"]
        if error <= tolerance:
            result.metrics["step_halvings"] = halvings
            result.metrics["integrator_settings"] = integrator_settings(integrator, run_options)
            return result
    phase, start, residual = largest_phase_residual(model, history)
    refinement = "step" if integrator == "exudyn" else "RADAU5 tolerances (as for a halved step)"
    failure = SimulationError(
        phase,
        start,
        f"the energy balance does not close: error {error:.2e} > simulation.energy_balance_tolerance "
        f"{tolerance:g} with the {refinement} halved {MAX_STEP_HALVINGS} times; {residual:.3g} J of the "
        f"residual opened in phase {phase} (a stiff contact or impact not resolved by the step: try a "
        "smaller simulation.step_size_ms or less numerical damping)",
    )
    raise _with_partial_result(failure, case, model, history)
