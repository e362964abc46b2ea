"""A concept study: each concept's own study over one scenario set, then the best concept (seed 000's level 3).

:func:`load_concept_study` validates the concept study file, its scenario set
and every concept's study file (each must run over the same scenario set and
give the measures the concept study weighs); :meth:`ConceptStudy.run` runs the
concepts' studies one after the other on the study engine (each into its own
folder ``<out>/<concept>/``, with its own store: a concept study that was
killed resumes where its rows end) and answers level 3 from their rows
(:mod:`~exu_synchro.studies.concepts`): the combined front, each concept's
robust optimum with its parameter values, the verdict per scenario class,
where each concept fails and the verdict's sensitivity to the measure weights.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..cases import CaseError, load_case, parse_case, read_case_data
from . import concepts
from .scenarios import scenario_column
from .study import load_study

__all__ = ["ConceptStudy", "ConceptStudyResult", "load_concept_study", "scenario_rows", "SUMMARY_FILE"]

SUMMARY_FILE = "concept_study.json"


def load_concept_study(path) -> ConceptStudy:
    """Read and validate a concept study file and the studies it names; :class:`CaseError` on bad input."""
    path = Path(path)
    source = str(path)
    spec = parse_case(read_case_data(path), source)
    if spec.kind != "concept_study":
        raise CaseError(source, [("kind", f'a concept study needs kind = "concept_study" (got {spec.kind!r})')])
    scenario_path = (path.parent / spec.scenarios).resolve()
    scenario_set = load_case(scenario_path)
    if scenario_set.kind != "scenario_set":
        raise CaseError(source, [("scenarios", f"must be a scenario set (got kind {scenario_set.kind!r})")])
    studies = {}
    for index, entry in enumerate(spec.concept):
        study_path = (path.parent / entry.study).resolve()
        study = load_study(study_path)
        own = (study_path.parent / study.spec.scenarios).resolve() if study.spec.scenarios else None
        if own != scenario_path:
            reason = f"runs over {own or 'no scenario set'}, not the concept study's {scenario_path}"
            raise CaseError(source, [(f"concept.{index}.study", reason)])
        missing = [measure for measure in spec.measures if measure not in study.spec.outputs]
        if missing:
            reason = f"its outputs lack the measure(s) {missing} the concept study weighs"
            raise CaseError(source, [(f"concept.{index}.study", reason)])
        studies[entry.name] = study
    return ConceptStudy(spec, source, scenario_set, studies)


def scenario_rows(concept: str, table, scenario_set, measures):
    """One row per (design, scenario) of a concept study's table, for :mod:`~exu_synchro.studies.concepts`.

    A design is a row of the concept's study (its ``run_id``); a design whose
    run failed fails in every scenario (its row says in which it stopped).
    """
    import pandas as pd

    records = []
    for _, row in table.iterrows():
        for scenario in scenario_set.scenario:
            values = {measure: row.get(scenario_column(scenario.name, measure), np.nan) for measure in measures}
            records.append(
                {
                    "concept": concept,
                    "design": row["run_id"],
                    "scenario": scenario.name,
                    "scenario_class": scenario.scenario_class,
                    "weight": scenario.weight,
                    "status": row["status"] if row["status"] == "ok" else f"{row['status']}: {row['error']}",
                    **{measure: float(value) for measure, value in values.items()},
                }
            )
    return pd.DataFrame(records)


def _finite(value: float):
    """A score for JSON: None where the concept failed (an infinite score)."""
    return float(value) if np.isfinite(value) else None


@dataclass
class ConceptStudy:
    """A validated concept study: its file's data, the scenario set and each concept's study."""

    spec: object
    source: str
    scenario_set: object
    studies: dict

    @property
    def name(self) -> str:
        return self.spec.name

    def run(self, out_dir=None, *, scheduler=None, workers: int | None = None, progress: bool = True):
        """Run every concept's study (what its store lacks) and answer level 3; a :class:`ConceptStudyResult`."""
        import pandas as pd

        folder = Path(out_dir) if out_dir is not None else Path("out") / "studies" / self.name
        results = {}
        for name, study in self.studies.items():
            results[name] = study.run(folder / name, scheduler=scheduler, workers=workers, progress=progress)
            results[name].analyse()
        measures = list(self.spec.measures)
        rows = pd.concat(
            [scenario_rows(name, result.table, self.scenario_set, measures) for name, result in results.items()],
            ignore_index=True,
        )
        return ConceptStudyResult(self, folder, results, rows).answer()


