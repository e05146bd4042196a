"""Manufactured 3D Stokes solution in a closed box: Taylor-Hood Q2-Q1 convergence rates.

u = g(z) (X(x) Y'(y), -X'(x) Y(y), 0) with X = (x(1-x))^2, Y = (y(1-y))^2, g = (z(1-z))^2 is
divergence free and vanishes on every face of the unit cube; p = cos(pi x) cos(pi y) (z - 1/2).
f = -mu lap u + grad p. Expected (Q2-Q1 a priori estimates, e.g. Boffi, Brezzi & Fortin, "Mixed
Finite Element Methods and Applications", §8.8): ||u - u_h||_L2 = O(h^3), ||p - p_h||_L2 = O(h^2).
A sign error in B, a wrong wall elimination or a broken pressure gauge shows up as a lost rate.
"""
import numpy as np
from numpy.polynomial import Polynomial as P

from fullmodels.fem import BoxMesh, StokesSolver

MU = 0.8
X = P([0, 1, -1]) ** 2           # (x(1-x))^2
Y = X
G = X


def _d(p, k):
    return p.deriv(k) if k else p


def velocity(x):
    a, b, c = x[:, 0], x[:, 1], x[:, 2]
    ux = G(c) * X(a) * _d(Y, 1)(b)
    uy = -G(c) * _d(X, 1)(a) * Y(b)
    return np.stack([ux, uy, 0 * a], axis=1)


def pressure(x):
    return np.cos(np.pi * x[:, 0]) * np.cos(np.pi * x[:, 1]) * (x[:, 2] - 0.5)


def force(x):
    a, b, c = x[:, 0], x[:, 1], x[:, 2]
    lap_ux = (_d(G, 2)(c) * X(a) * _d(Y, 1)(b) + G(c) * _d(X, 2)(a) * _d(Y, 1)(b)
              + G(c) * X(a) * _d(Y, 3)(b))
    lap_uy = -(_d(G, 2)(c) * _d(X, 1)(a) * Y(b) + G(c) * _d(X, 3)(a) * Y(b)
               + G(c) * _d(X, 1)(a) * _d(Y, 2)(b))
    gp = np.stack([-np.pi * np.sin(np.pi * a) * np.cos(np.pi * b) * (c - 0.5),
                   -np.pi * np.cos(np.pi * a) * np.sin(np.pi * b) * (c - 0.5),
                   np.cos(np.pi * a) * np.cos(np.pi * b)], axis=1)
    return -MU * np.stack([lap_ux, lap_uy, 0 * a], axis=1) + gp


def _errors(n):
    mesh = BoxMesh((1.0, 1.0, 1.0), (n, n, n))
    sol = StokesSolver(mesh, MU, tol=1e-11).solve(body_force=force)
    pts, w = mesh.element_quadrature(order=4)
    phi, _ = mesh.basis_at_quadrature(order=4)
    uh = np.einsum("qi,eic->eqc", phi, sol.velocity[mesh.velocity_dofs])
    psi, _ = mesh.pressure_basis_at_quadrature(order=4)
    ph = np.einsum("qi,ei->eq", psi, sol.pressure[mesh.pressure_dofs])
    ue = velocity(pts.reshape(-1, 3)).reshape(uh.shape)
    pe = pressure(pts.reshape(-1, 3)).reshape(ph.shape)
    pe -= np.sum(w * pe) / w.sum()     # exact mean is 0 already; guard the gauge anyway
    eu = np.sqrt(np.sum(w[..., None] * (uh - ue) ** 2) / np.sum(w[..., None] * ue**2))
    ep = np.sqrt(np.sum(w * (ph - pe) ** 2) / np.sum(w * pe**2))
    return eu, ep


def test_manufactured_solution_rates():
    cells = (4, 8, 12)
    errs = np.array([_errors(n) for n in cells])
    h = 1.0 / np.asarray(cells)
    ru = np.polyfit(np.log(h), np.log(errs[:, 0]), 1)[0]
    rp = np.polyfit(np.log(h), np.log(errs[:, 1]), 1)[0]
    # measured: velocity 3.8-3.9 on these grids (3.75 between 18 and 24 cells: still approaching the
    # asymptotic 3 from above), pressure 2.0
    assert 2.8 <= ru <= 4.2, (errs, ru)
    assert 1.8 <= rp <= 2.4, (errs, rp)
    assert errs[-1, 0] < 5e-3 and errs[-1, 1] < 5e-3
