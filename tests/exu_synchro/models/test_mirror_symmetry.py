"""Mirror symmetry: a synchronizer with every speed negated is the same synchronizer seen from the other side.

Negating the sleeve, ring and gear speeds turns the index direction
``d = sign(omega_s - omega_g)`` around; the blocker and engaging chamfers must
then turn the ring and gear the other way, so every duration, force and
energy is unchanged and every speed and angle changes sign. The forward
differences step away from zero, so the mirrored run follows the mirrored
Newton iterates: the two runs agree to round-off. The tolerance, 1e-9
relative, is far below the event-location tolerance (1e-7 s), so a direction
error anywhere in the phase machine (one that shifts an event by a single
step) fails the test. A phase duration also passes within 1 ps: the 37 ns of
phase 3b is the difference of two switch times near 50 ms, and on OpenBLAS's
SkylakeX kernels (an AVX-512 machine's default) RADAU5's mirrored run put it
3.7e-14 s (1.0e-9 of itself) from the original's, while on its Haswell
kernels the two agree within 1e-9 of it (measured 2026-12-24).
"""

import math
import warnings

import numpy as np
import pytest

from exu_synchro import simulate
from exu_synchro.cases import parse_case

SHIPPED = ["generic_synchronizer", "generic_synchronizer_force_control", "generic_synchronizer_inverse"]
#: relative agreement of mirrored runs (see the module docstring)
RELATIVE = 1e-9
#: energy_balance_error is a residual over the work done: compared absolutely (round-off of the sums)
BALANCE_ABSOLUTE = 1e-9
#: phase durations [ms] also agree within 1 ps (see the module docstring)
DURATION_ABSOLUTE_MS = 1e-9


def _mirrored(data):
    data["sleeve"]["speed_rpm"] *= -1.0
    data["ring"]["initial_speed_rpm"] *= -1.0
    data["gear"]["speed_rpm"] *= -1.0
    return data


def _leaves(value, path=""):
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _leaves(item, f"{path}.{key}")
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _leaves(item, f"{path}[{index}]")
    else:
        yield path, value


def _simulate(data, integrator):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the seed's Table 1 cone wedges; the warning is tested elsewhere
        return simulate(parse_case(data), integrator)


@pytest.mark.parametrize("integrator", ["exudyn", "radau"])
@pytest.mark.parametrize("name", SHIPPED)
def test_negated_speeds_give_the_same_shift(case_data, name, integrator):
    original = _simulate(case_data(name), integrator)
    mirror = _simulate(_mirrored(case_data(name)), integrator)
    assert [phase.name for phase in mirror.phases] == [phase.name for phase in original.phases]
    mirrored_leaves = dict(_leaves(mirror.summary()))
    compared = 0
    for path, value in _leaves(original.summary()):
        other = mirrored_leaves[path]
        if "wall_time" in path or path in (".case", ".description"):
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            assert other == value, path
        elif path == ".energy_balance_error":
            assert other == pytest.approx(value, abs=BALANCE_ABSOLUTE), path
        elif path.startswith(".phase_durations_ms."):
            assert other == pytest.approx(value, rel=RELATIVE, abs=DURATION_ABSOLUTE_MS), path
            compared += 1
        else:
            assert abs(other) == pytest.approx(abs(value), rel=RELATIVE, abs=1e-300), path
            compared += 1
    assert compared > 20  # durations, forces, energies: the summary was really compared
    # the speeds change sign sample by sample
    np.testing.assert_allclose(mirror["omega_g"], -original["omega_g"], rtol=RELATIVE, atol=1e-12)
    assert math.copysign(1.0, original["omega_s"][0]) == -math.copysign(1.0, mirror["omega_s"][0])
