"""The soft particle's transient shape against its quasi-static one (Zhou et al. 2016, §2.3).

The trajectory gives the particle, at each position, the elastic equilibrium under its current
traction (:mod:`.soft_particle`): quasi-static. Here the shape instead relaxes towards that
equilibrium at the rate the surrounding fluid allows, for the dominant (elliptic) mode:

    C_f dA/dt = K_el (A_qs(t) - A),   tau = C_f / K_el,

with A the mode's amplitude (Taylor deformation D = A/R at small strain), K_el its elastic
stiffness and C_f its viscous resistance, both generalised forces on the same mode shape phi:

- phi: the disc's boundary displacement under a small pressure p2 cos 2 Theta (the neo-Hookean
  disc of :mod:`.elastic_disc` at strain 1e-3, i.e. linear), scaled to a unit radial amplitude;
  K_el = (work of that load on phi) / A, which is 3 pi G per unit length in plane-strain
  incompressible elasticity (u_r = -(p2 a / 3G) cos 2 Theta; Timoshenko & Goodier 1970, §43);
- C_f: the Stokes flow around the particle at its position in the device, with the particle's
  surface moving as phi (per unit amplitude rate) plus the rigid motion that keeps it force- and
  torque-free, walls at rest, ends traction-free (seed eq. 8); C_f = sum of the nodal reaction
  forces (the weak-form residual, as for the particle's force) times phi.

Integrated along the quasi-static path with A_qs = D_qs R piecewise linear in time and tau
interpolated between the positions where it is computed (exact exponential update per interval).
Valid at small deformation (linear in A) and where the elliptic mode dominates the shape (the
largest D along the seed's path is ~0.035 at G = 20 Pa). Results: docs/electrokinetic.md,
"Transient shape".

    OMP_NUM_THREADS=1 python -m fullmodels.electrokinetic.shape_relaxation [--shear-modulus 20]
"""
import argparse
import json
import sys

import numpy as np

from . import flow, geometry, meshing
from .discretisation import Discretisation
from .elastic_disc import NeoHookeanDisc, SurfaceLoad


def elliptic_mode(disc, strain=1e-3, samples=720):
    """``(theta, phi (n, 2), K_el)``: the disc's boundary displacement per unit radial amplitude
    of the cos 2 Theta mode at the reference angles ``theta``, and the mode's stiffness."""
    G, R = disc.shear_modulus, disc.radius
    p2 = 3.0 * G * strain                       # u_r amplitude = p2 R / 3G = strain R
    th = np.linspace(0.0, 2 * np.pi, samples, endpoint=False)
    normal = np.column_stack([np.cos(th), np.sin(th)])
    forces = -(p2 * np.cos(2 * th))[:, None] * normal * R * (2 * np.pi / samples)
    load = SurfaceLoad.from_point_forces(th, forces, 12)
    shape = disc.solve(load)
    theta, u = shape.theta, shape.boundary_displacement
    ur = np.sum(u * np.column_stack([np.cos(theta), np.sin(theta)]), axis=1)
    dth = np.gradient(np.unwrap(theta))          # trapezoid weights on the sorted node angles
    amplitude = float(np.sum(ur * np.cos(2 * theta) * dth) / np.pi)
    phi = u / amplitude
    g = load(theta)                              # force per radian at the nodes
    stiffness = float(np.sum(np.sum(g * phi, axis=1) * dth)) / amplitude
    return theta, phi, stiffness


def _mode_on(points, centre, theta, phi):
    """phi at points of the particle's surface (periodic interpolation in the polar angle)."""
    ang = np.mod(np.arctan2(points[:, 1] - centre[1], points[:, 0] - centre[0]), 2 * np.pi)
    return np.column_stack([np.interp(ang, theta, phi[:, k], period=2 * np.pi) for k in (0, 1)])


