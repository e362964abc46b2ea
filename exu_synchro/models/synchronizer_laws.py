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
from .compiled_laws import SCALAR_OPS, PairLaw, PhaseLaws

__all__ = ["COORDINATES", "XS", "PHIS", "XR", "PHIR", "PHIG", "OilViscosity", "SynchronizerLaws", "shift_force_applied"]

COORDINATES = ("x_s", "phi_s", "x_r", "phi_r", "phi_g")
XS, PHIS, XR, PHIR, PHIG = range(5)
_SLIDING_REGULARIZATION_M_S = 1e-4  # tanh width of the axial Coulomb sliding laws
_FILM_PHASES = ("1a", "1b", "1c", "1d", "1e")
_DRY_PHASES = ("1f", "2", "3a")


class OilViscosity:
    """The dynamic viscosity [Pa s] of a case's oil at time ``t``: the temperature rises linearly over the stated
    time (Walther's law, :func:`~exu_synchro.physics.friction.kinematic_viscosity_walther`); the last value is
    kept, as a step evaluates its laws several times at one time. ``t`` may be an array of sample times."""

    def __init__(self, oil):
        self.oil = oil
        self._last = (None, 0.0)

    def __call__(self, t):
        if np.ndim(t) > 0:
            return self.oil.density_kg_m3 * self._kinematic(np.minimum(t / self.oil.temperature_rise_time, 1.0)) * 1e-6
        if t == self._last[0]:
            return self._last[1]
        value = self.oil.density_kg_m3 * float(self._kinematic(min(t / self.oil.temperature_rise_time, 1.0))) * 1e-6
        self._last = (t, value)
        return value

    def _kinematic(self, rise_fraction):
        """Kinematic viscosity [mm^2/s] after ``rise_fraction`` of the temperature rise."""
        oil = self.oil
        return friction.kinematic_viscosity_walther(
            oil.temperature_C + oil.temperature_rise_C * rise_fraction,
            oil.viscosity_mm2s,
            oil.temperature_C,
            oil.walther_slope,
        )

    def compiled(self, t, ops):
        """The same law built from ``t`` in a compiled medium (``ops`` with ``exp``, ``log``, ``minimum``).

        Walther's ``log10 log10(nu + s) = A - B log10(T)`` through the reference
        point ``(T_ref, nu_ref)`` reads ``nu = 10^(L_ref (T_ref / T)^B) - s`` with
        ``L_ref = log10(nu_ref + s)``; tests check it against :meth:`__call__`.
        """
        oil = self.oil
        reference_k = oil.temperature_C + 273.15
        temperature_k = reference_k + oil.temperature_rise_C * ops.minimum(t / oil.temperature_rise_time, 1.0)
        shift = friction.WALTHER_SHIFT_MM2S  # the law's own constant (ASTM D341)
        reference_log = math.log10(oil.viscosity_mm2s + shift)
        ratio_power = ops.exp(oil.walther_slope * (math.log(reference_k) - ops.log(temperature_k)))
        nu = ops.exp(math.log(10.0) * reference_log * ratio_power) - shift
        return oil.density_kg_m3 * nu * 1e-6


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
        self._last_shift_force = (None, 0.0)

    # -- laws in any medium (``ops``: compiled_laws.SCALAR_OPS, ARRAY_OPS or compiled expressions) ----------------
    def shift_force(self, t, ops=SCALAR_OPS):
        """Shift force of the case's table [N] (piecewise linear, held after the last point).

        The last float evaluation is kept, as a step's events ask several times at one time.
        """
        times, values = self.force_times, self.force_values
        if not times:
            raise ValueError("this synchronizer has no shift-force table (it is pressed by the fork)")
        if ops is SCALAR_OPS:
            if t == self._last_shift_force[0]:
                return self._last_shift_force[1]
            # the segment the chain below selects, found by bisection: the same float, in a fifth of the time
            index = bisect.bisect_right(times, t)
            if index == 0:
                force = values[0]
            elif index == len(times):
                force = values[-1]
            else:
                force = self._table_segment(index, t)
            self._last_shift_force = (t, force)
            return force
        force = values[-1]
        for index in range(len(times) - 1, 0, -1):
            force = ops.where(t < times[index], self._table_segment(index, t), force)
        return ops.where(t < times[0], values[0], force)

    def _table_segment(self, index: int, t):
        """The force table's straight line between points ``index - 1`` and ``index``, at ``t``."""
        times, values = self.force_times, self.force_values
        fraction = (t - times[index - 1]) / (times[index] - times[index - 1])
        return values[index - 1] + fraction * (values[index] - values[index - 1])

    def dynamic_viscosity(self, t, ops=SCALAR_OPS):
        """Oil dynamic viscosity [Pa s] with the temperature rising linearly over the stated time."""
        return self._viscosity.compiled(t, ops) if ops.compiled else self._viscosity(t)

    def gap(self, q) -> float:
        return self.c0 - (q[XS] - q[XR])

    def dry_torque(self, slip, normal_force, ops=SCALAR_OPS):
        """Dry cone torque on the ring [N m], with the sign of the slip omega_s - omega_r."""
        mu = friction.regularized_coulomb(self.mu, slip, self.regularization, ops)
        return friction.dry_cone_torque(mu, self.radius, self.alpha, normal_force)

    def index_torque(self, axial_force: float) -> float:
        """Largest torque the blocker chamfers hold: (1 - mu tan b)/(mu + tan b) R_ch F (seed 3.24)."""
        return self.index_lever * axial_force

    def pressing_force(self, t: float, pressing) -> float:
        """Axial force pressing the cone [N]: ``pressing`` if given (the fork), else the table force."""
        return self.shift_force(t) if pressing is None else pressing

    @staticmethod
    def regime(phase: str, problem: str) -> str | None:
        """The cone's regime in ``phase``: ``"film"``, ``"mixed"``, ``"dry"`` or ``None`` (no applied cone law)."""
        if phase in _FILM_PHASES:
            return "mixed" if phase == "1e" else "film"
        if phase in _DRY_PHASES and not (phase == "2" and problem == "C"):
            return "dry"
        return None

    def cone_forces(self, regime: str, t, gap, approach, slip, pressing, ops=SCALAR_OPS) -> tuple:
        """(axial film force on the ring [N], cone torque on the ring [N m]) in a ``regime``.

        ``gap`` is the axial clearance ``c_0 - (x_s - x_r)``, ``approach`` its
        closing rate ``x_s' - x_r'``, ``slip`` ``omega_s - omega_r`` and
        ``pressing`` the axial force on the cone of the mixed and dry regimes.
        """
        if regime == "dry":
            return 0.0, self.dry_torque(slip, pressing, ops)
        eta = self.dynamic_viscosity(t, ops)
        share = 0.0
        if regime == "mixed":
            share = ops.minimum(ops.maximum(1.0 - gap / self.h_mix, 0.0), 1.0)
            gap = self.h_mix
        axial = (1.0 - share) * self.film_force_coefficient * eta * approach / gap**3
        torque = (1.0 - share) * self.film_torque_coefficient * eta * slip / gap
        if regime == "mixed":
            torque = torque + share * self.dry_torque(slip, pressing, ops)
        return axial, torque

    def cone_loads(self, phase: str, t: float, q, v, problem: str, pressing=None):
        """(axial film force on the ring [N], cone torque on the ring [N m]) in ``phase``.

        ``pressing`` is the axial force on the sleeve when it is not the case's
        force table (a gearshift: the fork spring force).
        """
        regime = self.regime(phase, problem)
        if regime is None:
            return 0.0, 0.0
        force = self.pressing_force(t, pressing) if regime != "film" else None
        return self.cone_forces(regime, t, self.gap(q), v[XS] - v[XR], v[PHIS] - v[PHIR], force)

    # -- the laws as compiled phase forces ----------------------------------------
    def phase_laws(self, problem: str, phases, offset: int = 0, size: int | None = None, fork=None) -> dict:
        """The synchronizer's phase forces: name in ``phases`` -> ``compiled_laws.PhaseLaws``.

        The same laws as :meth:`force` as pair laws (:mod:`exu_synchro.models.compiled_laws`),
        named as in :meth:`powers`: splash and sliding in every phase, the table
        force where it acts, the cone in its regime (pressed by the table force, or
        with ``fork`` by the fork).

        Parameters
        ----------
        problem : str
        phases : iterable of str
        offset : int
            Index of ``x_s`` among the model's coordinates (the five follow in :data:`COORDINATES`' order).
        size : int, optional
            Number of the model's coordinates (default: the five).
        fork : (int, float, float), optional
            ``(root, k, c)``: the cone is pressed by the fork spring-damper between coordinate ``root`` and
            ``x_s``, ``max(k (q_root - x_s) + c (q_root' - x_s'), 0)`` (problem ``"fork"``, a gearshift).
        """
        splash = self.splash
        xs, phis, xr, phir, phig = (offset + index for index in (XS, PHIS, XR, PHIR, PHIG))

        def splash_law(t, d, d_dot, ops):
            return tuple(-splash[index] * rate for index, rate in zip((PHIS, PHIR, PHIG), d_dot))

        def sliding_law(t, d, d_dot, ops):
            return tuple(
                -force * ops.tanh(rate / _SLIDING_REGULARIZATION_M_S) for force, rate in zip(self.sliding, d_dot)
            )

        def shift_law(t, d, d_dot, ops):
            return (self.shift_force(t, ops),)

        def cone_law(regime):
            def law(t, d, d_dot, ops):
                pressing = None
                if regime != "film":
                    pressing = (
                        self.shift_force(t, ops)
                        if fork is None
                        else ops.maximum(fork[1] * d[2] + fork[2] * d_dot[2], 0.0)
                    )
                axial, torque = self.cone_forces(regime, t, self.c0 - d[0], d_dot[0], d_dot[1], pressing, ops)
                return (-axial, -torque) if fork is None else (-axial, -torque, 0.0)

            pairs = ((xs, xr), (phis, phir)) + (() if fork is None else ((fork[0], xs),))
            return PairLaw(pairs, law, "cone")

        always = (
            PairLaw(((phis, None), (phir, None), (phig, None)), splash_law, "splash"),
            PairLaw(((xs, None), (xr, None)), sliding_law, "sliding"),
        )
        shift = PairLaw(((xs, None),), shift_law, "shift_force")
        cones = {regime: cone_law(regime) for regime in ("film", "mixed", "dry")}
        laws = {}
        for phase in phases:
            regime = self.regime(phase, problem)
            laws[phase] = PhaseLaws(
                len(COORDINATES) if size is None else size,
                always
                + ((shift,) if shift_force_applied(phase, problem) else ())
                + ((cones[regime],) if regime else ()),
            )
        return laws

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

    def jacobian(self, phase: str, t: float, q, v, problem: str, pressing=None) -> tuple:
        """Analytic ``(dQ/dq, dQ/dv, dQ/dF)`` of :meth:`force` (5 x 5, 5 x 5, 5): ``F`` the pressing force.

        The cone loads are functions of the gap ``c_0 - x_s + x_r``, the approach
        ``x_s' - x_r'``, the slip ``phi_s' - phi_r'`` and the pressing force; their
        partial derivatives are chained onto the coordinates (the mixed share's
        clip has zero slope outside ``0 < s < 1``).
        """
        d_q, d_v, d_pressing = np.zeros((5, 5)), np.zeros((5, 5)), np.zeros(5)
        for index, force in zip((XS, XR), self.sliding):
            d_v[index, index] = (
                -force / _SLIDING_REGULARIZATION_M_S * (1.0 - math.tanh(v[index] / _SLIDING_REGULARIZATION_M_S) ** 2)
            )
        for index in (PHIS, PHIR, PHIG):
            d_v[index, index] = -self.splash[index]
        regime = self.regime(phase, problem)
        if regime is None:
            return d_q, d_v, d_pressing
        slip, approach = v[PHIS] - v[PHIR], v[XS] - v[XR]
        # (d/d gap, d/d approach, d/d slip, d/d pressing) of the axial film force and of the cone torque
        if regime != "film":
            normal = self.pressing_force(t, pressing)
            mu = friction.regularized_coulomb(self.mu, slip, self.regularization)
            slope = friction.regularized_coulomb_slope(self.mu, slip, self.regularization)
            dry = (
                friction.cone_torque_lever(slope, self.radius, self.alpha) * normal,
                friction.cone_torque_lever(mu, self.radius, self.alpha),
            )
        if regime == "dry":
            d_axial, d_torque = (0.0, 0.0, 0.0, 0.0), (0.0, 0.0, dry[0], dry[1])
        else:
            eta, gap = self.dynamic_viscosity(t), self.gap(q)
            axial_rate, torque_rate = self.film_force_coefficient * eta, self.film_torque_coefficient * eta
            if regime == "film":
                d_axial = (-3.0 * axial_rate * approach / gap**4, axial_rate / gap**3, 0.0, 0.0)
                d_torque = (-torque_rate * slip / gap**2, 0.0, torque_rate / gap, 0.0)
            else:
                h = self.h_mix
                share = friction.mixed_friction_share(gap, h)
                share_slope = -1.0 / h if 0.0 < 1.0 - gap / h < 1.0 else 0.0
                dry_torque = self.dry_torque(slip, normal)
                d_axial = (-share_slope * axial_rate * approach / h**3, (1.0 - share) * axial_rate / h**3, 0.0, 0.0)
                d_torque = (
                    share_slope * (dry_torque - torque_rate * slip / h),
                    0.0,
                    (1.0 - share) * torque_rate / h + share * dry[0],
                    share * dry[1],
                )
        # the sleeve takes -axial and -torque, the ring +axial and +torque
        for row, sign, (by_gap, by_approach, by_slip, by_pressing) in (
            (XS, -1.0, d_axial),
            (XR, 1.0, d_axial),
            (PHIS, -1.0, d_torque),
            (PHIR, 1.0, d_torque),
        ):
            d_q[row, XS] -= sign * by_gap
            d_q[row, XR] += sign * by_gap
            d_v[row, XS] += sign * by_approach
            d_v[row, XR] -= sign * by_approach
            d_v[row, PHIS] += sign * by_slip
            d_v[row, PHIR] -= sign * by_slip
            d_pressing[row] += sign * by_pressing
        return d_q, d_v, d_pressing

    def powers(self, phase: str, t: float, q, v, problem: str, pressing=None) -> dict[str, float]:
        """Power [W] each force group supplies (negative: dissipated); ``components . v`` in scalars.

        The energy bookkeeping integrates the phase laws' powers (:meth:`phase_laws`); this scalar form of the
        same groups is their independent check (tests/exu_synchro/models/test_synchronizer_compiled.py).
        """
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
        """Named generalized forces acting in ``phase``; they sum to :meth:`force` (a check of :meth:`powers` in the
        tests: tests/exu_synchro/models/test_synchronizer.py)."""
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
