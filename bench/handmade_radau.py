"""Benchmark: the fast path and the RADAU5 reference against a hand-made scipy Radau model (issue 11).

The hand-made model is what a competent user would write for the pin, fork
and sleeve of the 2->3 cycloidal shift (``cases/robotized_2to3_cycloidal.toml``)
without this toolkit: the 16-element Timoshenko pin's matrices from
:mod:`cam_fem` (the same mesh, secant Winkler foundation and Rayleigh
damping), the beam/fork spring-damper to the sleeve, the gear's angle
against the sleeve, one state vector ``(q, q')`` of 80 entries, a Python
right-hand side built on the precomputed ``M^-1`` (the groove flanks and the
cone are the only nonlinear forces: ``M^-1`` times them is a product with a
few precomputed columns), an analytic dense Jacobian (the constant linear
part plus the touching flanks' and the cone's terms), and scipy's
``solve_ivp(method="Radau")`` with a terminal event per phase:

I    free push until the sleeve meets the ring (the sleeve's speed then drops to 0: a plastic impact);
II   sleeve locked (its acceleration held at 0), the cone torque ``-mu_d(psi') F_fork R / sin(alpha)``
     brakes the gear until the slip is below the synchronized speed;
III  the sleeve moves on until it reaches the dog teeth' tip plane (the hand-made model stops there: the
     strikes that follow are what the toolkit adds, so its run is shorter and both are compared per
     simulated second).

It uses the reference's tolerances (``reference_tolerances`` of the case:
since 2026-12-24 rtol 1e-3, atol 1e-7 m on positions and 1e-2 m/s on velocities,
1e-4 m/s before the velocity study of the fifteenth session; ``--tight`` puts
it and the reference at the former rtol 1e-5, 1e-9 and 1e-6; at most 1 ms steps) and samples every 0.1 ms, as the
reference does. Its phase times are printed next to the reference's as a
check that it is the same problem.

For every shipped robotized case the fast path (``simulate(case)``) and the
reference (``simulate(case, "radau")``, both with model building and result
evaluation) are timed per simulated second and divided by the hand-made
model's, measured in the same process in turn with them (bench/_timing.py).
The fast path is timed a second way, like the hand-made model (which builds
its matrices and integrates, but evaluates no results): building its model
and integrating it, without the result series, wear and summary. The bare
Exudyn model of each case (``bench/shift.py``: the same items and steps, no
Python at all) is timed too: where the fast path takes the bare model's steps
(the cycloidal family; a constant-speed case's bare model, at its steady step
throughout, is slower than its fast path), hand/bare bounds what any fast path
on this engine at the case's step can reach against the hand-made model.
Targets (issue 11): fast path at least 20x faster per simulated second than
the hand-made model; the reference no slower.

    OPENBLAS_NUM_THREADS=1 python bench/handmade_radau.py [--repeat N] [--cases GLOB] [--cpu]

``--cpu`` times the process's CPU time instead of the wall time (every path
runs on one thread): on a machine other jobs share, the load changes between
runs of tens of seconds and only the CPU times keep their ratios.
"""

import argparse
import dataclasses
import math
import time
import warnings

import numpy as np
from _timing import CASES, bare_run, best_of, cases_matching
from scipy.integrate import solve_ivp
from threadpoolctl import threadpool_limits

from cam_fem import hertz, motion_laws
from cam_fem.pin import PinModel, PinSection
from exu_synchro import load_case, simulate
from exu_synchro.models import build_model
from exu_synchro.models.gearshift import build_gearshift_model
from exu_synchro.physics.gearbox import Gearbox
from exu_synchro.simulation import GEARSHIFT_REFERENCE_TOLERANCES, integrator_options, reference_tolerances
from exu_synchro.solvers import integrate

HANDMADE_CASE = CASES / "robotized_2to3_cycloidal.toml"
#: the reference's largest step and output interval [s]
STEPPING = {"max_step": 1e-3, "sample": 1e-4}


