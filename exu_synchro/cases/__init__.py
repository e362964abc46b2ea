"""Case files: the one validator (pydantic schemas per kind), units by key suffix, SI at the boundary.

The names below are imported on first use (PEP 562): validating a case imports
the schema of its own kind only (:data:`~exu_synchro.cases.loader.SCHEMAS`).
"""

from ..lazy import lazy_exports

#: public name -> the module that defines it
_EXPORTS = {
    "CaseError": ".base",
    "CaseModel": ".base",
    "load_case": ".loader",
    "parse_case": ".loader",
    "read_case_data": ".loader",
    "case_source": ".loader",
    "load_duty_cycle": ".loader",
    "MAX_EXTENDS_DEPTH": ".loader",
    "SCHEMAS": ".loader",
    "RENAMED": ".loader",
    "apply_overrides": ".overrides",
    "OverrideError": ".overrides",
    "SynchronizerCase": ".synchronizer",
    "GearshiftCase": ".gearshift",
    "DutyCycle": ".duty_cycle",
    "ScheduledShift": ".duty_cycle",
    "shift_case_data": ".duty_cycle",
    "ConeWedgingWarning": ".sections",
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
