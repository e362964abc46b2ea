"""Guide contacts: Exudyn's compiled limit stops against the Python law, the compiled groove motion, both integrators.

A coordinate ``x`` runs in a guide of clearance ``c`` moving with ``s(t)``; the
flanks push with ``k`` and ``d`` while it penetrates them (guide_contacts.GuideContacts).
"""

import math
import warnings

import numpy as np
import pytest

from cam_fem import hertz, motion_laws
from cam_fem.pin import PinModel, PinSection
from exu_synchro.cases import parse_case
from exu_synchro.models.contact_laws import LineContactFlanks
from exu_synchro.models.gearshift import build_gearshift_model, gearshift_parts
from exu_synchro.models.guide_contacts import RECENT_CENTRES, GuideContacts
from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers import SolverSettings, integrate
from exu_synchro.solvers.exudyn_adapter import ExudynSystem

STIFFNESS, DAMPING, BACKLASH, MASS = 1e6, 50.0, 1e-4, 0.01
CENTRE, SPEED = 1e-3, 0.2


def steady_guide(t, ops=None):
    return CENTRE + SPEED * t, SPEED + 0.0 * t, 0.0 * t


def one_coordinate_model(x, v, motion=steady_guide, end_time=1.0, events=(), law=None):
    contacts = GuideContacts((0,), (STIFFNESS,), (DAMPING,), BACKLASH, motion, law=law)
    phases = {"run": Phase("run", (), None, events or (Event("never", lambda s: -1.0, None),))}
    return PhaseModel(["x"], [[MASS]], [x], [v], {}, phases, "run", end_time, contacts=(contacts,))


# (position relative to the guide centre [m], velocity [m/s]): free, both flanks
# approached and left, and a fast separation from the lower flank, where the
# damper pulls (the force is not clipped at zero)
STATES = [
    (0.0, 0.3),
    (-0.7e-4, 0.5),
    (-0.7e-4, -0.5),
    (0.8e-4, 0.1),
    (0.8e-4, 0.9),
    (-0.5e-4 - 1e-9, -3.0),
    (-0.52e-4, 1.5),
]


@pytest.mark.parametrize("offset, velocity", STATES)
def test_exudyn_limit_stops_compute_the_guide_contact_law(offset, velocity):
    """The right-hand side Exudyn assembles from its limit-stop connector is GuideContacts.forces."""
    model = one_coordinate_model(CENTRE + offset, velocity)
    exudyn_force = ExudynSystem(model, SolverSettings()).generalized_forces()[0]
    python_force = model.contacts[0].forces(0.0, model.initial_positions, model.initial_velocities)[0][0]
    assert exudyn_force == pytest.approx(python_force, rel=1e-12, abs=1e-9)
    gap, rate = offset, velocity - SPEED
    if abs(gap) > BACKLASH / 2:
        limit = math.copysign(BACKLASH / 2, gap)
        assert python_force == pytest.approx(-(STIFFNESS * (gap - limit) + DAMPING * rate), rel=1e-12)
    else:
        assert python_force == 0.0


def _hertz_pin():
    """A pin on the Hertz line law (cam_fem, with its tension cutoff) and its flanks as guide contacts."""
    pin = PinModel(
        PinSection(radius=4.5e-3),
        9e-3,
        n_elements=8,
        foundation_modulus=5e10,
        backlash=2e-5,
        law="hertz_line",
        line_radius=4.5e-3,
        e_star=hertz.effective_modulus(210e9, 0.3, 210e9, 0.3),
    )
    law = LineContactFlanks(pin.law, tuple(pin.fractions), pin.foundation_damping_time)
    contacts = GuideContacts(
        tuple(pin.w_dofs),
        tuple(pin.foundation_stiffness),
        tuple(pin.foundation_damping),
        pin.backlash,
        steady_guide,
        law=law,
    )
    return pin, contacts


