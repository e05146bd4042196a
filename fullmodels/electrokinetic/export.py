"""VTU export of the electrokinetic fields on the curved P2 triangles (for ParaView, via meshio).

Cells are written as quadratic triangles (VTK_QUADRATIC_TRIANGLE: three vertices, then the midside
nodes of edges 0-1, 1-2, 2-0) at the P2 nodes' true positions, so the curved particle and walls and
every nodal value are shown exactly. Point data: the potential (V), the field E = -grad phi (V/m,
the L2-projected gradient) and its magnitude, and, when given, the velocity (m/s) and the pressure
(Pa, P1, interpolated to the midside nodes).
"""
from __future__ import annotations

import numpy as np

from . import flow


def _cells(disc):
    """P2 dof index of each element's six nodes in VTK order, and the dofs' coordinates."""
    b = disc.scalar
    t2f = disc.tagged.mesh.t2f                         # edges 0-1, 1-2, 0-2 of each element
    vertices = b.nodal_dofs[0][disc.tagged.mesh.t]     # (3, ne)
    mids = b.facet_dofs[0][t2f]                        # (3, ne)
    return np.vstack([vertices, mids]).T, b.doflocs.T


def write_vtu(path, disc, phi, velocity=None, pressure=None):
    """Write the potential (and flow) of one solution on ``disc`` to ``path``; returns ``path``."""
    import meshio

    cells, points = _cells(disc)
    grad = flow.projected_gradient(disc, phi)
    vx, vy = disc.vector.nodal_dofs, disc.vector.facet_dofs
    order_x = np.concatenate([vx[0], vy[0]])           # vector dofs at the scalar dof locations
    order_y = np.concatenate([vx[1], vy[1]])
    E = -np.column_stack([grad[order_x], grad[order_y]])
    data = {"potential_V": np.asarray(phi, float), "E_V_per_m": E,
            "E_magnitude_V_per_m": np.hypot(*E.T)}
    if velocity is not None:
        data["velocity_m_per_s"] = np.column_stack([velocity[order_x], velocity[order_y]])
    if pressure is not None:
        p = np.empty(disc.scalar.N)
        p[disc.scalar.nodal_dofs[0]] = pressure
        edges = disc.tagged.mesh.facets                # P1: midside value = mean of the ends
        p[disc.scalar.facet_dofs[0]] = 0.5 * (pressure[edges[0]] + pressure[edges[1]])
        data["pressure_Pa"] = p
    pts3 = np.column_stack([points, np.zeros(len(points))])
    meshio.write(str(path), meshio.Mesh(pts3, [("triangle6", cells)], point_data=data))
    return path
