"""The robotized gear shift (seed 003): two integrators, energy, mesh, rebound law, failures, trends."""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case, read_case_data
from exu_synchro.cli import main
from exu_synchro.simulation import exudyn_settings
from exu_synchro.solvers import SolverSettings

CASES = Path(__file__).resolve().parents[3] / "cases"
ROBOTIZED = sorted(path.stem for path in CASES.glob("robotized_*.toml"))
PAIR = ["robotized_2to3_cycloidal", "robotized_2to3_constant_speed"]


def data(name):
    return read_case_data(CASES / f"{name}.toml")


def run(case_data, integrator="exudyn", **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = parse_case(case_data)
    return simulate(case, integrator, **options)


@pytest.fixture(scope="module")
def exudyn_results():
    return {name: run(data(name)) for name in ROBOTIZED}


def test_results_carry_the_exact_groove_kinematics(exudyn_results):
    """The model declares its law's kinematics: C2 cycloidal without a velocity step, constant speed with one."""
    cycloidal = exudyn_results["robotized_2to3_cycloidal"].metrics
    constant = exudyn_results["robotized_2to3_constant_speed"].metrics
    omega, lift, rise = 140.0 * 2.0 * math.pi / 60.0, 9e-3, math.radians(100.0)
    assert (cycloidal["law_continuity"], cycloidal["groove_velocity_step"]) == (2, 0.0)
    assert constant["law_continuity"] == 0
    assert constant["groove_velocity_step"] == pytest.approx(omega * lift / rise, rel=1e-12)  # H/beta at the cam speed


@pytest.mark.parametrize("name", ROBOTIZED)
def test_energy_balance_of_every_shipped_shift(exudyn_results, name):
    """Kinetic + elastic energy change = flank work + cone friction + damping + impulses, to 1e-3."""
    assert exudyn_results[name].metrics["energy_balance_error"] < 1e-3


@pytest.mark.parametrize("name", ROBOTIZED)
def test_radau_reference_agrees(exudyn_results, name):
    """RADAU5 (rtol 1e-5) vs generalized-alpha (0.05 ms): times 0.5 %, peak pin force 2 %, same sequence."""
    fast = exudyn_results[name]
    reference = run(data(name), "radau")
    assert [p.name for p in fast.phases] == [p.name for p in reference.phases]
    assert len(fast.metrics["impacts"]) == len(reference.metrics["impacts"])
    for key in ("shift_time", "synchronization_time"):
        assert fast.metrics[key] == pytest.approx(reference.metrics[key], rel=5e-3), key
    assert fast.metrics["peak_pin_force"] == pytest.approx(reference.metrics["peak_pin_force"], rel=2e-2)
    assert reference.metrics["energy_balance_error"] < 1e-3
    if fast.metrics["cam_drive"] == "motor":  # the cam deceleration under load
        assert fast.metrics["cam_speed_min_in_synchronization"] == pytest.approx(
            reference.metrics["cam_speed_min_in_synchronization"], rel=5e-3
        )


@pytest.mark.parametrize(
    "name", ["robotized_2to3_cycloidal", "robotized_2to3_harmonic", "robotized_2to3_cycloidal_motor"]
)
def test_the_compiled_hertz_line_flanks_meet_radau(name):
    """The Hertz line law on Exudyn's compiled connectors against RADAU5 (numpy, the same closed form).

    Closer than the gate above: times and peak pin force within 1e-4 (measured 2026-12-24 on 2->3 cycloidal:
    4.3e-5 on the synchronization time, 1.9e-5 on the peak pin force; the former Python flank law on Exudyn:
    5.5e-5 and 2.0e-5; with the motor-driven cam, whose groove the connectors tie to the cam angle: 6e-5 and
    3.1e-5), the same phases and strikes, both balances closed. The harmonic groove's strikes need
    the tighter Newton tolerance of ``exudyn_settings`` (at the other gearshifts' 1e-6: peak pin force 1251 N
    against 1057 N). A comparison at 1e-4 takes the reference at the velocity atol 1e-4 m/s: at its default
    1e-2 m/s it is itself 4.9e-5 off a tight run (rtol 1e-5) on the motor shift's time, where the fast path is
    5.6e-5 off (measured 2026-12-24; at 1e-4 m/s the reference is within 3e-6 of the tight run).
    """
    case = data(name)
    case["pin"]["foundation"] = "hertz_line"
    fast, reference = run(case), run(case, "radau", velocity_atol=1e-4)
    assert fast.history.stats.force_calls == 0  # no Python force in any phase
    assert [p.name for p in fast.phases] == [p.name for p in reference.phases]
    assert len(fast.metrics["impacts"]) == len(reference.metrics["impacts"])
    for key in ("shift_time", "synchronization_time", "peak_pin_force"):
        assert fast.metrics[key] == pytest.approx(reference.metrics[key], rel=1e-4), key
    assert max(fast.metrics["energy_balance_error"], reference.metrics["energy_balance_error"]) < 1e-3


def test_strike_obeys_the_rebound_law(exudyn_results):
    """First dog-teeth strike against seed eqs. 22-23, from the model's own histories.

    Eq. 23: the kinetic energy of sleeve + gear after the strike is sqrt(e) times that
    before; eq. 22: the axial and the angular momentum changes are tied by the flank
    angle, m1 dv / tan(beta) = J dOmega / R_im in magnitude.
    """
    result = exudyn_results["robotized_2to3_cycloidal"]
    case = data("robotized_2to3_cycloidal")
    history = result.history
    strike = next(impulse for impulse in history.impulses if impulse["phase"] == "III")
    index = int(np.flatnonzero(np.isclose(history.time, strike["time"], rtol=0, atol=1e-12))[0])
    before = history.velocities[index]
    jump = np.array(strike["velocity_jump"])
    after = before + jump
    mass = case["fork"]["mass_kg"]
    inertia = result.metrics["reflected_inertia"]
    xs, psi = len(before) - 2, len(before) - 1

    def energy(v):
        return 0.5 * mass * v[xs] ** 2 + 0.5 * inertia * v[psi] ** 2

    assert energy(after) / energy(before) == pytest.approx(math.sqrt(case["dog_teeth"]["restitution"]), rel=1e-9)
    beta = math.radians(case["dog_teeth"]["tip_angle_deg"] / 2.0)
    radius = case["dog_teeth"]["impact_radius_mm"] * 1e-3
    assert abs(mass * jump[xs] / math.tan(beta)) == pytest.approx(abs(inertia * jump[psi] / radius), rel=1e-9)
    assert jump[xs] < 0.0  # the strike throws the sleeve back


def test_mesh_convergence_of_peak_pin_force():
    """Peak pin force with 8, 16 and 32 engaged elements: the differences shrink."""
    peaks = []
    for elements in (8, 16, 32):
        case = data("robotized_2to3_cycloidal")
        case["pin"]["n_elements"] = elements
        peaks.append(run(case).metrics["peak_pin_force"])
    assert abs(peaks[2] - peaks[1]) < abs(peaks[1] - peaks[0])
    assert peaks[2] == pytest.approx(peaks[1], rel=1e-2)


def test_step_halving(exudyn_results):
    """0.05 ms -> 0.025 ms: shift and synchronization times within 0.1 %, same strikes."""
    case = data("robotized_2to3_cycloidal")
    fine = run(
        case,
        settings=SolverSettings(
            step_size=2.5e-5, spectral_radius=0.98, newton_relative_tolerance=1e-8, newton_absolute_tolerance=1e-6
        ),
    )
    coarse = exudyn_results["robotized_2to3_cycloidal"]
    for key in ("shift_time", "synchronization_time"):
        assert coarse.metrics[key] == pytest.approx(fine.metrics[key], rel=1e-3)
    assert len(coarse.metrics["impacts"]) == len(fine.metrics["impacts"])


def test_step_halving_with_the_contact_step(exudyn_results):
    """Constant speed on compiled flanks, 0.05/0.01 ms -> 0.025/0.005 ms (both steps halved): shift and
    synchronization times within 0.1 %, peak pin force within 2 %, the same strikes (measured: 2.1e-5, 2.5e-5,
    4.1e-5)."""
    name = "robotized_2to3_constant_speed"
    coarse = exudyn_results[name]
    case = parse_case(data(name))
    fine = simulate(case, settings=exudyn_settings(case).halved(1))
    for key in ("shift_time", "synchronization_time"):
        assert coarse.metrics[key] == pytest.approx(fine.metrics[key], rel=1e-3)
    assert coarse.metrics["peak_pin_force"] == pytest.approx(fine.metrics["peak_pin_force"], rel=2e-2)
    assert len(coarse.metrics["impacts"]) == len(fine.metrics["impacts"])
    assert coarse.history.stats.contact_step_size == pytest.approx(1e-5)
    assert fine.history.stats.steady_steps > 0


def test_synchronization_that_cannot_finish_in_the_rise_exits_1(tmp_path, capsys):
    text = (
        (CASES / "robotized_2to3_cycloidal.toml")
        .read_text()
        .replace("friction_coefficient = 0.1 ", "friction_coefficient = 0.02 ")
    )
    path = tmp_path / "weak_cone.toml"
    path.write_text(text)
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 1
    error = capsys.readouterr().err
    assert "phase II at t = 119.048 ms" in error and "synchronization cannot complete within the cam rise" in error


def test_impossible_tooth_geometry_exits_2(tmp_path, capsys):
    text = (CASES / "robotized_2to3_cycloidal.toml").read_text().replace("backlash_mm = 2.0 ", "backlash_mm = 9.0 ")
    path = tmp_path / "no_fit.toml"
    path.write_text(text)
    assert main(["run", str(path)]) == 2
    error = capsys.readouterr().err
    assert str(path) in error and "dog_teeth" in error and "impossible geometry" in error


def test_run_writes_the_gearshift_summary(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(CASES / "robotized_2to3_cycloidal.toml"), "--out", str(out)]) == 0
    summary = (out / "summary.json").read_text()
    for key in (
        "profile",
        "impacts",
        "peak_pin_force",
        "pin_node_peak_loads",
        "wear_pin",
        "wear_groove",
        "synchronization_time",
        "shift_time",
        "energy_balance_error",
    ):
        assert f'"{key}"' in summary
    assert (out / "performance.png").stat().st_size > 20_000


