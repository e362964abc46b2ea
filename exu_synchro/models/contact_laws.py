"""A nonlinear flank law for :class:`~exu_synchro.models.guide_contacts.GuideContacts`: Hertz line contact.

Per engaged pin node ``i`` with penetration ``d_i`` into the flank it touches
and its rate ``d_i'``, the flank pushes with

    F_i = max(f_i (P(d_i) + eta k_t(d_i) d_i'), 0)   for d_i > 0,   0 otherwise,

``P`` the Lundberg line-contact load of the whole engaged length, ``k_t =
dP/dd`` its tangent, ``f_i`` the node's tributary fraction and ``eta`` the
foundation's damping time: the Kelvin-Voigt law of :class:`cam_fem.pin.PinModel`
with its tension cutoff (the damper does not pull a node leaving the flank).
``P(d)`` is :meth:`cam_fem.flank_laws.HertzLineFlankLaw.closed_form`, a fixed
sequence of operations, so that the same formula is evaluated by numpy (RADAU5,
the energy bookkeeping) and compiled by the Exudyn adapter (one spring-damper
connector per node, no Python call in a step). It is within 1e-11 of
cam_fem's converged inverse up to 1e5 N on the default pin (measured in the
cam_fem tests).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LineContactFlanks"]


@dataclass(frozen=True)
class LineContactFlanks:
    """The Kelvin-Voigt Hertz line law of the engaged pin nodes (module docstring).

    Parameters
    ----------
    law : cam_fem.flank_laws.HertzLineFlankLaw
        The whole contact's law (``closed_form``).
    fractions : tuple of float
        Tributary fraction ``f_i`` of each contact, in the order of the guide contacts.
    damping_time : float
        ``eta`` [s].
    """

    law: object
    fractions: tuple
    damping_time: float

    def force(self, depth, rate, ops=None, contact=None):
        """Flank force magnitudes ``F_i >= 0`` [N] at penetrations ``depth`` and their rates.

        ``ops=None``: numpy, ``depth`` and ``rate`` with the contacts on the last axis. With ``ops`` (a
        compiled medium) the force of the single ``contact``.
        """
        medium = np if ops is None else ops
        fractions = np.asarray(self.fractions) if ops is None else self.fractions[contact]
        load, tangent = self.law.closed_form(depth, medium)
        pushed = fractions * (load + self.damping_time * tangent * rate)
        return medium.where(depth > 0.0, medium.maximum(pushed, 0.0), 0.0)

    def force_and_derivatives(self, depth, rate):
        """``F_i``, ``dF_i/dd_i`` and ``dF_i/dd_i'`` (numpy; zero where a node is off its flank or cut off).

        ``dk_t/dd`` is the closed form's curvature (:meth:`cam_fem.flank_laws.HertzLineFlankLaw.closed_form`).
        """
        depth, rate = np.asarray(depth, dtype=float), np.asarray(rate, dtype=float)
        fractions, eta = np.asarray(self.fractions), self.damping_time
        load, tangent, curvature = self.law.closed_form(depth, np, curvature=True)
        pushed = fractions * (load + eta * tangent * rate)
        acting = (depth > 0.0) & (pushed > 0.0)
        force = np.where(acting, pushed, 0.0)
        by_depth = np.where(acting, fractions * (tangent + eta * curvature * rate), 0.0)
        by_rate = np.where(acting, fractions * eta * tangent, 0.0)
        return force, by_depth, by_rate
