"""The recorder's multipliers: one column per constraint, from samples whose active constraints change.

The recorder reads the multipliers of a run of samples with the same active
constraints in one array. The columns must be those of a lookup sample by
sample, whatever the order in which a sample names its constraints.
"""

import numpy as np
import pytest

from exu_synchro.models.phases import Constraint, Phase, PhaseModel, StepState
from exu_synchro.solvers.history import IntegratorStats, Recorder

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
