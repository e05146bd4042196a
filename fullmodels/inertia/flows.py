"""Undisturbed channel flows of the inertial-lift model, in the model's units.

Lengths in units of the half-width ℓ of the slit (walls at y = ±1), velocities in units of the
centreline velocity U_m; flow along +x. Each flow gives its velocity and gradient at points of
shape (..., 3), the form :func:`fullmodels.inertia.reciprocal.reciprocal_integral` evaluates at
quadrature points.
"""
from __future__ import annotations

import numpy as np


class PlanePoiseuille:
    """Plane Poiseuille flow between walls at y = ±1: u = (1 − y²) e_x (centreline velocity 1).

    A quadratic field: the Q2 nodal interpolant of the FEM mesh represents it exactly, so the FCM
    averages of the nodal field are those of the exact flow (to the envelope quadrature).
    """

    #: U_m / ū of the plane profile (mean 2/3 of the maximum)
    centreline_to_mean = 1.5

    def velocity(self, x):
        x = np.asarray(x, dtype=float)
        u = np.zeros_like(x)
        u[..., 0] = 1.0 - x[..., 1] ** 2
        return u

    def gradient(self, x):
        """``G[..., i, j] = d u_i / d x_j``."""
        x = np.asarray(x, dtype=float)
        g = np.zeros(x.shape + (3,))
        g[..., 0, 1] = -2.0 * x[..., 1]
        return g


class SquareDuctPoiseuille:
    """Poiseuille flow in the square duct |y|, |z| < 1/2 (lengths in the side H), scaled to
    centreline velocity 1: the series of :mod:`problems.duct` (White 2006, eq. 3-48) divided by
    u(0, 0)/ū. Not a polynomial: its Q2 interpolant (the FCM background) differs from it by
    O(h³); the reciprocal integral uses the series itself at the quadrature points."""

    def __init__(self):
        from problems import duct as _duct

        self._duct = _duct
        self.centreline_to_mean = _duct.centreline_to_mean()

    def velocity(self, x):
        x = np.asarray(x, dtype=float)
        u = np.zeros_like(x)
        u[..., 0] = self._duct.duct_velocity(x[..., 1], x[..., 2]) / self.centreline_to_mean
        return u

    def gradient(self, x):
        x = np.asarray(x, dtype=float)
        g = np.zeros(x.shape + (3,))
        dy, dz = self._duct.duct_velocity_gradient(x[..., 1], x[..., 2])
        g[..., 0, 1] = dy / self.centreline_to_mean
        g[..., 0, 2] = dz / self.centreline_to_mean
        return g
