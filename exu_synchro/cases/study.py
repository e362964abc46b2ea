"""Schema of ``kind = "study"`` files: a base case, the factors varied, the design, the outputs, the objectives.

A study file names what a design study varies and what it measures; the
study engine (:mod:`exu_synchro.studies`) turns it into runs. Example::

    kind = "study"
    name = "sync_time_vs_cone"
    description = "Synchronization time over cone angle and friction (seed 000, Fig. 36)"
    base_case = "../cases/generic_synchronizer.toml"   # relative to this file
    outputs = ["synchronization_time", "friction_work"]

    [design]
    method = "grid"

    [[factor]]
    key = "cone.half_angle_deg"    # a dotted key of the base case, in its unit
    low = 5.0
    high = 10.0
    levels = 6

A factor is given by explicit ``values``, by a range (``low``, ``high``;
``levels`` for the grid and the one-at-a-time sweep), or by a normal
distribution (``mean``, ``std``). Which of these a design needs:

=================== ===================================================== =========
method              factors                                               ``seed``
=================== ===================================================== =========
``one_at_a_time``   ``values`` or ``low``/``high``/``levels``; ``nominal`` no
``grid``            ``values`` or ``low``/``high``/``levels``             no
``latin_hypercube`` a range or a normal distribution; ``samples``         yes
``monte_carlo``     a range or a normal distribution; ``samples``         yes
``sobol``           a range; ``samples`` a power of 2 (Saltelli's N)      yes
``morris``          a range; ``samples`` trajectories; ``levels``         yes
``optimisation``    a range; the ``[optimisation]`` table                 yes
=================== ===================================================== =========

``[[noise]]`` factors are drawn anew for each of ``design.replicates`` runs of
every design point (a random phase of a driveline vibration, say), with the
study's seed. ``[fixed]`` is merged into the base case for every run (a table
like the case's own, e.g. ``[fixed.cam] motion_law = "polynomial_family"``).
``references`` lists case files (relative to the study file) run once each
and shown beside the design's runs (the standard laws beside an optimised one).
Instead of a case, ``function = "ishigami"`` evaluates a test function of
sensitivity analysis with known indices, to check the machinery.
``scenarios = "set.toml"`` (a scenario set, relative to the study file) runs
every design point once per scenario; the outputs are then common measures
(``shift_time``, ``friction_work`` ...), each the scenario-weighted mean, and a
point that fails in one scenario fails (:mod:`exu_synchro.studies.scenarios`).
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, Field, model_validator

from .base import CaseModel
from .limits import CaseName, Description, bounded

__all__ = ["StudyCase", "StudyFactor", "StudyDesign", "StudyObjective", "StudyConstraint", "StudyOptimisation"]

#: most factors of a study (a Sobol design of 50 factors already needs 52 N runs)
MAX_FACTORS = 50
#: most runs a study may ask for; a study beyond it is a cluster job to split into several studies
MAX_RUNS = 1_000_000

#: a factor value in its key's unit; the case schema checks the physical range of every run
FactorValue = bounded(-1e12, 1e12, "", "a factor value in its key's unit (the case schema checks each run)")
Count = bounded(1, MAX_RUNS, "", f"a count of runs (a study runs at most {MAX_RUNS})", integer=True)
Levels = bounded(2, 1000, "", "levels of a factor: 2 or more, 1000 at most", integer=True)
Seed = bounded(0, 2**32 - 1, "", "a seed of numpy's random generator: an integer in [0, 2^32)", integer=True)

_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.([A-Za-z_][A-Za-z0-9_]*|[0-9]+))*$")


def _dotted_key(text: str) -> str:
    if not _KEY.match(text):
        raise ValueError(
            f"{text!r} is not a dotted key of the case (table names and the key with its unit suffix, "
            "e.g. 'cone.half_angle_deg'; a list element by its index, e.g. 'cam.law_coefficients.0')"
        )
    return text


DottedKey = Annotated[str, Field(max_length=200), AfterValidator(_dotted_key)]
#: the methods whose designs are random and need a recorded seed
RANDOM_METHODS = ("latin_hypercube", "monte_carlo", "sobol", "morris", "optimisation")
#: the methods that take the levels of each factor
LEVEL_METHODS = ("one_at_a_time", "grid")


class StudyFactor(CaseModel):
    """One varied quantity: a dotted key of the base case (or an input of the test function) and its values."""

    key: DottedKey
    label: Annotated[str, Field(max_length=120)] | None = None
    values: list[FactorValue] | None = Field(default=None, min_length=1, max_length=1000)
    low: FactorValue | None = None
    high: FactorValue | None = None
    levels: Levels | None = None
    distribution: Literal["uniform", "log_uniform", "normal"] = "uniform"
    mean: FactorValue | None = None
    std: bounded(0.0, 1e12, "", "a standard deviation in the key's unit", low_open=True) | None = None
    nominal: FactorValue | None = None
    integer: bool = False

    @model_validator(mode="after")
    def _one_way_of_giving_values(self):
        given = {
            "values": self.values is not None,
            "low/high": self.low is not None or self.high is not None,
            "mean/std": self.mean is not None or self.std is not None,
        }
        if sum(given.values()) != 1:
            raise ValueError(
                f"{self.key}: give exactly one of values, low/high or mean/std "
                f"(got {', '.join(name for name, on in given.items() if on) or 'none'})"
            )
        if given["low/high"]:
            if self.low is None or self.high is None:
                raise ValueError(f"{'high' if self.high is None else 'low'}: required with a range")
            if not self.low < self.high:
                raise ValueError(f"high: must be above low ({self.high!r} <= {self.low!r})")
            if self.distribution == "log_uniform" and self.low <= 0.0:
                raise ValueError("low: a log-uniform range must be positive")
        if given["mean/std"] and (self.mean is None or self.std is None or self.distribution != "normal"):
            raise ValueError('distribution: mean and std need distribution = "normal" and both values')
        if self.distribution == "normal" and not given["mean/std"]:
            raise ValueError('distribution: "normal" needs mean and std')
        if self.levels is not None and not given["low/high"]:
            raise ValueError("levels: only with a range (low/high); values are their own levels")
        return self

    @property
    def name(self) -> str:
        """The label of the factor in tables and figures (the key unless a label is given)."""
        return self.label or self.key

    def level_values(self) -> list[float]:
        """The levels of a grid or a one-at-a-time sweep: the values, or ``levels`` points over the range."""
        if self.values is not None:
            return list(self.values)
        if self.distribution == "log_uniform":
            return list(math.exp(x) for x in _linspace(math.log(self.low), math.log(self.high), self.levels))
        return _linspace(self.low, self.high, self.levels)


def _linspace(low: float, high: float, count: int) -> list[float]:
    return [low + (high - low) * k / (count - 1) for k in range(count)]


class StudyDesign(CaseModel):
    """How the factors are sampled: the method, its size and seed, the replicates of the noise factors."""

    method: Literal["one_at_a_time", "grid", "latin_hypercube", "monte_carlo", "sobol", "morris", "optimisation"]
    samples: Count | None = None
    seed: Seed | None = None
    levels: Levels | None = None
    replicates: Count = 1
    runs_per_task: bounded(1, 100_000, "", "runs handed to a worker at once", integer=True) | None = None


class StudyObjective(CaseModel):
    """An output to minimize or maximize."""

    output: Annotated[str, Field(max_length=200)]
    sense: Literal["minimize", "maximize"]


class StudyConstraint(CaseModel):
    """An output bound; ``relative_to_base`` reads the bounds as factors of the base case's own value."""

    output: Annotated[str, Field(max_length=200)]
    max: FactorValue | None = None
    min: FactorValue | None = None
    relative_to_base: bool = False

    @model_validator(mode="after")
    def _a_bound(self):
        if self.max is None and self.min is None:
            raise ValueError("max: a constraint needs max, min or both")
        return self


