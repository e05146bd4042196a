"""The interior viscosity ratio λ of the migration model's particle (fullmodels/migration/particle.py).

The shear checks (Taylor deformation, orientation for λ = 0 and 1, rigid limit) are the
``migration-taylor`` verification case, run at the fast level by
tests/fullmodels/test_verification_registry.py. Here: the pieces of the affine correction, each
against an exact identity or a closed-form solution."""
import math

import numpy as np
import pytest

from fullmodels.migration import migration as mig
from fullmodels.migration.particle import ElasticParticle


class PureStrain:
    """u = E·x (E symmetric, traceless)."""

    def __init__(self, E):
        self.E = np.asarray(E, dtype=float)

    def velocity(self, x):
        return x @ self.E.T


E_INF = np.array([[0.3, 0.5, 0.0], [0.5, -0.1, 0.2], [0.0, 0.2, -0.2]])


@pytest.fixture(scope="module")
def particle():
    return ElasticParticle(0.15, 0.05, n_shells=4, interior_viscosity_ratio=0.0)


def test_mean_strain_rate_is_exact_for_an_affine_field(particle):
    """Divergence theorem: (1/V)∮ sym(u ⊗ n) dS = dev sym(A) for u = A x on any closed polyhedron
    (exact to round-off, also on a deformed mesh)."""
    rng = np.random.default_rng(1)
    A = rng.normal(size=(3, 3))
    x = particle.x_ref @ (np.eye(3) + 0.2 * rng.normal(size=(3, 3))).T + 0.3
    e = particle.mean_strain_rate(x, x @ A.T)
    sym = 0.5 * (A + A.T)
    np.testing.assert_allclose(e, sym - np.trace(sym) / 3 * np.eye(3), atol=1e-12)


def test_traction_forces_are_the_tetrahedra_forces_of_a_uniform_stress(particle):
    """A uniform stress τ inside gives node forces −Σ_e V_e τ ∇N_a (linear tetrahedra): zero at
    interior nodes, no net force and no net torque (τ symmetric)."""
    tau = np.array([[1.0, 0.4, -0.2], [0.4, -0.5, 0.3], [-0.2, 0.3, 0.7]])
    x = particle.x_ref
    f = particle.traction_forces(x, tau)
    ref = np.zeros_like(x)
    for t, tet in enumerate(particle.tets):
        g = np.zeros((4, 3))
        g[1:] = particle.dm_inv[t]
        g[0] = -g[1:].sum(axis=0)
        for a in range(4):
            ref[tet[a]] -= particle.vol0[t] * tau @ g[a]
    np.testing.assert_allclose(f, ref, atol=1e-12 * np.abs(ref).max())
    assert np.abs(f.sum(axis=0)).max() < 1e-12
    assert np.abs(np.cross(x, f).sum(axis=0)).max() < 1e-12


@pytest.mark.parametrize("lam", [0.0, 0.5, 2.0])
def test_interior_strain_rate_of_an_unstrained_particle_is_the_viscous_drop_rate(lam):
    """An undeformed particle (no elastic stress) in a pure strain E∞ is a drop of viscosity
    ratio λ without surface tension: uniform interior strain rate 5E∞/(2λ + 3) (Taylor 1932;
    the traction balance of a sphere with uniform interior stress). Tolerance 5 %: the
    regularised-Stokeslet response of the 305-node mesh is 0.382 instead of 2/5 (measured:
    1.617 instead of 5/3 at λ = 0, i.e. 3.0 % low)."""
    p = ElasticParticle(0.15, 0.05, n_shells=4, interior_viscosity_ratio=lam)
    u = p.rhs(p.x_ref, PureStrain(E_INF))
    e = p.mean_strain_rate(p.x_ref, u)
    ratio = np.sum(e * E_INF) / np.sum(E_INF * E_INF)
    assert ratio == pytest.approx(5.0 / (2.0 * lam + 3.0), rel=0.05)
    assert np.abs(e - ratio * E_INF).max() < 0.02 * np.abs(E_INF).max()   # along E∞ (isotropic)


def test_unit_ratio_is_the_model_without_the_correction():
    """λ = 1 skips the correction: the velocity is the elastic Stokeslet flow, bit for bit."""
    p = ElasticParticle(0.15, 0.05, n_shells=4)
    x = p.x_ref @ np.diag([1.1, 0.95, 0.96]).T
    flow = PureStrain(E_INF)
    assert np.array_equal(p.rhs(x, flow), flow.velocity(x) + p.disturbance(x, p.forces(x)))
    assert np.array_equal(p.total_forces(x, flow), p.forces(x))


def test_bad_ratio_is_refused():
    with pytest.raises(ValueError, match="interior viscosity ratio"):
        ElasticParticle(0.15, 0.05, n_shells=4, interior_viscosity_ratio=-0.1)
    with pytest.raises(ValueError, match=r"interior_viscosity_ratio = 11.0 is outside .*\[0, 10\]"):
        mig.quasi_steady_velocity(0.3, 0.1, 0.1, 0.1, interior_viscosity_ratio=11.0)
    assert math.isclose(mig.check_viscosity_ratio("0"), 0.0)
