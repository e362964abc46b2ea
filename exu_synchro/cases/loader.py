"""Read and validate case files (TOML): one validator, errors that name file, field and reason.

A case file says its ``kind``; :data:`SCHEMAS` maps each kind to its pydantic
schema, which checks every field (strict types, finite numbers, units by
suffix, physical ranges, consistency such as cone wedging). Defaults live in
the shipped case files, not in code: every physical field is required. A key
that was renamed is refused with its new name (:data:`RENAMED`). A file is
read only up to :data:`~exu_synchro.cases.limits.MAX_FILE_BYTES`, and TOML
nested too deep for the parser is refused like any syntax error. A file may
extend another (``extends``, docs/parameter_sets.md): :func:`read_case_data`
returns the resolved data, so every reader of a case sees the same values.

Errors are raised as :class:`~exu_synchro.cases.base.CaseError`, one line each,
naming the field by its dotted path from the top of the file::

    cases/bad.toml: cone.half_angle_deg: must be within [2, 30] deg: synchronizer cones have 5-10 deg; ... (got 50.0)
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..lazy import LazyRegistry
from .base import CaseError, CaseModel, echo, toml_type, validated
from .limits import MAX_FILE_BYTES
from .overrides import OverrideError, apply_overrides, merged, without

if TYPE_CHECKING:  # a name for an annotation only: the schemas are imported on first use
    from .duty_cycle import DutyCycle

__all__ = [
    "SCHEMAS",
    "RENAMED",
    "MAX_EXTENDS_DEPTH",
    "read_case_data",
    "parse_case",
    "load_case",
    "load_duty_cycle",
    "case_source",
    "is_its_file_unchanged",
]

#: longest ``extends`` chain, the file itself included: a base, a variant of it and a few more levels
MAX_EXTENDS_DEPTH = 8

#: case kind -> its schema (imported when a case of that kind is first read: :class:`~exu_synchro.lazy.LazyRegistry`)
SCHEMAS = LazyRegistry(
    __package__,
    {
        "synchronizer": "synchronizer:SynchronizerCase",
        "harpoon_shift": "harpoon_shift:HarpoonShiftCase",
        "gearshift": "gearshift:GearshiftCase",
        "duty_cycle": "duty_cycle:DutyCycle",
        "study": "study:StudyCase",
        "scenario_set": "scenario_set:ScenarioSet",
        "concept_study": "concept_study:ConceptStudy",
        "gear_change": "gear_change:GearChangeCase",
        "self_energizing": "self_energizing:SelfEnergizingCase",
    },
)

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
    return validated(SCHEMAS[kind], data, source)


def read_case_data(path) -> dict[str, Any]:
    """The data of a case file with its ``extends`` chain resolved; :class:`CaseError` if it cannot be read.

    A file that says ``extends = "other.toml"`` (relative to itself) is the
    other file's resolved data with the keys of ``unset`` removed and then its
    own keys merged over it (:func:`~exu_synchro.cases.overrides.merged`:
    tables key by key, any other value replaced whole). ``extends`` and
    ``unset`` are not case keys: they are gone from the data returned. A chain
    is at most :data:`MAX_EXTENDS_DEPTH` files long and must not loop.
    """
    return _resolved(Path(path), (), [])


def _resolved(path: Path, chain: tuple[Path, ...], read: list[Path]) -> dict[str, Any]:
    """The resolved data of ``path``, which ``chain`` (outermost first) extends through; ``read`` gets every
    file read."""
    data = _toml_data(path)
    read.append(path)
    if "extends" not in data and "unset" not in data:
        return data
    source = str(path)
    parent, unset = data.pop("extends", None), data.pop("unset", [])
    if parent is None:
        raise CaseError(source, [("unset", "removes inherited values: needs extends (the file to inherit from)")])
    if not isinstance(parent, str):
        raise CaseError(source, [("extends", f"must be a string, the path of a case file, not {toml_type(parent)}")])
    if not isinstance(unset, list) or not all(isinstance(key, str) for key in unset):
        raise CaseError(source, [("unset", "must be an array of dotted keys (strings)")])
    files = (*chain, path)
    base = path.parent / parent
    if any(base.resolve() == earlier.resolve() for earlier in files):
        loop = " -> ".join(file.name for file in (*files, base))
        raise CaseError(source, [("extends", f"a cycle: {loop}")])
    if len(files) >= MAX_EXTENDS_DEPTH:
        raise CaseError(
            source,
            [("extends", f"more than {MAX_EXTENDS_DEPTH} files deep: a parameter set is a base and a few variants")],
        )
    if not base.is_file():
        raise CaseError(source, [("extends", f"file not found: {echo(parent)} (looked for {base})")])
    try:
        inherited = without(_resolved(base, files, read), unset)
    except OverrideError as error:
        raise CaseError(source, [("unset", f"{error.field}: {error.reason} in {parent}")]) from None
    return merged(inherited, data)


def _toml_data(path: Path) -> dict[str, Any]:
    """The TOML content of one file, without following ``extends``."""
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


def load_case(path, overrides: dict[str, Any] | None = None) -> CaseModel:
    """Read and validate a case file, with dotted-key overrides applied before validation.

    Parameters
    ----------
    path : str or Path
        A TOML case file (its ``extends`` chain resolved, :func:`read_case_data`).
    overrides : dict, optional
        ``{dotted key: value}`` set in the file's data before it is validated
        (``--set``; :func:`~exu_synchro.cases.overrides.apply_overrides`).

    Raises
    ------
    CaseError
        If the file cannot be read, is not valid TOML, an override names a whole
        table or reaches into a value, or the data fail validation.
    """
    source = str(Path(path))
    read: list[Path] = []
    data = _resolved(Path(path), (), read)
    try:
        data = apply_overrides(data, overrides or {})
    except OverrideError as error:
        raise CaseError(source, [(error.field, error.reason)]) from None
    case = parse_case(data, source)
    if not overrides:
        _read_cases[source] = (_stamps(read), case)
    return case


#: per case file read without overrides: the stamps of the files of its chain then, and the case they gave
_read_cases: dict[str, tuple[tuple, CaseModel]] = {}


def _stamps(paths) -> tuple:
    """``(path, modification time [ns], size)`` of each file: what shows that a file changed since."""
    stamps = []
    for path in paths:
        status = Path(path).stat()
        stamps.append((str(path), status.st_mtime_ns, status.st_size))
    return tuple(stamps)


def is_its_file_unchanged(case) -> bool | None:
    """Whether ``case`` is what its file gave when :func:`load_case` last read it and no file of the file's
    ``extends`` chain changed since (their modification times and sizes); None when that is not known (the
    file was not read here without overrides, or a file of the chain changed or went): read it again to tell.

    Reading and validating the file again takes ~1-2 ms, a percent of a shift on the fast path
    (:func:`~exu_synchro.simulation.reproducing_command` asks after every run).
    """
    remembered = _read_cases.get(case_source(case))
    if remembered is None:
        return None
    stamps, read_case = remembered
    try:
        if _stamps(path for path, *_ in stamps) != stamps:
            return None
    except OSError:
        return None
    return read_case is case or read_case == case


def load_duty_cycle(path) -> DutyCycle:
    """Read and validate a duty-cycle file; :class:`~exu_synchro.cases.base.CaseError` on bad input."""
    schedule = load_case(path)
    if schedule.kind != "duty_cycle":
        raise CaseError(str(path), [("kind", f'a duty cycle needs kind = "duty_cycle" (got {schedule.kind!r})')])
    return schedule


def case_source(case) -> str:
    """The file a case was read from (``<case>`` when built in Python; `` (updated)`` appended by ``updated``)."""
    return case._source
