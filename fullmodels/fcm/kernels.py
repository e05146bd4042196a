"""numba kernels of the Force Coupling Method on element quadrature data (seed 000 eqs. 3, 4, 6-8).

The work per particle configuration is split in two:

1. :func:`envelope_moments` (once per configuration): evaluate both Gaussians ``Delta(sigma, x)``
   (seed 000 eq. 4) at every quadrature point of the elements near a particle and contract them
   with the basis, giving per element and local node
   ``C1[e, a] = sum_q w_q Delta1(x_q) phi_a(x_q)`` and
   ``C2[e, a, j] = sum_q w_q Delta2(x_q) d_j phi_a(x_q)``.
2. Spreading and averaging are then sparse products with these coefficients (built in
   :mod:`fullmodels.fcm.system`), reused for every Stokes solve of the configuration:
   load ``b[a, i] += C1[a] F_i - C2[a, j] G_ij`` (monopole, and the dipole integrated by parts,
   ``int v_i G_ij d_j Delta = -int G_ij Delta d_j v_i``; no boundary term since v = 0 on walls),
   velocity ``V_i = sum_a C1[a] u[a, i]`` (eq. 7), Gaussian-weighted gradient
   ``A_ij = sum_a C2[a, j] u[a, i]`` giving ``Omega = 1/2 curl`` (eq. 8) and the mean strain (eq. 6).

Averaging is the exact transpose of spreading, so the discrete mobility matrix is symmetric.
"""
from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["envelope_moments", "envelope_moments_uniform", "gaussian_values"]


@numba.njit(cache=True, fastmath=True)
def envelope_moments(points, weights, centres, phi, dphi, s1, s2):
    """Gaussian-weighted basis moments of the elements near one particle.

    points (ne, nq, 3), weights (ne, nq), centres (ne, 3) (particle centre plus the element's
    periodic image shift), phi (nq, nb), dphi (ne, nq, nb, 3) (may be a broadcast view),
    s1, s2 the envelope widths. Returns C1 (ne, nb), C2 (ne, nb, 3), and the discrete integrals
    of Delta1 and Delta2 over these elements (used by the "renormalise" wall rule).
    """
    ne, nq, _ = points.shape
    nb = phi.shape[1]
    C1 = np.zeros((ne, nb))
    C2 = np.zeros((ne, nb, 3))
    c1 = (2.0 * math.pi * s1 * s1) ** -1.5
    c2 = (2.0 * math.pi * s2 * s2) ** -1.5
    h1 = -0.5 / (s1 * s1)
    h2 = -0.5 / (s2 * s2)
    m1 = 0.0
    m2 = 0.0
    g1 = np.empty(nq)
    g2 = np.empty(nq)
    for e in range(ne):
        cx = centres[e, 0]
        cy = centres[e, 1]
        cz = centres[e, 2]
        for q in range(nq):
            dx = points[e, q, 0] - cx
            dy = points[e, q, 1] - cy
            dz = points[e, q, 2] - cz
            r2 = dx * dx + dy * dy + dz * dz
            w = weights[e, q]
            g1[q] = w * c1 * math.exp(h1 * r2)
            g2[q] = w * c2 * math.exp(h2 * r2)
            m1 += g1[q]
            m2 += g2[q]
        for q in range(nq):
            a1 = g1[q]
            a2 = g2[q]
            for a in range(nb):
                C1[e, a] += a1 * phi[q, a]
                C2[e, a, 0] += a2 * dphi[e, q, a, 0]
                C2[e, a, 1] += a2 * dphi[e, q, a, 1]
                C2[e, a, 2] += a2 * dphi[e, q, a, 2]
    return C1, C2, m1, m2


@numba.njit(cache=True, fastmath=True)
def envelope_moments_uniform(points, weights, centres, phi, dphi0, s1, s2):
    """As :func:`envelope_moments` when every element has the same basis gradients
    ``dphi0 (nq, nb, 3)`` (uniform box). The element loop is a small matrix product
    ``[g1 | g2] (nq) x [phi | dphi] (nq, 4 nb)`` done with contiguous inner loops."""
    ne, nq, _ = points.shape
    nb = phi.shape[1]
    # stacked basis table B[q, :] = (phi[q, :], dphi0[q, :, 0], dphi0[q, :, 1], dphi0[q, :, 2])
    B1 = np.ascontiguousarray(phi)
    B2 = np.empty((nq, 3 * nb))
    for q in range(nq):
        for a in range(nb):
            for j in range(3):
                B2[q, 3 * a + j] = dphi0[q, a, j]
    C1 = np.zeros((ne, nb))
    C2 = np.zeros((ne, 3 * nb))
    c1 = (2.0 * math.pi * s1 * s1) ** -1.5
    c2 = (2.0 * math.pi * s2 * s2) ** -1.5
    h1 = -0.5 / (s1 * s1)
    h2 = -0.5 / (s2 * s2)
    m1 = 0.0
    m2 = 0.0
    for e in range(ne):
        cx = centres[e, 0]
        cy = centres[e, 1]
        cz = centres[e, 2]
        for q in range(nq):
            dx = points[e, q, 0] - cx
            dy = points[e, q, 1] - cy
            dz = points[e, q, 2] - cz
            r2 = dx * dx + dy * dy + dz * dz
            w = weights[e, q]
            a1 = w * c1 * math.exp(h1 * r2)
            a2 = w * c2 * math.exp(h2 * r2)
            m1 += a1
            m2 += a2
            for a in range(nb):
                C1[e, a] += a1 * B1[q, a]
            for k in range(3 * nb):
                C2[e, k] += a2 * B2[q, k]
    return C1, C2.reshape(ne, nb, 3), m1, m2


@numba.njit(cache=True, fastmath=True)
def gaussian_values(points, centre, sigma):
    """Delta(sigma, x - centre) (seed 000 eq. 4) at points (n, 3)."""
    n = points.shape[0]
    out = np.empty(n)
    c = (2.0 * math.pi * sigma * sigma) ** -1.5
    h = -0.5 / (sigma * sigma)
    for i in range(n):
        dx = points[i, 0] - centre[0]
        dy = points[i, 1] - centre[1]
        dz = points[i, 2] - centre[2]
        out[i] = c * math.exp(h * (dx * dx + dy * dy + dz * dz))
    return out
