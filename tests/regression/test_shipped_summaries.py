"""Regression: summary.json of the shipped cases with both integrators against the values of 2026-12-23.

First taken after the package was reorganised by concept (issue 9), when every
value was checked against the summaries recorded before the move. Re-taken the
same day after the fixes of issue 10, with every change accounted for: the
detailed 2->3 shift (the blocker chamfer now follows the index direction: one
strike instead of three, 2.8 ms shorter); the stand-alone synchronizer on
RADAU5 (it now hands the integrators its forward-difference Jacobian, which
moves RADAU5's Newton path by 1e-9 to 1e-6 relative, inside its rtol; Exudyn
bitwise equal); RADAU5's 3->2 cycloidal shift (7e-9 relative: forward differences now step
away from zero, and this downshift differentiates at negative values; checked
by reverting that one line); the new key step_halvings (0 everywhere). Re-taken
on 2026-12-23: the keys added by the design studies (status, geometry,
law_coefficients, strike_count, peak_strike_speed, rise_fraction_at_shift_end,
wear_groove_uniformity) are new; two fixes of the integrators moved values,
each onto the other integrator's: Exudyn's restart at a switch into a moving
constraint target (the inverse synchronizer's phase 2 149.99001 -> 149.98978
ms, RADAU5 149.98978; friction work 98.595 -> 98.530 J, RADAU5 98.530) and
RADAU5 stepping through fully constrained phases (the two synchronizer cases'
step counts only: 252 -> 276, 83 -> 259); every other value agreed to 1e-9.
The self-energizing and Harpoon-Shift cases (Exudyn) were added. The detailed 2->3
shift was re-taken when its synchronizer got an analytic Jacobian (issue 11): Exudyn moved
by round-off (1e-11 relative on the times, 3e-9 on node loads and wear), RADAU5 took
another Newton path (6600 -> 6553 steps; synchronization 92.19737 -> 92.19494 ms, nearer
Exudyn's 92.19223; peak pin force -2.7e-5 relative); every other case agreed to 1e-9. The four
constant-speed shifts were re-taken when their flanks went onto Exudyn's compiled limit stops with a
contact-driven step (issue 11): Exudyn moved onto RADAU5 (phase I ends at 41.194 instead of 41.134
ms, RADAU5 41.195; shift and synchronization times within 2e-5, peak pin force 1.3e-5, energy
balances 4e-5 -> 2e-6 to 7e-6; 3084-3664 steps instead of 3523-4659), RADAU5 moved by 1e-7 (its
flank law is now the guide contacts' one, whose damper is not cut off at zero; 15 % more steps);
every other case agreed to 1e-9. The motor-driven 2->3 shift was re-taken when its flanks went onto
the limit stops with the cam angle as the guide's driver (issue 11): Exudyn moved onto RADAU5 (phase
I ends at 51.56334 instead of 51.56264 ms, RADAU5 51.56334; cam speed at ring contact 18.44046
instead of 18.44029 rad/s, RADAU5 18.44046; shift time +1e-6 relative, peak pin force +2e-6), RADAU5
moved by 5e-8 to 4e-7 (the flank damper is no longer cut off at zero; 7 % more steps); every other
case agreed to 1e-9. The detailed 2->3 shift on Exudyn was re-taken when its seed-000 laws went
compiled onto a copy of their six coordinates (issue 11): its times and forces moved by 1e-10 to
2e-10, the pin force sampled at ring contact by 4e-6 and the energy balance residual by 3e-6 of
itself (another Newton path: the copy's constraints); RADAU5 and every other case agreed to 1e-9.
The 13 RADAU5 gearshift entries were re-taken on 2026-12-24 when the reference's default tolerances
became the loosest the tolerance study measured accurate (simulation.reference_tolerances: rtol 1e-3
for the simple synchronizer, 1e-4 for the detailed one, from 1e-5): their times and peak pin forces
moved by at most 4.2e-5 relative, the strike counts and energy balances stayed, the steps fell from
7103-26513 to 1638-4970, and they still meet Exudyn within 7.5e-5 (shift), 9.6e-5 (synchronization)
and 1.0e-4 (peak pin force), as before; every other entry agreed to 1e-9. The 13 Exudyn gearshift
entries were re-taken the same day when the pin body got a Jacobian callback in the phases where no law
acts on it (Exudyn differentiated its linear terms numerically before): shift and synchronization times
and peak pin forces moved by 1e-12 to 5.5e-8 relative, strike counts stayed, the largest relative
changes were of small numbers (energy balance residuals up to 3e-2 of themselves, the wear of the pin's
unloaded tail nodes 1.3e-4); the other entries agreed to 1e-9. The key integrator_settings (the step or
the tolerances a run used) was added to every entry the same day; nothing else differed.
The 13 Exudyn gearshift entries were re-taken later on 2026-12-24 after two changes of the solver:
modified Newton refreshes its Jacobian at a contraction of 0.03 with guide contacts (was 0.1), and
the contact-driven step changes its step inside Exudyn's run (its generalized-alpha recursion goes
on across a change instead of restarting). The nine shifts without a contact step moved within
Newton's tolerance: times and peak pin forces by at most 1.3e-9 relative, energy balance residuals
by up to 5.4e-5 of themselves, the normalized wear by 1e-7 of its maximum. The four constant-speed
shifts (the contact-driven step): shift and synchronization times by 5e-9 to 3.5e-7 relative, peak
pin force by at most 7.2e-7, 2 % more steps (3147-3727 instead of 3084-3662), energy balance
residuals 1.2e-7 to 9.7e-6 (1.8e-6 to 7.0e-6 before), the normalized wear profiles by 1.3e-4
(groove) and 2.9e-5 (pin) of their maxima, the latter on the pin's unloaded tail nodes (1e-4 of the
maximum, 28 % of themselves); strike counts stayed; the other entries agreed to 1e-9.
The 13 Exudyn gearshift entries were re-taken on 2026-12-24 (twelfth session) when the pin body's
matrices went to Exudyn as sparse triplets (they were dense; another order of the sums): shift and
synchronization times moved by at most 1.1e-10 relative, peak pin forces by 1.2e-10, the pin force at
ring contact by 1.5e-9; step and strike counts stayed; energy balance residuals moved by up to 1.5e-2
of themselves (3->4 constant speed: 1.153e-7 -> 1.136e-7), node peak loads and wear by up to 1.4e-4
of themselves (the rattling constant-speed shifts' unloaded tail nodes); the other entries agreed to 1e-9.
The three Exudyn entries of the stand-alone synchronizer were re-taken the same session when Exudyn's
Newton refreshed with the laws' analytic Jacobian instead of their forward differences (RADAU5 keeps
these): the times moved by at most 2.5e-10 relative, the peak shift force by 1.4e-8, the 42 ns of
phase 3b by 1.1e-6 of itself (0.05 ps), the energy balance residuals by up to 6.8e-6 of themselves;
step counts stayed; the other entries agreed to 1e-9.
The 13 RADAU5 gearshift entries were re-taken on 2026-12-24 (fifteenth session) when the reference's
default velocity atol became the loosest decade the velocity study measured accurate with a tenfold
margin (simulation.MEASURED_VELOCITY_ATOL: 1e-2 m/s, from 1e-4 simple and 1e-5 detailed): shift and
synchronization times moved by at most 1.7e-4 relative, peak pin forces by 3.0e-4, node peak loads by
4.8e-4 of the largest (the unloaded tail nodes' 0.01-0.1 N against 270 N), the pin wear profile by
1.6e-5 of its maximum, energy balance residuals by up to 31 % of themselves (all below 9e-4 as before);
strike counts stayed; the steps fell from 1638-4970 to 547-1749; every other entry agreed to 1e-9.
The 18 Exudyn entries were re-taken on 2026-12-24 (seventeenth session) when a step redone from a saved
state went on from the saved generalized-alpha algorithmic accelerations instead of accelerations
consistent with the state (every event location, ramp-up and redone steady step; tests/exu_synchro/
solvers/test_restored_steps.py): shift and synchronization times moved by at most 3.3e-6 relative
(the 3->4 cycloidal shift's phase II), peak pin and shift forces by 2.8e-6, the pin force at ring
contact by 2.4e-5 (detailed 2->3), wear totals and uniformities by up to 1.8e-5, the stand-alone
synchronizer's 42 ns phase 3b by 9.5e-4 of itself (0.04 ps); step counts stayed but one (the inverse
synchronizer, 2201 -> 2200), strike counts stayed; the energy balance residuals of the nine shifts with
smooth laws fell by 6-31 % (2->3 cycloidal 8.1e-5 -> 6.3e-5); every RADAU5 entry agreed to 1e-9.
The cases
run in one subprocess with a single BLAS thread (simulate also pins one).
Tolerance 1e-9 relative: single-threaded runs are deterministic (two
recordings agreed bitwise), another CPU may still round differently, and that
grows through the event location to ~1e-12-1e-10; a changed model or law moves
these values by far more. The CPU also chooses OpenBLAS's kernels, which round
differently: with its SkylakeX kernels (an AVX-512 machine's default), 30 of
the 34 entries differed beyond 1e-9 (measured 2026-12-24: Exudyn's by
round-off, an energy balance residual of 6e-8 by 1.5e-3 of itself; RADAU5's
phase times by up to 2.6e-4, its cam work by 7.7e-4). The subprocess therefore asks OpenBLAS for its Haswell
kernels on every x86-64 machine with AVX2 (``OPENBLAS_CORETYPE``), with which 33
of the 34 entries reproduce the recording to 1e-9. Slow (about 3 minutes on 2 cores): run with
``pytest -m slow tests/regression``.

One entry does not hold to round-off across machines: RADAU5 on the detailed 2->3 shift
(:data:`KERNEL_SENSITIVE`). Its strikes and cone switches make scipy's step control take another
step sequence when anything rounds differently, and its results then move within the reference's
own accuracy (rtol 1e-4). It differs from the recording even on the Haswell kernels (what else the
recording's machine rounded differently, its numpy and scipy releases for instance, is not
recorded). Measured on 2026-12-24 (sixteenth session) on an AMD EPYC machine, with the recording's
files: on OpenBLAS's Haswell kernels 546 steps instead of 547, times within 2.4e-5 relative, peak
pin force 2.4e-5, wear total 7e-5, energy balance residual 8.7e-4 instead of 8.4e-4; on its
SkylakeX kernels (``OPENBLAS_CORETYPE=SkylakeX``) 544 steps, times within 2.7e-4 (the cone phase's
duration), peak pin force 1.25e-4, wear total 3.6e-4, residual 9.1e-4. The pin's unloaded tail
nodes (peak loads of 0.01-0.02 N against 1079 N) touch or not, so the node arrays move by up to 3 %
of their maxima. The entry is compared at :data:`SENSITIVE_TOLERANCE` on its numbers, its energy
balance residual within :data:`SENSITIVE_BALANCE` absolute (the gate is 1e-3) and its step count
within 1 %; its node arrays are left out (their totals and uniformities are compared).
The Exudyn entry of the same shift is compared to round-off, and the slow agreement tests check the
reference against Exudyn.
"""

