"""Shared checks of the cam_fem tests."""

import numpy as np
import pytest


@pytest.fixture(scope="session")
def assert_derivatives_of_the_lift():
    """Return ``check(law, beta, floor=0.0)``: velocity, acceleration and jerk are the lift's derivatives.

    Central differences with the step 1e-5 beta: truncation ~ (1e-5)^2 y''' ~ 1e-10 of the
    peak, round-off ~ 1e-16 / 1e-5 = 1e-11; tolerance 1e-6 of the peak of each derivative
    (at least ``floor``, for a law whose derivative vanishes). The points stay two steps
    away from the rise ends, where the derivatives may jump.
    """

    def check(law, beta, floor=0.0):
        step = 1e-5 * beta
        theta = np.linspace(0.001, 0.999, 997) * beta
        pairs = [(law.lift, law.velocity), (law.velocity, law.acceleration), (law.acceleration, law.jerk)]
        for f, df in pairs:
            numeric = (f(theta + step) - f(theta - step)) / (2 * step)
            exact = df(theta)
            assert np.abs(numeric - exact).max() <= 1e-6 * max(np.abs(exact).max(), floor)

    return check
