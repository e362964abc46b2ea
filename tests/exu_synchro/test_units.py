"""The unit suffixes of case keys: conversion to SI and how figures and tables write them."""

import math

import pytest

from exu_synchro.units import SUFFIX_TO_SI, split_suffix, unit_label


def test_the_longest_suffix_wins():
    assert split_suffix("stiffness_Nm_rad") == ("stiffness", "Nm_rad")
    assert split_suffix("linear_rate_N_m") == ("linear_rate", "N_m")
    assert split_suffix("count") == ("count", None)


@pytest.mark.parametrize(
    "suffix, label",
    [("N_m", "N/m"), ("Nm", "N m"), ("kgm2", "kg m^2"), ("rpm", "rpm"), ("N_mm", "N/mm"), ("mm_s", "mm/s")],
)
def test_a_unit_reads_as_an_engineer_writes_it(suffix, label):
    assert unit_label(suffix) == label


def test_every_suffix_has_a_label_without_the_spelling_underscore():
    # an axis reading [N_m] would be mistaken for a torque: every label is written out
    for suffix in SUFFIX_TO_SI:
        assert "_" not in unit_label(suffix), suffix


def test_scaled_suffixes_convert_to_si():
    convert = {suffix: pair[0] for suffix, pair in SUFFIX_TO_SI.items()}
    assert convert["N_mm"](2.0) == pytest.approx(2000.0)
    assert convert["rpm"](60.0) == pytest.approx(2.0 * math.pi)
    assert convert["l_s_bar"](1.0) == pytest.approx(1e-8)
