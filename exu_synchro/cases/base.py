"""The base of every case schema: immutable strict sections, one-line errors, SI values at the boundary.

A case section is a pydantic model whose keys carry their unit as a suffix
(:data:`exu_synchro.units.SUFFIX_TO_SI`). The models never convert units
themselves: a section answers the key without its suffix with the SI value,
so ``pin.radius_mm = 4.5`` is read as ``pin.radius == 0.0045`` (metres).
That is the only place where a unit conversion happens.

Sections are strict (a number must be a TOML number, not ``true`` or
``"7"``; an integer is a number) and refuse NaN and inf. A problem is one
line, whatever the input holds: :class:`CaseError` escapes control characters
and cuts long parts, and :func:`echo` quotes a value short. :func:`validated`
turns pydantic's errors into those lines, each naming its field by the dotted
path of the user's file; :meth:`CaseModel.updated` validates a changed copy
the same way (docs/parameter_sets.md).
"""

from __future__ import annotations

import difflib
import re
import reprlib
from functools import cache
from typing import Any, Literal, get_args, get_origin

from pydantic import BaseModel, ConfigDict, PrivateAttr, ValidationError

from ..units import SUFFIX_TO_SI, split_suffix
from .overrides import OverrideError, apply_overrides

__all__ = [
    "CaseError",
    "CaseModel",
    "si_fields",
    "echo",
    "one_line",
    "validated",
    "toml_type",
    "did_you_mean",
    "UPDATED",
]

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

    def updated(self, changes: dict[str, Any]) -> CaseModel:
        """A copy with the dotted keys of ``changes`` set, validated again as a case file would be.

        The changes are applied to the raw keys (``model_dump()``: the keys of the
        file, with their unit suffix), as ``--set`` applies them to a file: a
        value, not a whole table, each named by its dotted path. The copy's
        source (its errors, :func:`~exu_synchro.cases.loader.case_source`) is the
        original's with :data:`UPDATED` appended once. Unlike a file, a renamed
        key is refused as an unknown key (the renames are a property of files).

        Parameters
        ----------
        changes : dict
            ``{dotted key: value}`` in the units of the key's suffix.

        Returns
        -------
        CaseModel
            A new validated case of the same schema; ``self`` is not changed.

        Raises
        ------
        CaseError
            If a key names a whole table or reaches into a value, or the changed
            case fails validation (one line per problem, naming the dotted key).

        Examples
        --------
        >>> from exu_synchro.cases import load_case
        >>> case = load_case("cases/robotized_2to3_cycloidal.toml")
        >>> faster = case.updated({"cam.speed_rpm": 180.0, "synchronizer.cone.half_angle_deg": 6.5})
        >>> faster.cam.speed_rpm, case.cam.speed_rpm
        (180.0, 140.0)
        """
        source = self._source if self._source.endswith(UPDATED) else self._source + UPDATED
        try:
            data = apply_overrides(self.model_dump(), changes)
        except OverrideError as error:
            raise CaseError(source, [(error.field, error.reason)]) from None
        return validated(type(self), data, source)


#: appended to the source of a case changed by :meth:`CaseModel.updated`
UPDATED = " (updated)"


def validated(schema: type[CaseModel], data: dict[str, Any], source: str) -> CaseModel:
    """``data`` validated by ``schema``, its source set; :class:`CaseError` naming every problem by its dotted path."""
    try:
        case = schema.model_validate(data)
    except ValidationError as error:
        raise CaseError(source, _merge_unit_mistakes([_problem(e, data, schema) for e in error.errors()])) from None
    case._source = source
    return case


# a model validator names the field it refuses first in its message, relative to its section: "field: reason"
_FIELD_IN_MESSAGE = re.compile(
    r"^([a-z_][a-z0-9_]*(?:\.(?:[a-z_][a-z0-9_]*|[0-9]+))*): (.*)$", re.IGNORECASE | re.DOTALL
)
#: pydantic type error -> what the field must be
_EXPECTED = {
    "float_type": "a number",
    "int_type": "an integer",
    "bool_type": "true or false",
    "string_type": "a string",
    "list_type": "an array",
    "model_type": "a table",
    "dict_type": "a table",
    "model_attributes_type": "a table",
}
_KEY_PART_LENGTH = 40


def toml_type(value) -> str:
    """The TOML name of a parsed value's type, with its article."""
    for python_type, name in ((bool, "a boolean"), (int, "an integer"), (float, "a float"), (str, "a string")):
        if isinstance(value, python_type):
            return name
    return {list: "an array", dict: "a table"}.get(type(value), "a date or time")


def _location(location, data) -> list[str]:
    """The path of a pydantic error location in the user's file.

    A tagged union (``synchronizer`` chosen by its ``fidelity``) puts the tag into
    the location (``synchronizer.simple.cone``); the user's file has no such
    table, so a part that is not a key of its table but one of its string values
    is left out.
    """
    parts, node = [], data
    for part in location:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        elif isinstance(node, dict) and part in [value for value in node.values() if isinstance(value, str)]:
            continue
        else:
            node = None
        parts.append(one_line(str(part), _KEY_PART_LENGTH))
    return parts


def _field_path(parts) -> str:
    return ".".join(parts) or "(top level)"


