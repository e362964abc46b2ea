"""Figures of a design study, one set per design method (matplotlib ``Figure`` objects on the Agg canvas).

No pyplot state is used: every figure is a ``matplotlib.figure.Figure`` with
its own Agg canvas, which the caller saves (``report.files.save_figure``) and
drops. Axis labels carry the unit of a factor from its key's suffix
(``cone.half_angle_deg`` -> deg) and the display unit of an output from the
verdict table of the comparisons (``synchronization_time`` in ms); an output
not in that table is drawn in its SI unit under its own name.

What each method draws:

``grid``
    one varied factor: the output against it, error bars of the standard error
    when the design points have replicates; two: a filled contour of each
    output over the two factors with the run points marked (seed 000's
    performance diagrams); more: small multiples, one contour per pair of
    varied factors with the other factors at their middle level. A factor with
    one value is not varied and not drawn. A grid whose runs say whether they
    engaged (the Harpoon-Shift) over the sleeve speed and one other factor
    adds the engagement map (:mod:`~exu_synchro.studies.engagement`).
``one_at_a_time``
    a tornado chart per output (bars from the nominal output to the output at
    the lowest and at the highest level, factors sorted by the swing) and the
    sweeps (output against each factor, the log-log slope in the legend).
``sobol``
    grouped bars of S1 and ST per factor with their 95 % confidence intervals.
``morris``
    mu* against sigma, one labelled point per factor, mu*'s confidence interval
    as a horizontal error bar.
``monte_carlo``, ``latin_hypercube``
    the histogram of each output and its scatter against each factor.
``optimisation``
    the Pareto front over the first two objectives: every evaluated run in
    grey, the runs that violate a constraint marked, the front highlighted and
    the chosen designs named (one objective: the objective of each run in the
    order the runs were proposed).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ..comparison.verdicts import VERDICT_METRICS
from ..report.harpoon_shift_figures import plot_minimum_speed
from ..report.run_figures import new_figure, plain_text
from ..units import split_suffix, unit_label

__all__ = ["StudyFigure", "study_figures", "factor_label", "output_label", "output_scale", "infeasible_mask"]

#: output -> (label, unit, scale from SI) of the outputs the verdict table knows
_KNOWN_OUTPUTS = {spec.key: (spec.label, spec.unit, spec.scale) for spec in VERDICT_METRICS}
#: most panels in one row of small multiples
_COLUMNS = 3


@dataclass(frozen=True)
class StudyFigure:
    """A drawn figure: key (file stem), title, caption and the matplotlib figure."""

    key: str
    title: str
    caption: str
    figure: object


def study_figure(width: float, height: float):
    """A ``width`` x ``height`` inch figure with a constrained layout (``report.run_figures.new_figure``)."""
    return new_figure(figsize=(width, height), layout="constrained")


def _panels(figure, count: int):
    """``count`` axes in rows of at most :data:`_COLUMNS`."""
    columns = min(count, _COLUMNS)
    rows = math.ceil(count / columns)
    return [figure.add_subplot(rows, columns, k + 1) for k in range(count)]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_") or "output"


def factor_label(factor) -> str:
    """``"cone.half_angle_deg"`` -> ``"cone.half_angle_deg [deg]"`` (the factor's label when it has one).

    The unit is written as read (``torque_springs.linear_rate_N_m`` -> ``[N/m]``).
    """
    unit = split_suffix(factor.key.rsplit(".", 1)[-1])[1]
    return plain_text(f"{factor.name} [{unit_label(unit)}]" if unit else factor.name)


def output_scale(output: str) -> float:
    """Factor from the stored SI value of ``output`` to its display unit."""
    return _KNOWN_OUTPUTS.get(output, (None, None, 1.0))[2]


def output_label(output: str) -> str:
    """``"synchronization_time"`` -> ``"synchronization time [ms]"``; other outputs by their name."""
    if output in _KNOWN_OUTPUTS:
        label, unit, _ = _KNOWN_OUTPUTS[output]
        return f"{label} [{unit}]"
    return plain_text(output)


def _values(column) -> np.ndarray:
    return np.asarray(column, dtype=float)


# -- grid -------------------------------------------------------------------------------------------


def _grid_figures(spec, grid) -> list[StudyFigure]:
    points = grid["points"]
    levels = {f.key: sorted({p["factors"][f.key] for p in points}) for f in spec.factor}
    varied = [f for f in spec.factor if len(levels[f.key]) > 1]
    drawn = []
    for output in spec.outputs:
        scale = output_scale(output)
        if len(varied) == 1:
            figure = _grid_line(points, varied[0], output, scale)
            what = f"{output_label(output)} against {factor_label(varied[0])}"
            replicated = any(p["replicates"] > 1 for p in points)
            caption = (
                "Mean over the replicates; error bars: standard error of the mean; crosses: failed points."
                if replicated
                else "One run per point; crosses: failed points."
            )
        elif varied:
            figure = _grid_contours(points, varied, levels, output, scale)
            what = f"{output_label(output)} over the factors"
            caption = "Filled contours of the mean output; dots: the design points; crosses: failed points."
            if len(varied) > 2:
                caption += " One panel per pair of factors, the other factors at their middle level."
        else:
            continue
        drawn.append(StudyFigure(f"grid_{_slug(output)}", plain_text(what), caption, figure))
    return drawn


def _grid_line(points, factor, output, scale):
    figure = study_figure(6.5, 4.2)
    axes = figure.add_subplot()
    good = [p for p in points if output in p]
    x = _values([p["factors"][factor.key] for p in good])
    mean = _values([p[output]["mean"] for p in good]) * scale
    error = _values([p[output]["standard_error"] for p in good]) * scale
    replicated = any(p["replicates"] > 1 for p in good)
    axes.errorbar(x, mean, yerr=error if replicated else None, marker="o", capsize=3)
    failed = [p["factors"][factor.key] for p in points if output not in p]
    # a failed point has no output: marked on the factor axis, at the bottom of the panel
    axes.plot(failed, np.full(len(failed), 0.03), "x", color="tab:red", transform=axes.get_xaxis_transform())
    axes.set_xlabel(factor_label(factor))
    axes.set_ylabel(output_label(output))
    axes.grid(alpha=0.3)
    return figure


def _grid_contours(points, varied, levels, output, scale):
    pairs = [(a, b) for i, a in enumerate(varied) for b in varied[i + 1 :]]
    columns = min(len(pairs), _COLUMNS)
    figure = study_figure(5.2 * columns + 0.8, 4.2 * math.ceil(len(pairs) / columns))
    middle = {f.key: levels[f.key][len(levels[f.key]) // 2] for f in varied}
    for axes, (first, second) in zip(_panels(figure, len(pairs)), pairs):
        others = [f.key for f in varied if f not in (first, second)]
        chosen = [p for p in points if all(p["factors"][key] == middle[key] for key in others)]
        x_levels, y_levels = levels[first.key], levels[second.key]
        surface = np.full((len(y_levels), len(x_levels)), np.nan)
        for point in chosen:
            if output in point:
                column = x_levels.index(point["factors"][first.key])
                surface[y_levels.index(point["factors"][second.key]), column] = point[output]["mean"] * scale
        if np.isfinite(surface).sum() >= 3:
            filled = axes.contourf(x_levels, y_levels, np.ma.masked_invalid(surface), levels=12, cmap="viridis")
            figure.colorbar(filled, ax=axes, label=output_label(output))
        ok = [p for p in chosen if output in p]
        axes.plot([p["factors"][first.key] for p in ok], [p["factors"][second.key] for p in ok], "k.", ms=4)
        failed = [p for p in chosen if output not in p]
        axes.plot([p["factors"][first.key] for p in failed], [p["factors"][second.key] for p in failed], "rx")
        axes.set_xlabel(factor_label(first))
        axes.set_ylabel(factor_label(second))
        if others:
            axes.set_title(", ".join(f"{key} = {middle[key]:.4g}" for key in others), fontsize=8)
    return figure


# -- one at a time ----------------------------------------------------------------------------------


def _one_at_a_time_figures(spec, sweeps) -> list[StudyFigure]:
    factors = {f.key: f for f in spec.factor}
    nominal_outputs = sweeps["nominal_outputs"]
    drawn = []
    for output in spec.outputs:
        scale = output_scale(output)
        swept = {key: entry["outputs"][output] for key, entry in sweeps["sweeps"].items() if output in entry["outputs"]}
        nominal = nominal_outputs.get(output)
        if nominal is None or not swept:
            continue
        drawn.append(
            StudyFigure(
                f"tornado_{_slug(output)}",
                plain_text(f"Tornado chart of {output_label(output)}"),
                "Bars from the output at the nominal point (vertical line) to the output at each factor's lowest "
                "(upper bar) and highest level (lower bar), the other factors at their nominal values; factors "
                "sorted by the swing, the largest at the top.",
                _tornado(swept, factors, nominal * scale, output, scale),
            )
        )
        drawn.append(
            StudyFigure(
                f"sweeps_{_slug(output)}",
                plain_text(f"Sweeps of {output_label(output)}"),
                "The output against each factor, the others at their nominal values; the legend gives the "
                "log-log slope d ln y / d ln x fitted over the sweep (n/a where a value changes sign).",
                _sweeps(swept, factors, sweeps["sweeps"], output, scale),
            )
        )
    return drawn


def _swing(entry) -> float:
    if entry["at_low"] is None or entry["at_high"] is None:
        return 0.0
    return abs(entry["at_high"] - entry["at_low"])


def _tornado(swept, factors, nominal, output, scale):
    order = sorted(swept, key=lambda key: _swing(swept[key]))
    figure = study_figure(7.5, 1.2 + 0.45 * len(order))
    axes = figure.add_subplot()
    ends = (("at_low", "tab:blue", "lowest level", 0.18), ("at_high", "tab:orange", "highest level", -0.18))
    for row, key in enumerate(order):
        entry = swept[key]
        for end, colour, name, offset in ends:  # side by side: both ends may lie on the same side of the nominal
            if entry[end] is not None:
                axes.barh(
                    row + offset, entry[end] * scale - nominal, left=nominal, color=colour, height=0.36, label=name
                )
    axes.axvline(nominal, color="k", lw=0.8)
    axes.set_yticks(range(len(order)), [factor_label(factors[key]) for key in order], fontsize=8)
    axes.set_xlabel(output_label(output))
    handles, labels = axes.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    axes.legend(unique.values(), unique.keys(), fontsize=8)
    axes.grid(alpha=0.3, axis="x")
    return figure


def _sweeps(swept, factors, sweeps, output, scale):
    figure = study_figure(4.2 * min(len(swept), _COLUMNS) + 0.5, 3.4 * math.ceil(len(swept) / _COLUMNS))
    for axes, (key, entry) in zip(_panels(figure, len(swept)), swept.items()):
        y = np.array([np.nan if v is None else v * scale for v in entry["outputs"]])
        slope = entry["log_log_slope"]
        axes.plot(entry["values"], y, "o-", label=f"log-log slope {'n/a' if slope is None else f'{slope:.3g}'}")
        axes.axvline(sweeps[key]["nominal"], color="0.5", ls=":", lw=0.8)
        axes.set_xlabel(factor_label(factors[key]))
        axes.set_ylabel(output_label(output))
        axes.legend(fontsize=8)
        axes.grid(alpha=0.3)
    return figure


# -- sensitivity indices ----------------------------------------------------------------------------


def _sobol_figures(spec, sobol) -> list[StudyFigure]:
    labels = [factor_label(f) for f in spec.factor]
    drawn = []
    for output, indices in sobol["indices"].items():
        figure = study_figure(1.5 + 1.0 * len(labels), 4.0)
        axes = figure.add_subplot()
        x = np.arange(len(labels))
        for offset, name, colour in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
            axes.bar(
                x + offset,
                indices[name],
                width=0.4,
                yerr=indices[f"{name}_conf"],
                capsize=3,
                color=colour,
                label="first order S1" if name == "S1" else "total ST",
            )
        axes.set_xticks(x, labels, rotation=20 if len(labels) > 3 else 0, ha="right" if len(labels) > 3 else "center")
        axes.set_ylabel(f"Sobol index of {output_label(output)}")
        axes.axhline(0.0, color="k", lw=0.6)
        axes.legend(fontsize=8)
        axes.grid(alpha=0.3, axis="y")
        drawn.append(
            StudyFigure(
                f"sobol_{_slug(output)}",
                plain_text(f"Sobol indices of {output_label(output)}"),
                "First-order (S1: the share of the variance a factor explains alone) and total indices (ST: "
                "alone and with every interaction); error bars: 95 % confidence intervals (bootstrap).",
                figure,
            )
        )
    return drawn


def _morris_figures(spec, morris) -> list[StudyFigure]:
    labels = [factor_label(f) for f in spec.factor]
    drawn = []
    for output, measures in morris["measures"].items():
        figure = study_figure(6.5, 4.5)
        axes = figure.add_subplot()
        mu_star, sigma = measures["mu_star"], measures["sigma"]
        axes.errorbar(mu_star, sigma, xerr=measures["mu_star_conf"], fmt="o", capsize=3)
        for label, x, y in zip(labels, mu_star, sigma):
            axes.annotate(label, (x, y), textcoords="offset points", xytext=(5, 5), fontsize=8)
        axes.set_xlabel(f"mu* (mean absolute elementary effect) of {output_label(output)}")
        axes.set_ylabel("sigma (spread of the elementary effects)")
        axes.grid(alpha=0.3)
        drawn.append(
            StudyFigure(
                f"morris_{_slug(output)}",
                plain_text(f"Morris screening of {output_label(output)}"),
                "Each factor's mean absolute elementary effect mu* (its influence) against their standard "
                "deviation sigma (non-linearity or interactions); error bars: 95 % confidence interval of mu*.",
                figure,
            )
        )
    return drawn


# -- sampling ---------------------------------------------------------------------------------------


def _sample_figures(spec, table) -> list[StudyFigure]:
    ok = table[table["status"] == "ok"]
    drawn = []
    for output in spec.outputs:
        if output not in ok or ok.empty:
            continue
        scale = output_scale(output)
        y = _values(ok[output]) * scale
        figure = study_figure(
            4.2 * min(len(spec.factor) + 1, _COLUMNS) + 0.5, 3.4 * math.ceil((len(spec.factor) + 1) / 3)
        )
        histogram, *scatters = _panels(figure, len(spec.factor) + 1)
        histogram.hist(y, bins=max(5, min(50, int(math.sqrt(len(y))))), color="tab:blue", alpha=0.8)
        histogram.set_xlabel(output_label(output))
        histogram.set_ylabel("runs")
        for axes, factor in zip(scatters, spec.factor):
            axes.plot(_values(ok[factor.key]), y, ".", ms=3, alpha=0.6)
            axes.set_xlabel(factor_label(factor))
            axes.set_ylabel(output_label(output))
        for axes in (histogram, *scatters):
            axes.grid(alpha=0.3)
        drawn.append(
            StudyFigure(
                f"samples_{_slug(output)}",
                plain_text(f"Distribution of {output_label(output)}"),
                f"Histogram of the output over the {len(y)} successful runs, and the output against each factor.",
                figure,
            )
        )
    return drawn


# -- optimisation -----------------------------------------------------------------------------------


def infeasible_mask(result) -> np.ndarray:
    """Per row of the table: the run succeeded but violates a constraint."""
    return result.table["index"].isin(result.analysis["pareto"].get("infeasible", [])).to_numpy()


def _pareto_figures(result, pareto) -> list[StudyFigure]:
    spec, table = result.study.spec, result.table
    objectives = [item.output for item in spec.optimisation.objectives]
    if not pareto["front"]:
        return []
    ok = (table["status"] == "ok").to_numpy()
    infeasible = infeasible_mask(result)
    position = {int(index): k for k, index in enumerate(table["index"])}
    front = [position[index] for index in pareto["front"]]
    scales = [output_scale(output) for output in objectives]
    figure = study_figure(7.5, 5.0)
    axes = figure.add_subplot()
    if len(objectives) >= 2:
        x = _values(table[objectives[0]]) * scales[0]
        y = _values(table[objectives[1]]) * scales[1]
        axes.set_xlabel(output_label(objectives[0]))
        axes.set_ylabel(output_label(objectives[1]))
        what = f"{output_label(objectives[0])} against {output_label(objectives[1])}"
    else:
        x = np.arange(len(table), dtype=float)
        y = _values(table[objectives[0]]) * scales[0]
        axes.set_xlabel("run, in the order proposed")
        axes.set_ylabel(output_label(objectives[0]))
        what = output_label(objectives[0])
    axes.plot(x[ok], y[ok], "o", color="0.7", ms=5, label="evaluated runs")
    if infeasible.any():
        axes.plot(x[infeasible], y[infeasible], "x", color="tab:red", label="violates a constraint")
    # with more than two objectives the front is a surface: its projection is points, not a line
    style = "o-" if len(objectives) == 2 else "o"
    axes.plot(x[front], y[front], style, color="tab:blue", ms=6, label="Pareto front")
    for name, index in pareto["chosen"].items():
        k = position[index]
        axes.annotate(
            plain_text(name),
            (x[k], y[k]),
            textcoords="offset points",
            xytext=(8, 8),
            fontsize=8,
            arrowprops={"arrowstyle": "-", "color": "0.3"},
        )
        axes.plot(x[k], y[k], "*", color="tab:orange", ms=12)
    if len(objectives) >= 2:
        for marker, (label, row) in zip("sDP^v<>", result.references.items()):
            if row.get("status") == "ok":
                axes.plot(
                    row[objectives[0]] * scales[0],
                    row[objectives[1]] * scales[1],
                    marker,
                    ms=8,
                    mfc="none",
                    mew=1.5,
                    label=plain_text(label),
                )
    axes.legend(fontsize=8)
    axes.grid(alpha=0.3)
    failed = int((~ok).sum())
    caption = (
        "Every evaluated run in grey; the non-dominated feasible runs (the Pareto front, both objectives "
        "minimized or maximized as the study asks) in blue; stars: the chosen designs; open markers: the "
        "study's reference cases."
    )
    if failed:
        caption += f" {failed} failed run(s) have no outputs and are not drawn."
    return [StudyFigure("pareto_front", plain_text(f"Pareto front: {what}"), caption, figure)]


def _engagement_figures(spec, engagement) -> list[StudyFigure]:
    """The engagement map with the energy criterion (seed 002 Fig. 25) when the study has one (studies.engagement)."""
    if engagement is None:
        return []
    factor = next(f for f in spec.factor if f.key == engagement["factor"])
    levels = engagement["levels"]
    criteria = {
        label: [(level["value"], level[name]) for level in levels if name in level]
        for label, name in (
            ("energy criterion, eqs. 1-3", "energy_criterion_rpm"),
            ("eqs. 1-3 with the face friction", "energy_criterion_with_friction_rpm"),
        )
    }
    brackets = [
        (level["value"], level["highest_not_engaged"], level["lowest_engaged"])
        for level in levels
        if level.get("estimate_rpm") is not None
    ]
    figure = plot_minimum_speed(
        engagement["points"], {k: v for k, v in criteria.items() if v}, None, brackets, factor_label(factor)
    )
    caption = (
        "Circles: runs that locked up; crosses: runs the torque springs held. Bars: the bracket of the minimum "
        "engagement speed difference per level (from the highest speed that did not engage to the lowest from "
        "which every faster run engaged); lines: the energy criterion of seed 002 eqs. 1-3, ideal and with the "
        "prong's face friction over the opening angle booked as a loss."
    )
    return [StudyFigure("engagement_map", plain_text("Minimum engagement speed"), caption, figure)]


def study_figures(result) -> list[StudyFigure]:
    """Every figure of a finished study, in the order the report shows them (see the module docstring)."""
    spec, found = result.study.spec, result.analysis
    method = spec.design.method
    if method == "grid":
        return _grid_figures(spec, found["grid"]) + _engagement_figures(spec, found.get("engagement"))
    if method == "one_at_a_time":
        return _one_at_a_time_figures(spec, found["one_at_a_time"])
    if method == "sobol" and "indices" in found["sobol"]:
        return _sobol_figures(spec, found["sobol"])
    if method == "morris" and "measures" in found["morris"]:
        return _morris_figures(spec, found["morris"])
    if method in ("monte_carlo", "latin_hypercube"):
        return _sample_figures(spec, result.table)
    if method == "optimisation":
        return _pareto_figures(result, found["pareto"])
    return []
