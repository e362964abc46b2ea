"""A corpus of bad case files: each a small mutation of a shipped case, each refused with exit 2 in one line.

Every entry names the shipped case it mutates, the mutation, the field the refusal must name
(its dotted path from the top of the file, as the user wrote it) and a fragment of the reason.
The run is ``exu-synchro run case.toml`` from the file's folder (a copy of the shipped cases, which
a variant extends), so every line of the refusal is ``error: case.toml: <field>: <reason>`` and can
be checked whole: one line, no control character, under 300 characters, whatever the mutation put
into the file. A value a variant inherits is changed by setting it in the variant, as a user would.
"""

import re
import shutil
from pathlib import Path

import pytest

from exu_synchro.cli import EXIT_BAD_INPUT, main

CASES = Path(__file__).resolve().parents[3] / "cases"
SYNCHRONIZER, SIMPLE, DETAILED = "generic_synchronizer", "robotized_2to3_cycloidal", "robotized_2to3_cycloidal_detailed"
MOTOR, DUTY_CYCLE = "robotized_2to3_cycloidal_motor", "duty_cycle"
MAX_LINE = 300
CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def replace(old, new):
    """The mutation that replaces the one occurrence of ``old`` in the case text."""

    def mutate(text):
        assert text.count(old) == 1, f"{old!r} is not a unique line fragment"
        return text.replace(old, new)

    return mutate


def append(extra):
    return lambda text: text + extra


def whole(content):
    return lambda text: content


def name(value):
    """A TOML basic string for the case name (escapes as TOML writes them)."""
    return lambda text: re.sub(r'(?m)^name = ".*"$', lambda _: f"name = {value}", text, count=1)


