"""Comparison layer: uniformity index, re-binning, duty-cycle accumulation, verdicts (hand computations),
the duty-cycle schema, and ``exu-synchro compare`` with broken cases among good ones."""

import json
import math
from pathlib import Path

import pytest

from exu_synchro.cases import CaseError, ScheduledShift, load_case, load_duty_cycle, shift_case_data
from exu_synchro.cli import main
from exu_synchro.comparison import Comparison, demo_case_files
from exu_synchro.comparison.metrics import seed_003_check
from exu_synchro.comparison.runner import RunOutcome, RunTask, run_tasks, run_with_followers
from exu_synchro.comparison.verdicts import TIE_TOLERANCE, metric_differences, verdicts
from exu_synchro.models.gearshift import gearshift_parts, groove_kinematics
from exu_synchro.report.text import short_labels, verdict_sentence, verdict_table

ROOT = Path(__file__).resolve().parents[3]
CASES = ROOT / "cases"
CYCLOIDAL = CASES / "robotized_2to3_cycloidal.toml"
CONSTANT_SPEED = CASES / "robotized_2to3_constant_speed.toml"
HARMONIC = CASES / "robotized_2to3_harmonic.toml"  # runs faster than the constant-speed law

SMALL_DUTY_CYCLE = """
kind = "duty_cycle"
name = "two_shifts"
description = "test schedule"
counts_basis = "per test"

[[shift]]
from_gear = 3
to_gear = 4
vehicle_speed_kmh = 45.0
count = 3

[[shift]]
from_gear = 4
to_gear = 3
vehicle_speed_kmh = 40.0
count = 2
"""


# -- differences, verdicts, labels -------------------------------------------------------------------

METRICS = {
    "a": {"shift_time": 0.100, "pin_uniformity_index": 0.5, "profile": "x", "impact_speeds": [1.0]},
    "b": {"shift_time": 0.110, "pin_uniformity_index": 0.6, "peak_pin_force": 0.0},
    "c": {"shift_time": 0.1005, "pin_uniformity_index": 0.2},
}


def test_metric_differences_to_the_reference():
    table = metric_differences(METRICS, "a")
    assert set(table) == {"shift_time", "pin_uniformity_index"}  # scalars of the reference only
    assert table["shift_time"]["b"]["minus_reference"] == pytest.approx(0.010)
    assert table["shift_time"]["b"]["relative_to_reference"] == pytest.approx(0.1)
    assert table["pin_uniformity_index"]["c"]["relative_to_reference"] == pytest.approx(-0.6)
    assert table["shift_time"]["a"]["minus_reference"] == 0.0
    zero = metric_differences({"r": {"m": 0.0}, "s": {"m": 1.0}}, "r")
    assert zero["m"]["s"]["relative_to_reference"] is None


def test_verdicts_hand_computation():
    rows = {row["metric"]: row for row in verdicts(METRICS)}
    time = rows["shift_time"]
    assert time["values"] == pytest.approx({"a": 100.0, "b": 110.0, "c": 100.5})  # display unit ms
    assert (time["winner"], time["runner_up"], time["worst"]) == ("a", "b", "b")
    assert time["best"] == ["a", "c"] and time["worst_cases"] == ["b"]  # c is 0.5 ms (0.45 % of 110) from a
    assert time["margin"] == pytest.approx(10.0)
    assert time["margin_percent"] == pytest.approx(100.0 * 10.0 / 110.0)  # of the row's scale
    assert not time["tie"] and time["tied"] == ["a", "c"]
    assert time["spread_percent"] == pytest.approx(100.0 * 10.0 / 110.0)
    uniformity = rows["pin_uniformity_index"]  # higher is better
    assert (uniformity["winner"], uniformity["runner_up"], uniformity["worst"]) == ("b", "a", "c")
    assert uniformity["margin_percent"] == pytest.approx(100.0 * 0.1 / 0.6)
    assert not uniformity["tie"] and uniformity["tied"] == ["b"]
    single = rows["peak_pin_force"]  # only b has it
    assert single["winner"] == "b" and single["runner_up"] is None
    assert "max_impact_speed" not in rows  # nobody has it


