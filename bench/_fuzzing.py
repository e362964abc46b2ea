"""Seeded mutations of the shipped case files and the classification of what ``exu-synchro run`` makes of them.

Shared by ``bench/fuzz.py`` (thousands of mutations, one subprocess each) and
``tests/test_fuzz.py`` (a few hundred, in-process where the case is refused at
validation). A mutation is a function of its seed alone (``random.Random(seed)``
picks the shipped case and the change), so ``mutation(seed)`` reproduces it
anywhere; its description says what was changed in words.

Every run ends in one of four classes:

- clean refusal: exit 2, and every line on stderr other than a ``warning:`` is
  ``error: <file>: <field>: <reason>``;
- clean failure: exit 1 with an ``error:`` line;
- good run: exit 0 with ``summary.json`` whose every number is finite and whose
  energy balance error is within the case's tolerance;
- defect: anything else (a traceback, another exit status, a timeout, raw
  control characters on stderr, a missing or non-finite summary, an open
  energy balance, a file written outside the output folder), with the reason.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import random
import re
import resource
import subprocess
import sys
import time
import tomllib
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

from exu_synchro import cli
from exu_synchro.cases import load_case, read_case_data

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
#: energy balance error a good run must stay within unless its case sets ``simulation.energy_balance_tolerance``
DEFAULT_TOLERANCE = 1e-3
REFUSAL, FAILURE, GOOD, DEFECT = "clean refusal", "clean failure", "good run", "defect"
CLASSES = (REFUSAL, FAILURE, GOOD, DEFECT)
#: the file and output folder of a run, relative to its working folder
CASE_FILE, OUT_DIR = "case.toml", "out"
#: a run's working folder, three levels below its own folder, so that a name such as ``../../..`` still lands
#: inside the run's folder, where it is seen
WORK_DIR = Path("sandbox", "cwd", "work")

SCALES = (0.0, -1.0, 1e-6, 1e6, 1.5)
NON_FINITE = (math.nan, math.inf, -math.inf)
HOSTILE_STRINGS = (
    "../../../escape",
    "a/b",
    "..",
    ".",
    "",
    " ",
    "line\nbreak",
    "carriage\rreturn",
    "\x1b[31mred\x1b[0m",
    "nul\x00byte",
    "bell\x07",
    "$",
    "$x^$",
    "$\\notacommand$",
    "$\\frac{1}{0}$",
    "50%s{0}",
    "C:\\windows\\path",
    "\u202eevil",
    "<script>alert(1)</script>",
    "n" * 300,
)
HUGE_STRING_LENGTH = 1_000_000
HUGE_LIST_LENGTH = 100_000
DEEP_TABLES = 200
DEEP_INLINE = 5_000
STRAY_BRACKETS = ("[", "]", "[[", "[simulation", "]]]")
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+\Z")
#: characters a TOML basic string must escape (the tab too, for simplicity)
_TOML_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
#: control characters that must not reach a terminal raw (line breaks and tabs are fine)
_RAW_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")


# --- a small TOML writer (tomli_w is not a dependency) --------------------------------------------------------------


def _string(text: str) -> str:
    escaped = "".join(
        "\\" + char if char in '"\\' else f"\\u{ord(char):04X}" if _TOML_CONTROL.match(char) else char for char in text
    )
    return f'"{escaped}"'


def _key(key: str) -> str:
    return key if _BARE_KEY.match(key) else _string(key)


def _value(value) -> str:
    """A value written inline (arrays and tables included)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") if math.isinf(value) else repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, list):
        return "[" + ", ".join(_value(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(key)} = {_value(item)}" for key, item in value.items()) + "}"
    raise TypeError(f"no TOML form for {type(value).__name__}")


def _is_section(value) -> bool:
    """A table, or an array of tables: written under its own header."""
    is_table_array = isinstance(value, list) and bool(value) and all(isinstance(item, dict) for item in value)
    return isinstance(value, dict) or is_table_array


