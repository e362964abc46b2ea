"""Study engine throughput: a 40-run sweep of the 2->3 shift, serial against a 2-worker LocalCluster.

    python bench/study.py [--runs 40] [--workers 2]

Runs the same one-factor grid (cam speed over ``--runs`` levels from 120 to
181 rpm, none on the base case's 140 rpm, of the shipped 2->3 cycloidal case)
three ways in this process, each into a fresh store:

- ``serial``: in this process, one run after the other (the baseline);
- ``LocalCluster``: ``--workers`` single-threaded Dask worker processes;
- the store alone: writing the same rows again, one part per row, to time it.

Prints the wall time of each, the cluster's start-up (workers started and the
engine imported on each) apart from the runs, the speed-up of the cluster over
serial (the acceptance asks at least 1.8x on 2 workers, start-up excluded; it
is printed with start-up too), and the engine's and the store's overhead per
run: the serial wall time minus the runs' own simulation time, over the runs.
"""

import argparse
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "robotized_2to3_cycloidal.toml"

STUDY = """
kind = "study"
name = "bench_sweep"
description = "cam speed sweep of the 2->3 cycloidal shift"
base_case = "{case}"
outputs = ["shift_time", "peak_pin_force"]

[design]
method = "grid"

[[factor]]
key = "cam.speed_rpm"
low = 120.0
high = 181.0
levels = {runs}
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=40)
    parser.add_argument("--workers", type=int, default=2)
    arguments = parser.parse_args()

    from exu_synchro.studies import load_study
    from exu_synchro.studies.engine import SERIAL
    from exu_synchro.studies.store import StudyStore

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        study_file = folder / "study.toml"
        study_file.write_text(STUDY.format(case=CASE.as_posix(), runs=arguments.runs))
        study = load_study(study_file)
        # the base case's own run and the imports, once, outside every timing
        study.run(folder / "warm", scheduler=SERIAL, progress=False)

        started = time.perf_counter()
        serial = study.run(folder / "serial", scheduler=SERIAL, progress=False)
        serial_s = time.perf_counter() - started

        started = time.perf_counter()
        clustered = study.run(folder / "cluster", workers=arguments.workers, progress=False)
        cluster_total_s = time.perf_counter() - started

        rows = StudyStore(folder / "serial").rows().to_dict("records")
        store = StudyStore(folder / "store_only")
        started = time.perf_counter()
        for row in rows:
            store.append([row])
        store_s = (time.perf_counter() - started) / len(rows)

    simulated_s = serial.table["wall_time_s"].sum()
    runs = serial.stats.run
    print(f"{runs} runs of the 2->3 cycloidal shift (cam speed 120-181 rpm)")
    print(f"serial:           {serial.stats.wall_s:7.2f} s engine ({serial_s:.2f} s with the base run and analysis)")
    print(
        f"LocalCluster x{clustered.stats.workers}: {clustered.stats.wall_s:7.2f} s engine, start-up "
        f"{clustered.stats.startup_s:.2f} s ({cluster_total_s:.2f} s in all)"
    )
    print(
        f"speed-up over serial: {serial.stats.wall_s / clustered.stats.wall_s:.2f}x (start-up excluded), "
        f"{serial.stats.wall_s / (clustered.stats.wall_s + clustered.stats.startup_s):.2f}x with start-up"
    )
    print(
        f"per run: simulation {simulated_s / runs * 1e3:.0f} ms, engine + store overhead "
        f"{(serial.stats.wall_s - simulated_s) / runs * 1e3:.1f} ms, of which the store {store_s * 1e3:.1f} ms"
    )


if __name__ == "__main__":
    main()
