"""The study engine: the same rows serial, on a LocalCluster and on an external two-worker Dask cluster;
no row lost or doubled when a worker or the client is killed; a study run again simulates nothing."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings
from pathlib import Path

import pytest

from exu_synchro.cases import parse_case
from exu_synchro.results import case_sha256
from exu_synchro.studies import load_study
from exu_synchro.studies.engine import SERIAL
from exu_synchro.studies.evaluators import point_case_data
from exu_synchro.studies.store import StudyStore

CASES = Path(__file__).resolve().parents[3] / "cases"
#: six stand-alone synchronizer runs (0.3 s each): the cone friction and the shift-force plateau on a grid
GRID_STUDY = """
kind = "study"
name = "engine_grid"
description = "six synchronizer runs"
base_case = "{cases}/generic_synchronizer.toml"
outputs = ["synchronization_time", "friction_work"]

[design]
method = "grid"

[[factor]]
key = "cone.friction_coefficient"
values = [0.08, 0.1, 0.12]

[[factor]]
key = "shift_force.force_N.1"
values = [250.0, 350.0]
"""


def _comparable(folder):
    """The stored rows without what may differ between engines (the wall times), in run-id order."""
    rows = StudyStore(folder).rows().drop(columns=["wall_time_s", "wall_time"])
    return rows.sort_values("run_id").reset_index(drop=True)


@pytest.fixture(scope="module")
def serial_rows(tmp_path_factory):
    folder = tmp_path_factory.mktemp("serial")
    study_file = folder / "study.toml"
    study_file.write_text(GRID_STUDY.replace("{cases}", CASES.as_posix()))
    result = load_study(study_file).run(folder / "out", scheduler=SERIAL, progress=False)
    assert result.stats.failed == 0 and result.stats.run == 6  # the base case runs in the client, before
    return study_file, _comparable(folder / "out")


def test_a_row_names_its_case_by_the_digest_of_its_summary(serial_rows):
    """A row's ``case_sha256`` is the provenance digest of the validated case the point ran."""
    study_file, rows = serial_rows
    study = load_study(study_file)
    keys = ("cone.friction_coefficient", "shift_force.force_N.1")
    row = rows.dropna(subset=list(keys)).iloc[0]  # a design point (the base case's row has no factor values)
    inputs = {key: float(row[key]) for key in keys}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped case's provenance warnings are tested elsewhere
        case = parse_case(point_case_data(study.base_data, study.spec.fixed, inputs))
    assert row["case_sha256"] == case_sha256(case)
    assert rows["case_sha256"].nunique() == len(rows)


def test_local_cluster_gives_the_serial_rows_bit_for_bit(serial_rows, tmp_path):
    study_file, expected = serial_rows
    result = load_study(study_file).run(tmp_path / "out", workers=2, progress=False)
    assert result.stats.workers == 2 and result.stats.run == 6
    assert _comparable(tmp_path / "out").equals(expected)


def test_external_cluster_gives_the_serial_rows_bit_for_bit(serial_rows, external_cluster, tmp_path):
    study_file, expected = serial_rows
    result = load_study(study_file).run(tmp_path / "out", scheduler=external_cluster.address, progress=False)
    assert result.stats.workers == 2
    assert _comparable(tmp_path / "out").equals(expected)


def test_a_study_run_again_runs_nothing_and_gives_the_same_table(serial_rows, tmp_path):
    study_file, _ = serial_rows
    first = load_study(study_file).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    again = load_study(study_file).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    assert again.stats.run == 0 and again.stats.reused == 6
    assert again.table.equals(first.table)


KILL_STUDY = """
kind = "study"
name = "engine_kill"
description = "sixteen synchronizer runs"
base_case = "{cases}/generic_synchronizer.toml"
outputs = ["synchronization_time"]

[design]
method = "grid"

[[factor]]
key = "cone.friction_coefficient"
low = 0.08
high = 0.12
levels = 8

[[factor]]
key = "shift_force.force_N.1"
values = [250.0, 350.0]
"""


def _wait_for_rows(folder, count, process=None, timeout=120.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if StudyStore(folder).rows_folder.is_dir() and len(StudyStore(folder).finished_ids()) >= count:
            return
        if process is not None and process.poll() is not None:
            raise AssertionError(f"the study ended (status {process.returncode}) before {count} rows")
        time.sleep(0.05)
    raise TimeoutError(f"fewer than {count} rows after {timeout} s")


def test_killing_a_worker_loses_no_row_and_doubles_none(write_study, external_cluster, tmp_path):
    study = load_study(write_study(KILL_STUDY))

    def kill_a_worker_once_rows_arrive():
        _wait_for_rows(tmp_path / "out", 3)
        victim = external_cluster.workers[0]
        os.killpg(victim.pid, signal.SIGKILL)
        victim.wait()

    killer = threading.Thread(target=kill_a_worker_once_rows_arrive)
    killer.start()
    try:
        result = study.run(tmp_path / "out", scheduler=external_cluster.address, progress=False)
    finally:
        killer.join()
        external_cluster.workers[0] = external_cluster.start_worker(0)
    rows = StudyStore(tmp_path / "out").rows()
    assert external_cluster.workers[0].poll() is None
    assert len(rows) == 17 and rows["run_id"].is_unique  # 16 points and the base case
    assert (result.table["status"] == "ok").all() and len(result.table) == 16


CLIENT = textwrap.dedent(
    """
    import sys
    from exu_synchro.studies import load_study

    if __name__ == "__main__":
        load_study(sys.argv[1]).run(sys.argv[2], scheduler="serial", progress=False)
    """
)


def test_killing_the_client_loses_no_row_and_the_study_resumes(write_study, tmp_path):
    study_file = write_study(KILL_STUDY)
    client = subprocess.Popen([sys.executable, "-c", CLIENT, str(study_file), str(tmp_path / "out")])
    try:
        _wait_for_rows(tmp_path / "out", 5, client)
    finally:
        client.kill()
        client.wait()
    kept = StudyStore(tmp_path / "out").finished_ids()
    assert 5 <= len(kept) < 17
    result = load_study(study_file).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    rows = StudyStore(tmp_path / "out").rows()
    assert len(rows) == 17 and rows["run_id"].is_unique
    assert result.stats.run + result.stats.reused == 16 and result.stats.run <= 17 - len(kept)