import json
import math
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RECORDED = json.loads((Path(__file__).parent / "summaries_2026-12-23.json").read_text())
TOLERANCE = 1e-9
NOT_RESULTS = {"wall_time"}
#: entries whose step sequence the BLAS library's rounding changes (module docstring)
KERNEL_SENSITIVE = {"robotized_2to3_cycloidal_detailed.radau"}
#: their numbers: a tenth of their reference's rtol (1e-4) would be below the spread measured, ten times it
#: leaves a margin of about 4 over the largest (3.6e-4, the wear total with SkylakeX kernels)
SENSITIVE_TOLERANCE = 1e-3
#: their energy balance residual, absolute: about three times the largest spread measured (7.2e-5)
SENSITIVE_BALANCE = 2e-4
#: their per-node arrays, left out
NODE_ARRAYS = {"pin_node_peak_loads", "wear_pin", "wear_groove"}


def _differences(recorded, now, path="", sensitive=False):
    """Every place where ``now`` differs from ``recorded`` beyond the tolerance (``sensitive``: the looser rules of a
    :data:`KERNEL_SENSITIVE` entry)."""
    if isinstance(recorded, dict):
        keys = (set(recorded) | set(now)) - NOT_RESULTS - (NODE_ARRAYS if sensitive and not path else set())
        return [
            d
            for key in sorted(keys)
            for d in (
                _differences(recorded[key], now[key], f"{path}.{key}", sensitive)
                if key in recorded and key in now
                else [f"{path}.{key}: only in {'the recording' if key in recorded else 'this run'}"]
            )
        ]
    if isinstance(recorded, list):
        if len(recorded) != len(now):
            return [f"{path}: {len(now)} entries, recorded {len(recorded)}"]
        return [d for i, (a, b) in enumerate(zip(recorded, now)) for d in _differences(a, b, f"{path}[{i}]", sensitive)]
    if sensitive and path == ".energy_balance_error":
        close = abs(now - recorded) <= SENSITIVE_BALANCE
    elif sensitive and path == ".steps":
        close = abs(now - recorded) <= 0.01 * recorded
    elif isinstance(recorded, float) and isinstance(now, (int, float)):
        tolerance = SENSITIVE_TOLERANCE if sensitive else TOLERANCE
        close = math.isclose(recorded, now, rel_tol=tolerance, abs_tol=0.0) or recorded == now
    else:
        close = recorded == now
    return [] if close else [f"{path}: {now!r}, recorded {recorded!r}"]


