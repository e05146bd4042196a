"""Reference Q1/Q2 Lagrange bases on the unit interval/cube and Gauss-Legendre quadrature.

Everything here lives on the reference cell [0, 1]^d. The 1D quadratic Lagrange basis has nodes
0, 1/2, 1; the 3D Q2 basis is the tensor product, with local node (a, b, c) in {0,1,2}^3 numbered
``a + 3 b + 9 c`` (x fastest). The Q1 basis has nodes 0, 1 and local vertex (a, b, c) in {0,1}^3
numbered ``a + 2 b + 4 c``. These numberings match :attr:`fullmodels.fem.mesh.BoxMesh.velocity_dofs`
and :attr:`~fullmodels.fem.mesh.BoxMesh.pressure_dofs`.
"""
from __future__ import annotations

import numpy as np

__all__ = [
    "gauss_1d", "gauss_3d", "q1_1d", "q2_1d", "q2_3d", "q1_3d",
    "element_matrices_1d", "Q2_LOCAL", "Q1_LOCAL",
]

#: (27, 3) integer offsets (a, b, c) of the Q2 local nodes, x fastest.
Q2_LOCAL = np.array([(a, b, c) for c in range(3) for b in range(3) for a in range(3)], dtype=np.int64)
#: (8, 3) integer offsets of the Q1 local vertices, x fastest.
Q1_LOCAL = np.array([(a, b, c) for c in range(2) for b in range(2) for a in range(2)], dtype=np.int64)


def gauss_1d(order):
    """Gauss-Legendre points and weights on [0, 1] with ``order`` points (exact to degree 2 order-1)."""
    order = int(order)
    if order < 1:
        raise ValueError(f"quadrature order must be >= 1 point per axis, got {order}")
    x, w = np.polynomial.legendre.leggauss(order)
    return 0.5 * (x + 1.0), 0.5 * w


def gauss_3d(order):
    """Tensor Gauss points ``(nq, 3)`` and weights ``(nq,)`` on [0,1]^3, x fastest; nq = order^3."""
    x, w = gauss_1d(order)
    X = np.stack(np.meshgrid(x, x, x, indexing="ij"), axis=-1)  # (i, j, k, 3) with i <-> x
    W = w[:, None, None] * w[None, :, None] * w[None, None, :]
    pts = X.transpose(2, 1, 0, 3).reshape(-1, 3)          # x fastest
    wts = W.transpose(2, 1, 0).reshape(-1)
    return np.ascontiguousarray(pts), np.ascontiguousarray(wts)


def q2_1d(t):
    """Values and derivatives of the three quadratic Lagrange functions (nodes 0, 1/2, 1) at ``t``.

    Returns ``(L, dL)`` each of shape ``t.shape + (3,)``.
    """
    t = np.asarray(t, dtype=float)
    L = np.stack([2.0 * (t - 0.5) * (t - 1.0), -4.0 * t * (t - 1.0), 2.0 * t * (t - 0.5)], axis=-1)
    dL = np.stack([4.0 * t - 3.0, -8.0 * t + 4.0, 4.0 * t - 1.0], axis=-1)
    return L, dL


def q1_1d(t):
    """Values and derivatives of the two linear Lagrange functions (nodes 0, 1) at ``t``."""
    t = np.asarray(t, dtype=float)
    L = np.stack([1.0 - t, t], axis=-1)
    dL = np.stack([-np.ones_like(t), np.ones_like(t)], axis=-1)
    return L, dL


def _tensor(fun, xi, nloc, local):
    xi = np.asarray(xi, dtype=float)
    Lx, dLx = fun(xi[..., 0])
    Ly, dLy = fun(xi[..., 1])
    Lz, dLz = fun(xi[..., 2])
    a, b, c = local[:, 0], local[:, 1], local[:, 2]
    vx, vy, vz = Lx[..., a], Ly[..., b], Lz[..., c]
    gx, gy, gz = dLx[..., a], dLy[..., b], dLz[..., c]
    phi = vx * vy * vz
    dphi = np.stack([gx * vy * vz, vx * gy * vz, vx * vy * gz], axis=-1)
    return phi, dphi


def q2_3d(xi):
    """Q2 values ``(..., 27)`` and reference gradients ``(..., 27, 3)`` at reference points ``xi (..., 3)``."""
    return _tensor(q2_1d, xi, 27, Q2_LOCAL)


def q1_3d(xi):
    """Q1 values ``(..., 8)`` and reference gradients ``(..., 8, 3)`` at reference points ``xi (..., 3)``."""
    return _tensor(q1_1d, xi, 8, Q1_LOCAL)


def element_matrices_1d(h):
    """Exact 1D element matrices of one cell of length ``h`` (3-point Gauss, exact for these degrees).

    Returns a dict with
      ``M22`` (3x3) = int L_a L_b, ``K22`` (3x3) = int L_a' L_b', ``M11`` (2x2) = int P_a P_b,
      ``M12`` (2x3) = int P_a L_b, ``D12`` (2x3) = int P_a L_b'   (P = Q1, L = Q2, derivatives physical).
    """
    t, w = gauss_1d(3)
    L, dL = q2_1d(t)
    P, _ = q1_1d(t)
    dL = dL / h
    wh = w * h
    return {
        "M22": np.einsum("q,qa,qb->ab", wh, L, L),
        "K22": np.einsum("q,qa,qb->ab", wh, dL, dL),
        "M11": np.einsum("q,qa,qb->ab", wh, P, P),
        "M12": np.einsum("q,qa,qb->ab", wh, P, L),
        "D12": np.einsum("q,qa,qb->ab", wh, P, dL),
    }
