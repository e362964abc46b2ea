"""Whole gear changes on a multi-groove barrel cam (kind ``gear_change``): the runner, its result, its figures.

A chained runner calls the integrators stroke by stroke, so it sits above
:mod:`exu_synchro.simulation` in the layers (docs/barrel_cam.md).
"""

from .result import GearChangeResult
from .runner import run_gear_change

__all__ = ["run_gear_change", "GearChangeResult"]
