"""Verdict rules on constructed metrics: a tie marks nobody, a clear step marks best and worst, unlike cases refused."""

import pytest

from exu_synchro.comparison.verdicts import MetricSpec, integrator_spread, verdicts
from exu_synchro.report.text import verdict_sentence

LOWER = MetricSpec("m", "a metric", "N", 1.0, "lower")
HIGHER = MetricSpec("u", "a uniformity", "-", 1.0, "higher")


def _row(metrics, spec=LOWER, spread=None):
    (row,) = verdicts(metrics, (spec,), spread)
    return row


def _cases(**values):
    return {name: {"kind": "gearshift", "shift": "2->3", "m": value, "u": value} for name, value in values.items()}


def test_a_row_within_the_tolerance_is_a_tie_and_marks_nobody():
    row = _row(_cases(a=100.0, b=100.4, c=100.9))  # spread 0.9 % of the scale < 1 %
    assert row["tie"] and row["best"] == [] and row["worst_cases"] == []
    assert row["tied"] == ["a", "b", "c"]
    assert verdict_sentence(row) == "tie within 1 %: a ~ b ~ c (spread 0.9 %)"


def test_a_clear_step_marks_best_and_worst():
    # the groove velocity step of the demo: four laws without a step, the constant-speed one with 0.0756 m/s
    row = _row(_cases(cycloidal=0.0, harmonic=0.0, trapezoid=0.0, polynomial=0.0, constant=0.0756))
    assert not row["tie"]
    assert row["best"] == ["cycloidal", "harmonic", "trapezoid", "polynomial"]
    assert row["worst_cases"] == ["constant"]
    assert row["runner_up"] == "constant" and row["margin"] == pytest.approx(0.0756)
    assert row["margin_percent"] == pytest.approx(100.0)
    assert verdict_sentence(row).startswith("best: cycloidal ~ harmonic ~ trapezoid ~ polynomial by 100.0 %")
    assert verdict_sentence(row).endswith("; worst: constant")


def test_cases_near_both_ends_are_named_in_the_sentence():
    # the demo's total wear: constant speed lowest, cycloidal highest, harmonic within 1 % of both
    row = _row(_cases(cycloidal=3655.0, constant=3615.0, harmonic=3619.0))
    assert row["best"] == ["constant"] and row["worst_cases"] == ["cycloidal"] and row["runner_up"] == "cycloidal"
    assert verdict_sentence(row) == (
        "best: constant by 1.1 % (40 N) over cycloidal; worst: cycloidal; within 1 % of both: harmonic"
    )
    clear = _row(_cases(cycloidal=3655.0, constant=3615.0, harmonic=3616.0))  # harmonic near the best only
    assert verdict_sentence(clear) == "best: constant ~ harmonic by 1.1 % (40 N) over cycloidal; worst: cycloidal"


def test_equal_values_share_their_mark():
    # 0.1512 m/s twice, 7e-9 apart: both worst, neither alone red
    row = _row(_cases(cycloidal=0.15119999251, trapezoid=0.1511999997, harmonic=0.11875, constant=0.0756))
    assert row["best"] == ["constant"]
    assert sorted(row["worst_cases"]) == ["cycloidal", "trapezoid"]


def test_a_case_near_both_ends_is_neither_and_higher_is_better_ranks_downwards():
    row = _row(_cases(a=1.0, b=0.99, c=0.975), HIGHER)  # tolerance 0.01: b is within it of a and of c
    assert not row["tie"]
    assert (row["best"], row["worst_cases"]) == (["a"], ["c"])
    assert row["winner"] == "a" and row["worst"] == "c"


def test_cases_of_different_kinds_or_shifts_are_refused_with_a_note():
    kinds = {"g": {"kind": "gearshift", "m": 1.0}, "s": {"kind": "synchronizer", "m": 2.0}}
    row = _row(kinds)
    assert row["refused"] and "different kinds (gearshift, synchronizer)" in row["refused"]
    assert row["best"] == [] and row["worst_cases"] == [] and row["winner"] is None and not row["tie"]
    assert verdict_sentence(row) == row["refused"]
    shifts = {
        "a": {"kind": "gearshift", "shift": "2->3", "m": 1.0},
        "b": {"kind": "gearshift", "shift": "3->4", "m": 2.0},
    }
    assert "different shifts (2->3, 3->4)" in _row(shifts)["refused"]
    assert _row(_cases(a=1.0, b=2.0))["refused"] is None


