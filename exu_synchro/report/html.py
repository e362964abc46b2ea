"""report.html: one self-contained page per comparison (figures embedded as base64 PNG).

The page has no scripts and loads nothing: styles are inline, every figure is a
``data:image/png;base64`` URI, and the same PNGs are written beside the page
for slides. Sections: summary (with seed 003's conclusion checked), the cases
and their parameters with the provenance comments of the case files, the phase
timeline, time-history overlays, the pin-load heat map, the wear maps (seed
Figs. 13 and 14), the duty cycle when one was given, the verdict table, failed
cases and the definitions. Without figures (``--no-figures``) the page keeps
its tables and says at the top that the figures were skipped.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from importlib.metadata import version
from pathlib import Path

from ..cases.provenance import ParameterLine, read_provenance
from . import comparison_figures as plots
from .files import atomic_write
from .html_blocks import STYLE, ReportFigure, figure_html, mark, num, signed, table
from .text import format_value, short_labels, verdict_sentence

__all__ = ["write_report"]


# -- the page ---------------------------------------------------------------------------------------


def write_report(comparison, out_dir, schedule=None, figures: bool = True) -> dict[str, Path]:
    """Draw the figures, write them as PNG into ``out_dir`` and write ``out_dir/report.html``.

    Parameters
    ----------
    comparison : exu_synchro.comparison.Comparison
    out_dir : str or Path
    schedule : exu_synchro.cases.DutyCycle, optional
        The duty cycle the comparison used (for its provenance).
    figures : bool
        Draw the figures; when false no PNG is written (those of an earlier
        report in ``out_dir`` are removed: they would not match this page)
        and the page says that the figures were skipped.

    Returns
    -------
    dict of name -> Path
        ``report`` and one entry per figure.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = [run.result for run in comparison.good]
    names = [result.name for result in results]
    labels = short_labels(names)
    if figures:
        drawn = _draw_figures(comparison, results, labels, plots.case_colours(names), out)
    else:
        drawn = []
        for stale in out.glob("*.png"):
            stale.unlink()
    page = _page(comparison, results, labels, drawn, schedule, figures)
    path = out / "report.html"
    with atomic_write(path, "w", encoding="utf-8") as handle:
        handle.write(page)
    files = {"report": path}
    files.update({figure.key: figure.path for figure in drawn})
    return files


def _draw_figures(comparison, results, labels, colours, out: Path) -> list[ReportFigure]:
    data = comparison.data
    drawn: list[ReportFigure] = []

    def save(key: str, title: str, caption: str, draw, *args):
        path = out / f"{key}.png"
        figure = draw(*args, path=path)
        plots.close(figure)
        drawn.append(ReportFigure(key, path, title, caption))

    save(
        "phase_timeline",
        "Phase timeline",
        "Phases of every case on one time axis; triangles mark the "
        "dog-teeth strikes, the number at the right is the shift time.",
        plots.phase_timeline,
        results,
        labels,
    )
    for kind in dict.fromkeys(result.kind for result in results):
        group = [result for result in results if result.kind == kind]
        what = (
            "pin speed, sleeve displacement and pin contact force"
            if kind == "gearshift"
            else "sleeve displacement, slip speed and shift force"
        )
        save(
            f"overlays_{kind}",
            f"Time histories ({kind})",
            f"Overlays of {what}; the dotted lines mark each case's end of synchronization.",
            plots.time_history_overlays,
            group,
            labels,
            colours,
        )
    gearshifts = [result for result in results if result.kind == "gearshift"]
    if gearshifts:
        wears = {result.name: result.wear for result in gearshifts}
        save(
            "pin_load_heat_map",
            "Load over the pin nodes and time",
            "Node load (drive plus return flank) "
            "of every engaged pin node over time, one colour scale for all cases; dashed lines are phase "
            "changes.",
            plots.pin_load_heat_map,
            gearshifts,
            labels,
        )
        save(
            "pin_wear_vs_node",
            "Pin wear along the pin (seed Fig. 14)",
            "Cumulative Reye wear of each engaged "
            "node up to the cam angle given in the legend, in percent of the largest final node wear of all "
            "cases.",
            plots.pin_wear_vs_node,
            wears,
            labels,
        )
        save(
            "groove_wear_vs_angle",
            "Groove wear along the rise (seed Fig. 13)",
            "Groove wear per degree of "
            "groove angle over the part of the rise the pin swept, in percent of the largest peak of all "
            "cases.",
            plots.groove_wear_vs_angle,
            wears,
            labels,
            colours,
        )
    if data["reference"] is not None and len(results) > 1:
        save(
            "metrics_relative",
            "Metrics relative to the reference",
            "Every verdict metric of the other cases "
            f"as a change from the reference case {labels[data['reference']]}; read the direction in the label.",
            plots.metrics_relative_to_reference,
            data["verdict"],
            data["reference"],
            labels,
            colours,
        )
    duty = data.get("duty_cycle")
    if duty and comparison.duty_tracks:
        basis = duty["counts_basis"]
        save(
            "duty_cycle_wear",
            "Duty-cycle wear per engaged gear",
            "Wear summed over the schedule (count x "
            "wear of one shift) on the pin face and groove rise that engage each gear.",
            plots.duty_cycle_wear,
            comparison.duty_tracks,
            labels,
            colours,
            basis,
        )
        save(
            "duty_cycle_shares",
            "Contribution of each shift",
            "Count x wear of one shift for every line of the schedule.",
            plots.duty_cycle_shares,
            {name: duty["cases"][name] for name in comparison.duty_tracks},
            labels,
            colours,
            basis,
        )
    return drawn


