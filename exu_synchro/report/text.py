"""Plain-text tables of a comparison: short case labels, the verdict table and its sentences, number format."""

from __future__ import annotations

import math
from collections.abc import Sequence

__all__ = ["short_labels", "verdict_table", "verdict_sentence", "format_value"]


def short_labels(names: Sequence[str]) -> dict[str, str]:
    """Case names without their common ``_``-separated prefix (``robotized_2to3_cycloidal`` -> ``cycloidal``)."""
    names = list(names)
    if len(names) < 2:
        return {name: name for name in names}
    parts = [name.split("_") for name in names]
    common = 0
    while all(len(p) > common + 1 for p in parts) and len({p[common] for p in parts}) == 1:
        common += 1
    labels = {name: "_".join(p[common:]) for name, p in zip(names, parts)}
    return labels if len(set(labels.values())) == len(names) else {name: name for name in names}


def verdict_table(comparison: dict) -> str:
    """Plain-text verdict table of a comparison (what the command line prints)."""
    names = list(comparison["cases"])
    labels = short_labels(names)
    width = max(10, *(len(labels[n]) for n in names))
    head = f"{'metric':<42} {'unit':<8}" + "".join(f" {labels[n]:>{width}}" for n in names) + "  verdict"
    lines = [head, "-" * len(head)]
    for row in comparison["verdict"]:
        cells = "".join(f" {format_value(row['values'].get(n)):>{width}}" for n in names)
        lines.append(f"{row['label']:<42} {row['unit']:<8}{cells}  {verdict_sentence(row, labels)}")
    return "\n".join(lines)


def verdict_sentence(row: dict, labels: dict[str, str] | None = None) -> str:
    """``best: cycloidal ~ harmonic by 6.5 % (7.211 ms) over polynomial_345; worst: constant_speed``.

    Cases within the tolerance of both ends, which neither mark takes, are named last (``; within 1 %
    of both: harmonic``): the margin is to the best case outside the best value's tolerance, so a
    reader must see that these are near the best too. Or the tie, single-case and refused wordings
    (:func:`exu_synchro.comparison.verdicts.verdicts`).
    """
    labels = labels or {}

    def names(cases) -> str:
        return " ~ ".join(labels.get(name, name) for name in cases)

    if row.get("refused"):
        return row["refused"]
    if row["runner_up"] is None:
        return f"{names([row['winner']])} (only case)"
    tolerance = f"{row['tolerance_percent']:g} %"
    # named only where the spread, not the step tolerance, sets the tolerance (a tie at the 1 % step is no spread's)
    if (row.get("integrator_spread_percent") or 0.0) > row["step_tolerance_percent"]:
        tolerance += " (with the integrator spread)"
    if row["tie"]:
        return f"tie within {tolerance}: {names(row['tied'])} (spread {row['spread_percent']:.1f} %)"
    amount = f"{format_value(row['margin'])} {row['unit']}"
    sentence = (
        f"best: {names(row['best'])} by {row['margin_percent']:.1f} % ({amount}) over {names([row['runner_up']])}"
    )
    sentence += f"; worst: {names(row['worst_cases'])}"
    between = [name for name in row["tied"] if name not in row["best"]]
    if between:
        sentence += f"; within {row['tolerance_percent']:g} % of both: {names(between)}"
    return sentence


def format_value(value, digits: int = 4) -> str:
    """Engineering format: ``digits`` significant digits, plain from 1e-3 to 1e5, else ``12.5e6``, ``-`` for None.

    The exponent of the engineering form is a multiple of three (``200e3``, ``100e-9``), trailing
    zeros are dropped (``0.05``, ``140``), so a value never reads ``100000000.0``.
    """
    if value is None:
        return "-"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    if value == 0.0:
        return "0"
    if not math.isfinite(value):
        return str(value)
    rounded = float(f"{value:.{digits - 1}e}")
    exponent = math.floor(math.log10(abs(rounded)))
    if -3 <= exponent < 5:
        return _trimmed(f"{rounded:.{max(0, digits - 1 - exponent)}f}")
    third = 3 * math.floor(exponent / 3)
    mantissa = _trimmed(f"{rounded / 10.0**third:.{max(0, digits - 1 - (exponent - third))}f}")
    return f"{mantissa}e{third}"


def _trimmed(text: str) -> str:
    return text.rstrip("0").rstrip(".") if "." in text else text
