"""The section of report.html on whole gear changes: the per-change table, the flank wear, their figures."""

from __future__ import annotations

from .html_blocks import num, paragraph, table_block

__all__ = ["gear_change_blocks", "FIGURE_KEYS"]

#: the report's figures of whole gear changes (:mod:`~exu_synchro.report.gear_change_figures`), in page order
FIGURE_KEYS = ("gear_change_timeline", "gear_change_pin_forces", "gear_change_drums")

#: the columns of the per-change table: metric key, heading, scale to the shown unit
_CHANGE_COLUMNS = (
    ("torque_gap", "torque gap [ms]", 1e3),
    ("disengagement_duration", "disengagement [ms]", 1e3),
    ("neutral_duration", "neutral [ms]", 1e3),
    ("free_push_duration", "free push [ms]", 1e3),
    ("synchronization_duration", "synchronization [ms]", 1e3),
    ("meshing_duration", "meshing [ms]", 1e3),
    ("clutch_closing_duration", "clutch closing [ms]", 1e3),
    ("pull_out_force", "pull-out force [N]", 1.0),
    ("release_dog_torque", "dog torque at release [N m]", 1.0),
    ("peak_pin_force_out", "peak pin force out [N]", 1.0),
    ("peak_pin_force_in", "peak pin force in [N]", 1.0),
    ("peak_cam_torque", "peak cam torque [N m]", 1.0),
    ("cam_work", "cam work [J]", 1.0),
    ("strike_count", "strikes", 1.0),
    ("energy_balance_error", "energy balance error", 1.0),
)


def gear_change_blocks(data, labels, by_key) -> list:
    """The blocks of the section: what a change is, its table per case and change, the flank wear, the figures."""
    cases = {name: metrics for name, metrics in data["cases"].items() if metrics["kind"] == "gear_change"}
    rows = [
        [labels[name], change["change"], *[num(change[key], scale) for key, _, scale in _CHANGE_COLUMNS]]
        for name, metrics in cases.items()
        for change in metrics["changes"]
    ]
    flanks = list(dict.fromkeys((g, f) for m in cases.values() for g, worn in m["flank_wear"].items() for f in worn))
    wear_rows = [
        [f"groove {groove}, {flank} flank", *[num(m["flank_wear"].get(groove, {}).get(flank)) for m in cases.values()]]
        for groove, flank in flanks
    ]
    wear_rows.append(["all flanks", *[num(m["flank_wear_total"]) for m in cases.values()]])
    return [
        paragraph(
            "A whole change runs the old sleeve out (the clutch opening, the back-taper holding the sleeve until the "
            "fork's pull reaches the pull-out force), the neutral dwell and the hand-over, then the new sleeve in "
            "(free push, synchronization, meshing), and ends when the clutch has closed: the torque gap, from the "
            "clutch command. One row per case and change; the verdict below ranks the largest value over a run's "
            "changes (and, for runs of several changes, each change's torque gap)."
        ),
        table_block(["case", "change", *[heading for _, heading, _ in _CHANGE_COLUMNS]], rows),
        paragraph(
            "Flank wear: the Reye friction work on the pin (wear constant 1) of each groove flank, summed over the "
            "changes (plus: the flank that pushes the pin towards +x, the higher gear of its sleeve)."
        ),
        table_block(["flank", *[f"{labels[name]} [c_w]" for name in cases]], wear_rows),
        *[by_key[key] for key in FIGURE_KEYS if key in by_key],
    ]