def _page(comparison, results, labels, drawn: Sequence[ReportFigure], schedule, figures: bool = True) -> str:
    data = comparison.data
    by_key = {figure.key: figure for figure in drawn}

    def shown(key: str) -> str:
        return figure_html(by_key[key]) if key in by_key else ""

    sections: list[tuple[str, str, str]] = []  # (anchor, title, body)
    sections.append(("summary", "Summary", _summary(comparison, labels)))
    sections.append(("cases", "Cases and parameters", _cases_section(comparison, results, labels)))
    sections.append(("timeline", "Phase timeline", shown("phase_timeline") + _phase_table(results, labels)))
    overlays = "".join(figure_html(drawn) for key, drawn in by_key.items() if key.startswith("overlays_"))
    if overlays:
        sections.append(("overlays", "Time histories", overlays))
    if "pin_load_heat_map" in by_key:
        sections.append(("heat-map", "Pin load over node and time", shown("pin_load_heat_map")))
    if any(result.kind == "gearshift" for result in results):
        wear = shown("pin_wear_vs_node") + shown("groove_wear_vs_angle") + _wear_table(data, labels)
        sections.append(("wear", "Wear maps" if figures else "Wear", wear))
    if data.get("duty_cycle"):
        sections.append(("duty-cycle", "Duty cycle", _duty_section(data["duty_cycle"], labels, by_key, schedule)))
    verdict = _verdict_table(data, labels) + shown("metrics_relative")
    sections.append(("verdict", "Verdict: which case wins each metric", verdict))
    if data["failed"]:
        sections.append(("failed", "Cases that did not run", _failed_table(data["failed"])))
    sections.append(("definitions", "Definitions", _definitions(data)))
    title = "Comparison of " + ", ".join(labels[result.name] for result in results)
    toc = "".join(f'<li><a href="#{anchor}">{html.escape(heading)}</a></li>' for anchor, heading, _ in sections)
    body = "".join(
        f'<section id="{anchor}"><h2>{html.escape(heading)}</h2>{content}</section>'
        for anchor, heading, content in sections
    )
    meta = (
        f"created {html.escape(data['created'])} by exu_synchro {version('exu-synchro')}, integrator "
        f"{html.escape(data['integrator'])}, {len(results)} case(s), wall time {data.get('wall_time', 0.0):.1f} s"
    )
    if data.get("command"):
        meta += f"<br><code>{html.escape(data['command'])}</code>"
    skipped = (
        ""
        if figures
        else '<p class="box">Figures skipped (<code>--no-figures</code>): this page has the tables and the '
        "verdicts only; run the command without <code>--no-figures</code> to draw them.</p>"
    )
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        '<link rel="icon" href="data:,">'
        f"<title>{html.escape(title)}</title><style>{STYLE}</style></head><body><main>"
        f'<h1>{html.escape(title)}</h1><p class="meta">{meta}</p>{skipped}<nav><ol>{toc}</ol></nav>{body}'
        "</main></body></html>\n"
    )


