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

    OPENBLAS_NUM_THREADS=1 python bench/radau_tolerance.py [--cases NAME ...] [--factors F ...]
"""

import argparse
import time
import warnings
from pathlib import Path
from typing import NamedTuple

from exu_synchro import load_case, simulate
from exu_synchro.simulation import GEARSHIFT_REFERENCE_TOLERANCES, reference_tolerances

CASES = Path(__file__).resolve().parents[1] / "cases"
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


def run(case, factor: float) -> Run:
    """RADAU5 on ``case`` at the tight gearshift tolerances times ``factor``."""
    options = {name: value * factor for name, value in GEARSHIFT_REFERENCE_TOLERANCES.items()}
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=DEFAULT_CASES)
    parser.add_argument("--factors", nargs="+", type=float, default=(10.0, 100.0, 1000.0))
    arguments = parser.parse_args()
    accurate_everywhere = dict.fromkeys(arguments.factors, True)
    with_margin_everywhere = dict.fromkeys(arguments.factors, True)
    rtol = GEARSHIFT_REFERENCE_TOLERANCES["rtol"]
    print(
        f"{'case':<34}{'rtol':>7}{'wall s':>9}{'steps':>8}{'halvings':>9}{'energy':>10}{'times':>10}"
        f"{'peak force':>12}  accurate  margin  worst other summary value"
    )
    default_factors = set()
    for name in arguments.cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = load_case(CASES / f"{name}.toml")
        default_factors.add(reference_tolerances(case)["rtol"] / rtol)
        tight = run(case, TIGHT_FACTOR)
        print(
            f"{name:<34}{rtol * TIGHT_FACTOR:7.0e}{tight.wall:9.2f}{tight.steps:8d}{tight.halvings:9d}"
            f"{tight.energy_balance_error:10.1e}  (tight)"
        )
        for factor in arguments.factors:
            candidate = run(case, factor)
            time_error, force_error, worst, worst_error = deviations(candidate, tight)
            closed = candidate.halvings == 0
            accurate = time_error <= TIME_TOLERANCE and force_error <= FORCE_TOLERANCE and closed
            margin = time_error <= TIME_TOLERANCE / MARGIN and force_error <= FORCE_TOLERANCE / MARGIN and closed
            accurate_everywhere[factor] &= accurate
            with_margin_everywhere[factor] &= margin
            print(
                f"{'':<34}{rtol * factor:7.0e}{candidate.wall:9.2f}{candidate.steps:8d}{candidate.halvings:9d}"
                f"{candidate.energy_balance_error:10.1e}{time_error:10.1e}{force_error:12.1e}"
                f"  {'yes' if accurate else 'NO':<8}  {'yes' if margin else 'NO':<6}  {worst} {worst_error:.1e}"
            )
    for label, verdicts in (
        ("accurate", accurate_everywhere),
        ("accurate with a tenfold margin", with_margin_everywhere),
    ):
        loosest = loosest_factor(verdicts)
        print(
            f"loosest {label} on every case: "
            + (f"rtol {rtol * loosest:.0e} (factor {loosest:g})" if loosest else "none of the factors")
        )
    print("the cases' default tolerances use factor " + ", ".join(f"{factor:g}" for factor in sorted(default_factors)))


if __name__ == "__main__":
    main()
