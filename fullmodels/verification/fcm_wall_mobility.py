"""fcm-wall-mobility: an FCM sphere translating parallel to plane walls vs Faxen's wall corrections.

Geometry: a slit ``0 < z < H`` with no-slip walls, periodic in x and y with a square cell of side
``Lxy``; force along x; computed ``6 pi mu a V / F``. Two configurations with classical references
(Faxen 1923, as quoted by Happel & Brenner, "Low Reynolds Number Hydrodynamics" (1965) §7-4, and by
Faucheux & Libchaber, Phys. Rev. E 49 (1994) 5158; coefficients not re-derived here):

* midplane of the slit, half-gap l = H/2:
  ``1 - 1.004 x + 0.418 x^3 + 0.21 x^4 - 0.169 x^5``, x = a/l;
* quarter plane, distance l to the nearer wall and 3 l to the farther one (H = 4 l):
  ``1 - 0.6526 x + 0.1475 x^3 - 0.131 x^4 - 0.0644 x^5``, x = a/l.
Both series are asymptotic in a/l. The single-wall series ``1 - 9/16 x + 1/8 x^3 - 45/256 x^4 -
1/16 x^5`` (x = a/h) needs the far wall removed, which a finite box cannot do (at H = 4h it still
changes the mobility by ~5%): the full level extrapolates the sphere at h = 2a in slits of height
H = 8a, 12a, 16a to H -> infinity, ``V(H) = V_inf - c H^-p`` with the order p fitted from the three
runs (measured p ~ 2.4; exploratory -- the fitted-order extrapolation is itself uncertain by a
few 0.1%), as the separate result ``fcm-wall-mobility-single``.

Periodic images in x, y: the doubly periodic slit differs from the laterally unbounded one by
``delta = 6 pi a (3/(2 A H^3)) <z(H-z)>^2`` (A = Lxy^2, ``<.>`` over the z-marginal of the monopole
Gaussian) plus terms exponentially small in Lxy/H; derived in
:func:`fullmodels.fcm.theory.slit_periodic_correction` and subtracted. Measured (midplane, l = 2a):
the corrected value changes by 0.44% from Lxy = 2H to 2.5H, 0.08% from 2.5H to 3H and 0.015% from
3H to 3.5H, i.e. the neglected terms decay like ~3 exp(-pi Lxy/H) (0.5% at 2H, 0.02% at 3H). The
fast level uses Lxy = 2H for the quarter plane (H = 8a; ~0.5% image error left), full uses 3H.

Expected accuracy and tolerance: FCM is approximate near walls -- the Gaussian envelopes reach
beyond the particle surface (4 sigma1 = 2.26 a) and are cut by the wall (rule: ``truncate``, see
:mod:`fullmodels.fcm.system`), and the zero-mean-strain dipole captures only the first reflection
of the wall's near field. The FCM literature (Maxey & Patel 2001; Lomholt & Maxey 2003; Yeo & Maxey
2010) reports mobility errors of up to a few percent for wall distances of ~2a (recalled, not
re-checked here). Tolerance 3%, fixed a priori on that basis; the measured errors are in details.
"""
from __future__ import annotations

import math
import time

import numpy as np

from . import register, result
from ._fcm_common import cells_for, make_system, run_info

SOURCE = ("Faxen (1923) midplane and quarter-plane series, as quoted in Happel & Brenner (1965) §7-4 "
          "and Faucheux & Libchaber, PRE 49 (1994) 5158; periodic-image term derived in fullmodels/fcm/theory.py")
TOLERANCE = 3e-2
LEVEL = {
    "fast": dict(sigma_over_h=0.9, cases=(("midplane", 2.0, 3.0), ("quarter", 2.0, 2.0))),
    "full": dict(sigma_over_h=1.35, cases=(("midplane", 2.0, 3.0), ("midplane", 3.0, 3.0), ("midplane", 4.0, 3.0),
                                           ("quarter", 2.0, 3.0), ("quarter", 3.0, 3.0))),
}


def faxen_quarter_parallel(a_over_l):
    """Faxen's quarter-plane series (module docstring)."""
    x = a_over_l
    return 1.0 - 0.6526 * x + 0.1475 * x ** 3 - 0.131 * x ** 4 - 0.0644 * x ** 5


