"""The reciprocal-theorem volume integral of the O(Re_p) lateral migration (Ho & Leal 1974; Hood,
Lee & Roper 2015, section 2: the same identity, equation numbers not re-checked here), evaluated on
the FEM mesh of FCM Stokes fields.

In the frame translating with the particle (velocity U_p along the channel; steady there), the
disturbance u' of a neutrally buoyant, force- and torque-free sphere obeys

    µ∇²u' − ∇p' + f_FCM = ρ f,   f = (u∞ − U_p)·∇u' + u'·∇u∞ + u'·∇u'

(u∞ the undisturbed flow; (u∞ − U_p)·∇u∞ = 0 for a unidirectional flow). Expanding u' = u₀ + Re u₁,
u₀ is the Stokes disturbance and u₁ a Stokes field forced by −ρ f(u₀). Let û be the Stokes field of
the same sphere under a unit external force along e (torque-free, zero mean strain), with particle
velocity Û. The reciprocal theorem gives the O(Re) velocity of the force-free particle along e,

    v_e = −ρ ∫ û · f(u₀) dV,                                                        (1)

and, by linearity, the force that holds the particle at its lateral position, F_e = v_e / (Û·e)
(in the slit Û ∥ e for a wall-normal e, by the x- and z-reflection symmetries). Ho & Leal (1974)
and Hood et al. (2015) state the same identity with a sphere translating at unit velocity as the
test field; the unit-force form used here differs only by the scalar Û·e.

In FCM the particle is a force distribution in a fluid that fills its volume, so (1) is exact for
the FCM fields with the integral over the **whole** domain (the particle's volume included): with
J the Gaussian averaging operator, A⁻¹ the Stokes solve and m̂ = (e, 0, Ŝ) the aux moments,
e·V₁ = m̂·J u₁ = (A⁻¹J^T m̂)·(−ρ f) because the zero-mean-strain rows vanish for both fields
(derivation in docs/inertia.md). The rigid-sphere theory integrates over the fluid outside r = a
instead; the two differ in the near field (r ≲ 2a), a correction of relative order a/ℓ.

Quadrature: tensor Gauss with ``order`` points per axis on every element (order 4 integrates the
products of three Q2 factors exactly on a box). The integrand is also binned by the (minimum
image) distance from the particle centre, so the near- and far-field shares are reported.
"""
from __future__ import annotations

import numpy as np

__all__ = ["reciprocal_integral", "reciprocal_integrals", "inertial_load", "TabulatedFlow"]


class TabulatedFlow:
    """A background flow evaluated once at the quadrature points of every element of ``mesh``
    (``velocity``/``gradient`` arrays (n_elements, nq, 3[, 3])): the integral then costs no series
    evaluation per position (the duct series takes seconds per million points)."""

    def __init__(self, flow, mesh, order=4):
        pts, _ = mesh.element_quadrature(None, order=order)
        self.flow, self.order = flow, int(order)
        self.u = flow.velocity(pts)
        self.G = flow.gradient(pts)

    def at_elements(self, el):
        return self.u[el], self.G[el]


def _forcing(mesh, disturbance, background, particle_velocity, order, chunk):
    """Per chunk of elements: (elements, points, weights, phi, (advection, production, quadratic))
    with the three parts of f (module docstring) at the quadrature points, each (ne, nq, 3)."""
    u0 = np.asarray(disturbance, dtype=float)
    Up = np.asarray(particle_velocity, dtype=float).reshape(3)
    phi, dphi = mesh.basis_at_quadrature([0], order=order)
    dphi = np.asarray(dphi[0])                              # the same for every element of a box
    for s in range(0, mesh.n_elements, chunk):
        el = np.arange(s, min(s + chunk, mesh.n_elements))
        pts, w = mesh.element_quadrature(el, order=order)
        v0 = u0[mesh.velocity_dofs[el]]                      # (ne, 27, 3)
        a0 = np.einsum("qa,eac->eqc", phi, v0)
        G0 = np.einsum("qad,eac->eqcd", dphi, v0)            # ∂_d u_c
        if hasattr(background, "at_elements"):
            if background.order != order:
                raise ValueError(f"TabulatedFlow has order {background.order}, the integral uses {order}")
            ub, Gb = background.at_elements(el)
            ub = ub - Up
        else:
            ub = background.velocity(pts) - Up
            Gb = background.gradient(pts)
        yield el, pts, w, phi, (np.einsum("eqd,eqcd->eqc", ub, G0), np.einsum("eqd,eqcd->eqc", a0, Gb),
                                np.einsum("eqd,eqcd->eqc", a0, G0))