class HandmadeShift:
    """The pin, fork, sleeve and gear of a 2->3 shift as one plain scipy Radau model (module docstring)."""

    def __init__(self, case, tolerances: dict):
        #: rtol, atol on positions and on velocities
        self.tolerances = tolerances
        pin_case = case.pin
        section = PinSection(
            radius=pin_case.radius,
            young_modulus=pin_case.young_modulus,
            poisson=pin_case.poisson,
            density=pin_case.density,
        )
        e_star = hertz.effective_modulus(section.young_modulus, section.poisson, section.young_modulus, section.poisson)
        engaged = pin_case.engaged_length
        modulus = hertz.secant_foundation_modulus(
            pin_case.synchronization_load,
            lambda load: hertz.approach_line(load, engaged, section.radius, e_star),
            engaged,
        )
        pin = PinModel(
            section,
            engaged,
            n_elements=pin_case.n_elements,
            foundation_modulus=modulus,
            backlash=pin_case.backlash,
            free_length=pin_case.free_length,
            n_free_elements=pin_case.n_free_elements,
            rayleigh_beta=pin_case.rayleigh_beta,
            line_radius=section.radius,
            e_star=e_star,
            tension_cutoff=False,
        )
        n_pin = pin.n_dof
        self.n = n = n_pin + 2
        self.xs, self.psi, self.root = n_pin, n_pin + 1, 0
        gearbox, box = Gearbox.seed003(), case.gearbox
        mass, stiffness, damping = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n))
        mass[:n_pin, :n_pin], stiffness[:n_pin, :n_pin], damping[:n_pin, :n_pin] = pin.M, pin.K, pin.C
        mass[self.xs, self.xs] = case.fork.mass
        mass[self.psi, self.psi] = gearbox.reflected_inertia(box.to_gear)
        self.k_fork, self.c_fork = case.fork.axial_stiffness, case.fork.axial_damping
        spring = np.zeros((n, n))
        spring[np.ix_([self.root, self.xs], [self.root, self.xs])] = [[1.0, -1.0], [-1.0, 1.0]]
        stiffness += self.k_fork * spring
        damping += self.c_fork * spring
        stiffness[1, 1] += case.fork.torsional_stiffness  # theta of the root node
        inverse_mass = np.linalg.inv(mass)
        self.linear = np.block([[np.zeros((n, n)), np.eye(n)], [-inverse_mass @ stiffness, -inverse_mass @ damping]])
        # the flanks act on the engaged nodes' w, the cone on psi: M^-1 times them is a product with these columns
        nodes = pin.engaged_nodes
        self.contact_dofs = pin.w_dofs[nodes]
        self.k_flank = pin.foundation_stiffness[nodes]
        self.d_flank = pin.foundation_damping_time * self.k_flank
        self.half_backlash = 0.5 * pin.backlash
        self.flank_columns = inverse_mass[:, self.contact_dofs]
        self.cone_column = inverse_mass[:, self.psi]
        cam = case.cam
        self.law = motion_laws.by_name(cam.motion_law, cam.lift, cam.rise_angle, cam.law_coefficients)
        self.cam_speed = case.cam_speed
        cone = case.synchronizer.cone
        self.mu, self.v0 = cone.friction_coefficient, cone.regularization_speed
        self.cone_lever = cone.mean_radius / math.sin(cone.half_angle)
        self.synchronized_speed = cone.synchronized_speed
        self.free_travel = case.synchronizer.free_travel
        self.gap_to_teeth = case.dog_teeth.gap_to_teeth
        self.initial = np.zeros(2 * n)
        self.initial[n + self.psi] = -gearbox.speed_difference(
            box.from_gear, box.to_gear, box.vehicle_speed, box.wheel_radius
        )
        self.locked = False

    def groove(self, t):
        """Groove centre position and speed at ``t`` (held at the lift after the rise)."""
        theta = self.cam_speed * t
        lift, slope, _ = self.law.kinematics(theta)
        return lift, self.cam_speed * slope

    def flanks(self, t, y):
        """Flank forces on the contact DOFs and which contacts touch."""
        s, s_dot = self.groove(t)
        gap = y[self.contact_dofs] - s
        rate = y[self.n + self.contact_dofs] - s_dot
        upper, lower = gap > self.half_backlash, gap < -self.half_backlash
        penetration = np.where(upper, gap - self.half_backlash, np.where(lower, gap + self.half_backlash, 0.0))
        touching = upper | lower
        return -(self.k_flank * penetration + self.d_flank * rate * touching), touching

    def fork_force(self, y):
        n = self.n
        return self.k_fork * (y[self.root] - y[self.xs]) + self.c_fork * (y[n + self.root] - y[n + self.xs])

    def rhs(self, t, y):
        n = self.n
        force, _ = self.flanks(t, y)
        rate = self.linear @ y
        rate[n:] += self.flank_columns @ force
        if self.locked:
            slip = y[n + self.psi]
            mu = self.mu * (1.0 - math.exp(-abs(slip) / self.v0)) * math.copysign(1.0, slip)
            rate[n:] += self.cone_column * (-mu * self.cone_lever * max(self.fork_force(y), 0.0))
            rate[n + self.xs] = 0.0
        return rate

    def jacobian(self, t, y):
        n = self.n
        _, touching = self.flanks(t, y)
        jacobian = self.linear.copy()
        jacobian[n:, self.contact_dofs] -= self.flank_columns * (self.k_flank * touching)
        jacobian[n:, n + self.contact_dofs] -= self.flank_columns * (self.d_flank * touching)
        if self.locked:
            slip = y[n + self.psi]
            fork = self.fork_force(y)
            if fork > 0.0:
                mu = self.mu * (1.0 - math.exp(-abs(slip) / self.v0)) * math.copysign(1.0, slip)
                slope = self.mu / self.v0 * math.exp(-abs(slip) / self.v0)
                for column, factor in (
                    (self.root, self.k_fork),
                    (self.xs, -self.k_fork),
                    (n + self.root, self.c_fork),
                    (n + self.xs, -self.c_fork),
                ):
                    jacobian[n:, column] -= self.cone_column * mu * self.cone_lever * factor
                jacobian[n:, n + self.psi] -= self.cone_column * slope * self.cone_lever * fork
            jacobian[n + self.xs] = 0.0
        return jacobian

    def run(self):
        """Integrate phases I, II and III up to the tip plane; returns (phase end times, the states every 0.1 ms)."""
        n, xs, psi = self.n, self.xs, self.psi
        direction = math.copysign(1.0, self.initial[n + psi])

        def reach_ring(t, y):
            return y[xs] - self.free_travel

        def synchronized(t, y):
            return self.synchronized_speed - direction * y[n + psi]

        def reach_teeth(t, y):
            return y[xs] - (self.free_travel + self.gap_to_teeth)

        t, y, ends, samples = 0.0, self.initial.copy(), [], []
        tolerances = self.tolerances
        atol = np.concatenate([np.full(n, tolerances["atol"]), np.full(n, tolerances["velocity_atol"])])
        for event, locked in ((reach_ring, False), (synchronized, True), (reach_teeth, False)):
            event.terminal, event.direction = True, 1.0
            self.locked = locked
            solution = solve_ivp(
                self.rhs,
                (t, 1.0),
                y,
                method="Radau",
                rtol=tolerances["rtol"],
                atol=atol,
                max_step=STEPPING["max_step"],
                jac=self.jacobian,
                events=event,
                dense_output=True,
            )
            sample_times = np.arange(t, float(solution.t_events[0][0]), STEPPING["sample"])
            samples.append(solution.sol(sample_times))
            t, y = float(solution.t_events[0][0]), solution.y_events[0][0].copy()
            if event is reach_ring:
                y[n + xs] = 0.0  # the sleeve stops on the ring
            ends.append(t)
        return ends, np.hstack(samples)