def _random_pin_states(pin, rng, count):
    """``count`` states of ``pin`` about the guide at t = 0.01 s: nodes free, on either flank, fast in and out."""
    s, s_dot, _ = steady_guide(0.01)
    for _ in range(count):
        u = np.zeros(pin.n_dof)
        v = np.zeros(pin.n_dof)
        u[pin.w_dofs] = s + rng.uniform(-2e-5, 2e-5, pin.n_nodes)
        v[pin.w_dofs] = s_dot + rng.uniform(-20.0, 20.0, pin.n_nodes)
        yield s, s_dot, u, v


def test_the_hertz_guide_law_is_the_pin_law():
    """The guide contacts on the Hertz line law equal cam_fem's pin flank forces (its converged inverse, tension
    cut off) within 1e-10: the closed form's error at these loads (1e-11, cam_fem's tests) and round-off."""
    pin, contacts = _hertz_pin()
    cut_off = 0
    for s, s_dot, u, v in _random_pin_states(pin, np.random.default_rng(5), 200):
        drive, back = pin.flank_forces(u, s, v, s_dot)
        assert contacts.forces(0.01, u, v)[0] == pytest.approx(drive - back, rel=1e-10, abs=1e-9)
        penetrating = (pin.penetrations(u, s)[0] > 0.0) | (pin.penetrations(u, s)[1] > 0.0)
        cut_off += int(np.sum(penetrating & (drive == 0.0) & (back == 0.0)))
    assert cut_off > 0  # the states cover nodes leaving a flank fast, whose damper would pull


def test_the_hertz_guide_law_derivatives_are_its_central_differences():
    """dQ/dx and dQ/dx' of the Hertz guide contacts against central differences (steps 1e-12 m, 1e-6 m/s; rel
    1e-5: truncation and round-off), on nodes away from the contact and cutoff edges."""
    pin, contacts = _hertz_pin()
    half = 0.5 * pin.backlash
    checked = 0
    for s, _, u, v in _random_pin_states(pin, np.random.default_rng(8), 20):
        force, by_position, by_rate = contacts.forces(0.01, u, v)
        for position_step, rate_step, analytic in ((1e-12, 0.0, by_position), (0.0, 1e-6, by_rate)):
            shifted = [
                contacts.forces(0.01, u + sign * position_step * (u != 0), v + sign * rate_step * (v != 0))[0]
                for sign in (1.0, -1.0)
            ]
            numeric = (shifted[0] - shifted[1]) / (2.0 * (position_step + rate_step))
            gap = np.abs(u[pin.w_dofs] - s) - half
            clear = (np.abs(gap) > 1e-9) & (np.abs(force) > 1e-3)
            assert analytic[clear] == pytest.approx(numeric[clear], rel=1e-5)
            checked += int(np.sum(clear))
    assert checked > 100


@pytest.mark.parametrize("offset, velocity", STATES)
def test_exudyn_computes_the_compiled_hertz_contact_law(offset, velocity):
    """The right-hand side Exudyn assembles from a compiled Hertz-law connector is GuideContacts.forces."""
    pin, contacts = _hertz_pin()
    model = one_coordinate_model(CENTRE + offset, velocity, law=contacts.law)
    exudyn_force = ExudynSystem(model, SolverSettings()).generalized_forces()[0]
    python_force = model.contacts[0].forces(0.0, model.initial_positions, model.initial_velocities)[0][0]
    assert exudyn_force == pytest.approx(python_force, rel=1e-12, abs=1e-9)
    # pushes back out of a flank, never pulls (the tension cutoff), nothing in the clearance
    assert python_force * offset <= 0.0
    if abs(offset) <= BACKLASH / 2:
        assert python_force == 0.0


