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
balance of the change adds the strokes' residuals and throughputs, and the
stroke holding the larger residual is refined until it closes
(:func:`_balanced_change`).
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
from ..simulation import MAX_STEP_HALVINGS, integrator_options, reference_tolerances, refined_options
from ..solvers import SimulationError, integrate
from .result import ChangeRun, GearChangeResult, Stroke

__all__ = [
    "run_gear_change",
    "disengagement_stage",
    "handed_over_state",
    "handed_over_steps",
    "stroke_options",
    "disengagement_steps",
]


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


def disengagement_steps(case) -> dict:
    """The steps of the disengaging strokes of a gear-change case (:func:`stroke_options`' ``steps``)."""
    return {"step_size": case.disengagement.step_size, "contact_step_size": case.disengagement.contact_step_size}


def handed_over_steps(case, in_case, in_model) -> dict | None:
    """The steps of an engaging stroke that continues the sleeve of the disengaging one (``None``: its case's).

    The pin still rattles in its backlash when it is handed over: its strikes are stepped at the
    disengaging strokes' contact step while the sleeve flies free to the ring (the stroke's first reported
    phase, seed 003's phase I). From the ring contact on the pin carries the fork's force and the stroke is
    stepped as a fresh engagement is (measured on the 1->6 run against the contact step in every phase:
    times and peak forces within 2.1e-4, 13-15 % fewer steps, the run 4 % faster; docs/barrel_cam.md,
    section 4). A case with a contact step of its own (a constant-speed groove strikes the pin at its rise
    ends) keeps it in every phase.
    """
    contact_step_size = case.disengagement.contact_step_size
    if contact_step_size is None:
        return None
    own = in_case.simulation.contact_step_size
    steps = {
        "step_size": in_case.simulation.step_size,
        "contact_step_size": contact_step_size if own is None else min(own, contact_step_size),
    }
    if own is None:
        free_push = in_model.report_phase(in_model.initial_phase)
        steps["contact_step_phases"] = tuple(
            name for name in in_model.phases if in_model.report_phase(name) == free_push
        )
    return steps


def stroke_options(stroke_case, integrator: str, options: dict, steps: dict | None) -> dict:
    """The integrator options of one stroke: its case's, with the settings ``steps`` (``step_size``,
    ``contact_step_size`` [s], optionally ``contact_step_phases``) for Exudyn; ``None``: the case's own steps."""
    options = integrator_options(stroke_case, integrator, **options)
    if integrator == "exudyn" and steps is not None:
        options["settings"] = dataclasses.replace(options["settings"], **steps)
    return options


def _integrate(model, stroke_case, integrator: str, options: dict, steps: dict | None, halvings: int, label: str):
    """Integrate one stroke (:func:`stroke_options`); a failure names the stroke (``label``)."""
    options = stroke_options(stroke_case, integrator, options, steps)
    try:
        return integrate(model, integrator, **refined_options(integrator, options, halvings))
    except SimulationError as error:
        raise SimulationError(f"{label} {error.phase}", error.time, error.cause) from error


def _disengage(case, index: int, integrator: str, options: dict, halvings: int):
    """The disengaging stroke of change ``index``: ``(drum strokes, stage, Stroke)``."""
    old, new = case.changes[index]
    out_stroke, in_stroke = case.drum.drum.strokes(old, new)
    out_case = case.stroke_case(index, out_stroke)
    stage = disengagement_stage(case, old, out_stroke, in_stroke)
    out_model = build_disengagement_model(out_case, stage)
    if integrator == "radau":
        # the unloaded pin strikes its flanks for ~11 us, far below RADAU5's output interval (0.1 ms): every
        # accepted step is kept, or the peak pin force misses the strikes (measured: 223 N against 272.5 N), and
        # the pin's velocities are tracked at the tolerance scaled with the rest (reference_tolerances)
        defaults = reference_tolerances(out_case, measured_velocity_atol=False)
        options = {"record_steps": True, "velocity_atol": defaults["velocity_atol"], **options}
    label = f"{old}->{new} out of gear {old}:"
    out_history = _integrate(out_model, out_case, integrator, options, disengagement_steps(case), halvings, label)
    names = [groove.name for groove in case.drum.grooves]
    out = Stroke(out_stroke, names[out_stroke.groove], out_case, out_model, out_history, start=stage.lead)
    return (out_stroke, in_stroke), stage, out


