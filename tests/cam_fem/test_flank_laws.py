"""Tests of cam_fem.flank_laws: the force-penetration laws of one flank."""

import numpy as np
import pytest

from cam_fem import flank_laws, hertz
from cam_fem.defaults import DEFAULTS as D
from cam_fem.pin import PinModel, PinSection

SECTION = PinSection(D.pin_radius)
L_ENG = D.engaged_length
E_STAR = hertz.effective_modulus(210e9, 0.3, 210e9, 0.3)
K_ELF = hertz.secant_foundation_modulus(
    D.sync_force, lambda P: hertz.approach_line(P, L_ENG, D.pin_radius, E_STAR), L_ENG
)


def test_nonlinear_law_secant_equivalence():
    # uniform pressure F_s/l on a rigid-like pin: every node penetrates
    # delta(F_s); the secant law and the Hertz line law give the same loads
    lin = PinModel(SECTION, L_ENG, 12, K_ELF, law="linear")
    her = PinModel(SECTION, L_ENG, 12, K_ELF, law="hertz_line", line_radius=D.pin_radius, e_star=E_STAR)
    q = -D.sync_force / L_ENG

    def lumped(model, q_):
        # uniform load lumped like the springs (no end moments): a pure translation
        f = np.zeros(model.n_dof)
        f[model.w_dofs] = q_ * model.tributary
        return f

    r1 = lin.static_solution(lumped(lin, q))
    r2 = her.static_solution(lumped(her, q))
    delta = hertz.approach_line(D.sync_force, L_ENG, D.pin_radius, E_STAR)
    assert r1.w == pytest.approx(np.full(13, -delta), rel=1e-9)
    assert r2.w == pytest.approx(np.full(13, -delta), rel=1e-9)
    assert r2.drive_loads == pytest.approx(r1.drive_loads, rel=1e-8)
    # delta/P = c (1.8864 + ln(l/2b)) falls with load (b grows): the law
    # stiffens, so below F_s it is softer than its secant through F_s
    r3 = her.static_solution(lumped(her, 0.5 * q))
    assert abs(r3.w[0]) > 0.5 * delta
    assert abs(r3.w[0]) == pytest.approx(hertz.approach_line(0.5 * D.sync_force, L_ENG, D.pin_radius, E_STAR), rel=1e-9)


def test_line_law_inversion_and_tangent():
    law = flank_laws.HertzLineFlankLaw(L_ENG, D.pin_radius, E_STAR, np.ones(3) / 3)
    loads = np.array([1.0, 200.0, 800.0, 5000.0])
    delta = hertz.approach_line(loads, L_ENG, D.pin_radius, E_STAR)
    assert law.load(delta) == pytest.approx(loads, rel=1e-12)
    assert_tangents_match_central_differences(law)


def test_point_law_against_hertz_and_its_tangents():
    # the node shares add up to the whole-contact law P = K_h delta^(3/2);
    # tangent and curvature against central differences
    A, B = 10.0, 111.0
    law = flank_laws.HertzPointFlankLaw(hertz.hertz_point_constant(A, B, E_STAR), np.ones(3) / 3)
    delta = 3e-6
    f, _ = law.force_and_tangent(np.full(3, delta))
    assert f.sum() == pytest.approx(hertz.load_from_approach_point(A, B, E_STAR, delta), rel=1e-14)
    curvature = assert_tangents_match_central_differences(law)
    assert curvature[0] == 0


def assert_tangents_match_central_differences(law):
    """Nodes off the flank (1e-7 m), barely on it and well loaded: no force off it; the tangent and its
    derivative against central differences (steps 1e-12 and 1e-11 m; rel 1e-5 and 1e-4, the
    differences' truncation and round-off at these steps). Returns the law's tangent derivative."""
    d = np.array([-1e-7, 1e-7, 2e-6])
    f, kt = law.force_and_tangent(d)
    h = 1e-12
    fp, _ = law.force_and_tangent(d + h)
    fm, _ = law.force_and_tangent(d - h)
    assert kt[0] == 0 and f[0] == 0
    assert kt[1:] == pytest.approx(((fp - fm) / (2 * h))[1:], rel=1e-5)
    curv = law.tangent_derivative(d)
    _, ktp = law.force_and_tangent(d + 1e-11)
    _, ktm = law.force_and_tangent(d - 1e-11)
    assert curv[1:] == pytest.approx(((ktp - ktm) / 2e-11)[1:], rel=1e-4)
    return curv


@pytest.mark.parametrize(
    "length, radius, up_to, tolerance",
    [
        (L_ENG, D.pin_radius, 1e5, 2e-11),  # the default pin, to a hundred times its synchronization load
        (0.02, 3e-3, 1e6, 1e-11),  # a long thin pin
        (4e-3, 8e-3, None, 1e-8),  # a short thick one, to a tenth of its cap load
    ],
)
def test_line_law_closed_form_is_the_converged_inverse(length, radius, up_to, tolerance):
    """The fixed-step closed form (what the compiled contacts evaluate) against the converged inverse.

    Load and tangent within ``tolerance`` relative (measured: 8e-12, 1e-12, 4e-9) up to the load ``up_to``; within
    1e-5 (measured 3.6e-6 and 6.7e-6) up to the cap, where the fixed-point map contracts slowest; the same linear
    continuation beyond it; the curvature as ``tangent_derivative``.
    """
    law = flank_laws.HertzLineFlankLaw(length, radius, E_STAR, np.ones(1))  # the whole contact
    cap_load = law.load(law._delta_cap * (1.0 - 1e-12))[0]
    loads = np.logspace(-6, np.log10(cap_load), 3000)
    delta = hertz.approach_line(loads, length, radius, E_STAR)
    closed_load, closed_tangent, closed_curvature = law.closed_form(delta, curvature=True)
    exact = law.load(delta)
    exact_tangent = law.force_and_tangent(delta)[1]
    load_error, tangent_error = np.abs(closed_load / exact - 1), np.abs(closed_tangent / exact_tangent - 1)
    within = loads <= (up_to or 0.1 * cap_load)
    assert load_error[within].max() < tolerance and tangent_error[within].max() < tolerance
    assert load_error.max() < 1e-5 and tangent_error.max() < 1e-5
    assert closed_curvature[within] == pytest.approx(law.tangent_derivative(delta[within]), rel=10 * tolerance)
    beyond = law._delta_cap * np.array([1.5, 10.0])
    continued, continued_tangent = law.closed_form(beyond)
    assert continued == pytest.approx(law.load(beyond), rel=1e-12)
    assert continued_tangent == pytest.approx(law.force_and_tangent(beyond)[1], rel=1e-12)
