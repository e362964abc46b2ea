"""An unknown key is answered with the key the user probably meant: a close spelling among the keys of its own
section, or the same quantity under another unit suffix (``speed_rad_s`` -> ``speed_rpm``)."""

from pathlib import Path

import pytest

from exu_synchro.cases import CaseError, apply_overrides, parse_case, read_case_data
from exu_synchro.cases.base import did_you_mean, section_keys
from exu_synchro.cases.gearshift import Cam, GearshiftCase
from exu_synchro.cases.sections import ConeFriction
from exu_synchro.cases.study import StudyCase, StudyFactor

ROOT = Path(__file__).resolve().parents[3]
GEARSHIFT = ROOT / "cases" / "robotized_2to3_cycloidal.toml"
DUTY_CYCLE = ROOT / "cases" / "duty_cycle.toml"
STUDY = ROOT / "studies" / "gearshift_2to3_sobol.toml"


def _problems(path: Path, changes) -> list[tuple[str, str]]:
    """The problems of ``path`` with ``changes`` (dotted keys, or a function that edits the data) applied."""
    data = read_case_data(path)
    if callable(changes):
        changes(data)
    else:
        data = apply_overrides(data, changes)
    with pytest.raises(CaseError) as refused:
        parse_case(data, str(path))
    return refused.value.problems


@pytest.mark.parametrize(
    "path, changes, problem",
    [
        (GEARSHIFT, {"cam.sped_rpm": 3.0}, ("cam.sped_rpm", "unknown key (did you mean 'speed_rpm'?)")),
        (GEARSHIFT, {"cam.motr.inertia_kgm2": 0.02}, ("cam.motr", "unknown key (did you mean 'motor'?)")),
        (
            GEARSHIFT,  # through the tagged union of the two synchronizer fidelities
            {"synchronizer.cone.half_angel_deg": 6.5},
            ("synchronizer.cone.half_angel_deg", "unknown key (did you mean 'half_angle_deg'?)"),
        ),
        (
            DUTY_CYCLE,  # in an array of tables
            lambda data: data["shift"][1].update(cont=3),
            ("shift.1.cont", "unknown key (did you mean 'count'?)"),
        ),
        (STUDY, {"design.metod": "grid"}, ("design.metod", "unknown key (did you mean 'method'?)")),
        (
            STUDY,
            lambda data: data["factor"][0].update(hihg=1.0),
            ("factor.0.hihg", "unknown key (did you mean 'high'?)"),
        ),
        (GEARSHIFT, {"colour": 1}, ("colour", "unknown key (misspelt, or a unit suffix missing?)")),
    ],
)
def test_a_misspelt_key_gets_the_close_keys_of_its_section(path, changes, problem):
    assert problem in _problems(path, changes)


def test_a_key_under_another_unit_suffix_names_the_field_and_its_unit_once():
    data = read_case_data(GEARSHIFT)
    data["cam"]["speed_rad_s"] = data["cam"].pop("speed_rpm")  # the field itself is now missing
    with pytest.raises(CaseError) as refused:
        parse_case(data, "x.toml")
    assert refused.value.problems == [
        ("cam.speed_rad_s", "wrong unit suffix: this field is speed_rpm (give the value in rpm)")
    ]


def test_section_keys_follow_tables_lists_and_union_tags():
    assert set(section_keys(GearshiftCase, ("cam",))) == set(Cam.model_fields)
    assert set(section_keys(GearshiftCase, ("synchronizer", "simple", "cone"))) == set(ConeFriction.model_fields)
    assert set(section_keys(StudyCase, ("factor", 2))) == set(StudyFactor.model_fields)
    assert section_keys(StudyCase, ("fixed",)) == ()  # a free table: any dotted key of the base case


def test_did_you_mean_names_the_closest_choice_only():
    assert did_you_mean("sped", ["spread", "speed", "seed", "lift"]) == " (did you mean 'speed'?)"
    assert did_you_mean("xyz", ["speed"]) == ""
