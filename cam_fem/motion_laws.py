"""Cam motion laws: follower lift as a function of the cam angle.

Every law describes one *rise* of total lift ``H`` over the rise angle ``beta``
(Pennestrì et al. 2004, reference in :mod:`cam_fem`, compare the cycloidal
and the constant-speed rise). With the normalised angle ``u = theta / beta``
a law is ``h(theta) = H * y(u)`` with ``y(0) = 0`` and ``y(1) = 1``; the
derivatives returned here are derivatives with respect to the *cam angle*
(not time)::

    velocity(theta)     = dh/dtheta     = H / beta    * y'(u)
    acceleration(theta) = d2h/dtheta2   = H / beta**2 * y''(u)
    jerk(theta)         = d3h/dtheta3   = H / beta**3 * y'''(u)

For a cam turning at constant speed ``omega`` the time derivatives are
``omega * dh/dtheta``, ``omega**2 * d2h/dtheta2`` and ``omega**3 * d3h/dtheta3``
(see :func:`time_derivatives`).

Outside the rise the laws dwell: ``h = 0`` for ``theta < 0`` and ``h = H`` for
``theta > beta`` with all derivatives zero, so a bare law is already a
dwell-rise-dwell profile with unbounded dwells. :class:`DwellRiseDwell` gives
the dwells a finite extent and a start angle.

Continuity class (``continuity`` attribute) is the highest derivative of ``h``
that is continuous across the junctions with the dwells:

============================  ===========  ====================================
law                           continuity   discontinuity at the rise ends
============================  ===========  ====================================
constant speed                0            velocity jumps by +-H/beta
                                           (acceleration: Dirac impulses)
harmonic (simple harmonic)    1            acceleration jumps by
                                           +-pi**2 H / (2 beta**2)
cycloidal                     2            jerk jumps by 4 pi**2 H / beta**3
3-4-5 polynomial              2            jerk jumps by 60 H / beta**3
modified trapezoid            2            jerk jumps by 4 pi C_a H / beta**3
polynomial family             2 (or 3)     jerk jumps by (60 + 6 q(0)) H / beta**3
                                           and (60 - 6 q(1)) H / beta**3
============================  ===========  ====================================

The polynomial family (:class:`PolynomialFamily`, :mod:`cam_fem.polynomial_family`)
is the 3-4-5 law plus ``u^3 (1-u)^3 q(u)`` with free Legendre coefficients of
``q``: a search space of C2 laws for a design study (``by_name`` takes its
coefficients).

Constant speed has an infinite acceleration at the rise ends. It is
represented honestly: :meth:`ConstantSpeed.acceleration <MotionLaw.acceleration>` is
zero inside the rise (the regular part) and the impulses are reported separately by
:meth:`MotionLaw.velocity_jumps` (angle, jump of dh/dtheta); the acceleration
is the regular part plus ``sum(jump * delta(theta - angle))``.

Every law is written once, against a small namespace of operations
(:class:`Operations`: ``sin``, ``cos``, ``where``, ``minimum``, ``maximum``):
:data:`ARRAY_OPS` evaluates it on numpy arrays, :data:`SCALAR_OPS` on Python
floats (no numpy overhead for the single angles an integrator asks for), and
a caller can pass its own namespace to build the same formula in another
medium (the Exudyn adapter of exu_synchro compiles it to C++).

References
----------
Norton, R. L., *Cam Design and Manufacturing Handbook*, Industrial Press, 2002,
ch. 3 (the double-dwell laws: simple harmonic, cycloidal, 3-4-5 polynomial and
modified trapezoid, and their peak coefficients).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import polynomial_family

__all__ = [
    "Operations",
    "ARRAY_OPS",
    "SCALAR_OPS",
    "MotionLaw",
    "ConstantSpeed",
    "Cycloidal",
    "Harmonic",
    "Polynomial345",
    "ModifiedTrapezoid",
    "PolynomialFamily",
    "DwellRiseDwell",
    "constant_speed",
    "cycloidal",
    "harmonic",
    "polynomial_345",
    "modified_trapezoid",
    "by_name",
    "LAW_NAMES",
    "FAMILY_NAMES",
    "time_derivatives",
]

TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class Operations:
    """The operations a law's formulas use besides arithmetic.

    ``where(condition, if_true, if_false)`` selects elementwise; ``minimum``
    and ``maximum`` take two arguments. Both branches of ``where`` are
    evaluated, so every branch must be finite for every argument.
    """

    sin: Callable
    cos: Callable
    where: Callable
    minimum: Callable
    maximum: Callable


#: numpy arrays (and numpy scalars)
ARRAY_OPS = Operations(np.sin, np.cos, np.where, np.minimum, np.maximum)
#: Python floats: the hot path of an integrator asking for one angle at a time
SCALAR_OPS = Operations(
    math.sin, math.cos, lambda condition, if_true, if_false: if_true if condition else if_false, min, max
)


class MotionLaw:
    """Base class of a rise law ``h(theta) = H y(theta / beta)``.

    Subclasses implement the normalised law ``_shape(u, ops)`` returning
    ``(y, y', y'', y''')`` for ``0 <= u <= 1`` (derivatives with respect to
    ``u``) with the :class:`Operations` ``ops``; this class handles scaling
    and the dwells outside the rise.

    Parameters
    ----------
    lift : float
        Total lift ``H`` [m] (must be positive).
    rise_angle : float
        Rise angle ``beta`` [rad] (must be positive).
    """

    #: identifier used in case files (see :func:`by_name`)
    name = "abstract"
    #: highest derivative of h continuous at the junctions with the dwells
    continuity = -1

    def __init__(self, lift: float, rise_angle: float):
        lift = float(lift)
        rise_angle = float(rise_angle)
        if not np.isfinite(lift) or lift <= 0.0:
            raise ValueError(f"lift must be a positive finite number, got {lift!r}")
        if not np.isfinite(rise_angle) or rise_angle <= 0.0:
            raise ValueError(f"rise_angle must be a positive finite number [rad], got {rise_angle!r}")
        self.lift_total = lift
        self.rise_angle = rise_angle

    # -- to be provided by subclasses -------------------------------------
    def _shape(self, u, ops: Operations):  # pragma: no cover - abstract
        raise NotImplementedError

    # -- public interface --------------------------------------------------
    def _evaluate(self, theta, order: int):
        if isinstance(theta, (int, float)):
            # one angle: plain floats, no array round trip
            u = theta / self.rise_angle
            if u > 1.0:
                return self.lift_total if order == 0 else 0.0
            if u < 0.0:
                return 0.0
            return self.lift_total / self.rise_angle**order * self._shape(u, SCALAR_OPS)[order]
        theta = np.asarray(theta, dtype=float)
        u = theta / self.rise_angle
        inside = (u >= 0.0) & (u <= 1.0)
        uc = np.clip(u, 0.0, 1.0)
        values = np.broadcast_to(np.asarray(self._shape(uc, ARRAY_OPS)[order], dtype=float), uc.shape)
        scale = self.lift_total / self.rise_angle**order
        out = np.where(inside, scale * values, 0.0)
        if order == 0:
            out = np.where(u > 1.0, self.lift_total, out)
        return out[()] if out.ndim == 0 else out

    def kinematics(self, theta, ops: Operations = SCALAR_OPS):
        """Lift, velocity and acceleration at ``theta`` from one evaluation of the law.

        Parameters
        ----------
        theta : float, array or a value of ``ops``' medium
            Cam angle [rad]; the dwells outside the rise are included as in
            :meth:`lift`, :meth:`velocity` and :meth:`acceleration`.
        ops : Operations
            :data:`SCALAR_OPS` (default) for a float, :data:`ARRAY_OPS` for
            an array, or a namespace building the formula in another medium.

        Returns
        -------
        tuple
            ``(h, dh/dtheta, d2h/dtheta2)``.
        """
        u = theta / self.rise_angle
        lift, beta = self.lift_total, self.rise_angle
        if isinstance(theta, (int, float)) and ops is SCALAR_OPS:
            # one angle: the dwells by comparison, the same floats as the formula below
            if u > 1.0:
                return lift, 0.0, 0.0
            if u < 0.0:
                return 0.0, 0.0, 0.0
            y, dy, ddy, _ = self._shape(u, ops)
            return lift * y, lift / beta * dy, lift / beta**2 * ddy
        y, dy, ddy, _ = self._shape(ops.minimum(ops.maximum(u, 0.0), 1.0), ops)
        return (
            ops.where(u > 1.0, lift, ops.where(u < 0.0, 0.0, lift * y)),
            ops.where(u > 1.0, 0.0, ops.where(u < 0.0, 0.0, lift / beta * dy)),
            ops.where(u > 1.0, 0.0, ops.where(u < 0.0, 0.0, lift / beta**2 * ddy)),
        )

    def lift(self, theta):
        """Follower lift ``h(theta)`` [m]."""
        return self._evaluate(theta, 0)

    def velocity(self, theta):
        """Geometric velocity ``dh/dtheta`` [m/rad]."""
        return self._evaluate(theta, 1)

    def acceleration(self, theta):
        """Geometric acceleration ``d2h/dtheta2`` [m/rad^2] (regular part)."""
        return self._evaluate(theta, 2)

    def jerk(self, theta):
        """Geometric jerk ``d3h/dtheta3`` [m/rad^3] (regular part)."""
        return self._evaluate(theta, 3)

    def velocity_jumps(self):
        """Jumps of ``dh/dtheta`` where the law is only C0.

        Returns
        -------
        tuple of (float, float)
            ``(angle, jump)`` pairs; the acceleration contains the impulse
            ``jump * delta(theta - angle)`` there. Empty for C1 and smoother laws.
        """
        return ()

    @property
    def peak_velocity(self) -> float:
        """Maximum of ``|dh/dtheta|`` over the rise (sampled on 20001 points)."""
        theta = np.linspace(0.0, self.rise_angle, 20001)
        return float(np.max(np.abs(self.velocity(theta))))

    @property
    def peak_acceleration(self) -> float:
        """Maximum of ``|d2h/dtheta2|`` over the rise, regular part (sampled)."""
        theta = np.linspace(0.0, self.rise_angle, 20001)
        return float(np.max(np.abs(self.acceleration(theta))))

    def __repr__(self) -> str:
        return f"{type(self).__name__}(lift={self.lift_total!r}, rise_angle={self.rise_angle!r})"


class ConstantSpeed(MotionLaw):
    """Constant-speed (uniform motion) rise: ``h = H theta / beta``.

    Peak dh/dtheta = H/beta. The acceleration is zero inside the rise and
    infinite (Dirac impulses) at both ends; the impulses are given by
    :meth:`velocity_jumps`.
    """

    name = "constant_speed"
    continuity = 0

    def _shape(self, u, ops):
        return u, 1.0, 0.0, 0.0

    def velocity_jumps(self):
        jump = self.lift_total / self.rise_angle
        return ((0.0, jump), (self.rise_angle, -jump))


class Cycloidal(MotionLaw):
    """Cycloidal rise: ``h = H (u - sin(2 pi u) / (2 pi))``, ``u = theta/beta``.

    Peak dh/dtheta = 2H/beta, peak d2h/dtheta2 = 2 pi H / beta**2.
    Continuous acceleration (C2); the jerk jumps at the ends.
    """

    name = "cycloidal"
    continuity = 2

    def _shape(self, u, ops):
        s = ops.sin(TWO_PI * u)
        c = ops.cos(TWO_PI * u)
        return (u - s / TWO_PI, 1.0 - c, TWO_PI * s, TWO_PI**2 * c)


class Harmonic(MotionLaw):
    """Simple harmonic rise: ``h = H (1 - cos(pi u)) / 2``.

    Peak dh/dtheta = pi H / (2 beta), peak d2h/dtheta2 = pi**2 H/(2 beta**2).
    Continuous velocity (C1); the acceleration jumps at the ends.
    """

    name = "harmonic"
    continuity = 1

    def _shape(self, u, ops):
        s = ops.sin(np.pi * u)
        c = ops.cos(np.pi * u)
        return (
            0.5 * (1.0 - c),
            0.5 * np.pi * s,
            0.5 * np.pi**2 * c,
            -0.5 * np.pi**3 * s,
        )


class Polynomial345(MotionLaw):
    """3-4-5 polynomial rise: ``h = H (10 u^3 - 15 u^4 + 6 u^5)``.

    Peak dh/dtheta = 1.875 H/beta, peak d2h/dtheta2 = 5.7735 H/beta**2
    (10 sqrt(3)/3). C2; the jerk jumps to 60 H/beta**3 at the ends.
    """

    name = "polynomial_345"
    continuity = 2

    def _shape(self, u, ops):
        return _shape_345(u)


def _shape_345(u):
    """``(y, y', y'', y''')`` of the 3-4-5 polynomial: arithmetic only, so any medium."""
    u2 = u * u
    u3 = u2 * u
    return (
        10.0 * u3 - 15.0 * u3 * u + 6.0 * u3 * u2,
        30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2,
        60.0 * u - 180.0 * u2 + 120.0 * u3,
        60.0 - 360.0 * u + 360.0 * u2,
    )


class PolynomialFamily(MotionLaw):
    """3-4-5 polynomial plus a shape term with free coefficients (:mod:`cam_fem.polynomial_family`).

    ``y(u) = 10 u^3 - 15 u^4 + 6 u^5 + u^3 (1 - u)^3 sum_k c_k P_k(2u - 1)``
    (Legendre ``P_k``): zero velocity and acceleration at both ends for every
    ``c``; ``c = (0,)`` is the 3-4-5 law to the last bit. C2 (the jerk jumps
    to ``y'''(0) = 60 + 6 q(0)`` and ``y'''(1) = 60 - 6 q(1)`` at the ends),
    C3 for the coefficients where both vanish.

    Parameters
    ----------
    lift, rise_angle : float
        As :class:`MotionLaw`.
    coefficients : sequence of float
        ``c_0 .. c_{n-1}``, 1 to ``polynomial_family.MAX_COEFFICIENTS`` of them.

    Raises
    ------
    ValueError
        If the coefficients do not give a non-decreasing lift, or are too many
        or out of bounds (:func:`cam_fem.polynomial_family.checked_coefficients`).
    """

    name = "polynomial_family"

    def __init__(self, lift: float, rise_angle: float, coefficients):
        super().__init__(lift, rise_angle)
        self.coefficients = polynomial_family.checked_coefficients(coefficients)
        self._series = polynomial_family.shape_series(self.coefficients)
        start, end = polynomial_family.end_jerks(self.coefficients)
        self.continuity = 3 if max(abs(start), abs(end)) <= 1e-9 * 60.0 else 2

    def _shape(self, u, ops):
        return tuple(
            base + term for base, term in zip(_shape_345(u), polynomial_family.shape_term(u, self._series), strict=True)
        )

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(lift={self.lift_total!r}, rise_angle={self.rise_angle!r}, "
            f"coefficients={self.coefficients!r})"
        )


class ModifiedTrapezoid(MotionLaw):
    """Modified trapezoidal acceleration rise (Norton 2002, ch. 3).

    The normalised acceleration ``y''(u)`` is built from eighths of the rise:
    a quarter sine up (0..1/8), constant ``C_a`` (1/8..3/8), a half cosine
    down to ``-C_a`` (3/8..5/8), constant ``-C_a`` (5/8..7/8) and a quarter
    sine back to zero (7/8..1). ``y(1) = 1`` fixes
    ``C_a = 8 pi / (pi + 2) = 4.8881`` (Norton's 4.888); the peak velocity is
    ``y'(1/2) = C_a (1/4 + 1/(2 pi)) = 2`` exactly (Norton's 2.0).
    The second half is the point reflection of the first:
    ``y(u) = 1 - y(1 - u)``. C2 (jerk jumps only at the ends).
    """

    name = "modified_trapezoid"
    continuity = 2
    #: peak normalised acceleration, from y(1) = 1
    C_A = 8.0 * np.pi / (np.pi + 2.0)

    @staticmethod
    def _first_half(u, ops):
        """Normalised law for 0 <= u <= 1/2 with unit acceleration level."""
        k = 4.0 * np.pi
        # segment 1: quarter sine, 0 <= u < 1/8
        s, c = ops.sin(k * u), ops.cos(k * u)
        segment_1 = (u / k - s / k**2, (1.0 - c) / k, s, k * c)
        v1 = 1.0 / k
        y1 = 0.125 / k - 1.0 / k**2
        # segment 2: constant, 1/8 <= u < 3/8
        d = u - 0.125
        segment_2 = (y1 + v1 * d + 0.5 * d * d, v1 + d, 1.0, 0.0)
        v2 = v1 + 0.25
        y2 = y1 + 0.25 * v1 + 0.5 * 0.25**2
        # segment 3 (first half of it): cosine, 3/8 <= u <= 1/2
        d = u - 0.375
        s, c = ops.sin(k * d), ops.cos(k * d)
        segment_3 = (y2 + v2 * d + (1.0 - c) / k**2, v2 + s / k, c, -k * s)
        return tuple(
            ops.where(u < 0.125, first, ops.where(u < 0.375, second, third))
            for first, second, third in zip(segment_1, segment_2, segment_3)
        )

    def _shape(self, u, ops):
        second = u > 0.5
        y, v, a, j = self._first_half(ops.where(second, 1.0 - u, u), ops)
        c = self.C_A
        return (ops.where(second, 1.0 - c * y, c * y), c * v, ops.where(second, -c * a, c * a), c * j)


class DwellRiseDwell:
    """Groove profile: dwell at 0, a rise with a law, dwell at full lift.

    Over the angle range ``[theta_start, theta_start + dwell_before + beta +
    dwell_after]`` the lift is 0 during the first dwell, ``law.lift(theta -
    theta_rise_start)`` during the rise and ``H`` during the second dwell.
    Outside the range the end values are held (the dwells continue).

    Parameters
    ----------
    law : MotionLaw
        The rise law.
    dwell_before, dwell_after : float
        Dwell angles [rad] (non-negative).
    theta_start : float, optional
        Angle where the first dwell begins [rad].

    Attributes
    ----------
    rise_start, rise_end, total_angle : float
        Angles of the rise ends and extent of the profile [rad].
    """

    def __init__(self, law: MotionLaw, dwell_before: float, dwell_after: float, theta_start: float = 0.0):
        if dwell_before < 0.0 or dwell_after < 0.0:
            raise ValueError("dwell angles must be non-negative")
        self.law = law
        self.dwell_before = float(dwell_before)
        self.dwell_after = float(dwell_after)
        self.theta_start = float(theta_start)
        self.rise_start = self.theta_start + self.dwell_before
        self.rise_end = self.rise_start + law.rise_angle
        self.total_angle = self.dwell_before + law.rise_angle + self.dwell_after

    name = property(lambda self: f"dwell_rise_dwell({self.law.name})")
    lift_total = property(lambda self: self.law.lift_total)
    rise_angle = property(lambda self: self.law.rise_angle)
    continuity = property(lambda self: self.law.continuity)

    def lift(self, theta):
        """Lift [m] at cam angle ``theta`` [rad]."""
        return self.law.lift(np.asarray(theta, dtype=float) - self.rise_start)

    def velocity(self, theta):
        """dh/dtheta [m/rad]."""
        return self.law.velocity(np.asarray(theta, dtype=float) - self.rise_start)

    def acceleration(self, theta):
        """d2h/dtheta2 [m/rad^2] (regular part, see :meth:`velocity_jumps`)."""
        return self.law.acceleration(np.asarray(theta, dtype=float) - self.rise_start)

    def jerk(self, theta):
        """d3h/dtheta3 [m/rad^3] (regular part)."""
        return self.law.jerk(np.asarray(theta, dtype=float) - self.rise_start)

    def velocity_jumps(self):
        """Jumps of dh/dtheta, shifted to profile angles."""
        return tuple((angle + self.rise_start, jump) for angle, jump in self.law.velocity_jumps())

    def __repr__(self) -> str:
        return (
            f"DwellRiseDwell({self.law!r}, dwell_before={self.dwell_before!r}, "
            f"dwell_after={self.dwell_after!r}, theta_start={self.theta_start!r})"
        )


_LAWS = {
    ConstantSpeed.name: ConstantSpeed,
    Cycloidal.name: Cycloidal,
    Harmonic.name: Harmonic,
    Polynomial345.name: Polynomial345,
    ModifiedTrapezoid.name: ModifiedTrapezoid,
}
#: the laws :func:`by_name` builds without coefficients
LAW_NAMES = tuple(_LAWS)
#: the law families :func:`by_name` builds from their coefficients
_FAMILIES = {PolynomialFamily.name: PolynomialFamily}
FAMILY_NAMES = tuple(_FAMILIES)


def constant_speed(lift: float, rise_angle: float) -> ConstantSpeed:
    """Constant-speed rise of ``lift`` [m] over ``rise_angle`` [rad]."""
    return ConstantSpeed(lift, rise_angle)


def cycloidal(lift: float, rise_angle: float) -> Cycloidal:
    """Cycloidal rise of ``lift`` [m] over ``rise_angle`` [rad]."""
    return Cycloidal(lift, rise_angle)


def harmonic(lift: float, rise_angle: float) -> Harmonic:
    """Simple harmonic rise of ``lift`` [m] over ``rise_angle`` [rad]."""
    return Harmonic(lift, rise_angle)


def polynomial_345(lift: float, rise_angle: float) -> Polynomial345:
    """3-4-5 polynomial rise of ``lift`` [m] over ``rise_angle`` [rad]."""
    return Polynomial345(lift, rise_angle)


def modified_trapezoid(lift: float, rise_angle: float) -> ModifiedTrapezoid:
    """Modified trapezoidal rise of ``lift`` [m] over ``rise_angle`` [rad]."""
    return ModifiedTrapezoid(lift, rise_angle)


def by_name(name: str, lift: float, rise_angle: float, coefficients=None) -> MotionLaw:
    """Motion law from its case-file name.

    Parameters
    ----------
    name : str
        One of ``LAW_NAMES`` ("constant_speed", "cycloidal", "harmonic",
        "polynomial_345", "modified_trapezoid") or of ``FAMILY_NAMES``
        ("polynomial_family").
    lift, rise_angle : float
        Total lift [m] and rise angle [rad].
    coefficients : sequence of float, optional
        The coefficients of a family (required for one, refused for the other laws).

    Raises
    ------
    ValueError
        If the name is unknown (the message lists the valid names), the
        coefficients are missing for a family or given for another law, or
        the family refuses them.
    """
    if isinstance(name, str) and name in _FAMILIES:
        if coefficients is None:
            raise ValueError(f"motion law {name!r} needs its coefficients")
        return _FAMILIES[name](lift, rise_angle, coefficients)
    try:
        cls = _LAWS[name]
    except (KeyError, TypeError):
        valid = ", ".join(LAW_NAMES + FAMILY_NAMES)
        raise ValueError(f"unknown motion law {name!r}; valid names: {valid}") from None
    if coefficients is not None:
        raise ValueError(f"motion law {name!r} takes no coefficients (only {', '.join(FAMILY_NAMES)} does)")
    return cls(lift, rise_angle)


def time_derivatives(law, theta, omega: float):
    """Follower displacement and its time derivatives at constant cam speed.

    Parameters
    ----------
    law : MotionLaw or DwellRiseDwell
    theta : array_like
        Cam angle [rad].
    omega : float
        Cam speed [rad/s].

    Returns
    -------
    tuple of ndarray
        ``(s, ds/dt, d2s/dt2, d3s/dt3)`` = ``(h, omega h', omega^2 h'',
        omega^3 h''')`` (regular parts; add ``omega * jump`` velocity steps of
        :meth:`MotionLaw.velocity_jumps` for the constant-speed law).
    """
    return (
        law.lift(theta),
        omega * law.velocity(theta),
        omega**2 * law.acceleration(theta),
        omega**3 * law.jerk(theta),
    )
