r"""The shift pin as a free-free beam on a Winkler foundation: end deflection vs Hetényi
====================================================================================

The engaged part of the pin (length ``l``, free at both ends) lies on the groove flanks,
modelled as a Winkler foundation of modulus ``k`` [N/m^2], and carries the fork's point force
``P`` at its end ``x = 0`` (the groove entrance). For an Euler-Bernoulli beam

.. math::

    E I y'''' + k y = 0, \qquad y''(0) = y''(l) = y'''(l) = 0, \qquad E I y'''(0) = P

and Hetényi (*Beams on Elastic Foundation*, University of Michigan Press, 1946, finite beams
with free ends) gives the deflection under the load

.. math::

    y(0) = \frac{2 P \lambda}{k}\,
           \frac{\sinh\lambda l \cosh\lambda l - \sin\lambda l \cos\lambda l}
                {\sinh^2\lambda l - \sin^2\lambda l},
    \qquad \lambda = \left(\frac{k}{4 E I}\right)^{1/4}

(limits: ``2 P lambda / k`` of the semi-infinite beam for ``lambda l -> inf``, ``4 P / (k l)``
of the rigid beam for ``lambda l -> 0``).

:class:`cam_fem.pin.PinModel` meshes the pin with Timoshenko elements and lumps the foundation
into nodal springs ``k l_i`` (tributary lengths, half at the ends): the trapezoidal rule of
``int k y dx``, so the error should fall as ``h^2``. The script solves on 4, 8, 16 and 32
elements and fits the rate from ``log(h)`` vs ``log(error)`` (``numpy.polyfit``).

Hetényi's theory has no shear deformation, and in the 9 mm stubby pin shear is far from
negligible, so the FE model is given a shear-rigid section (``kappa = 1e12``: the
Euler-Bernoulli limit of the element, ``phi < 1e-10`` on these meshes) to solve the same
equation; the real pin's extra shear deflection is printed for comparison. The foundation is
stiff (``k = 1e12`` N/m^2, ``lambda l = 2.2``) so that the pin bends visibly: the rigid-pin
answer ``4 P / (k l)`` is 17 % low.

Tolerances
----------
* fitted rate: 2 +- 0.15 (the lumping is second order; the fit over 4-32 elements sees the
  asymptotic rate to within a few percent, measured 1.94);
* relative error at 32 elements below 0.25 % (measured 0.19 %: the O(h^2) constant times
  h^2 = (l/32)^2, with margin; the shear-flexible section would be 35 % off).

Run from the repository root::

    python examples/beam_on_elastic_foundation.py
"""

import math

import numpy as np

from cam_fem.pin import PinModel, PinSection

PIN_RADIUS = 4.5e-3  # the 9 mm pin of cam_fem.defaults
ENGAGED_LENGTH = 9.0e-3  # l [m]
FOUNDATION_MODULUS = 1e12  # k [N/m^2]
LOAD = 800.0  # P [N], the synchronizing force order of a car gearbox
MESHES = (4, 8, 16, 32)
RATE, RATE_TOLERANCE = 2.0, 0.15
TOLERANCE_AT_32 = 2.5e-3


class ShearRigidSection(PinSection):
    """The pin section with a huge shear coefficient: the Euler-Bernoulli limit of the element."""

    @property
    def kappa(self) -> float:
        """Shear coefficient large enough that ``phi = 12 E I / (kappa G A L^2)`` vanishes."""
        return 1e12


def hetenyi_end_deflection(load, foundation_modulus, bending_stiffness, length):
    """Deflection [m] under an end load of a free-free Euler-Bernoulli beam on a Winkler foundation."""
    lam = (foundation_modulus / (4.0 * bending_stiffness)) ** 0.25
    x = lam * length
    shape = (math.sinh(x) * math.cosh(x) - math.sin(x) * math.cos(x)) / (math.sinh(x) ** 2 - math.sin(x) ** 2)
    return 2.0 * load * lam / foundation_modulus * shape, x


def fe_end_deflection(section, n_elements):
    """Deflection [m] of node 0 (the loaded end) of the bilateral linear Winkler pin."""
    pin = PinModel(section, ENGAGED_LENGTH, n_elements, FOUNDATION_MODULUS, law="linear")
    u = pin.linear_static(pin.point_load_vector(LOAD, node=0))
    return u[pin.dof_index(0, "w")]


def main():
    """Solve the pin on 4-32 elements, compare with Hetényi, fit the rate, exit non-zero on failure."""
    section = ShearRigidSection(PIN_RADIUS)
    bending_stiffness = section.young_modulus * section.inertia
    exact, lambda_l = hetenyi_end_deflection(LOAD, FOUNDATION_MODULUS, bending_stiffness, ENGAGED_LENGTH)
    rigid = 4.0 * LOAD / (FOUNDATION_MODULUS * ENGAGED_LENGTH)
    print(
        f"pin r = {PIN_RADIUS * 1e3:g} mm, l = {ENGAGED_LENGTH * 1e3:g} mm, k = {FOUNDATION_MODULUS:.0e} N/m^2, "
        f"P = {LOAD:g} N: lambda l = {lambda_l:.3f}"
    )
    print(f"  Hetenyi y(0) = {exact:.9e} m (rigid pin 4P/(kl) = {rigid:.4e} m, {abs(rigid - exact) / exact:.0%} off)")
    print(f"  {'elements':>8} {'h [mm]':>8} {'FE y(0) [m]':>16}")
    sizes, errors = [], []
    for n in MESHES:
        y = fe_end_deflection(section, n)
        error = abs(y - exact) / abs(exact)
        sizes.append(ENGAGED_LENGTH / n)
        errors.append(error)
        print(f"  {n:8d} {sizes[-1] * 1e3:8.4f} {y:16.9e}  relative error: {error:.3e}")
    rate = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    print(f"  fitted convergence rate: {rate:.3f} (expected {RATE:g} +- {RATE_TOLERANCE:g})")
    print(f"  relative error at {MESHES[-1]} elements: {errors[-1]:.3e} (tolerance {TOLERANCE_AT_32:.1e})")

    timoshenko = fe_end_deflection(PinSection(PIN_RADIUS), MESHES[-1])
    print(
        f"  for comparison, the real (shear-flexible) pin: y(0) = {timoshenko:.4e} m, "
        f"{abs(timoshenko - exact) / exact:.0%} above Hetenyi"
    )

    failures = []
    if abs(rate - RATE) > RATE_TOLERANCE:
        failures.append(f"convergence rate {rate:.3f} is not {RATE:g} +- {RATE_TOLERANCE:g}")
    if errors[-1] > TOLERANCE_AT_32:
        failures.append(f"error at {MESHES[-1]} elements {errors[-1]:.3e} > {TOLERANCE_AT_32:.1e}")
    if not all(e2 < e1 for e1, e2 in zip(errors, errors[1:])):
        failures.append("the error does not decrease monotonically with the mesh")
    if failures:
        raise SystemExit("FAILED: " + "; ".join(failures))
    print("OK")


if __name__ == "__main__":
    main()
