"""Figures drawn in forked processes: ``exu-synchro run``'s figure process (the same PNG as drawn in process, errors
passed back, no process left behind, a payload that the child unpickles without the engine's modules) and the
report's figures shared out between processes (each drawn once, errors passed back, in process with threads)."""

import os
import pickle
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from exu_synchro import load_case, simulate
from exu_synchro.report.figure_worker import FigureData, FigureWorker, FigureWorkerError, draw_in_parallel
from exu_synchro.report.result_figures import save_figures

CASES = Path(__file__).resolve().parents[3] / "cases"
#: modules a figure process must not need to read what it is sent (the engine's layers and their imports)
ENGINE_MODULES = ("exudyn", "scipy", "exu_synchro.models", "exu_synchro.solvers", "exu_synchro.results")

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="the figure process is forked")


@pytest.fixture(scope="module")
def result():
    with pytest.warns(UserWarning, match="wedges"):  # the shipped synchronizer's cone self-locks (its comment)
        return simulate(load_case(CASES / "generic_synchronizer.toml"))


def _reaped(*pids):
    """Every one of ``pids`` has ended and been reaped (none is left running or a zombie)."""
    for pid in pids:
        with pytest.raises(ChildProcessError):
            os.waitpid(int(pid), os.WNOHANG)


def _one_child_reaped(pids):
    """The figure process was forked, and it has ended and been reaped."""
    assert len(pids) == 1
    _reaped(*pids)


def test_the_forked_figure_is_the_one_drawn_in_process(result, tmp_path, forking):
    (tmp_path / "forked").mkdir()
    (tmp_path / "here").mkdir()
    with FigureWorker() as worker:
        assert worker.forked
        worker.submit(result, tmp_path / "forked")
        files = worker.wait()
    assert files == {"performance": tmp_path / "forked" / "performance.png"}
    expected = save_figures(result, tmp_path / "here")["performance"]
    assert files["performance"].read_bytes() == expected.read_bytes()  # same data, same drawing: same bytes
    _one_child_reaped(forking)


def test_an_unwritable_folder_is_the_oserror_of_the_drawing(result, tmp_path, forking):
    with FigureWorker() as worker:
        worker.submit(result, tmp_path / "missing")
        with pytest.raises(FileNotFoundError):
            worker.wait()
    _one_child_reaped(forking)


def test_a_failing_figure_names_its_error_and_where(result, tmp_path, monkeypatch, forking):
    monkeypatch.setattr(result, "case", result.case.model_copy(update={"kind": "no_such_kind"}))
    with FigureWorker() as worker:
        worker.submit(result, tmp_path)
        with pytest.raises(FigureWorkerError, match=r"KeyError: 'no_such_kind' \(at result_figures.py:\d+\)"):
            worker.wait()
    assert not list(tmp_path.iterdir())
    _one_child_reaped(forking)


def test_a_worker_left_without_a_job_is_stopped_and_reaped(forking):
    with FigureWorker() as worker:
        assert worker.forked
    _one_child_reaped(forking)


def test_with_other_threads_it_draws_in_process(result, tmp_path):
    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        worker = FigureWorker()
    finally:
        release.set()
        other.join()
    assert not worker.forked
    worker.submit(result, tmp_path)
    assert worker.wait() == {"performance": tmp_path / "performance.png"}
    assert (tmp_path / "performance.png").stat().st_size > 20_000


def test_the_figure_data_unpickles_without_the_engine(result):
    data = FigureData(result)
    assert [(p.name, p.start, p.end, p.duration) for p in data.phases] == [
        (p.name, p.start, p.end, p.duration) for p in result.phases
    ]
    assert (data.kind, data.name, data.status, data.integrator) == (
        result.kind,
        result.name,
        result.status,
        result.integrator,
    )
    assert not hasattr(data, "history")
    script = (
        "import pickle, sys\n"
        "import exu_synchro.cases\n"  # what the figure process has loaded when it is forked
        "data = pickle.loads(sys.stdin.buffer.read())\n"
        f"print(data.name, [name for name in {ENGINE_MODULES!r} if name in sys.modules])\n"
    )
    finished = subprocess.run(
        [sys.executable, "-c", script], input=pickle.dumps(data), capture_output=True, timeout=120
    )
    assert finished.stdout.decode().strip() == f"{result.name} []", finished.stderr.decode()


def _logged(log: Path, index: int):
    """A drawing that appends its index to ``log`` (one write, O_APPEND: whole lines from any process) and its pid."""

    def drawing():
        with open(log, "a") as handle:
            handle.write(f"{index} {os.getpid()}\n")

    return drawing


@pytest.mark.parametrize("processes", [1, 2, 3])
def test_every_drawing_is_done_once_shared_out_between_processes(tmp_path, processes, forking):
    log = tmp_path / "log"
    draw_in_parallel([_logged(log, index) for index in range(40)], processes=processes)
    lines = [line.split() for line in log.read_text().splitlines()]
    assert sorted(int(index) for index, _ in lines) == list(range(40))
    pids = {pid for _, pid in lines}  # which process takes which drawing is up to the scheduler
    assert len(pids) <= processes and (processes > 1 or pids == {str(os.getpid())})
    assert len(forking) == processes - 1
    _reaped(*forking)


def test_a_failing_drawing_is_raised_from_whichever_process_drew_it(tmp_path, forking):
    def missing_folder():
        (tmp_path / "missing" / "figure.png").write_bytes(b"")

    def broken():
        return 1 / 0

    log = tmp_path / "log"
    with pytest.raises(FileNotFoundError):
        draw_in_parallel([_logged(log, 0), missing_folder, _logged(log, 1)], processes=2)
    with pytest.raises((ZeroDivisionError, FigureWorkerError), match="division by zero"):
        draw_in_parallel([broken, _logged(log, 2)], processes=2)
    assert len(forking) == 2
    _reaped(*forking)


def test_with_other_threads_the_drawings_are_done_here_in_order(tmp_path):
    log = tmp_path / "log"
    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        draw_in_parallel([_logged(log, index) for index in range(5)], processes=2)
    finally:
        release.set()
        other.join()
    assert log.read_text().splitlines() == [f"{index} {os.getpid()}" for index in range(5)]
