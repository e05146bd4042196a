"""Verification cases of the elastic-particle migration model (fullmodels/migration).

* ``migration-taylor``: steady Taylor deformation of the neo-Hookean particle in unbounded simple
  shear vs small-deformation theory D = (5/4) µγ̇/G (Villone 2019), at µγ̇/G = 0.01 and 0.05; tolerance 5%. The particle is Kelvin–Voigt with
  interior viscosity = fluid viscosity (see fullmodels/migration/particle.py).
* ``migration-duct-wall``: the FEM wall correction at the centre of the square duct for a point
  force along the axis, u_w = -k F/(6πµl) with l the half-side; k = 1.903 (Haberman & Sayre 1958;
  Happel & Brenner 1965, §7-4); tolerance 1%.
"""
from __future__ import annotations

import math

import numpy as np

from . import register, result

# fast: the campaigns' coarse particle (305 nodes), 4.3 s; 598 nodes took 14 s (within 2.8 %)
LEVEL_SHELLS = {"fast": 4, "full": 6}
LEVEL_FEM = {"fast": (16, 8, 8), "full": (24, 12, 12)}


@register("migration-taylor")
def taylor(level):
    from fullmodels.migration.particle import ElasticParticle, SimpleShear, simulate

    out = {}
    details = {}
    for ca in (0.01, 0.05):
        p = ElasticParticle(0.5, ca, n_shells=LEVEL_SHELLS[level])
        run = simulate(p, SimpleShear(1.0), p.x_ref, 2.0, 0.05, record_every=5)
        out[f"D_over_5Ca_4_at_{ca:g}"] = float(run.deformation[-4:].mean() / (1.25 * ca))
        details[f"orientation_deg_at_{ca:g}"] = float(math.degrees(math.atan2(run.major[-1][1],
                                                                              run.major[-1][0])))
        details["n_nodes"] = p.mesh.n_nodes
    ref = {k: 1.0 for k in out}
    return [result("migration-taylor", {"shear": "unbounded simple shear", "K_over_G": 20,
                                        "blob_sigma_over_spacing": 0.25,
                                        "particle_nodes": details["n_nodes"]},
                   out, ref, 0.05, "small-deformation theory of an elastic sphere in shear (Gao, Hu & Ponte Castañeda 2011): D = (5/4) mu gamma_dot / G (elastic sphere in simple shear)", details)]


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
