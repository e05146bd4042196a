"""Undisturbed pressure-driven Stokes flow in a square duct (analytic Fourier series).

Duct cross-section |y|, |z| < 1/2 (lengths in units of the side H), flow along x, velocity in units
of the mean velocity (SPEC §3: lengths in H, velocities in ū = Q/H²). For a rectangular duct
|y| < a, |z| < b the classical series solution of ∇²u = -G/µ with u = 0 on the walls is
(e.g. White, *Viscous Fluid Flow*, eq. 3-48; Boussinesq 1868)

    u(y, z) = (16 a² G / (µ π³)) Σ_{n=1,3,5,..} (-1)^{(n-1)/2} n^{-3}
              [1 - cosh(nπz/(2a)) / cosh(nπb/(2a))] cos(nπy/(2a)),

    Q = (4 b a³ G / (3 µ)) [1 - (192 a / (π⁵ b)) Σ_{n odd} n^{-5} tanh(nπb/(2a))].

Here a = b = 1/2 and the result is scaled so that the mean velocity Q/(4ab) is 1; the centreline
velocity is then u(0, 0) ≈ 2.0962.
"""
from __future__ import annotations

import numpy as np

HALF = 0.5


def _coefficients(n_terms):
    n = 2 * np.arange(n_terms) + 1.0
    a = b = HALF
    k = n * np.pi / (2 * a)
    # pressure gradient G/µ chosen so that the mean velocity is one
    qsum = np.sum(np.tanh(n * np.pi * b / (2 * a)) / n**5)
    q = 4 * b * a**3 / 3 * (1 - 192 * a / (np.pi**5 * b) * qsum)
    g = (4 * a * b) / q  # G/µ giving mean velocity 1
    amp = 16 * a**2 * g / np.pi**3 * (-1.0) ** ((n - 1) / 2) / n**3
    return n, k, amp, g


class SquareDuctFlow:
    """Unit-mean-velocity Poiseuille flow in the square duct |y|,|z| < 1/2, direction ``sign``·x.

    ``velocity(x)`` and ``gradient(x)`` accept points of shape (..., 3). The series converges like
    n^{-3} (velocity) and n^{-2} (gradient); ``n_terms`` = 40 gives ~1e-6 relative accuracy in the
    velocity away from the corners.
    """

    def __init__(self, sign=1.0, n_terms=40):
        if sign not in (1.0, -1.0, 1, -1):
            raise ValueError(f"sign must be +1 or -1, got {sign!r}")
        self.sign = float(sign)
        self.n, self.k, self.amp, self.pressure_gradient = _coefficients(int(n_terms))

    def axial(self, y, z):
        y = np.asarray(y, dtype=float)[..., None]
        z = np.asarray(z, dtype=float)[..., None]
        # 1 - cosh(kz)/cosh(kb), written to avoid overflow: cosh(kz)/cosh(kb) with |z| <= b
        ratio = (np.exp(self.k * (np.abs(z) - HALF)) + np.exp(-self.k * (np.abs(z) + HALF))) / (
            1 + np.exp(-2 * self.k * HALF))
        return self.sign * np.sum(self.amp * (1 - ratio) * np.cos(self.k * y), axis=-1)

    def axial_gradient(self, y, z):
        """(du/dy, du/dz)."""
        y = np.asarray(y, dtype=float)[..., None]
        z = np.asarray(z, dtype=float)[..., None]
        e = 1 + np.exp(-2 * self.k * HALF)
        ratio = (np.exp(self.k * (np.abs(z) - HALF)) + np.exp(-self.k * (np.abs(z) + HALF))) / e
        dratio = np.sign(z) * self.k * (np.exp(self.k * (np.abs(z) - HALF))
                                        - np.exp(-self.k * (np.abs(z) + HALF))) / e
        dudy = -np.sum(self.amp * (1 - ratio) * self.k * np.sin(self.k * y), axis=-1)
        dudz = -np.sum(self.amp * dratio * np.cos(self.k * y), axis=-1)
        return self.sign * dudy, self.sign * dudz

    def velocity(self, x):
        x = np.asarray(x, dtype=float)
        u = np.zeros_like(x)
        u[..., 0] = self.axial(x[..., 1], x[..., 2])
        return u


def centreline_to_mean():
    """u(0,0)/ū for the square duct (≈ 2.0962, e.g. Shah & London 1978, Table 27)."""
    return float(SquareDuctFlow().axial(0.0, 0.0))
