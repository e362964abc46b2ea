"""Every shipped study file loads with its base case (factor keys checked against it), names outputs
the toolkit writes, and says where its values come from (a header, and a comment on the base case and
on every factor's key line, which carries the reason for its range)."""

from pathlib import Path

import pytest

from exu_synchro.cases.provenance import read_provenance
from exu_synchro.studies import load_study

STUDIES = sorted((Path(__file__).resolve().parents[3] / "studies").glob("*.toml"))
SUMMARY_KEYS = (Path(__file__).resolve().parents[3] / "docs" / "summary.md").read_text()


@pytest.mark.parametrize("path", STUDIES, ids=lambda path: path.stem)
def test_a_shipped_study_loads_and_documents_its_values(path):
    study = load_study(path)
    assert study.name == path.stem
    for output in study.spec.outputs:  # a case metric is a documented summary key; a function's output is its own
        assert study.base_data is None or f"`{output.split('.')[0]}`" in SUMMARY_KEYS, output
    header, lines = read_provenance(path)
    assert header, "a study file starts with a comment that says what it reproduces"
    # a factor's range is given where it is named: its key line says why that range
    keys = [line for line in lines if line.key.endswith("].key")]
    assert keys and all(line.provenance for line in keys), [line.key for line in keys if not line.provenance]
    base = [line for line in lines if line.key in ("base_case", "function")]
    assert all(line.provenance for line in base)


def test_every_shipped_study_is_a_design_the_points_can_be_made_of():
    for path in STUDIES:
        study = load_study(path)
        if study.spec.design.method != "optimisation":
            assert study.points(), path
