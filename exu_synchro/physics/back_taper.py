"""Back-tapered dog teeth under torque: the axial force that holds an engaged sleeve, and its release.

Pennestrì et al. 2004 (seed 003, the text with its Fig. 7) note that the dog
teeth of a robotized gearbox have a wedge (back-taper) profile which
generates an axial holding force under the transmitted torque. With the
torque ``T`` carried by the flanks at the mean diameter ``d_m`` the
circumferential flank load is ``F_t = 2 T / d_m``. A flank inclined by the
back-taper angle ``phi`` to the axial direction pushes the sleeve into mesh
with ``F_t tan(phi)``; pulling the sleeve out slides the loaded flank, whose
Coulomb friction ``mu = tan(rho)`` acts along the flank against the sliding.
Equilibrium of the sleeve tooth (normal force ``N`` and friction ``mu N`` on
the flank, the circumferential load ``F_t`` and the axial pull ``F``) gives
the pull-out force::

    F = F_t tan(phi + rho) = 2 T / d_m * tan(phi + rho),   rho = atan(mu)

(tested against the equilibrium solved as a linear system). A fork that can
pull at most ``F_max`` therefore frees the sleeve once the torque has fallen
below the release torque ``T_r = F_max d_m / (2 tan(phi + rho))``.

Simplified: the sleeve's rotation against the gear that the wedge imposes
while it slides out (``dx tan(phi)`` at the flank) is left to the driveline;
the flank's work goes into it (booked as the work of the flanks in the
energy balance). Friction is one coefficient, static and sliding.
"""

from __future__ import annotations

import math

from .checks import require_positive

__all__ = ["flank_load", "pull_out_force", "release_torque"]


def flank_load(torque, mean_diameter: float):
    """Circumferential load ``2 T / d_m`` [N] of the dog flanks carrying ``torque`` [N m] (floats or arrays)."""
    require_positive("mean_diameter", mean_diameter)
    return 2.0 * abs(torque) / mean_diameter


def _lever(back_taper_angle: float, friction: float) -> float:
    """``tan(phi + atan(mu))``: axial force per unit circumferential flank load when pulling out."""
    if not 0.0 <= back_taper_angle < 0.5 * math.pi or friction < 0.0:
        raise ValueError("back-taper angle in [0, 90) deg and a non-negative friction coefficient are required")
    total = back_taper_angle + math.atan(friction)
    if total >= 0.5 * math.pi:
        raise ValueError("back-taper angle plus friction angle reach 90 deg: the sleeve can never be pulled out")
    return math.tan(total)


def pull_out_force(torque, mean_diameter: float, back_taper_angle: float, friction: float):
    """Axial force [N] that pulls a sleeve out of back-tapered dog teeth carrying ``torque`` [N m].

    ``F = 2 T / d_m * tan(phi + atan(mu))`` (module docstring); floats or arrays of torques.
    """
    return flank_load(torque, mean_diameter) * _lever(back_taper_angle, friction)


def release_torque(pulling_force: float, mean_diameter: float, back_taper_angle: float, friction: float) -> float:
    """Torque [N m] below which ``pulling_force`` [N] pulls the sleeve out: ``F d_m / (2 tan(phi + rho))``."""
    return pulling_force * mean_diameter / (2.0 * _lever(back_taper_angle, friction))
