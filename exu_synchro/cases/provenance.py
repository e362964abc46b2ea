"""Provenance of case values: the comment on a value's line, or the comment block above it.

Every value of a shipped case file carries its provenance (a seed table and
line, a textbook, or "assumed" with the reason); the report prints it beside
the parameter and a test checks that no value lacks one. Through ``extends``
a value's provenance is the comment in the file that set it last.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from .loader import read_case_data
from .overrides import leaves

__all__ = ["ParameterLine", "read_provenance"]


@dataclass(frozen=True)
class ParameterLine:
    """One value line of a TOML case file with its provenance comment."""

    key: str
    value: object
    provenance: str


def read_provenance(path) -> tuple[list[str], list[ParameterLine]]:
    """The header comments and every value of a TOML case file with its provenance, ``extends`` followed.

    The provenance of a value is the comment on its line, or else the comment
    block directly above it (the rule of ``tests/exu_synchro/cases/test_shipped_cases.py``),
    in the file of the ``extends`` chain that set the value last. Keys are dotted
    with their table (``cam.lift_mm``; arrays of tables get an index,
    ``shift[0].count``) and come in the order of the resolved data
    (:func:`~exu_synchro.cases.loader.read_case_data`). Multi-line values are
    skipped. The header is the file's own, or the one it extends when it has none.
    """
    header, lines = _file_lines(path)
    parent = next((line.value for line in lines if line.key == "extends"), None)
    if not isinstance(parent, str):
        return header, lines
    parent_header, inherited = read_provenance(Path(path).parent / parent)
    lines_by_key = {line.key: line for line in inherited} | {line.key: line for line in lines}
    values = leaves(read_case_data(path))
    return header or parent_header, [lines_by_key[key] for key in values if key in lines_by_key]


def _file_lines(path) -> tuple[list[str], list[ParameterLine]]:
    """The header comments and the ``key = value`` lines of one file, as it is written."""
    header: list[str] = []
    lines: list[ParameterLine] = []
    table, pending, counts = "", [], {}
    in_header = True
    for raw in Path(path).read_text(encoding="utf-8").splitlines():
        text = raw.strip()
        if text.startswith("#"):
            (header if in_header else pending).append(text.lstrip("#").strip())
            continue
        in_header = in_header and not text
        if not text:
            pending = []
            continue
        if text.startswith("[[") and text.endswith("]]"):
            name = text[2:-2].strip()
            counts[name] = counts.get(name, -1) + 1
            table, pending = f"{name}[{counts[name]}]", []
            continue
        if text.startswith("[") and text.endswith("]"):
            table, pending = text[1:-1].strip(), []
            continue
        parsed = _split_value_line(text)
        if parsed is not None:
            key, value, comment = parsed
            lines.append(ParameterLine(f"{table}.{key}" if table else key, value, comment or " ".join(pending)))
        pending = []
    return header, lines


def _split_value_line(text: str):
    """``(key, value, comment)`` of a one-line ``key = value  # comment``; None if it does not parse."""
    cuts = [i for i, char in enumerate(text) if char == "#"] + [len(text)]
    for cut in cuts:
        try:
            parsed = tomllib.loads(text[:cut])
        except tomllib.TOMLDecodeError:
            continue
        if len(parsed) != 1:
            return None
        key, value = next(iter(parsed.items()))
        while isinstance(value, dict) and len(value) == 1:  # dotted keys
            inner, value = next(iter(value.items()))
            key = f"{key}.{inner}"
        return key, value, text[cut + 1 :].strip()
    return None