def _write_table(table: dict, header: tuple, lines: list, array: bool = False):
    if header:
        name = ".".join(_key(part) for part in header)
        lines.append(f"\n[[{name}]]" if array else f"\n[{name}]")
    lines += [f"{_key(key)} = {_value(value)}" for key, value in table.items() if not _is_section(value)]
    for key, value in table.items():
        if isinstance(value, dict):
            _write_table(value, (*header, key), lines)
        elif _is_section(value):
            for item in value:
                _write_table(item, (*header, key), lines, array=True)


def dumps(data: dict) -> str:
    """TOML text of a parsed case: nested tables, arrays of tables, inline arrays and tables, escaped strings."""
    lines = []
    _write_table(data, (), lines)
    return "\n".join(lines).lstrip("\n") + "\n"


# --- mutations -------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Mutation:
    """One mutated case file: its seed, the shipped case it came from, what changed, the file's bytes.

    ``data`` is the mutated table when the file is still valid TOML (``None`` when the text was broken).
    """

    seed: int
    case: str
    description: str
    content: bytes
    data: dict | None

    @property
    def tolerance(self) -> float:
        """The energy balance tolerance a good run of this case must meet."""
        simulation = (self.data or {}).get("simulation")
        value = simulation.get("energy_balance_tolerance") if isinstance(simulation, dict) else None
        return float(value) if _is_number(value) else DEFAULT_TOLERANCE


def shipped_cases() -> dict[str, dict]:
    """File name -> data of every shipped case, its ``extends`` resolved (a mutation is a whole file)."""
    return {path.name: read_case_data(path) for path in sorted(CASES.glob("*.toml"))}


def _path_name(path: tuple) -> str:
    return "".join(f"[{part}]" if isinstance(part, int) else ("." if i else "") + part for i, part in enumerate(path))


def _leaves(value, path=()):
    """``(path, value)`` of every table, array and scalar below ``value`` (depth first, the root excluded)."""
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        yield (*path, key), item
        yield from _leaves(item, (*path, key))


def _parent(data, path):
    for part in path[:-1]:
        data = data[part]
    return data


def _pick(rng, data, accept):
    """A random ``(path, value)`` of ``data`` with ``accept(value)``; ``None`` if there is none."""
    candidates = [(path, value) for path, value in _leaves(data) if accept(value)]
    return rng.choice(candidates) if candidates else None


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _set(data, path, value):
    _parent(data, path)[path[-1]] = value


def _scale(rng, data):
    picked = _pick(rng, data, _is_number)
    if picked is None:
        return None
    path, old = picked
    if rng.random() < 0.3:
        new = rng.choice(NON_FINITE)
    else:
        factor = rng.choice(SCALES)
        new = old * factor if isinstance(old, float) or factor != int(factor) else old * int(factor)
    _set(data, path, new)
    return f"{_path_name(path)} = {old!r} -> {new!r}"


def _swap_type(rng, data):
    picked = _pick(rng, data, lambda v: not isinstance(v, dict))
    if picked is None:
        return None
    path, old = picked
    if _is_number(old):
        new = rng.choice([True, str(old), "fuzz", [old], {"value": old}, []])
    elif isinstance(old, str):
        new = rng.choice([1.0, 0, -1, True, [old]])
    elif isinstance(old, bool):
        new = rng.choice([1, "true", [old]])
    else:
        new = rng.choice([1.0, "fuzz", {"value": 1.0}, True])
    _set(data, path, new)
    return f"{_path_name(path)} = {old!r} -> {new!r} (type {type(old).__name__} -> {type(new).__name__})"


def _delete(rng, data):
    picked = _pick(rng, data, lambda v: True)
    if picked is None:
        return None
    path, _ = picked
    del _parent(data, path)[path[-1]]
    return f"delete {_path_name(path)}"


