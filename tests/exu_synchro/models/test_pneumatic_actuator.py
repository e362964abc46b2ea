"""The pneumatic drive on a piston mass: both integrators, the mechanical and the gas energy, a blocked piston."""

import numpy as np
import pytest

from exu_synchro.cases.base import validated
from exu_synchro.cases.pneumatics import PneumaticActuator
from exu_synchro.models.phases import Constraint, Event, Phase, PhaseModel
from exu_synchro.models.pneumatic_actuator import PRESSURE_SCALE, PneumaticDrive
from exu_synchro.solvers import SolverSettings, integrate

from ..cases.test_pneumatic_section import GOOD as ACTUATOR

MASS = 1.5  # assumed: piston, rod, fork and sleeve [kg]
END_TIME = 0.04  # s: the stroke ends at about 20 ms


def _section(**changes):
    data = {**ACTUATOR, **changes}
    return validated(PneumaticActuator, data, "test")


def _model(drive, blocked=False, end_time=END_TIME):
    """A piston mass driven by ``drive``; ``blocked`` holds it at its rest position."""

    def force(t, q, v):
        return drive.add_force(t, q, v, np.zeros(2))

    def jacobian(t, q, v):
        d_q, d_v = np.zeros((2, 2)), np.zeros((2, 2))
        drive.add_jacobian(t, q, v, d_q, d_v)
        return d_q, d_v

    events = (Event("end of stroke", lambda s: s.q[0] - drive.actuator.stroke, None),)
    if end_time is not None:
        events += (Event("time", lambda s: s.t - end_time, None),)
    phase = Phase("push", ("held",) if blocked else (), force, events, jacobian=jacobian)
    return PhaseModel(
        coordinate_names=("piston", "pressure_state"),
        mass_matrix=np.diag([MASS, 1.0]),
        initial_positions=np.zeros(2),
        initial_velocities=np.array([0.0, drive.initial_state()]),
        constraints={"held": Constraint("held", (1.0, 0.0))},
        phases={"push": phase},
        initial_phase="push",
        end_time=1.0,
        power_terms=lambda t, q, v, name: drive.powers(t, q, v),
        stacked_power_terms=True,
        state_coordinates=(1,),
        outputs=drive.outputs(),
    )


def _drive(**changes):
    return PneumaticDrive(_section(**changes), piston=0, pressure_state=1)


SETTINGS = SolverSettings(step_size=1e-5, spectral_radius=0.9)


@pytest.mark.parametrize("valve", [None, {"flow_law": "orifice", "discharge_area_mm2": 2.0, "air_density_kg_m3": 1.2}])
@pytest.mark.parametrize("exponent", [1.0, 1.4])
def test_both_integrators_agree_and_close_the_mechanical_and_gas_energy(valve, exponent):
    changes = {"polytropic_exponent": exponent} | ({"valve": valve} if valve else {})
    drive = _drive(**changes)
    exudyn = integrate(_model(drive), "exudyn", settings=SETTINGS)
    radau = integrate(_model(drive), "radau", rtol=1e-9, atol=1e-12, output_interval=1e-5)
    for history in (exudyn, radau):
        assert history.phases[-1].end_event == "end of stroke"  # the piston makes its stroke
        kinetic = 0.5 * MASS * history.velocities[-1, 0] ** 2
        work = history.supplied_work
        assert set(work) >= {"actuator", "actuator_spring", "actuator_seal"}
        assert work["actuator_seal"] < 0.0 and work["actuator_spring"] < 0.0
        # trapezoidal integral of the powers at 0.01 ms: 1e-5 of the work (measured below 1.3e-7)
        assert kinetic == pytest.approx(sum(work.values()), rel=1e-5)
        gas = drive.gas_energy(history)
        # the gas balance is trapezoidal too: 1e-5 of the enthalpy taken in (measured below 6e-8)
        assert abs(gas["error"]) < 1e-5 * gas["enthalpy_in"]
        assert (gas["heat_to_walls"] == 0.0) == (exponent == 1.4)
    # generalized-alpha at 0.01 ms against RADAU5 at rtol 1e-9: the stroke time, the end speed and pressure
    # (measured 5e-7 relative; second order in the step)
    assert exudyn.time[-1] == pytest.approx(radau.time[-1], rel=1e-5)
    assert exudyn.velocities[-1] == pytest.approx(radau.velocities[-1], rel=1e-5)


