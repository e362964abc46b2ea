"""The robotized shift with the detailed (seed-000) synchronizer pressed by the fork."""

import math
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case
from exu_synchro.cli import main
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts
from exu_synchro.physics.dog_teeth import rebound

CASES = Path(__file__).resolve().parents[3] / "cases"
DETAILED = "robotized_2to3_cycloidal_detailed"
SIMPLE = "robotized_2to3_cycloidal"


@pytest.fixture(scope="module")
def detailed(case_data, run_case):
    return run_case(case_data(DETAILED))


def test_phase_sequence_runs_through_the_seed000_machine_into_the_meshing(detailed):
    """1a ... 2 (synchronizing), the blocker transition 3a, then the dog teeth (III)."""
    engine = [record.name for record in detailed.history.phases]
    assert engine[:8] == ["1a", "1b", "1c", "1d", "1e", "1f", "2", "2s"]
    assert engine[8] == "3a"
    assert engine[-1].startswith("III")
    assert [p.name for p in detailed.phases] == ["I", "II", "III"]
    assert detailed.metrics["synchronizer_fidelity"] == "detailed"
    assert detailed.metrics["energy_balance_error"] < 1e-3


def test_handover_from_the_blocker_to_the_dog_teeth(detailed, case_data):
    """III starts when the sleeve has travelled clearance C since the blocker gave way.

    From then on the ring is pushed with the sleeve (x_s - x_r = c_0) and turns with the gear.
    """
    case = case_data(DETAILED)
    sync = case["synchronizer"]
    history = detailed.history
    records = {record.name: record for record in history.phases}
    t, q, v = history.time, history.positions, history.velocities
    xs, xr, phir, phig = (detailed.coordinate_names.index(name) for name in ("x_s", "x_r", "phi_r", "phi_g"))
    start_3a = records["3a"].start
    start_iii = next(record.start for record in history.phases if record.name == "III")
    at_3a = int(np.flatnonzero(t >= start_3a)[0])
    at_iii = int(np.flatnonzero(t >= start_iii)[0])
    travel = q[at_iii, xs] - q[at_3a, xs]
    # located to 1e-7 s at a sleeve speed below 1 m/s: 0.1 um
    assert travel == pytest.approx(sync["blocker"]["clearance_to_engaging_teeth_mm"] * 1e-3, abs=1e-7)
    meshing = np.array([name.startswith("III") for name in history.phase_names().astype(str)])
    assert np.allclose(q[meshing, xs] - q[meshing, xr], sync["clearances"]["initial_mm"] * 1e-3, atol=1e-9)
    assert np.allclose(v[meshing, phir], v[meshing, phig], atol=1e-6)


def test_blocker_chamfer_turns_the_ring_back_on_an_upshift(detailed, case_data):
    """On the 2->3 upshift the gear runs faster than the sleeve (d = -1): in 3a the chamfer turns the
    ring back towards its index stop, ``d (phi_r - phi_g)`` falls from ``theta_ag`` by
    ``tan(beta)/R_ch`` per metre of ring travel, and the gear is driven past the synchronous speed
    the other way (seed 000's 3a mirrored: there the gear ends faster than the sleeve)."""
    blocker = case_data(DETAILED)["synchronizer"]["blocker"]
    ratio = math.tan(math.radians(blocker["chamfer_angle_deg"])) / blocker["chamfer_mean_radius_m"]
    history = detailed.history
    record = next(record for record in history.phases if record.name == "3a")
    inside = (history.time >= record.start) & (history.time <= record.end)
    q, v = history.positions[inside], history.velocities[inside]
    xr, phis, phir, phig = (detailed.coordinate_names.index(name) for name in ("x_r", "phi_s", "phi_r", "phi_g"))
    direction = -1.0
    assert v[0, phig] > v[0, phis] - 1e-3  # synchronized from above: an upshift
    index = direction * (q[:, phir] - q[:, phig])
    np.testing.assert_allclose(index - index[0], -ratio * (q[:, xr] - q[0, xr]), atol=1e-9)
    assert index[-1] < index[0]
    assert v[-1, phig] < v[-1, phis]


