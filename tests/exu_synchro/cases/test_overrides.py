"""Parameter sets: ``extends`` chains, dotted overrides, ``case.updated`` and provenance through a chain."""

import pickle
import tomllib
import warnings
from pathlib import Path

import pytest

from exu_synchro.cases import (
    MAX_EXTENDS_DEPTH,
    CaseError,
    OverrideError,
    apply_overrides,
    case_source,
    load_case,
    read_case_data,
)
from exu_synchro.cases.overrides import leaves, merged, without
from exu_synchro.cases.provenance import read_provenance

CASES = Path(__file__).resolve().parents[3] / "cases"
SHIPPED = sorted(CASES.glob("*.toml"))
VARIANTS = [path for path in SHIPPED if "extends" in tomllib.loads(path.read_text())]


def _load(path, overrides=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # wedging cones of the synchronizer case warn, by design
        return load_case(path, overrides)


def _write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


# -- merge and dotted keys ----------------------------------------------------------------------------


def test_merged_merges_tables_and_replaces_everything_else_without_changing_its_inputs():
    base = {"a": {"x": 1, "y": [1, 2], "t": {"u": 1}}, "shift": [{"count": 1}, {"count": 2}], "s": "base"}
    override = {"a": {"y": [3], "t": {"v": 2}, "z": 4}, "shift": [{"count": 9}]}
    result = merged(base, override)
    assert result == {"a": {"x": 1, "y": [3], "t": {"u": 1, "v": 2}, "z": 4}, "shift": [{"count": 9}], "s": "base"}
    assert list(result["a"]) == ["x", "y", "t", "z"]  # the base's order, new keys after it
    assert base["a"]["y"] == [1, 2] and base["a"]["t"] == {"u": 1} and len(base["shift"]) == 2
    result["s"], result["a"]["t"]["u"] = "changed", 5
    assert override == {"a": {"y": [3], "t": {"v": 2}, "z": 4}, "shift": [{"count": 9}]} and base["a"]["t"]["u"] == 1


def test_apply_overrides_sets_dotted_keys_and_leaves_the_data_alone():
    data = {"cam": {"speed_rpm": 140.0, "lift_mm": 9.0}, "name": "x"}
    result = apply_overrides(data, {"cam.speed_rpm": 180, "name": "y", "cam.extra.deep": [1]})
    assert result == {"cam": {"speed_rpm": 180, "lift_mm": 9.0, "extra": {"deep": [1]}}, "name": "y"}
    assert data == {"cam": {"speed_rpm": 140.0, "lift_mm": 9.0}, "name": "x"}


@pytest.mark.parametrize(
    "key, reason",
    [
        ("cam", "names a whole table"),
        ("cam.speed_rpm.x", "cam.speed_rpm is a value, not a table"),
        ("shift.0.count", "shift is an array (give the whole array), not a table"),
        ("cam..speed_rpm", "without spaces or empty parts"),
        ("cam. speed_rpm", "without spaces or empty parts"),
    ],
)
def test_apply_overrides_refuses_a_table_or_a_key_into_a_value(key, reason):
    with pytest.raises(OverrideError) as refused:
        apply_overrides({"cam": {"speed_rpm": 140.0}, "shift": [{"count": 1}]}, {key: 1})
    assert refused.value.field == key and reason in refused.value.reason


def test_without_removes_values_and_tables_and_refuses_what_is_not_there():
    data = {"cam": {"speed_rpm": 140.0, "motor": {"inertia_kgm2": 0.02}}, "n": 1}
    assert without(data, ["cam.speed_rpm", "cam.motor"]) == {"cam": {}, "n": 1}
    assert "speed_rpm" in data["cam"]
    with pytest.raises(OverrideError, match="cam.speed_rad_s: not set"):
        without(data, ["cam.speed_rad_s"])


def test_leaves_index_arrays_of_tables_but_not_arrays_of_values():
    data = {"cam": {"lift_mm": 9.0}, "table": {"force_N": [1.0, 2.0]}, "shift": [{"count": 3}], "empty": []}
    assert leaves(data) == {"cam.lift_mm": 9.0, "table.force_N": [1.0, 2.0], "shift[0].count": 3, "empty": []}


# -- extends --------------------------------------------------------------------------------------------


def test_extends_resolves_a_chain_relative_to_each_file(tmp_path):
    _write(tmp_path, "base/root.toml", 'a = 1\nb = "root"\n[t]\nx = 1\ny = [1, 2]\n[[shift]]\ncount = 1\n')
    _write(tmp_path, "base/middle.toml", 'extends = "root.toml"\nb = "middle"\n[t]\ny = [3]\n[[shift]]\ncount = 7\n')
    leaf = _write(tmp_path, "variants/leaf.toml", 'extends = "../base/middle.toml"\nunset = ["a"]\n[t]\nz = 2\n')
    assert read_case_data(leaf) == {"b": "middle", "t": {"x": 1, "y": [3], "z": 2}, "shift": [{"count": 7}]}


def test_a_cycle_is_refused_naming_the_chain(tmp_path):
    first = _write(tmp_path, "first.toml", 'extends = "second.toml"\n')
    _write(tmp_path, "second.toml", 'extends = "first.toml"\n')
    with pytest.raises(CaseError) as refused:
        read_case_data(first)
    (field, reason), *_ = refused.value.problems
    assert refused.value.source == str(tmp_path / "second.toml") and field == "extends"
    assert reason == "a cycle: first.toml -> second.toml -> first.toml"


def test_a_chain_longer_than_the_limit_is_refused(tmp_path):
    _write(tmp_path, "level0.toml", "a = 1\n")
    for level in range(1, MAX_EXTENDS_DEPTH + 1):
        _write(tmp_path, f"level{level}.toml", f'extends = "level{level - 1}.toml"\n')
    assert read_case_data(tmp_path / f"level{MAX_EXTENDS_DEPTH - 1}.toml") == {"a": 1}  # the limit itself is fine
    with pytest.raises(CaseError, match=f"extends: more than {MAX_EXTENDS_DEPTH} files deep"):
        read_case_data(tmp_path / f"level{MAX_EXTENDS_DEPTH}.toml")


def test_a_problem_in_the_extended_file_names_that_file(tmp_path):
    _write(tmp_path, "base.toml", "a = = 1\n")
    with pytest.raises(CaseError) as refused:
        read_case_data(_write(tmp_path, "variant.toml", 'extends = "base.toml"\n'))
    assert refused.value.source == str(tmp_path / "base.toml") and refused.value.problems[0][0] == "(syntax)"


def test_an_inherited_value_is_validated_and_named_by_its_dotted_key(tmp_path):
    base = (CASES / "robotized_2to3_cycloidal.toml").read_text().replace("lift_mm = 9.0 ", "lift_mm = 0.5 ")
    _write(tmp_path, "base.toml", base)
    variant = _write(tmp_path, "variant.toml", 'extends = "base.toml"\nname = "variant"\n')
    with pytest.raises(CaseError, match=r"variant.toml: cam.lift_mm: must be within"):
        _load(variant)


# -- overrides on a file, updated() -----------------------------------------------------------------


def test_load_case_applies_overrides_before_validating():
    case = _load(CASES / "robotized_2to3_cycloidal.toml", {"cam.speed_rpm": 180, "cam.motion_law": "harmonic"})
    assert (case.cam.speed_rpm, case.cam.motion_law) == (180, "harmonic")
    with pytest.raises(CaseError) as refused:
        _load(CASES / "robotized_2to3_cycloidal.toml", {"cam.motr.inertia_kgm2": 0.02})
    assert refused.value.problems == [("cam.motr", "unknown key (did you mean 'motor'?)")]


@pytest.mark.parametrize("path", SHIPPED, ids=[path.stem for path in SHIPPED])
def test_updated_with_no_change_round_trips_every_shipped_case(path):
    case = _load(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        same = case.updated({})
    assert same.model_dump() == case.model_dump() and type(same) is type(case)
    assert case_source(same) == f"{path} (updated)" and case_source(case) == str(path)


def test_updated_changes_values_through_the_fidelity_union_and_validates_again():
    detailed = _load(CASES / "robotized_2to3_cycloidal_detailed.toml")
    changed = detailed.updated({"synchronizer.cone.half_angle_deg": 6.5, "cam.speed_rpm": 180.0})
    assert changed.synchronizer.fidelity == "detailed" and changed.synchronizer.cone.half_angle_deg == 6.5
    assert changed.cam.speed_rpm == 180.0 and detailed.cam.speed_rpm == 140.0
    assert changed.updated({"cam.speed_rpm": 150.0})._source == changed._source  # " (updated)" once
    with pytest.raises(CaseError) as refused:
        changed.updated({"synchronizer.cone.half_angle_deg": 50.0})
    assert refused.value.source == f"{CASES / 'robotized_2to3_cycloidal_detailed.toml'} (updated)"
    assert refused.value.problems[0][0] == "synchronizer.cone.half_angle_deg"
    with pytest.raises(CaseError, match=r"synchronizer.fidelity: must be one of"):
        detailed.updated({"synchronizer.fidelity": "medium"})


@pytest.mark.filterwarnings("ignore::exu_synchro.cases.ConeWedgingWarning")  # the seed-000 cone wedges, allowed
def test_updated_refuses_a_whole_table_and_a_key_into_an_array():
    duty = _load(CASES / "duty_cycle.toml")
    assert duty.updated({"counts_basis": "per year"}).counts_basis == "per year"
    with pytest.raises(CaseError, match=r"shift.0.count: shift is an array"):
        duty.updated({"shift.0.count": 3})
    synchronizer = _load(CASES / "generic_synchronizer.toml")
    with pytest.raises(CaseError, match=r": cone: names a whole table"):
        synchronizer.updated({"cone": 1.0})
    assert synchronizer.updated({"gear.speed_rpm": 650.0}).gear.speed == pytest.approx(650.0 * 0.10471975511965977)


def test_a_case_pickles_with_its_source_and_its_si_values():
    case = _load(CASES / "robotized_2to3_cycloidal_motor.toml").updated({"cam.motor.stall_torque_Nm": 20.0})
    copy = pickle.loads(pickle.dumps(case))
    assert copy == case and case_source(copy) == case_source(case)
    assert copy.cam.motor.no_load_speed == case.cam.motor.no_load_speed and copy.pin.radius == case.pin.radius


# -- the shipped parameter sets -------------------------------------------------------------------------


def test_the_shipped_families_are_a_base_and_variants():
    parents = {path.stem: tomllib.loads(path.read_text())["extends"].removesuffix(".toml") for path in VARIANTS}
    base = "robotized_2to3_cycloidal"
    for law in ("constant_speed", "harmonic", "modified_trapezoid", "polynomial_345", "cycloidal_detailed"):
        assert parents[f"robotized_2to3_{law}"] == base
    for shift in ("1to2", "3to2", "3to4"):
        assert parents[f"robotized_{shift}_cycloidal"] == base
        assert parents[f"robotized_{shift}_constant_speed"] == f"robotized_{shift}_cycloidal"
    assert parents["robotized_2to3_cycloidal_motor"] == base
    assert (
        parents["generic_synchronizer_force_control"]
        == parents["generic_synchronizer_inverse"]
        == ("generic_synchronizer")
    )


@pytest.mark.parametrize("path", VARIANTS, ids=[path.stem for path in VARIANTS])
def test_a_variant_says_exactly_what_differs_from_its_base(path):
    """Every value a variant writes differs from its base's, and every difference is written (or unset) there."""
    own = tomllib.loads(path.read_text())
    parent, unset = path.parent / own.pop("extends"), own.pop("unset", [])
    inherited, resolved, written = leaves(read_case_data(parent)), leaves(read_case_data(path)), leaves(own)
    differences = {key for key in inherited.keys() | resolved.keys() if inherited.get(key) != resolved.get(key)}
    removed = {key for key in inherited if any(key == gone or key.startswith(f"{gone}.") for gone in unset)}
    assert set(written) == differences - removed
    assert removed == {key for key in inherited if key not in resolved}


@pytest.mark.parametrize("path", VARIANTS, ids=[path.stem for path in VARIANTS])
def test_provenance_follows_the_chain_to_the_file_that_set_each_value(path):
    header, lines = read_provenance(path)
    resolved = leaves(read_case_data(path))
    assert [line.key for line in lines] == list(resolved)  # every value, in the order of the data
    assert all(line.value == resolved[line.key] for line in lines)
    assert all(line.provenance for line in lines if line.key not in ("kind", "name", "description"))
    assert header  # its own header or the one of the file it extends


def test_provenance_is_the_comment_of_the_file_that_set_the_value_last(tmp_path):
    _write(tmp_path, "base.toml", "# base header\na = 1  # base a\nb = 2  # base b\n[t]\nx = 1  # base x\n")
    variant = _write(tmp_path, "variant.toml", 'extends = "base.toml"  # the base\nunset = ["a"]\nb = 3  # mine\n')
    header, lines = read_provenance(variant)
    assert header == ["base header"]
    assert [(line.key, line.value, line.provenance) for line in lines] == [("b", 3, "mine"), ("t.x", 1, "base x")]