@dataclass
class ConceptStudyResult:
    """Level 3 of a concept study: the rows, the robust measures, the front, the optima, the verdicts.

    Attributes
    ----------
    study : ConceptStudy
    folder : Path
    studies : dict of concept -> StudyResult
        Each concept's own study (levels 1 and 2), with its own report.
    rows : pandas.DataFrame
        One row per (concept, design, scenario) (:func:`scenario_rows`).
    robust, front : pandas.DataFrame
        Filled by :meth:`answer`: the robust measures of every design, the combined front.
    optima : concepts.ConceptOptima
    verdicts : dict
        Per scenario class: the winner and the scores.
    sensitivity : dict
        Per concept: its share of wins over random measure weights.
    """

    study: ConceptStudy
    folder: Path
    studies: dict
    rows: object
    robust: object = None
    front: object = None
    optima: object = None
    verdicts: dict = field(default_factory=dict)
    sensitivity: dict = field(default_factory=dict)

    def answer(self) -> ConceptStudyResult:
        spec = self.study.spec
        measures = list(spec.measures)
        self.robust = concepts.robust_measures(self.rows, measures)
        self.front = concepts.combined_front(self.robust, measures)
        self.optima = concepts.concept_optima(self.robust, measures, spec.measure_weights)
        self.verdicts = concepts.verdict_by_class(self.rows, self.optima, spec.measure_weights)
        self.sensitivity = concepts.weight_sensitivity(self.robust, measures, spec.weight_samples, spec.seed)
        return self

    def design_inputs(self, concept: str, design: str) -> dict:
        """The factor values of one design of a concept (by its study's factor keys)."""
        result = self.studies[concept]
        keys = [factor.key for factor in result.study.spec.factor]
        row = result.table[result.table["run_id"] == design].iloc[0]
        return {key: float(row[key]) for key in keys}

    def failures(self) -> dict:
        """Per concept: how many designs failed in some scenario, and the scenarios named, most frequent first."""
        found = {}
        for concept, result in self.studies.items():
            failed = result.table[result.table["status"] != "ok"]
            named: dict[str, int] = {}
            for error in failed["error"]:
                scenario = error.split(":", 1)[0].removeprefix("scenario ") if error.startswith("scenario ") else "-"
                named[scenario] = named.get(scenario, 0) + 1
            found[concept] = {
                "designs": int(len(result.table)),
                "failed": int(len(failed)),
                "by_scenario": dict(sorted(named.items(), key=lambda item: -item[1])),
            }
        return found

    def summary(self) -> dict:
        """What ``concept_study.json`` holds (JSON-ready)."""
        spec, optima = self.study.spec, self.optima
        chosen = {}
        for concept, design in optima.designs.items():
            robust = self.robust[(self.robust["concept"] == concept) & (self.robust["design"] == design)].iloc[0]
            chosen[concept] = {
                "design": design,
                "score": optima.scores[concept],
                "inputs": self.design_inputs(concept, design),
                "measures": {measure: float(robust[measure]) for measure in spec.measures},
            }
        return {
            "name": spec.name,
            "measures": list(spec.measures),
            "measure_weights": list(spec.measure_weights),
            "scenarios": [scenario.model_dump(mode="json") for scenario in self.study.scenario_set.scenario],
            "winner": optima.winner,
            "chosen": chosen,
            "scaling": {"ideal": optima.ideal.tolist(), "nadir": optima.nadir.tolist()},
            "verdicts": {
                name: {"winner": verdict["winner"], "scores": {c: _finite(v) for c, v in verdict["scores"].items()}}
                for name, verdict in self.verdicts.items()
            },
            "weight_sensitivity": {"seed": spec.seed, "samples": spec.weight_samples, "shares": self.sensitivity},
            "front": {
                concept: int(count) for concept, count in self.front["concept"].value_counts().sort_index().items()
            },
            "failures": self.failures(),
        }

    def save(self, figures: bool = True) -> Path:
        """Write ``concept_study.json``, every concept's own report and ``report.html``; the report's path."""
        from ..report.files import atomic_write
        from .concept_report import write_concept_report

        self.folder.mkdir(parents=True, exist_ok=True)
        for result in self.studies.values():
            result.save(figures)
        with atomic_write(self.folder / SUMMARY_FILE, "w") as handle:
            handle.write(json.dumps(self.summary(), indent=2, default=float) + "\n")
        return write_concept_report(self, self.folder, figures)
