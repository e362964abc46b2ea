"""The main figure of a run, by case kind: :data:`PLOTS` is the one table a new kind of case adds its figure to."""

from __future__ import annotations

from pathlib import Path

from .harpoon_shift_figures import plot_harpoon_shift
from .run_figures import plot_gearshift, plot_synchronizer
from .self_energizing_figures import plot_self_energizing

__all__ = ["PLOTS", "RUN_FIGURES", "plot_result", "save_figures"]

#: case kind -> ``plot(result, path=None) -> Figure``: the run's main figure
PLOTS = {
    "gearshift": plot_gearshift,
    "synchronizer": plot_synchronizer,
    "self_energizing": plot_self_energizing,
    "harpoon_shift": plot_harpoon_shift,
}

#: figure name -> file written by :func:`save_figures`
RUN_FIGURES = {"performance": "performance.png"}


def plot_result(result, path=None):
    """The run's main figure (:data:`PLOTS`): seed 000 Fig. 29 for a synchronizer, seed 003 Figs. 9-12 for a shift."""
    return PLOTS[result.kind](result, path)


def save_figures(result, out_dir) -> dict[str, Path]:
    """Write the run's figures (:data:`RUN_FIGURES`) as PNG into ``out_dir``; returns name -> path."""
    path = Path(out_dir) / RUN_FIGURES["performance"]
    plot_result(result, path)
    return {"performance": path}
