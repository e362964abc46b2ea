"""Case -> phase model: the plain descriptions the solvers consume.

:data:`BUILDERS` maps a case kind to its builder, imported when a case of
that kind is first built (:class:`~exu_synchro.lazy.LazyRegistry`: a run of one
kind does not import the models of the others); a gearshift's synchronizer
fidelity is chosen from :data:`exu_synchro.models.gearshift.FIDELITIES`.
"""

from ..lazy import LazyRegistry
from .phases import PhaseModel

__all__ = ["BUILDERS", "build_model", "PhaseModel"]

#: case kind -> function(case) -> PhaseModel
BUILDERS = LazyRegistry(
    __package__,
    {
        "synchronizer": "synchronizer:build_synchronizer_model",
        "gearshift": "gearshift:build_gearshift_model",
        "harpoon_shift": "harpoon_shift:build_harpoon_shift_model",
        "self_energizing": "self_energizing:build_self_energizing_model",
    },
)


def build_model(case) -> PhaseModel:
    """The phase model of a validated case of a kind that can be simulated."""
    if case.kind not in BUILDERS:
        raise ValueError(f"case kind {case.kind!r} cannot be simulated (kinds: {sorted(BUILDERS)})")
    return BUILDERS[case.kind](case)
