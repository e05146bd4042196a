"""O(Re_p) inertial lift on a sphere in square-duct Poiseuille flow (the channel of Hood, Lee &
Roper 2015): FCM Stokes fields on the FEM duct and the reciprocal integral of
:mod:`fullmodels.inertia.channel`.

Units: lengths in the side H (cross-section |y|, |z| < 1/2), velocities in the centreline velocity
U_m = 1, µ = ρ = 1; periodic along the flow (x) with period ``box`` H. The sphere of radius a sits
at (0, y, z). c₄ = (c₄y, c₄z) in the scaling F = ρ U_m² a⁴ c₄/H² of Hood, Lee & Roper (2015) and the
Hood (2017) tables. The undisturbed flow is the Fourier series of :mod:`problems.duct` (White
2006, eq. 3-48), tabulated once at the quadrature points.
"""
from __future__ import annotations

import math

from .channel import ChannelLift
from .flows import SquareDuctPoiseuille

__all__ = ["DuctLift", "face_equilibrium", "diagonal_equilibrium"]


class DuctLift(ChannelLift):
    """A sphere of radius ``radius`` H in the square duct, ``cells_across`` cells per side (cubic
    cells; even, so the duct's axis and mid-planes are node planes) and period ``box`` H."""

    def __init__(self, radius, cells_across, box=1.5, order=4, fcm_tol=1e-5, stokes_tol=1e-8):
        from fullmodels.fem.mesh import BoxMesh

        a, L, n = float(radius), float(box), int(cells_across)
        if not (0.0 < a < 0.25):
            raise ValueError(f"radius = {radius!r} is invalid; must be in (0, 0.25) duct sides")
        if n < 2 or n % 2:
            raise ValueError(f"cells_across = {cells_across!r} is invalid; must be an even integer >= 2")
        nx = max(2, int(math.ceil(L * n - 1e-9)))
        nx += nx % 2
        self.box = L
        mesh = BoxMesh((L, 1.0, 1.0), (nx, n, n), (True, False, False), (-0.5 * L, -0.5, -0.5))
        super().__init__(a, mesh, SquareDuctPoiseuille(), (1, 2), 1.0, order=order, fcm_tol=fcm_tol,
                         stokes_tol=stokes_tol, tabulate=True)

    def on_node_plane(self, c):
        """True if the cross-section coordinate c is a plane of Q2 nodes."""
        k = (0.5 + c) * 2 * self.mesh.cells[1]
        return abs(k - round(k)) < 1e-9

    def lift(self, y, z, radii=()):
        """:meth:`ChannelLift.lift_at` at (0, y, z); ``c4`` = [c₄y, c₄z]."""
        lim = 0.5 - self.radius
        if not (abs(y) < lim and abs(z) < lim):
            raise ValueError(f"(y, z) = ({y!r}, {z!r}) is invalid; the sphere must lie inside the duct: "
                             f"|y|, |z| < {lim:g}")
        return self.lift_at((0.0, float(y), float(z)), radii)


def _across(model, res, root, d, component, point):
    """A lift component off the symmetry line at the root, linear in the line coordinate between
    the two node planes that bracket it (``point(c)`` gives the off-line (y, z) for plane c)."""
    lo = math.floor((root + 0.5) / d) * d - 0.5
    vals = []
    for c in (lo, lo + d):
        p = point(c)
        res[p] = model.lift(*p)
        vals.append(component(res[p]["c4"]))
    t = (root - lo) / d
    return (1.0 - t) * vals[0] + t * vals[1]


