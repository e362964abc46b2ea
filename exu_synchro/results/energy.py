"""The energy balance of a run: the one definition of its relative error.

Over a run, the change of kinetic energy ``T`` (of the mechanical
coordinates: a model's state coordinates, such as a chamber pressure, hold
none, :attr:`~exu_synchro.models.phases.PhaseModel.energy_mass_matrix`) and of the elastic energy of
the linear parts ``V`` must equal the work of every named source (applied
forces, guide contacts, damping, constraints; dissipation counts negative)
minus the kinetic energy the impulsive switches removed::

    residual = (T_end - T_0) + (V_end - V_0) - sum(W_i) + E_impulsive

The relative error divides by the energy throughput, ``sum |W_i| +
|E_impulsive|``: every flow in or out counts once, so a run whose input is
all dissipated is not judged against a near-zero net change. A run without
any flow has error 0.

Phase by phase, the residual of each integral of the powers (the samples of
one phase between two velocity jumps) is its own change of ``T + V`` minus
its work; what the jumps leave (their kinetic energy change against the
loss booked for them) is the rest. :func:`largest_phase_residual` names the
phase where a balance that does not close opened.
"""

from __future__ import annotations

from collections.abc import Mapping

__all__ = [
    "energy_residual",
    "energy_balance_error",
    "kinetic_energy_change",
    "phase_residuals",
    "largest_phase_residual",
]


def _mechanical_energy(model, history, sample: int) -> float:
    """``T + V`` [J] of the linear parts at one sample."""
    q, v = history.positions[sample], history.velocities[sample]
    return float(0.5 * v @ model.energy_mass_matrix @ v + 0.5 * q @ model.stiffness_matrix @ q)


def energy_residual(model, history) -> float:
    """The residual [J] of the energy balance of ``history`` (a run of ``model``)."""
    works: Mapping[str, float] = history.supplied_work
    change = _mechanical_energy(model, history, -1) - _mechanical_energy(model, history, 0)
    return change - sum(works.values()) + history.impulsive_energy_loss


def phase_residuals(model, history) -> dict[int, float]:
    """``{phase record index: residual [J]}`` of the integrals of the powers, and ``-1``: the jumps' rest.

    The values add up to :func:`energy_residual`.
    """
    residuals: dict[int, float] = {}
    for segment in history.work_segments:
        change = _mechanical_energy(model, history, segment.stop - 1) - _mechanical_energy(
            model, history, segment.start
        )
        residuals[segment.record] = residuals.get(segment.record, 0.0) + change - segment.work
    residuals[-1] = energy_residual(model, history) - sum(residuals.values())
    return residuals


def largest_phase_residual(model, history) -> tuple[str, float, float]:
    """``(where, time [s], residual [J])`` of the largest share of the residual.

    ``where`` names the phase (engine phase name), or ``"the phase switches"``
    when the velocity jumps left the largest rest; ``time`` is the phase's
    start (the end of the run for the switches).
    """
    record, residual = max(phase_residuals(model, history).items(), key=lambda item: abs(item[1]))
    if record < 0:
        return "the phase switches", float(history.time[-1]), residual
    phase = history.phases[record]
    return phase.name, float(phase.start), residual


def energy_balance_error(model, history) -> float:
    """``|residual| / throughput`` (module docstring); 0 for a run without energy flow."""
    throughput = sum(abs(w) for w in history.supplied_work.values()) + abs(history.impulsive_energy_loss)
    return float(abs(energy_residual(model, history)) / throughput) if throughput > 0 else 0.0


def kinetic_energy_change(model, history) -> float:
    """``T_end - T_0`` [J]."""
    v, mass = history.velocities, model.energy_mass_matrix
    return float(0.5 * v[-1] @ mass @ v[-1] - 0.5 * v[0] @ mass @ v[0])
