"""Read and validate case files (TOML): one validator, errors that name file, field and reason.

A case file says its ``kind``; :data:`SCHEMAS` maps each kind to its pydantic
schema, which checks every field (strict types, finite numbers, units by
suffix, physical ranges, consistency such as cone wedging). Defaults live in
the shipped case files, not in code: every physical field is required. A key
that was renamed is refused with its new name (:data:`RENAMED`). A file is
read only up to :data:`~exu_synchro.cases.limits.MAX_FILE_BYTES`, and TOML
nested too deep for the parser is refused like any syntax error.

Errors are raised as :class:`~exu_synchro.cases.base.CaseError`, one line each,
naming the field by its dotted path from the top of the file::

    cases/bad.toml: cone.half_angle_deg: must be within [2, 30] deg: synchronizer cones have 5-10 deg; ... (got 50.0)
"""

from __future__ import annotations

import re
import tomllib
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..units import split_suffix
from .base import CaseError, CaseModel, echo, one_line
from .duty_cycle import DutyCycle
from .gearshift import GearshiftCase
from .limits import MAX_FILE_BYTES
from .synchronizer import SynchronizerCase

__all__ = ["SCHEMAS", "RENAMED", "read_case_data", "parse_case", "load_case", "load_duty_cycle", "case_source"]

#: case kind -> its schema
SCHEMAS = {"synchronizer": SynchronizerCase, "gearshift": GearshiftCase, "duty_cycle": DutyCycle}

#: case kind -> {old key: new key}; an old key is refused with the name to use instead
RENAMED = {
    "gearshift": {
        "synchronizer.cone_radius_mm": "synchronizer.cone.mean_radius_m (in m)",
        "synchronizer.cone_half_angle_deg": "synchronizer.cone.half_angle_deg",
        "synchronizer.friction_coefficient": "synchronizer.cone.friction_coefficient",
        "synchronizer.regularization_speed_rpm": "synchronizer.cone.regularization_speed_rpm",
        "synchronizer.synchronized_speed_rpm": "synchronizer.cone.synchronized_speed_rpm",
        "cam.motor.inertia_kg_m2": "cam.motor.inertia_kgm2",
    },
}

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


def _toml_type(value) -> str:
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
        given = _toml_type(error.get("input"))
        if kind == "float_type" and given == "an integer":
            return "must be a number that fits a float (this integer is too large)"
        return f"must be {_EXPECTED[kind]}, not {given}"
    return message


def _problem(error: dict[str, Any], data: dict[str, Any]):
    """``(field path, pydantic error type, reason)`` of one pydantic error on ``data``."""
    kind = error.get("type", "")
    path = _location(error["loc"], data)
    context = error.get("ctx", {})
    if kind == "missing":
        return _field_path(path), kind, "required field is missing"
    if kind == "extra_forbidden":
        return _field_path(path), kind, "unknown key (misspelt, or a unit suffix missing?)"
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        path.append(str(context.get("discriminator", "")).strip("'"))
        expected = context.get("expected_tags", "")
        if kind == "union_tag_not_found":
            return _field_path(path), kind, f"required field is missing (one of {one_line(expected, 60)})"
        return _field_path(path), kind, f"must be one of {one_line(expected, 60)} (got {echo(context.get('tag'))})"
    message = _reason(error)
    named = _FIELD_IN_MESSAGE.match(message) if kind == "value_error" else None
    if named is not None:
        path += named.group(1).split(".")
        message = named.group(2)
    if "input" in error and not isinstance(error["input"], dict):
        message += f" (got {echo(error['input'])})"
    return _field_path(path), kind, message


def _stem(key: str) -> str:
    """A key without its unit suffix; an unknown suffix is the last ``_`` part (``half_angle_rad``)."""
    stem, suffix = split_suffix(key)
    return stem if suffix is not None else key.rsplit("_", 1)[0]


