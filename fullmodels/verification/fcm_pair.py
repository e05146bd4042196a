"""fcm-pair: two equal spheres sedimenting along their line of centres vs Stimson & Jeffery (1926).

Reference: equal spheres moving with the same velocity U along their line of centres, centre
distance r, each experience ``F = 6 pi mu a U lambda(r/a)`` (exact bispherical series,
:func:`fullmodels.fcm.theory.stimson_jeffery_lambda`); for equal forces the velocity is
``6 pi mu a U / F = 1/lambda``.

Expected FCM accuracy (model error, independent of the grid): FCM with monopoles only couples the
spheres like Rotne-Prager-Yamakawa with sigma1^2 in place of a^2/3 (a few % too mobile near
contact: +3.6% at r = 2.5a); adding the stresslet (zero mean strain, Liu, Maxey & Karniadakis (2004), eq. 6) brings FCM
to within ~0.5% of the exact result for r >= 2.5a (Lomholt & Maxey, J. Comput. Phys. 184 (2003) 381,
fig. of two spheres along their line of centres -- recalled, see below for our own grid-free numbers).
Those model errors are computed here without any grid by the exact FCM in unbounded fluid
(:func:`fullmodels.fcm.spectral.grand_mobility_free`) and reported in details.

FEM model: the pair in a periodic cube of side L (line of centres along x, forces along x). The
periodic images shift the velocity by ``delta = U_FCM,free - U_FCM,periodic``, computed exactly from the
grid-free FCM (same moments, same dipole setting); the compared value is ``U_FEM + delta``. What
the grid contributes is therefore only its discretisation error (``U_FEM / U_FCM,periodic - 1``,
in details). Tolerances: with dipoles 1% (0.5% model error above + discretisation at sigma1/h ~ 1.1);
monopoles only 5% (RPY-level model error, 3.6% at r = 2.5a, known in advance).
"""
from __future__ import annotations

import functools
import math
import time

import numpy as np

from . import register, result
from ._fcm_common import make_system, run_info

SOURCE = ("Stimson & Jeffery, Proc. R. Soc. A 111 (1926) 110 (exact two-sphere series); "
          "FCM accuracy: Lomholt & Maxey, J. Comput. Phys. 184 (2003) 381")
TOL_DIPOLE = 1e-2
TOL_MONOPOLE = 5e-2
# fast: sigma1/h = 0.85; the grid's share of the error is -3.3e-4 there (-2.4e-4 at 16 cells, in
# twice the time), the rest is the FCM model's +5.3e-3
LEVEL = {"fast": dict(a_over_L=0.125, cells=12, r=(2.5,)),
         "full": dict(a_over_L=0.1, cells=28, r=(2.5, 3.0, 4.0, 6.0))}


def _spectral(Y, a, L, dipole, free):
    from fullmodels.fcm.spectral import grand_mobility_free, grand_mobility_periodic, solve_moments

    if free:   # separation along z for the azimuthal quadrature: rotate x -> z
        Yz = Y[:, [1, 2, 0]]
        M = grand_mobility_free(Yz - Yz.mean(axis=0), a)
        fdir = 2
    else:
        M = grand_mobility_periodic(Y, a, L)
        fdir = 0
    known = np.ones((2, 11), dtype=bool)
    if dipole:
        known[:, 6:] = False
    mk = np.zeros((2, 11))
    mk[:, fdir] = 1.0
    _, y = solve_moments(M, known, mk, np.zeros((2, 11)))
    return float(y[0, fdir]) * 6 * math.pi * a


def compute(a_over_L, cells, r_over_a, dipole=True, L=1.0, mu=1.0, fem=None):
    a = a_over_L * L
    if fem is None:
        fem = make_system((L, L, L), (cells,) * 3, (True, True, True), a, mu=mu, dipole=dipole, tol=1e-6)
    mesh, solver, fcm, ts = fem
    c = np.array([0.47 * L, 0.513 * L, 0.488 * L])
    d = 0.5 * r_over_a * a
    Y = np.array([c - [d, 0, 0], c + [d, 0, 0]])
    t0 = time.perf_counter()
    res = fcm.mobility(Y, [[1.0, 0, 0], [1.0, 0, 0]])
    t1 = time.perf_counter() - t0
    U = res.velocities[:, 0] * 6 * math.pi * mu * a
    per = _spectral(Y, a, L, dipole, free=False)
    free = _spectral(Y, a, L, dipole, free=True)
    info = run_info(res, mesh, fcm, ts, t1)
    info.update(U_fem=[float(u) for u in U], U_fcm_periodic_exact=per, U_fcm_free_exact=free,
                discretisation_error=float(U.mean() / per - 1), image_correction=free - per)
    return float(U.mean() + free - per), free, info


@functools.lru_cache(maxsize=2)
def _base_system(level):
    """The periodic FEM system both cases of a level share (one Stokes assembly and AMG set-up);
    each case puts its own FCMSystem (with or without dipoles) on it."""
    p = LEVEL[level]
    return make_system((1.0,) * 3, (p["cells"],) * 3, (True,) * 3, p["a_over_L"], dipole=True,
                       tol=1e-6)


def _pair_case(level, dipole):
    from fullmodels.fcm import FCMSystem
    from fullmodels.fcm.theory import stimson_jeffery_lambda

    p = LEVEL[level]
    tol, rs = (TOL_DIPOLE, p["r"]) if dipole else (TOL_MONOPOLE, p["r"][:1])
    mesh, solver, _, ts = _base_system(level)
    fem = (mesh, solver, FCMSystem(solver, p["a_over_L"], dipole=dipole, tol=1e-6), ts)
    comp, ref, det = {}, {}, {}
    for r in rs:
        key = f"r/a={r}"
        comp[key], free, info = compute(p["a_over_L"], p["cells"], r, dipole=dipole, fem=fem)
        ref[key] = 1.0 / stimson_jeffery_lambda(r)
        info["fcm_model_error_gridfree"] = free / ref[key] - 1
        det[key] = info
    return [result("fcm-pair" if dipole else "fcm-pair-monopole",
                   {"quantity": "6 pi mu a U / F (each sphere)", "a_over_L": p["a_over_L"],
                    "cells_per_side": p["cells"], "dipole": dipole,
                    "box": "periodic cube + exact image correction"},
                   comp, ref, tol, SOURCE, det)]


@register("fcm-pair")
def case(level):
    """Force and stresslet (the FCM of the pumps): 1% of Stimson & Jeffery."""
    return _pair_case(level, dipole=True)


@register("fcm-pair-monopole")
def case_monopole(level):
    """Monopoles only: the RPY-level model error (3.6% at r = 2.5a) within 5%."""
    return _pair_case(level, dipole=False)
