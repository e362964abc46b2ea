"""The command line's outputs against hostile input: case names that look like paths or markup, unusable
``--out`` folders (refused before any simulation), a locked folder, and internal errors (one line, no traceback).

Case files may refuse path-like names on their own; these tests force the names on validated cases
(``model_copy``), as a case built in Python could, so the output layer is tested on its own.
"""

import io
import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from exu_synchro.cases import apply_overrides, parse_case, read_case_data
from exu_synchro.cli import main
from exu_synchro.report.files import LOCK_FILE
from exu_synchro.report.outputs import REPORT_FILE
from exu_synchro.report.result_figures import PLOTS

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
SYNCHRONIZER = CASES / "generic_synchronizer.toml"
FORCE_CONTROL = CASES / "generic_synchronizer_force_control.toml"
CYCLOIDAL = CASES / "robotized_2to3_cycloidal.toml"
#: imported by the simulation and its figures only: checking a case file needs neither
ENGINE_MODULES = ("exudyn", "scipy", "matplotlib", "exu_synchro.simulation", "exu_synchro.comparison")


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
    # the template escapes as markupsafe does (&#34; for a double quote)
    assert "<b>bold</b>" not in page and "&lt;b&gt;bold&lt;/b&gt; &#34;quoted&#34; &amp;" in page
    runs = [path for path in (work / "out").iterdir() if path.is_dir() and path.name != "cases"]
    assert len(runs) == 2 and all((run / "performance.png").is_file() for run in runs)


def _refused_before_simulating(monkeypatch):
    def not_here(*arguments):
        raise AssertionError("simulated although the output folder is unusable")

    monkeypatch.setattr("exu_synchro.simulation.simulate", not_here)  # the CLI imports it when it runs
    monkeypatch.setattr("exu_synchro.gear_change.any_case.simulate", not_here)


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
    def broken(case, integrator, **options):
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


def test_a_shift_imports_its_own_kind_and_no_scipy(tmp_path):
    """The kind tables are lazy (exu_synchro.lazy.LazyRegistry) and the pin's dense assembly needs no scipy.sparse."""
    script = (
        "import sys\n"
        "from exu_synchro.cli import main\n"
        f"code = main(['run', {str(CYCLOIDAL)!r}, '--out', {str(tmp_path / 'out')!r}, '--no-figures'])\n"
        "others = ('harpoon_shift', 'self_energizing', 'synchronizer', 'pneumatic_actuator')\n"
        "loaded = [m for m in sys.modules if m.split('.')[0] == 'scipy' or m.split('.')[-1] in others]\n"
        "print(code, sorted(loaded))\n"
    )
    finished = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert finished.stdout.split("\n")[-2] == "0 []", finished.stdout + finished.stderr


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


def _reaped(pids):
    """Every process of ``pids`` has ended and been reaped (none left running or a zombie)."""
    assert pids
    for pid in pids:
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, os.WNOHANG)


def test_an_interrupted_run_stops_its_figure_process(tmp_path, monkeypatch, capsys, forking):
    def interrupted(case, integrator, **options):
        raise KeyboardInterrupt

    monkeypatch.setattr("exu_synchro.simulation.simulate", interrupted)
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "out")]) == 130
    assert "error: interrupted (SIGINT)" in capsys.readouterr().err
    _reaped(forking)


def test_a_figure_that_fails_is_one_line_with_its_type_and_place(tmp_path, monkeypatch, capsys, forking):
    def broken(result, path=None):
        return 1 / 0

    monkeypatch.setitem(PLOTS, "synchronizer", broken)  # the forked figure process has the same table
    out = tmp_path / "out"
    assert main(["run", str(SYNCHRONIZER), "--out", str(out)]) == 1
    errors = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("warning:")]
    assert len(errors) == 1 and errors[0].startswith("error: internal error FigureWorkerError: drawing the figures: ")
    assert f"ZeroDivisionError: division by zero (at {Path(__file__).name}:{_line_of(broken)})" in errors[0]
    assert not (out / "summary.json").exists() and not (out / "performance.png").exists()
    _reaped(forking)


def test_run_draws_the_same_figure_forked_or_not(tmp_path, capsys, forking, monkeypatch):
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "forked")]) == 0
    _reaped(forking)
    monkeypatch.setattr("exu_synchro.report.figure_worker._can_fork", lambda: False)
    assert main(["run", str(SYNCHRONIZER), "--out", str(tmp_path / "here")]) == 0
    for name in ("performance.png", "timeseries.csv"):
        assert (tmp_path / "forked" / name).read_bytes() == (tmp_path / "here" / name).read_bytes(), name
    wrote = [line for line in capsys.readouterr().out.splitlines() if line.startswith("wrote ")]
    assert wrote == [
        f"wrote {tmp_path / folder / 'timeseries.csv'}, {tmp_path / folder / 'performance.png'}, "
        f"{tmp_path / folder / 'summary.json'}"
        for folder in ("forked", "here")
    ]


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
        exu_synchro.simulation,
        "simulate",
        lambda case, integrator, **options: ran.append(case) or simulate(case, integrator, **options),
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


