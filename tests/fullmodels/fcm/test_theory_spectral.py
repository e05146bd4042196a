"""Analytic references and the grid-free (spectral) FCM model: checks against closed forms."""
import math

import numpy as np
import pytest

from fullmodels.fcm import spectral, theory
from fullmodels.fcm.kernels import envelope_moments, envelope_moments_uniform, gaussian_values


def test_sigmas_seed000():
    # Liu, Maxey & Karniadakis (2004), section 2.1: a/sigma1 = sqrt(pi), a/sigma2 = (6 sqrt(pi))^(1/3)
    assert theory.sigma_monopole(2.0) == pytest.approx(2.0 / math.sqrt(math.pi))
    assert theory.sigma_dipole(2.0) == pytest.approx(2.0 / (6 * math.sqrt(math.pi)) ** (1 / 3))


@pytest.mark.parametrize("aL", [0.05, 0.1, 0.2])
def test_periodic_lattice_sum_two_ways_and_hasimoto(aL):
    d = theory.periodic_gaussian_mobility(aL, "direct")
    t = theory.periodic_gaussian_mobility(aL, "theta")
    assert d == pytest.approx(t, rel=1e-11)
    # Hasimoto (1959) point-force leading terms 1 - 2.8373 a/L agree to O((a/L)^3)
    assert abs(d - (1 - 2.837297 * aL)) < 5.0 * aL ** 3


def test_stimson_jeffery_limits():
    # contact value 0.645 (Faxen limit, Stimson & Jeffery 1926 / Cooley & O'Neill 1969)
    assert theory.stimson_jeffery_lambda(2.0 + 1e-6) == pytest.approx(0.6451, abs=2e-4)
    # far field: 1/lambda -> 1 + 3a/(2r) - ... (two Stokeslets)
    r = 200.0
    assert 1 / theory.stimson_jeffery_lambda(r) == pytest.approx(1 + 1.5 / r, rel=1e-5)
    with pytest.raises(ValueError, match="r/a"):
        theory.stimson_jeffery_lambda(1.5)


def test_free_pair_monopole_matches_rpy_far():
    # far apart, two Gaussians (variance sigma1^2 each) couple like G + sigma1^2 lap G (Stokeslet +
    # degenerate quadrupole; higher moments vanish since lap^2 G = 0 off the origin), i.e. RPY with
    # a^2/3 replaced by sigma1^2 = a^2/pi: 6 pi mu a M12 = 3a/(2r) - (3/pi) a^3/r^3 (par),
    # 3a/(4r) + (3/(2 pi)) a^3/r^3 (perp), up to exponentially small terms.
    r = 6.0
    m = theory.free_gaussian_pair_mobility(r, 1.0)
    assert m["par"] == pytest.approx(1.5 / r - 3 / math.pi / r ** 3, rel=1e-6)
    assert m["perp"] == pytest.approx(0.75 / r + 1.5 / math.pi / r ** 3, rel=1e-6)


def test_spectral_isolated_sphere_exact_drags():
    # Liu, Maxey & Karniadakis (2004), section 2.1: the widths give 6 pi mu a, 8 pi mu a^3 and (Lomholt & Maxey 2003) 20/3 pi mu a^3
    a = 0.7
    M = spectral.grand_mobility_free([[0, 0, 0]], a, mu=2.0)
    res = np.array([6 * math.pi * 2 * a] * 3 + [8 * math.pi * 2 * a ** 3] * 3 + [20 / 3 * math.pi * 2 * a ** 3] * 5)
    assert np.allclose(np.diag(M) * res, 1.0, rtol=1e-9)
    assert np.abs(M - np.diag(np.diag(M))).max() < 1e-12 * np.abs(M).max()


def test_spectral_periodic_matches_lattice_sum_and_symmetry():
    Y = [[0.1, 0.2, 0.3], [0.5, 0.45, 0.2]]
    M = spectral.grand_mobility_periodic(Y, 0.1, 1.0)
    assert np.allclose(M, M.T, atol=1e-12 * np.abs(M).max())
    assert np.all(np.linalg.eigvalsh(M) > 0)
    assert M[0, 0] * 6 * math.pi * 0.1 == pytest.approx(theory.periodic_gaussian_mobility(0.1), rel=1e-10)
    P = theory.periodic_gaussian_pair_mobility(np.subtract(Y[0], Y[1]), 0.1, 1.0)
    assert np.allclose(M[0:3, 11:14] * 6 * math.pi * 0.1, P, atol=1e-10)


