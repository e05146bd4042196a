"""VTU export of Q2/Q1 fields for ParaView (via meshio).

Each Q2 element is written as 8 linear hexahedra on its 3x3x3 node lattice, so every nodal value
is shown exactly (no triquadratic cell-type ordering to get wrong). Periodic meshes are unfolded:
the identified last lattice plane is written again at ``origin + L`` with the values of the first.
Pressure (Q1) is interpolated to the Q2 lattice (exact trilinear interpolation).
"""
from __future__ import annotations

import numpy as np

__all__ = ["write_vtu"]


def _unfolded_lattice(mesh):
    shape = tuple(2 * n + 1 for n in mesh.cells)           # full lattice incl. periodic copy
    g = np.indices(shape[::-1]).reshape(3, -1)[::-1]     # gx fastest
    Nx, Ny, Nz = mesh.node_shape
    gm = [g[d] % mesh.node_shape[d] if mesh.periodic[d] else g[d] for d in range(3)]
    node = gm[0] + Nx * (gm[1] + Ny * gm[2])
    pts = np.stack([mesh.origin[d] + 0.5 * mesh.h[d] * g[d] for d in range(3)], axis=1)
    return shape, pts, node


def write_vtu(path, mesh, velocity=None, pressure=None, point_data=None):
    """Write ``velocity (n_nodes, 3)``, ``pressure (n_vertices,)`` and extra Q2 nodal arrays to ``path``.

    Requires a structured box mesh (uses its lattice); returns ``path``.
    """
    import meshio

    from .fields import evaluate_pressure

    shape, pts, node = _unfolded_lattice(mesh)
    Mx, My, Mz = shape
    i, j, k = np.meshgrid(np.arange(Mx - 1), np.arange(My - 1), np.arange(Mz - 1), indexing="ij")
    base = (i + Mx * (j + My * k)).ravel()
    off = np.array([0, 1, 1 + Mx, Mx, Mx * My, 1 + Mx * My, 1 + Mx + Mx * My, Mx + Mx * My])
    cells = base[:, None] + off[None, :]                  # VTK hexahedron vertex order
    data = {}
    if velocity is not None:
        v = np.asarray(velocity, dtype=float)
        if v.shape != (mesh.n_nodes, 3):
            raise ValueError(f"velocity must have shape {(mesh.n_nodes, 3)}, got {v.shape}")
        data["velocity"] = v[node]
    if pressure is not None:
        p = np.asarray(pressure, dtype=float)
        if p.shape != (mesh.n_vertices,):
            raise ValueError(f"pressure must have shape {(mesh.n_vertices,)}, got {p.shape}")
        data["pressure"] = evaluate_pressure(mesh, p, pts)
    for name, arr in (point_data or {}).items():
        a = np.asarray(arr)
        if a.shape[0] != mesh.n_nodes:
            raise ValueError(f"point_data[{name!r}] must have n_nodes = {mesh.n_nodes} rows, got {a.shape[0]}")
        data[name] = a[node]
    meshio.write(str(path), meshio.Mesh(pts, [("hexahedron", cells.astype(np.int64))], point_data=data))
    return path
