"""Forward-difference Jacobians of force laws that have no analytic derivative (one step rule for all)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["RELATIVE_STEP", "add_forward_difference_columns"]

#: step of a forward difference: this fraction of the value, at least this absolute size (SI)
RELATIVE_STEP = 1e-7


def add_forward_difference_columns(force, q, v, columns, rows, d_q, d_v) -> None:
    """Add ``dQ/dq`` and ``dQ/dv`` of ``force(q, v)`` in the given columns by forward differences.

    Parameters
    ----------
    force : callable
        ``force(q, v) -> array`` of the generalized forces in ``rows``.
    q, v : ndarray
        The state (full vectors, or the coordinates the law takes).
    columns : sequence of int
        The coordinates to differentiate by.
    rows : index
        Where the force entries go in ``d_q``, ``d_v`` (a slice or index array).
    d_q, d_v : ndarray
        Matrices the derivatives are added to.

    Notes
    -----
    The step is ``RELATIVE_STEP * max(1, |x|)``: a relative step for large
    values (angles, speeds), an absolute one of 1e-7 (m, rad, m/s) near zero.
    It points away from zero (the sign of ``x``, ``copysign`` so that ``-0.0``
    steps down): a mirrored state (speeds and angles negated) then gets the
    mirrored Jacobian, so it follows the mirrored Newton iterates and mirror
    symmetry holds to round-off, not merely to the Newton tolerance.
    """
    base = force(q, v)
    for state, target in ((q, d_q), (v, d_v)):
        for column in columns:
            shifted = np.array(state, dtype=float)
            step = math.copysign(RELATIVE_STEP * max(1.0, abs(shifted[column])), shifted[column])
            shifted[column] += step
            changed = force(shifted, v) if state is q else force(q, shifted)
            target[rows, column] += (changed - base) / step
