"""The ``simple`` synchronizer fidelity: seed 003's lock-up of the sleeve on the ring and the cone torque.

One coordinate after the sleeve: the gear angle relative to the sleeve
``psi`` (the sleeve turns with the output shaft; the gear carries the
reflected inertia of everything geared to it with the clutch open,
:meth:`~exu_synchro.physics.gearbox.Gearbox.reflected_inertia`). Phases
(seed 003, Figs. 9-11):

I    free push: the sleeve moves until it meets the synchronizer ring
     (``x_s = free travel``; the sleeve stops, a plastic impact);
II   synchronization: the sleeve is locked (``x_s = const``), the cone
     torque ``C_s = F_s R_s mu_d / sin(alpha)`` (seed eqs. 20-21) acts on the
     gear with ``F_s`` the fork force; it ends at zero speed difference;
III  meshing (:mod:`exu_synchro.models.meshing`).
"""

from __future__ import annotations

import math

import numpy as np

from ..physics import friction
from .phases import CompiledForce, Constraint, Event, Phase, hold

__all__ = ["LockupSynchronizer", "REPORT_PHASES"]

#: engine phase -> the seed's phase (I free push, II synchronization, III meshing)
REPORT_PHASES = {"I": "I", "II": "II", "III": "III", "III_slide_right": "III", "III_slide_left": "III"}


