"""A design point run in every scenario of a scenario set: robust measures, the failure as a hard constraint.

With ``scenarios = "set.toml"`` in a study file, a design point is not one
run but one run per scenario (:class:`ScenarioEvaluator`): the point's case,
put into each scenario by its kind's mapping
(:func:`~exu_synchro.cases.scenario_set.scenario_overrides`), is simulated and
mapped to the common measures (:func:`~exu_synchro.results.measures.measures_of`).
The point's row holds, for every measure ``m`` the study names as an output,
the scenario-weighted mean ``m = sum_s w_s m_s / sum_s w_s`` under the name
``m`` and each scenario's value as ``<scenario>.<m>``; a point that fails in any
scenario is a failed row naming the scenario (an optimisation then treats it
as infeasible: no engagement is a hard constraint, seed 000's level 3). The
row's ``case_sha256`` is the digest of the design point's own case (the base
case with the point's values, before any scenario), validated before the
scenarios run.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..cases import parse_case
from ..cases.overrides import apply_overrides
from ..cases.scenario_set import scenario_overrides
from ..comparison.store import fingerprint
from .evaluators import point_case_data, row_head

__all__ = ["ScenarioEvaluator", "scenario_column"]


def scenario_column(scenario: str, measure: str) -> str:
    """The row column of one scenario's value of a measure."""
    return f"{scenario}.{measure}"


@dataclass(frozen=True)
class ScenarioEvaluator:
    """Simulate each point in every scenario and keep the weighted-mean measures (module docstring).

    Attributes
    ----------
    base_data : dict
        The base case's data, as read.
    source : str
        The base case's file.
    fixed : dict
        Keys merged into the base case for every run.
    integrator : {"exudyn", "radau"}
    kind : str
        The base case's kind (which mapping puts it into a scenario).
    scenarios : tuple of Scenario
    measures : tuple of str
        The common measures the study asks for.
    runs_per_task : int
        Points handed to a worker at once (each is ``len(scenarios)`` runs).
    """

    base_data: dict
    source: str
    fixed: dict
    integrator: str
    kind: str
    scenarios: tuple
    measures: tuple
    runs_per_task: int = 1

    def run_id(self, inputs: dict) -> str:
        scenarios = [scenario.model_dump(mode="json") for scenario in self.scenarios]
        content = {"case": point_case_data(self.base_data, self.fixed, inputs), "scenarios": scenarios}
        return fingerprint(content, self.integrator)

    def __call__(self, points) -> list[dict]:
        return [self._row(point) for point in points]

    def _row(self, point) -> dict:
        from ..results import case_sha256  # with the engine: only where a run runs

        started = time.perf_counter()
        values: dict[str, float] = {}
        status, message, digest, warnings = "ok", "", None, set()
        try:
            data = point_case_data(self.base_data, self.fixed, point.inputs)
            digest = case_sha256(parse_case(data, self.source))
        except Exception as error:  # a point whose case is not valid is a bad input of this run, not of the study
            status, message = "bad input", f"{self.source}: {error}"
        else:
            for scenario in self.scenarios:
                status, message, measures = self._scenario(data, scenario, warnings)
                if status != "ok":
                    message = f"scenario {scenario.name}: {message}"
                    break
                values.update({scenario_column(scenario.name, name): value for name, value in measures.items()})
        row = row_head(
            point.run_id or self.run_id(point.inputs),
            point,
            status,
            message,
            time.perf_counter() - started,
            digest,
            sorted(warnings),
        )
        if status == "ok":
            weights = [scenario.weight for scenario in self.scenarios]
            for measure in self.measures:
                per_scenario = [values[scenario_column(scenario.name, measure)] for scenario in self.scenarios]
                row[measure] = float(np.average(per_scenario, weights=weights))
            row.update(values)
        return row

    def _scenario(self, data, scenario, warnings) -> tuple:
        """``(status, message, measures)`` of the point's case in one scenario."""
        try:
            scenario_data = apply_overrides(data, scenario_overrides(self.kind, data, scenario, self.source))
        except Exception as error:  # the scenario does not fit this concept: a bad input, named
            return "bad input", str(error), {}
        from ..comparison.runner import RunTask, run_task  # the engine: only where a run runs
        from ..results.measures import measures_of

        outcome = run_task(RunTask(self.source, self.source, scenario_data, self.integrator))
        warnings.update(outcome.warnings)
        if not outcome.ok:
            return outcome.status, outcome.message, {}
        try:
            given = measures_of(outcome.result)
        except ValueError as error:  # ran, but did not engage: the scenario fails (a hard constraint)
            return "failed", str(error), {}
        missing = [name for name in self.measures if name not in given]
        if missing:
            return "bad input", f"a {self.kind} result gives no {', '.join(missing)}", {}
        return "ok", "", {name: given[name] for name in self.measures}
