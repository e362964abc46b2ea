"""Seed 001's self-energizing synchronizer: the boost law, the eight stages, the seed's trends, the numerics.

The runs are the shipped 11th -> 9th downshift with and without boost on the
fast path (Exudyn generalized-alpha at the case's 0.05 ms step, located
events). Tolerances are stated where they are used.
"""

import copy
import math
import re
from pathlib import Path

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases.loader import parse_case, read_case_data
from exu_synchro.comparison.metrics import case_metrics
from exu_synchro.models.self_energizing import build_self_energizing_model
from exu_synchro.models.self_energizing_laws import PHIG, XR, XS, SelfEnergizingLaws
from exu_synchro.report.comparison_figures import case_colours, time_history_overlays
from exu_synchro.report.self_energizing_figures import plot_boost_comparison, plot_self_energizing
from exu_synchro.solvers import SimulationError

CASES = Path(__file__).resolve().parents[3] / "cases"
BASE = read_case_data(CASES / "self_energizing_11to9.toml")
WITHOUT = read_case_data(CASES / "self_energizing_11to9_without_boost.toml")
STAGES = [
    "first_free_flight",
    "pre_synchronization",
    "boost_build_up",
    "synchronization",
    "disengaged",
    "second_free_flight",
    "double_bump",
    "engagement",
]


@pytest.fixture(scope="module")
def with_boost():
    return simulate(parse_case(copy.deepcopy(BASE)))


@pytest.fixture(scope="module")
def without_boost():
    return simulate(parse_case(copy.deepcopy(WITHOUT)))


def _table_case(force_N: float):
    data = copy.deepcopy(BASE)
    del data["actuator"]
    data["shift_force"] = {"time_ms": [0.0], "force_N": [force_N]}
    return parse_case(data)


# -- the boost law: quasi-static ramp / spring / cone equilibrium ----------------------------------------------


@pytest.mark.parametrize("force", [300.0, 450.0])
def test_dry_cone_load_is_the_hand_derived_boost_loop(force):
    """Synchronization, sleeve held: F_n = F_d + F_b, F_b = (tan(gamma)/r) |T|, T = mu R F_n / sin(alpha).

    Solved by hand: F_n = F_d / (1 - G) with G = tan(gamma)/r mu(slip) R / sin(alpha) (mu regularized as
    seed 003 eq. 21 at the slip). Below the cap the law must give it to round-off (1e-12; the brief asks 1e-6).
    """
    case = _table_case(force)
    laws = SelfEnergizingLaws(case)
    q, v = np.zeros(4), np.zeros(4)
    v[PHIG] = 50.0
    mu = 0.1 * (1.0 - math.exp(-50.0 / case.cone.regularization_speed))
    gain = math.tan(math.radians(24.0)) / 0.07 * mu * 0.085 / math.sin(math.radians(7.5))
    _, outer, inner, load, boost = laws.cone("sync", 0.1, q, v)
    assert load == pytest.approx(force / (1.0 - gain), rel=1e-12)
    assert boost == pytest.approx(gain * force / (1.0 - gain), rel=1e-12)
    assert boost < case.boost_limit
    assert outer == inner == pytest.approx(mu * 0.085 * load / math.sin(math.radians(7.5)), rel=1e-12)


def test_the_boost_saturates_at_the_claw_plates_stop():
    case = _table_case(800.0)  # 800 G/(1 - G) = 566 N would exceed the 518 N the spring gives at the stop
    laws = SelfEnergizingLaws(case)
    v = np.array([0.0, 0.0, 0.0, 50.0])
    _, _, _, load, boost = laws.cone("sync", 0.1, np.zeros(4), v)
    assert boost == pytest.approx(case.boost_limit, rel=1e-12)
    assert load == pytest.approx(800.0 + case.boost_limit, rel=1e-12)
    assert laws.claw_plate_travel(boost) == pytest.approx(case.claw_plate.largest_backward_travel, rel=1e-12)
    # without boost the same state loads the cone with the drive force alone
    data = copy.deepcopy(WITHOUT)
    del data["actuator"]
    data["shift_force"] = {"time_ms": [0.0], "force_N": [800.0]}
    plain = SelfEnergizingLaws(parse_case(data))
    assert plain.cone("sync", 0.1, np.zeros(4), v)[3:] == (800.0, 0.0)