# -- validate, --version, suggestions, progress line, Exudyn's notes ---------------------------------

#: every shipped file the command line reads: cases (with the duty cycle) and studies
SHIPPED = sorted(CASES.glob("*.toml")) + sorted((ROOT / "studies").glob("*.toml"))
#: what a simulation needs and a check does not (a study's validation imports the run store, not the comparison)
SIMULATION_MODULES = (
    "exudyn",
    "matplotlib",
    "exu_synchro.simulation",
    "exu_synchro.solvers",
    "exu_synchro.comparison.comparison",
)


def test_validate_accepts_every_shipped_file_without_importing_the_engine():
    script = (
        "import sys\n"
        "from exu_synchro.cli import main\n"
        f"code = main(['validate', *{[str(path) for path in SHIPPED]!r}])\n"
        f"print(code, [name for name in {SIMULATION_MODULES!r} if name in sys.modules])\n"
    )
    finished = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    *valid, last = finished.stdout.splitlines()
    assert last == "0 []", finished.stdout + finished.stderr
    assert [line.partition(": valid (")[0] for line in valid] == [str(path) for path in SHIPPED]
    assert {"duty_cycle", "study", "gearshift", "synchronizer"} <= {line.split("(")[1].split()[0] for line in valid}
    assert not [line for line in finished.stderr.splitlines() if line.startswith("error:")]


def _misspelt_copy(folder: Path) -> Path:
    """The shipped 2->3 case with two mistakes: ``cam.speed_rpm`` misspelt and ``fork.mass_kg`` out of range."""
    bad = _bad_copy(folder)
    text = bad.read_text()
    bad.write_text(text.replace("\nspeed_rpm = 140.0", "\nsped_rpm = 140.0", 1))
    assert bad.read_text() != text
    return bad


def test_validate_prints_every_problem_of_every_file_and_exits_2(tmp_path, capsys, monkeypatch):
    _refused_before_simulating(monkeypatch)
    bad = _misspelt_copy(tmp_path)
    study = tmp_path / "study.toml"  # a study whose base case is the bad file: its problems are found too
    study.write_text((ROOT / "studies" / "gearshift_2to3_sobol.toml").read_text())
    study.write_text(
        "\n".join(
            f'base_case = "{bad.name}"' if line.startswith("base_case") else line
            for line in study.read_text().splitlines()
        )
    )
    assert main(["validate", str(bad), str(CYCLOIDAL), str(study)]) == 2
    captured = capsys.readouterr()
    errors = [line for line in captured.err.splitlines() if line.startswith("error:")]
    assert f"error: {bad}: cam.sped_rpm: unknown key (did you mean 'speed_rpm'?)" in errors
    assert any(line.startswith(f"error: {bad}: fork.mass_kg: must be within") for line in errors)
    assert any(line.startswith(f"error: {bad.resolve()}: cam.sped_rpm") for line in errors)  # through the study
    assert errors[-1] == "error: 2 of 3 files are not valid"
    assert captured.out.splitlines() == [f"{CYCLOIDAL}: valid (gearshift 'robotized_2to3_cycloidal')"]


