"""Every key a run writes into summary.json is documented in docs/summary.md (and nothing else is)."""

import json
import re
from pathlib import Path

import pytest

from exu_synchro.cases import load_case
from exu_synchro.gear_change import run_gear_change

ROOT = Path(__file__).resolve().parents[3]
DOCUMENTED = set(re.findall(r"^\| `([a-z_0-9]+)`", (ROOT / "docs" / "summary.md").read_text(), re.MULTILINE))
SHIPPED = (
    "generic_synchronizer",
    "robotized_2to3_cycloidal",
    "robotized_2to3_cycloidal_detailed",
    "robotized_2to3_cycloidal_motor",
    "harpoon_shift_fig13",
)


@pytest.fixture(scope="module")
def summaries(shipped_run, failed_run, tmp_path_factory):
    """The summary.json files of the shipped kinds and variants, and of a failed run."""
    runs = [shipped_run(name) for name in SHIPPED] + [failed_run("generic_synchronizer").result]
    runs.append(run_gear_change(load_case(ROOT / "cases" / "drum_2to3_cycloidal.toml"), "exudyn").record())
    folder = tmp_path_factory.mktemp("summaries")
    return [json.loads(run.save_summary(folder / f"{index}.json").read_text()) for index, run in enumerate(runs)]


def test_every_summary_key_is_documented(summaries):
    for summary in summaries:
        undocumented = set(summary) - DOCUMENTED
        name = summary.get("case", summary.get("name"))  # a whole gear change's summary gives its case's name
        assert not undocumented, f"{name}: keys missing in docs/summary.md: {sorted(undocumented)}"


def test_every_documented_key_is_written(summaries):
    written = set().union(*(set(summary) for summary in summaries))
    assert DOCUMENTED - written == set(), f"documented but never written: {sorted(DOCUMENTED - written)}"
