"""Reye wear of the pin and the groove.

Pennestrì et al. (2004), eqs. 31-33 (reference in :mod:`cam_fem`).

Reye's hypothesis: the worn volume is proportional to the friction work, so
the wear *rate* at a contact node is (paper eq. 31)::

    dW_i/dt = c_w * f * p_i * v_sliding,i

with ``c_w`` a wear constant (only the normalised wear is reported, so
``c_w = 1`` by default), ``f`` the friction coefficient, ``p_i`` the node load
and ``v_sliding,i`` the sliding speed at the node.

Sliding speed (paper eqs. 32-33): the pin does not roll; a groove point at
radius ``r`` moves tangentially with ``omega r`` while the pin moves axially
with ``omega h'(theta)``, so::

    v_sliding = omega r / cos(beta) = omega sqrt(r^2 + h'^2),
    tan(beta) = h'(theta) / r

(``beta`` is the local pressure/helix angle of the groove). The paper prints
``tan(beta) = dh/dtheta``, which is dimensionally inconsistent (``dh/dtheta``
is a length); it is read as the slope per arc length, ``dh/(r dtheta)``. Each
node has its own radius ``r_i = R_cam - x_i``, so ``v_sliding`` varies along
the pin as the paper states.

Cumulative wear: trapezoidal integration over the time history. Pin wear is
per node; groove wear is per cam-angle bin (the groove material under the pin
at angle ``theta(t)`` receives the friction work of the whole contact at that
time, ``sum_i p_i v_i dt``). Each trapezoid interval ``[t_k, t_k+1]`` deposits
its work uniformly over the angle interval ``[theta_k, theta_k+1]`` it sweeps,
split between the bins by overlap (no aliasing between sample and bin
spacing); a standing cam (``theta_k = theta_k+1``) deposits into its bin.
Groove and pin totals are the same friction work. Normalisation as the paper's
``wear% = wear / wear_max``.

Which load to pass: the paper's ``p`` is the node load [N] (friction work per
node). For a wear *depth* profile along the pin use the line load, node load
divided by the node's tributary length (:meth:`cam_fem.pin.PinModel.line_loads`),
since the lumped end nodes carry only half a length.

Uniformity index (:func:`uniformity_index`, the project's one definition):
``U = mean(W) / max(W)`` over all nodes (or bins) of the contact region,
zeros included; ``U = 1`` for perfectly uniform wear, ``1/n`` for wear at one
of ``n`` places. The coefficient of variation over the same entries is also
reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "pressure_angle",
    "sliding_speed",
    "reye_wear_rate",
    "trapezoid_weights",
    "WearResult",
    "accumulate_wear",
    "normalised",
    "uniformity_index",
]


def pressure_angle(profile, theta, radius):
    """``beta = arctan(h'(theta) / r)`` [rad] (paper eq. 33, per arc length)."""
    return np.arctan2(profile.velocity(theta), radius)


def sliding_speed(profile, theta, omega, radius):
    """Sliding speed ``omega r / cos(beta) = |omega| sqrt(r^2 + h'^2)`` [m/s].

    Parameters
    ----------
    profile : MotionLaw or DwellRiseDwell
    theta : array_like, shape (nt,)
        Cam angles [rad].
    omega : float or array_like, shape (nt,)
        Cam speed [rad/s].
    radius : array_like, shape (nn,)
        Node radii [m].

    Returns
    -------
    ndarray, shape (nt, nn)
    """
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    omega = np.broadcast_to(np.asarray(omega, dtype=float), theta.shape)
    r = np.atleast_1d(np.asarray(radius, dtype=float))
    dh = profile.velocity(theta)
    return np.abs(omega)[:, None] * np.sqrt(r[None, :] ** 2 + dh[:, None] ** 2)


def reye_wear_rate(load, speed, friction: float, coefficient: float = 1.0):
    """Reye wear rate ``c_w f p v`` (paper eq. 31), elementwise."""
    return coefficient * friction * np.asarray(load, dtype=float) * np.asarray(speed, dtype=float)


def trapezoid_weights(t) -> np.ndarray:
    """Weights ``w_k`` with ``sum_k w_k g(t_k)`` = trapezoidal integral of g."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("need at least two time samples")
    dt = np.diff(t)
    if np.any(dt < 0.0):
        raise ValueError("times must be non-decreasing")
    w = np.zeros_like(t)
    w[:-1] += 0.5 * dt
    w[1:] += 0.5 * dt
    return w


def normalised(values) -> np.ndarray:
    """``values / max(values)`` (the paper's wear%); zeros stay zeros."""
    values = np.asarray(values, dtype=float)
    peak = values.max() if values.size else 0.0
    return values / peak if peak > 0.0 else np.zeros_like(values)


def uniformity_index(values):
    """Wear uniformity ``U = mean / max`` and coefficient of variation, zeros included.

    Both are taken over *all* entries, zeros included: ``U = 1`` for perfectly
    uniform wear, ``U = 1/n`` when a single one of ``n`` entries wears. No
    wear at all counts as uniform, ``(1.0, 0.0)``.

    Zeros count because the set of nodes (or bins) is fixed by the geometry,
    so ``U`` does not jump when the wear of a far node underflows to zero.
    Measured on the shipped 2->3 modified-trapezoid shift (exu_synchro): the
    index over the non-zero entries only was 0.312 with one integrator and
    0.220 with the other, this one 0.2203 with both. Pass the contact region only: a node that can never touch a
    flank (a free shank) would count as an unworn one.

    Parameters
    ----------
    values : array_like
        Wear of every node (or bin) of the contact region (non-negative).

    Returns
    -------
    U : float
        ``mean / max``, in ``[1/n, 1]``.
    cov : float
        Coefficient of variation ``std / mean`` of the same entries (0 when
        nothing wears).

    Raises
    ------
    ValueError
        For an empty array or a negative entry.
    """
    wear = np.asarray(values, dtype=float).ravel()
    if wear.size == 0:
        raise ValueError("no wear values given")
    if np.any(wear < 0.0):
        raise ValueError("wear values must be non-negative")
    peak = wear.max()
    if peak == 0.0:
        return 1.0, 0.0
    mean = wear.mean()
    return float(mean / peak), float(wear.std() / mean)


@dataclass
class WearResult:
    """Cumulative Reye wear of the pin nodes and the groove.

    Attributes
    ----------
    pin : ndarray, shape (nn,)
        Cumulative wear per pin node (units of ``c_w`` * N m).
    pin_history : ndarray, shape (nt, nn)
        Cumulative pin wear up to each sample (the paper's Fig. 14 curves).
    groove_theta : ndarray, shape (nb,)
        Bin centres of the groove angle [rad].
    groove : ndarray, shape (nb,)
        Groove wear per angle bin.
    groove_map : ndarray, shape (nb, nn)
        Groove wear per bin and per radius (pin node).
    """

    pin: np.ndarray
    pin_history: np.ndarray
    groove_theta: np.ndarray
    groove: np.ndarray
    groove_map: np.ndarray

    @property
    def pin_normalised(self) -> np.ndarray:
        """Pin wear / max (the paper's wear%)."""
        return normalised(self.pin)

    @property
    def groove_normalised(self) -> np.ndarray:
        """Groove wear / max."""
        return normalised(self.groove)

    @property
    def pin_uniformity(self) -> float:
        """:func:`uniformity_index` of the ``pin`` wear over all nodes, zeros included.

        Nodes off the groove (a free shank) count as unworn; for the engaged
        part only use ``uniformity_index(pin[model.engaged_nodes])``.
        """
        return uniformity_index(self.pin)[0]

    @property
    def groove_uniformity(self) -> float:
        """:func:`uniformity_index` of the ``groove`` wear over all bins, zeros included."""
        return uniformity_index(self.groove)[0]


def accumulate_wear(
    t, theta, node_loads, speeds, friction: float, coefficient: float = 1.0, groove_bins=None
) -> WearResult:
    """Cumulative Reye wear over a history.

    Parameters
    ----------
    t : array_like, shape (nt,)
        Times [s].
    theta : array_like, shape (nt,)
        Cam angle at each time [rad] (locates the groove point in contact).
    node_loads : array_like, shape (nt, nn)
        Node load magnitudes [N] (e.g. drive + return flank loads).
    speeds : array_like, shape (nt, nn) or (nt,)
        Sliding speed per node [m/s] (:func:`sliding_speed`).
    friction : float
        Friction coefficient ``f``.
    coefficient : float
        Wear constant ``c_w``.
    groove_bins : int or array_like, optional
        Number of equal angle bins over the theta range (default 50) or bin
        edges [rad].

    Returns
    -------
    WearResult
    """
    t = np.asarray(t, dtype=float)
    theta = np.asarray(theta, dtype=float)
    p = np.atleast_2d(np.asarray(node_loads, dtype=float))
    v = np.asarray(speeds, dtype=float)
    if v.ndim == 1:
        v = np.broadcast_to(v[:, None], p.shape)
    if p.shape[0] != t.size or v.shape != p.shape or theta.shape != t.shape:
        raise ValueError("t, theta, node_loads and speeds must agree in shape")
    if np.any(p < 0.0):
        raise ValueError("node loads must be non-negative magnitudes")
    rate = reye_wear_rate(p, v, friction, coefficient)  # (nt, nn)
    trapezoid_weights(t)  # validates t
    # cumulative trapezoid: W(t_k) = sum_{j<k} (r_j + r_{j+1}) dt_j / 2
    incr = 0.5 * (rate[1:] + rate[:-1]) * np.diff(t)[:, None]
    history = np.vstack([np.zeros((1, p.shape[1])), np.cumsum(incr, axis=0)])
    pin = history[-1].copy()
    if groove_bins is None:
        groove_bins = 50
    if np.isscalar(groove_bins):
        lo, hi = theta.min(), theta.max()
        if hi == lo:
            hi = lo + 1e-12
        edges = np.linspace(lo, hi, int(groove_bins) + 1)
    else:
        edges = np.asarray(groove_bins, dtype=float)
    bins, nodes = edges.size - 1, p.shape[1]
    lo = np.minimum(theta[:-1], theta[1:])
    hi = np.maximum(theta[:-1], theta[1:])
    width = hi - lo
    # a step that stays inside one bin (most steps: a bin spans many) puts all its wear there, as does a step
    # at rest; a step across bin edges shares it by the overlaps of its sweep
    first_bin = np.searchsorted(edges, lo, side="right") - 1
    last_bin = np.searchsorted(edges, hi, side="right") - 1
    inside = (first_bin == last_bin) & (first_bin >= 0) & (first_bin < bins)
    whole = (width == 0.0) | inside
    # a step at rest beyond the edges goes to the outermost bin
    bin_index = np.clip(first_bin[whole], 0, bins - 1)
    flat_index = (bin_index[:, None] * nodes + np.arange(nodes)).ravel()
    # (bincount gives integers when no step stays inside a bin)
    groove_map = np.bincount(flat_index, weights=incr[whole].ravel(), minlength=bins * nodes).astype(float)
    groove_map = groove_map.reshape(bins, nodes)
    across = ~whole
    if np.any(across):
        overlap = np.minimum(hi[across, None], edges[None, 1:]) - np.maximum(lo[across, None], edges[None, :-1])
        fraction = np.clip(overlap, 0.0, None) / width[across, None]  # (steps across edges, nb)
        groove_map += fraction.T @ incr[across]
    return WearResult(
        pin=pin,
        pin_history=history,
        groove_theta=0.5 * (edges[:-1] + edges[1:]),
        groove=groove_map.sum(axis=1),
        groove_map=groove_map,
    )
