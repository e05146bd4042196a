"""DEM / particle-tracking verification cases (Shi et al. 2025; Marijnissen & Rojek 2016; docs/dem.md).

- ``dem-terminal-velocity``: Stokes settling of 1 um coal in air with dt = 200 tau_p (stiff,
  exponential drag update) vs v_t = (rho_p - rho_f) g d^2/(18 mu).
- ``dem-solid-body-rotation``: heavy particle in solid-body rotation (Stokes drag, pressure gradient,
  virtual mass), exponential-midpoint scheme, vs the exact complex-exponential solution.
- ``dem-hertz-pair``: Chung & Ooi (2011) test 1 (two glass spheres at +-10 m/s): peak overlap,
  peak force and duration vs the published Hertz values.
- ``dem-oblique-sliding``: Kharaz et al. (2001) Al2O3 on Al alloy at 60 deg (gross sliding):
  tangential restitution vs rigid-body theory 1 - mu (1 + e_n)/tan(theta).
"""
from __future__ import annotations

import cmath
import math

import numpy as np

from . import register, result


def _dem():
    from fullmodels.dem import contacts, fields, tracking
    return contacts, fields, tracking


@register("dem-terminal-velocity")
def terminal_velocity(level):
    C, F, T = _dem()
    d, rho = 1e-6, 1550.0
    p = T.Particles.create(np.zeros((1, 3)), diameter=d, density=rho)
    res = T.track(F.Uniform(), T.AIR, p, drag="stokes", dt=1e-3, t_end=0.05, record_every=50)
    ref = (rho - T.AIR.rho) * 9.81 * d * d / (18 * T.AIR.mu)
    return [result("dem-terminal-velocity", {"d": d, "rho_p": rho, "dt/tau_p": 1e-3 / (
        rho * d * d / (18 * T.AIR.mu))}, float(-res.final.v[0, 2]), ref, 1e-10,
        "Stokes law v_t = (rho_p - rho_f) g d^2 / (18 mu)")]


@register("dem-solid-body-rotation")
def solid_body_rotation(level):
    C, F, T = _dem()
    d, rho_p, om = 200e-6, 1400.0, 20.0
    tau = rho_p * d * d / (18 * T.WATER.mu)
    r = T.WATER.rho / rho_p
    dt = 2.5e-4 if level == "fast" else 6.25e-5
    p = T.Particles.create([[0.01, 0, 0]], diameter=d, density=rho_p)
    res = T.track(F.SolidBodyRotation(om), T.WATER, p, drag="stokes",
                  forces=("pressure-gradient", "virtual-mass"), dt=dt, t_end=0.5,
                  scheme="midpoint", record_every=int(round(0.5 / dt)))
    a, b, c = 1 + 0.5 * r, 1 / tau, -1j * om / tau + 1.5 * r * om ** 2
    s = cmath.sqrt(b * b - 4 * a * c)
    l1, l2 = (-b + s) / (2 * a), (-b - s) / (2 * a)
    B = -l1 * 0.01 / (l2 - l1)
    z = (0.01 - B) * cmath.exp(l1 * 0.5) + B * cmath.exp(l2 * 0.5)
    got = complex(res.final.x[0, 0], res.final.x[0, 1])
    return [result("dem-solid-body-rotation", {"dt": dt, "t": 0.5}, abs(got), abs(z), 1e-5,
                   "exact solution (1 + Cm r) l^2 + l/tau - i Om/tau + (1 + Cm) r Om^2 = 0 of the "
                   "Maxey & Riley (1983) equation without the history term, in solid-body rotation")]


@register("dem-hertz-pair")
def hertz_pair(level):
    C, F, T = _dem()
    glass = C.MATERIALS["glass-chung-ooi"]
    R = 0.01
    frac = 0.05 if level == "fast" else 0.01
    p = T.Particles.create([[-R - 1e-9, 0, 0], [R + 1e-9, 0, 0]], diameter=2 * R,
                           density=glass.rho, velocity=[[10, 0, 0], [-10, 0, 0]], material=glass)
    dtc = frac * C.rayleigh_time_step(R, glass)
    n = int(math.ceil(150e-6 / dtc))
    res = T.track(None, T.VACUUM, p, forces=(), dt=dtc, t_end=n * dtc,
                  contact_fraction=frac, particle_contacts=C.ParticleContact(1.0, 0.0, 0.0))
    gap = res.positions[:, 1, 0] - res.positions[:, 0, 0] - 2 * R
    computed = {"delta_max": float(-gap.min()), "F_max": float(res.peak_force.max()),
                "t_c": float((gap < 0).sum() * dtc)}
    ref = {"delta_max": 274.1e-6, "F_max": 10.70e3, "t_c": 40.34e-6}
    return [result("dem-hertz-pair", {"contact_fraction": frac}, computed, ref,
                   0.02 if level == "fast" else 5e-3,
                   "Chung & Ooi (2011) Granular Matter 13:643, test 1 (Hertz theory values)")]


@register("dem-oblique-sliding")
def oblique_sliding(level):
    C, F, T = _dem()
    a, al = C.MATERIALS["alumina-kharaz"], C.MATERIALS["aluminium-alloy-kharaz"]
    R, mu, th = 2.5e-3, 0.092, math.radians(60.0)
    vn, vt = 3.9 * math.cos(th), 3.9 * math.sin(th)
    wall = C.Plane((0, 0, 0), (0, 0, 1), contact=C.WallContact(al, 0.98, mu, 0.0))
    p = T.Particles.create([[0, 0, R + 1e-9]], diameter=2 * R, density=a.rho,
                           velocity=(vt, 0, -vn), material=a)
    res = T.track(F.Uniform(), T.Fluid(0.0, 1e-20), p, forces=(), walls=[wall], dt=2e-5,
                  t_end=2e-4, contact_fraction=0.05)
    en = res.final.v[0, 2] / vn
    return [result("dem-oblique-sliding", {"theta_deg": 60, "mu": mu},
                   float(res.final.v[0, 0] / vt), 1 - mu * (1 + en) / math.tan(th), 5e-3,
                   "rigid-body gross-sliding theory (Maw et al. 1976; Kharaz et al. 2001 "
                   "Powder Technol. 120:281; Chung & Ooi 2011 test 4)")]
