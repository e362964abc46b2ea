"""Progress of a run as the integrators see it: the simulated time, handed on a few times a second.

An integrator given ``progress`` (a function of the simulated time and the
end time, both in s) wraps it in :func:`throttled` and calls the wrapper after
every accepted step; the wrapper costs one clock read and calls ``progress``
at most once per :data:`PROGRESS_INTERVAL` of wall time, so a drawing
``progress`` (the command line's progress line) costs nothing per step.
"""

from __future__ import annotations

import time
from collections.abc import Callable

__all__ = ["PROGRESS_INTERVAL", "Progress", "throttled"]

#: shortest wall time [s] between two calls of a run's ``progress``: ten a second
PROGRESS_INTERVAL = 0.1

#: ``progress(simulated time, end time)``, both in s
Progress = Callable[[float, float], None]


def throttled(progress: Progress | None, end_time: float, interval: float | None = None):
    """``tick(t)`` that calls ``progress(t, end_time)`` at most once per ``interval`` s; ``None`` without progress.

    ``interval`` defaults to :data:`PROGRESS_INTERVAL` (read when the wrapper is
    made). The first call comes ``interval`` after that: a run shorter than
    that reports nothing.
    """
    if progress is None:
        return None
    interval = PROGRESS_INTERVAL if interval is None else interval
    due = time.perf_counter() + interval

    def tick(t: float) -> None:
        nonlocal due
        now = time.perf_counter()
        if now >= due:
            due = now + interval
            progress(t, end_time)

    return tick