def test_strike_obeys_the_rebound_law_with_the_ring(detailed, case_data):
    """Eqs. 22-23 with the masses that move while meshing: sleeve + fork + ring, gear + ring.

    The gear meets the teeth 13.6 rad/s slower than the sleeve (the blocker chamfer drove it past
    the synchronous speed) at a small normal approach speed: the energy law asks for more
    dissipation than a normal impulse can give, so the strike is the plastic limit and the teeth
    slide along the flank (normal speed zero afterwards), the impulse along the flank normal.
    """
    case = case_data(DETAILED)
    history = detailed.history
    names = detailed.coordinate_names
    xs, phis, phig = (names.index(name) for name in ("x_s", "phi_s", "phi_g"))
    first = detailed.metrics["impacts"][0]
    strike = next(impulse for impulse in history.impulses if impulse["time"] == first["time"])
    index = int(np.flatnonzero(np.isclose(history.time, strike["time"], rtol=0, atol=1e-12))[0])
    before = history.velocities[index]
    after = before + np.array(strike["velocity_jump"])
    mass = case["fork"]["mass_kg"] + case["synchronizer"]["ring"]["mass_kg"]
    inertia = detailed.metrics["reflected_inertia"] + case["synchronizer"]["ring"]["inertia_kgm2"]
    beta = math.radians(case["dog_teeth"]["tip_angle_deg"] / 2.0)
    radius = case["dog_teeth"]["impact_radius_mm"] * 1e-3
    push = 1.0 if first["flank"] == "left" else -1.0  # gear speed positive in the push direction
    law = rebound(
        mass,
        inertia,
        radius,
        beta,
        case["dog_teeth"]["restitution"],
        before[xs],
        push * (before[phig] - before[phis]),
    )
    assert law.plastic_limit
    assert first["relative_speed"] == pytest.approx(law.approach_speed_m_s, rel=1e-9)
    normal_speed_after = after[xs] * math.sin(beta) - radius * push * (after[phig] - after[phis]) * math.cos(beta)
    assert normal_speed_after == pytest.approx(0.0, abs=1e-9 * law.approach_speed_m_s)
    jump = after - before
    # the slide's jump is the projection onto the flank constraint (a linear solve): 1e-8
    assert abs(mass * jump[xs] / math.tan(beta)) == pytest.approx(
        abs(inertia * (jump[phig] - jump[phis]) / radius), rel=1e-8
    )
    # the sleeve keeps turning with the output shaft (to the projection's round-off)
    assert jump[phis] == pytest.approx(0.0, abs=1e-10 * abs(before[phis]))


def test_without_oil_and_splash_it_reduces_to_the_simple_lock_up(case_data, run_case):
    """Film, splash and sliding off, no detent, massless ring: phases I and II as the simple model.

    The cone then closes at c_0 + x_ax = the simple free travel and synchronizes with the same
    torque mu R F_fork / sin(alpha); what is left is the ring inertia and the regularized
    friction's handling at the 1f/2 boundary: 1 % on the synchronization time.
    """
    case = case_data(DETAILED)
    sync = case["synchronizer"]
    for part in ("sleeve", "ring", "gear"):
        sync[part]["splash_coefficient_Nms"] = 0.0
    for part in ("sleeve", "ring"):
        sync[part]["sliding_friction_N"] = 0.0
    sync["detent"]["spring_force_N"] = 1e-3
    shipped = parse_case(case)
    # a film-less oil and a massless ring are outside the schema's ranges: forced past validation for the limit
    limit = shipped.synchronizer.model_copy(
        update={
            "oil": shipped.synchronizer.oil.model_copy(update={"density_kg_m3": 1e-9}),  # film forces ~ viscosity
            "ring": shipped.synchronizer.ring.model_copy(update={"mass_kg": 1e-6, "inertia_kgm2": 1e-9}),
        }
    )
    reduced = simulate(shipped.model_copy(update={"synchronizer": limit}))
    simple = run_case(case_data(SIMPLE))
    assert reduced.phase_durations()["I"] == pytest.approx(simple.phase_durations()["I"], rel=1e-3)
    assert reduced.metrics["synchronization_time"] == pytest.approx(simple.metrics["synchronization_time"], rel=1e-2)


