"""Every shipped study file loads with its base case (factor keys checked against it), names outputs
the toolkit writes, and says where its values come from (a header, and a comment on the base case and
on every factor's key line, which carries the reason for its range). A concept study loads with the
studies of its concepts and documents its weights and seed."""

from pathlib import Path

import pytest

from exu_synchro.cases import read_case_data
from exu_synchro.cases.measures import MEASURES
from exu_synchro.cases.provenance import read_provenance
from exu_synchro.studies import load_study
from exu_synchro.studies.concept_study import load_concept_study

ALL = sorted((Path(__file__).resolve().parents[3] / "studies").glob("*.toml"))
CONCEPT_STUDIES = [path for path in ALL if read_case_data(path)["kind"] == "concept_study"]
STUDIES = [path for path in ALL if path not in CONCEPT_STUDIES]
SUMMARY_KEYS = (Path(__file__).resolve().parents[3] / "docs" / "summary.md").read_text()


@pytest.mark.parametrize("path", STUDIES, ids=lambda path: path.stem)
def test_a_shipped_study_loads_and_documents_its_values(path):
    study = load_study(path)
    assert study.name == path.stem
    for output in study.spec.outputs:  # a case metric is a documented summary key; a function's output is its own
        if study.spec.scenarios is not None:  # over a scenario set the outputs are the common measures
            assert output in MEASURES, output
        else:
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


@pytest.mark.parametrize("path", CONCEPT_STUDIES, ids=lambda path: path.stem)
def test_a_shipped_concept_study_loads_with_its_concepts_and_documents_its_choices(path):
    study = load_concept_study(path)
    assert study.name == path.stem and len(study.studies) >= 2
    header, lines = read_provenance(path)
    assert header, "a concept study starts with a comment that says what it weighs"
    documented = {line.key: line.provenance for line in lines}
    assert documented["measure_weights"] and documented["seed"], "the weights and the seed say why"
