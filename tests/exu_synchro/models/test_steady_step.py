"""A coarse steady step with the contact step where the pin's contacts change: the design studies' recipe.

README and docs/gearshift.md recommend, for studies, ``simulation.step_size_ms
= 0.1`` with ``simulation.contact_step_size_ms`` at the case's own step
(``exu_synchro.simulation.with_coarse_steady_step``): the contact-driven step
(``solvers/contact_steps.py``) then takes the case's step only where a groove
contact opens or closes.
The claim is checked against the shipped step halved (the reference the
step-halving tests use): the key results within 1e-3 (measured on these two
cases: at most 3.8e-4, the wear of 1->2), the same strikes, no energy-balance
refinement, and fewer steps than the shipped run.
"""

import warnings
from pathlib import Path

import pytest

from exu_synchro import load_case, simulate
from exu_synchro.simulation import STUDY_KEY_RESULTS, exudyn_settings, with_coarse_steady_step

CASES = Path(__file__).resolve().parents[3] / "cases"


@pytest.mark.parametrize("name", ["robotized_2to3_cycloidal", "robotized_1to2_cycloidal"])
def test_the_coarse_steady_step_meets_the_halved_step(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = load_case(CASES / f"{name}.toml")
    shipped = simulate(case)
    recipe = simulate(with_coarse_steady_step(case))
    halved = simulate(case, settings=exudyn_settings(case).halved(1))
    for key in STUDY_KEY_RESULTS:
        assert recipe.metrics[key] == pytest.approx(halved.metrics[key], rel=1e-3), key
    assert recipe.metrics["strike_count"] == halved.metrics["strike_count"]
    assert [record.name for record in recipe.history.phases] == [record.name for record in halved.history.phases]
    assert recipe.metrics["step_halvings"] == 0  # the energy balance closed at the coarse step
    assert recipe.history.stats.steady_steps > 0
    assert recipe.metrics["steps"] < shipped.metrics["steps"]


def test_only_a_robotized_shift_takes_the_recipe():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # seed 000's Table 1 cone wedges; the case keeps it for fidelity
        case = load_case(CASES / "generic_synchronizer.toml")
    with pytest.raises(ValueError, match="robotized shift"):
        with_coarse_steady_step(case)
