"""Schema of ``kind = "duty_cycle"`` files: a shift schedule with counts, applied to compared gearshift cases.

Every scheduled shift is simulated with the compared case's hardware and the
schedule's gears and vehicle speed (:func:`shift_case_data`); the comparison
sums the wear per engaged gear (:mod:`exu_synchro.results.wear`).
"""

from __future__ import annotations

import copy
from typing import Literal

from pydantic import Field, model_validator

from .base import CaseModel
from .limits import (
    MAX_DESCRIPTION_LENGTH,
    MAX_NAME_LENGTH,
    MAX_SCHEDULE_LINES,
    CaseName,
    Description,
    Label,
    bounded,
)
from .sections import GearChange

__all__ = ["ScheduledShift", "DutyCycle", "shift_case_data"]


class ScheduledShift(GearChange):
    """One line of the shift schedule: gears, vehicle speed and how often it happens."""

    count: bounded(1, 10**9, "", "shifts per counts basis (a car shifts about 1e6 times in its life)", integer=True)


class DutyCycle(CaseModel):
    """A shift schedule with counts (``kind = "duty_cycle"``); applied to each compared case."""

    kind: Literal["duty_cycle"]
    name: CaseName
    description: Description
    counts_basis: Label
    shift: list[ScheduledShift] = Field(min_length=1, max_length=MAX_SCHEDULE_LINES)

    @model_validator(mode="after")
    def _no_repeated_line(self):
        seen = {}
        for index, entry in enumerate(self.shift):
            key = (entry.from_gear, entry.to_gear, entry.vehicle_speed_kmh)
            if key in seen:
                raise ValueError(
                    f"shift.{index}: repeats shift {seen[key]} ({entry.label} at "
                    f"{entry.vehicle_speed_kmh} km/h): add the counts into one line"
                )
            seen[key] = index
        return self


def shift_case_data(base: dict, shift: ScheduledShift) -> dict:
    """The TOML data of ``base`` (a gearshift case) with the gears and speed of a scheduled shift.

    The shift's name and description get the shift appended, the base's cut so that they
    stay within the limits of a case (:mod:`~exu_synchro.cases.limits`).
    """
    data = copy.deepcopy(base)
    name_tail = f"@{shift.from_gear}to{shift.to_gear}_{shift.vehicle_speed_kmh:g}kmh"
    data["name"] = base["name"][: MAX_NAME_LENGTH - len(name_tail)] + name_tail
    description_tail = f" [duty cycle: {shift.label} at {shift.vehicle_speed_kmh:g} km/h]"
    data["description"] = (
        base.get("description", "")[: MAX_DESCRIPTION_LENGTH - len(description_tail)] + description_tail
    )
    data["gearbox"].update(from_gear=shift.from_gear, to_gear=shift.to_gear, vehicle_speed_kmh=shift.vehicle_speed_kmh)
    return data
