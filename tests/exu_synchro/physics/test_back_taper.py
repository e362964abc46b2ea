"""Back-tapered dog teeth: the pull-out force closed form against the equilibrium of the sleeve tooth."""

import math

import numpy as np
import pytest

from exu_synchro.physics import back_taper


def equilibrium_pull(flank_load, back_taper_angle, friction):
    """Axial pull [N] from the force balance of a sleeve tooth sliding out along its loaded flank.

    Axial axis +a out of mesh, circumferential +c the direction the shaft drives the sleeve tooth.
    The gear tooth's normal force N acts along n = (-sin phi, -cos phi) (into mesh and against the
    drive), friction mu N against the sliding direction t = (cos phi, -sin phi); the shaft's load
    F_t acts along +c and the fork's pull F along +a. Unknowns (N, F), a 2x2 linear system.
    """
    phi = back_taper_angle
    n = np.array([-math.sin(phi), -math.cos(phi)])
    t = np.array([math.cos(phi), -math.sin(phi)])
    matrix = np.column_stack([n - friction * t, [1.0, 0.0]])
    normal, pull = np.linalg.solve(matrix, -np.array([0.0, flank_load]))
    assert normal > 0.0  # the flank presses (a wedge that holds)
    return pull


@pytest.mark.parametrize("angle_deg", [0.0, 2.0, 5.0, 12.0])
@pytest.mark.parametrize("friction", [0.0, 0.08, 0.15])
def test_pull_out_force_is_the_equilibrium_of_the_wedge_with_friction(angle_deg, friction):
    torque, diameter = 318.0, 0.08
    closed = back_taper.pull_out_force(torque, diameter, math.radians(angle_deg), friction)
    assert closed == pytest.approx(2.0 * torque / diameter * math.tan(math.radians(angle_deg) + math.atan(friction)))
    # the independent force balance agrees to round-off
    assert closed == pytest.approx(
        equilibrium_pull(2.0 * torque / diameter, math.radians(angle_deg), friction), rel=1e-12
    )


def test_release_torque_inverts_the_pull_out_force():
    angle, friction, diameter = math.radians(3.0), 0.1, 0.08
    release = back_taper.release_torque(1200.0, diameter, angle, friction)
    assert back_taper.pull_out_force(release, diameter, angle, friction) == pytest.approx(1200.0, rel=1e-14)


def test_a_self_locking_wedge_is_refused():
    with pytest.raises(ValueError, match="never be pulled out"):
        back_taper.pull_out_force(100.0, 0.08, math.radians(80.0), 0.5)