def inertial_load(mesh, disturbance, background, particle_velocity, rho=1.0, order=4, chunk=4096):
    """Nodal load (n_nodes, 3) of the body force −ρ f(u₀), ``b_a = −ρ ∫ φ_a f dV`` with the
    quadrature of :func:`reciprocal_integral`: the right-hand side of the O(Re) Stokes problem
    solved directly (the check of eq. 1: û·b equals −ρ times the integral, to rounding)."""
    b = np.zeros((mesh.n_nodes, 3))
    for el, _, w, phi, terms in _forcing(mesh, disturbance, background, particle_velocity, order, chunk):
        f = terms[0] + terms[1] + terms[2]
        be = -rho * np.einsum("qa,eq,eqc->eac", phi, w, f)
        np.add.at(b, mesh.velocity_dofs[el].ravel(), be.reshape(-1, 3))
    return b


def reciprocal_integral(mesh, disturbance, aux, background, particle_velocity, centre, order=4,
                        radii=(), chunk=4096):
    """∫ û·f dV of eq. (1) for one auxiliary field (:func:`reciprocal_integrals`)."""
    return reciprocal_integrals(mesh, disturbance, [aux], background, particle_velocity, centre, order,
                                radii, chunk)[0]


def reciprocal_integrals(mesh, disturbance, auxes, background, particle_velocity, centre, order=4,
                         radii=(), chunk=4096):
    """∫ û·f dV of eq. (1) over the mesh (module docstring) for each field of ``auxes`` (the
    forcing f is evaluated once); multiply by −ρ for v_e.

    mesh : uniform box mesh (``element_quadrature``, ``basis_at_quadrature``, ``velocity_dofs``).
    disturbance, aux : nodal Q2 fields (n_nodes, 3): u₀ and û.
    background : object with ``velocity(x)`` and ``gradient(x)`` (``G[..., i, j] = ∂_j u_i``).
    particle_velocity : U_p (3,), the frame velocity. centre : particle centre (3,).
    radii : distances at which the cumulative integral over |x − Y| < R is also returned.

    Returns a list of dicts (one per aux field): ``total`` and its three parts ``advection``
    ((u∞ − U_p)·∇u₀), ``production`` (u₀·∇u∞), ``quadratic`` (u₀·∇u₀); ``within`` (cumulative
    totals at ``radii``). ``background`` may be a :class:`TabulatedFlow` of the same ``order``.
    """
    uhs = [np.asarray(a, dtype=float) for a in auxes]
    Y = np.asarray(centre, dtype=float).reshape(3)
    L = np.asarray(mesh.lengths, dtype=float)
    per = np.asarray(mesh.periodic, dtype=bool)
    radii = np.asarray(radii, dtype=float).reshape(-1)
    parts = np.zeros((len(uhs), 3))
    within = np.zeros((len(uhs), radii.size))
    for el, pts, w, phi, terms in _forcing(mesh, disturbance, background, particle_velocity, order, chunk):
        if radii.size:
            d = pts - Y
            d[..., per] -= L[per] * np.round(d[..., per] / L[per])
            r = np.sqrt((d * d).sum(axis=-1))
        for k, uh in enumerate(uhs):
            ah = np.einsum("qa,eac->eqc", phi, uh[mesh.velocity_dofs[el]])
            dens = [np.einsum("eqc,eqc->eq", ah, t) * w for t in terms]
            parts[k] += [dd.sum() for dd in dens]
            if radii.size:
                tot = dens[0] + dens[1] + dens[2]
                within[k] += [(tot[r < R]).sum() for R in radii]
    return [{"total": float(p.sum()), "advection": float(p[0]), "production": float(p[1]),
             "quadratic": float(p[2]), "within": dict(zip(radii.tolist(), wk.tolist()))}
            for p, wk in zip(parts, within)]