def test_verdict_sentences_and_table():
    rows = {row["metric"]: row for row in verdicts(METRICS)}
    assert verdict_sentence(rows["pin_uniformity_index"]) == "best: b by 16.7 % (0.1 -) over a; worst: c"
    assert verdict_sentence(rows["shift_time"]) == "best: a ~ c by 9.1 % (10 ms) over b; worst: b"
    zeros = verdicts(
        {"p": {"groove_velocity_step": 0.0}, "q": {"groove_velocity_step": 0.0}, "r": {"groove_velocity_step": 0.08}}
    )[0]
    assert not zeros["tie"] and zeros["best"] == ["p", "q"] and zeros["worst_cases"] == ["r"]
    assert verdict_sentence(rows["peak_pin_force"]) == "b (only case)"
    text = verdict_table({"cases": METRICS, "verdict": list(rows.values())})
    assert "shift time" in text and "best: b by 16.7 %" in text


def test_short_labels():
    names = ["robotized_2to3_cycloidal", "robotized_2to3_constant_speed"]
    assert short_labels(names) == {names[0]: "cycloidal", names[1]: "constant_speed"}
    assert short_labels(["a_x", "b_x"]) == {"a_x": "a_x", "b_x": "b_x"}
    assert short_labels(["only_one"]) == {"only_one": "only_one"}


def test_seed_003_check_on_constructed_metrics():
    base = {
        "kind": "gearshift",
        "shift": "2->3",
        "peak_pin_force": 1000.0,
        "max_impact_speed": 0.8,
        "shift_time": 0.1,
        "wear_groove_mean": 10.0,
        "wear_pin_peak": 5.0,
        "wear_total": 50.0,
        "peak_groove_speed": 0.1,
    }
    cases = {
        "cyc": {
            **base,
            "profile": "cycloidal",
            "law_continuity": 2,
            "groove_velocity_step": 0.0,
            "wear_groove_peak": 105.0,
        },
        "con": {
            **base,
            "profile": "constant_speed",
            "law_continuity": 0,
            "groove_velocity_step": 0.08,
            "wear_groove_peak": 100.0,
        },
    }
    check = seed_003_check(cases)
    assert check["cycloidal"] == "cyc" and check["constant_speed"] == "con"
    assert check["cycloidal_minus_constant_speed_percent"]["wear_groove_peak"] == pytest.approx(5.0)
    assert check["cycloidal_minus_constant_speed_percent"]["shift_time"] == pytest.approx(0.0)
    assert check["cycloidal_smoother"] and check["cycloidal_wears_groove_more"] and check["reproduced"]
    cases["cyc"]["wear_groove_peak"] = 95.0
    assert not seed_003_check(cases)["reproduced"]
    cases["con"]["shift"] = "3->4"  # no pair of the same shift
    assert seed_003_check(cases) is None


def test_groove_kinematics_are_exact():
    from exu_synchro.cases import parse_case

    data = load_case(CYCLOIDAL).model_dump()
    omega = 140.0 * 2.0 * math.pi / 60.0
    lift, rise = 9e-3, math.radians(100.0)
    case = parse_case(data)
    cycloidal = groove_kinematics(gearshift_parts(case).law, case.cam_speed)
    assert cycloidal["law_continuity"] == 2 and cycloidal["groove_velocity_step"] == 0.0
    # cycloidal h'' peak = 2 pi H / beta^2
    assert cycloidal["peak_groove_acceleration"] == pytest.approx(omega**2 * 2.0 * math.pi * lift / rise**2, rel=1e-6)
    data["cam"]["motion_law"] = "constant_speed"
    case = parse_case(data)
    constant = groove_kinematics(gearshift_parts(case).law, case.cam_speed)
    assert constant["law_continuity"] == 0
    assert constant["groove_velocity_step"] == pytest.approx(omega * lift / rise)  # H/beta at both ends


