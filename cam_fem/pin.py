"""The shift pin as a Timoshenko beam on the groove flanks.

Pennestrì et al. (2004), eqs. 1, 2, 9-10 and 17-19 (reference in
:mod:`cam_fem`): mesh, mass/stiffness/damping matrices, flank forces and
statics. The flank laws are in :mod:`cam_fem.flank_laws`, the stand-alone
dynamics of the pin with a follower in :mod:`cam_fem.follower`.

Mesh and DOFs
-------------
Pin coordinate ``x`` along the pin axis, measured from the groove entrance
(the first engaged section, "section A" of the paper's Fig. 5) towards the
pin tip; node ``i`` at ``x_i``; ``x in [0, l]`` is engaged in the groove. An
optional free shank ``x in [-free_length, 0)`` (between fork and groove, no
foundation) can be meshed too; node 0 is then the fork attachment.

Global DOF vector, per node ``(w, theta)``::

    u = [w_0, theta_0, w_1, theta_1, ..., w_{n-1}, theta_{n-1}]

``w`` is the transverse pin deflection, along the cam axis (the follower's
direction of motion); ``theta`` the section rotation (``~dw/dx``).

Foundation (paper eq. 2 and the text below it)
----------------------------------------------
Nodal springs ``k_i = k_elf * l_i`` with the tributary length ``l_i = l_el``
inside and ``l_el / 2`` at the two end nodes of the engaged part
(non-uniform meshes: half of each adjacent element). Per node, the flank law
is the linear secant law or a nonlinear Hertz law
(:mod:`cam_fem.flank_laws`).

Unilateral contact with backlash
--------------------------------
The groove centre moves with ``s`` (``s = h(theta)``, paper eq. 19); the
flanks lie at ``s -+ c/2`` (``c`` = backlash = groove width minus pin
diameter). Node penetrations::

    d_drive,i  = (s - c/2) - w_i      (drive flank, below: pushes +w)
    d_return,i = w_i - (s + c/2)      (return flank, above: pushes -w)

A flank force acts only where its penetration is positive. With ``c = 0`` and
the linear law both flanks together are the bilateral Winkler foundation of
the paper's eq. (1).

Damping (documented model)
--------------------------
* beam: Rayleigh ``C = alpha M + beta K``; defaults ``alpha = 0`` and
  ``beta = 1e-7 s`` (assumed: ``zeta = beta omega / 2`` is ~1.3 % at the first
  pin mode of the default pin, ~41 kHz, and grows for the higher FE modes,
  which the model does not resolve physically anyway);
* foundation: Kelvin-Voigt per node, ``f = F(d) + eta k_t(d) d_dot``, with
  ``k_t = dF/dd`` (so the damping of the Hertz law vanishes at first touch,
  no force jump) and ``d_dot`` the penetration rate; the total flank force is
  clipped at zero (no adhesion; ``tension_cutoff=False`` keeps the damper
  force wherever the penetration is positive, the law of a spring-damper limit
  stop such as Exudyn's). ``eta`` [s] defaults to ``2 zeta / omega_f``
  with ``zeta = 0.1`` and ``omega_f = sqrt(sum(k_i) / m_pin)`` (10 % damping
  of the rigid pin bouncing on the secant foundation).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import timoshenko
from .flank_laws import FlankLaw, HertzLineFlankLaw, HertzPointFlankLaw, LinearFlankLaw

__all__ = [
    "PinSection",
    "tributary_lengths",
    "StaticResult",
    "PinModel",
]


@dataclass(frozen=True)
class PinSection:
    """Solid circular steel-like pin section and material.

    Attributes
    ----------
    radius : float
        Pin radius [m].
    young_modulus, poisson, density : float
        E [Pa], nu, rho [kg/m^3]; ``G = E / (2 (1 + nu))``.
    """

    radius: float
    young_modulus: float = 210e9
    poisson: float = 0.3
    density: float = 7850.0

    @property
    def area(self) -> float:
        """Cross-section area ``A`` [m^2]."""
        return timoshenko.circle_section(self.radius)[0]

    @property
    def inertia(self) -> float:
        """Second moment of area ``I`` [m^4]."""
        return timoshenko.circle_section(self.radius)[1]

    @property
    def shear_modulus(self) -> float:
        """Shear modulus ``G = E / (2 (1 + nu))`` [Pa]."""
        return self.young_modulus / (2.0 * (1.0 + self.poisson))

    @property
    def kappa(self) -> float:
        """Cowper's shear coefficient of the circle."""
        return timoshenko.shear_coefficient_circle(self.poisson)


