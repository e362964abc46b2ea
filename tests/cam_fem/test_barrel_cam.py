"""The barrel cam as a design object: grooves of dwells and rises, validation, kinematics, strokes of a change."""

import math

import numpy as np
import pytest

from cam_fem import motion_laws
from cam_fem.barrel_cam import SYMMETRIC_LAWS, Drum, DrumError, Groove, Segment

LIFT = 9e-3


def groove(name, gears, start, segments):
    return Groove(name, gears, LIFT, start, tuple(Segment(law, math.radians(a), to) for law, a, to in segments))


def two_sleeve_drum(law="cycloidal", second_rise_start=60.0, gear_angles=(5.0, 40.0, 75.0, 112.0)):
    """Sleeve A (gears 1, 2) and B (gears 3, 4): 1 -> 2 on A, 2 -> 3 hands over to B, 3 -> 4 on B."""
    a = groove("A", (1, 2), 1, [("dwell", 10, None), (law, 10, 0), ("dwell", 5, None), (law, 10, 2),
                                ("dwell", 10, None), (law, 10, 0), ("dwell", 65, None)])  # fmt: skip
    before, after = second_rise_start, 70 - second_rise_start
    b = groove("B", (3, 4), 0, [("dwell", before, None), (law, 10, 3), ("dwell", after, None), (law, 10, 0),
                                ("dwell", 5, None), (law, 10, 4), ("dwell", 15, None)])  # fmt: skip
    return Drum([a, b], [math.radians(x) for x in gear_angles])


def test_a_valid_drum_gives_positions_and_the_strokes_of_each_change():
    drum = two_sleeve_drum()
    position, _, _ = drum.kinematics(0, np.radians([0.0, 15.0, 22.0, 40.0, 100.0]))
    law = motion_laws.cycloidal(LIFT, math.radians(10.0))
    expected = [-LIFT, -LIFT + law.lift(math.radians(5.0)), 0.0, LIFT, 0.0]
    np.testing.assert_allclose(position, expected, atol=1e-15)
    out, into = drum.strokes(2, 3)
    assert (out.groove, out.from_gear, out.to_gear, out.direction) == (0, 2, 0, -1.0)
    assert (into.groove, into.from_gear, into.to_gear, into.direction) == (1, 0, 3, -1.0)
    assert math.degrees(out.dwell_before) == pytest.approx(5.0)
    assert math.degrees(into.dwell_before) == pytest.approx(5.0)  # A reaches neutral at 55, B rises from 60
    # the downshift runs the cam backwards: B out of 3 from its rise's end, then A from neutral into 2
    back_out, back_into = drum.strokes(3, 2)
    assert math.degrees(back_out.start) == pytest.approx(70.0) and back_out.direction == 1.0
    assert math.degrees(back_into.start) == pytest.approx(55.0) and back_into.direction == 1.0
    assert math.degrees(back_out.dwell_before) == pytest.approx(5.0)


def test_two_sleeves_moving_at_once_are_refused_naming_the_groove_and_the_angle():
    with pytest.raises(DrumError) as refused:
        two_sleeve_drum(second_rise_start=50.0)  # B rises over 50-60 while A returns to neutral over 45-55
    assert refused.value.field == "grooves.1.segments.1"
    assert math.degrees(refused.value.angle) == pytest.approx(50.0)
    assert "only one sleeve may move at a time" in str(refused.value)
    assert "at cam angle 50.00 deg" in str(refused.value)


def test_a_gear_position_off_a_dwell_is_refused():
    with pytest.raises(DrumError) as refused:
        two_sleeve_drum(gear_angles=(5.0, 30.0, 75.0, 112.0))  # gear 2 inside A's 25-35 rise
    assert refused.value.field == "gear_angles.1"
    assert math.degrees(refused.value.angle) == pytest.approx(30.0)
    assert "segment 3" in refused.value.reason and "not on a dwell" in refused.value.reason


def test_a_gear_position_where_its_sleeve_is_elsewhere_is_refused():
    with pytest.raises(DrumError) as refused:
        two_sleeve_drum(gear_angles=(5.0, 22.0, 75.0, 112.0))  # A's neutral dwell, not gear 2
    assert refused.value.field == "gear_angles.1" and "neutral, not in gear 2" in refused.value.reason


@pytest.mark.parametrize(
    ("segments", "field", "words"),
    [
        ([("cycloidal", 10, 2), ("dwell", 110, None)], "grooves.0.segments.0", "straight to gear 2"),
        ([("dwell", 10, None), ("cycloidal", 10, 1), ("dwell", 100, None)], "grooves.0.segments.1", "already in"),
        ([("dwell", 10, 0), ("dwell", 110, None)], "grooves.0.segments.0", "remove to_gear"),
        ([("polynomial_family", 10, 0), ("dwell", 110, None)], "grooves.0.segments.0", "read the same backwards"),
        ([("dwell", 100, None)], "grooves.1.segments.0", "every groove spans the whole drum"),
    ],
)
def test_bad_segments_are_refused(segments, field, words):
    with pytest.raises(DrumError) as refused:
        Drum([groove("A", (1, 2), 1, segments), groove("B", (3, 4), 0, [("dwell", 120, None)])], [0.1, 0.2, 0.3, 0.4])
    assert refused.value.field == field and words in str(refused.value)


def test_changes_between_gears_that_are_not_neighbours_are_refused():
    drum = two_sleeve_drum()
    with pytest.raises(ValueError, match="neighbouring gear"):
        drum.strokes(1, 3)


@pytest.mark.parametrize("name", SYMMETRIC_LAWS)
def test_the_allowed_laws_read_the_same_backwards(name):
    """A downshift runs a rise backwards: y(1 - u) = 1 - y(u) keeps it the same law."""
    law = motion_laws.by_name(name, 1.0, 1.0)
    u = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(law.lift(1.0 - u), 1.0 - law.lift(u), atol=1e-12)
