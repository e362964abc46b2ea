"""Tolerance study of the RADAU5 reference on the gearshift cases: is the default rtol the loosest that is accurate?

Each case runs with the default gearshift tolerances of
``exu_synchro.simulation.integrator_options`` (rtol 1e-5, atol 1e-9 on
positions, 1e-6 on velocities) scaled together by a factor (as a step halving
scales them), and against a tight run (factor 0.1). A run is accurate when
its event times (ring contact, synchronization, end of the shift) are within
0.5 % and its peak pin force within 2 % of the tight run's, and its energy
balance closes at the requested tolerances (``simulate`` refines a run whose
balance stays open, as for a halved step: such a run reports the refined
run's numbers, so it does not count as accurate at the requested ones). The
study prints per factor the wall time, the steps, the halvings, the energy
balance error and the worst deviations, and names the loosest factor accurate
on every case.

    OPENBLAS_NUM_THREADS=1 python bench/radau_tolerance.py [--cases NAME ...] [--factors F ...]
"""

import argparse
import time
import warnings
from pathlib import Path
from typing import NamedTuple

from exu_synchro import load_case, simulate
from exu_synchro.simulation import integrator_options

CASES = Path(__file__).resolve().parents[1] / "cases"
DEFAULT_CASES = ("robotized_2to3_cycloidal", "robotized_1to2_cycloidal", "robotized_3to4_cycloidal")
TIGHT_FACTOR = 1e-1
TIME_TOLERANCE, FORCE_TOLERANCE = 5e-3, 2e-2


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
    """RADAU5 on ``case`` at the default tolerances times ``factor``."""
    defaults = integrator_options(case, "radau")
    options = {name: defaults[name] * factor for name in ("rtol", "atol", "velocity_atol")}
    start = time.perf_counter()
    result = simulate(case, "radau", **options)
    wall = time.perf_counter() - start
    metrics = result.metrics
    ring = next(record.end for record in result.history.phases if record.name == "I")
    return Run(
        wall,
        metrics["steps"],
        metrics["step_halvings"],
        metrics["energy_balance_error"],
        (ring, metrics["synchronization_time"], metrics["shift_time"]),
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", nargs="+", default=DEFAULT_CASES)
    parser.add_argument("--factors", nargs="+", type=float, default=(30.0, 10.0, 3.0, 1.0))
    arguments = parser.parse_args()
    accurate_everywhere = dict.fromkeys(arguments.factors, True)
    print(
        f"{'case':<30}{'rtol':>9}{'wall s':>9}{'steps':>8}{'halvings':>9}{'energy':>10}{'times':>10}"
        f"{'peak force':>12}  accurate  worst other summary value"
    )
    for name in arguments.cases:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = load_case(CASES / f"{name}.toml")
        rtol = integrator_options(case, "radau")["rtol"]
        tight = run(case, TIGHT_FACTOR)
        print(
            f"{name:<30}{rtol * TIGHT_FACTOR:9.0e}{tight.wall:9.2f}{tight.steps:8d}{tight.halvings:9d}"
            f"{tight.energy_balance_error:10.1e}  (tight)"
        )
        for factor in arguments.factors:
            candidate = run(case, factor)
            time_error, force_error, worst, worst_error = deviations(candidate, tight)
            accurate = time_error <= TIME_TOLERANCE and force_error <= FORCE_TOLERANCE and candidate.halvings == 0
            accurate_everywhere[factor] &= accurate
            print(
                f"{'':<30}{rtol * factor:9.0e}{candidate.wall:9.2f}{candidate.steps:8d}{candidate.halvings:9d}"
                f"{candidate.energy_balance_error:10.1e}{time_error:10.1e}{force_error:12.1e}"
                f"  {'yes' if accurate else 'NO ':<8}  {worst} {worst_error:.1e}"
            )
    # the loosest factor that, like every tighter one, is accurate on every case
    loosest = None
    for factor in sorted(accurate_everywhere):
        if not accurate_everywhere[factor]:
            break
        loosest = factor
    print(
        "loosest accurate on every case: "
        + (f"rtol {rtol * loosest:.0e} (factor {loosest:g} of the default)" if loosest else "none")
    )


if __name__ == "__main__":
    main()
