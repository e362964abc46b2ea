"""One phase of a run as the results hold it and the figures draw it.

It lives in the report layer, below the results, so that a figure process can
unpickle a run's phases without importing the engine
(:mod:`~exu_synchro.report.figure_worker`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PhaseInterval"]


@dataclass(frozen=True)
class PhaseInterval:
    """One phase of a run: name, start and end [s], and the event that ended it."""

    name: str
    start: float
    end: float
    end_event: str

    @property
    def duration(self) -> float:
        return self.end - self.start