def test_exit_status_of_a_comparison():
    ok = RunOutcome("a", "a.toml", "ok")
    bad = RunOutcome("b", "b.toml", "bad input", "b.toml: kind: missing")
    failed = RunOutcome("c", "c.toml", "failed", "c.toml: simulation failed")
    assert Comparison({}, [ok, ok], {}, {}).exit_status == 0
    assert Comparison({}, [ok, failed], {}, {}).exit_status == 1
    assert Comparison({}, [ok], {"a": [failed]}, {}).exit_status == 1  # a duty-cycle shift failed
    assert Comparison({}, [bad, ok, failed], {}, {}).exit_status == 2  # bad input takes precedence


def test_worker_reports_bad_input_and_internal_errors_without_raising(monkeypatch):
    task = RunTask("x", "x.toml", {"kind": "gearshift"}, "exudyn")
    [outcome] = run_tasks([task], jobs=1, progress=False)
    assert outcome.status == "bad input" and "x.toml: gearbox: required field is missing" in outcome.message

    def broken(case, integrator):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr("exu_synchro.gear_change.any_case.simulate", broken)
    data = load_case(CYCLOIDAL).model_dump()
    [outcome] = run_tasks([RunTask("y", "y.toml", data, "exudyn")], jobs=1, progress=False)
    assert outcome.status == "failed"
    assert "internal error ZeroDivisionError: boom" in outcome.message


def test_followers_run_only_after_their_task_succeeded(monkeypatch):
    from types import SimpleNamespace

    ran = []

    def fake_simulate(case, integrator):
        ran.append(case.name)
        return SimpleNamespace(kind="gearshift", extra={}, metrics={})

    monkeypatch.setattr("exu_synchro.gear_change.any_case.simulate", fake_simulate)
    good = load_case(CYCLOIDAL).model_dump()
    tasks = [RunTask("good", "good.toml", good, "exudyn"), RunTask("bad", "bad.toml", {"kind": "gearshift"}, "exudyn")]
    shift = ScheduledShift(from_gear=3, to_gear=4, vehicle_speed_kmh=45.0, count=1)
    followers = {
        0: [RunTask("good 3->4", "good.toml [3->4]", shift_case_data(good, shift), "exudyn")],
        1: [RunTask("bad 3->4", "bad.toml [3->4]", good, "exudyn")],
    }
    outcomes, after = run_with_followers(tasks, followers, jobs=1, progress=False)
    assert [outcome.status for outcome in outcomes] == ["ok", "bad input"]
    assert [outcome.status for outcome in after[0]] == ["ok"]
    assert after[1] is None  # the bad case's follower never ran
    assert ran == [good["name"], shift_case_data(good, shift)["name"]]
    assert outcomes[0].result.history is None  # the raw history stays in the worker


# -- the duty-cycle file ---------------------------------------------------------------------------


def test_shipped_duty_cycle_validates():
    schedule = load_duty_cycle(CASES / "duty_cycle.toml")
    assert schedule.kind == "duty_cycle"
    assert [entry.label for entry in schedule.shift] == [
        "1->2",
        "2->3",
        "3->4",
        "4->5",
        "5->6",
        "6->5",
        "5->4",
        "4->3",
        "3->2",
        "2->1",
    ]
    assert all(entry.count > 0 and entry.vehicle_speed_kmh > 0 for entry in schedule.shift)


BAD_DUTY_CYCLES = {
    "same_gears": ("to_gear = 4\n", "to_gear = 3\n", "shift.0", "must differ"),
    "zero_count": ("count = 3\n", "count = 0\n", "shift.0.count", "must be within [1, 1e+09]"),
    "unknown_key": ("count = 3\n", "count = 3\ncolour = 1\n", "shift.0.colour", "unknown key"),
    "gear_out_of_range": ("from_gear = 4\n", "from_gear = 7\n", "shift.1.from_gear", "must be within [1, 6]"),
    "missing_basis": ('counts_basis = "per test"\n', "", "counts_basis", "missing"),
    "repeated_line": (
        "from_gear = 4\nto_gear = 3\nvehicle_speed_kmh = 40.0",
        "from_gear = 3\nto_gear = 4\nvehicle_speed_kmh = 45.0",
        "shift.1",
        "repeats shift 0",
    ),
}


