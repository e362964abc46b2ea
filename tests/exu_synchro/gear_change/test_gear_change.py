"""Whole gear changes on the three-groove barrel cam (kind gear_change): refusals, reproduction, balance, timeline."""

import json
import time
from pathlib import Path

import numpy as np
import pytest

from exu_synchro.cases import load_case
from exu_synchro.cli import main
from exu_synchro.gear_change import run_gear_change, runner
from exu_synchro.gear_change.result import TORQUE_GAP_PARTS
from exu_synchro.gear_change.runner import disengagement_stage, handed_over_steps
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts
from exu_synchro.physics import back_taper
from exu_synchro.simulation import reference_tolerances, simulate
from exu_synchro.solvers import SimulationError

CASES = Path(__file__).resolve().parents[3] / "cases"
SIX_SPEED = CASES / "drum_six_speed_cycloidal.toml"
SIX_SPEED_CONSTANT_SPEED = CASES / "drum_six_speed_constant_speed.toml"
UPSHIFT = CASES / "drum_2to3_cycloidal.toml"
DOWNSHIFT = CASES / "drum_3to2_cycloidal.toml"
CONSTANT_SPEED = CASES / "drum_2to3_constant_speed.toml"


@pytest.mark.parametrize(
    ("old", "new", "field", "angle"),
    [
        # groove 3-4 rises into third from 100 deg while groove 1-2 still returns from second (78-105 deg)
        (
            '["dwell 109 deg", "rise 27 deg to 3"',
            '["dwell 100 deg", "rise 27 deg to 3"',
            "drum.grooves.1.segments.1",
            "100.00",
        ),
        ("gear_angles_deg = [5.0, 73.0,", "gear_angles_deg = [5.0, 60.0,", "drum.gear_angles_deg.1", "60.00"),
    ],
)
def test_a_bad_drum_exits_2_naming_the_groove_and_the_cam_angle(tmp_path, capsys, old, new, field, angle):
    text = SIX_SPEED.read_text()
    assert old in text
    text = text.replace(old, new)
    if field.startswith("drum.grooves"):  # keep the groove's span: the last dwell takes the 9 deg back
        text = text.replace('"dwell 109 deg"]', '"dwell 118 deg"]')
    bad = tmp_path / "bad_drum.toml"
    bad.write_text(text)
    assert main(["run", str(bad), "--out", str(tmp_path / "out")]) == 2
    message = capsys.readouterr().err
    assert f"bad_drum.toml: {field}: " in message and f"at cam angle {angle} deg" in message
    assert not (tmp_path / "out").exists()


def engagement_only(path, **changes):
    """The case with the clutch already open and straight dog teeth: the engagement stands alone."""
    return load_case(path).updated({"clutch.opening_time_ms": 0.0, "back_taper.angle_deg": 0.0, **changes})


@pytest.mark.parametrize(
    ("old", "new", "today"), [(2, 3, "robotized_2to3_cycloidal"), (1, 2, "robotized_1to2_cycloidal")]
)
def test_the_engagement_of_a_whole_change_reproduces_todays_engagement_stroke(old, new, today):
    """2->3 hands over to a new groove (its pin starts at rest); 1->2 continues the same sleeve (state handed over).

    Today's stroke is the shipped gearshift case with the drum's rise and cam speed. Tolerances: times 0.5 %,
    peak pin force 2 % (the issue's acceptance); measured 2->3: equal to round-off, 1->2: see the report.
    """
    speed = 50.0 if old == 2 else 15.0  # the vehicle speeds of the shipped gearshift cases
    case = engagement_only(UPSHIFT, sequence=[old, new], **{"gearbox.vehicle_speeds_kmh": [speed]})
    change = run_gear_change(case).changes[0]
    engagement = change.engagement.metrics
    reference_case = load_case(CASES / f"{today}.toml").updated(
        {"cam.rise_angle_deg": 27.0, "cam.speed_rpm": case.drum.speed_rpm}
    )
    reference = simulate(reference_case).metrics
    for key in ("synchronization_time", "shift_time"):
        assert engagement[key] == pytest.approx(reference[key], rel=5e-3), key
    assert engagement["peak_pin_force"] == pytest.approx(reference["peak_pin_force"], rel=2e-2)
    history = change.into.history
    steps, ends = np.diff(history.time), history.time[1:]
    fine = np.isclose(steps, case.disengagement.contact_step_size, rtol=1e-6)
    ring_contact = next(record.start for record in history.phases if record.name == "II")
    if old == 1:
        # the handed-over pin's rattle at the contact step up to the ring contact, the rest as a fresh stroke
        assert np.sum(fine[ends <= ring_contact]) >= 100 and not np.any(fine[ends > ring_contact])
    else:
        assert history.stats.contact_step_size is None


