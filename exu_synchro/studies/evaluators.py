"""What a study evaluates at a design point: a case simulated with the point's values, or a test function.

An evaluator is a picklable callable ``points -> rows`` that never raises: a
run that fails is a row with its status and message. It is shipped once to
every Dask worker and called with a batch of points.

A row is a flat dictionary: ``run_id``, ``status`` (``ok``, ``bad input``,
``failed``), ``error``, ``wall_time_s``, ``case_sha256`` (the digest of the
validated case, the one summary.json's provenance gives; empty when the
point's case did not validate), ``warnings``, the
program that ran it (``exu_synchro_version``, ``exudyn_version``,
``program_sha256``: the digest of the source, so rows from a cluster with
another install show it), the point's inputs by their dotted keys, and every
summary metric of the run (nested tables flattened to dotted names, lists as
JSON text).

The run id is the fingerprint of what the outcome depends on (case data,
integrator and program for a case; the function and the inputs for a test
function), so a point asked for twice, in one study or in two, runs once.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import time
from dataclasses import dataclass
from typing import Any

from ..cases.overrides import OverrideError, apply_overrides, merged, value_at
from ..comparison.store import fingerprint, program_versions
from .benchmark_functions import FUNCTIONS

__all__ = ["CaseEvaluator", "FunctionEvaluator", "flatten_metrics", "point_case_data", "program_columns", "row_head"]


def flatten_metrics(metrics: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Summary metrics as columns: nested tables to dotted names, lists as JSON, numbers as floats.

    Raises ValueError for a NaN or an infinity inside a list (:func:`exu_synchro.results.plain`).
    """
    from ..results import plain  # the engine's results: imported only where a run ran

    flat = {}
    for name, value in metrics.items():
        column = f"{prefix}{name}"
        if isinstance(value, dict):
            flat.update(flatten_metrics(value, f"{column}."))
        elif isinstance(value, (list, tuple)) or getattr(value, "ndim", 0) > 0:
            flat[column] = json.dumps(plain(value))  # plain() refuses a NaN inside the list
        elif isinstance(value, bool) or value is None or isinstance(value, str):
            flat[column] = value
        else:
            flat[column] = float(value)
    return flat


def program_columns() -> dict[str, str]:
    """The columns that say which program made a row (computed where the run runs)."""
    versions = program_versions()
    return {
        "exu_synchro_version": versions["exu-synchro"],
        "exudyn_version": versions["exudyn"],
        "program_sha256": versions["source_sha256"],
    }


def row_head(run_id: str, point, status: str, error: str, wall_time_s: float, case_sha256=None, warnings=()) -> dict:
    """The columns every row starts with (module docstring), then the point's inputs."""
    return {
        "run_id": run_id,
        "status": status,
        "error": error,
        "wall_time_s": wall_time_s,
        "case_sha256": case_sha256,
        "warnings": json.dumps(list(warnings)),
        **program_columns(),
        **point.inputs,
    }


def point_case_data(base_data: dict, fixed: dict, inputs: dict) -> dict:
    """The case data of one design point: the base case, the study's fixed keys, then the point's values.

    A key ending in an index (``cam.law_coefficients.1``) sets one element of
    an array of numbers; the array keeps its length.
    """
    data = merged(base_data, fixed) if fixed else base_data
    changes, elements = {}, {}
    for key, value in inputs.items():
        array_key, _, index = key.rpartition(".")
        if index.isdigit():
            elements.setdefault(array_key, {})[int(index)] = value
        else:
            changes[key] = value
    for array_key, values in elements.items():
        try:
            array = value_at(data, array_key)
        except OverrideError:
            raise ValueError(f"{array_key}: the case has no such array") from None
        if not isinstance(array, list):
            raise ValueError(f"{array_key}: is not an array")
        array = list(array)
        for index, value in values.items():
            if index >= len(array):
                raise ValueError(f"{array_key}.{index}: the array has {len(array)} elements")
            array[index] = value
        changes[array_key] = array
    return apply_overrides(data, changes)


@dataclass(frozen=True)
class CaseEvaluator:
    """Run the base case with each point's values (a dotted key per factor); a case of any kind that runs, a whole
    gear change too (:func:`~exu_synchro.gear_change.any_case.run_case`).

    Attributes
    ----------
    base_data : dict
        The base case's data, as read (``extends`` resolved).
    source : str
        The base case's file (named in the rows' error messages).
    fixed : dict
        Keys merged into the base case for every run.
    integrator : {"exudyn", "radau"}
    runs_per_task : int
        Runs handed to a worker at once (1: every finished run is stored at once).
    """

    base_data: dict
    source: str
    fixed: dict
    integrator: str
    runs_per_task: int = 1

    def run_id(self, inputs: dict) -> str:
        return fingerprint(point_case_data(self.base_data, self.fixed, inputs), self.integrator)

    def __call__(self, points) -> list[dict]:
        return [self._row(point) for point in points]

    def _row(self, point) -> dict:
        started = time.perf_counter()
        digest = None
        try:
            data = point_case_data(self.base_data, self.fixed, point.inputs)
        except Exception as error:  # a key that cannot be set is a bad input of this run, not of the study
            outcome_status, message, metrics, warnings = "bad input", f"{self.source}: {error}", {}, []
        else:
            from ..comparison.runner import RunTask, run_task  # the engine: only where a run runs
            from ..results import case_sha256

            outcome = run_task(RunTask(self.source, self.source, data, self.integrator))
            outcome_status, message, warnings = outcome.status, outcome.message, outcome.warnings
            metrics = outcome.result.metrics if outcome.ok else {}
            if outcome.result is not None:  # a failed run's partial result has its validated case too
                digest = case_sha256(outcome.result.case)
        row = row_head(
            point.run_id or self.run_id(point.inputs),
            point,
            outcome_status,
            message,
            time.perf_counter() - started,
            digest,
            sorted(set(warnings)),
        )
        try:
            columns = flatten_metrics(metrics)
        except ValueError as error:  # a NaN inside a list metric
            columns = {}
            row["status"], row["error"] = "failed", f"non-finite summary metric: {error}"
        non_finite = [name for name, value in columns.items() if isinstance(value, float) and not math.isfinite(value)]
        if non_finite:  # never a NaN stored as a result
            row["status"], row["error"] = "failed", f"non-finite summary metric(s): {', '.join(non_finite[:5])}"
        row.update(columns)
        return row


@dataclass(frozen=True)
class FunctionEvaluator:
    """Evaluate a test function of sensitivity analysis (:mod:`~exu_synchro.studies.benchmark_functions`)."""

    name: str
    runs_per_task: int = 512

    def run_id(self, inputs: dict) -> str:
        text = json.dumps({"function": self.name, "inputs": inputs}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()

    def __call__(self, points) -> list[dict]:
        function = FUNCTIONS[self.name]
        rows = []
        for point in points:
            started = time.perf_counter()
            outputs = function(copy.copy(point.inputs))
            rows.append(
                {
                    **row_head(
                        point.run_id or self.run_id(point.inputs), point, "ok", "", time.perf_counter() - started
                    ),
                    **outputs,
                }
            )
        return rows
