"""What every robotized shift is built from: pin, groove, beam/fork, sleeve, gearbox, dog teeth; a synchronizer.

Coordinates ``q = (u_pin, x_s, <synchronizer>, [theta])``: the cam_fem pin
DOFs (per node ``w``, ``theta``; node 0 is the fork attachment), the sleeve +
fork position ``x_s``, the synchronizer's own coordinates (``psi`` for the
lock-up fidelity, :mod:`exu_synchro.models.lockup`; ``phi_s, x_r, phi_r,
phi_g`` for the seed-000 one, :mod:`exu_synchro.models.detailed`) and, with a
motor-driven cam, the cam angle last (:mod:`exu_synchro.models.cam_drive`).

The barrel cam turns at constant speed (``s(t) = h(omega t)``) or is driven
by a DC motor through its inertia; the groove centre ``s = h(theta)`` (a
:mod:`cam_fem.motion_laws` law) pushes the pin nodes through the flank law of
:class:`cam_fem.pin.PinModel` (linear secant or Hertz line contact, two flanks
with backlash, Kelvin-Voigt damping), declared as
:class:`~exu_synchro.models.guide_contacts.GuideContacts` (the Exudyn adapter runs it
and the groove motion in C++). The linear law runs on Exudyn's limit stops,
whose damper is not cut off when a node leaves a flank fast, so the pin law is
built with ``tension_cutoff=False`` for the post-processing; the Hertz line
law, with its tension cutoff, on one compiled connector per node
(:mod:`~exu_synchro.models.contact_laws`). Both run for every groove law,
the constant-speed one with its velocity steps at the rise ends included: the
step strikes the pin, which then rattles in the backlash, and the limit stops,
with their Jacobian refreshed at a contact change
(:data:`~exu_synchro.solvers.exudyn_adapter.items._GUIDE_CONTACT_JACOBIAN_REFRESH`)
and the strikes at the case's contact step
(:mod:`exu_synchro.solvers.contact_steps`), meet RADAU5 on the shipped
constant-speed shifts within 5e-5 on times and peak pin force, the same
strikes, energy balances below 1e-5 (docs/gearshift.md). With a
motor-driven cam the guide contacts take the cam angle as their driver (the
groove follows ``h(theta)`` and the flanks react on the cam) and the motor's
torque line is a compiled force. The pin root is tied to the sleeve by the
lumped axial spring-damper of the beam/fork and held in rotation by its
torsional spring.

Dog-teeth contact is written in the developed view at the impact radius with
the sleeve tooth as a point and the gear teeth widened by it (both roofs have
the tip angle gamma, so the contacting flanks are parallel): with the axial
penetration ``a`` beyond the tip plane and the offset ``e`` of the sleeve tip
from the nearest gear tip, the flank penetrations are ``a tan(beta) - e`` and
``a tan(beta) - (pitch - e)``, ``beta = gamma / 2``.
"""

from __future__ import annotations

import math

import numpy as np

from cam_fem import hertz, motion_laws
from cam_fem.flank_laws import HertzLineFlankLaw
from cam_fem.pin import PinModel, PinSection

from ..physics import dog_teeth
from ..physics.gearbox import Gearbox
from .cam_drive import cam_drive
from .contact_laws import LineContactFlanks
from .guide_contacts import GuideContacts
from .phases import once_per_history

__all__ = ["GearshiftParts", "force_phase"]


def force_phase(engine_phase: str) -> str:
    """The phase whose force law acts: the flank-sliding sub-phases use the law of ``III``."""
    return "III" if engine_phase.startswith("III") else engine_phase


