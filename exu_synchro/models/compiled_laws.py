"""Phase forces written once as laws on coordinate differences and time, for Python and for compiling.

:class:`~exu_synchro.models.phases.CompiledForce` covers time-free laws on up
to three coordinates. The seed-000 synchronizer needs more: its cone acts
between the sleeve and the ring through two differences (``x_s - x_r`` for the
film gap and its rate, ``phi_s' - phi_r'`` for the slip), and its film
viscosity (the oil warms up) and its shift-force table depend on time. A
:class:`PairLaw` is such a law: up to three coordinate pairs ``(i, j)`` (``j``
``None``: the ground), the differences ``d_k = q_i - q_j`` and their rates, the
time, and forces ``f_k`` acting ``+f_k`` on ``q_i`` and ``-f_k`` on ``q_j``
(action and reaction, so the law's power is ``sum f_k d_k'``). The law is a
function ``law(t, d, d_dot, ops)`` of an operator namespace: :data:`SCALAR_OPS`
(floats, the per-step path of RADAU5), :data:`ARRAY_OPS` (stacked samples, the
energy bookkeeping and the result series) or the Exudyn adapter's symbolic
expressions: it records a phase's :class:`PhaseLaws` as one expression of the
body's coordinates and makes it the body's force function in that phase, so the
phase calls no Python force on the Exudyn path (bodies of up to six
coordinates, as Exudyn's symbolic vectors abort beyond; a longer body runs the
same laws as a Python force callback).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..physics.operations import ARRAY_OPS, SCALAR_OPS

__all__ = ["SCALAR_OPS", "ARRAY_OPS", "PairLaw", "PhaseLaws"]


@dataclass(frozen=True)
class PairLaw:
    """A force law on up to three coordinate differences and the time (see the module docstring).

    Parameters
    ----------
    pairs : tuple of (int, int or None)
        ``(i, j)`` per difference ``d_k = q_i - q_j`` (``j = None``: ``d_k = q_i``).
    law : callable
        ``law(t, d, d_dot, ops) -> forces``, one force per pair; ``t`` a float
        or an array of sample times (``d``, ``d_dot`` then hold arrays).
    name : str
        Key of its power in the energy bookkeeping.
    """

    pairs: tuple
    law: Callable
    name: str

    def __post_init__(self):
        if not 1 <= len(self.pairs) <= 3:
            raise ValueError("a pair law acts on one to three coordinate differences")

    def differences(self, q, v) -> tuple:
        """``(d, d_dot)``: the differences and their rates from state vectors (or (n, N) stacks, columns = samples)."""
        d = [q[i] if j is None else q[i] - q[j] for i, j in self.pairs]
        return d, [v[i] if j is None else v[i] - v[j] for i, j in self.pairs]

    def forces(self, t, q, v) -> tuple:
        """``(f, d_dot)``: the forces ``f_k`` on the pairs and the rates, at one state or stacked samples."""
        d, d_dot = self.differences(q, v)
        # an entry of a state vector is a float (numpy's float64 too), a row of a stack an array
        ops = SCALAR_OPS if isinstance(d[0], float) else ARRAY_OPS
        return self.law(t, d, d_dot, ops), d_dot

    def add_force(self, t, q, v, total: np.ndarray) -> np.ndarray:
        """Add the generalized forces to ``total`` (length n) and return it."""
        forces, _ = self.forces(t, q, v)
        for (i, j), force in zip(self.pairs, forces):
            total[i] += force
            if j is not None:
                total[j] -= force
        return total

    def power(self, t, q, v):
        """Power [W] of the law: ``sum f_k d_k'`` (a float, or one value per stacked sample)."""
        forces, d_dot = self.forces(t, q, v)
        return sum(force * rate for force, rate in zip(forces, d_dot))


class PhaseLaws:
    """The applied force of a phase as a sum of :class:`PairLaw` s; called as ``force(t, q, v)``.

    Parameters
    ----------
    size : int
        Number of coordinates of the model.
    pair_laws : sequence of PairLaw
        The laws acting in the phase (the Exudyn adapter compiles their sum into the body's force function).
    """

    def __init__(self, size: int, pair_laws):
        self.size = size
        self.pair_laws = tuple(pair_laws)

    def __call__(self, t: float, q, v) -> np.ndarray:
        total = np.zeros(self.size)
        for law in self.pair_laws:
            law.add_force(t, q, v, total)
        return total

    def powers(self, t, q, v, names) -> dict:
        """Power [W] of the laws by name, every one of ``names`` present (zero where no law of it acts).

        ``t`` a float and ``q``, ``v`` state vectors, or ``t`` of shape (N,) and (n, N) stacks.
        """
        zero = 0.0 if np.ndim(t) == 0 else np.zeros(np.shape(t))
        powers = dict.fromkeys(names, zero)
        for law in self.pair_laws:
            powers[law.name] = powers[law.name] + law.power(t, q, v)
        return powers
