"""Shared fixtures: the shipped case files, edited in memory, and running them."""

import warnings
from pathlib import Path

import pytest

from exu_synchro.cases import read_case_data

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"


@pytest.fixture(scope="session")
def case_data():
    """Return a function giving the data of a shipped case, its ``extends`` resolved (a fresh copy each call)."""

    def read(name="generic_synchronizer"):
        return read_case_data(CASES / f"{name}.toml")

    return read


@pytest.fixture(scope="session")
def run_case():
    """Return a function that validates case data (a dict) and simulates it: ``run(data, integrator, **options)``."""
    from exu_synchro import simulate
    from exu_synchro.cases import parse_case

    def run(data, integrator="exudyn", **options):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the shipped cases' provenance warnings are tested elsewhere
            case = parse_case(data)
        return simulate(case, integrator, **options)

    return run
