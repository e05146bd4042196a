"""Electrokinetic verification: exact identities, DEP on a cylinder, electrophoresis in a tube.

ek-smoluchowski: in the thin-EDL model the particle velocity is linear in (zeta_p, zeta_w) and
vanishes for zeta_w = zeta_p (the flow is then the potential flow eps zeta grad phi / mu, which
meets every slip condition; Zhou et al. 2016, eqs. 9-10), hence U = (1 - zeta_w/zeta_p) f U0 and
U(zeta_w = -3 zeta_p) / U(zeta_w = 0) = 4 exactly. Checked on a cylinder on the centreline of an
infinitely long 2D slit (far-field ends), where the wall factor f(lambda) = U / U0 (U0 = eps zeta_p
E0 / mu, lambda = a / half-width) is also reported, converged under refinement.

ek-dep-cylinder: an insulating cylinder of radius a in phi = -E0 x - g (x^2 - y^2)/2 carries the
Maxwell-stress force F = -2 pi eps a^2 E0 g per unit length (the 2D dipole force with
Clausius-Mossotti factor -1; exterior solution phi = -E0 (r + a^2/r) cos t - g (r^2 + a^4/r^2)
cos 2t / 2 imposed on an outer circle). An equal-area insulating ellipse (semi-axes a, b; its
dipole coefficient per unit length is pi b (a + b) with the field along a) carries
F_ellipse / F_circle = (a + b) / (2a) with the major axis along E, (a + b) / (2b) across it.
The semi-axes 6.25 and 4 um against r = 5 um are those of Zhou et al. (2016, fig. 3).

ek-soft-cylinder: an incompressible neo-Hookean cylinder (radius a, shear modulus G) in a uniform
field E0 (insulating, so its surface field is tangential, 2 E0 sin t, and the Maxwell traction a
pressure eps E0^2 (1 - cos 2t)) elongates along E; at small strain plane-strain incompressible
elasticity gives the Taylor deformation D = eps E0^2 / (3G) (derivation in
fullmodels/electrokinetic/elastic_disc.py: u_r = -(p2 a / 3G) cos 2t for a pressure p2 cos 2t,
Timoshenko & Goodier 1970, §43). Checks the whole shape loop (Maxwell traction on the deformed
mesh, Fourier load, nonlinear disc, fixed point) in a wide slit with equal zeta potentials (no
flow); at larger strain D falls below the linear value (reported, not judged).

ek-keh-anderson: a rigid sphere (radius a) on the axis of an infinitely long tube (radius R),
axisymmetric, far field E0 along the axis: f = U_p / ((1 - zeta_w/zeta_p) U0) against the series of
Keh & Anderson (1985, J. Fluid Mech. 153, 417; quoted as eq. 15 of Zhou et al. 2016)
f = 1 - 1.28987 l^3 + 1.89632 l^5 - 1.02780 l^6, l = d/a (sphere/tube diameter ratio) = a/R.
"""
from __future__ import annotations

import math

import numpy as np

from . import register, result

SOURCE_SLIP = ("exact linearity identity of the thin-EDL model (Smoluchowski slip; "
               "Zhou et al. 2016, eqs. 9-10)")
SOURCE_DEP = ("2D dipole DEP force on an insulating cylinder, F = -2 pi eps a^2 E0 g; "
              "equal-area ellipse ratio (a+b)/(2a) (depolarisation factor b/(a+b))")
SOURCE_KA = "Keh & Anderson (1985), J. Fluid Mech. 153, 417 (series quoted in Zhou et al. 2016, eq. 15)"

PROPS = dict(permittivity=7.08e-10, viscosity=1e-3, zeta_particle=20e-3)
E0 = 30e3                                    # V/m
HALF_WIDTH = 100e-6
SLIT_LENGTH = 8.0                            # in half-widths: the disturbance decays ~exp(-2x/H)
# (far size / H, particle size / a, grading distance / a) per level
SLIT_MESHES = {"fast": [(0.5, 0.1, 20.0)], "full": [(0.5, 0.1, 20.0), (0.35, 0.07, 20.0), (0.25, 0.05, 20.0)]}
SLIT_LAMBDAS = {"fast": (0.1,), "full": (0.05, 0.1, 0.2)}
IDENTITY_TOL = 1e-4

