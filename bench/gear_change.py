"""Benchmark: the 1->2->...->6 run on the barrel cam against five single engagement strokes (issue 16).

Times in turn, in one process (``--cpu``: this process's CPU time, every path on one thread):

- the whole 1->6 run of ``cases/drum_six_speed_cycloidal.toml`` as shipped: the disengaging strokes at
  0.05 ms with every flank strike at the 0.01 ms contact step (``exu_synchro/solvers/contact_steps.py``);
- the same run with the disengaging strokes at the contact step throughout (the former fixed step);
- the five engagement strokes of the run, each simulated alone (``simulate`` of its gearshift case).

Prints the times and the ratios to the five strokes (issue 16 asks under 5) and the steps of each
disengaging stroke.

    OPENBLAS_NUM_THREADS=1 python bench/gear_change.py [--repeat N] [--cpu]
"""

import argparse
import time
import warnings
from pathlib import Path

from _timing import best_of

from exu_synchro import load_case, simulate
from exu_synchro.gear_change import run_gear_change

CASE = Path(__file__).resolve().parents[1] / "cases" / "drum_six_speed_cycloidal.toml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", action="store_true", help="time this process's CPU, not the wall (shared machine)")
    parser.add_argument("--repeat", type=int, default=2)
    arguments = parser.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        shipped = load_case(CASE)
    steps = shipped.disengagement
    fixed = shipped.updated(
        {"disengagement.step_size_ms": steps.contact_step_size_ms, "disengagement.contact_step_size_ms": None}
    )
    runs = {}

    def whole(case, key):
        runs[key] = run_gear_change(case)

    # the engagement strokes' cases come from one untimed run, which also warms imports and caches up
    strokes = [change.into.case for change in run_gear_change(shipped).changes]
    timings = best_of(
        arguments.repeat,
        lambda: whole(shipped, "contact"),
        lambda: whole(fixed, "fixed"),
        lambda: [simulate(case) for case in strokes],
        clock=time.process_time if arguments.cpu else time.perf_counter,
    )
    (contact, _), (fixed_step, _), (five, _) = timings
    print(f"{'path':<58}{'best s':>8}{'ratio':>8}")
    rows = (
        ("1->6, disengaging strokes on the contact-driven step", contact),
        (f"1->6, disengaging strokes at {steps.contact_step_size_ms:g} ms throughout", fixed_step),
        ("five single engagement strokes", five),
    )
    for label, seconds in rows:
        print(f"{label:<58}{seconds:8.2f}{seconds / five:8.2f}")
    for key, label in (("contact", "contact-driven"), ("fixed", "fixed")):
        counts = [change.out.history.steps for change in runs[key].changes]
        print(f"disengaging steps, {label}: {counts}")
    print(f"target: the 1->6 run under 5x five engagement strokes {'met' if contact < 5.0 * five else 'NOT met'}")


if __name__ == "__main__":
    main()