def test_mixed_film_load_adds_the_viscous_torque_to_the_loop():
    """Mixed regime at the share s: F_n = (F_d + k (1 - s) |T_v|) / (1 - k s c |mu|), T_v Paffoni's at h_mix."""
    case = _table_case(300.0)
    laws = SelfEnergizingLaws(case)
    q, v = np.zeros(4), np.zeros(4)
    q[XR] = 2.0 * (case.clearances.initial - 0.4 * case.clearances.mixed)  # gap 0.4 h_mix: share 0.6
    v[PHIG] = 40.0
    share, k = 0.6, math.tan(math.radians(24.0)) / 0.07
    eta = laws.dynamic_viscosity(0.05)
    viscous = (1.0 - share) * 4.0 * math.pi * eta * 0.085**3 * (0.010 / case.clearances.mixed) * 40.0
    c = 0.1 * (1.0 - math.exp(-40.0 / case.cone.regularization_speed)) * 0.085 / math.sin(math.radians(7.5))
    _, torque, _, load, boost = laws.cone("boost", 0.05, q, v)
    assert load == pytest.approx((300.0 + k * viscous) / (1.0 - k * share * c), rel=1e-9)
    assert torque == pytest.approx(viscous + share * c * load, rel=1e-9)
    assert boost == pytest.approx(k * torque, rel=1e-9)


# -- the run: stages, forces, torques, balance --------------------------------------------------------------


def test_the_eight_stages_in_order_and_the_energy_balance(with_boost, without_boost):
    for result in (with_boost, without_boost):
        assert [p.name for p in result.phases] == STAGES
        assert all(p.duration > 0.0 for p in result.phases)
        # measured: 2e-8 (the powers are integrated with the step; the acceptance asks 1e-3)
        assert result.metrics["energy_balance_error"] < 1e-3
        assert result.metrics["shift_time"] == result.phases[-1].end
        # the chamber's gas balance over the samples (trapezoidal): measured 1e-6 of the enthalpy brought in
        gas = result.metrics["gas_energy"]
        assert abs(gas["error"]) < 1e-3 * gas["enthalpy_in"]


def test_blocking_teeth_carry_shift_plus_boost_in_synchronization(with_boost):
    """Seed 001: on the blocking teeth the axial force is about the shift force plus the boost forces (5 %)."""
    s = with_boost.series
    sync = s["phase"] == "synchronization"
    applied = s["shift_force"][sync] + s["boost_force"][sync]
    assert np.all(np.abs(s["blocking_force"][sync] - applied) <= 0.05 * applied)
    low, high = with_boost.metrics["blocking_to_applied_force"]
    assert 0.95 <= low <= high <= 1.05
    # the cone's load (the ring's multiplier) is the quasi-static load the torque law used (1e-6: Newton's tolerance)
    assert np.allclose(s["cone_normal_force"][sync], applied, rtol=1e-6)


def test_index_torque_below_cone_torque_until_the_ring_is_passed(with_boost):
    """Seed 001 Fig. 14: the index torque stays below the cone torque, the cone torque falling below it only at
    the end of synchronization (here: where the slip is within ten regularization speeds, the cone's mu falls)."""
    s = with_boost.series
    sync = s["phase"] == "synchronization"
    slipping = sync & (np.abs(s["gear_relative_speed"]) > 10.0 * with_boost.case.cone.regularization_speed)
    assert np.all(s["index_torque"][slipping] < s["outer_cone_torque"][slipping])
    last = np.flatnonzero(sync)[-1]
    assert s["outer_cone_torque"][last] < s["index_torque"][last]
    after = np.isin(s["phase"], ["second_free_flight", "double_bump", "engagement"])
    assert np.all(s["index_torque"][after] == 0.0) and np.all(s["outer_cone_torque"][after] == 0.0)


def test_the_boost_acts_only_while_the_cone_turns_the_claw_plate(with_boost, without_boost):
    s = with_boost.series
    assert np.all(s["boost_force"][s["phase"] == "first_free_flight"] == 0.0)
    after = np.isin(s["phase"], STAGES[4:])
    assert np.all(s["boost_force"][after] == 0.0)
    assert s["boost_force"].max() == pytest.approx(with_boost.case.boost_limit, rel=1e-12)  # saturated
    assert with_boost.metrics["peak_claw_plate_travel"] == pytest.approx(0.55e-3, rel=1e-9)
    assert np.all(without_boost.series["boost_force"] == 0.0)


def test_the_double_bump(with_boost):
    """Several sleeve-gear contacts; the sleeve moves backward between them; the gear speed crosses zero."""
    s, metrics = with_boost.series, with_boost.metrics
    bump = s["phase"] == "double_bump"
    assert metrics["tooth_contacts"] >= 2
    assert s["sleeve_speed"][bump].min() < 0.0
    assert metrics["peak_tooth_contact_force"] > 0.0
    speed = s["gear_relative_speed"]
    assert speed[0] > 0.0 and speed[s["phase"] == "engagement"].min() < 0.0


def test_the_pair_reproduces_the_seed_trend(with_boost, without_boost):
    """Seed 001: shift time about 0.6 s with and 0.8 s without; TSI and peak shift force larger without."""
    ratio = with_boost.metrics["shift_time"] / without_boost.metrics["shift_time"]
    assert ratio == pytest.approx(0.75, abs=0.1)
    for key in ("time_synchronization_integral", "peak_shift_force", "synchronization_duration"):
        assert without_boost.metrics[key] > with_boost.metrics[key], key


