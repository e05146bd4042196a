"""Mapped hexahedral mesh of the gear pump's lobed channel (fullmodels/pumps/gear_mesh.py)."""
import numpy as np
from scipy.integrate import quad

from fullmodels.fem.mesh import BoxMesh
from fullmodels.fem.stokes import StokesSolver
from fullmodels.pumps.gear_mesh import MappedBoxMesh, lobed_channel_mesh, lobed_profile
from fullmodels.pumps.kinematics import GearKinematics

UM = 1e-6


def test_affine_map_reproduces_box_poiseuille_flux():
    """A map stretching x2 by 2 must give the same discrete solution as the box of double height."""
    cells = (4, 4, 3)
    box = BoxMesh(lengths=(4.0, 2.0, 1.0), cells=cells, periodic=(True, False, False), origin=(0, -1, -0.5))
    mm = MappedBoxMesh(lengths=(4.0, 1.0, 1.0), cells=cells, periodic=(True, False, False),
                       origin=(0, -0.5, -0.5), mapping=lambda r: r * np.array([1, 2.0, 1]),
                       inverse=lambda x: x / np.array([1, 2.0, 1]))
    assert abs(mm.volume - box.volume) < 1e-12
    q = []
    for m in (box, mm):
        s = StokesSolver(m, 1.0)
        u, _, _ = s.solve(uniform_force=(1, 0, 0))
        q.append(s.node_weights @ u[:, 0])
    assert abs(q[0] - q[1]) < 1e-8 * abs(q[0])


def test_lobed_channel_volume_locate_and_neighbours():
    k = GearKinematics()
    g = lobed_channel_mesh(k, 1.0 * UM)
    xc, R, H0 = k.length / 2, 3.5 * UM, 6 * UM
    area = quad(lambda x: 2 * lobed_profile(x, xc, k.spacing, R, H0), 0, k.length,
                points=[xc - R, xc + R], limit=200)[0]
    # isoparametric Q2 approximation of the circular arcs: relative volume error well below 1e-3
    assert abs(g.volume - area * k.width) < 1e-3 * area * k.width
    pts = np.array([[9.5, 4.5, 0.1], [0.1, 2.9, 0.0], [18.9, -2.5, 1.5]]) * UM
    e, xi = g.locate(pts)
    phi, _ = g.basis_at(e, xi)
    np.testing.assert_allclose(np.einsum("ni,nid->nd", phi, g.element_nodes[e]), pts, atol=1e-6 * UM)
    # elements_near finds every element holding a quadrature point within the ball (periodic images too)
    qp, _ = g.element_quadrature()
    for c in (np.array([0.2, 0.0, 0.0]) * UM, np.array([9.5, 3.7, 0.0]) * UM):
        r = 1.2 * UM
        els, _ = g.elements_near(c, r)
        d = qp - c
        d[..., 0] -= k.length * np.round(d[..., 0] / k.length)
        need = np.nonzero((np.linalg.norm(d, axis=-1) < r).any(axis=1))[0]
        assert set(need) <= set(els.tolist())
