"""The contact-driven step (solvers/contact_steps.py) against closed-form strikes and against a fixed fine step.

A mass ``m`` runs in a fixed guide of clearance ``c`` between two undamped flanks of stiffness ``k``. From the
centre at speed ``v0`` it meets a flank after ``(c/2) / v0``, stays in contact for half a period of the flank
spring, ``pi sqrt(m/k)``, and leaves at ``-v0`` (no damping: no loss); then it crosses the clearance in ``c / v0``.
So the contact changes of state at known times, and between them the mass flies freely, where generalized-alpha
is exact at any step: the steady step may be long there, and every change must be stepped at the contact step.
"""

import dataclasses
import math

import numpy as np
import pytest

from exu_synchro.models.guide_contacts import GuideContacts
from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers import SolverSettings, integrate

MASS, STIFFNESS, BACKLASH, SPEED = 0.01, 1e6, 1e-4, 0.1
CONTACT_TIME = math.pi * math.sqrt(MASS / STIFFNESS)  # 0.314 ms
FLIGHT_TIME = BACKLASH / SPEED  # 1 ms across the clearance
CONTACT_STEP, STEADY_STEP = CONTACT_TIME / 50.0, 1e-4


def fixed_guide(t, ops=None):
    return 0.0 * t, 0.0 * t, 0.0 * t


def bouncing_model(end_time, force=None):
    contacts = GuideContacts((0,), (STIFFNESS,), (0.0,), BACKLASH, fixed_guide)
    phases = {"run": Phase("run", (), force, (Event("end", lambda s: s.t - end_time, None),))}
    return PhaseModel(["x"], [[MASS]], [0.0], [SPEED], {}, phases, "run", 2.0 * end_time, contacts=(contacts,))


def run(model, contact_step):
    step = CONTACT_STEP if contact_step is None else STEADY_STEP
    settings = SolverSettings(step_size=step, contact_step_size=contact_step, ramp_up_halvings=0)
    return integrate(model, "exudyn", settings=settings)


def contact_changes(history):
    """Times of the changes of contact state (linear between the samples around each), and whether it closed."""
    depth = np.abs(history.positions[:, 0]) - BACKLASH / 2
    touching = depth > 0.0
    after = np.flatnonzero(touching[1:] != touching[:-1]) + 1
    fraction = depth[after - 1] / (depth[after - 1] - depth[after])
    times = history.time[after - 1] + fraction * (history.time[after] - history.time[after - 1])
    return times, touching[after]


def analytic_changes(count):
    """Closing and opening times of the first ``count`` changes: centre -> flank, then flank to flank."""
    times, t = [], 0.5 * FLIGHT_TIME
    while len(times) < count:
        times += [t, t + CONTACT_TIME]
        t += CONTACT_TIME + FLIGHT_TIME
    return np.array(times[:count])


def test_strikes_are_stepped_at_the_contact_step_and_flights_at_the_steady_step():
    end_time = 12e-3
    adaptive = run(bouncing_model(end_time), CONTACT_STEP)
    fixed = run(bouncing_model(end_time), None)
    times, closing = contact_changes(adaptive)
    expected = analytic_changes(times.size)
    assert times.size >= 16 and np.all(closing[::2]) and not np.any(closing[1::2])
    # every change when it comes at the contact step throughout (measured: within 0.011 contact steps), and both
    # at the closed-form time within the integrator's own phase error, which grows by ~0.013 contact steps a
    # contact (generalized-alpha at 50 steps per contact; measured 0.23 at the 18th change)
    np.testing.assert_allclose(times, contact_changes(fixed)[0], rtol=0.0, atol=2e-2 * CONTACT_STEP)
    np.testing.assert_allclose(times, expected, rtol=0.0, atol=0.3 * CONTACT_STEP)
    free = np.abs(adaptive.positions[:, 0]) < 0.25 * BACKLASH
    np.testing.assert_allclose(np.abs(adaptive.velocities[free, 0]), SPEED, rtol=2e-3)
    # each flight at the steady step but for the two steady steps before a closure and after an opening
    # (contact_steps.HORIZON_STEPS, HOLD_STEPS): measured 52 steady steps, 1128 steps against 1913
    flights = end_time / (FLIGHT_TIME + CONTACT_TIME)
    assert adaptive.stats.steady_steps >= 0.8 * flights * (FLIGHT_TIME - 4 * STEADY_STEP) / STEADY_STEP
    assert adaptive.steps < fixed.steps / 1.5
    assert adaptive.stats.redone_steps == 0  # the linear prediction sees every closure of a free flight coming


def test_a_steady_step_that_ends_in_contact_is_redone_at_the_contact_step():
    """A force switched on at ``t_kick`` throws the resting mass across the clearance within one steady step."""
    t_kick, acceleration = 2.55e-3, 2e5  # half the clearance in 22 us, a fifth of a steady step

    def kick(t, q, v):
        return np.array([MASS * acceleration if t >= t_kick else 0.0])

    model = bouncing_model(3e-3, kick)
    model.initial_velocities[:] = 0.0
    history = run(model, CONTACT_STEP)
    assert history.stats.redone_steps >= 1
    closing_time = t_kick + math.sqrt(BACKLASH / acceleration)
    times, closing = contact_changes(history)
    # the kick acts from the end of the contact step that holds ``t_kick``: its closure is known to that step
    assert closing[0] and times[0] == pytest.approx(closing_time, abs=CONTACT_STEP)


