"""The study store: whole parts, the first row of a run id kept, each part read once."""

import pyarrow.parquet as pq

from exu_synchro.studies.store import StudyStore


def _row(run_id, value):
    return {"run_id": run_id, "status": "ok", "value": value}


def test_rows_are_kept_once_per_run_id_and_each_part_is_read_once(tmp_path, monkeypatch):
    store = StudyStore(tmp_path)
    store.append([_row("a", 1.0), _row("b", 2.0)])
    reads = []
    real_read = pq.read_table
    monkeypatch.setattr(pq, "read_table", lambda path, **options: reads.append(path) or real_read(path, **options))
    assert store.finished_ids() == {"a", "b"}
    store.append([_row("b", 20.0), _row("c", 3.0)])  # "b" again, as from a second client
    rows = store.rows().sort_values("run_id")
    assert rows["run_id"].tolist() == ["a", "b", "c"]
    assert len(rows) == 3 and rows.set_index("run_id").loc["c", "value"] == 3.0
    assert store.finished_ids() == {"a", "b", "c"}
    assert len(reads) == 2  # two parts, each read once over four calls
    # a new reader of the folder sees the same rows
    assert StudyStore(tmp_path).rows().sort_values("run_id")["run_id"].tolist() == ["a", "b", "c"]