@pytest.mark.parametrize(("path", "phases"), [(SIX_SPEED, ("I",)), (SIX_SPEED_CONSTANT_SPEED, None)])
def test_a_handed_over_stroke_takes_the_contact_step_in_its_free_push_unless_its_case_has_its_own(path, phases):
    """1->2 continues the sleeve. The cycloidal stroke has no contact step of its own: the disengaging strokes'
    steps its free push (seed 003's phase I). A constant-speed groove strikes the pin at its rise ends: the
    stroke keeps its case's contact step in every phase."""
    case = load_case(path)
    out_stroke, in_stroke = case.drum.drum.strokes(1, 2)
    assert in_stroke.groove == out_stroke.groove
    in_case = case.stroke_case(0, in_stroke)
    in_model = build_gearshift_model(in_case, gearshift_parts(in_case))
    steps = handed_over_steps(case, in_case, in_model)
    assert steps["step_size"] == in_case.simulation.step_size
    assert steps["contact_step_size"] == case.disengagement.contact_step_size
    assert steps.get("contact_step_phases") == phases
    assert handed_over_steps(case.updated({"disengagement.contact_step_size_ms": None}), in_case, in_model) is None


def test_an_upshift_with_a_groove_hand_over_runs_through_its_timeline(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(UPSHIFT), "--out", str(out)]) == 0
    assert {p.name for p in out.iterdir()} == {"summary.json", "changes.csv", "drum.png", "timeline.png"}
    change = json.loads((out / "summary.json").read_text())["changes"][0]
    times = change["timeline_ms"]
    order = ["clutch_command", "old_groove_rises", "sleeve_released", "out_of_gear", "neutral", "new_groove_rises"]
    order += ["ring_contact", "synchronized", "in_gear", "clutch_closed"]
    assert all(times[a] < times[b] for a, b in zip(order[:-1], order[1:])), times
    assert sum(change["torque_gap_parts_ms"].values()) == pytest.approx(change["torque_gap"] * 1e3, rel=1e-12)
    assert list(change["torque_gap_parts_ms"]) == list(TORQUE_GAP_PARTS)
    assert change["pull_out_force"] == pytest.approx(change["pull_out_force_closed_form"], rel=1e-2)
    assert change["energy_balance_error"] < 1e-3
    # the old sleeve (1-2) leaves on its minus flank side... both grooves report both flanks
    assert set(change["grooves"]) == {"1-2", "3-4"}
    assert all(set(groove["flanks"]) == {"plus", "minus"} for groove in change["grooves"].values())
    assert "2->3: torque gap" in capsys.readouterr().out


@pytest.mark.parametrize("opening_time_ms", [40.0, 0.0])
def test_the_pull_out_force_of_every_step_is_the_back_taper_closed_form(opening_time_ms):
    """The per-step evaluation (floats: plain arithmetic on the ramp's knots) and the array one against
    ``2 T / d_m tan(phi + rho)`` of the clutch torque, from the clutch command on; tolerance: round-off."""
    case = load_case(UPSHIFT).updated({"clutch.opening_time_ms": opening_time_ms})
    out_stroke, in_stroke = case.drum.drum.strokes(2, 3)
    stage = disengagement_stage(case, 2, out_stroke, in_stroke)
    times = np.linspace(-stage.lead, stage.end_time, 401)
    closed_form = back_taper.pull_out_force(
        stage.dog_torque(times), stage.mean_diameter, stage.back_taper_angle, stage.flank_friction
    )
    assert np.max(closed_form) > 0.0 or opening_time_ms == 0.0
    per_step = np.array([stage.pull_out_force(float(t)) for t in times])
    scale = 1e-12 * max(float(np.max(closed_form)), 1.0)
    assert np.max(np.abs(per_step - closed_form)) <= scale
    assert np.max(np.abs(stage.pull_out_force(times) - closed_form)) <= scale


def test_a_downshift_turns_the_cam_backwards_and_closes_its_energy_balance():
    result = run_gear_change(load_case(DOWNSHIFT))
    change = result.changes[0]
    assert change.out.drum_stroke.direction == 1.0 and change.into.drum_stroke.direction == 1.0  # 3 at -x, 2 at +x
    assert change.out.drum_stroke.start > change.into.drum_stroke.start  # the cam turns backwards
    assert np.isclose(change.out.sleeve_position()[0], -9e-3) and change.into.sleeve_position()[-1] > 6e-3
    assert change.energy_balance_error < 1e-3


class _Integrated(Exception):
    """Raised by the stand-in integrator once it has the options (the run itself is not the point)."""


