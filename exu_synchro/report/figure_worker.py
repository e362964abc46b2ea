"""A run's figures drawn in a forked process while the run goes on (the command line's ``run``).

Importing matplotlib and drawing and encoding a run's figure take about as
long as importing the engine and simulating a short shift. :class:`FigureWorker`
forks a process once the case is validated: the child imports matplotlib
while the parent imports the engine and simulates, then draws the finished
result that the parent sends it while the parent writes timeseries.csv. The
parent waits for the child before it writes summary.json, so that a
summary.json in a folder still means that every other file of the run is
complete.

The child is sent :class:`FigureData`, the result's fields as plain values
(numpy arrays, dicts, the validated case, the phases):
unpickling the result itself would import the results layer, and with it the
models, the solvers and Exudyn, into the child. A figure function reads a
result's attributes only (``time``, ``series``, ``phases``, ``metrics``,
``name`` ...), and these are what :class:`FigureData` has.

Where ``os.fork`` does not exist, or the calling process runs other threads
(a forked copy of a lock that another thread held would never be released),
the worker draws in the calling process when it is waited for: the same
files, without the overlap.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import threading
import traceback
from dataclasses import fields
from pathlib import Path

from .result_figures import save_figures

__all__ = ["FigureWorker", "FigureWorkerError", "FigureData", "draw_in_parallel"]


class FigureWorkerError(RuntimeError):
    """Drawing in the figure process failed (the message names the error and where), or the process died."""


class FigureWorker:
    """Draws one result's figures (:func:`~exu_synchro.report.result_figures.save_figures`), forked if it can.

    Use it as a context manager around the run (leaving it stops a child that
    was never waited for)::

        with FigureWorker() as figures:
            result = simulate(case)
            figures.submit(result, out)  # the child draws now
            ...                          # the caller writes its other files
            files = figures.wait()       # name -> path, or the child's exception

    Attributes
    ----------
    forked : bool
        Whether a child process draws (False: :meth:`wait` draws in this process).
    """

    def __init__(self):
        self._pid = None
        self._job = None
        self._sender = None
        self._send_error = None
        if _can_fork():
            self._fork()

    @property
    def forked(self) -> bool:
        return self._pid is not None

    def _fork(self) -> None:
        jobs_read, jobs_write = os.pipe()
        replies_read, replies_write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: never returns into the caller's code
            status = 1
            try:
                os.close(jobs_write)
                os.close(replies_read)
                _serve(jobs_read, replies_write)
                status = 0
            finally:
                os._exit(status)
        os.close(jobs_read)
        os.close(replies_write)
        self._pid, self._jobs, self._replies = pid, os.fdopen(jobs_write, "wb"), os.fdopen(replies_read, "rb")

    def submit(self, result, out_dir) -> None:
        """Hand over ``result`` to draw into ``out_dir``; returns at once (the child reads it when it is ready)."""
        if self._job is not None:
            raise RuntimeError("a FigureWorker draws one result")
        self._job = (result, Path(out_dir))
        if self.forked:
            payload = pickle.dumps((FigureData(result), Path(out_dir)), protocol=pickle.HIGHEST_PROTOCOL)
            self._sender = threading.Thread(target=self._send, args=(payload,), daemon=True)
            self._sender.start()

    def _send(self, payload: bytes) -> None:
        try:
            with self._jobs:
                self._jobs.write(payload)
        except OSError as error:  # the child died: wait() says so
            self._send_error = error

    def wait(self) -> dict[str, Path]:
        """The figure files written (name -> path); raises the exception that drawing them raised."""
        if self._job is None:
            raise RuntimeError("nothing was submitted to the FigureWorker")
        if not self.forked:
            return save_figures(*self._job)
        self._sender.join()
        reply = self._replies.read()
        self._reap()
        if not reply:
            raise FigureWorkerError(f"the figure process ended without drawing ({self._send_error or 'no reply'})")
        outcome, value = pickle.loads(reply)
        if outcome == "error":
            raise value
        return value

    def close(self) -> None:
        """Stop the child if it still runs (it was never waited for) and reap it."""
        if self.forked:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self._pid, signal.SIGKILL)
            self._reap()

    def _reap(self) -> None:
        with contextlib.suppress(ChildProcessError):
            os.waitpid(self._pid, 0)
        if self._sender is None:
            self._jobs.close()
        else:  # its write ends once the child is gone
            self._sender.join()
        self._replies.close()
        self._pid = None

    def __enter__(self) -> FigureWorker:
        return self

    def __exit__(self, *exception) -> None:
        self.close()


def _can_fork() -> bool:
    """Whether forking is possible and safe here: ``os.fork`` exists and no other thread runs."""
    return hasattr(os, "fork") and threading.active_count() == 1


def draw_in_parallel(drawings, processes: int | None = None) -> None:
    """Call every ``drawing()`` (each draws and saves one figure), shared out between forked processes.

    This process and ``processes - 1`` forked ones (default: one per core,
    at most one per drawing) each take the next drawing not yet taken
    until none is left, so a slow figure does not hold up the others; the
    call returns when all are done. Where it cannot fork (:class:`FigureWorker`),
    or with one process, it calls them here, in order.

    Raises
    ------
    OSError or FigureWorkerError
        The first error of a drawing (:func:`_portable`); the other
        processes are stopped.
    """
    drawings = list(drawings)
    if processes is None:
        processes = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    processes = min(processes, len(drawings))
    if processes <= 1 or not _can_fork():
        for drawing in drawings:
            drawing()
        return
    queue_read, queue_write = os.pipe()
    # every index a 4-byte record, all in the pipe before the first fork (far below its 64 KiB buffer):
    # a read of 4 bytes takes one whole record, so no drawing is taken twice
    os.write(queue_write, b"".join(index.to_bytes(4, "little") for index in range(len(drawings))))
    os.close(queue_write)
    children = []
    try:
        for _ in range(processes - 1):
            replies_read, replies_write = os.pipe()
            pid = os.fork()
            if pid == 0:
                status = 1
                try:
                    os.close(replies_read)
                    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops this one
                    signal.signal(signal.SIGTERM, signal.SIG_DFL)
                    with os.fdopen(replies_write, "wb") as replies:
                        try:
                            _take_drawings(queue_read, drawings)
                        except Exception as error:
                            replies.write(pickle.dumps(_portable(error), protocol=pickle.HIGHEST_PROTOCOL))
                    status = 0
                finally:
                    os._exit(status)
            os.close(replies_write)
            children.append((pid, os.fdopen(replies_read, "rb")))
        _take_drawings(queue_read, drawings)
        errors = [replies.read() for _, replies in children]
        for error in errors:
            if error:
                raise pickle.loads(error)
    finally:
        os.close(queue_read)
        for pid, replies in children:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)  # one that finished is a zombie: nothing to kill, reaped below
            with contextlib.suppress(ChildProcessError):
                os.waitpid(pid, 0)
            replies.close()


def _take_drawings(queue_fd: int, drawings) -> None:
    """Call the drawings whose indices this process reads from the queue, until it is empty."""
    while record := os.read(queue_fd, 4):
        drawings[int.from_bytes(record, "little")]()


def _serve(jobs_fd: int, replies_fd: int) -> None:
    """The child: ready matplotlib, read one job, draw it, reply ``("ok", files)`` or ``("error", exception)``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops this process
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    with os.fdopen(jobs_fd, "rb") as jobs, os.fdopen(replies_fd, "wb") as replies:
        try:
            _import_matplotlib()
            payload = jobs.read()
            if not payload:  # the parent closed without a job
                return
            reply = ("ok", save_figures(*pickle.loads(payload)))
        except Exception as error:
            reply = ("error", _portable(error))
        replies.write(pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL))


