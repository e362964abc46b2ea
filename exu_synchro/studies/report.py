"""report.html of a design study: one self-contained page with its figures embedded as base64 PNG.

The page loads nothing and runs no script (inline style, every figure a
``data:image/png;base64`` URI); the same PNGs are written into ``figures/``
of the study folder for slides. Sections: what was varied, the design, how the
runs went, the base case's outputs, the method's own results (figures and
their numbers: indices with confidence intervals, tornado numbers with the
log-log slopes, grid means with standard errors, the Pareto front and the
chosen designs), the statistics of every output, the failed runs and the
provenance (study file, base case, program versions). Wide tables scroll
sideways inside the page instead of widening it. Without figures the page keeps
its tables and says so at the top.

Output values are shown in the display units of the figures
(:func:`~exu_synchro.studies.figures.output_label`), factor values in the unit
of their key.
"""

from __future__ import annotations

import html
import json
from datetime import UTC, datetime
from pathlib import Path

from ..report.files import atomic_write, save_figure
from ..report.html_blocks import STYLE, ReportFigure, figure_html, num, signed, table
from ..report.run_figures import DPI
from .figures import factor_label, infeasible_mask, output_label, output_scale, study_figures
from .store import STUDY_FILE

__all__ = ["write_study_report", "page", "save_report_figures", "REPORT_FILE", "FIGURES_FOLDER"]

REPORT_FILE = "report.html"
FIGURES_FOLDER = "figures"

#: wide tables scroll inside the page; long words in text wrap
PAGE_STYLE = STYLE + (
    ".scroll { overflow-x: auto; max-width: 100%; } pre { overflow-x: auto; }\n"
    "h1, h2, h3, p, li, figcaption { overflow-wrap: anywhere; }\n"
)

#: distinct warning messages listed (a factor often changes only a number in them)
MAX_WARNINGS = 5

METHODS = {
    "one_at_a_time": "one factor at a time: each factor over its levels, the others at their nominal values",
    "grid": "full grid: every combination of the factors' levels",
    "latin_hypercube": "Latin hypercube sampling of the factors' ranges or distributions",
    "monte_carlo": "Monte Carlo sampling of the factors' ranges or distributions",
    "sobol": "Sobol sensitivity indices (Saltelli's sampling; first-order and total indices)",
    "morris": "Morris screening (elementary effects along random trajectories)",
    "optimisation": "Pareto optimisation with the genetic algorithm NSGA-II",
}
SECTION_TITLES = {
    "one_at_a_time": "One-at-a-time sensitivity",
    "grid": "Grid of the factors",
    "latin_hypercube": "Sampled outputs",
    "monte_carlo": "Sampled outputs",
    "sobol": "Sobol sensitivity indices",
    "morris": "Morris screening",
    "optimisation": "Pareto optimisation",
}


def write_study_report(result, folder=None, figures: bool = True) -> Path:
    """Write ``report.html`` of a finished study (and its figures as PNG) into ``folder``.

    Parameters
    ----------
    result : exu_synchro.studies.StudyResult
    folder : str or Path, optional
        Where the page goes (default: the study's folder).
    figures : bool
        Draw the figures; when false no PNG is written (those of an earlier
        report are removed: they would not match this page) and the page says
        that the figures were skipped.

    Returns
    -------
    Path
        The page.
    """
    out = Path(folder) if folder is not None else Path(result.folder)
    drawn = save_report_figures(lambda: study_figures(result), out, figures)
    path = out / REPORT_FILE
    with atomic_write(path, "w", encoding="utf-8") as handle:
        handle.write(_page(result, drawn, figures))
    return path


def save_report_figures(make_figures, folder: Path, figures: bool) -> list[ReportFigure]:
    """Draw ``make_figures()`` (figures with ``key``, ``figure``, ``title``, ``caption``) into ``folder/figures``.

    The PNGs of an earlier report are removed first (they would not match the
    new page); with ``figures`` false nothing is drawn.
    """
    figure_folder = Path(folder) / FIGURES_FOLDER
    figure_folder.mkdir(parents=True, exist_ok=True)
    for stale in figure_folder.glob("*.png"):
        stale.unlink()
    drawn = []
    if figures:
        for made in make_figures():
            path = save_figure(made.figure, figure_folder / f"{made.key}.png", DPI)
            drawn.append(ReportFigure(made.key, path, made.title, made.caption))
    return drawn


# -- the page ---------------------------------------------------------------------------------------


