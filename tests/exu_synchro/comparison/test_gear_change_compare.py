"""``exu-synchro compare`` on whole gear changes (kind gear_change): comparison.json against the single runs, the
verdict, the report's figures and tables, the per-change rows of a run of several changes, and the refusal to
compare a whole change with a single stroke."""

import json
import math
import pickle
from pathlib import Path

import pytest

from exu_synchro.cases import load_case
from exu_synchro.cli import main
from exu_synchro.comparison.verdicts import GEAR_CHANGE_METRICS, verdict_metrics, verdicts
from exu_synchro.gear_change import run_gear_change
from exu_synchro.gear_change.result import RUN_QUANTITIES, TORQUE_GAP_PARTS

CASES = Path(__file__).resolve().parents[3] / "cases"
CYCLOIDAL = CASES / "drum_2to3_cycloidal.toml"
CONSTANT_SPEED = CASES / "drum_2to3_constant_speed.toml"
DOWNSHIFT = CASES / "drum_3to2_cycloidal.toml"
STROKE = CASES / "robotized_2to3_cycloidal.toml"
FIGURES = ("gear_change_timeline", "gear_change_pin_forces", "gear_change_drums")


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    """The two 2->3 laws compared with figures: (exit status, comparison.json, report.html, output folder)."""
    out = tmp_path_factory.mktemp("compare") / "out"
    status = main(["compare", str(CYCLOIDAL), str(CONSTANT_SPEED), "--out", str(out), "--no-progress"])
    data = json.loads((out / "comparison.json").read_text())
    return status, data, (out / "report.html").read_text(encoding="utf-8"), out


@pytest.fixture(scope="module")
def single_runs():
    """The same two cases run here, one by one, as ``exu-synchro run`` runs them."""
    return {path.stem: run_gear_change(load_case(path), "exudyn") for path in (CYCLOIDAL, CONSTANT_SPEED)}


def test_compare_on_two_drums_exits_0_and_reports_the_single_runs_quantities(compared, single_runs):
    status, data, _, _ = compared
    assert status == 0 and not data["failed"]
    for name, result in single_runs.items():
        case = data["cases"][name]
        summary = result.metrics
        [change] = summary["changes"]
        # the same deterministic run in a worker process: equal up to the last bits of the summation order
        assert math.isclose(case["torque_gap"], change["torque_gap"], rel_tol=1e-9)
        assert math.isclose(case["torque_gap"], summary["torque_gap"], rel_tol=1e-9)
        [row] = case["changes"]
        for part in TORQUE_GAP_PARTS:
            assert math.isclose(row[f"{part}_duration"] * 1e3, change["torque_gap_parts_ms"][part], rel_tol=1e-9)
        for key in ("pull_out_force", "peak_pin_force_out", "peak_pin_force_in", "peak_cam_torque", "cam_work"):
            assert math.isclose(case[key], change[key], rel_tol=1e-9), key
        for groove, flanks in summary["flank_wear"].items():
            for flank, wear in flanks.items():
                assert math.isclose(case["flank_wear"][groove][flank], wear, rel_tol=1e-9)
        assert case["energy_balance_error"] < 1e-3  # the runner's acceptance (docs/barrel_cam.md)
        # the parts add up to the gap (the result's definition), to round-off
        assert math.isclose(sum(row[f"{part}_duration"] for part in TORQUE_GAP_PARTS), row["torque_gap"], rel_tol=1e-12)


def test_the_verdict_says_which_law_has_the_shorter_torque_gap(compared, single_runs):
    _, data, _, _ = compared
    rows = {row["metric"]: row for row in data["verdict"]}
    gap = {name: result.metrics["torque_gap"] for name, result in single_runs.items()}
    shorter = min(gap, key=gap.get)
    assert abs(gap["drum_2to3_cycloidal"] - gap["drum_2to3_constant_speed"]) > 0.01 * max(gap.values())
    row = rows["torque_gap"]
    assert row["unit"] == "ms" and row["best"] == [shorter] and not row["tie"] and row["refused"] is None
    assert math.isclose(row["values"][shorter], gap[shorter] * 1e3, rel_tol=1e-9)  # shown in ms
    assert rows["pull_out_force"]["unit"] == "N" and rows["peak_cam_torque"]["unit"] == "N m"
    assert rows["clutch_closing_duration"]["tie"]  # both close the clutch in the case's 80 ms
    # a single change: no total and no per-change rows, and no row of a single stroke's metrics
    assert set(rows) == {spec.key for spec in GEAR_CHANGE_METRICS}
    assert "torque_gap" in data["definitions"]


def test_the_report_has_the_whole_change_section_and_its_figures(compared):
    _, _, page, out = compared
    assert "Whole gear changes" in page and "Recommendation:" in page
    for key in FIGURES:
        assert f'id="fig-{key}"' in page and (out / f"{key}.png").stat().st_size > 10_000
    assert "Phase timeline" not in page  # a whole change has no phases of its own: its parts are the timeline
    for heading in ("torque gap [ms]", "pull-out force [N]", "peak pin force out [N]", "groove 1-2, minus flank"):
        assert heading in page


