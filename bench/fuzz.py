"""Fuzz ``exu-synchro run`` with seeded mutations of the shipped case files, one subprocess per mutation.

    python bench/fuzz.py [--seed S] [--count N] [--jobs J] [--timeout T] [--keep] [--report FILE]

Mutation ``i`` is ``_fuzzing.mutation(S + i)``: a shipped case with a number
scaled (0, -1, 1e-6, 1e6, 1.5) or made NaN/inf, a type swapped, a key deleted,
added or renamed, the text broken (truncated, a stray bracket, deep nesting,
bytes that are not UTF-8), a huge value, or a hostile name. Each runs as a user
would run it, ``python -m exu_synchro.cli run case.toml --out out`` in a fresh
folder, killed after ``--timeout`` seconds, and is classified as clean refusal,
clean failure, good run or defect (``_fuzzing.classify``). Prints the class
counts, the slowest runs and every defect with its mutation and stderr tail;
writes every outcome to a JSON report. Exit status 1 when a run was a defect.
"""

import argparse
import json
import os
import shutil
import tempfile
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

from _fuzzing import CLASSES, DEFECT, classify, mutation, run_subprocess, shipped_cases, stderr_tail

#: address space of one run: about ten times what a shipped case needs, so a case asking for millions of
#: elements fails inside its run instead of exhausting the machine
MEMORY_LIMIT_BYTES = 4 * 2**30
SLOWEST = 10


def _arguments():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, default=0, help="seed of the first mutation (default 0)")
    parser.add_argument("--count", type=int, default=1000, help="number of mutations (default 1000)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count(), help="parallel runs (default: one per core)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds before a run is killed (default 60)")
    parser.add_argument("--keep", action="store_true", help="keep every run's folder (default: only the defects')")
    parser.add_argument("--report", default="out/fuzz/report.json", help="JSON report (default out/fuzz/report.json)")
    return parser.parse_args()


def _run_one(seed, cases, root, timeout):
    case = mutation(seed, cases)
    run_dir = root / f"{seed:06d}"
    outcome = run_subprocess(case, run_dir, timeout, MEMORY_LIMIT_BYTES)
    kind, reason = classify(outcome, case.tolerance)
    return {
        "seed": seed,
        "case": case.case,
        "mutation": case.description,
        "class": kind,
        "reason": reason,
        "exit_status": outcome.returncode,
        "seconds": round(outcome.seconds, 3),
        "stderr_tail": stderr_tail(outcome.stderr),
        "folder": str(run_dir),
    }


def _print_record(record):
    print(
        f"  seed {record['seed']} ({record['seconds']:.1f} s, exit {record['exit_status']}): {record['mutation'][:300]}"
    )
    if record["reason"]:
        print(f"    -> {record['reason']}")
    for line in record["stderr_tail"]:
        print(f"    | {line}")


def main():
    arguments = _arguments()
    cases = shipped_cases()
    root = Path(tempfile.mkdtemp(prefix="exu_synchro_fuzz_"))
    seeds = range(arguments.seed, arguments.seed + arguments.count)
    records, start = [], time.perf_counter()
    with ThreadPoolExecutor(max_workers=arguments.jobs) as pool:
        futures = [pool.submit(_run_one, seed, cases, root, arguments.timeout) for seed in seeds]
        for done, future in enumerate(as_completed(futures), 1):
            record = future.result()
            records.append(record)
            if record["class"] != DEFECT and not arguments.keep:
                shutil.rmtree(record["folder"], ignore_errors=True)
            if done % 50 == 0 or done == len(futures):
                counts = Counter(r["class"] for r in records)
                print(f"{done}/{len(futures)} runs, {time.perf_counter() - start:.0f} s: {dict(counts)}", flush=True)
    records.sort(key=lambda r: r["seed"])
    counts = Counter(r["class"] for r in records)
    wall = time.perf_counter() - start
    print(f"\n{len(records)} mutations (seeds {seeds.start}..{seeds.stop - 1}), {arguments.jobs} jobs, {wall:.0f} s")
    for kind in CLASSES:
        print(f"  {kind:<14} {counts[kind]:5d}")
    print(f"\nslowest {SLOWEST} runs:")
    for record in sorted(records, key=lambda r: -r["seconds"])[:SLOWEST]:
        print(f"  {record['seconds']:6.1f} s  {record['class']:<14} seed {record['seed']}: {record['mutation'][:150]}")
    defects = [r for r in records if r["class"] == DEFECT]
    print(f"\n{len(defects)} defect(s)" + (":" if defects else ""))
    for record in defects:
        _print_record(record)
    if defects:
        print(f"\ndefect folders (case.toml and what the run wrote) kept under {root}")
    elif not arguments.keep:
        shutil.rmtree(root, ignore_errors=True)
    report = Path(arguments.report)
    report.parent.mkdir(parents=True, exist_ok=True)
    summary = {
        "seed": arguments.seed,
        "count": arguments.count,
        "jobs": arguments.jobs,
        "timeout_s": arguments.timeout,
        "wall_time_s": round(wall, 1),
        "counts": {kind: counts[kind] for kind in CLASSES},
        "runs": records,
    }
    report.write_text(json.dumps(summary, indent=1) + "\n")
    print(f"wrote {report}")
    return 1 if defects else 0


if __name__ == "__main__":
    raise SystemExit(main())
