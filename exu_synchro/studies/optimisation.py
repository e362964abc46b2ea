"""Pareto optimisation of a study's factors with NSGA-II (pymoo), each generation run by the study engine.

pymoo's ask-and-tell loop: the algorithm proposes a population, the engine
runs it (on the study's workers, every run stored), the objectives and
constraints are told back. With the study's seed the proposals depend only on
what the runs returned, so a study run again replays its generations from the
store without simulating anything.

Objectives are minimized (a maximized output is negated). Constraints are
``g <= 0`` in pymoo's convention: ``y - max`` and ``min - y``; with
``relative_to_base`` the bounds are factors of the base case's own output (the
base case runs once, as row ``-1``). A run that failed violates every
constraint by a fixed margin (it is never on the front; its objectives are a
large finite number). The first generation is a Latin hypercube that holds the
start point (the base case's values of the factors, e.g. the coefficients
that fit the cycloidal law).
"""

from __future__ import annotations

import numpy as np

from .designs import DesignPoint

__all__ = ["optimise", "pareto_front", "initial_population", "FAILED_VIOLATION", "FAILED_OBJECTIVE"]

#: constraint violation of a failed run: large against any scaled constraint, finite for pymoo's sorting
FAILED_VIOLATION = 1e6
#: objective of a failed run (finite; the run is infeasible anyway)
FAILED_OBJECTIVE = 1e30


def _objective_matrix(study, rows) -> np.ndarray:
    signs = np.array([1.0 if item.sense == "minimize" else -1.0 for item in study.optimisation.objectives])
    values = np.array(
        [[_number(row, item.output) for item in study.optimisation.objectives] for row in rows], dtype=float
    ).reshape(len(rows), -1)
    values = values * signs
    # a failed run is infeasible (see _constraint_matrix): its objectives only need to be finite for pymoo
    return np.where(np.isfinite(values), values, FAILED_OBJECTIVE)


def _number(row, output) -> float:
    value = row.get(output) if row.get("status") == "ok" else None
    return float(value) if value is not None else np.nan


def _constraint_matrix(study, rows, base_outputs: dict) -> np.ndarray:
    columns = []
    for item in study.optimisation.constraints:
        scale = base_outputs.get(item.output) if item.relative_to_base else 1.0
        y = np.array([_number(row, item.output) for row in rows])
        if item.max is not None:
            columns.append(y - item.max * scale)
        if item.min is not None:
            columns.append(item.min * scale - y)
    columns.append(np.array([0.0 if row.get("status") == "ok" else 1.0 for row in rows]))  # the run succeeded
    matrix = np.column_stack(columns)
    return np.where(np.isfinite(matrix), matrix, FAILED_VIOLATION)


def constraint_count(study) -> int:
    return sum((c.max is not None) + (c.min is not None) for c in study.optimisation.constraints) + 1


def initial_population(study, start: dict | None) -> np.ndarray:
    """The first generation: a Latin hypercube over the ranges (the study's seed), its first member
    replaced by the start point (the base case's own values) when that lies within the ranges."""
    from scipy.stats import qmc

    factors = study.factor
    unit = qmc.LatinHypercube(d=len(factors), seed=np.random.default_rng(study.design.seed)).random(
        study.optimisation.population
    )
    low, high = np.array([f.low for f in factors]), np.array([f.high for f in factors])
    population = low + unit * (high - low)
    if start is not None:
        first = np.array([start[f.key] for f in factors])
        if np.all((first >= low) & (first <= high)):
            population[0] = first
    return population