class GearshiftParts:
    """Everything a gearshift run is built from, in SI; ``synchronizer`` is the fidelity's part.

    Parameters
    ----------
    case : GearshiftCase
    synchronizer_type : type
        The synchronizer fidelity (:class:`~exu_synchro.models.lockup.LockupSynchronizer`
        or :class:`~exu_synchro.models.detailed.Seed000Synchronizer`), built
        with ``(case, parts)`` once the sleeve coordinate is known.
    """

    def __init__(self, case, synchronizer_type):
        self.case = case
        #: groove and flank loads at a history's samples, computed once per history and shared by the result
        #: series (:meth:`_history_groove`, :meth:`_history_node_loads`)
        self.history_groove = once_per_history(self._history_groove)
        self.history_node_loads = once_per_history(self._history_node_loads)
        pin_case = case.pin
        section = PinSection(
            radius=pin_case.radius,
            young_modulus=pin_case.young_modulus,
            poisson=pin_case.poisson,
            density=pin_case.density,
        )
        engaged = pin_case.engaged_length
        self.e_star = hertz.effective_modulus(
            section.young_modulus, section.poisson, section.young_modulus, section.poisson
        )
        # secant modulus at the synchronization load (seed eq. 2, Fig. 6), pin on a flat flank
        self.foundation_modulus = hertz.secant_foundation_modulus(
            pin_case.synchronization_load,
            lambda load: hertz.approach_line(load, engaged, section.radius, self.e_star),
            engaged,
        )
        law = pin_case.foundation
        self.law = motion_laws.by_name(
            case.cam.motion_law, case.cam.lift, case.cam.rise_angle, case.cam.law_coefficients
        )
        self.pin = PinModel(
            section,
            engaged,
            n_elements=pin_case.n_elements,
            foundation_modulus=self.foundation_modulus,
            backlash=pin_case.backlash,
            law=law,
            free_length=pin_case.free_length,
            n_free_elements=pin_case.n_free_elements,
            rayleigh_beta=pin_case.rayleigh_beta,
            line_radius=section.radius,
            e_star=self.e_star,
            # the limit stops' damper pulls a node leaving its flank fast; the Hertz law's does not
            tension_cutoff=law != "linear",
        )
        self.n_pin = self.pin.n_dof
        #: the pin DOF the fork holds (``w`` of node 0)
        self.root = self.pin.dof_index(0, "w")
        self.xs = self.n_pin
        gearbox = Gearbox.seed003()
        box = case.gearbox
        self.gear_inertia = gearbox.reflected_inertia(box.to_gear)
        self.sleeve_speed = gearbox.output_shaft_speed(box.vehicle_speed, box.wheel_radius)
        self.speed_difference = gearbox.speed_difference(
            box.from_gear, box.to_gear, box.vehicle_speed, box.wheel_radius
        )
        teeth = case.dog_teeth
        self.teeth = dog_teeth.DogToothGeometry.from_tooth_count(
            teeth.n_teeth, teeth.impact_radius, teeth.tip_angle, teeth.backlash
        )
        self.tan_beta = math.tan(self.teeth.flank_angle_rad)
        self.k_fork = case.fork.axial_stiffness
        self.c_fork = case.fork.axial_damping
        self.compliant_teeth = teeth.contact == "kelvin_voigt"
        self.synchronizer = synchronizer_type(case, self)
        self.size = self.synchronizer.end
        #: the cam drive; a motor-driven cam's angle is the coordinate after the synchronizer's
        self.cam = cam_drive(case, self.law, self.size)
        self.size += self.cam.coordinates
        self.relative_angle_row = np.zeros(self.size)
        for index, coefficient in self.synchronizer.relative_angle_coefficients().items():
            self.relative_angle_row[index] = coefficient
        # gradients of the two flank penetrations (developed view): a tan(beta) -/+ R_im psi
        self.flank_rows = {}
        for flank, sign in (("right", 1.0), ("left", -1.0)):
            row = sign * self.teeth.impact_radius_m * self.relative_angle_row
            row[self.xs] = self.tan_beta
            self.flank_rows[flank] = row
        # Kelvin-Voigt on the normal penetration p_n = p cos(beta); the damping gives the seed's
        # energy restitution: KE ratio sqrt(e) = e_N^2 for a linear spring-dashpot of ratio zeta
        self.contact_stiffness = teeth.contact_stiffness
        normal_restitution = max(teeth.restitution, 1e-12) ** 0.25
        zeta = -math.log(normal_restitution) / math.sqrt(math.pi**2 + math.log(normal_restitution) ** 2)
        cos_beta = math.cos(self.teeth.flank_angle_rad)
        axial_mass, gear_inertia = self.synchronizer.meshing_masses
        effective_mass = 1.0 / (
            (self.tan_beta * cos_beta) ** 2 / axial_mass + (self.teeth.impact_radius_m * cos_beta) ** 2 / gear_inertia
        )
        self.contact_damping = 2.0 * zeta * math.sqrt(self.contact_stiffness * effective_mass)

    def relative_gear_speed(self, v):
        """Gear speed relative to the sleeve [rad/s] (rows of ``v`` for a history)."""
        return np.asarray(v) @ self.relative_angle_row

    # -- the groove ------------------------------------------------------------
    def groove(self, t: float, q, v):
        """Groove centre position and speed ``(s, s')`` (held after the rise) from the cam drive.

        ``q``, ``v`` are state vectors or transposed histories (one column per sample).
        """
        return self.cam.groove(t, q, v)

    def _history_groove(self, history):
        """Groove centre positions and speeds at the samples of ``history``."""
        return self.groove(history.time, history.positions.T, history.velocities.T)

    def _history_node_loads(self, history):
        """``(drive, return)`` flank loads [N] on every pin node at the samples of ``history``, shape (N, nodes):
        the contact force, the per-flank loads and the wear read the same arrays."""
        s, s_dot = self.history_groove(history)
        n = self.n_pin
        return self.pin.node_loads(history.positions[:, :n], s, history.velocities[:, :n], s_dot)

    def flank_contacts(self) -> tuple:
        """The flanks as guide contacts of the engaged ``w`` DOFs: linear (Exudyn's limit stops) or the Hertz line
        law (:mod:`~exu_synchro.models.contact_laws`, compiled connectors)."""
        nodes = self.pin.engaged_nodes
        stiffness = self.pin.foundation_stiffness[nodes]
        law = None
        if isinstance(self.pin.law, HertzLineFlankLaw):
            law = LineContactFlanks(self.pin.law, tuple(self.pin.fractions[nodes]), self.pin.foundation_damping_time)
        return (
            GuideContacts(
                tuple(int(self.pin.dof_index(int(node), "w")) for node in nodes),
                tuple(stiffness),
                tuple(self.pin.foundation_damping_time * stiffness),
                self.pin.backlash,
                self.cam.motion,
                # a motor-driven cam takes the flank reaction: the contacts' work is then their net loss
                name="flanks" if self.cam.guide_driver is None else "flank_contact",
                driver=self.cam.guide_driver,
                law=law,
            ),
        )

    def compiled_cam_forces(self, phases) -> tuple:
        """The cam drive's own compiled forces (a motor's torque line) in ``phases``."""
        return self.cam.compiled_forces(phases)

    # -- matrices --------------------------------------------------------------
    def matrices(self):
        n, xs = self.size, self.xs
        mass = np.zeros((n, n))
        mass[: self.n_pin, : self.n_pin] = self.pin.M
        mass[xs, xs] = self.case.fork.mass
        self.synchronizer.add_masses(mass)
        self.cam.add_mass(mass)
        stiffness = np.zeros((n, n))
        damping = np.zeros((n, n))
        stiffness[: self.n_pin, : self.n_pin] = self.pin.K
        damping[: self.n_pin, : self.n_pin] = self.pin.C
        root = self.root
        for matrix, value in ((stiffness, self.k_fork), (damping, self.c_fork)):
            matrix[root, root] += value
            matrix[xs, xs] += value
            matrix[root, xs] -= value
            matrix[xs, root] -= value
        rotation = self.pin.dof_index(0, "theta")
        stiffness[rotation, rotation] += self.case.fork.torsional_stiffness
        return mass, stiffness, damping

    # -- forces ----------------------------------------------------------------
    def fork_force(self, q, v) -> float:
        """Axial force of the beam/fork on the sleeve [N] (positive towards the gear).

        ``q``, ``v`` are state vectors or transposed histories (one column per sample).
        """
        return self.fork_law(q[self.root], q[self.xs], v[self.root], v[self.xs])

    def fork_law(self, root, sleeve, root_rate, sleeve_rate):
        """The beam/fork spring-damper force from the pin-root and sleeve positions and rates (any medium)."""
        return self.k_fork * (root - sleeve) + self.c_fork * (root_rate - sleeve_rate)

    def tooth_gaps(self, marks):
        """Compliant teeth: ``(t, q, v) -> [(penetration, rate)]`` of both flanks (a phase's ``contact_gaps``)."""
        if not self.compliant_teeth:
            return None

        def gaps(t, q, v):
            return [] if marks.tooth_offset is None else self._tooth_flanks(q, v, marks)

        return gaps

    def _tooth_flanks(self, q, v, marks) -> list:
        """``[(penetration, its rate)]`` of the (right, left) tooth flanks, in the developed view."""
        _, right, left = self.tooth_penetrations(q, marks)
        return [(right, float(self.flank_rows["right"] @ v)), (left, float(self.flank_rows["left"] @ v))]

    def tooth_contact_forces(self, q, v, marks):
        """Kelvin-Voigt normal forces [N] on the (right, left) flanks, and their normal rates."""
        if marks is None or marks.tooth_offset is None:
            return (0.0, 0.0), (0.0, 0.0)
        cos_beta = math.cos(self.teeth.flank_angle_rad)
        forces, rates = [], []
        for penetration, flank_rate in self._tooth_flanks(q, v, marks):
            rate = cos_beta * flank_rate
            force = self.contact_stiffness * cos_beta * penetration + self.contact_damping * rate
            forces.append(max(force, 0.0) if penetration > 0.0 else 0.0)
            rates.append(rate)
        return tuple(forces), tuple(rates)

    def force(self, phase: str, t: float, q, v, marks=None) -> np.ndarray:
        """Applied generalized force in the engine ``phase`` (meshing sub-phases: ``"III"``)."""
        total = self.synchronizer.force(phase, t, q, v)
        if phase == "III" and self.compliant_teeth:
            cos_beta = math.cos(self.teeth.flank_angle_rad)
            forces, _ = self.tooth_contact_forces(q, v, marks)
            for force, flank in zip(forces, ("right", "left")):
                total -= force * cos_beta * self.flank_rows[flank]
        return total

    def jacobian(self, phase: str, t: float, q, v, marks=None):
        """Derivatives ``(dQ/dq, dQ/dv)`` of :meth:`force` (synchronizer, teeth)."""
        n = self.size
        d_q = np.zeros((n, n))
        d_v = np.zeros((n, n))
        self.synchronizer.add_jacobian(phase, t, q, v, d_q, d_v)
        if phase == "III" and self.compliant_teeth:
            cos_squared = math.cos(self.teeth.flank_angle_rad) ** 2
            forces, _ = self.tooth_contact_forces(q, v, marks)
            for force, flank in zip(forces, ("right", "left")):
                if force > 0.0:
                    outer = np.outer(self.flank_rows[flank], self.flank_rows[flank]) * cos_squared
                    d_q -= self.contact_stiffness * outer
                    d_v -= self.contact_damping * outer
        return d_q, d_v

    def powers(self, phase: str, t: float, q, v, marks=None) -> dict[str, float]:
        """Power of the synchronizer and of compliant teeth [W] (the flanks' is the guide contacts')."""
        powers = self.synchronizer.powers(phase, t, q, v)
        if phase == "III" and self.compliant_teeth:
            forces, rates = self.tooth_contact_forces(q, v, marks)
            powers["dog_teeth"] = -float(sum(f * r for f, r in zip(forces, rates)))
        return powers

    def applies_forces(self, phase: str) -> bool:
        """Whether :meth:`force` has anything to add in ``phase`` besides the compiled flanks and cone."""
        return self.synchronizer.applies_forces(phase) or (phase == "III" and self.compliant_teeth)

    def phase_laws(self, marks):
        """``(force_function, jacobian_function)``: phase name -> the phase's Python law, or ``None``
        when the phase has nothing for Python to add (:meth:`applies_forces`)."""

        def force_function(phase):
            if not self.applies_forces(phase):
                return None
            if not self.compliant_teeth:
                # the synchronizer's laws are the phase's whole force: pair laws the Exudyn path compiles
                laws = self.synchronizer.phase_laws(force_phase(phase))
                if laws is not None:
                    return laws
            return lambda t, q, v: self.force(phase, t, q, v, marks)

        def jacobian_function(phase):
            return (lambda t, q, v: self.jacobian(phase, t, q, v, marks)) if self.applies_forces(phase) else None

        return force_function, jacobian_function

    @property
    def stacked_power_terms(self) -> bool:
        """Whether :meth:`powers` takes stacked samples: only the synchronizer's term is left."""
        return not self.compliant_teeth and self.synchronizer.stacked_laws

    # -- dog teeth ---------------------------------------------------------------
    def tooth_penetrations(self, q, marks) -> tuple:
        """(axial depth a beyond the tip plane, right-flank and left-flank penetrations) [m]."""
        depth = q[self.xs] - marks.tip_plane
        offset = (
            marks.tooth_offset - self.teeth.impact_radius_m * float(q @ self.relative_angle_row)
        ) % self.teeth.pitch_m
        return depth, depth * self.tan_beta - offset, depth * self.tan_beta - (self.teeth.pitch_m - offset)
