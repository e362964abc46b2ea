"""The Harpoon-Shift of seed 002: stages, both integrators, energy, the energy criterion, the seed's tables.

The seed's numbers ([Harpoon-Shift], docs/sources.md): Table 1 (engagement duration against motor 1's inertia),
Table 2 (against the speed difference), the 123.8 Hz torque vibration of stages 4-5 and 21.7 Hz locked up
(s.4.2.3), the rig's minimum engagement speeds (s.5.4). What was calibrated and what is predicted:
docs/harpoon_shift.md.
"""

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from exu_synchro.cases import CaseError, load_case
from exu_synchro.cli import main
from exu_synchro.models import build_model
from exu_synchro.physics.torque_spring import minimum_engagement_speed, torsional_rate
from exu_synchro.results.harpoon_shift import energy_criterion, oscillation
from exu_synchro.simulation import simulate

CASES = Path(__file__).resolve().parents[3] / "cases"
FIG13 = CASES / "harpoon_shift_fig13.toml"
RIG = CASES / "harpoon_shift_rig.toml"
INERTIA = CASES / "harpoon_shift_inertia.toml"
SPEED_DIFFERENCE = CASES / "harpoon_shift_speed_difference.toml"
#: a short post-lock-up window keeps the runs quick where the vibration after lock-up is not the point
SHORT = {"engagement.after_lockup_ms": 10.0}


@pytest.fixture(scope="module")
def fig13_runs():
    case = load_case(FIG13, SHORT)
    return simulate(case, "exudyn"), simulate(case, "radau")


def test_the_fig13_engagement_runs_through_the_seven_stages_and_its_energy_closes(fig13_runs):
    result, _ = fig13_runs
    metrics = result.metrics
    assert metrics["engaged"] and metrics["end_stage"] == "7"
    # the recorded seed's alignment puts the prong on a block face: stage 1 includes the blocked wait
    assert [p.name for p in result.phases] == ["1", "2", "3", "4", "5", "6", "7"]
    assert metrics["alignment_seed"] == 2
    assert metrics["energy_balance_error"] < 1e-3
    works = metrics["supplied_work"]
    # the contact losses are booked, each a loss; the elastic works of the contacts nearly cancel over a collision
    for loss in ("ring_contact_damping", "groove_contact_damping", "chamfer_friction", "face_friction"):
        assert works[loss] < 0.0, loss
    assert metrics["impulsive_loss"] > 0.0  # the plastic switches onto the stops and chamfers
    assert metrics["friction_work"] > 0.0
    # the dog gear ends at the sleeve's speed
    speeds = result.series
    assert speeds["speed_dog_gear"][-1] == pytest.approx(speeds["speed_sleeve"][-1], abs=1e-6)  # Newton tolerance
    # a seed-002 cylinder: 6 bar gauge on a 10 mm bore is the rig's 47 N
    assert metrics["peak_shift_force"] == pytest.approx(47.1, abs=0.3)


def test_radau5_and_the_fast_path_agree_on_the_stage_durations(fig13_runs):
    fast, reference = fig13_runs
    assert [p.name for p in fast.phases] == [p.name for p in reference.phases]
    for a, b in zip(fast.phases, reference.phases):
        if b.duration > 1e-3:
            # brief: 0.5 %; measured: within 1 us (1e-4 of the shortest stage)
            assert a.duration == pytest.approx(b.duration, rel=5e-3), a.name
    assert fast.metrics["engagement_duration"] == pytest.approx(reference.metrics["engagement_duration"], rel=1e-4)


def test_halving_the_step_does_not_move_the_stages():
    case = load_case(FIG13, SHORT)
    coarse = simulate(case, "exudyn")
    fine = simulate(case.updated({"simulation.step_size_ms": case.simulation.step_size_ms / 2}), "exudyn")
    # measured: 1 us apart
    assert coarse.metrics["engagement_duration"] == pytest.approx(fine.metrics["engagement_duration"], abs=2e-5)


def test_the_random_alignment_follows_its_recorded_seed():
    first, again = (build_model(load_case(FIG13)).value("alignment") for _ in range(2))
    other = build_model(load_case(FIG13, {"initial.alignment_seed": 3})).value("alignment")
    assert first == again != other
    case = load_case(FIG13)
    assert 0.0 <= first < case.geometry.approach_angle


