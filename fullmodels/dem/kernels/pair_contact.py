"""Particle–particle contacts: a counting-sort cell list and the Hertz–Mindlin pair forces.

Each particle keeps its own tangential spring per partner (``PairContacts.partner`` slots); the two
springs of a pair stay equal and opposite. More than K simultaneous partners of one particle are
ignored (K = ``max_pair_contacts`` of :func:`fullmodels.dem.tracking.track`).
"""
import math

import numpy as np

from .common import jit, jit_call
from .hertz_mindlin import hertz_mindlin


@jit
def build_cells(x, active, cell):
    """Counting-sort cell list of the active particles on a uniform grid of spacing >= ``cell``
    (enlarged so that the grid has at most ~4n + 64 cells). Returns (origin, cell, dims, start,
    order): particles of cell c are order[start[c]:start[c + 1]]."""
    n = x.shape[0]
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for i in range(n):
        if active[i]:
            for c in range(3):
                lo[c] = min(lo[c], x[i, c])
                hi[c] = max(hi[c], x[i, c])
    if not lo[0] <= hi[0]:
        lo[:] = 0.0
        hi[:] = 0.0
    h = cell
    while True:
        dims = np.empty(3, np.int64)
        for c in range(3):
            dims[c] = int((hi[c] - lo[c]) / h) + 1
        if dims[0] * dims[1] * dims[2] <= 4 * n + 64:
            break
        h *= 1.5
    ncell = dims[0] * dims[1] * dims[2]
    key = np.full(n, -1, np.int64)
    start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        if active[i]:
            ix = min(int((x[i, 0] - lo[0]) / h), dims[0] - 1)
            iy = min(int((x[i, 1] - lo[1]) / h), dims[1] - 1)
            iz = min(int((x[i, 2] - lo[2]) / h), dims[2] - 1)
            key[i] = ix + dims[0] * (iy + dims[1] * iz)
            start[key[i] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(max(1, start[ncell]), np.int64)
    for i in range(n):
        if key[i] >= 0:
            order[fill[key[i]]] = i
            fill[key[i]] += 1
    return lo, h, dims, start, order


@jit
def count_overlaps(x, d, active):
    """Number of overlapping pairs via the cell list (tested against brute force)."""
    lo, hc, dims, start, order = build_cells(x, active, 2 * 0.5 * d.max())
    n = x.shape[0]
    cnt = 0
    for i in range(n):
        if not active[i]:
            continue
        ix = min(int((x[i, 0] - lo[0]) / hc), dims[0] - 1)
        iy = min(int((x[i, 1] - lo[1]) / hc), dims[1] - 1)
        iz = min(int((x[i, 2] - lo[2]) / hc), dims[2] - 1)
        for cz in range(max(0, iz - 1), min(dims[2], iz + 2)):
            for cy in range(max(0, iy - 1), min(dims[1], iy + 2)):
                for cx in range(max(0, ix - 1), min(dims[0], ix + 2)):
                    c = cx + dims[0] * (cy + dims[1] * cz)
                    for q in range(start[c], start[c + 1]):
                        j = order[q]
                        if j > i:
                            dd = ((x[i, 0] - x[j, 0]) ** 2 + (x[i, 1] - x[j, 1]) ** 2
                                  + (x[i, 2] - x[j, 2]) ** 2)
                            if dd < (0.5 * (d[i] + d[j])) ** 2:
                                cnt += 1
    return cnt


@jit_call
def pair_force(i, p, cells, pc, clamp, h, t, rec, nw):
    """Hertz-Mindlin force and torque (F0, F1, F2, T0, T1, T2) on particle i of ``p`` from its
    overlapping neighbours found in ``cells`` (the result of :func:`build_cells`), over a sub-step
    h ending at t; new contacts are logged in ``rec`` with wall index ``nw`` ("particle")."""
    x, v, w, d, rho_p, Ep, nup, active = p
    lo, hc, dims, start, order = cells
    ppm, partner, pspr = pc
    log, nlog, peakF = rec.log, rec.nlog, rec.peak_force
    Ri = 0.5 * d[i]
    mi = rho_p[i] * math.pi * d[i] ** 3 / 6.0
    Ii = 0.1 * mi * d[i] * d[i]
    F0 = F1 = F2 = T0 = T1 = T2 = 0.0
    K = partner.shape[1]
    KL = log.shape[1]
    touched = 0
    ix = min(max(int((x[i, 0] - lo[0]) / hc), 0), dims[0] - 1)
    iy = min(max(int((x[i, 1] - lo[1]) / hc), 0), dims[1] - 1)
    iz = min(max(int((x[i, 2] - lo[2]) / hc), 0), dims[2] - 1)
    for cz in range(max(0, iz - 1), min(dims[2], iz + 2)):
        for cy in range(max(0, iy - 1), min(dims[1], iy + 2)):
            for cx in range(max(0, ix - 1), min(dims[0], ix + 2)):
                c = cx + dims[0] * (cy + dims[1] * cz)
                for q in range(start[c], start[c + 1]):
                    j = order[q]
                    if j == i or not active[j]:
                        continue
                    dx0 = x[i, 0] - x[j, 0]
                    dx1 = x[i, 1] - x[j, 1]
                    dx2 = x[i, 2] - x[j, 2]
                    dist = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
                    Rj = 0.5 * d[j]
                    delta = Ri + Rj - dist
                    if delta <= 0.0 or dist == 0.0:
                        continue
                    n0, n1, n2 = dx0 / dist, dx1 / dist, dx2 / dist    # from j to i
                    mj = rho_p[j] * math.pi * d[j] ** 3 / 6.0
                    Rs = Ri * Rj / (Ri + Rj)
                    ms = mi * mj / (mi + mj)
                    Es = 1.0 / ((1 - nup[i] ** 2) / Ep[i] + (1 - nup[j] ** 2) / Ep[j])
                    Gs = 1.0 / (2 * (2 - nup[i]) * (1 + nup[i]) / Ep[i]
                                + 2 * (2 - nup[j]) * (1 + nup[j]) / Ep[j])
                    # contact-point velocities: v_i + w_i x (-Ri n) - (v_j + w_j x (Rj n))
                    vr0 = (v[i, 0] - Ri * (w[i, 1] * n2 - w[i, 2] * n1)
                           - v[j, 0] - Rj * (w[j, 1] * n2 - w[j, 2] * n1))
                    vr1 = (v[i, 1] - Ri * (w[i, 2] * n0 - w[i, 0] * n2)
                           - v[j, 1] - Rj * (w[j, 2] * n0 - w[j, 0] * n2))
                    vr2 = (v[i, 2] - Ri * (w[i, 0] * n1 - w[i, 1] * n0)
                           - v[j, 2] - Rj * (w[j, 0] * n1 - w[j, 1] * n0))
                    slot = -1
                    free = -1
                    for s in range(K):
                        if partner[i, s] == j:
                            slot = s
                            break
                        if free < 0 and partner[i, s] < 0:
                            free = s
                    if slot < 0:
                        if free < 0:
                            continue    # more than K simultaneous contacts: ignored (documented)
                        slot = free
                        partner[i, slot] = j
                        pspr[i, slot, 0] = pspr[i, slot, 1] = pspr[i, slot, 2] = 0.0
                        vn = vr0 * n0 + vr1 * n1 + vr2 * n2
                        cl = nlog[i]
                        if cl < KL:
                            log[i, cl, 0] = t
                            log[i, cl, 1] = nw
                            log[i, cl, 2] = -vn
                            log[i, cl, 3] = math.sqrt(max(vr0 * vr0 + vr1 * vr1 + vr2 * vr2
                                                          - vn * vn, 0.0))
                            log[i, cl, 4] = 0.0
                        nlog[i] = cl + 1
                    touched |= 1 << slot
                    f0, f1, f2, t0, t1, t2, fn = hertz_mindlin(
                        delta, n0, n1, n2, vr0, vr1, vr2, w[i, 0] - w[j, 0], w[i, 1] - w[j, 1],
                        w[i, 2] - w[j, 2], Rs, ms, Es, Gs, ppm[0], ppm[1], ppm[2], clamp, h,
                        pspr[i, slot], Ri, Ii)
                    if fn > peakF[i]:
                        peakF[i] = fn
                    F0 += f0
                    F1 += f1
                    F2 += f2
                    T0 += t0
                    T1 += t1
                    T2 += t2
    for s in range(K):
        if partner[i, s] >= 0 and not (touched >> s) & 1:
            partner[i, s] = -1
    return F0, F1, F2, T0, T1, T2