def _page(result, drawn, figures: bool) -> str:
    spec = result.study.spec
    method = spec.design.method
    sections = [
        ("factors", "What was varied", _factor_section(spec)),
        ("design", "Design", _design_section(result)),
        ("runs", "How the runs went", _engine_section(result)),
    ]
    if result.base_outputs:
        sections.append(("base-case", "Outputs of the base case", _base_section(result)))
    method_body = "".join(figure_html(figure) for figure in drawn) + _METHOD_TABLES[method](result)
    sections.append(("results", SECTION_TITLES[method], method_body))
    sections.append(("statistics", "Statistics of the outputs", _statistics_section(result)))
    if not result.failed.empty:
        sections.append(("failed", "Failed runs", _failed_section(result)))
    sections.append(("provenance", "Provenance", _provenance_section(result)))
    title = f"Study {spec.name}"
    meta = f"{html.escape(METHODS[method])}; {len(result.table)} runs, {len(result.failed)} failed"
    return page(title, meta, f"<p>{_text(spec.description)}</p>", sections, figures)


def page(title: str, meta: str, intro: str, sections, figures: bool) -> str:
    """A self-contained report page: title, meta line (the time is added), intro, contents and sections.

    ``sections`` are ``(anchor, title, HTML)``; ``meta`` and ``intro`` are HTML.
    Without figures the page says at the top that they were skipped.
    """
    toc = "".join(f'<li><a href="#{anchor}">{html.escape(heading)}</a></li>' for anchor, heading, _ in sections)
    body = "".join(
        f'<section id="{anchor}"><h2>{html.escape(heading)}</h2>{content}</section>'
        for anchor, heading, content in sections
    )
    created = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    skipped = (
        ""
        if figures
        else '<p class="box">Figures skipped: this page has the tables only; write the report with its figures '
        "to draw them.</p>"
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{html.escape(title)}</title><style>{PAGE_STYLE}</style></head><body><main>"
        f'<h1>{html.escape(title)}</h1><p class="meta">{meta}; report written {created}</p>{intro}{skipped}'
        f"<nav><ol>{toc}</ol></nav>{body}</main></body></html>\n"
    )


def _text(value) -> str:
    return html.escape(str(value)).replace("\n", "<br>")


def _scroll(content: str) -> str:
    return f'<div class="scroll">{content}</div>'


def _code(value) -> str:
    return f"<code>{html.escape(str(value))}</code>"


def _number(value) -> str:
    return num(value)[0]


def _factor_values(factor) -> str:
    if factor.values is not None:
        return ", ".join(_number(value) for value in factor.values)
    if factor.mean is not None:
        return f"mean {_number(factor.mean)}, standard deviation {_number(factor.std)}"
    levels = f", {factor.levels} levels" if factor.levels else ""
    return f"{_number(factor.low)} to {_number(factor.high)}{levels}"


def _factor_section(spec) -> str:
    rows = []
    for role, group in (("design factor", spec.factor), ("noise, drawn for each replicate", spec.noise)):
        for factor in group:
            distribution = "listed values" if factor.values is not None else factor.distribution.replace("_", "-")
            rows.append(
                [
                    _code(factor.key),
                    html.escape(factor_label(factor)),
                    _factor_values(factor),
                    html.escape(distribution + (", whole numbers" if factor.integer else "")),
                    num(factor.nominal) if factor.nominal is not None else "",
                    html.escape(role),
                ]
            )
    head = ["key", "label [unit]", "range or values", "distribution", "nominal", "role"]
    outputs = ", ".join(html.escape(output_label(output)) for output in spec.outputs)
    fixed = ""
    if spec.fixed:
        fixed = "<p>Set for every run: " + _code(json.dumps(spec.fixed, default=str)) + "</p>"
    return _scroll(table(head, rows)) + f"<p>Outputs: {outputs}.</p>" + fixed


def _design_section(result) -> str:
    spec = result.study.spec
    design = spec.design
    rows = [
        ["method", html.escape(METHODS[design.method])],
        ["runs", str(len(result.table))],
        ["seed", "none (the design is not random)" if design.seed is None else str(design.seed)],
        ["replicates of each design point", str(design.replicates)],
    ]
    if design.samples is not None:
        rows.append(["samples", str(design.samples)])
    if design.levels is not None:
        rows.append(["levels (Morris)", str(design.levels)])
    if spec.optimisation is not None:
        settings = spec.optimisation
        rows.append(["population, generations", f"{settings.population}, {settings.generations}"])
        for item in settings.objectives:
            rows.append(["objective", f"{item.sense} {html.escape(output_label(item.output))}"])
        for item in settings.constraints:
            bounds = [f"{name} {_number(bound)}" for name, bound in (("at least", item.min), ("at most", item.max))]
            given = [bound for bound, value in zip(bounds, (item.min, item.max)) if value is not None]
            relative = " times the base case's value" if item.relative_to_base else " (SI unit)"
            rows.append(["constraint", f"{html.escape(item.output)}: {' and '.join(given)}{relative}"])
    return _scroll(table(["what", "value"], rows))