def test_the_guide_law_is_the_pin_law_without_its_tension_cutoff():
    """Pin flank forces (cam_fem) with tension_cutoff=False equal the guide contacts of the gearshift.

    With the cutoff (cam_fem's default) they differ exactly where a node leaves
    a flank faster than k/d times its penetration: the damper pulls there.
    """
    section = PinSection(radius=4.5e-3)
    pins = {
        cutoff: PinModel(section, 9e-3, n_elements=8, foundation_modulus=5e10, backlash=2e-5, tension_cutoff=cutoff)
        for cutoff in (True, False)
    }
    pin = pins[False]
    contacts = GuideContacts(
        tuple(pin.w_dofs), tuple(pin.foundation_stiffness), tuple(pin.foundation_damping), pin.backlash, steady_guide
    )
    pulling_nodes = 0
    for s, s_dot, u, v in _random_pin_states(pin, np.random.default_rng(3), 200):
        drive, back = pins[False].flank_forces(u, s, v, s_dot)
        assert drive - back == pytest.approx(contacts.forces(0.01, u, v)[0], rel=1e-12, abs=1e-9)
        clipped_drive, clipped_back = pins[True].flank_forces(u, s, v, s_dot)
        assert clipped_drive == pytest.approx(np.maximum(drive, 0.0), rel=1e-12, abs=1e-12)
        assert clipped_back == pytest.approx(np.maximum(back, 0.0), rel=1e-12, abs=1e-12)
        pulling_nodes += int(np.sum(drive < 0.0) + np.sum(back < 0.0))
    assert pulling_nodes > 0  # the states cover fast separations


@pytest.mark.parametrize("name", motion_laws.LAW_NAMES)
def test_compiled_groove_motion_is_the_python_groove(case_data, name):
    """The groove centre compiled for Exudyn equals the cam's Python groove, before, in and after the rise."""
    data = case_data("robotized_2to3_cycloidal")
    data["cam"]["motion_law"] = name
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        parts = gearshift_parts(parse_case(data))
    model = one_coordinate_model(0.0, 0.0, motion=parts.cam.motion)
    system = ExudynSystem(model, SolverSettings())
    for t in np.concatenate([np.linspace(0.0, 1.2 * parts.cam.rise_time, 601), [parts.cam.rise_time]]):
        assert system.guide_positions(float(t))[0] == pytest.approx(parts.cam.motion(float(t))[0], rel=1e-12, abs=1e-15)


SWING, SWING_RATE = 2e-4, 300.0
SWING_TIME = 0.5 * math.pi / SWING_RATE  # the guide accelerates all the way: its lower flank carries the mass


def swing(t, ops=None):
    """Guide centre swinging out from rest (a quarter of a cosine period to full speed)."""
    cos, sin = (np.cos, np.sin) if ops is None else (ops.cos, ops.sin)
    return (
        CENTRE + SWING * (1.0 - cos(SWING_RATE * t)),
        SWING * SWING_RATE * sin(SWING_RATE * t),
        SWING * SWING_RATE**2 * cos(SWING_RATE * t),
    )


def test_both_integrators_integrate_the_same_guide_contacts():
    """Exudyn (limit stops in C++) and RADAU5 (GuideContacts.forces) agree; the flank work closes the energy.

    The mass starts at rest against the lower flank, which picks it up and
    carries it while the guide accelerates.
    """
    done = (Event("done", lambda s: s.t - SWING_TIME, None),)

    def model():
        return one_coordinate_model(CENTRE - 0.5 * BACKLASH, 0.0, motion=swing, events=done)

    # contact forces here are ~0.2 N: the contact-switch tolerance is scaled down from its 1 N with them
    settings = SolverSettings(
        step_size=1e-5, spectral_radius=0.9, newton_absolute_tolerance=1e-8, contact_switch_tolerance=1e-5
    )
    exudyn = integrate(model(), "exudyn", settings=settings)
    radau = integrate(model(), "radau", rtol=1e-9, atol=1e-13, output_interval=1e-6)
    for history in (exudyn, radau):
        kinetic = 0.5 * MASS * history.velocities[-1, 0] ** 2
        assert kinetic == pytest.approx(sum(history.supplied_work.values()), rel=1e-4)
    speed = SWING * SWING_RATE
    assert radau.velocities[-1, 0] == pytest.approx(speed, rel=1e-2)  # carried to the guide's speed
    # measured: 7e-7 and 1e-9 (generalized-alpha at 0.01 ms against RADAU5 at rtol 1e-9)
    assert exudyn.velocities[-1, 0] == pytest.approx(radau.velocities[-1, 0], rel=1e-5)
    assert exudyn.positions[-1, 0] == pytest.approx(radau.positions[-1, 0], abs=1e-6 * SWING)


