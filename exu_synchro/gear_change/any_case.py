"""Run a validated case of any kind that runs: a PhaseModel kind by :func:`~exu_synchro.simulate`, a whole gear change
by :func:`~exu_synchro.gear_change.run_gear_change`.

It is the one entry of the comparison and of the studies (both sit above this
layer), so that every kind a comparison or a study accepts runs the same way.
The result travels between processes and is kept on disk: a gear change is
returned as its :class:`~exu_synchro.gear_change.result.GearChangeRecord`
(plain data), a PhaseModel kind as its
:class:`~exu_synchro.results.result.ShiftResult` without the integrator's raw
history. Both have ``kind``, ``name``, ``case``, ``metrics``, ``to_csv`` and
``save_summary``.
"""

from __future__ import annotations

from ..simulation import simulate
from .runner import run_gear_change

__all__ = ["run_case"]


def run_case(case, integrator: str = "exudyn"):
    """The portable result of a validated case (module docstring).

    Raises
    ------
    SimulationError
        When a stroke or the run fails.
    ValueError
        When ``case`` is of a kind that does not run (a study, a duty cycle).
    """
    if case.kind == "gear_change":
        return run_gear_change(case, integrator).record()
    result = simulate(case, integrator)
    result.history = None  # raw integrator state: large, and needed by no reader of the result
    return result
