r"""numba kernels of the one-way tracker (imported lazily by :mod:`fullmodels.dem.tracking`).

Per particle and sub-step of length :math:`h` (velocity-Verlet splitting around an exponential
flow step):

1. half kick with the contact force/torque of the previous evaluation;
2. flow step: the particle equation :math:`m_e \dot v = S_p(u - v) + F_{ex}` is written as
   :math:`\dot v = a - Bv` with :math:`B = S_p/m_e` (drag, implicit) and :math:`a` the explicit
   rest, both frozen over the step, and integrated exactly (OpenFOAM ``analytical`` scheme):
   :math:`v_1 = v_0 e^{-Bh} + a h\,\varphi_1`, :math:`x_1 = x_0 + h(v_0\varphi_1 + a h\varphi_2)`,
   :math:`\varphi_1 = (1 - e^{-z})/z`, :math:`\varphi_2 = (z - 1 + e^{-z})/z^2`, :math:`z = Bh`.
   Unconditionally stable for :math:`\tau_p \ll h`; exact for a constant fluid velocity. Scheme
   ``midpoint`` re-evaluates :math:`a, B` at the predicted half-step state (exponential midpoint,
   second order). The spin follows the same scheme with the viscous torque implicit;
3. contact forces at the new position (walls; particle pairs in :func:`pp_forces`);
4. half kick.

:math:`m_e = m + C_{vm}\rho_f V` (virtual mass implicit part, OpenFOAM ``massAdd``).
Far from every wall a flow step is one sub-step; within reach of a wall it is split into
``nsub`` sub-steps (``nsub = ceil(dt / dt_contact)``; see :mod:`fullmodels.dem.contacts`).
"""
import math

import numba
import numpy as np

from . import drag as _drag
from . import fastmath as _fm

# force flags (bit set), keep in sync with forces.FORCES
F_PRESSURE, F_VMASS, F_SAFFMAN, F_MAGNUS, F_TORQUE, F_GRAVITY, F_BUOYANCY = (1, 2, 4, 8, 16, 32, 64)
NEEDS_GRAD = F_PRESSURE | F_VMASS | F_SAFFMAN | F_MAGNUS | F_TORQUE
# wall types
W_PLANE, W_CYLINDER, W_MESH, W_OUTLET = 0, 1, 2, 3
EXIT_NONE, EXIT_FIELD = -1, -2

# fast-math without 'nnan'/'ninf' (NaN/inf tests must survive): reassociation, contraction (FMA),
# reciprocal and approximate-function flags
FASTMATH = {"reassoc", "contract", "arcp", "afn"}
_jit = numba.njit(cache=True, fastmath=FASTMATH)
_jit_inline = numba.njit(cache=True, inline="always", fastmath=FASTMATH)

_cdre_funcs = [_jit(law.cdre_fn) for law in sorted(_drag.DRAG_LAWS.values(),
                                                      key=lambda l: l.law_id)]
(_c0, _c1, _c2, _c3, _c4, _c5, _c6, _c7) = _cdre_funcs


@_jit_inline
def cdre(law, re, p):
    """Cd*Re of drag law ``law`` (its ``law_id``), the registry functions compiled by numba."""
    if law == 0:
        return _c0(re, p)
    elif law == 1:
        return _c1(re, p)
    elif law == 2:
        return _c2(re, p)
    elif law == 3:
        return _c3(re, p)
    elif law == 4:
        return _c4(re, p)
    elif law == 5:
        return _c5(re, p)
    elif law == 6:
        return _c6(re, p)
    else:
        return _c7(re, p)


@_jit
def cdre_vec(law, re, p):
    out = np.empty_like(re)
    for i in range(re.size):
        out[i] = cdre(law, re[i], p)
    return out


# ------------------------------------------------------------------------------------------
# fluid fields: returns (ok, u0, u1, u2, J00, J01, J02, J10, J11, J12, J20, J21, J22)
# ------------------------------------------------------------------------------------------

@_jit_inline
def _swirl(dx, dy, g, gp):
    return (-g * dy, g * dx, -2 * gp * dx * dy, -g - 2 * gp * dy * dy, g + 2 * gp * dx * dx,
            2 * gp * dx * dy)


@_jit_inline
def field_eval(kind, fp, grid, x0, x1, x2):
    z = 0.0
    if kind == 0:
        return True, fp[0], fp[1], fp[2], z, z, z, z, z, z, z, z, z
    if kind == 5:
        return _trilinear(fp, grid, x0, x1, x2)
    dx = x0 - fp[0]
    dy = x1 - fp[1]
    s = dx * dx + dy * dy
    if kind == 1:  # Poiseuille along z
        R2 = fp[3] * fp[3]
        if s < R2:
            um = fp[2]
            return (True, z, z, um * (1 - s / R2), z, z, z, z, z, z,
                    -2 * um * dx / R2, -2 * um * dy / R2, z)
        return True, z, z, z, z, z, z, z, z, z, z, z, z
    if kind == 2:  # solid body
        om = fp[2]
        return True, -om * dy, om * dx, z, z, -om, z, om, z, z, z, z, z
    k = fp[2] / (2 * math.pi)
    if kind == 3:  # Rankine
        rc2 = fp[3] * fp[3]
        if s <= rc2:
            g = k / rc2
            gp = 0.0
        else:
            g = k / s
            gp = -k / (s * s)
        u0, u1, j00, j01, j10, j11 = _swirl(dx, dy, g, gp)
        return True, u0, u1, z, j00, j01, z, j10, j11, z, z, z, z
    # Burgers
    a = fp[3]
    d2 = fp[4]
    q = s / d2
    if q < 1e-4:
        g = k / d2 * (1 - q / 2 + q * q / 6)
        gp = k / (d2 * d2) * (-0.5 + q / 3)
    else:
        ex = math.exp(-q)
        g = k * (1 - ex) / (q * d2)
        gp = k * (ex * q - (1 - ex)) / (q * q * d2 * d2)
    u0, u1, j00, j01, j10, j11 = _swirl(dx, dy, g, gp)
    return (True, u0 - 0.5 * a * dx, u1 - 0.5 * a * dy, a * x2, j00 - 0.5 * a, j01, z, j10,
            j11 - 0.5 * a, z, z, z, a)


@_jit
def _trilinear(fp, V, x0, x1, x2):
    nx, ny, nz = V.shape[0], V.shape[1], V.shape[2]
    fx = (x0 - fp[0]) / fp[3]
    fy = (x1 - fp[1]) / fp[4]
    fz = (x2 - fp[2]) / fp[5]
    z = 0.0
    if not (fx >= 0.0 and fx <= nx - 1 and fy >= 0.0 and fy <= ny - 1 and fz >= 0.0
            and fz <= nz - 1):
        return False, z, z, z, z, z, z, z, z, z, z, z, z
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    k = min(int(fz), nz - 2)
    tx = fx - i
    ty = fy - j
    tz = fz - k
    ix = 1.0 / fp[3]
    iy = 1.0 / fp[4]
    iz = 1.0 / fp[5]
    u0 = u1 = u2 = 0.0
    j00 = j01 = j02 = j10 = j11 = j12 = j20 = j21 = j22 = 0.0
    for a in range(2):
        wa = tx if a else 1.0 - tx
        da = ix if a else -ix
        for b in range(2):
            wb = ty if b else 1.0 - ty
            db = iy if b else -iy
            for c in range(2):
                wc = tz if c else 1.0 - tz
                dc = iz if c else -iz
                w = wa * wb * wc
                gx = da * wb * wc
                gy = wa * db * wc
                gz = wa * wb * dc
                v0 = V[i + a, j + b, k + c, 0]
                v1 = V[i + a, j + b, k + c, 1]
                v2 = V[i + a, j + b, k + c, 2]
                u0 += w * v0
                u1 += w * v1
                u2 += w * v2
                j00 += gx * v0
                j01 += gy * v0
                j02 += gz * v0
                j10 += gx * v1
                j11 += gy * v1
                j12 += gz * v1
                j20 += gx * v2
                j21 += gy * v2
                j22 += gz * v2
    return True, u0, u1, u2, j00, j01, j02, j10, j11, j12, j20, j21, j22


@_jit_inline
def _trilinear_u(fp, V, x0, x1, x2):
    """Velocity only of :func:`_trilinear` (same arithmetic), for drivers that need no gradient:
    :func:`_trilinear_u_sel` (identical where the point is inside the grid) with (False, 0, 0, 0)
    outside."""
    ok, u0, u1, u2 = _trilinear_u_sel(fp, V, x0, x1, x2)
    if not ok:
        return False, 0.0, 0.0, 0.0
    return True, u0, u1, u2


@_jit_inline
def field_u(kind, fp, grid, x0, x1, x2):
    """(ok, u0, u1, u2) of the field, without the gradient where that saves work (grids)."""
    if kind == 5:
        return _trilinear_u(fp, grid, x0, x1, x2)
    r = field_eval(kind, fp, grid, x0, x1, x2)
    return r[0], r[1], r[2], r[3]


