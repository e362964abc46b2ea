r"""Main synchronization time of the generic cone synchronizer against its closed form
==================================================================================

The generic synchronizer of seed 000 (Table 1: J_g = 0.2 kg m^2, J_r = 0.004 kg m^2, cone mean
radius R_c = 0.1 m, half angle alpha = 7 deg, mu = 0.17) is run through all its phases. In the
main synchronization (phase 2) the ring is splined to the gear, so gear and ring turn together,
the sleeve turns with the output shaft at a prescribed speed, and the only torque on gear + ring
is the dry cone torque

.. math::

    (J_g + J_r) \dot\omega_r = T_c = \frac{\mu R_c F}{\sin\alpha}

which is constant for a constant shift force ``F`` and a pure Coulomb law (``|mu_d| = mu``
while sliding). The slip ``omega_s - omega_r`` therefore falls linearly to zero and the main
synchronization lasts

.. math::

    t_2 = \frac{(J_g + J_r)\, |\Delta\omega| \sin\alpha}{\mu R_c F}

with ``Delta omega`` the slip when phase 2 starts. The slip at that instant is read from the
simulation: the viscous and mixed film of phases 1a-1e has already dragged the gear a little
(it enters phase 2 at about 293 rpm of slip instead of the nominal 1000 - 700 = 300 rpm), and
the closed form maps that entry state to the duration.

Tolerances
----------
* ``t_2`` as written: 2e-4 relative. The run declares the cone synchronized when the slip
  falls to ``synchronized_speed_rpm`` = 0.02 rpm, not at exactly zero, so the simulated phase
  ends early by 0.02 / 293 = 6.8e-5 of its duration; 2e-4 covers that with margin, while a
  wrong inertia (J_r omitted: 2 %), angle or friction law is off by far more.
* the same closed form stopped at the 0.02 rpm tolerance, ``(J_g + J_r)(|Delta omega| -
  omega_tol) sin(alpha) / (mu R_c F)``: 1e-6 relative. The slip is linear in time, so the
  generalized-alpha steps integrate it exactly and only the event location remains, which
  brackets the crossing to 1e-7 s (the integrator's ``event_time_tolerance``), i.e. 7e-7 of
  the 0.15 s phase.

Run from the repository root::

    python examples/closed_form_synchronization.py
"""

import math
import tomllib
import warnings

import numpy as np

from exu_synchro import simulate
from exu_synchro.cases import ConeWedgingWarning, parse_case
from exu_synchro.comparison import SHIPPED_CASES

CASE_FILE = SHIPPED_CASES / "generic_synchronizer.toml"
SHIFT_FORCE_N = 300.0
TOLERANCE = 2e-4  # the 0.02 rpm synchronized-speed tolerance of a ~293 rpm slip, see above
TOLERANCE_AT_EVENT = 1e-6  # event bracket 1e-7 s of a 0.15 s phase, see above


def build_case():
    """Load the shipped generic synchronizer and edit it in memory so that the closed form is exact.

    Returns
    -------
    SynchronizerCase
        The validated case (SI attributes, e.g. ``case.cone.half_angle`` in rad).
    """
    with CASE_FILE.open("rb") as handle:
        data = tomllib.load(handle)
    # Problem B (already the shipped choice, set here so the example does not depend on it):
    # phase 2 is driven by the shift force and the cone friction. Problem C would prescribe the
    # slip ramp instead, and problem A would let the sleeve move freely in the other phases.
    data["control"]["problem"] = "B"
    # A constant shift force from t = 0 instead of the shipped 8 kN/s ramp to 300 N: the closed
    # form assumes F constant over phase 2.
    data["shift_force"] = {"time_ms": [0.0], "force_N": [SHIFT_FORCE_N]}
    # Pure Coulomb friction (regularization speed 0): mu_d = mu sign(slip), so the cone torque
    # does not fade in the last fraction of an rpm as the regularized law of seed 003 eq. 21 does.
    data["cone"]["regularization_speed_rpm"] = 0.0
    # No splash (oil churning) torque on any body: the cone torque is the only torque on
    # gear + ring in phase 2.
    for body in ("sleeve", "ring", "gear"):
        data[body]["splash_coefficient_Nms"] = 0.0
    with warnings.catch_warnings():
        # The seed's Table 1 cone wedges (mu = 0.17 >= tan 7 deg = 0.123); the shipped file
        # allows it for fidelity, and the warning says so. It does not affect phase 2.
        warnings.simplefilter("ignore", ConeWedgingWarning)
        return parse_case(data)


def main():
    """Run the edited case, compare phase 2 with the closed form, exit non-zero above tolerance."""
    case = build_case()
    result = simulate(case)

    phase_2 = next(p for p in result.phases if p.name == "2")
    entry = np.flatnonzero(result["phase"] == "2")[0]  # first sample of phase 2
    slip = abs(result["omega_s"][entry] - result["omega_r"][entry])  # |Delta omega| [rad/s]

    inertia = case.gear.inertia + case.ring.inertia
    cone = case.cone
    cone_torque = cone.friction_coefficient * cone.mean_radius * SHIFT_FORCE_N / math.sin(cone.half_angle)
    closed_form = inertia * slip / cone_torque
    closed_form_at_event = inertia * (slip - cone.synchronized_speed) / cone_torque

    error = abs(phase_2.duration - closed_form) / closed_form
    error_at_event = abs(phase_2.duration - closed_form_at_event) / closed_form_at_event

    rpm = 30.0 / math.pi
    print(f"slip at the start of phase 2     : {slip * rpm:.3f} rpm (nominal 300 rpm)")
    print(f"phase 2 ended by                 : {phase_2.end_event!r}")
    print(f"simulated t_2                    : {phase_2.duration * 1e3:.6f} ms")
    print(f"closed form (J_g+J_r)|dw|sin(a)/(mu R_c F): {closed_form * 1e3:.6f} ms")
    print(f"relative error: {error:.3e} (tolerance {TOLERANCE:.0e})")
    print(f"closed form to the 0.02 rpm event: {closed_form_at_event * 1e3:.6f} ms")
    print(f"relative error at the event: {error_at_event:.3e} (tolerance {TOLERANCE_AT_EVENT:.0e})")

    if phase_2.end_event != "synchronized":
        raise SystemExit(f"phase 2 did not end by synchronization: {phase_2.end_event!r}")
    if error > TOLERANCE or error_at_event > TOLERANCE_AT_EVENT:
        raise SystemExit("FAILED: the simulated synchronization time does not match the closed form")
    print("OK")


if __name__ == "__main__":
    main()
