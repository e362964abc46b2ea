"""A design study: read the study file, make its points, run them on the engine, analyse the rows.

:func:`load_study` validates the study file and its base case (every factor
key must be a value of the base case, every run's case is validated again
when it runs); :meth:`Study.run` runs what the store does not hold yet and
returns a :class:`StudyResult` (the table, the analysis, the engine's
figures), which :meth:`StudyResult.save` writes next to the rows with the
report.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..cases import CaseError, load_case, parse_case, read_case_data
from ..cases.base import did_you_mean
from ..cases.measures import MEASURES
from ..cases.overrides import leaves
from ..cases.scenario_set import SCENARIO_KEYS, scenario_overrides
from ..models import BUILDERS
from . import analysis
from .designs import DesignPoint, design_points, nominal_values
from .engagement import engagement_thresholds
from .engine import Engine, EngineStats
from .evaluators import CaseEvaluator, FunctionEvaluator, point_case_data
from .optimisation import optimise, pareto_front
from .scenarios import ScenarioEvaluator
from .store import StudyStore

__all__ = ["Study", "StudyResult", "load_study", "BASE_INDEX"]

#: the row index of the base case's own run
BASE_INDEX = -1
#: the kinds a base case may have: every kind with a model, and whole gear changes (a chain of strokes); the
#: evaluator runs them all through :func:`~exu_synchro.gear_change.any_case.run_case`, imported only where
#: a run runs (validating a study imports no engine)
RUNNABLE_KINDS = (*BUILDERS, "gear_change")


def _settable_keys(data) -> set[str]:
    """Every dotted key a factor may name: each value of the case, and each element of an array of numbers."""
    keys = set()
    for key, value in leaves(data).items():
        keys.add(key)
        if isinstance(value, list):
            keys.update(f"{key}.{index}" for index in range(len(value)))
    return keys


@dataclass
class Study:
    """A validated study: its file's data, the base case's data and the evaluator of its runs."""

    spec: object
    source: str
    base_data: dict | None
    evaluator: object
    references: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    def points(self) -> list[DesignPoint]:
        """The design's points (not for an optimisation, whose points depend on the runs)."""
        return design_points(self.spec, self.base_data)

    def run(self, out_dir=None, *, scheduler=None, workers: int | None = None, progress: bool = True):
        """Run the study's points not in ``out_dir``'s store yet; the table of every point and its analysis.

        Parameters
        ----------
        out_dir : path, optional
            The study folder (default ``out/studies/<name>``).
        scheduler : None, "serial" or str
            None: a LocalCluster; "serial": this process; else a Dask scheduler's address or file.
        workers : int, optional
            LocalCluster workers (default one per core).
        progress : bool
            A progress bar on stderr.
        """
        folder = Path(out_dir) if out_dir is not None else Path("out") / "studies" / self.name
        store = StudyStore(folder)
        store.write_description({"study": self.spec.model_dump(), "source": self.source})
        base_outputs = self._base_outputs(store)
        with Engine(scheduler, workers, progress) as engine:
            if self.spec.design.method == "optimisation":
                stats = EngineStats()

                def run_generation(points):
                    counted = engine.run(self.evaluator, points, store)
                    _add(stats, counted)
                    return _rows_of(self.evaluator, points, store)

                start = (
                    nominal_values(self.spec, point_case_data(self.base_data, self.spec.fixed, {}))
                    if self.base_data
                    else None
                )
                points = optimise(self.spec, run_generation, base_outputs, start)
            else:
                points = self.points()
                stats = engine.run(self.evaluator, points, store)
        table = _table(self.evaluator, points, store)
        result = StudyResult(self, table, stats, folder, base_outputs, self._reference_rows(store))
        result.analyse()
        return result

    def _reference_rows(self, store) -> dict:
        """The rows of the reference cases (run once each, in this process, kept in the store)."""
        return {label: _case_row(evaluator, store) for label, evaluator in self.references.items()}

    def _base_outputs(self, store) -> dict:
        """Run the base case once (row -1): the reference of relative constraints, and a check of the outputs."""
        if self.base_data is None:
            return {}
        row = _case_row(self.evaluator, store)
        if row["status"] != "ok":
            raise CaseError(self.source, [("base_case", f"the base case does not run: {row['error']}")])
        missing = [output for output in self.spec.outputs if output not in row]
        if missing:
            hint = did_you_mean(missing[0], [key for key in row if key not in ("run_id", "status", "error")])
            raise CaseError(self.source, [("outputs", f"{missing[0]!r} is not a summary metric{hint}")])
        return {output: row[output] for output in self.spec.outputs}


