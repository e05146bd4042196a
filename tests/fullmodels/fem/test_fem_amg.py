"""Block V-cycle: a convergent stationary iteration on the Q2 Laplacian for every hierarchy route."""
import numpy as np
import pytest

from fullmodels.fem import assembly as A
from fullmodels.fem.amg import BlockVCycle, lattice_aggregation
from fullmodels.fem.mesh import BoxMesh

MESH = BoxMesh((1.0, 1.0, 1.0), (10, 10, 10), periodic=(True, False, False))


@pytest.mark.parametrize("route", ["lattice", "lattice-truncated", "pyamg"])
def test_vcycle_iteration_converges_on_three_columns(route):
    K = A.tensor_laplacian(MESH)
    if route == "lattice":
        M = BlockVCycle(K, aggregates=lattice_aggregation(MESH), omega=1.3)
    elif route == "lattice-truncated":    # the rest of the hierarchy by standard aggregation
        M = BlockVCycle(K, aggregates=lattice_aggregation(MESH)[:1], max_coarse=50)
        assert M.levels[-1]["A"].shape[0] <= 50
    else:
        M = BlockVCycle(K)
    assert M.n_levels >= 2
    rng = np.random.default_rng(4)
    b = rng.standard_normal((K.shape[0], 3))
    x = np.zeros_like(b)
    r0 = np.linalg.norm(b, axis=0)
    for _ in range(12):
        x += M(b - K @ x)
    red = np.linalg.norm(b - K @ x, axis=0) / r0
    # measured ~1e-4..1e-6 after 12 cycles; a broken hierarchy or smoother stalls near 1
    assert np.all(red < 1e-2), red
    # the columns are independent: one column alone gives the same result
    y = np.zeros(K.shape[0])
    for _ in range(12):
        y += M(b[:, 1] - K @ y)
    assert np.allclose(y, x[:, 1], rtol=1e-10, atol=1e-12)


def test_bad_vcycle_options():
    K = A.tensor_laplacian(BoxMesh((1, 1, 1), (2, 2, 2)))
    with pytest.raises(ValueError, match="omega"):
        BlockVCycle(K, omega=2.0)
    with pytest.raises(ValueError, match="sweeps"):
        BlockVCycle(K, sweeps=0)
    with pytest.raises(ValueError, match="block"):
        lattice_aggregation(MESH, block=0)
