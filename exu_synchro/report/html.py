"""report.html: one self-contained page per comparison, rendered from a jinja2 template (figures as base64 PNG).

The page has no scripts and loads nothing: styles are inline, every figure is a
``data:image/png;base64`` URI, and the same PNGs are written beside the page
for slides. The template is ``templates/report.html.j2`` (package data); the
sections are built in :mod:`~exu_synchro.report.html_sections`: summary with
the recommendation and its trade-off, the mechanism, the cases and the
parameters that differ (the rest folded), the phase timeline, time histories,
slip speed and shift force with the meshing zoomed, the groove laws' s-v-a-j,
the engineering quantities against the targets, the pin-load heat map, the
wear maps, the duty cycle, the verdict table, failed cases, definitions and
references. Whole gear changes (kind ``gear_change``) have their own section
instead of the phase timeline: the per-change table, the flank wear, the torque
gap's parts, the pin force of every stroke and the unrolled drums. Without
figures (``--no-figures``) the page keeps its tables and says at the top that
the figures were skipped.
"""

from __future__ import annotations

import functools
from importlib.metadata import version
from pathlib import Path

import jinja2
from markupsafe import Markup

from . import comparison_figures as plots
from . import gear_change_figures, review_figures
from . import html_sections as sections
from .figure_worker import draw_in_parallel
from .files import atomic_write
from .html_blocks import STYLE, Folded, ReportFigure, Table
from .settings import ReportSettings
from .text import short_labels

__all__ = ["write_report", "render_page"]

_ENVIRONMENT = jinja2.Environment(
    loader=jinja2.PackageLoader("exu_synchro.report", "templates"),
    autoescape=True,
    undefined=jinja2.StrictUndefined,
    trim_blocks=True,
    lstrip_blocks=True,
    keep_trailing_newline=True,
)


def _block_kind(block) -> str:
    if isinstance(block, Table):
        return "table"
    if isinstance(block, ReportFigure):
        return "figure"
    if isinstance(block, Folded):
        return "folded"
    return "markup" if isinstance(block, Markup) else "text"


_ENVIRONMENT.globals["block_kind"] = _block_kind


