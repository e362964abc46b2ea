"""Force-penetration laws of one groove flank, per pin node.

A flank law maps the penetrations ``d_i`` of the pin nodes into one flank to
the node forces ``F_i(d_i) >= 0`` and their tangents ``dF_i/dd_i``, both zero
for ``d_i <= 0`` (:class:`cam_fem.pin.PinModel` applies the same law to both
flanks). With the tributary length ``l_i`` of node ``i`` and the engaged
length ``l`` the laws are

* linear secant: ``F_i = k_i d_i`` with ``k_i = k_elf l_i``
  (:class:`LinearFlankLaw`; Pennestrì et al. 2004, eq. 2 and the text below
  it), or
* nonlinear Hertz: ``F_i = (l_i / l) P(d_i)`` with ``P(d)`` the
  force-approach law of the whole contact (point contact
  ``P = K_h d^(3/2)``, :class:`HertzPointFlankLaw`, or the Lundberg line
  contact inverted, :class:`HertzLineFlankLaw`).

Both give the same node forces when the whole pin is pressed uniformly with
the synchronising load ``F_s``: the secant of the nonlinear law at ``F_s``
*is* the linear law. The second derivative ``d^2F_i/dd_i^2``
(:meth:`FlankLaw.tangent_derivative`) enters the Jacobian of the dynamics
through the Kelvin-Voigt flank damping ``eta k_t(d) d_dot``.
"""

from __future__ import annotations

import numpy as np

from . import hertz

__all__ = [
    "FlankLaw",
    "LinearFlankLaw",
    "HertzPointFlankLaw",
    "HertzLineFlankLaw",
]


class FlankLaw:
    """Per-node force-penetration law of one flank.

    Subclasses implement :meth:`force_and_tangent` for a vector of
    penetrations ``d`` (one per node): ``F_i(d_i) >= 0`` and ``dF_i/dd_i``,
    both zero for ``d_i <= 0``.
    """

    def force_and_tangent(self, d: np.ndarray):  # pragma: no cover - abstract
        """Node forces and tangents of the penetrations ``d``.

        Parameters
        ----------
        d : ndarray
            Penetrations [m], one per node (or stacks of them, last axis).

        Returns
        -------
        force, tangent : ndarray
            ``F_i(d_i)`` [N] and ``dF_i/dd_i`` [N/m], same shape as ``d``.
        """
        raise NotImplementedError

    def tangent_derivative(self, d: np.ndarray) -> np.ndarray:
        """``d^2 F_i / d d_i^2`` [N/m^2] (zero for a piecewise linear law)."""
        return np.zeros_like(np.asarray(d, dtype=float))


class LinearFlankLaw(FlankLaw):
    """Linear secant springs ``F_i = k_i max(d_i, 0)``.

    Parameters
    ----------
    node_stiffness : array_like
        Nodal spring stiffness ``k_i = k_elf l_i`` [N/m].
    """

    def __init__(self, node_stiffness):
        self.node_stiffness = np.asarray(node_stiffness, dtype=float)

    def force_and_tangent(self, d):
        """``k_i d_i`` and ``k_i`` where ``d_i > 0``, else zero."""
        active = d > 0.0
        kt = np.where(active, self.node_stiffness, 0.0)
        return kt * d, kt


class HertzPointFlankLaw(FlankLaw):
    """Hertz point-contact law shared by the nodes: ``F_i = f_i K_h d_i^(3/2)``.

    Parameters
    ----------
    hertz_constant : float
        ``K_h`` of the whole contact, ``P = K_h delta^(3/2)``
        (:func:`cam_fem.hertz.hertz_point_constant`).
    fractions : array_like
        Tributary fractions ``f_i = l_i / l`` (sum 1 over the engaged nodes).
    """

    def __init__(self, hertz_constant: float, fractions):
        self.hertz_constant = float(hertz_constant)
        self.fractions = np.asarray(fractions, dtype=float)

    def force_and_tangent(self, d):
        """``f_i K_h d_i^(3/2)`` and ``3/2 f_i K_h d_i^(1/2)`` (zero for ``d_i <= 0``)."""
        dp = np.maximum(d, 0.0)
        root = np.sqrt(dp)
        c = self.fractions * self.hertz_constant
        return c * dp * root, 1.5 * c * root

    def tangent_derivative(self, d):
        """``3/4 f_i K_h d_i^(-1/2)`` (zero for ``d_i <= 0``)."""
        dp = np.maximum(d, 0.0)
        with np.errstate(divide="ignore"):
            out = np.where(
                dp > 0.0, 0.75 * self.fractions * self.hertz_constant / np.sqrt(np.where(dp > 0.0, dp, 1.0)), 0.0
            )
        return out


