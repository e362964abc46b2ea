"""Studies on a whole gear change (a ``gear_change`` base case): a row equals the single run's summary, the whole
run's quantities are the outputs, and the shipped drum study loads."""

import json
import math
from pathlib import Path

from exu_synchro.cases import load_case
from exu_synchro.gear_change import run_gear_change
from exu_synchro.gear_change.result import RUN_QUANTITIES
from exu_synchro.studies import load_study

ROOT = Path(__file__).resolve().parents[3]
UPSHIFT = ROOT / "cases" / "drum_2to3_cycloidal.toml"
OUTPUTS = ["torque_gap", "pull_out_force", "peak_pin_force_in", "neutral_duration"]

STUDY = """
kind = "study"
name = "gear_change_torque"
description = "test: one engine torque on the 2->3 change"
base_case = "{cases}/drum_2to3_cycloidal.toml"
outputs = OUTPUTS

[design]
method = "grid"

[[factor]]
key = "clutch.engine_torque_Nm"
values = [100.0]
""".replace("OUTPUTS", json.dumps(OUTPUTS))


def test_a_study_row_of_a_gear_change_equals_the_single_run(write_study, tmp_path):
    study = load_study(write_study(STUDY))
    result = study.run(tmp_path / "out", scheduler="serial", progress=False)
    [row] = result.table.to_dict("records")
    assert row["status"] == "ok" and row["clutch.engine_torque_Nm"] == 100.0
    single = run_gear_change(load_case(UPSHIFT).updated({"clutch.engine_torque_Nm": 100.0}), "exudyn").metrics
    [change] = single["changes"]
    # the same deterministic run in another call: equal up to the last bits of the summation order
    for output in OUTPUTS:
        assert math.isclose(row[output], single[output], rel_tol=1e-9), output
    assert math.isclose(row["torque_gap"], change["torque_gap"], rel_tol=1e-9)
    assert math.isclose(row["neutral_duration"], change["torque_gap_parts_ms"]["neutral"] * 1e-3, rel_tol=1e-9)
    # the per-change table travels as JSON text, the flank wear as dotted columns
    assert json.loads(row["changes"])[0]["change"] == "2->3"
    assert math.isclose(row["flank_wear.1-2.minus"], single["flank_wear"]["1-2"]["minus"], rel_tol=1e-9)
    # the base case's own run (row -1) opens the clutch from 150 N m: the dog torque left at the release, and with
    # it the pull-out force 2 T / d_m tan(phi + rho), is larger than from 100 N m
    assert result.base_outputs["pull_out_force"] > row["pull_out_force"]


def test_the_shipped_drum_study_loads_with_whole_change_outputs():
    study = load_study(ROOT / "studies" / "drum_torque_gap.toml")
    assert study.base_data["kind"] == "gear_change" and len(study.points()) == 9
    assert set(study.spec.outputs) <= set(RUN_QUANTITIES)
