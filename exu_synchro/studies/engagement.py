"""Where a sweep starts to engage: the minimum engagement speed of a grid study (seed 002 s.5.4, Fig. 25).

A Harpoon-Shift run either locks up or stops in the stage where the torque
springs held the guide ring (its summary's ``engaged``). A grid study that
varies the sleeve speed (``initial.sleeve_speed_rpm``) and one other factor
(the spring rate of the rig's specimens, an inertia, ...) maps where it
engages; per level of the other factor this module brackets the minimum
engagement speed difference ``dw_min``:

* ``lowest_engaged``: the lowest speed difference from which every higher one
  engaged;
* ``highest_not_engaged``: the level just below it (``None`` when the lowest
  level already engaged);
* ``estimate``: the middle of the bracket, with ``half_width`` its half width
  (the grid's resolution: refine the speed levels for a sharper threshold);
* ``monotonic``: false when a run above the threshold failed to engage again
  (an alignment effect: the prong may strike a block face at one speed and
  slip into the hole at the next).

Beside it the energy criterion of seed eqs. 1-3 from the runs' summaries
(``energy_criterion.*``, docs/harpoon_shift.md): the ideal
``theta_open sqrt(K_S / J_G)`` and the one with the face friction booked, and
the estimate's deviation from each. The speed difference is the sleeve speed
less the dog gear's (``initial.gear_speed_rpm``, of the case or a factor).
"""

from __future__ import annotations

import numpy as np

from ..cases.overrides import value_at
from .evaluators import point_case_data

__all__ = ["SPEED_FACTOR", "GEAR_SPEED", "engagement_thresholds"]

SPEED_FACTOR = "initial.sleeve_speed_rpm"
GEAR_SPEED = "initial.gear_speed_rpm"
#: summary column -> the name of its entry in a threshold
CRITERIA = {
    "energy_criterion.minimum_speed_difference_rpm": "energy_criterion_rpm",
    "energy_criterion.minimum_speed_difference_with_friction_rpm": "energy_criterion_with_friction_rpm",
}


def _gear_speed(spec, table, base_data) -> np.ndarray:
    if GEAR_SPEED in table:
        return table[GEAR_SPEED].to_numpy(float)
    data = point_case_data(base_data, spec.fixed, {})
    return np.full(len(table), float(value_at(data, GEAR_SPEED)))


def engagement_thresholds(spec, table, base_data) -> dict | None:
    """The engagement map's thresholds per level of the other factor, or ``None`` when the study has none.

    ``None`` unless the runs report ``engaged``, the study varies
    ``initial.sleeve_speed_rpm`` and exactly one other factor.

    Returns
    -------
    dict
        ``speed_factor``, ``factor`` (the other factor's key), ``levels``:
        per value of that factor the bracket of the module docstring, the
        energy criteria and the estimate's relative deviation from them, and
        ``points``: ``[factor value, speed difference rpm, engaged]`` per ok run.
    """
    if base_data is None or "engaged" not in table:
        return None
    varied = [f.key for f in spec.factor if table[f.key].nunique() > 1]
    others = [key for key in varied if key != SPEED_FACTOR]
    if SPEED_FACTOR not in varied or len(others) != 1:
        return None
    [factor] = others
    ok = table[table["status"] == "ok"].copy()
    ok["speed_difference_rpm"] = ok[SPEED_FACTOR].to_numpy(float) - _gear_speed(spec, ok, base_data)
    levels = []
    for value, group in ok.groupby(factor, sort=True):
        runs = group.sort_values("speed_difference_rpm")
        speeds = runs["speed_difference_rpm"].to_numpy(float)
        engaged = runs["engaged"].to_numpy(bool)
        entry = {"value": float(value), "runs": int(len(runs)), "monotonic": True}
        if engaged[-1]:
            # the top of the sweep engaged: walk down while the runs keep engaging
            first = len(engaged) - np.argmin(engaged[::-1]) if not engaged.all() else 0
            entry["lowest_engaged"] = float(speeds[first])
            entry["highest_not_engaged"] = float(speeds[first - 1]) if first > 0 else None
            entry["monotonic"] = not engaged[:first].any()
        else:
            entry["lowest_engaged"] = None
            entry["highest_not_engaged"] = float(speeds[-1])
        if entry["lowest_engaged"] is not None and entry["highest_not_engaged"] is not None:
            entry["estimate_rpm"] = 0.5 * (entry["lowest_engaged"] + entry["highest_not_engaged"])
            entry["half_width_rpm"] = 0.5 * (entry["lowest_engaged"] - entry["highest_not_engaged"])
        for column, name in CRITERIA.items():
            if column in runs:
                criterion = float(runs[column].iloc[0])
                entry[name] = criterion
                if "estimate_rpm" in entry:
                    entry[f"deviation_from_{name.removesuffix('_rpm')}"] = entry["estimate_rpm"] / criterion - 1.0
        levels.append(entry)
    points = [
        [float(value), float(speed), bool(engaged)]
        for value, speed, engaged in zip(ok[factor], ok["speed_difference_rpm"], ok["engaged"])
    ]
    return {"speed_factor": SPEED_FACTOR, "factor": factor, "levels": levels, "points": points}