@pytest.mark.parametrize("velocity_atol", [None, 3e-5])
def test_radau5_steps_the_disengaging_stroke_at_the_scaled_velocity_atol(monkeypatch, velocity_atol):
    """The velocity study covered the engaging strokes only: the disengaging one, whose unloaded pin strikes
    its flanks for ~11 us, keeps the velocity atol scaled with rtol, and keeps every accepted step; a caller's
    velocity atol still wins."""
    seen = {}

    def integrate(model, integrator, **options):
        seen.update(options)
        raise _Integrated

    monkeypatch.setattr(runner, "integrate", integrate)
    case = load_case(UPSHIFT)
    options = {} if velocity_atol is None else {"velocity_atol": velocity_atol}
    with pytest.raises(_Integrated):
        runner._disengage(case, 0, "radau", options, 0)
    stroke = case.stroke_case(0, case.drum.drum.strokes(*case.changes[0])[0])
    scaled = reference_tolerances(stroke, measured_velocity_atol=False)["velocity_atol"]
    assert seen["record_steps"] is True
    assert seen["velocity_atol"] == (scaled if velocity_atol is None else velocity_atol)
    assert scaled < reference_tolerances(stroke)["velocity_atol"]


@pytest.mark.slow
@pytest.mark.parametrize(("path", "strike_step_ms"), [(UPSHIFT, 0.0025), (CONSTANT_SPEED, 0.00125)])
def test_radau5_and_the_fast_path_agree_on_a_whole_change(path, strike_step_ms):
    """Timeline 0.5 %, peak forces 2 % (the issue's acceptance), the disengaging stroke at a step that resolves strikes.

    The unloaded pin strikes its flanks for ~11 us (docs/barrel_cam.md, section 4); RADAU5 keeps every accepted
    step of the disengaging stroke (its 0.1 ms output grid missed the strikes: 223 N instead of 272.5 N at constant
    speed). A step samples a strike's pulse: at the cases' 10 us contact step the disengaging peak is off by up to
    20 % (measured, cycloidal: 165.5 N against 155.8 N), so the fast path steps the strikes here at a contact step
    where the peak has converged, 0.05 ms elsewhere (measured: cycloidal 155.6 N at 2.5 us, RADAU5 155.8 N;
    constant speed 268.6 N at 1.25 us, RADAU5 272.6 N, which is 272.5 N at rtol 1e-5 and 272.6 N at 1e-6). The
    engaging stroke runs at the case's steps.
    """
    case = load_case(path).updated({"disengagement.contact_step_size_ms": strike_step_ms})
    fast, reference = (run_gear_change(case, integrator).changes[0].metrics for integrator in ("exudyn", "radau"))
    for key, value in reference["timeline_ms"].items():
        assert fast["timeline_ms"][key] == pytest.approx(value, rel=5e-3, abs=1e-9), key
    for key in ("pull_out_force", "peak_pin_force_out", "peak_pin_force_in", "peak_cam_torque"):
        assert fast[key] == pytest.approx(reference[key], rel=2e-2), key
    assert reference["energy_balance_error"] < 1e-3


@pytest.mark.slow
def test_the_six_speed_run_costs_less_than_ten_times_five_engagement_strokes():
    """CPU time (the machine is shared: wall time measures the other jobs too); BLAS runs on one thread.

    Issue 16 asks for 5x, measured by bench/gear_change.py (a benchmark, not a test: 4.1-4.8x in the
    thirteenth session, 8-9x at a fixed 0.01 ms). This bound keeps the contact-driven step from falling back
    to the fixed step's cost on a machine whose load varies between the two timings.
    """
    case = load_case(SIX_SPEED)
    started = time.process_time()
    result = run_gear_change(case)
    whole_run = time.process_time() - started
    assert [c.label for c in result.changes] == ["1->2", "2->3", "3->4", "4->5", "5->6"]
    assert all(c.energy_balance_error < 1e-3 for c in result.changes)
    started = time.process_time()
    for change in result.changes:
        simulate(change.into.case)
    strokes = time.process_time() - started
    assert whole_run < 10.0 * strokes, (whole_run, strokes)


def test_a_change_whose_balance_does_not_close_is_refined_then_fails_naming_the_halvings():
    """A tolerance no run meets (1e-9): the stroke with the larger residual, the engagement here (3e-3 J against
    1e-5 J of the disengaging stroke), is halved the allowed twice, then the run fails naming the change."""
    case = load_case(UPSHIFT).updated({"simulation.energy_balance_tolerance": 1e-9})
    with pytest.raises(SimulationError) as failure:
        run_gear_change(case)
    message = str(failure.value)
    assert "2->3" in message and "does not close" in message
    assert "halved 0 (out) and 2 (in) times" in message


def test_a_sleeve_the_fork_cannot_pull_out_fails_the_run_with_the_reason(tmp_path, capsys):
    """300 N m and a clutch that does not open: exit 1 naming the change, the stroke and the cause."""
    overrides = ["--set", "clutch.engine_torque_Nm=300", "--set", "clutch.opening_time_ms=1000"]
    assert main(["run", str(UPSHIFT), "--out", str(tmp_path / "out"), *overrides]) == 1
    message = capsys.readouterr().err
    assert "2->3 out of gear 2: held" in message and "still in gear" in message
