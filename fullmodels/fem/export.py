"""VTU export of Q2/Q1 fields for ParaView (via meshio).

Each Q2 element is written as 8 linear hexahedra on its 3x3x3 node lattice, so every nodal value
is shown exactly (no triquadratic cell-type ordering to get wrong). Periodic meshes are unfolded:
the identified last lattice plane is written again at ``origin + L`` with the values of the first.
Pressure (Q1) is interpolated to the Q2 lattice (exact trilinear interpolation in reference
coordinates). A mapped mesh (``is_affine_uniform`` False with a ``mapping`` of reference to physical
coordinates, e.g. :class:`fullmodels.pumps.gear_mesh.MappedBoxMesh`) is written at the mapped points.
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

    from . import q2 as _q2

    shape, ref, node = _unfolded_lattice(mesh)
    pts = ref
    if not getattr(mesh, "is_affine_uniform", True):
        mapping = getattr(mesh, "mapping", None)
        if mapping is None:
            raise TypeError(f"write_vtu needs a box mesh or a mesh with a 'mapping'; got {type(mesh).__name__}")
        pts = np.asarray(mapping(ref), dtype=float)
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
        e, xi = mesh.locate_reference(ref)           # reference lattice: isoparametric Q1 values
        psi, _ = _q2.q1_3d(xi)
        data["pressure"] = np.einsum("ni,ni->n", psi, p[mesh.pressure_dofs[e]])
    for name, arr in (point_data or {}).items():
        a = np.asarray(arr)
        if a.shape[0] != mesh.n_nodes:
            raise ValueError(f"point_data[{name!r}] must have n_nodes = {mesh.n_nodes} rows, got {a.shape[0]}")
        data[name] = a[node]
    meshio.write(str(path), meshio.Mesh(pts, [("hexahedron", cells.astype(np.int64))], point_data=data))
    return path
