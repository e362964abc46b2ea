"""report.html of a concept study: which concept, each at its optimum, on one page with its figures embedded.

Sections: the verdict in one sentence, the scenario set, the measures and
their weights, the concepts' fronts on the same axes, the chosen designs with
their parameter values, each optimum's outcome per scenario, the verdict per
scenario class, where each concept fails, the verdict's sensitivity to the
measure weights, and the provenance (files, seed). Each concept's own study
(levels 1 and 2) has its report in ``<concept>/report.html``, linked here.
Measures are shown in SI units (their unit in the column head).
"""

from __future__ import annotations

import html
from itertools import combinations
from pathlib import Path

import numpy as np

from ..cases.measures import MEASURES
from ..report.files import atomic_write
from ..report.html_blocks import figure_html, num
from ..report.html_blocks import table as html_table
from ..report.run_figures import plain_text
from .figures import StudyFigure, study_figure
from .report import REPORT_FILE, page, save_report_figures

__all__ = ["write_concept_report", "concept_figures"]

#: colours of the concepts, in the order of the concept study file
COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f")
#: most measure pairs drawn as fronts
MAX_PAIRS = 6


def _measure_label(measure: str) -> str:
    return f"{measure.replace('_', ' ')} [{MEASURES[measure][0]}]"


def concept_figures(result) -> list[StudyFigure]:
    """The fronts of every pair of measures (all concepts on the same axes) and the weight sensitivity."""
    spec = result.study.spec
    measures = list(spec.measures)
    concepts = [entry.name for entry in spec.concept]
    colours = dict(zip(concepts, COLOURS))
    figures = []
    pairs = list(combinations(measures, 2))[:MAX_PAIRS]
    if pairs:
        figure = study_figure(4.2 * min(len(pairs), 3), 3.6 * int(np.ceil(len(pairs) / 3)))
        for index, (x_measure, y_measure) in enumerate(pairs):
            axes = figure.add_subplot(int(np.ceil(len(pairs) / 3)), min(len(pairs), 3), index + 1)
            for concept in concepts:
                mine = result.robust[(result.robust["concept"] == concept) & result.robust["feasible"]]
                front = result.front[result.front["concept"] == concept]
                axes.scatter(mine[x_measure], mine[y_measure], s=10, alpha=0.3, color=colours[concept])
                axes.scatter(
                    front[x_measure], front[y_measure], s=22, color=colours[concept], label=plain_text(concept)
                )
                chosen = mine[mine["design"] == result.optima.designs.get(concept)]
                axes.scatter(
                    chosen[x_measure], chosen[y_measure], s=160, marker="*", color=colours[concept], edgecolor="k"
                )
            axes.set_xlabel(_measure_label(x_measure))
            axes.set_ylabel(_measure_label(y_measure))
            axes.grid(alpha=0.3)
            if index == 0:
                axes.legend(fontsize=8)
        figures.append(
            StudyFigure(
                "fronts",
                "The concepts' fronts on the same axes",
                "Every feasible design (faint), the designs on the combined front of all concepts (dots) and each "
                "concept's robust optimum (star); measures are the scenario-weighted means, all minimized.",
                figure,
            )
        )
    figure = study_figure(5.0, 3.0)
    axes = figure.add_subplot()
    shares = [result.sensitivity.get(concept, 0.0) * 100.0 for concept in concepts]
    axes.bar([plain_text(c) for c in concepts], shares, color=[colours[c] for c in concepts])
    axes.set_ylabel("wins [% of weight draws]")
    axes.set_ylim(0.0, 100.0)
    axes.grid(axis="y", alpha=0.3)
    figures.append(
        StudyFigure(
            "weight_sensitivity",
            "Sensitivity of the verdict to the measure weights",
            f"Share of {spec.weight_samples} measure-weight vectors, drawn uniformly on the simplex with seed "
            f"{spec.seed}, for which each concept's robust optimum scores best.",
            figure,
        )
    )
    return figures


def write_concept_report(result, folder=None, figures: bool = True) -> Path:
    """Write ``report.html`` of a concept study (and its figures as PNG) into ``folder`` (default: its own)."""
    out = Path(folder) if folder is not None else Path(result.folder)
    drawn = save_report_figures(lambda: concept_figures(result), out, figures)
    path = out / REPORT_FILE
    with atomic_write(path, "w", encoding="utf-8") as handle:
        handle.write(_page(result, drawn, figures))
    return path


def table(head, rows) -> str:
    """A table that scrolls sideways inside the page when it is wider than the page."""
    return f'<div class="scroll">{html_table(head, rows)}</div>'


def _e(text) -> str:
    return html.escape(str(text))


def _cells(values) -> list:
    return [num(value) for value in values]


