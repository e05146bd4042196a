"""Undisturbed pressure-driven (Poiseuille) flow in a square duct, numpy only.

Cross-section [-1/2, 1/2]² (lengths in units of the side H), velocities in units of the mean
velocity ū = Q/H². Classical Fourier series for a rectangular duct |y| < a, |z| < b
(e.g. White, *Viscous Fluid Flow*, 3rd ed., eq. 3-48; Shah & London 1978), here a = b = 1/2:

    u(y, z) = (16 a² G / (µ π³)) Σ_{n odd} (-1)^((n-1)/2) n⁻³
              [1 - cosh(nπz/(2a)) / cosh(nπb/(2a))] cos(nπy/(2a)),
    ū      = (a² G / (3µ)) [1 - (192 a / (π⁵ b)) Σ_{n odd} n⁻⁵ tanh(nπb/(2a))],

so u/ū = (48/π³) S(y, z) / [1 - (192/π⁵) Σ n⁻⁵ tanh(nπ/2)]. The centreline value is
u(0, 0)/ū ≈ 2.0962.
"""
import numpy as np

_MEAN = {}


def _mean_factor(nterms):
    hit = _MEAN.get(nterms)
    if hit is None:
        n = 2.0 * np.arange(nterms) + 1.0
        hit = _MEAN[nterms] = 1.0 - (192.0 / np.pi ** 5) * np.sum(np.tanh(0.5 * np.pi * n) / n ** 5)
    return hit


def duct_velocity(y, z, nterms=200):
    """Axial velocity u(y, z)/ū of square-duct Poiseuille flow at (y, z) in [-1/2, 1/2]².

    Vectorised over broadcastable ``y``, ``z``; zero on the walls. Outside the section the series
    has no meaning: raises ``ValueError``.
    """
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    y, z = np.broadcast_arrays(y, z)
    if np.any(np.abs(y) > 0.5 + 1e-12) or np.any(np.abs(z) > 0.5 + 1e-12):
        raise ValueError("duct_velocity: need |y|, |z| <= 1/2 (lengths in units of H)")
    shape = y.shape
    # u is symmetric in (y, z): put the coordinate nearer the wall in the cosine and the other in
    # the cosh, and sum the 1D part in closed form,
    #   Σ_{n odd} (-1)^((n-1)/2) cos(nπa)/n³ = (π³/32)(1 - 4a²),
    # so the remaining series decays like exp(-nπ(1/2 - b)): exact symmetry, fast convergence.
    ay, az = np.abs(y.ravel()), np.abs(z.ravel())
    a, b = np.maximum(ay, az), np.minimum(ay, az)
    out = np.empty(a.shape)
    n_all = 2.0 * np.arange(nterms) + 1.0
    coef_all = np.where(np.arange(nterms) % 2 == 0, 1.0, -1.0) / n_all ** 3
    chunk = max(1, 2_000_000 // nterms)
    for s in range(0, a.size, chunk):
        aa = a[s:s + chunk, None]
        bb = b[s:s + chunk, None]
        # terms decay like exp(-nπ(1/2 - b)): keep those above 1e-17 (at most nterms)
        gap = 0.5 - float(bb.max()) if bb.size else 0.5
        m = nterms if gap <= 0 else min(nterms, int(39.0 / (np.pi * gap) / 2.0) + 2)
        n, coef = n_all[:m], coef_all[:m]
        # cosh(nπb)/cosh(nπ/2) without overflow
        ratio = np.exp(n * np.pi * (bb - 0.5)) * (1.0 + np.exp(-2.0 * n * np.pi * bb)) \
            / (1.0 + np.exp(-n * np.pi))
        out[s:s + chunk] = (np.pi ** 3 / 32.0) * (1.0 - 4.0 * aa[:, 0] ** 2) \
            - (ratio * np.cos(n * np.pi * aa)) @ coef
    return (48.0 / np.pi ** 3) * out.reshape(shape) / _mean_factor(nterms)


def centreline_to_mean(nterms=200):
    """u(0, 0)/ū of the square duct (≈ 2.0962)."""
    return float(duct_velocity(0.0, 0.0, nterms))
