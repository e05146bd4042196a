"""The specialised wall-free driver (kernels.free_kernel, chosen by tracking.track when there are no
walls, only drag + body forces, an inertial frame and the 'analytic' scheme) against the general
driver (kernels.track_independent, forced here by a far-away outlet, which adds no force): same
physics, so the trajectories agree to round-off (reassociated sums: rtol 1e-12)."""
import numpy as np
import pytest

from fullmodels.dem import contacts as C
from fullmodels.dem import drag, fields, tracking

FAR = C.Outlet((0.0, 0.0, -1e3), (0.0, 0.0, 1.0), name="far")

FIELDS = {
    "uniform": fields.Uniform((0.02, -0.01, 0.03)),
    "poiseuille": fields.Poiseuille(0.5, 0.02),
    "solid-body": fields.SolidBodyRotation(3.0),
    "rankine": fields.RankineVortex(0.5, 0.01),
    "burgers": fields.BurgersVortex(0.5, 2.0, 1e-5),
    "gridded": fields.Gridded.sample(fields.RankineVortex(0.5, 0.01), (-0.03, -0.03, -0.03),
                                     (0.03, 0.03, 0.03), (9, 10, 11)),
}


def _particles(n=40, seed=3):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-0.02, 0.02, (n, 3))
    v = rng.normal(0.0, 0.3, (n, 3))          # slip up to Re ~ 1e3 for 1 mm in water
    d = rng.uniform(2e-4, 2e-3, n)
    return tracking.Particles.create(x, d, rng.uniform(1100.0, 3000.0, n), velocity=v)


def _pair(fld, law, forces=("gravity", "buoyancy"), **kw):
    p = _particles()
    common = dict(dt=2e-3, t_end=0.1, drag=law, forces=forces, record_every=10, **kw)
    fast = tracking.track(fld, tracking.WATER, p, **common)
    gen = tracking.track(fld, tracking.WATER, p, walls=[FAR], **common)
    return fast, gen


def _same(a, b):
    np.testing.assert_allclose(a.positions, b.positions, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.velocities, b.velocities, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(a.re_max, b.re_max, rtol=1e-12)
    np.testing.assert_array_equal(a.exit_index, b.exit_index)
    np.testing.assert_array_equal(a.exit_time, b.exit_time)
    np.testing.assert_array_equal(a.substeps, b.substeps)


@pytest.mark.parametrize("law", drag.drag_law_names())
def test_every_law_matches_general_driver(law):
    kw = {"voidage": 0.8} if drag.get_drag_law(law).uses_voidage else {}
    if law == "haider-levenspiel":
        kw = {"sphericity": 0.7}
    _same(*_pair(FIELDS["solid-body"], law, **kw))


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_every_field_matches_general_driver(name):
    fast, gen = _pair(FIELDS[name], "schiller-naumann")
    _same(fast, gen)
    if name == "gridded":   # some particles leave the grid: same exit step in both drivers
        assert np.sum(fast.exit_index == tracking.EXIT_FIELD) > 0


@pytest.mark.parametrize("forces", [(), ("gravity",), ("buoyancy",)])
def test_body_force_switches_match(forces):
    _same(*_pair(FIELDS["uniform"], "schiller-naumann", forces=forces))
