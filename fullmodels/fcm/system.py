"""Force Coupling Method on a finite-element Stokes solver (Liu, Maxey & Karniadakis 2004, section 2).

Each sphere n (radius a, centre Y_n) acts on the fluid with (Liu, Maxey & Karniadakis (2004), eq. 3)

    f_i(x) = F_i Delta(sigma1, x - Y) + G_ij d_j Delta(sigma2, x - Y),

``Delta(sigma, x) = (2 pi sigma^2)^(-3/2) exp(-|x|^2 / (2 sigma^2))`` (eq. 4), ``sigma1 = a/sqrt(pi)``,
``sigma2 = a/(6 sqrt(pi))^(1/3)``. The dipole ``G = S + 1/2 eps . T`` holds the torque T exerted on
the fluid (antisymmetric part; ``T_k = eps_kij G_ij``) and the stresslet S (symmetric, traceless;
an isotropic part only changes the pressure). With this sign convention a rigid sphere in a pure
straining flow E has ``S = (20/3) pi mu a^3 E`` (Batchelor's stresslet). Particle velocity and
angular velocity are Gaussian averages of the fluid velocity (eq. 7) and half the vorticity (eq. 8);
S is fixed by the zero mean strain condition (eq. 6) ``int e(u) Delta(sigma2, x - Y) dV = 0``.

Discretisation (see :mod:`fullmodels.fcm.kernels`): the Gaussians are integrated with the element
quadrature of ``mesh.elements_near(Y, cutoff * sigma1)`` (periodic minimum image through the shifts
the mesh returns); the dipole is integrated by parts onto the basis gradients. The averaging
operator is the exact transpose of the spreading, so the discrete grand mobility ``M = J A^-1 J^T``
(J: averaging, A^-1: Stokes solve) is symmetric positive definite on the generalized moments
``m = (F, T, s)`` (s: the 5 components of S in an orthonormal traceless basis) with generalized
velocities ``J u = (V, Omega, -e)`` (e: the mean strain in the same basis).

Solving (every problem is linear, so no penalty relaxation, Liu, Maxey & Karniadakis (2004), eq. 11, is needed):
each call fixes some moments (known forces/torques, zero torque), and prescribes the generalized
velocity of the others (target V for a resistance component, ``e = 0`` for every stresslet). The
unknown moments solve ``M_UU x = y_U - (J u_known)_U - (J u_background)_U``, an SPD system solved by
preconditioned conjugate gradients with the isolated-sphere resistances (6 pi mu a, 8 pi mu a^3,
(20/3) pi mu a^3) as the diagonal preconditioner. One CG iteration = one Stokes solve. Convergence:
every residual, scaled to a velocity (V rows as they are, Omega and strain rows times a), is below
``tol`` times the largest scaled generalized velocity of the problem (paper: strain to 1% of V/a;
default here ``tol = 1e-4``). Not converging within ``maxiter`` raises ``RuntimeError``.

Walls (documented rule): a Gaussian overlapping a no-slip wall is cut at the wall (its part outside
the fluid has no quadrature points). ``wall_rule="truncate"`` integrates the plain envelope over the
fluid (the force that reaches the fluid is F times the envelope's mass inside, and the average is an
un-normalised weighted integral); ``wall_rule="renormalise"`` divides each envelope by its discrete
integral over the fluid, so the full force F is applied and the average is a weighted mean. The two
agree to < 1e-4 for a particle farther than 4 sigma1 = 2.3 a from every wall (the envelope mass
beyond a plane at 4 sigma1 is 3e-5). FCM is approximate close to walls either way: measured against
Faxen's series, -2.7% on the midplane of a slit of half-gap 2a, +0.2% at 2a from one wall with the
other at 6a (``fullmodels.verification.fcm_wall_mobility``); the two rules differ by < 0.1% there.

Measured accuracy (verification cases): translational mobility ~4e-4 at sigma1/h = 0.9, 5e-5 at 1.8
(against the exact periodic Gaussian result); angular velocity and stresslet ~1% at sigma1/h = 0.9,
0.3% at 1.13, 0.05% at 1.8 (they are Gaussian averages of velocity gradients).

Cost: each CG iteration is one Stokes solve with a relaxed tolerance, plus one final solve at the
solver tolerance (see :meth:`FCMSystem._solve`); e.g. the six-bead peristaltic pump (42 unknown
moments) takes 12-18 CG iterations per configuration.

Fully periodic meshes: the Stokes solver removes the mean force density (uniform back-pressure
gradient, as in Hasimoto's problem) and returns a zero-mean velocity; FCM needs nothing extra.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fullmodels.fem.mesh import BoxMesh as _BoxMesh

from . import kernels as _k
from .theory import sigma_dipole, sigma_monopole

__all__ = ["FCMSystem", "FCMResult", "LinearFlow", "NodalFlow", "STRESSLET_BASIS", "WALL_RULES",
           "MIN_SIGMA_OVER_H"]

from problems.pumps import WALL_RULES  # noqa: E402  (one definition of the FCM wall rules)
#: smallest accepted sigma1 / h (h the largest element edge). The single-sphere mobility error is
#: ~1e-3 at sigma1/h = 1 (measured during development, docs/fem.md); below 0.5 the Gaussian is under-resolved.
MIN_SIGMA_OVER_H = 0.5


def _basis():
    B = np.zeros((5, 3, 3))
    B[0] = np.diag([1.0, -1.0, 0.0]) / math.sqrt(2.0)
    B[1] = np.diag([1.0, 1.0, -2.0]) / math.sqrt(6.0)
    for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
        B[2 + k, i, j] = B[2 + k, j, i] = 1.0 / math.sqrt(2.0)
    return B


#: (5, 3, 3) orthonormal (Frobenius) basis of symmetric traceless tensors used for stresslets/strains.
STRESSLET_BASIS = _basis()
_EPS = np.zeros((3, 3, 3))
for _i, _j, _kk in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
    _EPS[_i, _j, _kk] = 1.0
    _EPS[_j, _i, _kk] = -1.0


@dataclass(frozen=True)
class LinearFlow:
    """Background flow ``u(x) = velocity + gradient @ (x - origin)`` with ``gradient[i, j] = d u_i / d x_j``
    (trace zero). Used analytically: its Gaussian averages at a particle are ``u(Y)``, half its
    vorticity and its strain rate (exact for a linear field and a complete Gaussian)."""

    gradient: tuple
    velocity: tuple = (0.0, 0.0, 0.0)
    origin: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        g = np.asarray(self.gradient, dtype=float)
        if g.shape != (3, 3) or not np.all(np.isfinite(g)):
            raise ValueError(f"gradient must be a finite 3x3 matrix, got {self.gradient!r}")
        if abs(np.trace(g)) > 1e-12 * max(1.0, np.abs(g).max()):
            raise ValueError(f"gradient trace = {np.trace(g)!r} must be 0 (incompressible flow)")

    def averages(self, positions):
        g = np.asarray(self.gradient, dtype=float)
        V = np.asarray(self.velocity, float)[None, :] + (positions - np.asarray(self.origin, float)) @ g.T
        omega = np.einsum("kji,ij->k", _EPS, g)     # omega_k = eps_kji d_j u_i
        e = 0.5 * (g + g.T)
        return V, np.broadcast_to(0.5 * omega, V.shape), np.broadcast_to(e, (len(V), 3, 3))


class NodalFlow:
    """Background flow given by its values at the Q2 nodes of the solver's mesh, ``velocity
    (n_nodes, 3)`` (e.g. a Poiseuille profile, which Q2 represents exactly). Its particle averages
    are the discrete Gaussian averages of the interpolant (Liu, Maxey & Karniadakis (2004), eqs. 6-8,
    with the same quadrature and wall rule as the particle's own field), so curvature of the flow
    enters the particle velocity as it does in FCM (``u(Y) + sigma1^2/2 lap u`` for a complete
    Gaussian)."""

    def __init__(self, velocity):
        v = np.asarray(velocity, dtype=float)
        if v.ndim != 2 or v.shape[1] != 3 or not np.all(np.isfinite(v)):
            raise ValueError(f"velocity must be a finite (n_nodes, 3) array, got shape {np.shape(velocity)}")
        self.velocity = np.ascontiguousarray(v)


@dataclass
class FCMResult:
    """Solution of one FCM problem (SI units).

    forces, torques : (N, 3) monopole F and torque T the particles exert on the fluid;
    velocities, angular_velocities : (N, 3) from Liu, Maxey & Karniadakis (2004), eqs. 7 and 8 (background included);
    stresslets : (N, 3, 3) symmetric traceless S (zero when ``dipole=False``);
    strain_rates : (N, 3, 3) the remaining Gaussian-weighted mean strain (~0 with dipoles);
    velocity_field : nodal velocity (n_nodes, 3) of the FEM solution (without the background flow);
    solution : the last :class:`fullmodels.fem.stokes.StokesSolution` (pressure inside);
    stokes_iterations : total Krylov iterations over all Stokes solves of this call;
    stokes_solves : number of Stokes solves; stresslet_iterations : CG iterations on the moments;
    residual : final scaled residual relative to the velocity scale (see module docstring).
    """

    forces: np.ndarray
    torques: np.ndarray
    velocities: np.ndarray
    angular_velocities: np.ndarray
    stresslets: np.ndarray
    strain_rates: np.ndarray
    velocity_field: np.ndarray
    solution: object = None
    stokes_iterations: int = 0
    stokes_solves: int = 0
    stresslet_iterations: int = 0
    residual: float = 0.0
    info: dict = field(default_factory=dict)


class _Stencil:
    """Spreading/averaging data of one particle configuration: for every (element, particle) pair
    in the envelopes' support the element's node numbers and the moments C1, C2
    (:mod:`fullmodels.fcm.kernels`)."""

    def __init__(self, n_nodes, dofs, owner, C1, C2, mass1, mass2, n_points):
        self.n_nodes = n_nodes
        self.dofs = dofs
        self.owner = owner
        self.C1 = C1
        self.C2 = C2
        self.N = len(mass1)
        self.mass1 = mass1
        self.mass2 = mass2
        self.n_points = n_points

    def spread(self, F, G):
        """Nodal load (n_nodes, 3) of monopoles F (N, 3) and dipoles G (N, 3, 3)."""
        return _k.spread(self.n_nodes, self.dofs, self.owner, self.C1, self.C2,
                         np.ascontiguousarray(F, dtype=float), np.ascontiguousarray(G, dtype=float))

    def average(self, u):
        """Gaussian averages: V (N, 3) and A (N, 3, 3), A[n, i, j] = <d_j u_i>_sigma2."""
        return _k.average(np.ascontiguousarray(u, dtype=float), self.dofs, self.owner, self.C1, self.C2,
                          self.N)


class FCMSystem:
    """FCM spheres of one radius coupled to a :class:`fullmodels.fem.stokes.StokesSolver`.

    Parameters
    ----------
    stokes_solver : provides ``mesh`` (with the quadrature interface of docs/architecture.md),
        ``viscosity`` and ``solve(load=..., x0=...)``.
    radius : sphere radius a > 0 (m).
    dipole : include the stresslet (zero-mean-strain condition, eq. 6). ``False`` = monopoles (and
        any applied torques) only.
    wall_rule : ``"truncate"`` or ``"renormalise"`` (module docstring).
    cutoff : envelopes are integrated over the elements within ``cutoff * sigma1`` (default 5:
        Gaussian mass left out < 2e-5).
    tol : scaled residual of the moment iteration (default 1e-4), maxiter : CG iterations (default 60).
    min_sigma_over_h : smallest accepted ``sigma1 / h`` (default :data:`MIN_SIGMA_OVER_H`).
    quad_order : Gauss points per axis used for the envelopes (default 3, as the Stokes assembly).
    extrapolate : warm-start the moments by linear extrapolation from the last two calls of the same
        kind (useful along a smooth phase sweep; default False: the last call's moments).
    kernel : ``"auto"`` (tensor-factorised kernel on axis-aligned uniform boxes -- fused with the
        element search on a plain :class:`~fullmodels.fem.mesh.BoxMesh` -- and the point kernel on
        other meshes), ``"tensor"`` or ``"points"`` (force one; all give the same sums to rounding).
    """

    def __init__(self, stokes_solver, radius, dipole=True, wall_rule="truncate", cutoff=5.0,
                 tol=1e-4, maxiter=60, min_sigma_over_h=MIN_SIGMA_OVER_H, quad_order=3, kernel="auto",
                 extrapolate=False):
        self.solver = stokes_solver
        self.mesh = stokes_solver.mesh
        self.mu = float(stokes_solver.viscosity)
        try:
            a = float(radius)
        except (TypeError, ValueError):
            raise ValueError(f"radius = {radius!r} is invalid; must be a number > 0") from None
        if not (math.isfinite(a) and a > 0):
            raise ValueError(f"radius = {radius!r} is invalid; must be finite and > 0 (m)")
        self.radius = a
        self.sigma1 = sigma_monopole(a)
        self.sigma2 = sigma_dipole(a)
        if wall_rule not in WALL_RULES:
            raise ValueError(f"wall_rule = {wall_rule!r} is invalid; must be one of {WALL_RULES}")
        self.wall_rule = wall_rule
        self.dipole = bool(dipole)
        for name, v, lo, hi in (("cutoff", cutoff, 3.0, 10.0), ("tol", tol, 1e-12, 0.5)):
            if not (lo <= float(v) <= hi):
                raise ValueError(f"{name} = {v!r} is invalid; must be in [{lo}, {hi}]")
        self.cutoff = float(cutoff)
        self.tol = float(tol)
        self.maxiter = int(maxiter)
        if self.maxiter < 1:
            raise ValueError(f"maxiter = {maxiter!r} is invalid; must be an integer >= 1")
        self.quad_order = int(quad_order)
        if kernel not in ("auto", "tensor", "points"):
            raise ValueError(f"kernel = {kernel!r} is invalid; must be 'auto', 'tensor' or 'points'")
        if kernel == "tensor" and not (getattr(self.mesh, "is_affine_uniform", False)
                                       and hasattr(self.mesh, "element_lower_corner")):
            raise ValueError("kernel = 'tensor' needs an axis-aligned uniform box mesh (is_affine_uniform)")
        self.kernel = kernel
        h = max(self.mesh.h)
        self.sigma_over_h = self.sigma1 / h
        if self.sigma_over_h < float(min_sigma_over_h):
            raise ValueError(
                f"Gaussian under-resolved: sigma1/h = {self.sigma_over_h:.3g} (a = {a:g} m, sigma1 = "
                f"a/sqrt(pi) = {self.sigma1:g} m, largest element edge h = {h:g} m); must be >= "
                f"{min_sigma_over_h:g} (refine the mesh to h <= {self.sigma1 / min_sigma_over_h:g} m)")
        mu, a3 = self.mu, a ** 3
        self._pre = np.array([6 * math.pi * mu * a] * 3 + [8 * math.pi * mu * a3] * 3
                             + [20.0 / 3.0 * math.pi * mu * a3] * 5)
        self._vscale = np.array([1.0] * 3 + [a] * 8)      # scaled residual: V, Omega*a, strain*a
        self._cache_key = None
        self._cache = None
        self._last = None
        self._prev = None
        self._basis = None
        self.extrapolate = bool(extrapolate)

    # ------------------------------------------------------------------ geometry
    def _check_positions(self, positions):
        x = np.asarray(positions, dtype=float)
        if x.ndim == 1 and x.size == 3:
            x = x[None, :]
        if x.ndim != 2 or x.shape[1] != 3 or x.shape[0] < 1:
            raise ValueError(f"positions must have shape (N, 3) with N >= 1, got {np.shape(positions)}")
        if not np.all(np.isfinite(x)):
            raise ValueError("positions contain non-finite values")
        inside = self.mesh.contains(x, tol=0.0)
        if not np.all(inside):
            n = int(np.flatnonzero(~inside)[0])
            box = [(self.mesh.origin[d], self.mesh.origin[d] + self.mesh.lengths[d]) for d in range(3)]
            raise ValueError(f"particle {n} at {x[n].tolist()} lies outside the fluid domain {box} "
                             f"(periodic axes {self.mesh.periodic} wrap)")
        return self.mesh.wrap(x)

    def stencil(self, positions):
        """Spreading/averaging operators for a configuration (cached for the last one)."""
        x = self._check_positions(positions)
        key = x.tobytes()
        if key == self._cache_key:
            return self._cache
        mesh = self.mesh
        uniform = bool(getattr(mesh, "is_affine_uniform", False))
        tensor = uniform and hasattr(mesh, "element_lower_corner") and self.kernel != "points"
        fused = tensor and type(mesh) is _BoxMesh         # its numbering is hard-coded in stencil_box
        if tensor and self._basis is None:
            from fullmodels.fem import q2 as _q2
            xi, wq = _q2.gauss_1d(self.quad_order)
            L, dL = _q2.q2_1d(xi)
            self._basis = (np.asarray(mesh.h, dtype=float), xi, wq, np.ascontiguousarray(L),
                           np.ascontiguousarray(dL), np.ascontiguousarray(_q2.Q2_LOCAL))
        elif uniform and self._basis is None:
            phi, dphi = mesh.basis_at_quadrature([0], order=self.quad_order)
            self._basis = (np.ascontiguousarray(phi), np.ascontiguousarray(dphi[0]))
        dofs, owner, c1s, c2s = [], [], [], []
        m1 = np.zeros(len(x))
        m2 = np.zeros(len(x))
        npts = 0
        for n, Y in enumerate(x):
            if fused:     # BoxMesh numbering: element search fused with the tensor kernel
                b = self._basis
                D, C1, C2, m1[n], m2[n] = _k.stencil_box(
                    Y, np.asarray(mesh.origin, float), b[0], np.asarray(mesh.cells, np.int64),
                    np.asarray(mesh.periodic, np.int64), np.asarray(mesh.node_shape, np.int64),
                    self.cutoff * self.sigma1, b[1], b[2], b[3], b[4], b[5], self.sigma1, self.sigma2)
                if self.wall_rule == "renormalise":
                    C1 /= m1[n]
                    C2 /= m2[n]
                npts += D.shape[0] * self.quad_order ** 3
                dofs.append(D)
                owner.append(np.full(D.shape[0], n, dtype=np.int64))
                c1s.append(C1)
                c2s.append(C2)
                continue
            el, shift = mesh.elements_near(Y, self.cutoff * self.sigma1)
            centres = Y[None, :] + shift
            if tensor:
                offs = np.ascontiguousarray(mesh.element_lower_corner(el) - centres)
                C1, C2, m1[n], m2[n] = _k.envelope_moments_tensor(offs, *self._basis, self.sigma1, self.sigma2)
                npts += el.size * self.quad_order ** 3
            elif uniform:
                pts, w = mesh.element_quadrature(el, order=self.quad_order)
                npts += w.size
                C1, C2, m1[n], m2[n] = _k.envelope_moments_uniform(pts, w, centres, self._basis[0],
                                                                   self._basis[1], self.sigma1, self.sigma2)
            else:
                pts, w = mesh.element_quadrature(el, order=self.quad_order)
                npts += w.size
                phi, dphi = mesh.basis_at_quadrature(el, order=self.quad_order)
                C1, C2, m1[n], m2[n] = _k.envelope_moments(pts, w, centres, np.ascontiguousarray(phi),
                                                           dphi, self.sigma1, self.sigma2)
            if self.wall_rule == "renormalise":
                C1 /= m1[n]
                C2 /= m2[n]
            dofs.append(mesh.velocity_dofs[el])
            owner.append(np.full(el.size, n, dtype=np.int64))
            c1s.append(C1)
            c2s.append(C2)
        st = _Stencil(mesh.n_nodes, np.ascontiguousarray(np.concatenate(dofs), dtype=np.int64),
                      np.concatenate(owner), np.concatenate(c1s), np.ascontiguousarray(np.concatenate(c2s)),
                      m1, m2, npts)
        self._cache_key, self._cache = key, st
        return st

    # ------------------------------------------------------------------ moments <-> tensors
    @staticmethod
    def _dipoles(m):
        """G (N, 3, 3) from moments m (N, 11): G = S + 1/2 eps . T."""
        G = np.einsum("nk,kij->nij", m[:, 6:11], STRESSLET_BASIS)
        G += 0.5 * np.einsum("ijk,nk->nij", _EPS, m[:, 3:6])
        return G

    @staticmethod
    def _generalized(V, A):
        """(V, Omega, -e) (N, 11) from the Gaussian averages."""
        y = np.empty((V.shape[0], 11))
        y[:, 0:3] = V
        y[:, 3:6] = 0.5 * np.einsum("kji,nij->nk", _EPS, A)
        y[:, 6:11] = -np.einsum("kij,nij->nk", STRESSLET_BASIS, A)
        return y

    def _background(self, x, background):
        y = np.zeros((len(x), 11))
        if background is None:
            return y
        if isinstance(background, NodalFlow):
            V, Om, E = self._nodal_averages(x, background)
        elif isinstance(background, LinearFlow):
            V, Om, E = background.averages(x)
        else:
            raise ValueError(f"background must be a LinearFlow, a NodalFlow or None, got "
                             f"{type(background).__name__}")
        y[:, 0:3] = V
        y[:, 3:6] = Om
        y[:, 6:11] = -np.einsum("kij,nij->nk", STRESSLET_BASIS, E)
        return y

    def _nodal_averages(self, x, background):
        if background.velocity.shape != (self.mesh.n_nodes, 3):
            raise ValueError(f"NodalFlow has {background.velocity.shape[0]} nodes, the mesh has {self.mesh.n_nodes}")
        V, A = self.stencil(x).average(background.velocity)
        omega = np.einsum("kji,nij->nk", _EPS, A)
        return V, 0.5 * omega, 0.5 * (A + A.transpose(0, 2, 1))

    def _stokes(self, st, m, x0, tol=None):
        load = st.spread(m[:, 0:3], self._dipoles(m))
        sol = self.solver.solve(load=load, x0=x0) if tol is None else self.solver.solve(load=load, x0=x0, tol=tol)
        V, A = st.average(sol.velocity)
        return sol, self._generalized(V, A)

    # ------------------------------------------------------------------ core solve
    def _solve(self, x, known, m_known, y_target, background, warm_key):
        """Solve for the moments not in ``known`` (bool (N, 11)) so that their generalized
        velocities equal ``y_target``; known moments are ``m_known``.

        Preconditioned CG on the unknown moments; the Stokes solves of the search directions use a
        relaxed tolerance ``eta_k = 0.1 tol / res_k`` (clipped to [solver tol, 1e-4]; inexact
        Krylov, van den Eshof & Sleijpen 2004), then one warm-started solve of the total load at the
        solver's own tolerance makes the returned field consistent with the moments; if the residual
        of that field exceeds ``tol`` CG restarts from it (at most 4 restarts).
        """
        st = self.stencil(x)
        N = len(x)
        unk = ~known
        y_bg = self._background(x, background)
        m = np.where(known, m_known, 0.0)
        x0 = None
        if self._last is not None and self._last[0] == warm_key and self._last[1].shape == m.shape:
            guess = self._last[1]                            # previous moments as initial guess
            prev = self._prev
            if self.extrapolate and prev is not None and prev[0] == warm_key and prev[1].shape == m.shape:
                guess = 2.0 * guess - prev[1]                # linear extrapolation along a sweep
            m[unk] = guess[unk]
            x0 = self._last[2]
        elif np.any(unk):                                   # isolated-sphere guess
            m[unk] = (self._pre[None, :] * (y_target - y_bg))[unk]
        base_tol = float(getattr(self.solver, "tol", 1e-8))
        its = solves = 0
        pre = np.broadcast_to(self._pre, (N, 11))
        vs = np.broadcast_to(self._vscale, (N, 11))

        def scale(yy):
            return max(np.abs((yy + y_bg) * vs).max(), np.abs(y_target * vs)[unk].max(initial=0.0),
                       np.abs(m / pre * vs).max(), 1e-300)

        k = 0
        for restart in range(5):
            sol, y = self._stokes(st, m, x0)
            its += sol.iterations
            solves += 1
            r = np.where(unk, y_target - y - y_bg, 0.0)
            res = np.abs(r * vs).max(initial=0.0) / scale(y)
            if not np.any(unk) or res <= self.tol:
                break
            if restart == 4:
                raise RuntimeError(f"FCM moment iteration: the residual of the final field {res:.3g} exceeds "
                                   f"tol = {self.tol:g} after 4 restarts (Stokes solves too inexact?)")
            u = sol.velocity.copy()
            pres = sol.pressure.copy()
            z = pre * r
            p = z.copy()
            rz = float(np.sum(r * z))
            while True:
                if k >= self.maxiter:
                    raise RuntimeError(f"FCM moment iteration did not converge in maxiter = {self.maxiter} "
                                       f"CG iterations (scaled residual {res:.3g} > tol = {self.tol:g})")
                eta = min(max(base_tol, 0.1 * self.tol / max(res, 1e-300)), 1e-4)
                solp, w = self._stokes(st, np.where(unk, p, 0.0), None, tol=eta)
                its += solp.iterations
                solves += 1
                k += 1
                w = np.where(unk, w, 0.0)
                pw = float(np.sum(p * w))
                if not pw > 0:
                    raise RuntimeError(f"FCM moment iteration broke down (p.Mp = {pw:g} <= 0); the "
                                       "Stokes solves are too inexact for the requested tol")
                alpha = rz / pw
                m = m + alpha * np.where(unk, p, 0.0)
                u += alpha * solp.velocity
                pres += alpha * solp.pressure
                y = y + alpha * w          # generalized velocities of the accumulated field
                r = r - alpha * w
                res = np.abs(r * vs).max() / scale(y)
                if res <= self.tol:
                    break
                z = pre * r
                rz_new = float(np.sum(r * z))
                p = z + (rz_new / rz) * p
                rz = rz_new
            x0 = (u, pres)          # polish: total load at the solver tolerance, warm-started
        u = sol.velocity
        V, A = st.average(u)
        y = self._generalized(V, A) + y_bg
        self._prev = self._last
        self._last = (warm_key, m.copy(), sol)
        return m, u, y, sol, dict(stokes_iterations=int(its), stokes_solves=solves,
                                  stresslet_iterations=k, residual=float(res), stencil_points=st.n_points,
                                  envelope_mass1=st.mass1.copy(), envelope_mass2=st.mass2.copy())

    def _result(self, m, u, y, sol, info, background, x):
        S = np.einsum("nk,kij->nij", m[:, 6:11], STRESSLET_BASIS)
        st = self.stencil(x)
        _, A = st.average(u)
        E = 0.5 * (A + A.transpose(0, 2, 1))
        if isinstance(background, NodalFlow):
            E = E + self._nodal_averages(x, background)[2]
        elif background is not None:
            E = E + background.averages(x)[2]
        return FCMResult(forces=m[:, 0:3].copy(), torques=m[:, 3:6].copy(), velocities=y[:, 0:3].copy(),
                         angular_velocities=y[:, 3:6].copy(), stresslets=S, strain_rates=E,
                         velocity_field=u, solution=sol, stokes_iterations=info["stokes_iterations"],
                         stokes_solves=info["stokes_solves"],
                         stresslet_iterations=info["stresslet_iterations"], residual=info["residual"],
                         info=info)

    def _vec(self, name, v, N):
        a = np.zeros((N, 3)) if v is None else np.asarray(v, dtype=float)
        if a.shape == (3,) and N == 1:
            a = a[None, :]
        if a.shape != (N, 3) or not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be a finite array of shape ({N}, 3), got shape {np.shape(v)}")
        return a

    # ------------------------------------------------------------------ public problems
    def mobility(self, positions, forces, torques=None, background=None):
        """Velocities of spheres under given forces (and torques) on the fluid: the FCM mobility
        problem (Liu, Maxey & Karniadakis (2004), eqs. 3, 6-8). ``background`` is an optional :class:`LinearFlow`
        or :class:`NodalFlow`.
        Returns :class:`FCMResult`."""
        x = self._check_positions(positions)
        N = len(x)
        F = self._vec("forces", forces, N)
        T = self._vec("torques", torques, N)
        known = np.ones((N, 11), dtype=bool)
        if self.dipole:
            known[:, 6:11] = False
        mk = np.zeros((N, 11))
        mk[:, 0:3] = F
        mk[:, 3:6] = T
        m, u, y, sol, info = self._solve(x, known, mk, np.zeros((N, 11)), background,
                                         ("mobility", N, self.dipole))
        return self._result(m, u, y, sol, info, background, x)

    def resistance(self, positions, target_velocities, prescribed=None, forces=None, background=None):
        """Forces that give the spheres the target velocities (Liu, Maxey & Karniadakis (2004), section 2.2; solved exactly as a
        linear SPD problem instead of the penalty law eq. 11).

        prescribed : bool (N, 3) mask of the velocity components that are prescribed (default all);
            the other components carry the known force ``forces`` (default 0, i.e. force-free).
        Beads are torque-free. Returns :class:`FCMResult` (``forces`` are the forces on the fluid,
        i.e. the external forces that must act on the particles).
        """
        x = self._check_positions(positions)
        N = len(x)
        Vt = self._vec("target_velocities", target_velocities, N)
        if prescribed is None:
            pres = np.ones((N, 3), dtype=bool)
        else:
            pres = np.asarray(prescribed)
            if pres.shape == (3,) and N == 1:
                pres = pres[None, :]
            if pres.shape != (N, 3) or pres.dtype != bool:
                raise ValueError(f"prescribed must be a boolean array of shape ({N}, 3), got "
                                 f"{np.shape(prescribed)} {getattr(pres, 'dtype', type(prescribed))}")
        Fk = self._vec("forces", forces, N)
        known = np.ones((N, 11), dtype=bool)
        known[:, 0:3] = ~pres
        if self.dipole:
            known[:, 6:11] = False
        mk = np.zeros((N, 11))
        mk[:, 0:3] = np.where(pres, 0.0, Fk)
        yt = np.zeros((N, 11))
        yt[:, 0:3] = np.where(pres, Vt, 0.0)
        m, u, y, sol, info = self._solve(x, known, mk, yt, background,
                                         ("resistance", N, self.dipole, pres.tobytes()))
        return self._result(m, u, y, sol, info, background, x)
