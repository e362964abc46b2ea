"""The result of a Harpoon-Shift run: the seed's stages, engagement duration, torques, vibration, energy.

The phases are reported as the seed's stages 1-7 (consecutive engine phases
of one stage merged, :data:`~exu_synchro.models.harpoon_shift.REPORTED_STAGE`).
Metrics besides the common keys of every result:

* ``engaged``: the run reached lock-up (stage 7); else ``end_stage`` is the
  stage where the relative speed reversed (the guide ring never opened);
* ``engagement_duration``: time to lock-up [s] (None when not engaged); the
  common ``synchronization_time`` is the same instant (the end of the run when
  not engaged: check ``engaged``);
* ``friction_work``: this concept has no friction cone; the key holds the
  work dissipated by its contacts (IMPACT damping, chamfer and face friction,
  the plastic switches) and its dampers (couplings, bearings, springs,
  cylinder seal) [J];
* ``peak_coupling_torque``: largest ``|T|`` of coupling 2 (the input shaft of
  the seed's Figs. 14, 16-18) [N m]; ``vibration_stage_4_5`` and
  ``vibration_locked``: frequency [Hz] (from the mean crossings; None with
  fewer than two periods) and peak-to-peak [N m] of that torque;
* ``energy_criterion``: the ideal smallest speed difference that opens the
  guide ring (seed eqs. 1-3, :mod:`~exu_synchro.physics.torque_spring`) for
  this case's springs and inertias, and the same with the face friction
  over the opening angle.
"""

from __future__ import annotations

import math

import numpy as np

from ..models.harpoon_shift import REPORTED_STAGE
from ..physics.torque_spring import (
    minimum_engagement_speed,
    minimum_engagement_speed_with_friction,
    reduced_inertia,
)
from ..solvers.history import RawHistory
from ..units import RPM_PER_RAD_S
from .energy import energy_balance_error, kinetic_energy_change
from .result import ShiftResult, reported_series

__all__ = ["harpoon_shift_result", "oscillation", "DISSIPATIVE_TERMS"]

#: the named works that are dissipation (negative) in a Harpoon-Shift run
DISSIPATIVE_TERMS = (
    "chamfer_friction",
    "face_friction",
    "ring_contact_damping",
    "groove_contact_damping",
    "linear_damping",
    "actuator_seal",
)


def oscillation(time, values) -> dict:
    """``{"frequency_Hz", "peak_to_peak"}`` of a signal: frequency from its upward crossings of the linear trend.

    The frequency is None with fewer than three crossings (less than two periods).
    """
    time, values = np.asarray(time, float), np.asarray(values, float)
    if time.size < 4:
        return {"frequency_Hz": None, "peak_to_peak": 0.0 if time.size == 0 else float(np.ptp(values))}
    residual = values - np.polyval(np.polyfit(time, values, 1), time)
    upward = np.flatnonzero((residual[:-1] < 0.0) & (residual[1:] >= 0.0))
    # the crossing times, interpolated between the samples
    crossings = time[upward] - residual[upward] * (time[upward + 1] - time[upward]) / (
        residual[upward + 1] - residual[upward]
    )
    frequency = (crossings.size - 1) / (crossings[-1] - crossings[0]) if crossings.size >= 3 else None
    return {"frequency_Hz": frequency, "peak_to_peak": float(np.ptp(values))}


def _window(result_time, series, stages, names) -> dict:
    inside = np.isin(stages, names)
    return oscillation(result_time[inside], series[inside])


def energy_criterion(case) -> dict:
    """The ideal minimum engagement speed of seed eqs. 1-3 for the case (rpm) and its parts."""
    drivetrain = case.drivetrain
    gear_side = drivetrain.dog_gear_inertia + drivetrain.motor_1_total_inertia
    sleeve_side = drivetrain.sleeve_inertia + drivetrain.equivalent_inertia
    inertia = reduced_inertia(gear_side, sleeve_side)
    rate = case.torque_springs.torsional_rate
    angle, geometry = case.geometry.opening_angle, case.geometry
    # the prong pressed on the dog gear's face by the cylinder's full (blocked) force
    friction = geometry.face_friction * case.actuator.blocked_force * geometry.contact_radius
    return {
        "spring_rate_Nm_rad": rate,
        "opening_angle_deg": math.degrees(angle),
        "inertia_kgm2": inertia,
        "face_friction_torque_Nm": friction,
        "minimum_speed_difference_rpm": minimum_engagement_speed(rate, angle, inertia) * RPM_PER_RAD_S,
        "minimum_speed_difference_with_friction_rpm": minimum_engagement_speed_with_friction(
            rate, angle, inertia, friction
        )
        * RPM_PER_RAD_S,
    }


def harpoon_shift_result(case, model, history: RawHistory) -> ShiftResult:
    """Named series and metrics of a Harpoon-Shift run."""
    t = history.time
    run = reported_series(model, history)
    series, stages = run.series, run.phases
    works = history.supplied_work
    locked = [p for p in history.phases if REPORTED_STAGE[p.name] == "7"]
    engaged = bool(locked)
    end = float(history.phases[-1].end)
    lockup = float(locked[0].start) if engaged else None
    durations: dict[str, float] = {}
    for stage in stages:
        durations[stage.name] = durations.get(stage.name, 0.0) + stage.duration * 1e3
    torque = series["coupling_2_torque"]
    at_ring = [event for event in history.events if "prong_angle_at_ring_deg" in event]
    dissipated = -sum(works.get(name, 0.0) for name in DISSIPATIVE_TERMS) + history.impulsive_energy_loss
    metrics = {
        "engaged": engaged,
        "end_stage": stages[-1].name,
        "end_event": stages[-1].end_event,
        "engagement_duration": lockup,
        "synchronization_time": lockup if engaged else end,
        "shift_time": end,
        "phase_durations_ms": durations,
        "peak_shift_force": float(series["actuator_force"].max()),
        "peak_coupling_torque": float(np.abs(torque).max()),
        "peak_spring_torque": float(np.abs(series["spring_torque"]).max()),
        "peak_spring_compression_rate": float(series["spring_compression_rate"].max()),
        "vibration_stage_4_5": _window(t, torque, series["phase"], ("4", "5")),
        "vibration_locked": _window(t, torque, series["phase"], ("7",)),
        "friction_work": float(dissipated),
        "impulsive_loss": float(history.impulsive_energy_loss),
        "energy_balance_error": energy_balance_error(model, history),
        "kinetic_energy_change": kinetic_energy_change(model, history),
        "supplied_work": {key: float(value) for key, value in works.items()},
        "alignment_deg": math.degrees(model.value("alignment")),
        "alignment_seed": int(case.initial.alignment_seed) if case.initial.alignment == "random" else None,
        "prong_angle_at_ring_deg": float(at_ring[0]["prong_angle_at_ring_deg"]) if at_ring else None,
        "energy_criterion": energy_criterion(case),
        "wall_time": float(history.wall_time),
        "steps": int(history.steps),
    }
    return ShiftResult(
        case, history.integrator, t, series, run.units, stages, metrics, history, tuple(model.coordinate_names)
    )