def test_the_locked_up_mode_is_the_seeds_21_7_hz_and_the_open_mode_is_compared_with_its_123_8_hz():
    """k1 = k2 were calibrated to the locked-up 21.7 Hz; the stage 4-5 frequency is then a prediction."""
    case = load_case(SPEED_DIFFERENCE)
    drivetrain, springs = case.drivetrain, case.torque_springs
    inertias = np.diag(
        [
            drivetrain.equivalent_inertia,
            drivetrain.sleeve_inertia + drivetrain.dog_gear_inertia,  # sleeve locked to the dog gear
            drivetrain.guide_ring_inertia,
            drivetrain.motor_1_total_inertia,
        ]
    )
    stiffness = np.zeros((4, 4))
    for (a, b), k in (
        ((0, 1), drivetrain.coupling_2_stiffness_Nm_rad),
        ((1, 3), drivetrain.coupling_1_stiffness_Nm_rad),
        ((1, 2), springs.torsional_rate),
    ):
        stiffness[np.ix_((a, b), (a, b))] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    frequencies = np.sqrt(np.abs(scipy.linalg.eigh(stiffness, inertias, eigvals_only=True))) / (2 * math.pi)
    assert sorted(frequencies)[2] == pytest.approx(21.7, abs=0.05)
    # the seed's 50 rpm run (s.4.2.3): the coupling torque's vibration in stages 4-5, the sleeve with the
    # guide ring it pushes swinging on coupling 2 against the far larger gearbox side
    result = simulate(load_case(SPEED_DIFFERENCE, {**SHORT, "initial.sleeve_speed_rpm": 1050.0}), "exudyn")
    open_frequency = result.metrics["vibration_stage_4_5"]["frequency_Hz"]
    estimate = math.sqrt(
        drivetrain.coupling_2_stiffness_Nm_rad / (drivetrain.sleeve_inertia + drivetrain.guide_ring_inertia)
    ) / (2 * math.pi)
    # measured 161 Hz against the 152 Hz estimate (the compliant IMPACT contact and the chamfer couple more)
    assert open_frequency == pytest.approx(estimate, rel=0.1)
    # and against the seed's 123.8 Hz: 30 % above it (docs/harpoon_shift.md); the comparison is recorded
    assert open_frequency / 123.8 == pytest.approx(1.3, abs=0.05)


def test_a_spring_too_stiff_for_the_speed_difference_does_not_engage():
    case = load_case(RIG, {"torque_springs.linear_rate_N_m": 40000.0})
    result = simulate(case, "exudyn")
    assert not result.metrics["engaged"]
    assert result.metrics["end_stage"] in ("4", "5")
    assert result.metrics["engagement_duration"] is None
    assert result.metrics["energy_balance_error"] < 1e-3


def test_a_prong_whose_slip_the_face_friction_takes_sticks_on_the_dog_gear():
    """A 3 rpm slip without drag: the face friction brings the light dog gear to the sleeve's speed in stage 3."""
    drag_free = {f"drivetrain.{name}_damping_Nms": 0.0 for name in ("gearbox", "dog_gear", "motor_1")}
    case = load_case(INERTIA, {**drag_free, "initial.sleeve_speed_rpm": 1003.0, "initial.alignment_deg": 30.0})
    result = simulate(case, "exudyn")
    assert not result.metrics["engaged"]
    assert result.metrics["end_stage"] == "3"
    assert "stuck" in result.metrics["end_event"]


def test_the_energy_criterion_brackets_the_simulated_threshold():
    """Seed eqs. 1-3 with the face friction: below 0.9 of its speed no engagement, above 1.1 of it engagement."""
    case = load_case(RIG)
    criterion = energy_criterion(case)
    inertia, friction = criterion["inertia_kgm2"], criterion["face_friction_torque_Nm"]
    rate, angle = torsional_rate(2, 1024.0, 0.02), math.radians(14.0)
    assert criterion["minimum_speed_difference_rpm"] == pytest.approx(
        minimum_engagement_speed(rate, angle, inertia) * 30.0 / math.pi, rel=1e-12
    )
    # J dw^2 / 2 = K theta^2 / 2 + T_f theta, by hand
    by_hand = math.sqrt((rate * angle**2 + 2.0 * friction * angle) / inertia) * 30.0 / math.pi
    threshold = criterion["minimum_speed_difference_with_friction_rpm"]
    assert threshold == pytest.approx(by_hand, rel=1e-12)
    # measured by bisection: 39.0 rpm against 39.8 rpm (the slow test below)
    below = simulate(case.updated({"initial.sleeve_speed_rpm": 0.9 * threshold}), "exudyn")
    above = simulate(case.updated({"initial.sleeve_speed_rpm": 1.1 * threshold}), "exudyn")
    assert not below.metrics["engaged"]
    assert above.metrics["engaged"]


