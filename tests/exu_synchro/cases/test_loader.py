"""Bad input gives exit status 2 and one line naming the file, the field and the reason."""

import re
import warnings
from pathlib import Path

import pytest

from exu_synchro.cases import CaseError, ConeWedgingWarning, load_case, parse_case
from exu_synchro.cases.loader import is_its_file_unchanged
from exu_synchro.cli import main

CASES = Path(__file__).resolve().parents[3] / "cases"
DEFAULT_TEXT = (CASES / "generic_synchronizer.toml").read_text()


def edited(old, new):
    assert old in DEFAULT_TEXT, old
    return DEFAULT_TEXT.replace(old, new, 1)


BAD_CASES = {
    "missing_field": (edited("mass_kg = 1.5 ", "# mass removed "), "sleeve.mass_kg", "missing"),
    "unknown_key": (edited("[cone]\n", "[cone]\ncolour = 1\n"), "cone.colour", "unknown key"),
    "wrong_unit": (
        edited("half_angle_deg = 7.0", "half_angle_rad = 0.122"),
        "cone.half_angle_rad",
        "wrong unit suffix: this field is half_angle_deg",
    ),
    "wrong_type": (edited("half_angle_deg = 7.0", 'half_angle_deg = "seven"'), "cone.half_angle_deg", "number"),
    "negative_mass": (edited("mass_kg = 0.5 ", "mass_kg = -0.5 "), "ring.mass_kg", "must be within [0.001, 10] kg"),
    "cone_angle_zero": (
        edited("half_angle_deg = 7.0", "half_angle_deg = 0.0"),
        "cone.half_angle_deg",
        "must be within [2, 30] deg",
    ),
    "cone_angle_too_large": (
        edited("half_angle_deg = 7.0", "half_angle_deg = 50.0"),
        "cone.half_angle_deg",
        "must be within [2, 30] deg",
    ),
    "cone_wedges": (edited("allow_wedging = true", "allow_wedging = false"), "cone.friction_coefficient", "wedges"),
    "force_never_synchronizes": (
        edited("force_N = [0.0, 300.0]", "force_N = [0.0, 0.5]"),
        "shift_force.force_N",
        "never be synchronized",
    ),
    "force_times_not_increasing": (
        edited("time_ms = [0.0, 37.5]", "time_ms = [0.0, 0.0]"),
        "shift_force",
        "strictly increasing",
    ),
    "clearances_out_of_order": (edited("viscous_mm = 1.0", "viscous_mm = 3.0"), "clearances", "initial_mm >"),
    "unknown_problem": (edited('problem = "B"', 'problem = "D"'), "control.problem", "'A', 'B' or 'C'"),
    "unknown_kind": (edited('kind = "synchronizer"', 'kind = "clutch"'), "kind", "unknown kind"),
    "malformed_toml": (edited("mass_kg = 1.5 ", "mass_kg = = 1.5 "), "(syntax)", "malformed TOML"),
}


