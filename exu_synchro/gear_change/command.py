"""``exu-synchro run`` for a gear-change case: run every change, write the files, print the per-change table."""

from __future__ import annotations

from pathlib import Path

from ..report.files import check_output_folder, safe_folder_name
from .runner import run_gear_change

__all__ = ["run_command"]


def run_command(case, arguments) -> int:
    """Run ``case`` with ``arguments.integrator``, save into ``arguments.out`` (or out/<name>); exit code 0.

    A failing stroke raises :class:`~exu_synchro.solvers.SimulationError` (the
    command line's exit code 1).
    """
    out = Path(arguments.out) if arguments.out else Path("out") / safe_folder_name(case.name)
    check_output_folder(out)
    result = run_gear_change(case, arguments.integrator)
    files = result.save(out, figures=not arguments.no_figures)
    print(f"{case.name} (gear_change, {result.integrator}): {len(result.changes)} change(s)")
    for row in result.table():
        print(
            f"{row['change']}: torque gap {row['torque_gap_ms']:.1f} ms (disengagement {row['disengagement_ms']:.1f}, "
            f"neutral {row['neutral_ms']:.1f}, free push {row['free_push_ms']:.1f}, synchronization "
            f"{row['synchronization_ms']:.1f}, meshing {row['meshing_ms']:.1f}, clutch closing "
            f"{row['clutch_closing_ms']:.1f}), pull-out force {row['pull_out_force_N']:.1f} N, peak pin force "
            f"{max(row['peak_pin_force_out_N'], row['peak_pin_force_in_N']):.1f} N, energy balance error "
            f"{row['energy_balance_error']:.1e}"
        )
    print(f"wall time {result.wall_time:.2f} s")
    print("wrote " + ", ".join(str(path) for path in files.values()))
    return 0