def tributary_lengths(node_x, engaged) -> np.ndarray:
    """Half the adjacent engaged element lengths per node (``l_el/2`` at ends).

    Parameters
    ----------
    node_x : array_like
        Node coordinates.
    engaged : array_like of bool
        Element mask, one per element: True where the element lies in the
        groove (foundation present).

    Returns
    -------
    ndarray
        Tributary length ``l_i`` [m] per node (0 off the groove).
    """
    x = np.asarray(node_x, dtype=float)
    lengths = np.diff(x) * np.asarray(engaged, dtype=float)
    trib = np.zeros(x.size)
    trib[:-1] += 0.5 * lengths
    trib[1:] += 0.5 * lengths
    return trib


@dataclass
class StaticResult:
    """Static solution of the pin.

    Attributes
    ----------
    u : ndarray
        DOF vector ``[w_0, theta_0, ...]`` [m, rad].
    drive_loads, return_loads : ndarray
        Node forces of the two flanks on the pin [N] (non-negative magnitudes;
        drive pushes +w, return pushes -w).
    iterations : int
        Newton iterations used.
    residual : float
        Final residual norm [N].
    """

    u: np.ndarray
    drive_loads: np.ndarray
    return_loads: np.ndarray
    iterations: int
    residual: float

    @property
    def w(self) -> np.ndarray:
        """Node deflections ``w_i`` [m]."""
        return self.u[0::2]

    @property
    def theta(self) -> np.ndarray:
        """Section rotations ``theta_i`` [rad]."""
        return self.u[1::2]

    @property
    def node_loads(self) -> np.ndarray:
        """Net flank force per node in +w direction [N]."""
        return self.drive_loads - self.return_loads


