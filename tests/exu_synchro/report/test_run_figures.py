"""Run figures: series decimated to their extrema per pixel column; the user's backend and pyplot left alone."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from exu_synchro.report.run_figures import decimate


def _column_extrema(x, y, columns):
    """Smallest and largest y in each of ``columns`` equal bins of x (empty bins left out)."""
    index = np.minimum(((x - x[0]) / (x[-1] - x[0]) * columns).astype(int), columns - 1)
    return {int(column): (y[index == column].min(), y[index == column].max()) for column in np.unique(index)}


@pytest.mark.parametrize("columns", [50, 1320])
def test_decimation_keeps_every_column_extremum(columns):
    rng = np.random.default_rng(7)
    # uneven steps (events crowd samples), a narrow spike and a one-sample dip
    x = np.cumsum(rng.uniform(0.1, 2.0, 20_000))
    y = np.sin(x / 500.0) + 0.01 * rng.standard_normal(x.size)
    y[12_345] = 40.0
    y[777] = -25.0
    kept_x, kept_y = decimate(x, y, columns)
    assert kept_x.size <= 2 * columns + 2 < x.size
    assert np.all(np.diff(kept_x) > 0)  # in order, no point twice
    assert set(zip(kept_x, kept_y)) <= set(zip(x, y))  # drawn points are data points
    assert (kept_x[0], kept_x[-1]) == (x[0], x[-1])
    assert kept_y.max() == 40.0 and kept_y.min() == -25.0
    assert _column_extrema(kept_x, kept_y, columns) == _column_extrema(x, y, columns)


def test_a_series_with_few_points_per_column_is_drawn_as_it_is():
    x = np.linspace(0.0, 1.0, 101)
    y = x**2
    kept_x, kept_y = decimate(x, y, 50)
    assert np.array_equal(kept_x, x) and np.array_equal(kept_y, y)


BACKEND_PROBE = """
import matplotlib
matplotlib.use("svg")
import matplotlib.pyplot as plt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from exu_synchro import load_case, simulate

result = simulate(load_case({case!r}))
figure = result.plot()
print(matplotlib.get_backend(), isinstance(figure.canvas, FigureCanvasAgg), plt.get_fignums(), figure.axes != [])
"""


def test_plot_leaves_the_users_backend_and_pyplot_alone(tmp_path):
    # a fresh interpreter: the backend is process state, chosen by the "user" before the plot
    case = Path(__file__).resolve().parents[3] / "cases" / "generic_synchronizer.toml"
    probe = subprocess.run(
        [sys.executable, "-c", BACKEND_PROBE.format(case=str(case))],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
        check=True,
    )
    assert probe.stdout.split("\n")[-2] == "svg True [] True"
