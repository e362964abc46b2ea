"""Parameter sets: the deep merge behind ``extends`` and the dotted-key changes behind ``--set`` and ``updated``.

Case data are the plain tables TOML gives (dicts, lists, scalars). Merging a
file over the one it extends merges tables key by key; anything else (a
number, a string, an array, an array of tables such as ``[[shift]]``)
replaces the inherited value as a whole. A dotted key (``cam.speed_rpm``)
names one value inside the tables; a change must name a value, not a whole
table, and its parents must be tables. A key that no schema knows is kept:
the schema then refuses it by the same dotted path.

Nothing here knows the case schemas or a file: a refused change raises
:class:`OverrideError` with the key and the reason, and the caller names
the file (:class:`~exu_synchro.cases.base.CaseError`).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Mapping
from typing import Any

__all__ = ["OverrideError", "merged", "apply_overrides", "without", "key_parts", "leaves", "value_at"]


class OverrideError(ValueError):
    """A change that cannot be applied: ``field`` is the dotted key as given, ``reason`` why."""

    def __init__(self, field: str, reason: str):
        self.field, self.reason = field, reason
        super().__init__(f"{field}: {reason}")


def merged(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``override`` over ``base``: tables merged key by key, any other value replaced whole; no input is changed.

    Keys of ``base`` keep their order; keys only ``override`` has follow them
    in their table.

    Examples
    --------
    >>> merged({"cam": {"lift_mm": 9.0, "speed_rpm": 140.0}}, {"cam": {"speed_rpm": 180.0}})
    {'cam': {'lift_mm': 9.0, 'speed_rpm': 180.0}}
    """
    result = copy.deepcopy(dict(base))
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(result.get(key), dict):
            result[key] = merged(result[key], value)
        else:
            result[key] = copy.deepcopy(value)
    return result


def key_parts(key: Any) -> list[str]:
    """The parts of a dotted key (``"cam.speed_rpm"`` -> ``["cam", "speed_rpm"]``); :class:`OverrideError` if empty."""
    if not isinstance(key, str):
        raise OverrideError(str(key), f"a key must be a string of dotted names, not {type(key).__name__}")
    parts = key.split(".")
    if not all(part.strip() == part and part for part in parts):
        raise OverrideError(key, "a key is names joined by dots, without spaces or empty parts (e.g. cam.speed_rpm)")
    return parts


def _parent(data: dict[str, Any], key: str, create: bool) -> tuple[dict[str, Any] | None, str]:
    """The table holding a dotted key and the key's last part; missing tables made when ``create``, else None."""
    *tables, name = key_parts(key)
    node = data
    for depth, part in enumerate(tables):
        if part not in node and create:
            node[part] = {}
        if part not in node:
            return None, name
        node = node[part]
        if not isinstance(node, dict):
            path = ".".join(tables[: depth + 1])
            raise OverrideError(key, f"{path} is {_kind(node)}, not a table")
    return node, name


def _kind(value: Any) -> str:
    return "an array (give the whole array)" if isinstance(value, list) else "a value"


def apply_overrides(data: Mapping[str, Any], changes: Mapping[str, Any]) -> dict[str, Any]:
    """``data`` with each dotted key of ``changes`` set to its value; ``data`` itself is not changed.

    Parameters
    ----------
    data : mapping
        Case data as read from TOML.
    changes : mapping
        ``{dotted key: value}``, e.g. ``{"cam.speed_rpm": 180, "synchronizer.cone.half_angle_deg": 6.5}``.

    Raises
    ------
    OverrideError
        For a key whose parent is not a table (``cam.speed_rpm.x``, or a key into
        an array), or a key that names a whole table (``cam``).
    """
    result = copy.deepcopy(dict(data))
    for key, value in changes.items():
        table, name = _parent(result, key, create=True)
        if isinstance(table.get(name), dict):
            raise OverrideError(key, "names a whole table: set its values one by one (e.g. key.value)")
        table[name] = copy.deepcopy(value)
    return result


def value_at(data: Mapping[str, Any], key: str) -> Any:
    """The value a dotted key names; a part that is a number indexes an array (``shift_force.force_N.1``).

    Raises :class:`OverrideError` when the key names nothing in ``data``.
    """
    node: Any = data
    for part in key_parts(key):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, Mapping) and part in node:
            node = node[part]
        else:
            raise OverrideError(key, "not set")
    return node


def without(data: Mapping[str, Any], keys: Iterable[str]) -> dict[str, Any]:
    """``data`` without the values of the dotted ``keys`` (a key may name a table); :class:`OverrideError` if unset."""
    result = copy.deepcopy(dict(data))
    for key in keys:
        table, name = _parent(result, key, create=False)
        if table is None or name not in table:
            raise OverrideError(key, "not set, nothing to remove")
        del table[name]
    return result


def leaves(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Every value that is not a table, by its dotted key; an array of tables is indexed (``shift[0].count``).

    Examples
    --------
    >>> leaves({"cam": {"lift_mm": 9.0}, "shift": [{"count": 3}]})
    {'cam.lift_mm': 9.0, 'shift[0].count': 3}
    """
    found: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            found.update(leaves(value, f"{name}."))
        elif isinstance(value, list) and value and all(isinstance(item, Mapping) for item in value):
            for index, item in enumerate(value):
                found.update(leaves(item, f"{name}[{index}]."))
        else:
            found[name] = value
    return found
