"""Quasi-static shape of an incompressible neo-Hookean disc under a surface load.

Zhou et al. (2016, §2.3) model the particle as an incompressible neo-Hookean solid of shear modulus
G deformed by the Maxwell stress (eqs. 12-14) and the fluid stress. Its viscous relaxation time
mu/G (50 us at G = 20 Pa) is far below the transit time (~0.1 s), so the shape at each position is
the elastic equilibrium under the current surface traction (docs/electrokinetic.md, "Soft
particle").

Plane strain, total Lagrangian, mixed displacement/pressure (Taylor-Hood P2/P1 on the quadratic
disc mesh of scikit-fem, ``MeshTri2.init_circle``). Stored energy W = (G/2)(tr C - 2) - p (J - 1)
(the out-of-plane stretch is 1, so tr C + 1 = I1), first Piola-Kirchhoff stress
P = G F - p J F^-T; incompressibility J = det F = 1 is imposed weakly with the P1 pressure. The
load is a dead load on the reference circle, given as the force per unit reference angle
g(Theta) in a truncated Fourier series (:class:`SurfaceLoad`); the coupling loop in
:mod:`.soft_particle` re-evaluates it on the deformed shape until the shape stops changing, so the
converged shape carries the traction of its own deformed surface. Rigid motions are removed by
Lagrange multipliers (mean displacement and mean rotation zero). The particle is force- and
torque-free, so its surface load is self-equilibrated; what a sampled traction carries as net
force and torque is a discretisation residue (the pointwise Maxwell traction against the
residual-form DEP force, the lagged fluid traction), and it is removed before the solve
(``balanced``; reported as ``imbalance``): a dead net force or couple on a free body has no
equilibrium under finite rotations, and Newton stalled on one (a campaign point, G = 16 Pa).

Newton's method with the exact tangent and a backtracking line search; if it does not converge
from the given start, the load is ramped up in ``RAMP`` steps from the undeformed disc, and if
that fails too (after a warm start) Newton restarts from the undeformed disc at the full load; it
raises if that does not converge either.

Small-deformation check (tests): a pressure p2 cos 2Theta on a disc of radius a moves its surface
radially by u_r = -(p2 a / 3G) cos 2Theta (plane-strain incompressible elasticity, Airy function
(A r^2 + B r^4) cos 2Theta; Timoshenko & Goodier 1970, §43), so an insulating cylinder in a
uniform field E0, whose surface pressure is eps E0^2 (1 - cos 2Theta), elongates along the field
with Taylor deformation D = eps E0^2 / (3G).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


RAMP = 8                                  # load steps of the fallback continuation


@dataclass(frozen=True)
class SurfaceLoad:
    """Force per unit reference angle g(Theta) = a0 + sum_m (a_m cos m Theta + b_m sin m Theta)
    (N/m per radian in 2D); ``cos``/``sin`` have shape (M + 1, 2) (row 0 of ``sin`` unused)."""

    cos: np.ndarray
    sin: np.ndarray

    @classmethod
    def from_point_forces(cls, theta, forces, modes):
        """Fourier coefficients of a set of point forces ``forces`` (n, 2) at reference angles
        ``theta`` (n,): the exact coefficients of the sum of delta functions, truncated at
        ``modes`` (a quadrature of the traction over the deformed surface gives such a set)."""
        theta = np.asarray(theta, float)
        forces = np.asarray(forces, float)
        m = np.arange(modes + 1)[:, None]
        c, s = np.cos(m * theta), np.sin(m * theta)
        a = c @ forces / np.pi
        b = s @ forces / np.pi
        a[0] *= 0.5
        b[0] = 0.0
        return cls(a, b)

    def __call__(self, theta):
        theta = np.asarray(theta, float)
        m = np.arange(self.cos.shape[0])
        c = np.cos(np.multiply.outer(theta, m))
        s = np.sin(np.multiply.outer(theta, m))
        return c @ self.cos + s @ self.sin

    @property
    def net_force(self):
        return 2.0 * np.pi * self.cos[0]

    def torque(self, radius):
        """Net torque about the centre of the load applied on the circle of ``radius``."""
        return float(radius * np.pi * (self.cos[1][1] - self.sin[1][0]))

    def balanced(self, radius):
        """The load without its net force (mode 0) and net torque (a uniform tangential
        traction, the only part of mode 1 with a moment about the centre)."""
        cos, sin = self.cos.copy(), self.sin.copy()
        tau = self.torque(radius) / (2.0 * np.pi * radius)    # tangential force per radian
        cos[0] = 0.0
        cos[1][1] -= tau
        sin[1][0] += tau
        return SurfaceLoad(cos, sin)


@dataclass
class DiscShape:
    """Solution: displacement (vector P2 dofs) and pressure (P1) on the reference disc, with the
    boundary's displacement at the reference angles ``theta`` of the boundary nodes."""

    displacement: np.ndarray
    pressure: np.ndarray
    theta: np.ndarray                      # reference angles of the boundary nodes (sorted)
    boundary_displacement: np.ndarray      # (n, 2) at those angles
    newton_iterations: int
    imbalance: np.ndarray                  # net force (x, y) and torque removed from the load

    def taylor_deformation(self, radius):
        """D = (L - B)/(L + B) of the boundary, with L, B the largest and smallest diameters
        through the centroid measured at the boundary nodes (exact for an ellipse sampled at
        its axes; the tests use it at small strain, where the shape is an ellipse)."""
        x = radius * np.column_stack([np.cos(self.theta), np.sin(self.theta)]) \
            + self.boundary_displacement
        x = x - x.mean(axis=0)
        r = np.hypot(*x.T)
        return float((r.max() - r.min()) / (r.max() + r.min()))