def _summary(comparison, labels) -> str:
    data = comparison.data
    parts = []
    if data["failed"]:
        names = ", ".join(html.escape(Path(entry["file"]).name) for entry in data["failed"])
        parts.append(
            f'<div class="box error"><b>{len(data["failed"])} case(s) did not run:</b> {names} '
            '(<a href="#failed">details</a>). The comparison below covers the others.</div>'
        )
    duty = data.get("duty_cycle")
    if duty:
        broken = [name for name, case in duty["cases"].items() if case["status"] != "ok"]
        if broken:
            parts.append(
                f'<div class="box error"><b>Duty cycle incomplete for</b> '
                f"{', '.join(html.escape(labels.get(n, n)) for n in broken)} (a shift failed, see "
                '<a href="#duty-cycle">duty cycle</a>).</div>'
            )
    seed = data.get("seed_003")
    if seed:
        change = seed["cycloidal_minus_constant_speed_percent"]
        cases = data["cases"]
        cyc, con = cases[seed["cycloidal"]], cases[seed["constant_speed"]]
        parts.append(
            '<div class="box"><b>Seed 003\'s conclusion</b> (cycloidal groove dynamically smoother, but it wears '
            f"the groove a few percent more), checked on the {html.escape(seed['shift'])} pair: "
            f"<br>smoother: {mark(seed['cycloidal_smoother'])}: the cycloidal lift is C{cyc['law_continuity']} "
            f"with no velocity step, the constant-speed lift C{con['law_continuity']} with a "
            f"{con['groove_velocity_step']:.3f} m/s step at both ends of the rise (an impulse on the pin); "
            f"<br>wears the groove more: {mark(seed['cycloidal_wears_groove_more'])}: peak groove wear "
            f"{signed(change['wear_groove_peak'])}, mean groove wear {signed(change['wear_groove_mean'])}, "
            f"total wear {signed(change['wear_total'])}, peak pin wear {signed(change['wear_pin_peak'])}; "
            f"<br>also (cycloidal relative to constant speed): shift time {signed(change['shift_time'])}, peak "
            f"groove speed {signed(change['peak_groove_speed'])}, peak pin force "
            f"{signed(change['peak_pin_force'])}, fastest dog-teeth strike {signed(change['max_impact_speed'])}. "
            f"<b>Reproduced: {mark(seed['reproduced'])}</b>.</div>"
        )
    winners = [row for row in data["verdict"] if row["runner_up"] is not None and not row["tie"]]
    tally: dict[str, int] = {}
    for row in winners:
        tally[row["winner"]] = tally.get(row["winner"], 0) + 1
    if tally:
        ranking = ", ".join(
            f"{html.escape(labels[name])} {count}" for name, count in sorted(tally.items(), key=lambda item: -item[1])
        )
        ties = sum(1 for row in data["verdict"] if row["tie"])
        parts.append(
            f"<p>Metrics won (ties within the metric's tolerance not counted, {ties} tie(s)): {ranking}. "
            'See the <a href="#verdict">verdict table</a>.</p>'
        )
    return "".join(parts) or "<p>Nothing to compare.</p>"


def _cases_section(comparison, results, labels) -> str:
    data = comparison.data
    provenance = {result.name: read_provenance(data["cases"][result.name]["file"]) for result in results}
    overview = []
    for result in results:
        metrics = data["cases"][result.name]
        description = next((str(line.value) for line in provenance[result.name][1] if line.key == "description"), "")
        overview.append(
            [
                html.escape(labels[result.name]),
                f"<code>{html.escape(result.name)}</code>",
                f"<code>{html.escape(metrics['file'])}</code>",
                html.escape(result.kind),
                html.escape(str(metrics.get("profile", "-"))),
                html.escape(str(metrics.get("shift", "-"))),
                html.escape(description),
            ]
        )
    text = table(["label", "case", "file", "kind", "motion law", "shift", "description"], overview)
    headers = {" ".join(header) for header, _ in provenance.values() if header}
    for header in headers:
        owners = [labels[name] for name, (lines, _) in provenance.items() if " ".join(lines) == header]
        who = "all cases" if len(owners) == len(provenance) else ", ".join(owners)
        text += f"<p><b>Case file header ({html.escape(who)})</b>: {html.escape(header)}</p>"
    keys: list[str] = []
    values: dict[str, dict[str, ParameterLine]] = {}
    for name, (_, lines) in provenance.items():
        for line in lines:
            if line.key in ("kind", "name", "description"):
                continue
            if line.key not in values:
                keys.append(line.key)
                values[line.key] = {}
            values[line.key][name] = line
    rows, classes = [], []
    names = list(provenance)
    for key in keys:
        entries = values[key]
        shown = [_value_text(entries[name].value) if name in entries else "-" for name in names]
        comments = {entries[name].provenance for name in entries}
        if len(comments) == 1:
            prov = html.escape(comments.pop())
        else:
            prov = "<br>".join(
                f"{html.escape(labels[name])}: {html.escape(entries[name].provenance)}"
                for name in names
                if name in entries
            )
        rows.append([f"<code>{html.escape(key)}</code>", *[(html.escape(v), "num") for v in shown], (prov, "prov")])
        classes.append("differs" if len(set(shown)) > 1 else "")
    differing = [key for key, css in zip(keys, classes) if css]
    text += (
        "<p>Every value of the case files, with the provenance comment written beside it (or directly "
        "above it). Rows where the cases differ are highlighted; the cases differ in "
        + (", ".join(f"<code>{html.escape(key)}</code>" for key in differing) or "nothing")
        + ".</p>"
    )
    text += table(["parameter", *[html.escape(labels[n]) for n in names], "provenance"], rows, classes)
    return text