def _page(result, drawn, figures: bool) -> str:
    spec, summary = result.study.spec, result.summary()
    drawn_by_key = {figure.key: figure_html(figure) for figure in drawn}
    sections = [
        ("scenarios", "Scenario set", _scenario_section(result)),
        ("measures", "Measures and weights", _measure_section(spec)),
        ("fronts", "Fronts of the concepts", drawn_by_key.get("fronts", "") + _front_counts(summary)),
        ("chosen", "Chosen designs", _chosen_section(result, summary)),
        ("per-scenario", "Outcome of each optimum per scenario", _per_scenario_section(result)),
        ("classes", "Verdict per scenario class", _class_section(summary)),
        ("failures", "Where each concept fails", _failure_section(summary)),
        ("sensitivity", "Sensitivity to the weights", drawn_by_key.get("weight_sensitivity", "") + _shares(summary)),
        ("provenance", "Provenance", _provenance_section(result)),
    ]
    winner = summary["winner"]
    intro = (
        f"<p>{_e(spec.description)}</p>"
        f'<p class="box"><b>Verdict:</b> {_e(winner)} at its robust optimum scores '
        f"{summary['chosen'][winner]['score']:.4g} (0 = the ideal of every measure on the combined front, 1 = its "
        f"nadir), against {_others(summary)}; it wins {summary['weight_sensitivity']['shares'][winner] * 100:.0f} % "
        "of random measure weightings.</p>"
    )
    meta = f"concept study; {len(spec.concept)} concepts, {len(result.study.scenario_set.scenario)} scenarios"
    return page(f"Concept study {spec.name}", meta, intro, sections, figures)


def _others(summary) -> str:
    others = [f"{_e(concept)} {chosen['score']:.4g}" for concept, chosen in summary["chosen"].items()]
    missing = [concept for concept in summary["failures"] if concept not in summary["chosen"]]
    text = ", ".join(others)
    if missing:
        text += "; no design of " + ", ".join(_e(c) for c in missing) + " engages in every scenario"
    return text


def _scenario_section(result) -> str:
    scenarios = result.study.scenario_set.scenario
    quantities = sorted({name for scenario in scenarios for name in scenario.given()})
    rows = [
        [_e(s.name), _e(s.scenario_class), num(s.weight), *[num(s.given().get(q)) for q in quantities]]
        for s in scenarios
    ]
    return table(["scenario", "class", "weight", *map(_e, quantities)], rows)


def _measure_section(spec) -> str:
    rows = [
        [_e(m), _e(MEASURES[m][0]), _e(MEASURES[m][1]), num(w)] for m, w in zip(spec.measures, spec.measure_weights)
    ]
    return table(["measure", "unit", "meaning", "weight"], rows)


def _front_counts(summary) -> str:
    rows = [[_e(concept), num(count)] for concept, count in summary["front"].items()]
    return "<p>Designs of each concept on the combined front:</p>" + table(["concept", "designs"], rows)


def _chosen_section(result, summary) -> str:
    measures = list(result.study.spec.measures)
    out = []
    for concept, chosen in summary["chosen"].items():
        inputs = ", ".join(f"<code>{_e(k)}</code> = {v:.6g}" for k, v in chosen["inputs"].items())
        out.append([_e(concept), num(chosen["score"]), inputs, *_cells(chosen["measures"][m] for m in measures)])
    head = ["concept", "score", "parameter values", *map(_measure_label, measures)]
    links = " ".join(f'<a href="{_e(c)}/{REPORT_FILE}">{_e(c)}</a>' for c in result.studies)
    return table(head, out) + f"<p>Each concept's own study (levels 1 and 2): {links}.</p>"


def _per_scenario_section(result) -> str:
    measures = list(result.study.spec.measures)
    chosen = result.rows[
        [result.optima.designs.get(c) == d for c, d in zip(result.rows["concept"], result.rows["design"])]
    ]
    rows = [
        [_e(r["scenario"]), _e(r["scenario_class"]), _e(r["concept"]), *_cells(r[m] for m in measures)]
        for _, r in chosen.sort_values(["scenario", "concept"]).iterrows()
    ]
    return table(["scenario", "class", "concept", *map(_measure_label, measures)], rows)


def _class_section(summary) -> str:
    concepts = list(summary["chosen"])
    rows = [
        [_e(name), _e(verdict["winner"]), *[num(verdict["scores"].get(c)) for c in concepts]]
        for name, verdict in summary["verdicts"].items()
    ]
    note = "<p>Scores on the class's scenarios alone, with the scaling of the whole set; none: the optimum fails.</p>"
    return table(["class", "winner", *[f"score {_e(c)}" for c in concepts]], rows) + note


def _failure_section(summary) -> str:
    rows = []
    for concept, found in summary["failures"].items():
        named = ", ".join(f"{_e(s)} ({n})" for s, n in found["by_scenario"].items()) or "none"
        rows.append([_e(concept), num(found["designs"]), num(found["failed"]), named])
    return table(["concept", "designs", "failed", "failed in scenario (designs)"], rows)


def _shares(summary) -> str:
    sensitivity = summary["weight_sensitivity"]
    rows = [[_e(c), num(share * 100.0)] for c, share in sensitivity["shares"].items()]
    return table(["concept", "wins [%]"], rows) + (
        f"<p>{sensitivity['samples']} weight vectors, seed {sensitivity['seed']}.</p>"
    )


def _provenance_section(result) -> str:
    study = result.study
    rows = [["concept study", f"<code>{_e(study.source)}</code>"]]
    rows += [[f"study of {_e(name)}", f"<code>{_e(s.source)}</code>"] for name, s in study.studies.items()]
    return table(["what", "file"], rows)
