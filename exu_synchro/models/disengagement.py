"""Pulling the old sleeve out of gear: the disengaging stroke of a whole gear change (seed 003).

The same chain as the engagement (:mod:`exu_synchro.models.gearshift_parts`:
barrel-cam groove -> cam_fem pin on its flanks -> beam/fork spring-damper ->
sleeve + fork mass), with the sleeve end of the chain replaced by the
engaged dog teeth (:class:`BackTaperSleeve` in place of a synchronizer).
Local coordinates run from the engaged position (``x_s = 0``) towards neutral
(``x_s = lift``); the groove rises over the disengaging segment of the drum
with its motion law and then dwells in neutral until the next stroke begins.
Time 0 is the start of the rise; the clutch command came ``lead`` earlier.

Phases:

held
    the back-tapered flanks carry the dog torque ``T(t)`` (the clutch ramp of
    :mod:`exu_synchro.physics.clutch` times the gear's ratio) and hold the
    sleeve (``x_s = const``) while the fork pulls less than the pull-out force
    ``F = 2 T / d_m tan(phi + rho)`` (:mod:`exu_synchro.physics.back_taper`);
    the sleeve is released when the fork force reaches it (with no torque:
    at once);
pulling_out
    the sleeve slides out against the flank force ``F(t)`` (it sticks again if
    it stops); out of gear once it has withdrawn the loaded flank length (the
    depth it was pushed past the tooth roofs);
neutral_travel
    the teeth are clear; a spring-ball detent (force well
    ``-c F_d u (1 - u^2)``, ``u = d / w``, for ``|d| < w`` about neutral, 0
    beyond, peak ``F_d``) catches the sleeve; the stroke ends when the next stroke's rise begins.

A stroke still in gear when it should end fails with the reason (the fork
cannot pull the sleeve out while the torque is above the release torque).

Simplified (also in docs/barrel_cam.md): the flank force acts axially only
(the wedge's rotation of the sleeve against the gear goes into the
driveline); one friction coefficient for sticking and sliding; the detent is
a potential well on the sleeve alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..physics import back_taper
from ..physics.clutch import ClutchRamp
from ..physics.operations import ARRAY_OPS, SCALAR_OPS
from .gearshift import gearshift_outputs
from .gearshift_parts import GearshiftParts
from .phases import CompiledForce, Constraint, Event, OutputSeries, Phase, PhaseModel, TimeLoad, hold, once_per_history

__all__ = ["DisengagementStage", "BackTaperSleeve", "build_disengagement_model", "flank_outputs", "REPORT_PHASES"]

#: peak factor of the detent well u (1 - u^2), whose maximum is 2 / (3 sqrt 3)
_DETENT_SHAPE = 1.5 * math.sqrt(3.0)
#: engine phase -> what the timeline calls it
REPORT_PHASES = {"held": "in gear", "pulling_out": "pull-out", "neutral_travel": "neutral"}


@dataclass(frozen=True)
class DisengagementStage:
    """What a disengaging stroke needs besides its gearshift case (SI).

    Parameters
    ----------
    clutch : ClutchRamp
    lead : float
        Time from the clutch command to the start of the rise [s].
    gear_ratio : float
        Ratio of the engaged gear: the dog teeth carry the clutch torque times it.
    mean_diameter : float
        Diameter at which the dog flanks carry the torque [m].
    back_taper_angle, flank_friction : float
        ``phi`` [rad] and ``mu`` of the loaded flanks.
    flank_length : float
        Axial length of the loaded flank contact [m]: the sleeve is out of gear past it.
    neutral : float
        Neutral position in local coordinates [m] (the stroke's lift).
    detent_force, detent_half_width : float
        Peak force [N] and half width [m] of the neutral detent.
    end_time : float
        Local time at which the stroke ends (the next stroke's rise begins) [s].
    """

    clutch: ClutchRamp
    lead: float
    gear_ratio: float
    mean_diameter: float
    back_taper_angle: float
    flank_friction: float
    flank_length: float
    neutral: float
    detent_force: float
    detent_half_width: float
    end_time: float

    def dog_torque(self, t):
        """Torque on the dog teeth [N m] at local time ``t`` (floats or arrays)."""
        return self.gear_ratio * self.clutch.opening(np.asarray(t, dtype=float) + self.lead)

    @cached_property
    def _pull_out_ramp(self) -> tuple:
        """Knots ``(times, forces)`` of the pull-out force over local time.

        The clutch torque is linear between the command and the open clutch
        (:class:`~exu_synchro.physics.clutch.ClutchRamp`) and the back-taper force
        linear in the torque, so two knots give the force exactly (tested
        against the closed form); the events and forces of every step read it
        by plain arithmetic instead of the ramp's and the closed form's array
        code (measured: 0.3 s of a 1.8 s stroke).
        """
        times = (-self.lead, self.clutch.opening_time - self.lead)
        forces = back_taper.pull_out_force(
            self.dog_torque(np.array(times)), self.mean_diameter, self.back_taper_angle, self.flank_friction
        )
        return times, tuple(float(force) for force in forces)

    def pull_out_force(self, t):
        """Axial force [N] that frees the sleeve at local time ``t`` (from the clutch command on): the back-taper
        closed form (floats or arrays)."""
        return self.pull_out_law(t, SCALAR_OPS if isinstance(t, float) else ARRAY_OPS)

    def pull_out_law(self, t, ops):
        """:meth:`pull_out_force` in the operations ``ops`` (floats, arrays or Exudyn's symbolic time): the force
        from the two knots of its ramp, held before and after them."""
        (start, end), (initial, final) = self._pull_out_ramp
        if end <= start:  # a clutch already open: no ramp
            return final
        return initial + (final - initial) * ops.minimum(ops.maximum((t - start) / (end - start), 0.0), 1.0)

    def detent_law(self, q, v, ops=None):
        """Detent force on the sleeve [N] from its local position ``q[0]``: a CompiledForce law.

        ``F = -c F_d u (1 - u^2)`` for ``|u| < 1``, 0 beyond, ``u = (x_s - neutral) / w``;
        ``c = 3 sqrt(3) / 2`` makes the peak ``F_d`` (at ``|u| = 1 / sqrt(3)``).
        """
        maximum = np.maximum if ops is None else ops.maximum
        u = (q[0] - self.neutral) / self.detent_half_width
        return (-_DETENT_SHAPE * self.detent_force * u * maximum(1.0 - u * u, 0.0),)


class BackTaperSleeve:
    """The sleeve end of a disengaging stroke: engaged back-tapered dog teeth, then the neutral detent.

    Takes the place of the synchronizer in :class:`GearshiftParts` (one
    coordinate after the pin, ``x_s``; no gear coordinate).
    """

    initial_phase = "held"
    report_phases = REPORT_PHASES
    #: the power and cone-torque laws also take stacked samples (columns of a history)
    stacked_laws = True
    coordinate_names = ("x_s",)

    def __init__(self, case, parts, stage: DisengagementStage):
        self.parts = parts
        self.stage = stage
        self.end = parts.n_pin + 1

    def relative_angle_coefficients(self):
        """No gear coordinate: the gear is held by the engaged teeth."""
        return {}

    @property
    def meshing_masses(self):
        return self.parts.case.fork.mass, self.parts.gear_inertia

    def add_masses(self, mass):
        """No coordinate of its own."""

    def compiled_forces(self) -> tuple:
        """The detent as a compiled force of the neutral travel."""
        return (CompiledForce((self.parts.xs,), self.stage.detent_law, ("neutral_travel",), "detent"),)

    def time_loads(self) -> tuple:
        """The loaded flanks' resistance while pulling out, ``-F_pull(t)`` on the sleeve: a time load (its power
        is booked as ``back_taper_flanks``)."""
        return (
            TimeLoad(
                self.parts.xs,
                lambda t, ops: -self.stage.pull_out_law(t, ops),
                ("pulling_out",),
                "back_taper_flanks",
            ),
        )

    def applies_forces(self, phase: str) -> bool:
        """Nothing in any phase: the pull-out force is a time load, the detent a compiled force."""
        return False

    def phase_laws(self, phase: str):
        """None: no phase force (:meth:`applies_forces`)."""
        return None

    def force(self, phase: str, t: float, q, v) -> np.ndarray:
        """No phase force (:meth:`time_loads`, :meth:`compiled_forces`)."""
        return np.zeros(self.parts.size)

    def add_jacobian(self, phase: str, t: float, q, v, d_q, d_v):
        """Nothing: no phase force."""

    def powers(self, phase: str, t: float, q, v) -> dict[str, float]:
        """None of its own: the integrators book the time load's and the detent's."""
        return {}

    def cone_torque_on_gear(self, phase: str, t: float, q, v) -> float:
        """No cone in this stroke."""
        return 0.0

    def phases(self, force_function, jacobian_function) -> dict:
        """The three phases of the module docstring."""
        parts, stage, xs = self.parts, self.stage, self.parts.xs
        failure = Event(
            "stroke over in gear",
            lambda s: s.t - stage.end_time,
            None,
            failure="the sleeve is still in gear when the next stroke should begin: the fork cannot pull it out "
            "against the back-taper while the dog torque is above the release torque (open the clutch sooner, "
            "or a stiffer fork, a smaller back-taper angle)",
        )
        return {
            "held": Phase(
                "held",
                ("sleeve_held",),
                force_function("held"),
                (
                    Event(
                        "sleeve released",
                        lambda s: parts.fork_force(s.q, s.v) - stage.pull_out_force(s.t),
                        "pulling_out",
                    ),
                    failure,
                ),
                "held in gear by the back-tapered flanks",
                jacobian=jacobian_function("held"),
            ),
            "pulling_out": Phase(
                "pulling_out",
                (),
                force_function("pulling_out"),
                (
                    Event("out of gear", lambda s: s.q[xs] - stage.flank_length, "neutral_travel"),
                    Event("sleeve stuck", lambda s: -s.v[xs], "held", check_at_entry=False),
                    failure,
                ),
                "sliding out against the loaded flanks",
                jacobian=jacobian_function("pulling_out"),
            ),
            "neutral_travel": Phase(
                "neutral_travel",
                (),
                force_function("neutral_travel"),
                (Event("next stroke begins", lambda s: s.t - stage.end_time, None),),
                "teeth clear, towards the neutral detent",
                jacobian=jacobian_function("neutral_travel"),
            ),
        }


def flank_outputs(parts: GearshiftParts) -> tuple:
    """Loads of the drive and the return flank on every pin node [N]: the per-flank peaks and wear."""

    @once_per_history
    def loads(history):
        drive, back = parts.history_node_loads(history)
        return {"drive": np.maximum(drive, 0.0), "return": np.maximum(back, 0.0)}

    return tuple(
        OutputSeries(
            f"{which}_flank_node_loads",
            "N",
            lambda h, which=which: loads(h)[which],
            f"load of the {which} flank on every pin node, shape (N, all nodes); a flank damper's pull presses nothing",
        )
        for which in ("drive", "return")
    )


def build_disengagement_model(case, stage: DisengagementStage) -> PhaseModel:
    """The phase model of a disengaging stroke.

    Parameters
    ----------
    case : GearshiftCase
        The stroke's case (:meth:`~exu_synchro.cases.gear_change.GearChangeCase.stroke_case`):
        its cam is the disengaging rise.
    stage : DisengagementStage
    """
    parts = GearshiftParts(case, lambda case, parts: BackTaperSleeve(case, parts, stage))
    sleeve = parts.synchronizer
    force_function, jacobian_function = parts.phase_laws(None)
    held_row = np.zeros(parts.size)
    held_row[parts.xs] = 1.0
    constraints = {"sleeve_held": Constraint("sleeve_held", held_row, hold, "x_s = const (held by the dog teeth)")}
    mass, stiffness, damping = parts.matrices()
    outputs, values = gearshift_outputs(parts)
    return PhaseModel(
        coordinate_names=[f"pin_{i}" for i in range(parts.n_pin)] + list(sleeve.coordinate_names),
        mass_matrix=mass,
        initial_positions=np.zeros(parts.size),
        initial_velocities=np.zeros(parts.size),
        constraints=constraints,
        phases=sleeve.phases(force_function, jacobian_function),
        initial_phase=sleeve.initial_phase,
        end_time=stage.end_time + 10.0 * case.simulation.step_size,  # the last event ends it first
        stiffness_matrix=stiffness,
        damping_matrix=damping,
        contacts=parts.flank_contacts(),
        compiled_forces=sleeve.compiled_forces(),
        time_loads=sleeve.time_loads(),
        power_terms=lambda t, q, v, phase: parts.powers(phase, t, q, v),
        outputs=outputs + flank_outputs(parts),
        values=values,
        report_phases=REPORT_PHASES,
    )