DEP_RADIUS = 5e-6
DEP_GRADIENT = 1e9                           # g, V/m^2
DEP_OUTER = 10.0                             # outer circle radius / a
DEP_MESHES = {"fast": [(0.1,)], "full": [(0.2,), (0.1,), (0.05,)]}
DEP_TOL = 5e-3
ELLIPSE = (6.25e-6, 4e-6)

SOFT_RADIUS = 10e-6
SOFT_HALF_WIDTH = 20.0                        # slit half-width / a (field correction ~ (a/H)^2)
SOFT_MESHES = {"fast": [(4.0, 0.1)], "full": [(4.0, 0.2), (4.0, 0.1), (2.0, 0.05)]}  # far/a, particle/a
SOFT_SMALL_STRAIN = 1e-3                      # D of the judged point: G = eps E0^2 / (3 D)
SOFT_LARGE = {"fast": (), "full": (0.01, 0.04)}                  # linear D of the reported points
SOFT_TOL = 1e-2
SOURCE_SOFT = ("plane-strain incompressible elasticity of a disc under eps E0^2 (1 - cos 2t): "
               "D = eps E0^2/(3G) (Timoshenko & Goodier 1970, §43)")

KA_RATIOS = {"fast": (0.2, 0.5), "full": (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)}
KA_MESHES = {"fast": [(0.3, 0.1)], "full": [(0.3, 0.1), (0.3, 0.05)]}
KA_LENGTHS = {"fast": (6.0,), "full": (6.0, 10.0)}    # half-length / tube radius
KA_TOL = 5e-3


def _props(zeta_wall):
    from fullmodels.electrokinetic.model import Electrokinetics

    return Electrokinetics(zeta_wall=zeta_wall, **PROPS)


def smoluchowski_velocity(lam, mesh, zeta_wall):
    """Axial velocity of a cylinder (radius lam * H) on the centreline of the slit, in units of U0."""
    from fullmodels.electrokinetic import geometry, meshing
    from fullmodels.electrokinetic.model import solve_state

    hf, hp, grading = mesh
    a = lam * HALF_WIDTH
    domain = geometry.slit_with_particle(HALF_WIDTH, SLIT_LENGTH * HALF_WIDTH, geometry.circle_hole((0.0, 0.0), a))
    tagged = meshing.load_or_build(domain, hf * HALF_WIDTH, hp * a, grading)
    state = solve_state(tagged, _props(zeta_wall), (0.0, 0.0), inlet_field=E0, far_field=True)
    U0 = PROPS["permittivity"] * PROPS["zeta_particle"] * E0 / PROPS["viscosity"]
    return float(state.motion.velocity[0] / U0), tagged.n_elements


@register("ek-smoluchowski")
def smoluchowski_case(level):
    zp = PROPS["zeta_particle"]
    out = []
    for lam in SLIT_LAMBDAS[level]:
        f_by_mesh, n_by_mesh, same_by_mesh, ratio_by_mesh = [], [], [], []
        for mesh in SLIT_MESHES[level]:
            f, n = smoluchowski_velocity(lam, mesh, 0.0)
            same, _ = smoluchowski_velocity(lam, mesh, zp)
            three, _ = smoluchowski_velocity(lam, mesh, -3.0 * zp)
            f_by_mesh.append(f)
            n_by_mesh.append(n)
            same_by_mesh.append(same)
            ratio_by_mesh.append(three / f)
        params = {"lambda": lam, "E0_V_per_m": E0, "slit_length_over_half_width": SLIT_LENGTH}
        details = {"elements": n_by_mesh, "meshes_far_particle_grading": SLIT_MESHES[level],
                   "wall_factor": f_by_mesh}
        out.append(result(f"ek-smoluchowski ratio U(zw=-3zp)/U(zw=0) lambda={lam}", params,
                          ratio_by_mesh[-1], 4.0, IDENTITY_TOL, SOURCE_SLIP, details))
        # U(zw = zp) = 0: the residual velocity relative to U(zw = 0), compared with 0 on an absolute scale
        # reported as 1 + U(zw=zp)/U(zw=0), and named so (one source for the case's row)
        res = result(f"ek-smoluchowski 1 + U(zw=zp)/U(zw=0) lambda={lam}", params,
                     1.0 + same_by_mesh[-1] / f_by_mesh[-1], 1.0, IDENTITY_TOL, SOURCE_SLIP, details)
        out.append(res)
        if len(f_by_mesh) > 1:
            # wall factor converged under refinement: the last two meshes agree within 1e-4
            out.append(result(f"ek-smoluchowski wall factor f({lam}) converged", params, f_by_mesh[-1],
                              f_by_mesh[-2], IDENTITY_TOL, "mesh refinement (finest vs previous)", details))
    return out