def _case_row(evaluator, store) -> dict:
    """The row of an evaluator's case as it stands (row -1): from the store, or run here and stored."""
    point = DesignPoint(BASE_INDEX, {})
    stored = _rows_of(evaluator, [point], store)
    if stored:
        return stored[0]
    [row] = evaluator([point])
    store.append([row])
    return row


def _add(total: EngineStats, part: EngineStats) -> None:
    for name in ("total", "reused", "run", "failed", "wall_s"):
        setattr(total, name, getattr(total, name) + getattr(part, name))
    total.startup_s, total.workers = part.startup_s, part.workers


def _rows_of(evaluator, points, store) -> list[dict]:
    """The stored rows of ``points`` in their order ([] if one is missing)."""
    rows = store.rows()
    if rows.empty:
        return []
    by_id = rows.set_index("run_id", drop=False)
    records = []
    for point in points:
        run_id = evaluator.run_id(point.inputs)
        if run_id not in by_id.index:
            return []
        records.append(by_id.loc[run_id].to_dict())
    return records


def _table(evaluator, points, store):
    """One row per design point: its index, replicate, generation and inputs, then its run's row."""
    import pandas as pd

    design = pd.DataFrame(
        [
            {
                "index": point.index,
                "replicate": point.replicate,
                "generation": point.generation,
                "run_id": evaluator.run_id(point.inputs),
                **point.inputs,
            }
            for point in points
        ]
    )
    rows = store.rows()
    inputs = [column for column in design.columns if column not in ("index", "replicate", "generation", "run_id")]
    return design.merge(rows.drop(columns=[c for c in inputs if c in rows]), on="run_id", how="left")


@dataclass
class StudyResult:
    """The outcome of a study: one row per design point, the analysis, and what the engine did.

    Attributes
    ----------
    study : Study
    table : pandas.DataFrame
        Design points (``index``, ``replicate``, ``generation``, the factors) joined with their runs' rows.
    stats : EngineStats
    folder : Path
    base_outputs : dict
        The outputs of the base case's own run (empty for a test function).
    references : dict of label -> row
        The runs of the study's reference cases, by case name.
    analysis : dict
        Filled by :meth:`analyse`: ``statistics`` always, and the method's own analysis.
    """

    study: Study
    table: object
    stats: EngineStats
    folder: Path
    base_outputs: dict
    references: dict = field(default_factory=dict)
    analysis: dict = field(default_factory=dict)

    def save(self, figures: bool = True) -> Path:
        """Write ``analysis.json`` and ``report.html`` into the study folder; the report's path."""
        import json

        from ..report.files import atomic_write
        from .report import write_study_report

        with atomic_write(self.folder / "analysis.json", "w") as handle:
            handle.write(json.dumps(self.analysis, indent=2, default=float) + "\n")
        return write_study_report(self, self.folder, figures)

    @property
    def failed(self):
        """The rows of the runs that did not succeed."""
        return self.table[self.table["status"] != "ok"]

    def analyse(self) -> dict:
        spec, table = self.study.spec, self.table
        method = spec.design.method
        self.analysis = {"statistics": analysis.statistics(spec, table)}
        if method == "sobol":
            self.analysis["sobol"] = analysis.sobol_indices(spec, table)
        elif method == "morris":
            self.analysis["morris"] = analysis.morris_indices(spec, table)
        elif method == "one_at_a_time":
            self.analysis["one_at_a_time"] = analysis.one_at_a_time(spec, table)
        elif method == "grid":
            self.analysis["grid"] = analysis.replicate_means(spec, table)
            thresholds = engagement_thresholds(spec, table, self.study.base_data)
            if thresholds is not None:
                self.analysis["engagement"] = thresholds
        elif method == "optimisation":
            self.analysis["pareto"] = pareto_front(spec, table, self.base_outputs, self.references)
        return self.analysis


