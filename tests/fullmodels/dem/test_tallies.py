"""Per-wall impact tallies (fullmodels/dem/kernels/tallies.py) and the erosion registry.

Reference for the tallies: the per-particle impact log of the same run (an independent record of
every impact's speeds and peak force, kept while it has room). Reference for the erosion
indicators: Finnie (1960)'s f(alpha) (its branches meet at tan(alpha) = K/6 = 1/3 with f = 0.3,
its maximum 0.3028 is at alpha = 16.85 deg, where tan(2 alpha) = 2/3) and (1/2) m vn^2."""
import dataclasses
import math

import numpy as np
import pytest

from fullmodels.dem import contacts as C
from fullmodels.dem import fields
from fullmodels.dem.erosion import EROSION_MODELS, finnie_indicator, normal_energy_indicator
from fullmodels.dem.tracking import VACUUM, Particles, track


def _bouncing(max_impacts):
    # a glass bead dropped 5 mm onto a steel floor, e = 0.9, sliding along x: a dozen impacts
    steel = C.MATERIALS["steel-shi2025"]
    glass = C.MATERIALS["glass-chung-ooi"]
    d = 2e-3
    wall = C.Plane((0, 0, 0), (0, 0, 1), contact=C.WallContact(steel, 0.9, 0.3, 0.0),
                   name="floor")
    p = Particles.create([[0, 0, 5e-3]], diameter=d, density=glass.rho, velocity=(0.3, 0, 0),
                         material=glass)
    return track(fields.Uniform(), VACUUM, p, forces=("gravity",), walls=[wall], dt=1e-4,
                 t_end=0.4, record_every=100, max_impacts=max_impacts)


@pytest.fixture(scope="module")
def runs():
    return _bouncing(100), _bouncing(2), _bouncing(0)


def test_tallies_equal_the_impact_log(runs):
    full = runs[0]
    n = int(full.n_impacts[0])
    assert 5 < n < 100                                   # the log holds every impact
    log = full.impacts[0, :n]
    t = full.surface_tallies()["floor"]
    assert t["impacts"] == n
    assert t["v_n"]["mean"] == pytest.approx(log[:, 2].mean(), rel=1e-12)
    assert t["v_n"]["rms"] == pytest.approx(np.sqrt((log[:, 2] ** 2).mean()), rel=1e-12)
    assert t["v_n"]["max"] == log[:, 2].max()
    assert t["v_t"]["mean"] == pytest.approx(log[:, 3].mean(), rel=1e-12)
    assert t["peak_force_N"] == pytest.approx(log[:, 4].max(), rel=1e-12)
    m = C.MATERIALS["glass-chung-ooi"].rho * math.pi * (2e-3) ** 3 / 6
    assert t["impact_energy_J"] == pytest.approx(
        0.5 * m * np.sum(log[:, 2] ** 2 + log[:, 3] ** 2), rel=1e-12)
    assert t["erosion"]["finnie"] == pytest.approx(
        sum(finnie_indicator(m, vn, vt) for vn, vt in log[:, 2:4]), rel=1e-12)
    assert set(t["erosion"]) == set(EROSION_MODELS)
    assert t["v_n"]["stderr"] == pytest.approx(log[:, 2].std(ddof=1) / math.sqrt(n), rel=1e-6)
    assert t["impacts_per_particle"]["mean"] == n and t["impacts_per_particle"]["n"] == 1
    assert full.ensemble()["surfaces"] == full.surface_tallies()


def test_tallies_do_not_stop_at_the_log_cap(runs):
    full, capped, unlogged = runs
    assert capped.impacts.shape[1] == 2 and capped.n_impacts[0] == full.n_impacts[0] > 2
    assert capped.surface_tallies() == full.surface_tallies()
    assert unlogged.impacts.shape[1] == 0                  # the log is optional
    assert unlogged.surface_tallies() == full.surface_tallies()
    assert unlogged.ensemble()["impacts"]["v_n_mean"] is None


def test_walls_of_one_name_are_pooled(runs):
    full = runs[0]
    two = dataclasses.replace(full, wall_tallies=np.vstack([full.wall_tallies] * 2),
                              surface_names=["floor", "floor"], wall_kinds=[0, 0],
                              wall_impact_counts=np.hstack([full.wall_impact_counts] * 2))
    a, b = full.surface_tallies()["floor"], two.surface_tallies()["floor"]
    assert b["impacts"] == 2 * a["impacts"]
    assert b["v_n"]["max"] == a["v_n"]["max"] and b["v_n"]["mean"] == pytest.approx(a["v_n"]["mean"])
    assert b["impact_energy_J"] == pytest.approx(2 * a["impact_energy_J"])
    assert b["peak_force_N"] == a["peak_force_N"]
    assert b["impacts_per_particle"]["mean"] == 2 * a["impacts_per_particle"]["mean"]


def test_erosion_indicators():
    m, V = 2.0, 3.0
    at = lambda deg: finnie_indicator(m, V * math.sin(math.radians(deg)),  # noqa: E731
                                      V * math.cos(math.radians(deg))) / (m * V * V)
    assert at(math.degrees(math.atan(1 / 3))) == pytest.approx(0.3, rel=1e-12)
    assert at(16.845) == pytest.approx(0.30278, abs=2e-5)          # the maximum
    assert at(16.845) > max(at(14.0), at(20.0))
    assert at(90.0) == 0.0 and at(60.0) == pytest.approx(0.25 / 3)   # cos^2(60)/3
    assert normal_energy_indicator(m, 2.0, 5.0) == 4.0


def test_spins_recorded_with_the_trajectories_when_asked():
    # the rolling-sphere set-up of test_contacts (same kernel variant): the spin follows v/R
    steel = C.MATERIALS["steel-shi2025"]
    glass = C.MATERIALS["glass-chung-ooi"]
    d, v0 = 2e-3, 0.05
    R = d / 2
    wall = C.Plane((0, 0, 0), (0, 0, 1), contact=C.WallContact(steel, 0.3, 0.5, 0.05))
    p = Particles.create([[0, 0, R * (1 - 1e-6)]], diameter=d, density=glass.rho,
                         velocity=(v0, 0, 0), omega=(0, v0 / R, 0), material=glass)
    kw = dict(forces=("gravity",), walls=[wall], dt=1e-4, t_end=0.02, record_every=50)
    res = track(fields.Uniform(), VACUUM, p, record_spin=True, **kw)
    assert res.spins.shape == res.positions.shape
    assert res.spins[0, 0, 1] == v0 / R and res.spins[-1, 0, 1] == res.final.omega[0, 1]
    np.testing.assert_allclose(res.spins[:, 0, 1] * R, res.velocities[:, 0, 0], rtol=0.02)
    assert track(fields.Uniform(), VACUUM, p, **kw).spins is None
    # the general driver (the plate-impacts example's variant) records them the same way
    gen = track(fields.Uniform(), VACUUM, p, record_spin=True, driver="general", **kw)
    assert gen.info["driver"] == "general" and res.info["driver"] == "vectorised"
    np.testing.assert_allclose(gen.spins, res.spins, rtol=1e-6, atol=1e-9)
