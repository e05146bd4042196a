"""Immersed neo-Hookean particle coupled to Stokes flow through Gaussian-regularised Stokeslets.

Model (what the particle *is*): the nodes of a tetrahedral mesh of the ball move with the fluid,

    dx_n/dt = u∞(x_n) + Σ_m S_σ(x_n - x_m) · f_m  (+ wall correction),   f = -∂E/∂x,

with E the compressible neo-Hookean energy of the linear tetrahedra (kernels.neo_hookean_forces)
and S_σ the Gaussian-regularised Stokeslet (kernels.stokeslet_coefficients). The fluid velocity
field is continuous across the particle surface and the interior is filled with fluid of the
suspending viscosity µ: the model represents a *Kelvin–Voigt* neo-Hookean solid whose interior
viscosity equals µ (viscosity ratio 1), not the purely elastic solid of Villone (2019). Lengths are in
units of the channel side H, velocities in ū, times in H/ū, stresses in µū/H, so the shear
modulus is G = 1/Ca_e (Villone 2019).

Time integration: the elastic forces make the system stiff (rates ∝ 1/(Ca·h)). We use the
second-order Runge–Kutta–Chebyshev method (Verwer, Hundsdorfer & Sommeijer 1990; Sommeijer,
Shampine & Verwer 1997, J. Comput. Appl. Math. 88, 315) with damping parameter ε = 5 instead of
the usual 2/13: its stability function is bounded by 0.40 on the stiff part of the real interval
(0.95 for ε = 2/13), so the stiff elastic modes (at small Ca the particle's shape modes themselves)
relax to their quasi-static state within a few steps instead of ~50 — with ε = 2/13 the
deformation transient at Ca = 0.001 took ~1.5 H/ū and each lagged wall update re-excited it. The
price is a shorter real stability interval, β(s) ≈ 0.43 s² (0.65 s² for ε = 2/13). The spectral
radius ρ of the Jacobian of the right-hand side is estimated by power iteration on
finite-difference Jacobian-vector products and s is chosen so that dt·ρ·safety ≤ β(s)
(``stages_for``); ρ is re-estimated every 10 steps. The documented stability bound is therefore
dt·ρ(J)·1.25 ≤ β(s).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .sphere_mesh import ball_mesh

RKC_DAMPING = 5.0
SAFETY = 1.25


class SimpleShear:
    """u = γ̇ y e_x (flow along x, gradient along y)."""

    def __init__(self, rate=1.0):
        self.rate = float(rate)

    def velocity(self, x):
        u = np.zeros_like(x)
        u[:, 0] = self.rate * x[:, 1]
        return u


class ElasticParticle:
    """Tetrahedral neo-Hookean ball of radius ``radius`` (in H) with Ca_e = ``ca``.

    ``bulk_ratio`` = K/G (default 20, Poisson ratio 0.475); ``blob_factor`` = σ / h with
    h = radius·(4π/3/N)^{1/3} the node spacing (default 0.25, as docs/migration.md states: chosen
    in a feasibility study of the method made before this code, not repeated here).
    """

    def __init__(self, radius, ca, n_shells=6, bulk_ratio=20.0, blob_factor=0.25, mu=1.0,
                 mesh=None):
        if not radius > 0:
            raise ValueError(f"particle radius must be > 0, got {radius!r}")
        if not ca > 0:
            raise ValueError(f"elastic capillary number Ca must be > 0, got {ca!r}")
        self.mesh = ball_mesh(n_shells) if mesh is None else mesh
        self.radius = float(radius)
        self.ca = float(ca)
        self.mu = float(mu)
        self.shear = 1.0 / self.ca
        self.bulk = float(bulk_ratio) * self.shear
        self.x_ref = self.radius * self.mesh.nodes
        self.tets = np.ascontiguousarray(self.mesh.tets, dtype=np.int64)
        dm = np.stack([self.x_ref[self.tets[:, i]] - self.x_ref[self.tets[:, 0]] for i in (1, 2, 3)],
                      axis=2)
        self.dm_inv = np.ascontiguousarray(np.linalg.inv(dm))
        self.vol0 = np.abs(np.linalg.det(dm)) / 6.0
        self.volume = float(self.vol0.sum())
        self.spacing = self.radius * self.mesh.spacing()
        self.sigma = float(blob_factor) * self.spacing
        self.wall = None  # optional object with .velocity(x, f, centroid) -> (N, 3)

    # --- physics --------------------------------------------------------------------------
    def forces(self, x):
        f = np.zeros_like(x)
        e = kernels.neo_hookean_forces(x, self.tets, self.dm_inv, self.vol0, self.shear,
                                       self.bulk, f)
        if not np.isfinite(e):
            raise RuntimeError("inverted tetrahedron: the time step is unstable or the "
                               "deformation too large for the particle mesh")
        return f

    def disturbance(self, x, f):
        u = np.zeros_like(x)
        kernels.stokeslet_sum(x, f, self.sigma, self.mu, u)
        if self.wall is not None:
            u += self.wall.velocity(x, f, self.centroid(x))
        return u

    def rhs(self, x, flow):
        return flow.velocity(x) + self.disturbance(x, self.forces(x))

    # --- geometry -------------------------------------------------------------------------
    def _tet_data(self, x):
        a, b, c, d = (x[self.tets[:, i]] for i in range(4))
        vol = np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6.0
        return (a, b, c, d), vol

    def centroid(self, x):
        verts, vol = self._tet_data(x)
        cen = sum(verts) / 4.0
        return (vol[:, None] * cen).sum(0) / vol.sum()

    def shape(self, x):
        """Taylor deformation D = (L-B)/(L+B) of the equivalent ellipsoid (same second moment of
        volume), the major axis (unit vector) and the semi-axes, largest first."""
        verts, vol = self._tet_data(x)
        c = self.centroid(x)
        v = [p - c for p in verts]
        s = sum(v)
        second = np.einsum("t,ti,tj->ij", vol, s, s)
        for p in v:
            second += np.einsum("t,ti,tj->ij", vol, p, p)
        second /= 20.0
        w, q = np.linalg.eigh(second)
        # ellipsoid: second moment = V a_i²/5
        axes = np.sqrt(np.maximum(w, 0.0) * 5.0 / vol.sum())[::-1]
        major = q[:, -1] * np.sign(q[0, -1] if q[0, -1] != 0 else 1.0)
        return (axes[0] - axes[2]) / (axes[0] + axes[2]), major, axes

    # --- stiffness ------------------------------------------------------------------------
    def spectral_radius(self, x, flow, iterations=25, rng=None, v0=None, return_vector=False):
        """Largest |eigenvalue| of ∂rhs/∂x by power iteration (finite-difference J·v), optionally
        warm-started from a previous eigenvector estimate ``v0``."""
        rng = np.random.default_rng(12345) if rng is None else rng
        f0 = self.rhs(x, flow)
        v = rng.normal(size=x.shape)
        v /= np.linalg.norm(v)
        if v0 is not None:
            # keep a large random part: a warm start alone stays locked on the old dominant mode
            # when another one overtakes it as the mesh tank-treads
            v = v0 / np.linalg.norm(v0) + 0.5 * v
            v /= np.linalg.norm(v)
        eps = 1e-7 * self.radius
        lam = 0.0
        for it in range(iterations):
            w = (self.rhs(x + eps * v, flow) - f0) / eps
            lam_new = np.linalg.norm(w)
            if lam_new == 0:
                break
            v = w / lam_new
            if it >= 6 and abs(lam_new - lam) < 1e-3 * lam_new:
                lam = lam_new
                break
            lam = lam_new
        return (lam, v) if return_vector else lam


def _rkc_coefficients(s, eps=None):
    """Coefficients of the 2nd-order RKC method with s stages (Sommeijer et al. 1997, eq. 2.3);
    second order for every damping ε (w0 = 1 + ε/s²)."""
    eps = RKC_DAMPING if eps is None else eps
    w0 = 1.0 + eps / s**2
    T = np.zeros(s + 1)
    dT = np.zeros(s + 1)
    d2T = np.zeros(s + 1)
    T[0], T[1] = 1.0, w0
    dT[0], dT[1] = 0.0, 1.0
    d2T[0], d2T[1] = 0.0, 0.0
    for j in range(2, s + 1):
        T[j] = 2 * w0 * T[j - 1] - T[j - 2]
        dT[j] = 2 * T[j - 1] + 2 * w0 * dT[j - 1] - dT[j - 2]
        d2T[j] = 4 * dT[j - 1] + 2 * w0 * d2T[j - 1] - d2T[j - 2]
    w1 = dT[s] / d2T[s]
    b = np.zeros(s + 1)
    b[2:] = d2T[2:] / dT[2:] ** 2
    b[0] = b[1] = b[2]
    mu = np.zeros(s + 1)
    nu = np.zeros(s + 1)
    mut = np.zeros(s + 1)
    gt = np.zeros(s + 1)
    mut[1] = b[1] * w1
    for j in range(2, s + 1):
        mu[j] = 2 * b[j] * w0 / b[j - 1]
        nu[j] = -b[j] / b[j - 2]
        mut[j] = 2 * b[j] * w1 / b[j - 1]
        gt[j] = -(1 - b[j - 1] * T[j - 1]) * mut[j]
    beta = (w0 + 1) * d2T[s] / dT[s]
    return mu, nu, mut, gt, beta


def stages_for(dt_rho, safety=SAFETY):
    """Smallest s >= 2 with β(s) >= safety·dt·ρ."""
    s = 2
    while _rkc_coefficients(s)[4] < safety * dt_rho:
        s += 1
        if s > 400:
            raise RuntimeError(f"RKC would need more than 400 stages (dt*rho = {dt_rho:.3g})")
    return s


def rkc_step(F, y, h, s):
    mu, nu, mut, gt, _ = _rkc_coefficients(s)
    f0 = F(y)
    y_prev2 = y
    y_prev = y + mut[1] * h * f0
    for j in range(2, s + 1):
        yj = ((1 - mu[j] - nu[j]) * y + mu[j] * y_prev + nu[j] * y_prev2
              + mut[j] * h * F(y_prev) + gt[j] * h * f0)
        y_prev2, y_prev = y_prev, yj
    return y_prev


@dataclass
class Run:
    t: np.ndarray
    centroid: np.ndarray          # lab-frame centroid (x includes the frame offset)
    deformation: np.ndarray
    major: np.ndarray
    stages: list = field(default_factory=list)
    rho: list = field(default_factory=list)
    x_final: np.ndarray = None
    evaluations: int = 0
    wall_time_s: float = 0.0


def simulate(particle, flow, x0, t_end, dt, record_every=1, rho_every=10, comoving=True,
             wall_every=5, pin_lateral=False):
    """Integrate the node positions from ``x0`` (N, 3) for ``t_end`` with RKC2 steps of ``dt``.

    With ``comoving`` the axial (x) coordinate is re-centred after each step (a frame moving with
    the particle's axial velocity); the lab-frame axial position is kept in ``centroid[:, 0]``.
    A wall correction ``particle.wall`` (walls.DuctWallCorrection) is recomputed from the current
    forces every ``wall_every`` steps and held fixed in between (lagged coupling).
    With ``pin_lateral`` the particle is moved back to its starting lateral centroid after every
    step and the lateral displacement is accumulated instead (``centroid[:, 1:]`` is then the
    virtual trajectory of a particle held at one cross-section point: the quasi-steady migration
    velocity *at that point*).
    """
    t0 = time.perf_counter()
    n_steps = max(1, int(math.ceil(t_end / dt - 1e-9)))
    dt = t_end / n_steps
    x = np.array(x0, dtype=float)
    offset = np.zeros(3)
    target = particle.centroid(x)
    count = [0]

    def F(y):
        count[0] += 1
        return particle.rhs(y, flow)

    ts, cs, ds, ms, stages, rhos = [], [], [], [], [], []

    def record(t):
        c = particle.centroid(x)
        d, major, _ = particle.shape(x)
        ts.append(t)
        cs.append(c + offset)
        ds.append(d)
        ms.append(major)

    record(0.0)
    s = None
    vec = None
    for k in range(n_steps):
        if particle.wall is not None and k % wall_every == 0:
            particle.wall.update(x, particle.forces(x), particle.centroid(x), particle.sigma)
        if k % rho_every == 0:
            # the spectral radius changes as the mesh deforms and tank-treads (x2 over a run)
            rho, vec = particle.spectral_radius(x, flow, v0=vec, return_vector=True)
            rhos.append(rho)
            s = stages_for(dt * rho)
        for attempt in range(4):
            try:
                x_new = rkc_step(F, x, dt, s)
                break
            except RuntimeError:
                # an inverted tetrahedron: rho grew within the interval; re-estimate, add stages
                rho, vec = particle.spectral_radius(x, flow, v0=vec, return_vector=True)
                rhos.append(rho)
                s = max(int(math.ceil(1.5 * s)), stages_for(dt * rho))
        else:
            raise RuntimeError(f"RKC step failed 4 times at t = {k * dt:.4g} (last s = {s})")
        x = x_new
        stages.append(s)
        if comoving or pin_lateral:
            c = particle.centroid(x)
            shift = np.zeros(3)
            if comoving:
                shift[0] = c[0]
            if pin_lateral:
                shift[1:] = c[1:] - target[1:]
            x -= shift
            offset += shift
        if (k + 1) % record_every == 0 or k == n_steps - 1:
            record((k + 1) * dt)
    return Run(np.array(ts), np.array(cs), np.array(ds), np.array(ms), stages, rhos, x,
               count[0], time.perf_counter() - t0)
