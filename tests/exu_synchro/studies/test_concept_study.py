"""A concept study end to end: two concept studies over one scenario set, level 3, its report; bad files refused."""

import json

import numpy as np
import pytest

from exu_synchro.cases import CaseError
from exu_synchro.studies import concepts
from exu_synchro.studies.concept_study import load_concept_study
from exu_synchro.studies.engine import SERIAL

from .test_scenarios import SCENARIOS

#: two "concepts" of the same kind (a cone of 6.5 deg and one of 8 deg), each over two cone frictions
CONCEPT = """
kind = "study"
name = "{name}"
description = "cone of {angle} deg"
base_case = "{cases}/generic_synchronizer.toml"
scenarios = "scenarios.toml"
outputs = ["synchronization_time", "friction_work", "peak_shift_force"]

[fixed.cone]
half_angle_deg = {angle}

[design]
method = "grid"

[[factor]]
key = "cone.friction_coefficient"
values = [0.1, 0.12]
"""
CONCEPT_STUDY = """
kind = "concept_study"
name = "two_cones"
description = "which cone angle"
scenarios = "scenarios.toml"
measures = ["synchronization_time", "friction_work"]
measure_weights = [1.0, 1.0]
weight_samples = 50
seed = 3

[[concept]]
name = "steep"
study = "steep.toml"

[[concept]]
name = "shallow"
study = "shallow.toml"
"""


@pytest.fixture
def concept_study(write_study):
    write_study(SCENARIOS, "scenarios.toml")
    write_study(CONCEPT.format(name="steep", angle=8.0, cases="{cases}"), "steep.toml")
    write_study(CONCEPT.format(name="shallow", angle=6.5, cases="{cases}"), "shallow.toml")
    return write_study(CONCEPT_STUDY, "concepts.toml")


def test_level_three_from_the_concepts_rows_and_its_report(concept_study, tmp_path):
    study = load_concept_study(concept_study)
    result = study.run(tmp_path / "out", scheduler=SERIAL, progress=False)
    assert len(result.rows) == 2 * 2 * 2  # concepts x design points x scenarios
    # the optima are the analysis of the rows themselves: recomputed from the robust means
    robust = concepts.robust_measures(result.rows, ["synchronization_time", "friction_work"])
    expected = concepts.concept_optima(robust, ["synchronization_time", "friction_work"], [1.0, 1.0])
    assert result.optima.designs == expected.designs and result.optima.winner == expected.winner
    # physics: a shallower cone has the longer torque lever mu R / sin(alpha): it synchronizes sooner
    steep, shallow = (result.robust[result.robust["concept"] == c]["synchronization_time"].min() for c in study.studies)
    assert shallow < steep
    report = result.save(figures=True)
    summary = json.loads((tmp_path / "out" / "concept_study.json").read_text())
    assert summary["winner"] == result.optima.winner
    assert set(summary["chosen"]) == {"steep", "shallow"}
    assert summary["weight_sensitivity"]["seed"] == 3
    assert sum(summary["weight_sensitivity"]["shares"].values()) == pytest.approx(1.0)
    chosen = summary["chosen"][summary["winner"]]
    assert set(chosen["inputs"]) == {"cone.friction_coefficient"}
    assert np.isfinite(chosen["score"])
    page = report.read_text()
    for section in ("Scenario set", "Chosen designs", "Verdict per scenario class", "Where each concept fails"):
        assert section in page
    assert (tmp_path / "out" / "figures" / "fronts.png").is_file()
    assert (tmp_path / "out" / "steep" / "report.html").is_file()
    # run again: every row is in the stores, nothing is simulated, the same answer
    again = load_concept_study(concept_study).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    assert all(r.stats.run == 0 for r in again.studies.values())
    assert again.summary() == result.summary()


def test_a_concept_study_over_another_scenario_set_or_without_a_measure_is_refused(concept_study, write_study):
    write_study(SCENARIOS.replace("two_downshifts", "other"), "other.toml")
    write_study(
        CONCEPT.format(name="steep", angle=8.0, cases="{cases}").replace("scenarios.toml", "other.toml"), "steep.toml"
    )
    with pytest.raises(CaseError, match=r"concept\.0\.study: runs over .*other\.toml, not the concept study's"):
        load_concept_study(concept_study)
    write_study(CONCEPT.format(name="steep", angle=8.0, cases="{cases}").replace('"friction_work", ', ""), "steep.toml")
    with pytest.raises(CaseError, match=r"concept\.0\.study: its outputs lack the measure\(s\) \['friction_work'\]"):
        load_concept_study(concept_study)


def test_the_concept_study_file_is_validated(write_study):
    write_study(SCENARIOS, "scenarios.toml")
    with pytest.raises(CaseError, match=r"measure_weights: one weight per measure \(2\), got 1"):
        load_concept_study(write_study(CONCEPT_STUDY.replace("[1.0, 1.0]", "[1.0]"), "concepts.toml"))
    with pytest.raises(CaseError, match=r"measures\.1: 'noise' is no common measure"):
        load_concept_study(write_study(CONCEPT_STUDY.replace('"friction_work"]', '"noise"]'), "concepts.toml"))


@pytest.mark.browser
def test_the_concept_report_in_a_browser(concept_study, devtools, tmp_path):
    """No console error, nothing fetched, every figure decoded, no sideways scroll at 1000 px."""
    result = load_concept_study(concept_study).run(tmp_path / "out", scheduler=SERIAL, progress=False)
    page = result.save(figures=True)
    seen = devtools.inspect_page(page, tmp_path / "profile", width=1000)
    assert not devtools.page_problems(seen["events"])
    requested = devtools.requested_urls(seen["events"])
    assert [url for url in requested if url != page.as_uri() and not url.startswith("data:")] == []
    assert sorted(image["file"] for image in seen["images"]) == ["fronts.png", "weight_sensitivity.png"]
    assert all(image["decoded"] and image["naturalWidth"] > 0 for image in seen["images"])
    assert seen["scrollWidth"] <= seen["innerWidth"] == 1000