# Regression of the seed's trends on the shipped 2->3 pair (values measured 2026-12-13):
# cycloidal 49.6 / 45.7 / 7.7 ms and 70 N at ring contact; constant speed 41.0 / 60.7 / 8.4 ms, 60 N.
def test_seed_trends_on_the_shipped_pair(exudyn_results):
    cycloidal, constant = (exudyn_results[name] for name in PAIR)
    c, k = cycloidal.phase_durations(), constant.phase_durations()
    assert c["I"] > k["I"]  # cycloidal starts slower: synchronization begins later
    assert c["II"] < k["II"]  # ... and synchronizes faster
    assert cycloidal.metrics["pin_force_at_ring_contact"] > constant.metrics["pin_force_at_ring_contact"]
    for result in (cycloidal, constant):
        peaks = np.asarray(result.metrics["pin_node_peak_loads"])
        assert np.argmax(peaks) < len(peaks) // 4  # load concentrated at the first engaged section
    assert constant.metrics["wear_total"] < cycloidal.metrics["wear_total"]


def test_compliant_teeth_agree_with_the_impulse_law(exudyn_results):
    """Kelvin-Voigt flanks (1e8 N/m, damping from the seed's e) vs the impulsive law of eqs. 22-23.

    A stiff compliant contact tends to the impulse: same strikes, first approach speed within
    2 % (the fork spring acts during the 0.4 ms contact), meshing time within 10 %.
    """
    case = data("robotized_2to3_cycloidal")
    case["dog_teeth"]["contact"] = "kelvin_voigt"
    compliant = run(case)
    impulsive = exudyn_results["robotized_2to3_cycloidal"]
    assert len(compliant.metrics["impacts"]) == len(impulsive.metrics["impacts"])
    assert compliant.metrics["impacts"][0]["relative_speed"] == pytest.approx(
        impulsive.metrics["impacts"][0]["relative_speed"], rel=2e-2
    )
    assert compliant.metrics["shift_time"] == pytest.approx(impulsive.metrics["shift_time"], rel=1e-1)
    assert compliant.metrics["energy_balance_error"] < 1e-3