@pytest.mark.parametrize("declared", [True, False])
def test_a_phase_force_contact_is_stepped_at_the_contact_step_while_it_touches(declared):
    """A wall of its own (a Python force, as compliant dog teeth) inside the guide's clearance, declared as the
    phase's ``contact_gaps`` or not. Declared, its whole contact (half a period of the wall spring, 0.31 ms) is
    stepped at the contact step (measured 50 steps) and the bounce keeps the speed (no damping: measured 2e-5);
    undeclared, the step goes back to the steady one inside the contact (measured: 9 contact steps, then 2
    steady ones) and the rebound speed is off by 6.4 %."""
    wall = 0.25 * BACKLASH

    def wall_force(t, q, v):
        return np.array([-STIFFNESS * max(q[0] - wall, 0.0)])

    def wall_gaps(t, q, v):
        return [(float(q[0]) - wall, float(v[0]))]

    end_time = wall / SPEED + 2.0 * CONTACT_TIME
    contacts = GuideContacts((0,), (STIFFNESS,), (0.0,), BACKLASH, fixed_guide)
    phase = Phase("run", (), wall_force, (Event("end", lambda s: s.t - end_time, None),))
    if declared:
        phase = Phase(phase.name, (), wall_force, phase.events, contact_gaps=wall_gaps)
    model = PhaseModel(["x"], [[MASS]], [0.0], [SPEED], {}, {"run": phase}, "run", 2.0 * end_time, contacts=(contacts,))
    history = run(model, CONTACT_STEP)
    in_contact = history.positions[1:, 0] > wall
    steps = np.diff(history.time)[in_contact]
    rebound = history.velocities[-1, 0]
    if declared:
        assert in_contact.sum() >= 40 and np.all(steps <= CONTACT_STEP * (1 + 1e-9))
        assert rebound == pytest.approx(-SPEED, rel=1e-3)
    else:
        assert np.any(steps > 1.5 * CONTACT_STEP)
        assert abs(rebound / -SPEED - 1.0) > 0.03


def test_without_guide_contacts_or_a_contact_step_the_step_is_fixed():
    history = run(bouncing_model(3e-3), STEADY_STEP * 2.0)  # not below the step: never taken
    assert history.stats.contact_step_size is None and history.stats.steady_steps == 0
    assert np.allclose(np.diff(history.time), STEADY_STEP, rtol=1e-9)


def test_the_contact_step_is_taken_only_in_the_phases_named():
    """``contact_step_phases``: the bouncing mass switches phase half way; only the first takes the contact step.

    The second phase is the same motion (no constraint, no force): its strikes are stepped at the steady step,
    every step of it the steady one, while the first phase has its strikes at the contact step.
    """
    end_time, switch_time = 12e-3, 6e-3
    model = bouncing_model(end_time)
    first = Phase("first", (), None, (Event("half way", lambda s: s.t - switch_time, "second"),))
    second = Phase("second", (), None, (Event("end", lambda s: s.t - end_time, None),))
    model = dataclasses.replace(model, phases={"first": first, "second": second}, initial_phase="first")
    settings = SolverSettings(
        step_size=STEADY_STEP, contact_step_size=CONTACT_STEP, ramp_up_halvings=0, contact_step_phases=("first",)
    )
    history = integrate(model, "exudyn", settings=settings)
    steps, ends = np.diff(history.time), history.time[1:]
    in_first = ends <= switch_time + 1e-12
    assert np.sum(np.isclose(steps[in_first], CONTACT_STEP, rtol=1e-6)) >= 100
    # the second phase: steady steps but for the located end event's last one
    assert np.allclose(steps[~in_first][:-1], STEADY_STEP, rtol=1e-6)
    assert len(contact_changes(history)[0]) >= 16  # the mass still strikes in the second phase
    with pytest.raises(ValueError, match=r"contact_step_phases: \['third'\] are not phases of the model"):
        integrate(model, "exudyn", settings=dataclasses.replace(settings, contact_step_phases=("first", "third")))


def test_halving_the_settings_halves_both_steps():
    settings = SolverSettings(step_size=1e-4, contact_step_size=2e-5).halved(2)
    assert settings.step_size == pytest.approx(2.5e-5) and settings.contact_step_size == pytest.approx(5e-6)
    assert SolverSettings(step_size=1e-4).halved(1).contact_step_size is None


def test_a_change_of_step_keeps_the_time_grid_of_a_run_started_there():
    """The step changes inside Exudyn's run (ExudynSystem.change_step): the end of the ``k``-th step after a change
    at ``t0`` is ``t0 + k h`` to the last bit, as in a run started at ``t0`` (Exudyn's fixed step computes its
    times from the step index); no step grows back to the run's first step on its own (Exudyn sets the largest
    step after ten easy steps)."""
    history = run(bouncing_model(12e-3), CONTACT_STEP)
    times = history.time[:-1]  # the last sample is the located end event
    steps = np.diff(times)
    fine = np.isclose(steps, CONTACT_STEP, rtol=1e-6)
    assert np.all(fine | np.isclose(steps, STEADY_STEP, rtol=1e-6))
    changes = np.flatnonzero(fine[1:] != fine[:-1]) + 1
    assert changes.size >= 16
    for start, stop in zip(np.r_[0, changes], np.r_[changes, steps.size]):
        h = CONTACT_STEP if fine[start] else STEADY_STEP
        expected = [k * h + times[start] for k in range(1, stop - start + 1)]
        assert times[start + 1 : stop + 1].tolist() == expected