def test_the_integrator_spread_widens_the_tie():
    ring = MetricSpec("m", "pin force at ring contact", "N", 1.0, "lower", 0.05)
    metrics = _cases(cycloidal=70.05, trapezoid=66.0)  # 5.8 % apart: ranked on the step tolerance of 5 %
    ranked = _row(metrics, ring)
    assert not ranked["tie"] and ranked["best"] == ["trapezoid"]
    radau = {"cycloidal": {"m": 65.44}, "trapezoid": {"m": 66.1}}
    spread = integrator_spread(metrics, radau, (ring,))
    assert spread == {"m": pytest.approx((70.05 - 65.44) / 70.05)}
    widened = _row(metrics, ring, spread)
    assert widened["tie"] and widened["best"] == [] and widened["worst_cases"] == []
    assert widened["tolerance_percent"] == pytest.approx(100.0 * (70.05 - 65.44) / 70.05)
    assert widened["step_tolerance_percent"] == pytest.approx(5.0)
    assert "with the integrator spread" in verdict_sentence(widened)
    # a spread below the step tolerance sets nothing, and the sentence does not name it
    narrow = _row(_cases(cycloidal=70.05, trapezoid=70.0), ring, {"m": 1e-5})
    assert narrow["tie"] and verdict_sentence(narrow) == "tie within 5 %: trapezoid ~ cycloidal (spread 0.1 %)"


def test_zeros_and_single_cases():
    zeros = _row(_cases(a=0.0, b=0.0))
    assert zeros["tie"] and verdict_sentence(zeros) == "tie within 1 %: a ~ b (spread 0.0 %)"
    single = _row(_cases(a=3.0))
    assert single["runner_up"] is None and single["best"] == [] and verdict_sentence(single) == "a (only case)"


@pytest.mark.slow
def test_the_recorded_integrator_spread_is_the_measured_one():
    """Re-measure the spread on the demo's five cases (both integrators, about a minute).

    The table holds the larger of two measurements, on OpenBLAS's Haswell and SkylakeX kernels, which
    differ by up to 2.1x (RADAU5's steps follow the rounding): it must not be below this machine's
    measurement, and not stale, at most three times it.
    """
    from exu_synchro.comparison import demo_case_files, measure_integrator_spread
    from exu_synchro.comparison.verdicts import MEASURED_INTEGRATOR_SPREAD

    measured = measure_integrator_spread(demo_case_files())
    assert set(measured) == set(MEASURED_INTEGRATOR_SPREAD)
    for key, value in measured.items():
        recorded = MEASURED_INTEGRATOR_SPREAD[key]
        # never below the measurement (a spread would be ranked), and not stale (at most three times it, or 1e-6)
        assert value <= recorded <= max(3.0 * value, 1e-6), (key, value, recorded)


def test_a_gearshift_comparison_widens_the_tie_by_the_integrator_spread():
    from exu_synchro.comparison.comparison import _spread_of
    from exu_synchro.comparison.verdicts import MEASURED_INTEGRATOR_SPREAD

    gearshifts = {"a": {"kind": "gearshift"}, "b": {"kind": "gearshift"}}
    assert _spread_of(gearshifts) is MEASURED_INTEGRATOR_SPREAD
    assert _spread_of({"a": {"kind": "synchronizer"}, "b": {"kind": "gearshift"}}) is None


def test_the_lazy_package_offers_exactly_the_comparison_module_names():
    """exu_synchro.comparison lists its names without importing the engine: the list must stay the module's."""
    import exu_synchro.comparison as package
    from exu_synchro.comparison import comparison

    assert sorted(package.__all__) == sorted(comparison.__all__)
    for name in package.__all__:
        assert getattr(package, name) is getattr(comparison, name)