def dep_force(hole, C, hp):
    """Maxwell-stress force (Fx, Fy, T) on an insulating particle ``hole`` in the quadratic field,
    Dirichlet data on the outer circle: far field plus the particle's dipole (coefficient ``C``)
    and the circle's quadrupole (decaying as r^-2, its residue at the outer circle is O((a/R)^4))."""
    from fullmodels.electrokinetic import geometry, meshing, potential
    from fullmodels.electrokinetic.discretisation import Discretisation

    a, g = DEP_RADIUS, DEP_GRADIENT
    domain = geometry.disc_with_particle(DEP_OUTER * a, hole)
    tagged = meshing.load_or_build(domain, 2.0 * a, hp * a, 8.0)
    disc = Discretisation(tagged)
    x, y = disc.scalar.doflocs
    r2 = x * x + y * y
    outer = -E0 * x - 0.5 * g * (x * x - y * y) - E0 * C * x / r2 - 0.5 * g * a**4 * (x * x - y * y) / r2**2
    phi = potential.solve_potential(disc, {"outer": outer})
    return np.array(potential.maxwell_force(disc, phi, PROPS["permittivity"], (0.0, 0.0))), tagged.n_elements


@register("ek-dep-cylinder")
def dep_case(level):
    from fullmodels.electrokinetic import geometry

    a, eps = DEP_RADIUS, PROPS["permittivity"]
    ref = -2.0 * math.pi * eps * a * a * E0 * DEP_GRADIENT
    forces, elems = [], []
    for (hp,) in DEP_MESHES[level]:
        F, n = dep_force(geometry.circle_hole((0.0, 0.0), a), a * a, hp)
        forces.append(float(F[0]))
        elems.append(n)
    params = {"radius_m": a, "E0_V_per_m": E0, "g_V_per_m2": DEP_GRADIENT}
    details = {"elements": elems, "force_N_per_m": forces, "particle_mesh_over_a": DEP_MESHES[level]}
    out = [result("ek-dep-cylinder circle", params, forces[-1], ref, DEP_TOL, SOURCE_DEP, details)]
    A, B = ELLIPSE
    hp = DEP_MESHES[level][-1][0]
    along, _ = dep_force(geometry.ellipse_hole((0.0, 0.0), A, B, 0.0), B * (A + B) / 2, hp)
    across, _ = dep_force(geometry.ellipse_hole((0.0, 0.0), A, B, 0.5 * math.pi), A * (A + B) / 2, hp)
    eparams = dict(params, semi_axes_m=[A, B])
    out.append(result("ek-dep-cylinder ellipse/circle, major axis along E", eparams,
                      float(along[0] / forces[-1]), (A + B) / (2 * A), DEP_TOL, SOURCE_DEP))
    out.append(result("ek-dep-cylinder ellipse/circle, major axis across E", eparams,
                      float(across[0] / forces[-1]), (A + B) / (2 * B), DEP_TOL, SOURCE_DEP))
    return out


