"""Verification cases of the elastic-particle migration model (fullmodels/migration).

* ``migration-taylor``: the neo-Hookean particle in unbounded simple shear for the interior
  viscosity ratios λ = 1 and 0 (fullmodels/migration/particle.py): steady Taylor deformation vs
  small-deformation theory D = (5/4) µγ̇/G (Gao, Hu & Ponte Castañeda 2011) at µγ̇/G = 0.01
  (λ = 1), 0.05 and 0.001 (both λ), tolerance 5%; orientation 45° − θ vs (2λ + 3)Ca/4 rad
  (Roscoe 1967, linear limit; :func:`orientation_offset`) at Ca = 0.05, tolerance 15%, and the
  ratio of the two offsets, 3/5, tolerance 5%; rigid limit (Ca = 0.001): rotation at half the
  vorticity (Jeffery 1922) and the same deformation for both λ, tolerance 1%.
* ``migration-duct-wall``: the FEM wall correction at the centre of the square duct for a point
  force along the axis, u_w = -k F/(6πµl) with l the half-side; k = 1.903 (Haberman & Sayre 1958;
  Happel & Brenner 1965, §7-4); tolerance 1%.
"""
from __future__ import annotations

import math

import numpy as np

from . import register, result

# fast: the campaigns' coarse particle (305 nodes), 4.3 s for the lambda = 1 runs alone (idle machine);
# with the lambda = 0 and rigid-limit runs 5.6 s CPU (load 10); 598 nodes took 14 s (within 2.8 %)
LEVEL_SHELLS = {"fast": 4, "full": 6}
LEVEL_FEM = {"fast": (16, 8, 8), "full": (24, 12, 12)}


def _shear_run(ca, lam, level, t_end, record_every=5):
    """The particle (radius 1/2 in the units of the shear flow) in unbounded simple shear
    u = y e_x: Taylor deformation and orientation (degrees from the flow) averaged over the last
    four samples, and the material's angular velocity about the centroid at the end (the rigid
    rotation fitted to the node velocities, I⁻¹ Σ r × u)."""
    from fullmodels.migration.particle import ElasticParticle, SimpleShear, simulate

    p = ElasticParticle(0.5, ca, n_shells=LEVEL_SHELLS[level], interior_viscosity_ratio=lam)
    flow = SimpleShear(1.0)
    run = simulate(p, flow, p.x_ref, t_end, 0.05, record_every=record_every)
    angle = np.mean([math.degrees(math.atan2(m[1], m[0])) for m in run.major[-4:]])
    x = run.x_final
    r = x - p.centroid(x)
    inertia = np.eye(3) * np.sum(r * r) - r.T @ r
    omega = np.linalg.solve(inertia, np.cross(r, p.rhs(x, flow)).sum(axis=0))
    return dict(D=float(run.deformation[-4:].mean()), angle=float(angle), omega_z=float(omega[2]),
                n_nodes=p.mesh.n_nodes)


def orientation_offset(ca, lam):
    """45° minus the steady orientation of a Kelvin–Voigt sphere (modulus G, interior viscosity
    λµ) in simple shear, leading order in Ca = µγ̇/G, in degrees: (2λ + 3) Ca/4 rad.

    Derivation (Roscoe 1967, linear limit; Goddard & Miller 1967): the sphere deforms
    homogeneously with strain e; the traction balance of a sphere with uniform interior stress
    gives (2λ + 3)µ ė + 2G e = 5µE∞ (for λ = 0 and steady e: D = (5/4)Ca), with ė the co-rotational
    rate in the vorticity ω = γ̇/2. In steady tank-treading (2λ + 3)µ(e W − W e) + 2G e = 5µE∞, so
    tan 2θ = 1/k, k = (2λ + 3)Ca/2, and 45° − θ = ½ atan k ≈ (2λ + 3)Ca/4. For λ = 0 this is
    Escott & Wilson (2024)'s π/4 − 3Ca/4 for a linearly elastic sphere in a Newtonian fluid."""
    return math.degrees((2.0 * lam + 3.0) * ca / 4.0)


