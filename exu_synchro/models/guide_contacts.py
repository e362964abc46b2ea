"""Coordinates running in a guide with clearance: the contacts of a pin with the flanks of its groove.

:class:`GuideContacts` declares them as data with one fixed law, so that an
integrator can realise them with a compiled element (the Exudyn adapter:
limit-stop connectors, or connectors with a compiled law, to a guide
coordinate whose motion is a compiled expression; no Python call per step)
while another evaluates the same law in Python (:meth:`GuideContacts.forces`,
used by RADAU5 and the energy bookkeeping). A part of the plain model
description of :mod:`exu_synchro.models.phases`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["GuideMotion", "GuideContacts"]

GuideMotion = Callable[..., tuple]
"""``motion(t, ops=None) -> (s, s', s'')``: position, speed and acceleration of a guide centre.

Without ``ops`` it evaluates numerically (``t`` a float or an array). With
``ops`` (a namespace of ``sin``, ``cos``, ``where(condition, a, b)``,
``minimum``, ``maximum``, as :class:`cam_fem.motion_laws.Operations`) it builds
the same formula from ``t`` in the medium of ``ops``: the Exudyn adapter
passes symbolic expressions and compiles the result.
"""


#: timed guide centres a guide contacts object keeps (:meth:`GuideContacts.centre`)
RECENT_CENTRES = 8


@dataclass(frozen=True)
class GuideContacts:
    """Coordinates running in a guide with clearance: linear spring-damper flanks, a moving centre.

    Coordinate ``x_i = q[coordinates[i]]`` lies between two flanks at
    ``s(t) -/+ c/2`` (``c`` the backlash, ``s`` the guide ``motion``). With the
    position relative to the guide ``r_i = x_i - s`` and its rate
    ``r_i' = x_i' - s'``, the generalized force on ``x_i`` is::

        Q_i = -(k_i (r_i - c/2) + d_i r_i')   if r_i >  c/2   (upper flank)
        Q_i = -(k_i (r_i + c/2) + d_i r_i')   if r_i < -c/2   (lower flank)
        Q_i = 0                               otherwise

    The damping acts only in contact and the force is not clipped at zero
    (when a node leaves a flank faster than ``k_i / d_i`` times its
    penetration, the damper pulls for that instant): this is exactly the law
    of Exudyn's limit-stop connector, so that the compiled realisation and
    :meth:`forces` integrate the same equation (measured equality:
    tests/exu_synchro/models/test_phases.py).

    With a ``driver`` the guide is not moved by time but by a coordinate of
    the model (a cam turned by a motor): ``x = q[driver]``, the centre is
    ``s = h(x)``, its speed ``s' = h'(x) x'``, and the flanks react on the
    driver with ``Q_x = -h'(x) sum_i Q_i`` (the contact potential depends on
    ``x_i - h(x)`` only). The contacts then exchange work with the model on
    both sides: their power is ``sum_i Q_i (x_i' - s')``, minus the rate of
    the flank springs' energy and the flank damping.

    With a nonlinear ``law`` (:class:`~exu_synchro.models.contact_laws.LineContactFlanks`, written once for
    numpy and for compiling), ``Q_i = -sign(r_i) F_i(p_i, p_i')`` with ``p_i = |r_i| - c/2``, ``p_i' = sign(r_i) r_i'``.

    Parameters
    ----------
    coordinates : tuple of int
        Indices of the contacting coordinates.
    stiffness, damping : tuple of float
        ``k_i`` [N/m] and ``d_i`` [N s/m] per contact (with a ``law``: its secant ones, for scaling only).
    backlash : float
        Clearance ``c`` [m] between the flanks (>= 0).
    motion : GuideMotion
        The guide centre over time; with a ``driver``, over the driver
        coordinate (``motion(x, ops) -> (h, h', h'')``, derivatives in ``x``).
    name : str
        Key of the contacts' power in the energy bookkeeping.
    driver : int, optional
        Index of the coordinate that moves the guide (``None``: time does).
    law : LineContactFlanks, optional
        A nonlinear flank law (``None``: the linear one above).
    """

    coordinates: tuple
    stiffness: tuple
    damping: tuple
    backlash: float
    motion: GuideMotion
    name: str = "guide"
    driver: int | None = None
    law: object | None = None

    def __post_init__(self):
        object.__setattr__(self, "_index", np.asarray(self.coordinates, dtype=int))
        object.__setattr__(self, "_k", np.asarray(self.stiffness, dtype=float))
        object.__setattr__(self, "_d", np.asarray(self.damping, dtype=float))
        if not (self._index.shape == self._k.shape == self._d.shape):
            raise ValueError("one stiffness and one damping per guide contact")
        # the timed centre at the last few instants asked for: RADAU5 evaluates its stage times again in every
        # Newton iteration (58 % of the 2->3 shift's right-hand sides repeat one of the last four instants)
        object.__setattr__(self, "_recent_centres", {})

    def centre(self, t, q, v):
        """Guide centre ``(s, s')`` at time ``t`` (a float, or one per state of a stack of ``q``, ``v``)."""
        if self.driver is None:
            if not isinstance(t, float):
                return self.motion(t)[:2]
            recent = self._recent_centres
            centre = recent.get(t)
            if centre is None:
                if len(recent) >= RECENT_CENTRES:
                    recent.clear()
                centre = recent[t] = self.motion(t)[:2]
            return centre
        x, x_dot = np.asarray(q)[..., self.driver], np.asarray(v)[..., self.driver]
        s, slope, _ = self.motion(x if x.ndim else float(x))
        return s, slope * x_dot

    def relative(self, t, q, v):
        """Positions and rates relative to the guide centre, ``(r, r')`` per contact.

        ``q``, ``v`` are state vectors or stacks of them (last axis: the
        coordinates; ``t`` then has one entry per state).
        """
        s, s_dot = self.centre(t, q, v)
        q, v = np.asarray(q), np.asarray(v)
        if q.ndim == 1:
            # one state (RADAU5's right-hand side, thousands of times a run): ``take`` is the cheap indexing
            return q.take(self._index) - s, v.take(self._index) - s_dot
        # one guide position per state of a stack
        s, s_dot = np.asarray(s)[..., None], np.asarray(s_dot)[..., None]
        return q[..., self._index] - s, v[..., self._index] - s_dot

    def _linear_contact(self, gap, rate):
        """Which contacts touch, and their forces, on the linear flanks.

        The penetration past a flank is the gap less its value clipped to the clearance ``[-c/2, c/2]``: ``r - c/2``
        or ``r + c/2`` to the bit, and exactly zero (``x - y = 0`` only if ``x = y``) where no flank is touched.
        """
        half = 0.5 * self.backlash
        penetration = gap - np.minimum(np.maximum(gap, -half), half)
        touching = penetration != 0.0
        return touching, -(self._k * penetration + self._d * rate) * touching

    def _force(self, t, q, v):
        """The forces ``Q_i`` (the part every evaluation needs)."""
        gap, rate = self.relative(t, q, v)
        return self._linear_contact(gap, rate)[1] if self.law is None else self.law_force(gap, rate)

    def _penetrations(self, gap, rate, ops=None):
        """``(sign(r_i), p_i, p_i')`` of the nonlinear law (numpy, or in the medium ``ops``)."""
        side, distance = (np.sign(gap), np.abs(gap)) if ops is None else (ops.sign(gap), ops.abs(gap))
        return side, distance - 0.5 * self.backlash, side * rate

    def law_force(self, gap, rate, ops=None, contact=None):
        """``Q_i`` of the nonlinear ``law`` from ``r_i``, ``r_i'``: numpy, or one ``contact``'s in a medium ``ops``."""
        side, depth, depth_rate = self._penetrations(gap, rate, ops)
        return -side * self.law.force(depth, depth_rate, ops, contact)

    def forces(self, t, q, v):
        """Forces ``Q_i`` on the contact coordinates and their derivatives ``dQ_i/dx_i``, ``dQ_i/dx_i'``."""
        if self.law is not None:
            side, depth, depth_rate = self._penetrations(*self.relative(t, q, v))
            force, by_depth, by_rate = self.law.force_and_derivatives(depth, depth_rate)
            # dp/dx = sign(r), dp'/dx' = sign(r): Q = -sign(r) F gives dQ/dx = -F_p, dQ/dx' = -F_p'
            return -side * force, -by_depth, -by_rate
        touching, force = self._linear_contact(*self.relative(t, q, v))
        return force, -self._k * touching, -self._d * touching

    def add_force(self, t, q, v, total: np.ndarray) -> np.ndarray:
        """Add the generalized contact forces (and a driver's reaction) to ``total`` (length n) and return it."""
        force = self._force(t, q, v)
        total[self._index] += force
        if self.driver is not None:
            total[self.driver] -= self.motion(float(q[self.driver]))[1] * float(np.sum(force))
        return total

    def add_jacobian(self, t, q, v, d_q: np.ndarray, d_v: np.ndarray):
        """Add ``dQ/dq`` and ``dQ/dq'`` to the (n, n) matrices (diagonal, and a driver's row and column).

        With ``Q_i`` a function of ``x_i - h(x)`` and ``x_i' - h'(x) x'``::

            dQ_i/dx  = -(k_i' h' + d_i' h'' x'),   dQ_i/dx' = -d_i' h'
            dQ_x/dx_i = -h' k_i',                 dQ_x/dx_i' = -h' d_i'
            dQ_x/dx  = -h'' sum Q_i - h' sum dQ_i/dx,   dQ_x/dx' = -h' sum dQ_i/dx'

        where ``k_i' = dQ_i/dx_i`` and ``d_i' = dQ_i/dx_i'``.
        """
        force, force_q, force_v = self.forces(t, q, v)
        index = self._index
        d_q[index, index] += force_q
        d_v[index, index] += force_v
        if self.driver is None:
            return
        driver, speed = self.driver, float(v[self.driver])
        _, slope, curvature = self.motion(float(q[driver]))
        by_driver = -(force_q * slope + force_v * curvature * speed)
        by_driver_speed = -force_v * slope
        d_q[index, driver] += by_driver
        d_v[index, driver] += by_driver_speed
        d_q[driver, index] -= slope * force_q
        d_v[driver, index] -= slope * force_v
        d_q[driver, driver] -= curvature * float(np.sum(force)) + slope * float(np.sum(by_driver))
        d_v[driver, driver] -= slope * float(np.sum(by_driver_speed))

    def power(self, t, q, v):
        """Power [W] of the flanks on the coordinates, a driver's included (one value per state of a stack)."""
        force = self._force(t, q, v)
        power = np.sum(force * np.asarray(v)[..., self._index], axis=-1)
        if self.driver is None:
            return power
        _, s_dot = self.centre(t, q, v)
        return power - np.sum(force, axis=-1) * s_dot
