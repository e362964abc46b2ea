"""Schema of ``kind = "scenario_set"`` files: the shift situations a concept must master, with weights.

Seed 000 asks for the best concept over a set of synchronization scenarios
weighted for robustness. A scenario set lists them; each scenario gives only
the quantities that differ from a concept's own base case, so one set serves
every concept::

    kind = "scenario_set"
    name = "heavy_truck"
    description = "Downshifts and upshifts of a 14-speed truck box"

    [[scenario]]
    name = "11to9_warm"
    scenario_class = "downshift"     # scenarios are compared class by class too
    weight = 2.0                     # relative frequency in service
    speed_difference_rpm = 400.0     # sleeve minus gear speed before the shift
    reflected_inertia_kgm2 = 0.2
    oil_temperature_C = 90.0

How a quantity enters a concept's case is the concept's business (the
reflected inertia is the inertia the synchronizer brings to speed: the cone
synchronizer's gear, the self-energizing one's clutch gear, the Harpoon-Shift's
motor 1 with its coupling):
:data:`SCENARIO_KEYS` maps each case kind to the quantities it can take and
the case keys each one sets (:func:`scenario_overrides`). A scenario that
gives a quantity a concept cannot represent is refused for that concept,
naming the scenario, the quantity and what the concept can take, rather than
run as if the quantity did not matter.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import CaseError, CaseModel
from .limits import CaseName, Description, InertiaKgm2, bounded

__all__ = ["Scenario", "ScenarioSet", "SCENARIO_KEYS", "SCENARIO_QUANTITIES", "scenario_overrides"]

#: a scenario's share of service: any positive number, the set's weights are normalised
Weight = bounded(0.0, 1e6, "", "a relative weight: positive, the set's weights are normalised", low_open=True)
SpeedDifferenceRpm = bounded(-20000.0, 20000.0, "rpm", "speed differences of gear shifts are 10-2000 rpm")
Label = Annotated[str, Field(min_length=1, max_length=80, pattern=r"^[A-Za-z0-9_.+-]+$")]


class Scenario(CaseModel):
    """One shift situation: the quantities that differ from a concept's base case."""

    name: Label
    scenario_class: Label
    weight: Weight
    speed_difference_rpm: (
        bounded(-20000.0, 20000.0, "rpm", "speed differences of gear shifts are 10-2000 rpm") | None
    ) = None
    reflected_inertia_kgm2: InertiaKgm2 | None = None
    oil_temperature_C: bounded(-40.0, 150.0, "C", "gear oil from a cold start (-40 C) to hot (150 C)") | None = None
    drag_torque_Nm: bounded(-500.0, 500.0, "Nm", "churning drag of a gear: a few N m") | None = None
    shift_force_N: bounded(1.0, 1e5, "N", "shift forces are 50 N (cars) to a few kN (trucks)") | None = None
    supply_pressure_bar: bounded(1.1, 30.0, "bar", "absolute air supply of a shift cylinder: 5-12 bar") | None = None

    def given(self) -> dict[str, float]:
        """The quantities this scenario sets, by field name (in the field's unit)."""
        return {name: getattr(self, name) for name in SCENARIO_QUANTITIES if getattr(self, name) is not None}


class ScenarioSet(CaseModel):
    """A weighted list of scenarios (module docstring)."""

    kind: Literal["scenario_set"]
    name: CaseName
    description: Description
    scenario: list[Scenario] = Field(min_length=1, max_length=1000)

    @model_validator(mode="after")
    def _unique_names(self):
        names = [scenario.name for scenario in self.scenario]
        repeated = sorted({name for name in names if names.count(name) > 1})
        if repeated:
            raise ValueError(f"scenario: the names {repeated} appear more than once (a name identifies a scenario)")
        return self

    @property
    def classes(self) -> list[str]:
        """The scenario classes in their order of first appearance."""
        return list(dict.fromkeys(scenario.scenario_class for scenario in self.scenario))


#: the quantities a scenario may give (the optional fields of :class:`Scenario`)
SCENARIO_QUANTITIES = (
    "speed_difference_rpm",
    "reflected_inertia_kgm2",
    "oil_temperature_C",
    "drag_torque_Nm",
    "shift_force_N",
    "supply_pressure_bar",
)


def _value(data: dict, key: str):
    for part in key.split("."):
        data = data[part]
    return data


def _gear_speed_for_difference(data: dict, difference: float) -> dict:
    """Cone synchronizer: the gear turns at the sleeve (output shaft) speed minus the difference."""
    return {"gear.speed_rpm": _value(data, "sleeve.speed_rpm") - difference}


def _force_table_scaled_to(data: dict, force: float) -> dict:
    """A force-table shift: the table's shape kept, its largest force the scenario's."""
    table = _value(data, "shift_force.force_N")
    peak = max(table)
    return {"shift_force.force_N": [value * force / peak for value in table]}


#: case kind -> {quantity: overrides(base case data, value) -> {dotted key: value}}
SCENARIO_KEYS: dict[str, dict[str, Callable[[dict, float], dict]]] = {
    "synchronizer": {
        "speed_difference_rpm": _gear_speed_for_difference,
        "reflected_inertia_kgm2": lambda data, value: {"gear.inertia_kgm2": value},
        "oil_temperature_C": lambda data, value: {"oil.temperature_C": value},
        "shift_force_N": _force_table_scaled_to,
    },
    "self_energizing": {
        "speed_difference_rpm": lambda data, value: {"clutch_gear.initial_speed_rpm": value},
        "reflected_inertia_kgm2": lambda data, value: {"clutch_gear.inertia_kgm2": value},
        "oil_temperature_C": lambda data, value: {"oil.temperature_C": value},
        "drag_torque_Nm": lambda data, value: {"clutch_gear.drag_torque_Nm": value},
        "supply_pressure_bar": lambda data, value: {"actuator.supply_pressure_bar": value},
    },
    "harpoon_shift": {
        "speed_difference_rpm": lambda data, value: {
            "initial.sleeve_speed_rpm": _value(data, "initial.gear_speed_rpm") + value
        },
        "reflected_inertia_kgm2": lambda data, value: {
            "drivetrain.motor_1_inertia_kgm2": value,
            "drivetrain.motor_1_inertia_factor": 1.0,
        },
        "supply_pressure_bar": lambda data, value: {"actuator.supply_pressure_bar": value},
    },
}


def scenario_overrides(kind: str, data: dict, scenario: Scenario, source: str) -> dict:
    """The dotted-key overrides that put a case of ``kind`` (its data ``data``) into ``scenario``.

    Raises
    ------
    CaseError
        Naming the scenario and the quantity when the kind cannot represent it.
    """
    appliers = SCENARIO_KEYS.get(kind)
    if appliers is None:
        raise CaseError(
            source, [("kind", f"a {kind} case takes no scenarios (kinds that do: {sorted(SCENARIO_KEYS)})")]
        )
    overrides = {}
    for quantity, value in scenario.given().items():
        if quantity not in appliers:
            reason = f"a {kind} case cannot represent it (it takes {', '.join(sorted(appliers))})"
            raise CaseError(source, [(f"scenario.{scenario.name}.{quantity}", reason)])
        overrides.update(appliers[quantity](data, value))
    return overrides