@_jit
def field_eval_many(kind, fp, grid, x):
    n = x.shape[0]
    u = np.empty((n, 3))
    J = np.empty((n, 3, 3))
    for i in range(n):
        r = field_eval(kind, fp, grid, x[i, 0], x[i, 1], x[i, 2])
        if not r[0]:
            u[i, :] = np.nan
            J[i, :, :] = np.nan
            continue
        u[i, 0], u[i, 1], u[i, 2] = r[1], r[2], r[3]
        J[i, 0, 0], J[i, 0, 1], J[i, 0, 2] = r[4], r[5], r[6]
        J[i, 1, 0], J[i, 1, 1], J[i, 1, 2] = r[7], r[8], r[9]
        J[i, 2, 0], J[i, 2, 1], J[i, 2, 2] = r[10], r[11], r[12]
    return u, J


# ------------------------------------------------------------------------------------------
# flow forces -> (ok, a0, a1, a2, B, aw0, aw1, aw2, Bw, Re)
# ------------------------------------------------------------------------------------------

PHI_SERIES = 0.25   # below: phi_2 by its series, phi_1 = 1 - z phi_2, e^-z = 1 - z phi_1


@_jit_inline
def _phi_small(z):
    """(phi_1, phi_2, e^-z) for 0 <= z < PHI_SERIES without cancellation: phi_2 = sum_k (-z)^k /
    (k + 2)! to k = 12 (truncation < 0.25^13/15! < 6e-21), then phi_1 = 1 - z phi_2 and
    e^-z = 1 - z phi_1 (each a sum of terms of one sign ratio <= 1/8: rounding ~1 ulp)."""
    p2 = 1.0 / 479001600.0 - z * (1.0 / 6227020800.0 - z * (1.0 / 87178291200.0))
    p2 = 1.0 / 40320.0 - z * (1.0 / 362880.0 - z * (1.0 / 3628800.0 - z * (1.0 / 39916800.0
                                                                         - z * p2)))
    p2 = 0.5 - z * (1.0 / 6.0 - z * (1.0 / 24.0 - z * (1.0 / 120.0 - z * (1.0 / 720.0 - z * (
        1.0 / 5040.0 - z * p2)))))
    p1 = 1.0 - z * p2
    return p1, p2, 1.0 - z * p1


@_jit_inline
def _phi(z):
    r"""(phi_1, phi_2, e^-z) of the exponential step, :math:`\varphi_1 = (1 - e^{-z})/z`,
    :math:`\varphi_2 = (z - 1 + e^{-z})/z^2` (series below PHI_SERIES, where the closed forms
    cancel)."""
    if z < PHI_SERIES:
        return _phi_small(z)
    e = math.exp(-z)
    return (1.0 - e) / z, (z - 1.0 + e) / (z * z), e


@_jit_inline
def flow_rates(kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu,
               x0, x1, x2, v0, v1, v2, w0, w1, w2, d, rho_p):
    """Explicit acceleration a, implicit rate B (translation), and the same for spin."""
    r = field_eval(kind, fp, grid, x0, x1, x2)
    if not r[0]:
        return False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    u0, u1, u2 = r[1], r[2], r[3]
    vol = math.pi * d * d * d / 6.0
    m = rho_p * vol
    mf = rho_f * vol
    s0 = u0 - v0
    s1 = u1 - v1
    s2 = u2 - v2
    sn = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    Re = rho_f * sn * d / mu
    Sp = 3.0 * math.pi * mu * d * cdre(law, Re, dp) / 24.0
    cv = cvm if (flags & F_VMASS) else 0.0
    me = m + cv * mf
    f0 = Sp * u0
    f1 = Sp * u1
    f2 = Sp * u2
    if flags & F_GRAVITY:
        f0 += m * g[0]
        f1 += m * g[1]
        f2 += m * g[2]
    if flags & F_BUOYANCY:
        f0 -= mf * g[0]
        f1 -= mf * g[1]
        f2 -= mf * g[2]
    rot = Om[0] != 0.0 or Om[1] != 0.0 or Om[2] != 0.0
    cen0 = cen1 = cen2 = 0.0
    if rot:
        # centrifugal acceleration of the frame  c = Om x (Om x x)
        oc0 = Om[1] * x2 - Om[2] * x1
        oc1 = Om[2] * x0 - Om[0] * x2
        oc2 = Om[0] * x1 - Om[1] * x0
        cen0 = Om[1] * oc2 - Om[2] * oc1
        cen1 = Om[2] * oc0 - Om[0] * oc2
        cen2 = Om[0] * oc1 - Om[1] * oc0
    aw0 = aw1 = aw2 = 0.0
    Bw = 0.0
    if flags & NEEDS_GRAD:
        j00, j01, j02, j10, j11, j12, j20, j21, j22 = (r[4], r[5], r[6], r[7], r[8], r[9],
                                                       r[10], r[11], r[12])
        # vorticity of the fluid (absolute: relative + 2 Om)
        o0 = j21 - j12 + 2 * Om[0]
        o1 = j02 - j20 + 2 * Om[1]
        o2 = j10 - j01 + 2 * Om[2]
        cpg = (1.0 if (flags & F_PRESSURE) else 0.0) + cv
        if cpg != 0.0:
            # absolute fluid acceleration  Du/Dt|rel + 2 Om x u + Om x (Om x x)
            af0 = j00 * u0 + j01 * u1 + j02 * u2 + 2 * (Om[1] * u2 - Om[2] * u1) + cen0
            af1 = j10 * u0 + j11 * u1 + j12 * u2 + 2 * (Om[2] * u0 - Om[0] * u2) + cen1
            af2 = j20 * u0 + j21 * u1 + j22 * u2 + 2 * (Om[0] * u1 - Om[1] * u0) + cen2
            f0 += cpg * mf * af0
            f1 += cpg * mf * af1
            f2 += cpg * mf * af2
        on = math.sqrt(o0 * o0 + o1 * o1 + o2 * o2)
        if (flags & F_SAFFMAN) and on > 0.0 and sn > 0.0:
            # Saffman-Mei lift (OpenFOAM SaffmanMeiLiftForce): F = rho_f V Cl (u - v) x omega
            Rew = rho_f * on * d * d / mu
            beta = Rew / (2.0 * Re)
            alpha = 0.3314 * math.sqrt(beta)
            f = (1.0 - alpha) * math.exp(-0.1 * Re) + alpha
            if Re < 40.0:
                Cld = 6.46 * f
            else:
                Cld = 6.46 * 0.0524 * math.sqrt(beta * Re)
            Cl = 3.0 * Cld / (2.0 * math.pi * math.sqrt(Rew))
            c = mf * Cl
            f0 += c * (s1 * o2 - s2 * o1)
            f1 += c * (s2 * o0 - s0 * o2)
            f2 += c * (s0 * o1 - s1 * o0)
        # spin relative to the fluid: Om_rel = omega_f/2 - omega_p (both relative to the frame)
        q0 = 0.5 * (j21 - j12) - w0
        q1 = 0.5 * (j02 - j20) - w1
        q2 = 0.5 * (j10 - j01) - w2
        qn = math.sqrt(q0 * q0 + q1 * q1 + q2 * q2)
        Rer = rho_f * qn * d * d / mu
        if (flags & F_MAGNUS) and qn > 0.0 and sn > 0.0:
            # Oesterle & Bui Dinh (1998): F = pi/8 d^2 rho_f C_LR |w| (Om_rel x w)/|Om_rel|
            # C_LR |w| = 0.45 |w| + (Re_r mu/(rho_f d) - 0.45 |w|) exp(-0.05684 Re_r^0.4 Re^0.3)
            clw = 0.45 * sn + (Rer * mu / (rho_f * d) - 0.45 * sn) * math.exp(
                -0.05684 * Rer ** 0.4 * Re ** 0.3)
            c = math.pi / 8.0 * d * d * rho_f * clw / qn
            f0 += c * (q1 * s2 - q2 * s1)
            f1 += c * (q2 * s0 - q0 * s2)
            f2 += c * (q0 * s1 - q1 * s0)
        if flags & F_TORQUE:
            # Rubinow-Keller T = pi mu d^3 Om_rel, times Loth's (1 + 5/(64 pi) Re_r^0.6)
            I = 0.1 * m * d * d
            kap = math.pi * mu * d * d * d * (1.0 + 5.0 / (64.0 * math.pi) * Rer ** 0.6)
            Bw = kap / I
            aw0 = Bw * 0.5 * (j21 - j12)
            aw1 = Bw * 0.5 * (j02 - j20)
            aw2 = Bw * 0.5 * (j10 - j01)
    ime = 1.0 / me
    if rot:
        # frame spin: d(omega_rel)/dt gets -Om x omega_rel
        aw0 -= Om[1] * w2 - Om[2] * w1
        aw1 -= Om[2] * w0 - Om[0] * w2
        aw2 -= Om[0] * w1 - Om[1] * w0
        # rotating frame: -2 Om x v - Om x (Om x x)
        return (True, f0 * ime - 2 * (Om[1] * v2 - Om[2] * v1) - cen0,
                f1 * ime - 2 * (Om[2] * v0 - Om[0] * v2) - cen1,
                f2 * ime - 2 * (Om[0] * v1 - Om[1] * v0) - cen2, Sp * ime, aw0, aw1, aw2, Bw, Re)
    return True, f0 * ime, f1 * ime, f2 * ime, Sp * ime, aw0, aw1, aw2, Bw, Re


# ------------------------------------------------------------------------------------------
# walls -> (gap, n0, n1, n2, vw0, vw1, vw2, om_w0, om_w1, om_w2); gap = distance - R
# ------------------------------------------------------------------------------------------