def face_equilibrium(model, start=0.3, min_gap=0.5):
    """Equilibrium on the face-centred line z = 0 (c₄z = 0 there by symmetry): the root of c₄y(y, 0)
    on node planes (:func:`fullmodels.inertia.equilibrium.root_on_node_planes`), its kind along
    the line, and the cross-line component c₄z one node plane off the line (z = +h/2) at the
    root, interpolated linearly between the two node planes that bracket it (negative: pushed
    back to the line, i.e. stable across it).
    Returns a dict with ``y``, ``along``, ``across_c4z``, ``stable`` and the samples."""
    from .equilibrium import root_on_node_planes

    d = 0.5 / model.mesh.cells[1]
    res = {}

    def c4(y):
        res[(y, 0.0)] = model.lift(y, 0.0)
        return res[(y, 0.0)]["c4"][0]

    y, samples, kind = root_on_node_planes(c4, d, 0.5, 0.5 - model.radius, start,
                                           keep_out=min_gap * model.radius)
    across = _across(model, res, y, d, lambda c: c[1], lambda yy: (yy, d))
    return {"y": y, "along": kind, "across_c4z": across, "across_at": [y, d],
            "stable": kind == "stable" and across < 0, "c4_line": samples,
            "points": {f"{p[0]:.6f},{p[1]:.6f}": r["c4"] for p, r in res.items()}}


def diagonal_equilibrium(model, start=0.3, min_gap=0.5):
    """Equilibrium on the diagonal y = z = r: the root of the radial component (c₄y + c₄z)/√2 on
    node planes, its kind along the diagonal, and the component across it, (c₄y − c₄z)/√2, at
    (r_k + h/2, r_k − h/2) with r_k the plane nearest the root (positive: pushed away from the
    diagonal toward the face y, i.e. unstable across it: with a stable radial root, a saddle);
    interpolated linearly in r between the node planes that bracket the root."""
    from .equilibrium import root_on_node_planes

    d = 0.5 / model.mesh.cells[1]
    res = {}

    def radial(r):
        res[(r, r)] = model.lift(r, r)
        c = res[(r, r)]["c4"]
        return (c[0] + c[1]) / math.sqrt(2.0)

    r, samples, kind = root_on_node_planes(radial, d, 0.5, 0.5 - model.radius, start,
                                           keep_out=min_gap * model.radius)
    across = _across(model, res, r, d, lambda c: (c[0] - c[1]) / math.sqrt(2.0),
                     lambda rr: (rr + d, rr - d))
    return {"r": r, "along": kind, "across_c4": across, "across_at": [r + d, r - d],
            "saddle": kind == "stable" and across > 0, "c4_radial": samples,
            "points": {f"{p[0]:.6f},{p[1]:.6f}": rr["c4"] for p, rr in res.items()}}


#: (a/H, cells per side) of the duct study: σ₁/h = 1.02, 0.90, 0.85 (at 0.68 on 8/12/16 cells the
#: weak component across the diagonal, one node plane off it, came out negative at a/H = 0.15 and
#: 0.1: docs/inertia.md); period 1.5 H
DUCT_SIZES = ((0.15, 12), (0.1, 16), (0.075, 20))


def duct_equilibria(sizes=DUCT_SIZES, box=1.5):
    """Face-centred and diagonal equilibria at each (a/H, cells) of ``sizes`` and the face
    position extrapolated to a → 0 (line through the two smallest radii, as for the slit;
    :func:`fullmodels.inertia.equilibrium.extrapolate_to_point_particle`). Returns a dict."""
    from .equilibrium import extrapolate_to_point_particle

    out = []
    for a, n in sizes:
        model = DuctLift(a, n, box=box)
        out.append({"radius": a, "cells": list(model.mesh.cells),
                    "sigma1_over_h": round(model.disturbance_fcm.sigma_over_h, 3),
                    "face": face_equilibrium(model), "diagonal": diagonal_equilibrium(model)})
        del model
    small = sorted(out, key=lambda d: d["radius"])[:2]
    face0 = extrapolate_to_point_particle([d["radius"] for d in small], [d["face"]["y"] for d in small])[0]
    diag0 = extrapolate_to_point_particle([d["radius"] for d in small], [d["diagonal"]["r"] for d in small])[0]
    return {"sizes": out, "face_a_to_0": face0, "diagonal_a_to_0": diag0, "box_over_H": box}
