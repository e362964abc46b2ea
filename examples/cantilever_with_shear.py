r"""Timoshenko cantilever with a tip load: bending plus shear deflection, exact at any mesh
=======================================================================================

A cantilever of length ``L`` (clamped at ``x = 0``) carries a transverse force ``P`` at its
free end. Timoshenko beam theory (``EI theta'' + kappa G A (w' - theta) = 0``,
``kappa G A (w' - theta)' = 0``) gives the tip deflection

.. math::

    w(L) = \frac{P L^3}{3 E I} + \frac{P L}{\kappa G A}

bending plus shear. The two-node element of :mod:`cam_fem.timoshenko` uses the exact
shear parameter ``phi = 12 E I / (kappa G A L_e^2)``: its shape functions solve the
homogeneous Timoshenko equations, so a point-loaded beam is reproduced exactly at the nodes
with any number of elements (no shear locking, no discretization error). The script

1. solves the shift pin's section (solid steel circle, 9 mm diameter) as a stubby 9 mm
   cantilever, where shear is 35 % of the tip deflection, on 1 to 32 elements;
2. solves a slender 0.5 m rod of the same section, whose deflection tends to the
   Euler-Bernoulli value ``P L^3 / (3 E I)`` (shear share ``3 E I / (kappa G A L^2)``).

Tolerances
----------
* FE vs the Timoshenko formula: 1e-10 relative at every mesh. The element is exact, so only
  round-off in the solve remains (observed ~1e-14; the bound cond(K) eps is at most ~3e-8 for
  these meshes, and is pessimistic by orders); an element with any discretization error (a
  locking linear element, an approximate phi) would be off by percents on the coarse meshes.
* slender rod vs Euler-Bernoulli: 1e-3 relative, the usual engineering criterion for
  neglecting shear; the relative difference must equal the shear share (1.8e-4 here) to 1e-10.

Run from the repository root::

    python examples/cantilever_with_shear.py
"""

import numpy as np

from cam_fem import timoshenko

E = 210e9  # steel [Pa]
NU = 0.3
G = E / (2.0 * (1.0 + NU))
RHO = 7850.0  # [kg/m^3] (mass matrix only; statics does not use it)
KAPPA = timoshenko.shear_coefficient_circle(NU)  # Cowper: 0.886 for nu = 0.3
AREA, INERTIA = timoshenko.circle_section(4.5e-3)  # the 9 mm shift pin
TOLERANCE_EXACT = 1e-10
TOLERANCE_EULER_BERNOULLI = 1e-3


def fe_tip_deflection(length, n_elements, load):
    """Tip deflection [m] of a clamped-free Timoshenko beam meshed with ``n_elements``.

    Returns
    -------
    w_tip : float
        Deflection of the loaded end.
    condition : float
        Condition number of the reduced stiffness (the round-off amplification).
    """
    x = np.linspace(0.0, length, n_elements + 1)
    _, K = timoshenko.assemble(x, E, G, RHO, AREA, INERTIA, KAPPA)
    n_dof = K.shape[0]
    free = timoshenko.free_dofs(n_dof, timoshenko.clamped_dofs(0))
    force = np.zeros(n_dof)
    force[timoshenko.dof_index(n_elements, "w")] = load
    K_free = timoshenko.reduce(K, free)
    u = timoshenko.expand(np.linalg.solve(K_free, timoshenko.reduce(force, free)), free, n_dof)
    return u[timoshenko.dof_index(n_elements, "w")], np.linalg.cond(K_free)


def closed_form(length, load):
    """Bending and shear parts of the Timoshenko tip deflection [m]."""
    return load * length**3 / (3.0 * E * INERTIA), load * length / (KAPPA * G * AREA)


def main():
    """Compare the stubby and the slender cantilever with the closed forms, exit non-zero on failure."""
    failures = []

    length, load = 9e-3, 800.0  # stubby pin, synchronizing-force order load
    bending, shear = closed_form(length, load)
    exact = bending + shear
    print(f"stubby cantilever L = {length * 1e3:g} mm, P = {load:g} N: shear share {shear / exact:.1%}")
    print(f"  closed form PL^3/3EI + PL/kGA = {exact:.12e} m")
    print(f"  {'elements':>8} {'FE tip [m]':>20} {'cond(K)':>9}")
    for n in (1, 2, 4, 8, 16, 32):
        w_tip, condition = fe_tip_deflection(length, n, load)
        error = abs(w_tip - exact) / exact
        print(f"  {n:8d} {w_tip:20.12e} {condition:9.1e}  relative error: {error:.2e}")
        if error > TOLERANCE_EXACT:
            failures.append(f"stubby beam, {n} elements: {error:.2e} > {TOLERANCE_EXACT:.0e}")
    print(f"  Euler-Bernoulli alone would be {abs(bending - exact) / exact:.1%} low for this pin")

    length, load = 0.5, 10.0  # slender rod, L/d = 56
    bending, shear = closed_form(length, load)
    shear_share = shear / bending  # = 3 E I / (kappa G A L^2)
    w_tip, _ = fe_tip_deflection(length, 8, load)
    error_eb = abs(w_tip - bending) / bending
    # (w - PL^3/3EI) / (PL^3/3EI) is exactly the shear share: the FE error enters only at round-off
    share_mismatch = abs(error_eb - shear_share)
    print(f"slender rod L = {length:g} m, P = {load:g} N, 8 elements:")
    print(f"  FE tip {w_tip:.12e} m, Euler-Bernoulli PL^3/3EI {bending:.12e} m")
    print(
        f"  relative error vs Euler-Bernoulli: {error_eb:.3e} (tolerance {TOLERANCE_EULER_BERNOULLI:.0e}), "
        f"shear share 3EI/(kGA L^2) = {shear_share:.3e}"
    )
    if error_eb > TOLERANCE_EULER_BERNOULLI:
        failures.append(f"slender rod vs Euler-Bernoulli: {error_eb:.2e} > {TOLERANCE_EULER_BERNOULLI:.0e}")
    if share_mismatch > TOLERANCE_EXACT:
        failures.append(f"slender rod: difference from Euler-Bernoulli is not the shear share ({share_mismatch:.2e})")

    if failures:
        raise SystemExit("FAILED:\n" + "\n".join(failures))
    print("OK")


if __name__ == "__main__":
    main()
