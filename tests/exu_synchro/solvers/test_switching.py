"""The Exudyn path's per-step crossing test against the crossing indices the event location starts from.

``any_crossed`` answers most steps from the largest event value alone; it
must say "crossed" exactly when ``crossed`` finds an index: a value reaching
exactly zero from below counts, one already non-negative before does not, a
NaN never rises, and a phase without events never crosses.
"""

import math
import random

import pytest

from exu_synchro.solvers.switching import any_crossed, crossed

CHOICES = (-2.0, -1e-300, -0.0, 0.0, 1e-300, 3.0, math.nan, math.inf, -math.inf)


@pytest.mark.parametrize("seed", range(5))
def test_any_crossed_says_what_crossed_finds(seed):
    draw = random.Random(seed)
    for _ in range(2000):
        count = draw.randrange(0, 5)
        values = [draw.choice(CHOICES) for _ in range(count)]
        previous = [draw.choice(CHOICES) for _ in range(count)]
        assert any_crossed(values, previous) == bool(crossed(values, previous)), (values, previous)


def test_a_value_reaching_zero_from_below_is_a_crossing_and_one_staying_at_zero_is_not():
    assert any_crossed([-1.0, 0.0], [-1.0, -1e-9])
    assert not any_crossed([-1.0, 0.0], [-1.0, 0.0])
    assert not any_crossed([math.nan, -1.0], [-1.0, -2.0])
    assert not any_crossed([], [])