@pytest.mark.parametrize("label", sorted(BAD_CASES))
def test_bad_input_exits_2_with_file_field_reason(label, tmp_path, capsys):
    text, field, reason = BAD_CASES[label]
    path = tmp_path / f"{label}.toml"
    path.write_text(text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, errors
    assert str(path) in errors[0]
    assert field in errors[0]
    assert reason in errors[0]
    assert not (tmp_path / "out").exists()


def test_missing_file_and_directory(tmp_path, capsys):
    for path, reason in ((tmp_path / "nothing.toml", "file not found"), (tmp_path, "cannot be read")):
        assert main(["run", str(path)]) == 2
        error = capsys.readouterr().err
        assert str(path) in error and reason in error


def test_wedging_allowed_warns_and_runs(tmp_path):
    with pytest.warns(ConeWedgingWarning, match="wedges"):
        load_case(CASES / "generic_synchronizer.toml")


def test_case_error_lists_every_problem(tmp_path):
    path = tmp_path / "two.toml"
    path.write_text(edited("mass_kg = 1.5 ", "mass_kg = -1.5 ").replace("speed_rpm = 700.0", "speed_rpm = 'x'"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(CaseError) as error:
            load_case(path)
    assert len(error.value.problems) == 2
    assert [field for field, _ in error.value.problems] == ["sleeve.mass_kg", "gear.speed_rpm"]


def test_simulation_failure_exits_1_naming_phase_and_time(tmp_path, capsys):
    path = tmp_path / "short.toml"
    path.write_text(edited("end_time_ms = 1000.0", "end_time_ms = 100.0"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 1
    error = capsys.readouterr().err
    assert re.search(r"phase 2 at t = \d+\.\d+ ms: no end condition", error), error


def test_run_writes_outputs_and_prints_phase_table(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(CASES / "generic_synchronizer.toml"), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "2s" in printed and "synchronization time" in printed
    for name in ("summary.json", "timeseries.csv", "performance.png"):
        assert (out / name).is_file()


# -- one spelling per quantity, SI at the boundary ------------------------------------------------------


def _gearshift_text(name="robotized_2to3_cycloidal"):
    return (CASES / f"{name}.toml").read_text()


def test_the_old_simple_synchronizer_keys_name_their_new_place(tmp_path):
    import tomllib

    data = tomllib.loads(_gearshift_text())
    cone = data["synchronizer"].pop("cone")
    data["synchronizer"].update(cone_radius_mm=cone["mean_radius_m"] * 1e3, cone_half_angle_deg=cone["half_angle_deg"])
    with pytest.raises(CaseError) as error:
        parse_case(data, "old.toml")
    lines = str(error.value).splitlines()
    assert "old.toml: synchronizer.cone_radius_mm: renamed to synchronizer.cone.mean_radius_m (in m)" in lines
    assert "old.toml: synchronizer.cone_half_angle_deg: renamed to synchronizer.cone.half_angle_deg" in lines


def test_sections_give_si_values_by_the_key_stem():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        gearshift = load_case(CASES / "robotized_2to3_cycloidal.toml")
        synchronizer = load_case(CASES / "generic_synchronizer.toml")
    # by hand: 4.5 mm, 140 rpm = 140 * 2 pi / 60 rad/s, 100 deg, 50 km/h = 50 / 3.6 m/s, 210 GPa, 0.05 ms
    assert gearshift.pin.radius == pytest.approx(4.5e-3, rel=1e-15)
    assert gearshift.cam.speed == pytest.approx(14.660765716752367, rel=1e-15)
    assert gearshift.cam.rise_angle == pytest.approx(1.7453292519943295, rel=1e-15)
    assert gearshift.gearbox.vehicle_speed == pytest.approx(13.888888888888889, rel=1e-15)
    assert gearshift.pin.young_modulus == pytest.approx(210e9, rel=1e-15)
    assert gearshift.simulation.step_size == pytest.approx(5e-5, rel=1e-15)
    assert gearshift.fork.axial_stiffness == 2e5  # N/m is SI: the same number
    assert gearshift.cam.motor is None
    # lists element by element: the shift-force table's times in s
    assert synchronizer.shift_force.time == pytest.approx([t * 1e-3 for t in synchronizer.shift_force.time_ms])
    with pytest.raises(AttributeError):
        gearshift.pin.colour  # noqa: B018  (no such field, with or without a suffix)


def test_the_simple_synchronizer_refuses_a_wedging_cone(tmp_path, capsys):
    text = _gearshift_text()
    old = "friction_coefficient = 0.1       # assumed: brass/steel cone in oil"
    assert old in text
    path = tmp_path / "wedging.toml"
    path.write_text(text.replace(old, "friction_coefficient = 0.2       # tan(7 deg) = 0.123"))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert "error: " + f"{path}: synchronizer.cone.friction_coefficient: mu = 0.2 >= tan(alpha)" in error
    assert "wedges" in error


@pytest.mark.parametrize(
    "name, path",
    [("generic_synchronizer", "cone"), ("robotized_2to3_cycloidal", "synchronizer.cone")],
)
def test_the_wedging_warning_names_the_field_as_written(case_data, name, path):
    data = case_data(name)
    cone = data["cone"] if path == "cone" else data["synchronizer"]["cone"]
    cone.update(friction_coefficient=0.2, allow_wedging=True)
    with pytest.warns(ConeWedgingWarning) as caught:
        parse_case(data)
    assert [str(warning.message).split(":")[0] for warning in caught] == [f"{path}.friction_coefficient"]


def test_a_file_read_again_only_when_its_chain_may_have_changed(tmp_path):
    """``is_its_file_unchanged``: a case is its file's as read when neither the file nor the file it extends has
    changed (modification time and size); after a change, or for a case the loader did not read plainly, it
    does not know (None), and the caller reads the file again."""
    base = tmp_path / "base.toml"
    base.write_text(_gearshift_text(), encoding="utf-8")
    variant = tmp_path / "variant.toml"
    variant.write_text('extends = "base.toml"\n[cam]\nspeed_rpm = 150.0\n', encoding="utf-8")
    case = load_case(variant)
    assert is_its_file_unchanged(case) is True
    assert is_its_file_unchanged(case.updated({"cam.speed_rpm": 150.0})) is None  # another source
    assert is_its_file_unchanged(load_case(variant, {"cam.speed_rpm": 160.0})) is False  # not the file's case
    text = base.read_text(encoding="utf-8")
    base.write_text(text + "\n", encoding="utf-8")  # the base changed (its size)
    assert is_its_file_unchanged(case) is None
    assert is_its_file_unchanged(parse_case(case.model_dump())) is None  # built in Python
