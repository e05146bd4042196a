"""Wall correction of the migration model by the FEM Stokes solver (fullmodels/migration/walls.py)."""
import math

import numpy as np
import pytest

from fullmodels.migration import kernels
from fullmodels.migration.walls import DuctWallCorrection


@pytest.fixture(scope="module")
def coarse():
    return DuctWallCorrection(length=2.0, cells=(16, 8, 8), tol=1e-8)


def test_square_duct_axis_mobility_coefficient(coarse):
    """A sphere translating along the axis of a square duct of half-side l: U = F/(6 pi mu a) (1 - k a/l
    + O(a/l)^3) with k = 1.903 (Haberman & Sayre 1958; Happel & Brenner 1965, Low Reynolds Number
    Hydrodynamics, §7-4). The O(a/l) term is the wall correction of a point force at the centre,
    u_w = -k F/(6 pi mu l). Tolerance 1% (FEM h = H/8, closed box of length 2H)."""
    x = np.zeros((1, 3))
    F = np.array([[1.0, 0.0, 0.0]])
    coarse.update(x, F, np.zeros(3), 1e-4)
    u = coarse.velocity(x)[0]
    k = -u[0] * 6 * math.pi * 0.5
    assert k == pytest.approx(1.903, rel=0.01)
    assert np.abs(u[1:]).max() < 1e-6          # symmetry


def test_total_disturbance_vanishes_on_the_walls_and_is_divergence_free(coarse):
    rng = np.random.default_rng(0)
    x = 0.05 * rng.normal(size=(20, 3)) + np.array([0.0, 0.15, -0.1])
    f = rng.normal(size=(20, 3))
    f -= f.mean(axis=0)                          # force-free, like the particle
    sigma = 0.01
    coarse.update(x, f, np.zeros(3), sigma)
    # points on the walls that are not FEM nodes (quarter-cell offsets)
    s = np.linspace(-0.47, 0.47, 9)
    pts = np.array([[a, 0.5, b] for a in s for b in s] + [[a, b, -0.5] for a in s for b in s])
    uf = np.zeros_like(pts)
    kernels.stokeslet_eval(pts, x, f, sigma, 1.0, uf)
    uw = coarse.velocity(pts)
    assert np.abs(uf + uw).max() < 0.05 * np.abs(uf).max()   # Q2 interpolation of the data, h = 1/8
    # divergence near the particle: Q2-Q1 is divergence-free only weakly; pointwise O(h^2) (h = 1/8)
    G = coarse.gradient(np.array([[0.0, 0.1, -0.05], [0.1, 0.2, 0.0]]))
    scale = np.abs(G).max()
    assert np.abs(np.trace(G, axis1=1, axis2=2)).max() < 0.05 * scale


@pytest.mark.validation
def test_wall_correction_converges_with_mesh_and_box_length():
    """Point stresslet-like force pair at (0.2, 0.1): the correction velocity at the source changes
    by < 2% from h = 1/8 to 1/16 and from a box of length 2 to 4."""
    x = np.array([[0.03, 0.2, 0.1], [-0.03, 0.2, 0.1]])
    f = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    res = {}
    for key, (L, cells) in {"c": (2.0, (16, 8, 8)), "f": (2.0, (32, 16, 16)), "l": (4.0, (32, 8, 8))}.items():
        w = DuctWallCorrection(length=L, cells=cells, tol=1e-8)
        w.update(x, f, np.zeros(3), 1e-3)
        res[key] = w.velocity(np.array([[0.0, 0.2, 0.1]]))[0]
    ref = np.linalg.norm(res["f"])
    assert np.linalg.norm(res["c"] - res["f"]) < 0.02 * ref
    assert np.linalg.norm(res["c"] - res["l"]) < 0.02 * ref