def _engine_section(result) -> str:
    stats = result.stats
    rows = [
        ["runs asked for", num(stats.total)],
        ["taken from an earlier run of this study", num(stats.reused)],
        ["run now", num(stats.run)],
        ["failed", num(stats.failed)],
        ["wall time of the runs [s]", num(stats.wall_s)],
        ["start-up of the workers [s]", num(stats.startup_s)],
        ["workers", num(stats.workers)],
    ]
    warnings = sorted(_warnings(result.table).items(), key=lambda item: -item[1])
    text = ""
    if warnings:
        shown = warnings[:MAX_WARNINGS]
        items = "".join(f"<li>{html.escape(message)} ({count} runs)</li>" for message, count in shown)
        if len(warnings) > len(shown):
            items += f"<li>and {len(warnings) - len(shown)} other messages</li>"
        text = f"<p>Warnings of the runs, the most frequent first:</p><ul>{items}</ul>"
    return _scroll(table(["what", "value"], rows)) + text


def _warnings(frame) -> dict[str, int]:
    counts: dict[str, int] = {}
    if "warnings" not in frame:
        return counts
    for text in frame["warnings"].dropna():
        for message in json.loads(text):
            counts[message] = counts.get(message, 0) + 1
    return counts


def _base_section(result) -> str:
    rows = [
        [html.escape(output_label(output)), num(value, output_scale(output))]
        for output, value in result.base_outputs.items()
    ]
    return "<p>The base case ran once as it is, before the design.</p>" + _scroll(table(["output", "value"], rows))


def _statistics_section(result) -> str:
    stats = result.analysis["statistics"]
    head = ["output", "mean", "standard deviation", "standard error", "5 %", "median", "95 %"]
    rows = []
    for output in result.study.spec.outputs:
        if output not in stats:
            rows.append([html.escape(output_label(output)), *[("-", "num")] * 6])
            continue
        scale, entry = output_scale(output), stats[output]
        rows.append(
            [html.escape(output_label(output))]
            + [num(entry[key], scale) for key in ("mean", "std", "standard_error", "q05", "median", "q95")]
        )
    intro = f"<p>Over the {stats['runs'] - stats['failed']} successful runs of {stats['runs']}.</p>"
    return intro + _scroll(table(head, rows))


def _inputs(row, keys) -> str:
    return "<br>".join(f"{html.escape(key)} = {_number(row[key])}" for key in keys if key in row)


def _public(text: str, result) -> str:
    """A run's message without the machine's paths: the study file and the base case by their names."""
    sources = {result.study.source, getattr(result.study.evaluator, "source", None)}
    for source in sorted((s for s in sources if s), key=len, reverse=True):
        text = text.replace(str(Path(source).resolve()), Path(source).name).replace(source, Path(source).name)
    return text


def _failed_section(result) -> str:
    spec = result.study.spec
    keys = [factor.key for factor in spec.factor + spec.noise]
    rows = [
        [
            num(row["index"]),
            _inputs(row, keys),
            html.escape(str(row["status"])),
            _text(_public(str(row["error"]), result)),
        ]
        for row in result.failed.to_dict("records")
    ]
    return _scroll(table(["run", "inputs", "status", "message"], rows))


def _provenance_section(result) -> str:
    study = result.study
    spec = study.spec
    rows = [["study file", _code(Path(study.source).name)]]
    if spec.base_case is not None:
        rows.append(["base case", _code(Path(spec.base_case).name)])
        rows.append(["integrator", html.escape(spec.integrator)])
    else:
        rows.append(["test function", html.escape(spec.function)])
    description = Path(result.folder) / STUDY_FILE
    program = json.loads(description.read_text()).get("program", {}) if description.is_file() else {}
    names = {"source_sha256": "SHA-256 of the program's source"}
    rows += [[html.escape(names.get(name, name)), _code(value)] for name, value in program.items()]
    rows.append(["study folder (every run's row)", _code(result.folder)])
    return _scroll(table(["what", "value"], rows))


# -- the numbers of each method ---------------------------------------------------------------------


def _note(found: dict) -> str:
    return f'<p class="box error">{html.escape(found["note"])}</p>' if "note" in found else ""


