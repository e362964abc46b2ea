"""Side-by-side comparison of cases: parallel runs, metrics, differences, verdicts, duty cycles.

``exu-synchro compare CASE1 CASE2 [...] --out DIR`` and ``exu-synchro demo`` call
:func:`compare_cases`; it runs every case in its own worker process (a pool of
one process per core, a progress bar on stderr), extracts the comparison
metrics of every case, the differences to the first case (the reference), a
verdict per metric, optionally the wear accumulated over a duty cycle, and
writes ``comparison.json``, ``report.html`` and the PNG figures.

The definitions of the wear measures are in :mod:`exu_synchro.results.wear`,
those of the differences and verdicts in :mod:`exu_synchro.comparison.verdicts`
(both also written into ``comparison.json`` under ``definitions``). The pin
force during the free push (phase I) is no metric: halving the step changed it
by up to a factor of 6 (the unresolved pin modes' answer to the velocity kinks
of the groove); the exact kinematics of the groove law (continuity, velocity
step, peak acceleration) stand for "smoothness".

Failures
    A case that is bad input (unreadable, invalid) is reported and never
    simulated; a case whose simulation fails is reported with the phase, time
    and cause. The others are still run, compared and reported. Exit status of
    the command line: 0 when every case ran, 2 when any case was bad input, else
    1 when any simulation (a case or a duty-cycle shift) failed.
"""

from __future__ import annotations

import contextlib
import time
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path

from ..cases import (
    CaseError,
    DutyCycle,
    case_source,
    load_case,
    load_duty_cycle,
    parse_case,
    read_case_data,
    shift_case_data,
)
from ..report.files import distinct_folder_names, safe_folder_name
from ..report.outputs import comparison_folder, write_outputs
from ..results import plain
from ..results.wear import GROOVE_BIN_DEG, TrackWear, accumulate_duty_cycle
from ..simulation import simulate
from .metrics import GEAR_CHANGE_DEFINITIONS, case_metrics, seed_003_check
from .runner import RunOutcome, RunTask, run_with_followers
from .store import RunStore, fingerprint
from .verdicts import (
    DUTY_CYCLE_METRICS,
    GEAR_CHANGE_METRICS,
    MEASURED_INTEGRATOR_SPREAD,
    TIE_TOLERANCE,
    TORQUE_GAP_TOTAL,
    VERDICT_METRICS,
    integrator_spread,
    metric_differences,
    verdict_metrics,
    verdicts,
)

__all__ = [
    "Comparison",
    "compare_cases",
    "demo_case_files",
    "report_metric_keys",
    "measure_integrator_spread",
    "SHIPPED_CASES",
    "DEFAULT_DUTY_CYCLE",
]

#: where the shipped cases live (an editable install keeps them beside the package)
SHIPPED_CASES = Path(__file__).resolve().parents[2] / "cases"
DEFAULT_DUTY_CYCLE = SHIPPED_CASES / "duty_cycle.toml"
#: the run folders inside a comparison's output folder: cases/<case>/, cases/<case>/duty_cycle/<shift>/
CASES_FOLDER, DUTY_CYCLE_FOLDER = "cases", "duty_cycle"


@dataclass
class Comparison:
    """A finished comparison.

    Attributes
    ----------
    data : dict
        The ``comparison.json`` content.
    runs : list of RunOutcome
        One per given case file, in the given order.
    duty_runs : dict of case name -> list of RunOutcome
        The duty-cycle shifts of each case (schedule order); empty without a duty cycle.
    duty_tracks : dict of case name -> dict of gear -> TrackWear
    files : dict of name -> Path
        What was written.
    """

    data: dict
    runs: list[RunOutcome]
    duty_runs: dict[str, list[RunOutcome]]
    duty_tracks: dict[str, dict[int, TrackWear]]
    files: dict[str, Path] = field(default_factory=dict)

    @property
    def bad_input(self) -> list[RunOutcome]:
        return [run for run in self.runs if run.status == "bad input"]

    @property
    def failed(self) -> list[RunOutcome]:
        """Failed case simulations and failed duty-cycle shifts."""
        shifts = [run for runs in self.duty_runs.values() for run in runs if run.status == "failed"]
        return [run for run in self.runs if run.status == "failed"] + shifts

    @property
    def good(self) -> list[RunOutcome]:
        return [run for run in self.runs if run.ok]

    @property
    def exit_status(self) -> int:
        """Command-line status: 0 all ran, 2 any case was bad input, else 1 any simulation failed."""
        if self.bad_input:
            return 2
        return 1 if self.failed else 0


