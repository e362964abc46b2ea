"""Case files: the one validator (pydantic schemas per kind), units by key suffix, SI at the boundary."""

from .base import CaseError, CaseModel
from .duty_cycle import DutyCycle, ScheduledShift, shift_case_data
from .gearshift import GearshiftCase
from .loader import (
    MAX_EXTENDS_DEPTH,
    RENAMED,
    SCHEMAS,
    case_source,
    load_case,
    load_duty_cycle,
    parse_case,
    read_case_data,
)
from .overrides import OverrideError, apply_overrides
from .sections import ConeWedgingWarning
from .synchronizer import SynchronizerCase

__all__ = [
    "CaseError",
    "CaseModel",
    "load_case",
    "parse_case",
    "read_case_data",
    "case_source",
    "apply_overrides",
    "OverrideError",
    "MAX_EXTENDS_DEPTH",
    "SCHEMAS",
    "RENAMED",
    "SynchronizerCase",
    "GearshiftCase",
    "DutyCycle",
    "ScheduledShift",
    "load_duty_cycle",
    "shift_case_data",
    "ConeWedgingWarning",
]
