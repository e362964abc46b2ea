"""The Harpoon-Shift's torque springs and the energy criterion of its design (seed 002 eqs. 1-3 and 6).

The ``n_s`` straight springs bent into the dog gear's internal groove act on
the guide ring at the mean radius ``R_s``; turned by a small angle ``theta``
relative to the dog gear the ring meets the torsional rate::

    K_S = n_s k_s1 R_s^2                                  (seed 002, text under eq. 10)

The energy criterion (seed eqs. 1-3): the guide ring opens only if the
kinetic energy of the relative motion can compress the springs through the
opening angle ``theta_open``::

    K_S theta_open^2 / 2 = J_G (w_G - w_S)^2 / 2   ->   dw_min = theta_open sqrt(K_S / J_G)

``J_G`` is the inertia that the springs must bring to the sleeve's speed:
for the rig and the seed's studies the dog gear with motor 1 (the sleeve side
is the far larger gearbox and motor 2; with a finite sleeve side ``J_G`` is
the reduced inertia of the two). Losses (damping, chamfer friction, the
prongs' collision) raise the real threshold above this ideal value. The
largest is the friction of the prong pressed on the dog gear's head face
while it turns the ring (seed 002 eq. 19, ``mu_sg F_a R_m`` over the opening
angle); with it the balance reads::

    J_G dw^2 / 2 = K_S theta_open^2 / 2 + mu_sg F_a R_m theta_open
"""

from __future__ import annotations

import math

__all__ = ["torsional_rate", "minimum_engagement_speed", "minimum_engagement_speed_with_friction", "reduced_inertia"]


def torsional_rate(spring_count: int, linear_rate: float, mean_radius: float) -> float:
    """``K_S = n_s k_s1 R_s^2`` [N m/rad] from the linear rate [N/m] at the mean radius [m]."""
    return spring_count * linear_rate * mean_radius**2


def reduced_inertia(first: float, second: float) -> float:
    """The inertia of the relative motion of two bodies, ``J_1 J_2 / (J_1 + J_2)``."""
    return first * second / (first + second)


def minimum_engagement_speed(rate: float, opening_angle: float, inertia: float) -> float:
    """The ideal smallest speed difference [rad/s] that opens the guide ring: ``theta_open sqrt(K_S / J_G)``."""
    return opening_angle * math.sqrt(rate / inertia)


def minimum_engagement_speed_with_friction(
    rate: float, opening_angle: float, inertia: float, friction_torque: float
) -> float:
    """The smallest speed difference [rad/s] when a friction torque [N m] also acts over the opening angle."""
    return math.sqrt((rate * opening_angle**2 + 2.0 * friction_torque * opening_angle) / inertia)
