"""``exu-synchro compare`` under kills: SIGTERM stops the workers, a killed worker fails only its own case,
a rerun resumes from the finished cases, and no file is ever half written; the outputs are the same
whatever the number of workers.

The compare runs as a real process (``python -m exu_synchro.cli``) with a marker in its environment;
its worker processes inherit the marker, which is how they are found in /proc. The slow cases are the
shipped synchronizer cases at a 0.02 ms step (about 1 s each instead of 0.1 s, on an idle machine).
"""

import csv
import json
import os
import pickle
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from exu_synchro.cases import read_case_data
from exu_synchro.cli import main
from exu_synchro.comparison import compare_cases

ROOT = Path(__file__).resolve().parents[3]
CASES = ROOT / "cases"
SYNCHRONIZER = CASES / "generic_synchronizer.toml"
FORCE_CONTROL = CASES / "generic_synchronizer_force_control.toml"
MARKER = "EXU_SYNCHRO_TEST_MARKER"

pytestmark = pytest.mark.skipif(not Path("/proc/self/environ").exists(), reason="finds processes through /proc")


def _slow_cases(folder: Path) -> list[Path]:
    paths = []
    for template, name in ((SYNCHRONIZER, "slow_b_problem"), (FORCE_CONTROL, "slow_a_problem")):
        assert read_case_data(template)["simulation"]["step_size_ms"] > 0.02
        path = folder / f"{name}.toml"
        path.write_text(f'extends = {json.dumps(str(template))}\nname = "{name}"\n[simulation]\nstep_size_ms = 0.02\n')
        paths.append(path)
    return paths


def _start(cases, out: Path, log: Path, marker: str) -> subprocess.Popen:
    command = [sys.executable, "-m", "exu_synchro.cli", "compare", *map(str, cases), "--out", str(out)]
    with log.open("w") as handle:
        return subprocess.Popen(
            [*command, "--jobs", "2", "--no-progress"],
            env={**os.environ, MARKER: marker},
            stdout=handle,
            stderr=subprocess.STDOUT,
            cwd=ROOT,
            # a shell starting the suite in the background (``&``) hands its children SIGINT ignored,
            # and Python then installs no KeyboardInterrupt handler: give the compare the default, as
            # a terminal would
            preexec_fn=_default_interrupt,
        )


def _default_interrupt():
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _marked(marker: str) -> dict[int, int]:
    """pid -> parent pid of every live process with the marker in its environment."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            environment = (entry / "environ").read_bytes().split(b"\0")
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:  # gone meanwhile, or not ours to read
            continue
        if f"{MARKER}={marker}".encode() in environment and fields[0] != "Z":
            found[int(entry.name)] = int(fields[1])
    return found


def _workers(main_pid: int, marker: str, count: int, timeout: float = 30.0) -> list[int]:
    """Wait until ``count`` workers run: marked processes that are not the main one or its direct helpers
    (the forkserver and the resource tracker are its children, the workers are forked by the forkserver)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        workers = [pid for pid, parent in _marked(marker).items() if pid != main_pid and parent != main_pid]
        if len(workers) >= count:
            return workers
        time.sleep(0.02)
    raise AssertionError(f"fewer than {count} workers started within {timeout} s")


def _assert_gone(marker: str, timeout: float = 10.0):
    deadline = time.monotonic() + timeout
    while _marked(marker) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _marked(marker), "processes of the compare outlived it"


def _assert_complete(out: Path):
    """Every file in the folder is absent or complete: no temporary file, and each one parses."""
    for path in out.rglob("*"):
        if path.is_dir() or path.name == ".exu_synchro.lock":
            continue
        assert not path.name.endswith(".partial"), path
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".csv":
            rows = list(csv.reader(path.open()))
            assert len(rows) > 2 and {len(row) for row in rows} == {len(rows[0])}, path
        elif path.suffix == ".pickle":
            with path.open("rb") as handle:
                pickle.load(handle)
        elif path.suffix == ".png":
            data = path.read_bytes()
            assert data.startswith(b"\x89PNG") and data.endswith(b"IEND\xaeB`\x82"), path
        elif path.suffix == ".html":
            assert path.read_text().endswith("</html>\n"), path


