"""Runs shared by the results tests: one of each kind from its shipped file, and runs that fail."""

import warnings
from pathlib import Path

import pytest

from exu_synchro import SimulationError, load_case, simulate
from exu_synchro.cases import parse_case, read_case_data

CASES = Path(__file__).resolve().parents[3] / "cases"
#: a time limit [ms] the shipped cases cannot shift within (phase 1c of the synchronizer, I of the gearshift)
SHORT_END_TIME_MS = 20.0


@pytest.fixture(scope="session")
def shipped_run():
    """``shipped_run(name)``: the result of a shipped case file, run once per session with Exudyn."""
    runs = {}

    def run(name):
        if name not in runs:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # the seed's Table 1 cone wedges; the warning is tested elsewhere
                runs[name] = simulate(load_case(CASES / f"{name}.toml"))
        return runs[name]

    return run


@pytest.fixture(scope="session")
def failed_run():
    """``failed_run(name, integrator)``: the SimulationError of a shipped case stopped by a 20 ms time limit."""

    def run(name, integrator="exudyn"):
        data = read_case_data(CASES / f"{name}.toml")
        data["simulation"]["end_time_ms"] = SHORT_END_TIME_MS
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            case = parse_case(data)
        with pytest.raises(SimulationError) as failure:
            simulate(case, integrator)
        return failure.value

    return run
