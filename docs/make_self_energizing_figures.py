"""Figures and table of docs/self_energizing.md: the shipped pair with and without self-energizing.

    python docs/make_self_energizing_figures.py

Writes docs/figures/self_energizing_run.png (seed 001 Figs. 11-17 of the run
with boost), docs/figures/self_energizing_pair.png (Figs. 18-19, the pair) and
prints the table of the objective measures beside the seed's.
"""

from pathlib import Path

from exu_synchro import load_case, simulate
from exu_synchro.report.self_energizing_figures import plot_boost_comparison, plot_self_energizing

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"
#: seed 001, "Analysis of synchronizer without self-energizing mechanism": shift times about 0.6 s and 0.8 s
SEED_SHIFT_TIME_S = {"with": 0.6, "without": 0.8}


def main():
    runs = {
        label: simulate(load_case(ROOT / "cases" / f"self_energizing_11to9{suffix}.toml"))
        for label, suffix in (("with", ""), ("without", "_without_boost"))
    }
    plot_self_energizing(runs["with"], FIGURES / "self_energizing_run.png")
    plot_boost_comparison(runs["with"], runs["without"], FIGURES / "self_energizing_pair.png")
    print("| measure | with boost | without | seed with | seed without |")
    print("|---|---|---|---|---|")
    rows = (
        ("shift time [s]", "shift_time", 1.0),
        ("synchronization stage [s]", "synchronization_duration", 1.0),
        ("time synchronization integral [N s]", "time_synchronization_integral", 1.0),
        ("peak shift force [N]", "peak_shift_force", 1.0),
        ("peak boost force [N]", "peak_boost_force", 1.0),
        ("cone friction work [J]", "friction_work", 1.0),
    )
    for label, key, scale in rows:
        seed = SEED_SHIFT_TIME_S if key == "shift_time" else {"with": "-", "without": "-"}
        print(
            f"| {label} | {runs['with'].metrics[key] * scale:.4g} | {runs['without'].metrics[key] * scale:.4g} "
            f"| {seed['with']} | {seed['without']} |"
        )
    for label, run in runs.items():
        print(label, {name: round(value, 3) for name, value in run.metrics["phase_durations_ms"].items()})
        print(label, "energy balance", run.metrics["energy_balance_error"], "wall", run.metrics["wall_time"])


if __name__ == "__main__":
    main()
