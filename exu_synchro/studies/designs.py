"""The design points of a study: one-at-a-time, grid, Latin hypercube, Monte Carlo, Saltelli (Sobol), Morris.

Every design is a list of :class:`DesignPoint` made in the calling process
before anything runs, from the study file alone (and, for a one-at-a-time
sweep, the base case's own values as the nominal point). The random designs
draw from numpy's ``default_rng(seed)`` (Latin hypercube: scipy's
``qmc.LatinHypercube`` with that generator; Saltelli and Morris: SALib's
samplers with the seed), so the same study file gives the same points on any
machine and engine.

Noise factors are drawn once per replicate and reused for every design point
(common random numbers): the 200 phases of a driveline-vibration study are
the same at each amplitude and frequency, so the differences between design
points are not blurred by different draws.

Inverse transforms of a unit sample ``u`` in [0, 1): uniform
``low + u (high - low)``; log-uniform ``low (high / low)^u``; normal
``mean + std Phi^-1(u)``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

__all__ = ["DesignPoint", "design_points", "factor_values", "noise_draws", "nominal_values", "salib_problem"]


@dataclass(frozen=True)
class DesignPoint:
    """One run of a study: its place in the design and the value of every factor (and noise factor).

    Attributes
    ----------
    index : int
        Position in the design (the row's ``index``; the base case's own run is ``-1``).
    inputs : dict of key -> float
        Factor and noise-factor values by dotted key, in the key's unit.
    replicate : int
        Draw of the noise factors (0 without noise).
    generation : int
        Generation of an optimisation (0 for the other designs).
    run_id : str
        The run's id, given by the client (the engine) before the point is sent to a worker, so that a
        worker with another program cannot file its row under another id ("" until then).
    """

    index: int
    inputs: dict = field(hash=False)
    replicate: int = 0
    generation: int = 0
    run_id: str = ""


def salib_problem(factors) -> dict:
    """SALib's problem dictionary of uniform factors."""
    return {
        "num_vars": len(factors),
        "names": [factor.key for factor in factors],
        "bounds": [[factor.low, factor.high] for factor in factors],
    }


def factor_values(factor, unit_sample) -> np.ndarray:
    """A factor's values at unit samples ``u`` in [0, 1) by its distribution (module docstring)."""
    u = np.asarray(unit_sample, dtype=float)
    if factor.distribution == "normal":
        from scipy.stats import norm

        values = factor.mean + factor.std * norm.ppf(u)
    elif factor.distribution == "log_uniform":
        values = factor.low * (factor.high / factor.low) ** u
    else:
        values = factor.low + u * (factor.high - factor.low)
    return np.round(values) if factor.integer else values


def nominal_values(study, base_data) -> dict:
    """The nominal point of a one-at-a-time sweep: each factor's ``nominal``, else the base case's value.

    A test function has no base case: its nominal point is the middle of each range (or the mean).
    """
    nominal = {}
    for factor in study.factor:
        if factor.nominal is not None:
            nominal[factor.key] = factor.nominal
        elif base_data is not None:
            nominal[factor.key] = _base_value(base_data, factor.key, study)
        elif factor.values is not None:
            nominal[factor.key] = factor.values[len(factor.values) // 2]
        else:
            nominal[factor.key] = factor.mean if factor.mean is not None else 0.5 * (factor.low + factor.high)
    return nominal


def _base_value(data, key: str, study) -> float:
    from ..cases import CaseError
    from ..cases.overrides import OverrideError, value_at

    try:
        node = value_at(data, key)
    except OverrideError:
        raise CaseError(
            study._source,
            [(f"factor {key}", "the base case has no such value to take as nominal: give factor.nominal")],
        ) from None
    if isinstance(node, bool) or not isinstance(node, (int, float)):
        raise CaseError(study._source, [(f"factor {key}", f"the base case's value is not a number (got {node!r})")])
    return float(node)


def _unit_sample(method: str, count: int, dimensions: int, rng) -> np.ndarray:
    if method == "latin_hypercube":
        from scipy.stats import qmc

        return qmc.LatinHypercube(d=dimensions, seed=rng).random(count)
    return rng.random((count, dimensions))


def _matrix(study, base_data) -> list[dict]:
    """The design's factor values, one dictionary per point (noise factors aside)."""
    factors, design = study.factor, study.design
    keys = [factor.key for factor in factors]
    if design.method == "grid":
        return [dict(zip(keys, values)) for values in itertools.product(*(f.level_values() for f in factors))]
    if design.method == "one_at_a_time":
        nominal = nominal_values(study, base_data)
        points = [dict(nominal)]
        for factor in factors:
            points += [{**nominal, factor.key: level} for level in factor.level_values()]
        return points
    if design.method in ("latin_hypercube", "monte_carlo"):
        rng = np.random.default_rng(design.seed)
        unit = _unit_sample(design.method, design.samples, len(factors), rng)
        columns = [factor_values(factor, unit[:, k]) for k, factor in enumerate(factors)]
        return [dict(zip(keys, map(float, row))) for row in zip(*columns)]
    if design.method == "sobol":
        from SALib.sample import sobol

        matrix = sobol.sample(salib_problem(factors), design.samples, calc_second_order=False, seed=design.seed)
    elif design.method == "morris":
        from SALib.sample import morris

        matrix = morris.sample(salib_problem(factors), design.samples, num_levels=design.levels or 4, seed=design.seed)
    else:
        raise ValueError(f"the {design.method} design makes its points generation by generation")
    return [dict(zip(keys, map(float, row))) for row in matrix]


def noise_draws(study) -> list[dict]:
    """The noise factors' values of each replicate (one empty dictionary without noise)."""
    if not study.noise:
        return [{}]
    rng = np.random.default_rng([study.design.seed, 1])  # a stream of its own: the design's draws stay as they are
    unit = rng.random((study.design.replicates, len(study.noise)))
    columns = [factor_values(factor, unit[:, k]) for k, factor in enumerate(study.noise)]
    return [dict(zip([f.key for f in study.noise], map(float, row))) for row in zip(*columns)]


def design_points(study, base_data=None) -> list[DesignPoint]:
    """Every run of a (non-optimisation) study, in design order, replicates innermost."""
    draws = noise_draws(study)
    points = []
    for values in _matrix(study, base_data):
        for replicate, noise in enumerate(draws):
            points.append(DesignPoint(len(points), {**values, **noise}, replicate))
    return points
