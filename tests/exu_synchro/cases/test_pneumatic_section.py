"""The pneumatic actuator section: SI by the stem, and bad input refused naming the field and the reason."""

import math

import pytest

from exu_synchro.cases import CaseError
from exu_synchro.cases.base import validated
from exu_synchro.cases.limits import Range
from exu_synchro.cases.pneumatics import Iso6358Valve, OrificeValve, PneumaticActuator

#: assumed: a 30 mm shift cylinder on a 7 bar (absolute) supply
GOOD = {
    "supply_pressure_bar": 7.0,
    "ambient_pressure_bar": 1.0,
    "supply_temperature_K": 293.15,
    "piston_diameter_mm": 30.0,
    "dead_volume_cm3": 5.0,
    "stroke_mm": 10.0,
    "polytropic_exponent": 1.4,
    "valve": {"flow_law": "iso6358", "sonic_conductance_l_s_bar": 0.3, "critical_pressure_ratio": 0.3},
    "valve_delay_ms": 2.0,
    "valve_opening_time_ms": 3.0,
    "spring_rate_N_mm": 5.0,
    "spring_preload_N": 20.0,
    "seal_friction_N": 10.0,
    "seal_regularization_speed_mm_s": 1.0,
    "viscous_friction_Ns_m": 20.0,
}


def _problems(**changes):
    try:
        validated(PneumaticActuator, {**GOOD, **changes}, "actuator.toml")
    except CaseError as error:
        return error.problems
    return []


def test_a_good_section_reads_si_by_the_stem():
    section = validated(PneumaticActuator, GOOD, "actuator.toml")
    assert section.supply_pressure == pytest.approx(7e5)
    assert section.dead_volume == pytest.approx(5e-6)
    assert section.valve.sonic_conductance == pytest.approx(3e-9)  # m^3/(s Pa)
    assert section.spring_rate == pytest.approx(5e3)  # N/m
    assert section.seal_regularization_speed == pytest.approx(1e-3)
    assert section.piston_area == pytest.approx(math.pi * 0.015**2)
    orifice = {"flow_law": "orifice", "discharge_area_mm2": 4.31, "air_density_kg_m3": 1.225}
    assert validated(PneumaticActuator, {**GOOD, "valve": orifice}, "a").valve.discharge_area == pytest.approx(4.31e-6)


@pytest.mark.parametrize(
    "changes, field, reason",
    [
        ({"supply_pressure_bar": 1.0}, "supply_pressure_bar", "a supply at or below ambient never moves the piston"),
        ({"supply_pressure_bar": 0.9}, "supply_pressure_bar", "must be within [1, 25] bar"),
        ({"polytropic_exponent": 1.5}, "polytropic_exponent", "between isothermal (1) and adiabatic"),
        ({"dead_volume_cm3": 0.0}, "dead_volume_cm3", "must be within (0.001, 2000]"),
        ({"spring_preload_N": 500.0}, "spring_preload_N", "never leave its rest position"),
        ({"valve": {"flow_law": "venturi"}}, "valve.flow_law", "must be one of 'iso6358', 'orifice'"),
        (
            {"valve": {"flow_law": "orifice", "sonic_conductance_l_s_bar": 0.3, "critical_pressure_ratio": 0.3}},
            "valve.discharge_area_mm2",
            "required field is missing",
        ),
        (
            {"valve": {"flow_law": "iso6358", "sonic_conductance_l_s_bar": 0.3, "critical_pressure_ratio": 1.0}},
            "valve.critical_pressure_ratio",
            "the subsonic law degenerates",
        ),
        ({"supply_pressure_bar": True}, "supply_pressure_bar", "must be a number"),
    ],
)
def test_bad_input_names_the_field_and_the_reason(changes, field, reason):
    problems = _problems(**changes)
    assert any(path == field and reason in text for path, text in problems), problems


@pytest.mark.parametrize("section", [PneumaticActuator, Iso6358Valve, OrificeValve])
def test_every_number_has_a_range_with_a_reason(section):
    """The sections are not (yet) a case kind, so the schema walk of test_limits does not reach them."""
    for name, info in section.model_fields.items():
        if info.annotation in (int, float):
            limits = next((item for item in info.metadata if isinstance(item, Range)), None)
            assert limits is not None and limits.reason, name