@pytest.mark.parametrize("label", sorted(BAD_DUTY_CYCLES))
def test_bad_duty_cycle_names_file_field_reason(label, tmp_path):
    old, new, field, reason = BAD_DUTY_CYCLES[label]
    assert old in SMALL_DUTY_CYCLE
    path = tmp_path / f"{label}.toml"
    path.write_text(SMALL_DUTY_CYCLE.replace(old, new, 1))
    with pytest.raises(CaseError) as error:
        load_duty_cycle(path)
    line = str(error.value)
    assert str(path) in line and field in line and reason in line


def test_bad_duty_cycle_on_the_command_line_exits_2_before_any_run(tmp_path, capsys):
    path = tmp_path / "bad_duty.toml"
    path.write_text(SMALL_DUTY_CYCLE.replace("count = 3\n", "count = -3\n"))
    status = main(
        [
            "compare",
            str(CYCLOIDAL),
            str(CONSTANT_SPEED),
            "--duty-cycle",
            str(path),
            "--out",
            str(tmp_path / "out"),
            "--no-progress",
        ]
    )
    assert status == 2
    assert f"{path}: shift.0.count" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_nothing_runs_nothing_is_written(tmp_path, capsys):
    status = main(
        [
            "compare",
            str(tmp_path / "missing.toml"),
            str(CASES / "duty_cycle.toml"),
            "--out",
            str(tmp_path / "out"),
            "--no-progress",
        ]
    )
    assert status == 2
    errors = capsys.readouterr().err
    assert f"{tmp_path / 'missing.toml'}: (file): file not found" in errors
    assert "duty_cycle.toml: kind: a duty cycle is not a case to compare" in errors
    assert not (tmp_path / "out").exists()


def test_run_refuses_a_duty_cycle(tmp_path, capsys):
    assert main(["run", str(CASES / "duty_cycle.toml"), "--out", str(tmp_path / "out")]) == 2
    assert "duty_cycle.toml: kind: a duty cycle is a shift schedule, not a case to run" in capsys.readouterr().err


def test_compare_needs_two_cases(capsys):
    assert main(["compare", str(CYCLOIDAL), "--no-progress"]) == 2
    assert "at least two" in capsys.readouterr().err


def test_shift_case_data_overrides_gears_and_speed_only():
    base = load_case(CYCLOIDAL).model_dump()
    entry = ScheduledShift(from_gear=4, to_gear=3, vehicle_speed_kmh=40.0, count=2)
    data = shift_case_data(base, entry)
    assert data["gearbox"]["from_gear"] == 4 and data["gearbox"]["to_gear"] == 3
    assert data["gearbox"]["vehicle_speed_kmh"] == 40.0
    assert data["cam"] == base["cam"] and data["pin"] == base["pin"]
    assert base["gearbox"]["from_gear"] == 2  # the base is not modified
    assert data["name"] != base["name"]


def test_demo_cases_are_the_pair_then_the_other_2to3_laws(tmp_path):
    for name in (
        "robotized_2to3_harmonic",
        "robotized_2to3_constant_speed",
        "robotized_3to4_cycloidal",
        "robotized_2to3_cycloidal",
        "robotized_2to3_polynomial_345",
    ):
        (tmp_path / f"{name}.toml").write_text("")
    (tmp_path / "robotized_2to3_cycloidal_detailed.toml").write_text('[synchronizer]\nfidelity = "detailed"\n')
    assert [path.stem for path in demo_case_files(tmp_path)] == [
        "robotized_2to3_cycloidal",
        "robotized_2to3_constant_speed",
        "robotized_2to3_harmonic",
        "robotized_2to3_polynomial_345",
    ]


