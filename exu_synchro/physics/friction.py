"""Cone friction laws and oil viscosity (docs/sources.md: seed 000 ref. [8], Paffoni; seed 003 eq. 21).

All functions are plain numpy: the synchronizer model calls them from its
force functions, the tests compare them with hand computations.

Film thickness: the seed applies its axial clearances (c_vis = 1 mm, h_mix =
0.1 mm) directly as ``h`` in Paffoni's laws, and so does this module's caller.
The normal film thickness would be ``h sin(alpha)``, which makes the squeeze
force ``1/sin^3(alpha)`` (about 550 at 7 deg) larger and stalls any actuator,
so the clearances are read as film thicknesses.
"""

from __future__ import annotations

import math

import numpy as np

from .operations import ARRAY_OPS, SCALAR_OPS

__all__ = [
    "kinematic_viscosity_walther",
    "WALTHER_SHIFT_MM2S",
    "squeeze_film_force",
    "viscous_drag_torque",
    "regularized_coulomb",
    "regularized_coulomb_slope",
    "regularized_stall_slip",
    "dry_cone_torque",
    "mixed_friction_share",
    "cone_wedges",
    "cone_torque_lever",
    "blocker_index_lever",
]

#: the ASTM D341 (Walther) constant for viscosities above 2 mm^2/s
WALTHER_SHIFT_MM2S = 0.7


def kinematic_viscosity_walther(temperature_c, reference_viscosity_mm2s, reference_temperature_c, walther_slope):
    """Kinematic viscosity [mm^2/s] from the Walther (ASTM D341) law.

    ``log10 log10(nu + 0.7) = A - B log10(T)`` with ``T`` in kelvin; ``A``
    follows from the reference point, ``B`` (``walther_slope``) is the oil's
    viscosity-temperature slope (about 3.5-4 for mineral gear oils).
    """
    temperature_k = np.asarray(temperature_c, dtype=float) + 273.15
    reference_k = reference_temperature_c + 273.15
    intercept = np.log10(np.log10(reference_viscosity_mm2s + WALTHER_SHIFT_MM2S)) + walther_slope * np.log10(
        reference_k
    )
    return 10.0 ** (10.0 ** (intercept - walther_slope * np.log10(temperature_k))) - WALTHER_SHIFT_MM2S


def squeeze_film_force(
    dynamic_viscosity, approach_speed, half_angle, mean_radius, contact_length, film_thickness, groove_factor
):
    """Axial force of the squeezed oil film on the cone [N] (Paffoni, seed 000 ref. [8]).

    ``F_v = C_gr 16 pi eta x' sin(alpha) R_c (b/h)^3``; it opposes the approach
    (positive for a closing gap, ``approach_speed > 0``). ``C_gr`` = 0.1 for a
    grooved cone.
    """
    return (
        groove_factor
        * 16.0
        * np.pi
        * dynamic_viscosity
        * approach_speed
        * np.sin(half_angle)
        * mean_radius
        * (contact_length / film_thickness) ** 3
    )


def viscous_drag_torque(dynamic_viscosity, mean_radius, contact_length, film_thickness, slip_speed):
    """Shear torque of the oil film between the cones [N m] (Paffoni).

    ``T_v = 4 pi eta R_c^3 (b/h) (omega_1 - omega_2)``, with the sign of the slip speed.
    """
    return 4.0 * np.pi * dynamic_viscosity * mean_radius**3 * (contact_length / film_thickness) * slip_speed


def regularized_coulomb(friction_coefficient, slip_speed, regularization_speed, ops=None):
    """Friction coefficient with the sign of the slip (seed 003 eq. 21).

    ``mu_d = mu (1 - exp(-|v|/v0)) sign(v)``; ``regularization_speed = 0`` gives
    the pure Coulomb law ``mu sign(v)``. The regularized law is inaccurate
    near ``v = 0`` (the seed says so): the phase machine ends sliding at a
    located zero crossing instead of relying on it to stick. ``ops`` (with
    ``exp``, ``abs``, ``sign``) builds the same formula in another medium
    (compiled expressions); by default floats and arrays are evaluated.
    """
    if ops is None:
        ops = SCALAR_OPS if isinstance(slip_speed, float) else ARRAY_OPS
    if regularization_speed <= 0.0:
        return friction_coefficient * ops.sign(slip_speed)
    return friction_coefficient * (1.0 - ops.exp(-ops.abs(slip_speed) / regularization_speed)) * ops.sign(slip_speed)


def regularized_coulomb_slope(friction_coefficient, slip_speed, regularization_speed):
    """Derivative of :func:`regularized_coulomb` with respect to the slip speed (for Jacobians)."""
    if regularization_speed <= 0.0:
        return 0.0
    return friction_coefficient / regularization_speed * math.exp(-abs(slip_speed) / regularization_speed)


def regularized_stall_slip(torque_capacity, drag_torque, regularization_speed) -> float:
    """Slip at which the regularized cone torque balances a drag torque (the slip a run cannot get below).

    With :func:`regularized_coulomb` the cone transmits ``T_c (1 - exp(-s / v0))``
    at a slip ``s``; a drag ``T_d`` that opposes the approach to zero slip is
    balanced at ``s = -v0 ln(1 - T_d / T_c)``. Returns 0 for no drag or pure
    Coulomb friction (``v0 = 0``, the full ``T_c`` down to zero slip) and
    ``inf`` when the drag is not smaller than ``T_c``.

    Parameters
    ----------
    torque_capacity : float
        Dry cone torque ``T_c = mu R_c F / sin(alpha)`` at full slip [N m].
    drag_torque : float
        Drag on the synchronized side near zero slip [N m].
    regularization_speed : float
        ``v0`` [rad/s]; the result has its unit.
    """
    if drag_torque <= 0.0:
        return 0.0
    if drag_torque >= torque_capacity:
        return math.inf
    if regularization_speed <= 0.0:
        return 0.0
    return -regularization_speed * math.log1p(-drag_torque / torque_capacity)


def dry_cone_torque(friction_coefficient, mean_radius, half_angle, axial_force):
    """Dry cone torque ``T_c = mu R_c F_a / sin(alpha)`` [N m] (seed 000, seed 003 eq. 20)."""
    return friction_coefficient * mean_radius * axial_force / math.sin(half_angle)


def mixed_friction_share(film_thickness, mixed_thickness):
    """Share of dry friction in the mixed regime: 0 at ``h = h_mix``, 1 at contact, linear between."""
    return float(np.clip(1.0 - film_thickness / mixed_thickness, 0.0, 1.0))


def cone_wedges(friction_coefficient, half_angle) -> bool:
    """True when the cone self-locks: ``mu >= tan(alpha)`` keeps it stuck after the force is removed."""
    return friction_coefficient >= np.tan(half_angle)


def cone_torque_lever(friction_coefficient, mean_radius, half_angle) -> float:
    """Dry cone torque per axial force [m]: ``mu R_c / sin(alpha)`` (seed 000; seed 003 eq. 20)."""
    return friction_coefficient * mean_radius / math.sin(half_angle)


def blocker_index_lever(chamfer_friction, chamfer_angle, chamfer_radius) -> float:
    """Index torque per axial force [m] the blocker chamfers hold (seed 000 eq. 3.24).

    ``(1 - mu tan(beta)) / (mu + tan(beta)) R_ch``: the ring is blocked while
    the cone torque exceeds this lever times the axial force.
    """
    tan_beta = math.tan(chamfer_angle)
    return (1.0 - chamfer_friction * tan_beta) / (chamfer_friction + tan_beta) * chamfer_radius
