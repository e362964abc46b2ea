"""The ``detailed`` synchronizer fidelity: seed 000's phase machine inside the shift, pressed by the fork.

Coordinates after the sleeve ``x_s``: ``phi_s, x_r, phi_r, phi_g`` (sleeve
angle, ring axial position and angle, gear angle), the five coordinates of
:mod:`exu_synchro.models.synchronizer` with ``x_s`` shared. What changes
against the stand-alone synchronizer:

- the sleeve is pushed by the fork spring (a stiffness of the model, never a
  force table), and the cone normal force of the dry and mixed regimes is the
  fork force ``k (w_root - x_s) + c (w_root' - x_s')`` (clipped at zero);
- the sleeve turns with the output shaft (prescribed speed from the vehicle
  speed); the ring starts at the sleeve speed (carried by the oil film, seed
  000's assumption); the gear carries the reflected inertia of the gearbox;
- phases 1a-1e (ring indexing, free flight, axial indexing, viscous and mixed
  film) form seed 003's phase I, 1f-2s (detent, dry cone, synchronized) phase
  II, and the blocker transition 3a-3b hands over to the dog-teeth meshing:

  the seed-000 event "clearance C closed" (the sleeve has travelled
  ``blocker.clearance_to_engaging_teeth_mm`` since the blocker started to give
  way) is the moment the sleeve dog-tooth tips reach the gear's tip plane, so
  instead of seed 000's chamfer phases 3c-4 the meshing phases of
  :mod:`exu_synchro.models.meshing` begin there: strikes with the impulse law
  of seed 003 eqs. 22-23 (or Kelvin-Voigt contact), sliding on a flank,
  meshed at the roof depth. While meshing, the ring stays pushed by the
  sleeve (``x_s - x_r = c_0``) and turns with the gear (``phi_r - phi_g =
  const``) as in seed 000's 3c, so a strike moves sleeve + ring axially and
  gear + ring in rotation; the sleeve rotation stays prescribed.

Simplifications (besides those of seed 000's machine, listed in
:mod:`exu_synchro.models.synchronizer`): the fork force that presses the cone
is the spring-damper force at the pin root, so the pressing force lags the cam
through the fork compliance exactly as in the simple model. With linear flanks
and impulsive dog teeth the laws are the phases' whole force: pair laws pressed
by the fork (:meth:`Seed000Synchronizer.phase_laws`), which the Exudyn path
compiles on a massless copy of the six coordinates they act on
(docs/gearshift.md); with compliant teeth they stay part of the Python force.
The synchronizer's Jacobian block is analytic
(:meth:`~exu_synchro.models.synchronizer_laws.SynchronizerLaws.jacobian`,
checked against central differences in tests/exu_synchro/models/test_detailed_jacobian.py).
"""

from __future__ import annotations

import numpy as np

from .phase_machine import PHASE_TABLE, seed000_phase_machine
from .phases import Event, Phase
from .synchronizer_laws import SynchronizerLaws

__all__ = ["Seed000Synchronizer", "DETAILED_REPORT_PHASES", "DETAILED_SEQUENCE"]

#: the seed-000 phases a fork-driven shift passes before the dog teeth
DETAILED_SEQUENCE = ("1a", "1b", "1c", "1d", "1e", "1f", "2", "2s", "3a", "3b")
#: engine phase -> the seed-003 phase (I free push, II synchronization, III meshing)
DETAILED_REPORT_PHASES = {
    **{name: "I" for name in ("1a", "1b", "1c", "1d", "1e")},
    **{name: "II" for name in ("1f", "2", "2s")},
    **{name: "III" for name in ("3a", "3b", "III", "III_slide_right", "III_slide_left")},
}
_PROBLEM = "fork"  # SynchronizerLaws: no force table, the fork presses the cone
#: the seed-000 laws whose power the energy bookkeeping integrates
_POWERED_LAWS = ("splash", "sliding", "cone")