def _reason(error: dict[str, Any]) -> str:
    """What is wrong with the value of one pydantic error, in the words of a case file."""
    kind = error.get("type", "")
    message = error.get("msg", "invalid value").removeprefix("Value error, ").replace("Input should be", "must be", 1)
    context = error.get("ctx", {})
    if kind == "finite_number":
        return "must be a finite number (not nan or inf)"
    if kind == "too_long":
        return f"must have at most {context.get('max_length')} items, not {context.get('actual_length')}"
    if kind == "string_too_long":
        return f"must have at most {context.get('max_length')} characters, not {len(error.get('input', ''))}"
    if kind in _EXPECTED:
        given = toml_type(error.get("input"))
        if kind == "float_type" and given == "an integer":
            return "must be a number that fits a float (this integer is too large)"
        return f"must be {_EXPECTED[kind]}, not {given}"
    return message


def _problem(error: dict[str, Any], data: dict[str, Any], schema: type[CaseModel]):
    """``(field path, pydantic error type, reason, path of the field meant or None)`` of one pydantic error.

    The last part is set for an unknown key that is a field of its section
    under another unit suffix (``cam.speed_rad_s`` for ``cam.speed_rpm``): that
    field's own "missing" problem is then the same mistake
    (:func:`_merge_unit_mistakes`).
    """
    kind = error.get("type", "")
    path = _location(error["loc"], data)
    context = error.get("ctx", {})
    if kind == "missing":
        return _field_path(path), kind, "required field is missing", None
    if kind == "extra_forbidden":
        key, fields = error["loc"][-1], section_keys(schema, error["loc"][:-1])
        twin = _unit_twin(key, fields)
        if twin is not None:
            return _field_path(path), kind, _wrong_unit(twin), _field_path([*path[:-1], twin])
        hint = did_you_mean(str(key), fields) or " (misspelt, or a unit suffix missing?)"
        return _field_path(path), kind, "unknown key" + hint, None
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        path.append(str(context.get("discriminator", "")).strip("'"))
        expected = context.get("expected_tags", "")
        if kind == "union_tag_not_found":
            return _field_path(path), kind, f"required field is missing (one of {one_line(expected, 60)})", None
        reason = f"must be one of {one_line(expected, 60)} (got {echo(context.get('tag'))})"
        return _field_path(path), kind, reason, None
    message = _reason(error)
    named = _FIELD_IN_MESSAGE.match(message) if kind == "value_error" else None
    if named is not None:
        path += named.group(1).split(".")
        message = named.group(2)
    if "input" in error and not isinstance(error["input"], dict):
        message += f" (got {echo(error['input'])})"
    return _field_path(path), kind, message, None


def _stem(key: str) -> str:
    """A key without its unit suffix; an unknown suffix is the last ``_`` part (``half_angle_rad``)."""
    stem, suffix = split_suffix(key)
    return stem if suffix is not None else key.rsplit("_", 1)[0]


def _wrong_unit(field: str) -> str:
    return f"wrong unit suffix: this field is {field} (give the value in {split_suffix(field)[1]})"


def _unit_twin(key, fields) -> str | None:
    """The field among ``fields`` with a unit suffix and the stem of the unknown ``key`` (``speed_rpm`` for
    ``speed_rad_s``): the field the user meant, given in another unit."""
    if not isinstance(key, str):
        return None
    return next((name for name in fields if name != key and split_suffix(name)[1] and _stem(name) == _stem(key)), None)


#: how alike an unknown key and a field must be to be suggested (difflib's ratio; 0.6 is difflib's default)
SUGGESTION_CUTOFF = 0.6


def did_you_mean(word: str, choices) -> str:
    """`` (did you mean 'name'?)`` with the one of ``choices`` closest to ``word``, or ``""`` if none is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=SUGGESTION_CUTOFF)
    return f" (did you mean {close[0]!r}?)" if close else ""


def section_keys(schema: type[CaseModel], location) -> tuple[str, ...]:
    """The keys ``schema`` allows in the table at ``location`` (a pydantic error location), sorted.

    A list index passes through to the list's items; a part that is no field is
    the tag of a tagged union (``synchronizer.simple.cone``) and picks the
    members whose literal fields hold it. ``()`` where the location leaves the
    schema (a free table such as a study's ``fixed``).
    """
    sections = [schema]
    for part in location:
        if isinstance(part, int):
            continue
        if any(part in section.model_fields for section in sections):
            sections = [
                inner
                for section in sections
                if part in section.model_fields
                for inner in _sections_in(section.model_fields[part].annotation)
            ]
        else:
            sections = [section for section in sections if _has_tag(section, part)]
    return tuple(sorted({name for section in sections for name in section.model_fields}))


def _sections_in(annotation) -> list[type[CaseModel]]:
    """The case sections an annotation holds (``Cam``, ``list[StudyFactor]``, ``Simple | Detailed``, ...)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [section for argument in get_args(annotation) for section in _sections_in(argument)]


def _has_tag(section: type[CaseModel], tag) -> bool:
    """Whether a literal field of ``section`` can hold ``tag`` (the member a tagged union chose)."""
    return any(
        get_origin(field.annotation) is Literal and tag in get_args(field.annotation)
        for field in section.model_fields.values()
    )


def _merge_unit_mistakes(problems):
    """``(path, reason)`` of every problem, less the "missing" one of a field given under another unit suffix."""
    meant = {twin for *_, twin in problems if twin is not None}
    return [(path, reason) for path, kind, reason, _ in problems if not (kind == "missing" and path in meant)]