class LockupSynchronizer:
    """The lock-up synchronizer of a gearshift (the ``simple`` fidelity).

    Parameters
    ----------
    case : GearshiftCase
    parts : GearshiftParts
        The shared parts, built up to the sleeve coordinate.
    """

    initial_phase = "I"
    report_phases = REPORT_PHASES
    #: constraints that stay active while the dog teeth mesh
    meshing_constraints = ()
    #: the torque and power laws also take stacked samples (columns of a history)
    stacked_laws = True

    def __init__(self, case, parts):
        self.parts = parts
        self.psi = parts.n_pin + 1
        self.end = parts.n_pin + 2
        self.coordinate_names = ("x_s", "psi")
        sync = case.synchronizer
        self.free_travel = sync.free_travel
        cone = sync.cone
        # R / sin(alpha): the torque per axial force and unit friction coefficient
        self.cone_lever = friction.cone_torque_lever(1.0, cone.mean_radius, cone.half_angle)
        self.mu = cone.friction_coefficient
        self.regularization = cone.regularization_speed
        self.synchronized_speed = cone.synchronized_speed

    def relative_angle_coefficients(self):
        """Gear angle relative to the sleeve as ``{coordinate: coefficient}``: ``psi`` itself."""
        return {self.psi: 1.0}

    @property
    def meshing_masses(self):
        """(axial mass moving with the sleeve [kg], inertia turning with the gear [kg m^2]) while meshing."""
        return self.parts.case.fork.mass, self.parts.gear_inertia

    def strike_velocities(self, v, sleeve_speed: float, relative_speed: float) -> np.ndarray:
        """Velocities after a strike that leaves the sleeve and the gear (relative) at the given speeds."""
        velocities = np.array(v, dtype=float)
        velocities[self.parts.xs] = sleeve_speed
        velocities[self.psi] = relative_speed
        return velocities

    def add_masses(self, mass):
        mass[self.psi, self.psi] = self.parts.gear_inertia

    def initial_velocities(self, velocities):
        """The gear turns at the speed difference against the sleeve."""
        velocities[self.psi] = -self.parts.speed_difference

    # -- the cone ------------------------------------------------------------------
    def cone_law(self, q, v, ops=None):
        """Generalized forces of the cone on ``(w_root, x_s, psi)`` from their values: a CompiledForce law.

        The torque ``C_s = -mu_d(psi') F_s R_s / sin(alpha)`` (seed eqs. 20-21)
        on the gear, pressed by the fork force ``F_s`` while it pushes.
        """
        fork = self.parts.fork_law(q[0], q[1], v[0], v[1])
        mu = friction.regularized_coulomb(self.mu, v[2], self.regularization, ops)
        return 0.0, 0.0, -mu * self.cone_lever * (fork * (fork > 0.0))

    def cone_torque(self, q, v) -> float:
        """Cone torque on the gear (seed eqs. 20-21): opposes the relative speed psi' (columns of a stack too)."""
        coordinates = (self.parts.root, self.parts.xs, self.psi)
        return self.cone_law([q[i] for i in coordinates], [v[i] for i in coordinates])[2]

    def compiled_forces(self) -> tuple:
        """The cone torque as a compiled force of phase II."""
        return (CompiledForce((self.parts.root, self.parts.xs, self.psi), self.cone_law, ("II",), "cone"),)

    def applies_forces(self, phase: str) -> bool:
        """Nothing of its own for Python: the cone is compiled."""
        return False

    def phase_laws(self, phase: str):
        """None: the cone is a compiled force of its own (:meth:`compiled_forces`), no phase force."""
        return None

    def force(self, phase: str, t: float, q, v) -> np.ndarray:
        """Generalized force of the synchronizer: the cone torque on the gear in phase II."""
        total = np.zeros(self.parts.size)
        if phase == "II":
            total[self.psi] = self.cone_torque(q, v)
        return total

    def add_jacobian(self, phase: str, t: float, q, v, d_q, d_v):
        """Add the derivatives of :meth:`force` to ``d_q``, ``d_v``."""
        if phase != "II":
            return
        parts = self.parts
        psi, xs, root = self.psi, parts.xs, parts.root
        pressing = parts.fork_force(q, v)
        slip = float(v[psi])
        if pressing > 0.0:
            mu = friction.regularized_coulomb(self.mu, slip, self.regularization)
            d_q[psi, root] = -mu * self.cone_lever * parts.k_fork
            d_q[psi, xs] = mu * self.cone_lever * parts.k_fork
            d_v[psi, root] = -mu * self.cone_lever * parts.c_fork
            d_v[psi, xs] = mu * self.cone_lever * parts.c_fork
            d_v[psi, psi] = (
                -friction.regularized_coulomb_slope(self.mu, slip, self.regularization) * self.cone_lever * pressing
            )

    def powers(self, phase: str, t: float, q, v) -> dict[str, float]:
        return {"cone": self.cone_torque(q, v) * v[self.psi] if phase == "II" else 0.0}

    def cone_torque_on_gear(self, phase: str, t: float, q, v) -> float:
        """Cone torque acting towards the gear side [N m] in ``phase`` (for the result series)."""
        return self.cone_torque(q, v) if phase == "II" else 0.0

    # -- phases I and II -------------------------------------------------------------
    def add_phases(self, constraints: dict, phases: dict, marks, force_function, jacobian_function, rise_over) -> None:
        """Free push (I) and lock-up synchronization (II) before the meshing phases."""
        parts = self.parts
        case, xs = parts.case, parts.xs
        direction = math.copysign(1.0, -parts.speed_difference)
        tolerance = self.synchronized_speed
        lock_row = np.zeros(parts.size)
        lock_row[xs] = 1.0

        def mark_lock(state):
            marks.tip_plane = float(state.q[xs]) + case.dog_teeth.gap_to_teeth

        constraints["sleeve_locked"] = Constraint("sleeve_locked", lock_row, hold, "x_s = const (lock-up on the ring)")
        phases["I"] = Phase(
            "I",
            (),
            force_function("I"),
            (
                Event("sleeve meets the ring", lambda s: s.q[xs] - self.free_travel, "II"),
                Event(
                    "cam rise ended before the ring was reached",
                    rise_over,
                    None,
                    failure="the sleeve never reached the synchronizer ring within the cam rise",
                ),
            ),
            "free push",
            jacobian=jacobian_function("I"),
        )
        phases["II"] = Phase(
            "II",
            ("sleeve_locked",),
            force_function("II"),
            (
                Event("synchronized", lambda s: tolerance - direction * parts.relative_gear_speed(s.v), "III"),
                Event(
                    "cam rise ended before synchronization",
                    rise_over,
                    None,
                    failure="synchronization cannot complete within the cam rise: the speed "
                    "difference is still not zero (force too small, or cone friction "
                    "too low)",
                ),
            ),
            "synchronization",
            on_entry=mark_lock,
            jacobian=jacobian_function("II"),
        )
