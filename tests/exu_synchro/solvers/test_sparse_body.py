"""The body's matrices as Exudyn's sparse triplets: the same motion as the dense matrices, to round-off.

A chain of 20 unit masses on springs (tri-diagonal stiffness, a tenth of the entries non-zero) is
stored as triplets; with a Python force and its Jacobian on the body, the Jacobian callback must then
hand Exudyn triplets too (Exudyn refuses a dense block for a sparse body). Its end state must be the
dense body's to 1e-9 relative: the two differ only in the order of the sums.
"""

import numpy as np
import pytest

from exu_synchro.models.phases import Event, Phase, PhaseModel
from exu_synchro.solvers import integrate
from exu_synchro.solvers.exudyn_adapter import items as adapter

MASSES = 20
SPRING = 1.0e4  # N/m: the chain's highest mode at 2 sqrt(k/m) = 200 rad/s, 30 steps a period at the default step
CUBIC = 1.0e8  # N/m^3 on the last mass: the Python law


def _chain(with_law: bool) -> PhaseModel:
    stiffness = 2.0 * SPRING * np.eye(MASSES) - SPRING * (np.eye(MASSES, k=1) + np.eye(MASSES, k=-1))
    stiffness[-1, -1] = SPRING

    def force(t, q, v):
        load = np.zeros(MASSES)
        load[-1] = -CUBIC * q[-1] ** 3
        return load

    def jacobian(t, q, v):
        d_q = np.zeros((MASSES, MASSES))
        d_q[-1, -1] = -3.0 * CUBIC * q[-1] ** 2
        return d_q, np.zeros((MASSES, MASSES))

    phase = Phase(
        "swing",
        (),
        force if with_law else None,
        (Event("time up", lambda s: s.t - 0.05, None),),
        jacobian=jacobian if with_law else None,
    )
    initial = np.linspace(0.0, 0.01, MASSES)
    return PhaseModel(
        [f"x{i}" for i in range(MASSES)],
        np.eye(MASSES),
        initial,
        np.zeros(MASSES),
        {},
        {"swing": phase},
        "swing",
        0.1,
        stiffness_matrix=stiffness,
        damping_matrix=1e-3 * stiffness,
    )


def _end_state(with_law: bool, sparse: bool, monkeypatch) -> np.ndarray:
    monkeypatch.setattr(adapter, "SPARSE_BODY_SIZE", MASSES if sparse else MASSES + 1)
    history = integrate(_chain(with_law), "exudyn")
    assert history.time[-1] == pytest.approx(0.05)
    return np.concatenate((history.positions[-1], history.velocities[-1]))


@pytest.mark.parametrize("with_law", [False, True], ids=["linear", "python_law"])
def test_a_sparse_body_moves_as_the_dense_one(with_law, monkeypatch):
    tridiagonal = np.eye(MASSES) + np.eye(MASSES, k=1) + np.eye(MASSES, k=-1)
    assert adapter.is_sparse((np.eye(MASSES), tridiagonal, tridiagonal))
    assert not adapter.is_sparse((np.eye(5),) * 3)  # a synchronizer's five coordinates stay dense
    dense = _end_state(with_law, False, monkeypatch)
    sparse = _end_state(with_law, True, monkeypatch)
    assert np.abs(dense).max() > 1e-3  # the chain still swings at the end
    np.testing.assert_allclose(sparse, dense, rtol=1e-9, atol=1e-12 * np.abs(dense).max())
