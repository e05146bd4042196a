r"""Potential-flow correction on a rectangle: the harmonic :math:`\chi` with prescribed outward
normal derivative :math:`\partial\chi/\partial n = g` on the boundary (Neumann), by second-order
finite differences on the nodes of a uniform grid with ghost nodes (the standard 5-point
Laplacian; e.g. LeVeque 2007, §2.12 and §3.5 for the Neumann problem).

The zonal air-flow model of the mill adds :math:`\nabla\chi` to an analytic flow (a vortex round
the flywheel, a vortex sink in the classifier) so that the sum has the normal velocity wanted on
each wall (zero) and opening (the plug flow of the next zone): ``g = u_target·n − u_analytic·n``.

The discrete Neumann problem is singular (constants) and, with the ghost-node rows scaled by the
trapezoid weights (1 inside, 1/2 on an edge, 1/4 at a corner), symmetric; it is solved with the
mean of :math:`\chi` as an extra unknown's constraint (a Lagrange multiplier), which also absorbs
the discretisation's small incompatibility of ``g`` as a uniform source (reported).
"""
from __future__ import annotations

import numpy as np


def solve_neumann(g_left, g_right, g_bottom, g_top, h):
    """χ on an (nx, nz) node grid of spacing ``h`` (index 0 at the left/bottom edge) whose outward
    normal derivative is ``g_left`` (nz,) on x = x0, ``g_right`` (nz,) on x = x1, ``g_bottom``
    (nx,) on z = z0 and ``g_top`` (nx,) on z = z1. Returns ``(chi, ux, uz, source)``: χ, its
    gradient at the nodes (central differences through the ghost nodes, so the normal component
    on the boundary is ``g`` exactly) and the uniform source the multiplier absorbed [1/s]."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    gl, gr = np.asarray(g_left, float), np.asarray(g_right, float)
    gb, gt = np.asarray(g_bottom, float), np.asarray(g_top, float)
    nx, nz = len(gb), len(gl)
    if len(gt) != nx or len(gr) != nz or nx < 3 or nz < 3:
        raise ValueError("boundary data must match an (nx, nz) grid with nx, nz >= 3")
    idx = np.arange(nx * nz).reshape(nx, nz)
    rows, cols, vals = [], [], []
    b = np.zeros((nx, nz))

    def add(r, c, v):
        rows.append(r.ravel()), cols.append(c.ravel()), vals.append(np.broadcast_to(v, r.shape).ravel())

    # per direction: (chi[i+1] - 2 chi[i] + chi[i-1]) / h^2; at an edge the missing neighbour
    # is the ghost node, chi_ghost = chi_mirror + 2 h g
    I, K = np.meshgrid(np.arange(nx), np.arange(nz), indexing="ij")
    for J, n, high, low, other in ((I, nx, gr, gl, K), (K, nz, gt, gb, I)):
        add(idx, idx, -2.0 / h ** 2)
        for step, edge, g in ((1, n - 1, high), (-1, 0, low)):
            nb = J + step
            inside = (nb >= 0) & (nb < n)
            e = J == edge
            mirror = np.where(e, edge - step, nb)
            pair = (mirror, other) if J is I else (other, mirror)
            add(idx[inside | e], idx[pair][inside | e], 1.0 / h ** 2)
            b[e] -= (2.0 * h * g[other[e]]) / h ** 2
    A = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(nx * nz, nx * nz))
    wx = np.ones(nx); wx[[0, -1]] = 0.5
    wz = np.ones(nz); wz[[0, -1]] = 0.5
    w = np.outer(wx, wz).ravel()
    WA = sp.diags(w) @ A
    ones = sp.csr_matrix(w.reshape(-1, 1))
    M = sp.bmat([[WA, ones], [ones.T, None]], format="csc")
    sol = spla.spsolve(M, np.concatenate([w * b.ravel(), [0.0]]))
    chi = sol[:-1].reshape(nx, nz)
    source = -float(sol[-1])
    pad = np.pad(chi, 1)
    pad[0, 1:-1] = chi[1] + 2 * h * gl
    pad[-1, 1:-1] = chi[-2] + 2 * h * gr
    pad[1:-1, 0] = chi[:, 1] + 2 * h * gb
    pad[1:-1, -1] = chi[:, -2] + 2 * h * gt
    ux = (pad[2:, 1:-1] - pad[:-2, 1:-1]) / (2 * h)
    uz = (pad[1:-1, 2:] - pad[1:-1, :-2]) / (2 * h)
    return chi, ux, uz, source
