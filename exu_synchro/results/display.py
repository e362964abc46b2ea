"""How a result shows itself: a short text (``repr``) and an HTML table for notebooks (``_repr_html_``).

Both name the result (kind, case, integrator, status), its phases and a few
key metrics, never whole arrays, so that printing a result in a console or a
notebook shows what the run gave at a glance.
"""

from __future__ import annotations

from html import escape

__all__ = ["result_repr", "result_html", "KEY_METRICS"]

#: metric -> (label, unit shown, factor from SI): the numbers a result shows about itself, when it has them
KEY_METRICS = {
    "synchronization_time": ("synchronization time", "ms", 1e3),
    "shift_time": ("shift time", "ms", 1e3),
    "peak_shift_force": ("peak shift force", "N", 1.0),
    "peak_pin_force": ("peak pin force", "N", 1.0),
    "friction_work": ("friction work", "J", 1.0),
    "energy_balance_error": ("energy balance error", "-", 1.0),
}


def _headline(result) -> str:
    return f"{result.name!r} ({result.kind}, {result.integrator}, {result.status})"


def _samples(result) -> str:
    duration = (result.time[-1] - result.time[0]) * 1e3 if len(result.time) else 0.0
    return f"{len(result.time)} samples over {duration:.3f} ms"


def _phases(result) -> list[str]:
    return [f"{p.name} {p.start * 1e3:.3f}-{p.end * 1e3:.3f} ms ({p.end_event})" for p in result.phases]


def _metrics(result) -> list[tuple[str, str]]:
    shown = []
    for key, (label, unit, factor) in KEY_METRICS.items():
        value = result.metrics.get(key)
        if value is not None:
            number = f"{value * factor:.3g}" if key == "energy_balance_error" else f"{value * factor:.4g}"
            shown.append((label, number if unit == "-" else f"{number} {unit}"))
    return shown


def _failure(result) -> str:
    failure = result.failure
    return f"failed in phase {failure['phase']} at {failure['time'] * 1e3:.3f} ms: {failure['reason']}"


def result_repr(result) -> str:
    """A few lines: the headline, the samples, the phase durations, the key metrics or why the run failed."""
    lines = [f"{type(result).__name__} {_headline(result)}: {_samples(result)}"]
    durations = [f"{p.name} {p.duration * 1e3:.4g}" for p in result.phases]
    lines.append("  phases [ms]: " + (", ".join(durations) or "none"))
    if result.failure is not None:
        lines.append("  " + _failure(result))
    metrics = _metrics(result)
    if metrics:
        lines.append("  " + ", ".join(f"{label} {value}" for label, value in metrics))
    return "\n".join(lines)


def result_html(result) -> str:
    """An HTML fragment (well-formed XML too): a caption, the phases and the key metrics as a table."""
    rows = [("samples", _samples(result))]
    if result.failure is not None:
        rows.append(("status", _failure(result)))
    rows += [("phase " + p.name, text.partition(" ")[2]) for p, text in zip(result.phases, _phases(result))]
    rows += _metrics(result)
    body = "".join(
        f"<tr><th style='text-align:left'>{escape(label)}</th><td style='text-align:left'>{escape(value)}</td></tr>"
        for label, value in rows
    )
    caption = f"{type(result).__name__} {_headline(result)}"
    return f"<table><caption style='text-align:left'>{escape(caption)}</caption><tbody>{body}</tbody></table>"