def compute(kind, l_over_a, lateral_over_H, sigma_over_h, a=1.0, mu=1.0, wall_rule="truncate"):
    from fullmodels.fcm.theory import slit_periodic_correction

    H = 2.0 * l_over_a * a if kind == "midplane" else 4.0 * l_over_a * a
    z0 = l_over_a * a
    Lxy = lateral_over_H * H
    nz, nx = cells_for(H, a, sigma_over_h), cells_for(Lxy, a, sigma_over_h)
    mesh, solver, fcm, ts = make_system((Lxy, Lxy, H), (nx, nx, nz), (True, True, False), a, mu=mu,
                                        wall_rule=wall_rule, tol=1e-4)
    t0 = time.perf_counter()
    Y = np.array([[0.5 * Lxy + 0.123 * a, 0.5 * Lxy - 0.081 * a, z0]])
    res = fcm.mobility(Y, [[1.0, 0.0, 0.0]])
    t1 = time.perf_counter() - t0
    V = float(res.velocities[0, 0]) * 6 * math.pi * mu * a
    d = slit_periodic_correction(z0, H, a, Lxy * Lxy, renormalise=(wall_rule == "renormalise"))
    info = run_info(res, mesh, fcm, ts, t1)
    info.update(H=H, Lxy=Lxy, cells=[nx, nx, nz], V_raw=V, periodic_image_term=d,
                envelope_mass_in_fluid=float(res.info["envelope_mass1"][0]),
                cross_velocity=float(np.abs(res.velocities[0, 1:]).max() * 6 * math.pi * mu * a))
    return V - d, info


def single_wall_extrapolation(h_over_a=2.0, heights=(8.0, 12.0, 16.0), lateral_over_H=2.0, sigma_over_h=0.9):
    """Sphere at distance h from the bottom wall of slits of growing height H (far wall at H - h),
    extrapolated to H -> infinity by fitting ``V(H) = V_inf - c H^-p`` through three heights
    (Richardson extrapolation with the order p estimated from the data). Returns (V_inf, details)."""
    from scipy.optimize import brentq

    from fullmodels.fcm.theory import slit_periodic_correction

    a, z0 = 1.0, h_over_a
    V, runs = [], []
    for H in heights:
        Lxy = lateral_over_H * H
        nz, nx = cells_for(H, a, sigma_over_h), cells_for(Lxy, a, sigma_over_h)
        mesh, solver, fcm, ts = make_system((Lxy, Lxy, H), (nx, nx, nz), (True, True, False), a, tol=1e-4)
        t0 = time.perf_counter()
        res = fcm.mobility([[0.5 * Lxy + 0.123 * a, 0.5 * Lxy - 0.081 * a, z0]], [[1.0, 0.0, 0.0]])
        v = float(res.velocities[0, 0]) * 6 * math.pi * a - slit_periodic_correction(z0, H, a, Lxy * Lxy)
        V.append(v)
        runs.append(dict(run_info(res, mesh, fcm, ts, time.perf_counter() - t0), H=H, Lxy=Lxy, V=v))
        del mesh, solver, fcm
    (H1, H2, H3), (V1, V2, V3) = heights, V
    ratio = (V2 - V1) / (V3 - V2)
    p = brentq(lambda q: (H1 ** -q - H2 ** -q) / (H2 ** -q - H3 ** -q) - ratio, 0.3, 8.0)
    c = (V3 - V2) / (H2 ** -p - H3 ** -p)
    return V3 + c * H3 ** -p, {"runs": runs, "fitted_order_p": p, "note": "V(H) = V_inf - c H^-p through 3 heights"}


@register("fcm-wall-mobility")
def case(level):
    from fullmodels.fcm.theory import faxen_midplane_parallel, faxen_wall_parallel

    p = LEVEL[level]
    comp, ref, det = {}, {}, {}
    for kind, l, lat in p["cases"]:
        key = f"{kind} l/a={l}"
        comp[key], info = compute(kind, l, lat, p["sigma_over_h"])
        ref[key] = faxen_midplane_parallel(1 / l) if kind == "midplane" else faxen_quarter_parallel(1 / l)
        info["rel_error"] = comp[key] / ref[key] - 1
        if kind == "quarter":
            info["single_wall_faxen_for_context"] = faxen_wall_parallel(1 / l)
        det[key] = info
    out = [result("fcm-wall-mobility",
                  {"quantity": "6 pi mu a V / F, parallel to the walls", "dipole": True, "wall_rule": "truncate",
                   "sigma1_over_h": p["sigma_over_h"], "lateral": "periodic, image term subtracted"},
                  comp, ref, TOLERANCE, SOURCE, det)]
    if level == "full":     # one wall: far wall removed by extrapolation in the slit height (3 runs, <= 1.7M DOFs)
        v, d = single_wall_extrapolation()
        out.append(result("fcm-wall-mobility-single", {"h_over_a": 2.0, "heights_over_a": [8, 12, 16],
                                                       "lateral": "2H, image term subtracted"},
                          {"single wall h/a=2.0": v}, {"single wall h/a=2.0": faxen_wall_parallel(0.5)},
                          TOLERANCE, "Faxen (1923) single-wall series, Happel & Brenner (1965) eq. 7-4.28", d))
    return out