CAM_INERTIA = MASS * SWING**2  # the mass in the guide weighs as much on the cam as the cam itself at h' = SWING
CAM_TORQUE = 1e4 * CAM_INERTIA  # spins the bare cam to a quarter turn in 18 ms


def swing_over_angle(theta, ops=None):
    """Guide centre over the cam angle: ``h = CENTRE + SWING (1 - cos theta)`` and its two derivatives."""
    cos, sin = (np.cos, np.sin) if ops is None else (ops.cos, ops.sin)
    return CENTRE + SWING * (1.0 - cos(theta)), SWING * sin(theta), SWING * cos(theta)


def test_both_integrators_integrate_a_guide_driven_by_a_coordinate():
    """A cam angle theta (inertia J, constant torque T) drives the guide of a mass m; the flanks react on the cam.

    Exudyn (limit stops on a guide coordinate tied to theta by a nonlinear constraint) and RADAU5
    (GuideContacts.forces with the driver's reaction and analytic Jacobian) agree; both close the energy
    (cam and mass kinetic energy = the torque's work + the flanks' net work, a small loss); and both
    follow the rigid limit, the mass riding the lower flank: ``(J + m h'^2) theta'' + m h' h'' theta'^2 = T``,
    solved here by solve_ivp to 1e-11. The mass weighs as much on the cam as J at h' = SWING, so a
    missing or wrong-signed reaction would miss the rigid limit by tens of percent.
    """
    from scipy.integrate import solve_ivp

    from exu_synchro.models.phases import CompiledForce

    quarter_turn = (Event("quarter turn", lambda s: s.q[1] - 0.5 * math.pi, None),)

    def model():
        contacts = GuideContacts((0,), (STIFFNESS,), (DAMPING,), BACKLASH, swing_over_angle, "flanks", driver=1)
        torque = CompiledForce((1,), lambda q, v, ops=None: (CAM_TORQUE + 0.0 * v[0],), ("run",), "torque")
        phases = {"run": Phase("run", (), None, quarter_turn)}
        x0 = CENTRE - 0.5 * BACKLASH  # at rest on the lower flank
        return PhaseModel(
            ["x", "theta"],
            np.diag([MASS, CAM_INERTIA]),
            [x0, 0.0],
            [0.0, 0.0],
            {},
            phases,
            "run",
            1.0,
            contacts=(contacts,),
            compiled_forces=(torque,),
        )

    # the residuals scale with the cam torque, 4e-6 N m: Newton's absolute tolerance goes down with it (at 1e-8
    # Newton stops early and the balance is off by 4e-4), the contact-switch tolerance with the 0.03 N flank load
    settings = SolverSettings(
        step_size=1e-5, spectral_radius=0.9, newton_absolute_tolerance=1e-13, contact_switch_tolerance=1e-5
    )
    exudyn = integrate(model(), "exudyn", settings=settings)
    radau = integrate(model(), "radau", rtol=1e-9, atol=1e-13, output_interval=1e-5)

    def rigid(t, y):
        theta, rate = y
        _, slope, curvature = swing_over_angle(theta)
        return [rate, (CAM_TORQUE - MASS * slope * curvature * rate**2) / (CAM_INERTIA + MASS * slope**2)]

    def quarter(t, y):
        return y[0] - 0.5 * math.pi

    quarter.terminal = True
    limit = solve_ivp(rigid, (0.0, 1.0), [0.0, 0.0], rtol=1e-11, atol=1e-14, events=quarter)
    time_rigid, rate_rigid = limit.t_events[0][0], limit.y_events[0][0][1]
    free_rate = math.sqrt(2.0 * CAM_TORQUE / CAM_INERTIA * 0.5 * math.pi)
    assert rate_rigid < 0.8 * free_rate  # the reaction matters
    for history in (exudyn, radau):
        kinetic = 0.5 * (MASS * history.velocities[-1, 0] ** 2 + CAM_INERTIA * history.velocities[-1, 1] ** 2)
        work = history.supplied_work
        # measured: 9e-8 (Exudyn at 0.01 ms), 3e-8 (RADAU5)
        assert kinetic == pytest.approx(sum(work.values()), rel=1e-6)
        assert -1e-3 * work["torque"] < work["flanks"] < 0.0
        # the flank compliance (m a / k ~ 1e-9 m against SWING) and the start in the backlash: 1e-4
        assert history.time[-1] == pytest.approx(time_rigid, rel=1e-4)
        assert history.velocities[-1, 1] == pytest.approx(rate_rigid, rel=1e-4)
    # measured: 5e-7, 3e-7, 3e-7
    assert exudyn.time[-1] == pytest.approx(radau.time[-1], rel=1e-5)
    assert exudyn.velocities[-1, 1] == pytest.approx(radau.velocities[-1, 1], rel=1e-5)
    assert exudyn.velocities[-1, 0] == pytest.approx(radau.velocities[-1, 0], rel=1e-5)


