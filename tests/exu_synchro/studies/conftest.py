"""Fixtures of the study tests: study files written in a temporary folder, and a real Dask cluster on localhost."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
CASES = ROOT / "cases"
STARTUP_TIMEOUT_S = 60.0


@pytest.fixture
def write_study(tmp_path):
    """``write_study(text, name="study.toml") -> Path``: a study file in a temporary folder.

    ``{cases}`` in the text is replaced by the folder of the shipped cases.
    """

    def write(text, name="study.toml"):
        path = tmp_path / name
        path.write_text(text.replace("{cases}", CASES.as_posix()))
        return path

    return write


def _start(arguments, log: Path):
    with log.open("w") as handle:
        return subprocess.Popen(
            [sys.executable, "-m", *arguments], stdout=handle, stderr=subprocess.STDOUT, start_new_session=True
        )


def _wait_for_workers(scheduler_file: Path, count: int) -> None:
    from distributed import Client

    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    while not scheduler_file.is_file():
        if time.monotonic() > deadline:
            raise TimeoutError("the dask scheduler wrote no scheduler file")
        time.sleep(0.1)
    with Client(scheduler_file=str(scheduler_file), timeout=STARTUP_TIMEOUT_S) as client:
        client.wait_for_workers(count, timeout=STARTUP_TIMEOUT_S)


class ExternalCluster:
    """A ``dask scheduler`` and two ``dask worker`` processes (no nanny: a worker is one process to kill)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self.scheduler_file = folder / "scheduler.json"
        self.scheduler = _start(
            [
                "distributed.cli.dask_scheduler",
                "--scheduler-file",
                str(self.scheduler_file),
                "--port",
                "0",
                "--no-dashboard",
                "--host",
                "127.0.0.1",
            ],
            folder / "scheduler.log",
        )
        self.workers = [self.start_worker(k) for k in range(2)]
        _wait_for_workers(self.scheduler_file, 2)

    @property
    def address(self) -> str:
        return json.loads(self.scheduler_file.read_text())["address"]

    def start_worker(self, number: int):
        return _start(
            [
                "distributed.cli.dask_worker",
                "--scheduler-file",
                str(self.scheduler_file),
                "--nthreads",
                "1",
                "--no-nanny",
                "--no-dashboard",
                "--host",
                "127.0.0.1",
                "--name",
                f"worker-{number}",
            ],
            self.folder / f"worker-{number}.log",
        )

    def close(self):
        for process in [*self.workers, self.scheduler]:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
        for process in [*self.workers, self.scheduler]:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()


@pytest.fixture(scope="module")
def external_cluster(tmp_path_factory):
    """A real Dask scheduler with two single-threaded workers on localhost, for the module's tests."""
    cluster = ExternalCluster(tmp_path_factory.mktemp("dask"))
    try:
        yield cluster
    finally:
        cluster.close()