@pytest.mark.parametrize("rate", [1024.0, 2500.0, 4000.0, 8000.0])
def test_without_the_face_friction_the_rig_engages_where_the_ideal_energy_criterion_says(rate):
    """Seed eqs. 1-3 are the lossless balance: with the prong's face friction off, the threshold is theirs.

    Measured by bisection (8 steps): 30.2 / 46.7 / 58.7 / 88.5 rpm against the criterion's
    30.5 / 47.6 / 60.2 / 85.2 rpm (-0.8 / -2.0 / -2.5 / +3.9 %: the remaining losses are the
    coupling and contact damping, the guide ring's own inertia is not in the criterion). 7 %
    either side brackets that spread.
    """
    case = load_case(RIG, {"torque_springs.linear_rate_N_m": rate, "geometry.face_friction": 0.0})
    criterion = energy_criterion(case)
    ideal = criterion["minimum_speed_difference_rpm"]
    assert criterion["minimum_speed_difference_with_friction_rpm"] == pytest.approx(ideal, rel=1e-12)
    below = simulate(case.updated({"initial.sleeve_speed_rpm": 0.93 * ideal}), "exudyn")
    above = simulate(case.updated({"initial.sleeve_speed_rpm": 1.07 * ideal}), "exudyn")
    assert not below.metrics["engaged"]
    assert above.metrics["engaged"]


def test_oscillation_reads_a_sine():
    t = np.linspace(0.0, 0.1, 5001)
    measured = oscillation(t, 2.0 + 3.0 * t + 0.5 * np.sin(2 * math.pi * 123.8 * t))
    assert measured["frequency_Hz"] == pytest.approx(123.8, rel=1e-3)
    assert oscillation(t[:10], t[:10])["frequency_Hz"] is None


@pytest.mark.parametrize(
    "change, field",
    [
        ({"initial.sleeve_speed_rpm": -10.0}, "initial.sleeve_speed_rpm"),
        ({"geometry.hole_deg": 30.0}, "geometry.hole_deg"),
        ({"geometry.groove_bottom_mm": 9.0}, "geometry.dog_gear_face_mm"),
        ({"actuator.stroke_mm": 10.0}, "actuator.stroke_mm"),
        ({"sleeve_ring_contact.exponent": 5.0}, "sleeve_ring_contact.exponent"),
        ({"initial.alignment": "fixed", "initial.alignment_deg": 45.0}, "initial.alignment_deg"),
    ],
)
def test_bad_input_names_the_field(change, field):
    with pytest.raises(CaseError) as error:
        load_case(FIG13, change)
    assert field in str(error.value)


def test_bad_input_exits_2_from_the_command_line(capsys):
    assert main(["run", str(FIG13), "--set", "geometry.hole_deg=30.0"]) == 2
    assert "geometry.hole_deg" in capsys.readouterr().err


#: seed 002 Table 1 (motor-1 inertia factor -> ms) and Table 2 (speed difference rpm -> ms)
TABLE_1 = {2.5: 288.26, 5.0: 327.89, 10.0: 389.62}
TABLE_2 = {10.0: 778.67, 30.0: 436.08, 50.0: 304.88}


@pytest.mark.slow
def test_seed_tables_1_and_2_within_15_percent_and_their_trends():
    inertia = [
        simulate(load_case(INERTIA, {**SHORT, "drivetrain.motor_1_inertia_factor": f}), "exudyn") for f in TABLE_1
    ]
    speed = [
        simulate(load_case(SPEED_DIFFERENCE, {**SHORT, "initial.sleeve_speed_rpm": 1000.0 + d}), "exudyn")
        for d in TABLE_2
    ]
    for results, table in ((inertia, TABLE_1), (speed, TABLE_2)):
        durations = [r.metrics["engagement_duration"] * 1e3 for r in results]
        for duration, seed in zip(durations, table.values()):
            assert duration == pytest.approx(seed, rel=0.15)
        # longer with inertia, shorter with the speed difference: the trends exactly
        assert np.all(np.diff(durations) * np.sign(np.diff(list(table.values()))) > 0.0)


@pytest.mark.slow
def test_the_minimum_engagement_speed_grows_with_the_spring_and_meets_the_energy_criterion():
    """Bisection of the rig's threshold for the four springs of seed Table 3, rising with k_s1.

    Measured (docs/harpoon_shift.md): within 3 % of the criterion with the face friction for all four;
    within 20 % of the bare eqs. 1-3 for the three stiffer springs, 28 % above it for the 1 mm wire,
    whose threshold the face friction dominates.
    """
    thresholds = []
    for rate in (1024.0, 2500.0, 4000.0, 8000.0):
        case = load_case(RIG, {"torque_springs.linear_rate_N_m": rate})
        criterion = energy_criterion(case)
        low, high = 0.5 * criterion["minimum_speed_difference_rpm"], 2.0 * criterion["minimum_speed_difference_rpm"]
        for _ in range(7):
            middle = 0.5 * (low + high)
            engaged = simulate(case.updated({"initial.sleeve_speed_rpm": middle}), "exudyn").metrics["engaged"]
            low, high = (low, middle) if engaged else (middle, high)
        thresholds.append(high)
        assert high == pytest.approx(criterion["minimum_speed_difference_with_friction_rpm"], rel=0.05)
        if rate > 1024.0:
            assert high == pytest.approx(criterion["minimum_speed_difference_rpm"], rel=0.2)
    assert np.all(np.diff(thresholds) > 0.0)
