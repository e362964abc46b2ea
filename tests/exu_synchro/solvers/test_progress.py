"""Both integrators report the simulated time of a long run through a throttled ``progress(t, end_time)``."""

import time

import numpy as np
import pytest

from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers import integrate
from exu_synchro.solvers.progress import throttled

END_TIME, STOP_AT = 1.0, 0.05


def _falling_mass() -> PhaseModel:
    """A unit mass under a unit force, one phase that ends at ``STOP_AT`` (the time limit is ``END_TIME``)."""
    phases = {
        "fall": Phase("fall", (), lambda t, q, v: np.array([1.0]), (Event("stop", lambda s: s.t - STOP_AT, None),))
    }
    return PhaseModel(["x"], np.eye(1), [0.0], [0.0], {}, phases, "fall", END_TIME)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
def test_every_accepted_step_reports_its_time_when_not_throttled(integrator, monkeypatch):
    monkeypatch.setattr("exu_synchro.solvers.progress.PROGRESS_INTERVAL", 0.0)
    reports = []
    history = integrate(_falling_mass(), integrator, progress=lambda t, end: reports.append((t, end)))
    times = np.array([t for t, _ in reports])
    assert {end for _, end in reports} == {END_TIME}
    assert len(times) >= 10 and np.all(np.diff(times) > 0) and times[0] >= 0.0
    assert times[-1] == pytest.approx(STOP_AT, abs=2e-3)  # up to the end of the run (RADAU5: its last step's end)
    assert history.time[-1] == pytest.approx(STOP_AT, abs=1e-6)


def test_the_throttle_calls_at_most_once_per_interval():
    calls, interval, duration = [], 0.02, 0.2
    tick = throttled(lambda t, end: calls.append(time.perf_counter()), 5.0, interval)
    start = time.perf_counter()
    ticks = 0
    while time.perf_counter() - start < duration:
        tick(1.0)
        ticks += 1
    assert ticks > 100 * len(calls)  # most ticks are one clock read
    assert 3 <= len(calls) <= duration / interval and np.all(np.diff(calls) > 0.9 * interval)
    assert throttled(None, 5.0) is None  # no progress: the integrators call nothing
