"""BoxMesh topology, geometry and input checks."""
import numpy as np
import pytest

from fullmodels.fem import q2
from fullmodels.fem.mesh import BoxMesh


def test_counts_and_numbering_consistent_with_coordinates():
    m = BoxMesh((2.0, 1.0, 3.0), (4, 2, 3), periodic=(True, False, True), origin=(1.0, -1.0, 0.5))
    assert m.node_shape == (8, 5, 6) and m.vertex_shape == (4, 3, 3)
    assert m.n_nodes == 8 * 5 * 6 and m.velocity_dofs.shape == (24, 27)
    X = m.node_coordinates()
    corner = m.element_lower_corner(np.arange(m.n_elements))
    expect = corner[:, None, :] + 0.5 * q2.Q2_LOCAL[None] * np.asarray(m.h)
    got = X[m.velocity_dofs]
    diff = m.wrap(expect) - got
    assert np.abs(diff).max() < 1e-12
    V = m.vertex_coordinates()[m.pressure_dofs]
    expv = m.wrap(corner[:, None, :] + q2.Q1_LOCAL[None] * np.asarray(m.h))
    assert np.abs(V - expv).max() < 1e-12
    # every node belongs to some element; periodic identification halves the boundary planes
    assert np.unique(m.velocity_dofs).size == m.n_nodes


def test_quadrature_and_basis_reproduce_quadratics():
    m = BoxMesh((1.0, 2.0, 1.0), (2, 3, 2))
    X = m.node_coordinates()
    f = lambda x: 1 + x[..., 0] ** 2 - 2 * x[..., 1] * x[..., 2] + x[..., 2] ** 2 * x[..., 0] ** 2
    u = f(X)
    e = np.array([0, 5, 11])
    pts, w = m.element_quadrature(e)
    phi, dphi = m.basis_at_quadrature(e)
    assert phi.shape == (27, 27) and dphi.shape == (3, 27, 27, 3)
    vals = np.einsum("qi,ei->eq", phi, u[m.velocity_dofs[e]])
    assert np.allclose(vals, f(pts), atol=1e-12)
    grad = np.einsum("eqid,ei->eqd", dphi, u[m.velocity_dofs[e]])
    x, y, z = pts[..., 0], pts[..., 1], pts[..., 2]
    exact = np.stack([2 * x + 2 * z**2 * x, -2 * z, -2 * y + 2 * z * x**2], -1)
    assert np.allclose(grad, exact, atol=1e-12)
    assert np.allclose(phi.sum(axis=1), 1) and np.allclose(dphi.sum(axis=2), 0)


def test_elements_near_matches_brute_force_with_periodic_images():
    m = BoxMesh((1.0, 1.0, 2.0), (5, 4, 6), periodic=(True, True, False))
    rng = np.random.default_rng(1)
    lo_all = m.element_lower_corner(np.arange(m.n_elements))
    h = np.asarray(m.h)
    for _ in range(10):
        p = rng.uniform([0, 0, 0], [1, 1, 2])
        r = rng.uniform(0.05, 0.45)
        els, shifts = m.elements_near(p, r)
        got = set()
        for e, s in zip(els, shifts):
            got.add((int(e), tuple(np.round(s, 12))))
        want = set()
        for sx in (-1.0, 0.0, 1.0):
            for sy in (-1.0, 0.0, 1.0):
                c = p + np.array([sx, sy, 0.0])
                d2 = np.sum((np.maximum(lo_all - c, 0) + np.maximum(c - lo_all - h, 0)) ** 2, axis=1)
                for e in np.nonzero(d2 <= r * r)[0]:
                    want.add((int(e), (sx, sy, 0.0)))
        assert got == want


def test_elements_near_ball_wider_than_period_lists_images():
    m = BoxMesh((1.0, 1.0, 1.0), (2, 2, 2), periodic=(True, True, True))
    els, shifts = m.elements_near([0.5, 0.5, 0.5], 0.9)
    # every element appears more than once (several images meet the ball)
    assert np.all(np.bincount(els, minlength=8) > 1)


def test_locate_wraps_and_rejects_outside():
    m = BoxMesh((1.0, 1.0, 1.0), (4, 4, 4), periodic=(True, False, False))
    e, xi = m.locate([[1.30, 0.5, 0.99], [-0.1, 0.0, 1.0]])
    assert np.all((xi >= 0) & (xi <= 1))
    assert np.allclose(m.element_lower_corner(e) + xi * np.asarray(m.h), [[0.30, 0.5, 0.99], [0.9, 0.0, 1.0]])
    with pytest.raises(ValueError, match="outside"):
        m.locate([[0.5, 1.2, 0.5]])


@pytest.mark.parametrize("kw, match", [
    (dict(lengths=(1, 0, 1), cells=(2, 2, 2)), r"lengths\[y\] = 0.0 .*> 0"),
    (dict(lengths=(1, -1, 1), cells=(2, 2, 2)), r"lengths\[y\]"),
    (dict(lengths=(1, 1, 1), cells=(2, 0, 2)), r"cells\[y\] = 0 .*>= 1"),
    (dict(lengths=(1, 1, 1), cells=(1, 2, 2), periodic=(True, False, False)), r"cells\[x\] = 1 .*>= 2"),
    (dict(lengths=(1, 1, 1), cells=(2.5, 2, 2)), r"integers"),
    (dict(lengths=(1, 1), cells=(2, 2, 2)), r"lengths must have 3"),
    (dict(lengths=(1, float("nan"), 1), cells=(2, 2, 2)), r"lengths\[y\]"),
])
def test_bad_mesh_input(kw, match):
    with pytest.raises(ValueError, match=match):
        BoxMesh(**kw)


def test_bad_radius_and_elements():
    m = BoxMesh((1, 1, 1), (2, 2, 2))
    with pytest.raises(ValueError, match="radius"):
        m.elements_near([0.5, 0.5, 0.5], -1.0)
    with pytest.raises(ValueError, match="out of range"):
        m.element_quadrature([8])
