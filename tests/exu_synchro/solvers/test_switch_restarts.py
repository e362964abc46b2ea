"""Phase switches into moving constraints, and phases without a free coordinate, on both integrators.

Closed forms: a mass ``m_x`` tied by a spring ``k`` to a free mass ``m_y``
is driven from rest by a constraint whose target accelerates uniformly,
``x = A tau^2 / 2`` (``tau`` the time since the switch), so ``x' = A tau``
exactly and the constraint force is ``lambda = m_x A + k (x - y)``. A single
coordinate driven at a constant rate through a narrow travel window
(an event that rises and falls again) must end its phase at the window's
first edge.
"""

import numpy as np
import pytest

from exu_synchro.models.phases import Constraint, Event, Phase, PhaseModel, constant_rate
from exu_synchro.solvers import integrate

MASS_X, MASS_Y, SPRING, ACCELERATION, SWITCH, END = 2.0, 1.0, 1.0e4, 3.0, 0.01, 0.03


def uniform_acceleration(t, t_activation, value_at_activation):
    tau = t - t_activation
    return value_at_activation + 0.5 * ACCELERATION * tau**2, ACCELERATION * tau, ACCELERATION


def driven_pair_model():
    phases = {
        "rest": Phase("rest", (), None, (Event("switch", lambda s: s.t - SWITCH, "driven"),)),
        "driven": Phase("driven", ("drive",), None, (Event("done", lambda s: s.t - END, None),)),
    }
    stiffness = SPRING * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return PhaseModel(
        ["x", "y"],
        np.diag([MASS_X, MASS_Y]),
        [0.0, 0.0],
        [0.0, 0.0],
        {"drive": Constraint("drive", [1.0, 0.0], uniform_acceleration)},
        phases,
        "rest",
        1.0,
        stiffness_matrix=stiffness,
    )


# generalized-alpha restarted from accelerations without the target's A carries a velocity error of order
# h A along the constraint (measured: 2.9e-6 m/s of 6e-2 over the 20 ms); with them it is exact to the
# Newton tolerance. RADAU5 integrates the reduced ODE, whose constrained part is the target itself.
@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_a_switch_into_an_accelerating_target_starts_from_its_acceleration(integrator):
    history = integrate(driven_pair_model(), integrator)
    driven = history.phase_index == 1
    tau = history.time[driven] - SWITCH
    assert history.velocities[driven, 0] == pytest.approx(ACCELERATION * tau, abs=1e-9)
    x, y = history.positions[driven].T
    expected = MASS_X * ACCELERATION + SPRING * (x - y)
    # the constraint force is m_x A plus the spring's pull on x, to 1e-6 of its range (Newton tolerance)
    assert history.multipliers["drive"][driven] == pytest.approx(expected, abs=1e-6 * np.ptp(expected))


def window_model():
    """One coordinate driven at 1 m/s; the phase ends on entering the window 0.49 < x < 0.51."""

    def in_window(state):
        return 0.01**2 - (state.q[0] - 0.5) ** 2

    phases = {
        "driven": Phase("driven", ("drive",), None, (Event("window", in_window, "coast"),)),
        "coast": Phase("coast", (), None, (Event("done", lambda s: s.t - 0.6, None),)),
    }
    constraints = {"drive": Constraint("drive", [1.0], constant_rate(1.0))}
    return PhaseModel(["x"], np.eye(1), [0.0], [1.0], constraints, phases, "driven", 2.0)


# the window is entered at 0.49 s: Exudyn's bracket is 1e-7 s (positions exact on the constraint),
# RADAU5's root of the event function is exact to round-off of the time
@pytest.mark.parametrize("integrator, tolerance", [("exudyn", 2e-7), ("radau", 1e-9)])
def test_a_phase_without_free_coordinates_locates_its_events(integrator, tolerance):
    history = integrate(window_model(), integrator)
    assert [p.name for p in history.phases] == ["driven", "coast"]
    assert history.phases[0].end == pytest.approx(0.49, abs=tolerance)
    # the phase is sampled on the output grid like any other, not only at its ends
    assert np.sum(history.phase_index == 0) > 100
    assert history.positions[-1, 0] == pytest.approx(0.6, abs=1e-6)
