"""Gearshift dynamics on Exudyn: cone synchronizer phases, cam-driven shifts, dog-teeth rebounds.

>>> from exu_synchro import load_case, simulate
>>> result = simulate(load_case("cases/generic_synchronizer.toml"))
>>> result.summary()["synchronization_time"]  # doctest: +SKIP

Layers, each importing only from those before it: ``lazy``, ``units``,
``physics``, ``cases``, ``models``, ``solvers``, ``report``, ``results``,
``simulation``, ``gear_change``, ``reference``, ``comparison``, ``studies``,
``cli`` (docs/conventions.md).

The names below are imported on first use (PEP 562), so that ``import
exu_synchro`` and the command line's input checks do not pay for Exudyn,
scipy and matplotlib.
"""

from .lazy import lazy_exports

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


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
