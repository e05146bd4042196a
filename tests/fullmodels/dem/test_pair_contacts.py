"""Particle–particle contacts with the Verlet neighbour list (kernels.verlet_pairs) against the
cell-list driver (kernels.pairs), brute-force pair search, conservation, and the contact limit."""
import numpy as np
import pytest

from fullmodels.dem import contacts as C
from fullmodels.dem import tracking
from fullmodels.dem.tracking import VACUUM, Particles, track

MAT = C.Material(10e6, 0.3, 2500.0)
D = 2e-3


def test_neighbour_list_matches_brute_force():
    from fullmodels.dem.kernels import neighbours as nb

    rng = np.random.default_rng(5)
    for n, dia, skin in ((400, 0.08, 0.01), (2000, 0.03, 0.0), (2000, 0.03, 0.02)):
        x = rng.uniform(0, 1, (n, 3))
        d = rng.uniform(0.5, 1.0, n) * dia
        act = rng.uniform(0, 1, n) > 0.1
        start, nbr = nb.build_neighbour_list(x, d, act, skin)
        assert len(nbr) == start[-1] == nb.brute_force_pairs(x, d, act, skin)
        i = np.repeat(np.arange(n), np.diff(start))
        assert np.all(nbr > i) and np.all(act[i]) and np.all(act[nbr])
        gap = np.linalg.norm(x[i] - x[nbr], axis=1) - 0.5 * (d[i] + d[nbr])
        assert np.all(gap < skin)


def _box():
    wc = C.WallContact(MAT, 0.5, 0.5, 0.01)
    L = 8e-3
    return [C.Plane((0, 0, 0), (0, 0, 1), "floor", wc), C.Plane((0, 0, 0), (1, 0, 0), "x0", wc),
            C.Plane((L, 0, 0), (-1, 0, 0), "x1", wc), C.Plane((0, 0, 0), (0, 1, 0), "y0", wc),
            C.Plane((0, L, 0), (0, -1, 0), "y1", wc)]


def _cluster(seed=2):
    # 3 x 3 x 4 spheres, 2.5 mm apart, jittered, falling into an 8 mm box: contacts with the
    # floor, the walls and each other within the first 20 ms
    g = (np.arange(3) + 0.5) * 2.6e-3
    x = np.array([[a, b, 1.2e-3 + 2.5e-3 * k] for k in range(4) for b in g for a in g])
    rng = np.random.default_rng(seed)
    x += rng.uniform(-0.1e-3, 0.1e-3, x.shape)
    v = rng.uniform(-0.1, 0.1, x.shape)
    return Particles.create(x, D, MAT.rho, velocity=v, material=MAT)


def _run(p, driver="auto", skin=None, t_end=0.02, **kw):
    return track(None, VACUUM, p, forces=("gravity",), walls=_box(), dt=1.5625e-5, t_end=t_end,
                 record_every=int(round(t_end / 1.5625e-5)), contact_dt=1.5625e-5,
                 particle_contacts=C.ParticleContact(0.5, 0.5, 0.01), driver=driver,
                 neighbour_skin=skin, **kw)


def _converging(seed=3):
    # the 36 spheres thrown together in free space (contacts between them only)
    p = _cluster(seed)
    p.v[:] = -(p.x - p.x.mean(0)) * 50.0          # converging at up to ~0.3 m/s
    return p


def _free_run(p, skin=None):
    # no walls: the ballistic Verlet-list variant the momentum test and dem-hertz-pair compile
    return track(None, VACUUM, p, forces=(), dt=1.5625e-5, t_end=0.02, record_every=1280,
                 contact_dt=1.5625e-5, particle_contacts=C.ParticleContact(0.5, 0.5, 0.01),
                 neighbour_skin=skin)


# the cell-list driver is a parallel kernel of its own (~35 s to compile on a cold cache): this
# cross-check runs in the validation step
@pytest.mark.validation
def test_verlet_list_equals_cell_list_driver():
    # The same contacts and arithmetic, but each pair once instead of from both sides and the
    # forces summed in another order: round-off differences, amplified by the repeated contacts
    # of a settling cluster. Tolerance 1e-9 m on positions (5e-7 of a diameter) after 20 ms
    # (1280 steps, every sphere in contact), 1e-6 m/s on velocities.
    a, b = _run(_cluster(), "cell-list"), _run(_cluster())
    assert a.info["driver"] == "cell-list" and b.info["driver"] == "verlet-list"
    assert a.n_impacts.sum() > 100 and np.all(a.n_impacts > 0)
    np.testing.assert_allclose(b.final.x, a.final.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.final.v, a.final.v, rtol=0, atol=1e-6)
    np.testing.assert_allclose(b.final.omega, a.final.omega, rtol=0, atol=1e-3)
    np.testing.assert_array_equal(b.n_impacts, a.n_impacts)
    np.testing.assert_allclose(b.peak_force, a.peak_force, rtol=1e-6)


