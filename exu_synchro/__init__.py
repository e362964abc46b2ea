"""Gearshift dynamics on Exudyn: cone synchronizer phases, cam-driven shifts, dog-teeth rebounds.

>>> from exu_synchro import load_case, simulate
>>> result = simulate(load_case("cases/generic_synchronizer.toml"))
>>> result.summary()["synchronization_time"]  # doctest: +SKIP

Layers, each importing only from those before it: ``units``, ``physics``,
``cases``, ``models``, ``solvers``, ``report``, ``results``, ``simulation``,
``comparison``, ``cli`` (docs/conventions.md).

The names below are imported on first use (PEP 562), so that ``import
exu_synchro`` and the command line's input checks do not pay for Exudyn,
scipy and matplotlib.
"""

import importlib

#: public name -> the module that defines it
_EXPORTS = {
    "load_case": ".cases",
    "CaseError": ".cases",
    "simulate": ".simulation",
    "SimulationError": ".solvers",
    "ShiftResult": ".results",
    "GearshiftResult": ".results",
    "PhaseInterval": ".results",
}

__all__ = ["load_case", "simulate", "CaseError", "SimulationError", "ShiftResult", "GearshiftResult", "PhaseInterval"]
__version__ = "0.1.0"


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name], __name__), name)
    globals()[name] = value  # found directly from now on
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
