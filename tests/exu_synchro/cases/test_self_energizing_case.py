"""The self-energizing case: SI by the stem, the boost quantities, and bad input refused naming its field."""

import copy
import math
from pathlib import Path

import pytest

from exu_synchro.cases import CaseError
from exu_synchro.cases.loader import parse_case, read_case_data
from exu_synchro.cli import EXIT_BAD_INPUT, main

CASES = Path(__file__).resolve().parents[3] / "cases"
BASE = read_case_data(CASES / "self_energizing_11to9.toml")


def _changed(changes: dict, removed=()) -> dict:
    data = copy.deepcopy(BASE)
    for key in removed:
        data.pop(key)
    for dotted, value in changes.items():
        *tables, key = dotted.split(".")
        table = data
        for name in tables:
            table = table.setdefault(name, {})
        table[key] = value
    return data


def _problem(changes: dict, removed=()) -> tuple[str, str]:
    with pytest.raises(CaseError) as caught:
        parse_case(_changed(changes, removed), "case.toml")
    assert len(caught.value.problems) == 1, caught.value.problems
    return caught.value.problems[0]


def test_the_shipped_case_reads_si_and_its_boost_quantities():
    case = parse_case(copy.deepcopy(BASE))
    assert case.cone.mean_radius == 0.085 and case.sleeve.free_flight == pytest.approx(3e-3)
    lever = 0.1 * 0.085 / math.sin(math.radians(7.5))
    assert case.boost_gain == pytest.approx(math.tan(math.radians(24.0)) / 0.07 * lever, rel=1e-12)
    spring = case.disc_spring.spring
    assert case.boost_limit == pytest.approx(spring.force(0.3e-3 + 0.55e-3), rel=1e-12)
    area = math.pi * 0.02**2
    assert case.largest_drive_force == pytest.approx((8.0e5 - 1.013e5) * area, rel=1e-12)
    without = parse_case(_changed({"claw_plate.boost": False}))
    assert without.boost_gain == 0.0 and without.boost_limit == 0.0


BAD = {
    # (changes, removed tables) -> (field, part of the reason)
    "self-locking ramp": ({"claw_plate.ramp_angle_deg": 60.0}, (), "claw_plate.ramp_angle_deg", "self-lock"),
    "spring flat before the stop": (
        {"claw_plate.largest_backward_travel_mm": 1.0},
        (),
        "disc_spring.free_height_mm",
        "boost clearance",
    ),
    "steep disc": ({"disc_spring.free_height_mm": 2.4}, (), "disc_spring.free_height_mm", "sqrt(2)"),
    "supply too low for the plunger": (
        {"actuator.supply_pressure_bar": 1.5},
        (),
        "actuator.supply_pressure_bar",
        "never reaches the plunger",
    ),
    "supply too low against the drag": (
        {"actuator.supply_pressure_bar": 2.5, "clutch_gear.drag_torque_Nm": 150.0},
        (),
        "actuator.supply_pressure_bar",
        "never be synchronized",
    ),
    "blocker gives way": ({"blocker.chamfer_angle_deg": 20.0}, (), "blocker.chamfer_angle_deg", "gives way"),
    "two drives": ({"shift_force.time_ms": [0.0], "shift_force.force_N": [500.0]}, (), "actuator", "exactly one"),
    "no drive": ({}, ("actuator",), "actuator", "exactly one"),
    "step too coarse for the teeth": ({"simulation.step_size_ms": 1.0}, (), "simulation.step_size_ms", "period"),
    "gear tips inside the blocker": ({"clutch_gear.tip_distance_mm": 4.0}, (), "clutch_gear.tip_distance_mm", "past"),
    "nothing to synchronize": ({"clutch_gear.initial_speed_rpm": 0.0}, (), "clutch_gear.initial_speed_rpm", ""),
    "engagement shorter than the chamfers": (
        {"clutch_gear.engagement_travel_mm": 1.0},
        (),
        "clutch_gear.engagement_travel_mm",
        "chamfer",
    ),
    "stroke shorter than the shift": ({"actuator.stroke_mm": 10.0}, (), "actuator.stroke_mm", "travel"),
}


@pytest.mark.parametrize("label", sorted(BAD))
def test_bad_input_is_refused_naming_the_field(label):
    changes, removed, field, reason = BAD[label]
    problem_field, problem_reason = _problem(changes, removed)
    assert problem_field == field and reason in problem_reason, (problem_field, problem_reason)


def test_a_force_table_drive_is_accepted_and_checked():
    table = {"shift_force.time_ms": [0.0, 200.0], "shift_force.force_N": [0.0, 700.0]}
    case = parse_case(_changed(table, removed=("actuator",)))
    assert case.largest_drive_force == 700.0
    field, reason = _problem({**table, "shift_force.force_N": [0.0, 150.0]}, removed=("actuator",))
    assert field == "shift_force.force_N" and "never reaches the plunger" in reason


def test_the_command_line_exits_2_on_a_self_locking_ramp(tmp_path, monkeypatch, capsys):
    text = (CASES / "self_energizing_11to9.toml").read_text()
    bad = text.replace("ramp_angle_deg = 24.0", "ramp_angle_deg = 60.0", 1)
    assert bad != text
    (tmp_path / "case.toml").write_text(bad)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "case.toml", "--out", "out"]) == EXIT_BAD_INPUT
    assert "case.toml: claw_plate.ramp_angle_deg: " in capsys.readouterr().err
    assert not (tmp_path / "out").exists()
