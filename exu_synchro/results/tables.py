"""A result's time series as tables: a pandas DataFrame, timeseries.csv and a Parquet file, and back.

The three hold the same columns: ``t`` [s] first, then every series of the
result in its order. The CSV names a column ``name [unit]``; the DataFrame
names it ``name`` and keeps the units in ``frame.attrs["units"]``; the
Parquet file keeps each unit in its field's metadata (``unit``) and the run's
summary.json content in the file's metadata (``exu_synchro``). A column whose
unit is ``-`` holds labels (the phase names), read back as text.
:func:`read_timeseries` reads either file into the DataFrame
:meth:`~exu_synchro.results.ShiftResult.to_dataframe` gives.

pandas and pyarrow are imported when a table is made (they cost a few tenths
of a second), not with the results.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..report.files import atomic_write

__all__ = [
    "to_dataframe",
    "write_parquet",
    "read_timeseries",
    "column_units",
    "csv_header",
    "TIME_COLUMN",
    "LABEL_UNIT",
]

TIME_COLUMN = "t"
#: the unit of a column of labels
LABEL_UNIT = "-"
#: the metadata key of the Parquet file that holds the summary
SUMMARY_METADATA = b"exu_synchro"
_HEADER = re.compile(r"^(?P<name>.*) \[(?P<unit>[^\]]*)\]$")


def csv_header(name: str, unit: str) -> str:
    """The CSV header of a column: ``name [unit]``."""
    return f"{name} [{unit}]"


def column_units(result) -> dict[str, str]:
    """Column name -> unit of every column of the result's tables, time first."""
    return {TIME_COLUMN: "s", **{name: result.units.get(name, LABEL_UNIT) for name in result.series}}


def to_dataframe(result):
    """The result's time series as a :class:`pandas.DataFrame` (units in ``frame.attrs["units"]``)."""
    import pandas as pd

    frame = pd.DataFrame({TIME_COLUMN: result.time, **result.series})
    frame.attrs["units"] = column_units(result)
    return frame


def write_parquet(result, path, summary: dict) -> Path:
    """Write the time series to a Parquet file, units in the fields' metadata, ``summary`` in the file's, atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = Path(path)
    units = column_units(result)
    table = pa.Table.from_pandas(to_dataframe(result), preserve_index=False)
    fields = [field.with_metadata({"unit": units[field.name]}) for field in table.schema]
    metadata = {**(table.schema.metadata or {}), SUMMARY_METADATA: json.dumps(summary).encode()}
    table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields, metadata=metadata))
    with atomic_write(path, "wb") as handle:
        pq.write_table(table, handle)
    return path


def read_timeseries(path):
    """Read a timeseries.csv or a Parquet file written by a result into the DataFrame of :func:`to_dataframe`.

    Raises
    ------
    ValueError
        If a CSV column header is not ``name [unit]``.
    """
    import pandas as pd

    path = Path(path)
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        schema = pq.read_schema(path)
        frame = pd.read_parquet(path)
        frame.attrs = {"units": {field.name: field.metadata[b"unit"].decode() for field in schema}}
        return frame
    headers = pd.read_csv(path, nrows=0).columns
    parsed = [_HEADER.match(header) for header in headers]
    bad = [header for header, match in zip(headers, parsed) if match is None]
    if bad:
        raise ValueError(f"{path}: column {bad[0]!r} is not 'name [unit]'")
    units = {match["name"]: match["unit"] for match in parsed}
    labels = {header: str for header, match in zip(headers, parsed) if match["unit"] == LABEL_UNIT}
    frame = pd.read_csv(path, dtype=labels)
    frame.columns = list(units)
    frame.attrs["units"] = units
    return frame
