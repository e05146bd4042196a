"""Point evaluation, gradients, fluxes, averages and VTU export."""
import numpy as np
import pytest

from fullmodels.fem import BoxMesh, fields
from fullmodels.fem.export import write_vtu


def _quadratic(x):
    return np.stack([x[:, 1] * (1 - x[:, 1]) * x[:, 2] + 0.5, x[:, 0] ** 2 - x[:, 2], x[:, 0] * x[:, 1]], 1)


def _quadratic_grad(x):
    X, Y, Z = x[:, 0], x[:, 1], x[:, 2]
    G = np.zeros((x.shape[0], 3, 3))
    G[:, 0, 1] = (1 - 2 * Y) * Z
    G[:, 0, 2] = Y * (1 - Y)
    G[:, 1, 0] = 2 * X
    G[:, 1, 2] = -1
    G[:, 2, 0] = Y
    G[:, 2, 1] = X
    return G


def test_evaluate_and_gradient_exact_for_quadratics():
    m = BoxMesh((1.0, 1.0, 2.0), (3, 4, 2), origin=(0.0, 0.0, -1.0))
    u = _quadratic(m.node_coordinates())
    pts = np.random.default_rng(3).uniform([0, 0, -1], [1, 1, 1], (40, 3))
    assert np.allclose(fields.evaluate(m, u, pts), _quadratic(pts), atol=1e-12)
    assert np.allclose(fields.gradient(m, u, pts), _quadratic_grad(pts), atol=1e-12)
    w = fields.vorticity(m, u, pts)
    G = _quadratic_grad(pts)
    assert np.allclose(w[:, 2], G[:, 1, 0] - G[:, 0, 1])
    # scalar fields too
    assert np.allclose(fields.gradient(m, u[:, 1], pts), G[:, 1, :], atol=1e-12)


def test_flux_and_volume_average_exact():
    m = BoxMesh((2.0, 1.0, 1.0), (2, 3, 3))
    u = _quadratic(m.node_coordinates())
    # int_0^1 int_0^1 (y(1-y) z + 1/2) dy dz = 1/12 + 1/2
    assert np.isclose(fields.flux(m, u, 0.37), 1 / 12 + 0.5, rtol=1e-12)
    # flux through a y-section (axis 1): int_0^2 int_0^1 (x^2 - z) dx dz = 8/3 - 1
    assert np.isclose(fields.flux(m, u, 0.5, axis=1), 8 / 3 - 1, rtol=1e-12)
    avg = fields.volume_average(m, u)
    assert np.allclose(avg, [1 / 12 + 0.5, 4 / 3 - 0.5, 0.5], rtol=1e-12)
    with pytest.raises(ValueError, match="axis"):
        fields.flux(m, u, axis=3)


def test_vtu_export_readable_by_meshio(tmp_path):
    meshio = pytest.importorskip("meshio")
    m = BoxMesh((2.0, 1.0, 1.0), (2, 2, 3), periodic=(True, False, False))
    u = _quadratic(m.node_coordinates())
    p = m.vertex_coordinates()[:, 1] * 2.0 + 1.0
    path = write_vtu(tmp_path / "f.vtu", m, u, p)
    back = meshio.read(path)
    pts = back.points
    assert back.cells[0].type == "hexahedron" and back.cells[0].data.shape == (8 * m.n_elements, 8)
    # periodic axis unfolded: x runs to L; the values at the copy equal the values at x=0
    assert np.isclose(pts[:, 0].max(), 2.0)
    uu = back.point_data["velocity"]
    inner = pts[:, 0] < 2.0 - 1e-12
    assert np.allclose(uu[inner], _quadratic(pts[inner]), atol=1e-12)
    assert np.allclose(back.point_data["pressure"], pts[:, 1] * 2.0 + 1.0, atol=1e-12)
    with pytest.raises(ValueError, match="velocity"):
        write_vtu(tmp_path / "g.vtu", m, u[:5], p)
