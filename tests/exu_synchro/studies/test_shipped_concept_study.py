"""The shipped heavy-truck concept study on two workers: killed midway it resumes, and its report reads in a browser.

Slow (about 5 minutes on 2 cores): ``pytest -m slow tests/exu_synchro/studies/test_shipped_concept_study.py``.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from exu_synchro.studies.store import StudyStore

ROOT = Path(__file__).resolve().parents[3]
STUDY = ROOT / "studies" / "concepts_heavy_truck.toml"


def _command(out: Path) -> list[str]:
    return [
        sys.executable,
        "-m",
        "exu_synchro.cli",
        "study",
        str(STUDY),
        "--out",
        str(out),
        "--workers",
        "2",
        "--no-progress",
    ]


@pytest.mark.slow
@pytest.mark.browser
def test_the_shipped_concept_study_resumes_after_a_kill_and_its_report_reads(devtools, tmp_path):
    out = tmp_path / "out"
    first = subprocess.Popen(
        _command(out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    cone = StudyStore(out / "cone")
    deadline = time.monotonic() + 600.0
    while time.monotonic() < deadline and len(cone.finished_ids()) < 10:
        assert first.poll() is None, "the study ended before it was killed"
        time.sleep(0.5)
    os.killpg(first.pid, signal.SIGKILL)  # the client and its workers
    first.wait()
    kept = len(cone.finished_ids())
    assert kept >= 10
    finished = subprocess.run(_command(out), capture_output=True, text=True, timeout=3600)
    assert finished.returncode == 0, finished.stderr[-2000:]
    summary = json.loads((out / "concept_study.json").read_text())
    assert summary["winner"] in ("cone", "self_energizing")
    assert summary["failures"]["cone"]["designs"] == summary["failures"]["self_energizing"]["designs"] == 24
    # nothing finished before the kill ran again: the parts hold every run once (the 24 design points, of which
    # NSGA-II may propose one twice, and the base case), the chosen design among them
    parts = sorted((out / "cone" / "rows").glob("part-*.parquet"))
    run_ids = [run_id for part in parts for run_id in pq.read_table(part, columns=["run_id"])["run_id"].to_pylist()]
    assert len(run_ids) == len(set(run_ids)) and 20 <= len(run_ids) <= 25
    assert summary["chosen"]["cone"]["design"] in run_ids
    seen = devtools.inspect_page(out / "report.html", tmp_path / "profile", width=1000)
    assert not devtools.page_problems(seen["events"])
    assert seen["images"] and all(image["decoded"] for image in seen["images"])
    assert seen["scrollWidth"] <= seen["innerWidth"]
