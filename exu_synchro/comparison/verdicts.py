"""Differences to the reference case and the verdict per metric (best and worst beyond a tolerance, or a tie).

Verdict
    Per metric (lower is better except for the uniformity indices) the cases
    are ranked and compared within the metric's tolerance, a fraction of the
    row's scale (the largest magnitude of the row, so that a difference
    between two zeros and a small value is measured against what the metric
    reaches). The tolerance is the larger of the step tolerance
    (:data:`TIE_TOLERANCE`, 1 %; 5 % for the pin force at ring contact) and,
    when the same cases were also run with the other integrator, the
    metric's integrator spread (:func:`integrator_spread`). The *best* cases
    are those within the tolerance of the best value, the *worst* those
    within it of the worst value; a case within it of both is neither. When
    the whole row lies within the tolerance it is a tie and nobody is marked.
    Cases of different kinds or of different shifts are not ranked at all:
    every row says so (``refused``).
Step tolerance
    Halving the step of the five shipped 2->3 cases changed (2026-12-13): the
    pin force at ring contact by up to 3.0 % (a peak of the barely resolved
    pin vibration), the peak pin wear by 0.27 %, the pin uniformity index by
    0.22 %, every other verdict metric by less than 0.06 %.
Differences
    For every scalar metric and case: ``value - reference`` and
    ``(value - reference) / |reference|``, the reference being the first
    case that ran.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "TIE_TOLERANCE",
    "MetricSpec",
    "VERDICT_METRICS",
    "DUTY_CYCLE_METRICS",
    "GEAR_CHANGE_METRICS",
    "TORQUE_GAP_TOTAL",
    "verdict_metrics",
    "metric_differences",
    "verdicts",
    "integrator_spread",
    "MEASURED_INTEGRATOR_SPREAD",
    "unrankable",
    "percent",
]

#: step tolerance: a difference below this fraction of a row's scale is no difference (see the module docstring)
TIE_TOLERANCE = 0.01


@dataclass(frozen=True)
class MetricSpec:
    """A metric of the verdict table: key, label, display unit and scale, which way is better, tie tolerance."""

    key: str
    label: str
    unit: str
    scale: float
    better: Literal["lower", "higher"]
    tolerance: float = TIE_TOLERANCE


VERDICT_METRICS = (
    MetricSpec("shift_time", "shift time (start to meshed)", "ms", 1e3, "lower"),
    MetricSpec("synchronization_time", "synchronization time", "ms", 1e3, "lower"),
    MetricSpec("groove_velocity_step", "groove velocity step at the rise ends", "m/s", 1.0, "lower"),
    MetricSpec("peak_groove_speed", "peak groove (sleeve drive) speed", "m/s", 1.0, "lower"),
    MetricSpec("max_impact_speed", "fastest dog-teeth strike", "m/s", 1.0, "lower"),
    MetricSpec("peak_pin_force", "peak pin contact force", "N", 1.0, "lower"),
    MetricSpec("pin_force_at_ring_contact", "pin force at ring contact", "N", 1.0, "lower", 0.05),
    MetricSpec("peak_shift_force", "peak shift (fork) force", "N", 1.0, "lower"),
    MetricSpec("peak_cam_torque", "peak cam torque (sizes the motor)", "N m", 1.0, "lower"),
    MetricSpec("friction_work", "friction work", "J", 1.0, "lower"),
    MetricSpec("wear_pin_peak", "peak pin wear", "c_w", 1.0, "lower"),
    MetricSpec("wear_pin_mean", "mean pin wear", "c_w", 1.0, "lower"),
    MetricSpec("pin_uniformity_index", "pin wear uniformity U", "-", 1.0, "higher"),
    MetricSpec("wear_groove_peak", "peak groove wear", "c_w/deg", 1.0, "lower"),
    MetricSpec("wear_groove_mean", "mean groove wear", "c_w/deg", 1.0, "lower"),
    MetricSpec("groove_uniformity_index", "groove wear uniformity U", "-", 1.0, "higher"),
    MetricSpec("wear_total", "total wear (friction work on the pin)", "c_w", 1.0, "lower"),
)

DUTY_CYCLE_METRICS = (
    MetricSpec("duty_cycle_wear_total", "duty cycle: total wear", "c_w", 1.0, "lower"),
    MetricSpec("duty_cycle_pin_peak", "duty cycle: peak pin wear (worst gear)", "c_w", 1.0, "lower"),
    MetricSpec("duty_cycle_groove_peak", "duty cycle: peak groove wear (worst gear)", "c_w/deg", 1.0, "lower"),
)


#: the verdict rows of whole gear changes (kind ``gear_change``; for a run of several changes each is the
#: largest over its changes, the ``_total`` rows the sums: :mod:`exu_synchro.gear_change.result`)
GEAR_CHANGE_METRICS = (
    MetricSpec("torque_gap", "torque gap (clutch command to clutch closed)", "ms", 1e3, "lower"),
    MetricSpec("disengagement_duration", "gap part: disengagement (to out of gear)", "ms", 1e3, "lower"),
    MetricSpec("neutral_duration", "gap part: neutral and hand-over", "ms", 1e3, "lower"),
    MetricSpec("free_push_duration", "gap part: free push (to ring contact)", "ms", 1e3, "lower"),
    MetricSpec("synchronization_duration", "gap part: synchronization", "ms", 1e3, "lower"),
    MetricSpec("meshing_duration", "gap part: meshing", "ms", 1e3, "lower"),
    MetricSpec("clutch_closing_duration", "gap part: clutch closing", "ms", 1e3, "lower"),
    MetricSpec("pull_out_force", "pull-out force at the release", "N", 1.0, "lower"),
    MetricSpec("peak_pull_force", "peak fork pull (disengaging stroke)", "N", 1.0, "lower"),
    # the disengaging stroke's peak is an 11 us flank strike of the unloaded pin in its backlash: at the shipped
    # 0.01 ms contact step a sample of the pulse, up to 20 % off the converged value (docs/barrel_cam.md section 4)
    MetricSpec("peak_pin_force_out", "peak pin force, disengaging stroke", "N", 1.0, "lower", 0.2),
    MetricSpec("peak_pin_force_in", "peak pin force, engaging stroke", "N", 1.0, "lower"),
    MetricSpec("peak_flank_force", "peak groove flank force", "N", 1.0, "lower"),
    MetricSpec("peak_cam_torque", "peak cam torque (sizes the motor)", "N m", 1.0, "lower"),
    MetricSpec("cam_work", "cam work of a change (both strokes)", "J", 1.0, "lower"),
    MetricSpec("peak_flank_wear", "flank wear of the most worn flank", "c_w", 1.0, "lower"),
    MetricSpec("flank_wear_total", "flank wear, all flanks and changes", "c_w", 1.0, "lower"),
)
#: the verdict row of the torque gaps of a run's changes added up (cases of several changes only)
TORQUE_GAP_TOTAL = MetricSpec("torque_gap_total", "torque gap, sum over the changes", "ms", 1e3, "lower")
#: the comparison key of one change's torque gap in a run of several (``torque_gap[1->2]``)
PER_CHANGE_GAP = "torque_gap[{}]"


def verdict_metrics(metrics: dict[str, dict[str, object]]) -> tuple[MetricSpec, ...]:
    """The rows of the verdict of these cases: whole changes' (with the total and a row per change when a case
    has several) when any case is a gear change, else the single strokes' and the duty cycle's."""
    if not any(m.get("kind") == "gear_change" for m in metrics.values()):
        return VERDICT_METRICS + DUTY_CYCLE_METRICS
    changes = dict.fromkeys(
        change["change"] for m in metrics.values() if len(m.get("changes", ())) > 1 for change in m["changes"]
    )
    per_change = tuple(
        MetricSpec(PER_CHANGE_GAP.format(label), f"torque gap of {label}", "ms", 1e3, "lower") for label in changes
    )
    return GEAR_CHANGE_METRICS + ((TORQUE_GAP_TOTAL, *per_change) if changes else ())


def _scalar(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def metric_differences(metrics: dict[str, dict[str, object]], reference: str) -> dict[str, dict[str, dict]]:
    """``value - reference`` and its ratio to ``|reference|`` for every scalar metric of every case.

    Returns
    -------
    dict of metric -> case -> {"value", "minus_reference", "relative_to_reference"}
        ``relative_to_reference`` is None when the reference value is 0.
    """
    base = metrics[reference]
    table: dict[str, dict[str, dict]] = {}
    for key, ref in base.items():
        if not _scalar(ref):
            continue
        row = {}
        for name, values in metrics.items():
            value = values.get(key)
            if not _scalar(value):
                continue
            row[name] = {
                "value": value,
                "minus_reference": value - ref,
                "relative_to_reference": (value - ref) / abs(ref) if ref != 0 else None,
            }
        table[key] = row
    return table


def unrankable(metrics: dict[str, dict[str, object]]) -> str | None:
    """Why these cases cannot be ranked against each other (different kinds or shifts), or None."""
    for key, what in (("kind", "kinds"), ("shift", "shifts")):
        found = list(dict.fromkeys(str(m[key]) for m in metrics.values() if m.get(key) is not None))
        if len(found) > 1:
            return (
                f"not ranked: the cases are of different {what} ({', '.join(found)}); "
                "a verdict compares designs of one task, so compare cases of one kind and one shift"
            )
    return None


#: Integrator spread of each verdict metric on gearshift cases: the largest relative difference between Exudyn's
#: generalized-alpha and RADAU5 over the five shipped 2->3 motion-law cases, rounded up to two digits (measured
#: 2026-12-24 by ``bench/integrator_spread.py``, after RADAU5's default velocity atol went from 1e-4 to 1e-2 m/s:
#: the time, speed and force spreads grew from 3.6-8.6e-5 to 5.6-11e-5, the wear ones stayed within 1.9e-4).
#: RADAU5's steps follow the rounding of the BLAS library, so the table holds the larger of two measurements, on
#: OpenBLAS's Haswell kernels and on its SkylakeX kernels (an AVX-512 machine's default), which differ by up to 2.1x
#: (re-measured in the seventeenth session, when Exudyn's redone steps went on from the saved algorithmic
#: accelerations: the largest move, 9.90e-5 -> 9.91e-5); a slow test measures it again and fails when the table is
#: below the measurement or more than three times above it. A comparison of gearshift cases widens each metric's tie
#: tolerance to at least this spread, so a difference the two integrators do not agree on (the pin force at ring
#: contact: 6.6 %) is not ranked.
MEASURED_INTEGRATOR_SPREAD = {
    "shift_time": 0.00012,  # measured 7.95e-05 (Haswell kernels), 0.000113 (SkylakeX)
    "synchronization_time": 0.00013,  # measured 9.24e-05 (Haswell kernels), 0.000128 (SkylakeX)
    "groove_velocity_step": 0,  # measured 0 (Haswell kernels), 0 (SkylakeX)
    "peak_groove_speed": 1.2e-06,  # measured 1.15e-06 (Haswell kernels), 1.15e-06 (SkylakeX)
    "max_impact_speed": 0.0001,  # measured 9.91e-05 (Haswell kernels), 9.28e-05 (SkylakeX)
    "peak_pin_force": 0.00012,  # measured 7.88e-05 (Haswell kernels), 0.000117 (SkylakeX)
    "pin_force_at_ring_contact": 0.067,  # measured 0.0662 (Haswell kernels), 0.066 (SkylakeX)
    "peak_shift_force": 0.00017,  # measured 0.000108 (Haswell kernels), 0.000162 (SkylakeX)
    "peak_cam_torque": 0.00012,  # measured 5.58e-05 (Haswell kernels), 0.000117 (SkylakeX)
    "friction_work": 4.1e-06,  # measured 3.91e-06 (Haswell kernels), 4.05e-06 (SkylakeX)
    "wear_pin_peak": 0.00022,  # measured 0.000131 (Haswell kernels), 0.000217 (SkylakeX)
    "wear_pin_mean": 0.00024,  # measured 0.000136 (Haswell kernels), 0.000234 (SkylakeX)
    "pin_uniformity_index": 8.1e-05,  # measured 8.04e-05 (Haswell kernels), 7.42e-05 (SkylakeX)
    "wear_groove_peak": 0.00014,  # measured 9.18e-05 (Haswell kernels), 0.000139 (SkylakeX)
    "wear_groove_mean": 0.00019,  # measured 0.000164 (Haswell kernels), 0.000187 (SkylakeX)
    "groove_uniformity_index": 0.0002,  # measured 0.000195 (Haswell kernels), 0.0002 (SkylakeX)
    "wear_total": 0.00024,  # measured 0.000136 (Haswell kernels), 0.000234 (SkylakeX)
}


def integrator_spread(
    first: dict[str, dict[str, object]],
    second: dict[str, dict[str, object]],
    specs: Sequence[MetricSpec] = VERDICT_METRICS,
) -> dict[str, float]:
    """Largest relative difference per metric between two integrators' runs of the same cases.

    Parameters
    ----------
    first, second : dict of case -> metrics
        The metrics of the same cases run with each integrator (cases in only one are skipped).
    specs : sequence of MetricSpec

    Returns
    -------
    dict of metric -> fraction
        ``max over cases |a - b| / max(|a|, |b|)`` (0 where both are 0); only metrics both runs have.
    """
    spread: dict[str, float] = {}
    for spec in specs:
        pairs = [
            (float(first[name][spec.key]), float(second[name][spec.key]))
            for name in first
            if name in second and _scalar(first[name].get(spec.key)) and _scalar(second[name].get(spec.key))
        ]
        if pairs:
            spread[spec.key] = max(abs(a - b) / max(abs(a), abs(b)) if (a or b) else 0.0 for a, b in pairs)
    return spread


def verdicts(
    metrics: dict[str, dict[str, object]],
    specs: Sequence[MetricSpec] = VERDICT_METRICS,
    spread: dict[str, float] | None = None,
) -> list[dict]:
    """Which cases are best and worst in each metric beyond its tolerance (see the module docstring).

    Parameters
    ----------
    metrics : dict of case -> metrics (SI)
    specs : sequence of MetricSpec
    spread : dict of metric -> fraction, optional
        The integrator spread (:func:`integrator_spread`) when both integrators ran; it widens the
        tolerance of its metric.

    Returns
    -------
    list of dict
        Per metric present in at least one case: ``metric``, ``label``,
        ``unit``, ``better``, ``values`` (case -> value in display units),
        ``best`` (the marked best cases, best first) and ``worst_cases``
        (the marked worst cases; both empty for a tie, a single case or a
        refused row), ``winner`` (the best value's case), ``runner_up``
        (the best case outside the tolerance of the best value; for a tie
        the second ranked), ``margin`` (display units) and ``margin_percent`` (of the
        row's scale) between them, ``tie`` (the whole row within the
        tolerance), ``tied`` (the cases within the tolerance of the best),
        ``worst`` (the worst value's case), ``spread_percent`` (best vs
        worst, of the scale), ``tolerance_percent`` (the one applied),
        ``step_tolerance_percent``, ``integrator_spread_percent`` (None
        without it) and ``refused`` (why the row is not ranked, or None).
    """
    spread = spread or {}
    refused = unrankable(metrics)
    rows = []
    for spec in specs:
        values = {name: float(m[spec.key]) * spec.scale for name, m in metrics.items() if _scalar(m.get(spec.key))}
        if not values:
            continue
        ranked = sorted(values, key=values.get, reverse=(spec.better == "higher"))
        tolerance = max(spec.tolerance, spread.get(spec.key, 0.0))
        row = {
            "metric": spec.key,
            "label": spec.label,
            "unit": spec.unit,
            "better": spec.better,
            "values": values,
            "best": [],
            "worst_cases": [],
            "winner": ranked[0],
            "runner_up": None,
            "margin": None,
            "margin_percent": None,
            "tie": False,
            "tied": [ranked[0]],
            "worst": ranked[-1],
            "spread_percent": None,
            "tolerance_percent": 100.0 * tolerance,
            "step_tolerance_percent": 100.0 * spec.tolerance,
            "integrator_spread_percent": 100.0 * spread[spec.key] if spec.key in spread else None,
            "refused": refused,
        }
        if refused is not None:
            row.update(winner=None, worst=None, tied=[])
        elif len(ranked) > 1:
            row.update(_ranking(values, ranked, tolerance))
        rows.append(row)
    return rows


def _ranking(values: dict[str, float], ranked: list[str], tolerance: float) -> dict:
    """Best and worst groups, runner-up and margin of a row of two or more values (ranked best first)."""
    scale = max(abs(value) for value in values.values())
    limit = tolerance * scale
    best, worst = values[ranked[0]], values[ranked[-1]]
    near_best = [name for name in ranked if abs(values[name] - best) <= limit]
    near_worst = [name for name in ranked if abs(values[name] - worst) <= limit]
    tie = abs(best - worst) <= limit
    outside = [name for name in ranked if name not in near_best]
    runner = ranked[1] if tie else outside[0]
    margin = abs(best - values[runner])
    return {
        "best": [] if tie else [name for name in near_best if name not in near_worst],
        "worst_cases": [] if tie else [name for name in near_worst if name not in near_best],
        "runner_up": runner,
        "margin": margin,
        "margin_percent": percent(margin, scale) if scale else 0.0,  # a row of zeros: no difference at all
        "tie": tie,
        "tied": ranked if tie else near_best,
        "spread_percent": percent(abs(best - worst), scale) if scale else 0.0,
    }


def percent(difference: float, of: float) -> float | None:
    return 100.0 * difference / abs(of) if of != 0.0 else None
