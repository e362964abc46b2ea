"""The dog-teeth meshing phases of a robotized shift (seed 003, phase III), shared by both synchronizer fidelities.

III
    free flight between strikes: the sleeve moves, its dog teeth strike the
    gear's roof flanks; each strike is the impulse of seed eqs. 22-23
    (:func:`exu_synchro.physics.dog_teeth.rebound`), located in time;
III_slide_right, III_slide_left
    a strike too slow to rebound turns into sliding along the flank (a
    constraint) until the flank lets go;

the shift is complete when the sleeve tips are a roof depth inside the gap.
Every strike is logged in the history's event log with its approach speed.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..physics import dog_teeth
from .phases import Constraint, Event, Phase, hold

__all__ = ["MeshingState", "meshing_phases", "add_cam_failures", "initial_tooth_offset", "STRIKE"]

_STICK_SPEED_M_S = 1e-3  # a strike slower than this becomes sliding along the flank
#: name of the strike event in the phase log and the event log
STRIKE = "dog-teeth strike"


@dataclass(slots=True)
class MeshingState:
    """What a run of the meshing phases remembers: strikes so far, where the tips meet, the tooth offset.

    Attributes
    ----------
    impacts : int
        Dog-teeth strikes so far (a clash is more than ``dog_teeth.max_impacts``).
    tip_plane : float or None
        Sleeve position [m] at which the sleeve tips reach the gear's tip plane;
        set by the synchronizer's phases before ``III`` is entered.
    tooth_offset : float or None
        Circumferential offset [m] of the sleeve tip from the nearest gear tip,
        drawn on the first entry of ``III`` (relative to the gear angle then).
    """

    impacts: int = 0
    tip_plane: float | None = None
    tooth_offset: float | None = None


def initial_tooth_offset(case, pitch: float) -> float:
    """Offset [m] of the sleeve tip from the nearest gear tip on the first entry of ``III`` (``initial_offset``)."""
    teeth = case.dog_teeth
    if teeth.initial_offset == "face_to_face":
        return 1e-4 * pitch  # the seed's worst case: tips meet, the strike goes to one flank
    if teeth.initial_offset == "given":
        return teeth.offset_fraction * pitch
    return float(np.random.default_rng(teeth.random_seed).uniform(0.0, pitch))


def meshing_phases(parts, marks: MeshingState, force_function, jacobian_function, rise_over):
    """The dog-teeth meshing phases shared by both synchronizer fidelities.

    Returns ``(constraints, phases)``: the two flank-sliding constraints and the
    phases ``III`` (free flight between strikes), ``III_slide_right`` and
    ``III_slide_left``. ``marks.tip_plane`` (sleeve position at which the
    tips meet) must be set before ``III`` is entered; the tooth offset is drawn
    on the first entry. ``force_function(phase)`` and ``jacobian_function(phase)``
    give the phase laws; ``rise_over(state)`` rises through zero when the cam
    rise ends.
    """
    case, teeth = parts.case, parts.case.dog_teeth
    xs = parts.xs
    roof = parts.teeth.roof_depth_m
    axial_mass, gear_inertia = parts.synchronizer.meshing_masses
    constraints = {
        "right_flank": Constraint(
            "right_flank", parts.flank_rows["right"], hold, "a tan(beta) - e = 0 (sliding on a flank)"
        ),
        "left_flank": Constraint("left_flank", parts.flank_rows["left"], hold, "a tan(beta) - (pitch - e) = 0"),
    }

    def strike(flank: str):
        """Impulse of seed eqs. 22-23 on the struck flank; slow strikes slide instead."""
        sign = -1.0 if flank == "right" else 1.0  # push direction of the gear in terms of psi

        def action(state):
            marks.impacts += 1
            result = dog_teeth.rebound(
                axial_mass,
                gear_inertia,
                parts.teeth.impact_radius_m,
                parts.teeth.flank_angle_rad,
                teeth.restitution,
                float(state.v[xs]),
                sign * float(parts.relative_gear_speed(state.v)),
            )
            record = {"time": state.t, "relative_speed": result.approach_speed_m_s, "flank": flank}
            if result.plastic_limit or result.separation_speed_m_s < _STICK_SPEED_M_S:
                return state.v, f"III_slide_{flank}", record  # the constraint takes the normal velocity out
            return (
                parts.synchronizer.strike_velocities(
                    state.v, result.sleeve_speed_after_m_s, sign * result.gear_speed_after_rad_s
                ),
                "III",
                record,
            )

        return action

    def contact_onset(flank: str):
        """Compliant teeth: log a strike when a flank penetration begins (no velocity jump)."""

        def action(state):
            marks.impacts += 1
            _, rates = parts.tooth_contact_forces(state.q, state.v, marks)
            speed = rates[0 if flank == "right" else 1]
            return state.v, "III", {"time": state.t, "relative_speed": float(speed), "flank": flank}

        return action

    def meshed(state):
        return parts.tooth_penetrations(state.q, marks)[0] - roof

    def too_many_impacts(state):
        return marks.impacts - teeth.max_impacts - 0.5

    def on_entry(state):
        if marks.tooth_offset is None:
            angle = float(state.q @ parts.relative_angle_row)
            marks.tooth_offset = initial_tooth_offset(case, parts.teeth.pitch_m) + parts.teeth.impact_radius_m * angle

    clash = Event(
        "tooth clash",
        too_many_impacts,
        None,
        failure=f"tooth clash: more than {teeth.max_impacts} "
        "dog-teeth strikes without meshing (restitution too high or the push too weak)",
    )
    not_meshed = Event(
        "cam rise ended before meshing",
        rise_over,
        None,
        failure="meshing did not complete within the cam rise (lift too small or the push too weak)",
    )
    meshing_events = (Event("meshed", meshed, None), not_meshed, clash)

    def strike_function(state):
        # max of the two flank penetrations, a tan(beta) - min(e, pitch - e): continuous where the
        # offset e wraps round a tip, so a tip passing between two steps cannot hide a strike
        return max(parts.tooth_penetrations(state.q, marks)[1:])

    def on_strike(state):
        _, right, left = parts.tooth_penetrations(state.q, marks)
        return actions["right" if right >= left else "left"](state)

    onset = contact_onset if parts.compliant_teeth else strike
    actions = {flank: onset(flank) for flank in ("right", "left")}
    strike_event = Event(STRIKE, strike_function, "III", check_at_entry=False, action=on_strike)

    def released(flank):
        return Event(f"{flank} flank lets go", lambda s: s.multipliers[f"{flank}_flank"], "III", check_at_entry=False)

    # a gear still turning against the sleeve rams it back up the roof: above the tip plane the
    # flank ends and the tooth is free again (the next tooth can strike: ratcheting)
    pushed_out = Event(
        "sleeve tip pushed back over the tip plane",
        lambda s: -parts.tooth_penetrations(s.q, marks)[0],
        "III",
        check_at_entry=False,
    )

    base = tuple(parts.synchronizer.meshing_constraints)
    phases = {
        "III": Phase(
            "III",
            base,
            force_function("III"),
            (strike_event,) + meshing_events,
            "meshing",
            on_entry=on_entry,
            jacobian=jacobian_function("III"),
            contact_gaps=parts.tooth_gaps(marks),
        ),
    }
    for flank in ("right", "left"):
        name = f"III_slide_{flank}"
        # the sliding sub-phases share the force law of III (report_phase names them III)
        phases[name] = Phase(
            name,
            base + (f"{flank}_flank",),
            force_function("III"),
            (released(flank), pushed_out) + meshing_events,
            "sliding on a flank",
            jacobian=jacobian_function("III"),
        )
    return constraints, phases


def add_cam_failures(phases: dict, parts) -> None:
    """Give every phase the cam drive's failure events (a motor-driven cam can stall in any phase)."""
    for name, phase in phases.items():
        phases[name] = dataclasses.replace(phase, events=phase.events + parts.cam.failure_events())
