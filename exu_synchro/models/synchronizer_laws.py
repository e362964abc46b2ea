"""The applied-force laws of seed 000's generic synchronizer: oil film, splash, sliding, dry cone, shift force.

Coordinates ``q = (x_s, phi_s, x_r, phi_r, phi_g)``: sleeve axial position and
angle, ring axial position and angle, gear angle. The laws are shared by the
stand-alone synchronizer (:mod:`exu_synchro.models.synchronizer`) and the
gearshift's detailed fidelity (:mod:`exu_synchro.models.detailed`), where the
fork presses the cone (``problem = "fork"``). Simplifications: the cone normal
force in the mixed and dry regimes is the shift force (as in the seed; exact
in phases 1f-2, where the axial coordinates are held and quasi-static); the
cone torque is not applied in 3c and 4 (seed Appendix A.1.35, A.1.41);
Paffoni's film thickness is the axial clearance, as the seed applies it
(:mod:`exu_synchro.physics.friction`).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from ..physics import friction

__all__ = ["COORDINATES", "XS", "PHIS", "XR", "PHIR", "PHIG", "OilViscosity", "SynchronizerLaws", "shift_force_applied"]

COORDINATES = ("x_s", "phi_s", "x_r", "phi_r", "phi_g")
XS, PHIS, XR, PHIR, PHIG = range(5)
_SLIDING_REGULARIZATION_M_S = 1e-4  # tanh width of the axial Coulomb sliding laws
_FILM_PHASES = ("1a", "1b", "1c", "1d", "1e")
_DRY_PHASES = ("1f", "2", "3a")


class OilViscosity:
    """The dynamic viscosity [Pa s] of a case's oil at time ``t``: the temperature rises linearly over the stated
    time (Walther's law, :func:`~exu_synchro.physics.friction.kinematic_viscosity_walther`); the last value is
    kept, as a step evaluates its laws several times at one time."""

    def __init__(self, oil):
        self.oil = oil
        self._last = (None, 0.0)

    def __call__(self, t: float) -> float:
        if t == self._last[0]:
            return self._last[1]
        oil = self.oil
        rise = oil.temperature_rise_C * min(t / oil.temperature_rise_time, 1.0)
        nu = friction.kinematic_viscosity_walther(
            oil.temperature_C + rise, oil.viscosity_mm2s, oil.temperature_C, oil.walther_slope
        )
        value = oil.density_kg_m3 * float(nu) * 1e-6
        self._last = (t, value)
        return value


@dataclass
class SynchronizerLaws:
    """The applied-force laws of one case in SI, shared by all phases."""

    case: object

    def __post_init__(self):
        case = self.case
        self.alpha = case.cone.half_angle
        self.radius = case.cone.mean_radius
        self.contact_length = case.cone.contact_length
        self.mu = case.cone.friction_coefficient
        self.regularization = case.cone.regularization_speed
        self.c0 = case.clearances.initial
        self.c_vis = case.clearances.viscous
        self.h_mix = case.clearances.mixed
        self.x_ax = case.clearances.ring_axial_travel
        self.theta_ag = case.clearances.angular
        self.splash = np.array(
            [0.0, case.sleeve.splash_coefficient, 0.0, case.ring.splash_coefficient, case.gear.splash_coefficient]
        )
        # a gearshift's detailed synchronizer is pressed by the fork, not by a force table
        table = getattr(case, "shift_force", None)
        self.force_times = table.time if table else []
        self.force_values = table.force if table else []
        self.index_lever = case.blocker.index_lever
        self.cone_lever = case.cone.torque_lever
        self.blocker_ratio = math.tan(case.blocker.chamfer_angle) / case.blocker.chamfer_mean_radius
        self.sliding = (case.sleeve.sliding_friction, case.ring.sliding_friction)
        # The film laws are linear in eta u / h^3 and eta slip / h: their geometric
        # coefficients are evaluated once from the friction module (single source).
        self.film_force_coefficient = float(
            friction.squeeze_film_force(
                1.0, 1.0, self.alpha, self.radius, self.contact_length, 1.0, case.cone.groove_factor
            )
        )
        self.film_torque_coefficient = float(
            friction.viscous_drag_torque(1.0, self.radius, self.contact_length, 1.0, 1.0)
        )
        self._viscosity = OilViscosity(case.oil)

    # -- scalar laws ------------------------------------------------------------
    def shift_force(self, t: float) -> float:
        """Shift force of the case's table [N] (piecewise linear, held after the last point)."""
        times, values = self.force_times, self.force_values
        if not times:
            raise ValueError("this synchronizer has no shift-force table (it is pressed by the fork)")
        index = bisect.bisect_right(times, t)
        if index >= len(times):
            return values[-1]
        if index == 0:
            return values[0]
        fraction = (t - times[index - 1]) / (times[index] - times[index - 1])
        return values[index - 1] + fraction * (values[index] - values[index - 1])

    def dynamic_viscosity(self, t: float) -> float:
        """Oil dynamic viscosity [Pa s] with the temperature rising linearly over the stated time."""
        return self._viscosity(t)

    def gap(self, q) -> float:
        return self.c0 - (q[XS] - q[XR])

    def dry_torque(self, slip: float, normal_force: float) -> float:
        """Dry cone torque on the ring [N m], with the sign of the slip omega_s - omega_r."""
        mu = friction.regularized_coulomb(self.mu, slip, self.regularization)
        return float(friction.dry_cone_torque(mu, self.radius, self.alpha, normal_force))

    def index_torque(self, axial_force: float) -> float:
        """Largest torque the blocker chamfers hold: (1 - mu tan b)/(mu + tan b) R_ch F (seed 3.24)."""
        return self.index_lever * axial_force

    def pressing_force(self, t: float, pressing) -> float:
        """Axial force pressing the cone [N]: ``pressing`` if given (the fork), else the table force."""
        return self.shift_force(t) if pressing is None else pressing

    def cone_loads(self, phase: str, t: float, q, v, problem: str, pressing=None):
        """(axial film force on the ring [N], cone torque on the ring [N m]) in ``phase``.

        ``pressing`` is the axial force on the sleeve when it is not the case's
        force table (a gearshift: the fork spring force).
        """
        slip = v[PHIS] - v[PHIR]
        if phase in _FILM_PHASES:
            eta = self.dynamic_viscosity(t)
            gap = self.gap(q)
            share = 0.0
            if phase == "1e":
                share = friction.mixed_friction_share(gap, self.h_mix)
                gap = self.h_mix
            axial = (1.0 - share) * self.film_force_coefficient * eta * (v[XS] - v[XR]) / gap**3
            torque = (1.0 - share) * self.film_torque_coefficient * eta * slip / gap
            if share > 0.0:
                torque += share * self.dry_torque(slip, self.pressing_force(t, pressing))
            return axial, torque
        if phase in _DRY_PHASES and not (phase == "2" and problem == "C"):
            return 0.0, self.dry_torque(slip, self.pressing_force(t, pressing))
        return 0.0, 0.0

    # -- generalized forces ------------------------------------------------------
    def force(self, phase: str, t: float, q, v, problem: str, pressing=None) -> list:
        """Applied generalized force (the hot path called by Exudyn's Newton iteration)."""
        axial, torque = self.cone_loads(phase, t, q, v, problem, pressing)
        sleeve_sliding, ring_sliding = self.sliding
        splash = self.splash
        shift = self.shift_force(t) if shift_force_applied(phase, problem) else 0.0
        return [
            shift - axial - sleeve_sliding * math.tanh(v[XS] / _SLIDING_REGULARIZATION_M_S),
            -torque - splash[PHIS] * v[PHIS],
            axial - ring_sliding * math.tanh(v[XR] / _SLIDING_REGULARIZATION_M_S),
            torque - splash[PHIR] * v[PHIR],
            -splash[PHIG] * v[PHIG],
        ]

    def powers(self, phase: str, t: float, q, v, problem: str, pressing=None) -> dict[str, float]:
        """Power [W] each force group supplies (negative: dissipated); ``components . v`` in scalars."""
        axial, torque = self.cone_loads(phase, t, q, v, problem, pressing)
        sleeve_sliding, ring_sliding = self.sliding
        splash = self.splash
        shift = self.shift_force(t) if shift_force_applied(phase, problem) else 0.0
        return {
            "splash": -(splash[PHIS] * v[PHIS] ** 2 + splash[PHIR] * v[PHIR] ** 2 + splash[PHIG] * v[PHIG] ** 2),
            "sliding": -(
                sleeve_sliding * math.tanh(v[XS] / _SLIDING_REGULARIZATION_M_S) * v[XS]
                + ring_sliding * math.tanh(v[XR] / _SLIDING_REGULARIZATION_M_S) * v[XR]
            ),
            "shift_force": shift * v[XS],
            "cone": -axial * (v[XS] - v[XR]) - torque * (v[PHIS] - v[PHIR]),
        }

    def components(self, phase: str, t: float, q, v, problem: str, pressing=None) -> dict[str, np.ndarray]:
        """Named generalized forces acting in ``phase``; they sum to :meth:`force`."""
        axial, torque = self.cone_loads(phase, t, q, v, problem, pressing)
        sleeve_sliding, ring_sliding = self.sliding
        sliding = np.zeros(5)
        sliding[XS] = -sleeve_sliding * math.tanh(v[XS] / _SLIDING_REGULARIZATION_M_S)
        sliding[XR] = -ring_sliding * math.tanh(v[XR] / _SLIDING_REGULARIZATION_M_S)
        shift = np.zeros(5)
        shift[XS] = self.shift_force(t) if shift_force_applied(phase, problem) else 0.0
        return {
            "splash": -self.splash * np.asarray(v),
            "sliding": sliding,
            "shift_force": shift,
            "cone": np.array([-axial, -torque, axial, torque, 0.0]),
        }


def shift_force_applied(phase: str, problem: str) -> bool:
    """Whether the table force acts on the sleeve (else the sleeve motion is prescribed or held).

    Problem ``"fork"`` is the gearshift's detailed synchronizer: the fork spring
    pushes the sleeve (a stiffness of the model), never a table.
    """
    if problem == "fork":
        return False
    if problem == "A":
        return True
    return phase in ("1f", "2", "2s") and not (problem == "C" and phase == "2")