def _scenario_evaluator(spec, source: str, folder: Path, base, base_data: dict, base_source: str):
    """The evaluator of a study over a scenario set; its outputs must be common measures of the base's kind."""
    scenario_path = (folder / spec.scenarios).resolve()
    scenario_set = load_case(scenario_path)
    if scenario_set.kind != "scenario_set":
        raise CaseError(source, [("scenarios", f"must be a scenario set (got kind {scenario_set.kind!r})")])
    if base.kind not in SCENARIO_KEYS:
        reason = f"a {base.kind} case takes no scenarios (kinds that do: {sorted(SCENARIO_KEYS)})"
        raise CaseError(source, [("scenarios", reason)])
    for index, output in enumerate(spec.outputs):
        if output not in MEASURES:
            raise CaseError(
                source, [(f"outputs.{index}", f"{output!r} is no common measure{did_you_mean(output, MEASURES)}")]
            )
    for scenario in scenario_set.scenario:  # a scenario the concept cannot represent: refused before any run
        scenario_overrides(base.kind, base_data, scenario, str(scenario_path))
    return ScenarioEvaluator(
        base_data,
        base_source,
        spec.fixed,
        spec.integrator,
        base.kind,
        tuple(scenario_set.scenario),
        tuple(spec.outputs),
        spec.design.runs_per_task or 1,
    )


def load_study(path) -> Study:
    """Read and validate a study file and its base case; :class:`CaseError` on bad input."""
    path = Path(path)
    source = str(path)
    spec = parse_case(read_case_data(path), source)
    if spec.kind != "study":
        raise CaseError(source, [("kind", f'a study file needs kind = "study" (got {spec.kind!r})')])
    if spec.function is not None:
        return Study(spec, source, None, FunctionEvaluator(spec.function, spec.design.runs_per_task or 512))
    base_path = (path.parent / spec.base_case).resolve()
    base = load_case(base_path)
    if base.kind not in RUNNABLE_KINDS:
        reason = f"must be a case that runs (kinds {sorted(RUNNABLE_KINDS)}; got kind {base.kind!r})"
        raise CaseError(source, [("base_case", reason)])
    base_data = read_case_data(base_path)
    known = _settable_keys(point_case_data(base_data, spec.fixed, {}))
    for group in ("factor", "noise"):
        for index, factor in enumerate(getattr(spec, group)):
            if factor.key not in known:
                raise CaseError(
                    source,
                    [
                        (
                            f"{group}.{index}.key",
                            f"the base case has no value {factor.key!r}{did_you_mean(factor.key, known)}",
                        )
                    ],
                )
    if spec.scenarios is None:
        evaluator = CaseEvaluator(
            base_data, str(base_path), spec.fixed, spec.integrator, spec.design.runs_per_task or 1
        )
    else:
        evaluator = _scenario_evaluator(spec, source, path.parent, base, base_data, str(base_path))
    references = {}
    for index, reference in enumerate(spec.references):
        reference_path = (path.parent / reference).resolve()
        case = load_case(reference_path)
        if case.kind != base.kind:
            raise CaseError(source, [(f"references.{index}", f"a {case.kind} case beside a {base.kind} base case")])
        references[case.name] = CaseEvaluator(read_case_data(reference_path), str(reference_path), {}, spec.integrator)
    return Study(spec, source, base_data, evaluator, references)
