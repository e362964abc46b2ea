"""What a study's rows say: Sobol and Morris indices, one-at-a-time sensitivities, grid means, Monte Carlo statistics.

Every function takes the study table (one row per design point, the factors'
values and the outputs; failed runs have no output) and returns plain data
(dictionaries of floats and lists) that the report draws and ``study.json``
keeps.

One-at-a-time sensitivity: besides the output at each level, the log-log
slope ``d ln y / d ln x`` fitted over the sweep (the elasticity; exactly -1
where ``y`` is proportional to ``1/x``), when the factor and the output keep
one sign over the sweep.

Replicates (noise factors): per design point the mean of the output, its
standard deviation and the standard error of the mean ``s / sqrt(n)``.
"""

from __future__ import annotations

import numpy as np

from .designs import salib_problem

__all__ = ["sobol_indices", "morris_indices", "one_at_a_time", "replicate_means", "statistics"]


def _complete(table, outputs) -> tuple[bool, str]:
    failed = int((table["status"] != "ok").sum())
    missing = [output for output in outputs if output not in table]
    if missing:
        return False, f"no run gave {', '.join(missing)}"
    if failed:
        return False, f"{failed} of {len(table)} runs failed: the estimators need every run"
    return True, ""


def sobol_indices(study, table) -> dict:
    """First-order and total Sobol indices with their 95 % confidence intervals (SALib, Saltelli's design)."""
    from SALib.analyze import sobol

    complete, note = _complete(table, study.outputs)
    if not complete:
        return {"note": note}
    problem = salib_problem(study.factor)
    indices = {}
    for output in study.outputs:
        result = sobol.analyze(problem, table[output].to_numpy(float), calc_second_order=False, seed=study.design.seed)
        indices[output] = {key: [float(v) for v in result[key]] for key in ("S1", "S1_conf", "ST", "ST_conf")}
    return {"factors": problem["names"], "indices": indices}


def morris_indices(study, table) -> dict:
    """Morris' elementary-effect measures mu*, its confidence interval and sigma (SALib)."""
    from SALib.analyze import morris

    complete, note = _complete(table, study.outputs)
    if not complete:
        return {"note": note}
    problem = salib_problem(study.factor)
    inputs = table[problem["names"]].to_numpy(float)
    measures = {}
    for output in study.outputs:
        result = morris.analyze(
            problem, inputs, table[output].to_numpy(float), num_levels=study.design.levels or 4, seed=study.design.seed
        )
        measures[output] = {key: [float(v) for v in result[key]] for key in ("mu_star", "mu_star_conf", "sigma")}
    return {"factors": problem["names"], "measures": measures}


def _slope(x: np.ndarray, y: np.ndarray) -> float | None:
    if len(x) < 2 or not (np.all(x > 0) or np.all(x < 0)) or not (np.all(y > 0) or np.all(y < 0)):
        return None
    return float(np.polyfit(np.log(np.abs(x)), np.log(np.abs(y)), 1)[0])


def one_at_a_time(study, table) -> dict:
    """Per factor and output: the sweep, the output at the lowest and highest level, the log-log slope."""
    keys = [factor.key for factor in study.factor]
    nominal_row = table.iloc[0]
    sweeps = {}
    for factor in study.factor:
        others = [key for key in keys if key != factor.key]
        mask = np.ones(len(table), dtype=bool)
        for key in others:
            mask &= table[key].to_numpy() == nominal_row[key]
        sweep = table[mask].sort_values(factor.key).drop_duplicates(factor.key)
        x = sweep[factor.key].to_numpy(float)
        per_output = {}
        for output in study.outputs:
            if output not in sweep:
                continue
            ok = (sweep["status"] == "ok").to_numpy()
            y = sweep[output].to_numpy(float)
            per_output[output] = {
                "values": [float(v) for v in x],
                "outputs": [float(v) if good else None for v, good in zip(y, ok)],
                "at_low": float(y[0]) if ok[0] else None,
                "at_high": float(y[-1]) if ok[-1] else None,
                "log_log_slope": _slope(x[ok], y[ok]),
            }
        sweeps[factor.key] = {"nominal": float(nominal_row[factor.key]), "outputs": per_output}
    nominal = {output: _value(nominal_row, output) for output in study.outputs}
    return {"nominal_outputs": nominal, "sweeps": sweeps}


def _value(row, output):
    if output not in row or row["status"] != "ok":
        return None
    return float(row[output])


def _moments(y: np.ndarray) -> dict:
    """Mean, sample standard deviation ``s`` and standard error of the mean ``s / sqrt(n)``."""
    spread = float(np.std(y, ddof=1)) if len(y) > 1 else 0.0
    return {"mean": float(np.mean(y)), "std": spread, "standard_error": spread / np.sqrt(len(y))}


def replicate_means(study, table) -> dict:
    """Per design point (the factors' values): mean, standard deviation and standard error over the replicates."""
    keys = [factor.key for factor in study.factor]
    points = []
    for values, group in table.groupby(keys, sort=True):
        values = values if isinstance(values, tuple) else (values,)
        entry = {"factors": dict(zip(keys, map(float, values))), "replicates": int(len(group))}
        ok = group[group["status"] == "ok"]
        entry["failed"] = int(len(group) - len(ok))
        for output in study.outputs:
            if output not in ok or ok.empty:
                continue
            entry[output] = _moments(ok[output].to_numpy(float))
        points.append(entry)
    return {"points": points}


def statistics(study, table) -> dict:
    """Per output over the ok runs: mean, standard deviation, standard error, 5/50/95 % quantiles, failures."""
    ok = table[table["status"] == "ok"]
    stats = {"runs": int(len(table)), "failed": int(len(table) - len(ok))}
    for output in study.outputs:
        if output not in ok or ok.empty:
            continue
        y = ok[output].to_numpy(float)
        q05, q50, q95 = (float(v) for v in np.quantile(y, [0.05, 0.5, 0.95]))
        stats[output] = {
            **_moments(y),
            "q05": q05,
            "median": q50,
            "q95": q95,
        }
    return stats
