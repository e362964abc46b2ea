"""The clutch of a gear change as a torque ramp: the driveline torque decays, and returns once in gear.

A robotized gear change opens the clutch before the old sleeve is pulled out
and closes it once the new gear is engaged (Pennestrì et al. 2004, seed 003:
the shift time is the torque gap the driver feels). Here the clutch is the
torque it transmits, the engine torque ``T_0`` before the change, falling
linearly to zero over the opening time and, once the new gear is in, rising
linearly back over the closing time::

    T(t) = T_0 max(0, 1 - t / t_open)            (opening, t from the shift command)
    T(t) = T_0 min(1, (t - t_in) / t_close)      (closing, from the moment the new gear is in)

An opening time of zero is a clutch already open at the command.

Simplified: the ramp is the clutch's torque capacity imposed as the
transmitted torque (a controlled actuator releasing a slipping clutch); the
inertia torque of the input shaft as it slows (the clutch open, the dog teeth
still loaded) and the engine's own response are left out. The dog teeth of
the engaged gear carry the clutch torque times that gear's ratio.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ClutchRamp"]


@dataclass(frozen=True)
class ClutchRamp:
    """Linear opening and closing ramps of the clutch torque.

    Parameters
    ----------
    torque : float
        Engine (clutch) torque before the change and after it [N m].
    opening_time, closing_time : float
        Durations of the ramps [s] (opening 0: open at the command; closing > 0).
    """

    torque: float
    opening_time: float
    closing_time: float

    def __post_init__(self):
        if self.opening_time < 0.0 or self.closing_time <= 0.0 or self.torque < 0.0:
            raise ValueError("a clutch ramp needs torque >= 0, opening_time >= 0 and closing_time > 0")

    def opening(self, t):
        """Transmitted torque [N m] at ``t`` [s] after the shift command (floats or arrays)."""
        t = np.asarray(t, dtype=float)
        if self.opening_time == 0.0:
            fraction = (t < 0.0).astype(float)
        else:
            fraction = np.clip(1.0 - t / self.opening_time, 0.0, 1.0)
        value = self.torque * fraction
        return float(value) if value.ndim == 0 else value

    def closing(self, t, in_gear: float):
        """Transmitted torque [N m] at ``t`` once the new gear is in at ``in_gear`` [s]."""
        fraction = (np.asarray(t, dtype=float) - in_gear) / self.closing_time
        value = self.torque * np.clip(fraction, 0.0, 1.0)
        return float(value) if np.ndim(value) == 0 else value