@pytest.mark.parametrize(
    "change, reason",
    [
        ("cam.sped_rpm=3", "cam.sped_rpm: unknown key (did you mean 'speed_rpm'?)"),
        (
            "synchronizer.cone.half_angel_deg=6",
            "synchronizer.cone.half_angel_deg: unknown key (did you mean 'half_angle_deg'?)",
        ),
        ("fork.axial_stifness_N_m=1e6", "fork.axial_stifness_N_m: unknown key (did you mean 'axial_stiffness_N_m'?)"),
    ],
)
def test_a_misspelt_key_prints_the_key_meant(change, reason, tmp_path, capsys):
    assert main(["run", str(CYCLOIDAL), "--set", change, "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.splitlines() == [f"error: {CYCLOIDAL}: {reason}"]


def test_version_prints_the_package_and_exudyn_versions(capsys):
    from importlib import metadata

    import exu_synchro

    with pytest.raises(SystemExit) as stopped:
        main(["--version"])
    assert stopped.value.code == 0
    line = capsys.readouterr().out.strip()
    assert line.startswith(f"exu-synchro {exu_synchro.__version__} (Exudyn {metadata.version('exudyn')},"), line
    assert exu_synchro.__version__ == metadata.version("exu-synchro")  # the package's own number is the installed one


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_run_shows_a_progress_line_on_a_terminal_only(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr("exu_synchro.solvers.progress.PROGRESS_INTERVAL", 0.0)  # every step: shown for a short run
    arguments = ["run", str(SYNCHRONIZER), "--out", str(tmp_path / "out"), "--no-figures"]
    terminal = _Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    assert main(arguments) == 0
    shown = terminal.getvalue()
    lines = shown.split("\r")
    assert len(lines) > 10 and lines[1].startswith("generic_synchronizer: simulated ")
    assert lines[1].endswith(" of at most 1000 ms\033[K") and shown.endswith("\r\033[K")  # cleared at the end
    assert main([*arguments, "--no-progress"]) == 0
    monkeypatch.setattr(sys, "stderr", sys.__stderr__)
    assert main(arguments) == 0  # capsys: not a terminal
    assert "simulated" not in terminal.getvalue()[len(shown) :] + capsys.readouterr().err


def test_run_prints_no_exudyn_note_and_passes_on_a_setting_that_changes_the_run(tmp_path):
    environment = {
        **os.environ,
        "EXUDYN_SUPPRESS_UI_WINDOW_OPEN": "1",  # set by the user: its note says nothing about the run
        "EXUDYN_OUTPUTDIRECTORY": str(tmp_path / "exudyn"),  # it changes where Exudyn writes: said once
    }
    command = [sys.executable, "-m", "exu_synchro.cli", "run", str(SYNCHRONIZER), "--out", str(tmp_path / "out")]
    finished = subprocess.run([*command, "--no-figures"], capture_output=True, text=True, timeout=300, env=environment)
    assert finished.returncode == 0, finished.stderr
    output = (finished.stdout + finished.stderr).splitlines()
    assert not [line for line in output if "NOTE:" in line or "EXUDYN_SUPPRESS_UI_WINDOW_OPEN" in line], output
    assert [line for line in output if "EXUDYN_OUTPUTDIRECTORY" in line] == [
        f'warning: Exudyn: EXUDYN_OUTPUTDIRECTORY is set; exudyn.config.outputDirectory="{tmp_path / "exudyn"}"'
    ]


@pytest.mark.parametrize(
    "argv",
    [
        ["demo", "--out", "out/my demo", "--duty-cycle"],
        [
            "compare",
            "cases/robotized_2to3_cycloidal.toml",
            "cases/robotized_2to3_harmonic.toml",
            "--integrator",
            "radau",
        ],
    ],
)
def test_the_recorded_command_of_a_comparison_runs_as_typed(argv):
    from exu_synchro.cli import _parser, _reproducing_command

    arguments = _parser().parse_args(argv)
    cases = ["cases/a.toml", "cases/b.toml"] if arguments.command == "demo" else arguments.cases
    recorded = _reproducing_command(arguments, cases, "cases/duty_cycle.toml" if arguments.duty_cycle else None)
    again = _parser().parse_args(shlex.split(recorded)[1:])  # argparse exits 2 on an argument it does not know
    assert vars(again) == {**vars(arguments), "duty_cycle": again.duty_cycle}


def test_a_failed_run_writes_its_rows_and_a_summary_marked_failed(tmp_path, capsys):
    case = tmp_path / "short.toml"  # the shipped synchronizer with a time limit it cannot shift within
    shipped = Path(__file__).resolve().parents[2] / "cases" / "generic_synchronizer.toml"
    case.write_text(f'extends = "{shipped}"\n[simulation]\nend_time_ms = 20.0\n')
    out = tmp_path / "out"
    assert main(["run", str(case), "--out", str(out)]) == 1
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "failed" and summary["failure"]["phase"] == "1c"
    assert "time limit" in summary["failure"]["reason"]
    assert summary["provenance"]["command"] == shlex.join(["exu-synchro", "run", str(case), "--out", str(out)])
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert len(rows) > 100 and float(rows[-1].split(",")[0]) <= 0.02
    assert "wrote the run up to the failure" in capsys.readouterr().err


def test_run_records_its_command_with_the_overrides(tmp_path):
    out = tmp_path / "out"
    argv = [
        "run",
        "cases/generic_synchronizer.toml",
        "--set",
        "simulation.step_size_ms=0.05",
        "--out",
        str(out),
        "--no-figures",
    ]
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["provenance"]["command"] == shlex.join(["exu-synchro", *argv])
