"""Command line: ``exu-synchro run|compare|demo|study|validate`` (thin; the Python façade does the work).

Exit status: 0 success, 2 bad input (file, field, reason on stderr; an unusable
``--out`` or one locked by another comparison, found before anything runs), 1
failed simulation (phase, time, cause on stderr) or an internal error (its type
and innermost frame on one line), 130 / 143 interrupted by SIGINT / SIGTERM (the
workers are stopped first). Never a bare traceback.

The engine (Exudyn, scipy, matplotlib, the comparison machinery) is imported
only once the input has been read and checked, so that a bad case file is
reported in a fraction of a second; ``validate`` checks files without it
(exit 0 when every file is valid, 2 otherwise), and ``--version`` reads the
installed versions without importing Exudyn. On a terminal, ``run`` shows the
simulated time on one line that it clears when the run ends.
"""

from __future__ import annotations

import argparse
import contextlib
import shlex
import signal
import sys
import tomllib
import warnings
from pathlib import Path

from . import __version__
from .cases import CaseError, load_case
from .report.files import OutputError, check_output_folder, safe_folder_name
from .report.text import verdict_table
from .units import RPM_PER_RAD_S

__all__ = ["main"]

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
EXIT_SIGINT, EXIT_SIGTERM = 128 + signal.SIGINT, 128 + signal.SIGTERM


class _Terminated(BaseException):
    """SIGTERM, raised where the program is, so that every ``finally`` (stopping the workers) runs."""


def _terminate(signum, frame):
    raise _Terminated


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="exu-synchro", description="Gearshift dynamics on Exudyn.")
    parser.add_argument("--version", action=_Version, help="print the versions of exu-synchro and Exudyn and exit")
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run one case file and write summary.json, timeseries.csv, figures")
    run.add_argument("case", help="case file (TOML)")
    run.add_argument("--out", default=None, help="output folder (default: out/<case name>)")
    run.add_argument(
        "--integrator",
        choices=("exudyn", "radau"),
        default="exudyn",
        help="exudyn: generalized-alpha with located events (fast); radau: RADAU5 reference",
    )
    run.add_argument(
        "--no-figures", action="store_true", help="write no PNG figure (summary.json and timeseries.csv only)"
    )
    run.add_argument(
        "--set",
        type=_override,
        action="append",
        default=[],
        metavar="KEY=VALUE",
        dest="overrides",
        help="set a value of the case before it is validated (repeatable): KEY is dotted (cam.speed_rpm), "
        'VALUE a TOML value (180, 6.5, true, [0.0, 37.5], "cycloidal"; a bare word is a string)',
    )
    run.add_argument("--no-progress", action="store_true", help="no progress line (shown on a terminal only)")
    run.add_argument("--animate", action="store_true", help="also write animation.mp4 of the shift (gearshift cases)")
    run.add_argument(
        "--parquet",
        action="store_true",
        help="also write the time series as timeseries.parquet (units in its metadata)",
    )
    animate = commands.add_parser(
        "animate", help="write the animation (MP4, or GIF without an encoder) of a gearshift run folder"
    )
    animate.add_argument("run_dir", metavar="RUN_DIR", help="a folder written by exu-synchro run")
    animate.add_argument("--out", default=None, help="the film, .mp4 or .gif (default: RUN_DIR/animation.mp4)")
    animate.add_argument("--fps", type=_positive_int, default=25, help="frames per second (default: 25)")
    animate.add_argument("--duration", type=float, default=10.0, help="film length in seconds (default: 10)")
    validate = commands.add_parser(
        "validate", help="check case, study and duty-cycle files without simulating (exit 0 if all are valid, else 2)"
    )
    validate.add_argument("files", nargs="+", metavar="FILE", help="case, study or duty-cycle files (TOML)")
    compare = commands.add_parser(
        "compare",
        help="run cases side by side (one process per case) and write comparison.json, report.html and the figures",
    )
    compare.add_argument(
        "cases",
        nargs="+",
        metavar="CASE",
        help="two or more case files (TOML); the first one that runs is the reference",
    )
    compare.add_argument("--out", default="out/comparison", help="output folder (default: out/comparison)")
    compare.add_argument(
        "--duty-cycle",
        default=None,
        metavar="FILE",
        help="shift schedule (e.g. cases/duty_cycle.toml) applied to every gearshift case",
    )
    demo = commands.add_parser(
        "demo",
        help="compare the shipped 2->3 motion laws (cycloidal vs constant speed, then the others) and write the report",
    )
    demo.add_argument("--out", default="out/demo", help="output folder (default: out/demo)")
    demo.add_argument(
        "--duty-cycle",
        nargs="?",
        const="shipped",
        default=None,
        metavar="FILE",
        help="also accumulate the wear over a duty cycle (without FILE: the shipped "
        "cases/duty_cycle.toml; ten more runs per law)",
    )
    for command in (compare, demo):
        command.add_argument(
            "--integrator",
            choices=("exudyn", "radau"),
            default="exudyn",
            help="integrator of every run (default: exudyn)",
        )
        command.add_argument(
            "--jobs", type=_positive_int, default=None, help="worker processes, >= 1 (default: one per core)"
        )
        command.add_argument("--no-progress", action="store_true", help="no progress bar")
        command.add_argument(
            "--report-settings",
            default=None,
            metavar="FILE",
            help="a TOML file with a [report] table: the weights or targets of the recommendation "
            "(docs/comparison.md; default: the documented defaults)",
        )
        command.add_argument(
            "--no-figures",
            action="store_true",
            help="draw no figure: no PNG file, and report.html has its tables and verdicts "
            "but says that the figures were skipped (for batch runs)",
        )
    study = commands.add_parser(
        "study",
        help="run a design study (sweep, sensitivity, Monte Carlo, optimisation) on Dask and write its report",
    )
    study.add_argument("study", help='study file (TOML, kind = "study")')
    study.add_argument("--out", default=None, help="study folder (default: out/studies/<study name>)")
    study.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="a Dask scheduler (tcp://host:8786) or its scheduler file (.json) to run on an existing cluster; "
        "'serial' runs in this process (default: a LocalCluster, one worker per core)",
    )
    study.add_argument(
        "--workers", type=_positive_int, default=None, help="LocalCluster workers, >= 1 (default: one per core)"
    )
    study.add_argument("--no-progress", action="store_true", help="no progress bar")
    study.add_argument("--no-figures", action="store_true", help="report.html without figures (for batch runs)")
    return parser


