"""Benchmark: wall time of the default synchronizer case against two bare Exudyn models.

Both baselines are the same Exudyn system (node, mass matrix, constraint
objects, the compiled laws' items, same step size and solver settings) run by
Exudyn's own loop without any Python callback, in the same process, timed in
turn with the fast path:

- ``bare``: Exudyn's ``SolveDynamic`` over the shift time with no phase
  entered: the constraints are off and no force law acts;
- ``bare phases``: the phases of the fast path's run in turn, each over its
  span with its own items on (constraints, compiled laws, the sleeve speed's
  compiled offset: the sleeve turns), and no Python: no event, no velocity
  jump, Exudyn's own Jacobian (:meth:`ExudynSystem.solve_phases_bare`). It
  takes the same number of steps.

The issue-11 target (within 3x) is read against ``bare phases``: it has the
same items, as the issue's definition of a bare model asks. The ratio then says
what the phase machine, the event location, the per-step observer (record,
events, snapshot) and the Python Jacobian at Newton's refreshes cost.

    python bench/synchronizer.py [--repeat N] [--cpu]
"""

import argparse
import time
from pathlib import Path

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import best_of, print_table, time_paths

from exu_synchro import simulate
from exu_synchro.models.synchronizer import build_synchronizer_model
from exu_synchro.simulation import exudyn_settings
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

CASE = Path(__file__).resolve().parents[1] / "cases" / "generic_synchronizer.toml"
LABELS = {
    "bare": "bare Exudyn, no phase (no laws)",
    "bare_phases": "bare Exudyn, phases' items",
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
    spans = [(record.name, record.start, record.end) for record in result.history.phases]
    settings = exudyn_settings(case)
    phase_steps = []

    def bare_phases():
        system = ExudynSystem(build_synchronizer_model(case), settings, with_user_function=False)
        phase_steps.append(system.solve_phases_bare(spans))

    timings["bare_phases"], fast = best_of(repeat, bare_phases, lambda: simulate(case), clock=clock)
    timings["exudyn"] = min(timings["exudyn"], fast)
    print(
        f"default case: {case.name}, {result.metrics['shift_time'] * 1e3:.1f} ms simulated, "
        f"{result.metrics['steps']} steps (bare model: {bare_steps}, bare phases: {phase_steps[-1]})"
    )
    print_table(LABELS, timings)
    fast, bare = timings["exudyn"][0], timings["bare_phases"][0]
    print(
        f"targets: default case under 0.3 s {'met' if fast < 0.3 else 'NOT met'}; "
        f"within 3x of the bare phases (issue 11) {'met' if fast < 3.0 * bare else 'NOT met'} "
        f"({fast / bare:.2f}x)"
    )


if __name__ == "__main__":
    main()
