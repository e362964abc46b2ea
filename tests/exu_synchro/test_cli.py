"""The command line's outputs against hostile input: case names that look like paths or markup, unusable
``--out`` folders (refused before any simulation), a locked folder, and internal errors (one line, no traceback).

Case files may refuse path-like names on their own; these tests force the names on validated cases
(``model_copy``), as a case built in Python could, so the output layer is tested on its own.
"""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from exu_synchro.cases import parse_case, read_case_data
from exu_synchro.cli import main
from exu_synchro.report.files import LOCK_FILE

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
SYNCHRONIZER = CASES / "generic_synchronizer.toml"
FORCE_CONTROL = CASES / "generic_synchronizer_force_control.toml"


def _force_names(monkeypatch, names: dict[str, str]):
    """Validated cases get the hostile name mapped from their file's name, wherever the CLI validates one."""

    def forced(data, source="<case>"):
        case = parse_case(data, source)
        return case.model_copy(update={"name": names.get(case.name, case.name)})

    for where in ("exu_synchro.comparison.comparison.parse_case", "exu_synchro.comparison.runner.parse_case"):
        monkeypatch.setattr(where, forced)
    monkeypatch.setattr("exu_synchro.cli.load_case", lambda path: forced(read_case_data(path), str(path)))


def _case_file(folder: Path, template: Path, name: str) -> Path:
    text = template.read_text()
    stem = read_case_data(template)["name"]
    path = folder / f"{name}.toml"
    path.write_text(text.replace(f'name = "{stem}"', f'name = "{name}"', 1))
    return path


def _tree(root: Path) -> set[Path]:
    return {path for path in root.rglob("*")}


def test_hostile_names_write_nothing_outside_the_output_folder(tmp_path, monkeypatch, capsys):
    work = tmp_path / "work"
    work.mkdir()
    monkeypatch.chdir(work)
    hostile = {
        "up": "../../escaped",
        "absolute": str(tmp_path / "absolute_target"),
        "math": "a$^$b",
        "markup": "<b>bold</b> \"quoted\" & 'single'",
    }
    files = [
        _case_file(tmp_path, template, key)
        for key, template in zip(hostile, [SYNCHRONIZER, FORCE_CONTROL, SYNCHRONIZER, FORCE_CONTROL])
    ]
    _force_names(monkeypatch, hostile)
    before = _tree(tmp_path)
    assert main(["compare", *map(str, files), "--out", "out", "--jobs", "1", "--no-progress"]) == 0
    assert main(["run", str(files[0])]) == 0  # default folder out/<safe name>
    assert main(["run", str(files[2])]) == 0  # the math-text name in the figure's title
    capsys.readouterr()
    written = _tree(tmp_path) - before
    outside = sorted(str(path) for path in written if work / "out" not in path.parents and path != work / "out")
    assert not outside, outside
    data = json.loads((work / "out" / "comparison.json").read_text())
    assert set(data["cases"]) == set(hostile.values())  # the names are kept as labels
    folders = [path for path in (work / "out" / "cases").iterdir()]
    assert len(folders) == 4 and all((folder / "summary.json").is_file() for folder in folders)
    assert {json.loads((f / "summary.json").read_text())["case"] for f in folders} == set(hostile.values())
    page = (work / "out" / "report.html").read_text()
    assert "<b>bold</b>" not in page and "&lt;b&gt;bold&lt;/b&gt; &quot;quoted&quot; &amp;" in page
    runs = [path for path in (work / "out").iterdir() if path.is_dir() and path.name != "cases"]
    assert len(runs) == 2 and all((run / "performance.png").is_file() for run in runs)


def _refused_before_simulating(monkeypatch):
    def not_here(*arguments):
        raise AssertionError("simulated although the output folder is unusable")

    monkeypatch.setattr("exu_synchro.cli.simulate", not_here)
    monkeypatch.setattr("exu_synchro.comparison.runner.simulate", not_here)


@pytest.mark.parametrize("command", ["run", "compare"])
def test_an_unusable_out_exits_2_before_any_simulation(command, tmp_path, monkeypatch, capsys):
    _refused_before_simulating(monkeypatch)
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    cases = [str(SYNCHRONIZER)] + ([str(FORCE_CONTROL)] if command == "compare" else [])
    reasons = {
        str(a_file): "it is a file, not a folder",
        str(a_file / "sub"): "is a file, not a folder",
        str(tmp_path / ("x" * 300)): "a folder name is too long",
    }
    for out, reason in reasons.items():
        assert main([command, *cases, "--out", out] + (["--no-progress"] if command == "compare" else [])) == 2
        errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error:")]
        assert len(errors) == 1 and errors[0].startswith(f"error: --out {out}") and reason in errors[0], errors


def test_a_second_compare_into_a_locked_folder_exits_2(tmp_path, monkeypatch, capsys):
    _refused_before_simulating(monkeypatch)
    out = tmp_path / "out"
    out.mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", _HOLD_LOCK, str(out / LOCK_FILE)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        assert main(["compare", str(SYNCHRONIZER), str(FORCE_CONTROL), "--out", str(out), "--no-progress"]) == 2
    finally:
        holder.kill()
        holder.wait()
    errors = [line for line in capsys.readouterr().err.splitlines() if line.startswith("error:")]
    assert errors == [
        f"error: --out {out}: another exu-synchro process is writing into it (it holds {LOCK_FILE}); "
        "wait, or write elsewhere"
    ]


_HOLD_LOCK = """
import sys, time
from filelock import FileLock
lock = FileLock(sys.argv[1])
lock.acquire()
print("locked", flush=True)
time.sleep(60)
"""


def test_an_internal_error_is_one_line_with_its_type_and_place(tmp_path, monkeypatch, capsys):
    def broken(case, integrator):
        return {}["missing"]

    monkeypatch.setattr("exu_synchro.cli.simulate", broken)
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "out")]) == 1
    errors = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("warning:")]
    assert errors == [f"error: internal error KeyError: 'missing' (at {Path(__file__).name}:{_line_of(broken)})"]


def _line_of(function) -> int:
    return function.__code__.co_firstlineno + 1
