"""Running cases in worker processes: one process per run, one per core at a time, outcomes that never raise.

Every run gets a process of its own, so a worker that dies (killed, out of
memory, a crash in the engine) fails its own run and no other. The processes
are forked from a ``forkserver`` that imported the models and solvers once
(``spawn`` where the system has no forkserver), so a run costs no start-up;
neither method forks a process that may hold threads. A script calling this
with ``jobs != 1`` must guard its entry point with ``if __name__ ==
"__main__":`` like any multiprocessing program; the command line does.

When the calling process is interrupted (an exception, SIGINT, or SIGTERM
turned into an exception by the command line) the workers are terminated
before it returns. A run with a :class:`~exu_synchro.comparison.store.RunStore`
is written to its folder as soon as it finishes, and one whose folder already
holds it finished (same fingerprint) is loaded instead of simulated.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import traceback
import warnings
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from multiprocessing.connection import wait
from pathlib import Path

from ..cases import CaseError, load_case, parse_case
from ..gear_change.any_case import run_case
from ..solvers import SimulationError
from .store import RunStore

__all__ = ["RunOutcome", "RunTask", "run_task", "run_tasks", "run_with_followers", "internal_error"]


@dataclass
class RunOutcome:
    """What became of one run: the result, or why there is none.

    Attributes
    ----------
    label : str
        Case name (the file stem when the file could not be read).
    source : str
        The case file (or ``base file [shift]`` for a duty-cycle shift).
    status : {"ok", "bad input", "failed"}
    message : str
        Why it is not ok (one line per problem).
    result : ShiftResult, GearChangeRecord or None
    warnings : list of str
        Warnings the run emitted (re-issued in the calling process).
    reused : bool
        The run finished earlier and was loaded from its folder, not simulated.
    files : dict of name -> Path
        The files of the run in its folder (with a store).
    """

    label: str
    source: str
    status: str
    message: str = ""
    result: object = None
    warnings: list[str] = field(default_factory=list)
    reused: bool = False
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


@dataclass(frozen=True)
class RunTask:
    """One simulation to run: a label, the case file (or a label of where the data came from), the case
    data (None: read the file), the integrator, and where the finished run is kept (None: nowhere)."""

    label: str
    source: str
    data: dict | None
    integrator: str
    store: RunStore | None = None


def run_task(task: RunTask) -> RunOutcome:
    """Worker: validate and run one case of any kind (:func:`~exu_synchro.gear_change.any_case.run_case`); never
    raises (the outcome says what happened)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            case = parse_case(task.data, task.source) if task.data is not None else load_case(task.source)
            result = run_case(case, task.integrator)
        except CaseError as error:
            return RunOutcome(task.label, task.source, "bad input", str(error))
        except SimulationError as error:
            return RunOutcome(task.label, task.source, "failed", f"{task.source}: {error}")
        except Exception as error:  # an internal error must not take the other cases with it
            return RunOutcome(task.label, task.source, "failed", f"{task.source}: {internal_error(error)}")
    return RunOutcome(task.label, task.source, "ok", result=result, warnings=[str(w.message) for w in caught])


def internal_error(error: BaseException) -> str:
    """``internal error ZeroDivisionError: boom (at file.py:12)``: the type, the message and the innermost frame."""
    frames = traceback.extract_tb(error.__traceback__)
    where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
    return f"internal error {type(error).__name__}: {error}{where}"


def run_tasks(tasks: Sequence[RunTask], jobs: int | None = None, progress: bool = True) -> list[RunOutcome]:
    """Run tasks in worker processes (one per run, at most ``jobs`` at a time); outcomes in task order.

    Parameters
    ----------
    tasks : sequence of RunTask
    jobs : int, optional
        Number of worker processes at a time (default: the number of cores).
        ``1`` runs in this process (no worker; for debugging and profiling).
    progress : bool
        Show a tqdm progress bar on stderr.
    """
    return run_with_followers(tasks, {}, jobs, progress)[0]


