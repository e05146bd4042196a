"""rom.duct: the square-duct Poiseuille series against its known values."""
import numpy as np
import pytest

from rom._numerics import gauss_legendre
from rom.duct import centreline_to_mean, duct_velocity


def test_centreline_over_mean():
    # u_max/ū = 2.0962 for a square duct: Shah & London (1978), "Laminar flow forced convection
    # in ducts", Table for rectangular ducts (aspect ratio 1); 4 digits quoted there.
    assert centreline_to_mean() == pytest.approx(2.0962, abs=1e-4)


def test_mean_is_one():
    x, w = gauss_legendre(40)
    yq, zq = 0.5 * x, 0.5 * x
    Y, Z = np.meshgrid(yq, zq)
    W = np.outer(0.5 * w, 0.5 * w)
    assert np.sum(W * duct_velocity(Y, Z)) == pytest.approx(1.0, abs=2e-6)


def test_walls_and_symmetry():
    s = np.linspace(-0.5, 0.5, 11)
    assert np.max(np.abs(duct_velocity(0.5, s))) < 1e-12
    assert np.max(np.abs(duct_velocity(s, -0.5))) < 1e-12
    rng = np.random.default_rng(1)
    y, z = rng.uniform(-0.5, 0.5, (2, 50))
    u = duct_velocity(y, z)
    assert np.allclose(u, duct_velocity(-y, z), atol=1e-14)
    assert np.array_equal(u, duct_velocity(z, y))  # symmetric by construction
    assert np.all(u > 0)


def test_outside_refused():
    with pytest.raises(ValueError, match="1/2"):
        duct_velocity(0.6, 0.0)
