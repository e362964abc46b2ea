"""The IMPACT contact law (Hunt-Crossley type, step-ramped damping) and its coefficients of restitution.

The Harpoon-Shift paper (seed 002, eqs. 25-27; docs/sources.md) writes the
collisions of the sleeve prongs with the guide ring and with the dog-gear
groove with the IMPACT function of multibody codes::

    F = K q^n + D(q) q',      q > 0 (penetration), F = 0 otherwise
    D(q) = c_max step(q; 0, 0, q_1, 1),   step = 3 s^2 - 2 s^3,  s = clip(q / q_1, 0, 1)

The damping grows with a cubic step from zero at first touch to ``c_max`` at
the penetration ``q_1``, so that the force is continuous at ``q = 0`` (no
damping jump at contact). The force is not clipped at zero on rebound: the
damper may pull while the bodies separate fast at small penetration (the
IMPACT function as written in the seed).

Restitution closed forms (one collision of a body of mass ``m`` against a
rigid wall at approach speed ``v_0``):

* Hunt-Crossley damping ``D = lambda q^n`` (the classic form, Hunt and
  Crossley 1975): along the collision ``m v dv/dq = -(K + lambda v) q^n``
  separates, and the exit speed ``v_e = e v_0`` solves
  ``v_0 - (K/lambda) ln(1 + lambda v_0/K) = -v_e - (K/lambda) ln(1 - lambda v_e/K)``
  exactly, for any exponent ``n`` (:func:`hunt_crossley_restitution`).
* Step damping: no closed form; for light damping the dissipated energy is
  ``2 int_0^q_max D(q) v(q) dq`` along the undamped path
  ``v(q)^2 = v_0^2 - 2 K q^(n+1) / ((n+1) m)``, and ``e = sqrt(1 - W/E_0)``
  (:func:`step_damping_restitution_light`, first order in ``c_max``).

All functions take floats or numpy arrays.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "cubic_step",
    "impact_force",
    "hunt_crossley_restitution",
    "undamped_peak_penetration",
    "step_damping_restitution_light",
]


def cubic_step(penetration, full_penetration):
    """``(h, dh/dq)`` of the cubic step from 0 at ``q = 0`` to 1 at ``q = q_1`` (seed 002 eq. 27)."""
    s = np.clip(np.asarray(penetration, dtype=float) / full_penetration, 0.0, 1.0)
    value = s * s * (3.0 - 2.0 * s)
    slope = 6.0 * s * (1.0 - s) / full_penetration
    return value, slope


def impact_force(penetration, rate, stiffness, exponent, max_damping, full_penetration, law="step"):
    """IMPACT force and its partial derivatives: ``(F, dF/dq, dF/dq')``.

    Parameters
    ----------
    penetration, rate : float or ndarray
        ``q`` [m or rad] and ``q'``; no force where ``q <= 0``.
    stiffness : float
        ``K`` [N/m^n or N m/rad^n].
    exponent : float
        ``n`` (>= 1 for a force continuous with its first derivative at contact when n > 1).
    max_damping : float
        ``step``: ``c_max`` [N s/m or N m s/rad]; ``hunt_crossley``: ``lambda`` in ``D = lambda q^n``.
    full_penetration : float
        ``q_1``: penetration at which the step damping reaches ``c_max`` (unused by ``hunt_crossley``).
    law : {"step", "hunt_crossley"}
    """
    if isinstance(penetration, float) and isinstance(rate, float):
        return _scalar_impact_force(penetration, rate, stiffness, exponent, max_damping, full_penetration, law)
    q = np.asarray(penetration, dtype=float)
    touching = q > 0.0
    depth = np.where(touching, q, 0.0)
    spring = stiffness * depth**exponent
    spring_slope = np.where(touching, exponent * stiffness * depth ** (exponent - 1.0), 0.0)
    if law == "step":
        step, step_slope = cubic_step(depth, full_penetration)
        damping, damping_slope = max_damping * step, max_damping * step_slope
    elif law == "hunt_crossley":
        damping = max_damping * depth**exponent
        damping_slope = np.where(touching, exponent * max_damping * depth ** (exponent - 1.0), 0.0)
    else:
        raise ValueError(f"unknown IMPACT damping law {law!r}")
    force = np.where(touching, spring + damping * rate, 0.0)
    d_q = np.where(touching, spring_slope + damping_slope * rate, 0.0)
    d_rate = np.where(touching, damping, 0.0)
    if force.ndim == 0:
        return float(force), float(d_q), float(d_rate)
    return force, d_q, d_rate


def _scalar_impact_force(q, rate, stiffness, exponent, max_damping, full_penetration, law):
    """:func:`impact_force` for floats (the per-step path of the integrators: no array overhead)."""
    if q <= 0.0:
        return 0.0, 0.0, 0.0
    power = q ** (exponent - 1.0)
    spring, spring_slope = stiffness * power * q, exponent * stiffness * power
    if law == "step":
        s = min(q / full_penetration, 1.0)
        damping = max_damping * s * s * (3.0 - 2.0 * s)
        damping_slope = max_damping * 6.0 * s * (1.0 - s) / full_penetration
    elif law == "hunt_crossley":
        damping, damping_slope = max_damping * power * q, exponent * max_damping * power
    else:
        raise ValueError(f"unknown IMPACT damping law {law!r}")
    return spring + damping * rate, spring_slope + damping_slope * rate, damping


def hunt_crossley_restitution(approach_speed: float, stiffness: float, damping_factor: float) -> float:
    """Exact coefficient of restitution ``e = v_e / v_0`` of a Hunt-Crossley collision (module docstring).

    ``damping_factor`` is ``lambda / K`` [s/m] (``D = lambda q^n``); independent of mass and exponent.
    """
    from scipy import optimize  # the closed forms only: scipy.optimize costs a quarter second to import

    a = damping_factor * approach_speed  # lambda v0 / K
    if a <= 0.0:
        return 1.0
    entry = a - math.log1p(a)

    def mismatch(e):
        return entry - (-a * e - math.log1p(-a * e))

    upper = min(1.0, (1.0 - 1e-15) / a)
    return float(optimize.brentq(mismatch, 0.0, upper, xtol=1e-15, rtol=1e-14))


def undamped_peak_penetration(approach_speed: float, mass: float, stiffness: float, exponent: float) -> float:
    """Largest penetration of an undamped collision: ``K q^(n+1) / (n+1) = m v_0^2 / 2``."""
    return (0.5 * mass * approach_speed**2 * (exponent + 1.0) / stiffness) ** (1.0 / (exponent + 1.0))


def step_damping_restitution_light(
    approach_speed: float, mass: float, stiffness: float, exponent: float, max_damping: float, full_penetration: float
) -> float:
    """Restitution of the step-damping law to first order in ``c_max`` (module docstring).

    The dissipated work is integrated along the undamped path by quadrature
    (the substitution ``q = q_max (1 - u^2)`` removes the square-root
    singularity at the turning point).
    """
    from scipy import integrate  # the closed forms only: scipy.integrate costs a quarter second to import

    peak = undamped_peak_penetration(approach_speed, mass, stiffness, exponent)
    energy = 0.5 * mass * approach_speed**2

    def integrand(u):
        q = peak * (1.0 - u * u)
        speed_squared = max(
            approach_speed**2 - 2.0 * stiffness * q ** (exponent + 1.0) / ((exponent + 1.0) * mass), 0.0
        )
        return cubic_step(q, full_penetration)[0] * math.sqrt(speed_squared) * 2.0 * u * peak

    work = 2.0 * max_damping * integrate.quad(integrand, 0.0, 1.0, epsabs=0.0, epsrel=1e-12, limit=200)[0]
    return math.sqrt(max(1.0 - work / energy, 0.0))
