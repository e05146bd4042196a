"""Post-processing of nodal Q2/Q1 fields: point values, gradients, section fluxes, volume averages.

All functions are vectorised over points and take the mesh's geometry from its methods
(``locate``, ``basis_at``), so they work for any mesh with the :class:`~fullmodels.fem.mesh.BoxMesh`
interface.
"""
from __future__ import annotations

import numpy as np

from . import q2 as _q2
from .assembly import node_weights

__all__ = ["evaluate", "gradient", "evaluate_pressure", "flux", "volume_average", "vorticity"]


def _nodal(mesh, u, n):
    u = np.asarray(u, dtype=float)
    if u.shape[0] != n:
        raise ValueError(f"nodal field has {u.shape[0]} rows, the mesh has {n} nodes")
    return u


def evaluate(mesh, u, points, chunk=200_000):
    """Values of the Q2 nodal field ``u (n_nodes, ...)`` at ``points (N, 3)`` -> ``(N, ...)``."""
    u = _nodal(mesh, u, mesh.n_nodes)
    x = np.asarray(points, dtype=float).reshape(-1, 3)
    out = np.empty((x.shape[0],) + u.shape[1:])
    for s in range(0, x.shape[0], chunk):
        e, xi = mesh.locate(x[s:s + chunk])
        phi, _ = mesh.basis_at(e, xi)
        vals = u[mesh.velocity_dofs[e]]                      # (n, 27, ...)
        out[s:s + chunk] = np.einsum("ni,ni...->n...", phi, vals)
    return out


def gradient(mesh, u, points, chunk=200_000):
    """Gradient of a Q2 nodal vector field at points: ``G (N, 3, 3)`` with ``G[n, i, j] = d u_i / d x_j``.

    For a scalar field ``u (n_nodes,)`` returns ``(N, 3)``.
    """
    u = _nodal(mesh, u, mesh.n_nodes)
    x = np.asarray(points, dtype=float).reshape(-1, 3)
    out = np.empty((x.shape[0],) + u.shape[1:] + (3,))
    for s in range(0, x.shape[0], chunk):
        e, xi = mesh.locate(x[s:s + chunk])
        _, dphi = mesh.basis_at(e, xi)
        vals = u[mesh.velocity_dofs[e]]
        if u.ndim == 1:
            out[s:s + chunk] = np.einsum("nid,ni->nd", dphi, vals)
        else:
            out[s:s + chunk] = np.einsum("nid,nic->ncd", dphi, vals)
    return out


def vorticity(mesh, u, points):
    """Vorticity ``curl u`` ``(N, 3)`` of a Q2 nodal velocity at points."""
    G = gradient(mesh, u, points)
    return np.stack([G[:, 2, 1] - G[:, 1, 2], G[:, 0, 2] - G[:, 2, 0], G[:, 1, 0] - G[:, 0, 1]], axis=1)


def evaluate_pressure(mesh, p, points):
    """Values of the Q1 vertex field ``p (n_vertices,)`` at ``points (N, 3)``."""
    p = _nodal(mesh, p, mesh.n_vertices)
    e, xi = mesh.locate(np.asarray(points, dtype=float).reshape(-1, 3))
    psi, _ = mesh.pressure_basis_at(e, xi)
    return np.einsum("ni,ni->n", psi, p[mesh.pressure_dofs[e]])


def flux(mesh, u, position=None, axis=0, order=3):
    """Volume flux ``Q = int u_axis dA`` through the plane ``x_axis = position`` of a box mesh (m^3/s).

    ``position`` defaults to the middle of the box. Integrated by ``order``-point Gauss rules on every
    cell of the section (order 3 is exact for Q2 fields).
    """
    if not getattr(mesh, "is_affine_uniform", False):
        raise TypeError(f"flux() integrates over a planar section of a box mesh; for {type(mesh).__name__} "
                        "use the period-mean identity Q = (1/L_x) int u_x dV (volume_average) instead")
    axis = int(axis)
    if axis not in (0, 1, 2):
        raise ValueError(f"axis = {axis} is invalid; must be 0, 1 or 2")
    lo, L = mesh.origin[axis], mesh.lengths[axis]
    c = lo + 0.5 * L if position is None else float(position)
    if not (lo <= c <= lo + L) and not mesh.periodic[axis]:
        raise ValueError(f"section position {c} outside [{lo}, {lo + L}] along axis {axis}")
    b1, b2 = [d for d in range(3) if d != axis]
    t, w = _q2.gauss_1d(order)
    pts = []
    wts = []
    for d in (b1, b2):
        n, h, o = mesh.cells[d], mesh.h[d], mesh.origin[d]
        pts.append((o + (np.arange(n)[:, None] + t[None, :]) * h).ravel())
        wts.append(np.tile(w * h, n))
    P1, P2 = np.meshgrid(pts[0], pts[1], indexing="ij")
    W = np.outer(wts[0], wts[1]).ravel()
    X = np.empty((P1.size, 3))
    X[:, axis] = c
    X[:, b1] = P1.ravel()
    X[:, b2] = P2.ravel()
    vals = evaluate(mesh, np.asarray(u)[:, axis], X)
    return float(W @ vals)


def volume_average(mesh, u, weights=None):
    """Volume average ``(1/V) int u dV`` of a Q2 nodal field (exact: uses ``int phi_i``)."""
    u = _nodal(mesh, u, mesh.n_nodes)
    w = node_weights(mesh) if weights is None else weights
    return (w @ u.reshape(mesh.n_nodes, -1)).reshape(u.shape[1:]) / w.sum()