@_jit
def _closest_on_triangle(px, py, pz, T):
    """Closest point to p on triangle T (3, 3) (Ericson, Real-Time Collision Detection 5.1.5)."""
    ax, ay, az = T[0, 0], T[0, 1], T[0, 2]
    abx, aby, abz = T[1, 0] - ax, T[1, 1] - ay, T[1, 2] - az
    acx, acy, acz = T[2, 0] - ax, T[2, 1] - ay, T[2, 2] - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        return ax, ay, az
    bpx, bpy, bpz = px - T[1, 0], py - T[1, 1], pz - T[1, 2]
    d3 = abx * bpx + aby * bpy + abz * bpz
    d4 = acx * bpx + acy * bpy + acz * bpz
    if d3 >= 0.0 and d4 <= d3:
        return T[1, 0], T[1, 1], T[1, 2]
    vc = d1 * d4 - d3 * d2
    if vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
        v = d1 / (d1 - d3)
        return ax + v * abx, ay + v * aby, az + v * abz
    cpx, cpy, cpz = px - T[2, 0], py - T[2, 1], pz - T[2, 2]
    d5 = abx * cpx + aby * cpy + abz * cpz
    d6 = acx * cpx + acy * cpy + acz * cpz
    if d6 >= 0.0 and d5 <= d6:
        return T[2, 0], T[2, 1], T[2, 2]
    vb = d5 * d2 - d1 * d6
    if vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
        w = d2 / (d2 - d6)
        return ax + w * acx, ay + w * acy, az + w * acz
    va = d3 * d6 - d5 * d4
    if va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        return (T[1, 0] + w * (T[2, 0] - T[1, 0]), T[1, 1] + w * (T[2, 1] - T[1, 1]),
                T[1, 2] + w * (T[2, 2] - T[1, 2]))
    den = 1.0 / (va + vb + vc)
    v = vb * den
    w = vc * den
    return ax + abx * v + acx * w, ay + aby * v + acy * w, az + abz * v + acz * w


@_jit
def wall_gap(wt, wp, tris, x0, x1, x2, R):
    """Gap (centre distance minus radius), unit normal from wall to particle, wall velocity at the
    contact point and wall angular velocity."""
    z = 0.0
    if wt == W_PLANE or wt == W_OUTLET:
        dist = (x0 - wp[0]) * wp[3] + (x1 - wp[1]) * wp[4] + (x2 - wp[2]) * wp[5]
        return dist - R, wp[3], wp[4], wp[5], z, z, z, z, z, z
    if wt == W_CYLINDER:
        # wp: a(3) e(3) radius side omega ; side +1 particle outside, -1 inside
        ex, ey, ez = wp[3], wp[4], wp[5]
        rx, ry, rz = x0 - wp[0], x1 - wp[1], x2 - wp[2]
        t = rx * ex + ry * ey + rz * ez
        rx -= t * ex
        ry -= t * ey
        rz -= t * ez
        r = math.sqrt(rx * rx + ry * ry + rz * rz)
        if r > 0.0:
            nx, ny, nz = rx / r, ry / r, rz / r
        else:
            nx, ny, nz = 1.0, 0.0, 0.0
        side = wp[7]
        if side > 0:
            dist = r - wp[6]
        else:
            dist = wp[6] - r
            nx, ny, nz = -nx, -ny, -nz
        om = wp[8]
        # wall velocity at the contact point c = x - R n  (relative to the axis point)
        cx, cy, cz = rx + t * ex - R * nx, ry + t * ey - R * ny, rz + t * ez - R * nz
        vw0 = om * (ey * cz - ez * cy)
        vw1 = om * (ez * cx - ex * cz)
        vw2 = om * (ex * cy - ey * cx)
        return dist - R, nx, ny, nz, vw0, vw1, vw2, om * ex, om * ey, om * ez
    # triangle mesh: wp[0], wp[1] = first triangle, count; wp[2:8] = bounding box
    lo = int(wp[0])
    cnt = int(wp[1])
    bx = max(wp[2] - x0, 0.0, x0 - wp[5])
    by = max(wp[3] - x1, 0.0, x1 - wp[6])
    bz = max(wp[4] - x2, 0.0, x2 - wp[7])
    best = math.sqrt(bx * bx + by * by + bz * bz)
    if best > 4.0 * R + wp[8]:
        return best - R, 1.0, 0.0, 0.0, z, z, z, z, z, z
    best = 1e300
    qx = qy = qz = 0.0
    for it in range(lo, lo + cnt):
        cx, cy, cz = _closest_on_triangle(x0, x1, x2, tris[it])
        dd = (x0 - cx) ** 2 + (x1 - cy) ** 2 + (x2 - cz) ** 2
        if dd < best:
            best = dd
            qx, qy, qz = cx, cy, cz
    dist = math.sqrt(best)
    if dist > 0.0:
        return dist - R, (x0 - qx) / dist, (x1 - qy) / dist, (x2 - qz) / dist, z, z, z, z, z, z
    return -R, 1.0, 0.0, 0.0, z, z, z, z, z, z


# ------------------------------------------------------------------------------------------
# Hertz-Mindlin contact with one wall (spring history in spr[3]); returns force, torque, |Fn|
# ------------------------------------------------------------------------------------------

@_jit
def hertz_mindlin(delta, n0, n1, n2, vr0, vr1, vr2, wr0, wr1, wr2, R, m, Es, Gs, beta, mu_s,
                  mu_r, clamp, h, spr, Rl, Ii):
    """Hertz-Mindlin (seed 001 eqs. 5-6; LIGGGHTS normal_model_hertz): vr = relative velocity of
    the particle's contact point to the other body, wr = relative spin, n from other body to
    particle. Fn = 4/3 E* sqrt(R*) delta^1.5 - gamma_n v_n, gamma_n = -2 sqrt(5/6) beta sqrt(Sn m*),
    Sn = 2 E* sqrt(R* delta); tangential spring kt = 8 G* sqrt(R* delta), same damping form, Coulomb
    cap |Ft| <= mu |Fn|; rolling friction (CDT) M_r = -mu_r R* |Fn| w_rel/|w_rel|. R = R*, m = m*;
    Rl = lever arm (radius of this particle), Ii = its moment of inertia."""
    sq = math.sqrt(R * delta)
    vn = vr0 * n0 + vr1 * n1 + vr2 * n2
    Sn = 2.0 * Es * sq
    c56 = 2.0 * math.sqrt(5.0 / 6.0)
    gn = -c56 * beta * math.sqrt(Sn * m)
    Fn = 4.0 / 3.0 * Es * sq * delta - gn * vn
    if clamp and Fn < 0.0:
        Fn = 0.0
    # tangential
    vt0 = vr0 - vn * n0
    vt1 = vr1 - vn * n1
    vt2 = vr2 - vn * n2
    # rotate the spring into the current tangent plane, keeping its length
    s0, s1, s2 = spr[0], spr[1], spr[2]
    sl = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    sd = s0 * n0 + s1 * n1 + s2 * n2
    s0 -= sd * n0
    s1 -= sd * n1
    s2 -= sd * n2
    sl2 = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    if sl2 > 0.0:
        s0 *= sl / sl2
        s1 *= sl / sl2
        s2 *= sl / sl2
    s0 += vt0 * h
    s1 += vt1 * h
    s2 += vt2 * h
    St = 8.0 * Gs * sq
    gt = -c56 * beta * math.sqrt(St * m)
    ft0 = -St * s0 - gt * vt0
    ft1 = -St * s1 - gt * vt1
    ft2 = -St * s2 - gt * vt2
    ftn = math.sqrt(ft0 * ft0 + ft1 * ft1 + ft2 * ft2)
    cap = mu_s * abs(Fn)
    if ftn > cap:
        if ftn > 0.0:
            sc = cap / ftn
            ft0 *= sc
            ft1 *= sc
            ft2 *= sc
        if St > 0.0:
            s0 = -ft0 / St
            s1 = -ft1 / St
            s2 = -ft2 / St
    spr[0], spr[1], spr[2] = s0, s1, s2
    F0 = Fn * n0 + ft0
    F1 = Fn * n1 + ft1
    F2 = Fn * n2 + ft2
    # torque of the tangential force about the centre: (-R n) x Ft
    T0 = -Rl * (n1 * ft2 - n2 * ft1)
    T1 = -Rl * (n2 * ft0 - n0 * ft2)
    T2 = -Rl * (n0 * ft1 - n1 * ft0)
    wn = math.sqrt(wr0 * wr0 + wr1 * wr1 + wr2 * wr2)
    if mu_r > 0.0 and wn > 0.0:
        Mr = mu_r * R * abs(Fn)
        # do not reverse the spin within one step: |M_r| h <= I |w_rel|
        Imax = Ii * wn / h
        if Mr > Imax:
            Mr = Imax
        T0 -= Mr * wr0 / wn
        T1 -= Mr * wr1 / wn
        T2 -= Mr * wr2 / wn
    return F0, F1, F2, T0, T1, T2, abs(Fn)


# ------------------------------------------------------------------------------------------
# the driver: particles independent (one-way, walls only)
# ------------------------------------------------------------------------------------------

@_jit
def _beta(e):
    if e <= 0.0:
        return -1.0
    le = math.log(e)
    return le / math.sqrt(le * le + math.pi * math.pi)


