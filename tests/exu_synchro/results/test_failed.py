"""A failed run leaves a marked partial history: the rows up to the failure, a summary that says it failed."""

import json

import numpy as np
import pandas as pd
import pytest

from exu_synchro.solvers.history import FAILED_EVENT

KINDS = [("generic_synchronizer", "1c"), ("robotized_2to3_cycloidal", "I")]


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
@pytest.mark.parametrize(("name", "phase"), KINDS)
def test_a_failed_run_carries_its_history_up_to_the_failure(failed_run, name, phase, integrator):
    error = failed_run(name, integrator)
    assert error.phase == phase and "time limit" in error.cause
    history, result = error.history, error.result
    assert history is not None and history.time.size > 100  # the samples of 20 ms, not an empty shell
    assert history.time[-1] <= error.time <= 20e-3  # the conftest's time limit
    assert history.phases[-1].name == phase and history.phases[-1].end_event == FAILED_EVENT
    assert result.status == "failed" and result.metrics == {}
    assert result.failure == {"phase": phase, "time": error.time, "reason": error.cause}
    np.testing.assert_array_equal(result.time, history.time)
    assert all(len(values) == history.time.size for values in result.series.values())
    assert result.phases[-1].end_event == FAILED_EVENT and result.phases[-1].end == history.time[-1]


@pytest.mark.parametrize(("name", "phase"), KINDS)
def test_a_failed_run_saves_its_rows_and_a_marked_summary(failed_run, shipped_run, name, phase, tmp_path):
    error = failed_run(name)
    files = error.result.save(tmp_path, parquet=True)
    assert set(files) == {"timeseries", "parquet", "summary"}  # no figure of a run that stopped early
    rows = pd.read_csv(files["timeseries"])
    assert list(rows.columns) == list(pd.read_csv(shipped_run(name).to_csv(tmp_path / "whole.csv")).columns)
    assert len(rows) == error.history.time.size and rows["t [s]"].iloc[-1] <= error.time
    summary = json.loads(files["summary"].read_text())
    assert summary["status"] == "failed"
    assert summary["failure"] == {"phase": phase, "time": error.time, "reason": error.cause}
    assert summary["phases"][-1]["end_event"] == FAILED_EVENT
    assert "shift_time" not in summary and "provenance" in summary


def test_a_successful_run_says_ok(shipped_run):
    summary = shipped_run("generic_synchronizer").summary()
    assert summary["status"] == "ok" and "failure" not in summary
