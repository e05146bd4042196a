"""O(Re_p) inertial lift on a sphere in plane Poiseuille flow: FCM Stokes fields on the FEM slit.

Geometry and units: walls at y = ±ℓ (ℓ = 1, the half-width), periodic along x (flow) and z with
period ``box`` ℓ, flow u∞ = U_m (1 − y²) e_x with U_m = 1, µ = ρ = 1. The sphere (radius a = ``radius``
ℓ) sits at (0, s, 0), s = distance from the centreline. The three Stokes problems and the
reciprocal integral: :mod:`fullmodels.inertia.channel`. c₄ is in Ho & Leal's scaling
F_L = ρ U_m² a⁴ c₄(s)/W², W = 2ℓ the slit width (the normalisation of Hood, Lee & Roper (2015) and
of the Hood (2017) tables); at finite a the FCM result contains higher-order terms, of which the
FCM near field captures only part (docs/inertia.md).

Order and validity: a regular perturbation in the particle Reynolds number, valid for channel
Reynolds number Re = ρU_mℓ/µ ≪ 1 (Ho & Leal 1974): the disturbance must be Stokesian out to the walls,
which holds when the inertial (Oseen) length µ/(ρU_m) ≫ ℓ. At Re = O(10–100) the equilibria move
toward the walls (Schonberg & Hinch 1989; Asmolov 1999); results used there are extrapolated.
"""
from __future__ import annotations

import math

from .channel import RHO, ChannelLift
from .flows import PlanePoiseuille

__all__ = ["SlitLift", "slit_lift", "c4_scale"]


def c4_scale(radius):
    """F_L / c₄ in the model's units: ρ U_m² a⁴ / W², W = 2 (module docstring)."""
    return RHO * radius ** 4 / 4.0


class SlitLift(ChannelLift):
    """A sphere of radius ``radius`` ℓ in the periodic slit of period ``box`` ℓ (x and z).

    cells_across : cells between the walls (cubic cells); default from ``sigma_over_h``, the target
        σ₁/h of the FCM Gaussian (σ₁ = a/√π, rounded up to whole cells).
    fcm_tol, stokes_tol : FCM moment residual and FGMRES tolerance.
    """

    def __init__(self, radius, box=4.0, cells_across=None, sigma_over_h=0.7, order=4, fcm_tol=1e-5,
                 stokes_tol=1e-8):
        from fullmodels.fcm.theory import sigma_monopole
        from fullmodels.fem.mesh import BoxMesh

        a, L = float(radius), float(box)
        if not (0.0 < a < 0.5):
            raise ValueError(f"radius = {radius!r} is invalid; must be in (0, 0.5) half-widths")
        if not (L >= 1.0):
            raise ValueError(f"box = {box!r} is invalid; must be >= 1 half-widths")
        if cells_across is None:
            ny = max(2, int(math.ceil(2.0 * float(sigma_over_h) / sigma_monopole(a) - 1e-9)))
        else:
            ny = int(cells_across)
        nx = max(2, int(math.ceil(L * ny / 2.0 - 1e-9)))
        if nx % 2:                      # even: the particle's x = z = 0 is a mesh plane
            nx += 1
        self.box = L
        mesh = BoxMesh((L, 2.0, L), (nx, ny, nx), (True, False, True), (-0.5 * L, -1.0, -0.5 * L))
        super().__init__(a, mesh, PlanePoiseuille(), (1,), 2.0, order=order, fcm_tol=fcm_tol,
                         stokes_tol=stokes_tol)
        self.aux_fcm = self.aux_fcms[0]

    def on_node_plane(self, s):
        """True if y = s is a plane of Q2 nodes (multiples of h/2 from the wall)."""
        k = (1.0 + s) * self.mesh.cells[1]
        return abs(k - round(k)) < 1e-9

    def lift(self, s, radii=(0.5, 1.0, 1.5, 2.0)):
        """Lift at distance ``s`` (half-widths) from the centreline: :meth:`ChannelLift.lift_at` with
        scalars (``c4``, ``lift_force``, ``lift_velocity``, ``mobility_ratio``, the parts and the
        cumulative shares ``within_c4`` for R = 2a, 4a and ``radii``)."""
        a = self.radius
        if not (abs(s) < 1.0 - a):
            raise ValueError(f"s = {s!r} is invalid; the sphere must lie inside the slit: |s| < {1 - a:g}")
        r = self.lift_at((0.0, float(s), 0.0), radii)
        c4 = r["c4"][0]
        return {
            "s": float(s), "radius": a, "box": self.box, "c4": c4, "lift_force": c4 * self.c4_scale(),
            "lift_velocity": r["lift_velocity"][0], "mobility_ratio": r["mobility_ratio"][0][0],
            "parts_c4": {k: v[0] for k, v in r["parts_c4"].items()},
            "within_c4": {R: v[0] for R, v in r["within_c4"].items()},
            "particle_velocity": r["particle_velocity"], "stresslet_xy": r["stresslet"][0][1],
            "transverse_velocity": r["lateral_velocity_stokes"][0], "cells": r["cells"],
            "sigma1_over_h": r["sigma1_over_h"], "stokes_solves": r["stokes_solves"],
            "solve_s": r["solve_s"], "integral_s": r["integral_s"],
        }


def slit_lift(radius, positions, box=4.0, sigma_over_h=0.7, order=4):
    """c₄ and details at each of ``positions`` (list of dicts, :meth:`SlitLift.lift`)."""
    model = SlitLift(radius, box=box, sigma_over_h=sigma_over_h, order=order)
    return [model.lift(s) for s in positions]
