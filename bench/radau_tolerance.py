"""Tolerance study of the RADAU5 reference on the gearshift cases: are its default tolerances the loosest accurate?

Each case runs with the tight gearshift tolerances of
``exu_synchro.simulation.GEARSHIFT_REFERENCE_TOLERANCES`` (rtol 1e-5, atol
1e-9 on positions, 1e-6 on velocities) scaled together by a factor (as a step
halving scales them), and against a tight run (factor 0.1). A run is accurate
when its event times (end of the first phase, synchronization, end of the shift) are
within 0.5 % and its peak pin force within 2 % of the tight run's (the
agreement the tests ask of the fast path against the reference), and its
energy balance closes at the requested tolerances (``simulate`` refines a run
whose balance stays open, as for a halved step: such a run reports the refined
run's numbers, so it does not count as accurate at the requested ones). It
keeps a tenfold margin when its deviations are within a tenth of those: a
reference that checks the fast path to 0.5 % must itself be well inside it.
The study prints per factor the wall time, the steps, the halvings, the energy
balance error, the worst deviations and the summary value that moved most,
and names the loosest factor accurate on every case, with and without the
margin, and the factor the case's default tolerances use
(``exu_synchro.simulation.reference_tolerances``).

``--velocity-factors`` studies the velocity tolerance on its own (it sets
the step in the strikes, where the pin's unresolved modes ring): each case at
its default rtol and position atol, the velocity atol the tight set's (1e-6
m/s) times each factor, judged by the same criteria against the same tight
run. ``--tight-factor 1`` compares with the tight set itself (the detailed
case: its run at 0.1 takes over 9 minutes). ``--compliant-teeth`` runs every
case with compliant (Kelvin-Voigt) dog teeth instead of its impulsive ones.

    OPENBLAS_NUM_THREADS=1 python bench/radau_tolerance.py [--cases NAME ...] [--factors F ...]
        [--velocity-factors F ...] [--tight-factor F] [--compliant-teeth]
"""

import argparse
import time
import warnings
from typing import NamedTuple

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import CASES

from exu_synchro import load_case, simulate
from exu_synchro.simulation import GEARSHIFT_REFERENCE_TOLERANCES, reference_tolerances

DEFAULT_CASES = ("robotized_2to3_cycloidal", "robotized_1to2_cycloidal", "robotized_3to4_cycloidal")
TIGHT_FACTOR = 1e-1
TIME_TOLERANCE, FORCE_TOLERANCE = 5e-3, 2e-2
MARGIN = 10.0


#: summary values that are not results of the motion (or that the table shows in columns of their own)
NOT_COMPARED = {"wall_time", "steps", "step_halvings", "energy_balance_error"}


class Run(NamedTuple):
    """One RADAU5 run of the study: its cost, its energy balance and the values the criteria compare."""

    wall: float
    steps: int
    halvings: int
    energy_balance_error: float
    event_times: tuple
    peak_pin_force: float
    metrics: dict


def scaled(factor: float) -> dict:
    """The tight gearshift tolerances times ``factor``."""
    return {name: value * factor for name, value in GEARSHIFT_REFERENCE_TOLERANCES.items()}


def run(case, options: dict) -> Run:
    """RADAU5 on ``case`` at the tolerances ``options`` (rtol, atol, velocity_atol)."""
    start = time.perf_counter()
    result = simulate(case, "radau", **options)
    wall = time.perf_counter() - start
    metrics = result.metrics
    # the end of the first phase: ring contact (lumped synchronizer), the end of the first film phase (detailed)
    first_event = result.history.phases[0].end
    return Run(
        wall,
        metrics["steps"],
        metrics["step_halvings"],
        metrics["energy_balance_error"],
        (first_event, metrics["synchronization_time"], metrics["shift_time"]),
        metrics["peak_pin_force"],
        metrics,
    )


def deviations(candidate: Run, tight: Run) -> tuple[float, float, str, float]:
    """Worst relative deviations from the tight run: event times, peak pin force, and (name, value) of the
    worst other scalar of the summary (for information: the criteria are the first two)."""
    time_error = max(abs(a - b) / b for a, b in zip(candidate.event_times, tight.event_times))
    force_error = abs(candidate.peak_pin_force - tight.peak_pin_force) / tight.peak_pin_force
    others = {
        name: abs(candidate.metrics[name] - value) / abs(value)
        for name, value in tight.metrics.items()
        if name not in NOT_COMPARED and isinstance(value, float) and value != 0.0 and name in candidate.metrics
    }
    worst = max(others, key=others.get)
    return time_error, force_error, worst, others[worst]


def loosest_factor(verdicts: dict) -> float | None:
    """The loosest factor that, like every tighter one, has a true verdict."""
    loosest = None
    for factor in sorted(verdicts):
        if not verdicts[factor]:
            break
        loosest = factor
    return loosest


