"""Benchmark: where a robotized shift's fast path spends the time its bare Exudyn model does not (issue 11).

    OPENBLAS_NUM_THREADS=1 python bench/overhead.py [--repeat N] [--all | --cases GLOB]

Issue 11 asks every shipped shift's fast path (``simulate(case)``) to take at
most 1.5x the time of its bare Exudyn model (``bench/shift.py``: the same
items and steps, Exudyn's own loop, no Python). This script says what the
difference is made of. For each case it runs ``--repeat`` rounds, each of
the bare model, the fast path and the fast path again with a timer around
each of its parts that the bare model does not have, and prints the medians
of the rounds (the wall clock throughout: the machine's changes of speed move
the three alike, and a wall-clock read costs no system call, twice a step).
A part's time is exclusive (a part called inside another counts for itself
only):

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
instrumented run is a few per cent slower than the plain one (both are
printed). The last line of each case gives the ratio the fast path would have
to its bare model with a free per-step observer, and with free history and
results on top: the bounds of what a leaner observer or a leaner result
evaluation can do for the target.
"""

import argparse
import statistics
import warnings
from time import perf_counter, perf_counter_ns

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import CASES, bare_run, cases_matching, elapsed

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
    """Time one case plainly and by parts, in rounds; print the parts and the bounds."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(path)
    shift_time = simulation.simulate(case).metrics["shift_time"]
    timers = _ExclusiveTimers()
    originals = [(owner, name, getattr(owner, name)) for owner, name, _ in PARTS]
    instrumented = [
        (owner, name, timers.wrap(function, part)) for (owner, name, part), (*_, function) in zip(PARTS, originals)
    ]
    rounds = []
    for _ in range(repeat):
        # one round: the bare model, the fast path, the fast path by parts; the medians of the rounds are
        # taken together, so that the machine's changes of speed move them alike
        run = {"bare": elapsed(lambda: bare_run(case, build_gearshift_model, shift_time), perf_counter)}
        run["fast path"] = elapsed(lambda: simulation.simulate(case), perf_counter)
        timers.totals = {}
        for owner, name, function in instrumented:
            setattr(owner, name, function)
        try:
            total = elapsed(lambda: simulation.simulate(case), perf_counter)
        finally:
            for owner, name, function in originals:
                setattr(owner, name, function)
        run.update((part, nanoseconds * 1e-9) for part, nanoseconds in timers.totals.items())
        run["stepping and the rest"] = run.pop("integration")
        # the parts are exclusive: what they leave of the whole run is the result evaluation
        run["results"] = max(total - sum(timers.totals.values()) * 1e-9, 0.0)
        run["instrumented"] = total
        rounds.append(run)
    median = {key: statistics.median(run.get(key, 0.0) for run in rounds) for key in rounds[0]}
    bare, fast = median["bare"], median["fast path"]
    print(
        f"{case.name}: bare {bare * 1e3:.1f} ms, fast path {fast * 1e3:.1f} ms ({fast / bare:.2f}x), "
        f"instrumented {median['instrumented'] * 1e3:.1f} ms (medians of {repeat} rounds, wall clock)"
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
        print(f"  {part:<26}{median.get(part, 0.0) * 1e3:8.2f}{median.get(part, 0.0) / bare:9.2f}")
    observer = median.get("per-step observer", 0.0)
    evaluation = median.get("history", 0.0) + median["results"]
    print(
        f"  bounds: with a free observer {(fast - observer) / bare:.2f}x; "
        f"with free history and results too {(fast - observer - evaluation) / bare:.2f}x (target 1.5x)"
    )


if __name__ == "__main__":
    main()