def _prepare(paths: Sequence, integrator: str) -> tuple[list[RunOutcome], list[RunTask]]:
    """Validate the case files here (bad input never reaches a worker); tasks for the good ones."""
    outcomes, tasks = [], []
    names: dict[str, str] = {}
    first = None  # the first valid case: whole gear changes are compared only with each other
    for path in paths:
        source = str(path)
        try:
            case_data = read_case_data(path)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the worker re-validates and reports the warnings
                case = parse_case(case_data, source)
            if case.kind == "duty_cycle":
                raise CaseError(source, [("kind", "a duty cycle is not a case to compare; pass it with --duty-cycle")])
            if case.name in names:
                raise CaseError(source, [("name", f"case name {case.name!r} is already used by {names[case.name]}")])
            first = first or (case.kind, source)
            if (case.kind == "gear_change") != (first[0] == "gear_change"):
                raise CaseError(source, [("kind", _mixed_kinds(case.kind, *first))])
        except CaseError as error:
            outcomes.append(RunOutcome(Path(path).stem, source, "bad input", str(error)))
            continue
        names[case.name] = source
        outcomes.append(RunOutcome(case.name, source, "pending"))
        tasks.append(RunTask(case.name, source, case_data, integrator))
    return outcomes, tasks


def _mixed_kinds(kind: str, first_kind: str, first_source: str) -> str:
    """Why a whole gear change and a case of another kind are not compared."""
    if kind == "gear_change":
        pair = f"this whole gear change (kind gear_change) is not compared with the {first_kind} case {first_source}"
    else:
        pair = f"this {kind} case is not compared with the whole gear change (kind gear_change) {first_source}"
    return (
        f"{pair}: a change has its own quantities (torque gap and its parts, pull-out force, both strokes); "
        "compare gear_change cases with each other"
    )


def _followers(tasks: Sequence[RunTask], schedule: DutyCycle | None) -> dict[int, list[RunTask]]:
    """The duty-cycle shifts of every gearshift task (task index -> its shifts in schedule order)."""
    if schedule is None:
        return {}
    return {
        index: [
            RunTask(
                f"{task.label} {entry.label}",
                f"{task.source} [duty cycle {entry.label} at {entry.vehicle_speed_kmh:g} km/h]",
                shift_case_data(task.data, entry),
                task.integrator,
            )
            for entry in schedule.shift
        ]
        for index, task in enumerate(tasks)
        if task.data.get("kind") == "gearshift"
    }


def _kept(task: RunTask, folder: Path) -> RunTask:
    return replace(task, store=RunStore(folder, fingerprint(task.data, task.integrator)))


def _with_stores(out: Path, tasks, followers, schedule):
    """The tasks with their run folders: ``cases/<case>/``, a duty-cycle shift ``cases/<case>/duty_cycle/<shift>/``."""
    folders = distinct_folder_names(task.label for task in tasks)
    shift_folders = (
        [safe_folder_name(f"{e.from_gear}to{e.to_gear}_{e.vehicle_speed_kmh:g}kmh") for e in schedule.shift]
        if schedule is not None
        else []
    )
    case_folders = [out / CASES_FOLDER / folders[task.label] for task in tasks]
    kept_followers = {
        index: [
            _kept(shift, case_folders[index] / DUTY_CYCLE_FOLDER / name) for shift, name in zip(group, shift_folders)
        ]
        for index, group in followers.items()
    }
    return [_kept(task, folder) for task, folder in zip(tasks, case_folders)], kept_followers


def measure_integrator_spread(paths) -> dict[str, float]:
    """The integrator spread of every verdict metric over some case files, run here with both integrators.

    :func:`~exu_synchro.comparison.verdicts.integrator_spread` of the Exudyn and the RADAU5 runs (in this
    process, one after the other: RADAU5 takes tens of seconds per gearshift). It is how
    :data:`~exu_synchro.comparison.verdicts.MEASURED_INTEGRATOR_SPREAD` was measured
    (``bench/integrator_spread.py``).
    """
    runs = {"exudyn": {}, "radau": {}}
    for path in paths:
        case = load_case(path)
        for integrator, metrics in runs.items():
            metrics[case.name] = case_metrics(simulate(case, integrator))
    return integrator_spread(runs["exudyn"], runs["radau"], VERDICT_METRICS)