def verdicts(candidate: Run, tight: Run) -> tuple[bool, bool, str]:
    """Whether ``candidate`` is accurate, whether with the tenfold margin, and its table columns."""
    time_error, force_error, worst, worst_error = deviations(candidate, tight)
    closed = candidate.halvings == 0
    accurate = time_error <= TIME_TOLERANCE and force_error <= FORCE_TOLERANCE and closed
    margin = time_error <= TIME_TOLERANCE / MARGIN and force_error <= FORCE_TOLERANCE / MARGIN and closed
    columns = (
        f"{candidate.wall:9.2f}{candidate.steps:8d}{candidate.halvings:9d}{candidate.energy_balance_error:10.1e}"
        f"{time_error:10.1e}{force_error:12.1e}  {'yes' if accurate else 'NO':<8}  {'yes' if margin else 'NO':<6}  "
        f"{worst} {worst_error:.1e}"
    )
    return accurate, margin, columns


def study(cases: dict, tight_factor: float, candidates) -> dict:
    """Run every case (name -> case) tight and at each candidate; ``candidates(case)`` gives ``{label: options}``.

    Prints one row per run; returns ``{label: (accurate on every case, with the margin on every case)}``.
    """
    everywhere = {}
    tight_options = scaled(tight_factor)
    for name, case in cases.items():
        tight = run(case, tight_options)
        print(
            f"{name:<34}{tight_options['rtol']:7.0e}{tight_options['velocity_atol']:8.0e}{tight.wall:9.2f}"
            f"{tight.steps:8d}{tight.halvings:9d}{tight.energy_balance_error:10.1e}  (compared with)"
        )
        for label, options in candidates(case).items():
            accurate, margin, columns = verdicts(run(case, options), tight)
            print(f"{'':<34}{options['rtol']:7.0e}{options['velocity_atol']:8.0e}{columns}")
            both = everywhere.get(label, (True, True))
            everywhere[label] = (both[0] and accurate, both[1] and margin)
    return everywhere


def print_loosest(everywhere: dict, describe):
    """The loosest candidate accurate on every case (as every tighter one), with and without the margin."""
    for label, column in (("accurate", 0), ("accurate with a tenfold margin", 1)):
        loosest = loosest_factor({factor: verdict[column] for factor, verdict in everywhere.items()})
        print(f"loosest {label} on every case: " + (describe(loosest) if loosest else "none of the factors"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=DEFAULT_CASES)
    parser.add_argument("--factors", nargs="+", type=float, default=(10.0, 100.0, 1000.0))
    parser.add_argument(
        "--velocity-factors",
        nargs="+",
        type=float,
        help="study the velocity tolerance instead: each case at its default rtol and position atol, the velocity "
        "atol the tight set's times each factor",
    )
    parser.add_argument(
        "--compliant-teeth",
        action="store_true",
        help="every case with compliant (Kelvin-Voigt) dog teeth instead of its impulsive ones",
    )
    parser.add_argument(
        "--tight-factor",
        type=float,
        default=TIGHT_FACTOR,
        help=f"the run compared with: the tight set times this (default {TIGHT_FACTOR:g}; 1 for the detailed case, "
        "whose run at 0.1 takes over 9 minutes)",
    )
    arguments = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cases = {name: load_case(CASES / f"{name}.toml") for name in arguments.cases}
        if arguments.compliant_teeth:
            cases = {name: case.updated({"dog_teeth.contact": "kelvin_voigt"}) for name, case in cases.items()}
    rtol, velocity_atol = GEARSHIFT_REFERENCE_TOLERANCES["rtol"], GEARSHIFT_REFERENCE_TOLERANCES["velocity_atol"]
    print(
        f"{'case':<34}{'rtol':>7}{'v atol':>8}{'wall s':>9}{'steps':>8}{'halvings':>9}{'energy':>10}{'times':>10}"
        f"{'peak force':>12}  accurate  margin  worst other summary value"
    )
    if arguments.velocity_factors:

        def candidates(case):
            defaults = reference_tolerances(case)
            return {
                factor: {**defaults, "velocity_atol": velocity_atol * factor} for factor in arguments.velocity_factors
            }

        everywhere = study(cases, arguments.tight_factor, candidates)
        print_loosest(everywhere, lambda factor: f"velocity atol {velocity_atol * factor:.0e} m/s (factor {factor:g})")
        return
    everywhere = study(
        cases, arguments.tight_factor, lambda case: {factor: scaled(factor) for factor in arguments.factors}
    )
    print_loosest(everywhere, lambda factor: f"rtol {rtol * factor:.0e} (factor {factor:g})")
    default_factors = {reference_tolerances(case)["rtol"] / rtol for case in cases.values()}
    print("the cases' default tolerances use factor " + ", ".join(f"{factor:g}" for factor in sorted(default_factors)))


if __name__ == "__main__":
    main()
