"""The engineer's quantities of a run, pass/fail against targets, and the recommendation rule of the report.

Cone (both kinds)
    Friction area ``A = 2 pi R_m b`` (mean radius, face width ``b``: the
    case's ``cone.contact_length_mm`` or ``[report] cone_face_width_mm``).
    Specific friction work ``W / A`` [J/mm^2]; peak specific power
    ``max |T_c omega_slip| / A`` [W/mm^2] and the mean over the slip time
    ``t_s`` (the synchronization phase).
Temperature rise
    Flash temperature of the cone surface, a semi-infinite solid under the
    uniform heat flux ``q = eta W / (A t_s)`` for the slip time (Carslaw and
    Jaeger, *Conduction of Heat in Solids*, 1959, sec. 2.9):
    ``dT = 2 q sqrt(t_s / (pi k rho c))``; ``eta`` the share of the heat
    entering the cone, ``k rho c`` its thermal properties. The bulk of the
    ring warms far less; the oil between shifts is not modelled.
Wear and life
    Cone wear depth per shift ``h = K W / A`` with the energy wear
    coefficient ``K`` [mm^3/J] (worn volume proportional to friction work,
    Reye's hypothesis as in [Pennestri 2004] eq. 31); life ``h_lim / h``
    shifts of this kind to the wear limit ``h_lim``.
Recommendation
    Per weighted metric, a case's shortfall is its distance from the best
    value in fractions of the row's scale, zero within the row's tolerance;
    the score is the weighted sum, lowest wins among the cases that meet every
    target (all cases when none does, with a note).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .settings import ReportSettings

__all__ = [
    "QUANTITIES",
    "Quantity",
    "GEAR_CHANGE_WEIGHTS",
    "slip_speed",
    "friction_power",
    "engineering_quantities",
    "recommend",
    "passes",
]


@dataclass(frozen=True)
class Quantity:
    """An engineering quantity of the report: label, display unit, which way is better."""

    label: str
    unit: str
    better: str


QUANTITIES = {
    "peak_cam_torque": Quantity("peak cam torque (sizes the motor)", "N m", "lower"),
    "cone_specific_work": Quantity("cone specific friction work", "J/mm^2", "lower"),
    "cone_peak_specific_power": Quantity("cone peak specific friction power", "W/mm^2", "lower"),
    "cone_mean_specific_power": Quantity("cone mean specific friction power (slip time)", "W/mm^2", "lower"),
    "cone_temperature_rise": Quantity("cone flash temperature rise", "K", "lower"),
    "cone_wear_depth": Quantity("cone wear depth per shift", "um", "lower"),
    "cone_life_shifts": Quantity("cone life (shifts to the wear limit)", "shifts", "higher"),
}


#: the recommendation rule of whole gear changes when the report settings give no ``[report.weights]`` (the
#: default rule weighs a single stroke's metrics, which a gear change has not): the headlines of a change
GEAR_CHANGE_WEIGHTS = {
    "torque_gap": 1.0,
    "pull_out_force": 1.0,
    "peak_pin_force_in": 1.0,
    "peak_cam_torque": 1.0,
    "peak_flank_wear": 1.0,
}


def slip_speed(result) -> np.ndarray:
    """Speed of the gear relative to the sleeve [rad/s] (the synchronizer engineer's first plot)."""
    s = result.series
    if "gear_relative_speed" in s:
        return np.asarray(s["gear_relative_speed"], dtype=float)
    return np.asarray(s["omega_g"] - s["omega_s"], dtype=float)


def friction_power(result) -> np.ndarray:
    """Cone friction power ``|T_c omega_slip|`` [W]."""
    return np.abs(np.asarray(result.series["cone_torque"], dtype=float) * slip_speed(result))


def _cone(case):
    """The friction cone of a case (a gearshift's is its synchronizer's); None for a concept without one."""
    if case.kind == "gearshift":
        return case.synchronizer.cone
    return getattr(case, "cone", None)


def engineering_quantities(result, settings: ReportSettings) -> dict[str, float]:
    """The :data:`QUANTITIES` of one run in their display units (see the module docstring).

    A concept without a friction cone (the Harpoon-Shift) has none of the cone's quantities.
    """
    cone = _cone(result.case)
    out = _cone_quantities(result, cone, settings) if cone is not None and "cone_torque" in result.series else {}
    if "peak_cam_torque" in result.metrics:
        out["peak_cam_torque"] = float(result.metrics["peak_cam_torque"])
    return out


def _cone_quantities(result, cone, settings: ReportSettings) -> dict[str, float]:
    width_mm = cone.contact_length * 1e3 if hasattr(cone, "contact_length") else settings.cone_face_width_mm
    area_mm2 = 2.0 * math.pi * cone.mean_radius * 1e3 * width_mm
    work = float(result.metrics["friction_work"])
    slipping = next((p for p in result.phases if p.name in ("II", "2")), None)
    slip_time = slipping.duration if slipping is not None else float(result.metrics["synchronization_time"])
    power = friction_power(result)
    mean_flux = settings.heat_fraction * work / (area_mm2 * 1e-6 * slip_time) if slip_time > 0 else 0.0
    effusivity = settings.cone_conductivity_W_mK * settings.cone_density_kg_m3 * settings.cone_specific_heat_J_kgK
    depth_um = settings.cone_wear_coefficient_mm3_J * work / area_mm2 * 1e3
    return {
        "cone_specific_work": work / area_mm2,
        "cone_peak_specific_power": float(power.max()) / area_mm2,
        "cone_mean_specific_power": work / (area_mm2 * slip_time) if slip_time > 0 else 0.0,
        "cone_temperature_rise": 2.0 * mean_flux * math.sqrt(slip_time / (math.pi * effusivity)),
        "cone_wear_depth": depth_um,
        "cone_life_shifts": settings.cone_wear_limit_um / depth_um if depth_um > 0 else math.inf,
    }


def passes(value: float, limit: float, better: str) -> bool:
    """A value meets its target: at most the limit where lower is better, at least it where higher is."""
    return value <= limit if better == "lower" else value >= limit


def recommend(rows: list[dict], settings: ReportSettings) -> dict:
    """The recommendation rule on verdict-like rows (``metric``, ``better``, ``values``, ``tolerance_percent``).

    Returns
    -------
    dict
        ``scores`` (case -> weighted shortfall), ``failing`` (case -> metrics missing their target),
        ``candidates`` (the cases meeting every target, or all), ``recommended`` (None when the rows
        are refused or empty), ``tied`` (cases with the recommended score), ``note`` (why no case or
        why all cases were candidates, else "").
    """
    by_metric = {row["metric"]: row for row in rows}
    cases = list(dict.fromkeys(name for row in rows for name in row["values"]))
    if not cases or any(row.get("refused") for row in rows):
        refused = next((row["refused"] for row in rows if row.get("refused")), "nothing to compare")
        return {"scores": {}, "failing": {}, "candidates": [], "recommended": None, "tied": [], "note": refused}
    failing = {name: [] for name in cases}
    for metric, limit in settings.targets.items():
        row = by_metric.get(metric)
        if row is None:
            continue
        for name, value in row["values"].items():
            if not passes(value, limit, row["better"]):
                failing[name].append(metric)
    scores = {name: 0.0 for name in cases}
    for metric, weight in settings.weights.items():
        row = by_metric.get(metric)
        if row is None or len(row["values"]) < 2:
            continue
        values = row["values"]
        scale = max(abs(v) for v in values.values()) or 1.0
        best = min(values.values()) if row["better"] == "lower" else max(values.values())
        for name in cases:
            shortfall = abs(values[name] - best) / scale if name in values else 1.0
            scores[name] += weight * (shortfall if shortfall > row["tolerance_percent"] / 100.0 else 0.0)
    passing = [name for name in cases if not failing[name]]
    note = "" if passing or not settings.targets else "no case meets every target: the rule ranks all of them"
    candidates = passing or cases
    low = min(scores[name] for name in candidates)
    tied = [name for name in candidates if math.isclose(scores[name], low, rel_tol=1e-9, abs_tol=1e-12)]
    return {
        "scores": scores,
        "failing": failing,
        "candidates": candidates,
        "recommended": tied[0],
        "tied": tied,
        "note": note,
    }
