"""A coarse steady step with the contact step where the pin's contacts change: the design studies' recipe.

README ("Faster design studies") and docs/gearshift.md recommend, for studies,
``simulation.step_size_ms = 0.1`` with ``simulation.contact_step_size_ms`` at
the case's own step: the contact-driven step (``solvers/contact_steps.py``)
then takes the case's step only where a groove contact opens or closes.
The claim is checked against the shipped step halved (the reference the
step-halving tests use): the key results within 1e-3 (measured on these two
cases: at most 3.8e-4, the wear of 1->2), the same strikes, no energy-balance
refinement, and fewer steps than the shipped run.
"""

import warnings
from pathlib import Path

import pytest

from exu_synchro import load_case, simulate
from exu_synchro.simulation import exudyn_settings

CASES = Path(__file__).resolve().parents[3] / "cases"
STEADY_STEP_MS = 0.1
KEYS = (
    "synchronization_time",
    "shift_time",
    "peak_pin_force",
    "peak_shift_force",
    "peak_strike_speed",
    "cam_work",
    "wear_total",
)


def study_recipe(case):
    """The case at the recommended steady step, its own step where a groove contact changes."""
    simulation = case.simulation
    fine = simulation.contact_step_size_ms or simulation.step_size_ms
    return case.updated({"simulation.step_size_ms": STEADY_STEP_MS, "simulation.contact_step_size_ms": fine})


@pytest.mark.parametrize("name", ["robotized_2to3_cycloidal", "robotized_1to2_cycloidal"])
def test_the_coarse_steady_step_meets_the_halved_step(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(CASES / f"{name}.toml")
    shipped = simulate(case)
    recipe = simulate(study_recipe(case))
    halved = simulate(case, settings=exudyn_settings(case).halved(1))
    for key in KEYS:
        assert recipe.metrics[key] == pytest.approx(halved.metrics[key], rel=1e-3), key
    assert recipe.metrics["strike_count"] == halved.metrics["strike_count"]
    assert [record.name for record in recipe.history.phases] == [record.name for record in halved.history.phases]
    assert recipe.metrics["step_halvings"] == 0  # the energy balance closed at the coarse step
    assert recipe.history.stats.steady_steps > 0
    assert recipe.metrics["steps"] < shipped.metrics["steps"]