@pytest.mark.parametrize(
    "case_name, changes, compiled",
    [
        ("robotized_2to3_cycloidal", {}, ["cone"]),
        ("robotized_2to3_cycloidal", {("cam", "motion_law"): "constant_speed"}, ["cone"]),
        ("robotized_2to3_cycloidal", {("pin", "foundation"): "hertz_line"}, ["cone"]),
        ("robotized_2to3_cycloidal_motor", {}, ["cone", "motor"]),
        ("robotized_2to3_cycloidal_motor", {("pin", "foundation"): "hertz_line"}, ["cone", "motor"]),
    ],
)
def test_which_laws_run_compiled(case_data, case_name, changes, compiled):
    """Whatever the flank law (linear on Exudyn's limit stops, the Hertz line law on compiled connectors), the groove
    law (the constant-speed one with its velocity steps too) and the cam drive, the flanks are guide contacts (moved
    by the cam angle when a motor turns the cam), the cone (phase II) and the motor's torque line (every phase)
    compiled forces: no phase calls Python.
    """

    data = case_data(case_name)
    for (section, key), value in changes.items():
        data[section][key] = value
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = build_gearshift_model(parse_case(data))
    (contacts,) = model.contacts
    assert (contacts.law is None) == (data["pin"]["foundation"] == "linear")
    assert [force.name for force in model.compiled_forces] == compiled
    for force in model.compiled_forces:
        assert force.phases == (("II",) if force.name == "cone" else tuple(model.phases))
    assert contacts.driver == (model.size - 1 if "motor" in compiled else None)
    assert [name for name, phase in model.phases.items() if phase.force is not None] == []


# (w_root - x_s [m], w_root' - x_s' [m/s], psi' [rad/s]): pressing and sliding either way, in the
# regularization zone, and a fork that pulls back (no pressing)
CONE_STATES = [(4e-3, 0.01, -30.0), (4e-3, -0.02, 25.0), (2e-3, 0.0, 0.04), (2e-3, 0.0, -0.01), (-1e-3, 0.0, -30.0)]


@pytest.mark.parametrize("stroke, stroke_rate, slip", CONE_STATES)
def test_exudyn_computes_the_compiled_cone_law(case_data, stroke, stroke_rate, slip):
    """The right-hand side Exudyn assembles from the compiled cone equals the Python law, on psi only."""

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        case = parse_case(case_data("robotized_2to3_cycloidal"))
    model = build_gearshift_model(case)
    parts = gearshift_parts(case)
    psi = parts.synchronizer.psi
    q = np.zeros(model.size)
    v = np.zeros(model.size)
    q[parts.root], v[parts.root], v[psi] = stroke, stroke_rate, slip
    model.initial_positions, model.initial_velocities = q, v
    system = ExudynSystem(model, SolverSettings())
    system.activate("II", 0.0, {"sleeve_locked": 0.0})
    exudyn = system.generalized_forces()
    python = model.applied_force("II", 0.0, q, v)
    assert exudyn == pytest.approx(python, rel=1e-9, abs=1e-9)
    assert python[psi] == pytest.approx(parts.synchronizer.cone_torque(q, v), rel=1e-12)
    assert (python[psi] != 0.0) == (stroke > 0.0)