class StudyOptimisation(CaseModel):
    """NSGA-II (pymoo) over the factors' ranges: objectives, constraints, population and generations."""

    objectives: list[StudyObjective] = Field(min_length=1, max_length=5)
    constraints: list[StudyConstraint] = Field(default_factory=list, max_length=20)
    population: bounded(4, 10_000, "", "individuals per generation", integer=True)
    generations: bounded(1, 10_000, "", "generations of the genetic algorithm", integer=True)


class StudyCase(CaseModel):
    """A design study (``kind = "study"``); see the module docstring for the file's layout."""

    kind: Literal["study"]
    name: CaseName
    description: Description
    base_case: Annotated[str, Field(max_length=1000)] | None = None
    function: Literal["ishigami"] | None = None
    integrator: Literal["exudyn", "radau"] = "exudyn"
    outputs: list[Annotated[str, Field(max_length=200)]] = Field(min_length=1, max_length=100)
    factor: list[StudyFactor] = Field(min_length=1, max_length=MAX_FACTORS)
    noise: list[StudyFactor] = Field(default_factory=list, max_length=MAX_FACTORS)
    design: StudyDesign
    fixed: dict[str, Any] = Field(default_factory=dict)
    references: list[Annotated[str, Field(max_length=1000)]] = Field(default_factory=list, max_length=50)
    optimisation: StudyOptimisation | None = None
    scenarios: Annotated[str, Field(max_length=1000)] | None = None

    @model_validator(mode="after")
    def _consistent(self):
        if (self.base_case is None) == (self.function is None):
            raise ValueError("base_case: give exactly one of base_case (a case file) or function (a test function)")
        if self.scenarios is not None and self.function is not None:
            raise ValueError("scenarios: a test function has no case to put into scenarios")
        if self.function is not None and (self.fixed or self.references):
            raise ValueError(f"{'fixed' if self.fixed else 'references'}: a test function has no case to compare")
        keys = [factor.key for factor in self.factor + self.noise]
        repeated = sorted({key for key in keys if keys.count(key) > 1})
        if repeated:
            raise ValueError(f"factor: {repeated[0]} is varied twice")
        method = self.design.method
        for index, factor in enumerate(self.factor):
            _check_factor_for(method, factor, f"factor.{index}")
        for index, factor in enumerate(self.noise):
            if factor.values is not None:
                raise ValueError(f"noise.{index}: a noise factor is drawn at random: give low/high or mean/std")
        if self.noise and self.design.seed is None:
            raise ValueError("design.seed: required with noise factors (randomness only with a recorded seed)")
        if self.design.replicates > 1 and not self.noise:
            raise ValueError("design.replicates: replicates repeat the noise factors, and there are none")
        if method in RANDOM_METHODS and self.design.seed is None:
            raise ValueError(f"design.seed: required by the {method} design (randomness only with a recorded seed)")
        if method in ("latin_hypercube", "monte_carlo", "sobol", "morris") and self.design.samples is None:
            raise ValueError(f"design.samples: required by the {method} design")
        if method == "sobol" and self.design.samples & (self.design.samples - 1):
            raise ValueError(f"design.samples: Saltelli's N must be a power of 2 (got {self.design.samples})")
        if method == "optimisation" and self.optimisation is None:
            raise ValueError("optimisation: the optimisation design needs the [optimisation] table")
        if method != "optimisation" and self.optimisation is not None:
            raise ValueError(f'optimisation: only with design.method = "optimisation" (not {method!r})')
        return self


def _check_factor_for(method: str, factor: StudyFactor, where: str) -> None:
    """Refuse a factor given in a way the design cannot sample."""
    ranged = factor.low is not None
    if method in LEVEL_METHODS and factor.values is None and factor.levels is None:
        raise ValueError(f"{where}.levels: the {method} design needs values or low/high with levels")
    if method in ("latin_hypercube", "monte_carlo") and factor.values is not None:
        raise ValueError(f"{where}.values: the {method} design samples a range or a distribution, not values")
    if method in ("sobol", "morris", "optimisation") and not (ranged and factor.distribution == "uniform"):
        raise ValueError(f"{where}.low: the {method} design needs a uniform range (low/high)")
    if factor.nominal is not None and method != "one_at_a_time":
        raise ValueError(f"{where}.nominal: only the one_at_a_time design has a nominal point")
