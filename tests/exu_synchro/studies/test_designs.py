"""Design points: sizes, ranges, seeds and the common random numbers of the noise factors; study-file errors."""

import numpy as np
import pytest

from exu_synchro.cases import CaseError, parse_case
from exu_synchro.studies.designs import design_points, factor_values

BASE = {
    "kind": "study",
    "name": "designs",
    "description": "design tests",
    "function": "ishigami",
    "outputs": ["y"],
}


def _study(design, factors, noise=()):
    return parse_case({**BASE, "design": design, "factor": list(factors), "noise": list(noise)}, "test.toml")


RANGE = {"low": -1.0, "high": 2.0}


def test_grid_is_the_full_factorial_in_order():
    study = _study({"method": "grid"}, [{"key": "x1", "values": [1.0, 2.0]}, {"key": "x2", **RANGE, "levels": 3}])
    points = design_points(study)
    assert [(p.inputs["x1"], p.inputs["x2"]) for p in points] == [
        (1.0, -1.0),
        (1.0, 0.5),
        (1.0, 2.0),
        (2.0, -1.0),
        (2.0, 0.5),
        (2.0, 2.0),
    ]
    assert [p.index for p in points] == list(range(6))


def test_one_at_a_time_varies_one_factor_around_the_nominal_point():
    study = _study(
        {"method": "one_at_a_time"},
        [{"key": "x1", **RANGE, "levels": 3, "nominal": 0.0}, {"key": "x2", "values": [5.0, 6.0], "nominal": 5.5}],
    )
    points = [p.inputs for p in design_points(study)]
    assert points[0] == {"x1": 0.0, "x2": 5.5}
    assert points[1:4] == [{"x1": -1.0, "x2": 5.5}, {"x1": 0.5, "x2": 5.5}, {"x1": 2.0, "x2": 5.5}]
    assert points[4:] == [{"x1": 0.0, "x2": 5.0}, {"x1": 0.0, "x2": 6.0}]


@pytest.mark.parametrize("method", ["latin_hypercube", "monte_carlo"])
def test_random_designs_are_reproducible_within_range_and_change_with_the_seed(method):
    factors = [{"key": "x1", **RANGE}, {"key": "x2", "low": 1.0, "high": 100.0, "distribution": "log_uniform"}]
    first = [p.inputs for p in design_points(_study({"method": method, "samples": 64, "seed": 3}, factors))]
    again = [p.inputs for p in design_points(_study({"method": method, "samples": 64, "seed": 3}, factors))]
    other = [p.inputs for p in design_points(_study({"method": method, "samples": 64, "seed": 4}, factors))]
    assert first == again and first != other and len(first) == 64
    x1 = np.array([p["x1"] for p in first])
    assert x1.min() >= -1.0 and x1.max() < 2.0
    if method == "latin_hypercube":  # one sample in each of the 64 strata of every factor
        assert sorted(np.floor((x1 + 1.0) / 3.0 * 64).astype(int)) == list(range(64))


def test_noise_draws_are_the_same_at_every_design_point():
    study = _study(
        {"method": "grid", "replicates": 5, "seed": 11},
        [{"key": "x1", "values": [0.0, 1.0, 2.0]}],
        [{"key": "x2", "low": 0.0, "high": 6.283185307179586}],
    )
    points = design_points(study)
    assert len(points) == 15 and [p.replicate for p in points[:5]] == [0, 1, 2, 3, 4]
    phases = [[p.inputs["x2"] for p in points if p.inputs["x1"] == x] for x in (0.0, 1.0, 2.0)]
    assert phases[0] == phases[1] == phases[2] and len(set(phases[0])) == 5


def test_the_normal_inverse_transform_gives_the_distribution():
    factor = _study(
        {"method": "monte_carlo", "samples": 1, "seed": 1},
        [{"key": "x1", "distribution": "normal", "mean": 3.0, "std": 0.5}],
    ).factor[0]
    values = factor_values(factor, (np.arange(20000) + 0.5) / 20000)
    assert values.mean() == pytest.approx(3.0, abs=1e-9) and values.std() == pytest.approx(0.5, rel=2e-3)


@pytest.mark.parametrize(
    ("design", "factor", "field", "reason"),
    [
        ({"method": "sobol", "samples": 100, "seed": 1}, {"key": "x1", **RANGE}, "design.samples", "power of 2"),
        ({"method": "sobol", "samples": 64}, {"key": "x1", **RANGE}, "design.seed", "recorded seed"),
        ({"method": "grid"}, {"key": "x1", **RANGE}, "factor.0.levels", "needs values or low/high with levels"),
        ({"method": "grid"}, {"key": "x1", "low": 2.0, "high": 1.0, "levels": 2}, "factor.0.high", "above low"),
        (
            {"method": "monte_carlo", "samples": 4, "seed": 1},
            {"key": "x1", "values": [1.0]},
            "factor.0.values",
            "samples a range",
        ),
        ({"method": "grid"}, {"key": "x1 y", "values": [1.0]}, "factor.0.key", "not a dotted key"),
        ({"method": "optimisation", "seed": 1}, {"key": "x1", **RANGE}, "optimisation", "needs the [optimisation]"),
    ],
)
def test_a_bad_study_names_the_field_and_the_reason(design, factor, field, reason):
    with pytest.raises(CaseError) as raised:
        _study(design, [factor])
    assert any(problem_field == field and reason in text for problem_field, text in raised.value.problems), (
        raised.value.problems
    )
