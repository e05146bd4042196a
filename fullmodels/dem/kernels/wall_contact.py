"""Wall contacts: the gap to a plane, cylinder or triangle mesh, and the Hertz–Mindlin force and
torque of every wall on one particle with its spring history and impact log.

``wall_gap`` -> (gap, n0, n1, n2, vw0, vw1, vw2, om_w0, om_w1, om_w2): gap = centre distance minus
radius, unit normal from the wall to the particle, wall velocity at the contact point, wall angular
velocity. The wall rows ``wp`` are built by the ``params()`` of :mod:`fullmodels.dem.contacts`.
"""
import math

from .common import W_CYLINDER, W_OUTLET, W_PLANE, jit_call, jit_inline
from .hertz_mindlin import hertz_mindlin
from .tallies import T_FORCE_MAX, tally_impact


@jit_call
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


@jit_call
def wall_gap(wt, wp, tris, x0, x1, x2, R, curved):
    """Gap (centre distance minus radius), unit normal from wall to particle, wall velocity at the
    contact point and wall angular velocity. ``curved`` None: every wall of the run is a plane or
    an outlet, and the cylinder and mesh code is not compiled (numba resolves ``is None`` of an
    argument at compile time); otherwise any integer. ``tris`` None: no wall is a mesh, and the
    mesh code is not compiled (the other walls are then cylinders)."""
    z = 0.0
    if curved is None or wt == W_PLANE or wt == W_OUTLET:
        dist = (x0 - wp[0]) * wp[3] + (x1 - wp[1]) * wp[4] + (x2 - wp[2]) * wp[5]
        return dist - R, wp[3], wp[4], wp[5], z, z, z, z, z, z
    if tris is None or wt == W_CYLINDER:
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


@jit_inline
def plane_gap(wp, k, x0, x1, x2, R):
    """Gap of plane wall or outlet k, read in place (no row view)."""
    return ((x0 - wp[k, 0]) * wp[k, 3] + (x1 - wp[k, 1]) * wp[k, 4]
            + (x2 - wp[k, 2]) * wp[k, 5] - R)


@jit_call
def gap_of(wt, wp, k, tris, x0, x1, x2, R, curved):
    """Gap of wall k only (as :func:`wall_gap`, same ``curved``), planes and outlets inline: the
    per-step reach tests."""
    t = wt[k]
    if t == W_PLANE or t == W_OUTLET:
        return plane_gap(wp, k, x0, x1, x2, R)
    return wall_gap(t, wp[k], tris, x0, x1, x2, R, curved)[0]


@jit_call
def wall_contacts(i, p, m, walls, rec, h, t, curved):
    """Contact force and torque of all ``walls`` (:class:`.state.Walls`) on particle i of ``p``
    (mass m) over a sub-step h ending at time t; updates the springs, the impact log, the per-wall
    tallies (:mod:`.tallies`) and the exit of ``rec`` (:class:`.state.Records`). ``curved`` as in :func:`wall_gap`. Returns (F0, F1, F2,
    T0, T1, T2, exited)."""
    x, v, w, d, Ep, nup = p.x, p.v, p.w, p.d[i], p.E, p.nu
    wt, wp, wm, tris, clamp = walls.wt, walls.wp, walls.wm, walls.tris, walls.clamp
    spr, incont, log, nlog = rec.spr, rec.incont, rec.log, rec.nlog
    peakF, exit_id, tally = rec.peak_force, rec.exit_id, rec.tally
    R = 0.5 * d
    F0 = F1 = F2 = T0 = T1 = T2 = 0.0
    nw = wt.shape[0]
    K = log.shape[1]
    for k in range(nw):
        gap, n0, n1, n2, vw0, vw1, vw2, ow0, ow1, ow2 = wall_gap(wt[k], wp[k], tris,
                                                                 x[i, 0], x[i, 1], x[i, 2], R,
                                                                 curved)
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
            vt = math.sqrt(vt0 * vt0 + vt1 * vt1 + vt2 * vt2)
            c = nlog[i]
            if c < K:
                log[i, c, 0] = t
                log[i, c, 1] = k
                log[i, c, 2] = -vn
                log[i, c, 3] = vt
                log[i, c, 4] = 0.0
            nlog[i] = c + 1
            tally_impact(tally, i, k, m, -vn, vt)
        f0, f1, f2, t0, t1, t2, fn = hertz_mindlin(
            delta, n0, n1, n2, vr0, vr1, vr2, w[i, 0] - ow0, w[i, 1] - ow1, w[i, 2] - ow2,
            R, m, Es, Gs, wm[k, 2], wm[k, 3], wm[k, 4], clamp, h, spr[i, k], R, 0.1 * m * d * d)
        c = nlog[i] - 1
        if c < K and fn > log[i, c, 4]:
            log[i, c, 4] = fn
        if fn > peakF[i]:
            peakF[i] = fn
        if fn > tally[i, k, T_FORCE_MAX]:
            tally[i, k, T_FORCE_MAX] = fn
        F0 += f0
        F1 += f1
        F2 += f2
        T0 += t0
        T1 += t1
        T2 += t2
    return F0, F1, F2, T0, T1, T2, False