def _add_key(rng, data):
    tables = [((), data)] + [(path, value) for path, value in _leaves(data) if isinstance(value, dict)]
    path, table = rng.choice(tables)
    keys = [key for key, value in table.items() if not isinstance(value, dict)]
    if keys and rng.random() < 0.5:
        old = rng.choice(keys)
        stem = old.rsplit("_", 1)[0] if "_" in old else old
        new = stem + rng.choice(["_mm", "_deg", "_rad", "_ms", "_rpm", "_N", "_kg", ""])
        if new in table:
            return None
        table[new] = table.pop(old)
        return f"rename {_path_name((*path, old))} -> {new}"
    value = rng.choice([1.0, "fuzz", True, [1.0, 2.0]])
    table["fuzz_extra"] = value
    return f"add {_path_name((*path, 'fuzz_extra'))} = {value!r}"


def _huge(rng, data):
    choice = rng.randrange(3)
    if choice == 0:
        picked = _pick(rng, data, lambda v: isinstance(v, str))
        if picked is None:
            return None
        _set(data, picked[0], "x" * HUGE_STRING_LENGTH)
        return f"{_path_name(picked[0])} = a string of {HUGE_STRING_LENGTH} characters"
    if choice == 1:
        picked = _pick(rng, data, lambda v: _is_number(v) or isinstance(v, list))
        if picked is None:
            return None
        _set(data, picked[0], [float(i) for i in range(HUGE_LIST_LENGTH)])
        return f"{_path_name(picked[0])} = a list of {HUGE_LIST_LENGTH} numbers 0, 1, 2, ..."
    nested = {"leaf": 1.0}
    for _ in range(DEEP_TABLES):
        nested = {"deeper": nested}
    data["fuzz_deep"] = nested
    return f"add fuzz_deep: tables nested {DEEP_TABLES} deep"


def _hostile(rng, data):
    strings = [(path, value) for path, value in _leaves(data) if isinstance(value, str)]
    if not strings:
        return None
    named = [(path, value) for path, value in strings if path in (("name",), ("description",))]
    path, old = rng.choice(named if named and rng.random() < 0.6 else strings)
    new = rng.choice(HOSTILE_STRINGS)
    _set(data, path, new)
    return f"{_path_name(path)} = {old!r} -> {new!r}"


def _truncate(rng, content: bytes):
    cut = rng.randrange(len(content))
    return content[:cut], f"text truncated after {cut} of {len(content)} bytes"


def _stray_bracket(rng, content: bytes):
    lines = content.split(b"\n")
    at = rng.randrange(len(lines))
    bracket = rng.choice(STRAY_BRACKETS)
    lines.insert(at, bracket.encode())
    return b"\n".join(lines), f"line {at + 1}: a stray {bracket!r} inserted"


def _deep_inline(rng, content: bytes):
    if rng.random() < 0.5:
        value = "[" * DEEP_INLINE + "]" * DEEP_INLINE
        what = "arrays"
    else:
        value = "{a = " * DEEP_INLINE + "1" + "}" * DEEP_INLINE
        what = "inline tables"
    return content + f"fuzz_deep = {value}\n".encode(), f"appended fuzz_deep: {what} nested {DEEP_INLINE} deep"


def _bad_bytes(rng, content: bytes):
    at = rng.randrange(len(content))
    junk = rng.choice([b"\xff\xfe", b"\x00", b"\xc3"])
    return content[:at] + junk + content[at:], f"byte {at}: {junk!r} inserted (not UTF-8 text)"


#: operators on the parsed table: (weight, function); each returns its description, or None if it found nothing
DATA_OPERATORS = ((30, _scale), (15, _swap_type), (8, _delete), (10, _add_key), (8, _huge), (15, _hostile))
#: operators on the written bytes (the result is usually not TOML any more)
TEXT_OPERATORS = ((5, _truncate), (4, _stray_bracket), (2, _deep_inline), (2, _bad_bytes))


