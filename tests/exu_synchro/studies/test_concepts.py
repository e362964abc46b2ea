"""Level 3 on a constructed problem with a known answer: two concepts, one parameter, two scenarios.

Concept A: ``(shift_time, friction_work) = (x, a_s (1 - sqrt(x)))``; concept B:
``(x, a_s ((1 - x)^2 + 0.05))``, ``x`` in [0, 1], scenario factors ``a_s`` =
0.5 ("light") and 1.5 ("heavy") of equal weight, so that the robust measures
are those of ``a = 1``. Both curves fall with ``x``: the combined front is
their lower envelope: A up to the first crossing of ``1 - sqrt(x) = (1 - x)^2
+ 0.05`` (x = 0.526), B up to the second (x = 0.871, where B's floor of 0.05
meets A's fall to 0), then A again. The front spans [0, 1] in both measures (ideal 0,
nadir 1), so the equal-weight score is the mean of the raw measures: A's
optimum ``min (x + 1 - sqrt x) / 2`` is x = 1/4, score 3/8; B's ``min (x +
(1 - x)^2 + 0.05) / 2`` is x = 1/2, score 2/5: A wins. On the light class
alone A scores (1/4 + 1/4)/2 = 1/4 and B (1/2 + 0.15)/2 = 0.325 (A); on the
heavy class A (1/4 + 3/4)/2 = 1/2 and B (1/2 + 0.45)/2 = 0.475 (B).
"""

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import brentq

from exu_synchro.studies import concepts

X = np.linspace(0.0, 1.0, 401)  # step 1/400: holds x = 1/4 and 1/2 exactly
SCENARIOS = (("light", 0.5), ("heavy", 1.5))
MEASURES = ("shift_time", "friction_work")
CURVES = {"A": lambda x: 1.0 - np.sqrt(x), "B": lambda x: (1.0 - x) ** 2 + 0.05}


def _rows(failing=()):
    rows = []
    for concept, curve in CURVES.items():
        for design, x in enumerate(X):
            for name, factor in SCENARIOS:
                ok = (concept, design) not in failing
                rows.append(
                    {
                        "concept": concept,
                        "design": design,
                        "scenario": name,
                        "scenario_class": name,
                        "weight": 1.0,
                        "status": "ok" if ok else "failed: no engagement",
                        "shift_time": x,
                        "friction_work": factor * curve(x) if ok else np.nan,
                    }
                )
    return pd.DataFrame(rows)


def test_the_combined_front_is_the_lower_envelope_of_the_two_concepts():
    robust = concepts.robust_measures(_rows(), MEASURES)
    front = concepts.combined_front(robust, MEASURES)
    difference = lambda x: CURVES["A"](x) - CURVES["B"](x)  # noqa: E731
    first, second = brentq(difference, 0.3, 0.7), brentq(difference, 0.7, 0.99)
    assert (first, second) == pytest.approx((0.5257, 0.8713), abs=1e-4)
    x = front["shift_time"].to_numpy()
    envelope = np.minimum(CURVES["A"](x), CURVES["B"](x))
    np.testing.assert_allclose(front["friction_work"], envelope, rtol=1e-12, atol=1e-15)
    assert set(front.loc[(x < first) | (x > second), "concept"]) == {"A"}
    assert set(front.loc[(x > first) & (x < second), "concept"]) == {"B"}
    assert len(front) == len(X)  # every x once, from the concept that is lower there


def test_each_concepts_optimum_and_the_winner_are_the_analytic_ones():
    robust = concepts.robust_measures(_rows(), MEASURES)
    optima = concepts.concept_optima(robust, MEASURES, (1.0, 1.0))
    np.testing.assert_allclose(optima.ideal, (0.0, 0.0), atol=1e-15)
    np.testing.assert_allclose(optima.nadir, (1.0, 1.0), atol=1e-15)
    assert X[optima.designs["A"]] == 0.25 and X[optima.designs["B"]] == 0.5
    assert optima.scores["A"] == pytest.approx(3 / 8, rel=1e-12)
    assert optima.scores["B"] == pytest.approx(2 / 5, rel=1e-12)
    assert optima.winner == "A"
    verdicts = concepts.verdict_by_class(_rows(), optima, (1.0, 1.0))
    assert verdicts["light"]["winner"] == "A" and verdicts["heavy"]["winner"] == "B"
    assert verdicts["light"]["scores"] == pytest.approx({"A": 0.25, "B": 0.325}, rel=1e-12)
    assert verdicts["heavy"]["scores"] == pytest.approx({"A": 0.5, "B": 0.475}, rel=1e-12)


def test_a_design_that_fails_in_one_scenario_is_never_chosen():
    best_of_a = int(np.flatnonzero(X == 0.25)[0])
    rows = _rows(failing={("A", best_of_a)})
    robust = concepts.robust_measures(rows, MEASURES)
    assert not robust.set_index(["concept", "design"]).loc[("A", best_of_a), "feasible"]
    optima = concepts.concept_optima(robust, MEASURES, (1.0, 1.0))
    assert optima.designs["A"] in (best_of_a - 1, best_of_a + 1)  # the next best, x = 1/4 -+ 1/400
    everything_fails = rows.assign(status="failed")
    with pytest.raises(ValueError, match="no concept"):
        concepts.concept_optima(concepts.robust_measures(everything_fails, MEASURES), MEASURES, (1.0, 1.0))


def test_the_weight_sensitivity_follows_the_weights_and_repeats_with_its_seed():
    robust = concepts.robust_measures(_rows(), MEASURES)
    shares = concepts.weight_sensitivity(robust, MEASURES, samples=200, seed=7)
    assert shares == concepts.weight_sensitivity(robust, MEASURES, samples=200, seed=7)
    assert sum(shares.values()) == pytest.approx(1.0)
    # all weight on the friction work: B's floor of 0.05 loses to A's 0 at x = 1; B wins only for
    # intermediate weights (near the equal ones A wins, 3/8 against 2/5, but by little)
    assert concepts.concept_optima(robust, MEASURES, (0.0, 1.0)).winner == "A"
    assert 0.0 < shares["B"] < 1.0 and 0.0 < shares["A"] < 1.0


def test_unknown_measures_and_bad_weights_are_refused():
    robust = concepts.robust_measures(_rows(), MEASURES)
    with pytest.raises(ValueError, match="unknown measure"):
        concepts.robust_measures(_rows(), ("shift_time", "noise"))
    with pytest.raises(ValueError, match="measure weight"):
        concepts.concept_optima(robust, MEASURES, (1.0, -1.0))
