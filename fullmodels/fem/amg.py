"""Block AMG V-cycle: one pyamg smoothed-aggregation hierarchy applied to several right-hand sides.

The Stokes velocity block is ``mu K (x) I_3`` (three copies of the scalar Q2 Laplacian), so one
hierarchy built on ``K`` serves all three components; the V-cycle below runs on ``(n, k)`` blocks,
reading each level matrix once for the k columns (../shared/notes/stokes-fcm.md measured this
2.2-2.5x faster than one ``aspreconditioner()`` call per component at equal iterations).
Smoother: one symmetric Gauss-Seidel sweep (forward before, backward after the coarse correction),
so the cycle is a fixed symmetric linear operator. Coarsest level: dense pseudo-inverse (also
handles the singular fully periodic Laplacian, whose kernel is the constants).
"""
from __future__ import annotations

import numba
import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

__all__ = ["BlockVCycle", "lattice_aggregation"]


@numba.njit(cache=True)
def _gauss_seidel3(indptr, indices, data, dinv, x, b, forward):
    """One Gauss-Seidel sweep on an (n, 3) block (scalar accumulators, the common velocity case)."""
    n = x.shape[0]
    for t in range(n):
        i = t if forward else n - 1 - t
        s0 = b[i, 0]
        s1 = b[i, 1]
        s2 = b[i, 2]
        for jj in range(indptr[i], indptr[i + 1]):
            j = indices[jj]
            a = data[jj]
            s0 -= a * x[j, 0]
            s1 -= a * x[j, 1]
            s2 -= a * x[j, 2]
        # the loop subtracted the diagonal term too: add it back
        di = dinv[i]
        aii = 1.0 / di
        x[i, 0] = (s0 + aii * x[i, 0]) * di
        x[i, 1] = (s1 + aii * x[i, 1]) * di
        x[i, 2] = (s2 + aii * x[i, 2]) * di


@numba.njit(cache=True)
def _gauss_seidel(indptr, indices, data, dinv, x, b, forward):
    n, k = x.shape
    s = np.empty(k)
    for t in range(n):
        i = t if forward else n - 1 - t
        for c in range(k):
            s[c] = b[i, c]
        for jj in range(indptr[i], indptr[i + 1]):
            j = indices[jj]
            if j != i:
                a = data[jj]
                for c in range(k):
                    s[c] -= a * x[j, c]
        for c in range(k):
            x[i, c] = s[c] * dinv[i]


def lattice_aggregation(mesh, block=None):
    """Geometric aggregates of neighbouring free Q2 nodes on a structured lattice.

    ``block``: nodes per aggregate along each axis (an int or 3 ints). Default: 3 along axes whose
    element size is within a factor 2 of the smallest one, 1 along coarser axes (semi-coarsening:
    the strong couplings of an anisotropic element run along its short edges).
    Returns the CSR aggregation operator ``(n_free, n_aggregates)`` for
    ``aggregate=("predefined", {"AggOp": ...})``. With pyamg's default strength-based aggregation
    the dense Q2 stencil (up to 125 neighbours) gave a coarsening ratio of ~70 on the first level and
    58 FGMRES iterations on a 16^3 duct; 3x3x3 lattice aggregates (ratio ~27) gave 26-35.
    A leftover of fewer than ``block`` nodes at the end of an axis joins the last aggregate.
    """
    if block is None:
        h = np.asarray(mesh.h, dtype=float)
        block = tuple(3 if hd <= 2.0 * h.min() else 1 for hd in h)
    blocks = (int(block),) * 3 if np.isscalar(block) else tuple(int(b) for b in block)
    if len(blocks) != 3 or min(blocks) < 1:
        raise ValueError(f"block = {block!r} is invalid; must be an integer >= 1 or 3 such integers")
    ids = []
    for f, b in zip(mesh.free_nodes_1d(), blocks):
        n = f.size
        na = max(n // b, 1)
        ids.append(np.minimum(np.arange(n) // b, na - 1))
    ax, ay, az = ids
    nax, nay, naz = (int(a.max()) + 1 for a in ids)
    agg = (ax[None, None, :] + nax * (ay[None, :, None] + nay * az[:, None, None])).ravel()
    n = agg.size
    return sp.csr_matrix((np.ones(n), (np.arange(n), agg)), shape=(n, nax * nay * naz))


class BlockVCycle:
    """V-cycle approximating ``K^{-1}`` on ``(n, k)`` blocks, from a pyamg SA hierarchy of ``K``.

    Parameters: ``K`` symmetric positive (semi-)definite CSR; ``max_coarse`` coarsest size;
    extra keyword arguments go to :func:`pyamg.smoothed_aggregation_solver`.
    """

    def __init__(self, K, max_coarse=400, **sa_kwargs):
        import pyamg

        K = sp.csr_matrix(K)
        sa_kwargs.setdefault("symmetry", "hermitian")
        ml = pyamg.smoothed_aggregation_solver(K, max_coarse=max_coarse, keep=False, **sa_kwargs)
        self.levels = []
        for lev in ml.levels:
            A = sp.csr_matrix(lev.A)
            A.sort_indices()
            d = A.diagonal()
            if np.any(d <= 0):
                raise ValueError("BlockVCycle needs a matrix with a positive diagonal")
            entry = {"A": A, "dinv": 1.0 / d, "indptr": A.indptr, "indices": A.indices}
            if hasattr(lev, "P"):
                entry["P"] = sp.csr_matrix(lev.P)
                entry["R"] = sp.csr_matrix(lev.R) if hasattr(lev, "R") else entry["P"].T.tocsr()
            self.levels.append(entry)
        Ac = self.levels[-1]["A"].toarray()
        self.coarse_pinv = sla.pinvh(Ac)
        self.n = K.shape[0]
        self.operator_complexity = ml.operator_complexity()
        self.grid_complexity = ml.grid_complexity()

    @property
    def n_levels(self):
        return len(self.levels)

    def _cycle(self, lvl, b):
        L = self.levels[lvl]
        if lvl == len(self.levels) - 1:
            return self.coarse_pinv @ b
        A = L["A"]
        gs = _gauss_seidel3 if b.shape[1] == 3 else _gauss_seidel
        x = np.zeros_like(b)
        gs(L["indptr"], L["indices"], A.data, L["dinv"], x, b, True)
        r = b - A @ x
        xc = self._cycle(lvl + 1, np.ascontiguousarray(L["R"] @ r))
        x += L["P"] @ xc
        gs(L["indptr"], L["indices"], A.data, L["dinv"], x, b, False)
        return x

    def __call__(self, b):
        """Apply one V-cycle to ``b`` of shape ``(n,)`` or ``(n, k)``; returns an array of that shape."""
        b = np.asarray(b, dtype=float)
        one = b.ndim == 1
        B = np.ascontiguousarray(b.reshape(self.n, -1))
        X = self._cycle(0, B)
        return X[:, 0] if one else X
