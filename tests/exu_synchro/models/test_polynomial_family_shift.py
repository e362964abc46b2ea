"""The 2->3 shift with a polynomial-family groove law: compiled like cycloidal, both integrators, close to cycloidal."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from cam_fem import motion_laws, polynomial_family
from exu_synchro import simulate
from exu_synchro.cases import parse_case, read_case_data
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts
from exu_synchro.models.guide_contacts import GuideContacts
from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers import SolverSettings
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

CYCLOIDAL_CASE = Path(__file__).resolve().parents[3] / "cases" / "robotized_2to3_cycloidal.toml"
#: the least-squares fit of the cycloidal lift with four coefficients (3.4e-4 of its peak acceleration)
NEAR_CYCLOIDAL = polynomial_family.fit_coefficients(motion_laws.Cycloidal(1.0, 1.0).lift, 4)


def _case(**cam):
    data = read_case_data(CYCLOIDAL_CASE)
    data["cam"].update(cam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the shipped case's provenance warnings are tested elsewhere
        return parse_case(data)


@pytest.fixture(scope="module")
def family_case():
    return _case(motion_law="polynomial_family", law_coefficients=list(NEAR_CYCLOIDAL))


@pytest.fixture(scope="module")
def family_run(family_case):
    return simulate(family_case)


def test_the_family_runs_compiled_like_cycloidal(family_case):
    """Flanks as compiled guide contacts, the cone a compiled force: no phase calls Python."""
    model = build_gearshift_model(family_case)
    assert model.contacts
    assert [force.phases for force in model.compiled_forces] == [("II",)]
    assert [name for name, phase in model.phases.items() if phase.force is not None] == []


def test_the_compiled_groove_is_the_python_groove(family_case):
    """The symbolic expression Exudyn compiles from the family equals its numeric groove, in and after the rise."""
    parts = gearshift_parts(family_case)
    contacts = GuideContacts((0,), (1e6,), (50.0,), 1e-4, parts.cam.motion)
    phases = {"run": Phase("run", (), None, (Event("never", lambda state: -1.0, None),))}
    model = PhaseModel(["x"], [[0.01]], [0.0], [0.0], {}, phases, "run", 1.0, contacts=(contacts,))
    system = ExudynSystem(model, SolverSettings())
    rise_time = parts.cam.rise_time
    for t in np.concatenate([np.linspace(0.0, 1.2 * rise_time, 601), [rise_time]]):
        assert system.guide_positions(float(t))[0] == pytest.approx(parts.cam.motion(float(t))[0], rel=1e-12, abs=1e-15)


def test_both_integrators_agree(family_case, family_run):
    """RADAU5 vs generalized-alpha with the tolerances of the shipped laws (test_gearshift): times 0.5 %, force 2 %."""
    reference = simulate(family_case, "radau")
    fast = family_run
    assert [p.name for p in fast.phases] == [p.name for p in reference.phases]
    assert len(fast.metrics["impacts"]) == len(reference.metrics["impacts"])
    for key in ("shift_time", "synchronization_time"):
        assert fast.metrics[key] == pytest.approx(reference.metrics[key], rel=5e-3), key
    assert fast.metrics["peak_pin_force"] == pytest.approx(reference.metrics["peak_pin_force"], rel=2e-2)
    for run in (fast, reference):
        assert run.metrics["energy_balance_error"] < 1e-3


def test_a_near_cycloidal_member_shifts_like_cycloidal(family_run):
    """Measured: the same shift and synchronization times to 1 us, the same strikes; 3-4-5 is 0.57 ms slower."""
    cycloidal = simulate(_case()).metrics
    family = family_run.metrics
    for key in ("shift_time", "synchronization_time"):
        assert family[key] == pytest.approx(cycloidal[key], abs=1e-5), key
    assert len(family["impacts"]) == len(cycloidal["impacts"])
    assert family["peak_pin_force"] == pytest.approx(cycloidal["peak_pin_force"], rel=5e-3)
    assert family["profile"] == "polynomial_family" and family["law_coefficients"] == list(NEAR_CYCLOIDAL)
    assert family["law_continuity"] == 2 and family["groove_velocity_step"] == 0.0
    assert cycloidal["law_coefficients"] == []


def test_the_summary_tells_how_much_of_the_rise_the_shift_used(family_run):
    metrics = family_run.metrics
    case = family_run.case
    # constant cam speed: the fraction is the shift time over the rise time
    assert metrics["rise_fraction_at_shift_end"] == pytest.approx(
        metrics["shift_time"] * case.cam.speed / case.cam.rise_angle, rel=1e-12
    )
    assert 0.0 < metrics["rise_fraction_at_shift_end"] < 1.0
    assert metrics["wear_groove_uniformity"] == pytest.approx(family_run.wear.measures()["groove_uniformity_index"])
    assert 0.0 < metrics["wear_groove_uniformity"] < 1.0