def test_a_kept_run_is_plain_data_with_its_traces(compared):
    _, _, _, out = compared
    folder = out / "cases" / "drum_2to3_cycloidal"
    kept = pickle.loads((folder / "result.pickle").read_bytes())["result"]
    assert kept.kind == "gear_change" and kept.history is None
    [change] = kept.figure_data["changes"]
    assert [stroke["role"] for stroke in change["strokes"]] == ["out", "in"]
    header = (folder / "timeseries.csv").read_text().splitlines()[0]
    assert header == "change,stroke,groove,time_ms,cam_angle_deg,sleeve_mm,pin_force_N,cam_torque_Nm"


def test_a_gear_change_beside_a_single_stroke_is_refused_with_exit_2_naming_the_file(tmp_path, capsys):
    """The first valid case sets what is compared (here the single stroke, the faster run); the other is refused."""
    out = tmp_path / "out"
    status = main(["compare", str(STROKE), str(CYCLOIDAL), "--out", str(out), "--no-progress", "--no-figures"])
    error = capsys.readouterr().err
    assert status == 2
    assert f"{CYCLOIDAL}: kind: this whole gear change (kind gear_change) is not compared with the gearshift " in error
    data = json.loads((out / "comparison.json").read_text())
    assert list(data["cases"]) == ["robotized_2to3_cycloidal"] and data["failed"][0]["status"] == "bad input"


def _metrics(torque_gaps: dict[str, list[float]]) -> dict:
    """Comparison metrics of runs with the given changes' torque gaps [s] (every other quantity 1)."""
    out = {}
    for name, gaps in torque_gaps.items():
        changes = [
            {**dict.fromkeys(RUN_QUANTITIES, 1.0), "change": f"{k + 1}->{k + 2}", "torque_gap": gap}
            for k, gap in enumerate(gaps)
        ]
        metrics = {**changes[0], "kind": "gear_change", "shift": "->".join(map(str, range(1, len(gaps) + 2)))}
        metrics.update(changes=changes, torque_gap=max(gaps), torque_gap_total=sum(gaps))
        metrics.update({f"torque_gap[{c['change']}]": c["torque_gap"] for c in changes} if len(gaps) > 1 else {})
        out[name] = metrics
    return out


def test_a_run_of_several_changes_has_a_verdict_row_per_change_and_the_total():
    cases = _metrics({"a": [0.30, 0.32, 0.310], "b": [0.33, 0.30, 0.308]})
    rows = {row["metric"]: row for row in verdicts(cases, verdict_metrics(cases))}
    assert rows["torque_gap[1->2]"]["best"] == ["a"] and rows["torque_gap[2->3]"]["best"] == ["b"]
    assert rows["torque_gap[3->4]"]["tie"] and rows["torque_gap[1->2]"]["label"] == "torque gap of 1->2"
    assert rows["torque_gap_total"]["tie"]  # 0.930 s against 0.938 s: within 1 %
    assert rows["torque_gap"]["best"] == ["a"]  # the longest change: 320 ms against 330 ms


def test_an_upshift_and_a_downshift_are_shown_but_not_ranked():
    cases = _metrics({"up": [0.30]})
    cases["down"] = {**cases["up"], "shift": "3->2", "torque_gap": 0.35}
    rows = verdicts(cases, verdict_metrics(cases))
    assert rows and all("different shifts (1->2, 3->2)" in (row["refused"] or "") for row in rows)


@pytest.mark.slow
def test_compare_an_upshift_with_a_downshift(tmp_path):
    """The two changes run, their quantities are reported side by side, and no row ranks them."""
    out = tmp_path / "out"
    assert main(["compare", str(CYCLOIDAL), str(DOWNSHIFT), "--out", str(out), "--no-progress", "--no-figures"]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert [data["cases"][name]["shift"] for name in data["cases"]] == ["2->3", "3->2"]
    assert all(row["refused"] for row in data["verdict"])
    for name in data["cases"]:
        summary = json.loads((out / "cases" / name / "summary.json").read_text())
        assert data["cases"][name]["torque_gap"] == summary["changes"][0]["torque_gap"]


def test_a_duty_cycle_with_only_whole_changes_exits_2_naming_the_option(tmp_path, capsys):
    """The shipped schedule is one of engagement strokes: with no gearshift case it has nothing to run."""
    out = tmp_path / "out"
    duty = str(CASES / "duty_cycle.toml")
    status = main(["compare", str(CYCLOIDAL), str(DOWNSHIFT), "--out", str(out), "--duty-cycle", duty, "--no-progress"])
    assert status == 2
    message = capsys.readouterr().err
    assert "duty_cycle.toml: --duty-cycle: applies to gearshift cases only" in message and "gear_change" in message
    assert not out.exists()  # refused before any run
