"""The names of the common performance measures of synchronizer concepts, which study files may name.

Seed 000 (the CLF synchronizer report) weighs synchronizer designs by shift
time, friction work, peak shift force and second-bump magnitude; seed 001 (the
self-energizing synchronizer article) adds the time synchronization integral,
seed 002 (the Harpoon-Shift article) the driveline torque and its vibration.
How each concept's result gives them is :mod:`exu_synchro.results.measures`.
"""

__all__ = ["MEASURES"]

#: name -> (unit, meaning); every measure is minimized
MEASURES = {
    "shift_time": ("s", "from the shift command to the end of engagement"),
    "synchronization_time": ("s", "from the shift command to matched speeds"),
    "friction_work": ("J", "energy dissipated in the synchronizer's friction and contacts"),
    "specific_friction_work": ("J/mm^2", "friction work per unit of friction area"),
    "peak_shift_force": ("N", "largest actuator force on the sleeve"),
    "shift_force_integral": ("N s", "integral of the shift force over the synchronization"),
    "second_bump": ("N", "largest sleeve force after the speeds are matched (through ring and gear teeth)"),
    "peak_driveline_torque": ("N m", "largest torque in the driveline couplings"),
    "driveline_torque_vibration": ("N m", "peak-to-peak torque oscillation after engagement"),
}
