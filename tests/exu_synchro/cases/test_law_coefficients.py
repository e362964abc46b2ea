"""``cam.law_coefficients``: required by the polynomial family, refused by the others, checked for monotone lift."""

import warnings
from pathlib import Path

import pytest

from exu_synchro.cases import CaseError, parse_case, read_case_data
from exu_synchro.cli import main

CYCLOIDAL_CASE = Path(__file__).resolve().parents[3] / "cases" / "robotized_2to3_cycloidal.toml"


def _problems(**cam):
    data = read_case_data(CYCLOIDAL_CASE)
    data["cam"].update(cam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            parse_case(data)
        except CaseError as error:
            return error.problems
    return []


def test_the_family_with_monotone_coefficients_is_accepted():
    assert _problems(motion_law="polynomial_family", law_coefficients=[0.0, 3.89, 0, -0.24]) == []


@pytest.mark.parametrize(
    "cam, field, reason",
    [
        ({"motion_law": "polynomial_family"}, "cam.law_coefficients", 'required with motion_law = "polynomial_family"'),
        ({"law_coefficients": [1.0]}, "cam.law_coefficients", 'not used by motion_law = "cycloidal"'),
        (
            {"motion_law": "polynomial_family", "law_coefficients": [0.0, 30.0]},
            "cam.law_coefficients",
            "the lift decreases near u = 0.000 of the rise",
        ),
        ({"motion_law": "polynomial_family", "law_coefficients": []}, "cam.law_coefficients", "needs 1 to 6"),
        ({"motion_law": "polynomial_family", "law_coefficients": [0.0] * 7}, "cam.law_coefficients", "at most 6"),
        ({"motion_law": "polynomial_family", "law_coefficients": [0.0, 500]}, "cam.law_coefficients.1", "[-400, 400]"),
        ({"motion_law": "polynomial_family", "law_coefficients": [True]}, "cam.law_coefficients.0", "not a boolean"),
    ],
)
def test_bad_coefficients_name_the_field_and_the_reason(cam, field, reason):
    [(path, message)] = _problems(**cam)
    assert path == field and reason in message


def test_a_groove_that_turns_back_exits_2(tmp_path, capsys):
    text = CYCLOIDAL_CASE.read_text().replace(
        'motion_law = "cycloidal"', 'motion_law = "polynomial_family"\nlaw_coefficients = [0.0, -70.0]', 1
    )
    path = tmp_path / "turning_back.toml"
    path.write_text(text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    [line] = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"error: {path}: cam.law_coefficients: the lift decreases near u = 0.")