def report_metric_keys() -> list[str]:
    """The keys the ``weights`` and ``targets`` of a ``[report]`` table may name (verdict metrics and
    engineering quantities)."""
    from ..report.engineering import QUANTITIES

    specs = dict.fromkeys(
        spec.key for spec in VERDICT_METRICS + DUTY_CYCLE_METRICS + GEAR_CHANGE_METRICS + (TORQUE_GAP_TOTAL,)
    )
    return list(specs) + list(QUANTITIES)


def compare_cases(
    paths: Sequence,
    out_dir=None,
    duty_cycle=None,
    integrator: str = "exudyn",
    jobs: int | None = None,
    progress: bool = True,
    report: bool = True,
    figures: bool = True,
    command: str = "",
    report_settings=None,
) -> Comparison:
    """Run cases side by side and write comparison.json, report.html and the figures.

    Parameters
    ----------
    paths : sequence of str or Path
        Case files; the first one that runs is the reference of the differences.
    out_dir : str or Path, optional
        Where to write (nothing when None or when no case is valid). The folder
        is locked for the time of the comparison; each run is written to
        ``cases/<folder>/`` as it finishes and a run found there finished with
        the same fingerprint is loaded, not simulated
        (:mod:`~exu_synchro.comparison.store`); comparison.json comes last.
    duty_cycle : str, Path or DutyCycle, optional
        A shift schedule applied to every compared gearshift case.
    integrator : {"exudyn", "radau"}
    jobs : int, optional
        Worker processes (default: one per core).
    progress : bool
        Progress bar on stderr.
    report : bool
        Write report.html and the PNG figures (comparison.json is always written).
    figures : bool
        Draw the figures; without them report.html has its tables and says
        that the figures were skipped.
    command : str
        The command line, recorded in the report.
    report_settings : ReportSettings, optional
        The user's recommendation rule and targets
        (:func:`~exu_synchro.report.settings.load_report_settings`; default: the documented defaults).

    Raises
    ------
    CaseError
        If the duty-cycle file is bad input, or none of the valid cases is a
        gearshift case (the schedule is one of engagement strokes); case files
        never raise: they are reported in the outcome.
    OutputError
        If ``out_dir`` cannot be used or another process holds its lock
        (raised before any run).

    Notes
    -----
    The workers are started by a forkserver (or ``spawn``; no fork of a
    process that may hold threads), so a script calling this with
    ``jobs != 1`` must guard its entry point with ``if __name__ ==
    "__main__":`` like any multiprocessing program; the command line does.
    """
    started = time.perf_counter()
    schedule = duty_cycle if isinstance(duty_cycle, DutyCycle) or duty_cycle is None else load_duty_cycle(duty_cycle)
    outcomes, tasks = _prepare(paths, integrator)
    if schedule is not None and tasks and not any(task.data.get("kind") == "gearshift" for task in tasks):
        # a schedule of single engagement strokes: whole gear changes and synchronizers have none to run
        kinds = sorted({task.data.get("kind") for task in tasks})
        source = duty_cycle if not isinstance(duty_cycle, DutyCycle) else f"duty cycle {schedule.name!r}"
        reason = f"applies to gearshift cases only; the cases to compare are of kind {', '.join(kinds)}"
        raise CaseError(str(source), [("--duty-cycle", reason)])
    followers = _followers(tasks, schedule)
    with contextlib.ExitStack() as held:
        out = None
        if out_dir is not None and tasks:  # nothing can run: nothing to write (the errors say why)
            out = held.enter_context(comparison_folder(out_dir))
            tasks, followers = _with_stores(out, tasks, followers, schedule)
        finished, shifts = run_with_followers(tasks, followers, jobs=jobs, progress=progress)
        for outcome in finished + [run for group in shifts.values() if group for run in group]:
            for message in outcome.warnings:
                warnings.warn(f"{outcome.source}: {message}", stacklevel=2)
        by_label = dict(zip((task.label for task in tasks), finished))
        runs = [
            by_label.get(outcome.label, outcome) if outcome.status == "pending" else outcome for outcome in outcomes
        ]
        # a case that failed itself is reported as such, not by its duty cycle (whose shifts never ran)
        duty_runs = {tasks[index].label: group for index, group in shifts.items() if group is not None}
        duty_tracks = {}
        for name, group in duty_runs.items():
            if all(run.ok for run in group):
                duty_tracks[name] = accumulate_duty_cycle(
                    [(entry.to_gear, entry.count, run.result.wear) for entry, run in zip(schedule.shift, group)]
                )
        comparison = Comparison({}, runs, duty_runs, duty_tracks)
        comparison.data = _comparison_data(comparison, schedule, integrator, command)
        comparison.data["wall_time"] = time.perf_counter() - started
        if out is not None and comparison.good:
            comparison.files = write_outputs(
                comparison, out, schedule, report=report, figures=figures, settings=report_settings
            )
    return comparison