def _value_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return "[" + ", ".join(_value_text(v) for v in value) + "]"
    return str(value)


def _phase_table(results, labels) -> str:
    rows = []
    phase_names = list(dict.fromkeys(phase.name for result in results for phase in result.phases))
    for result in results:
        durations = result.phase_durations()
        impacts = result.metrics.get("impacts", [])
        speeds = ", ".join(f"{abs(impact['relative_speed']):.3f}" for impact in impacts) or "-"
        rows.append(
            [
                html.escape(labels[result.name]),
                *[num(durations.get(name), 1e3) if name in durations else ("-", "num") for name in phase_names],
                num(result.metrics["synchronization_time"], 1e3),
                num(result.metrics["shift_time"], 1e3),
                (str(len(impacts)), "num"),
                (speeds, "num"),
            ]
        )
    head = [
        "case",
        *[f"{html.escape(name)} [ms]" for name in phase_names],
        "synchronized [ms]",
        "meshed [ms]",
        "strikes",
        "strike speeds [m/s]",
    ]
    return table(head, rows)


def _wear_table(data, labels) -> str:
    columns = (
        ("wear_pin_peak", "pin peak [c_w]"),
        ("wear_pin_mean", "pin mean [c_w]"),
        ("pin_uniformity_index", "pin U"),
        ("pin_wear_cov", "pin CoV"),
        ("wear_groove_peak", "groove peak [c_w/deg]"),
        ("wear_groove_mean", "groove mean [c_w/deg]"),
        ("groove_uniformity_index", "groove U"),
        ("groove_wear_cov", "groove CoV"),
        ("wear_total", "total [c_w]"),
    )
    rows = [
        [html.escape(labels[name]), *[num(metrics.get(key)) for key, _ in columns]]
        for name, metrics in data["cases"].items()
        if metrics["kind"] == "gearshift"
    ]
    return (
        "<p>U is the wear uniformity index mean/max over all engaged nodes (all swept groove bins); CoV "
        'the coefficient of variation over the same set (see <a href="#definitions">definitions</a>).</p>'
        + table(["case", *[html.escape(title) for _, title in columns]], rows)
    )


def _verdict_table(data, labels) -> str:
    names = list(data["cases"])
    rows, classes = [], []
    for row in data["verdict"]:
        cells = []
        for name in names:
            value = row["values"].get(name)
            css = "num"
            if value is not None and row["runner_up"] is not None and not row["tie"]:
                css += " best" if name == row["winner"] else (" worst" if name == row["worst"] else "")
            cells.append((html.escape(format_value(value)), css))
        rows.append(
            [
                html.escape(row["label"]),
                html.escape(row["unit"]),
                html.escape(row["better"]),
                (f"{row['tolerance_percent']:g} %", "num"),
                *cells,
                html.escape(verdict_sentence(row, labels)),
            ]
        )
        classes.append("tie" if row["tie"] else "")
    head = [
        "metric",
        "unit",
        "better",
        "tie below",
        *[html.escape(labels[n]) for n in names],
        "verdict (margin over the runner-up)",
    ]
    return (
        "<p>Green: the winner, red: the worst case. A margin below the metric's tolerance (column "
        "<i>tie below</i>, in percent of the runner-up's value; the step-halving study behind it is in the "
        "definitions) is a tie (grey).</p>" + table(head, rows, classes)
    )


