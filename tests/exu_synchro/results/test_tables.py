"""The time series as tables: the DataFrame has timeseries.csv's columns and units and round-trips it; Parquet too.

Tolerance: the CSV holds 9 significant digits, so the values read back agree to ``rtol=1e-8``;
Parquet holds the float64 values themselves (exact).
"""

import json

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from exu_synchro.results import read_timeseries
from exu_synchro.results.result import TIMESERIES_PARQUET
from exu_synchro.results.tables import SUMMARY_METADATA

RUNS = ["generic_synchronizer", "robotized_2to3_cycloidal"]


def _assert_same_frame(read, frame, rtol):
    assert list(read.columns) == list(frame.columns)
    assert read.attrs["units"] == frame.attrs["units"]
    for column in frame.columns:
        if frame[column].dtype.kind in "fiu":
            np.testing.assert_allclose(read[column].to_numpy(), frame[column].to_numpy(), rtol=rtol, atol=0)
        else:
            assert read[column].tolist() == frame[column].tolist(), column


@pytest.mark.parametrize("name", RUNS)
def test_the_dataframe_has_the_csv_columns_and_units(shipped_run, name, tmp_path):
    result = shipped_run(name)
    frame = result.to_dataframe()
    csv = pd.read_csv(result.to_csv(tmp_path / "timeseries.csv"))
    assert list(csv.columns) == [f"{column} [{frame.attrs['units'][column]}]" for column in frame.columns]
    assert frame.columns[0] == "t" and frame.attrs["units"]["t"] == "s"
    assert list(frame.columns[1:]) == list(result.series)
    assert {name: frame.attrs["units"][name] for name in result.units} == result.units
    assert len(frame) == len(csv) == len(result.time)
    np.testing.assert_array_equal(frame["t"], result.time)


@pytest.mark.parametrize("name", RUNS)
def test_the_csv_read_back_is_the_dataframe(shipped_run, name, tmp_path):
    result = shipped_run(name)
    read = read_timeseries(result.to_csv(tmp_path / "timeseries.csv"))
    _assert_same_frame(read, result.to_dataframe(), rtol=1e-8)


def test_a_label_column_stays_text(tmp_path):
    path = tmp_path / "timeseries.csv"
    path.write_text("t [s],phase [-],x_s [m]\n0,2,0.5\n0.1,3,0.25\n")
    read = read_timeseries(path)
    assert read["phase"].tolist() == ["2", "3"]  # phase names, not numbers
    assert read["x_s"].tolist() == [0.5, 0.25] and read.attrs["units"] == {"t": "s", "phase": "-", "x_s": "m"}


@pytest.mark.parametrize("name", RUNS)
def test_parquet_round_trips_exactly_with_units_and_summary(shipped_run, name, tmp_path):
    result = shipped_run(name)
    path = result.save_parquet(tmp_path / "series.parquet", command="exu-synchro run x.toml")
    _assert_same_frame(read_timeseries(path), result.to_dataframe(), rtol=0)
    schema = pq.read_schema(path)
    assert schema.field("t").metadata[b"unit"] == b"s"
    assert all(schema.field(column).metadata[b"unit"].decode() == unit for column, unit in result.units.items())
    summary = json.loads(schema.metadata[SUMMARY_METADATA])
    assert summary["case"] == name and summary["provenance"]["command"] == "exu-synchro run x.toml"


def test_save_writes_parquet_only_when_asked(shipped_run, tmp_path):
    result = shipped_run("generic_synchronizer")
    files = result.save(tmp_path, figures=False, parquet=True)
    assert files["parquet"] == tmp_path / TIMESERIES_PARQUET and files["parquet"].is_file()
    files = result.save(tmp_path, figures=False)
    assert "parquet" not in files and not (tmp_path / TIMESERIES_PARQUET).exists()  # an old copy would not match


def test_a_csv_header_without_a_unit_is_refused(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("t [s],speed\n0,1\n")
    with pytest.raises(ValueError, match="'speed' is not 'name \\[unit\\]'"):
        read_timeseries(path)
