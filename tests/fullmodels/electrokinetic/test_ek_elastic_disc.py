"""The incompressible neo-Hookean disc (fullmodels.electrokinetic.elastic_disc); no gmsh needed."""
import numpy as np
import pytest

from fullmodels.electrokinetic.elastic_disc import NeoHookeanDisc, SurfaceLoad

RADIUS, G = 10e-6, 20.0


def cos2_pressure_load(p2, modes=12, n=720):
    """Pressure p2 cos 2 Theta on the reference circle as point forces -p n ds (N/m)."""
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    normal = np.column_stack([np.cos(th), np.sin(th)])
    forces = -(p2 * np.cos(2 * th))[:, None] * normal * RADIUS * (2 * np.pi / n)
    return SurfaceLoad.from_point_forces(th, forces, modes)


def test_fourier_load_reproduces_a_smooth_traction_and_its_net_force():
    th = np.linspace(0.0, 2 * np.pi, 360, endpoint=False)
    f = np.column_stack([1.0 + 0.5 * np.cos(3 * th), 0.2 * np.sin(2 * th)]) * (2 * np.pi / 360)
    load = SurfaceLoad.from_point_forces(th, f, 6)
    g = load(np.array([0.3, 1.7]))
    expected = np.column_stack([1.0 + 0.5 * np.cos(3 * np.array([0.3, 1.7])),
                                0.2 * np.sin(2 * np.array([0.3, 1.7]))])
    assert np.allclose(g, expected, atol=1e-12)
    assert np.allclose(load.net_force, f.sum(axis=0), atol=1e-12)


@pytest.mark.parametrize("p2", [0.02, 0.2])
def test_small_deformation_matches_plane_strain_incompressible_elasticity(p2):
    """u_r(a) = -(p2 a / 3G) cos 2 Theta for a pressure p2 cos 2 Theta (Airy stress function
    (A r^2 + B r^4) cos 2 Theta, Timoshenko & Goodier 1970, §43; derived in the module docstring).
    Tolerance 0.2 % of the displacement at p2/G = 1e-3 (discretisation, measured 3e-4) and 0.5 % at
    p2/G = 1e-2 (the first nonlinear correction, measured 1e-3)."""
    disc = NeoHookeanDisc(RADIUS, G)
    shape = disc.solve(cos2_pressure_load(p2))
    ur = np.sum(shape.boundary_displacement * np.column_stack([np.cos(shape.theta), np.sin(shape.theta)]), 1)
    expected = -(p2 * RADIUS / (3 * G)) * np.cos(2 * shape.theta)
    tol = 2e-3 if p2 < 0.1 else 5e-3
    assert np.abs(ur - expected).max() < tol * p2 * RADIUS / (3 * G) + 1e-3 * np.abs(expected).max()
    assert shape.newton_iterations <= 6


def test_incompressibility_keeps_the_area_at_large_strain():
    """At p2/G = 0.25 (Taylor D ~ 8 %) the deformed area equals pi a^2 (J = 1 weakly) to 1e-4, and
    Newton converges; D stays within 5 % of the linear p2/(3G)."""
    from skfem import Functional

    p2 = 5.0
    disc = NeoHookeanDisc(RADIUS, G)
    shape = disc.solve(cos2_pressure_load(p2))

    @Functional
    def deformed_area(w):
        g = w["u"].grad
        return (1 + g[0][0]) * (1 + g[1][1]) - g[0][1] * g[1][0]

    area = deformed_area.assemble(disc.vector, u=disc.vector.interpolate(shape.displacement))
    assert area == pytest.approx(np.pi * RADIUS**2, rel=1e-4)
    assert shape.taylor_deformation(RADIUS) == pytest.approx(p2 / (3 * G), rel=0.05)


def test_net_force_and_torque_are_removed_and_reported():
    """A uniform push and a uniform tangential traction carry only a net force and a torque: the
    balanced load is zero, the disc stays undeformed, and the imbalance is reported."""
    th = np.linspace(0.0, 2 * np.pi, 360, endpoint=False)
    w = 2 * np.pi / 360
    push = np.tile([1e-9 * w, 0.0], (360, 1))
    twist = 2e-9 * w * np.column_stack([-np.sin(th), np.cos(th)])
    disc = NeoHookeanDisc(RADIUS, G)
    load = SurfaceLoad.from_point_forces(th, push + twist, 4)
    shape = disc.solve(load)
    assert shape.imbalance[0] == pytest.approx(2 * np.pi * 1e-9, rel=1e-9)
    assert abs(shape.imbalance[1]) < 1e-20
    assert shape.imbalance[2] == pytest.approx(2 * np.pi * 2e-9 * RADIUS, rel=1e-9)
    assert np.abs(shape.displacement).max() < 1e-12 * RADIUS
    # a cos 2 Theta pressure keeps its deformation when a net force rides on it
    base = disc.solve(cos2_pressure_load(0.2))
    extra = SurfaceLoad.from_point_forces(th, push, 12)
    both = disc.solve(SurfaceLoad(cos2_pressure_load(0.2).cos + extra.cos,
                                  cos2_pressure_load(0.2).sin + extra.sin))
    assert np.allclose(both.boundary_displacement, base.boundary_displacement, atol=1e-15)


def test_bad_material_is_refused():
    with pytest.raises(ValueError, match="shear modulus"):
        NeoHookeanDisc(RADIUS, 0.0)


def test_a_warm_start_outside_newtons_basin_falls_back_to_the_undeformed_disc():
    """The load and warm start (the previous position's shape) of a campaign point where Newton
    from that start, and the load continuation's last step, stalled at 6e-4 of the load (G =
    16.9 Pa, r_p = 8.26 um, D = 0.068): the solve must still converge, to the shape a cold start
    reaches (the same equilibrium, to 1e-9 R)."""
    from pathlib import Path

    from fullmodels.electrokinetic.elastic_disc import DiscShape

    with np.load(Path(__file__).parent / "data" / "disc_stalled_load.npz", allow_pickle=False) as z:
        load = SurfaceLoad(z["cos"], z["sin"])
        disc = NeoHookeanDisc(float(z["radius"]), float(z["G"]))
        warm = DiscShape(z["init_u"], z["init_p"], None, None, 0, None)
    shape = disc.solve(load, initial=warm)
    cold = disc.solve(load)
    assert np.abs(shape.displacement - cold.displacement).max() < 1e-9 * disc.radius
    assert shape.taylor_deformation(disc.radius) == pytest.approx(0.0680, abs=1e-3)