def soft_cylinder_deformation(linear_D, mesh):
    """Taylor deformation of the neo-Hookean cylinder whose linear theory gives ``linear_D``."""
    from fullmodels.electrokinetic import geometry, soft_particle
    from fullmodels.electrokinetic.elastic_disc import NeoHookeanDisc
    from fullmodels.electrokinetic.model import Electrokinetics

    a = SOFT_RADIUS
    props = Electrokinetics(zeta_wall=PROPS["zeta_particle"], **PROPS)    # equal zetas: no flow
    G = PROPS["permittivity"] * E0**2 / (3.0 * linear_D)
    hf, hp = mesh
    st = soft_particle.soft_state(
        lambda hole: geometry.slit_with_particle(SOFT_HALF_WIDTH * a, 2 * SOFT_HALF_WIDTH * a, hole),
        props, NeoHookeanDisc(a, G), (0.0, 0.0), hf * a, hp * a, inlet_field=E0, far_field=True)
    return st.deformation, st.elements, st.iterations, G


@register("ek-soft-cylinder")
def soft_cylinder_case(level):
    rows = [soft_cylinder_deformation(SOFT_SMALL_STRAIN, m) for m in SOFT_MESHES[level]]
    params = {"radius_m": SOFT_RADIUS, "E0_V_per_m": E0, "shear_modulus_Pa": rows[-1][3],
              "slit_half_width_over_a": SOFT_HALF_WIDTH}
    details = {"D_over_linear_by_mesh": [r[0] / SOFT_SMALL_STRAIN for r in rows],
               "elements": [r[1] for r in rows], "shape_iterations": [r[2] for r in rows],
               "meshes_far_particle_over_a": SOFT_MESHES[level]}
    for D in SOFT_LARGE[level]:
        d, _, it, G = soft_cylinder_deformation(D, SOFT_MESHES[level][-1])
        details[f"D/linear at linear D={D} (G={G:.3g} Pa)"] = d / D
    return [result("ek-soft-cylinder", params, rows[-1][0], SOFT_SMALL_STRAIN, SOFT_TOL,
                   SOURCE_SOFT, details)]


def keh_anderson(ratio):
    """Keh & Anderson (1985) wall factor, truncated series (Zhou et al. 2016, eq. 15)."""
    return 1.0 - 1.28987 * ratio**3 + 1.89632 * ratio**5 - 1.02780 * ratio**6


def tube_wall_factor(ratio, mesh, half_length):
    from fullmodels.electrokinetic import geometry, meshing
    from fullmodels.electrokinetic.model import solve_state

    hf, hp = mesh
    a = 5e-6
    R = a / ratio
    domain = geometry.tube_with_sphere(R, 2.0 * half_length * R, a)
    tagged = meshing.load_or_build(domain, hf * R, hp * a, 2.0 / ratio)
    state = solve_state(tagged, _props(0.0), (0.0, 0.0), inlet_field=E0, far_field=True)
    U0 = PROPS["permittivity"] * PROPS["zeta_particle"] * E0 / PROPS["viscosity"]
    return float(state.motion.velocity[1] / U0), tagged.n_elements


@register("ek-keh-anderson")
def keh_anderson_case(level):
    computed, reference, details = {}, {}, {}
    for ratio in KA_RATIOS[level]:
        rows = {}
        for L in KA_LENGTHS[level]:
            for mesh in KA_MESHES[level]:
                rows[f"L/R={L} far={mesh[0]} particle={mesh[1]}"] = tube_wall_factor(ratio, mesh, L)
        key = f"d/a={ratio}"
        computed[key] = list(rows.values())[-1][0]
        reference[key] = keh_anderson(ratio)
        details[key] = {k: {"f": v[0], "elements": v[1]} for k, v in rows.items()}
    within = {k: v for k, v in computed.items() if float(k.split("=")[1]) <= 0.5}
    # beyond d/a = 0.5 the truncated series is not exact: the gap is reported, not judged
    gaps = {k: (v - reference[k]) / reference[k] for k, v in computed.items() if k not in within}
    details["series_gap_beyond_0.5"] = gaps
    return [result("ek-keh-anderson f(d/a), d/a <= 0.5", {"E0_V_per_m": E0, "zeta_wall": 0.0},
                   within, {k: reference[k] for k in within}, KA_TOL, SOURCE_KA, details)]