#: id -> (shipped case, mutation of its text, field named, reason fragment)
CORPUS = {
    # -- types -------------------------------------------------------------------------------------
    "bool_for_a_density": (
        SIMPLE,
        replace("density_kg_m3 = 7850.0", "density_kg_m3 = true"),
        "pin.density_kg_m3",
        "must be a number, not a boolean",
    ),
    "string_for_a_number": (
        SYNCHRONIZER,
        replace("speed_rpm = 700.0", 'speed_rpm = "700"'),
        "gear.speed_rpm",
        "must be a number, not a string",
    ),
    "array_for_a_number": (
        SYNCHRONIZER,
        replace("mass_kg = 1.5 ", "mass_kg = [1.5] "),
        "sleeve.mass_kg",
        "must be a number, not an array",
    ),
    "float_for_a_count": (
        SIMPLE,
        replace("n_elements = 16 ", "n_elements = 16.5 "),
        "pin.n_elements",
        "must be an integer, not a float",
    ),
    "string_for_a_flag": (
        SIMPLE,
        replace("allow_wedging = false", 'allow_wedging = "false"'),
        "synchronizer.cone.allow_wedging",
        "must be true or false, not a string",
    ),
    "value_for_a_table": (
        SYNCHRONIZER,
        lambda text: text.replace('kind = "synchronizer"', 'kind = "synchronizer"\ndetent = 5').replace(
            "[detent]", "[unused]"
        ),
        "detent",
        "must be a table, not an integer",
    ),
    # -- non-finite numbers ------------------------------------------------------------------------
    "nan_cam_radius": (SIMPLE, replace("radius_mm = 35.0", "radius_mm = nan"), "cam.radius_mm", "finite"),
    "inf_cam_radius": (SIMPLE, replace("radius_mm = 35.0", "radius_mm = inf"), "cam.radius_mm", "finite"),
    "inf_fork_stiffness": (
        SIMPLE,
        replace("axial_stiffness_N_m = 2.0e5", "axial_stiffness_N_m = inf"),
        "fork.axial_stiffness_N_m",
        "finite",
    ),
    "inf_lift": (SIMPLE, replace("lift_mm = 9.0", "lift_mm = inf"), "cam.lift_mm", "finite"),
    "minus_inf_end_time": (
        SYNCHRONIZER,
        replace("end_time_ms = 1000.0", "end_time_ms = -inf"),
        "simulation.end_time_ms",
        "finite",
    ),
    "inf_chamfer_radius": (
        DETAILED,
        replace("chamfer_mean_radius_m = 0.04", "chamfer_mean_radius_m = inf"),
        "synchronizer.blocker.chamfer_mean_radius_m",
        "finite",
    ),
    # -- physical ranges ---------------------------------------------------------------------------
    "negative_mass": (
        SIMPLE,
        replace("mass_kg = 1.5 ", "mass_kg = -1.5 "),
        "fork.mass_kg",
        "must be within [0.05, 50] kg",
    ),
    "near_massless_fork": (
        SIMPLE,
        replace("mass_kg = 1.5 ", "mass_kg = 1.5e-6 "),
        "fork.mass_kg",
        "must be within [0.05, 50] kg",
    ),
    "zero_stiffness": (
        SIMPLE,
        replace("axial_stiffness_N_m = 2.0e5", "axial_stiffness_N_m = 0.0"),
        "fork.axial_stiffness_N_m",
        "must be within [1000, 1e+09] N/m",
    ),
    "young_modulus_too_small": (
        SIMPLE,
        replace("young_modulus_GPa = 210.0", "young_modulus_GPa = 0.00021"),
        "pin.young_modulus_GPa",
        "must be within [1, 500] GPa: E of gearbox steels",
    ),
    "huge_engaged_length": (
        SIMPLE,
        replace("engaged_length_mm = 9.0", "engaged_length_mm = 9.0e6"),
        "pin.engaged_length_mm",
        "must be within [0.5, 100] mm",
    ),
    "cone_angle_out_of_range": (
        SYNCHRONIZER,
        replace("half_angle_deg = 7.0", "half_angle_deg = 50.0"),
        "cone.half_angle_deg",
        "must be within [2, 30] deg",
    ),
    "negative_shift_force": (
        SYNCHRONIZER,
        replace("force_N = [0.0, 300.0]", "force_N = [0.0, -300.0]"),
        "shift_force.force_N.1",
        "must be within [0, 50000] N",
    ),
    "duty_cycle_zero_count": (
        DUTY_CYCLE,
        replace("count = 350 ", "count = 0 "),
        "shift.0.count",
        "must be within [1, 1e+09]",
    ),
    # -- physical consistency ----------------------------------------------------------------------
    "clearances_out_of_order": (
        SYNCHRONIZER,
        replace("viscous_mm = 1.0", "viscous_mm = 3.0"),
        "clearances.viscous_mm",
        "initial_mm > viscous_mm > mixed_mm",
    ),
    "free_elements_without_a_shank": (
        SIMPLE,
        replace("free_length_mm = 3.0", "free_length_mm = 0.0"),
        "pin.n_free_elements",
        "no free shank",
    ),
    "pin_too_short_for_a_line_contact": (
        SIMPLE,
        lambda text: text.replace("engaged_length_mm = 9.0", "engaged_length_mm = 0.5").replace(
            "synchronization_load_N = 800.0", "synchronization_load_N = 50000.0"
        ),
        "pin.synchronization_load_N",
        "wider than the engaged length",
    ),
    "motor_starts_above_no_load": (
        MOTOR,
        replace("initial_speed_rpm = 0.0", "initial_speed_rpm = 9.0e2"),
        "cam.motor.initial_speed_rpm",
        "above no_load_speed_rpm",
    ),
    "wedging_synchronizer": (
        SYNCHRONIZER,
        replace("allow_wedging = true", "allow_wedging = false"),
        "cone.friction_coefficient",
        "wedges",
    ),
    "wedging_simple_gearshift": (
        SIMPLE,
        replace("friction_coefficient = 0.1 ", "friction_coefficient = 0.2 "),
        "synchronizer.cone.friction_coefficient",
        "wedges",
    ),
    "wedging_detailed_gearshift": (
        DETAILED,
        replace("[synchronizer.cone]\n", "[synchronizer.cone]\nfriction_coefficient = 0.15  # wedges\n"),
        "synchronizer.cone.friction_coefficient",
        "wedges",
    ),
    "simple_without_regularization": (
        SIMPLE,
        replace("regularization_speed_rpm = 1.0", "regularization_speed_rpm = 0.0"),
        "synchronizer.cone.regularization_speed_rpm",
        "must be > 0",
    ),
    # the regularized cone torque at 0.3 * 10 rpm cannot hold the splash drag within 0.02 rpm of synchronism
    "never_synchronizes_regularization": (
        SYNCHRONIZER,
        replace("regularization_speed_rpm = 0.3", "regularization_speed_rpm = 3.0"),
        "cone.regularization_speed_rpm",
        "never synchronizes",
    ),
    # a 3->2 downshift: the drag opposes the gear's speed-up; v0 = 10 rpm stalls at 0.14 rpm > 0.05 rpm
    "never_synchronizes_detailed_downshift": (
        DETAILED,
        lambda text: (
            text.replace("[synchronizer.cone]\n", "[synchronizer.cone]\nregularization_speed_rpm = 10.0\n")
            + "\n[gearbox]\nfrom_gear = 3\nto_gear = 2\n"
        ),
        "synchronizer.cone.regularization_speed_rpm",
        "stalls at a slip of",
    ),
    "force_cannot_beat_the_drag": (
        SYNCHRONIZER,
        replace("force_N = [0.0, 300.0]", "force_N = [0.0, 0.5]"),
        "shift_force.force_N",
        "never be synchronized",
    ),
    # -- cost ----------------------------------------------------------------------------------------
    "tiny_step_cost_guard": (
        SYNCHRONIZER,
        replace("step_size_ms = 0.1 ", "step_size_ms = 1.0e-4 "),
        "simulation.step_size_ms",
        "end_time_ms / step_size_ms = 1e+07 steps",
    ),
    "step_below_its_range": (
        SIMPLE,
        replace("step_size_ms = 0.05", "step_size_ms = 1.0e-7"),
        "simulation.step_size_ms",
        "must be within [1e-05, 10] ms",
    ),
    "contact_step_not_below_the_step": (
        SIMPLE,
        replace("step_size_ms = 0.05", "step_size_ms = 0.05\ncontact_step_size_ms = 0.05"),
        "simulation.contact_step_size_ms",
        "must be smaller than step_size_ms (0.05 ms)",
    ),
    "contact_step_of_a_model_without_flank_contacts": (
        SYNCHRONIZER,
        replace("step_size_ms = 0.1 ", "contact_step_size_ms = 0.01\nstep_size_ms = 0.1 "),
        "simulation.contact_step_size_ms",
        "unknown key",
    ),
    "huge_end_time": (
        SIMPLE,
        replace("end_time_ms = 400.0", "end_time_ms = 4.0e8"),
        "simulation.end_time_ms",
        "must be within [0.01, 60000] ms",
    ),
    # -- names and text ----------------------------------------------------------------------------
    "too_long_name": (SIMPLE, name('"' + "x" * 200 + '"'), "name", "at most 120 characters"),
    "newline_in_name": (SIMPLE, name('"two\\nlines"'), "name", "control characters"),
    "escape_sequence_in_name": (SIMPLE, name('"\\u001b[31mred"'), "name", "control characters"),
    "parent_path_name": (SIMPLE, name('"../../x"'), "name", "'..'"),
    "absolute_path_name": (SIMPLE, name('"/etc/x"'), "name", "must not hold '/'"),
    "windows_path_name": (SIMPLE, name('"C:\\\\windows\\\\x"'), "name", "must not hold '/', '\\' or '..'"),
    "blank_name": (SIMPLE, name('"  "'), "name", "must not be empty"),
    "huge_description": (
        SIMPLE,
        replace('description = "2->3', 'description = "' + "y" * 900_000 + "2->3"),
        "description",
        "at most 2000 characters",
    ),
    "control_character_in_a_key": (
        SYNCHRONIZER,
        replace("[cone]\n", '[cone]\n"bad\\nkey" = 1\n'),
        "cone.bad\\nkey",
        "unknown key",
    ),
    # -- structure and size ------------------------------------------------------------------------
    "missing_field": (SYNCHRONIZER, replace("mass_kg = 1.5 ", "# mass removed "), "sleeve.mass_kg", "missing"),
    "unknown_key": (SIMPLE, replace("[fork]\n", "[fork]\ncolour = 1\n"), "fork.colour", "unknown key"),
    "wrong_unit_suffix": (
        SIMPLE,
        replace("lift_mm = 9.0", "lift_m = 0.009"),
        "cam.lift_m",
        "wrong unit suffix: this field is lift_mm",
    ),
    "renamed_key": (
        SIMPLE,
        replace("free_travel_mm = 3.0", "free_travel_mm = 3.0\ncone_half_angle_deg = 7.0"),
        "synchronizer.cone_half_angle_deg",
        "renamed to synchronizer.cone.half_angle_deg",
    ),
    "deep_inline_nesting": (SIMPLE, append("deep = " + "[" * 5000 + "]" * 5000 + "\n"), "(syntax)", "nested too deep"),
    "deep_tables": (SIMPLE, append("\n[" + ".".join(["deeper"] * 200) + "]\nleaf = 1\n"), "deeper", "unknown key"),
    "huge_array": (
        SYNCHRONIZER,
        replace("force_N = [0.0, 300.0]", "force_N = [" + ", ".join(["1.0"] * 100_000) + "]"),
        "shift_force.force_N",
        "at most 1000 items",
    ),
    "huge_file": (SIMPLE, append("# " + "z" * 1_100_000 + "\n"), "(file)", "larger than 1000 kB"),
    "integer_too_long": (
        SIMPLE,
        replace("max_impacts = 50 ", "max_impacts = " + "9" * 5000 + " "),
        "(syntax)",
        "malformed TOML",
    ),
    "broken_toml": (SYNCHRONIZER, replace("mass_kg = 1.5 ", "mass_kg = = 1.5 "), "(syntax)", "malformed TOML"),
    "truncated_toml": (SIMPLE, lambda text: text[: text.index("[pin]") + 3], "(syntax)", "malformed TOML"),
    "empty_file": (SIMPLE, whole(""), "kind", "required field is missing"),
    "not_a_table_at_the_top": (SIMPLE, whole("[1.0, 2.0]\n"), "(syntax)", "malformed TOML"),
    "wrong_kind": (SIMPLE, replace('kind = "gearshift"', 'kind = "clutch"'), "kind", "unknown kind 'clutch'"),
    "kind_not_a_string": (SIMPLE, replace('kind = "gearshift"', "kind = 3"), "kind", "unknown kind 3"),
    "wrong_fidelity": (
        SIMPLE,
        replace('fidelity = "simple"', 'fidelity = "medium"'),
        "synchronizer.fidelity",
        "must be one of 'simple', 'detailed' (got 'medium')",
    ),
    # -- parameter sets (extends) ------------------------------------------------------------------
    "extends_itself": (
        SIMPLE,
        lambda text: 'extends = "case.toml"\n' + text,
        "extends",
        "a cycle: case.toml -> case.toml",
    ),
    "extends_a_missing_file": (
        DETAILED,
        replace('extends = "robotized_2to3_cycloidal.toml"', 'extends = "robotized_9to3.toml"'),
        "extends",
        "file not found: 'robotized_9to3.toml'",
    ),
    "extends_not_a_string": (
        MOTOR,
        replace('extends = "robotized_2to3_cycloidal.toml"', "extends = 3"),
        "extends",
        "must be a string, the path of a case file, not an integer",
    ),
    "unset_a_value_the_base_lacks": (
        MOTOR,
        replace('unset = ["cam.speed_rpm"]', 'unset = ["cam.speed_rad_s"]'),
        "unset",
        "cam.speed_rad_s: not set, nothing to remove in robotized_2to3_cycloidal.toml",
    ),
    "unset_without_extends": (
        SIMPLE,
        lambda text: 'unset = ["cam.speed_rpm"]\n' + text,
        "unset",
        "needs extends",
    ),
}


