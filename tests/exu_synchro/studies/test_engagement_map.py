"""The engagement map of a grid study: the minimum engagement speed per level beside the energy criterion.

The bracket logic is checked on a made-up table (exact numbers); a small
serial study on the seed-002 rig (2 springs x 3 speeds, about 8 s) checks that
its runs, analysis, figure and table agree with single runs of the same cases.
"""

import json
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest

from exu_synchro.cases import load_case
from exu_synchro.simulation import simulate
from exu_synchro.studies import load_study
from exu_synchro.studies.engagement import engagement_thresholds

ROOT = Path(__file__).resolve().parents[3]
RIG = ROOT / "cases" / "harpoon_shift_rig.toml"


def _spec(*keys):
    return SimpleNamespace(factor=[SimpleNamespace(key=key) for key in keys], fixed={})


def _table(rows):
    frame = pd.DataFrame(rows, columns=["torque_springs.linear_rate_N_m", "initial.sleeve_speed_rpm", "engaged"])
    frame["status"] = "ok"
    frame["energy_criterion.minimum_speed_difference_rpm"] = 25.0
    return frame


BASE = {"initial": {"sleeve_speed_rpm": 60.0, "gear_speed_rpm": 0.0}}
SPEC = _spec("torque_springs.linear_rate_N_m", "initial.sleeve_speed_rpm")


def test_the_bracket_is_the_highest_speed_held_below_the_lowest_from_which_every_run_engaged():
    rows = [(1000.0, speed, speed >= 30.0) for speed in (10.0, 20.0, 30.0, 40.0)]
    rows += [(2000.0, speed, False) for speed in (10.0, 20.0, 30.0, 40.0)]
    found = engagement_thresholds(SPEC, _table(rows), BASE)
    soft, stiff = found["levels"]
    assert (soft["highest_not_engaged"], soft["lowest_engaged"]) == (20.0, 30.0)
    assert soft["estimate_rpm"] == 25.0 and soft["half_width_rpm"] == 5.0 and soft["monotonic"]
    assert soft["deviation_from_energy_criterion"] == pytest.approx(0.0, abs=1e-15)
    # never engaged: no threshold inside the sweep, only its upper bound
    assert stiff["lowest_engaged"] is None and stiff["highest_not_engaged"] == 40.0 and "estimate_rpm" not in stiff
    assert len(found["points"]) == 8


def test_a_run_that_engages_below_a_held_one_marks_the_level_not_monotonic():
    rows = [(1000.0, 10.0, False), (1000.0, 20.0, True), (1000.0, 30.0, False), (1000.0, 40.0, True)]
    rows += [(2000.0, 10.0, True)]
    level, _ = engagement_thresholds(SPEC, _table(rows), BASE)["levels"]
    assert (level["highest_not_engaged"], level["lowest_engaged"], level["monotonic"]) == (30.0, 40.0, False)


def test_the_speed_difference_subtracts_the_dog_gear_speed():
    rows = [(1000.0, speed, speed >= 130.0) for speed in (110.0, 120.0, 130.0)] + [(2000.0, 110.0, True)]
    base = {"initial": {"sleeve_speed_rpm": 120.0, "gear_speed_rpm": 100.0}}
    level, everywhere = engagement_thresholds(SPEC, _table(rows), base)["levels"]
    assert everywhere["highest_not_engaged"] is None and everywhere["lowest_engaged"] == 10.0
    assert (level["highest_not_engaged"], level["lowest_engaged"]) == (20.0, 30.0)


def test_no_map_without_engaged_or_without_the_speed_factor():
    rows = [(1000.0, 10.0, True), (2000.0, 20.0, True)]
    assert engagement_thresholds(SPEC, _table(rows).drop(columns="engaged"), BASE) is None
    assert engagement_thresholds(_spec("torque_springs.linear_rate_N_m"), _table(rows), BASE) is None


STUDY = """kind = "study"
name = "rig_map"
description = "two springs, three speeds"
base_case = "{rig}"
outputs = ["synchronization_time"]

[design]
method = "grid"

[[factor]]
key = "torque_springs.linear_rate_N_m"
values = [1024.0, 4000.0]

[[factor]]
key = "initial.sleeve_speed_rpm"
values = [30.0, 50.0, 75.0]
"""


def test_a_rig_study_maps_its_runs_and_reports_the_thresholds(tmp_path):
    path = tmp_path / "rig_map.toml"
    path.write_text(STUDY.format(rig=RIG.as_posix()))
    result = load_study(path).run(tmp_path / "out", scheduler="serial", progress=False)
    result.save()
    found = json.loads((tmp_path / "out" / "analysis.json").read_text())["engagement"]
    soft, stiff = found["levels"]
    # the single runs: the 1 mm wire engages from 50 rpm, the 4000 N/m spring only at 75 rpm
    case = load_case(RIG)
    for level in (soft, stiff):
        for speed in (level["highest_not_engaged"], level["lowest_engaged"]):
            run = simulate(
                case.updated({"torque_springs.linear_rate_N_m": level["value"], "initial.sleeve_speed_rpm": speed})
            )
            assert run.metrics["engaged"] == (speed == level["lowest_engaged"])
    assert (soft["highest_not_engaged"], soft["lowest_engaged"]) == (30.0, 50.0)
    assert (stiff["highest_not_engaged"], stiff["lowest_engaged"]) == (50.0, 75.0)
    page = (tmp_path / "out" / "report.html").read_text()
    assert "Minimum engagement speed" in page and 'id="fig-engagement_map"' in page
    assert (tmp_path / "out" / "figures" / "engagement_map.png").stat().st_size > 10_000