def _engage(case, index: int, integrator: str, options: dict, halvings: int, disengaged) -> ChangeRun:
    """The engaging stroke of change ``index`` after its disengaging stroke (the state handed over on one sleeve)."""
    old, new = case.changes[index]
    (out_stroke, in_stroke), stage, out = disengaged
    in_case = case.stroke_case(index, in_stroke)
    in_parts = gearshift_parts(in_case)
    in_model = build_gearshift_model(in_case, in_parts)
    in_model.outputs = tuple(in_model.outputs) + flank_outputs(in_parts)
    steps = None
    if in_stroke.groove == out_stroke.groove:
        sign = in_stroke.direction / out_stroke.direction
        handed = handed_over_state(out.model, out.history, stage.neutral, sign)
        in_model.initial_positions[: out.model.size] = handed[0]
        in_model.initial_velocities[: out.model.size] = handed[1]
        steps = handed_over_steps(case, in_case, in_model)
    label = f"{old}->{new} into gear {new}:"
    in_history = _integrate(in_model, in_case, integrator, options, steps, halvings, label)
    names = [groove.name for groove in case.drum.grooves]
    into = Stroke(in_stroke, names[in_stroke.groove], in_case, in_model, in_history, start=stage.lead + stage.end_time)
    # the stroke has evaluated the model's series: the engagement's result takes them
    engagement = RESULTS["gearshift"](in_case, in_model, in_history, evaluated=into.series)
    return ChangeRun(old, new, stage, out, into, engagement)


def _balanced_change(case, index: int, integrator: str, options: dict) -> ChangeRun:
    """Change ``index``, its strokes refined until the energy balance of the change closes.

    As :func:`~exu_synchro.simulation.simulate` does for a single run, at most
    :data:`~exu_synchro.simulation.MAX_STEP_HALVINGS` times; each refinement
    halves the step (RADAU5: the tolerances) of the stroke holding the larger
    share of the residual. A pin still rattling when the sleeve is handed over
    (1->2) can open the engaging stroke's balance at its step; the
    disengaging stroke, which resolves the rattle, is then kept.
    """
    tolerance = case.simulation.energy_balance_tolerance
    halvings = {"out": 0, "in": 0}
    disengaged = _disengage(case, index, integrator, options, 0)
    while True:
        run = _engage(case, index, integrator, options, halvings["in"], disengaged)
        residuals = [energy_residual(stroke.model, stroke.history) for stroke in run.strokes]
        error = run.energy_balance_error
        if error <= tolerance:
            return run
        if sum(halvings.values()) == MAX_STEP_HALVINGS:
            raise SimulationError(
                f"{run.label}",
                0.0,
                f"the energy balance of the change does not close: {error:.2e} > {tolerance:g} with the strokes' "
                f"steps halved {halvings['out']} (out) and {halvings['in']} (in) times (stroke residuals "
                f"{[float(residual) for residual in residuals]} J)",
            )
        if abs(residuals[0]) >= abs(residuals[1]):
            halvings["out"] += 1
            disengaged = _disengage(case, index, integrator, options, halvings["out"])
        else:
            halvings["in"] += 1


def run_gear_change(case, integrator: str = "exudyn", **options) -> GearChangeResult:
    """Run every change of a validated gear-change case and return its :class:`GearChangeResult`.

    Raises
    ------
    SimulationError
        If a stroke fails (named ``a->b out of gear a`` or ``a->b into gear b``)
        or the energy balance of a change does not close within
        ``simulation.energy_balance_tolerance`` after the refinements of
        :func:`_balanced_change`.
    """
    started = clock.perf_counter()
    runs = [_balanced_change(case, index, integrator, options) for index in range(len(case.changes))]
    return GearChangeResult(case, integrator, runs, clock.perf_counter() - started)