RUN_ALL = """
import json, sys, warnings
from exu_synchro import load_case, simulate
warnings.simplefilter("ignore")
summaries = {}
for label in sys.argv[2:]:
    name, integrator = label.rsplit(".", 1)
    summaries[label] = simulate(load_case(f"{sys.argv[1]}/cases/{name}.toml"), integrator).summary()
print(json.dumps(summaries))
"""


def _has_avx2() -> bool:
    """Whether the CPU runs OpenBLAS's Haswell kernels (an x86-64 with AVX2; Linux says so in /proc/cpuinfo)."""
    try:
        return platform.machine() in ("x86_64", "AMD64") and " avx2" in Path("/proc/cpuinfo").read_text()
    except OSError:
        return False


@pytest.fixture(scope="module")
def summaries():
    """Every recorded case run now, in one subprocess with one BLAS thread."""
    environment = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    if _has_avx2():
        environment["OPENBLAS_CORETYPE"] = "Haswell"
    run = subprocess.run(
        [sys.executable, "-c", RUN_ALL, str(ROOT), *sorted(RECORDED)],
        env=environment,
        capture_output=True,
        text=True,
        check=True,
        timeout=1800,
    )
    return json.loads(run.stdout.strip().splitlines()[-1])


@pytest.mark.slow
@pytest.mark.parametrize("label", sorted(RECORDED))
def test_summary_is_as_recorded(label, summaries):
    differences = _differences(RECORDED[label], summaries[label], sensitive=label in KERNEL_SENSITIVE)
    assert not differences, "\n".join(differences[:20])


def test_the_rules_of_a_kernel_sensitive_entry_still_see_a_change():
    """The looser rules pass the spread measured across BLAS kernels and fail beyond it: a number off by 2e-3, a
    residual off by 3e-4, 2 % more steps, another strike count."""
    recorded = {"shift_time": 0.1, "energy_balance_error": 8.4e-4, "steps": 547, "strike_count": 1, "wear_pin": [1.0]}
    within = {"shift_time": 0.1 * (1 + 3.6e-4), "energy_balance_error": 9.1e-4, "steps": 544, "strike_count": 1}
    assert _differences(recorded, {**within, "wear_pin": [2.0]}, sensitive=True) == []
    assert _differences(recorded, {**within, "wear_pin": [2.0]}) != []
    for change in ({"shift_time": 0.1002}, {"energy_balance_error": 1.14e-3}, {"steps": 558}, {"strike_count": 2}):
        assert _differences(recorded, {**within, **change, "wear_pin": [1.0]}, sensitive=True) != [], change
