"""O(Re_p) lift on an FCM sphere in a straight channel: the three Stokes problems and eq. (1) of
:mod:`fullmodels.inertia.reciprocal`, for any box mesh periodic along the flow (x) with no-slip
walls across it (the slit: :mod:`.slit`; the square duct: :mod:`.duct`).

Per position Y (:meth:`ChannelLift.lift_at`):

1. the Stokes disturbance u₀ of the neutrally buoyant, force- and torque-free FCM sphere in the
   flow (:class:`fullmodels.fcm.FCMSystem` mobility problem with F = T = 0 and the channel profile
   as a :class:`fullmodels.fcm.NodalFlow` background; the stresslet solves the zero mean strain
   condition, Liu, Maxey & Karniadakis (2004), eq. 6), and its velocity U_p;
2. for each wall-normal axis k the auxiliary Stokes field û_k of a unit force e_k on the
   torque-free sphere, with particle velocities Û_k (the lateral mobility matrix M_jk = e_j·Û_k);
3. v_k = −ρ ∫ û_k·f(u₀) dV (the O(Re) lateral velocity of the force-free sphere) and the holding
   force F = M⁻¹ v.

Outputs are in the scaling of Ho & Leal (1974) and Hood, Lee & Roper (2015): F = ρ U_m² a⁴ c₄/W²,
with U_m the centreline velocity and W the channel width (slit: the wall spacing; duct: the side),
so c₄ is the leading-order (O(a⁴)) lift coefficient when a/W → 0. Units: U_m = 1, µ = ρ = 1.
"""
from __future__ import annotations

import math
import time

import numpy as np

from .reciprocal import TabulatedFlow, reciprocal_integrals

__all__ = ["ChannelLift", "RHO", "MU"]

RHO = 1.0
MU = 1.0


class ChannelLift:
    """Mesh, Stokes solver and FCM systems of one sphere radius in one channel, reused over positions.

    mesh : :class:`fullmodels.fem.mesh.BoxMesh`, periodic in x, walls on the ``lateral_axes``.
    flow : undisturbed flow along x with ``velocity(x)``, ``gradient(x)`` (:mod:`.flows`), U_m = 1.
    width : W of the c₄ scaling. tabulate : evaluate ``flow`` once at all quadrature points.
    """

    def __init__(self, radius, mesh, flow, lateral_axes, width, order=4, fcm_tol=1e-5, stokes_tol=1e-8,
                 tabulate=False):
        from fullmodels.fcm import FCMSystem, NodalFlow
        from fullmodels.fem.stokes import StokesSolver

        t0 = time.perf_counter()
        self.radius, self.order, self.width = float(radius), int(order), float(width)
        self.lateral_axes = tuple(int(k) for k in lateral_axes)
        self.mesh = mesh
        self.solver = StokesSolver(mesh, MU, tol=stokes_tol)
        self.flow = flow
        self.background = NodalFlow(flow.velocity(mesh.node_coordinates()))
        self.integrand_flow = TabulatedFlow(flow, mesh, order) if tabulate else flow
        self.disturbance_fcm = FCMSystem(self.solver, self.radius, tol=fcm_tol)
        self.aux_fcms = [FCMSystem(self.solver, self.radius, tol=fcm_tol) for _ in self.lateral_axes]
        self.setup_s = time.perf_counter() - t0

    def c4_scale(self):
        """F / c₄ in the model's units: ρ U_m² a⁴ / W²."""
        return RHO * self.radius ** 4 / self.width ** 2

    def lift_at(self, Y, radii=()):
        """Lift at the centre ``Y (3,)``: dict with ``c4`` (one entry per lateral axis), the
        velocity ``lift_velocity`` (v = M c₄ × scale), the parts of c₄, its cumulative share within
        |x − Y| < R (R = 2a, 4a and ``radii``), the mobility matrix in units of 1/(6πµa) and costs."""
        a = self.radius
        Y = np.asarray(Y, dtype=float).reshape(3)
        radii = (2.0 * a, 4.0 * a) + tuple(radii)
        t0 = time.perf_counter()
        dist = self.disturbance_fcm.mobility(Y[None], np.zeros((1, 3)), background=self.background)
        auxes = []
        for fcm, k in zip(self.aux_fcms, self.lateral_axes):
            e = np.zeros((1, 3))
            e[0, k] = 1.0
            auxes.append(fcm.mobility(Y[None], e))
        t1 = time.perf_counter()
        Up = dist.velocities[0] * np.array([1.0, 0.0, 0.0])   # the frame translates along the flow only
        ints = reciprocal_integrals(self.mesh, dist.velocity_field, [r.velocity_field for r in auxes],
                                    self.integrand_flow, Up, Y, order=self.order, radii=radii)
        M = np.array([[r.velocities[0, j] for r in auxes] for j in self.lateral_axes])
        Minv = np.linalg.inv(M)
        scale = self.c4_scale()

        def force(key):
            return Minv @ np.array([-RHO * I[key] for I in ints]) / scale

        within = {R: Minv @ np.array([-RHO * I["within"][R] for I in ints]) / scale for R in ints[0]["within"]}
        return {
            "position": Y.tolist(), "radius": a, "c4": force("total").tolist(),
            "lift_velocity": [-RHO * I["total"] for I in ints],
            "parts_c4": {k: force(k).tolist() for k in ("advection", "production", "quadratic")},
            "within_c4": {R: w.tolist() for R, w in within.items()},
            "mobility_ratio": (M * 6.0 * math.pi * MU * a).tolist(),
            "particle_velocity": dist.velocities[0].tolist(),
            "stresslet": dist.stresslets[0].tolist(),
            "lateral_velocity_stokes": [float(dist.velocities[0, k]) for k in self.lateral_axes],
            "cells": list(self.mesh.cells), "sigma1_over_h": self.disturbance_fcm.sigma_over_h,
            "stokes_solves": dist.stokes_solves + sum(r.stokes_solves for r in auxes),
            "solve_s": t1 - t0, "integral_s": time.perf_counter() - t1,
        }
