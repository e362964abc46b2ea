"""Figures of docs/barrel_cam.md: the unrolled drum of the run 1->6 and the timeline of the 2->3 upshift.

    python docs/make_barrel_cam_figures.py

Runs cases/drum_six_speed_cycloidal.toml and cases/drum_2to3_cycloidal.toml on the fast path and
writes docs/figures/barrel_cam_drum.png and docs/figures/barrel_cam_timeline.png (the run's own
``drum.png`` and ``timeline.png``). Prints the per-change table of each run.
"""

from pathlib import Path

from exu_synchro import load_case
from exu_synchro.gear_change import run_gear_change
from exu_synchro.gear_change.figures import drum_figure, timeline_figure
from exu_synchro.report.files import save_figure
from exu_synchro.report.run_figures import DPI

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"

for case_name, make, figure_name in (
    ("drum_six_speed_cycloidal", drum_figure, "barrel_cam_drum.png"),
    ("drum_2to3_cycloidal", timeline_figure, "barrel_cam_timeline.png"),
):
    result = run_gear_change(load_case(ROOT / "cases" / f"{case_name}.toml"))
    save_figure(make(result), FIGURES / figure_name, DPI)
    for row in result.table():
        print(case_name, {key: round(value, 4) if isinstance(value, float) else value for key, value in row.items()})
