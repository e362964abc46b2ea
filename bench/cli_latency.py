"""Whole-command latency of the command line: process start to exit, against the acceptance limits.

    python bench/cli_latency.py [--repeat N] [--skip-demo] [--python PYTHON]

Times, each ``N`` times (default 5) after one warm-up run that is not counted,
with a monotonic clock around the child process (its start-up, imports and
output writing included):

- ``exu-synchro run`` of a bad case file (the shipped 2->3 cycloidal case with
  ``fork.mass_kg = -1``: every other section is valid, so every validator runs);
- ``exu-synchro run`` of the shipped 2->3 cycloidal case, figures included, and
  the same with ``--no-figures``;
- ``exu-synchro demo`` into a fresh output folder each time (no run reused),
  and the same with ``--no-figures``.

Prints min / median / max wall seconds and the median against the limit;
quote the median. The last column is the median CPU seconds (user + system of the
command and every process it waited for, the figure process of ``run``
included): on a machine shared with other jobs the wall times grow with the
load while the CPU seconds change much less, so compare versions by those
(and by wall time on an idle machine). ``--python`` runs the commands with
another interpreter (with ``PYTHONPATH`` pointing at another checkout it times
that version).
"""

import argparse
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "robotized_2to3_cycloidal.toml"
#: command -> wall-time limit [s] of the acceptance criteria (None: no limit, shown for comparison)
LIMITS = {"bad input": 0.5, "run": 1.5, "run --no-figures": None, "demo": 8.0, "demo --no-figures": None}


def _bad_case(folder: Path) -> Path:
    path = folder / "bad_fork_mass.toml"
    text = CASE.read_text()
    bad = text.replace("[fork]\nmass_kg =", "[fork]\nmass_kg = -1.0 #", 1)
    if bad == text:
        raise SystemExit(f"{CASE}: no [fork] mass_kg line to break")
    path.write_text(bad)
    return path


def _cpu_of_children() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _wall(command: list[str], fresh: Path | None) -> tuple[float, float, int]:
    """Wall and CPU seconds of one run of ``command`` (``fresh`` removed first, outside the timing), its exit code."""
    if fresh is not None:
        shutil.rmtree(fresh, ignore_errors=True)
    cpu = _cpu_of_children()
    start = time.perf_counter()
    finished = subprocess.run(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start, _cpu_of_children() - cpu, finished.returncode


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="counted runs of each command (default 5)")
    parser.add_argument("--skip-demo", action="store_true", help="time the run commands only")
    parser.add_argument("--python", default=sys.executable, help="interpreter of the commands")
    arguments = parser.parse_args(argv)
    cli = [arguments.python, "-m", "exu_synchro.cli"]
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        commands = {
            "bad input": (cli + ["run", str(_bad_case(work)), "--out", str(work / "bad")], None, 2),
            "run": (cli + ["run", str(CASE), "--out", str(work / "run")], None, 0),
            "run --no-figures": (cli + ["run", str(CASE), "--out", str(work / "run"), "--no-figures"], None, 0),
        }
        if not arguments.skip_demo:
            demo = cli + ["demo", "--out", str(work / "demo"), "--no-progress"]
            commands["demo"] = (demo, work / "demo", 0)
            commands["demo --no-figures"] = (demo + ["--no-figures"], work / "demo", 0)
        print(f"{'command':<20} {'min s':>7} {'median s':>9} {'max s':>7} {'limit s':>8}  verdict  {'cpu s':>6}")
        failed = False
        for name, (command, fresh, expected) in commands.items():
            _wall(command, fresh)  # warm-up: file caches, matplotlib's font cache
            walls, cpus = [], []
            for _ in range(arguments.repeat):
                wall, cpu, code = _wall(command, fresh)
                if code != expected:
                    raise SystemExit(f"{name}: exit status {code}, expected {expected}: {' '.join(command)}")
                walls.append(wall)
                cpus.append(cpu)
            median, limit = statistics.median(walls), LIMITS[name]
            verdict = "-" if limit is None else ("within" if median <= limit else "OVER")
            failed |= verdict == "OVER"
            shown = "-" if limit is None else f"{limit:.1f}"
            print(
                f"{name:<20} {min(walls):7.2f} {median:9.2f} {max(walls):7.2f} {shown:>8}  {verdict:<7}"
                f"  {statistics.median(cpus):6.2f}"
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