def _duty_section(duty, labels, by_key, schedule) -> str:
    names = [name for name in duty["cases"]]
    text = (
        f"<p>{html.escape(duty['description'])} (<code>{html.escape(duty['file'])}</code>, counts "
        f"{html.escape(duty['counts_basis'])}). Each line of the schedule is simulated once per case with "
        "that case's gearbox, cam, pin, fork, synchronizer and dog teeth and the schedule's gears and "
        "vehicle speed; its wear times its count is summed per engaged gear.</p>"
    )
    provenance = {}
    if schedule is not None and duty.get("file") and Path(duty["file"]).is_file():
        provenance = {line.key: line.provenance for line in read_provenance(duty["file"])[1]}
    head = ["shift", "vehicle speed [km/h]", "count", "provenance"]
    ok = [name for name in names if duty["cases"][name]["status"] == "ok"]
    head += [f"{html.escape(labels.get(n, n))}: wear per shift / share" for n in ok]
    rows = []
    for index, entry in enumerate(duty["schedule"]):
        prov = "; ".join(
            dict.fromkeys(
                filter(
                    None,
                    (
                        provenance.get(f"shift[{index}].{key}")
                        for key in ("from_gear", "to_gear", "vehicle_speed_kmh", "count")
                    ),
                )
            )
        )
        cells = [
            html.escape(entry["shift"]),
            num(entry["vehicle_speed_kmh"]),
            (str(entry["count"]), "num"),
            (html.escape(prov), "prov"),
        ]
        for name in ok:
            line = duty["cases"][name]["per_shift"][index]
            cells.append((f"{html.escape(format_value(line['wear_per_shift']))} / {100 * line['share']:.1f} %", "num"))
        rows.append(cells)
    text += table(head, rows)
    gears = sorted({gear for name in ok for gear in duty["cases"][name]["by_engaged_gear"]}, key=int)
    track_rows = []
    for gear in gears:
        cells = [f"gear {gear}"]
        for name in ok:
            track = duty["cases"][name]["by_engaged_gear"].get(gear)
            cells += [
                num(track["wear_pin_peak"]) if track else ("-", "num"),
                num(track["wear_groove_peak"]) if track else ("-", "num"),
            ]
        track_rows.append(cells)
    if ok:
        track_head = ["engaged gear"] + [
            f"{html.escape(labels.get(n, n))}: {what}"
            for n in ok
            for what in ("pin peak [c_w]", "groove peak [c_w/deg]")
        ]
        text += table(track_head, track_rows)
        totals = [
            [
                html.escape(labels.get(n, n)),
                num(duty["cases"][n]["wear_total"]),
                f"gear {duty['cases'][n]['worst_pin_peak']['gear']}",
                num(duty["cases"][n]["worst_pin_peak"]["value"]),
                f"gear {duty['cases'][n]['worst_groove_peak']['gear']}",
                num(duty["cases"][n]["worst_groove_peak"]["value"]),
            ]
            for n in ok
        ]
        text += table(
            ["case", "total wear [c_w]", "worst pin", "its peak [c_w]", "worst groove", "its peak [c_w/deg]"], totals
        )
    for name in names:
        case = duty["cases"][name]
        if case["status"] != "ok":
            lines = "<br>".join(html.escape(f"{s['shift']}: {s['message']}") for s in case["failed_shifts"])
            text += (
                f'<div class="box error"><b>{html.escape(labels.get(name, name))}</b>: duty cycle not '
                f"accumulated, a shift failed:<br>{lines}</div>"
            )
    for key in ("duty_cycle_wear", "duty_cycle_shares"):
        if key in by_key:
            text += figure_html(by_key[key])
    return text


def _failed_table(failed) -> str:
    rows = [
        [
            f"<code>{html.escape(entry['file'])}</code>",
            html.escape(entry["status"]),
            html.escape(entry["message"]).replace("\n", "<br>"),
        ]
        for entry in failed
    ]
    return table(["file", "status", "message"], rows)


def _definitions(data) -> str:
    def text(value) -> str:
        if isinstance(value, dict):
            return "; ".join(f"{key}: {item}" for key, item in value.items())
        return str(value)

    rows = [
        [f"<code>{html.escape(key)}</code>", html.escape(text(value))] for key, value in data["definitions"].items()
    ]
    return table(["term", "definition"], rows)
