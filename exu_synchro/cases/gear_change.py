"""Schema of ``kind = "gear_change"`` case files: whole gear changes on a multi-groove barrel cam (seed 003).

A case gives the drum (grooves of dwell and rise segments, the gear
positions; :mod:`cam_fem.barrel_cam` validates it), the sequence of gears to
run through (``[2, 3]`` one upshift, ``[1, 2, 3, 4, 5, 6]`` the whole run), the
clutch ramp, the back-taper of the dog teeth and the neutral detent; the pin,
fork, synchronizer and dog-teeth sections are those of a ``gearshift`` case
(:mod:`exu_synchro.cases.gearshift`), the same for every groove. Each stroke
of a change becomes a :class:`~exu_synchro.cases.gearshift.GearshiftCase`
whose cam is the stroke's rise (:meth:`GearChangeCase.stroke_case`), so the
engagement runs the shift model unchanged.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal

from pydantic import Field, ValidationError, field_validator, model_validator

from cam_fem import barrel_cam

from ..physics.gearbox import Gearbox
from .base import CaseModel
from .gearshift import DetailedSynchronizer, DogTeeth, Fork, GearshiftCase, Pin, SimpleSynchronizer
from .limits import CaseName, Description, GearNumber, LubricatedFriction, VehicleSpeedKmh, bounded
from .sections import CamSimulation, ContactStepMs, check_contact_step

__all__ = ["GearChangeCase", "DrumSection"]

_RISE_LAWS = Literal[barrel_cam.SYMMETRIC_LAWS]
#: a segment's law: a dwell, a rise with the drum's ``rise_law``, or a rise with a law of its own
_SEGMENT_LAWS = Literal[("dwell", "rise", *barrel_cam.SYMMETRIC_LAWS)]


#: a segment as a case file writes it: "dwell 10 deg", "rise 27 deg to neutral", "cycloidal 27 deg to 2"
_SEGMENT_TEXT = re.compile(r"^\s*([a-z_0-9]+)\s+([0-9]+(?:\.[0-9]*)?)\s*deg(?:\s+to\s+(neutral|[0-9]+))?\s*$")


def _segment_data(text):
    """The table of one segment from its text (anything else is left to the schema to refuse)."""
    if not isinstance(text, str):
        return text
    match = _SEGMENT_TEXT.match(text)
    if match is None:
        raise ValueError(
            f"cannot read the segment {text!r}: write 'dwell 10 deg', 'rise 27 deg to neutral' or "
            "'cycloidal 27 deg to 2' (a law, the angle in degrees, and for a rise the gear it ends in)"
        )
    law, angle, to = match.groups()
    data = {"law": law, "angle_deg": float(angle)}
    if to is not None:
        data["to_gear"] = 0 if to == "neutral" else int(to)
    return data


class DrumSegment(CaseModel):
    """A dwell, or a rise (the drum's ``rise_law`` or a law named here) to ``to_gear`` (0: neutral).

    A case file writes a segment as one string, ``"<law> <angle> deg [to <gear or neutral>]"``.
    """

    law: _SEGMENT_LAWS
    angle_deg: bounded(0.1, 360.0, "deg", "a segment spans part of the drum's turn")
    to_gear: bounded(0, 6, "", "0 is neutral, else one of the groove's gears", integer=True) | None = None


class DrumGroove(CaseModel):
    """One groove: its sleeve's two gears (at -lift and +lift), the lift, where it starts, its segments."""

    name: CaseName
    gears: Annotated[list[GearNumber], Field(min_length=2, max_length=2)]
    lift_mm: bounded(1.0, 50.0, "mm", "sleeve travel neutral -> engaged: 8-10 mm in cars, up to 25 mm in trucks")
    start_gear: bounded(0, 6, "", "0 is neutral", integer=True)
    segments: Annotated[list[DrumSegment], Field(min_length=1, max_length=64)]

    @field_validator("segments", mode="before")
    @classmethod
    def _read_segments(cls, value):
        return [_segment_data(item) for item in value] if isinstance(value, list) else value


class DrumSection(CaseModel):
    """The barrel cam: its grooves, the gear positions, its radius, speed, groove friction and rise law.

    A segment with ``law = "rise"`` rises with ``rise_law`` (a variant of a drum
    changes its law in one line).
    """

    rise_law: _RISE_LAWS
    radius_mm: bounded(5.0, 300.0, "mm", "barrel cams of 20-200 mm diameter")
    speed_rpm: bounded(1.0, 5000.0, "rpm", "barrel cams turn part of a turn in 0.05-1 s: 10-1000 rpm")
    groove_friction: LubricatedFriction
    gear_angles_deg: Annotated[list[bounded(0.0, 360.0, "deg", "a position on the drum's turn")], Field(max_length=6)]
    grooves: Annotated[list[DrumGroove], Field(min_length=1, max_length=6)]

    @model_validator(mode="after")
    def _valid_drum(self):
        try:
            _ = self.drum  # building it validates it
        except barrel_cam.DrumError as error:
            field = error.field.replace("gear_angles", "gear_angles_deg", 1)
            raise ValueError(f"{field}: {error.reason} (at cam angle {math.degrees(error.angle):.2f} deg)") from None
        return self

    @property
    def drum(self) -> barrel_cam.Drum:
        """The validated :class:`cam_fem.barrel_cam.Drum` (SI)."""
        grooves = [
            barrel_cam.Groove(
                groove.name,
                tuple(groove.gears),
                groove.lift,
                groove.start_gear,
                tuple(
                    barrel_cam.Segment(
                        self.rise_law if s.law == "rise" else s.law, math.radians(s.angle_deg), s.to_gear
                    )
                    for s in groove.segments
                ),
            )
            for groove in self.grooves
        ]
        return barrel_cam.Drum(grooves, [math.radians(angle) for angle in self.gear_angles_deg])


class GearChangeGearbox(CaseModel):
    """The seed-003 gearbox and the vehicle speed of each change (held through the change)."""

    preset: Literal["seed003"]
    vehicle_speeds_kmh: Annotated[list[VehicleSpeedKmh], Field(min_length=1, max_length=11)]
    wheel_radius_m: bounded(0.15, 0.8, "m", "rolling radii of small cars (0.25 m) to heavy trucks (0.55 m)")


class Clutch(CaseModel):
    """The clutch torque ramps (:class:`~exu_synchro.physics.clutch.ClutchRamp`) and when the cam starts."""

    engine_torque_Nm: bounded(0.0, 2000.0, "N m", "car engines deliver 50-500 N m")
    opening_time_ms: bounded(0.0, 1000.0, "ms", "a robotized clutch opens in 20-200 ms (0: already open)")
    closing_time_ms: bounded(1.0, 2000.0, "ms", "and closes in 50-500 ms")
    cam_start_ms: bounded(0.0, 1000.0, "ms", "the cam starts with the clutch command or a little later")


class BackTaper(CaseModel):
    """The wedge of the dog flanks that holds an engaged sleeve under torque (seed 003, Fig. 7)."""

    angle_deg: bounded(0.0, 20.0, "deg", "back-taper of dog teeth: 0 (straight) to a few degrees")
    flank_friction: LubricatedFriction


class NeutralDetent(CaseModel):
    """The spring-ball detent that holds the sleeve in neutral: a force well of a peak force and a half width."""

    peak_force_N: bounded(0.0, 2000.0, "N", "shift detents hold with 20-300 N")
    half_width_mm: bounded(0.1, 10.0, "mm", "a detent groove of a few mm")


class Disengagement(CaseModel):
    """The steps of the disengaging strokes' fast path (the engaging strokes use ``simulation.step_size_ms``).

    The unloaded pin strikes its flanks across its backlash: ``contact_step_size_ms`` (optional) steps every
    change of flank contact state, ``step_size_ms`` the rest (:mod:`exu_synchro.solvers.contact_steps`;
    without a contact step, ``step_size_ms`` steps everything). With a contact step, the engaging stroke
    after a hand-over on the same sleeve (the pin still rattles) takes it too.
    """

    step_size_ms: bounded(1e-5, 1.0, "ms", "the fork mode of the unloaded pin (~60 Hz) needs steps below ~0.1 ms")
    contact_step_size_ms: ContactStepMs | None = None

    @model_validator(mode="after")
    def _contact_step_below_step(self):
        return check_contact_step(self)


class GearChangeCase(CaseModel):
    """A sequence of whole gear changes on a barrel cam (seed 003)."""

    kind: Literal["gear_change"]
    name: CaseName
    description: Description
    sequence: Annotated[list[GearNumber], Field(min_length=2, max_length=12)]
    gearbox: GearChangeGearbox
    drum: DrumSection
    clutch: Clutch
    back_taper: BackTaper
    detent: NeutralDetent
    disengagement: Disengagement
    pin: Pin
    fork: Fork
    synchronizer: SimpleSynchronizer | DetailedSynchronizer = Field(discriminator="fidelity")
    dog_teeth: DogTeeth
    simulation: CamSimulation

    @model_validator(mode="after")
    def _changes_run_on_the_drum(self):
        drum = self.drum.drum
        if len(self.gearbox.vehicle_speeds_kmh) != len(self.changes):
            raise ValueError(
                f"gearbox.vehicle_speeds_kmh: one vehicle speed per change ({len(self.changes)} in the sequence), "
                f"not {len(self.gearbox.vehicle_speeds_kmh)}"
            )
        for index, (old, new) in enumerate(self.changes):
            try:
                strokes = drum.strokes(old, new)
            except ValueError as error:
                raise ValueError(f"sequence.{index + 1}: {error}") from None
            for stroke in strokes:
                try:
                    self.stroke_case(index, stroke)
                except ValidationError as error:
                    first = error.errors()[0]
                    where = ".".join(str(part) for part in first["loc"])
                    raise ValueError(
                        f"sequence.{index + 1}: the stroke {old}->{new} of groove "
                        f"{self.drum.grooves[stroke.groove].name!r} is no valid shift: {where}: {first['msg']}"
                    ) from None
        return self

    @property
    def changes(self) -> list[tuple[int, int]]:
        """The gear changes of the sequence, ``(from, to)`` in order."""
        return list(zip(self.sequence[:-1], self.sequence[1:]))

    def stroke_case(self, change: int, stroke: barrel_cam.Stroke) -> GearshiftCase:
        """The gearshift case of one stroke of the ``change``-th change: its rise as the cam, the rest of this case.

        The engaging stroke is exactly a seed-003 engagement (``gearshift`` kind);
        the disengaging stroke uses its pin, fork and groove the same way
        (:mod:`exu_synchro.models.disengagement`).
        """
        from_gear, to_gear = self.changes[change]
        groove = self.drum.grooves[stroke.groove]
        segment = groove.segments[stroke.rise.segment]
        data = {
            "kind": "gearshift",
            "name": f"{self.name}_{from_gear}to{to_gear}_{groove.name}",
            "description": f"{self.description}: stroke {stroke.from_gear}->{stroke.to_gear} of groove {groove.name}",
            "gearbox": {
                "preset": self.gearbox.preset,
                "from_gear": from_gear,
                "to_gear": to_gear,
                "vehicle_speed_kmh": self.gearbox.vehicle_speeds_kmh[change],
                "wheel_radius_m": self.gearbox.wheel_radius_m,
            },
            "cam": {
                "motion_law": stroke.law.name,
                "lift_mm": groove.lift_mm,
                "rise_angle_deg": segment.angle_deg,
                "speed_rpm": self.drum.speed_rpm,
                "radius_mm": self.drum.radius_mm,
                "groove_friction": self.drum.groove_friction,
            },
            "pin": self.pin,
            "fork": self.fork,
            "synchronizer": self.synchronizer,
            "dog_teeth": self.dog_teeth,
            "simulation": self.simulation,
        }
        case = GearshiftCase.model_validate(data)
        case._source = self._source
        return case

    def loaded_flank_length(self, lift: float) -> float:
        """Axial depth [m] a sleeve engaged by ``lift`` sits past the tooth roofs: its loaded dog flanks' length.

        The lift less the travel to mesh (the same travel :class:`GearshiftCase` checks against the lift).
        """
        sync = self.synchronizer
        if sync.fidelity == "simple":
            before_teeth = sync.free_travel + self.dog_teeth.gap_to_teeth
        else:
            before_teeth = sync.travel_to_cone_contact + sync.blocker.clearance_to_engaging_teeth
        return lift - before_teeth - self.dog_teeth.roof_depth

    def dog_torque(self, gear: int) -> float:
        """Torque [N m] the dog teeth of ``gear`` carry at the engine torque: times the gear's ratio."""
        return self.clutch.engine_torque * Gearbox.seed003().ratio(gear)