class _Version(argparse.Action):
    """``--version``: the package's and Exudyn's versions, read from the installed metadata (no Exudyn import)."""

    def __init__(self, option_strings, dest, help=None):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from importlib import metadata  # 40 ms: only for --version

        try:
            exudyn = metadata.version("exudyn")
        except metadata.PackageNotFoundError:
            exudyn = "not installed"
        print(f"exu-synchro {__version__} (Exudyn {exudyn}, Python {sys.version.split()[0]})")
        parser.exit()


def _positive_int(text: str) -> int:
    """argparse type: an integer >= 1 (argparse then exits with status 2 and the reason)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not a positive number of worker processes")
    return value


def _override(text: str) -> tuple[str, object]:
    """argparse type of ``--set``: ``KEY=VALUE`` -> ``(key, value)``, the value read as TOML, else a bare string."""
    key, equals, value = text.partition("=")
    key = key.strip()
    if not equals or not key or not value.strip():
        raise argparse.ArgumentTypeError(f"{text!r} is not KEY=VALUE (e.g. cam.speed_rpm=180)")
    try:
        parsed = tomllib.loads(f"value = {value}")
    except tomllib.TOMLDecodeError:
        parsed = {"value": value.strip()} if value.strip().isidentifier() else None
    if parsed is None or set(parsed) != {"value"}:
        raise argparse.ArgumentTypeError(
            f"{text!r}: the value is not a TOML value (a number, true/false, an array, a quoted string or a word)"
        )
    return key, parsed["value"]


def _run(arguments) -> int:
    overrides = dict(arguments.overrides)
    case = load_case(arguments.case, overrides)
    not_a_run = {
        "duty_cycle": "a duty cycle is a shift schedule, not a case to run: "
        "use exu-synchro compare CASE ... --duty-cycle FILE",
        "study": "a study file runs many cases: use exu-synchro study FILE",
        "scenario_set": "a scenario set is the shift situations of a concept study, not a case to run",
        "concept_study": "a concept study runs a study per concept: use exu-synchro study FILE",
    }
    if case.kind in not_a_run:
        raise CaseError(arguments.case, [("kind", not_a_run[case.kind])])
    if case.kind == "gear_change":  # whole gear changes run stroke by stroke (exu_synchro.gear_change)
        from .gear_change.command import run_command

        return run_command(case, arguments)
    if arguments.animate and case.kind != "gearshift":
        raise CaseError(
            arguments.case, [("--animate", "the animation draws a cam-actuated gear shift (kind gearshift)")]
        )
    # a case name is a label, never a path: the default folder is made from it
    out = Path(arguments.out) if arguments.out else Path("out") / safe_folder_name(case.name)
    check_output_folder(out)
    from .report.figure_worker import FigureWorker

    # a forked process imports matplotlib while this one imports the engine and runs the case, then draws the
    # result while this one writes the CSV
    with contextlib.nullcontext() if arguments.no_figures else FigureWorker() as figure_worker:
        from .simulation import simulate  # the engine, once the input is known to be good
        from .solvers import SimulationError

        progress = _ProgressLine(case.name) if not arguments.no_progress and sys.stderr.isatty() else None
        try:
            result = simulate(case, arguments.integrator, progress=progress)
        except SimulationError as error:
            if error.result is not None:  # the rows up to the failure and a summary.json marked "failed"
                written = error.result.save(
                    out, figures=False, parquet=arguments.parquet, command=arguments.command_line
                )
                print("wrote the run up to the failure: " + ", ".join(map(str, written.values())), file=sys.stderr)
            raise
        finally:
            if progress is not None:
                progress.clear()
        files = result.save(
            out,
            figures=not arguments.no_figures,
            parquet=arguments.parquet,
            command=arguments.command_line,
            figure_worker=figure_worker,
        )
    if arguments.animate:
        from .report.animation import write_animation

        files["animation"] = write_animation(out)
    metrics = result.metrics
    print(f"{case.name} ({result.kind}, {result.integrator})")
    if overrides:
        print("with " + ", ".join(f"{key} = {value!r}" for key, value in overrides.items()))
    print(result.phase_table())
    if result.kind == "gearshift":
        print(
            f"dog-teeth strikes {len(metrics['impacts'])}, peak pin force {metrics['peak_pin_force']:.1f} N, "
            f"pin force at ring contact {metrics['pin_force_at_ring_contact']:.1f} N"
        )
    if metrics.get("cam_drive") == "motor":
        print(
            f"cam speed at ring contact {metrics['cam_speed_at_ring_contact'] * RPM_PER_RAD_S:.1f} rpm, lowest in "
            f"synchronization {metrics['cam_speed_min_in_synchronization'] * RPM_PER_RAD_S:.1f} rpm (drop "
            f"{metrics['cam_speed_drop_in_synchronization'] * RPM_PER_RAD_S:.1f} rpm), motor work "
            f"{metrics['motor_work']:.2f} J"
        )
    print(
        f"synchronization time {metrics['synchronization_time'] * 1e3:.2f} ms, "
        f"shift time {metrics['shift_time'] * 1e3:.2f} ms, peak shift force {metrics['peak_shift_force']:.1f} N, "
        f"friction work {metrics['friction_work']:.2f} J, energy balance error "
        f"{metrics['energy_balance_error']:.1e}, wall time {metrics['wall_time']:.2f} s"
    )
    print("wrote " + ", ".join(str(path) for path in files.values()))
    return EXIT_OK


class _ProgressLine:
    """``NAME: simulated 45.0 of at most 250 ms`` redrawn in place on stderr, and cleared at the end.

    Called by the integrator at most ten times a second
    (:mod:`exu_synchro.solvers.progress`); a run refined after an open energy
    balance starts again from 0.
    """

    def __init__(self, label: str):
        self.label = label
        self.shown = False

    def __call__(self, t: float, end_time: float) -> None:
        sys.stderr.write(f"\r{self.label}: simulated {t * 1e3:.1f} of at most {end_time * 1e3:.0f} ms{_CLEAR_TO_END}")
        sys.stderr.flush()
        self.shown = True

    def clear(self) -> None:
        if self.shown:
            sys.stderr.write("\r" + _CLEAR_TO_END)
            sys.stderr.flush()


#: the terminal control sequence that erases from the cursor to the end of the line
_CLEAR_TO_END = "\033[K"


def _validate(arguments) -> int:
    """Check every file as a run would (a study with its base case and factor keys); print every problem."""
    invalid = 0
    for path in arguments.files:
        try:
            case = load_case(path)
            if case.kind == "study":
                from .studies import load_study  # its base case and the keys it varies, checked as a run checks them

                load_study(path)
            elif case.kind == "concept_study":
                from .studies.concept_study import load_concept_study  # and the study of every concept

                load_concept_study(path)
        except CaseError as error:
            invalid += 1
            for line in str(error).splitlines():
                print(f"error: {line}", file=sys.stderr)
            continue
        print(f"{path}: valid ({case.kind} {case.name!r})")
    if invalid and len(arguments.files) > 1:
        print(f"error: {invalid} of {len(arguments.files)} files are not valid", file=sys.stderr)
    return EXIT_BAD_INPUT if invalid else EXIT_OK


def _compare(arguments) -> int:
    if len(arguments.cases) < 2:
        print("error: compare needs at least two case files", file=sys.stderr)
        return EXIT_BAD_INPUT
    return _comparison(arguments.cases, arguments, arguments.duty_cycle)


def _demo(arguments) -> int:
    from .comparison import DEFAULT_DUTY_CYCLE, demo_case_files

    cases = demo_case_files()
    missing = [path for path in cases if not path.is_file()]
    if missing:
        for path in missing:
            print(
                f"error: {path}: (file): shipped demo case not found (run from a clone of the repository)",
                file=sys.stderr,
            )
        return EXIT_BAD_INPUT
    duty_cycle = DEFAULT_DUTY_CYCLE if arguments.duty_cycle == "shipped" else arguments.duty_cycle
    return _comparison(cases, arguments, duty_cycle)


def _animate(arguments) -> int:
    from .report.animation import write_animation

    path = write_animation(arguments.run_dir, arguments.out, fps=arguments.fps, duration=arguments.duration)
    print(f"wrote {path}")
    return EXIT_OK


def _study(arguments) -> int:
    """Run a study; exit 0 when every run succeeded, 1 when some failed (their rows keep the reasons)."""
    from .studies import load_study  # validates the study file and its base case before anything runs

    if load_case(arguments.study).kind == "concept_study":
        return _concept_study(arguments)
    study = load_study(arguments.study)
    out = Path(arguments.out) if arguments.out else Path("out") / "studies" / safe_folder_name(study.name)
    check_output_folder(out)
    result = study.run(
        out, scheduler=arguments.scheduler, workers=arguments.workers, progress=not arguments.no_progress
    )
    report = result.save(figures=not arguments.no_figures)
    stats = result.stats
    print(
        f"{study.name}: {len(result.table)} design points, {stats.run} run ({stats.failed} failed), "
        f"{stats.reused} taken from {out / 'rows'}; {stats.wall_s:.1f} s on {stats.workers} worker(s)"
        + (f" after a {stats.startup_s:.1f} s start-up" if stats.startup_s else "")
    )
    for _, row in result.failed.head(5).iterrows():
        print(f"error: run {row['index']}: {row['error']}", file=sys.stderr)
    if not result.failed.empty:
        print(
            f"error: {len(result.failed)} of {len(result.table)} runs did not succeed "
            f"(every row, with its reason, is in {out / 'rows'})",
            file=sys.stderr,
        )
    print(f"wrote {out / 'rows'}, {out / 'analysis.json'}, {report}")
    return EXIT_OK if result.failed.empty else EXIT_FAILED


def _concept_study(arguments) -> int:
    """Run a concept study (each concept's study, then level 3); exit 0, or 1 when some runs failed."""
    from .studies.concept_study import load_concept_study

    study = load_concept_study(arguments.study)
    out = Path(arguments.out) if arguments.out else Path("out") / "studies" / safe_folder_name(study.name)
    check_output_folder(out)
    result = study.run(
        out, scheduler=arguments.scheduler, workers=arguments.workers, progress=not arguments.no_progress
    )
    report = result.save(figures=not arguments.no_figures)
    summary = result.summary()
    for concept, chosen in summary["chosen"].items():
        inputs = ", ".join(f"{key} = {value:.4g}" for key, value in chosen["inputs"].items())
        print(f"{concept}: optimum score {chosen['score']:.4g} at {inputs}")
    for name, verdict in summary["verdicts"].items():
        print(f"{name}: {verdict['winner']}")
    shares = ", ".join(f"{c} {share * 100:.0f} %" for c, share in summary["weight_sensitivity"]["shares"].items())
    print(f"winner: {summary['winner']} (wins under random measure weights: {shares})")
    failed = sum(found["failed"] for found in summary["failures"].values())
    if failed:
        print(f"error: {failed} design points failed in some scenario (see {report})", file=sys.stderr)
    print(f"wrote {out / 'concept_study.json'}, {report}")
    return EXIT_FAILED if failed else EXIT_OK


def _reproducing_command(arguments, cases, duty_cycle) -> str:
    """The command line that reproduces a comparison (recorded in the report); demo takes no case files."""
    listed = [] if arguments.command == "demo" else list(map(str, cases))
    return shlex.join(
        ["exu-synchro", arguments.command, *listed, "--out", str(arguments.out)]
        + (["--duty-cycle", str(duty_cycle)] if duty_cycle else [])
        + (["--report-settings", str(arguments.report_settings)] if arguments.report_settings else [])
        + (["--integrator", arguments.integrator] if arguments.integrator != "exudyn" else [])
    )


def _comparison(cases, arguments, duty_cycle) -> int:
    """Run a comparison and print its verdict table; the exit status is :attr:`Comparison.exit_status`."""
    command = _reproducing_command(arguments, cases, duty_cycle)
    settings = None
    if arguments.report_settings is not None:
        from .comparison import report_metric_keys
        from .report.settings import load_report_settings

        settings = load_report_settings(arguments.report_settings, report_metric_keys())
    check_output_folder(arguments.out)
    from .comparison import compare_cases  # the engine, once the output folder is known to be usable

    try:
        comparison = compare_cases(
            cases,
            out_dir=arguments.out,
            duty_cycle=duty_cycle,
            integrator=arguments.integrator,
            jobs=arguments.jobs,
            progress=not arguments.no_progress,
            figures=not arguments.no_figures,
            command=command,
            report_settings=settings,
        )
    except OSError as error:
        print(f"error: cannot write the comparison into {arguments.out}: {error}", file=sys.stderr)
        return EXIT_FAILED
    shifts = [shift for group in comparison.duty_runs.values() for shift in group]
    reused = [run for run in comparison.runs + shifts if run.reused]
    if reused:
        print(
            f"note: {len(reused)} run(s) finished earlier with the same case data, integrator and program were "
            f"reused from {Path(arguments.out) / 'cases'} (delete a case folder to simulate it again)",
            file=sys.stderr,
        )
    for run in comparison.bad_input + comparison.failed:
        for line in run.message.splitlines():
            print(f"error: {line}", file=sys.stderr)
    if comparison.good:
        print(verdict_table(comparison.data))
        print(
            "wrote "
            + ", ".join(str(comparison.files[key]) for key in ("comparison", "report") if key in comparison.files)
        )
    broken = len(comparison.bad_input) + len([run for run in comparison.runs if run.status == "failed"])
    if broken:
        print(
            f"error: {broken} of {len(comparison.runs)} case(s) did not run (listed above"
            f"{'; the others are compared' if comparison.good else ''})",
            file=sys.stderr,
        )
    return comparison.exit_status


def main(argv=None) -> int:
    """Entry point of the ``exu-synchro`` console script."""
    arguments = _parser().parse_args(argv)
    # the command exactly as typed, recorded in summary.json's provenance (docs/summary.md)
    arguments.command_line = shlex.join(["exu-synchro", *(sys.argv[1:] if argv is None else argv)])
    with warnings.catch_warnings(), _sigterm_raises():
        warnings.simplefilter("always")
        warnings.showwarning = _print_warning
        try:
            command = {
                "run": _run,
                "compare": _compare,
                "demo": _demo,
                "study": _study,
                "validate": _validate,
                "animate": _animate,
            }
            return command[arguments.command](arguments)
        except CaseError as error:
            for line in str(error).splitlines():
                print(f"error: {line}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except OutputError as error:
            default = "" if arguments.out else " (the default)"
            print(f"error: --out {error.path}{default}: {error.reason}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except _simulation_error() as error:
            print(f"error: {error}", file=sys.stderr)
            return EXIT_FAILED
        except OSError as error:
            print(f"error: cannot write the outputs: {error}", file=sys.stderr)
            return EXIT_FAILED
        except KeyboardInterrupt:
            print(f"error: interrupted (SIGINT){_resume_hint(arguments)}", file=sys.stderr)
            return EXIT_SIGINT
        except _Terminated:
            print(f"error: terminated (SIGTERM){_resume_hint(arguments)}", file=sys.stderr)
            return EXIT_SIGTERM
        except Exception as error:  # a bug: one line with where it happened, not a traceback
            from .comparison.runner import internal_error

            print(f"error: {internal_error(error)}", file=sys.stderr)
            return EXIT_FAILED


def _simulation_error():
    """The class of a failed simulation, or ``()`` (which catches nothing) while the solvers are not imported.

    A :class:`~exu_synchro.solvers.SimulationError` can only be raised once
    the solvers have been imported; looking the class up in ``sys.modules``
    keeps a run that stops at a bad input from importing them.
    """
    return getattr(sys.modules.get("exu_synchro.solvers"), "SimulationError", ())


def _resume_hint(arguments) -> str:
    if arguments.command in ("run", "validate", "animate"):
        return ""
    if arguments.command == "study":
        return "; every finished run is kept in the study folder's rows/: run the same command to resume"
    return f"; the finished cases are kept in {Path(arguments.out) / 'cases'}: run the same command to resume"


@contextlib.contextmanager
def _sigterm_raises():
    """SIGTERM raises :class:`_Terminated` while the command runs (from the main thread only)."""
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:  # not the main thread: leave the handler alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def _print_warning(message, category, filename, lineno, file=None, line=None):
    print(f"warning: {message}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
