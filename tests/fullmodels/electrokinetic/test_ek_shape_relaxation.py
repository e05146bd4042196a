"""The elliptic mode's relaxation (fullmodels.electrokinetic.shape_relaxation)."""
import numpy as np
import pytest

from fullmodels.electrokinetic.elastic_disc import NeoHookeanDisc
from fullmodels.electrokinetic.meshing import gmsh_available
from fullmodels.electrokinetic.shape_relaxation import elliptic_mode, relax_along, viscous_resistance


def test_elliptic_mode_stiffness_is_three_pi_g():
    """Plane-strain incompressible disc: u_r = -(p2 a/3G) cos 2 Theta under p2 cos 2 Theta
    (Timoshenko & Goodier 1970, §43), so the mode's generalised stiffness is 3 pi G per unit
    length; tolerance 0.2 % (discretisation, measured 5e-5)."""
    theta, phi, k = elliptic_mode(NeoHookeanDisc(10e-6, 20.0))
    assert k == pytest.approx(3 * np.pi * 20.0, rel=2e-3)
    ur = np.sum(phi * np.column_stack([np.cos(theta), np.sin(theta)]), axis=1)
    assert np.abs(ur - np.cos(2 * theta)).max() < 0.01


def test_relaxation_of_a_linear_ramp_lags_by_tau():
    """x' = (r t - x)/tau from x(0) = 0: x = r (t - tau (1 - exp(-t/tau))), exactly."""
    t = np.linspace(0.0, 1.0, 11)
    tau = np.full_like(t, 0.2)
    d = relax_along(t, 0.5 * t, tau)
    assert np.allclose(d, 0.5 * (t - 0.2 * (1 - np.exp(-t / 0.2))), atol=1e-14)


@pytest.mark.skipif(not gmsh_available(), reason="gmsh (optional extra) not importable")
def test_viscous_resistance_rises_near_the_wall():
    from fullmodels.electrokinetic import geometry

    theta, phi, k = elliptic_mode(NeoHookeanDisc(10e-6, 20.0))
    dev = geometry.SortingDevice(r1=60e-6, r2=120e-6)
    centre = viscous_resistance(dev, 10e-6, (-160e-6, 100e-6), (theta, phi))
    near = viscous_resistance(dev, 10e-6, (-160e-6, 20e-6), (theta, phi))
    # tau = C_f / K_el in units of mu/G: measured 1.05 mid-channel, 1.43 with a 10 um wall gap
    assert 0.5 < centre / k / (1e-3 / 20.0) < 2.0
    assert near > 1.2 * centre
