"""A force of time alone (models.phases.TimeLoad) on both integrators, against the closed form.

A free mass ``m`` at rest is pushed by ``F = a t`` in a first phase until ``t_1``, then flies freely: in the
push ``x = a t^3 / (6 m)``, ``x' = a t^2 / (2 m)``; afterwards ``x' = a t_1^2 / (2 m)``. The load's booked work is
the kinetic energy at ``t_1``, ``m x'(t_1)^2 / 2``, and nothing in the flight (the load acts in its phases only).
On the Exudyn path the law is a compiled coordinate load, switched on and off with the phases.
"""

import numpy as np
import pytest

from exu_synchro.models.phases import Event, Phase, PhaseModel, TimeLoad
from exu_synchro.solvers import SolverSettings, integrate

MASS, RATE, PUSH_END, END = 2.0, 400.0, 0.02, 0.03  # kg, N/s, s, s


def pushed_mass():
    load = TimeLoad(0, lambda t, ops: RATE * t, ("pushed",), "push")
    phases = {
        "pushed": Phase("pushed", (), None, (Event("released", lambda s: s.t - PUSH_END, "free"),)),
        "free": Phase("free", (), None, (Event("done", lambda s: s.t - END, None),)),
    }
    return PhaseModel(["x"], [[MASS]], [0.0], [0.0], {}, phases, "pushed", 1.0, time_loads=(load,))


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_a_time_load_pushes_in_its_phase_only_as_the_closed_form(integrator):
    options = {"settings": SolverSettings(step_size=1e-4)} if integrator == "exudyn" else {}
    history = integrate(pushed_mass(), integrator, **options)
    t, x, v = history.time, history.positions[:, 0], history.velocities[:, 0]
    pushed = t <= PUSH_END
    speed_at_release = RATE * PUSH_END**2 / (2.0 * MASS)
    # scale: x(t_1) = 1.33 mm, x'(t_1) = 0.04 m/s; generalized-alpha at 0.1 ms is off by 3.4e-9 m and 7.6e-9 m/s
    # (measured; RADAU5 by round-off), so a tenth of the load's effect over one step fails
    np.testing.assert_allclose(x[pushed], RATE * t[pushed] ** 3 / (6.0 * MASS), rtol=0.0, atol=1e-8)
    np.testing.assert_allclose(v[pushed], RATE * t[pushed] ** 2 / (2.0 * MASS), rtol=0.0, atol=1e-7)
    # no load in the flight: the speed stays (measured 1.9e-7 relative on Exudyn)
    np.testing.assert_allclose(v[~pushed], speed_at_release, rtol=1e-6)
    # the booked work is the kinetic energy it gave; the trapezoidal integral of the cubic power is off by 2.5e-5
    assert history.supplied_work["push"] == pytest.approx(0.5 * MASS * speed_at_release**2, rel=1e-4)