def test_a_state_coordinate_holds_no_kinetic_energy_and_both_integrators_close_the_balance():
    """A piston pushed by a first-order pressure state: ``p' = (p_s - p) / tau``, ``m x'' = A p``.

    The pressure is the velocity of a state coordinate (``M = 1``, "force" its
    rate). Closed form: ``p = p_s (1 - exp(-t / tau))`` from rest, so the
    piston speed is ``A p_s (t - tau (1 - exp(-t / tau))) / m``; the work of
    ``A p`` is the piston's kinetic energy alone (the state holds none).
    """
    mass, area, supply, tau, end = 0.5, 2.0, 3.0, 0.01, 0.03

    def force(t, q, v):
        return np.array([area * v[1], (supply - v[1]) / tau])

    def jacobian(t, q, v):
        return np.zeros((2, 2)), np.array([[0.0, area], [0.0, -1.0 / tau]])

    def model():
        phase = Phase("push", (), force, (Event("done", lambda s: s.t - end, None),), jacobian=jacobian)
        return PhaseModel(
            coordinate_names=("x", "pressure_state"),
            mass_matrix=np.diag([mass, 1.0]),
            initial_positions=np.zeros(2),
            initial_velocities=np.zeros(2),
            constraints={},
            phases={"push": phase},
            initial_phase="push",
            end_time=1.0,
            power_terms=lambda t, q, v, name: {"pressure": area * v[1] * v[0]},
            state_coordinates=(1,),
        )

    assert np.array_equal(model().energy_mass_matrix, np.diag([mass, 0.0]))
    speed = area * supply * (end - tau * (1.0 - math.exp(-end / tau))) / mass
    exudyn = integrate(model(), "exudyn", settings=SolverSettings(step_size=1e-5, spectral_radius=0.9))
    radau = integrate(model(), "radau", rtol=1e-9, atol=1e-12)
    for history in (exudyn, radau):
        # generalized-alpha at 0.01 ms: second order, 1e-5 relative on this smooth push (RADAU5: 1e-8)
        assert history.velocities[-1, 0] == pytest.approx(speed, rel=1e-4)
        assert history.velocities[-1, 1] == pytest.approx(supply * (1.0 - math.exp(-end / tau)), rel=1e-4)
        kinetic = 0.5 * mass * history.velocities[-1, 0] ** 2
        assert kinetic == pytest.approx(history.supplied_work["pressure"], rel=1e-4)
    with pytest.raises(ValueError, match="state coordinates"):
        PhaseModel(
            ("x",), np.eye(1), [0.0], [0.0], {}, {"push": model().phases["push"]}, "push", 1.0, state_coordinates=(3,)
        )


def test_a_timed_guide_gives_the_centre_of_the_instant_asked_whatever_it_keeps():
    """The guide keeps its centre at the last few instants (RADAU5 asks for its stage times again and again): every
    answer is the motion at the instant asked, in any order, with float and numpy times, past the number it keeps."""
    calls = []

    def counted_guide(t, ops=None):
        calls.append(t)
        return steady_guide(t, ops)

    contacts = GuideContacts((0,), (STIFFNESS,), (DAMPING,), BACKLASH, counted_guide)
    q, v = np.zeros(1), np.zeros(1)
    instants = [0.1, 0.2, np.float64(0.1), 0.3, 0.2, *np.linspace(0.0, 1.0, 3 * RECENT_CENTRES), 0.1]
    for t in instants:
        assert contacts.centre(t, q, v) == pytest.approx(steady_guide(t)[:2], rel=0.0, abs=0.0)
    assert len(calls) < len(instants)  # the repeated instants were kept
    stacked_times = np.array([0.1, 0.4])
    centre, rate = contacts.centre(stacked_times, np.zeros((2, 1)), np.zeros((2, 1)))
    assert centre.tolist() == [CENTRE + SPEED * 0.1, CENTRE + SPEED * 0.4]
