"""Hertz contact: relative curvatures, elliptical and line contact, foundation modulus.

Textbook used: K. L. Johnson, *Contact Mechanics*, Cambridge University Press
1985, chapter 4 (Hertz theory of non-conforming surfaces):

* section 4.1, the gap between two smooth bodies ``h = A x^2 + B y^2`` with the
  relative curvatures (Pennestrì et al. 2004, eqs. 4-5; reference in
  :mod:`cam_fem`)::

      A + B = 1/2 (1/R11 + 1/R12 + 1/R21 + 1/R22)
      B - A = 1/2 sqrt((1/R11 - 1/R12)^2 + (1/R21 - 1/R22)^2
                       + 2 (1/R11 - 1/R12)(1/R21 - 1/R22) cos 2 zeta)

  MISPRINT fixed: the paper's eq. (5) lacks the factor 2 on the cross term.
  (The factor follows from adding the two curvature tensors; the test suite
  checks the formula against the eigenvalues of the tensor sum.)
  Convex surfaces have positive radii, concave negative, flat ``inf``.

* section 4.2, elliptical contact. With semi-axes ``a >= b`` (``a`` along the
  direction of the smaller relative curvature ``A``), eccentricity
  ``e = sqrt(1 - b^2/a^2)``, complete elliptic integrals ``K(e), E(e)`` and
  ``p0 = 3 P / (2 pi a b)``::

      A = p0 b / (E* a^2 e^2) [K(e) - E(e)]
      B = p0 b / (E* a^2 e^2) [(a^2/b^2) E(e) - K(e)]
      delta = p0 b K(e) / E*                          (approach of distant points)

  Hence ``B/A = [E/(1 - e^2) - K] / (K - E)``, a function of ``e`` only: it is
  solved for ``e`` first, then ``a^3 = 3 P (K - E) / (2 pi E* A e^2)``.
  ``scipy.special.ellipk/ellipe`` take the parameter ``m = e^2``. To avoid the
  cancellation in ``K - E`` and ``E - (1 - m) K`` for nearly circular contacts
  both differences are evaluated with Carlson's symmetric integral
  (DLMF 19.25.1): ``K - E = m R_D(0, 1-m, 1)/3`` and
  ``E - (1-m) K = m (1-m) R_D(0, 1, 1-m)/3``, so
  ``B/A = R_D(0, 1, 1-m) / R_D(0, 1-m, 1)`` exactly.

* the circular limit ``A = B = 1/(2R)`` gives ``a = (3 P R / (4 E*))^(1/3)``,
  ``delta = a^2 / R``, ``p0 = 3 P / (2 pi a^2)`` (same equations, e = 0).

Force-approach law: for fixed ``A, B`` the shape ``e`` does not depend on the
load, so ``delta = delta_1 P^(2/3)`` and ``P = K_h delta^(3/2)``.

Comparison approximations: Brewe, D. E. & Hamrock, B. J., "Simplified solution
for elliptical-contact deformation between two elastic solids", J. Lubr.
Technol. 99(4), 1977, 485-487 (also Hamrock & Dowson, *Ball Bearing
Lubrication*, Wiley 1981): ``k = alpha^(2/pi)``, ``Ebar = 1 + q/alpha``,
``Fbar = pi/2 + q ln(alpha)``, ``q = pi/2 - 1``, ``alpha = R_y/R_x = B/A``.
They quote errors of a few per cent for ``1 <= alpha <= 100``.

Line contact of a cylinder of length ``l`` (no crowning): half width from
Johnson section 4.3, ``b = sqrt(4 P' R / (pi E*))`` with ``P' = P/l``,
``p0 = 2 P' / (pi b)``; the approach, which plane-strain theory leaves
undetermined, from Lundberg's finite-length formula (G. Lundberg, "Elastische
Beruehrung zweier Halbraeume", Forsch. Ingenieurwes. 10(5), 1939, 201-211; the
form used in rolling-bearing analysis, e.g. Harris & Kotzalas, *Rolling Bearing
Analysis*)::

    delta = P / (pi l E*) [1.8864 + ln(l / (2 b))]

(written with ``1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2``; for equal materials
``P / (pi l E*) = 2 P (1 - nu^2) / (pi E l)``, Lundberg's own form).

Secant foundation modulus (paper eq. 2, Fig. 6): ``k_elf = F_s / (delta(F_s) l)``.
The paper's eq. (3) is not legible in the copy used and is replaced by the
above.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "effective_modulus",
    "relative_curvatures",
    "EllipticalContact",
    "elliptical_contact",
    "ellipse_shape",
    "circular_contact",
    "hamrock_brewe_contact",
    "approach_point",
    "hertz_point_constant",
    "load_from_approach_point",
    "LineContact",
    "line_contact",
    "approach_line",
    "secant_foundation_modulus",
]

LUNDBERG_CONSTANT = 1.8864


def effective_modulus(E1: float, nu1: float, E2: float, nu2: float) -> float:
    """Contact modulus ``E* = 1 / ((1-nu1^2)/E1 + (1-nu2^2)/E2)`` (Johnson)."""
    return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2)


def _curvature(radius) -> float:
    radius = float(radius)
    if radius == 0.0:
        raise ValueError("a principal radius of 0 is not allowed (use inf for flat)")
    return 0.0 if np.isinf(radius) else 1.0 / radius


def relative_curvatures(R11, R12, R21, R22, zeta):
    """Relative curvatures ``(A, B)``, ``A <= B``, of two bodies in contact.

    Parameters
    ----------
    R11, R12 : float
        Principal radii of body 1 [m]; positive convex, negative concave,
        ``numpy.inf`` flat.
    R21, R22 : float
        Principal radii of body 2 [m], same convention.
    zeta : float
        Angle between the principal direction of ``R11`` and that of ``R21``
        [rad].

    Returns
    -------
    A, B : float
        Half the principal relative curvatures [1/m] (gap ``A x^2 + B y^2``),
        with the corrected factor 2 on the cross term (module docstring).
        ``A <= 0`` means the surfaces are not in non-conforming point contact
        (``A == 0``: line contact).
    """
    c11, c12, c21, c22 = (_curvature(r) for r in (R11, R12, R21, R22))
    total = 0.5 * (c11 + c12 + c21 + c22)
    d1 = c11 - c12
    d2 = c21 - c22
    disc = d1 * d1 + d2 * d2 + 2.0 * d1 * d2 * np.cos(2.0 * zeta)
    diff = 0.5 * np.sqrt(max(disc, 0.0))
    return 0.5 * (total - diff), 0.5 * (total + diff)


def ellipse_shape(A: float, B: float):
    """Solve ``B/A`` for the contact ellipse: returns ``(m, b_over_a)``.

    ``m = e^2 = 1 - (b/a)^2``, from ``B/A = R_D(0,1,1-m)/R_D(0,1-m,1)``
    (Johnson section 4.2; see module docstring). Solved by Brent's method in
    ``log(b/a)`` to ``~1e-15`` relative.
    """
    # scipy imported here, not at the top: the line contact (what a case check needs) uses numpy alone,
    # and a command line that only validates a case should not wait for scipy (~0.6 s)
    from scipy.optimize import brentq
    from scipy.special import elliprd

    if not (A > 0.0 and B > 0.0):
        raise ValueError(f"elliptical contact needs A > 0 and B > 0, got A={A!r}, B={B!r}")
    lo, hi = (A, B) if A <= B else (B, A)
    ratio = hi / lo
    if ratio == 1.0:
        return 0.0, 1.0

    def residual(log_q):
        q2 = np.exp(2.0 * log_q)
        return np.log(elliprd(0.0, 1.0, q2) / elliprd(0.0, q2, 1.0)) - np.log(ratio)

    # B/A ~ (a/b)^(pi/2)-ish: (b/a) >= ratio**-1 bounds the root from below
    log_q_min = -1.0 - np.log(ratio)
    log_q = brentq(residual, log_q_min, 0.0, xtol=1e-16, rtol=1e-15, maxiter=200)
    q = np.exp(log_q)
    return 1.0 - q * q, q


@dataclass(frozen=True)
class EllipticalContact:
    """Result of a Hertz elliptical point contact (Johnson section 4.2).

    Attributes
    ----------
    a, b : float
        Semi-axes [m], ``a >= b``; ``a`` lies along the direction of ``A``.
    approach : float
        Mutual approach of distant points ``delta`` [m].
    p_max : float
        Maximum pressure ``p0 = 3 P / (2 pi a b)`` [Pa].
    eccentricity : float
        ``e = sqrt(1 - b^2/a^2)``.
    load : float
        Normal load ``P`` [N].
    A, B : float
        Relative curvatures used [1/m].
    e_star : float
        Contact modulus [Pa].
    K, E : float
        Complete elliptic integrals at ``m = e^2``.
    """

    a: float
    b: float
    approach: float
    p_max: float
    eccentricity: float
    load: float
    A: float
    B: float
    e_star: float
    K: float
    E: float

    @property
    def ellipticity(self) -> float:
        """Axis ratio ``k = a / b >= 1``."""
        return self.a / self.b

    @property
    def tangent_stiffness(self) -> float:
        """``dP/d delta = 3 P / (2 delta)`` [N/m]."""
        return 1.5 * self.load / self.approach

    @property
    def secant_stiffness(self) -> float:
        """``P / delta`` [N/m]."""
        return self.load / self.approach


def elliptical_contact(A: float, B: float, e_star: float, load: float) -> EllipticalContact:
    """Hertz elliptical contact from the complete elliptic integrals.

    Parameters
    ----------
    A, B : float
        Relative curvatures [1/m] (:func:`relative_curvatures`); any order,
        both positive. ``A == B`` is the circular contact.
    e_star : float
        Contact modulus [Pa] (:func:`effective_modulus`).
    load : float
        Normal load [N] (positive).

    Returns
    -------
    EllipticalContact
    """
    from scipy.special import ellipe, ellipkm1, elliprd  # see ellipse_shape

    if load <= 0.0:
        raise ValueError(f"load must be positive, got {load!r}")
    if e_star <= 0.0:
        raise ValueError(f"e_star must be positive, got {e_star!r}")
    lo = min(A, B)
    hi = max(A, B)
    m, q = ellipse_shape(lo, hi)
    q2 = q * q
    k_minus_e_over_m = elliprd(0.0, q2, 1.0) / 3.0  # (K - E)/m, stable for m -> 0
    a = (3.0 * load * k_minus_e_over_m / (2.0 * np.pi * e_star * lo)) ** (1.0 / 3.0)
    b = q * a
    p0 = 3.0 * load / (2.0 * np.pi * a * b)
    K = float(ellipkm1(q2))  # K(m) with m = 1 - q^2, accurate for m -> 1
    E = float(ellipe(m))
    delta = p0 * b * K / e_star
    return EllipticalContact(
        a=float(a),
        b=float(b),
        approach=float(delta),
        p_max=float(p0),
        eccentricity=float(np.sqrt(m)),
        load=float(load),
        A=float(lo),
        B=float(hi),
        e_star=float(e_star),
        K=K,
        E=E,
    )


def circular_contact(radius: float, e_star: float, load: float) -> EllipticalContact:
    """Circular Hertz contact (sphere on flat, or two spheres) of reduced radius.

    ``1/R = 1/R1 + 1/R2``; closed form ``a = (3PR/(4E*))^(1/3)``,
    ``delta = a^2/R``, ``p0 = 3P/(2 pi a^2)`` (Johnson section 4.2).
    """
    if load <= 0.0 or radius <= 0.0 or e_star <= 0.0:
        raise ValueError("radius, e_star and load must be positive")
    a = (3.0 * load * radius / (4.0 * e_star)) ** (1.0 / 3.0)
    A = 0.5 / radius
    return EllipticalContact(
        a=a,
        b=a,
        approach=a * a / radius,
        p_max=3.0 * load / (2.0 * np.pi * a * a),
        eccentricity=0.0,
        load=float(load),
        A=A,
        B=A,
        e_star=float(e_star),
        K=np.pi / 2.0,
        E=np.pi / 2.0,
    )


def hamrock_brewe_contact(A: float, B: float, e_star: float, load: float) -> EllipticalContact:
    """Brewe-Hamrock (1977) approximate elliptical contact, for comparison.

    With ``R_x = 1/(2 B)``, ``R_y = 1/(2 A)`` (``A <= B``), ``alpha = R_y/R_x``,
    ``1/R = 1/R_x + 1/R_y`` and Hamrock's ``E' = 2 E*``::

        k = alpha^(2/pi), Ebar = 1 + q/alpha, Fbar = pi/2 + q ln alpha
        a = (6 k^2 Ebar P R / (pi E'))^(1/3)      (semi-axis along y)
        b = (6 Ebar P R / (pi k E'))^(1/3)
        delta = Fbar (9/(2 Ebar R) (P / (pi k E'))^2)^(1/3)

    The returned ``K, E`` fields hold ``Fbar, Ebar``.
    """
    lo, hi = min(A, B), max(A, B)
    if lo <= 0.0:
        raise ValueError("A and B must be positive")
    alpha = hi / lo
    q = np.pi / 2.0 - 1.0
    k = alpha ** (2.0 / np.pi)
    e_bar = 1.0 + q / alpha
    f_bar = np.pi / 2.0 + q * np.log(alpha)
    R = 1.0 / (2.0 * (lo + hi))
    e_prime = 2.0 * e_star
    a = (6.0 * k * k * e_bar * load * R / (np.pi * e_prime)) ** (1.0 / 3.0)
    b = (6.0 * e_bar * load * R / (np.pi * k * e_prime)) ** (1.0 / 3.0)
    delta = f_bar * (9.0 / (2.0 * e_bar * R) * (load / (np.pi * k * e_prime)) ** 2) ** (1.0 / 3.0)
    return EllipticalContact(
        a=a,
        b=b,
        approach=delta,
        p_max=3.0 * load / (2.0 * np.pi * a * b),
        eccentricity=float(np.sqrt(1.0 - 1.0 / (k * k))),
        load=float(load),
        A=lo,
        B=hi,
        e_star=float(e_star),
        K=f_bar,
        E=e_bar,
    )


def hertz_point_constant(A: float, B: float, e_star: float) -> float:
    """``K_h`` of the point-contact force-approach law ``P = K_h delta^(3/2)``."""
    delta_1 = elliptical_contact(A, B, e_star, 1.0).approach
    return delta_1**-1.5


def approach_point(A: float, B: float, e_star: float, load):
    """Hertz approach ``delta(P) = delta_1 P^(2/3)`` [m] (vectorised in load)."""
    delta_1 = elliptical_contact(A, B, e_star, 1.0).approach
    load = np.asarray(load, dtype=float)
    return delta_1 * np.maximum(load, 0.0) ** (2.0 / 3.0)


def load_from_approach_point(A: float, B: float, e_star: float, delta):
    """Inverse of :func:`approach_point`: ``P = K_h max(delta, 0)^(3/2)``."""
    return hertz_point_constant(A, B, e_star) * np.maximum(np.asarray(delta, float), 0.0) ** 1.5


@dataclass(frozen=True)
class LineContact:
    """Result of a cylinder line contact of finite length.

    Attributes
    ----------
    half_width : float
        Hertz half width ``b = sqrt(4 P' R / (pi E*))`` [m].
    approach : float
        Lundberg approach [m].
    p_max : float
        ``p0 = 2 P' / (pi b)`` [Pa].
    load, length, radius, e_star : float
        Inputs (radius is the reduced radius ``R``).
    """

    half_width: float
    approach: float
    p_max: float
    load: float
    length: float
    radius: float
    e_star: float

    @property
    def secant_stiffness(self) -> float:
        """``P / delta`` [N/m]."""
        return self.load / self.approach


def approach_line(load, length: float, radius: float, e_star: float):
    """Lundberg approach of a cylinder line contact (vectorised in load).

    ``delta = P/(pi l E*) [1.8864 + ln(l/(2b))]``, ``b = sqrt(4 P R/(pi l E*))``.
    Zero for non-positive load.
    """
    P = np.asarray(load, dtype=float)
    Pp = np.maximum(P, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        b = np.sqrt(4.0 * Pp * radius / (np.pi * length * e_star))
        delta = Pp / (np.pi * length * e_star) * (LUNDBERG_CONSTANT + np.log(length / (2.0 * b)))
    delta = np.where(Pp > 0.0, delta, 0.0)
    return delta[()] if delta.ndim == 0 else delta


def line_contact(load: float, length: float, radius: float, e_star: float) -> LineContact:
    """Line contact of a cylinder (reduced radius ``radius``) over ``length``.

    Parameters
    ----------
    load : float
        Total normal load [N].
    length : float
        Contact length ``l`` [m].
    radius : float
        Reduced radius ``R`` with ``1/R = 1/R1 + 1/R2`` (convex positive) [m].
    e_star : float
        Contact modulus [Pa].
    """
    if load <= 0.0 or length <= 0.0 or radius <= 0.0 or e_star <= 0.0:
        raise ValueError("load, length, radius and e_star must be positive")
    per_length = load / length
    b = np.sqrt(4.0 * per_length * radius / (np.pi * e_star))
    if 2.0 * b >= length:
        raise ValueError("contact width exceeds the length: not a line contact")
    return LineContact(
        half_width=float(b),
        approach=float(approach_line(load, length, radius, e_star)),
        p_max=float(2.0 * per_length / (np.pi * b)),
        load=float(load),
        length=float(length),
        radius=float(radius),
        e_star=float(e_star),
    )


def secant_foundation_modulus(load: float, approach_fn: Callable[[float], float], engaged_length: float) -> float:
    """Secant Winkler modulus ``k_elf = F_s / (delta(F_s) l)`` (paper eq. 2).

    Parameters
    ----------
    load : float
        Synchronisation load ``F_s`` [N] (the secant point A of the paper's
        Fig. 6).
    approach_fn : callable
        ``delta(P)`` [m], e.g. ``lambda P: approach_line(P, l, R, E*)``.
    engaged_length : float
        Engaged pin length ``l`` [m].

    Returns
    -------
    float
        Foundation stiffness per unit length [N/m^2].
    """
    delta = float(approach_fn(load))
    if not (delta > 0.0 and engaged_length > 0.0):
        raise ValueError("approach and engaged length must be positive")
    return load / (delta * engaged_length)
