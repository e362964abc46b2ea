"""Schema of ``kind = "concept_study"`` files: which synchronizer concept, each at its own optimum.

A concept study names one scenario set, the common measures the concepts are
weighed by, and one study file per concept (levels 1 and 2 of seed 000's
optimisation: that concept's control or structural parameters, run over the
same scenario set with the measures as outputs); the concept study answers
level 3 from their rows (:mod:`exu_synchro.studies.concept_study`)::

    kind = "concept_study"
    name = "heavy_truck_concepts"
    description = "Cone against self-energizing on the truck's shifts"
    scenarios = "../cases/scenarios_heavy_truck.toml"   # relative to this file
    measures = ["shift_time", "friction_work", "peak_shift_force"]
    measure_weights = [1.0, 1.0, 1.0]                   # importance of each measure in the verdict
    weight_samples = 1000                               # random weights of the verdict's sensitivity
    seed = 1                                            # of those weights

    [[concept]]
    name = "cone"
    study = "cone_level2.toml"
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import CaseModel
from .limits import CaseName, Description, bounded
from .measures import MEASURES

__all__ = ["ConceptStudy", "ConceptEntry"]

Path = Annotated[str, Field(min_length=1, max_length=1000)]
MeasureWeight = bounded(0.0, 1e6, "", "a measure's importance: zero or positive, not all zero")


class ConceptEntry(CaseModel):
    """One concept: its label in the report and its study file (levels 1 and 2)."""

    name: Annotated[str, Field(min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.+-]+$")]
    study: Path


class ConceptStudy(CaseModel):
    """Level 3 over the concepts' studies (module docstring)."""

    kind: Literal["concept_study"]
    name: CaseName
    description: Description
    scenarios: Path
    measures: list[Annotated[str, Field(max_length=80)]] = Field(min_length=1, max_length=9)
    measure_weights: list[MeasureWeight] = Field(min_length=1, max_length=9)
    weight_samples: bounded(10, 100_000, "", "random weight vectors of the sensitivity", integer=True) = 1000
    seed: bounded(0, 2**32 - 1, "", "a seed of numpy's random generator: an integer in [0, 2^32)", integer=True)
    concept: list[ConceptEntry] = Field(min_length=2, max_length=10)

    @model_validator(mode="after")
    def _consistent(self):
        for index, measure in enumerate(self.measures):
            if measure not in MEASURES:
                raise ValueError(f"measures.{index}: {measure!r} is no common measure (they are {sorted(MEASURES)})")
        if len(set(self.measures)) != len(self.measures):
            raise ValueError("measures: a measure is named twice")
        if len(self.measure_weights) != len(self.measures):
            raise ValueError(
                f"measure_weights: one weight per measure ({len(self.measures)}), got {len(self.measure_weights)}"
            )
        if not sum(self.measure_weights) > 0:
            raise ValueError("measure_weights: not all zero (the verdict needs some measure to weigh)")
        names = [entry.name for entry in self.concept]
        if len(set(names)) != len(names):
            raise ValueError("concept: a concept name appears twice")
        return self
