"""Figures of Harpoon-Shift runs: the run's main figure, the torque overlay, the minimum-speed map."""

from pathlib import Path

import pytest

from exu_synchro.cases import load_case
from exu_synchro.report.harpoon_shift_figures import plot_minimum_speed, plot_torque_overlay
from exu_synchro.report.result_figures import plot_result
from exu_synchro.simulation import simulate

FIG13 = Path(__file__).resolve().parents[3] / "cases" / "harpoon_shift_fig13.toml"


@pytest.fixture(scope="module")
def results():
    case = load_case(FIG13, {"engagement.after_lockup_ms": 10.0})
    return simulate(case), simulate(case.updated({"initial.sleeve_speed_rpm": 200.0}))


def test_the_run_figure_shows_speeds_torques_travel_and_springs(results, tmp_path):
    figure = plot_result(results[0], tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 10_000
    labels = [axes.get_ylabel() for axes in figure.axes]
    assert {"speed [rpm]", "torque [N m]", "sleeve travel [mm]", "cylinder force [N]"} <= set(labels)
    assert "locked up at" in figure._suptitle.get_text()


def test_the_overlay_starts_every_run_at_its_guide_ring_contact(results, tmp_path):
    figure = plot_torque_overlay(results, ["120 rpm", "200 rpm"], tmp_path / "overlay.png")
    lines = figure.axes[0].get_lines()
    assert len(lines) == 2
    # each curve's time axis is shifted so that stage 4 begins at 0
    assert all(line.get_xdata().min() < 0.0 < line.get_xdata().max() for line in lines)


def test_the_minimum_speed_map_marks_engaged_and_not_engaged_runs(tmp_path):
    points = [(1024.0, 20.0, False), (1024.0, 60.0, True), (4000.0, 60.0, False), (4000.0, 90.0, True)]
    criteria = {"eqs. 1-3": [(1024.0, 30.5), (4000.0, 60.2)], "with friction": [(1024.0, 39.8), (4000.0, 64.0)]}
    thresholds = [(1024.0, 20.0, 60.0), (4000.0, 60.0, 90.0)]
    figure = plot_minimum_speed(points, criteria, tmp_path / "map.png", thresholds)
    engaged, failed, ideal, with_friction, *brackets = figure.axes[0].get_lines()
    assert list(engaged.get_ydata()) == [60.0, 90.0]
    assert list(failed.get_ydata()) == [20.0, 60.0]
    assert list(with_friction.get_ydata()) == [39.8, 64.0]
    assert [list(bracket.get_ydata()) for bracket in brackets] == [[20.0, 60.0], [60.0, 90.0]]
    assert (tmp_path / "map.png").stat().st_size > 10_000