def reference_to_first_strike(case):
    """The reference's model of ``case`` ending at the first dog-teeth strike: the span the hand-made model covers."""
    model = build_gearshift_model(case)
    meshing = model.phases["III"]
    strike = next(event for event in meshing.events if event.name == "dog-teeth strike")
    ending = dataclasses.replace(strike, next_phase=None, action=None)
    model.phases["III"] = dataclasses.replace(meshing, events=(ending,))
    return model


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="rounds of the fast path and the hand-made model")
    parser.add_argument("--cases", default="robotized_*.toml", help="glob of the shipped cases to time")
    parser.add_argument("--cpu", action="store_true", help="time CPU instead of wall time (a shared machine)")
    parser.add_argument(
        "--tight",
        action="store_true",
        help="hand-made model and reference at the tight tolerances (rtol 1e-5: the defaults before 2026-12-24)",
    )
    arguments = parser.parse_args()
    clock = time.process_time if arguments.cpu else time.perf_counter
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        handmade_case = load_case(HANDMADE_CASE)
        cases = [load_case(path) for path in cases_matching(parser, arguments.cases)]
    # the hand-made model at the reference's tolerances: the two integrate the same equations with one method
    tolerances = GEARSHIFT_REFERENCE_TOLERANCES if arguments.tight else reference_tolerances(handmade_case)
    reference_options = dict(GEARSHIFT_REFERENCE_TOLERANCES) if arguments.tight else {}
    print(
        f"tolerances of the hand-made model: rtol {tolerances['rtol']:.0e}, atol {tolerances['atol']:.0e} m and "
        f"{tolerances['velocity_atol']:.0e} m/s; the reference at "
        + ("the same" if arguments.tight else "each case's defaults (simulation.reference_tolerances)")
    )
    with threadpool_limits(limits=1, user_api="blas"):
        ends, _ = HandmadeShift(handmade_case, tolerances).run()
        reference = simulate(handmade_case, "radau", **reference_options)
        phases = {record.name: record.end for record in reference.history.phases if record.name in ("I", "II")}
        print(
            f"hand-made model ({handmade_case.name}): ring at {ends[0] * 1e3:.3f} ms (reference "
            f"{phases['I'] * 1e3:.3f}), synchronized at {ends[1] * 1e3:.3f} ms ({phases['II'] * 1e3:.3f}), "
            f"tip plane at {ends[2] * 1e3:.3f} ms; {ends[2] * 1e3:.1f} ms simulated"
        )
        options = integrator_options(handmade_case, "radau", **reference_options)
        span = integrate(reference_to_first_strike(handmade_case), "radau", **options).time[-1]
        (hand, _), (radau, _) = best_of(
            arguments.repeat,
            lambda: HandmadeShift(handmade_case, tolerances).run(),
            lambda: integrate(reference_to_first_strike(handmade_case), "radau", **options),
            clock=clock,
        )
        print(
            f"same span (start to the first strike, {span * 1e3:.1f} ms): hand-made {hand:.2f} s, "
            f"reference {radau:.2f} s: the reference is {hand / radau:.2f}x the hand-made model's speed"
        )
        print(f"times per simulated second are {'CPU' if arguments.cpu else 'wall'} seconds")
        header = (("sim ms", 8), ("hand s/s", 10), ("fast s/s", 10), ("run only", 10), ("bare s/s", 10))
        header += (("radau s/s", 11), ("hand/fast", 11), ("(run only)", 11), ("hand/bare", 11), ("hand/radau", 12))
        print(f"{'case':<40}" + "".join(f"{title:>{width}}" for title, width in header))
        worst_fast, worst_run, worst_radau = math.inf, math.inf, math.inf
        ceilings = []
        for case in cases:
            result = simulate(case)
            simulated = result.history.time[-1]
            shift_time = result.metrics["shift_time"]
            (hand, _), (fast, _), (fast_run, _), (bare, _) = best_of(
                arguments.repeat,
                lambda: HandmadeShift(handmade_case, tolerances).run(),
                lambda case=case: simulate(case),
                lambda case=case: integrate(build_model(case), "exudyn", **integrator_options(case, "exudyn")),
                lambda case=case, end=shift_time: bare_run(case, build_model, end),
                clock=clock,
            )
            (hand_again, _), (radau, _) = best_of(
                1,
                lambda: HandmadeShift(handmade_case, tolerances).run(),
                lambda case=case: simulate(case, "radau", **reference_options),
                clock=clock,
            )
            hand = min(hand, hand_again) / ends[2]
            fast, fast_run, radau, bare = fast / simulated, fast_run / simulated, radau / simulated, bare / shift_time
            worst_fast, worst_radau = min(worst_fast, hand / fast), min(worst_radau, hand / radau)
            worst_run = min(worst_run, hand / fast_run)
            if bare <= fast_run:
                ceilings.append(hand / bare)
            print(
                f"{case.name:<40}{simulated * 1e3:8.1f}{hand:10.2f}{fast:10.2f}{fast_run:10.2f}{bare:10.2f}"
                f"{radau:11.2f}{hand / fast:11.1f}{hand / fast_run:11.1f}{hand / bare:11.1f}{hand / radau:12.2f}"
            )
        print(
            f"targets: fast path >= 20x faster per simulated second {'met' if worst_fast >= 20.0 else 'NOT met'} "
            f"(worst {worst_fast:.1f}x; run only {worst_run:.1f}x); "
            f"reference no slower {'met' if worst_radau >= 1.0 else 'NOT met'} (worst {worst_radau:.2f}x)"
        )
        if ceilings:
            print(
                f"ceiling: on the {len(ceilings)} of {len(cases)} cases whose bare Exudyn model (no Python at all, the "
                f"case's step size) is faster than their fast path, it is {min(ceilings):.1f}-{max(ceilings):.1f}x "
                "faster than the hand-made model"
            )


if __name__ == "__main__":
    main()
