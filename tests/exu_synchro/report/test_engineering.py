"""Report settings, engineering quantities (by hand), pass/fail, the recommendation rule, number format, citations."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from exu_synchro.cases import CaseError
from exu_synchro.report.engineering import QUANTITIES, engineering_quantities, passes, recommend
from exu_synchro.report.html_blocks import cite
from exu_synchro.report.settings import DEFAULT_WEIGHTS, ReportSettings, load_report_settings
from exu_synchro.report.text import format_value

KNOWN = ("shift_time", "peak_pin_force", *QUANTITIES)


def test_settings_from_the_report_table(tmp_path):
    path = tmp_path / "review.toml"
    path.write_text(
        "[report]\ncone_face_width_mm = 10\n[report.weights]\nshift_time = 2.0\n"
        "[report.targets]\nshift_time = 105.0\ncone_life_shifts = 1e5\n"
    )
    settings = load_report_settings(path, KNOWN)
    assert settings.cone_face_width_mm == 10.0 and settings.given == ("cone_face_width_mm",)
    assert settings.weights == {"shift_time": 2.0}
    assert settings.targets == {"shift_time": 105.0, "cone_life_shifts": 1e5}
    assert ReportSettings().weights == DEFAULT_WEIGHTS
    empty = tmp_path / "empty.toml"
    empty.write_text("")
    assert load_report_settings(empty, KNOWN) == ReportSettings()


def test_bad_settings_name_the_key_and_suggest_the_close_one(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("[report]\ncone_face_width = 8\nheat_fraction = 2.0\n[report.targets]\nshift_tim = 1.0\n")
    with pytest.raises(CaseError) as caught:
        load_report_settings(path, KNOWN)
    text = str(caught.value)
    assert "report.cone_face_width: unknown key; did you mean cone_face_width_mm?" in text
    assert "report.heat_fraction: must be a number in [0, 1]" in text
    assert "report.targets.shift_tim: unknown key; did you mean shift_time?" in text


def _result(kind="synchronizer"):
    """A run with a constant slip of 100 rad/s and a cone torque of 10 N m for 0.1 s: 100 J of friction work."""
    cone = SimpleNamespace(mean_radius=0.05, contact_length=0.01)
    case = SimpleNamespace(kind=kind, cone=cone)
    series = {"omega_s": np.zeros(101), "omega_g": np.full(101, 100.0), "cone_torque": np.full(101, 10.0)}
    phases = [SimpleNamespace(name="2", duration=0.1)]
    return SimpleNamespace(case=case, series=series, phases=phases, metrics={"friction_work": 100.0})


def test_engineering_quantities_by_hand():
    settings = ReportSettings(cone_wear_coefficient_mm3_J=1e-4, cone_wear_limit_um=50.0)
    found = engineering_quantities(_result(), settings)
    area = 2.0 * math.pi * 50.0 * 10.0  # mm^2 (R_m = 50 mm, b = 10 mm from the case)
    assert found["cone_specific_work"] == pytest.approx(100.0 / area)
    assert found["cone_peak_specific_power"] == pytest.approx(1000.0 / area)
    assert found["cone_mean_specific_power"] == pytest.approx(1000.0 / area)
    flux = 100.0 / (area * 1e-6 * 0.1)
    assert found["cone_temperature_rise"] == pytest.approx(2.0 * flux * math.sqrt(0.1 / (math.pi * 45 * 7850 * 460)))
    assert found["cone_wear_depth"] == pytest.approx(1e-4 * 100.0 / area * 1e3)  # um
    assert found["cone_life_shifts"] == pytest.approx(50.0 / found["cone_wear_depth"])
    assert "peak_cam_torque" not in found


def _rows():
    return [
        {"metric": "shift_time", "better": "lower", "values": {"a": 100.0, "b": 110.0}, "tolerance_percent": 1.0},
        {"metric": "peak_pin_force", "better": "lower", "values": {"a": 1100.0, "b": 900.0}, "tolerance_percent": 1.0},
    ]


def test_the_recommendation_follows_weights_and_targets():
    equal = recommend(_rows(), ReportSettings(weights={"shift_time": 1.0, "peak_pin_force": 1.0}))
    # shortfalls: a 200/1100 = 0.18 in force, b 10/110 = 0.09 in time
    assert equal["recommended"] == "b" and equal["scores"]["b"] == pytest.approx(10.0 / 110.0)
    fast = recommend(_rows(), ReportSettings(weights={"shift_time": 3.0, "peak_pin_force": 1.0}))
    assert fast["recommended"] == "a"
    target = recommend(_rows(), ReportSettings(weights={"peak_pin_force": 1.0}, targets={"shift_time": 105.0}))
    assert target["recommended"] == "a" and target["failing"] == {"a": [], "b": ["shift_time"]}
    none = recommend(_rows(), ReportSettings(targets={"shift_time": 50.0}))
    assert none["candidates"] == ["a", "b"] and "no case meets every target" in none["note"]
    refused = recommend([{**_rows()[0], "refused": "not ranked: different kinds"}], ReportSettings())
    assert refused["recommended"] is None and refused["note"] == "not ranked: different kinds"
    assert passes(5.0, 5.0, "lower") and not passes(4.0, 5.0, "higher")


@pytest.mark.parametrize(
    "value, text",
    [(100000000.0, "100e6"), (2.0e5, "200e3"), (0.05, "0.05"), (140.0, "140"), (1e-7, "100e-9"), (None, "-")],
)
def test_engineering_number_format(value, text):
    assert format_value(value) == text


def test_citations_replace_the_internal_source_numbers():
    assert cite("seed 003 eq. 21") == "Pennestrì et al. (2004) eq. 21"
    assert cite("seed Table 1 R_c", "synchronizer") == "the CLF synchronizer report Table 1 R_c"
    assert cite("seed Fig. 6", "gearshift") == "Pennestrì et al. (2004) Fig. 6"
    assert cite("preset seed003 of the gearbox") == "preset Pennestrì et al. (2004) of the gearbox"
