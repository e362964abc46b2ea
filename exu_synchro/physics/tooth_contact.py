"""Compliant tooth contact: Kelvin-Voigt normal force, modified Coulomb friction, a chamfered tooth's flanks.

Seed 001 resolves its tooth contacts with planar flanks, a Kelvin-Voigt
normal force (a linear spring and a linear damper in parallel, Hunt &
Crossley 1975 discuss its limits) and a Coulomb friction whose coefficient
rises smoothly with the sliding speed to its plateau (a "modified Coulomb"
law, as in ADAMS's contact friction). Here:

* :func:`kelvin_voigt_force`: ``N = max(0, k d + c d')`` for a penetration
  ``d > 0``, else 0 (clipped at zero so that a separating contact does not
  pull: the damper would otherwise hold the teeth together for an instant);
* :func:`modified_coulomb`: ``mu(v) = mu_d S(|v| / v_t) sign(v)`` with the
  cubic step ``S(x) = 3x^2 - 2x^3`` on ``[0, 1]`` and 1 beyond: continuous
  slope, zero at zero slip, the full coefficient from the transition speed on;
* :func:`pointed_tooth_penetration`: a sleeve tooth tip (a point) against a
  tooth whose tip is a symmetric roof of chamfers at the chamfer angle
  ``gamma`` (measured so that sliding along a chamfer moves the tip
  ``tan(gamma)`` tangentially per unit axial travel, as the engaging chamfers
  of seed 000) and whose sides are axial.
"""

from __future__ import annotations

import math

__all__ = ["kelvin_voigt_force", "modified_coulomb", "modified_coulomb_slope", "pointed_tooth_penetration"]


def kelvin_voigt_force(penetration: float, rate: float, stiffness: float, damping: float) -> tuple:
    """Normal force ``N`` [N] and its derivatives ``(dN/dd, dN/dd')`` of a Kelvin-Voigt contact.

    ``penetration`` ``d`` [m] (> 0 in contact), ``rate`` its time derivative [m/s].
    """
    if penetration <= 0.0:
        return 0.0, 0.0, 0.0
    force = stiffness * penetration + damping * rate
    if force <= 0.0:
        return 0.0, 0.0, 0.0
    return force, stiffness, damping


def modified_coulomb(slip: float, friction_coefficient: float, transition_speed: float) -> float:
    """Friction coefficient with the sign of the sliding speed ``slip`` [m/s] (module docstring)."""
    ratio = abs(slip) / transition_speed
    if ratio >= 1.0:
        return math.copysign(friction_coefficient, slip)
    return math.copysign(friction_coefficient * ratio * ratio * (3.0 - 2.0 * ratio), slip)


def modified_coulomb_slope(slip: float, friction_coefficient: float, transition_speed: float) -> float:
    """``d mu / d slip`` [s/m] of :func:`modified_coulomb`."""
    ratio = abs(slip) / transition_speed
    if ratio >= 1.0:
        return 0.0
    return friction_coefficient * 6.0 * ratio * (1.0 - ratio) / transition_speed


def pointed_tooth_penetration(axial: float, offset: float, half_width: float, chamfer_angle: float) -> tuple:
    """Penetration of a point into a chamfered tooth, and which face it presses.

    Parameters
    ----------
    axial : float
        Axial position of the point past the roof ridge of the tooth [m]
        (negative: in front of the tooth).
    offset : float
        Tangential distance of the point from the tooth's centre line [m], signed.
    half_width : float
        Half the tooth's width [m]: the sides are at ``|offset| = half_width``.
    chamfer_angle : float
        ``gamma`` [rad]: the chamfer recedes ``1/tan(gamma)`` axially per unit tangential distance.

    Returns
    -------
    (penetration, d_axial, d_offset) : tuple of float
        The depth [m] to the nearest face (0 outside the tooth) and its
        derivatives by ``axial`` and ``offset`` (the unit normal of that face,
        pointing into the tooth).
    """
    distance = half_width - abs(offset)  # depth past the side face
    side = math.copysign(1.0, offset) if offset != 0.0 else 1.0
    sine, cosine = math.sin(chamfer_angle), math.cos(chamfer_angle)
    # the chamfer line through the ridge: axial tan(gamma) = |offset|; depth behind it along its normal
    chamfer = axial * sine - abs(offset) * cosine
    if distance <= 0.0 or chamfer <= 0.0:
        return 0.0, 0.0, 0.0
    if chamfer <= distance:
        return chamfer, sine, -side * cosine
    return distance, 0.0, -side