def write_report(
    comparison, out_dir, schedule=None, figures: bool = True, settings: ReportSettings | None = None
) -> dict[str, Path]:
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
    settings : ReportSettings, optional
        The recommendation rule, targets and design data of the estimates
        (:func:`~exu_synchro.report.settings.load_report_settings`); the defaults when None.

    Returns
    -------
    dict of name -> Path
        ``report`` and one entry per figure.
    """
    settings = settings or ReportSettings()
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
    page = render_page(comparison, results, labels, drawn, schedule, figures, settings)
    path = out / "report.html"
    with atomic_write(path, "w", encoding="utf-8") as handle:
        handle.write(page)
    files = {"report": path}
    files.update({figure.key: figure.path for figure in drawn})
    return files


def _draw_figures(comparison, results, labels, colours, out: Path) -> list[ReportFigure]:
    data = comparison.data
    drawn: list[ReportFigure] = []
    drawings = []  # drawn together at the end, shared out between processes

    def save(key: str, title: str, caption: str, draw, *args):
        path = out / f"{key}.png"
        drawings.append(functools.partial(draw, *args, path=path))
        drawn.append(ReportFigure(key, path, title, caption))

    gearshifts = [result for result in results if result.kind == "gearshift"]
    if gearshifts:
        save(
            "mechanism",
            "The mechanism",
            "A static drawing of the parts the simulation moves: the groove of the barrel cam (unrolled), the pin "
            "in it, the fork, the sleeve, the synchronizer ring and the dog teeth of sleeve and gear.",
            review_figures.mechanism_schematic,
        )
    # a whole gear change has no phases of its own: its strokes' timeline is drawn as the torque gap's parts
    changes = {result.name: result.figure_data for result in results if result.kind == "gear_change"}
    phased = [result for result in results if result.kind != "gear_change"]
    if phased:
        save(
            "phase_timeline",
            "Phase timeline",
            "Phases of every case on one time axis; triangles mark the "
            "dog-teeth strikes, the number at the right is the shift time.",
            plots.phase_timeline,
            phased,
            labels,
        )
    if changes:
        _gear_change_figures(save, changes, labels, colours)
    for kind in dict.fromkeys(result.kind for result in phased):
        group = [result for result in results if result.kind == kind]
        what = (
            "pin speed, sleeve displacement and pin contact force"
            if kind == "gearshift"
            else "sleeve displacement, slip speed and shift force"
        )
        save(
            f"overlays_{kind}",
            f"Time histories ({kind})",
            f"Overlays of {what}; the dotted lines mark each case's end of synchronization. The y-limits follow "
            "the running median over 1 ms, so the chatter after the constant-speed groove's velocity steps does "
            "not set them; a panel at the right shows the full range where they clip it.",
            plots.time_history_overlays,
            group,
            labels,
            colours,
        )
        save(
            f"slip_force_meshing_{kind}",
            f"Slip speed, shift force and meshing ({kind})",
            "Slip speed of the gear relative to the sleeve over the whole shift, the whole fork (shift) force trace "
            "with its peak, and the meshing phase zoomed with every dog-teeth strike.",
            review_figures.slip_force_meshing,
            group,
            labels,
            colours,
        )
    if gearshifts:
        save(
            "cam_kinematics",
            "Groove laws: lift, velocity, acceleration, jerk",
            "The s-v-a-j diagrams of every case's groove law over the rise at its cam speed (exact kinematics; "
            "a velocity step at a rise end is an impulse on the pin).",
            review_figures.cam_kinematics,
            gearshifts,
            labels,
            colours,
        )
        wears = {result.name: result.wear for result in gearshifts}
        save(
            "pin_load_heat_map",
            "Load over the pin nodes and time",
            "Node load (drive plus return flank) of every engaged pin node over time, one colour scale for all "
            "cases (white: unloaded); dashed lines are phase changes.",
            plots.pin_load_heat_map,
            gearshifts,
            labels,
        )
        save(
            "pin_wear_vs_node",
            "Pin wear along the pin (as Pennestrì et al. 2004, Fig. 14)",
            "Cumulative Reye wear of each engaged node up to the cam angle given in the legend, in percent of "
            "the largest final node wear of all cases.",
            plots.pin_wear_vs_node,
            wears,
            labels,
        )
        save(
            "groove_wear_vs_angle",
            "Groove wear along the rise (as Pennestrì et al. 2004, Fig. 13)",
            "Groove wear per degree of groove angle over the part of the rise the pin swept, in percent of the "
            "largest peak of all cases.",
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
            "Wear summed over the schedule (count x wear of one shift) on the pin face and groove rise that "
            "engage each gear.",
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
    draw_in_parallel(drawings)  # one process per core, each takes the next figure
    return drawn


def _gear_change_figures(save, changes: dict, labels, colours) -> None:
    """The figures of whole gear changes (:mod:`~exu_synchro.report.gear_change_figures`)."""
    save(
        "gear_change_timeline",
        "Torque gap per change",
        "The parts of every change's torque gap stacked from the clutch command (disengagement to out of gear, "
        "neutral and hand-over, free push, synchronization, meshing, clutch closing), the cases side by side in "
        "each change; the number at the end of a bar is its torque gap.",
        gear_change_figures.torque_gap_bars,
        changes,
        labels,
    )
    save(
        "gear_change_pin_forces",
        "Pin force of every stroke",
        "Magnitude of the pin contact force over time from the clutch command, the cases overlaid: the disengaging "
        "stroke (left; the pull-out, then the unloaded pin rattling in its backlash) and the engaging stroke "
        "(right; free push, synchronization, meshing).",
        gear_change_figures.stroke_pin_forces,
        changes,
        labels,
        colours,
    )
    save(
        "gear_change_drums",
        "Unrolled drums",
        "Every groove's sleeve position over the cam angle (dashed) with the simulated sleeve positions of every "
        "stroke (thick), the cases overlaid in their colours; dotted: the gear positions of the first case's drum.",
        gear_change_figures.unrolled_drums,
        changes,
        labels,
        colours,
    )


def render_page(comparison, results, labels, drawn, schedule, figures: bool, settings: ReportSettings) -> str:
    """The page as HTML text (the template filled with the sections)."""
    data = comparison.data
    by_key = {figure.key: figure for figure in drawn}
    title = "Comparison of " + ", ".join(labels[result.name] for result in results)
    meta = (
        f"created {data['created']} by exu_synchro {version('exu-synchro')}, integrator {data['integrator']}, "
        f"{len(results)} case(s), wall time {data.get('wall_time', 0.0):.1f} s"
    )
    return _ENVIRONMENT.get_template("report.html.j2").render(
        title=title,
        meta=meta,
        command=data.get("command") or "",
        figures=figures,
        style=Markup(STYLE),
        sections=sections.page_sections(comparison, results, labels, by_key, schedule, figures, settings),
    )