def optimise(study, run_generation, base_outputs: dict, start: dict | None = None) -> list[DesignPoint]:
    """Run NSGA-II to the last generation; ``run_generation(points) -> rows`` runs and returns one generation.

    ``start`` (factor key -> value) joins the first generation, so the front is never worse than the
    design the study starts from. Returns every point proposed, in the order it was proposed.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.evaluator import Evaluator
    from pymoo.core.problem import Problem
    from pymoo.problems.static import StaticProblem

    factors = study.factor
    settings = study.optimisation
    problem = Problem(
        n_var=len(factors),
        n_obj=len(settings.objectives),
        n_ieq_constr=constraint_count(study),
        xl=np.array([factor.low for factor in factors]),
        xu=np.array([factor.high for factor in factors]),
    )
    algorithm = NSGA2(pop_size=settings.population, sampling=initial_population(study, start))
    algorithm.setup(problem, termination=("n_gen", settings.generations), seed=study.design.seed, verbose=False)
    proposed: list[DesignPoint] = []
    generation = 0
    while algorithm.has_next():
        population = algorithm.ask()
        points = [
            DesignPoint(len(proposed) + k, dict(zip([f.key for f in factors], map(float, x))), 0, generation)
            for k, x in enumerate(population.get("X"))
        ]
        proposed += points
        rows = run_generation(points)
        static = StaticProblem(
            problem, F=_objective_matrix(study, rows), G=_constraint_matrix(study, rows, base_outputs)
        )
        Evaluator().eval(static, population)
        algorithm.tell(infills=population)
        generation += 1
    return proposed


def pareto_front(study, table, base_outputs: dict, references: dict | None = None) -> dict:
    """The feasible non-dominated runs of an optimisation, the chosen designs and the reference cases.

    Chosen: the best feasible run for each objective, and the compromise (the
    front's run nearest to the ideal point, objectives scaled to [0, 1] over the
    front). ``infeasible``: the runs that succeeded but violate a constraint.
    ``against_references``: for each reference case (a row), its outputs and the
    front's runs that dominate it (at least as good on every objective, better
    on one); an empty list says, with the outputs beside it, why none beats it.
    """
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    rows = table.to_dict("records")
    references = references or {}
    if not rows:
        return {"front": [], "chosen": {}, "infeasible": []}
    objectives = _objective_matrix(study, rows)
    feasible = np.all(_constraint_matrix(study, rows, base_outputs) <= 0.0, axis=1)
    succeeded = (table["status"] == "ok").to_numpy()
    infeasible = [int(table.iloc[k]["index"]) for k in np.flatnonzero(succeeded & ~feasible)]
    candidates = np.flatnonzero(feasible)
    if candidates.size == 0:
        return {
            "front": [],
            "chosen": {},
            "infeasible": infeasible,
            "note": "no feasible run: every design violates a constraint",
        }
    front = candidates[NonDominatedSorting().do(objectives[candidates], only_non_dominated_front=True)]
    front = front[np.argsort(objectives[front, 0], kind="stable")]
    chosen = {}
    for column, item in enumerate(study.optimisation.objectives):
        chosen[f"best {item.output}"] = int(front[np.argmin(objectives[front, column])])
    spread = np.ptp(objectives[front], axis=0)
    scaled = (objectives[front] - objectives[front].min(axis=0)) / np.where(spread > 0, spread, 1.0)
    chosen["compromise"] = int(front[np.argmin(np.linalg.norm(scaled, axis=1))])
    return {
        "front": [int(table.iloc[k]["index"]) for k in front],
        "chosen": {name: int(table.iloc[k]["index"]) for name, k in chosen.items()},
        "feasible": int(candidates.size),
        "infeasible": infeasible,
        "against_references": _against_references(study, table, front, objectives, references),
    }


def _against_references(study, table, front, objectives, references: dict) -> dict:
    """Per reference case: the front's designs at least as good on every objective and better on one."""
    if not references:
        return {}
    compared = {}
    reference_objectives = _objective_matrix(study, list(references.values()))
    for (label, row), target in zip(references.items(), reference_objectives):
        if row.get("status") != "ok":
            compared[label] = {"note": f"the reference did not run: {row.get('error')}"}
            continue
        better = [
            int(table.iloc[k]["index"])
            for k in front
            if np.all(objectives[k] <= target) and np.any(objectives[k] < target)
        ]
        compared[label] = {
            "outputs": {output: row.get(output) for output in study.outputs},
            "dominated_by": better,
        }
    return compared
