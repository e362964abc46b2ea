"""The sections of report.html as blocks for the template: text, Markup, tables, figures, folded blocks."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from markupsafe import Markup, escape

from ..cases.provenance import ParameterLine, read_provenance
from .engineering import GEAR_CHANGE_WEIGHTS, QUANTITIES, engineering_quantities, passes, recommend
from .html_blocks import REFERENCES, Folded, cite, mark, num, paragraph, signed, table_block
from .html_gear_change import gear_change_blocks
from .settings import ASSUMPTIONS, DEFAULT_WEIGHTS, ReportSettings
from .text import format_value, verdict_sentence

__all__ = ["Section", "page_sections"]


@dataclass(frozen=True)
class Section:
    anchor: str
    title: str
    blocks: list


def page_sections(comparison, results, labels, by_key, schedule, figures: bool, settings: ReportSettings):
    """Every section of the page, in order."""
    data = comparison.data

    def shown(*keys: str) -> list:
        return [by_key[key] for key in keys if key in by_key]

    gearshift = any(result.kind == "gearshift" for result in results)
    changes = any(result.kind == "gear_change" for result in results)
    phased = [result for result in results if result.kind != "gear_change"]
    if changes and settings.weights == DEFAULT_WEIGHTS:  # the default rule weighs no metric of a whole change
        settings = replace(settings, weights=dict(GEAR_CHANGE_WEIGHTS))
    quantities = {result.name: engineering_quantities(result, settings) for result in results}
    quantity_rows = _quantity_rows(quantities)
    verdict_rows = data["verdict"]
    advice = recommend(verdict_rows + quantity_rows, settings)
    out = [Section("summary", "Summary", _summary(data, labels, advice, settings))]
    if "mechanism" in by_key:
        out.append(Section("mechanism", "The mechanism", shown("mechanism")))
    out.append(Section("cases", "Cases and parameters", _cases(data, results, labels)))
    if changes:
        out.append(Section("gear-changes", "Whole gear changes", gear_change_blocks(data, labels, by_key)))
    if phased:
        out.append(Section("timeline", "Phase timeline", shown("phase_timeline") + [_phase_table(phased, labels)]))
    histories = [figure for key, figure in by_key.items() if key.startswith(("overlays_", "slip_force_meshing_"))]
    if histories:
        out.append(Section("overlays", "Time histories", histories))
    if "cam_kinematics" in by_key:
        out.append(Section("cam-laws", "Groove laws (s-v-a-j)", shown("cam_kinematics")))
    out.append(
        Section("engineering", "Engineering quantities and targets", _engineering(quantity_rows, labels, settings))
    )
    if "pin_load_heat_map" in by_key:
        out.append(Section("heat-map", "Pin load over node and time", shown("pin_load_heat_map")))
    if gearshift:
        wear = shown("pin_wear_vs_node", "groove_wear_vs_angle") + _wear(data, labels)
        out.append(Section("wear", "Wear maps" if figures else "Wear", wear))
    if data.get("duty_cycle"):
        out.append(Section("duty-cycle", "Duty cycle", _duty(data["duty_cycle"], labels, by_key, schedule)))
    verdict = _verdict_table(data, labels, settings) + shown("metrics_relative")
    out.append(Section("verdict", "Verdict: the best and worst case of each metric", verdict))
    if data["failed"]:
        out.append(Section("failed", "Cases that did not run", [_failed(data["failed"])]))
    out.append(Section("definitions", "Definitions and references", _definitions(data)))
    return out


# -- summary ----------------------------------------------------------------------------------------


def _summary(data, labels, advice, settings: ReportSettings) -> list:
    blocks: list = []
    if data["failed"]:
        names = ", ".join(Path(entry["file"]).name for entry in data["failed"])
        blocks.append(
            Markup(
                '<div class="box error"><b>{} case(s) did not run:</b> {} (<a href="#failed">details</a>). The '
                "comparison below covers the others.</div>"
            ).format(len(data["failed"]), names)
        )
    duty = data.get("duty_cycle")
    broken = [name for name, case in (duty or {}).get("cases", {}).items() if case["status"] != "ok"]
    if broken:
        blocks.append(
            Markup(
                '<div class="box error"><b>Duty cycle incomplete for</b> {} (a shift failed, see '
                '<a href="#duty-cycle">duty cycle</a>).</div>'
            ).format(", ".join(labels.get(n, n) for n in broken))
        )
    blocks += _recommendation(data, labels, advice, settings)
    check = data.get("seed_003")
    if check:
        blocks.append(_conclusion_check(data, check))
    return blocks


def _recommendation(data, labels, advice, settings: ReportSettings) -> list:
    if advice["recommended"] is None:
        return [Markup('<div class="box error"><b>No recommendation:</b> {}.</div>').format(advice["note"])]
    chosen = advice["recommended"]
    weights = ", ".join(f"{key} x{format_value(weight)}" for key, weight in settings.weights.items())
    targets = ", ".join(f"{key} {format_value(limit)}" for key, limit in settings.targets.items()) or "none"
    others = sorted((name for name in advice["scores"] if name != chosen), key=advice["scores"].get)
    text = Markup(
        '<div class="box"><b>Recommendation: {}</b> (lowest weighted shortfall {} among the cases meeting every '
        "target). Rule: weights {}; targets {} (set them in the <code>[report]</code> table of the report settings; "
        'see <a href="#engineering">engineering quantities</a>).'
    ).format(labels[chosen], format_value(advice["scores"][chosen]), weights, targets)
    if len(advice["tied"]) > 1:
        text += Markup(" Equal score: {}.").format(", ".join(labels[name] for name in advice["tied"]))
    if advice["note"]:
        text += Markup(" Note: {}.").format(advice["note"])
    if others:
        text += Markup("<br><b>Trade-off:</b> {}").format(_trade_off(data["verdict"], chosen, others[0], labels))
    failing = {name: metrics for name, metrics in advice["failing"].items() if metrics}
    if failing:
        text += Markup("<br><b>Missing a target:</b> {}").format(
            "; ".join(f"{labels[name]} ({', '.join(metrics)})" for name, metrics in failing.items())
        )
    return [text + Markup("</div>")]


def _trade_off(rows, chosen: str, other: str, labels, shown: int = 4) -> str:
    """What the recommended case gains and gives up against the next best (the largest ``shown`` differences each)."""
    gains, losses = [], []
    for row in rows:
        values = row["values"]
        if chosen not in values or other not in values or row.get("refused"):
            continue
        a, b = values[chosen], values[other]
        scale = max(abs(v) for v in values.values()) or 1.0
        if abs(a - b) <= row["tolerance_percent"] / 100.0 * scale:
            continue
        better = a < b if row["better"] == "lower" else a > b
        words = f"{row['label']} ({format_value(a)} vs {format_value(b)} {row['unit']})"
        (gains if better else losses).append((abs(a - b) / scale, words))

    def listed(found) -> str:
        found = [words for _, words in sorted(found, reverse=True)]
        more = f" and {len(found) - shown} more" if len(found) > shown else ""
        return "; ".join(found[:shown]) + more

    first, second = labels[chosen], labels[other]
    if not gains and not losses:
        return f"{first} and {second} differ in no metric beyond its tolerance."
    sentence = f"against {second}, {first} is better in " + (listed(gains) if gains else "no metric")
    return sentence + (f", but worse in {listed(losses)}." if losses else ", and worse in none.")


def _conclusion_check(data, check) -> Markup:
    change = check["cycloidal_minus_constant_speed_percent"]
    cases = data["cases"]
    cyc, con = cases[check["cycloidal"]], cases[check["constant_speed"]]
    return Markup(
        '<div class="box"><b>The conclusion of Pennestrì et al. (2004)</b> ("A dynamic simulation of cam actuated '
        'robotized gearbox": the cycloidal groove is dynamically smoother, but it wears the groove a few percent '
        "more), checked on the {} pair:<br>smoother: {}: the cycloidal lift is C{} with no velocity step, the "
        "constant-speed lift C{} with a {} m/s step at both ends of the rise (an impulse on the pin);"
        "<br>wears the groove more: {}: peak groove wear {}, mean groove wear {}, total wear {}, peak pin wear {};"
        "<br>also (cycloidal relative to constant speed): shift time {}, peak groove speed {}, peak pin force {}, "
        "fastest dog-teeth strike {}. <b>Reproduced: {}</b>.</div>"
    ).format(
        check["shift"],
        mark(check["cycloidal_smoother"]),
        cyc["law_continuity"],
        con["law_continuity"],
        format_value(con["groove_velocity_step"]),
        mark(check["cycloidal_wears_groove_more"]),
        signed(change["wear_groove_peak"]),
        signed(change["wear_groove_mean"]),
        signed(change["wear_total"]),
        signed(change["wear_pin_peak"]),
        signed(change["shift_time"]),
        signed(change["peak_groove_speed"]),
        signed(change["peak_pin_force"]),
        signed(change["max_impact_speed"]),
        mark(check["reproduced"]),
    )


# -- cases and parameters ---------------------------------------------------------------------------


def _cases(data, results, labels) -> list:
    provenance = {result.name: read_provenance(data["cases"][result.name]["file"]) for result in results}
    kinds = {result.name: result.kind for result in results}
    overview = []
    for result in results:
        metrics = data["cases"][result.name]
        description = next((str(line.value) for line in provenance[result.name][1] if line.key == "description"), "")
        overview.append(
            [
                labels[result.name],
                Markup("<code>{}</code>").format(result.name),
                Markup("<code>{}</code>").format(Path(metrics["file"]).name),
                result.kind,
                str(metrics.get("profile", "-")),
                str(metrics.get("shift", "-")),
                description,
            ]
        )
    blocks: list = [table_block(["label", "case", "file", "kind", "motion law", "shift", "description"], overview)]
    headers = {" ".join(header): name for name, (header, _) in provenance.items() if header}
    for header, owner in headers.items():
        owners = [labels[name] for name, (lines, _) in provenance.items() if " ".join(lines) == header]
        who = "all cases" if len(owners) == len(provenance) else ", ".join(owners)
        blocks.append(paragraph("<b>Case file header ({})</b>: {}", who, cite(header, kinds[owner])))
    keys: list[str] = []
    values: dict[str, dict[str, ParameterLine]] = {}
    for name, (_, lines) in provenance.items():
        for line in lines:
            if line.key in ("kind", "name", "description"):
                continue
            values.setdefault(line.key, {})
            if line.key not in keys:
                keys.append(line.key)
            values[line.key][name] = line
    names = list(provenance)
    differing, same = [], []
    for key in keys:
        entries = values[key]
        shown = [_value_text(entries[name].value) if name in entries else "-" for name in names]
        comments = {cite(entries[name].provenance, kinds[name]) for name in entries}
        prov = (
            comments.pop()
            if len(comments) == 1
            else "; ".join(f"{labels[n]}: {cite(entries[n].provenance, kinds[n])}" for n in names if n in entries)
        )
        row = [Markup("<code>{}</code>").format(key), *[(value, "num") for value in shown], (prov, "prov")]
        (differing if len(set(shown)) > 1 else same).append(row)
    head = ["parameter", *[labels[n] for n in names], "provenance"]
    blocks.append(
        paragraph(
            "Every value of the case files with the provenance comment written beside it. The cases differ in the "
            "{} parameter(s) below; the {} identical ones are folded underneath.",
            len(differing),
            len(same),
        )
    )
    if differing:
        blocks.append(table_block(head, differing, ["differs"] * len(differing)))
    if same:
        blocks.append(Folded(f"{len(same)} parameters that are the same in every case", [table_block(head, same)]))
    return blocks


def _value_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return "[" + ", ".join(_value_text(v) for v in value) + "]"
    if isinstance(value, float):
        return format_value(value, 6)
    return str(value)


def _phase_table(results, labels):
    rows = []
    phase_names = list(dict.fromkeys(phase.name for result in results for phase in result.phases))
    for result in results:
        durations = result.phase_durations()
        impacts = result.metrics.get("impacts", [])
        speeds = ", ".join(format_value(abs(impact["relative_speed"])) for impact in impacts) or "-"
        rows.append(
            [
                labels[result.name],
                *[num(durations.get(name), 1e3) if name in durations else ("-", "num") for name in phase_names],
                num(result.metrics["synchronization_time"], 1e3),
                num(result.metrics["shift_time"], 1e3),
                (str(len(impacts)), "num"),
                (speeds, "num"),
            ]
        )
    head = ["case", *[f"{name} [ms]" for name in phase_names], "synchronized [ms]", "meshed [ms]", "strikes"]
    return table_block(head + ["strike speeds [m/s]"], rows)


# -- engineering quantities -------------------------------------------------------------------------


def _quantity_rows(quantities: dict[str, dict[str, float]]) -> list[dict]:
    """The engineering quantities as verdict-like rows (for targets and the recommendation rule)."""
    rows = []
    for key, quantity in QUANTITIES.items():
        values = {name: found[key] for name, found in quantities.items() if key in found}
        if values:
            rows.append(
                {
                    "metric": key,
                    "label": quantity.label,
                    "unit": quantity.unit,
                    "better": quantity.better,
                    "values": values,
                    "tolerance_percent": 1.0,
                }
            )
    return rows


def _engineering(rows: list[dict], labels, settings: ReportSettings) -> list:
    names = list(dict.fromkeys(name for row in rows for name in row["values"]))
    body = []
    for row in rows:
        limit = settings.targets.get(row["metric"])
        cells = []
        for name in names:
            value = row["values"].get(name)
            css = "num"
            if value is not None and limit is not None:
                css += " pass" if passes(value, limit, row["better"]) else " fail"
            cells.append((format_value(value), css))
        target = "-" if limit is None else f"{'<=' if row['better'] == 'lower' else '>='} {format_value(limit)}"
        body.append([row["label"], row["unit"], (target, "num"), *cells])
    given = set(settings.given)
    inputs = [
        [
            Markup("<code>{}</code>").format(key),
            (format_value(getattr(settings, key)), "num"),
            "given" if key in given else f"assumed: {reason}",
        ]
        for key, reason in ASSUMPTIONS.items()
    ]
    return [
        paragraph(
            "Cone friction area A = 2 pi R_m b; specific friction work W/A and power |T_c omega_slip|/A (peak, and "
            "the mean over the slip time t_s); flash temperature rise of the cone surface, a semi-infinite solid "
            "under the heat flux q = eta W/(A t_s): dT = 2 q sqrt(t_s/(pi k rho c)) (Carslaw and Jaeger 1959); "
            "cone wear depth per shift h = K W/A with the energy wear coefficient K, and the life h_lim/h in "
            "shifts of this kind. Green: meets its target, red: misses it."
        ),
        table_block(["quantity", "unit", "target", *[labels[n] for n in names]], body),
        Folded(
            "Inputs of these estimates (the [report] table of the report settings)",
            [table_block(["key", "value", "source"], inputs)],
        ),
    ]


def _wear(data, labels) -> list:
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
        [labels[name], *[num(metrics.get(key)) for key, _ in columns]]
        for name, metrics in data["cases"].items()
        if metrics["kind"] == "gearshift"
    ]
    return [
        Markup(
            "<p>U is the wear uniformity index mean/max over all engaged nodes (all swept groove bins); CoV the "
            'coefficient of variation over the same set (see <a href="#definitions">definitions</a>).</p>'
        ),
        table_block(["case", *[title for _, title in columns]], rows),
    ]


# -- verdicts ---------------------------------------------------------------------------------------


def _verdict_table(data, labels, settings: ReportSettings) -> list:
    names = list(data["cases"])
    rows, classes = [], []
    refused = next((row["refused"] for row in data["verdict"] if row.get("refused")), None)
    for row in data["verdict"]:
        best, worst = set(row.get("best", [])), set(row.get("worst_cases", []))
        cells = []
        for name in names:
            value = row["values"].get(name)
            css = "num" + (" best" if name in best else " worst" if name in worst else "")
            cells.append((format_value(value), css))
        spread = row.get("integrator_spread_percent")
        rows.append(
            [
                row["label"],
                row["unit"],
                row["better"],
                (
                    f"{row['tolerance_percent']:g} %" + ("" if spread is None else f" (integrator {spread:.1f} %)"),
                    "num",
                ),
                *cells,
                verdict_sentence(row, labels),
            ]
        )
        classes.append("tie" if row["tie"] else "")
    head = ["metric", "unit", "better", "tie below", *[labels[n] for n in names], "verdict"]
    blocks = [
        paragraph(
            "Green: the best cases, red: the worst, each marked only where it lies beyond the metric's tolerance "
            "(column <i>tie below</i>, in percent of the row's largest value) from the other end; a row whose "
            "values all lie within it is a tie (grey) and marks nobody. The tolerance is what halving the step "
            "changed, widened to the spread between the two integrators where both ran."
        )
    ]
    if refused:
        blocks.append(Markup('<div class="box error"><b>Not ranked.</b> {}.</div>').format(refused))
    return blocks + [table_block(head, rows, classes)]


def _duty(duty, labels, by_key, schedule) -> list:
    names = list(duty["cases"])
    blocks: list = [
        paragraph(
            "{} (<code>{}</code>, counts {}). Each line of the schedule is simulated once per case with that case's "
            "gearbox, cam, pin, fork, synchronizer and dog teeth and the schedule's gears and vehicle speed; its wear "
            "times its count is summed per engaged gear.",
            duty["description"],
            Path(duty["file"]).name,
            duty["counts_basis"],
        )
    ]
    provenance = {}
    if schedule is not None and duty.get("file") and Path(duty["file"]).is_file():
        provenance = {line.key: cite(line.provenance) for line in read_provenance(duty["file"])[1]}
    ok = [name for name in names if duty["cases"][name]["status"] == "ok"]
    head = ["shift", "vehicle speed [km/h]", "count", "provenance"]
    head += [f"{labels.get(n, n)}: wear per shift / share" for n in ok]
    rows = []
    for index, entry in enumerate(duty["schedule"]):
        keys = ("from_gear", "to_gear", "vehicle_speed_kmh", "count")
        prov = "; ".join(dict.fromkeys(filter(None, (provenance.get(f"shift[{index}].{key}") for key in keys))))
        cells = [entry["shift"], num(entry["vehicle_speed_kmh"]), (str(entry["count"]), "num"), (prov, "prov")]
        for name in ok:
            line = duty["cases"][name]["per_shift"][index]
            cells.append((f"{format_value(line['wear_per_shift'])} / {100 * line['share']:.1f} %", "num"))
        rows.append(cells)
    blocks.append(table_block(head, rows))
    gears = sorted({gear for name in ok for gear in duty["cases"][name]["by_engaged_gear"]}, key=int)
    if ok:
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
        what = ("pin peak [c_w]", "groove peak [c_w/deg]")
        blocks.append(
            table_block(["engaged gear"] + [f"{labels.get(n, n)}: {w}" for n in ok for w in what], track_rows)
        )
        totals = [
            [
                labels.get(n, n),
                num(duty["cases"][n]["wear_total"]),
                f"gear {duty['cases'][n]['worst_pin_peak']['gear']}",
                num(duty["cases"][n]["worst_pin_peak"]["value"]),
                f"gear {duty['cases'][n]['worst_groove_peak']['gear']}",
                num(duty["cases"][n]["worst_groove_peak"]["value"]),
            ]
            for n in ok
        ]
        head = ["case", "total wear [c_w]", "worst pin", "its peak [c_w]", "worst groove", "its peak [c_w/deg]"]
        blocks.append(table_block(head, totals))
    for name in names:
        case = duty["cases"][name]
        if case["status"] != "ok":
            lines = Markup("<br>").join(f"{s['shift']}: {s['message']}" for s in case["failed_shifts"])
            blocks.append(
                Markup(
                    '<div class="box error"><b>{}</b>: duty cycle not accumulated, a shift failed:<br>{}</div>'
                ).format(labels.get(name, name), lines)
            )
    return blocks + [by_key[key] for key in ("duty_cycle_wear", "duty_cycle_shares") if key in by_key]


def _failed(failed):
    rows = [
        [
            Markup("<code>{}</code>").format(entry["file"]),
            entry["status"],
            Markup("<br>").join(escape(entry["message"]).split("\n")),
        ]
        for entry in failed
    ]
    return table_block(["file", "status", "message"], rows)


def _definitions(data) -> list:
    def text(value) -> str:
        if isinstance(value, dict):
            return "; ".join(
                f"{key}: {format_value(item) if isinstance(item, float) else item}" for key, item in value.items()
            )
        return format_value(value) if isinstance(value, float) else str(value)

    rows = [[Markup("<code>{}</code>").format(key), cite(text(value))] for key, value in data["definitions"].items()]
    references = Markup("<ol>{}</ol>").format(Markup("").join(Markup("<li>{}</li>").format(r) for r in REFERENCES))
    return [table_block(["term", "definition"], rows), Markup("<h3>References</h3>"), references]