def _index_tables(result, analysis: str, group: str, columns, head, scaled: bool) -> str:
    """One table per output of per-factor indices (Sobol, Morris); ``scaled``: in the output's display unit."""
    found = result.analysis[analysis]
    if "note" in found:
        return _note(found)
    labels = {f.key: factor_label(f) for f in result.study.spec.factor}
    parts = []
    for output, values in found[group].items():
        scale = output_scale(output) if scaled else 1.0
        rows = [
            [html.escape(labels[key])] + [num(values[name][k], scale) for name in columns]
            for k, key in enumerate(found["factors"])
        ]
        parts.append(f"<h3>{html.escape(output_label(output))}</h3>" + _scroll(table(["factor", *head], rows)))
    return "".join(parts)


def _sobol_tables(result) -> str:
    head = ["S1", "S1 95 % interval (&plusmn;)", "ST", "ST 95 % interval (&plusmn;)"]
    return _index_tables(result, "sobol", "indices", ("S1", "S1_conf", "ST", "ST_conf"), head, scaled=False)


def _morris_tables(result) -> str:
    head = ["mu*", "mu* 95 % interval (&plusmn;)", "sigma"]
    return _index_tables(result, "morris", "measures", ("mu_star", "mu_star_conf", "sigma"), head, scaled=True)


def _one_at_a_time_tables(result) -> str:
    found = result.analysis["one_at_a_time"]
    factors = {f.key: f for f in result.study.spec.factor}
    head = ["factor", "lowest level", "nominal", "highest level", "output at lowest", "output at highest", "swing"]
    parts = []
    for output in result.study.spec.outputs:
        scale = output_scale(output)
        swept = [
            (key, sweep, sweep["outputs"][output])
            for key, sweep in found["sweeps"].items()
            if output in sweep["outputs"]
        ]
        swings = {key: _swing(entry) for key, _, entry in swept}
        swept.sort(key=lambda item: -abs(swings[item[0]]) if swings[item[0]] is not None else 0.0)
        rows = [
            [
                html.escape(factor_label(factors[key])),
                num(entry["values"][0]),
                num(sweep["nominal"]),
                num(entry["values"][-1]),
                num(entry["at_low"], scale),
                num(entry["at_high"], scale),
                num(swings[key], scale),
                num(entry["log_log_slope"]),
            ]
            for key, sweep, entry in swept
        ]
        nominal = num(found["nominal_outputs"].get(output), scale)[0]
        parts.append(
            f"<h3>{html.escape(output_label(output))}</h3><p>At the nominal point: {nominal}. Sorted by the swing "
            "(output at the highest level minus at the lowest).</p>" + _scroll(table([*head, "log-log slope"], rows))
        )
    return "".join(parts)


def _swing(entry) -> float | None:
    if entry["at_low"] is None or entry["at_high"] is None:
        return None
    return entry["at_high"] - entry["at_low"]


def _grid_tables(result) -> str:
    spec = result.study.spec
    points = result.analysis["grid"]["points"]
    replicated = any(point["replicates"] > 1 for point in points)
    head = [html.escape(factor_label(f)) for f in spec.factor] + ["runs", "failed"]
    for output in spec.outputs:
        head.append(f"{html.escape(output_label(output))} mean")
        if replicated:
            head.append("standard error")
    rows = []
    for point in points:
        row = [num(point["factors"][f.key]) for f in spec.factor] + [num(point["replicates"]), num(point["failed"])]
        for output in spec.outputs:
            entry, scale = point.get(output, {}), output_scale(output)
            row.append(num(entry.get("mean"), scale))
            if replicated:
                row.append(num(entry.get("standard_error"), scale))
        rows.append(row)
    return _scroll(table(head, rows)) + _engagement_table(result)


def _engagement_table(result) -> str:
    """The minimum engagement speed per level beside the energy criterion (studies.engagement), if any."""
    engagement = result.analysis.get("engagement")
    if engagement is None:
        return ""
    factor = next(f for f in result.study.spec.factor if f.key == engagement["factor"])
    head = [
        html.escape(factor_label(factor)),
        "highest not engaged [rpm]",
        "lowest engaged [rpm]",
        "estimate [rpm]",
        "eqs. 1-3 [rpm]",
        "deviation",
        "eqs. 1-3 with face friction [rpm]",
        "deviation",
    ]
    rows = [
        [
            num(level["value"]),
            num(level.get("highest_not_engaged")),
            num(level.get("lowest_engaged")) if level["monotonic"] else (f"{num(level['lowest_engaged'])[0]} *", "num"),
            num(level.get("estimate_rpm")),
            num(level.get("energy_criterion_rpm")),
            (signed(_percent(level.get("deviation_from_energy_criterion"))), "num"),
            num(level.get("energy_criterion_with_friction_rpm")),
            (signed(_percent(level.get("deviation_from_energy_criterion_with_friction"))), "num"),
        ]
        for level in engagement["levels"]
    ]
    intro = (
        "<h3>Minimum engagement speed</h3><p>Per level, the speed difference from which every faster run "
        "engaged, bracketed by the grid's speed levels, beside the energy criterion of seed 002 eqs. 1-3 "
        "(ideal: the torque springs absorb the relative kinetic energy; with the friction of the prong on "
        "the dog gear's face over the opening angle booked as a loss). The estimate is the middle of the bracket; "
        "refine the speed levels for a sharper threshold. * a slower run engaged as well (an alignment effect).</p>"
    )
    return intro + _scroll(table(head, rows))