class Seed000Synchronizer:
    """The seed-000 synchronizer of a gearshift (the ``detailed`` fidelity; see the module docstring).

    Parameters
    ----------
    case : GearshiftCase
    parts : GearshiftParts
        The shared parts, built up to the sleeve coordinate.
    """

    initial_phase = "1a"
    report_phases = DETAILED_REPORT_PHASES
    meshing_constraints = ("sleeve_rotation", "sleeve_ring_axial", "ring_gear_spline")
    #: the powers and the cone torque take stacked samples: they evaluate the phases' pair laws
    stacked_laws = True

    def __init__(self, case, parts):
        self.parts = parts
        offset = parts.n_pin
        self.phis, self.xr, self.phir, self.phig = offset + 1, offset + 2, offset + 3, offset + 4
        self.end = offset + 5
        self.coordinate_names = ("x_s", "phi_s", "x_r", "phi_r", "phi_g")
        self.sync = slice(offset, offset + 5)
        self.laws = SynchronizerLaws(case.synchronizer)
        self.gear_speed = parts.sleeve_speed - parts.speed_difference
        self.direction = 1.0 if parts.sleeve_speed > self.gear_speed else -1.0
        # built on first use: the model's size is known once the cam drive is added
        self._phase_laws = None

    def relative_angle_coefficients(self):
        """Gear angle relative to the sleeve: ``phi_g - phi_s``."""
        return {self.phig: 1.0, self.phis: -1.0}

    @property
    def meshing_masses(self):
        """Sleeve + fork + ring axially, gear + ring in rotation (the ring moves with both while meshing)."""
        case = self.parts.case
        ring = case.synchronizer.ring
        return case.fork.mass + ring.mass, self.parts.gear_inertia + ring.inertia

    def strike_velocities(self, v, sleeve_speed: float, relative_speed: float) -> np.ndarray:
        velocities = np.array(v, dtype=float)
        velocities[self.parts.xs] = velocities[self.xr] = sleeve_speed
        velocities[self.phig] = velocities[self.phir] = velocities[self.phis] + relative_speed
        return velocities

    def add_masses(self, mass):
        sync = self.parts.case.synchronizer
        for index, value in (
            (self.phis, sync.sleeve.inertia),
            (self.xr, sync.ring.mass),
            (self.phir, sync.ring.inertia),
            (self.phig, self.parts.gear_inertia),
        ):
            mass[index, index] = value

    def initial_velocities(self, velocities):
        """Sleeve and ring at the output-shaft speed, the gear at its own."""
        velocities[self.phis] = velocities[self.phir] = self.parts.sleeve_speed
        velocities[self.phig] = self.gear_speed

    def pressing_force(self, q, v) -> float:
        """Axial force pressing the cone [N]: the fork force, zero when the fork pulls back."""
        return max(self.parts.fork_force(q, v), 0.0)

    def compiled_forces(self) -> tuple:
        """None: the seed-000 laws are the phases' own forces (:meth:`phase_laws`)."""
        return ()

    def phase_laws(self, phase: str):
        """The seed-000 laws of ``phase`` (a force phase) as pair laws on the shift's coordinates, pressed by the fork.

        ``compiled_laws.PhaseLaws``: RADAU5 evaluates them in Python, the Exudyn path compiles them as the force
        function of a massless copy of the six coordinates they act on. The same laws as :meth:`force`
        (tests/exu_synchro/models/test_detailed_compiled.py).
        """
        if self._phase_laws is None:
            parts = self.parts
            phases = DETAILED_SEQUENCE + ("III",)
            fork = (parts.root, parts.k_fork, parts.c_fork)
            self._phase_laws = self.laws.phase_laws(_PROBLEM, phases, parts.xs, parts.size, fork)
        return self._phase_laws[phase]

    def applies_forces(self, phase: str) -> bool:
        """The seed-000 laws (film, splash, sliding, cone) act in every phase."""
        return True

    def force(self, phase: str, t: float, q, v) -> np.ndarray:
        total = np.zeros(self.parts.size)
        total[self.sync] = self.laws.force(phase, t, q[self.sync], v[self.sync], _PROBLEM, self.pressing_force(q, v))
        return total

    def add_jacobian(self, phase: str, t: float, q, v, d_q, d_v):
        """Add the analytic derivatives of the synchronizer block (its coordinates and, through the fork force that
        presses the cone, the pin root and the sleeve)."""
        parts, sync = self.parts, self.sync
        fork = parts.fork_force(q, v)
        block_q, block_v, by_pressing = self.laws.jacobian(phase, t, q[sync], v[sync], _PROBLEM, max(fork, 0.0))
        d_q[sync, sync] += block_q
        d_v[sync, sync] += block_v
        if fork > 0.0:
            for matrix, coefficient in ((d_q, parts.k_fork), (d_v, parts.c_fork)):
                matrix[sync, parts.root] += coefficient * by_pressing
                matrix[sync, parts.xs] -= coefficient * by_pressing

    def powers(self, phase: str, t, q, v) -> dict:
        """Power [W] of the splash, the axial sliding and the cone in ``phase``, from its pair laws.

        ``t`` a float and ``q``, ``v`` state vectors, or ``t`` of shape (N,) and (n, N) stacks of samples.
        No shift force: the fork presses the cone, and its work is the flank work through the springs.
        """
        return self.phase_laws(phase).powers(t, q, v, _POWERED_LAWS)

    def cone_torque_on_gear(self, phase: str, t, q, v):
        """Cone torque on the ring (which is splined to the gear) [N m]; a float, or one per stacked sample."""
        for law in self.phase_laws(phase).pair_laws:
            if law.name == "cone":
                forces, _ = law.forces(t, q, v)
                # the law's second force acts on the sleeve's rotation, its reaction on the ring's
                return -forces[1] if np.ndim(t) else float(-forces[1])
        return np.zeros(np.shape(t)) if np.ndim(t) else 0.0

    # -- phases 1a-3b ----------------------------------------------------------------
    def add_phases(self, constraints: dict, phases: dict, marks, force_function, jacobian_function, rise_over) -> None:
        """The seed-000 phases 1a-3b; the blocker's clearance C ends at the gear's tip plane."""
        parts = self.parts
        sync = parts.case.synchronizer
        clearance_c = sync.blocker.clearance_to_engaging_teeth
        machine = seed000_phase_machine(
            sync,
            self.laws,
            _PROBLEM,
            parts.sleeve_speed,
            self.direction,
            lambda state: self.pressing_force(state.q, state.v),
            offset=parts.n_pin,
            size=parts.size,
            after_blocker="III",
        )
        blocker_hook = machine.entry_hooks["3a"]

        def blocker_gives_way(state):
            blocker_hook(state)
            # the sleeve tips reach the gear's tip plane when clearance C is travelled (the handover),
            # counted from the first entry of 3a, as the blocker travel is (a cone slipping again re-enters 3a)
            marks.tip_plane = float(machine.marks.x_s_at_3) + clearance_c

        machine.entry_hooks["3a"] = blocker_gives_way
        constraints.update(machine.constraints)
        descriptions = {row[0]: row[1] for row in PHASE_TABLE}
        for name in DETAILED_SEQUENCE:
            ran_out = Event(
                f"cam rise ended in phase {name}",
                rise_over,
                None,
                failure=f"the cam rise ended in seed-000 phase {name} ({descriptions[name]}): the "
                "synchronizer sequence cannot complete within the rise (force too small, "
                "cone friction too low, or the lift too short)",
            )
            phases[name] = Phase(
                name,
                ("sleeve_rotation",) + machine.active[name],
                force_function(name),
                machine.events[name] + (ran_out,),
                descriptions[name],
                on_entry=machine.entry_hooks.get(name),
                jacobian=jacobian_function(name),
            )
