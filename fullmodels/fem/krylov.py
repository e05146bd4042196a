"""Flexible GMRES (Saad 1993, "A flexible inner-outer preconditioned GMRES algorithm", Alg. 2.2).

Right preconditioning with a preconditioner that may change between iterations; the solution is
updated with the preconditioned vectors ``Z`` rather than with ``M^{-1} V``. Orthogonalisation:
classical Gram-Schmidt (BLAS-2 friendly), repeated once when the norm drops below 0.7 of its
value before the projection (Parlett, "The Symmetric Eigenvalue Problem", §6-9, "twice is enough"). The convergence
test uses the Euclidean norm of the true residual relative to ``||b||``; the Arnoldi estimate is
only used to stop a cycle, after which the true residual is recomputed.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

__all__ = ["fgmres", "KrylovInfo"]


class KrylovInfo(dict):
    """``{"iterations", "residual", "converged", "restarts"}``; attribute access too."""

    __getattr__ = dict.__getitem__


def fgmres(matvec, precond, b, x0=None, tol=1e-8, maxiter=200, restart=40, raise_on_fail=True):
    """Solve ``A x = b`` by right-preconditioned flexible GMRES(restart).

    ``matvec(v)`` and ``precond(v)`` map 1D arrays to 1D arrays. Stops when
    ``||b - A x|| <= tol ||b||`` (true residual). Raises ``RuntimeError`` naming the reached
    relative residual if ``maxiter`` total iterations do not suffice (unless ``raise_on_fail=False``).
    Returns ``(x, KrylovInfo)``.
    """
    if not (tol > 0):
        raise ValueError(f"tol = {tol!r} is invalid; must be > 0")
    if int(maxiter) < 1:
        raise ValueError(f"maxiter = {maxiter!r} is invalid; must be an integer >= 1")
    if int(restart) < 1:
        raise ValueError(f"restart = {restart!r} is invalid; must be an integer >= 1")
    maxiter, restart = int(maxiter), int(restart)
    b = np.asarray(b, dtype=float)
    n = b.size
    x = np.zeros(n) if x0 is None else np.array(x0, dtype=float).reshape(n)
    bnorm = np.linalg.norm(b)
    if bnorm == 0.0:
        return np.zeros(n), KrylovInfo(iterations=0, residual=0.0, converged=True, restarts=0)
    target = tol * bnorm
    r = b - matvec(x) if x0 is not None else b.copy()
    beta = np.linalg.norm(r)
    m = min(restart, maxiter)
    V = np.empty((m + 1, n))
    Z = np.empty((m, n))
    it = 0
    cycles = 0
    while beta > target and it < maxiter:
        cycles += 1
        H = np.zeros((m + 1, m))
        cs = np.zeros(m)
        sn = np.zeros(m)
        g = np.zeros(m + 1)
        g[0] = beta
        V[0] = r / beta
        k = 0
        for j in range(m):
            Z[j] = precond(V[j])
            w = matvec(Z[j])
            Vj = V[: j + 1]
            w0 = np.linalg.norm(w)
            h = Vj @ w
            w -= Vj.T @ h
            hn = np.linalg.norm(w)
            if hn < 0.7 * w0:                      # "twice is enough" (Kahan-Parlett criterion)
                h2 = Vj @ w
                w -= Vj.T @ h2
                h += h2
                hn = np.linalg.norm(w)
            H[: j + 1, j] = h
            H[j + 1, j] = hn
            if hn > 0:
                V[j + 1] = w / hn
            for i in range(j):                     # apply previous rotations
                t = cs[i] * H[i, j] + sn[i] * H[i + 1, j]
                H[i + 1, j] = -sn[i] * H[i, j] + cs[i] * H[i + 1, j]
                H[i, j] = t
            denom = np.hypot(H[j, j], H[j + 1, j])
            cs[j], sn[j] = (1.0, 0.0) if denom == 0 else (H[j, j] / denom, H[j + 1, j] / denom)
            H[j, j] = denom
            H[j + 1, j] = 0.0
            g[j + 1] = -sn[j] * g[j]
            g[j] = cs[j] * g[j]
            it += 1
            k = j + 1
            if abs(g[j + 1]) <= 0.5 * target or it >= maxiter or hn == 0:
                break
        y = sla.solve_triangular(H[:k, :k], g[:k])
        x += Z[:k].T @ y
        r = b - matvec(x)
        beta = np.linalg.norm(r)
    rel = float(beta / bnorm)
    info = KrylovInfo(iterations=it, residual=rel, converged=bool(beta <= target), restarts=cycles - 1)
    if not info["converged"] and raise_on_fail:
        raise RuntimeError(f"FGMRES did not converge: relative residual {rel:.3e} > tol {tol:.1e} "
                           f"after {it} iterations (maxiter={maxiter}, restart={restart})")
    return x, info
