"""Benchmark: the shipped robotized cases at a coarse steady step, the contact step where the pin's contacts change.

A design study runs thousands of shifts; most of a shift's steps are spent
where nothing changes fast (the free push and the synchronization, the pin
resting on a flank). The contact-driven step (``simulation.contact_step_size_ms``,
:mod:`exu_synchro.solvers.contact_steps`) takes a fine step only where a
groove contact opens or closes. This script runs every shipped robotized case
twice, in turn in one process:

- as shipped;
- with ``simulation.step_size_ms`` set to ``--steady`` (default 0.1 ms, the
  design studies' recipe: ``exu_synchro.simulation.with_coarse_steady_step``)
  and ``simulation.contact_step_size_ms`` to the case's finest step (its
  contact step if it has one, else its step size).

It prints the steps, the time ratio and, for the key results, the largest
relative change against the shipped run, and the energy balance of both. The
ring-contact pin force is printed apart: it is one sample of the pin force
at the ring contact, where the pin rings, and moves by 2 % between 0.05 and
0.025 ms on the shipped 2->3 cycloidal case already.

    OPENBLAS_NUM_THREADS=1 python bench/steady_step.py [--steady MS] [--repeat N] [--cases GLOB] [--cpu]
"""

import argparse
import time
import warnings

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import best_of, cases_matching

from exu_synchro import load_case, simulate
from exu_synchro.simulation import STUDY_KEY_RESULTS, STUDY_STEADY_STEP_MS, with_coarse_steady_step


def largest_change(shipped: dict, other: dict) -> tuple[str, float]:
    """The key result (``STUDY_KEY_RESULTS``) that moved most, and its relative change."""
    changes = {key: abs(other[key] - shipped[key]) / abs(shipped[key]) for key in STUDY_KEY_RESULTS if shipped[key]}
    key = max(changes, key=changes.get)
    return key, changes[key]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steady", type=float, default=STUDY_STEADY_STEP_MS, help=f"steady step [ms] (default {STUDY_STEADY_STEP_MS})"
    )
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--cases", default="robotized_*.toml", help="glob of the shipped cases to run")
    parser.add_argument("--cpu", action="store_true", help="time this process's CPU, not the wall (shared machine)")
    arguments = parser.parse_args()
    clock = time.process_time if arguments.cpu else time.perf_counter
    paths = cases_matching(parser, arguments.cases)
    print(
        f"steady step {arguments.steady:g} ms; times are {'CPU' if arguments.cpu else 'wall'} seconds, best of "
        f"{arguments.repeat}"
    )
    print(
        f"{'case':<36}{'steps':>12}{'shipped s':>11}{'coarse s':>10}{'speed-up':>10}"
        f"{'largest change':>38}{'ring force':>12}{'energy balance':>22}"
    )
    for path in paths:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = load_case(path)
        other = with_coarse_steady_step(case, arguments.steady)
        shipped_result, coarse_result = simulate(case), simulate(other)
        (shipped_time, _), (coarse_time, _) = best_of(
            arguments.repeat, lambda case=case: simulate(case), lambda other=other: simulate(other), clock=clock
        )
        shipped, changed = shipped_result.metrics, coarse_result.metrics
        key, change = largest_change(shipped, changed)
        ring = (changed["pin_force_at_ring_contact"] - shipped["pin_force_at_ring_contact"]) / abs(
            shipped["pin_force_at_ring_contact"]
        )
        print(
            f"{case.name:<36}{shipped['steps']:>6}/{changed['steps']:<5}{shipped_time:11.3f}{coarse_time:10.3f}"
            f"{shipped_time / coarse_time:9.2f}x{key:>27} {change:9.1e}{ring:+12.1e}"
            f"{shipped['energy_balance_error']:11.1e}/{changed['energy_balance_error']:.1e}"
        )


if __name__ == "__main__":
    main()