def mutation(seed: int, cases: dict[str, dict] | None = None) -> Mutation:
    """The mutation of ``seed``: one shipped case with one change, or two (one time in five)."""
    rng = random.Random(seed)
    cases = cases if cases is not None else shipped_cases()
    name = rng.choice(sorted(cases))
    data = copy.deepcopy(cases[name])
    operators = [operator for _, operator in DATA_OPERATORS + TEXT_OPERATORS]
    weights = [weight for weight, _ in DATA_OPERATORS + TEXT_OPERATORS]
    on_text = {operator for _, operator in TEXT_OPERATORS}
    descriptions, text_operators = [], []
    for _ in range(2 if rng.random() < 0.2 else 1):
        operator = rng.choices(operators, weights)[0]
        if operator in on_text:
            text_operators.append(operator)
            continue
        description = operator(rng, data)
        if description is not None:
            descriptions.append(description)
    content = dumps(data).encode()
    for operator in text_operators:
        content, description = operator(rng, content)
        descriptions.append(description)
    if not descriptions:
        descriptions.append("unchanged (the operator found nothing to change)")
    try:
        parsed = tomllib.loads(content.decode())
    except (tomllib.TOMLDecodeError, UnicodeDecodeError, RecursionError):
        parsed = None
    return Mutation(seed, name, f"{name}: " + "; ".join(descriptions), content, parsed)


# --- running ---------------------------------------------------------------------------------------------------------


@dataclass
class Outcome:
    """What a run of ``exu-synchro run`` left: exit status (``None`` on a timeout), output, files, wall time."""

    returncode: int | None
    stdout: str
    stderr: str
    seconds: float
    summary: dict | None = None
    summary_problem: str = ""
    stray_files: list = field(default_factory=list)


def _prepare(mutation: Mutation, run_dir: Path) -> Path:
    work = Path(run_dir) / WORK_DIR
    work.mkdir(parents=True)
    (work / CASE_FILE).write_bytes(mutation.content)
    return work


def _finish(outcome: Outcome, run_dir: Path) -> Outcome:
    """Read the run's summary and list every file it wrote outside its output folder."""
    run_dir = Path(run_dir)
    work = run_dir / WORK_DIR
    allowed = {work / CASE_FILE}
    outcome.stray_files = [
        str(path.relative_to(run_dir))
        for path in sorted(run_dir.rglob("*"))
        if path.is_file() and path not in allowed and (work / OUT_DIR) not in path.parents
    ]
    summary = work / OUT_DIR / "summary.json"
    if summary.is_file():
        try:
            outcome.summary = json.loads(summary.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError) as error:
            outcome.summary_problem = f"summary.json is not JSON: {error}"
    else:
        outcome.summary_problem = "no summary.json in the output folder"
    return outcome


def would_simulate(mutation: Mutation, scratch_dir: Path) -> bool:
    """Whether ``exu-synchro run`` would get past validation to a simulation (the slow runs)."""
    path = Path(scratch_dir) / f"probe_{mutation.seed}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(mutation.content)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = load_case(path)
    except Exception:  # a CaseError, or an unexpected error that the run itself then records with its traceback
        return False
    finally:
        path.unlink()
    return case.kind != "duty_cycle"


def run_in_process(mutation: Mutation, run_dir: Path) -> Outcome:
    """Run the CLI in this process (for a case refused at validation: no simulation, no timeout needed)."""
    work = _prepare(mutation, run_dir)
    stdout, stderr = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    with contextlib.chdir(work), contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        try:
            returncode = cli.main(["run", CASE_FILE, "--out", OUT_DIR])
        except SystemExit as exit_:
            returncode = exit_.code
        except Exception:  # what a user would see as a traceback
            traceback.print_exc()
            returncode = None
    outcome = Outcome(returncode, stdout.getvalue(), stderr.getvalue(), time.perf_counter() - start)
    return _finish(outcome, run_dir)