def _merge_unit_mistakes(problems):
    """Report an unknown key plus a missing key of the same stem as one wrong-unit problem."""
    missing = [path for path, kind, _ in problems if kind == "missing"]
    merged, consumed = [], set()
    for path, kind, reason in problems:
        if kind == "extra_forbidden":
            section, _, name = path.rpartition(".")
            twin = next(
                (m for m in missing if m.rpartition(".")[0] == section and _stem(m.rpartition(".")[2]) == _stem(name)),
                None,
            )
            if twin is not None:
                consumed.add(twin)
                field = twin.rpartition(".")[2]
                merged.append(
                    (path, f"wrong unit suffix: this field is {field} (give the value in {split_suffix(field)[1]})")
                )
                continue
        merged.append((path, reason))
    return [(path, reason) for path, reason in merged if path not in consumed]


def _renamed_keys(data: dict[str, Any], kind: str):
    """Problems for every key of ``data`` that was renamed."""
    problems = []
    for old, new in RENAMED.get(kind, {}).items():
        table = data
        *sections, key = old.split(".")
        for section in sections:
            table = table.get(section) if isinstance(table, dict) else None
        if isinstance(table, dict) and key in table:
            problems.append((old, f"renamed to {new}"))
    return problems


def parse_case(data: dict[str, Any], source: str = "<case>") -> CaseModel:
    """Validate a case given as a dictionary (as read from TOML)."""
    if not isinstance(data, dict):
        raise CaseError(source, [("(top level)", "a case must be a table of keys")])
    kind = data.get("kind")
    if kind is None:
        raise CaseError(source, [("kind", f"required field is missing (one of {sorted(SCHEMAS)})")])
    if not isinstance(kind, str) or kind not in SCHEMAS:
        raise CaseError(source, [("kind", f"unknown kind {echo(kind)}; expected one of {sorted(SCHEMAS)}")])
    renamed = _renamed_keys(data, kind)
    if renamed:
        raise CaseError(source, renamed)
    try:
        case = SCHEMAS[kind].model_validate(data)
    except ValidationError as error:
        raise CaseError(source, _merge_unit_mistakes([_problem(e, data) for e in error.errors()])) from None
    case._source = source
    return case


def read_case_data(path) -> dict[str, Any]:
    """The TOML content of a case file; :class:`CaseError` if it cannot be read or parsed."""
    path = Path(path)
    source = str(path)
    try:
        with path.open("rb") as handle:
            content = handle.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise CaseError(source, [("(file)", "file not found")]) from None
    except OSError as error:
        raise CaseError(source, [("(file)", f"cannot be read: {error.strerror or error}")]) from None
    if len(content) > MAX_FILE_BYTES:
        raise CaseError(
            source, [("(file)", f"larger than {MAX_FILE_BYTES // 1000} kB: not a case file (a case is a few kB)")]
        )
    try:
        text = content.decode("utf-8")
    except UnicodeDecodeError as error:
        raise CaseError(source, [("(file)", f"not UTF-8 text: byte {error.start} cannot be decoded")]) from None
    try:
        return tomllib.loads(text)
    except RecursionError:
        raise CaseError(source, [("(syntax)", "malformed TOML: arrays or tables nested too deep")]) from None
    except ValueError as error:  # TOMLDecodeError, or an integer too long to convert
        raise CaseError(source, [("(syntax)", f"malformed TOML: {error}")]) from None


def load_case(path) -> CaseModel:
    """Read and validate a case file.

    Parameters
    ----------
    path : str or Path
        A TOML case file.

    Raises
    ------
    CaseError
        If the file cannot be read, is not valid TOML, or fails validation.
    """
    return parse_case(read_case_data(path), str(Path(path)))


def load_duty_cycle(path) -> DutyCycle:
    """Read and validate a duty-cycle file; :class:`~exu_synchro.cases.base.CaseError` on bad input."""
    schedule = load_case(path)
    if schedule.kind != "duty_cycle":
        raise CaseError(str(path), [("kind", f'a duty cycle needs kind = "duty_cycle" (got {schedule.kind!r})')])
    return schedule


def case_source(case) -> str:
    """The file a case was read from (``<case>`` when built in Python)."""
    return case._source