# -- compare with broken cases among good ones (real runs, two cores) ---------------------------------


@pytest.fixture(scope="module")
def broken_among_good(tmp_path_factory):
    folder = tmp_path_factory.mktemp("compare")
    text = CYCLOIDAL.read_text()
    bad_input = folder / "bad_input.toml"
    bad_input.write_text(
        text.replace("lift_mm = 9.0", "lift_mm = -9.0").replace(
            'name = "robotized_2to3_cycloidal"', 'name = "bad_input"'
        )
    )
    duplicate = folder / "duplicate_name.toml"
    duplicate.write_text(text)
    failing = folder / "too_fast_for_first.toml"  # 1->2 at 50 km/h: the cone cannot synchronize within the rise
    failing.write_text(
        text.replace("from_gear = 2 ", "from_gear = 1 ")
        .replace("to_gear = 3 ", "to_gear = 2 ")
        .replace('name = "robotized_2to3_cycloidal"', 'name = "too_fast_for_first"')
    )
    duty = folder / "duty.toml"
    duty.write_text(SMALL_DUTY_CYCLE)
    out = folder / "out"
    arguments = [
        "compare",
        str(CYCLOIDAL),
        str(bad_input),
        str(HARMONIC),
        str(failing),
        str(duplicate),
        "--out",
        str(out),
        "--duty-cycle",
        str(duty),
        "--no-progress",
        "--jobs",
        "2",
    ]
    return {"arguments": arguments, "out": out, "bad_input": bad_input, "failing": failing, "duplicate": duplicate}


@pytest.fixture(scope="module")
def compared(broken_among_good):
    import contextlib
    import io

    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        status = main(broken_among_good["arguments"])
    data = json.loads((broken_among_good["out"] / "comparison.json").read_text())
    return {
        **broken_among_good,
        "status": status,
        "stdout": stdout.getvalue(),
        "stderr": stderr.getvalue(),
        "data": data,
    }


def test_broken_cases_are_reported_and_the_others_compared(compared):
    assert compared["status"] == 2  # documented: bad input among the cases -> 2, even though others ran
    errors = [line for line in compared["stderr"].splitlines() if line.startswith("error:")]
    assert any(f"{compared['bad_input']}: cam.lift_mm" in line and "must be within" in line for line in errors)
    assert any(str(compared["failing"]) in line and "simulation failed in phase II" in line for line in errors)
    assert any(str(compared["duplicate"]) in line and "already used" in line for line in errors)
    assert any("3 of 5 case(s) did not run" in line for line in errors)
    data = compared["data"]
    assert list(data["cases"]) == ["robotized_2to3_cycloidal", "robotized_2to3_harmonic"]
    failed = {Path(entry["file"]).name: entry["status"] for entry in data["failed"]}
    assert failed == {
        "bad_input.toml": "bad input",
        "too_fast_for_first.toml": "failed",
        "duplicate_name.toml": "bad input",
    }
    assert "cycloidal" in compared["stdout"] and "verdict" in compared["stdout"]  # the verdict table is printed
    page = (compared["out"] / "report.html").read_text()
    assert 'id="failed"' in page and "3 case(s) did not run" in page
    for path in (compared["bad_input"], compared["failing"], compared["duplicate"]):
        assert str(path) in page
    for name in data["cases"]:
        assert (compared["out"] / "cases" / name / "summary.json").is_file()


