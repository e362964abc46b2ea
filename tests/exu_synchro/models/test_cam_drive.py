"""The motor-driven cam: closed-form spin-up, power consistency, Jacobian, the constant-speed limit, failures.

The shipped motor case also runs through the generic checks of ``test_gearshift.py`` (every
``robotized_*`` case): energy balance < 1e-3 and RADAU5 vs generalized-alpha (shift and
synchronization time 0.5 %, peak pin force 2 %, same phases and strikes, and there for a motor
drive the lowest cam speed during synchronization 0.5 %).
"""

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case
from exu_synchro.cli import main
from exu_synchro.comparison import demo_case_files
from exu_synchro.comparison.metrics import case_metrics
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts, groove_kinematics
from exu_synchro.units import RPM

CASES = Path(__file__).resolve().parents[3] / "cases"
MOTOR = "robotized_2to3_cycloidal_motor"


@pytest.fixture(scope="module")
def motor_result(case_data, run_case):
    return run_case(case_data(MOTOR))


def test_spin_up_in_the_backlash_matches_the_closed_form(motor_result, case_data):
    """While the groove moves inside the pin's backlash nothing loads the cam: J w' = T_s (1 - w / w_nl).

    From rest, w(t) = w_nl (1 - exp(-t / tau)) and theta(t) = w_nl (t - tau (1 - exp(-t / tau))),
    tau = J w_nl / T_s (13.2 ms). The shipped case starts at rest with a 20 um backlash: the
    cycloidal groove needs 5.5 deg to close half of it, 13.6 ms, long enough to see the curvature
    of the exponential. Tolerance: generalized-alpha is second order; on this linear ODE its
    global error is below (h / tau)^2 = 1.4e-5 of w_nl at h = 0.05 ms (measured 4.4e-7).
    """
    case = case_data(MOTOR)
    motor = case["cam"]["motor"]
    no_load = motor["no_load_speed_rpm"] * RPM
    tau = motor["inertia_kgm2"] * no_load / motor["stall_torque_Nm"]
    t = motor_result.time
    inside = (motor_result["groove_lift"] < 0.5e-3 * case["pin"]["backlash_mm"]) & (
        motor_result["pin_contact_force"] == 0.0
    )
    window = slice(0, int(np.argmin(inside)))  # up to the first sample with flank contact
    assert t[window][-1] > tau  # the window covers more than one time constant
    decay = np.exp(-t[window] / tau)
    speed_error = np.abs(motor_result["cam_speed"][window] - no_load * (1.0 - decay))
    angle_error = np.abs(motor_result["cam_angle"][window] - no_load * (t[window] - tau * (1.0 - decay)))
    step = case["simulation"]["step_size_ms"] * 1e-3
    assert speed_error.max() < (step / tau) ** 2 * no_load
    assert angle_error.max() < (step / tau) ** 2 * no_load * t[window][-1]


def test_motor_work_goes_to_cam_inertia_and_groove(motor_result, case_data):
    """Power consistency: motor work = cam kinetic energy change + the work the groove does on the pin.

    This is the cam equation J theta'' = T - h'(theta) sum F integrated along the run: with the
    reaction's sign wrong the groove work would enter with a plus. The net work of the flank
    contact on pin and cam (minus its spring storage and damping, microns of deflection) must be
    a small loss, and the cam must slow down while the synchronization load builds up. Tolerance
    5e-5: both works are trapezoidal sums of sampled powers at the 0.05 ms step, and Exudyn holds
    the groove on h(theta) at position level only (index-3 generalized-alpha): the groove speed the
    flank dampers see is off h'(theta) theta' by up to 6e-6 m/s, 3e-5 of its peak, while the cam
    work here is summed from h'(theta) theta' (measured 2.5e-5; 8e-7 with the Python flank law).
    """
    m = motor_result.metrics
    inertia = case_data(MOTOR)["cam"]["motor"]["inertia_kgm2"]
    speed = motor_result["cam_speed"]
    cam_kinetic_change = 0.5 * inertia * (speed[-1] ** 2 - speed[0] ** 2)
    assert m["motor_work"] == pytest.approx(cam_kinetic_change + m["cam_work"], rel=5e-5)
    flank_contact = motor_result.history.supplied_work["flank_contact"]
    assert -1e-3 * m["motor_work"] < flank_contact < 0.0
    assert m["energy_balance_error"] < 1e-3
    assert m["cam_speed_drop_in_synchronization"] > 0.1 * m["cam_speed_at_ring_contact"]
    assert m["cam_speed_min_in_synchronization"] < m["cam_speed_at_ring_contact"]


