"""The barrel cam of a robotized gearbox as a design object: several grooves on one drum.

Pennestrì et al. 2004 (reference in :mod:`cam_fem`) describe the device: one
barrel cam with a groove per sleeve (three sleeves in a common six-speed car
gearbox), each groove shaped so that only one sleeve moves at a time; the cam
turns one way for every upshift and the other way for downshifts. Here a drum
is a set of :class:`Groove` s over a common cam-angle span; a groove is a
sequence of :class:`Segment` s, each a dwell or a rise with any symmetric
:mod:`cam_fem.motion_laws` law, and moves one sleeve between its three
positions: the lower gear at ``-lift``, neutral at 0, the higher gear at
``+lift``.

Validation (:class:`Drum` refuses a design with a :class:`DrumError` that
names the groove, the segment and the cam angle):

* a rise goes from a gear to neutral or from neutral to a gear (the sleeve
  always passes neutral on a dwell), and ends where the sleeve is not already;
* every groove spans the same cam angle;
* at no cam angle do two grooves rise (exactly one sleeve moves at a time);
* every gear position is a dwell of every groove, with the gear's sleeve in
  that gear and every other sleeve in neutral, and the gear positions grow
  with the gear number (the cam turns forward for every upshift).

Only the laws that read the same backwards are allowed (``y(1 - u) = 1 - y(u)``:
constant speed, harmonic, cycloidal, 3-4-5 polynomial, modified trapezoid):
a downshift runs the grooves backwards, and a reversed asymmetric rise (the
polynomial family) would be another law.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import motion_laws

__all__ = ["DWELL", "SYMMETRIC_LAWS", "DrumError", "Segment", "Groove", "Rise", "Stroke", "Drum"]

#: the law name of a dwell segment
DWELL = "dwell"
#: the motion laws a groove may rise with (each reads the same backwards, module docstring)
SYMMETRIC_LAWS = motion_laws.LAW_NAMES
#: angles closer than this are the same [rad] (round-off of degree sums)
_ANGLE_TOLERANCE = 1e-9


class DrumError(ValueError):
    """A drum design refused: ``field`` is the dotted path of the item (``grooves.1.segments.2``).

    ``str()`` is ``"<field>: <reason> (at cam angle <deg> deg)"``, the form a
    case schema turns into a one-line case error naming the field.
    """

    def __init__(self, field: str, angle: float, reason: str):
        self.field = field
        self.angle = float(angle)
        self.reason = reason
        super().__init__(f"{field}: {reason} (at cam angle {math.degrees(self.angle):.2f} deg)")


@dataclass(frozen=True)
class Segment:
    """One stretch of a groove: a dwell, or a rise with a motion law to a new sleeve position.

    Parameters
    ----------
    law : str
        :data:`DWELL` or one of :data:`SYMMETRIC_LAWS`.
    angle : float
        Cam angle the segment spans [rad] (> 0).
    to_gear : int or None
        A rise's end: 0 for neutral or one of the groove's two gears; ``None`` for a dwell.
    """

    law: str
    angle: float
    to_gear: int | None = None


@dataclass(frozen=True)
class Groove:
    """One groove: the sleeve of two gears (``gears[0]`` at ``-lift``, ``gears[1]`` at ``+lift``).

    Parameters
    ----------
    name : str
    gears : tuple of int
        The gear engaged at ``-lift`` and the one at ``+lift``.
    lift : float
        Sleeve travel from neutral to either gear [m].
    start_gear : int
        Where the sleeve is at cam angle 0 (0: neutral).
    segments : tuple of Segment
    """

    name: str
    gears: tuple
    lift: float
    start_gear: int
    segments: tuple

    def position_of(self, gear: int) -> float:
        """Sleeve position [m] in ``gear`` (0: neutral)."""
        if gear == 0:
            return 0.0
        return -self.lift if gear == self.gears[0] else self.lift


@dataclass(frozen=True)
class Rise:
    """A rise segment located on the drum: groove and segment index, angles, gears and the law.

    ``law`` is a :class:`cam_fem.motion_laws.MotionLaw` of lift ``|to - from|``
    over the segment's angle; ``direction`` is the sign of the sleeve's travel
    as the cam turns forward.
    """

    groove: int
    segment: int
    start: float
    end: float
    from_gear: int
    to_gear: int
    law: motion_laws.MotionLaw
    direction: float
    start_position: float


@dataclass(frozen=True)
class Stroke:
    """A rise as one gear change uses it: forward, or backwards when the cam reverses (a downshift).

    ``start`` is the cam angle where the sleeve begins to move, ``dwell_before``
    the cam travel from the old gear's position (or the previous stroke's end)
    to it [rad]; ``direction`` the sign of the sleeve's travel on the drum's
    axis; ``law`` the rise law (the same law backwards, :data:`SYMMETRIC_LAWS`).
    """

    rise: Rise
    start: float
    dwell_before: float
    from_gear: int
    to_gear: int
    direction: float

    @property
    def law(self) -> motion_laws.MotionLaw:
        return self.rise.law

    @property
    def groove(self) -> int:
        return self.rise.groove


class Drum:
    """A barrel cam with several grooves, validated on construction (module docstring).

    Parameters
    ----------
    grooves : sequence of Groove
    gear_angles : sequence of float
        Cam angle of the position of gear 1, 2, ... [rad].

    Raises
    ------
    DrumError
        Naming the groove (``grooves.<i>``), segment (``.segments.<j>``) or gear
        position (``gear_angles.<k>``) and the cam angle.
    """

    def __init__(self, grooves, gear_angles):
        self.grooves = tuple(grooves)
        self.gear_angles = tuple(float(angle) for angle in gear_angles)
        self.rises: list[Rise] = []
        self._check_grooves()
        self._check_one_sleeve_at_a_time()
        self._check_gear_positions()

    # -- validation --------------------------------------------------------------
    def _check_grooves(self):
        spans = []
        for g, groove in enumerate(self.grooves):
            if len(set(groove.gears)) != 2 or 0 in groove.gears:
                raise DrumError(f"grooves.{g}.gears", 0.0, "a groove moves one sleeve between two different gears")
            if groove.start_gear not in (0, *groove.gears):
                raise DrumError(f"grooves.{g}.start_gear", 0.0, f"must be 0 (neutral) or one of {list(groove.gears)}")
            angle, gear = 0.0, groove.start_gear
            for s, segment in enumerate(groove.segments):
                field = f"grooves.{g}.segments.{s}"
                if segment.law == DWELL:
                    if segment.to_gear is not None:
                        raise DrumError(field, angle, "a dwell moves no sleeve: remove to_gear")
                else:
                    self._check_rise(field, angle, groove, gear, segment)
                    start_position = groove.position_of(gear)
                    travel = groove.position_of(segment.to_gear) - start_position
                    law = motion_laws.by_name(segment.law, abs(travel), segment.angle)
                    self.rises.append(
                        Rise(
                            g, s, angle, angle + segment.angle, gear, segment.to_gear, law,
                            math.copysign(1.0, travel), start_position,
                        )
                    )  # fmt: skip
                    gear = segment.to_gear
                angle += segment.angle
            spans.append(angle)
        if not self.grooves:
            raise DrumError("grooves", 0.0, "a drum needs at least one groove")
        for g, span in enumerate(spans):
            if abs(span - spans[0]) > _ANGLE_TOLERANCE:
                last = len(self.grooves[g].segments) - 1
                raise DrumError(
                    f"grooves.{g}.segments.{last}",
                    span,
                    f"groove {self.grooves[g].name!r} ends at {math.degrees(span):.2f} deg, groove "
                    f"{self.grooves[0].name!r} at {math.degrees(spans[0]):.2f} deg: every groove spans the whole drum",
                )
        self.span = spans[0]

    @staticmethod
    def _check_rise(field, angle, groove, gear, segment):
        if segment.law not in SYMMETRIC_LAWS:
            raise DrumError(
                field,
                angle,
                f"law {segment.law!r}: a segment is {DWELL!r} or one of {', '.join(SYMMETRIC_LAWS)} (laws that "
                "read the same backwards, as the cam reverses for downshifts)",
            )
        if segment.to_gear not in (0, *groove.gears):
            raise DrumError(field, angle, f"to_gear must be 0 (neutral) or one of {list(groove.gears)}")
        if segment.to_gear == gear:
            raise DrumError(field, angle, f"the sleeve is already in {_gear_name(gear)}: a rise must move it")
        if gear != 0 and segment.to_gear != 0:
            raise DrumError(
                field, angle, f"a rise from {_gear_name(gear)} straight to {_gear_name(segment.to_gear)}: the sleeve "
                "must dwell in neutral between two gears",
            )  # fmt: skip

    def _check_one_sleeve_at_a_time(self):
        for later in self.rises:
            for earlier in self.rises:
                if earlier.groove >= later.groove:
                    continue
                overlap_start = max(earlier.start, later.start)
                if min(earlier.end, later.end) - overlap_start > _ANGLE_TOLERANCE:
                    raise DrumError(
                        f"grooves.{later.groove}.segments.{later.segment}",
                        overlap_start,
                        f"moves sleeve {self.grooves[later.groove].name!r} while groove {earlier.groove} "
                        f"({self.grooves[earlier.groove].name!r}, segment {earlier.segment}) moves its sleeve too: "
                        "only one sleeve may move at a time",
                    )

    def _check_gear_positions(self):
        gears = sorted(gear for groove in self.grooves for gear in groove.gears)
        if gears != list(range(1, len(gears) + 1)):
            raise DrumError("grooves", 0.0, f"the grooves' gears {gears} must be 1..n, each gear once")
        if len(self.gear_angles) != len(gears):
            raise DrumError(
                "gear_angles", 0.0, f"{len(self.gear_angles)} gear positions for {len(gears)} gears: one per gear"
            )
        for k, angle in enumerate(self.gear_angles):
            field = f"gear_angles.{k}"
            if not 0.0 <= angle <= self.span:
                raise DrumError(
                    field, angle, f"gear {k + 1} lies off the drum (0 to {math.degrees(self.span):.2f} deg)"
                )
            if k and angle <= self.gear_angles[k - 1]:
                raise DrumError(field, angle, "gear positions must grow with the gear number (upshifts turn forward)")
            for g, groove in enumerate(self.grooves):
                rise = self.rise_at(g, angle, closed=True)
                if rise is not None:
                    raise DrumError(
                        field,
                        angle,
                        f"gear {k + 1} lies on a rise of groove {g} ({groove.name!r}, segment {rise.segment}), not on "
                        "a dwell",
                    )
                expected = k + 1 if k + 1 in groove.gears else 0
                if self.gear_at(g, angle) != expected:
                    raise DrumError(
                        field,
                        angle,
                        f"in gear {k + 1} groove {g} ({groove.name!r}) holds its sleeve in "
                        f"{_gear_name(self.gear_at(g, angle))}, not in {_gear_name(expected)}",
                    )

    # -- queries -------------------------------------------------------------------
    def rise_at(self, groove: int, angle: float, closed: bool = False) -> Rise | None:
        """The rise of ``groove`` containing ``angle`` (open interval; ``closed`` counts its ends too)."""
        margin = -_ANGLE_TOLERANCE if closed else _ANGLE_TOLERANCE
        for rise in self.rises:
            if rise.groove == groove and rise.start + margin < angle < rise.end - margin:
                return rise
        return None

    def gear_at(self, groove: int, angle: float) -> int:
        """The gear (0: neutral) the sleeve of ``groove`` is in at ``angle``, outside its rises."""
        gear = self.grooves[groove].start_gear
        for rise in self.rises:
            if rise.groove == groove and rise.end <= angle + _ANGLE_TOLERANCE:
                gear = rise.to_gear
        return gear

    def kinematics(self, groove: int, angle):
        """Sleeve position ``s`` [m], ``ds/dtheta`` and ``d2s/dtheta2`` of ``groove`` at cam angles ``angle``."""
        angle = np.asarray(angle, dtype=float)
        position = np.full(angle.shape, self.grooves[groove].position_of(self.grooves[groove].start_gear))
        velocity, acceleration = np.zeros(angle.shape), np.zeros(angle.shape)
        for rise in self.rises:
            if rise.groove != groove:
                continue
            local = angle - rise.start
            lift, slope, curvature = rise.law.kinematics(local, motion_laws.ARRAY_OPS)
            started = angle >= rise.start
            position = np.where(started, rise.start_position + rise.direction * lift, position)
            velocity = velocity + rise.direction * slope
            acceleration = acceleration + rise.direction * curvature
        return position, velocity, acceleration

    def strokes(self, from_gear: int, to_gear: int) -> tuple[Stroke, Stroke]:
        """The two strokes of the change ``from_gear -> to_gear``: the old sleeve out, the new one in.

        The cam turns forward for an upshift and backwards for a downshift; the
        gears must be neighbours on the drum (one disengaging and one engaging
        rise between their positions).

        Raises
        ------
        ValueError
            If the gears are not neighbours or the rises between them are not
            "old sleeve to neutral, then new sleeve from neutral into the new gear".
        """
        if abs(to_gear - from_gear) != 1:
            raise ValueError(f"{from_gear}->{to_gear}: a gear change goes to a neighbouring gear on the drum")
        start, end = self.gear_angles[from_gear - 1], self.gear_angles[to_gear - 1]
        low, high = min(start, end), max(start, end)
        between = [rise for rise in self.rises if low < rise.start < high]
        forward = end > start
        between.sort(key=lambda rise: rise.start, reverse=not forward)
        wanted = [(from_gear, 0), (0, to_gear)]
        found = [(r.from_gear, r.to_gear) if forward else (r.to_gear, r.from_gear) for r in between]
        if found != wanted:
            raise ValueError(
                f"{from_gear}->{to_gear}: the grooves between the two gear positions move {found} (from, to), "
                f"not the old sleeve to neutral and then the new one into gear {to_gear}"
            )
        strokes, angle = [], start
        for rise in between:
            begin = rise.start if forward else rise.end
            strokes.append(
                Stroke(
                    rise,
                    begin,
                    abs(begin - angle),
                    rise.from_gear if forward else rise.to_gear,
                    rise.to_gear if forward else rise.from_gear,
                    rise.direction if forward else -rise.direction,
                )
            )
            angle = rise.end if forward else rise.start
        return strokes[0], strokes[1]


def _gear_name(gear: int) -> str:
    return "neutral" if gear == 0 else f"gear {gear}"
