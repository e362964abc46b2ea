"""Benchmark: where a robotized shift's fast path spends the time its bare Exudyn model does not (issue 11).

    OPENBLAS_NUM_THREADS=1 python bench/overhead.py [--repeat N] [--all | --cases GLOB]

Issue 11 asks every shipped shift's fast path (``simulate(case)``) to take at
most 1.5x the time of its bare Exudyn model (``bench/shift.py``: the same
items and steps, Exudyn's own loop, no Python). This script says what the
difference is made of. For each case it first times the bare model and the
fast path in turn (CPU time, best of ``--repeat``), as ``shift.py`` does. It
then runs the fast path ``--repeat`` more times with a timer around each of
its parts that the bare model does not have, and prints each part's exclusive
time (a part called inside another counts for itself only):

- ``per-step observer``: the Python that looks at every step from Exudyn's
  PostStep function (``exudyn_loop._accept_step``: the state read, the event
  functions and their test, the record);
- ``event location``: the regula-falsi trials that bracket a switch
  (``exudyn_loop._locate``);
- ``ramp-up``: the short first steps of a phase with impacts
  (``exudyn_loop._ramp_up``);
- ``history``: the recorded samples stacked and their powers integrated
  (``Recorder.history``);
- ``results``: the series, wear, summary and energy balance of
  ``simulate`` beyond the integration (the whole run less the model, the
  integration and the parts above);
- ``stepping and the rest``: what remains of the integration, Exudyn's own
  steps (C++) first.

Building the model and its Exudyn system is in both paths and is printed for
reference. The timers cost about half a microsecond a call, so the
instrumented run is a few per cent slower than the plain one (both totals
are printed; the plain ones are CPU times, the instrumented run and its parts
are timed by the wall clock, whose reads cost no system call). The last
line of each case gives the ratio the fast path would have to its bare model
with a free per-step observer, and with free history and results on top: the
bounds of what a leaner observer or a leaner result evaluation can do for the
target.
"""

import argparse
import time
import warnings
from time import perf_counter_ns

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import CASES, bare_run, best_of, cases_matching

import exu_synchro.simulation as simulation
from exu_synchro import load_case
from exu_synchro.models.gearshift import build_gearshift_model
from exu_synchro.solvers import exudyn_loop, history
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

CASE = CASES / "robotized_2to3_cycloidal.toml"
#: (owner, attribute, part) of every timed part
PARTS = (
    (simulation, "build_model", "model"),
    (ExudynSystem, "__init__", "Exudyn system"),
    (exudyn_loop, "_accept_step", "per-step observer"),
    (exudyn_loop, "_locate", "event location"),
    (exudyn_loop, "_ramp_up", "ramp-up"),
    (history.Recorder, "history", "history"),
    (simulation, "integrate", "integration"),
)


class _ExclusiveTimers:
    """Timers around functions; a timed call inside another is taken off the outer one's time."""

    def __init__(self):
        self.totals, self._stack = {}, []

    def wrap(self, function, part):
        def timed(*args, **kwargs):
            self._stack.append(0)
            start = perf_counter_ns()
            try:
                return function(*args, **kwargs)
            finally:
                elapsed = perf_counter_ns() - start
                inner = self._stack.pop()
                self.totals[part] = self.totals.get(part, 0) + elapsed - inner
                if self._stack:
                    self._stack[-1] += elapsed

        return timed


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9)
    parser.add_argument("--all", action="store_true", help="every shipped robotized case")
    parser.add_argument("--cases", help="glob of shipped cases (e.g. 'robotized_3to2_*.toml')")
    arguments = parser.parse_args()
    pattern = arguments.cases or ("robotized_*.toml" if arguments.all else None)
    for path in cases_matching(parser, pattern) if pattern else [CASE]:
        report(path, arguments.repeat)


def report(path, repeat):
    """Time one case plainly and by parts; print the parts and the bounds."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(path)
    shift_time = simulation.simulate(case).metrics["shift_time"]
    (bare, _), (fast, _) = best_of(
        repeat,
        lambda: bare_run(case, build_gearshift_model, shift_time),
        lambda: simulation.simulate(case),
        clock=time.process_time,
    )
    timers = _ExclusiveTimers()
    originals = [(owner, name, getattr(owner, name)) for owner, name, _ in PARTS]
    for (owner, name, part), (_, _, function) in zip(PARTS, originals):
        setattr(owner, name, timers.wrap(function, part))
    try:
        # the parts' clock (the wall: a CPU-time read costs a system call, twice a step)
        start = perf_counter_ns()
        for _ in range(repeat):
            simulation.simulate(case)
        instrumented = (perf_counter_ns() - start) / repeat * 1e-9
    finally:
        for owner, name, function in originals:
            setattr(owner, name, function)
    parts = {part: total / repeat * 1e-9 for part, total in timers.totals.items()}
    parts["stepping and the rest"] = parts.pop("integration")
    timed = sum(parts.values())
    parts["results"] = max(instrumented - timed, 0.0)
    print(
        f"{case.name}: bare {bare * 1e3:.1f} ms, fast path {fast * 1e3:.1f} ms ({fast / bare:.2f}x), "
        f"instrumented {instrumented * 1e3:.1f} ms"
    )
    print(f"  {'part':<26}{'ms':>8}{'of bare':>9}")
    for part in (
        "model",
        "Exudyn system",
        "stepping and the rest",
        "per-step observer",
        "event location",
        "ramp-up",
        "history",
        "results",
    ):
        print(f"  {part:<26}{parts.get(part, 0.0) * 1e3:8.2f}{parts.get(part, 0.0) / bare:9.2f}")
    observer = parts.get("per-step observer", 0.0)
    evaluation = parts.get("history", 0.0) + parts["results"]
    print(
        f"  bounds: with a free observer {(fast - observer) / bare:.2f}x; "
        f"with free history and results too {(fast - observer - evaluation) / bare:.2f}x (target 1.5x)"
    )


if __name__ == "__main__":
    main()
