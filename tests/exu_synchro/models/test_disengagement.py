"""Pulling the old sleeve out against the back-taper: release at the closed-form force, held above it.

The disengaging stroke of the shipped 2->3 change (sleeve 1-2 out of second gear) is run alone on the
fast path (Exudyn, the case's disengagement steps: 0.05 ms, every flank strike at the 0.01 ms contact step).
"""

import math

import numpy as np
import pytest

from exu_synchro.cases import load_case
from exu_synchro.gear_change.runner import disengagement_stage, disengagement_steps, stroke_options
from exu_synchro.models.disengagement import build_disengagement_model
from exu_synchro.physics.gearbox import Gearbox
from exu_synchro.results.energy import energy_balance_error
from exu_synchro.results.result import evaluate_outputs
from exu_synchro.solvers import SimulationError, integrate
from exu_synchro.solvers.history import failures_carry_history

CASE = "cases/drum_2to3_cycloidal.toml"


def run_out_stroke(case):
    """The disengaging stroke of the case's first change: (stage, model, history, series)."""
    old, new = case.changes[0]
    out, into = case.drum.drum.strokes(old, new)
    stroke_case = case.stroke_case(0, out)
    stage = disengagement_stage(case, old, out, into)
    model = build_disengagement_model(stroke_case, stage)
    options = stroke_options(stroke_case, "exudyn", {}, disengagement_steps(case))
    history = integrate(model, "exudyn", **options)
    return stage, model, history, evaluate_outputs(model, history)


def closed_form_pull(case, torque):
    """F = 2 T / d_m tan(phi + atan mu), written here from the case data (not the module's function)."""
    lever = math.tan(math.radians(case.back_taper.angle_deg) + math.atan(case.back_taper.flank_friction))
    return 2.0 * torque / (2.0 * case.dog_teeth.impact_radius_mm * 1e-3) * lever


def dog_torque(case, stage, local_time):
    """Clutch ramp times the ratio of second gear, from the case data."""
    command_time = local_time + stage.lead
    ramp = max(0.0, 1.0 - command_time / (case.clutch.opening_time_ms * 1e-3))
    return case.clutch.engine_torque_Nm * ramp * Gearbox.seed003().ratio(2)


def test_the_sleeve_is_released_at_the_closed_form_pull_out_force_and_held_before():
    case = load_case(CASE)
    stage, model, history, series = run_out_stroke(case)
    phases = [p.name for p in history.phases]
    assert phases == ["held", "pulling_out", "neutral_travel"]
    release = history.phases[1].start
    torque = dog_torque(case, stage, release)
    assert torque > 0.0  # released while the clutch still transmits: the fork beat the back-taper
    sample = int(np.searchsorted(history.time, release))
    # 1 %: the fork force is taken at the located release (event located to the integrator's tolerance)
    assert series["fork_force"][sample] == pytest.approx(closed_form_pull(case, torque), rel=1e-2)
    held = history.time < release
    xs = model.coordinate_names.index("x_s")
    assert np.ptp(history.positions[held, xs]) < 1e-15  # in gear: the constraint holds to round-off
    pull = [closed_form_pull(case, dog_torque(case, stage, t)) for t in history.time[held]]
    assert np.all(series["fork_force"][held] <= np.array(pull) + 1e-6)
    # while sliding out, Newton's law on the sleeve: fork force - flank force = m a, the acceleration a central
    # difference of the sampled speeds; over 0.1 ms windows (the unresolved pin contact modes ring at the
    # steady step's Nyquist frequency: up to 3.4 % of the largest flank force sample by sample, 1.3 % at 0.01 ms
    # throughout) within 1 % of the largest flank force (measured 0.4 %)
    sliding = np.flatnonzero(np.asarray(history.phase_names()) == "pulling_out")[1:-1]  # no duplicated event time
    times = history.time[sliding]
    acceleration = np.gradient(history.velocities[sliding, xs], times)
    flank = np.array([closed_form_pull(case, dog_torque(case, stage, t)) for t in times])
    residual = series["fork_force"][sliding] - flank - case.fork.mass_kg * acceleration
    window = 10  # samples of 0.01 ms
    uniform = np.interp(np.arange(times[0], times[-1], 1e-5), times, residual)
    assert np.max(np.abs(np.convolve(uniform, np.ones(window) / window, mode="valid"))) < 1e-2 * np.max(flank)
    # 1e-3: the acceptance bound of a whole change (measured 5e-5 with the case's steps)
    assert energy_balance_error(model, history) < 1e-3
    assert history.positions[-1, xs] == pytest.approx(case.drum.grooves[0].lift_mm * 1e-3, abs=1.5e-3)  # in the detent


def test_the_sleeve_stays_in_gear_while_the_torque_is_above_the_release_torque():
    """A clutch that does not open (1 s ramp) at twice the torque: the fork's largest pull k (lift + c) is short."""
    case = load_case(CASE).updated({"clutch.engine_torque_Nm": 300.0, "clutch.opening_time_ms": 1000.0})
    largest_pull = case.fork.axial_stiffness_N_m * (case.drum.grooves[0].lift_mm + case.pin.backlash_mm) * 1e-3
    stage = disengagement_stage(case, 2, *case.drum.drum.strokes(2, 3))
    assert closed_form_pull(case, dog_torque(case, stage, stage.end_time)) > largest_pull
    with pytest.raises(SimulationError, match="still in gear") as failed, failures_carry_history():
        run_out_stroke(case)
    history = failed.value.history
    xs = list(history.coordinate_names).index("x_s")
    assert set(np.asarray(history.phase_names())) == {"held"}
    assert np.ptp(history.positions[:, xs]) < 1e-15


def test_without_torque_and_back_taper_the_sleeve_leaves_with_the_groove():
    """Released at once; the unloaded pin then rattles in its backlash the whole stroke: the balance converges.

    Measured: 2.9e-3 at the case's 0.01 ms step, 6.4e-5 at 0.005 ms (of a throughput of 0.15 J only; in the
    whole change the engagement's throughput makes it 1e-4, tests/exu_synchro/test_gear_change.py).
    """
    case = load_case(CASE).updated({"clutch.opening_time_ms": 0.0, "back_taper.angle_deg": 0.0})
    errors = []
    for step_ms in (0.01, 0.005):
        stage, model, history, series = run_out_stroke(case.updated({"disengagement.contact_step_size_ms": step_ms}))
        assert history.phases[1].name == "pulling_out" and history.phases[1].start == 0.0  # released at once
        errors.append(energy_balance_error(model, history))
    assert errors[1] < 1e-3 and errors[1] < errors[0] / 10.0
