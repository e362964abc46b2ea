"""Two-node Timoshenko beam element, assembly and boundary conditions.

Element DOFs ``(w1, theta1, w2, theta2)``: transverse displacement ``w`` and
cross-section rotation ``theta`` (positive like ``dw/dx``, so ``theta =
dw/dx`` in the Euler-Bernoulli limit) at the two nodes.

Stiffness (Pennestrì et al. 2004, eq. 9; reference in :mod:`cam_fem`)::

    K = E I / ((1 + phi) L^3) [[ 12,   6L,         -12,  6L        ],
                               [ 6L,   (4+phi)L^2, -6L,  (2-phi)L^2],
                               [-12,  -6L,          12, -6L        ],
                               [ 6L,   (2-phi)L^2, -6L,  (4+phi)L^2]]

with ``phi = 12 E I / (kappa G A L^2)``. MISPRINT fixed: the paper's
nomenclature gives ``phi = E I / (kappa G A l_el)`` (missing the 12 and a power
of L; that expression is not even dimensionless).

Consistent mass = translational part + rotary-inertia part (the paper's
Appendix A, eqs. 34-36), in the form of Przemieniecki (*Theory of Matrix Structural
Analysis*, McGraw-Hill 1968: the consistent mass of the shear-deformable beam with
rotary inertia), which is also exactly what the *interdependent interpolation*
shape functions of Friedman & Kosmatka (Comput. Struct. 47(3), 1993,
473-481) give when integrated: ``M = int(rho A Nw^T Nw + rho I Nt^T Nt) dx``.
The test suite re-derives both matrices by Gauss-integrating those shape
functions (which are themselves derived there from the homogeneous Timoshenko
equations) and compares entry by entry.

Translational part, ``rho A L / (210 (1 + phi)^2)`` times::

    m11 = m33 = 70 phi^2 + 147 phi + 78
    m21 = -m43 = L/4 (35 phi^2 + 77 phi + 44)
    m22 = m44 = L^2/4 (7 phi^2 + 14 phi + 8)
    m31 = 35 phi^2 + 63 phi + 27
    m32 = -m41 = L/4 (35 phi^2 + 63 phi + 26)
    m42 = -L^2/4 (7 phi^2 + 14 phi + 6)      <- MISPRINT fixed (paper: "+8")

Rotary part, ``rho I / (30 (1 + phi)^2 L)`` times::

    r11 = r33 = -r31 = 36
    r21 = r41 = -r32 = -r43 = (3 - 15 phi) L
    r22 = r44 = (10 phi^2 + 5 phi + 4) L^2
    r42 = (5 phi^2 - 5 phi - 1) L^2

MISPRINT fixed: the paper's rotary entries carry inconsistent powers of ``l_el``
(36 l_el, (15 phi - 3), (10 phi^2 + 5 phi + 4) l_el under one prefactor); the
dimensionally consistent Przemieniecki form above is used.

Global DOF ordering of an assembled mesh with nodes ``0..n-1``:
``[w_0, theta_0, w_1, theta_1, ...]`` (index ``2 i`` is ``w_i``, ``2 i + 1`` is
``theta_i``).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "shear_parameter",
    "element_stiffness",
    "element_mass",
    "element_matrices",
    "assemble",
    "dof_index",
    "clamped_dofs",
    "pinned_dofs",
    "free_dofs",
    "reduce",
    "expand",
    "shear_coefficient_circle",
    "circle_section",
]


def shear_parameter(E, G, inertia, kappa, area, length):
    """Shear-flexibility ratio ``phi = 12 E I / (kappa G A L^2)`` (corrected)."""
    return 12.0 * E * inertia / (kappa * G * area * length**2)


def element_stiffness(E, G, inertia, kappa, area, length):
    """4x4 Timoshenko element stiffness (paper eq. 9 with the correct phi)."""
    L = float(length)
    phi = shear_parameter(E, G, inertia, kappa, area, L)
    L2 = L * L
    k = np.array(
        [
            [12.0, 6.0 * L, -12.0, 6.0 * L],
            [6.0 * L, (4.0 + phi) * L2, -6.0 * L, (2.0 - phi) * L2],
            [-12.0, -6.0 * L, 12.0, -6.0 * L],
            [6.0 * L, (2.0 - phi) * L2, -6.0 * L, (4.0 + phi) * L2],
        ]
    )
    return E * inertia / ((1.0 + phi) * L**3) * k


def element_mass(E, G, rho, area, inertia, kappa, length):
    """4x4 consistent Timoshenko mass: translational + rotary inertia.

    Przemieniecki form (the paper's Appendix A with the misprints fixed, see
    the module docstring).
    """
    L = float(length)
    phi = shear_parameter(E, G, inertia, kappa, area, L)
    p2 = phi * phi
    L2 = L * L
    m11 = 70.0 * p2 + 147.0 * phi + 78.0
    m21 = L / 4.0 * (35.0 * p2 + 77.0 * phi + 44.0)
    m22 = L2 / 4.0 * (7.0 * p2 + 14.0 * phi + 8.0)
    m31 = 35.0 * p2 + 63.0 * phi + 27.0
    m32 = L / 4.0 * (35.0 * p2 + 63.0 * phi + 26.0)
    m42 = -L2 / 4.0 * (7.0 * p2 + 14.0 * phi + 6.0)
    m_trans = np.array(
        [
            [m11, m21, m31, -m32],
            [m21, m22, m32, m42],
            [m31, m32, m11, -m21],
            [-m32, m42, -m21, m22],
        ]
    ) * (rho * area * L / (210.0 * (1.0 + phi) ** 2))
    r12 = (3.0 - 15.0 * phi) * L
    r22 = (10.0 * p2 + 5.0 * phi + 4.0) * L2
    r24 = (5.0 * p2 - 5.0 * phi - 1.0) * L2
    m_rot = np.array(
        [
            [36.0, r12, -36.0, r12],
            [r12, r22, -r12, r24],
            [-36.0, -r12, 36.0, -r12],
            [r12, r24, -r12, r22],
        ]
    ) * (rho * inertia / (30.0 * (1.0 + phi) ** 2 * L))
    return m_trans + m_rot


def element_matrices(E, G, rho, area, inertia, kappa, length):
    """Mass and stiffness of one 2-node Timoshenko element.

    Parameters
    ----------
    E, G : float
        Young's and shear modulus [Pa].
    rho : float
        Density [kg/m^3].
    area, inertia : float
        Cross-section area [m^2] and second moment of area [m^4].
    kappa : float
        Shear correction factor (see :func:`shear_coefficient_circle`).
    length : float
        Element length [m].

    Returns
    -------
    M, K : ndarray, shape (4, 4)
        Consistent mass and stiffness for DOFs (w1, theta1, w2, theta2).
    """
    if length <= 0.0:
        raise ValueError(f"element length must be positive, got {length!r}")
    return (
        element_mass(E, G, rho, area, inertia, kappa, length),
        element_stiffness(E, G, inertia, kappa, area, length),
    )


def assemble(node_x, E, G, rho, area, inertia, kappa, sparse=False):
    """Assemble global M and K of a straight beam meshed by ``node_x``.

    Parameters
    ----------
    node_x : array_like, shape (n,)
        Strictly increasing node coordinates [m] (uniform or not).
    E, G, rho, area, inertia, kappa : float or array_like, shape (n-1,)
        Section/material data, scalars or one value per element.
    sparse : bool
        Return ``scipy.sparse.csr_matrix`` instead of dense arrays.

    Returns
    -------
    M, K : ndarray or csr_matrix, shape (2n, 2n)
        DOF ordering ``[w_0, theta_0, w_1, theta_1, ...]``.
    """
    x = np.asarray(node_x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError("node_x needs at least two nodes")
    lengths = np.diff(x)
    if np.any(lengths <= 0.0):
        raise ValueError("node_x must be strictly increasing")
    n_el = lengths.size
    props = [np.broadcast_to(np.asarray(p, dtype=float), (n_el,)) for p in (E, G, rho, area, inertia, kappa)]
    ndof = 2 * x.size
    rows, cols, mv, kv = [], [], [], []
    for e in range(n_el):
        Ee, Ge, re, Ae, Ie, ke = (p[e] for p in props)
        me, kk = element_matrices(Ee, Ge, re, Ae, Ie, ke, lengths[e])
        dofs = np.arange(2 * e, 2 * e + 4)
        rr, cc = np.meshgrid(dofs, dofs, indexing="ij")
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        mv.append(me.ravel())
        kv.append(kk.ravel())
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    mass, stiffness = np.concatenate(mv), np.concatenate(kv)
    if sparse:
        import scipy.sparse as sp  # here, not at the top: a dense model (every dynamic run) needs no scipy.sparse

        return tuple(sp.coo_matrix((v, (rows, cols)), shape=(ndof, ndof)).tocsr() for v in (mass, stiffness))
    M, K = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    # the entries of a node shared by two elements add up, in element order (as a COO -> CSR conversion sums them)
    np.add.at(M, (rows, cols), mass)
    np.add.at(K, (rows, cols), stiffness)
    return M, K


def dof_index(node: int, component: str) -> int:
    """Global DOF index of ``component`` ("w" or "theta") at ``node``."""
    if component == "w":
        return 2 * int(node)
    if component == "theta":
        return 2 * int(node) + 1
    raise ValueError(f"component must be 'w' or 'theta', got {component!r}")


def clamped_dofs(node: int) -> list:
    """DOFs fixed by a clamp at ``node``: w and theta."""
    return [dof_index(node, "w"), dof_index(node, "theta")]


def pinned_dofs(node: int) -> list:
    """DOFs fixed by a pin (simple support) at ``node``: w only."""
    return [dof_index(node, "w")]


def free_dofs(n_dof: int, fixed) -> np.ndarray:
    """Sorted indices of the DOFs not in ``fixed``."""
    mask = np.ones(int(n_dof), dtype=bool)
    mask[np.asarray(list(fixed), dtype=int)] = False
    return np.flatnonzero(mask)


def reduce(matrix_or_vector, free):
    """Restrict a global matrix (rows and columns) or vector to ``free`` DOFs."""
    a = matrix_or_vector
    if not isinstance(a, np.ndarray) and hasattr(a, "tocsr"):  # a scipy.sparse matrix
        return a.tocsr()[free][:, free]
    a = np.asarray(a)
    if a.ndim == 1:
        return a[free]
    return a[np.ix_(free, free)]


def expand(reduced_vector, free, n_dof, fixed_values=0.0):
    """Full DOF vector from the free part; fixed DOFs get ``fixed_values``."""
    full = np.full(int(n_dof), fixed_values, dtype=float)
    full[free] = reduced_vector
    return full


def shear_coefficient_circle(poisson: float) -> float:
    """Timoshenko shear coefficient of a solid circular section.

    ``kappa = 6 (1 + nu) / (7 + 6 nu)`` (Cowper, G. R., "The shear coefficient
    in Timoshenko's beam theory", J. Appl. Mech. 33(2), 1966, 335-340, Table 1,
    solid circle); 0.886 for nu = 0.3.
    """
    nu = float(poisson)
    if not -1.0 < nu < 0.5:
        raise ValueError(f"Poisson's ratio must lie in (-1, 0.5), got {nu!r}")
    return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)


def circle_section(radius: float):
    """Area and second moment of area of a solid circle: (pi r^2, pi r^4 / 4)."""
    r = float(radius)
    return np.pi * r * r, np.pi * r**4 / 4.0