class NeoHookeanDisc:
    """Incompressible neo-Hookean disc of ``radius`` and ``shear_modulus`` (module docstring).

    ``refinements`` sets the mesh (scikit-fem ``MeshTri2.init_circle``: 3 gives 256 curved
    triangles with 64 boundary nodes). The mesh and the bases are built once and reused for every
    load (the trajectory calls :meth:`solve` a few times per position)."""

    def __init__(self, radius, shear_modulus, refinements=3):
        from skfem import Basis, ElementTriP1, ElementTriP2, ElementVector, FacetBasis, MeshTri2

        if not radius > 0 or not shear_modulus > 0:
            raise ValueError(f"radius and shear modulus must be > 0, got {radius}, {shear_modulus}")
        self.radius, self.shear_modulus = float(radius), float(shear_modulus)
        mesh = MeshTri2.init_circle(refinements)
        mesh = mesh.scaled(self.radius)
        self.mesh = mesh
        self.vector = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
        self.pressure_basis = self.vector.with_element(ElementTriP1())
        self.boundary = FacetBasis(mesh, ElementVector(ElementTriP2()),
                                   facets=mesh.boundary_facets(), intorder=6)
        d = self.vector.get_dofs(mesh.boundary_facets())
        bx = np.concatenate([d.nodal["u^1"], d.facet["u^1"]])
        by = np.concatenate([d.nodal["u^2"], d.facet["u^2"]])
        loc = self.vector.doflocs[:, bx]
        theta = np.mod(np.arctan2(loc[1], loc[0]), 2 * np.pi)
        order = np.argsort(theta)
        self._bx, self._by, self._theta = bx[order], by[order], theta[order]
        self._component = np.zeros(self.vector.N, dtype=np.int64)
        self._component[np.concatenate([self.vector.nodal_dofs[1], self.vector.facet_dofs[1]])] = 1
        self.rigid_rows = self.rigid_constraint_rows()

    def rigid_constraint_rows(self):
        """Rows of the mean displacement and mean rotation (3 x N)."""
        from skfem import LinearForm, asm

        @LinearForm
        def mean_x(v, w):
            return v[0]

        @LinearForm
        def mean_y(v, w):
            return v[1]

        @LinearForm
        def rotation(v, w):
            return w.x[0] * v[1] - w.x[1] * v[0]

        return np.vstack([asm(f, self.vector) for f in (mean_x, mean_y, rotation)])

    def solve(self, load, initial=None, tol=1e-10, max_iter=25):
        """Equilibrium under ``load`` (:class:`SurfaceLoad`); Newton from ``initial`` (a
        :class:`DiscShape`) or the undeformed disc. ``tol`` is on the residual relative to the
        load's magnitude. Raises ``RuntimeError`` when Newton does not converge."""
        from scipy.sparse import bmat, csr_matrix
        from scipy.sparse.linalg import spsolve
        from skfem import BilinearForm, LinearForm, asm
        from skfem.helpers import ddot, det, grad, inv, mul, transpose

        G = self.shear_modulus
        R = self.radius
        imbalance = np.array([*load.net_force, load.torque(R)])
        given = load
        load = load.balanced(R)

        def _nodal(surface_load):
            @LinearForm
            def external(v, w):
                theta = np.arctan2(w.x[1], w.x[0])
                g = surface_load(theta)                   # (..., 2) force per radian
                return (g[..., 0] * v[0] + g[..., 1] * v[1]) / R   # dS = R dTheta

            return asm(external, self.boundary)

        f_ext = _nodal(load)
        # a balanced load may (nearly) vanish: judge the residual against the given load then
        floor = max(1e-6 * np.abs(_nodal(given)).max(), 1e-12 * G * R)
        nu, n_p = self.vector.N, self.pressure_basis.N
        u = np.zeros(nu) if initial is None else initial.displacement.copy()
        p = np.zeros(n_p) if initial is None else initial.pressure.copy()
        lam = np.zeros(3)

        def kinematics(w):
            F = grad(w["u"])
            F = F + np.eye(2)[:, :, None, None]
            J = det(F)
            FinvT = transpose(inv(F))
            return F, J, FinvT

        @LinearForm
        def internal_u(v, w):
            F, J, FinvT = kinematics(w)
            P = G * F - w["p"] * J * FinvT
            return ddot(P, grad(v))

        @LinearForm
        def internal_p(q, w):
            _, J, _ = kinematics(w)
            return -(J - 1.0) * q

        @BilinearForm
        def tangent_uu(du, v, w):
            _, J, FinvT = kinematics(w)
            gdu, gv = grad(du), grad(v)
            a = ddot(FinvT, gdu) * ddot(FinvT, gv) - ddot(mul(FinvT, mul(transpose(gdu), FinvT)), gv)
            return G * ddot(gdu, gv) - w["p"] * J * a

        @BilinearForm
        def tangent_pu(du, q, w):
            _, J, FinvT = kinematics(w)
            return -J * ddot(FinvT, grad(du)) * q

        C = csr_matrix(self.rigid_rows)

        def residual(u, p, lam, f):
            uf = self.vector.interpolate(u)
            pf = self.pressure_basis.interpolate(p)
            r_u = asm(internal_u, self.vector, u=uf, p=pf) - f + C.T @ lam
            return np.concatenate([r_u, asm(internal_p, self.pressure_basis, u=uf), C @ u]), uf, pf

        def newton(u, p, lam, f):
            scale = max(np.abs(f).max(), floor)
            res, uf, pf = residual(u, p, lam, f)
            for it in range(1, max_iter + 1):
                Kuu = asm(tangent_uu, self.vector, u=uf, p=pf)
                Kpu = asm(tangent_pu, self.vector, self.pressure_basis, u=uf)
                K = bmat([[Kuu, Kpu.T, C.T], [Kpu, None, None], [C, None, None]], format="csc")
                dx = spsolve(K, -res)
                if not np.all(np.isfinite(dx)):
                    raise RuntimeError("neo-Hookean disc: singular Newton system")
                # backtracking: halve the step while it raises the residual (large strains)
                norm0, step = np.linalg.norm(res), 1.0
                for _ in range(8):
                    trial = (u + step * dx[:nu], p + step * dx[nu:nu + n_p],
                             lam + step * dx[nu + n_p:])
                    res_t, uf_t, pf_t = residual(*trial, f)
                    if np.all(np.isfinite(res_t)) and np.linalg.norm(res_t) < norm0:
                        break
                    step *= 0.5
                (u, p, lam), res, uf, pf = trial, res_t, uf_t, pf_t
                if np.abs(res).max() <= tol * scale:
                    return u, p, lam, it
            raise RuntimeError(f"neo-Hookean disc: Newton did not converge in {max_iter} "
                               f"iterations (residual {np.abs(res).max() / scale:.2e} of the load)")

        if np.abs(f_ext).max() <= 1e-9 * np.abs(_nodal(given)).max():
            # nothing but a net force and torque: the free disc stays undeformed
            u, p, lam, it = np.zeros(nu), np.zeros(n_p), np.zeros(3), 0
        else:
            u, p, lam, it = self._first_converged(newton, f_ext, (u, p, lam), initial is not None)
        bd = np.column_stack([u[self._bx], u[self._by]])
        return DiscShape(u, p, self._theta.copy(), bd, it, imbalance)

    @staticmethod
    def _first_converged(newton, f_ext, start, warm):
        """Newton from the given start; else a load continuation from the undeformed disc (RAMP
        steps, each solution the next one's start); else, after a warm start, Newton from the
        undeformed disc at the full load (tried last, so that every solve the earlier versions
        finished takes the same path). A start near the solution is not always inside Newton's
        basin: at a campaign point (G = 16.9 Pa, r_p = 8.26 um) Newton from the shape loop's
        previous iterate, 2.5 % of R from the solution, and the continuation's last step, from the
        7/8-load shape, both stalled at a residual of ~6e-4 of the load (the full Newton step left
        the region where the linearisation holds and the backtracking shrank it to nothing),
        while Newton from the undeformed disc converged in 6 iterations
        (tests/fullmodels/electrokinetic/test_ek_elastic_disc.py keeps that load)."""
        nu, n_p = len(start[0]), len(start[1])
        zero = (np.zeros(nu), np.zeros(n_p), np.zeros(3))
        try:
            return newton(*start, f_ext)
        except RuntimeError as exc:
            failure = exc
        try:
            # a dead load on a strongly deformed disc can be out of Newton's reach from a
            # distant guess: continuation
            (u, p, lam), it = zero, 0
            for k in range(1, RAMP + 1):
                u, p, lam, n = newton(u, p, lam, f_ext * (k / RAMP))
                it += n
            return u, p, lam, it
        except RuntimeError as exc:
            failure = exc
        if warm:
            return newton(*zero, f_ext)
        raise failure