def _percent(fraction):
    return None if fraction is None else 100.0 * fraction


def _sample_tables(result) -> str:
    """Spearman's rank correlation of each output with each factor over the successful runs."""
    spec = result.study.spec
    ok = result.table[result.table["status"] == "ok"]
    keys = [f.key for f in spec.factor]
    outputs = [output for output in spec.outputs if output in ok]
    if len(ok) < 3 or not outputs:
        return ""
    ranks = ok[keys + outputs].astype(float).rank()
    correlation = ranks.corr()
    rows = [
        [html.escape(factor_label(f))] + [num(correlation.loc[f.key, output]) for output in outputs]
        for f in spec.factor
    ]
    head = ["factor", *(html.escape(output_label(output)) for output in outputs)]
    return (
        "<h3>Rank correlation of the outputs with the factors</h3><p>Spearman's coefficient: +1 when the output "
        "grows with the factor in every run, -1 when it falls, near 0 without a monotonic trend.</p>"
        + _scroll(table(head, rows))
    )


def _pareto_tables(result) -> str:
    found = result.analysis["pareto"]
    if not found["front"]:
        return _note(found) or "<p>No run reached the front.</p>"
    spec, table_ = result.study.spec, result.table
    by_index = table_.set_index("index", drop=False)
    objectives = [item.output for item in spec.optimisation.objectives]
    head = ["run", "generation"] + [html.escape(factor_label(f)) for f in spec.factor]
    head += [html.escape(output_label(output)) for output in objectives]

    def cells(index):
        row = by_index.loc[index]
        values = [num(row["index"]), num(row["generation"])] + [num(row[f.key]) for f in spec.factor]
        return values + [num(row[output], output_scale(output)) for output in objectives]

    chosen = [[html.escape(name)] + cells(index) for name, index in found["chosen"].items()]
    infeasible = int(infeasible_mask(result).sum())
    summary = (
        f"<p>{found['feasible']} of {len(table_)} runs are feasible ({infeasible} violate a constraint, "
        f"{len(result.failed)} failed); {len(found['front'])} are on the Pareto front. Chosen: the best run "
        "for each objective and the compromise, the front's run nearest to the ideal point with the objectives "
        "scaled to [0, 1] over the front.</p>"
    )
    return (
        summary
        + "<h3>Chosen designs</h3>"
        + _scroll(table(["design", *head], chosen))
        + "<h3>The Pareto front</h3>"
        + _scroll(table(head, [cells(index) for index in found["front"]]))
        + _reference_table(found, objectives)
    )


def _reference_table(found, objectives) -> str:
    """The study's reference cases against the front: which front runs beat each on every objective."""
    compared = found.get("against_references") or {}
    if not compared:
        return ""
    rows = []
    for label, entry in compared.items():
        if "note" in entry:
            rows.append([html.escape(label), *([""] * len(objectives)), html.escape(entry["note"])])
            continue
        beaten = entry["dominated_by"]
        verdict = (
            f"beaten on every objective by {len(beaten)} front run(s): " + ", ".join(map(str, beaten[:8]))
            if beaten
            else "no front run is at least as good on every objective (see the values beside)"
        )
        values = [num(entry["outputs"].get(output), output_scale(output)) for output in objectives]
        rows.append([html.escape(label), *values, html.escape(verdict)])
    head = ["reference case", *(html.escape(output_label(output)) for output in objectives), "against the front"]
    return (
        "<h3>Against the reference cases</h3><p>Each reference case run once with the same integrator; a front "
        "run beats it when it is at least as good on every objective and better on one.</p>"
        + _scroll(table(head, rows))
    )


_METHOD_TABLES = {
    "sobol": _sobol_tables,
    "morris": _morris_tables,
    "one_at_a_time": _one_at_a_time_tables,
    "grid": _grid_tables,
    "latin_hypercube": _sample_tables,
    "monte_carlo": _sample_tables,
    "optimisation": _pareto_tables,
}
