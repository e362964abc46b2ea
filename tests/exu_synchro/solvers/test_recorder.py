"""The recorder's multipliers, and its check of the samples for NaN and infinities.

The recorder reads the multipliers of a run of samples with the same active
constraints in one array. The columns must be those of a lookup sample by
sample, whatever the order in which a sample names its constraints. The
Exudyn path looks at the newest sample every few dozen steps, and the history
at every sample: the first sample that is not finite must be the one named,
whichever look finds it.
"""

import math

import numpy as np
import pytest

from exu_synchro.models.phases import Constraint, Phase, PhaseModel, StepState
from exu_synchro.solvers.history import IntegratorStats, Recorder, SimulationError

#: multipliers of consecutive samples: none, one, two in either order, another one, none again
SAMPLES = (
    {},
    {"a": 1.0},
    {"a": 2.0, "b": 3.0},
    {"a": 4.0, "b": 5.0},
    {"b": 6.0, "a": 7.0},
    {"b": 8.0, "a": 9.0},
    {"c": 10.0},
    {},
)


def three_constraint_model():
    rows = {"a": [1.0, 0.0, 0.0], "b": [0.0, 1.0, 0.0], "c": [0.0, 0.0, 1.0]}
    return PhaseModel(
        ["x", "y", "z"],
        np.eye(3),
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0],
        {name: Constraint(name, row) for name, row in rows.items()},
        {"p": Phase("p", (), None, ())},
        "p",
        1.0,
    )


def test_the_history_has_each_constraints_multiplier_at_every_sample():
    recorder = Recorder(three_constraint_model(), "exudyn")
    recorder.begin_phase("p", 0.0)
    velocities = np.array([1.0, -2.0, 0.5])
    for index, multipliers in enumerate(SAMPLES):
        recorder.add(StepState(0.1 * index, np.zeros(3), velocities, multipliers, "p"), integrate_power=index > 0)
    history = recorder.history(0.0, len(SAMPLES), IntegratorStats())
    for name in ("a", "b", "c"):
        assert history.multipliers[name].tolist() == [sample.get(name, 0.0) for sample in SAMPLES]
    # the constraints' power lambda (row . v), integrated by the trapezoidal rule over the samples (0.1 s apart);
    # the sum is the same up to round-off
    power = [sum(sample.get(name, 0.0) * speed for name, speed in zip("abc", velocities)) for sample in SAMPLES]
    expected = sum(0.05 * (left + right) for left, right in zip(power[:-1], power[1:]))
    assert history.supplied_work["constraints"] == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("field", ["q", "v", "multiplier"])
def test_verify_finite_names_the_first_sample_that_is_not_finite_and_drops_it(field):
    """Samples 0-4 finite, 5 and 6 with a NaN or an infinity in one field: the error names sample 5's time and
    phase, and the samples left end at sample 4; finite samples pass."""
    recorder = Recorder(three_constraint_model(), "exudyn")
    recorder.begin_phase("p", 0.0)
    for index in range(7):
        q, v, multipliers = np.zeros(3), np.ones(3), {"a": 1.0}
        bad = {5: math.nan, 6: math.inf}.get(index)
        if bad is not None:
            if field == "multiplier":
                multipliers = {"a": bad}
            else:
                (q if field == "q" else v)[1] = bad
        recorder.add(StepState(0.1 * index, q, v, multipliers, "p"))
        if index == 2:
            recorder.verify_finite()  # samples 0-2 are finite
    with pytest.raises(SimulationError, match="NaN or infinite") as failure:
        recorder.verify_finite()
    assert failure.value.phase == "p" and failure.value.time == pytest.approx(0.5)
    assert recorder.time == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])
    recorder.verify_finite()  # what is left is finite


@pytest.mark.parametrize("field", ["q", "v", "multiplier"])
def test_a_sample_not_finite_between_finite_ones_fails_the_history(field):
    """The periodic look sees the newest sample only, which is finite here; the history looks at every sample and
    names the one in the middle (sample 3 of 6), dropping it and those after it."""
    recorder = Recorder(three_constraint_model(), "exudyn")
    recorder.begin_phase("p", 0.0)
    for index in range(6):
        q, v, multipliers = np.zeros(3), np.ones(3), {"a": 1.0}
        if index == 3:
            if field == "multiplier":
                multipliers = {"a": math.inf}
            else:
                (q if field == "q" else v)[2] = math.nan
        recorder.add(StepState(0.1 * index, q, v, multipliers, "p"))
    recorder.verify_finite()  # the newest sample is finite
    with pytest.raises(SimulationError, match="NaN or infinite") as failure:
        recorder.history(0.0, 6, IntegratorStats())
    assert failure.value.phase == "p" and failure.value.time == pytest.approx(0.3)
    assert recorder.time == pytest.approx([0.0, 0.1, 0.2])