def _spread_of(cases: dict) -> dict[str, float] | None:
    """The integrator spread that widens the tie tolerances: measured on gearshift cases, so only for them."""
    if cases and all(metrics.get("kind") == "gearshift" for metrics in cases.values()):
        return MEASURED_INTEGRATOR_SPREAD
    return None


def _comparison_data(comparison: Comparison, schedule: DutyCycle | None, integrator: str, command: str) -> dict:
    cases = {}
    for run in comparison.good:
        metrics = case_metrics(run.result)
        metrics["file"] = run.source
        cases[run.label] = metrics
    duty = _duty_cycle_data(comparison, schedule) if schedule is not None else None
    if duty is not None:
        for name, summary in duty["cases"].items():
            if summary["status"] == "ok":
                cases[name].update(
                    {
                        "duty_cycle_wear_total": summary["wear_total"],
                        "duty_cycle_pin_peak": summary["worst_pin_peak"]["value"],
                        "duty_cycle_groove_peak": summary["worst_groove_peak"]["value"],
                    }
                )
    reference = next(iter(cases), None)
    data = {
        "schema": "exu_synchro.comparison/1",
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "command": command,
        "integrator": integrator,
        "reference": reference,
        "cases": cases,
        "failed": [
            {"file": run.source, "name": run.label, "status": run.status, "message": run.message}
            for run in comparison.runs
            if not run.ok
        ],
        "differences": metric_differences(cases, reference) if reference else {},
        "verdict": verdicts(cases, verdict_metrics(cases), spread=_spread_of(cases)),
        "seed_003": seed_003_check(cases),
        "definitions": {
            "wear": "Reye wear c_w f integral(p v dt) with c_w = 1 (cam_fem.wear, seed 003 eqs. 31-33); "
            "only ratios between cases are physical",
            "wear_pin_peak, wear_pin_mean": "maximum / mean of the wear over the engaged pin nodes",
            "wear_groove_peak, wear_groove_mean": "maximum / mean of the groove wear per degree of groove angle "
            "over the bins swept during the shift",
            "pin_uniformity_index, groove_uniformity_index": "U = mean/max over all engaged nodes (all swept "
            "bins), zeros included; 1 = uniform, 1/n = one node",
            "differences": "value - reference and (value - reference)/|reference|; reference = first case",
            "verdict": "best value wins (lower is better except the uniformity indices); margin to the "
            "runner-up, in percent of the runner-up's value",
            "tie_tolerance": TIE_TOLERANCE,
            "tie_tolerance_per_metric": {
                spec.key: spec.tolerance
                for spec in VERDICT_METRICS + DUTY_CYCLE_METRICS
                if spec.tolerance != TIE_TOLERANCE
            },
            "tie_tolerance_basis": "halving the step of the five shipped 2->3 cases (2026-12-13) changed the pin "
            "force at ring contact by up to 3.0 %, the peak pin wear by 0.27 %, the pin "
            "uniformity by 0.22 %, every other verdict metric by less than 0.06 %",
            "law_continuity, groove_velocity_step, peak_groove_acceleration": (
                "exact kinematics of the groove law at the cam speed (cam_fem.motion_laws): highest continuous "
                "derivative of the lift, velocity step at the rise ends, peak regular acceleration"
            ),
            "units": "SI (times in s, forces in N, speeds in m/s, work in J) except phase_durations_ms",
        },
    }
    if any(metrics["kind"] == "gear_change" for metrics in cases.values()):
        data["definitions"].update(GEAR_CHANGE_DEFINITIONS)
    if duty is not None:
        data["duty_cycle"] = duty
    return plain(data)