def viscous_resistance(device, radius, centre, mode, viscosity=1e-3, h=25e-6, h_particle=None):
    """C_f of the mode ``(theta, phi)`` on the circular particle at ``centre`` in ``device``."""
    theta, phi = mode
    h_particle = radius / 5 if h_particle is None else h_particle
    domain = device.domain(geometry.circle_hole(tuple(centre), radius), tuple(centre))
    disc = Discretisation(meshing.load_or_build(domain, h, h_particle, 4.0))
    walls = [t for t in disc.tagged.boundaries if not t.startswith(("inlet", "outlet", "particle"))]
    stokes = flow.SlipStokes(disc, viscosity, walls + ["particle"])
    px, py = disc.vector_dofs("particle")
    data = np.zeros(disc.n_velocity)
    m = _mode_on(disc.location[px], centre, theta, phi)
    data[px], data[py] = m[:, 0], m[:, 1]
    # the rigid motion that keeps the particle force- and torque-free while it deforms
    motion = flow.free_particle_motion(stokes, data, centre)
    x = np.concatenate([motion.velocity_field, motion.pressure])
    residual = stokes.A @ x
    return float(np.sum(residual[px] * m[:, 0] + residual[py] * m[:, 1]))


def relax_along(t, d_qs, tau):
    """D(t) of dD/dt = (D_qs - D)/tau from D(t0) = D_qs(t0), D_qs piecewise linear, tau per
    interval (the mean of its ends): exact for each interval."""
    d = np.empty_like(np.asarray(d_qs, float))
    d[0] = d_qs[0]
    for k in range(1, len(t)):
        dt, ta = t[k] - t[k - 1], 0.5 * (tau[k] + tau[k - 1])
        slope = (d_qs[k] - d_qs[k - 1]) / dt
        e = np.exp(-dt / ta)
        # D - D_qs obeys x' = -x/ta - slope: x(dt) = x0 e + slope ta (e - 1)
        x = (d[k - 1] - d_qs[k - 1]) * e + slope * ta * (e - 1.0)
        d[k] = d_qs[k] + x
    return d


def main(argv=None):
    from .model import Electrokinetics
    from .trajectory import particle_trajectory

    ap = argparse.ArgumentParser(description="transient vs quasi-static shape along the seed path")
    ap.add_argument("--shear-modulus", type=float, default=20.0)
    ap.add_argument("--field", type=float, default=30e3)
    ap.add_argument("--every", type=int, default=8, help="C_f at every N-th path position")
    ap.add_argument("--json", metavar="OUT")
    a = ap.parse_args(argv)
    R, props = 10e-6, Electrokinetics()
    device = geometry.SortingDevice(r1=60e-6, r2=120e-6)
    disc = NeoHookeanDisc(R, a.shear_modulus)
    theta, phi, k_el = elliptic_mode(disc)
    tr = particle_trajectory(device, R, (-160e-6, 20e-6), a.field, props=props, h=25e-6,
                             h_particle=R / 5, step=10e-6, shear_modulus=a.shear_modulus)
    t, c, d_qs = np.asarray(tr.t), np.asarray(tr.centres), np.asarray(tr.deformation)
    n = min(len(t), len(c), len(d_qs))
    t, c, d_qs = t[:n], c[:n], d_qs[:n]
    picks = sorted(set(range(0, n, a.every)) | {n - 1})
    cf = [viscous_resistance(device, R, c[k], (theta, phi), props.viscosity) for k in picks]
    tau = np.interp(np.arange(n), picks, np.asarray(cf) / k_el)
    d = relax_along(t, d_qs, tau)
    k_max = int(np.argmax(d_qs))
    out = {"shear_modulus_Pa": a.shear_modulus, "field_V_per_m": a.field,
           "elastic_stiffness_N_per_m": k_el, "elastic_stiffness_over_3piG": k_el / (3 * np.pi * a.shear_modulus),
           "tau_s": [float(x) for x in np.asarray(cf) / k_el],
           "tau_over_mu_over_G": [float(x / (props.viscosity / a.shear_modulus)) for x in np.asarray(cf) / k_el],
           "tau_positions_m": [c[k].tolist() for k in picks],
           "transit_time_s": float(t[-1] - t[0]), "max_quasi_static_D": float(d_qs.max()),
           "max_transient_D": float(d.max()), "max_abs_difference_D": float(np.abs(d - d_qs).max()),
           "difference_at_max_D": float(d[k_max] - d_qs[k_max]),
           "positions": int(n)}
    print(json.dumps(out, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({**out, "t_s": t.tolist(), "D_quasi_static": d_qs.tolist(),
                       "D_transient": d.tolist()}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