@register("migration-taylor")
def taylor(level):
    """Elastic sphere in unbounded simple shear for the interior viscosity ratios λ = 1 (the
    fluid's viscosity) and 0 (purely elastic): Taylor deformation, orientation, rigid limit."""
    runs = {(lam, ca): _shear_run(ca, lam, level, 2.0)
            for lam, ca in ((1.0, 0.01), (1.0, 0.05), (0.0, 0.05))}
    # the deformation settles within ~5 Ca/2 (0.0025) at Ca = 0.001: 0.5 is steady
    rigid = {lam: _shear_run(1e-3, lam, level, 0.5, record_every=1) for lam in (1.0, 0.0)}
    nodes = runs[(1.0, 0.05)]["n_nodes"]
    params = {"shear": "unbounded simple shear", "K_over_G": 20, "blob_sigma_over_spacing": 0.25,
              "particle_nodes": nodes}
    label = lambda lam, ca: f"lambda={lam:g} Ca={ca:g}"  # noqa: E731
    deformation = {label(*k): r["D"] / (1.25 * k[1]) for k, r in runs.items()}
    offsets = {k: 45.0 - r["angle"] for k, r in runs.items()}
    orientation = {label(lam, ca): offsets[(lam, ca)] / orientation_offset(ca, lam)
                   for lam, ca in ((1.0, 0.05), (0.0, 0.05))}
    ratio = offsets[(0.0, 0.05)] / offsets[(1.0, 0.05)]
    # rigid limit: rotation at half the vorticity, and the interior viscosity no longer matters
    # (D at Ca = 0.001 itself is at the mesh's resolution: D/(5/4 Ca) = 1.04-1.06 over the run)
    spin = {f"Omega_z/(-gamma/2) lambda={lam:g} Ca=0.001": -r["omega_z"] / 0.5
            for lam, r in rigid.items()}
    spin["D(lambda=0)/D(lambda=1) Ca=0.001"] = rigid[0.0]["D"] / rigid[1.0]["D"]
    details = {"orientation_deg": {label(*k): r["angle"] for k, r in runs.items()},
               "D_over_5Ca_4_at_0.001": {f"lambda={lam:g}": r["D"] / 1.25e-3
                                         for lam, r in rigid.items()}}
    return [
        result("migration-taylor deformation", params, deformation,
               {k: 1.0 for k in deformation}, 0.05,
               "small-deformation theory of an elastic sphere in shear (Gao, Hu & Ponte Castañeda "
               "2011; Roscoe 1967): D = (5/4) mu gamma_dot / G for every interior viscosity",
               details),
        # the orientation offset is small (2-4 deg) and the 305-node mesh's anisotropy moves it by
        # 6-10 % (1035 nodes: 3 %); the tolerance separates lambda = 0 from 1 (40 % apart)
        result("migration-taylor orientation", params, orientation,
               {k: 1.0 for k in orientation}, 0.15,
               "Roscoe (1967) linear limit, Kelvin-Voigt sphere: 45 deg - theta = (2 lambda + 3) "
               "Ca/4 rad (Escott & Wilson 2024: 3 Ca/4 for lambda = 0)"),
        result("migration-taylor orientation ratio lambda 0/1", params, ratio, 0.6, 0.05,
               "Roscoe (1967) linear limit: (45 deg - theta) at lambda = 0 over lambda = 1 is 3/5"),
        result("migration-taylor rigid limit", params, spin,
               {k: 1.0 for k in spin}, 0.01,
               "rigid-sphere limit Ca -> 0: the particle rotates with half the vorticity, "
               "Omega_z = -gamma_dot/2 (Jeffery 1922), and its deformation does not depend on its "
               "interior viscosity (Roscoe 1967: D ratio 1 + O(Ca^2))"),
    ]


@register("migration-duct-wall")
def duct_wall(level):
    from fullmodels.migration.walls import DuctWallCorrection

    w = DuctWallCorrection(length=2.0, cells=LEVEL_FEM[level], tol=1e-8)
    x = np.zeros((1, 3))
    w.update(x, np.array([[1.0, 0.0, 0.0]]), np.zeros(3), 1e-4)
    u = w.velocity(x)[0]
    k = float(-u[0] * 6.0 * math.pi * 0.5)
    return [result("migration-duct-wall", {"box": "2H x H x H closed", "cells": LEVEL_FEM[level]},
                   k, 1.903, 0.01,
                   "Haberman & Sayre 1958; Happel & Brenner 1965 §7-4: square duct, k = 1.903",
                   {"iterations": w.iterations})]
