"""Building blocks of report.html: the inline style sheet, figures, tables, folded blocks, number cells, citations.

The page itself is the jinja2 template ``templates/report.html.j2``; these are
the values it renders (text is escaped by the template, :class:`markupsafe.Markup`
is HTML already).
"""

from __future__ import annotations

import base64
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from markupsafe import Markup, escape

from .text import format_value

__all__ = [
    "STYLE",
    "ReportFigure",
    "Table",
    "Folded",
    "table",
    "num",
    "mark",
    "signed",
    "cite",
    "paragraph",
    "REFERENCES",
]


STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif; margin: 0;
       color: #1d1d1f; background: #fafafa; }
main { max-width: 1180px; margin: 0 auto; padding: 1.2em 2em 3em; background: white; }
h1 { font-size: 1.55em; margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ddd; padding-bottom: 0.2em;
margin-top: 2em; } h3 { margin-top: 1.4em; }
.meta { color: #555; font-size: 0.9em; } nav ol { columns: 2; font-size: 0.92em; }
.scroll { overflow-x: auto; max-width: 100%; margin: 0.6em 0 1.2em; }
table { border-collapse: collapse; font-size: 0.86em; }
th, td { border: 1px solid #d0d0d0; padding: 0.25em 0.55em; vertical-align: top; text-align: left; }
th { background: #f0f0f3; } td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.best { background: #dff3df; font-weight: 600; } td.worst { background: #fbe3e3; }
tr.differs td { background: #fff7d6; } tr.tie td { color: #666; }
td.prov { color: #444; font-size: 0.95em; } code { font-size: 0.95em; }
figure { margin: 1em 0 1.6em; } figure img { max-width: 100%; height: auto; border: 1px solid #e3e3e3; }
figcaption { font-size: 0.88em; color: #444; margin-top: 0.3em; }
.box { border-left: 4px solid #4a90d9; background: #f2f7fd; padding: 0.6em 1em; margin: 0.8em 0; }
.box.error { border-color: #d9534f; background: #fdf2f2; } .ok { color: #23803a; } .no { color: #b8322d; }
details { margin: 0.6em 0; } summary { cursor: pointer; color: #33557f; }
td.pass { background: #dff3df; } td.fail { background: #fbe3e3; font-weight: 600; }
@media (max-width: 1100px) { main { padding: 1em; } }
"""


@dataclass(frozen=True)
class ReportFigure:
    """A figure of the report: key (file stem), PNG path, title and caption."""

    key: str
    path: Path
    title: str
    caption: str

    @property
    def data_uri(self) -> str:
        """The PNG as a ``data:`` URI (the page loads nothing)."""
        return "data:image/png;base64," + base64.b64encode(self.path.read_bytes()).decode("ascii")


@dataclass(frozen=True)
class Table:
    """A table of the page: header cells and rows of ``(content, css class)`` cells, one css class per row."""

    head: tuple
    rows: tuple
    row_classes: tuple


@dataclass(frozen=True)
class Folded:
    """Blocks shown only when the reader opens them (``<details>``), with their one-line summary."""

    summary: str
    blocks: list = field(default_factory=list)


def table_block(head: Sequence, rows: Sequence[Sequence], row_classes: Sequence[str] | None = None) -> Table:
    """A :class:`Table` for the template; a cell is text (escaped there), Markup or ``(content, css class)``."""
    cells = tuple(tuple(cell if isinstance(cell, tuple) else (cell, "") for cell in row) for row in rows)
    return Table(tuple(head), cells, tuple(row_classes) if row_classes else ("",) * len(cells))


def table(head: Sequence[str], rows: Sequence[Sequence[str]], row_classes: Sequence[str] | None = None) -> str:
    """An HTML table as text for the pages built without a template (cells are HTML: escape before)."""
    block = table_block(head, rows, row_classes)
    out = ["<table><thead><tr>", *(f"<th>{cell}</th>" for cell in block.head), "</tr></thead><tbody>"]
    for css, row in zip(block.row_classes, block.rows):
        out.append(f'<tr class="{css}">' if css else "<tr>")
        out += [f'<td class="{cls}">{content}</td>' if cls else f"<td>{content}</td>" for content, cls in row]
        out.append("</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def figure_html(figure: ReportFigure) -> str:
    """A figure as HTML text (the embedded PNG, its title and caption) for the pages built without a template."""
    return str(
        Markup(
            '<figure id="fig-{}"><img src="{}" alt="{}" data-file="{}"><figcaption><b>{}.</b> {} (<code>{}</code>)'
            "</figcaption></figure>"
        ).format(
            figure.key, figure.data_uri, figure.title, figure.path.name, figure.title, figure.caption, figure.path.name
        )
    )


def num(value, scale: float = 1.0) -> tuple[str, str]:
    """A number cell: the engineering format (no character that needs escaping) and the ``num`` class."""
    return (format_value(None if value is None else value * scale), "num")


def mark(flag: bool) -> Markup:
    return Markup('<b class="ok">yes</b>') if flag else Markup('<b class="no">no</b>')


def signed(percent) -> str:
    return "n/a" if percent is None else f"{percent:+.1f} %"


#: the sources the page cites (author, title, year), by the number the code knows them by
SOURCES = {
    "003": "Pennestrì et al. (2004)",
    "000": "the CLF synchronizer report",
    "001": "the self-energizing synchronizer article",
    "002": "the Harpoon-Shift article",
}
#: the bare word "seed" in a case file means the source of its kind
SOURCE_OF_KIND = {
    "gearshift": "003",
    "synchronizer": "000",
    "duty_cycle": "003",
    "self_energizing": "001",
    "harpoon_shift": "002",
    "gear_change": "003",
}
REFERENCES = (
    'E. Pennestrì, R. Stefanelli, P. P. Valentini, L. Vita, "A dynamic simulation of cam actuated robotized '
    "gearbox\", Proc. ASME DETC'04, paper DETC04/DAC-57322, 2004.",
    "An engineering model of a generic synchronizer with the Constrained Lagrangian Formalism, validated on a "
    "Scania test rig (technical report; authors and year are not stated in the copy the project holds).",
    "H. S. Carslaw, J. C. Jaeger, Conduction of Heat in Solids, 2nd ed., Oxford University Press, 1959.",
    "K. L. Johnson, Contact Mechanics, Cambridge University Press, 1985.",
)
_NUMBERED = re.compile(r"\b[Ss]eed[- _]?(00[0-3])\b")
_BARE = re.compile(r"\b[Ss]eed\b('s)?")


def cite(text: str, kind: str = "gearshift") -> str:
    """Text with the project's source numbers ("seed 003", "seed Table 1") replaced by author and year."""
    text = _NUMBERED.sub(lambda match: SOURCES[match.group(1)], str(text))
    source = SOURCES[SOURCE_OF_KIND.get(kind, "003")]
    return _BARE.sub(lambda match: source + (match.group(1) or ""), text)


def paragraph(template: str, *values) -> Markup:
    """``<p>`` of an HTML template whose ``{}`` are filled with escaped values."""
    return Markup("<p>" + template + "</p>").format(*(escape(value) for value in values))
