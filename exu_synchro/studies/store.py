"""The result store of a study: one Parquet dataset, one row per run, written as the runs finish.

Layout of a study folder::

    study.json          the study file's data, the design size, the program versions
    rows/part-*.parquet the dataset: each finished batch of runs is one part file

A part is written to a temporary name and renamed (atomic on POSIX), so a
study whose client or worker is killed leaves only whole parts: every finished
row is kept, and a re-run skips the run ids already there. A run id appears in
one part only, unless two clients wrote it at once; :meth:`StudyStore.rows`
keeps the first of any duplicate, so a reader never sees a run twice. A part
is never changed once it is there, so a store reads each part once and keeps
it (a study that asks for its rows after every batch reads the new part only).

What a row holds is the evaluator's business (:mod:`~exu_synchro.studies.evaluators`).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from ..comparison.store import program_versions
from ..report.files import atomic_write

__all__ = ["StudyStore", "ROWS_FOLDER", "STUDY_FILE"]

ROWS_FOLDER = "rows"
STUDY_FILE = "study.json"


class StudyStore:
    """The rows of one study folder (see the module docstring)."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.rows_folder = self.folder / ROWS_FOLDER
        self._tables: dict[Path, object] = {}  # part -> its pyarrow table, read once

    def write_description(self, description: dict) -> None:
        """Write ``study.json``: what the study is (its data, size, program)."""
        self.folder.mkdir(parents=True, exist_ok=True)
        with atomic_write(self.folder / STUDY_FILE, "w") as handle:
            handle.write(json.dumps({**description, "program": program_versions()}, indent=2, default=str) + "\n")

    def append(self, rows: list[dict]) -> Path:
        """Write finished rows as one new part (atomically) and return its path."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        self.rows_folder.mkdir(parents=True, exist_ok=True)
        name = hashlib.sha256("".join(row["run_id"] for row in rows).encode()).hexdigest()[:24]
        path = self.rows_folder / f"part-{name}.parquet"
        temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        try:
            pq.write_table(pa.Table.from_pylist(rows), temporary)
            os.replace(temporary, path)
        finally:
            temporary.unlink(missing_ok=True)
        return path

    def _parts(self) -> list[Path]:
        return sorted(self.rows_folder.glob("part-*.parquet")) if self.rows_folder.is_dir() else []

    def _tables_of_parts(self) -> list:
        """The table of every part, in part order; a part not seen before is read now."""
        import pyarrow.parquet as pq

        parts = self._parts()
        for part in parts:
            if part not in self._tables:
                self._tables[part] = pq.read_table(part)
        return [self._tables[part] for part in parts]

    def finished_ids(self) -> set[str]:
        """Run ids already in the store."""
        found = set()
        for table in self._tables_of_parts():
            found.update(table.column("run_id").to_pylist())
        return found

    def rows(self):
        """Every stored row as a pandas DataFrame (one row per run id; columns of all parts)."""
        import pandas as pd
        import pyarrow as pa

        parts = self._tables_of_parts()
        if not parts:
            return pd.DataFrame({"run_id": pd.Series([], dtype=str)})
        table = pa.concat_tables(parts, promote_options="permissive").to_pandas()
        return table.drop_duplicates("run_id", keep="first").reset_index(drop=True)
