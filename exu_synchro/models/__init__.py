"""Case -> phase model: the plain descriptions the solvers consume.

:data:`BUILDERS` maps a case kind to its builder; a gearshift's synchronizer
fidelity is chosen from :data:`exu_synchro.models.gearshift.FIDELITIES`.
"""

from .gearshift import FIDELITIES, build_gearshift_model
from .harpoon_shift import build_harpoon_shift_model
from .phases import PhaseModel
from .self_energizing import build_self_energizing_model
from .synchronizer import build_synchronizer_model

__all__ = ["BUILDERS", "FIDELITIES", "build_model", "PhaseModel"]

#: case kind -> function(case) -> PhaseModel
BUILDERS = {
    "synchronizer": build_synchronizer_model,
    "gearshift": build_gearshift_model,
    "harpoon_shift": build_harpoon_shift_model,
    "self_energizing": build_self_energizing_model,
}


def build_model(case) -> PhaseModel:
    """The phase model of a validated case of a kind that can be simulated."""
    if case.kind not in BUILDERS:
        raise ValueError(f"case kind {case.kind!r} cannot be simulated (kinds: {sorted(BUILDERS)})")
    return BUILDERS[case.kind](case)
