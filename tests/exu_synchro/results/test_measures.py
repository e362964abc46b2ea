"""The common measures are each concept's own results, and every scenario quantity lands on its case key."""

import math
import warnings

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import load_case, parse_case, read_case_data
from exu_synchro.cases.measures import MEASURES
from exu_synchro.cases.overrides import apply_overrides, value_at
from exu_synchro.cases.scenario_set import SCENARIO_KEYS, Scenario, scenario_overrides
from exu_synchro.results.measures import MEASURES_OF_KIND, measures_of
from exu_synchro.results.result import trapezoid_integral

from ...conftest import CASES

#: a shipped case of every kind that gives measures
CONCEPT_CASES = {
    "synchronizer": "generic_synchronizer",
    "self_energizing": "self_energizing_11to9",
    "harpoon_shift": "harpoon_shift_speed_difference",
}


def _load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped cases' provenance warnings are tested elsewhere
        return load_case(CASES / f"{name}.toml")


def test_every_kind_with_measures_has_a_shipped_case_here():
    assert set(CONCEPT_CASES) == set(MEASURES_OF_KIND) == set(SCENARIO_KEYS)


def test_the_cone_synchronizers_measures_are_its_summary_and_its_series():
    result = simulate(_load("generic_synchronizer"))
    measures, m = measures_of(result), result.metrics
    assert set(measures) <= set(MEASURES)
    for name in ("shift_time", "synchronization_time", "friction_work", "peak_shift_force"):
        assert measures[name] == m[name]
    cone = result.case.cone
    assert measures["specific_friction_work"] == pytest.approx(
        m["friction_work"] / (2 * math.pi * cone.mean_radius * 1e3 * cone.contact_length * 1e3), rel=1e-12
    )
    # the integral over phase 2 alone: the force is the table's (problem B) there
    main = np.asarray(result.series["phase"]) == "2"
    expected = trapezoid_integral(np.where(main, result.series["shift_force"], 0.0), result.time)
    assert measures["shift_force_integral"] == expected > 0.0
    after = result.time >= m["synchronization_time"]
    assert measures["second_bump"] == result.series["shift_force"][after].max()


@pytest.mark.slow
def test_the_self_energizing_measures_are_its_summary():
    result = simulate(_load("self_energizing_11to9"))
    measures, m = measures_of(result), result.metrics
    assert measures["shift_force_integral"] == m["time_synchronization_integral"]
    for name in ("shift_time", "synchronization_time", "friction_work", "peak_shift_force"):
        assert measures[name] == m[name]


@pytest.mark.parametrize("kind", sorted(SCENARIO_KEYS))
def test_every_scenario_quantity_sets_a_key_of_the_shipped_case_and_validates(kind):
    data = read_case_data(CASES / f"{CONCEPT_CASES[kind]}.toml")
    values = {
        "speed_difference_rpm": 250.0,
        "reflected_inertia_kgm2": 0.3,
        "oil_temperature_C": 40.0,
        "drag_torque_Nm": 2.0,
        "shift_force_N": 400.0,
        "supply_pressure_bar": 7.0,
    }
    for quantity in SCENARIO_KEYS[kind]:
        scenario = Scenario(name="s", scenario_class="c", weight=1.0, **{quantity: values[quantity]})
        overrides = scenario_overrides(kind, data, scenario, "test")
        changed = apply_overrides(data, overrides)
        for key, value in overrides.items():
            assert value_at(changed, key) == value and value_at(data, key) is not None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            parse_case(changed, "test")  # the case in the scenario is a valid case


def test_the_harpoon_shifts_measures_and_a_run_that_does_not_engage():
    result = simulate(_load("harpoon_shift_speed_difference"))
    measures, m = measures_of(result), result.metrics
    assert m["engaged"] and measures["synchronization_time"] == m["engagement_duration"]
    assert measures["peak_driveline_torque"] == m["peak_coupling_torque"] > 0.0
    assert "specific_friction_work" not in measures  # no friction cone
    result.metrics["engaged"], result.metrics["end_stage"] = False, "4"
    with pytest.raises(ValueError, match="no engagement: the run stopped in stage 4"):
        measures_of(result)