def test_spectral_free_pair_converged_quadrature():
    Y = [[0, 0, -1.5], [0, 0, 1.5]]
    M1 = spectral.grand_mobility_free(Y, 1.0)
    M2 = spectral.grand_mobility_free(Y, 1.0, nk=110, nmu=70)
    assert np.abs(M1 - M2).max() < 1e-9 * np.abs(M2).max()
    # monopole coupling equals the 1D radial integral
    assert M1[2, 13] * 6 * math.pi == pytest.approx(theory.free_gaussian_pair_mobility(3.0, 1.0)["par"], rel=1e-8)


def test_envelope_kernels_agree_and_integrate_to_one():
    from fullmodels.fem.mesh import BoxMesh
    mesh = BoxMesh((1.0, 1.0, 1.0), (12, 12, 12), (True, True, True))
    a = 0.12
    s1, s2 = theory.sigma_monopole(a), theory.sigma_dipole(a)
    Y = np.array([0.03, 0.97, 0.5])          # near a corner: exercises the periodic images
    el, sh = mesh.elements_near(Y, 5 * s1)
    pts, w = mesh.element_quadrature(el)
    phi, dphi = mesh.basis_at_quadrature(el)
    c = Y[None] + sh
    C1, C2, m1, m2 = envelope_moments(pts, w, c, phi, dphi, s1, s2)
    D1, D2, n1, n2 = envelope_moments_uniform(pts, w, c, phi, np.ascontiguousarray(dphi[0]), s1, s2)
    assert np.allclose(C1, D1, rtol=1e-12, atol=1e-14) and np.allclose(C2, D2, rtol=1e-12, atol=1e-12)
    assert m1 == pytest.approx(1.0, abs=2e-5) and m2 == pytest.approx(1.0, abs=2e-5)
    # sum over nodes of C1 = mass (partition of unity); sum of gradient moments = 0
    assert C1.sum() == pytest.approx(m1, rel=1e-12)
    assert np.abs(C2.sum(axis=(0, 1))).max() < 1e-9
    # plain numpy reference for one element
    g1 = w[3] * gaussian_values(pts[3], c[3], s1)
    assert np.allclose(C1[3], g1 @ phi, rtol=1e-12, atol=1e-16)


def test_tensor_kernel_equals_point_kernel():
    from fullmodels.fcm import FCMSystem
    from fullmodels.fem.mesh import BoxMesh

    class _S:   # the stencil needs only mesh and viscosity
        def __init__(self, mesh):
            self.mesh, self.viscosity = mesh, 1.0

    mesh = BoxMesh((2.0, 1.0, 1.5), (16, 8, 12), (True, False, True))
    Y = [[0.05, 0.06, 1.45], [1.1, 0.6, 0.7]]      # one near the wall y = 0 and a periodic corner
    # "tensor" on a plain BoxMesh = fused element search + factorised moments (own element order);
    # compare the operators through spreading and averaging
    st_t = FCMSystem(_S(mesh), 0.12, kernel="tensor").stencil(Y)
    st_p = FCMSystem(_S(mesh), 0.12, kernel="points").stencil(Y)
    rng = np.random.default_rng(3)
    F, G, u = rng.standard_normal((2, 3)), rng.standard_normal((2, 3, 3)), rng.standard_normal((mesh.n_nodes, 3))
    bt, bp = st_t.spread(F, G), st_p.spread(F, G)
    assert np.allclose(bt, bp, rtol=1e-11, atol=1e-12 * np.abs(bp).max())
    for xt, xp in zip(st_t.average(u), st_p.average(u)):
        assert np.allclose(xt, xp, rtol=1e-11, atol=1e-12 * np.abs(xp).max())
    assert st_t.dofs.shape == st_p.dofs.shape
    order_t = np.lexsort(st_t.dofs.T[::-1])
    order_p = np.lexsort(st_p.dofs.T[::-1])
    st_t.dofs, st_t.C1, st_t.C2 = st_t.dofs[order_t], st_t.C1[order_t], st_t.C2[order_t]
    st_p.dofs, st_p.C1, st_p.C2 = st_p.dofs[order_p], st_p.C1[order_p], st_p.C2[order_p]
    assert np.array_equal(st_t.dofs, st_p.dofs)
    assert np.allclose(st_t.C1, st_p.C1, rtol=1e-11, atol=1e-13 * np.abs(st_p.C1).max())
    assert np.allclose(st_t.C2, st_p.C2, rtol=1e-11, atol=1e-13 * np.abs(st_p.C2).max())
    assert np.allclose(st_t.mass1, st_p.mass1, rtol=1e-12) and np.allclose(st_t.mass2, st_p.mass2, rtol=1e-12)
    assert st_t.mass1[0] < 0.99 < st_t.mass1[1]      # the first envelope is cut by the wall y = 0