#: fixed-point steps of :meth:`HertzLineFlankLaw.closed_form` (its accuracy is measured in its docstring)
CLOSED_FORM_ITERATIONS = 12


class HertzLineFlankLaw(FlankLaw):
    """Lundberg line-contact law shared by the nodes: ``F_i = f_i P(d_i)``.

    ``P(delta)`` inverts :func:`cam_fem.hertz.approach_line` (Newton in
    ``log P``, converged to 1e-14 in ``log P``); ``dP/d delta = 1/(c (X -
    1/2))`` with ``c = 1/(pi l E*)`` and ``X = 1.8864 + ln(l/(2b))``.
    Lundberg's law stops being monotonic when ``X`` falls to 1/2 (half width
    ``b`` of the order of ``l``, loads ~1e7 N for the default pin, far outside
    its range). Beyond ``X = 1`` the law is continued linearly with the
    tangent there, so that trial states of the integrators with absurd
    penetrations stay finite.

    Parameters
    ----------
    length : float
        Engaged (contact) length ``l`` [m].
    radius : float
        Reduced radius ``R`` of the line contact [m] (the pin radius on a
        flat flank).
    e_star : float
        Contact modulus ``E*`` [Pa] (:func:`cam_fem.hertz.effective_modulus`).
    fractions : array_like
        Tributary fractions ``f_i = l_i / l`` (sum 1 over the engaged nodes).
    """

    def __init__(self, length: float, radius: float, e_star: float, fractions):
        self.length = float(length)
        self.radius = float(radius)
        self.e_star = float(e_star)
        self.fractions = np.asarray(fractions, dtype=float)
        self._c = 1.0 / (np.pi * self.length * self.e_star)
        # cap where X = 1: b_cap = (l/2) exp(C - 1), P from b = sqrt(4 P R/(pi l E*))
        b_cap = 0.5 * self.length * np.exp(hertz.LUNDBERG_CONSTANT - 1.0)
        self._p_cap = b_cap**2 * np.pi * self.length * self.e_star / (4.0 * self.radius)
        self._delta_cap = self._c * self._p_cap
        self._kt_cap = 2.0 / self._c
        # A + ln(c)/2 of closed_form's B = A + ln(c/delta)/2
        self._bracket_offset = (
            hertz.LUNDBERG_CONSTANT
            + np.log(0.5 * self.length)
            - 0.5 * np.log(4.0 * self.radius / (np.pi * self.length * self.e_star))
            + 0.5 * np.log(self._c)
        )

    def _bracket(self, P):
        """``X = 1.8864 + ln(l / (2 b(P)))``."""
        b = np.sqrt(4.0 * P * self.radius / (np.pi * self.length * self.e_star))
        return hertz.LUNDBERG_CONSTANT + np.log(self.length / (2.0 * b))

    def load(self, delta):
        """Total load ``P(delta)`` [N] of the whole contact.

        Parameters
        ----------
        delta : array_like
            Approach [m]; zero load for ``delta <= 1e-30``.

        Returns
        -------
        ndarray
            ``P`` [N], at least one-dimensional.
        """
        delta = np.atleast_1d(np.asarray(delta, dtype=float))
        out = np.zeros_like(delta)
        # below 1e-30 m the force is < 1e-19 N: treated as no contact
        pos = (delta > 1e-30) & (delta <= self._delta_cap)
        big = delta > self._delta_cap
        out[big] = self._p_cap + (delta[big] - self._delta_cap) * self._kt_cap
        if not np.any(pos):
            return out
        dpos = delta[pos]
        c = self._c
        log_cap = np.log(self._p_cap)
        # start from the secant with ln(l/2b) ~ 4
        logp = np.minimum(np.log(dpos / (c * (hertz.LUNDBERG_CONSTANT + 4.0))), log_cap)
        target = np.log(dpos)
        for _ in range(60):
            bracket = self._bracket(np.exp(logp))
            resid = np.log(c * bracket) + logp - target
            step = resid / (1.0 - 0.5 / bracket)
            logp = np.minimum(logp - step, log_cap)
            if np.max(np.abs(step)) < 1e-14:
                break
        out[pos] = np.exp(logp)
        return out

    def closed_form(self, delta, ops=np, curvature: bool = False):
        """``(P, dP/d delta)`` of the whole contact by :data:`CLOSED_FORM_ITERATIONS` fixed-point steps, in any medium.

        With ``X = 1.8864 + ln(l/(2b)) = A - ln(P)/2`` (``A = 1.8864 +
        ln(l/2) - ln(4 R/(pi l E*))/2``) the law ``delta = c P X`` reads
        ``X = B + ln(X)/2`` with ``B = A + ln(c/delta)/2``; from ``X = B``
        the map contracts by ``1/(2X)``: ``X`` is above 3
        for loads below 1e5 N on the default pin (``1/(2X) < 0.17``), and 1
        at the cap (``1/2``). Then ``P = delta/(c X)`` and ``dP/d delta =
        1/(c (X - 1/2))``; beyond the cap the linear continuation of
        :meth:`load`. Measured against :meth:`load` and its tangent on the
        default pin: relative 8e-12 and 9e-12 up to 1e5 N (a hundred times
        the synchronization load); on pins of 4-20 mm contact length and 3-8
        mm radius within 5e-9 up to a tenth of the cap load; 3.6e-6 and
        6.7e-6 next to the cap (2e7 N on the default pin, outside any use of
        the law).

        ``ops`` provides ``log``, ``minimum``, ``maximum`` and ``where`` (numpy,
        or a compiled medium: the formula has a fixed number of operations,
        no loop on the value). ``delta`` below 1e-30 m is treated as 1e-30 m:
        the caller masks the nodes off the flank. With ``curvature`` (numpy
        only) also ``d^2P/d delta^2 = c k_t^3 / (2 P)`` (zero beyond the cap),
        as :meth:`tangent_derivative`.
        """
        clipped = ops.minimum(ops.maximum(delta, 1e-30), self._delta_cap)
        base = self._bracket_offset - 0.5 * ops.log(clipped)
        bracket = base
        for _ in range(CLOSED_FORM_ITERATIONS):
            bracket = base + 0.5 * ops.log(bracket)
        beyond = delta > self._delta_cap
        load = ops.where(beyond, self._p_cap + (delta - self._delta_cap) * self._kt_cap, clipped / (self._c * bracket))
        tangent = ops.where(beyond, self._kt_cap, 1.0 / (self._c * (bracket - 0.5)))
        if not curvature:
            return load, tangent
        return load, tangent, np.where(beyond, 0.0, self._c * tangent**3 / (2.0 * load))

    def _total_tangent(self, P):
        """``dP/d delta = 1 / (c (X - 1/2))`` of the whole contact (``X >= 1``)."""
        kt = np.zeros_like(P)
        pos = P > 0.0
        if np.any(pos):
            X = np.maximum(self._bracket(np.minimum(P[pos], self._p_cap)), 1.0)
            kt[pos] = 1.0 / (self._c * (X - 0.5))
        return kt

    def force_and_tangent(self, d):
        """``f_i P(d_i)`` and ``f_i dP/d delta (d_i)``."""
        P = self.load(d)
        return self.fractions * P, self.fractions * self._total_tangent(P)

    def tangent_derivative(self, d):
        """``f_i d^2P/d delta^2 (d_i)`` (zero on the linear continuation)."""
        P = self.load(d)
        out = np.zeros_like(P)
        pos = (P > 0.0) & (P < self._p_cap)
        if np.any(pos):
            kt = self._total_tangent(P[pos])
            out[pos] = self._c * kt**3 / (2.0 * P[pos])
        return self.fractions * out
