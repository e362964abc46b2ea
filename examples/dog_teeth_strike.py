r"""One dog-teeth strike: the impulse law against the hand solution
===============================================================

After synchronization the sleeve dog teeth (sleeve + fork mass ``m1``, moving axially at
``v1``) strike the roof-shaped teeth of the gear (inertia ``J`` with the clutch open, turning
at ``omega2`` relative to the sleeve) at the impact radius ``R``, on a flank at ``beta`` to the
shaft axis (``beta = gamma / 2`` for a tip angle ``gamma``). Seed 003 models the strike by a
frictionless impulse along the flank normal (eq. 22) and an energy restitution law (eq. 23),
lower case before the strike, upper case after::

    m1 (v1 - V1) / tan(beta) = J (Omega2 - omega2) / R            (momentum along the normal)
    m1 V1^2 / 2 + J Omega2^2 / 2 = sqrt(e) (m1 v1^2 / 2 + J omega2^2 / 2)   (energy)

so the kinetic energy after over before is ``sqrt(e)``: the code's ``e`` is an *energy*
restitution, and for a fixed gear it is the fourth power of Newton's coefficient.

The library solves it for the impulse in :func:`exu_synchro.physics.dog_teeth.rebound`; this
script checks that against the hand solution.

Hand solution (in the sleeve-speed drop, not the impulse the library solves for). Let
``D = v1 - V1``. The momentum equation gives ``Omega2 = omega2 + c D`` with
``c = m1 R / (J tan(beta))``. Put both in the energy equation and expand::

    m1 (v1 - D)^2 / 2 + J (omega2 + c D)^2 / 2 = sqrt(e) T0,   T0 = m1 v1^2 / 2 + J omega2^2 / 2
    =>  a D^2 + b D + (1 - sqrt(e)) T0 = 0,
        a = (m1 + J c^2) / 2,   b = J c omega2 - m1 v1

    D = (-b + sqrt(b^2 - 4 a (1 - sqrt(e)) T0)) / (2 a)

``-b = m1 (v1 - R omega2 / tan(beta))`` is ``m1 / sin(beta)`` times the normal approach speed,
positive for an impact. Of the two roots the smaller leaves the teeth still approaching
(for ``e = 1`` it is ``D = 0``, no impact at all); the larger reverses the normal approach and
is the physical one. Then ``V1 = v1 - D`` and ``Omega2 = omega2 + c D``.

Data: 30 dog teeth at R = 40 mm with a 100 deg tip angle (beta = 50 deg, assumed passenger-car
dog clutch), sleeve + fork 1.5 kg (seed 000 Table 1 sleeve mass), gear J = 0.0102 kg m^2
(a seed-003 reflected inertia), e = 0.5, sleeve at 0.3 m/s, gear drifting back at 2 rad/s.

Tolerance: 1e-12 relative. Both solutions are a dozen floating-point operations without
cancellation (the larger root adds two positive terms), so they agree to ~1e-15; a wrong root,
sign or energy definition is off by O(1).

Run from the repository root::

    python examples/dog_teeth_strike.py
"""

import math

from exu_synchro.physics.dog_teeth import DogToothGeometry, rebound

TOLERANCE = 1e-12

SLEEVE_MASS = 1.5  # m1 [kg]
GEAR_INERTIA = 0.0102  # J [kg m^2]
RESTITUTION = 0.5  # e (energy ratio sqrt(e) = 0.707)
SLEEVE_SPEED = 0.3  # v1 [m/s], towards the gear
GEAR_SPEED = -2.0  # omega2 [rad/s], relative to the sleeve, positive in the push direction
GEOMETRY = DogToothGeometry.from_tooth_count(
    n_teeth=30, impact_radius_m=0.04, tip_angle_rad=math.radians(100.0), backlash_m=0.5e-3
)


def hand_solution(m1, inertia, radius, beta, e, v1, omega2):
    """``(V1, Omega2)`` from the quadratic in the sleeve-speed drop (module docstring)."""
    c = m1 * radius / (inertia * math.tan(beta))
    energy_before = 0.5 * m1 * v1**2 + 0.5 * inertia * omega2**2
    a = 0.5 * (m1 + inertia * c**2)
    b = inertia * c * omega2 - m1 * v1
    drop = (-b + math.sqrt(b**2 - 4.0 * a * (1.0 - math.sqrt(e)) * energy_before)) / (2.0 * a)
    return v1 - drop, omega2 + c * drop


def relative(value, reference):
    """Relative difference of ``value`` from ``reference``."""
    return abs(value - reference) / abs(reference)


def main():
    """Strike once, compare with the hand solution, exit non-zero above tolerance."""
    radius = GEOMETRY.impact_radius_m
    beta = GEOMETRY.flank_angle_rad
    args = (SLEEVE_MASS, GEAR_INERTIA, radius, beta, RESTITUTION, SLEEVE_SPEED, GEAR_SPEED)
    result = rebound(*args)
    sleeve_after, gear_after = hand_solution(*args)

    # the two laws, evaluated on the library's post-impact state
    momentum_lhs = SLEEVE_MASS * (SLEEVE_SPEED - result.sleeve_speed_after_m_s) / math.tan(beta)
    momentum_rhs = GEAR_INERTIA * (result.gear_speed_after_rad_s - GEAR_SPEED) / radius
    normal_after = result.sleeve_speed_after_m_s * math.sin(beta) - radius * result.gear_speed_after_rad_s * math.cos(
        beta
    )

    errors = {
        "V1 (sleeve speed after)": relative(result.sleeve_speed_after_m_s, sleeve_after),
        "Omega2 (gear speed after)": relative(result.gear_speed_after_rad_s, gear_after),
        "eq. 22 momentum balance": relative(momentum_lhs, momentum_rhs),
        "energy ratio vs sqrt(e)": relative(result.energy_ratio, math.sqrt(RESTITUTION)),
    }
    print(
        f"strike: m1 = {SLEEVE_MASS} kg, J = {GEAR_INERTIA} kg m^2, R = {radius * 1e3:g} mm, "
        f"beta = {math.degrees(beta):g} deg, e = {RESTITUTION}, v1 = {SLEEVE_SPEED} m/s, "
        f"omega2 = {GEAR_SPEED} rad/s"
    )
    print(
        f"  rebound(): V1 = {result.sleeve_speed_after_m_s:+.15f} m/s, "
        f"Omega2 = {result.gear_speed_after_rad_s:+.15f} rad/s, plastic limit: {result.plastic_limit}"
    )
    print(f"  by hand  : V1 = {sleeve_after:+.15f} m/s, Omega2 = {gear_after:+.15f} rad/s")
    print(f"  energy after/before = {result.energy_ratio:.15f}, sqrt(e) = {math.sqrt(RESTITUTION):.15f}")
    print(f"  normal speed after = {normal_after:+.6f} m/s (< 0: the teeth separate)")
    for name, error in errors.items():
        print(f"  {name:<26} relative error: {error:.2e} (tolerance {TOLERANCE:.0e})")

    failed = [name for name, error in errors.items() if not error <= TOLERANCE]
    if result.plastic_limit or normal_after >= 0.0:
        failed.append("the strike should rebound (not plastic, teeth separating)")
    if failed:
        raise SystemExit("FAILED: " + "; ".join(failed))
    print("OK")


if __name__ == "__main__":
    main()