def test_negated_speeds_give_the_same_durations(with_boost):
    """Every speed negated (the gear's offset follows the slip direction): the same shift from the other side.

    The forward differences step away from zero, so the mirrored run follows the mirrored Newton iterates:
    the durations agree to far below the event location (1e-9 s).
    """
    data = copy.deepcopy(BASE)
    data["clutch_gear"]["initial_speed_rpm"] *= -1.0
    mirror = simulate(parse_case(data))
    assert [p.name for p in mirror.phases] == STAGES
    for original, mirrored in zip(with_boost.phases, mirror.phases):
        assert mirrored.duration == pytest.approx(original.duration, abs=1e-9)
    assert np.allclose(mirror.series["gear_relative_speed"], -with_boost.series["gear_relative_speed"], atol=1e-6)


def test_the_model_declares_its_state_coordinate_and_stage_map():
    model = build_self_energizing_model(parse_case(copy.deepcopy(BASE)))
    assert model.coordinate_names[-1] == "pressure_state" and model.state_coordinates == (4,)
    assert {model.report_phase(name) for name in model.phases} == set(STAGES)
    assert model.initial_velocities[XS] == 0.0 and model.initial_velocities[PHIG] > 0.0


# -- numerics: second integrator, step halving, the force-table drive, a failed run --------------------------


def test_radau5_gives_the_same_stage_durations(with_boost):
    """RADAU5 on the reduced phases against the fast path: every stage within 0.5 % (measured: 0.11 %)."""
    radau = simulate(parse_case(copy.deepcopy(BASE)), "radau")
    for fast, reference in zip(with_boost.phases, radau.phases):
        assert fast.name == reference.name
        assert fast.duration == pytest.approx(reference.duration, rel=5e-3), fast.name
    assert radau.metrics["energy_balance_error"] < 1e-3


@pytest.mark.slow  # twice the steps of a run: about 10 s alone, 20 s on a loaded machine
def test_halving_the_step_changes_the_stage_durations_by_less_than_a_tenth_of_a_millisecond(with_boost):
    data = copy.deepcopy(BASE)
    data["simulation"]["step_size_ms"] /= 2.0
    halved = simulate(parse_case(data))
    for coarse, fine in zip(with_boost.phases, halved.phases):
        assert coarse.duration == pytest.approx(fine.duration, abs=1e-4), coarse.name


@pytest.mark.slow
def test_a_force_table_drive_runs_and_balances():
    data = copy.deepcopy(BASE)
    del data["actuator"]
    data["shift_force"] = {"time_ms": [0.0, 400.0], "force_N": [0.0, 800.0]}
    result = simulate(parse_case(data))
    assert [p.name for p in result.phases] == STAGES
    assert "shift_force" in result.metrics["supplied_work"]
    assert result.metrics["energy_balance_error"] < 1e-3


# -- outputs: summary keys, comparison metrics, figures ------------------------------------------------------


def _documented_keys(page: str) -> set:
    text = (CASES.parent / "docs" / page).read_text()
    return set(re.findall(r"^\| `([a-z_0-9]+)`", text, re.MULTILINE))


def test_every_summary_key_is_documented(with_boost):
    documented = _documented_keys("summary.md") | _documented_keys("self_energizing.md")
    summary = with_boost.summary()
    assert set(summary) - documented == set()
    assert set(summary["phase_durations_ms"]) == set(STAGES)


def test_the_pair_gives_comparison_metrics_and_figures(with_boost, without_boost, tmp_path):
    for result in (with_boost, without_boost):
        metrics = case_metrics(result)
        assert metrics["kind"] == "self_energizing" and metrics["shift_time"] == result.metrics["shift_time"]
        assert metrics["time_synchronization_integral"] == result.metrics["time_synchronization_integral"]
    labels = {result.name: result.name for result in (with_boost, without_boost)}
    colours = case_colours(list(labels))
    time_history_overlays([with_boost, without_boost], labels, colours, path=tmp_path / "overlays.png")
    plot_self_energizing(with_boost, tmp_path / "run.png")
    plot_boost_comparison(with_boost, without_boost, tmp_path / "pair.png")
    assert all((tmp_path / name).stat().st_size > 10_000 for name in ("overlays.png", "run.png", "pair.png"))


def test_a_run_cut_short_fails_with_its_partial_stages():
    data = copy.deepcopy(BASE)
    data["simulation"]["end_time_ms"] = 100.0
    with pytest.raises(SimulationError) as failed:
        simulate(parse_case(data))
    partial = failed.value.result
    assert partial.status == "failed" and partial.failure["time"] == pytest.approx(0.1, abs=1e-4)  # a step
    assert [p.name for p in partial.phases] == STAGES[:3]
