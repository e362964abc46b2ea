"""Benchmark: one full 2->3 robotized shift (16-element pin) with each integrator.

The baseline ("bare") is the same Exudyn system: the same node, the same mass,
stiffness and damping matrices, the same C++ items (the guide coordinate on
its compiled groove motion, the limit-stop connectors of the flanks, the
compiled cone torque on its constrained copy of the coordinates; a motor-driven
cam's guide tied to the cam angle, whose constraint calls its two small Python
functions there too, and the motor's torque line, switched on as the only
compiled force acting in every phase), the same constraint objects, the simulation's solver settings and the same steps
over the simulated time (a step whose contacts do not settle is halved by
Exudyn's adaptive step, as the fast path halves it; the fast path adds its
event-location and ramp-up steps; both counts are printed), run by Exudyn's
own ``SolveDynamic`` without any Python callback, in the same process; bare
and fast path are timed in turn so that both see the same machine load. A
second row runs the bare model with a Python step function that reads
Exudyn's whole state after every step and does nothing else: no observer
that looks at every step (the events' test, the record) can be faster. Targets (issue 4): fast path
under 1 s and within 2x of
the bare model; RADAU5 path under 10 s.

    OPENBLAS_NUM_THREADS=1 python bench/shift.py [--repeat N] [--all | --cases GLOB] [--cpu]

``--all`` times every shipped robotized case in turn (issue 11 asks each to be
within 1.5x of its bare model) and prints one table per case; ``--cases GLOB``
times the shipped cases that match. ``--foundation hertz_line`` puts the
pins of the timed cases on the Hertz line law (compiled connectors; the bare
model then has the same connectors).

(OpenBLAS threads can make the 40x40 LU factorizations of RADAU5 much slower on
a 2-core machine; the library cannot change that after numpy is loaded.)
"""

import argparse
import time

# the script's own folder is on sys.path when it runs as `python bench/NAME.py`
from _timing import CASES, cases_matching, print_table, time_paths

from exu_synchro.models.gearshift import build_gearshift_model

CASE = CASES / "robotized_2to3_cycloidal.toml"
LABELS = {
    "bare": "bare Exudyn (no Python callbacks)",
    "bare_reads": "bare + a step function reading the state",
    "exudyn": "exudyn: phases, strikes, flank laws",
    "radau": "radau (RADAU5 reference)",
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpu", action="store_true", help="time this process's CPU, not the wall (shared machine)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--all", action="store_true", help="every shipped robotized case, one table each")
    parser.add_argument("--cases", help="glob of shipped cases to time instead (e.g. 'robotized_*motor.toml')")
    parser.add_argument(
        "--foundation", choices=("linear", "hertz_line"), help="the pins' flank law (default: the case's)"
    )
    arguments = parser.parse_args()
    pattern = arguments.cases or ("robotized_*.toml" if arguments.all else None)
    overrides = {"pin.foundation": arguments.foundation} if arguments.foundation else None
    for path in cases_matching(parser, pattern) if pattern else [CASE]:
        report(path, arguments.repeat, time.process_time if arguments.cpu else time.perf_counter, overrides)


def report(path, repeat, clock, overrides=None):
    """Time one case on the fast path, RADAU5 and the two bare runs; print its table and targets."""
    case, result, timings, bare_steps = time_paths(path, build_gearshift_model, repeat, 1, clock, overrides, reads=True)
    size = len(build_gearshift_model(case).coordinate_names)
    print(
        f"{case.name}: {size} coordinates, {result.metrics['shift_time'] * 1e3:.1f} ms simulated, "
        f"{result.metrics['steps']} steps (bare model: {bare_steps})"
    )
    print_table(LABELS, timings)
    fast, bare, radau = (timings[key][0] for key in ("exudyn", "bare", "radau"))
    print(
        f"targets: fast < 1 s {'met' if fast < 1.0 else 'NOT met'}; fast within 2x of bare "
        f"{'met' if fast < 2.0 * bare else 'NOT met'} (issue 11: 1.5x {'met' if fast < 1.5 * bare else 'NOT met'}); "
        f"radau < 10 s {'met' if radau < 10.0 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