def run_with_followers(
    tasks: Sequence[RunTask], followers: dict[int, Sequence[RunTask]], jobs: int | None = None, progress: bool = True
) -> tuple[list[RunOutcome], dict[int, list[RunOutcome] | None]]:
    """Run tasks, and the followers of each task once it ran (never after a failure), sharing the workers.

    The followers of task ``i`` (its duty-cycle shifts) are started as soon
    as task ``i`` succeeds, so the cores stay busy and a failed case costs
    none of its followers' runs. A task or follower with a store is written
    there when it succeeds, or loaded from there when it finished earlier.

    Returns
    -------
    outcomes : list of RunOutcome
        One per task, in order.
    follower_outcomes : dict of int -> list of RunOutcome or None
        Per task index with followers: their outcomes in order, or None when
        the task failed and they were not run.
    """
    from tqdm import tqdm

    # no monitor thread: the bar is updated as runs finish, and a report that draws its figures in
    # forked processes forks only from a process without other threads (report.figure_worker)
    tqdm.monitor_interval = 0
    total = len(tasks) + sum(len(group) for group in followers.values())
    outcomes: list[RunOutcome | None] = [None] * len(tasks)
    follower_outcomes: dict[int, list[RunOutcome] | None] = {i: None for i in followers}
    bar = tqdm(
        total=total,
        desc="simulating",
        unit="run",
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
        leave=True,
    )

    def settle(task: RunTask, slot: tuple[int, int | None], outcome: RunOutcome) -> list:
        """Keep an outcome (and write the run to its store); the (task, slot) pairs it releases."""
        if outcome.ok and task.store is not None and not outcome.reused:
            outcome.files = task.store.save(outcome.result, outcome.warnings)
        index, follower = slot
        if follower is None:
            outcomes[index] = outcome
        else:
            follower_outcomes[index][follower] = outcome
        bar.set_postfix_str(task.label, refresh=False)
        bar.update()
        if follower is not None or index not in followers:
            return []
        group = followers[index]
        if not outcome.ok:
            bar.total -= len(group)
            bar.refresh()
            return []
        follower_outcomes[index] = [None] * len(group)
        return schedule([(follower_task, (index, k)) for k, follower_task in enumerate(group)])

    def schedule(pairs) -> list:
        """The pairs to run: those without a finished run in their store (the others are settled now)."""
        to_run = []
        for task, slot in pairs:
            stored = task.store.load() if task.store is not None else None
            if stored is None:
                to_run.append((task, slot))
            else:
                result, emitted = stored
                kept = RunOutcome(task.label, task.source, "ok", result=result, warnings=emitted, reused=True)
                kept.files = task.store.files
                to_run += settle(task, slot, kept)
        return to_run

    try:
        queue = deque(schedule([(task, (index, None)) for index, task in enumerate(tasks)]))
        jobs = max(1, min(jobs or os.cpu_count() or 1, total)) if total else 1
        if jobs == 1:
            while queue:
                task, slot = queue.popleft()
                queue.extend(settle(task, slot, run_task(task)))
        else:
            _run_in_processes(queue, jobs, settle)
    finally:
        bar.close()
    return outcomes, follower_outcomes


def _context():
    """The forkserver (the models and solvers imported once, in it) where there is one, else spawn."""
    # the models are small: threaded BLAS in every worker would only oversubscribe the cores
    for variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(variable, "1")
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([__name__])
    return context


def _worker(task: RunTask, sender) -> None:
    """A worker process: run one task and send its outcome. The parent stops it; SIGINT is left to the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    outcome = run_task(task)
    with contextlib.suppress(BrokenPipeError, ConnectionResetError):  # the parent is gone: nobody to tell
        sender.send(outcome)
    sender.close()


def _run_in_processes(queue: deque, jobs: int, settle) -> None:
    """Run the queued (task, slot) pairs, at most ``jobs`` processes at a time, until none is left.

    A process that ends without sending its outcome fails its own task. On
    any exception (SIGINT, SIGTERM made an exception) the running processes
    are terminated, and killed if they do not end, before it propagates.
    """
    context = _context()
    running = {}  # receiving end of a worker's pipe -> (process, task, slot)
    try:
        while queue or running:
            while queue and len(running) < jobs:
                task, slot = queue.popleft()
                receiver, sender = context.Pipe(duplex=False)
                process = context.Process(target=_worker, args=(task, sender), daemon=True)
                process.start()
                sender.close()  # the worker holds the only sending end: its death ends the pipe
                running[receiver] = (process, task, slot)
            sentinels = {process.sentinel: receiver for receiver, (process, _, _) in running.items()}
            for ready in wait([*running, *sentinels]):
                receiver = sentinels.get(ready, ready)
                if receiver not in running:
                    continue  # its pipe and its sentinel were both ready
                process, task, slot = running[receiver]
                outcome = _receive(receiver, process, task)
                del running[receiver]  # only now: interrupted before, it is stopped before its pipe closes
                queue.extend(settle(task, slot, outcome))
    finally:
        _stop([process for process, _, _ in running.values()])
        for receiver in running:
            receiver.close()


def _receive(receiver, process, task: RunTask) -> RunOutcome:
    """The outcome a worker sent, or a failure when it ended without sending one."""
    try:
        outcome = receiver.recv() if receiver.poll() else None
    except (EOFError, OSError):  # it died while sending
        outcome = None
    receiver.close()
    process.join()
    if outcome is not None:
        return outcome
    code = process.exitcode
    how = f"killed by {signal.Signals(-code).name}" if code is not None and code < 0 else f"exit status {code}"
    return RunOutcome(task.label, task.source, "failed", f"{task.source}: the worker process died ({how})")


def _stop(processes, grace: float = 5.0) -> None:
    """Terminate worker processes; kill those still alive after ``grace`` seconds."""
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(grace)
        if process.is_alive():
            process.kill()
            process.join()
