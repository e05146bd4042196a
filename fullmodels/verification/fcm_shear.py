"""fcm-shear: a force- and torque-free FCM sphere in linear flows, and the rotational drag.

References (rigid sphere, unbounded Stokes flow):
* rotation: a torque-free sphere in simple shear ``u = gamma y e_x`` rotates at half the
  vorticity, ``Omega_z = -gamma/2`` (Faxen's second law; Jeffery 1922);
* stresslet: a rigid sphere in a pure strain E carries ``S = (20/3) pi mu a^3 E`` (Batchelor 1970,
  J. Fluid Mech. 41, 545); simple shear has the same S (its rotational part only spins the sphere);
* rotational drag: ``Omega = T / (8 pi mu a^3)``.
FCM with sigma2 = a/(6 sqrt(pi))^(1/3) reproduces all three exactly for an isolated sphere
(Lomholt & Maxey 2003; checked grid-free in tests/fullmodels/fcm/test_theory_spectral.py).

FEM model: periodic cube of side L, the linear background flow imposed analytically
(:class:`fullmodels.fcm.LinearFlow`, its Gaussian averages are exact for a linear field) and the
periodic disturbance solved by FEM; the sphere sits at a generic off-node position. The periodic
images change S and Omega(T) by a factor ``c`` that the exact grid-free periodic FCM model
(:mod:`fullmodels.fcm.spectral`) gives (``c = 1 + O((a/L)^3)``); the computed values are multiplied by
that factor (reported in details) before comparison with the unbounded references. Tolerance 1%:
Gaussian-weighted velocity *gradients* converge more slowly than velocities (one order of h less).
"""
from __future__ import annotations

import math
import time

import numpy as np

from . import register, result
from ._fcm_common import make_system, run_info

SOURCE = ("Batchelor, J. Fluid Mech. 41 (1970) 545 (S = 20/3 pi mu a^3 E); Jeffery, Proc. R. Soc. A 102 "
          "(1922) 161 (Omega = vorticity/2); Stokes rotational drag 8 pi mu a^3")
TOLERANCE = 1e-2
LEVEL = {"fast": (0.2, 10), "full": (0.1, 24)}


def compute(a_over_L, cells, L=1.0, mu=1.0):
    from fullmodels.fcm import STRESSLET_BASIS, LinearFlow
    from fullmodels.fcm.spectral import grand_mobility_periodic

    a = a_over_L * L
    mesh, solver, fcm, ts = make_system((L, L, L), (cells,) * 3, (True, True, True), a, mu=mu, tol=1e-6)
    Y = np.array([[0.437 * L, 0.521 * L, 0.469 * L]])
    gamma = 1.0
    M = grand_mobility_periodic(Y, a, L, mu=mu)
    out, info = {}, {}
    # simple shear u = gamma y e_x
    t0 = time.perf_counter()
    shear = LinearFlow(gradient=[[0, gamma, 0], [0, 0, 0], [0, 0, 0]], origin=tuple(Y[0]))
    r = fcm.mobility(Y, np.zeros((1, 3)), background=shear)
    info["shear"] = run_info(r, mesh, fcm, ts, time.perf_counter() - t0)
    S_ref = 20.0 / 3.0 * math.pi * mu * a ** 3 * 0.5 * gamma
    c_xy = float(M[8, 8] * 20.0 / 3.0 * math.pi * mu * a ** 3)        # basis 2 = (xy + yx)/sqrt 2
    out["shear_Omega_z/(-gamma/2)"] = float(r.angular_velocities[0, 2] / (-0.5 * gamma))
    out["shear_S_xy/(20/3 pi mu a^3 E_xy)"] = float(r.stresslets[0, 0, 1] * c_xy / S_ref)
    info["shear"].update(S_xy_raw_over_ref=float(r.stresslets[0, 0, 1] / S_ref), periodic_factor=c_xy,
                         translation_of_free_sphere=float(np.abs(r.velocities[0] - 0).max()),
                         remaining_mean_strain=float(np.abs(r.strain_rates[0]).max()))
    # planar extension E = diag(eps, -eps, 0)
    t0 = time.perf_counter()
    eps = 1.0
    ext = LinearFlow(gradient=[[eps, 0, 0], [0, -eps, 0], [0, 0, 0]], origin=tuple(Y[0]))
    r = fcm.mobility(Y, np.zeros((1, 3)), background=ext)
    info["extension"] = run_info(r, mesh, fcm, ts, time.perf_counter() - t0)
    s0 = float(np.tensordot(r.stresslets[0], STRESSLET_BASIS[0]))     # diag(1,-1,0)/sqrt 2 component
    s0_ref = 20.0 / 3.0 * math.pi * mu * a ** 3 * eps * math.sqrt(2.0)
    c_d = float(M[6, 6] * 20.0 / 3.0 * math.pi * mu * a ** 3)
    out["extension_S/(20/3 pi mu a^3 E)"] = s0 * c_d / s0_ref
    info["extension"].update(S_raw_over_ref=s0 / s0_ref, periodic_factor=c_d,
                             off_axis_stresslet=float(np.abs(r.stresslets[0] - s0 * STRESSLET_BASIS[0]).max()
                                                      / abs(s0)))
    # rotational drag: torque T_z
    t0 = time.perf_counter()
    T = 8.0 * math.pi * mu * a ** 3
    r = fcm.mobility(Y, np.zeros((1, 3)), torques=[[0.0, 0.0, T]])
    info["torque"] = run_info(r, mesh, fcm, ts, time.perf_counter() - t0)
    c_t = float(M[5, 5] * 8.0 * math.pi * mu * a ** 3)
    out["torque_Omega_z*8 pi mu a^3/T"] = float(r.angular_velocities[0, 2] / c_t)
    info["torque"].update(Omega_raw=float(r.angular_velocities[0, 2]), periodic_factor=c_t)
    return out, info


@register("fcm-shear")
def case(level):
    aL, n = LEVEL[level]
    comp, info = compute(aL, n)
    ref = {k: 1.0 for k in comp}
    return [result("fcm-shear",
                   {"a_over_L": aL, "cells_per_side": n, "box": "periodic cube",
                    "background": "analytic linear flow + FEM periodic disturbance", "dipole": True},
                   comp, ref, TOLERANCE, SOURCE, info)]
