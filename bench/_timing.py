"""Shared helpers of the benchmarks: repeated timing and the fast / bare / RADAU5 comparison."""

import statistics
import time
import warnings
from pathlib import Path

from exu_synchro import load_case, simulate
from exu_synchro.simulation import exudyn_settings
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

#: the shipped case files
CASES = Path(__file__).resolve().parents[1] / "cases"


def cases_matching(parser, pattern: str) -> list[Path]:
    """The shipped case files matching the glob ``pattern``; none is the parser's error (a typo would otherwise
    print an empty table and its targets as met)."""
    paths = sorted(CASES.glob(pattern))
    if not paths:
        parser.error(f"--cases {pattern!r}: no case in {CASES.name}/ matches (the glob names files: '*.toml')")
    return paths


def elapsed(function, clock) -> float:
    """Time [s] of one call of ``function`` on ``clock``."""
    start = clock()
    function()
    return clock() - start


def best_of(repeat, *functions, clock=time.perf_counter):
    """Best and median time [s] of each function, over ``repeat`` rounds that call them in turn.

    Calling them in turn exposes every function to the same machine load, so
    their ratios hold even while other work shares the cores. ``clock`` is the
    wall clock by default; ``time.process_time`` (this process's CPU time)
    keeps the ratios of single-threaded runs when other jobs load the machine
    unevenly from one run to the next.
    """
    times = [[] for _ in functions]
    for _ in range(repeat):
        for function, record in zip(functions, times):
            record.append(elapsed(function, clock))
    return [(min(record), statistics.median(record)) for record in times]


def bare_run(case, build_model, end_time: float, read_state_each_step: bool = False) -> int:
    """The bare Exudyn model of ``case`` over ``end_time`` [s] (:func:`time_paths`); returns its step count."""
    system = ExudynSystem(build_model(case), exudyn_settings(case), with_user_function=False)
    return system.solve_steps_bare(end_time, read_state_each_step)


def time_paths(case_path, build_model, repeat, radau_repeat, clock=time.perf_counter, overrides=None, reads=False):
    """Time a case on the fast path, on RADAU5 and on the bare Exudyn model of the same size.

    The bare model is the same Exudyn system (node, matrices, the C++ items of
    guide contacts and compiled forces, constraint objects) with the simulation's solver
    settings and the same steps over the simulated time, run by Exudyn's
    ``SolveDynamic`` without any Python callback. ``clock`` as in :func:`best_of`;
    ``overrides`` (dotted field -> value) change the case; ``reads`` also times
    the bare model with a Python step function that only reads Exudyn's state
    (key ``"bare_reads"``: the floor of any observer of every step). Returns the case,
    the fast-path result, ``{path: (best, median)}`` and the bare model's
    step count.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(case_path)
    if overrides:
        case = case.updated(overrides)
    result = simulate(case)
    shift_time = result.metrics["shift_time"]
    bare_steps = []

    def bare(read_state_each_step=False):
        bare_steps.append(bare_run(case, build_model, shift_time, read_state_each_step))

    paths = {"bare": bare, "exudyn": lambda: simulate(case)}
    if reads:
        paths["bare_reads"] = lambda: bare(read_state_each_step=True)
    timings = dict(zip(paths, best_of(repeat, *paths.values(), clock=clock)))
    timings["radau"] = best_of(radau_repeat, lambda: simulate(case, "radau"), clock=clock)[0]
    return case, result, timings, bare_steps[-1]


def print_table(labels, timings):
    """Print best, median and the ratio of the best time to the bare model's."""
    bare_best = timings["bare"][0]
    print(f"{'path':<40}{'best s':>9}{'median s':>10}{'ratio':>8}")
    for key, label in labels.items():
        best, median = timings[key]
        print(f"{label:<40}{best:9.4f}{median:10.4f}{best / bare_best:8.2f}")
