"""The polynomial family of rise laws: 3-4-5 plus a shape term with free coefficients.

The normalised lift over the rise ``u = theta / beta`` in ``[0, 1]`` is::

    y(u) = 10 u^3 - 15 u^4 + 6 u^5 + m(u) q(u),
    m(u) = u^3 (1 - u)^3,    q(u) = sum_k c_k P_k(2 u - 1),  k = 0 .. n-1,

with ``P_k`` the Legendre polynomials. ``m`` and its first two derivatives
vanish at both ends, so every coefficient vector keeps ``y(0) = 0``,
``y(1) = 1`` and zero velocity and acceleration at both ends (no velocity step,
no acceleration jump at the dwells); ``c = 0`` is the 3-4-5 polynomial. The jerk
at the ends is ``y'''(0) = 60 + 6 q(0)`` and ``y'''(1) = 60 - 6 q(1)``.

Legendre polynomials in ``2u - 1`` split the shapes by symmetry: the odd ones
(``c_1``, ``c_3``, ...) keep the point symmetry ``y(1 - u) = 1 - y(u)`` of the
3-4-5, cycloidal and harmonic laws, the even ones (``c_0``, ``c_2``, ...) shift
the lift towards one end of the rise. Orthogonality keeps the least-squares fit
of a target law well conditioned (:func:`fit_coefficients`; the cycloidal law
is ``c = (0, 3.890)`` to 0.9 % of its peak acceleration and
``(0, 3.632, 0, -0.244)`` to 0.034 %).

Monotonicity (the groove must never turn back): the velocity factors as::

    y'(u) = u^2 (1 - u)^2 r(u),   r(u) = 30 + 3 (1 - 2u) q(u) + u (1 - u) q'(u),

so the lift is non-decreasing exactly when the polynomial ``r`` is
non-negative on ``[0, 1]``; ``r / 30`` is the ratio of the law's velocity to the
3-4-5 law's (:func:`velocity_margin`, from the roots of ``r'``). The laws that
pass form a bounded convex set of coefficients (``y'`` is linear in ``c`` and
integrates to 1 for every ``c``, so a large enough coefficient makes it negative
somewhere). Its bounding box, from a linear program on 2001 points, for 1 to 6
coefficients: ``c_0`` within +-10, +-26, +-40, +-63, +-85, +-122; the largest
range of any coefficient is ``c_1`` within [-379, 17] for six coefficients
(``docs/cam_fem.md``, section 1). :data:`COEFFICIENT_BOUND` is wider than every
one of these boxes.

Every formula here uses only arithmetic on ``u``, so one evaluation serves
floats, numpy arrays and compiled symbolic expressions
(:class:`cam_fem.motion_laws.PolynomialFamily`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.polynomial import Legendre, Polynomial
from numpy.polynomial import legendre as legendre_series
from numpy.polynomial import polynomial as power_series

__all__ = [
    "MAX_COEFFICIENTS",
    "COEFFICIENT_BOUND",
    "checked_coefficients",
    "velocity_margin",
    "end_jerks",
    "shape_series",
    "shape_term",
    "fit_coefficients",
]

#: Most coefficients: six reproduce the cycloidal law to 1e-5 of its peak acceleration; a higher
#: degree only adds waves to the acceleration (and terms to the compiled groove expression).
MAX_COEFFICIENTS = 6
#: Largest magnitude of a coefficient: every monotone law of up to six coefficients lies within +-379
#: (module docstring), so the bound refuses no admissible law and stops a unit or typing mistake early.
COEFFICIENT_BOUND = 400.0
#: Velocity ratio to the 3-4-5 law accepted as zero: polynomial round-off of a law on the monotone boundary.
_MARGIN_TOLERANCE = 1e-9


def _shape_polynomial(coefficients: Sequence[float]) -> Polynomial:
    """``q(u)`` as a power series in ``u``."""
    return Legendre(np.asarray(coefficients, dtype=float), domain=[0.0, 1.0]).convert(kind=Polynomial)


def velocity_margin(coefficients: Sequence[float]) -> tuple[float, float]:
    """Smallest ratio of the law's velocity to the 3-4-5 law's over the rise, and where it occurs.

    Parameters
    ----------
    coefficients : sequence of float
        ``c_0 .. c_{n-1}``.

    Returns
    -------
    tuple of float
        ``(min r(u) / 30, u)`` over ``[0, 1]``, exact up to round-off (the
        minimum is at an end or at a real root of ``r'``). Negative: the lift
        decreases near ``u``. 1 for ``c = 0``.
    """
    q = _shape_polynomial(coefficients)
    u = Polynomial([0.0, 1.0])
    ratio = (30.0 + 3.0 * (1.0 - 2.0 * u) * q + (u - u * u) * q.deriv()) / 30.0
    candidates = [0.0, 1.0] + [
        float(root.real) for root in ratio.deriv().roots() if abs(root.imag) < 1e-9 and 0.0 < root.real < 1.0
    ]
    values = ratio(np.array(candidates))
    lowest = int(np.argmin(values))
    return float(values[lowest]), candidates[lowest]


def checked_coefficients(coefficients: Sequence[float]) -> tuple[float, ...]:
    """The coefficients as floats, if they give a shift law.

    Raises
    ------
    ValueError
        With the reason: not 1 to :data:`MAX_COEFFICIENTS` finite numbers,
        one beyond :data:`COEFFICIENT_BOUND`, or a lift that decreases
        somewhere in the rise (the groove would pull the sleeve back).
    """
    values = tuple(float(value) for value in coefficients)
    if not 1 <= len(values) <= MAX_COEFFICIENTS:
        raise ValueError(f"needs 1 to {MAX_COEFFICIENTS} coefficients, got {len(values)}")
    if not all(math.isfinite(value) for value in values):
        raise ValueError("coefficients must be finite numbers")
    beyond = [index for index, value in enumerate(values) if abs(value) > COEFFICIENT_BOUND]
    if beyond:
        raise ValueError(
            f"coefficient {beyond[0]} is beyond +-{COEFFICIENT_BOUND:g}, where no law of the family is monotone"
        )
    margin, where = velocity_margin(values)
    if margin < -_MARGIN_TOLERANCE:
        raise ValueError(
            f"the lift decreases near u = {where:.3f} of the rise (its velocity is {margin:.3g} times the "
            "3-4-5 law's there): a groove that turns back would pull the sleeve back"
        )
    return values


def end_jerks(coefficients: Sequence[float]) -> tuple[float, float]:
    """Normalised jerk ``y'''`` at the start and at the end of the rise (the jumps to the dwells)."""
    q = _shape_polynomial(coefficients)
    return 60.0 + 6.0 * float(q(0.0)), 60.0 - 6.0 * float(q(1.0))


def shape_series(coefficients: Sequence[float]) -> tuple[tuple[float, ...], ...]:
    """Power series in ``x = 2u - 1`` of ``q``, ``dq/du``, ``d2q/du2``, ``d3q/du3`` (Python floats).

    Plain floats, so that the series multiply symbolic expressions as well as arrays.
    """
    series = legendre_series.leg2poly(np.asarray(coefficients, dtype=float))
    derivatives = [series]
    for _ in range(3):
        derivatives.append(2.0 * power_series.polyder(derivatives[-1]))  # d/du = 2 d/dx
    return tuple(tuple(float(a) for a in derivative) for derivative in derivatives)


def _horner(series: Sequence[float], x):
    value = series[-1]
    for coefficient in reversed(series[:-1]):
        value = value * x + coefficient
    return value


def shape_term(u, series: Sequence[Sequence[float]]):
    """``m q`` and its first three derivatives at ``u`` (floats, arrays or symbolic expressions).

    ``m = p^3`` with ``p = u (1 - u)`` is written through ``p`` so that ``m``,
    ``m'`` and ``m''`` are exactly zero at ``u = 0`` and ``u = 1``: the ends of
    the rise hold to the last bit.

    Parameters
    ----------
    u
        Normalised angle in ``[0, 1]``.
    series
        :func:`shape_series` of the coefficients.
    """
    x = 2.0 * u - 1.0
    q, dq, ddq, dddq = (_horner(derivative, x) for derivative in series)
    p = u * (1.0 - u)
    dp = 1.0 - 2.0 * u  # and p'' = -2
    m = p * p * p
    dm = 3.0 * p * p * dp
    ddm = 6.0 * p * dp * dp - 6.0 * p * p
    dddm = 6.0 * dp * dp * dp - 36.0 * p * dp
    return (
        m * q,
        dm * q + m * dq,
        ddm * q + 2.0 * dm * dq + m * ddq,
        dddm * q + 3.0 * ddm * dq + 3.0 * dm * ddq + m * dddq,
    )


def fit_coefficients(target: Callable, count: int, samples: int = 2001) -> tuple[float, ...]:
    """Least-squares coefficients whose lift approximates a target normalised lift.

    Parameters
    ----------
    target : callable
        ``y(u)`` on an array of ``u`` in ``[0, 1]`` with ``y(0) = 0``, ``y(1) = 1``
        (e.g. ``cycloidal(1.0, 1.0).lift``).
    count : int
        Number of coefficients, 1 to :data:`MAX_COEFFICIENTS`.
    samples : int
        Equally spaced points of the fit.

    Returns
    -------
    tuple of float
        ``c_0 .. c_{count-1}`` minimising the squared lift error over the samples
        (not checked for monotonicity: :func:`checked_coefficients` does).
    """
    if not 1 <= count <= MAX_COEFFICIENTS:
        raise ValueError(f"count must be 1 to {MAX_COEFFICIENTS}, got {count}")
    u = np.linspace(0.0, 1.0, samples)
    residual = np.asarray(target(u), dtype=float) - (10.0 * u**3 - 15.0 * u**4 + 6.0 * u**5)
    m = (u * (1.0 - u)) ** 3
    columns = np.stack([m * legendre_series.legval(2.0 * u - 1.0, np.eye(count)[k]) for k in range(count)], axis=1)
    solution, *_ = np.linalg.lstsq(columns, residual, rcond=None)
    return tuple(float(value) for value in solution)
