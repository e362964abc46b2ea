"""Running a study's points on Dask distributed (or in this process), storing each batch as it finishes.

Three ways to run the same points, which give the same rows (wall times
aside), because every run is deterministic and the points are made before
anything runs:

``serial``
    in this process, one after the other (debugging, profiling, a reference);
``None``
    a ``distributed.LocalCluster`` of one single-threaded worker process per
    core (or ``workers``), started for the study and closed after it;
an address (``tcp://host:8786``) or a scheduler file
    an existing Dask cluster, unchanged.

Points are grouped into tasks of ``evaluator.runs_per_task`` runs; a finished
task's rows go into the :class:`~exu_synchro.studies.store.StudyStore` at
once, from the client, as they arrive. Dask reruns the task of a worker that
dies on another worker; a task whose workers keep dying
(``distributed.scheduler.allowed-failures``) becomes failed rows with the
reason. Interrupting the client loses no stored row: running the study again
skips them.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

from .evaluators import row_head

__all__ = ["Engine", "EngineStats", "SERIAL"]

SERIAL = "serial"


@dataclass
class EngineStats:
    """What the engine did: runs asked for, taken from the store, run, failed; the times it took."""

    total: int = 0
    reused: int = 0
    run: int = 0
    failed: int = 0
    startup_s: float = 0.0
    wall_s: float = 0.0
    workers: int = 1


def _batches(points, size: int) -> list[list]:
    return [list(points[start : start + size]) for start in range(0, len(points), size)]


def _warm_up() -> bool:
    """Import the engine on a worker before the first run (so no run pays the imports)."""
    import exu_synchro.simulation  # noqa: F401

    return True


def _client(scheduler, workers: int | None):
    """A Dask client, and the LocalCluster it owns (None for an external scheduler)."""
    from distributed import Client, LocalCluster

    if scheduler is None:
        cluster = LocalCluster(
            n_workers=workers or os.cpu_count() or 1,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",  # a free port: never clash with a cluster the user runs
            silence_logs=40,  # logging.ERROR: the progress bar is the user's view
        )
        return Client(cluster), cluster
    if str(scheduler).endswith(".json") and os.path.isfile(scheduler):
        return Client(scheduler_file=str(scheduler)), None
    return Client(str(scheduler)), None


def _evaluate(evaluator, batch) -> list[dict]:
    """A task: the evaluator (scattered once to every worker) on one batch of points."""
    return evaluator(batch)


def _failed_rows(batch, message: str) -> list[dict]:
    return [row_head(point.run_id, point, "failed", message, 0.0) for point in batch]


class Engine:
    """Where a study's runs go: this process, a LocalCluster or an existing cluster; a context manager.

    The cluster (or the connection) is opened on entering and closed on leaving,
    so an optimisation sends all its generations to the same workers.

    Parameters
    ----------
    scheduler : None, "serial", str
        See the module docstring.
    workers : int, optional
        Worker processes of the LocalCluster (default: one per core).
    progress : bool
        A tqdm bar on stderr: runs done / to run, and the failures.
    """

    def __init__(self, scheduler=None, workers: int | None = None, progress: bool = True):
        self.scheduler, self.workers, self.progress = scheduler, workers, progress
        self._client = self._cluster = None
        self.startup_s, self.worker_count = 0.0, 1

    def __enter__(self):
        if self.scheduler != SERIAL:
            started = time.perf_counter()
            self._client, self._cluster = _client(self.scheduler, self.workers)
            self._client.run(_warm_up)
            self.worker_count = len(self._client.scheduler_info()["workers"])
            self.startup_s = time.perf_counter() - started
        return self

    def __exit__(self, *exc_info):
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None

    def run(self, evaluator, points: Sequence, store) -> EngineStats:
        """Evaluate every point not yet in ``store`` and store its row (points with one run id run once)."""
        from tqdm import tqdm

        stats = EngineStats(total=len(points), startup_s=self.startup_s, workers=self.worker_count)
        pending, seen = [], store.finished_ids()
        for point in points:
            run_id = evaluator.run_id(point.inputs)
            if run_id not in seen:
                seen.add(run_id)
                pending.append(replace(point, run_id=run_id))
        stats.reused = len(points) - len(pending)
        batches = _batches(pending, evaluator.runs_per_task)
        bar = tqdm(total=len(pending), disable=not self.progress or not pending, unit="run", desc="study", leave=False)

        def stored(rows):
            store.append(rows)
            stats.run += len(rows)
            stats.failed += sum(row["status"] != "ok" for row in rows)
            bar.update(len(rows))
            bar.set_postfix(failed=stats.failed, refresh=False)

        started = time.perf_counter()
        try:
            if self._client is None:
                for batch in batches:
                    stored(evaluator(batch))
            else:
                self._run_on_dask(evaluator, batches, stored)
        finally:
            bar.close()
        stats.wall_s = time.perf_counter() - started
        return stats

    def _run_on_dask(self, evaluator, batches, stored) -> None:
        from distributed import as_completed

        if not batches:
            return
        [shipped] = self._client.scatter([evaluator], broadcast=True, hash=False)
        futures = {
            self._client.submit(_evaluate, shipped, batch, key=f"study-run-{batch[0].run_id}", pure=False): batch
            for batch in batches
        }
        for future in as_completed(futures):
            try:
                rows = future.result()
            except Exception as error:  # the task's workers kept dying (KilledWorker), or it could not be sent
                rows = _failed_rows(futures[future], f"worker lost: {type(error).__name__}: {error}")
            stored(rows)
            future.release()