@pytest.mark.parametrize("stop, message", [(signal.SIGTERM, "terminated (SIGTERM)"), (signal.SIGINT, "interrupted")])
def test_a_signal_stops_the_workers_and_leaves_no_half_file(stop, message, tmp_path):
    marker = uuid.uuid4().hex
    out, log = tmp_path / "out", tmp_path / "log"
    process = _start(_slow_cases(tmp_path), out, log, marker)
    try:
        _workers(process.pid, marker, 2)
        process.send_signal(stop)  # to the compare alone (a terminal's Ctrl-C reaches the workers too)
        assert process.wait(timeout=20) == 128 + stop
    finally:
        process.kill()
    _assert_gone(marker)
    messages = log.read_text()
    assert f"error: {message}" in messages and "the finished cases are kept in" in messages
    assert "Traceback" not in messages
    assert not (out / "comparison.json").exists()
    _assert_complete(out)


def test_a_killed_worker_fails_its_case_only_and_a_rerun_resumes(tmp_path):
    marker = uuid.uuid4().hex
    cases, out = _slow_cases(tmp_path), tmp_path / "out"
    process = _start(cases, out, tmp_path / "first.log", marker)
    try:
        victim = _workers(process.pid, marker, 2)[0]
        os.kill(victim, signal.SIGKILL)
        assert process.wait(timeout=60) == 1
    finally:
        process.kill()
    _assert_gone(marker)
    first = (tmp_path / "first.log").read_text()
    died = [line for line in first.splitlines() if "the worker process died (killed by SIGKILL)" in line]
    assert len(died) == 1, first
    _assert_complete(out)
    data = json.loads((out / "comparison.json").read_text())
    assert len(data["cases"]) == 1 and [entry["status"] for entry in data["failed"]] == ["failed"]
    [finished] = data["cases"]
    summary = out / "cases" / finished / "summary.json"
    stamp = summary.stat().st_mtime_ns
    program = _program_of(out / "cases" / finished)

    process = _start(cases, out, tmp_path / "second.log", marker)
    assert process.wait(timeout=60) == 0
    _assert_gone(marker)
    if _program_of(next(path for path in (out / "cases").iterdir() if path.name != finished)) != program:
        pytest.skip("the program's source changed between the two runs (a rerun rightly simulated again)")
    second = (tmp_path / "second.log").read_text()
    assert "note: 1 run(s) finished earlier" in second
    assert summary.stat().st_mtime_ns == stamp  # not simulated again
    data = json.loads((out / "comparison.json").read_text())
    assert len(data["cases"]) == 2 and not data["failed"]
    _assert_complete(out)


def _program_of(run_folder: Path) -> str:
    return json.loads((run_folder / "fingerprint.json").read_text())["source_sha256"]


def _without_wall_time(path: Path) -> str:
    data = json.loads(path.read_text())
    data.pop("wall_time")
    return json.dumps(data, indent=2)


def test_outputs_are_identical_whatever_the_number_of_workers(tmp_path, capsys):
    cases = [str(SYNCHRONIZER), str(FORCE_CONTROL)]
    for jobs in ("1", "2"):
        assert main(["compare", *cases, "--out", str(tmp_path / jobs), "--jobs", jobs, "--no-progress"]) == 0
    capsys.readouterr()
    for name in ("generic_synchronizer", "generic_synchronizer_force_control"):
        one, two = tmp_path / "1" / "cases" / name, tmp_path / "2" / "cases" / name
        assert (one / "timeseries.csv").read_bytes() == (two / "timeseries.csv").read_bytes()
        assert _without_wall_time(one / "summary.json") == _without_wall_time(two / "summary.json")  # key order too


def test_a_rerun_reuses_unchanged_runs_and_simulates_changed_ones(tmp_path):
    first = tmp_path / "first.toml"
    first.write_text(SYNCHRONIZER.read_text())
    cases, out = [first, FORCE_CONTROL], tmp_path / "out"
    options = {"out_dir": out, "jobs": 1, "progress": False, "report": False}
    with pytest.warns(UserWarning):  # the cases wedge
        fresh = compare_cases(cases, **options)
        again = compare_cases(cases, **options)
    assert [run.reused for run in fresh.runs] == [False, False]
    assert [run.reused for run in again.runs] == [True, True]
    for data in (fresh.data, again.data):
        data.pop("created"), data.pop("wall_time")
    assert again.data == fresh.data  # a reused run enters the comparison as it was
    first.write_text(SYNCHRONIZER.read_text().replace("speed_rpm = 1000.0 ", "speed_rpm = 1010.0 ", 1))
    with pytest.warns(UserWarning):
        changed = compare_cases(cases, **options)
    assert [run.reused for run in changed.runs] == [False, True]
    assert changed.data["cases"]["generic_synchronizer"] != fresh.data["cases"]["generic_synchronizer"]
    with pytest.warns(UserWarning):
        radau = compare_cases(cases, integrator="radau", **options)
    assert [run.reused for run in radau.runs] == [False, False]