def _flank_laws(case_data, foundation):
    """``(cam, force, jacobian)`` of the flanks on a motor-driven cam, functions of ``(t, q, v)``: the guide contacts
    driven by the cam angle (what both integrators run), with the linear or the Hertz line law."""
    data = case_data(MOTOR)
    data["pin"]["foundation"] = foundation
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # provenance warnings are tested elsewhere
        case = parse_case(data)
    (contacts,) = build_gearshift_model(case).contacts

    def jacobian(t, q, v):
        d_q, d_v = np.zeros((q.size, q.size)), np.zeros((q.size, q.size))
        contacts.add_jacobian(t, q, v, d_q, d_v)
        return d_q, d_v

    return contacts.driver, (lambda t, q, v: contacts.add_force(t, q, v, np.zeros(q.size))), jacobian


@pytest.mark.parametrize("foundation", ["linear", "hertz_line"])
def test_analytic_jacobian_matches_finite_differences(motor_result, case_data, foundation):
    """dQ/dq and dQ/dv of the flanks on the pin and the cam (pin loaded on the drive flank) by central differences.

    RADAU5 uses the analytic Jacobian (Exudyn differentiates its connectors itself); the cam row and column couple
    the cam angle with the pin. Steps: 1e-10 m / 1e-8 rad and 1e-7 m/s / 1e-5 rad/s (the flank laws are smooth away
    from their contact edges: every engaged node is either well loaded or well off the flank here).
    """
    cam, force, jacobian = _flank_laws(case_data, foundation)
    phases = motor_result["engine_phase"]
    index = int(np.flatnonzero(phases == "II")[len(np.flatnonzero(phases == "II")) // 2])
    history = motor_result.history
    t, q, v = motor_result.time[index], history.positions[index], history.velocities[index]
    analytic_q, analytic_v = jacobian(t, q, v)
    for analytic, state, steps in ((analytic_q, "q", (1e-10, 1e-8)), (analytic_v, "v", (1e-7, 1e-5))):
        numeric = np.zeros_like(analytic)
        for j in range(q.size):
            step = steps[1] if j == cam else steps[0]
            shifted = []
            for sign in (1.0, -1.0):
                x = {"q": q.copy(), "v": v.copy()}
                x[state][j] += sign * step
                shifted.append(force(t, x["q"], x["v"]))
            numeric[:, j] = (shifted[0] - shifted[1]) / (2.0 * step)
        scale = np.abs(analytic).max()
        assert np.abs(numeric - analytic).max() < 1e-6 * scale, state
        assert np.abs(analytic[cam]).max() > 0.0 and np.abs(analytic[:, cam]).max() > 0.0, state
        assert np.abs(numeric[cam] - analytic[cam]).max() < 1e-6 * np.abs(analytic[cam]).max(), state
        assert np.abs(numeric[:, cam] - analytic[:, cam]).max() < 1e-6 * np.abs(analytic[:, cam]).max(), state


def test_stiff_motor_reproduces_the_constant_speed_cam(case_data, run_case):
    """Limit: T_s = 1e5 N m with w_nl = w_0 = 140 rpm holds the cam at the seed's constant speed.

    The speed deficit under load is at most peak cam torque / T_s = 6.6 / 1e5 = 6.6e-5 of the
    speed, so times may differ by about that (tolerance 1e-4; measured 4e-6), the peak pin force
    and the wear a little more through the unresolved pin vibration (1e-3; measured 2e-5, 1.3e-4).
    """
    shipped = parse_case(case_data(MOTOR))
    # 1e5 N m is beyond the schema's range for a shift motor (2000 N m): forced past validation for the limit
    stiff_motor = shipped.cam.motor.model_copy(
        update=dict(stall_torque_Nm=1e5, no_load_speed_rpm=140.0, initial_speed_rpm=140.0)
    )
    motor = simulate(shipped.model_copy(update={"cam": shipped.cam.model_copy(update={"motor": stiff_motor})}))
    constant = run_case(case_data("robotized_2to3_cycloidal"))
    assert [p.name for p in motor.phases] == [p.name for p in constant.phases]
    assert len(motor.metrics["impacts"]) == len(constant.metrics["impacts"])
    for key, tolerance in (
        ("synchronization_time", 1e-4),
        ("shift_time", 1e-4),
        ("peak_pin_force", 1e-3),
        ("wear_total", 1e-3),
        ("friction_work", 1e-4),
    ):
        assert motor.metrics[key] == pytest.approx(constant.metrics[key], rel=tolerance), key
    assert motor.metrics["motor_work"] == pytest.approx(constant.history.supplied_work["flanks"], rel=1e-3)


@pytest.mark.slow
def test_motor_cam_with_the_constant_speed_groove_meets_radau(case_data, run_case):
    """The driven guide with the contact-driven step: the constant-speed groove law on the motor cam.

    The groove's velocity steps strike the pin into a rattle while the cam angle, not time, moves
    the groove; the strikes are stepped at the 0.01 ms contact step. Against RADAU5: the same phases
    and strikes, times within 5e-4 and the peak pin force within 1e-3, both energy balances below
    1e-4. Measured 2026-12-24 on OpenBLAS's Haswell kernels: times 2.5e-5 and 3.1e-5, peak pin force
    5.4e-6, balances 3.6e-6 and 3.8e-5; on its SkylakeX kernels (an AVX-512 machine's default)
    RADAU5's rattle takes other steps: times 1.2e-4 and 1.4e-4, peak pin force 1.8e-4. The time
    tolerance is three times the larger, and above the reference's own accuracy (its tolerance study
    measured times within 1.7e-4 of a tight run). Slow: RADAU5 takes a few seconds.
    """
    data = case_data(MOTOR)
    data["cam"]["motion_law"] = "constant_speed"
    data["simulation"]["contact_step_size_ms"] = 0.01
    exudyn, radau = run_case(data), run_case(data, "radau")
    assert [p.name for p in exudyn.phases] == [p.name for p in radau.phases]
    assert len(exudyn.metrics["impacts"]) == len(radau.metrics["impacts"])
    for key, tolerance in (("shift_time", 5e-4), ("synchronization_time", 5e-4), ("peak_pin_force", 1e-3)):
        assert exudyn.metrics[key] == pytest.approx(radau.metrics[key], rel=tolerance), key
    for result in (exudyn, radau):
        assert result.metrics["energy_balance_error"] < 1e-4
    assert exudyn.history.stats.contact_step_size == pytest.approx(1e-5)


def test_motor_drive_with_the_detailed_synchronizer(case_data, run_case):
    """The cam drive is independent of the synchronizer fidelity: the seed-000 machine with the motor cam.

    Its cam angle comes after the five synchronizer coordinates; the shift completes, the energy
    balances and the cam slows down while the cone is pressed (measured 176 -> 148 rpm).
    """
    detailed = case_data("robotized_2to3_cycloidal_detailed")
    detailed["cam"] = case_data(MOTOR)["cam"]
    result = run_case(detailed)
    m = result.metrics
    assert [p.name for p in result.phases] == ["I", "II", "III"]
    assert result.coordinate_names[-1] == "theta_cam"
    assert m["energy_balance_error"] < 1e-3
    assert m["cam_speed_min_in_synchronization"] < 0.9 * m["cam_speed_at_ring_contact"]


def _beside_its_base(path, text):
    """``text`` written to ``path`` beside a copy of the case the motor case extends."""
    shutil.copy(CASES / "robotized_2to3_cycloidal.toml", path.parent)
    path.write_text(text)
    return path


def test_weak_motor_stalls_with_exit_1(tmp_path, capsys):
    """A motor whose stall torque (3 N m) is below the groove load torque (6.6 N m peak) stalls in II."""
    text = (CASES / f"{MOTOR}.toml").read_text()
    for old, new in (
        ("inertia_kgm2 = 0.021", "inertia_kgm2 = 0.002"),
        ("stall_torque_Nm = 30.0", "stall_torque_Nm = 3.0"),
    ):
        assert old in text
        text = text.replace(old, new)
    path = _beside_its_base(tmp_path / "weak_motor.toml", text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 1
    error = capsys.readouterr().err
    assert "phase II at t = 72.4" in error and "the cam stalled" in error and "stall torque of 3 N m" in error


BAD_MOTOR_INPUT = {
    "negative_inertia": (("inertia_kgm2 = 0.021", "inertia_kgm2 = -0.021"), "cam.motor.inertia_kgm2", "must be within"),
    "zero_no_load_speed": (
        ("no_load_speed_rpm = 180.0", "no_load_speed_rpm = 0.0"),
        "cam.motor.no_load_speed_rpm",
        "must be within",
    ),
    "negative_initial_speed": (
        ("initial_speed_rpm = 0.0 ", "initial_speed_rpm = -10.0 "),
        "cam.motor.initial_speed_rpm",
        "must be within",
    ),
    "motor_without_motor_drive": (('drive = "motor"', 'drive = "constant_speed"'), "cam", 'needs drive = "motor"'),
    "speed_given_with_motor": (
        ('drive = "motor"', 'drive = "motor"\nspeed_rpm = 140.0'),
        "cam",
        "speed_rpm is not used",
    ),
    "unknown_drive": (('drive = "motor"', 'drive = "hydraulic"'), "cam.drive", "'constant_speed' or 'motor'"),
    "missing_stall_torque": (
        ("stall_torque_Nm = 30.0", "# stall torque removed"),
        "cam.motor.stall_torque_Nm",
        "missing",
    ),
}


@pytest.mark.parametrize("label", sorted(BAD_MOTOR_INPUT))
def test_bad_motor_input_exits_2_with_file_field_reason(label, tmp_path, capsys):
    (old, new), field, reason = BAD_MOTOR_INPUT[label]
    text = (CASES / f"{MOTOR}.toml").read_text()
    assert old in text
    path = _beside_its_base(tmp_path / f"{label}.toml", text.replace(old, new, 1))
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error:")]
    assert len(errors) == 1, errors
    assert str(path) in errors[0] and f": {field}: " in errors[0] and reason in errors[0]


def test_constant_speed_case_needs_its_speed(tmp_path, capsys):
    text = (CASES / "robotized_2to3_cycloidal.toml").read_text()
    path = tmp_path / "no_speed.toml"
    path.write_text(text.replace("speed_rpm = 140.0", "# speed removed", 1))
    assert main(["run", str(path)]) == 2
    assert 'cam: speed_rpm is required with drive = "constant_speed"' in capsys.readouterr().err


def test_comparison_carries_the_cam_drive(motor_result, case_data):
    """``compare`` reports the drive and the cam deceleration; the exact groove kinematics of a motor case
    are taken at its no-load speed (the most the cam reaches)."""
    metrics = case_metrics(motor_result)
    assert metrics["cam_drive"] == "motor"
    for key in ("peak_cam_torque", "motor_work", "cam_speed_at_ring_contact", "cam_speed_drop_in_synchronization"):
        assert metrics[key] == motor_result.metrics[key]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = parse_case(case_data(MOTOR))
    no_load = case.cam.motor.no_load_speed_rpm * RPM
    lift, rise = case.cam.lift_mm * 1e-3, np.radians(case.cam.rise_angle_deg)
    # cycloidal: peak h'' = 2 pi H / beta^2 (docs/sources.md, section 2.2)
    assert groove_kinematics(gearshift_parts(case).law, case.cam_speed)["peak_groove_acceleration"] == pytest.approx(
        no_load**2 * 2.0 * np.pi * lift / rise**2, rel=1e-6
    )


def test_demo_leaves_motor_driven_cases_out():
    """The demo compares motion laws at one constant cam speed (seed 003); the motor case is not one of them."""
    stems = [path.stem for path in demo_case_files()]
    assert MOTOR not in stems and stems[:2] == ["robotized_2to3_cycloidal", "robotized_2to3_constant_speed"]