def test_results_independent_of_the_skin():
    # skin 0 rebuilds the list every step (no Verlet list in effect); 0.2 mm (default) and 1 mm
    # rebuild rarely: the same pairs touch, only the summation order can differ (tolerance of the
    # cell-list cross-check). The Verlet-list driver with walls: the validation step's cross-check.
    p = _converging()
    ref = _free_run(p, skin=0.0)
    assert ref.info["neighbour_list_builds"] >= 1000 and ref.n_impacts.sum() > 20
    for skin in (None, 1e-3):
        r = _free_run(p, skin=skin)
        assert r.info["neighbour_list_builds"] < ref.info["neighbour_list_builds"] / 5
        np.testing.assert_allclose(r.final.x, ref.final.x, rtol=0, atol=1e-9)
        np.testing.assert_array_equal(r.n_impacts, ref.n_impacts)


def test_pair_momentum_conserved_without_walls():
    # 36 spheres thrown together in free space: momentum is conserved to round-off (each pair's
    # force is applied once, equal and opposite)
    p = _converging()
    res = track(None, VACUUM, p, forces=(), dt=1.5625e-5, t_end=0.01, record_every=640,
                contact_dt=1.5625e-5, particle_contacts=C.ParticleContact(0.5, 0.5, 0.01))
    assert res.n_impacts.sum() > 20
    P0 = p.v.sum(0)
    np.testing.assert_allclose(res.final.v.sum(0), P0, rtol=0, atol=1e-14)


def test_touching_contact_limit_raises():
    # a sphere pressed by 6 neighbours (all overlapping it by 10 um): a limit of 4 touching contacts
    # stops the run instead of dropping two
    c = np.array([5e-3, 5e-3, 5e-3])
    offs = np.vstack([np.eye(3), -np.eye(3)]) * (D - 1e-5)
    p = Particles.create(np.vstack([c, c + offs]), D, MAT.rho, material=MAT)
    kw = dict(forces=(), dt=1.5625e-5, t_end=1.5625e-5 * 4, contact_dt=1.5625e-5,
              particle_contacts=C.ParticleContact(0.5, 0.5, 0.0))
    with pytest.raises(RuntimeError, match="particle 0 has 6 touching contacts"):
        track(None, VACUUM, p, max_pair_contacts=4, **kw)
    assert track(None, VACUUM, p, max_pair_contacts=6, **kw).n_impacts[0] == 6


def test_vacuum_and_contact_step_arguments():
    assert VACUUM.is_vacuum and not tracking.WATER.is_vacuum
    with pytest.raises(ValueError, match="mu > 0"):
        tracking.Fluid(1.0, 0.0)
    p = Particles.create([[0, 0, 0.01]], D, MAT.rho, material=MAT)
    with pytest.raises(ValueError, match="need a fluid"):
        track(None, VACUUM, p, forces=("gravity", "virtual-mass"), dt=1e-4, t_end=1e-3)
    with pytest.raises(ValueError, match="contact_dt"):
        track(None, VACUUM, p, dt=1e-4, t_end=1e-3, contact_dt=-1.0, walls=_box())
    # free fall in vacuum is exact: z = z0 - g t^2 / 2 (the sphere ends the fall 1.2 mm above the floor;
    # the floor alone: the vectorised driver's variant for up to two walls, which the next call
    # and the contact tests compile too)
    res = track(None, VACUUM, p, forces=("gravity",), dt=1e-3, t_end=0.04, walls=_box()[:1])
    assert res.final.x[0, 2] == pytest.approx(0.01 - 9.81 * 0.04 ** 2 / 2, abs=1e-15)
    assert res.n_impacts[0] == 0
    # the contact step given directly sets the sub-steps: dt / contact_dt
    res = track(None, VACUUM, p, forces=("gravity",), dt=1e-4, t_end=1e-3, walls=_box()[:1],
                contact_dt=2.5e-5)
    assert res.info["nsub_max"] == 4 and res.info["contact_dt_min"] == 2.5e-5
