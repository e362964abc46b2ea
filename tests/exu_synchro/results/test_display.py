"""A result shows itself in a few lines (repr) and as a well-formed HTML table (notebooks), never as arrays."""

import xml.etree.ElementTree as ElementTree

import pytest

RUNS = ["generic_synchronizer", "robotized_2to3_cycloidal"]


@pytest.mark.parametrize("name", RUNS)
def test_repr_is_short_and_names_the_run(shipped_run, name):
    result = shipped_run(name)
    text = repr(result)
    assert len(text.splitlines()) <= 4 and len(text) < 600, text
    for part in (name, result.kind, result.integrator, "ok", f"{len(result.time)} samples", "shift time"):
        assert part in text
    assert "array" not in text and "..." not in text  # no array, whole or cut
    assert all(phase.name in text for phase in result.phases)


def test_repr_of_a_failed_run_says_where_and_why(failed_run):
    error = failed_run("robotized_2to3_cycloidal")
    text = repr(error.result)
    assert "failed" in text and f"phase {error.phase}" in text and error.cause in text
    assert "shift time" not in text  # a failed run has no metrics


@pytest.mark.parametrize("name", RUNS)
def test_repr_html_is_a_well_formed_table(shipped_run, name):
    result = shipped_run(name)
    table = ElementTree.fromstring(result._repr_html_())  # raises on markup that is not well formed
    assert table.tag == "table"
    assert name in table.find("caption").text
    labels = [row.find("th").text for row in table.iter("tr")]
    assert labels[0] == "samples" and "shift time" in labels
    assert [label.removeprefix("phase ") for label in labels if label.startswith("phase ")] == [
        phase.name for phase in result.phases
    ]
    assert len(result._repr_html_()) < 4000
