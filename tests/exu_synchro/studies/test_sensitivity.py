"""The shipped sensitivity studies against closed forms: the dry-cone synchronization time goes as
1 / (mu F) (log-log slopes -1 within 1 %) and grows with sin(alpha); a driveline vibration of zero
amplitude changes nothing, and the mean over random phases converges as its standard error says."""

import math
from pathlib import Path

import numpy as np
import pytest

from exu_synchro.studies import load_study
from exu_synchro.studies.engine import SERIAL

STUDIES = Path(__file__).resolve().parents[3] / "studies"
EPS = np.finfo(float).eps


@pytest.fixture(scope="module")
def dry(tmp_path_factory):
    result = load_study(STUDIES / "dry_synchronizer_sensitivity.toml").run(
        tmp_path_factory.mktemp("dry"), scheduler=SERIAL, progress=False
    )
    assert result.failed.empty
    return result.analysis["one_at_a_time"]["sweeps"]


@pytest.mark.parametrize("key", ["cone.friction_coefficient", "shift_force.force_N.0"])
def test_dry_synchronization_time_goes_as_one_over_mu_f(dry, key):
    # t_2 = J dw sin(alpha) / (mu F R): slope -1; 1 % is the acceptance, the fit gives about 0.1 %
    assert dry[key]["outputs"]["main_synchronization_duration"]["log_log_slope"] == pytest.approx(-1.0, rel=0.01)


def test_dry_synchronization_time_follows_sin_alpha(dry):
    sweep = dry["cone.half_angle_deg"]["outputs"]["main_synchronization_duration"]
    angles, times = np.radians(sweep["values"]), np.array(sweep["outputs"])
    assert np.all(np.diff(times) > 0.0)  # the sign of d sin(alpha) / d alpha
    # and the law itself: t / sin(alpha) constant to 2 % (the slip at the start of phase 2 moves a little)
    ratio = times / np.sin(angles)
    assert np.ptp(ratio) / ratio.mean() < 0.02


VIBRATION = """
kind = "study"
name = "vibration_small"
description = "a small driveline-vibration study"
base_case = "{cases}/generic_synchronizer.toml"
outputs = ["synchronization_time"]

[fixed.driveline_vibration]
amplitude_rpm = 0.0
frequency_Hz = 20.0
phase_rad = 0.0

[design]
method = "grid"
replicates = 12
seed = 5

[[factor]]
key = "driveline_vibration.amplitude_rpm"
values = [0.0, 40.0]

[[noise]]
key = "driveline_vibration.phase_rad"
low = 0.0
high = 6.283185307179586
"""


def test_zero_vibration_is_the_undisturbed_run_and_the_phase_mean_has_its_standard_error(write_study):
    study_file = write_study(VIBRATION)
    result = load_study(study_file).run(study_file.parent / "out", scheduler=SERIAL, progress=False)
    undisturbed = result.base_outputs["synchronization_time"]  # the base case has no vibration section
    still, shaken = result.analysis["grid"]["points"]
    assert still["factors"]["driveline_vibration.amplitude_rpm"] == 0.0
    # every replicate is the undisturbed run to the last digit; their mean and its standard error are so to the
    # round-off of averaging twelve equal numbers (a mean of copies of x can be x plus or minus an ulp)
    replicates = result.table[result.table["driveline_vibration.amplitude_rpm"] == 0.0]["synchronization_time"]
    assert len(replicates) == 12 and (replicates == undisturbed).all()
    assert still["synchronization_time"]["mean"] == pytest.approx(undisturbed, rel=4 * EPS, abs=0.0)
    assert still["synchronization_time"]["standard_error"] <= 4 * EPS * undisturbed
    times = result.table[result.table["driveline_vibration.amplitude_rpm"] == 40.0]["synchronization_time"]
    assert len(times) == 12 and times.std() > 0.0
    error = shaken["synchronization_time"]["standard_error"]
    assert error == pytest.approx(times.std(ddof=1) / math.sqrt(12), rel=1e-12)
    # the phase average is close to the undisturbed time: the vibration's mean speed is zero
    assert abs(shaken["synchronization_time"]["mean"] - undisturbed) < 4.0 * error + 0.02 * undisturbed
