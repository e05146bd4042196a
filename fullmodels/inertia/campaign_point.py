"""The square-duct lift as one campaign point: (β, y, z) -> the O(Re_p) lift coefficients of a
rigid, neutrally buoyant, force- and torque-free sphere (:class:`.duct.DuctLift`).

``run_point({"beta", "y", "z", "resolution"?})`` (β = D/H = 2a/H; y, z the centre in units of H,
|y|, |z| < (1 - β)/2) returns

* ``c_L_y``, ``c_L_z``: the force coefficient c_L = c₄ of F = ρ U_m² a⁴ c_L/H² (Hood, Lee & Roper
  2015; the holding force of :meth:`ChannelLift.lift_at`);
* ``c_v_y``, ``c_v_z``: the velocity coefficient c_v = (6πµa M) c_L, M the FCM sphere's 2 × 2
  lateral mobility at (y, z) (wall-corrected), so the lift velocity of the force-free sphere is
  v_L = ρ U_m² a³ c_v/(6πµ H²) (:mod:`problems.inertia`, eq. 2);
* the mobility (units of 1/(6πµa)), σ₁/h, the cells and the cost.

Resolutions: ``"validated"`` (the default) takes the cells per side n (even) of the smallest
σ₁/h >= 0.84, σ₁ = a/√π the FCM monopole width: the duct study's resolutions
(:data:`.duct.DUCT_SIZES`, σ₁/h = 0.85–1.02, where the face centres came out stable and the
diagonal points saddles; docs/inertia.md) — 20, 16, 12, 10 cells at β = 0.15, 0.2, 0.25, 0.3;
``"coarse"`` σ₁/h >= 0.6 (tests; the equilibria converge to ~5e-3 H there, the amplitude not).
Period 1.5 H along the flow.
"""
import math
import time

from problems.inertia import PARAMETERS

from ..model_spec import ModelSpec

# Version of the model's results (part of every campaign record's key); bump it when results
# change (docs/migration.md, "Model version", the project's rule).
MODEL_VERSION = "inertial-lift-1.0"
RESOLUTIONS = {"validated": 0.84, "coarse": 0.6}   # target σ₁/h
BOX = 1.5                                          # period along the flow, units of H

OUTPUTS = {
    "c_L_y": ("1", "lift force coefficient, y component: F_y = rho U_m^2 a^4 c_L_y / H^2"),
    "c_L_z": ("1", "lift force coefficient, z component"),
    "c_v_y": ("1", "lift velocity coefficient, y: v_y = rho U_m^2 a^3 c_v_y / (6 pi mu H^2)"),
    "c_v_z": ("1", "lift velocity coefficient, z component"),
    "mobility_ratio": ("1", "2 x 2 lateral mobility of the FCM sphere in units of 1/(6 pi mu a)"),
    "sigma1_over_h": ("1", "FCM monopole width over the element size"),
    "cells": ("1", "FEM cells (x, y, z)"),
    "stokes_solves": ("1", "Stokes solves of the point"),
    "wall_time_s": ("s", "wall time of the point"),
}


def cells_across(radius, sigma_over_h):
    """The smallest even number of cells per side with σ₁/h >= ``sigma_over_h``."""
    n = int(math.ceil(float(sigma_over_h) * math.sqrt(math.pi) / float(radius) - 1e-9))
    return max(4, n + n % 2)


def run_point(params):
    """One position (module docstring); ``ValueError`` names a bad or missing parameter."""
    from .duct import DuctLift

    p = dict(params)
    missing = [k for k in ("beta", "y", "z") if k not in p]
    if missing:
        raise ValueError(f"run_point params lack {missing}; required keys are beta, y, z")
    unknown = sorted(set(p) - {"beta", "y", "z", "resolution"})
    if unknown:
        raise ValueError(f"run_point: unknown key(s) {unknown}; accepted: beta, y, z, resolution")
    v = PARAMETERS.check(beta=p["beta"], y=p["y"], z=p["z"])
    res = p.get("resolution") or "validated"
    if res not in RESOLUTIONS:
        raise ValueError(f"resolution = {res!r}; accepted: {', '.join(RESOLUTIONS)}")
    a = 0.5 * v["beta"]
    if not (max(abs(v["y"]), abs(v["z"])) < 0.5 - a):
        raise ValueError(f"(y, z) = ({v['y']!r}, {v['z']!r}) is on or outside a wall: the sphere "
                         f"needs |y|, |z| < (1 - beta)/2 = {0.5 - a:g}")
    t0 = time.perf_counter()
    model = DuctLift(a, cells_across(a, RESOLUTIONS[res]), box=BOX)
    r = model.lift(v["y"], v["z"])
    M = r["mobility_ratio"]
    cL = r["c4"]
    cv = [M[0][0] * cL[0] + M[0][1] * cL[1], M[1][0] * cL[0] + M[1][1] * cL[1]]
    return {"c_L_y": cL[0], "c_L_z": cL[1], "c_v_y": cv[0], "c_v_z": cv[1], "mobility_ratio": M,
            "sigma1_over_h": r["sigma1_over_h"], "cells": r["cells"],
            "stokes_solves": r["stokes_solves"], "wall_time_s": time.perf_counter() - t0}


run_point.model_version = MODEL_VERSION

# the declaration campaigns run (fullmodels.model_spec)
MODEL = ModelSpec("inertial-lift", MODEL_VERSION, run_point, PARAMETERS, OUTPUTS,
                  resolutions=tuple(RESOLUTIONS),
                  citation="Ho & Leal (1974); Hood, Lee & Roper (2015), section 2 (O(Re_p) lift "
                           "by the reciprocal theorem)")
