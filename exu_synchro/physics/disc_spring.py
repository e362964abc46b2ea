"""Disc (Belleville) spring after Almen and László, and the ramp boost of a self-energizing synchronizer.

Almen-László (Almen & László 1936, the law of DIN EN 16983 without contact
friction) for a single disc of outer diameter ``D_e``, inner diameter ``D_i``,
thickness ``t`` and free cone height ``h_0``, deflected by ``s``::

    F(s) = 4 E / (1 - nu^2) * t / (K_1 D_e^2) * s * ((h_0 - s)(h_0 - s/2) + t^2)
    K_1  = (1/pi) ((delta - 1)/delta)^2 / ((delta + 1)/(delta - 1) - 2/ln(delta)),   delta = D_e / D_i

``n`` discs stacked in series carry the same force at ``n`` times the
deflection. ``F`` rises monotonically up to the flat position ``s = h_0`` only
while ``h_0 / t < sqrt(2)`` (the slope ``1 - (h_0/t)^2 / 2`` at ``s = h_0``
must stay positive); the schema refuses steeper discs, so that the travel at
a given force (:meth:`DiscSpring.travel`) is unique.

The ramp boost (seed 001, Appendix 1, in our reading): the claw plate, turned
by the torque ``T`` of the inner cone, bears on the sleeve's boost teeth with
flanks whose normal makes the ramp angle ``gamma`` with the circumferential
direction at the ramp radius ``r``. Frictionless flanks in equilibrium give an
axial force ``T tan(gamma) / r`` that pushes the sleeve forward and the claw
plate back onto its disc spring: :func:`ramp_boost_force`. The claw plate
travels back only when that force exceeds the spring's installed force, and
at most its largest backward travel: there the boost saturates at the spring
force of that travel (the claw plate sits on its stop).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["almen_laszlo_k1", "DiscSpring", "ramp_boost_force", "ramp_gain"]

#: largest h_0 / t of a disc whose force rises up to the flat position
MONOTONIC_HEIGHT_RATIO = math.sqrt(2.0)


def almen_laszlo_k1(outer_diameter: float, inner_diameter: float) -> float:
    """Almen-László's shape factor ``K_1`` of the diameter ratio ``delta = D_e / D_i`` (> 1)."""
    delta = outer_diameter / inner_diameter
    return ((delta - 1.0) / delta) ** 2 / ((delta + 1.0) / (delta - 1.0) - 2.0 / math.log(delta)) / math.pi


@dataclass(frozen=True)
class DiscSpring:
    """A stack of ``count`` equal discs in series (SI units: m, Pa).

    Parameters
    ----------
    outer_diameter, inner_diameter, thickness, free_height : float
        ``D_e``, ``D_i``, ``t`` and ``h_0`` of one disc [m].
    young_modulus : float
        [Pa]
    poisson_ratio : float
    count : int
        Discs in series.
    """

    outer_diameter: float
    inner_diameter: float
    thickness: float
    free_height: float
    young_modulus: float
    poisson_ratio: float
    count: int = 1

    @property
    def coefficient(self) -> float:
        """``4 E t / ((1 - nu^2) K_1 D_e^2)`` [N/m^3]."""
        k1 = almen_laszlo_k1(self.outer_diameter, self.inner_diameter)
        return 4.0 * self.young_modulus * self.thickness / ((1.0 - self.poisson_ratio**2) * k1 * self.outer_diameter**2)

    @property
    def flat_travel(self) -> float:
        """Deflection of the stack at the flat position, ``n h_0`` [m]."""
        return self.count * self.free_height

    def force(self, travel):
        """Force [N] of the stack at the deflection ``travel`` [m] (floats or arrays)."""
        s = np.asarray(travel, dtype=float) / self.count
        h, t = self.free_height, self.thickness
        value = self.coefficient * s * ((h - s) * (h - 0.5 * s) + t * t)
        return float(value) if value.ndim == 0 else value

    def stiffness(self, travel):
        """``dF/ds`` [N/m] of the stack."""
        s = np.asarray(travel, dtype=float) / self.count
        h, t = self.free_height, self.thickness
        value = self.coefficient * (h * h + t * t - 3.0 * h * s + 1.5 * s * s) / self.count
        return float(value) if value.ndim == 0 else value

    def energy(self, travel):
        """Elastic energy [J] stored at the deflection ``travel``: the integral of :meth:`force`."""
        s = np.asarray(travel, dtype=float) / self.count
        h, t = self.free_height, self.thickness
        value = self.count * self.coefficient * ((h * h + t * t) * s * s / 2.0 - h * s**3 / 2.0 + s**4 / 8.0)
        return float(value) if value.ndim == 0 else value

    def travel(self, force: float) -> float:
        """Deflection [m] at which the stack carries ``force`` (0 <= force <= force at the flat position).

        Newton's method on the cubic from the linear estimate; the force rises
        monotonically (``h_0 / t < sqrt 2``), so the root is unique.
        """
        if force <= 0.0:
            return 0.0
        flat = self.flat_travel
        if force >= self.force(flat):
            return flat
        travel = min(force / self.stiffness(0.0), flat)
        for _ in range(50):
            step = (self.force(travel) - force) / self.stiffness(travel)
            travel = min(max(travel - step, 0.0), flat)
            if abs(step) <= 1e-15 * flat:
                break
        return travel


def ramp_gain(ramp_angle: float, ramp_radius: float) -> float:
    """Axial boost force per torque on the claw plate [1/m]: ``tan(gamma) / r``."""
    return math.tan(ramp_angle) / ramp_radius


def ramp_boost_force(torque, ramp_angle: float, ramp_radius: float, spring: DiscSpring, preload_travel, limit_travel):
    """Quasi-static boost force [N] and claw-plate travel [m] of a claw-plate torque ``torque`` [N m].

    The ramp force ``|T| tan(gamma) / r`` is the boost while it does not move
    the claw plate off its seat (below the installed spring force ``F(s_0)``)
    or, above it, balances the spring at the travel ``s`` with ``F(s_0 + s)``
    equal to it; at the largest backward travel ``s_max`` the claw plate sits
    on its stop and the boost is capped at ``F(s_0 + s_max)``.

    Returns
    -------
    (boost, travel) : tuple of float
    """
    demand = abs(torque) * ramp_gain(ramp_angle, ramp_radius)
    limit = spring.force(preload_travel + limit_travel)
    if demand >= limit:
        return limit, limit_travel
    return demand, max(spring.travel(demand) - preload_travel, 0.0)