class PinModel:
    """Timoshenko pin on the two groove flanks.

    Parameters
    ----------
    section : PinSection
        Pin cross-section and material.
    engaged_length : float
        Engaged length ``l`` [m].
    n_elements : int
        Elements over the engaged length (uniform), or pass ``node_x``.
    foundation_modulus : float
        Secant ``k_elf`` [N/m^2] (paper eq. 2), sets the linear law and the
        default damping.
    backlash : float
        Groove width minus pin diameter, ``c`` [m] (>= 0).
    law : {"linear", "hertz_point", "hertz_line"} or FlankLaw
        Flank law. "hertz_point" needs ``hertz_constant``; "hertz_line" needs
        ``line_radius`` and ``e_star``.
    free_length, n_free_elements : float, int
        Optional free shank before the groove entrance (no foundation).
    node_x : array_like, optional
        Explicit node coordinates (overrides the uniform mesh); the engaged
        part is ``0 <= x <= l``.
    rayleigh_alpha, rayleigh_beta : float
        Beam damping ``C = alpha M + beta K`` [1/s], [s].
    foundation_damping_time : float, optional
        ``eta`` [s] of the flank damping (default: 10 % of the pin bounce).
    hertz_constant, line_radius, e_star : float, optional
        Data of the nonlinear laws.
    tension_cutoff : bool
        Clip each flank force at zero (default); ``False``: the spring-damper
        acts wherever the penetration is positive, so a node leaving a flank
        fast is held back for that instant.

    Raises
    ------
    ValueError
        For a non-positive engaged length or foundation modulus, a negative
        backlash, an unknown law or a law without its data.
    """

    def __init__(
        self,
        section: PinSection,
        engaged_length: float,
        n_elements: int = 16,
        foundation_modulus: float = 5e10,
        backlash: float = 0.0,
        law="linear",
        free_length: float = 0.0,
        n_free_elements: int = 0,
        node_x=None,
        rayleigh_alpha: float = 0.0,
        rayleigh_beta: float = 1e-7,
        foundation_damping_time: float | None = None,
        hertz_constant: float | None = None,
        line_radius: float | None = None,
        e_star: float | None = None,
        tension_cutoff: bool = True,
    ):
        if engaged_length <= 0.0:
            raise ValueError("engaged_length must be positive")
        if backlash < 0.0:
            raise ValueError("backlash must be non-negative")
        if foundation_modulus <= 0.0:
            raise ValueError("foundation_modulus must be positive")
        self.section = section
        self.engaged_length = float(engaged_length)
        self.backlash = float(backlash)
        self.foundation_modulus = float(foundation_modulus)
        if node_x is None:
            engaged_x = np.linspace(0.0, engaged_length, int(n_elements) + 1)
            if free_length > 0.0:
                nf = max(int(n_free_elements), 1)
                free_x = np.linspace(-free_length, 0.0, nf + 1)[:-1]
                node_x = np.concatenate([free_x, engaged_x])
            else:
                node_x = engaged_x
        self.node_x = np.asarray(node_x, dtype=float)
        tol = 1e-12 * engaged_length
        mid = 0.5 * (self.node_x[:-1] + self.node_x[1:])
        self.engaged_elements = (mid > -tol) & (mid < engaged_length + tol)
        self.n_nodes = self.node_x.size
        self.n_dof = 2 * self.n_nodes
        self.w_dofs = np.arange(0, self.n_dof, 2)
        self.theta_dofs = np.arange(1, self.n_dof, 2)
        s = section
        self.M, self.K = timoshenko.assemble(
            self.node_x, s.young_modulus, s.shear_modulus, s.density, s.area, s.inertia, s.kappa
        )
        self.rayleigh_alpha = float(rayleigh_alpha)
        self.rayleigh_beta = float(rayleigh_beta)
        self.C = self.rayleigh_alpha * self.M + self.rayleigh_beta * self.K
        self.tributary = tributary_lengths(self.node_x, self.engaged_elements)
        self.fractions = self.tributary / self.engaged_length
        #: secant nodal spring stiffness k_elf * l_i [N/m] (paper eq. 18 diagonal)
        self.foundation_stiffness = self.foundation_modulus * self.tributary
        self.mass = s.density * s.area * (self.node_x[-1] - self.node_x[0])
        if foundation_damping_time is None:
            omega = np.sqrt(self.foundation_stiffness.sum() / self.mass)
            foundation_damping_time = 2.0 * 0.1 / omega
        self.foundation_damping_time = float(foundation_damping_time)
        self.tension_cutoff = bool(tension_cutoff)
        self.law = self._make_law(law, hertz_constant, line_radius, e_star)

    def _make_law(self, law, hertz_constant, line_radius, e_star) -> FlankLaw:
        """The :class:`~cam_fem.flank_laws.FlankLaw` named by ``law`` (or ``law`` itself)."""
        if isinstance(law, FlankLaw):
            return law
        if law == "linear":
            return LinearFlankLaw(self.foundation_stiffness)
        if law == "hertz_point":
            if hertz_constant is None:
                raise ValueError("law 'hertz_point' needs hertz_constant")
            return HertzPointFlankLaw(hertz_constant, self.fractions)
        if law == "hertz_line":
            if line_radius is None or e_star is None:
                raise ValueError("law 'hertz_line' needs line_radius and e_star")
            return HertzLineFlankLaw(self.engaged_length, line_radius, e_star, self.fractions)
        raise ValueError(f"unknown flank law {law!r}; use 'linear', 'hertz_point', 'hertz_line' or a FlankLaw instance")

    # -- matrices for the multibody side ---------------------------------
    @property
    def foundation_stiffness_matrix(self) -> np.ndarray:
        """``K_spring`` of the paper's eq. (18): ``k_i`` on the ``w`` DOFs (n_dof x n_dof)."""
        k = np.zeros(self.n_dof)
        k[self.w_dofs] = self.foundation_stiffness
        return np.diag(k)

    @property
    def foundation_damping(self) -> np.ndarray:
        """Secant nodal flank damping ``eta k_i`` [N s/m] per node."""
        return self.foundation_damping_time * self.foundation_stiffness

    @property
    def engaged_nodes(self) -> np.ndarray:
        """Indices of the nodes with a foundation spring."""
        return np.flatnonzero(self.tributary > 0.0)

    def line_loads(self, node_loads) -> np.ndarray:
        """Node loads divided by the tributary lengths [N/m] (0 off the groove).

        The line load (pressure times contact width) the lumped springs
        represent; use it for wear depth along the pin (the end nodes carry
        half a length, so their node loads are about half the neighbours').
        Works on arrays whose last axis runs over the nodes.
        """
        loads = np.asarray(node_loads, dtype=float)
        trib = self.tributary
        safe = np.where(trib > 0.0, trib, 1.0)
        return np.where(trib > 0.0, loads / safe, 0.0)

    def node_positions(self) -> np.ndarray:
        """Node coordinates ``x_i`` along the pin from the groove entrance [m]."""
        return self.node_x.copy()

    def node_radii(self, cam_radius: float) -> np.ndarray:
        """Cam radius at each node, ``R_cam - x_i`` [m] (for sliding speeds)."""
        return cam_radius - self.node_x

    def dof_index(self, node: int, component: str) -> int:
        """Global index of ``component`` ('w' or 'theta') of ``node``."""
        return timoshenko.dof_index(node, component)

    # -- loads -------------------------------------------------------------
    def point_load_vector(self, load: float, node: int = 0, moment: float = 0.0) -> np.ndarray:
        """Force vector of a point force (+w) and moment at ``node``."""
        f = np.zeros(self.n_dof)
        f[2 * node] = load
        f[2 * node + 1] = moment
        return f

    def distributed_load_vector(self, q: Callable, n_gauss: int = 6) -> np.ndarray:
        """Consistent nodal loads of a distributed load ``q(x)`` [N/m] (+w).

        Integrated with the element's interdependent-interpolation shape
        functions (the ones that reproduce the element matrices) by Gauss
        quadrature with ``n_gauss`` points per element.
        """
        f = np.zeros(self.n_dof)
        xg, wg = np.polynomial.legendre.leggauss(n_gauss)
        s = self.section
        g = s.young_modulus * s.inertia / (s.kappa * s.shear_modulus * s.area)
        for e in range(self.n_nodes - 1):
            x0, x1 = self.node_x[e], self.node_x[e + 1]
            L = x1 - x0
            coeff = np.linalg.inv(
                np.array([[1, 0, 0, 0], [0, 1, 0, 6 * g], [1, L, L * L, L**3], [0, 1, 2 * L, 3 * L * L + 6 * g]], float)
            )
            for xi, wi in zip(xg, wg):
                xl = 0.5 * (xi + 1.0) * L
                nw = np.array([1.0, xl, xl * xl, xl**3]) @ coeff
                f[2 * e : 2 * e + 4] += 0.5 * L * wi * float(q(x0 + xl)) * nw
        return f

    # -- flank forces ----------------------------------------------------------
    def penetrations(self, u, s: float = 0.0):
        """Node penetrations ``(d_drive, d_return)`` [m] into the two flanks.

        ``u`` may also be a stack of DOF vectors (last axis) with one ``s`` per vector.
        """
        w = np.asarray(u)[..., self.w_dofs]
        s = np.asarray(s)[..., None]
        half = 0.5 * self.backlash
        return (s - half) - w, w - (s + half)

    def flank_forces(self, u, s: float = 0.0, v=None, s_dot: float = 0.0, with_tangent: bool = False):
        """Flank forces on the pin nodes (and their derivatives).

        Parameters
        ----------
        u, v : ndarray
            DOF vector and its rate (``v=None``: static, no damping); or
            stacks of them (last axis), e.g. the rows of a history.
        s, s_dot : float or ndarray
            Groove centre position and speed (one per vector of a stack).
        with_tangent : bool
            Also return ``dF/dw`` and ``dF/dw_dot`` per node.

        Returns
        -------
        drive, return_ : ndarray
            Node force magnitudes of the two flanks [N] (non-negative with the
            tension cutoff).
        (dF_dw, dF_dwdot) : ndarray, ndarray
            Only with ``with_tangent``: derivative of the net +w node force.
        """
        d_dr, d_re = self.penetrations(u, s)
        f_dr, kt_dr = self.law.force_and_tangent(d_dr)
        f_re, kt_re = self.law.force_and_tangent(d_re)
        eta = self.foundation_damping_time
        damped = v is not None and eta > 0.0
        if damped:
            # rate of the drive penetration; the return penetration's is its negative
            rate_dr = np.asarray(s_dot)[..., None] - np.asarray(v)[..., self.w_dofs]
            f_dr = f_dr + eta * kt_dr * rate_dr
            f_re = f_re - eta * kt_re * rate_dr
        if self.tension_cutoff:
            acting_dr, acting_re = f_dr > 0.0, f_re > 0.0
        else:
            acting_dr, acting_re = d_dr > 0.0, d_re > 0.0
        f_dr = np.where(acting_dr, f_dr, 0.0)
        f_re = np.where(acting_re, f_re, 0.0)
        if not with_tangent:
            return f_dr, f_re
        # d(force)/d(penetration) including the damping term's dependence on d;
        # net force F = f_dr - f_re; d(d_dr)/dw = -1, d(d_re)/dw = +1, and the same for the rates
        kd_dr, kd_re, cw_dr, cw_re = kt_dr, kt_re, 0.0, 0.0
        if damped:
            kd_dr = kt_dr + eta * rate_dr * self.law.tangent_derivative(d_dr)
            kd_re = kt_re - eta * rate_dr * self.law.tangent_derivative(d_re)
            cw_dr, cw_re = eta * kt_dr, eta * kt_re
        dF_dw = -np.where(acting_dr, kd_dr, 0.0) - np.where(acting_re, kd_re, 0.0)
        dF_dwdot = -np.where(acting_dr, cw_dr, 0.0) - np.where(acting_re, cw_re, 0.0)
        return f_dr, f_re, (dF_dw, dF_dwdot)

    def node_loads(self, u, s: float = 0.0, v=None, s_dot: float = 0.0):
        """Per-node flank loads from a displacement state (the paper's Fig. 12).

        Returns
        -------
        drive, return_ : ndarray
            Force magnitudes of the drive and return flank at each node [N].
        """
        return self.flank_forces(u, s, v, s_dot)

    def flank_force_vector(self, u, s: float = 0.0, v=None, s_dot: float = 0.0):
        """Global force vector of the flanks on the pin (``w`` DOFs)."""
        f_dr, f_re = self.flank_forces(u, s, v, s_dot)
        f = np.zeros(self.n_dof)
        f[self.w_dofs] = f_dr - f_re
        return f

    # -- static solutions ------------------------------------------------------
    def linear_static(self, force_vector, s: float = 0.0, sparse: bool = False):
        """Bilateral linear Winkler solution ``(K + K_spring) u = F + K_spring s``.

        Ignores backlash and unilaterality (both flanks always in contact,
        secant springs): the classical beam on elastic foundation, the paper's eq. (1).
        """
        kf = np.zeros(self.n_dof)
        kf[self.w_dofs] = self.foundation_stiffness
        rhs = np.asarray(force_vector, dtype=float) + kf * s
        if sparse:
            import scipy.sparse as sp  # see _solve_symmetric
            import scipy.sparse.linalg as spla

            A = sp.csc_matrix(self.K) + sp.diags(kf, format="csc")
            return spla.spsolve(A, rhs)
        return _solve_symmetric(self.K + np.diag(kf), rhs)

    def static_solution(
        self, force_vector, s: float = 0.0, tol: float = 1e-10, max_iter: int = 50, u0=None
    ) -> StaticResult:
        """Static equilibrium with unilateral flanks and the chosen law (Newton).

        Solves ``K u - f_flank(u, s) = F``. Semi-smooth Newton with an active
        set (contact status from the current iterate) and a backtracking line
        search on the residual norm.

        Parameters
        ----------
        force_vector : ndarray
            External nodal forces (e.g. :meth:`point_load_vector`).
        s : float
            Groove centre position.
        tol : float
            Convergence when ``|R| <= tol * max(|F|, 1 N)``.
        max_iter : int
        u0 : ndarray, optional
            Initial guess (default: rigid pin resting on the loaded flank
            with the secant penetration).

        Raises
        ------
        RuntimeError
            If Newton does not converge.
        """
        F = np.asarray(force_vector, dtype=float)
        total = F[self.w_dofs].sum()
        scale = max(np.abs(F).max(), 1.0)
        if u0 is None:
            u = np.zeros(self.n_dof)
            ksum = self.foundation_stiffness.sum()
            # rigid pin on the flank the load pushes it against
            u[self.w_dofs] = s + np.sign(total) * 0.5 * self.backlash + total / ksum
        else:
            u = np.array(u0, dtype=float)

        def residual(uu):
            return self.K @ uu - self.flank_force_vector(uu, s) - F

        R = residual(u)
        rnorm = np.linalg.norm(R)
        it = 0
        # tiny regularisation of the w DOFs keeps J invertible when no node
        # touches a flank (free-free beam): 1e-10 of the largest K entry
        eps = 1e-10 * np.abs(np.diag(self.K)).max()
        while rnorm > tol * scale and it < max_iter:
            it += 1
            _, _, (dF_dw, _) = self.flank_forces(u, s, with_tangent=True)
            J = self.K.copy()
            J[self.w_dofs, self.w_dofs] += eps - dF_dw
            du = -_solve_symmetric(J, R)
            step = 1.0
            for _ in range(30):
                u_try = u + step * du
                R_try = residual(u_try)
                n_try = np.linalg.norm(R_try)
                if n_try < rnorm or n_try <= tol * scale:
                    break
                step *= 0.5
            u, R, rnorm = u_try, R_try, n_try
        if rnorm > tol * scale:
            raise RuntimeError(f"static Newton did not converge: |R| = {rnorm:.3e} N after {it} iterations")
        f_dr, f_re = self.flank_forces(u, s)
        return StaticResult(u=u, drive_loads=f_dr, return_loads=f_re, iterations=it, residual=float(rnorm))


def _solve_symmetric(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``matrix^-1 rhs`` for a symmetric ``matrix`` (LAPACK ``sysv``).

    scipy.linalg is imported here, not at the top: it adds about 0.09 s of
    imports to scipy.sparse's (measured, CPU), and a dynamic run of the pin
    never solves a static problem.
    """
    import scipy.linalg

    return scipy.linalg.solve(matrix, rhs, assume_a="sym")
