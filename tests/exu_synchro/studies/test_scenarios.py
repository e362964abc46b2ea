"""A study over a scenario set: each point run in every scenario, weighted-mean measures, failures named."""

import math
import warnings

import pytest

from exu_synchro import simulate
from exu_synchro.cases import CaseError, load_case
from exu_synchro.results.measures import measures_of
from exu_synchro.studies import load_study
from exu_synchro.studies.engine import SERIAL

SCENARIOS = """
kind = "scenario_set"
name = "two_downshifts"
description = "a small and a large speed difference"

[[scenario]]
name = "small"
scenario_class = "downshift"
weight = 3.0
speed_difference_rpm = 150.0

[[scenario]]
name = "large"
scenario_class = "downshift"
weight = 1.0
speed_difference_rpm = 300.0
oil_temperature_C = 60.0
"""

STUDY = """
kind = "study"
name = "cone_over_scenarios"
description = "cone friction over two downshifts"
base_case = "{cases}/generic_synchronizer.toml"
scenarios = "scenarios.toml"
outputs = ["synchronization_time", "friction_work", "shift_force_integral"]

[design]
method = "grid"

[[factor]]
key = "cone.friction_coefficient"
values = [0.1, 0.12]
"""


@pytest.fixture
def scenario_study(write_study):
    write_study(SCENARIOS, "scenarios.toml")
    return write_study(STUDY)


def _case(path, changes):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped case's provenance warnings are tested elsewhere
        return load_case(path).updated(changes)


def test_each_point_runs_every_scenario_and_keeps_the_weighted_means(scenario_study, tmp_path):
    result = load_study(scenario_study).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    table = result.table
    assert result.stats.failed == 0 and len(table) == 2
    row = table[table["cone.friction_coefficient"] == 0.1].iloc[0]
    base = load_study(scenario_study).evaluator.source
    # the large scenario, run directly: gear at 1000 - 300 rpm, oil at 60 C
    large = measures_of(
        simulate(_case(base, {"cone.friction_coefficient": 0.1, "gear.speed_rpm": 700.0, "oil.temperature_C": 60.0}))
    )
    small = measures_of(simulate(_case(base, {"cone.friction_coefficient": 0.1, "gear.speed_rpm": 850.0})))
    for measure in ("synchronization_time", "friction_work", "shift_force_integral"):
        assert row[f"large.{measure}"] == large[measure]  # the same run, bit for bit
        assert row[f"small.{measure}"] == small[measure]
        assert row[measure] == pytest.approx((3.0 * small[measure] + large[measure]) / 4.0, rel=1e-15)
    # physics: twice the speed difference takes more friction work (~ (delta omega)^2 J / 2) and time
    assert row["large.friction_work"] > 3.0 * row["small.friction_work"]
    assert row["large.synchronization_time"] > row["small.synchronization_time"]
    assert math.isfinite(row["shift_force_integral"]) and row["shift_force_integral"] > 0.0


def test_a_scenario_the_concept_cannot_represent_is_refused_before_any_run(write_study):
    write_study(SCENARIOS.replace("oil_temperature_C = 60.0", "drag_torque_Nm = 2.0"), "scenarios.toml")
    with pytest.raises(CaseError, match=r"scenario\.large\.drag_torque_Nm: a synchronizer case cannot represent"):
        load_study(write_study(STUDY))


def test_outputs_must_be_common_measures_and_scenario_names_unique(write_study):
    write_study(SCENARIOS, "scenarios.toml")
    with pytest.raises(CaseError, match=r"outputs\.0: 'splash_loss' is no common measure"):
        load_study(write_study(STUDY.replace('"synchronization_time"', '"splash_loss"')))
    write_study(SCENARIOS.replace('name = "large"', 'name = "small"'), "scenarios.toml")
    with pytest.raises(CaseError, match=r"the names \['small'\] appear more than once"):
        load_study(write_study(STUDY))


def test_a_scenario_where_the_base_case_cannot_synchronize_stops_the_study_naming_it(write_study, tmp_path):
    """A failure in one scenario fails the point; for the base case it is the study's bad input (exit 2)."""
    stuck = '[[scenario]]\nname = "stuck"\nscenario_class = "downshift"\nweight = 1.0\nshift_force_N = 1.0\n'
    write_study(SCENARIOS + stuck, "scenarios.toml")  # 1 N gives less cone torque than the splash drag
    study = load_study(write_study(STUDY))
    refused = r"base_case: the base case does not run: scenario stuck: .*shift_force.force_N: the largest force"
    with pytest.raises(CaseError, match=refused):
        study.run(tmp_path / "out", scheduler=SERIAL, progress=False)
