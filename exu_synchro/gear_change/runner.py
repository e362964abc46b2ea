"""A whole gear change as a chain of strokes: the old sleeve out, then the new one in (seed 003).

For each change ``a -> b`` of a :class:`~exu_synchro.cases.gear_change.GearChangeCase`
the drum gives two strokes (:meth:`cam_fem.barrel_cam.Drum.strokes`):

1. the disengaging stroke of the old groove
   (:func:`~exu_synchro.models.disengagement.build_disengagement_model`):
   from the start of its rise, ``lead`` after the clutch command, to the start
   of the next rise (the neutral dwell, and the hand-over when the sleeve changes);
2. the engaging stroke of the new groove: today's engagement model
   (:func:`~exu_synchro.models.gearshift.build_gearshift_model`) of the
   stroke's gearshift case, unchanged, started where the first stroke ended.

Why two stages are exact: while one groove rises every other groove dwells
(the drum refuses anything else), so the other pins have no imposed motion
and their subsystems are decoupled from the moving one; the gears and shafts
of the two sleeves are coupled only through the vehicle, whose speed is held.
When the same sleeve continues (1->2: out of first, through neutral, into
second) its state is handed over (pin and sleeve, translated to the new
stroke's origin); when the sleeve changes, the new one starts at rest in
neutral and the old one stays in its detent. The clutch ramps
(:class:`~exu_synchro.physics.clutch.ClutchRamp`) add their times to the
timeline. Each stroke is integrated with the chosen integrator; the energy
balance of the change adds the strokes' residuals and throughputs.
"""

from __future__ import annotations

import dataclasses
import time as clock

import numpy as np

from ..models.disengagement import DisengagementStage, build_disengagement_model, flank_outputs
from ..models.gearshift import build_gearshift_model, gearshift_parts
from ..physics.clutch import ClutchRamp
from ..physics.gearbox import Gearbox
from ..results import RESULTS
from ..results.energy import energy_residual
from ..simulation import integrator_options
from ..solvers import SimulationError, integrate
from .result import ChangeRun, GearChangeResult, Stroke

__all__ = ["run_gear_change", "disengagement_stage", "handed_over_state"]


def disengagement_stage(case, old_gear: int, out_stroke, in_stroke) -> DisengagementStage:
    """The data of the disengaging stroke of a change (times from its rise start)."""
    speed = case.drum.speed
    lift = out_stroke.law.lift_total
    return DisengagementStage(
        clutch=ClutchRamp(case.clutch.engine_torque, case.clutch.opening_time, case.clutch.closing_time),
        lead=case.clutch.cam_start + out_stroke.dwell_before / speed,
        gear_ratio=Gearbox.seed003().ratio(old_gear),
        mean_diameter=2.0 * case.dog_teeth.impact_radius,
        back_taper_angle=case.back_taper.angle,
        flank_friction=case.back_taper.flank_friction,
        flank_length=case.loaded_flank_length(lift),
        neutral=lift,
        detent_force=case.detent.peak_force,
        detent_half_width=case.detent.half_width,
        end_time=(out_stroke.law.rise_angle + in_stroke.dwell_before) / speed,
    )


def handed_over_state(model, history, translation: float, sign: float):
    """``(q, v)`` of the first ``model.size`` coordinates of the next stroke's model from the end of ``history``.

    The pin ``w`` DOFs and the sleeve are translated by ``-translation`` (the
    old stroke's neutral is the new stroke's origin) and every coordinate
    mirrored by ``sign`` (the new stroke's local axis against the old one's);
    coordinates the old model lacks (the gear) keep the new model's values.
    """
    names = list(model.coordinate_names)
    q, v = np.array(history.positions[-1]), np.array(history.velocities[-1])
    translated = [
        i for i, name in enumerate(names) if name == "x_s" or (name.startswith("pin_") and int(name[4:]) % 2 == 0)
    ]
    q[translated] -= translation
    return sign * q, sign * v


def _integrate(model, stroke_case, integrator: str, options: dict, step_size: float | None, label: str):
    options = integrator_options(stroke_case, integrator, **options)
    if integrator == "exudyn" and step_size is not None:
        options["settings"] = dataclasses.replace(options["settings"], step_size=step_size)
    try:
        return integrate(model, integrator, **options)
    except SimulationError as error:
        raise SimulationError(f"{label} {error.phase}", error.time, error.cause) from error


def _run_change(case, index: int, integrator: str, options: dict) -> ChangeRun:
    old, new = case.changes[index]
    out_stroke, in_stroke = case.drum.drum.strokes(old, new)
    out_case, in_case = case.stroke_case(index, out_stroke), case.stroke_case(index, in_stroke)
    stage = disengagement_stage(case, old, out_stroke, in_stroke)
    out_model = build_disengagement_model(out_case, stage)
    out_history = _integrate(
        out_model, out_case, integrator, options, case.disengagement.step_size, f"{old}->{new} out of gear {old}:"
    )
    in_model = build_gearshift_model(in_case)
    in_model.outputs = tuple(in_model.outputs) + flank_outputs(gearshift_parts(in_case))
    if in_stroke.groove == out_stroke.groove:
        sign = in_stroke.direction / out_stroke.direction
        handed = handed_over_state(out_model, out_history, stage.neutral, sign)
        in_model.initial_positions[: out_model.size] = handed[0]
        in_model.initial_velocities[: out_model.size] = handed[1]
    in_history = _integrate(in_model, in_case, integrator, options, None, f"{old}->{new} into gear {new}:")
    engagement = RESULTS["gearshift"](in_case, in_model, in_history)
    names = [groove.name for groove in case.drum.grooves]
    return ChangeRun(
        old,
        new,
        stage,
        Stroke(out_stroke, names[out_stroke.groove], out_case, out_model, out_history, start=stage.lead),
        Stroke(in_stroke, names[in_stroke.groove], in_case, in_model, in_history, start=stage.lead + stage.end_time),
        engagement,
    )


def run_gear_change(case, integrator: str = "exudyn", **options) -> GearChangeResult:
    """Run every change of a validated gear-change case and return its :class:`GearChangeResult`.

    Raises
    ------
    SimulationError
        If a stroke fails (named ``a->b out of gear a`` or ``a->b into gear b``)
        or the energy balance of a change does not close within
        ``simulation.energy_balance_tolerance``.
    """
    started = clock.perf_counter()
    runs = [_run_change(case, index, integrator, options) for index in range(len(case.changes))]
    result = GearChangeResult(case, integrator, runs, clock.perf_counter() - started)
    tolerance = case.simulation.energy_balance_tolerance
    for run in runs:
        error = run.energy_balance_error
        if error > tolerance:
            raise SimulationError(
                f"{run.label}",
                0.0,
                f"the energy balance of the change does not close: {error:.2e} > {tolerance:g} (stroke residuals "
                f"{[energy_residual(s.model, s.history) for s in run.strokes]} J)",
            )
    return result