def _portable(error: Exception) -> Exception:
    """What the parent raises: an ``OSError`` as it is (the outputs could not be written), else a
    :class:`FigureWorkerError` with the type, the message and the innermost frame, which a pickled
    exception would lose."""
    if isinstance(error, OSError):
        with contextlib.suppress(Exception):
            return pickle.loads(pickle.dumps(error))
    frames = traceback.extract_tb(error.__traceback__)
    where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    return FigureWorkerError(f"drawing the figures: {type(error).__name__}: {error}{where}")


def _import_matplotlib() -> None:
    """Import what :func:`~exu_synchro.report.run_figures.new_figure` imports: a figure on an Agg canvas."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401


class FigureData:
    """A result's fields for its figures, of classes that the child has loaded already (numpy's, the cases').

    Every field of the result (a dataclass) whose value is not an object of
    the engine's layers (the integrator's raw ``history``, a gearshift's
    ``wear``; the ``phases`` are :class:`~exu_synchro.report.phase_interval.PhaseInterval`
    of the report layer), and ``kind``, ``name`` and ``status``.
    """

    def __init__(self, result):
        for field in fields(result):
            value = getattr(result, field.name)
            if not _of_the_engine(value):
                setattr(self, field.name, value)
        self.kind, self.name, self.status = result.kind, result.name, result.status


def _of_the_engine(value) -> bool:
    """Whether ``value`` is an object of an exu_synchro layer above the cases (its class would import them)."""
    module = type(value).__module__
    return module.startswith("exu_synchro.") and not module.startswith(("exu_synchro.cases", "exu_synchro.units"))
