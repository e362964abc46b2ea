"""Which synchronizer concept? The third level of seed 000's optimisation, on the rows of the first two.

Seed 000 names three levels: the best control parameters of a design (level 1),
the best structural parameters of a concept (level 2), and the best concept,
each at its own optimum, over a set of shift scenarios weighted for
robustness (level 3). Levels 1 and 2 are Pareto optimisations of a concept's
factors (:mod:`~exu_synchro.studies.optimisation`); this module takes their
rows and answers level 3, with no simulation of its own:

- :func:`robust_measures`: a design's measure is the weighted mean over the
  scenarios, ``m(x) = sum_s w_s m_s(x) / sum_s w_s``; a design that fails
  (no engagement) in any scenario is infeasible (a hard constraint).
- :func:`combined_front`: the non-dominated designs of all concepts together,
  every measure minimized, each labelled with its concept.
- :func:`normalisation` and :func:`scores`: every measure scaled by the ideal
  and the nadir of the combined front, ``(m - ideal) / (nadir - ideal)``, so
  that measures of different units weigh as the user's weights say; a score
  is ``sum_k c_k m_k_scaled / sum_k c_k`` for the measure weights ``c``.
- :func:`concept_optima`: each concept's robust optimum, its feasible design of
  the lowest score, and the winner (the lowest of those).
- :func:`verdict_by_class`: the concepts' optima compared on the scenarios of
  one class (downshifts, cold oil ...) with the same scaling.
- :func:`weight_sensitivity`: how often each concept wins when the measure
  weights are drawn at random (uniform on the simplex, seeded).

Rows are pandas DataFrames with one column per measure, ``concept``,
``design`` (the design's id within its concept) and, per scenario,
``scenario``, ``weight``, ``scenario_class`` and ``status`` (``ok`` or why not).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..cases.measures import MEASURES

__all__ = [
    "MEASURES",
    "robust_measures",
    "nondominated",
    "combined_front",
    "normalisation",
    "scores",
    "concept_optima",
    "verdict_by_class",
    "weight_sensitivity",
    "ConceptOptima",
]


def _check_measures(rows, measures) -> None:
    unknown = [name for name in measures if name not in MEASURES]
    if unknown:
        raise ValueError(f"unknown measure(s) {unknown}; the common measures are {sorted(MEASURES)}")
    missing = [name for name in measures if name not in rows.columns]
    if missing:
        raise ValueError(f"the rows have no column(s) {missing}")


def robust_measures(rows, measures):
    """One row per (concept, design): the scenario-weighted mean of every measure, and ``feasible``.

    A design is feasible when every one of its scenarios ran ``ok`` with
    finite measures; an infeasible design keeps NaN measures (it is on no front).
    """
    _check_measures(rows, measures)
    measures = list(measures)
    values = rows[measures].to_numpy(dtype=float)
    ok = (rows["status"] == "ok").to_numpy() & np.all(np.isfinite(values), axis=1)
    weights = rows["weight"].to_numpy(dtype=float)
    parts = rows[["concept", "design"]].assign(ok=ok, weight=weights)
    for index, name in enumerate(measures):
        parts[name] = np.where(ok, weights * values[:, index], 0.0)
    grouped = parts.groupby(["concept", "design"], sort=True)
    robust = grouped[measures].sum().div(grouped["weight"].sum(), axis=0)
    robust.insert(0, "feasible", grouped["ok"].all())
    robust.loc[~robust["feasible"], measures] = np.nan
    return robust.reset_index()


def nondominated(matrix) -> np.ndarray:
    """Mask of the rows of ``matrix`` (designs x measures, minimized) that no other row dominates.

    Row ``a`` dominates ``b`` when it is no worse in every measure and better
    in one; equal rows do not dominate each other (both stay).
    """
    matrix = np.asarray(matrix, dtype=float)
    no_worse = np.all(matrix[:, None, :] <= matrix[None, :, :], axis=2)
    better = np.any(matrix[:, None, :] < matrix[None, :, :], axis=2)
    dominated = np.any(no_worse & better, axis=0)
    return ~dominated


def combined_front(robust, measures):
    """The feasible designs of all concepts that no design of any concept dominates (sorted by concept, design)."""
    feasible = robust[robust["feasible"]].reset_index(drop=True)
    front = feasible[nondominated(feasible[list(measures)].to_numpy(dtype=float))]
    return front.sort_values(["concept", "design"]).reset_index(drop=True)


def normalisation(front, measures) -> tuple[np.ndarray, np.ndarray]:
    """``(ideal, nadir)`` of the combined front: the best and the worst value of each measure on it.

    A measure that is the same on the whole front gets a unit span (it
    cannot tell designs apart, and must not divide by zero).
    """
    values = front[list(measures)].to_numpy(dtype=float)
    ideal, nadir = values.min(axis=0), values.max(axis=0)
    return ideal, np.where(nadir > ideal, nadir, ideal + 1.0)


def scores(values, ideal, nadir, measure_weights) -> np.ndarray:
    """Weighted mean of the scaled measures of each row of ``values`` (module docstring)."""
    weights = np.asarray(measure_weights, dtype=float)
    if weights.shape != np.shape(ideal) or np.any(weights < 0) or not weights.sum() > 0:
        raise ValueError("one non-negative measure weight per measure, not all zero")
    scaled = (np.asarray(values, dtype=float) - ideal) / (nadir - ideal)
    return scaled @ weights / weights.sum()


@dataclass(frozen=True)
class ConceptOptima:
    """Level 3: each concept's robust optimum, its score, the winner and the front's scaling."""

    designs: dict  # concept -> design id of its optimum
    scores: dict  # concept -> its optimum's score
    winner: str
    ideal: np.ndarray
    nadir: np.ndarray
    measures: tuple


def concept_optima(robust, measures, measure_weights) -> ConceptOptima:
    """Each concept's feasible design of the lowest score (scaled by the combined front) and the winner.

    A concept without a feasible design has no optimum (it fails in some
    scenario whatever its parameters) and cannot win.
    """
    return _optima(_FeasibleDesigns(robust, measures), measure_weights)


class _FeasibleDesigns:
    """The feasible designs of every concept and the scaling of their combined front (weights aside)."""

    def __init__(self, robust, measures):
        feasible = robust[robust["feasible"]]
        if feasible.empty:
            raise ValueError("no concept has a design that engages in every scenario")
        self.measures = tuple(measures)
        self.ideal, self.nadir = normalisation(combined_front(robust, measures), measures)
        self.groups = [
            (concept, group["design"].tolist(), group[list(measures)].to_numpy(dtype=float))
            for concept, group in feasible.groupby("concept", sort=True)
        ]


def _optima(designs: _FeasibleDesigns, measure_weights) -> ConceptOptima:
    chosen, best = {}, {}
    for concept, ids, values in designs.groups:
        score = scores(values, designs.ideal, designs.nadir, measure_weights)
        index = int(np.argmin(score))
        chosen[concept], best[concept] = ids[index], float(score[index])
    winner = min(best, key=best.get)
    return ConceptOptima(chosen, best, winner, designs.ideal, designs.nadir, designs.measures)


def verdict_by_class(rows, optima: ConceptOptima, measure_weights) -> dict:
    """``{class: {"winner": concept, "scores": {concept: score}}}``: the optima on each scenario class.

    Each concept's optimum is scored on the class's scenarios alone (their
    weighted mean measures, the level-3 scaling); a concept whose optimum
    fails in a scenario of the class scores infinity there.
    """
    measures = list(optima.measures)
    chosen = rows[[optima.designs.get(c) == d for c, d in zip(rows["concept"], rows["design"])]]
    verdicts = {}
    for scenario_class, group in chosen.groupby("scenario_class", sort=True):
        class_scores = {}
        for concept, part in group.groupby("concept", sort=True):
            values = part[measures].to_numpy(dtype=float)
            if not (np.all(part["status"] == "ok") and np.all(np.isfinite(values))):
                class_scores[concept] = float("inf")
                continue
            weights = part["weight"].to_numpy(dtype=float)
            mean = weights @ values / weights.sum()
            class_scores[concept] = float(scores(mean[None, :], optima.ideal, optima.nadir, measure_weights)[0])
        verdicts[scenario_class] = {"winner": min(class_scores, key=class_scores.get), "scores": class_scores}
    return verdicts


def weight_sensitivity(robust, measures, samples: int = 1000, seed: int = 0) -> dict:
    """``{concept: share of wins}`` over measure weights drawn uniformly on the simplex (Dirichlet(1, ..., 1)).

    The same ``seed`` gives the same shares; the seed belongs in the report.
    """
    rng = np.random.default_rng(seed)
    designs = _FeasibleDesigns(robust, measures)
    wins: dict[str, int] = {}
    for weights in rng.dirichlet(np.ones(len(measures)), size=samples):
        winner = _optima(designs, weights).winner
        wins[winner] = wins.get(winner, 0) + 1
    return {concept: wins.get(concept, 0) / samples for concept in sorted(set(robust["concept"]))}
