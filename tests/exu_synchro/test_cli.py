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

from exu_synchro.cases import apply_overrides, parse_case, read_case_data
from exu_synchro.cli import main
from exu_synchro.report.files import LOCK_FILE
from exu_synchro.report.outputs import REPORT_FILE

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
SYNCHRONIZER = CASES / "generic_synchronizer.toml"
FORCE_CONTROL = CASES / "generic_synchronizer_force_control.toml"
CYCLOIDAL = CASES / "robotized_2to3_cycloidal.toml"
#: imported by the simulation and its figures only: checking a case file needs neither
ENGINE_MODULES = ("exudyn", "matplotlib", "exu_synchro.simulation", "exu_synchro.comparison")


def _force_names(monkeypatch, names: dict[str, str]):
    """Validated cases get the hostile name mapped from their file's name, wherever the CLI validates one."""

    def forced(data, source="<case>"):
        case = parse_case(data, source)
        return case.model_copy(update={"name": names.get(case.name, case.name)})

    for where in ("exu_synchro.comparison.comparison.parse_case", "exu_synchro.comparison.runner.parse_case"):
        monkeypatch.setattr(where, forced)
    monkeypatch.setattr(
        "exu_synchro.cli.load_case",
        lambda path, overrides: forced(apply_overrides(read_case_data(path), overrides), str(path)),
    )


def _case_file(folder: Path, template: Path, name: str) -> Path:
    """A case file named ``name`` that is ``template`` under another name (it extends the template)."""
    path = folder / f"{name}.toml"
    path.write_text(f"extends = {json.dumps(str(template))}\nname = {json.dumps(name)}\n")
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

    monkeypatch.setattr("exu_synchro.simulation.simulate", not_here)  # the CLI imports it when it runs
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

    monkeypatch.setattr("exu_synchro.simulation.simulate", broken)
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "out")]) == 1
    errors = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("warning:")]
    assert errors == [f"error: internal error KeyError: 'missing' (at {Path(__file__).name}:{_line_of(broken)})"]


def _line_of(function) -> int:
    return function.__code__.co_firstlineno + 1


def _bad_copy(folder: Path) -> Path:
    """The shipped 2->3 case with one value out of range (its [pin] is valid, so every validator runs)."""
    text = CYCLOIDAL.read_text()
    path = folder / "bad.toml"
    path.write_text(text.replace("[fork]\nmass_kg =", "[fork]\nmass_kg = -1.0 #", 1))
    return path


def test_a_bad_case_file_is_reported_without_importing_the_engine(tmp_path):
    bad = _bad_copy(tmp_path)
    assert bad.read_text() != CYCLOIDAL.read_text()
    script = (
        "import sys\n"
        "import exu_synchro\n"
        "from exu_synchro import load_case, CaseError\n"  # the public names still import
        "from exu_synchro.cli import main\n"
        f"code = main(['run', {str(bad)!r}, '--out', {str(tmp_path / 'out')!r}])\n"
        f"print(code, [name for name in {ENGINE_MODULES!r} if name in sys.modules])\n"
    )
    finished = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert finished.stdout.split("\n")[-2] == "2 []", finished.stdout + finished.stderr
    assert "fork.mass_kg" in finished.stderr
    assert not (tmp_path / "out").exists()


def test_the_public_names_are_imported_on_first_use():
    import exu_synchro

    assert exu_synchro.simulate is __import__("exu_synchro.simulation").simulation.simulate
    assert set(exu_synchro.__all__) <= set(dir(exu_synchro))
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        exu_synchro.nothing  # noqa: B018


def test_run_writes_the_figure_unless_no_figures(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(SYNCHRONIZER), "--out", str(out)]) == 0
    assert (out / "performance.png").stat().st_size > 20_000
    assert main(["run", str(SYNCHRONIZER), "--out", str(out), "--no-figures"]) == 0
    assert {path.name for path in out.iterdir()} == {"summary.json", "timeseries.csv"}  # the old figure removed
    assert "performance.png" not in capsys.readouterr().out.splitlines()[-1]


def test_compare_without_figures_writes_a_report_that_says_so(tmp_path, capsys):
    out = tmp_path / "out"
    arguments = ["compare", str(SYNCHRONIZER), str(FORCE_CONTROL), "--out", str(out), "--jobs", "1"]
    assert main([*arguments, "--no-progress", "--no-figures"]) == 0
    capsys.readouterr()
    assert not list(out.rglob("*.png"))
    page = (out / REPORT_FILE).read_text()
    assert "Figures skipped" in page and "data:image/png" not in page
    assert 'id="verdict"' in page and 'id="timeline"' in page


def test_set_changes_the_case_that_runs(tmp_path, monkeypatch, capsys):
    import exu_synchro.simulation

    ran, simulate = [], exu_synchro.simulation.simulate
    monkeypatch.setattr(
        exu_synchro.simulation, "simulate", lambda case, integrator: ran.append(case) or simulate(case, integrator)
    )
    changes = ["--set", "gear.speed_rpm=650", "--set", "control.problem=A", "--set", "cone.half_angle_deg=6.5"]
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "out"), "--no-figures", *changes]) == 0
    (case,) = ran
    assert (case.gear.speed_rpm, case.control.problem, case.cone.half_angle_deg) == (650, "A", 6.5)
    assert case.sleeve.speed_rpm == read_case_data(SYNCHRONIZER)["sleeve"]["speed_rpm"]  # the rest as in the file
    assert "with gear.speed_rpm = 650, control.problem = 'A', cone.half_angle_deg = 6.5" in capsys.readouterr().out


@pytest.mark.parametrize(
    "change, reason",
    [
        ("cam.speed_rad_s=3", "cam.speed_rad_s: wrong unit suffix: this field is speed_rpm (give the value in rpm)"),
        ("cam.sped_rpm=3", "cam.sped_rpm: unknown key"),
        ("cam.speed_rpm.x=3", "cam.speed_rpm.x: cam.speed_rpm is a value, not a table"),
        ("cam=3", "cam: names a whole table"),
        ("cam.speed_rpm=true", "cam.speed_rpm: must be a number, not a boolean"),
        ("cam.speed_rpm=fast", "cam.speed_rpm: must be a number, not a string"),
        ("cam.speed_rpm=1e6", "cam.speed_rpm: must be within"),
    ],
)
def test_a_bad_set_exits_2_naming_the_file_and_the_key(change, reason, tmp_path, capsys):
    assert main(["run", str(CYCLOIDAL), "--set", change, "--out", str(tmp_path / "out")]) == 2
    errors = capsys.readouterr().err.splitlines()
    assert errors == [errors[0]] and errors[0].startswith(f"error: {CYCLOIDAL}: {reason}"), errors
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("change", ["cam.speed_rpm", "=3", "cam.speed_rpm=", 'cam.motion_law="cycloidal', "a=1\nb=2"])
def test_a_set_that_is_not_key_value_exits_2(change, capsys):
    with pytest.raises(SystemExit) as stopped:
        main(["run", str(CYCLOIDAL), "--set", change])
    assert stopped.value.code == 2
    assert "argument --set:" in capsys.readouterr().err
