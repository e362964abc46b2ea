"""The base of every case schema: immutable strict sections, one-line errors, SI values at the boundary.

A case section is a pydantic model whose keys carry their unit as a suffix
(:data:`exu_synchro.units.SUFFIX_TO_SI`). The models never convert units
themselves: a section answers the key without its suffix with the SI value,
so ``pin.radius_mm = 4.5`` is read as ``pin.radius == 0.0045`` (metres).
That is the only place where a unit conversion happens.

Sections are strict (a number must be a TOML number, not ``true`` or
``"7"``; an integer is a number) and refuse NaN and inf. A problem is one
line, whatever the input holds: :class:`CaseError` escapes control characters
and cuts long parts, and :func:`echo` quotes a value short.
"""

from __future__ import annotations

import reprlib
from functools import cache
from typing import Any

from pydantic import BaseModel, ConfigDict, PrivateAttr

from ..units import SUFFIX_TO_SI, split_suffix

__all__ = ["CaseError", "CaseModel", "si_fields", "echo", "one_line"]

#: longest quoted input value in a message
MAX_ECHO = 60
_SOURCE_LENGTH, _FIELD_LENGTH, _REASON_LENGTH = 160, 100, 200
_SHORT_REPR = reprlib.Repr()  # keyword arguments need Python 3.12
_SHORT_REPR.maxstring = _SHORT_REPR.maxother = MAX_ECHO
_SHORT_REPR.maxlist, _SHORT_REPR.maxdict, _SHORT_REPR.maxlevel = 6, 4, 3


def one_line(text: str, limit: int) -> str:
    """``text`` on one line: control characters escaped as in ``repr``, cut to ``limit`` with an ellipsis."""
    escaped = "".join(char if char.isprintable() else repr(char)[1:-1] for char in text[: 4 * limit])
    return escaped if len(escaped) <= limit else escaped[: limit - 3] + "..."


def echo(value: Any) -> str:
    """A value as a message quotes it: its short ``repr``, one line, at most :data:`MAX_ECHO` characters."""
    return one_line(_SHORT_REPR.repr(value), MAX_ECHO)


class CaseError(ValueError):
    """Bad input in a case file; ``str()`` is one line per problem: file, field, reason.

    The file, field and reason are escaped to one line each and cut to a readable
    length, so whatever a case holds (line breaks in a key, a huge value) a problem
    stays one line.
    """

    def __init__(self, source: str, problems):
        self.source = one_line(str(source), _SOURCE_LENGTH)
        self.problems = [
            (one_line(str(field), _FIELD_LENGTH), one_line(str(reason), _REASON_LENGTH)) for field, reason in problems
        ]
        super().__init__("\n".join(f"{self.source}: {field}: {reason}" for field, reason in self.problems))


@cache
def si_fields(schema: type) -> dict[str, tuple]:
    """``{SI name: (field, conversion)}`` of a section class: every field with a unit suffix.

    A field whose stem is itself a field or an attribute of the class keeps
    only its suffixed name.
    """
    names = {}
    for field in schema.model_fields:
        stem, suffix = split_suffix(field)
        if suffix is None or stem in schema.model_fields or hasattr(schema, stem):
            continue
        names[stem] = (field, SUFFIX_TO_SI[suffix][0])
    return names


def _converted(value: Any, conversion):
    if value is None:
        return None
    if isinstance(value, (list, tuple)):
        return [conversion(item) for item in value]
    return conversion(value)


class CaseModel(BaseModel):
    """Base of all case sections: unknown keys are errors, types are strict, numbers finite, values immutable.

    Attribute access by a key's stem gives its SI value (``cam.speed`` in
    rad/s for ``cam.speed_rpm``; lists element by element; ``None`` stays).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)
    _source: str = PrivateAttr("<case>")

    def __getattr__(self, name: str):
        entry = si_fields(type(self)).get(name)
        if entry is None:
            return super().__getattr__(name)
        field, conversion = entry
        return _converted(getattr(self, field), conversion)