def test_a_blocked_piston_reaches_the_supply_force():
    """Held at rest, the chamber fills to the supply: the force is ``(p_s - p_amb) A - F_0`` on the constraint."""
    drive = _drive(valve_delay_ms=0.0, valve_opening_time_ms=0.0)
    history = integrate(_model(drive, blocked=True, end_time=0.05), "radau", rtol=1e-9, atol=1e-12)
    actuator = drive.actuator
    outputs = {series.name: series.function(history) for series in drive.outputs()}
    assert outputs["chamber_pressure"][0] == pytest.approx(actuator.ambient_pressure)
    # filled 50 ms through the laminar zone: the pressure is within 1e-6 of the supply
    assert outputs["chamber_pressure"][-1] == pytest.approx(actuator.supply_pressure, rel=1e-6)
    expected = (actuator.supply_pressure - actuator.ambient_pressure) * actuator.piston_area - actuator.spring_preload
    assert expected == pytest.approx(actuator.blocked_force)
    assert outputs["actuator_force"][-1] == pytest.approx(expected, rel=1e-5)
    assert history.multipliers["held"][-1] == pytest.approx(-expected, rel=1e-5)  # the stop takes the force
    assert abs(outputs["mass_flow"][-1]) < 1e-6 * np.max(outputs["mass_flow"])
    gas = drive.gas_energy(history)
    assert gas["pdv_work"] == 0.0
    assert gas["internal_energy_change"] == pytest.approx(gas["enthalpy_in"], rel=1e-3)


@pytest.mark.parametrize("flow_law", ["iso6358", "orifice"])
@pytest.mark.parametrize("state", [(0.004, 0.3, 2.5, 0.004), (0.002, -0.05, 6.9999, 0.006), (0.0, 0.0, 1.0, 0.001)])
def test_the_analytic_jacobian_is_the_derivative_of_the_force_and_rate(flow_law, state):
    """Choked, laminar, and at rest before the valve opens: against central differences."""
    valve = {"flow_law": "orifice", "discharge_area_mm2": 0.5, "air_density_kg_m3": 1.2}
    drive = _drive(**({"valve": valve} if flow_law == "orifice" else {}))
    x, speed, pressure_bar, t = state
    q, v = np.array([x, 0.0]), np.array([speed, pressure_bar])
    d_q, d_v = np.zeros((2, 2)), np.zeros((2, 2))
    drive.add_jacobian(t, q, v, d_q, d_v)
    for analytic, vector in ((d_q, q), (d_v, v)):
        for column in range(2):
            # steps of 1e-7 of a typical value: central differences accurate to ~1e-9 relative
            step = 1e-9 if vector is q else 1e-8
            plus, minus = vector.copy(), vector.copy()
            plus[column] += step
            minus[column] -= step
            args = (q, plus) if vector is v else (plus, v)
            args_minus = (q, minus) if vector is v else (minus, v)
            numeric = (drive.add_force(t, *args, np.zeros(2)) - drive.add_force(t, *args_minus, np.zeros(2))) / (
                2 * step
            )
            assert analytic[:, column] == pytest.approx(numeric, rel=1e-5, abs=1e-3)


def test_stacked_forces_and_powers_match_the_samples():
    drive = _drive()
    t = np.array([0.0, 0.004, 0.01])
    q = np.array([[0.0, 0.002, 0.008], [0.0, 0.0, 0.0]])
    v = np.array([[0.0, 0.2, 0.5], [1.0, 2.0, 4.0]])
    stacked = drive.add_force(t, q, v, np.zeros((2, 3)))
    powers = drive.powers(t, q, v)
    for i in range(3):
        assert stacked[:, i] == pytest.approx(drive.add_force(t[i], q[:, i], v[:, i], np.zeros(2)), rel=1e-12)
        single = drive.powers(t[i], q[:, i], v[:, i])
        for key, value in single.items():
            assert powers[key][i] == pytest.approx(value, rel=1e-12, abs=1e-12)
    assert drive.pressure(v) == pytest.approx(PRESSURE_SCALE * v[1])
    # the net force times the speed is the sum of the powers
    net = drive.force(q, v) * v[0]
    assert net == pytest.approx(sum(powers.values()), rel=1e-12, abs=1e-12)


def test_the_valve_opens_linearly_after_its_delay():
    drive = _drive()
    assert drive.valve_opening(0.001) == 0.0
    assert drive.valve_opening(0.0035) == pytest.approx(0.5)
    assert drive.valve_opening(0.01) == 1.0
    assert drive.valve_opening(np.array([0.0, 0.0035, 0.01])) == pytest.approx([0.0, 0.5, 1.0])
    instant = _drive(valve_opening_time_ms=0.0)
    assert instant.valve_opening(0.0019) == 0.0 and instant.valve_opening(0.002) == 1.0
