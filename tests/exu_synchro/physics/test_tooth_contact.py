"""Kelvin-Voigt contact, modified Coulomb friction and the chamfered tooth's penetration."""

import math

import pytest

from exu_synchro.physics.tooth_contact import (
    kelvin_voigt_force,
    modified_coulomb,
    modified_coulomb_slope,
    pointed_tooth_penetration,
)


def test_kelvin_voigt_is_spring_plus_damper_and_never_pulls():
    assert kelvin_voigt_force(1e-5, 0.1, 2e7, 1500.0) == (2e7 * 1e-5 + 1500.0 * 0.1, 2e7, 1500.0)
    assert kelvin_voigt_force(0.0, 1.0, 2e7, 1500.0) == (0.0, 0.0, 0.0)  # not in contact
    assert kelvin_voigt_force(-1e-5, 1.0, 2e7, 1500.0) == (0.0, 0.0, 0.0)
    # separating fast: k d + c d' < 0 would pull, the contact gives 0
    assert kelvin_voigt_force(1e-6, -1.0, 2e7, 1500.0) == (0.0, 0.0, 0.0)


def test_modified_coulomb_rises_smoothly_to_its_plateau():
    mu, transition = 0.08, 5e-3
    assert modified_coulomb(0.0, mu, transition) == 0.0
    assert modified_coulomb(0.5 * transition, mu, transition) == pytest.approx(0.5 * mu)  # the cubic at 1/2
    assert modified_coulomb(-0.5 * transition, mu, transition) == pytest.approx(-0.5 * mu)
    assert modified_coulomb(2 * transition, mu, transition) == mu
    assert modified_coulomb(transition * (1 - 1e-9), mu, transition) == pytest.approx(mu, rel=1e-8)
    for slip in (1e-4, 2.5e-3, 4.9e-3, 7e-3, -3e-3):
        step = 1e-9
        numeric = (modified_coulomb(slip + step, mu, transition) - modified_coulomb(slip - step, mu, transition)) / (
            2 * step
        )
        assert modified_coulomb_slope(slip, mu, transition) == pytest.approx(numeric, rel=1e-5, abs=1e-6)


GAMMA = math.radians(55.0)
HALF_WIDTH = 3e-3


def test_a_point_in_front_of_or_beside_the_tooth_does_not_touch():
    assert pointed_tooth_penetration(-1e-4, 0.0, HALF_WIDTH, GAMMA) == (0.0, 0.0, 0.0)
    assert pointed_tooth_penetration(5e-3, HALF_WIDTH + 1e-6, HALF_WIDTH, GAMMA) == (0.0, 0.0, 0.0)
    # just in front of the chamfer: axial tan(gamma) < |offset|
    offset = 1e-3
    assert pointed_tooth_penetration(0.99 * offset / math.tan(GAMMA), offset, HALF_WIDTH, GAMMA)[0] == 0.0


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_chamfer_penetration_is_the_distance_to_the_chamfer_line(sign):
    offset, depth = sign * 1e-3, 2e-5
    normal = (math.sin(GAMMA), -sign * math.cos(GAMMA))  # into the tooth: forward and towards its centre
    on_line = abs(offset) / math.tan(GAMMA)
    axial = on_line + depth / math.sin(GAMMA)  # a point moved axially into the tooth
    penetration, d_axial, d_offset = pointed_tooth_penetration(axial, offset, HALF_WIDTH, GAMMA)
    # the point's distance behind the line axial sin(gamma) = |offset| cos(gamma)
    assert penetration == pytest.approx(depth, rel=1e-9)
    assert (d_axial, d_offset) == pytest.approx(normal, rel=1e-12)


def test_past_the_chamfer_the_side_face_takes_over():
    offset = 2.99e-3
    penetration, d_axial, d_offset = pointed_tooth_penetration(10e-3, offset, HALF_WIDTH, GAMMA)
    assert penetration == pytest.approx(HALF_WIDTH - offset, rel=1e-9)
    assert (d_axial, d_offset) == (0.0, -1.0)