@_jit
def _wall_contacts(i, x, v, w, d, m, Ep, nup, wt, wp, wm, tris, spr, incont, clamp, h, t,
                   log, nlog, peakF, exit_id):
    """Contact force and torque of all walls on particle i; updates springs and the impact log.
    Returns (F0, F1, F2, T0, T1, T2, exited)."""
    R = 0.5 * d
    F0 = F1 = F2 = T0 = T1 = T2 = 0.0
    nw = wt.shape[0]
    K = log.shape[1]
    for k in range(nw):
        gap, n0, n1, n2, vw0, vw1, vw2, ow0, ow1, ow2 = wall_gap(wt[k], wp[k], tris,
                                                                 x[i, 0], x[i, 1], x[i, 2], R)
        if wt[k] == W_OUTLET:
            if gap + R < 0.0:
                exit_id[i] = k
                return F0, F1, F2, T0, T1, T2, True
            continue
        if gap >= 0.0:
            if incont[i, k] != 0:
                incont[i, k] = 0
                spr[i, k, 0] = spr[i, k, 1] = spr[i, k, 2] = 0.0
            continue
        delta = -gap
        # contact-point velocity relative to the wall: v + w x (-R n) - v_wall
        vr0 = v[i, 0] - R * (w[i, 1] * n2 - w[i, 2] * n1) - vw0
        vr1 = v[i, 1] - R * (w[i, 2] * n0 - w[i, 0] * n2) - vw1
        vr2 = v[i, 2] - R * (w[i, 0] * n1 - w[i, 1] * n0) - vw2
        # effective moduli (wall: wm = E, nu, beta, mu, mu_r)
        Ew, nuw = wm[k, 0], wm[k, 1]
        Es = 1.0 / ((1 - nup[i] ** 2) / Ep[i] + (1 - nuw ** 2) / Ew)
        Gs = 1.0 / (2 * (2 - nup[i]) * (1 + nup[i]) / Ep[i] + 2 * (2 - nuw) * (1 + nuw) / Ew)
        if incont[i, k] == 0:
            incont[i, k] = 1
            vn = vr0 * n0 + vr1 * n1 + vr2 * n2
            vt0, vt1, vt2 = vr0 - vn * n0, vr1 - vn * n1, vr2 - vn * n2
            c = nlog[i]
            if c < K:
                log[i, c, 0] = t
                log[i, c, 1] = k
                log[i, c, 2] = -vn
                log[i, c, 3] = math.sqrt(vt0 * vt0 + vt1 * vt1 + vt2 * vt2)
                log[i, c, 4] = 0.0
            nlog[i] = c + 1
        f0, f1, f2, t0, t1, t2, fn = hertz_mindlin(
            delta, n0, n1, n2, vr0, vr1, vr2, w[i, 0] - ow0, w[i, 1] - ow1, w[i, 2] - ow2,
            R, m, Es, Gs, wm[k, 2], wm[k, 3], wm[k, 4], clamp, h, spr[i, k], R, 0.1 * m * d * d)
        c = nlog[i] - 1
        if c < K and fn > log[i, c, 4]:
            log[i, c, 4] = fn
        if fn > peakF[i]:
            peakF[i] = fn
        F0 += f0
        F1 += f1
        F2 += f2
        T0 += t0
        T1 += t1
        T2 += t2
    return F0, F1, F2, T0, T1, T2, False


@_jit_inline
def _flow_step(i, x, v, w, h, kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, d, rho_p,
               midpoint):
    """Exponential (OpenFOAM 'analytical') or exponential-midpoint flow step of particle i.
    (One call site of flow_rates, so that its inlined body is compiled once.)"""
    e0, e1, e2 = x[i, 0], x[i, 1], x[i, 2]
    u0, u1, u2 = v[i, 0], v[i, 1], v[i, 2]
    o0, o1, o2 = w[i, 0], w[i, 1], w[i, 2]
    nst = 2 if midpoint else 1
    r = (False, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    r0 = r
    for st in range(nst):
        r = flow_rates(kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, e0, e1, e2,
                       u0, u1, u2, o0, o1, o2, d, rho_p)
        if not r[0]:
            if st == 0:
                return False, 0.0
            r = r0          # midpoint outside the field: fall back to the start-of-step rates
            break
        if st == 0 and nst == 2:
            r0 = r
            hh = 0.5 * h
            p1, p2, e = _phi(r[4] * hh)
            e0 = x[i, 0] + hh * (v[i, 0] * p1 + r[1] * hh * p2)
            e1 = x[i, 1] + hh * (v[i, 1] * p1 + r[2] * hh * p2)
            e2 = x[i, 2] + hh * (v[i, 2] * p1 + r[3] * hh * p2)
            u0 = v[i, 0] * e + r[1] * hh * p1
            u1 = v[i, 1] * e + r[2] * hh * p1
            u2 = v[i, 2] * e + r[3] * hh * p1
            p1, p2, e = _phi(r[8] * hh)
            o0 = w[i, 0] * e + r[5] * hh * p1
            o1 = w[i, 1] * e + r[6] * hh * p1
            o2 = w[i, 2] * e + r[7] * hh * p1
    a0, a1, a2, B, aw0, aw1, aw2, Bw, Re = r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9]
    p1, p2, e = _phi(B * h)
    x[i, 0] += h * (v[i, 0] * p1 + a0 * h * p2)
    x[i, 1] += h * (v[i, 1] * p1 + a1 * h * p2)
    x[i, 2] += h * (v[i, 2] * p1 + a2 * h * p2)
    v[i, 0] = v[i, 0] * e + a0 * h * p1
    v[i, 1] = v[i, 1] * e + a1 * h * p1
    v[i, 2] = v[i, 2] * e + a2 * h * p1
    if Bw != 0.0 or aw0 != 0.0 or aw1 != 0.0 or aw2 != 0.0:
        p1, p2, e = _phi(Bw * h)
        w[i, 0] = w[i, 0] * e + aw0 * h * p1
        w[i, 1] = w[i, 1] * e + aw1 * h * p1
        w[i, 2] = w[i, 2] * e + aw2 * h * p1
    return True, Re


@_jit
def _flow_step_call(i, x, v, w, h, kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, d,
                    rho_p, midpoint):
    """Non-inlined flow step (sub-steps and the pair driver share this one compiled copy)."""
    return _flow_step(i, x, v, w, h, kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, d,
                      rho_p, midpoint)


@_jit
def _substeps(i, ns, h, t, x, v, w, d, rho_p, Ep, nup, m, me, I, kind, fp, grid, law, dp, flags,
              cvm, g, Om, rho_f, mu, midpoint, wt, wp, wm, tris, clamp, spr, incont, Fc, Tc,
              log, nlog, peakF, exit_id, exit_t, re_max):
    """``ns`` velocity-Verlet sub-steps of length h with wall contacts; True if the particle left."""
    for s in range(ns):
        ts = t + s * h
        # half kick with the contact force of the last evaluation
        v[i, 0] += 0.5 * h * Fc[i, 0] / me
        v[i, 1] += 0.5 * h * Fc[i, 1] / me
        v[i, 2] += 0.5 * h * Fc[i, 2] / me
        w[i, 0] += 0.5 * h * Tc[i, 0] / I
        w[i, 1] += 0.5 * h * Tc[i, 1] / I
        w[i, 2] += 0.5 * h * Tc[i, 2] / I
        ok, Re = _flow_step_call(i, x, v, w, h, kind, fp, grid, law, dp, flags, cvm, g, Om,
                            rho_f, mu, d[i], rho_p[i], midpoint)
        if not ok:
            exit_id[i] = EXIT_FIELD
            exit_t[i] = ts + h
            return True
        if Re > re_max[i]:
            re_max[i] = Re
        f0, f1, f2, t0_, t1_, t2_, ex = _wall_contacts(
            i, x, v, w, d[i], m, Ep, nup, wt, wp, wm, tris, spr, incont, clamp, h, ts + h, log,
            nlog, peakF, exit_id)
        if ex:
            exit_t[i] = ts + h
            return True
        Fc[i, 0], Fc[i, 1], Fc[i, 2] = f0, f1, f2
        Tc[i, 0], Tc[i, 1], Tc[i, 2] = t0_, t1_, t2_
        v[i, 0] += 0.5 * h * f0 / me
        v[i, 1] += 0.5 * h * f1 / me
        v[i, 2] += 0.5 * h * f2 / me
        w[i, 0] += 0.5 * h * t0_ / I
        w[i, 1] += 0.5 * h * t1_ / I
        w[i, 2] += 0.5 * h * t2_ / I
    return False


BLOCK = 64   # particles advanced together step by step: independent work hides exp/pow latency


@_jit_inline
def _gap(wt, wp, k, tris, x0, x1, x2, R):
    """Gap of wall k only (as :func:`wall_gap`), planes and outlets inline and read in place
    (no row view): the per-step reach tests."""
    t = wt[k]
    if t == W_PLANE or t == W_OUTLET:
        return ((x0 - wp[k, 0]) * wp[k, 3] + (x1 - wp[k, 1]) * wp[k, 4]
                + (x2 - wp[k, 2]) * wp[k, 5] - R)
    return wall_gap(t, wp[k], tris, x0, x1, x2, R)[0]


