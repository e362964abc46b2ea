"""The IMPACT law of the Harpoon-Shift (seed 002 eqs. 25-27): one collision against its restitution closed forms."""

import math

import numpy as np
import pytest

from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.physics.impact_contact import (
    cubic_step,
    hunt_crossley_restitution,
    impact_force,
    step_damping_restitution_light,
    undamped_peak_penetration,
)
from exu_synchro.solvers import SolverSettings, integrate

#: assumed: a 1 kg body at 1 m/s on a Hertz-like contact (n = 1.5) of 1e5 N/m^1.5: a 20 ms collision
MASS, SPEED, STIFFNESS, EXPONENT = 1.0, 1.0, 1e5, 1.5


def _collision(law, damping, full_penetration, integrator, **options):
    """A body approaching a wall at SPEED from 1 mm away; returns its exit speed / approach speed."""

    def force(t, q, v):
        return np.array(
            [-impact_force(float(q[0]), float(v[0]), STIFFNESS, EXPONENT, damping, full_penetration, law)[0]]
        )

    def jacobian(t, q, v):
        _, d_q, d_v = impact_force(float(q[0]), float(v[0]), STIFFNESS, EXPONENT, damping, full_penetration, law)
        return np.array([[-d_q]]), np.array([[-d_v]])

    phases = {
        "approach": Phase("approach", (), force, (Event("touch", lambda s: s.q[0], "contact"),), jacobian=jacobian),
        "contact": Phase(
            "contact", (), force, (Event("left", lambda s: -s.q[0], None, check_at_entry=False),), jacobian=jacobian
        ),
    }
    model = PhaseModel(("q",), np.eye(1) * MASS, [-1e-3], [SPEED], {}, phases, "approach", 0.1)
    history = integrate(model, integrator, **options)
    return -history.velocities[-1, 0] / SPEED, history


def test_the_force_is_continuous_at_touch_and_its_slopes_are_the_derivatives():
    # the step damping starts from zero: no force jump at first touch even when approaching fast
    assert impact_force(0.0, 5.0, STIFFNESS, EXPONENT, 100.0, 1e-4)[0] == 0.0
    assert impact_force(1e-9, 5.0, STIFFNESS, EXPONENT, 100.0, 1e-4)[0] < 1e-6
    for law in ("step", "hunt_crossley"):
        q, v, h = 3e-5, -0.4, 1e-10
        force, d_q, d_v = impact_force(q, v, STIFFNESS, EXPONENT, 100.0, 1e-4, law)
        # central differences: exact to O(h^2) relative 1e-6 for these smooth parts
        assert d_q == pytest.approx(
            (
                impact_force(q + h, v, STIFFNESS, EXPONENT, 100.0, 1e-4, law)[0]
                - impact_force(q - h, v, STIFFNESS, EXPONENT, 100.0, 1e-4, law)[0]
            )
            / (2 * h),
            rel=1e-5,
        )
        assert d_v == pytest.approx(
            (impact_force(q, v + 1e-6, STIFFNESS, EXPONENT, 100.0, 1e-4, law)[0] - force) / 1e-6, rel=1e-6
        )
    # the array path gives the scalar path's values
    arrays = impact_force(np.array([3e-5, -1e-5]), np.array([-0.4, 1.0]), STIFFNESS, EXPONENT, 100.0, 1e-4)
    assert arrays[0][0] == pytest.approx(impact_force(3e-5, -0.4, STIFFNESS, EXPONENT, 100.0, 1e-4)[0], rel=1e-14)
    assert arrays[0][1] == 0.0
    assert cubic_step(2e-4, 1e-4)[0] == 1.0 and cubic_step(5e-5, 1e-4)[0] == 0.5


def test_hunt_crossley_restitution_solves_its_energy_integral():
    # e -> 1 without damping; first-order expansion e = 1 - 2/3 alpha v0 for small alpha v0 (Hunt and Crossley)
    assert hunt_crossley_restitution(1.0, STIFFNESS, 0.0) == 1.0
    assert 1.0 - hunt_crossley_restitution(1.0, STIFFNESS, 1e-4) == pytest.approx(2.0 / 3.0 * 1e-4, rel=1e-3)


@pytest.mark.parametrize(
    "integrator, options, tolerance",
    [
        # measured: RADAU5 at rtol 1e-9 3e-10, Exudyn at 10 us (2000 steps a collision) 4e-8; 30x margins
        ("radau", {"rtol": 1e-9, "atol": 1e-12}, 1e-8),
        ("exudyn", {"settings": SolverSettings(step_size=1e-5, spectral_radius=1.0)}, 1e-6),
    ],
)
def test_one_hunt_crossley_collision_meets_the_exact_restitution(integrator, options, tolerance):
    damping_factor = 0.3  # s/m: lambda = 0.3 K, e about 0.82 at 1 m/s
    expected = hunt_crossley_restitution(SPEED, STIFFNESS, damping_factor)
    restitution, _ = _collision("hunt_crossley", damping_factor * STIFFNESS, 1.0, integrator, **options)
    assert 0.75 < expected < 0.9
    assert restitution == pytest.approx(expected, abs=tolerance)


def test_one_light_step_damping_collision_meets_the_first_order_restitution():
    peak = undamped_peak_penetration(SPEED, MASS, STIFFNESS, EXPONENT)
    full = 0.5 * peak  # the damping reaches c_max halfway: both parts of the step are exercised
    damping = 0.5  # N s/m: about 0.6 % of the speed lost, a first-order (light) case
    expected = step_damping_restitution_light(SPEED, MASS, STIFFNESS, EXPONENT, damping, full)
    restitution, _ = _collision("step", damping, full, "radau", rtol=1e-9, atol=1e-12)
    assert 0.99 < expected < 0.999
    # the closed form is first order in c_max: its relative error in the loss 1 - e is of the order of the
    # loss itself (measured: 2.6 % at a 2.5 % loss, see below); 1.5 % of 1 - e at this 0.6 % loss
    assert 1.0 - restitution == pytest.approx(1.0 - expected, rel=0.015)
    heavier = step_damping_restitution_light(SPEED, MASS, STIFFNESS, EXPONENT, 4 * damping, full)
    restitution_heavier, _ = _collision("step", 4 * damping, full, "radau", rtol=1e-9, atol=1e-12)
    assert 1.0 - restitution_heavier == pytest.approx(1.0 - heavier, rel=0.04)
    assert math.isclose(step_damping_restitution_light(SPEED, MASS, STIFFNESS, EXPONENT, 0.0, full), 1.0)