def _duty_cycle_data(comparison: Comparison, schedule: DutyCycle) -> dict:
    cases = {}
    for name, shifts in comparison.duty_runs.items():
        failed = [run for run in shifts if not run.ok]
        if failed:
            cases[name] = {
                "status": "failed",
                "failed_shifts": [{"shift": run.label, "message": run.message} for run in failed],
            }
            continue
        tracks = comparison.duty_tracks[name]
        per_shift = []
        total = sum(float(track.pin.sum()) for track in tracks.values())
        for entry, run in zip(schedule.shift, shifts):
            one = float(run.result.wear.pin.sum())
            per_shift.append(
                {
                    "shift": entry.label,
                    "vehicle_speed_kmh": entry.vehicle_speed_kmh,
                    "count": entry.count,
                    "wear_per_shift": one,
                    "contribution": entry.count * one,
                    "share": entry.count * one / total if total > 0 else 0.0,
                    "shift_time": run.result.metrics["shift_time"],
                    "synchronization_time": run.result.metrics["synchronization_time"],
                    "peak_pin_force": run.result.metrics["peak_pin_force"],
                }
            )
        by_gear = {
            str(gear): {
                **track.measures(),
                "node_positions_mm": track.node_positions * 1e3,
                "pin": track.pin,
                "groove_edges_deg": track.groove_edges_deg,
                "groove_per_deg": track.groove_density,
            }
            for gear, track in tracks.items()
        }
        pin_gear = max(tracks, key=lambda g: tracks[g].pin.max())
        groove_gear = max(tracks, key=lambda g: tracks[g].measures()["wear_groove_peak"])
        cases[name] = {
            "status": "ok",
            "wear_total": total,
            "per_shift": per_shift,
            "by_engaged_gear": by_gear,
            "worst_pin_peak": {"gear": pin_gear, "value": float(tracks[pin_gear].pin.max())},
            "worst_groove_peak": {"gear": groove_gear, "value": tracks[groove_gear].measures()["wear_groove_peak"]},
        }
    return {
        "name": schedule.name,
        "file": case_source(schedule),
        "description": schedule.description,
        "counts_basis": schedule.counts_basis,
        "schedule": [
            {
                "shift": e.label,
                "from_gear": e.from_gear,
                "to_gear": e.to_gear,
                "vehicle_speed_kmh": e.vehicle_speed_kmh,
                "count": e.count,
            }
            for e in schedule.shift
        ],
        "accumulated_per": "engaged gear (its pin face and groove rise)",
        "groove_bin_deg": GROOVE_BIN_DEG,
        "cases": cases,
    }


def demo_case_files(cases_dir=None) -> list[Path]:
    """The demo's cases: the 2->3 cycloidal and constant-speed pair, then every other ``robotized_2to3_*``.

    The demo compares motion laws at one constant cam speed with the seed-003 lock-up synchronizer
    (as seed 003 does), so cases whose cam is driven by a motor or whose synchronizer is the
    detailed one are left out (compare them with ``exu-synchro compare``).
    """
    folder = Path(cases_dir) if cases_dir is not None else SHIPPED_CASES
    pair = [folder / "robotized_2to3_cycloidal.toml", folder / "robotized_2to3_constant_speed.toml"]
    others = sorted(
        path for path in folder.glob("robotized_2to3_*.toml") if path not in pair and _differs_only_by_the_law(path)
    )
    return pair + others


def _differs_only_by_the_law(path: Path) -> bool:
    """Whether a case turns its cam at constant speed into the simple synchronizer.

    An unreadable file is kept: the comparison reports it.
    """
    try:
        data = read_case_data(path)
    except CaseError:
        return True
    cam, synchronizer = data.get("cam"), data.get("synchronizer")
    motor = isinstance(cam, dict) and cam.get("drive") == "motor"
    detailed = isinstance(synchronizer, dict) and synchronizer.get("fidelity") == "detailed"
    return not (motor or detailed)