@_jit
def _advance_block(i0, i1, nsolid, x, v, w, d, rho_p, Ep, nup, active, kind, fp, grid, law, dp,
                   flags, cvm, g, Om, rho_f, mu, midpoint, wt, wp, wm, tris, clamp, dt, nsteps,
                   nsub, reach_factor, t0, record_every, rec_x, rec_v, spr, incont, Fc, Tc, log,
                   nlog, peakF, exit_id, exit_t, re_max, nsubsteps):
    """All flow steps of particles i0..i1-1, step by step (serial; blocks run in parallel)."""
    nw = wt.shape[0]
    cnt = 0
    for step in range(nsteps):
        t = t0 + step * dt
        for i in range(i0, i1):
            if not active[i]:
                continue
            R = 0.5 * d[i]
            # within reach of a (non-outlet) wall at the start (gap < path bound over the step)?
            near = False
            if nsolid > 0:
                x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
                sp = math.sqrt(v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
                reach = reach_factor * sp * dt + 1e-3 * R
                for k in range(nw):
                    if wt[k] != W_OUTLET:
                        if _gap(wt, wp, k, tris, x0, x1, x2, R) < reach:
                            near = True
                            break
            if not near:
                # one flow step; redone with sub-steps if it ends in contact
                xs0, xs1, xs2 = x[i, 0], x[i, 1], x[i, 2]
                vs0, vs1, vs2 = v[i, 0], v[i, 1], v[i, 2]
                ws0, ws1, ws2 = w[i, 0], w[i, 1], w[i, 2]
                ok, Re = _flow_step(i, x, v, w, dt, kind, fp, grid, law, dp, flags, cvm, g, Om,
                                    rho_f, mu, d[i], rho_p[i], midpoint)
                ex = -1
                if ok:
                    x0, x1, x2 = x[i, 0], x[i, 1], x[i, 2]
                    for k in range(nw):
                        gk = _gap(wt, wp, k, tris, x0, x1, x2, R)
                        if wt[k] == W_OUTLET:
                            if gk + R < 0.0 and ex < 0:
                                ex = k
                        elif gk < 0.0:
                            near = True
                if not near:
                    nsubsteps[i] += 1
                    if not ok:
                        exit_id[i] = EXIT_FIELD
                        exit_t[i] = t + dt
                        active[i] = False
                    elif ex >= 0:
                        exit_id[i] = ex
                        exit_t[i] = t + dt
                        active[i] = False
                    elif Re > re_max[i]:
                        re_max[i] = Re
                    continue
                x[i, 0], x[i, 1], x[i, 2] = xs0, xs1, xs2
                v[i, 0], v[i, 1], v[i, 2] = vs0, vs1, vs2
                w[i, 0], w[i, 1], w[i, 2] = ws0, ws1, ws2
            # near a wall: nsub velocity-Verlet sub-steps with contacts (rare: not inlined)
            m = rho_p[i] * math.pi * d[i] ** 3 / 6.0
            cv = cvm if (flags & F_VMASS) else 0.0
            me = m + cv * rho_f * math.pi * d[i] ** 3 / 6.0
            I = 0.1 * m * d[i] * d[i]
            ns = nsub[i]
            nsubsteps[i] += ns
            if _substeps(i, ns, dt / ns, t, x, v, w, d, rho_p, Ep, nup, m, me, I, kind, fp, grid,
                         law, dp, flags, cvm, g, Om, rho_f, mu, midpoint, wt, wp, wm, tris, clamp,
                         spr, incont, Fc, Tc, log, nlog, peakF, exit_id, exit_t, re_max):
                active[i] = False
        cnt += 1
        if cnt == record_every:
            cnt = 0
            r = (step + 1) // record_every
            for i in range(i0, i1):
                if active[i]:
                    for c in range(3):
                        rec_x[r, i, c] = x[i, c]
                        rec_v[r, i, c] = v[i, c]


@numba.njit(cache=True, parallel=True, fastmath=FASTMATH)
def track_independent(x, v, w, d, rho_p, Ep, nup, active,
                      kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, midpoint,
                      wt, wp, wm, tris, clamp, dt, nsteps, nsub, reach_factor, t0,
                      record_every, rec_x, rec_v, spr, incont, Fc, Tc,
                      log, nlog, peakF, exit_id, exit_t, re_max, nsubsteps):
    """Advance every active particle ``nsteps`` flow steps of ``dt`` (each particle alone: walls
    only, no particle pairs). Sub-steps ``dt/nsub[i]`` when within reach of a wall."""
    n = x.shape[0]
    nw = wt.shape[0]
    nsolid = 0
    for k in range(nw):
        if wt[k] != W_OUTLET:
            nsolid += 1
    nblocks = (n + BLOCK - 1) // BLOCK
    for b in numba.prange(nblocks):
        _advance_block(b * BLOCK, min(n, (b + 1) * BLOCK), nsolid, x, v, w, d, rho_p, Ep, nup,
                       active, kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, midpoint,
                       wt, wp, wm, tris, clamp, dt, nsteps, nsub, reach_factor, t0,
                       record_every, rec_x, rec_v, spr, incont, Fc, Tc, log, nlog, peakF,
                       exit_id, exit_t, re_max, nsubsteps)


# ------------------------------------------------------------------------------------------
# specialised driver: no walls, only drag + body forces, inertial frame, 'analytic' scheme
# ------------------------------------------------------------------------------------------

L_SCHILLER_NAUMANN = _drag.DRAG_LAWS["schiller-naumann"].law_id
L_SPHERE_DRAG = _drag.DRAG_LAWS["sphere-drag"].law_id


@_jit_inline
def cdre_sel(law, re, p):
    """:func:`cdre` with Schiller-Naumann and sphere-drag (the same formulas as in
    :mod:`fullmodels.dem.drag`) written with :func:`fastmath.pow_pos` and a select between the
    regimes (vectorisable); the other laws call the registry functions."""
    if law == L_SCHILLER_NAUMANN:
        lo = 24.0 * (1.0 + 0.15 * _fm.pow_pos(re, 0.687))
        hi = 0.44 * re
        return lo if re <= 1000.0 else hi
    if law == L_SPHERE_DRAG:
        lo = 24.0 * (1.0 + _fm.pow_pos(re, 2.0 / 3.0) / 6.0)
        hi = 0.424 * re
        return lo if re <= 1000.0 else hi
    return cdre(law, re, p)


@_jit_inline
def _phi_sel(z):
    """:func:`_phi` with :func:`fastmath.exp` and both branches computed (a select)."""
    e = _fm.exp(-z)
    q1 = (1.0 - e) / z
    q2 = (z - 1.0 + e) / (z * z)
    s1, s2, s3 = _phi_small(z)
    small = z < PHI_SERIES
    return (s1 if small else q1), (s2 if small else q2), (s3 if small else e)


@_jit_inline
def _clampf(f, hi):
    """f clamped to [0, hi]; NaN -> 0 (indices stay in bounds whatever the position)."""
    f = f if f >= 0.0 else 0.0
    return f if f <= hi else hi


@_jit_inline
def _trilinear_u_sel(fp, V, x0, x1, x2):
    """Trilinear velocity without an early return: the cell indices are clamped into the grid so
    that every load is in bounds, and ``ok`` reports the bounds check (vectorisable)."""
    nx, ny, nz = V.shape[0], V.shape[1], V.shape[2]
    fx = (x0 - fp[0]) / fp[3]
    fy = (x1 - fp[1]) / fp[4]
    fz = (x2 - fp[2]) / fp[5]
    ok = ((fx >= 0.0) & (fx <= nx - 1) & (fy >= 0.0) & (fy <= ny - 1) & (fz >= 0.0)
          & (fz <= nz - 1))
    fx = _clampf(fx, nx - 1.0)
    fy = _clampf(fy, ny - 1.0)
    fz = _clampf(fz, nz - 1.0)
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    k = min(int(fz), nz - 2)
    tx = fx - i
    ty = fy - j
    tz = fz - k
    u0 = u1 = u2 = 0.0
    for a in range(2):
        wa = tx if a else 1.0 - tx
        for b in range(2):
            wb = ty if b else 1.0 - ty
            for c in range(2):
                wc = tz if c else 1.0 - tz
                w = wa * wb * wc
                u0 += w * V[i + a, j + b, k + c, 0]
                u1 += w * V[i + a, j + b, k + c, 1]
                u2 += w * V[i + a, j + b, k + c, 2]
    return ok, u0, u1, u2


@_jit_inline
def _field_u_sel(kind, fp, grid, x0, x1, x2):
    if kind == 5:
        return _trilinear_u_sel(fp, grid, x0, x1, x2)
    return field_u(kind, fp, grid, x0, x1, x2)


FREE_BLOCK = 64   # particles per block of the free kernel (state (_NROWS, FREE_BLOCK) in L1)


# rows of the block state S of the free kernel
_R_X, _R_V, _R_CRE, _R_KB, _R_GA, _R_RMAX, _R_ACT, _R_FLAG = 0, 3, 6, 7, 8, 11, 12, 13
_R_U, _R_RE, _R_B, _R_PHI, _R_RAD, _R_NEAR, _R_EX, _R_GMIN = 14, 17, 18, 19, 22, 23, 24, 25
GAP_MARGIN = 1e-9   # [m] the post-step gaps are skipped for a block when provably > this
_R_Y, _R_W, _NROWS = 26, 29, 32
MAX_FREE_WALLS = 8    # plane walls / outlets of the vectorised driver (a compile-time count)
# lane codes after a step (row _R_FLAG): nothing to do, left the field, sub-steps, outlet exit
_C_NONE, _C_FIELD, _C_SUB, _C_OUTLET = 0.0, 1.0, 2.0, 3.0


@_jit_inline
def _wall_tuple(wt, wp, k):
    """(point, unit normal, type) of plane wall / outlet k as 7 scalars, type 1 solid, 0 outlet;
    zeros with type -1 if k >= nw: a no-op wall (never near, never crossed)."""
    if k >= wt.shape[0]:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0
    return (wp[k, 0], wp[k, 1], wp[k, 2], wp[k, 3], wp[k, 4], wp[k, 5],
            0.0 if wt[k] == W_OUTLET else 1.0)


@_jit_inline
def _near_plane(W, x0, x1, x2, R, reach):
    """(within ``reach`` of the solid plane W (as :func:`_gap`)?, its gap; +1e300 if no-op)."""
    gk = (x0 - W[0]) * W[3] + (x1 - W[1]) * W[4] + (x2 - W[2]) * W[5] - R
    return (W[6] > 0.5) & (gk < reach), (gk if W[6] >= 0.0 else 1e300)


@_jit_inline
def _after_plane(W, k, y0, y1, y2, R, hit, ex):
    """Plane k (W) after the step: contact with a solid plane, first outlet crossed (as the gap
    tests of :func:`_advance_block`)."""
    gk = (y0 - W[0]) * W[3] + (y1 - W[1]) * W[4] + (y2 - W[2]) * W[5] - R
    take = (W[6] == 0.0) & (gk + R < 0.0) & (ex < 0.0)
    return hit | ((W[6] > 0.5) & (gk < 0.0)), (float(k) if take else ex)


def _make_free_kernel(LAW, KIND, NW):
    """Driver specialised to drag law ``LAW``, field kind ``KIND`` and number ``NW`` of plane walls
    and outlets (0..MAX_FREE_WALLS), all compile-time constants of the closure, so ``cdre`` and
    ``field_eval`` fold to the one law / field: no per-particle dispatch. Same physics as
    :func:`track_independent` in the case it covers (see :func:`free_kernel`).

    Per block of FREE_BLOCK particles the state lives in one (_NROWS, FREE_BLOCK) array for all
    steps (L1-resident; rows at constant offsets, so the vectoriser sees no aliasing). A flow step
    is a few short branch-free loops over the block (stages: reach test against the planes, field
    and Re, drag, phi, update, gaps at the new position, commit): the bounds check, the choice
    series / closed form in phi and the drag regimes are selects, inactive lanes are carried along
    unchanged, Schiller-Naumann and sphere-drag call no libm function (:mod:`fastmath` exp and
    pow), the wall loops are unrolled (NW constant), so LLVM vectorises every stage; short bodies let the core overlap iterations. Lanes that
    leave the field or an outlet, or that are (or would end) in reach of a wall, are flagged and
    handled after the stages by the general code (:func:`_substeps`, the same velocity-Verlet
    contact sub-steps as :func:`track_independent`)."""

    @numba.njit(cache=True, parallel=True, fastmath=FASTMATH, error_model="numpy")
    def track_free(x, v, w, d, rho_p, Ep, nup, active, fp, grid, dp, flags, cvm, gw, g, rho_f, mu,
                   dt, nsteps, t0, record_every, rec_x, rec_v, exit_id, exit_t, re_max, nsubsteps,
                   wt, wp, wm, tris, clamp, nsub, reach_factor, spr, incont, Fc, Tc, log, nlog,
                   peakF):
        n = x.shape[0]
        nw = wt.shape[0]
        nblocks = (n + FREE_BLOCK - 1) // FREE_BLOCK
        g0, g1, g2 = g[0], g[1], g[2]
        Om = np.zeros(3)
        for b in numba.prange(nblocks):
            _fm.prefer_wide_vectors()
            i0 = b * FREE_BLOCK
            i1 = min(n, i0 + FREE_BLOCK)
            nb = i1 - i0
            S = np.zeros((_NROWS, FREE_BLOCK))
            nst = np.zeros(FREE_BLOCK, np.int64)
            for j in range(nb):
                i = i0 + j
                vol = math.pi * d[i] * d[i] * d[i] / 6.0
                m = rho_p[i] * vol
                mf = rho_f * vol
                ime = 1.0 / m
                for c in range(3):
                    S[_R_X + c, j] = x[i, c]
                    S[_R_V + c, j] = v[i, c]
                S[_R_CRE, j] = rho_f * d[i] / mu                       # Re per unit slip speed
                S[_R_KB, j] = 3.0 * math.pi * mu * d[i] / 24.0 * ime   # B per unit Cd*Re
                c = (gw[0] * m - gw[1] * mf) * ime                     # body-force acceleration
                S[_R_GA, j] = c * g0
                S[_R_GA + 1, j] = c * g1
                S[_R_GA + 2, j] = c * g2
                S[_R_RMAX, j] = re_max[i]
                S[_R_ACT, j] = 1.0 if active[i] else 0.0
                S[_R_RAD, j] = 0.5 * d[i]
            # the walls as scalars (loop invariants of the lane loops)
            W0, W1 = _wall_tuple(wt, wp, 0), _wall_tuple(wt, wp, 1)
            W2, W3 = _wall_tuple(wt, wp, 2), _wall_tuple(wt, wp, 3)
            W4, W5 = _wall_tuple(wt, wp, 4), _wall_tuple(wt, wp, 5)
            W6, W7 = _wall_tuple(wt, wp, 6), _wall_tuple(wt, wp, 7)
            cnt = 0
            for step in range(nsteps):
                t = t0 + step * dt
                if NW > 0:
                    # within reach of a solid wall at the start (gap < path bound over the step)?
                    for j in range(FREE_BLOCK):
                        sp = math.sqrt(S[3, j] * S[3, j] + S[4, j] * S[4, j] + S[5, j] * S[5, j])
                        R = S[_R_RAD, j]
                        reach = reach_factor * sp * dt + 1e-3 * R
                        x0, x1, x2 = S[0, j], S[1, j], S[2, j]
                        near = False
                        gmin = 1e300
                        # the wall loop written out (NW is a compile-time constant): the lane loop
                        # stays innermost, so it vectorises
                        if NW > 0:
                            nk, gk = _near_plane(W0, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 1:
                            nk, gk = _near_plane(W1, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 2:
                            nk, gk = _near_plane(W2, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 3:
                            nk, gk = _near_plane(W3, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 4:
                            nk, gk = _near_plane(W4, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 5:
                            nk, gk = _near_plane(W5, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 6:
                            nk, gk = _near_plane(W6, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        if NW > 7:
                            nk, gk = _near_plane(W7, x0, x1, x2, R, reach)
                            near = near | nk
                            gmin = min(gmin, gk)
                        S[_R_NEAR, j] = 1.0 if near else 0.0
                        S[_R_GMIN, j] = gmin
                        S[_R_EX, j] = -1.0
                for j in range(FREE_BLOCK):
                    ok, u0, u1, u2 = _field_u_sel(KIND, fp, grid, S[0, j], S[1, j], S[2, j])
                    S[14, j], S[15, j], S[16, j] = u0, u1, u2
                    s0 = u0 - S[3, j]
                    s1 = u1 - S[4, j]
                    s2 = u2 - S[5, j]
                    S[_R_RE, j] = S[_R_CRE, j] * math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
                    S[_R_FLAG, j] = 1.0 if ok else 0.0
                nbig = 0
                for j in range(FREE_BLOCK):
                    B = S[_R_KB, j] * cdre_sel(LAW, S[_R_RE, j], dp)
                    S[_R_B, j] = B
                    nbig += 0 if B * dt < PHI_SERIES else 1
                if nbig == 0:
                    # every z below PHI_SERIES: _phi_sel would select the series in every lane
                    for j in range(FREE_BLOCK):
                        S[19, j], S[20, j], S[21, j] = _phi_small(S[_R_B, j] * dt)
                else:
                    for j in range(FREE_BLOCK):
                        S[19, j], S[20, j], S[21, j] = _phi_sel(S[_R_B, j] * dt)
                for j in range(FREE_BLOCK):
                    B = S[_R_B, j]
                    p1, p2, e = S[19, j], S[20, j], S[21, j]
                    a0 = B * S[14, j] + S[8, j]
                    a1 = B * S[15, j] + S[9, j]
                    a2 = B * S[16, j] + S[10, j]
                    v0, v1, v2 = S[3, j], S[4, j], S[5, j]
                    S[26, j] = S[0, j] + dt * (v0 * p1 + a0 * dt * p2)
                    S[27, j] = S[1, j] + dt * (v1 * p1 + a1 * dt * p2)
                    S[28, j] = S[2, j] + dt * (v2 * p1 + a2 * dt * p2)
                    S[29, j] = v0 * e + a0 * dt * p1
                    S[30, j] = v1 * e + a1 * dt * p1
                    S[31, j] = v2 * e + a2 * dt * p1
                nclose = 0
                if NW > 0:
                    # the gaps after the step can only be <= 0 (contact; outlet crossed) where the
                    # displacement is not below the smallest gap before it minus GAP_MARGIN
                    # (|gap(y) - gap(x)| <= |y - x| for a unit normal; the margin covers the
                    # rounding of gaps for coordinates up to ~1e6 m): skipped if none is
                    for j in range(FREE_BLOCK):
                        d0 = S[_R_Y, j] - S[0, j]
                        d1 = S[_R_Y + 1, j] - S[1, j]
                        d2 = S[_R_Y + 2, j] - S[2, j]
                        mg = S[_R_GMIN, j] - GAP_MARGIN
                        far = (mg > 0.0) & (d0 * d0 + d1 * d1 + d2 * d2 < mg * mg)
                        need = (S[_R_ACT, j] != 0.0) & (S[_R_NEAR, j] == 0.0) & (not far)
                        nclose += 1 if need else 0
                if nclose > 0:
                    # gaps at the new position: in contact -> redo with sub-steps; outlets
                    for j in range(FREE_BLOCK):
                        R = S[_R_RAD, j]
                        y0, y1, y2 = S[_R_Y, j], S[_R_Y + 1, j], S[_R_Y + 2, j]
                        hit = False
                        ex = -1.0
                        if NW > 0:
                            hit, ex = _after_plane(W0, 0, y0, y1, y2, R, hit, ex)
                        if NW > 1:
                            hit, ex = _after_plane(W1, 1, y0, y1, y2, R, hit, ex)
                        if NW > 2:
                            hit, ex = _after_plane(W2, 2, y0, y1, y2, R, hit, ex)
                        if NW > 3:
                            hit, ex = _after_plane(W3, 3, y0, y1, y2, R, hit, ex)
                        if NW > 4:
                            hit, ex = _after_plane(W4, 4, y0, y1, y2, R, hit, ex)
                        if NW > 5:
                            hit, ex = _after_plane(W5, 5, y0, y1, y2, R, hit, ex)
                        if NW > 6:
                            hit, ex = _after_plane(W6, 6, y0, y1, y2, R, hit, ex)
                        if NW > 7:
                            hit, ex = _after_plane(W7, 7, y0, y1, y2, R, hit, ex)
                        nr = S[_R_NEAR, j]
                        S[_R_NEAR, j] = 2.0 if (hit & (nr == 0.0)) else nr
                        S[_R_EX, j] = ex
                nspecial = 0
                for j in range(FREE_BLOCK):
                    act = S[_R_ACT, j] != 0.0
                    ok = S[_R_FLAG, j] != 0.0
                    near = False
                    outl = False
                    if NW > 0:
                        # 1: in reach before the step; 2: the step ends in contact (ignored if
                        # the field was left: the general driver checks no gap then)
                        near = (S[_R_NEAR, j] == 1.0) | ((S[_R_NEAR, j] == 2.0) & ok)
                        outl = S[_R_EX, j] >= 0.0
                    flight = act & (not near)
                    commit = flight & ok
                    nst[j] += 1 if flight else 0
                    code = _C_NONE
                    code = _C_FIELD if (flight & (not ok)) else code
                    code = _C_OUTLET if (commit & outl) else code
                    code = _C_SUB if (act & near) else code
                    nspecial += 0 if code == _C_NONE else 1
                    S[_R_FLAG, j] = code
                    for c in range(3):
                        S[_R_X + c, j] = S[26 + c, j] if commit else S[_R_X + c, j]
                        S[_R_V + c, j] = S[29 + c, j] if commit else S[_R_V + c, j]
                    rm = S[_R_RMAX, j]
                    Re = S[_R_RE, j]
                    S[_R_RMAX, j] = Re if (commit & (not outl) & (Re > rm)) else rm
                if nspecial > 0:
                    for j in range(nb):
                        code = S[_R_FLAG, j]
                        if code == _C_NONE:
                            continue
                        i = i0 + j
                        if code == _C_FIELD or code == _C_OUTLET:
                            exit_id[i] = EXIT_FIELD if code == _C_FIELD else int(S[_R_EX, j])
                            exit_t[i] = t + dt
                            active[i] = False
                            S[_R_ACT, j] = 0.0
                            continue
                        if NW > 0:
                            # near a wall: the general sub-stepping on the particle's rows
                            for c in range(3):
                                x[i, c] = S[_R_X + c, j]
                                v[i, c] = S[_R_V + c, j]
                            re_max[i] = S[_R_RMAX, j]
                            m = rho_p[i] * math.pi * d[i] ** 3 / 6.0
                            cv = cvm if (flags & F_VMASS) else 0.0
                            me = m + cv * rho_f * math.pi * d[i] ** 3 / 6.0
                            I = 0.1 * m * d[i] * d[i]
                            ns = nsub[i]
                            nst[j] += ns
                            if _substeps(i, ns, dt / ns, t, x, v, w, d, rho_p, Ep, nup, m, me, I,
                                         KIND, fp, grid, LAW, dp, flags, cvm, g, Om, rho_f, mu,
                                         False, wt, wp, wm, tris, clamp, spr, incont, Fc, Tc,
                                         log, nlog, peakF, exit_id, exit_t, re_max):
                                active[i] = False
                                S[_R_ACT, j] = 0.0
                            for c in range(3):
                                S[_R_X + c, j] = x[i, c]
                                S[_R_V + c, j] = v[i, c]
                            S[_R_RMAX, j] = re_max[i]
                cnt += 1
                if cnt == record_every:
                    cnt = 0
                    rr = (step + 1) // record_every
                    for j in range(nb):
                        if S[_R_ACT, j] != 0.0:
                            for c in range(3):
                                rec_x[rr, i0 + j, c] = S[_R_X + c, j]
                                rec_v[rr, i0 + j, c] = S[_R_V + c, j]
            for j in range(nb):
                i = i0 + j
                for c in range(3):
                    x[i, c] = S[_R_X + c, j]
                    v[i, c] = S[_R_V + c, j]
                re_max[i] = S[_R_RMAX, j]
                nsubsteps[i] += nst[j]

    return track_free


_FREE_KERNELS = {}


def free_kernel(law, kind, nwalls=0):
    """The vectorised driver specialised to drag law id ``law``, field kind ``kind`` and the number
    ``nwalls`` (<= MAX_FREE_WALLS) of plane walls and outlets, built on first use, compiled once
    and cached on disk per triple. It covers runs with at most MAX_FREE_WALLS walls, all planes
    or outlets, with only drag, gravity and buoyancy (no force that needs the velocity gradient),
    in an inertial frame, with the ``analytic`` scheme; :func:`track_independent` handles
    everything else."""
    if not 0 <= nwalls <= MAX_FREE_WALLS:
        raise ValueError(f"free_kernel takes 0..{MAX_FREE_WALLS} walls, got {nwalls}")
    # compiled wall counts (fewer variants to compile): the missing walls are no-ops (zeros from
    # _wall_tuple: not solid, never crossed)
    nb = next(c for c in _WALL_COUNTS if c >= nwalls)
    key = (int(law), int(kind), nb)
    k = _FREE_KERNELS.get(key)
    if k is None:
        k = _FREE_KERNELS[key] = _make_free_kernel(*key)
    return k


_WALL_COUNTS = (0, 2, 6, MAX_FREE_WALLS)


# ------------------------------------------------------------------------------------------
# optional particle-particle contacts: cell list, pair forces, step-synchronous driver
# ------------------------------------------------------------------------------------------

@_jit
def build_cells(x, active, cell):
    """Counting-sort cell list of the active particles on a uniform grid of spacing >= ``cell``
    (enlarged so that the grid has at most ~4n + 64 cells). Returns (origin, cell, dims, start,
    order): particles of cell c are order[start[c]:start[c + 1]]."""
    n = x.shape[0]
    lo = np.full(3, np.inf)
    hi = np.full(3, -np.inf)
    for i in range(n):
        if active[i]:
            for c in range(3):
                lo[c] = min(lo[c], x[i, c])
                hi[c] = max(hi[c], x[i, c])
    if not lo[0] <= hi[0]:
        lo[:] = 0.0
        hi[:] = 0.0
    h = cell
    while True:
        dims = np.empty(3, np.int64)
        for c in range(3):
            dims[c] = int((hi[c] - lo[c]) / h) + 1
        if dims[0] * dims[1] * dims[2] <= 4 * n + 64:
            break
        h *= 1.5
    ncell = dims[0] * dims[1] * dims[2]
    key = np.full(n, -1, np.int64)
    start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        if active[i]:
            ix = min(int((x[i, 0] - lo[0]) / h), dims[0] - 1)
            iy = min(int((x[i, 1] - lo[1]) / h), dims[1] - 1)
            iz = min(int((x[i, 2] - lo[2]) / h), dims[2] - 1)
            key[i] = ix + dims[0] * (iy + dims[1] * iz)
            start[key[i] + 1] += 1
    for c in range(ncell):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(max(1, start[ncell]), np.int64)
    for i in range(n):
        if key[i] >= 0:
            order[fill[key[i]]] = i
            fill[key[i]] += 1
    return lo, h, dims, start, order


@_jit
def count_overlaps(x, d, active):
    """Number of overlapping pairs via the cell list (tested against brute force)."""
    lo, hc, dims, start, order = build_cells(x, active, 2 * 0.5 * d.max())
    n = x.shape[0]
    cnt = 0
    for i in range(n):
        if not active[i]:
            continue
        ix = min(int((x[i, 0] - lo[0]) / hc), dims[0] - 1)
        iy = min(int((x[i, 1] - lo[1]) / hc), dims[1] - 1)
        iz = min(int((x[i, 2] - lo[2]) / hc), dims[2] - 1)
        for cz in range(max(0, iz - 1), min(dims[2], iz + 2)):
            for cy in range(max(0, iy - 1), min(dims[1], iy + 2)):
                for cx in range(max(0, ix - 1), min(dims[0], ix + 2)):
                    c = cx + dims[0] * (cy + dims[1] * cz)
                    for q in range(start[c], start[c + 1]):
                        j = order[q]
                        if j > i:
                            dd = ((x[i, 0] - x[j, 0]) ** 2 + (x[i, 1] - x[j, 1]) ** 2
                                  + (x[i, 2] - x[j, 2]) ** 2)
                            if dd < (0.5 * (d[i] + d[j])) ** 2:
                                cnt += 1
    return cnt


@_jit
def _pp_force(i, x, v, w, d, rho_p, Ep, nup, active, lo, hc, dims, start, order, ppm, clamp,
              h, partner, pspr, t, log, nlog, peakF, nw):
    """Hertz-Mindlin force and torque on particle i from its overlapping neighbours. Each particle
    keeps its own spring per partner (slots); the pair springs stay equal and opposite."""
    Ri = 0.5 * d[i]
    mi = rho_p[i] * math.pi * d[i] ** 3 / 6.0
    Ii = 0.1 * mi * d[i] * d[i]
    F0 = F1 = F2 = T0 = T1 = T2 = 0.0
    K = partner.shape[1]
    KL = log.shape[1]
    touched = 0
    ix = min(max(int((x[i, 0] - lo[0]) / hc), 0), dims[0] - 1)
    iy = min(max(int((x[i, 1] - lo[1]) / hc), 0), dims[1] - 1)
    iz = min(max(int((x[i, 2] - lo[2]) / hc), 0), dims[2] - 1)
    for cz in range(max(0, iz - 1), min(dims[2], iz + 2)):
        for cy in range(max(0, iy - 1), min(dims[1], iy + 2)):
            for cx in range(max(0, ix - 1), min(dims[0], ix + 2)):
                c = cx + dims[0] * (cy + dims[1] * cz)
                for q in range(start[c], start[c + 1]):
                    j = order[q]
                    if j == i or not active[j]:
                        continue
                    dx0 = x[i, 0] - x[j, 0]
                    dx1 = x[i, 1] - x[j, 1]
                    dx2 = x[i, 2] - x[j, 2]
                    dist = math.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
                    Rj = 0.5 * d[j]
                    delta = Ri + Rj - dist
                    if delta <= 0.0 or dist == 0.0:
                        continue
                    n0, n1, n2 = dx0 / dist, dx1 / dist, dx2 / dist    # from j to i
                    mj = rho_p[j] * math.pi * d[j] ** 3 / 6.0
                    Rs = Ri * Rj / (Ri + Rj)
                    ms = mi * mj / (mi + mj)
                    Es = 1.0 / ((1 - nup[i] ** 2) / Ep[i] + (1 - nup[j] ** 2) / Ep[j])
                    Gs = 1.0 / (2 * (2 - nup[i]) * (1 + nup[i]) / Ep[i]
                                + 2 * (2 - nup[j]) * (1 + nup[j]) / Ep[j])
                    # contact-point velocities: v_i + w_i x (-Ri n) - (v_j + w_j x (Rj n))
                    vr0 = (v[i, 0] - Ri * (w[i, 1] * n2 - w[i, 2] * n1)
                           - v[j, 0] - Rj * (w[j, 1] * n2 - w[j, 2] * n1))
                    vr1 = (v[i, 1] - Ri * (w[i, 2] * n0 - w[i, 0] * n2)
                           - v[j, 1] - Rj * (w[j, 2] * n0 - w[j, 0] * n2))
                    vr2 = (v[i, 2] - Ri * (w[i, 0] * n1 - w[i, 1] * n0)
                           - v[j, 2] - Rj * (w[j, 0] * n1 - w[j, 1] * n0))
                    slot = -1
                    free = -1
                    for s in range(K):
                        if partner[i, s] == j:
                            slot = s
                            break
                        if free < 0 and partner[i, s] < 0:
                            free = s
                    if slot < 0:
                        if free < 0:
                            continue    # more than K simultaneous contacts: ignored (documented)
                        slot = free
                        partner[i, slot] = j
                        pspr[i, slot, 0] = pspr[i, slot, 1] = pspr[i, slot, 2] = 0.0
                        vn = vr0 * n0 + vr1 * n1 + vr2 * n2
                        cl = nlog[i]
                        if cl < KL:
                            log[i, cl, 0] = t
                            log[i, cl, 1] = nw
                            log[i, cl, 2] = -vn
                            log[i, cl, 3] = math.sqrt(max(vr0 * vr0 + vr1 * vr1 + vr2 * vr2
                                                          - vn * vn, 0.0))
                            log[i, cl, 4] = 0.0
                        nlog[i] = cl + 1
                    touched |= 1 << slot
                    f0, f1, f2, t0, t1, t2, fn = hertz_mindlin(
                        delta, n0, n1, n2, vr0, vr1, vr2, w[i, 0] - w[j, 0], w[i, 1] - w[j, 1],
                        w[i, 2] - w[j, 2], Rs, ms, Es, Gs, ppm[0], ppm[1], ppm[2], clamp, h,
                        pspr[i, slot], Ri, Ii)
                    if fn > peakF[i]:
                        peakF[i] = fn
                    F0 += f0
                    F1 += f1
                    F2 += f2
                    T0 += t0
                    T1 += t1
                    T2 += t2
    for s in range(K):
        if partner[i, s] >= 0 and not (touched >> s) & 1:
            partner[i, s] = -1
    return F0, F1, F2, T0, T1, T2


@numba.njit(cache=True, parallel=True)
def track_pairs(x, v, w, d, rho_p, Ep, nup, active,
                kind, fp, grid, law, dp, flags, cvm, g, Om, rho_f, mu, midpoint,
                wt, wp, wm, tris, clamp, dt, nsteps, nsub_all, t0,
                record_every, rec_x, rec_v, spr, incont, Fc, Tc,
                log, nlog, peakF, exit_id, exit_t, re_max, nsubsteps, ppm, partner, pspr):
    """Step-synchronous driver with particle-particle contacts: every particle takes ``nsub_all``
    velocity-Verlet sub-steps per flow step; the cell list is rebuilt every sub-step."""
    n = x.shape[0]
    nw = wt.shape[0]
    h = dt / nsub_all
    Fn = np.zeros((n, 6))
    leave = np.zeros(n, np.bool_)
    cell = d.max()
    for step in range(nsteps):
        for s in range(nsub_all):
            ts = t0 + step * dt + s * h
            for i in numba.prange(n):
                if not active[i]:
                    continue
                m = rho_p[i] * math.pi * d[i] ** 3 / 6.0
                me = m + (cvm if (flags & F_VMASS) else 0.0) * rho_f * math.pi * d[i] ** 3 / 6.0
                I = 0.1 * m * d[i] * d[i]
                for c in range(3):
                    v[i, c] += 0.5 * h * Fc[i, c] / me
                    w[i, c] += 0.5 * h * Tc[i, c] / I
                ok, Re = _flow_step_call(i, x, v, w, h, kind, fp, grid, law, dp, flags, cvm, g,
                                         Om, rho_f, mu, d[i], rho_p[i], midpoint)
                nsubsteps[i] += 1
                if not ok:
                    exit_id[i] = EXIT_FIELD
                    exit_t[i] = ts + h
                    leave[i] = True
                elif Re > re_max[i]:
                    re_max[i] = Re
            for i in range(n):
                if leave[i]:
                    active[i] = False
                    leave[i] = False
            lo, hc, dims, start, order = build_cells(x, active, cell)
            for i in numba.prange(n):
                if not active[i]:
                    continue
                f0, f1, f2, t0_, t1_, t2_ = _pp_force(i, x, v, w, d, rho_p, Ep, nup, active, lo,
                                                      hc, dims, start, order, ppm, clamp, h,
                                                      partner, pspr, ts + h, log, nlog, peakF,
                                                      nw)
                m = rho_p[i] * math.pi * d[i] ** 3 / 6.0
                if nw > 0:
                    g0, g1, g2, u0, u1, u2, ex = _wall_contacts(
                        i, x, v, w, d[i], m, Ep, nup, wt, wp, wm, tris, spr, incont, clamp, h,
                        ts + h, log, nlog, peakF, exit_id)
                    if ex:
                        exit_t[i] = ts + h
                        leave[i] = True
                    f0 += g0
                    f1 += g1
                    f2 += g2
                    t0_ += u0
                    t1_ += u1
                    t2_ += u2
                Fn[i, 0], Fn[i, 1], Fn[i, 2] = f0, f1, f2
                Fn[i, 3], Fn[i, 4], Fn[i, 5] = t0_, t1_, t2_
            for i in numba.prange(n):
                if not active[i]:
                    continue
                if leave[i]:
                    continue
                m = rho_p[i] * math.pi * d[i] ** 3 / 6.0
                me = m + (cvm if (flags & F_VMASS) else 0.0) * rho_f * math.pi * d[i] ** 3 / 6.0
                I = 0.1 * m * d[i] * d[i]
                for c in range(3):
                    Fc[i, c] = Fn[i, c]
                    Tc[i, c] = Fn[i, 3 + c]
                    v[i, c] += 0.5 * h * Fc[i, c] / me
                    w[i, c] += 0.5 * h * Tc[i, c] / I
            for i in range(n):
                if leave[i]:
                    active[i] = False
                    leave[i] = False
        if (step + 1) % record_every == 0:
            r = (step + 1) // record_every
            for i in range(n):
                if active[i]:
                    for c in range(3):
                        rec_x[r, i, c] = x[i, c]
                        rec_v[r, i, c] = v[i, c]