def run_subprocess(mutation: Mutation, run_dir: Path, timeout: float, memory_limit_bytes: int | None = None):
    """Run ``python -m exu_synchro.cli run case.toml --out out`` as a user would, killed after ``timeout`` s.

    ``memory_limit_bytes`` caps the child's address space (a case asking for millions of elements then
    fails inside the child instead of exhausting the machine). One BLAS thread per run: the runs are parallel.
    """
    work = _prepare(mutation, run_dir)
    environment = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    command = [sys.executable, "-m", "exu_synchro.cli", "run", CASE_FILE, "--out", OUT_DIR]
    start = time.perf_counter()
    process = subprocess.Popen(command, cwd=work, env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if memory_limit_bytes is not None:
        with contextlib.suppress(ProcessLookupError):
            resource.prlimit(process.pid, resource.RLIMIT_AS, (memory_limit_bytes, memory_limit_bytes))
    try:
        stdout, stderr = process.communicate(timeout=timeout)
        returncode = process.returncode
    except subprocess.TimeoutExpired:
        process.kill()
        stdout, stderr = process.communicate()
        returncode = None
    seconds = time.perf_counter() - start
    outcome = Outcome(returncode, stdout.decode(errors="replace"), stderr.decode(errors="replace"), seconds)
    return _finish(outcome, run_dir)


# --- classification --------------------------------------------------------------------------------------------------


def _non_finite(value, path="summary"):
    """Paths of the non-finite numbers in a parsed summary."""
    if isinstance(value, float) and not math.isfinite(value):
        return [path]
    if isinstance(value, dict):
        return [found for key, item in value.items() for found in _non_finite(item, f"{path}.{key}")]
    if isinstance(value, list):
        return [found for i, item in enumerate(value) for found in _non_finite(item, f"{path}[{i}]")]
    return []


def _balance_problem(summary: dict, tolerance: float) -> str:
    error = summary.get("energy_balance_error")
    if not _is_number(error):
        return f"summary.energy_balance_error is {error!r}, not a number"
    if not abs(error) <= tolerance:
        return f"open energy balance: |energy_balance_error| = {abs(error):.3g} > tolerance {tolerance:g}"
    return ""


def classify(outcome: Outcome, tolerance: float = DEFAULT_TOLERANCE) -> tuple[str, str]:
    """``(class, reason)`` of a run; the reason says what made a defect (empty for the other classes)."""
    stderr, code = outcome.stderr, outcome.returncode
    if code is None and "Traceback" not in stderr:
        return DEFECT, f"timeout after {outcome.seconds:.0f} s"
    if "Traceback" in stderr:
        return DEFECT, "traceback: " + _last_line(stderr)
    if outcome.stray_files:
        return DEFECT, "wrote outside the output folder: " + ", ".join(outcome.stray_files[:5])
    raw = _RAW_CONTROL.search(stderr)
    if raw is not None:
        return DEFECT, f"raw control character {raw.group()!r} on stderr"
    messages = [line for line in stderr.splitlines() if line and not line.startswith("warning: ")]
    if code == cli.EXIT_BAD_INPUT:
        if not messages:
            return DEFECT, "exit 2 without a message"
        unnamed = [line for line in messages if not line.startswith(f"error: {CASE_FILE}: ")]
        if unnamed:
            return DEFECT, f"exit 2 with a line that is not 'error: {CASE_FILE}: field: reason': {unnamed[0][:200]!r}"
        return REFUSAL, ""
    if code == cli.EXIT_FAILED:
        if not any(line.startswith("error: ") for line in messages):
            return DEFECT, "exit 1 without an 'error:' line"
        return FAILURE, ""
    if code == cli.EXIT_OK:
        if outcome.summary is None:
            return DEFECT, "exit 0 but " + outcome.summary_problem
        non_finite = _non_finite(outcome.summary)
        if non_finite:
            return DEFECT, f"exit 0 with non-finite values: {', '.join(non_finite[:5])}"
        problem = _balance_problem(outcome.summary, tolerance)
        if problem:
            return DEFECT, "exit 0 with an " + problem if problem.startswith("open") else "exit 0 but " + problem
        return GOOD, ""
    return DEFECT, f"exit status {code}"


def _last_line(text: str) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    return lines[-1][:300] if lines else ""


def stderr_tail(text: str, lines: int = 4, width: int = 300) -> list[str]:
    """The last lines of a run's stderr, each cut to ``width`` characters (for reports)."""
    return [line[:width] for line in text.splitlines()[-lines:]]
