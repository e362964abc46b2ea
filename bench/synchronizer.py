"""Benchmark: wall time of the default synchronizer case against a bare Exudyn model.

The baseline is the same Exudyn system (node, mass matrix, all constraint
objects, same step count and solver settings) run by Exudyn's own
``SolveDynamic`` without any Python user function, in the same process, timed
in turn with the fast path. The ratio says what the phase machine, event
location and per-step bookkeeping cost: the force laws run compiled in every
phase (no Python force callback; Python computes the Jacobian only when Newton
refreshes it, about 50 times a run), so the fast path's Python work is its
per-step observer (record, events) and the offsets of the prescribed motions.

    python bench/synchronizer.py [--repeat N] [--cpu]
"""

import argparse
import time
from pathlib import Path

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import print_table, time_paths

from exu_synchro.models.synchronizer import build_synchronizer_model

CASE = Path(__file__).resolve().parents[1] / "cases" / "generic_synchronizer.toml"
LABELS = {
    "bare": "bare Exudyn (no Python callbacks)",
    "exudyn": "exudyn: phases + events + laws",
    "radau": "radau (RADAU5 reference)",
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", action="store_true", help="time this process's CPU, not the wall (shared machine)")
    parser.add_argument("--repeat", type=int, default=5)
    arguments = parser.parse_args()
    clock = time.process_time if arguments.cpu else time.perf_counter
    repeat = arguments.repeat
    case, result, timings, bare_steps = time_paths(CASE, build_synchronizer_model, repeat, max(1, repeat // 2), clock)
    print(
        f"default case: {case.name}, {result.metrics['shift_time'] * 1e3:.1f} ms simulated, "
        f"{result.metrics['steps']} steps (bare model: {bare_steps})"
    )
    print_table(LABELS, timings)
    fast, bare = timings["exudyn"][0], timings["bare"][0]
    print(
        f"targets: default case under 0.3 s {'met' if fast < 0.3 else 'NOT met'}; "
        f"within 3x of the bare model (issue 11) {'met' if fast < 3.0 * bare else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