def test_comparison_json_keys(compared):
    data = compared["data"]
    assert {
        "schema",
        "created",
        "command",
        "integrator",
        "reference",
        "cases",
        "failed",
        "differences",
        "verdict",
        "seed_003",
        "definitions",
        "duty_cycle",
        "wall_time",
    } <= set(data)
    assert data["seed_003"] is None  # no cycloidal / constant-speed pair among these cases
    assert data["reference"] == "robotized_2to3_cycloidal"
    for metrics in data["cases"].values():
        assert {
            "shift_time",
            "synchronization_time",
            "phase_durations_ms",
            "impact_speeds",
            "max_impact_speed",
            "peak_pin_force",
            "law_continuity",
            "groove_velocity_step",
            "peak_groove_speed",
            "wear_pin_peak",
            "wear_pin_mean",
            "pin_uniformity_index",
            "wear_groove_peak",
            "wear_groove_mean",
            "groove_uniformity_index",
            "wear_total",
            "duty_cycle_wear_total",
            "file",
        } <= set(metrics)
        assert set(metrics["phase_durations_ms"]) == {"I", "II", "III"}
        assert sum(metrics["phase_durations_ms"].values()) == pytest.approx(1e3 * metrics["shift_time"])
        assert metrics["max_impact_speed"] == pytest.approx(max(metrics["impact_speeds"]))
        assert 1.0 / 17 <= metrics["pin_uniformity_index"] <= 1.0
        assert metrics["wear_pin_peak"] >= metrics["wear_pin_mean"] > 0.0
    cyc, con = (data["cases"][name]["shift_time"] for name in data["cases"])
    difference = data["differences"]["shift_time"]["robotized_2to3_harmonic"]
    assert difference["minus_reference"] == pytest.approx(con - cyc)
    assert difference["relative_to_reference"] == pytest.approx((con - cyc) / cyc)
    rows = {row["metric"]: row for row in data["verdict"]}
    assert rows["shift_time"]["winner"] in data["cases"]
    assert set(rows["wear_total"]["values"]) == set(data["cases"])
    assert data["definitions"]["tie_tolerance"] == TIE_TOLERANCE
    assert data["definitions"]["tie_tolerance_per_metric"] == {"pin_force_at_ring_contact": 0.05}
    # the step tolerance (5 %) widened to the measured Exudyn/RADAU5 spread of this metric (6.7 %)
    assert rows["pin_force_at_ring_contact"]["step_tolerance_percent"] == pytest.approx(5.0)
    assert rows["pin_force_at_ring_contact"]["integrator_spread_percent"] == pytest.approx(6.7)
    assert rows["pin_force_at_ring_contact"]["tolerance_percent"] == pytest.approx(6.7)


def test_duty_cycle_is_accumulated_consistently(compared):
    duty = compared["data"]["duty_cycle"]
    assert [entry["shift"] for entry in duty["schedule"]] == ["3->4", "4->3"]
    assert set(duty["cases"]) == {"robotized_2to3_cycloidal", "robotized_2to3_harmonic"}  # not the failed one
    for name, case in duty["cases"].items():
        assert case["status"] == "ok"
        assert [line["count"] for line in case["per_shift"]] == [3, 2]
        for line in case["per_shift"]:
            assert line["contribution"] == pytest.approx(line["count"] * line["wear_per_shift"])
        assert sum(line["share"] for line in case["per_shift"]) == pytest.approx(1.0)
        assert case["wear_total"] == pytest.approx(sum(line["contribution"] for line in case["per_shift"]))
        gears = case["by_engaged_gear"]
        assert {gear: track["engagements"] for gear, track in gears.items()} == {"3": 2, "4": 3}
        assert gears["4"]["wear_total"] == pytest.approx(case["per_shift"][0]["contribution"])
        assert case["worst_pin_peak"]["value"] == pytest.approx(max(t["wear_pin_peak"] for t in gears.values()))
        assert compared["data"]["cases"][name]["duty_cycle_wear_total"] == pytest.approx(case["wear_total"])


@pytest.mark.parametrize("jobs", ["0", "-2", "two"])
def test_a_bad_worker_count_exits_2_with_the_reason(jobs, capsys):
    with pytest.raises(SystemExit) as stop:
        main(["demo", "--jobs", jobs])
    assert stop.value.code == 2
    assert "--jobs" in capsys.readouterr().err
