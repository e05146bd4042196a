"""Geometry as data: the inferred sorter layout, exact normals, tagged meshes."""
import math

import numpy as np
import pytest

from fullmodels.electrokinetic import geometry, meshing


def test_device_layout_follows_the_inferred_hump():
    dev = geometry.SortingDevice(r1=60e-6, r2=120e-6)
    assert dev.outlet_floor == pytest.approx(-60e-6)
    # equal outlets: with r1 + r2 = 180 um the dividing line sits r_p = 10 um above the hump top
    assert dev.divider_centre == pytest.approx(dev.r1 + 10e-6)
    assert dev.lower_wall_height(-61e-6) == 0.0
    assert dev.lower_wall_height(0.0) == pytest.approx(60e-6)
    assert dev.lower_wall_height(120e-6) == pytest.approx(-60e-6, abs=1e-11)
    loop = dev.loop()
    for a, b in zip(loop, loop[1:] + loop[:1]):                 # closed, connected loop
        assert np.allclose(a.end, b.start)
    sym = geometry.SortingDevice(r1=90e-6, r2=90e-6)
    assert sym.outlet_floor == 0.0 and sym.divider_centre == pytest.approx(100e-6)


def test_normals_point_out_of_the_fluid():
    hole = geometry.circle_hole((1.0, 2.0), 0.5)
    dom = geometry.slit_with_particle(3.0, 10.0, hole, centre=(1.0, 2.0))
    t = np.linspace(0, 2 * math.pi, 7)
    pts = np.stack([1.0 + 0.5 * np.cos(t), 2.0 + 0.5 * np.sin(t)], axis=1)
    n = dom.normals("particle", pts)
    assert np.allclose(n, -np.stack([np.cos(t), np.sin(t)], axis=1))
    wall = dom.normals("wall", np.array([[0.0, -3.0], [0.0, 3.0]]))
    assert np.allclose(wall, [[0.0, -1.0], [0.0, 1.0]])
    dev = geometry.SortingDevice()
    top = dev.domain().normals("wall", np.array([[0.0, dev.r1]]))     # hump top: normal down
    assert np.allclose(top, [[0.0, -1.0]])
    ell = geometry.ellipse_hole((0.0, 0.0), 2.0, 1.0)
    e = geometry.Domain(outer=geometry.rectangle_loop(-5, 5, -5, 5, ("w",) * 4), holes=(ell,))
    assert np.allclose(e.normals("particle", np.array([[2.0, 0.0], [0.0, 1.0]])), [[-1, 0], [0, -1]])


def test_shipped_mesh_is_curved_and_tagged(without_gmsh):
    from fullmodels.verification import electrokinetic_cases as cases

    a = cases.DEP_RADIUS
    dom = geometry.disc_with_particle(cases.DEP_OUTER * a, geometry.circle_hole((0.0, 0.0), a))
    tm = meshing.load_or_build(dom, 2.0 * a, 0.1 * a, 8.0)
    m = tm.mesh
    facets = tm.boundaries["particle"]
    # every particle node (vertices and the P2 midside nodes) lies on the circle
    from skfem import Basis, ElementTriP2
    dofs = Basis(m, ElementTriP2()).get_dofs(facets).all()
    r = np.hypot(*m.doflocs[:, dofs])
    assert np.allclose(r, a, rtol=1e-12)
    assert set(tm.boundaries) == {"outer", "particle"}
    assert len(np.intersect1d(tm.boundaries["outer"], facets)) == 0
    assert len(tm.boundaries["outer"]) + len(facets) == len(m.boundary_facets())


def test_new_geometry_without_gmsh_says_how_to_get_it(without_gmsh):
    dom = geometry.slit_with_particle(1.23e-4, 1e-3, geometry.circle_hole((0.0, 0.0), 1e-5))
    with pytest.raises(ImportError, match="gmsh"):
        meshing.load_or_build(dom, 2e-5, 2e-6)


def test_contains_disc_refuses_walls_hump_and_divider():
    dev = geometry.SortingDevice()
    assert dev.contains_disc((-160e-6, 20e-6), 10e-6)
    assert not dev.contains_disc((-160e-6, 9e-6), 10e-6)            # overlaps the inlet floor
    assert not dev.contains_disc((0.0, 65e-6), 10e-6)               # on the hump top
    assert not dev.contains_disc((dev.x_divider + 50e-6, dev.divider_centre), 2e-6)   # inside the divider
    assert dev.contains_disc((dev.x_divider + 50e-6, dev.divider_centre + 20e-6), 10e-6)


def test_keep_clear_holds_the_particle_at_the_least_gap_from_the_divider_tip():
    """The hard contact of the trajectory: a centre 10.8 um from the divider's lower tip corner,
    for a reach of 12 um and a gap of 1.2 um, is moved along the corner's normal to 13.2 um."""
    import numpy as np

    from fullmodels.electrokinetic import geometry

    dev = geometry.SortingDevice(r1=71.69e-6, r2=108.31e-6)
    corner = np.array([dev.x_divider, dev.divider_centre - 0.5 * dev.divider_thickness])
    c0 = corner + np.array([-10.5e-6, -2.52e-6])
    c, moved = dev.keep_clear(c0, 12e-6, 1.2e-6)
    assert moved and dev.wall_clearance(c) >= 13.2e-6 * (1 - 1e-6)
    # along the normal of the corner: the direction from the corner is kept
    d0, d1 = (c0 - corner) / np.hypot(*(c0 - corner)), (c - corner) / np.hypot(*(c - corner))
    assert np.dot(d0, d1) > 0.999
    same, moved = dev.keep_clear(np.array([-160e-6, 20e-6]), 10e-6, 1e-6)   # 10 um gap: free
    assert not moved and np.allclose(same, [-160e-6, 20e-6])