def test_detailed_model_has_the_synchronizer_coordinates(case_data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = parse_case(case_data(DETAILED))
    model = build_gearshift_model(case)
    assert list(model.coordinate_names[-5:]) == ["x_s", "phi_s", "x_r", "phi_r", "phi_g"]
    parts = gearshift_parts(case)
    sync = parts.synchronizer
    assert model.initial_velocities[sync.phis] == pytest.approx(parts.sleeve_speed)
    assert model.initial_velocities[sync.phis] - model.initial_velocities[sync.phig] == pytest.approx(
        parts.speed_difference
    )


def _write(tmp_path, text, name="bad.toml"):
    """``text`` as a case file beside a copy of the case it extends."""
    shutil.copy(CASES / "robotized_2to3_cycloidal.toml", tmp_path)
    path = tmp_path / name
    path.write_text(text)
    return path


def test_gap_to_teeth_is_refused_with_the_detailed_synchronizer(tmp_path, capsys):
    text = (CASES / f"{DETAILED}.toml").read_text() + "\n[dog_teeth]\ngap_to_teeth_mm = 1.0\n"
    path = _write(tmp_path, text)
    assert main(["run", str(path)]) == 2
    error = capsys.readouterr().err
    assert str(path) in error and "gap_to_teeth_mm" in error and "clearance_to_engaging_teeth_mm" in error


def test_a_blocker_that_cannot_block_is_refused(tmp_path, capsys):
    text = (
        (CASES / f"{DETAILED}.toml")
        .read_text()
        .replace("chamfer_mean_radius_m = 0.04 ", "chamfer_mean_radius_m = 0.09 ")
    )
    path = _write(tmp_path, text)
    assert main(["run", str(path)]) == 2
    error = capsys.readouterr().err
    assert "synchronizer" in error and "blocker" in error and "before synchronization" in error


def test_a_wedging_cone_is_refused(tmp_path, capsys):
    text = (
        (CASES / f"{DETAILED}.toml")
        .read_text()
        .replace("[synchronizer.cone]\n", "[synchronizer.cone]\nfriction_coefficient = 0.15\n")
    )
    path = _write(tmp_path, text)
    assert main(["run", str(path)]) == 2
    assert "wedges" in capsys.readouterr().err


def test_synchronization_that_cannot_finish_names_the_seed000_phase(tmp_path, capsys):
    text = (
        (CASES / f"{DETAILED}.toml")
        .read_text()
        .replace("[synchronizer.cone]\n", "[synchronizer.cone]\nfriction_coefficient = 0.02\n")
        .replace("chamfer_mean_radius_m = 0.04 ", "chamfer_mean_radius_m = 0.01 ")
    )
    path = _write(tmp_path, text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 1
    error = capsys.readouterr().err
    assert "phase 2 at t = 119.048 ms" in error and "seed-000 phase 2" in error


def test_a_gear_turning_against_the_sleeve_pushes_it_back_out_of_the_gap(case_data, run_case):
    """Unsynchronized 3->2 hand-over: the gear rams the sliding sleeve back over the tip plane.

    Above the tip plane the flank ends, so sliding gives way to free flight and the next
    flank is struck (ratcheting) before the teeth mesh; without that end condition the sleeve
    stayed glued to a flank that is no longer there and never meshed within the rise.
    """
    case = case_data(DETAILED)
    case["gearbox"].update(from_gear=3, to_gear=2, vehicle_speed_kmh=30.0)
    result = run_case(case)
    events = [record.end_event for record in result.history.phases]
    assert "sleeve tip pushed back over the tip plane" in events
    assert events[-1] == "meshed"
    assert result.metrics["energy_balance_error"] < 1e-3
