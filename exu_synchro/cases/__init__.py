"""Case files: the one validator (pydantic schemas per kind), units by key suffix, SI at the boundary.

The names below are imported on first use (PEP 562): validating a case imports
the schema of its own kind only (:data:`~exu_synchro.cases.loader.SCHEMAS`).
"""

import importlib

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


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name], __name__), name)
    globals()[name] = value  # found directly from now on
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
