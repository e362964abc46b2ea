"""Sobol indices of the Ishigami function through the study runner (Dask LocalCluster and Parquet store
included) against their closed form; Morris screening ranks the Ishigami inputs as the variances do."""

from pathlib import Path

import pytest

from exu_synchro.studies import load_study
from exu_synchro.studies.benchmark_functions import ishigami_indices
from exu_synchro.studies.engine import SERIAL

SHIPPED = Path(__file__).resolve().parents[3] / "studies" / "ishigami_sobol.toml"


@pytest.fixture(scope="module")
def sobol(tmp_path_factory):
    result = load_study(SHIPPED).run(tmp_path_factory.mktemp("ishigami"), workers=2, progress=False)
    assert result.stats.workers == 2 and result.stats.run == 1024 * 5
    return result.analysis["sobol"]


@pytest.mark.parametrize("kind", ["S1", "ST"])
def test_ishigami_indices_within_their_confidence_intervals_at_n_1024(sobol, kind):
    exact = dict(zip(("S1", "ST"), ishigami_indices()))[kind]
    estimated = sobol["indices"]["y"][kind]
    half_width = sobol["indices"]["y"][f"{kind}_conf"]
    assert sobol["factors"] == ["x1", "x2", "x3"]
    for value, interval, truth in zip(estimated, half_width, exact):
        assert abs(value - truth) <= interval, (kind, value, truth, interval)
    # the intervals are informative, not a free pass: narrower than a tenth of the total variance share
    assert max(half_width) < 0.1


def test_morris_ranks_the_ishigami_inputs(write_study):
    study = write_study(
        """
kind = "study"
name = "ishigami_morris"
description = "Morris screening of the Ishigami function"
function = "ishigami"
outputs = ["y"]

[design]
method = "morris"
samples = 40
levels = 4
seed = 7

[[factor]]
key = "x1"
low = -3.141592653589793
high = 3.141592653589793

[[factor]]
key = "x2"
low = -3.141592653589793
high = 3.141592653589793

[[factor]]
key = "x3"
low = -3.141592653589793
high = 3.141592653589793
"""
    )
    result = load_study(study).run(study.parent / "out", scheduler=SERIAL, progress=False)
    mu_star = result.analysis["morris"]["measures"]["y"]["mu_star"]
    sigma = result.analysis["morris"]["measures"]["y"]["sigma"]
    # x3 acts only through its interaction with x1: a small mean effect but a spread (sigma) of its own
    assert mu_star[0] > mu_star[2] and sigma[2] > 0.5 * mu_star[2]
    assert len(result.table) == 40 * 4