@pytest.mark.parametrize("label", sorted(CORPUS))
def test_bad_case_is_refused_in_one_line_naming_its_field(label, tmp_path, monkeypatch, capsys):
    case, mutate, field, reason = CORPUS[label]
    for shipped in CASES.glob("*.toml"):
        shutil.copy(shipped, tmp_path)
    (tmp_path / "case.toml").write_text(mutate((CASES / f"{case}.toml").read_text()), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    status = main(["run", "case.toml", "--out", "out"])
    captured = capsys.readouterr()
    assert status == EXIT_BAD_INPUT, captured.err[:500]
    assert not CONTROL.search(captured.err)
    lines = captured.err.splitlines()
    errors = [line for line in lines if not line.startswith("warning: ")]
    assert errors and all(line.startswith("error: case.toml: ") for line in errors), errors
    assert all(len(line) < MAX_LINE for line in lines), [len(line) for line in lines]
    named = [line for line in errors if line.startswith(f"error: case.toml: {field}: ")]
    assert len(named) == 1, errors
    assert reason in named[0], named[0]
    assert not (tmp_path / "out").exists()


def test_a_file_that_is_not_utf8_is_refused(tmp_path, capsys):
    path = tmp_path / "case.toml"
    path.write_bytes((CASES / f"{SIMPLE}.toml").read_bytes().replace(b"[pin]", b"[p\xffin]"))
    assert main(["run", str(path)]) == EXIT_BAD_INPUT
    assert f"error: {path}: (file): not UTF-8 text" in capsys.readouterr().err


def test_the_corpus_covers_the_fuzzed_defects():
    """At least 30 mutations, every shipped case kind among them."""
    assert len(CORPUS) >= 30
    assert {SYNCHRONIZER, SIMPLE, DETAILED, MOTOR, DUTY_CYCLE} <= {case for case, *_ in CORPUS.values()}
