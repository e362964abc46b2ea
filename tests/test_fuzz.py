"""Fuzz ``exu-synchro run`` with a few hundred seeded mutations of the shipped cases; ``bench/fuzz.py`` runs thousands.

The mutations and the classification (clean refusal, clean failure, good run,
defect) are ``bench/_fuzzing.py``'s, loaded by file path (``bench/`` is a folder of
scripts, not a package). A mutation refused at validation, the large majority,
runs the CLI in this process (no simulation, so no timeout is needed and no
interpreter start is paid); of the mutations that reach a simulation, the first
:data:`SIMULATED` run as a user would run them, in a subprocess with the
acceptance's 60 s limit.
"""

import importlib.util
import json
import math
import sys
import tomllib
from collections import Counter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: fixed: the same mutations on every run, so a defect found here is reproduced by its seed
SEEDS = range(10_000, 10_300)
#: mutations that reach a simulation and are run in a subprocess (about 3 s each for a clean run)
SIMULATED = 6
#: the acceptance's limit of one run
TIMEOUT_S = 60


def _load_fuzzing():
    spec = importlib.util.spec_from_file_location("bench_fuzzing", ROOT / "bench" / "_fuzzing.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses resolve their annotations through sys.modules
    spec.loader.exec_module(module)
    return module


fuzzing = _load_fuzzing()
CASE_NAMES = sorted(path.name for path in fuzzing.CASES.glob("*.toml"))


@pytest.mark.parametrize("name", CASE_NAMES)
def test_writer_round_trips_every_shipped_case(name):
    data = fuzzing.shipped_cases()[name]
    assert tomllib.loads(fuzzing.dumps(data)) == data


def test_writer_round_trips_hostile_strings_and_non_finite_numbers():
    data = {f"key {i}": text for i, text in enumerate(fuzzing.HOSTILE_STRINGS)}
    data["nested"] = {"list": [1.5, -0.0, 1e300], "table": {"a.b": "x"}, "tables": [{"a": 1}, {"b": True}]}
    assert tomllib.loads(fuzzing.dumps(data)) == data
    numbers = tomllib.loads(fuzzing.dumps({"values": list(fuzzing.NON_FINITE)}))["values"]
    assert math.isnan(numbers[0]) and numbers[1:] == [math.inf, -math.inf]


def test_a_mutation_is_a_function_of_its_seed():
    cases = fuzzing.shipped_cases()
    first, again = fuzzing.mutation(7, cases), fuzzing.mutation(7, cases)
    assert (first.description, first.content) == (again.description, again.content)
    descriptions = {fuzzing.mutation(seed, cases).description for seed in range(50)}
    assert len(descriptions) >= 45, "seeds should give different mutations"


def _outcome(returncode, stderr="", summary=None, stray_files=()):
    outcome = fuzzing.Outcome(returncode, "", stderr, 1.0, summary, "" if summary else "no summary.json")
    outcome.stray_files = list(stray_files)
    return outcome


BALANCED = {"energy_balance_error": 1e-4, "phases": [{"start": 0.0, "end": 0.1}], "steps": 10}


@pytest.mark.parametrize(
    "outcome, tolerance, expected",
    [
        (_outcome(2, "error: case.toml: cone.half_angle_deg: out of range (got 50.0)\n"), 1e-3, fuzzing.REFUSAL),
        (_outcome(2, "warning: wedges\nerror: case.toml: kind: unknown kind\n"), 1e-3, fuzzing.REFUSAL),
        (_outcome(2, "error: case.toml: name: first line\nsecond line\n"), 1e-3, fuzzing.DEFECT),
        (_outcome(2, "error: cone: out of range\n"), 1e-3, fuzzing.DEFECT),
        (_outcome(2, ""), 1e-3, fuzzing.DEFECT),
        (_outcome(2, "error: case.toml: name: \x1b[31m\n"), 1e-3, fuzzing.DEFECT),
        (_outcome(1, "error: phase II at t = 72.5 ms: the cam stalled\n"), 1e-3, fuzzing.FAILURE),
        (_outcome(1, "Traceback (most recent call last):\nValueError: x\nerror: x\n"), 1e-3, fuzzing.DEFECT),
        (_outcome(1, "no error line\n"), 1e-3, fuzzing.DEFECT),
        (_outcome(None, ""), 1e-3, fuzzing.DEFECT),
        (_outcome(-9, ""), 1e-3, fuzzing.DEFECT),
        (_outcome(0, summary=BALANCED), 1e-3, fuzzing.GOOD),
        (_outcome(0, summary=dict(BALANCED, energy_balance_error=2e-3)), 1e-3, fuzzing.DEFECT),
        (_outcome(0, summary=dict(BALANCED, energy_balance_error=2e-3)), 1e-2, fuzzing.GOOD),
        (_outcome(0, summary=dict(BALANCED, energy_balance_error=math.nan)), 1e-3, fuzzing.DEFECT),
        (_outcome(0, summary=dict(BALANCED, phases=[{"start": 0.0, "end": math.inf}])), 1e-3, fuzzing.DEFECT),
        (_outcome(0, summary={"steps": 10}), 1e-3, fuzzing.DEFECT),
        (_outcome(0), 1e-3, fuzzing.DEFECT),
        (_outcome(0, summary=BALANCED, stray_files=["sandbox/escape.png"]), 1e-3, fuzzing.DEFECT),
    ],
)
def test_classification_of_known_outcomes(outcome, tolerance, expected):
    kind, reason = fuzzing.classify(outcome, tolerance)
    assert kind == expected, reason
    assert bool(reason) == (kind == fuzzing.DEFECT)


def test_a_case_tolerance_is_read_from_its_simulation_section():
    cases = fuzzing.shipped_cases()
    data = dict(cases["generic_synchronizer.toml"], simulation={"energy_balance_tolerance": 1e-2})
    mutation = fuzzing.Mutation(0, "generic_synchronizer.toml", "", fuzzing.dumps(data).encode(), data)
    assert mutation.tolerance == 1e-2
    assert fuzzing.Mutation(0, "x", "", b"", None).tolerance == fuzzing.DEFAULT_TOLERANCE


def test_mutated_cases_are_refused_failed_or_run_cleanly(tmp_path):
    cases = fuzzing.shipped_cases()
    counts, defects, simulated = Counter(), [], 0
    for seed in SEEDS:
        mutation = fuzzing.mutation(seed, cases)
        run_dir = tmp_path / str(seed)
        if not fuzzing.would_simulate(mutation, tmp_path / "probe"):
            outcome = fuzzing.run_in_process(mutation, run_dir)
        elif simulated < SIMULATED:
            simulated += 1
            outcome = fuzzing.run_subprocess(mutation, run_dir, TIMEOUT_S)
        else:
            counts["simulation not run"] += 1
            continue
        kind, reason = fuzzing.classify(outcome, mutation.tolerance)
        counts[kind] += 1
        if kind == fuzzing.DEFECT:
            tail = "".join(f"\n    | {line}" for line in fuzzing.stderr_tail(outcome.stderr))
            defects.append(f"  seed {seed}: {mutation.description[:300]}\n    -> {reason}{tail}")
    assert simulated == SIMULATED, f"only {simulated} of the mutations reached a simulation: {dict(counts)}"
    assert not defects, f"{len(defects)} defect(s), counts {json.dumps(counts)}:\n" + "\n".join(defects)
