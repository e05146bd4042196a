"""Assembly patch tests: tensor route vs element route, symmetry, exact integrals of simple fields."""
import numpy as np
import pytest

from fullmodels.fem import assembly as A
from fullmodels.fem.mesh import BoxMesh

MESHES = [
    BoxMesh((1.0, 2.0, 1.5), (3, 2, 4), periodic=(True, False, False)),
    BoxMesh((1.0, 1.0, 1.0), (2, 3, 2), periodic=(False, False, False), origin=(-0.5, 0.2, 1.0)),
    BoxMesh((1.2, 0.8, 1.0), (2, 2, 3), periodic=(True, True, True)),
]


@pytest.mark.parametrize("mesh", MESHES)
def test_tensor_route_matches_element_route(mesh):
    K = A.tensor_laplacian(mesh, restrict=False)
    assert abs(K - A.assemble_bilinear(mesh, A.laplace_form, chunk=5)).max() < 1e-12
    M = A.tensor_mass(mesh, restrict=False)
    assert abs(M - A.assemble_bilinear(mesh, A.mass_form)).max() < 1e-14
    Mp = A.tensor_pressure_mass(mesh)
    assert abs(Mp - A.assemble_bilinear(mesh, A.pressure_mass_form, "pressure", "pressure")).max() < 1e-14
    for d, B in enumerate(A.tensor_divergence(mesh, restrict=False)):
        Bg = A.assemble_bilinear(mesh, A.divergence_form(d), rows="pressure")
        assert abs(B - Bg).max() < 1e-13
    # the numba Kronecker kernel claims sorted column indices: check it
    S = K.copy()
    S.sort_indices()
    assert np.array_equal(S.indices, K.indices)


@pytest.mark.parametrize("mesh", MESHES)
def test_restricted_matrices_are_submatrices(mesh):
    free = mesh.free_nodes()
    assert not mesh.wall_nodes()[free].any()
    K = A.tensor_laplacian(mesh, restrict=False)
    Kf = A.tensor_laplacian(mesh, restrict=True)
    assert abs(K[free][:, free] - Kf).max() < 1e-14
    B = A.tensor_divergence(mesh, restrict=False)
    Bf = A.tensor_divergence(mesh, restrict=True)
    for d in range(3):
        assert abs(B[d][:, free] - Bf[d]).max() < 1e-14


@pytest.mark.parametrize("mesh", MESHES)
def test_laplacian_symmetric_and_energy_of_linear_fields(mesh):
    K = A.tensor_laplacian(mesh, restrict=False)
    assert abs(K - K.T).max() < 1e-13
    one = np.ones(mesh.n_nodes)
    assert np.abs(K @ one).max() < 1e-11          # constants are in the kernel
    if not any(mesh.periodic):                    # a linear field x is not periodic
        x = mesh.node_coordinates()
        g = np.array([1.0, -2.0, 0.5])
        u = x @ g
        # int |grad u|^2 = |g|^2 V
        assert np.isclose(u @ (K @ u), g @ g * mesh.volume, rtol=1e-12)


@pytest.mark.parametrize("mesh", MESHES)
def test_mass_matrices_integrate_volume(mesh):
    V = mesh.volume
    M = A.tensor_mass(mesh, restrict=False)
    assert np.isclose(M.sum(), V, rtol=1e-13)
    assert np.isclose(A.tensor_pressure_mass(mesh).sum(), V, rtol=1e-13)
    w = A.node_weights(mesh)
    assert np.isclose(w.sum(), V, rtol=1e-13) and w.min() > 0
    assert np.isclose(A.vertex_weights(mesh).sum(), V, rtol=1e-13)
    _, wq = mesh.element_quadrature()
    assert np.isclose(wq.sum(), V, rtol=1e-13)


def test_divergence_of_linear_field():
    mesh = MESHES[1]
    x = mesh.node_coordinates()
    G = np.array([[1.0, 2.0, -1.0], [0.5, -3.0, 2.0], [1.5, 0.2, 0.7]])
    u = x @ G.T                                    # u_i = G_ij x_j, div u = trace G
    B = A.tensor_divergence(mesh, restrict=False)
    Bu = sum(B[d] @ u[:, d] for d in range(3))
    expected = -np.trace(G) * A.vertex_weights(mesh)  # B u = -int psi_k div u
    assert np.allclose(Bu, expected, rtol=1e-12, atol=1e-14)
    # a divergence-free linear field (trace 0) gives B u = 0
    G0 = G - np.trace(G) / 3 * np.eye(3)
    u0 = x @ G0.T
    assert np.abs(sum(B[d] @ u0[:, d] for d in range(3))).max() < 1e-13


def test_load_from_quadrature_constant_force():
    mesh = MESHES[0]
    pts, w = mesh.element_quadrature()
    f = np.array([1.0, -2.0, 3.0])
    b = A.load_from_quadrature(mesh, np.broadcast_to(f, pts.shape))
    assert np.allclose(b, A.node_weights(mesh)[:, None] * f[None, :], rtol=1e-12, atol=1e-15)
    with pytest.raises(ValueError, match="shape"):
        A.load_from_quadrature(mesh, np.zeros((3, 3)))
