"""The beater mill's geometry and zonal air flow (Marijnissen & Rojek 2016; docs/machines.md):
continuity through stations, impermeable walls, the swirl's tip-speed relation and the classifier
vortex's mean velocities, and the potential solver against an exact harmonic function."""
import math

import numpy as np
import pytest

from fullmodels.machines.mill.airflow import MillAirFlow, fan_law_air_flow
from fullmodels.machines.mill.geometry import MillGeometry
from fullmodels.machines.mill.potential import solve_neumann


@pytest.fixture(scope="module")
def flow():
    return MillAirFlow()


def test_geometry_is_the_papers_where_it_gives_numbers():
    """Marijnissen & Rojek (2016) §3: 5.5 m high, 3 m deep, 2.5 m wide, a ~2 m flywheel at
    1000 rpm (tip speed 104.7 m/s), outlet at -50 Pa."""
    g = MillGeometry()
    assert (g.height, g.depth, g.gross_width) == (5.5, 3.0, 2.5)
    assert g.tip_speed(1000.0) == pytest.approx(104.72, abs=0.01)
    assert g.outlet_pressure == -50.0
    assert g.width <= g.gross_width
    # the zones tile the section: G below, D and R side by side, C on top
    assert g.box("G")[3] == g.box("D")[2] == g.box("R")[2]
    assert g.box("D")[3] == g.box("R")[3] == g.box("C")[2]
    assert g.box("R")[1] == g.box("D")[0] == g.partition_x
    assert g.next_zone("G", "G-top", 0.3) == "R" and g.next_zone("G", "G-top", 1.0) == "D"
    assert g.next_zone("C", "C-bottom", 0.3) == "R" and g.next_zone("D", "D-bottom", 1.0) == "G"
    with pytest.raises(ValueError):
        MillGeometry(rotor_radius=1.4)


def test_potential_solver_converges_at_second_order():
    """chi = cos(pi x) cosh(pi z) on [0, 1] x [0, 2] from its normal derivatives: the gradient's
    largest error falls 4x per halving of h (second order; measured 0.0242 -> 0.0061 -> 0.0015)."""
    errs = []
    for h in (0.1, 0.05, 0.025):
        x, z = np.arange(0, 1 + 1e-9, h), np.arange(0, 2 + 1e-9, h)
        dx = lambda X, Z: -math.pi * np.sin(math.pi * X) * np.cosh(math.pi * Z)
        dz = lambda X, Z: math.pi * np.cos(math.pi * X) * np.sinh(math.pi * Z)
        _, ux, uz, source = solve_neumann(-dx(0 * z, z), dx(1 + 0 * z, z), -dz(x, 0 * x),
                                          dz(x, 2 + 0 * x), h)
        X, Z = np.meshgrid(x, z, indexing="ij")
        errs.append(max(abs(ux - dx(X, Z)).max(), abs(uz - dz(X, Z)).max())
                    / abs(dz(X, Z)).max())
        assert abs(source) < 1e-10
    assert errs[0] / errs[1] > 3.5 and errs[1] / errs[2] > 3.5
    assert errs[2] < 2e-3


def test_continuity_the_air_flow_through_every_station(flow):
    """The volume flow through the inlet, the duct opening, across the duct, into the classifier
    and into every circle round the outlet tube equals the set air flow (5 m3/s); none through the
    recirculation channel. The duct and the circles are exact (1e-9 and 0.5 %: the vortex sink's
    flux, the correction adds none); the inlet and the openings lose half a grid cell at each end
    of the segment to the trilinear interpolation (1.3 % at 25 mm)."""
    Q = flow.air_flow
    g = flow.geometry
    assert flow.flux("G", (0.0, g.inlet_z[1]), (0.0, g.inlet_z[0])) == pytest.approx(Q, rel=0.015)
    assert flow.flux("G", (g.partition_x, 2.5), (g.depth, 2.5)) == pytest.approx(Q, rel=0.015)
    assert flow.flux("D", (g.partition_x, 3.0), (g.depth, 3.0)) == pytest.approx(Q, rel=1e-9)
    assert flow.flux("C", (g.partition_x, 3.5), (g.depth, 3.5)) == pytest.approx(Q, rel=0.015)
    assert abs(flow.flux("R", (0.0, 3.0), (g.partition_x, 3.0))) < 1e-12
    for r in (0.4, 0.6, 0.9):
        ur, ut = flow.circle_means("C", g.outlet_centre, r)
        assert -2 * math.pi * r * ur * g.width == pytest.approx(Q, rel=5e-3)
        assert ut == pytest.approx(flow.classifier_velocities(r)[1], rel=5e-3)


def test_walls_are_impermeable(flow):
    """The normal air velocity on the walls is zero (round-off) and on the openings the next
    zone's plug flow."""
    g = flow.geometry
    xs = np.linspace(0.0, 3.0, 61)
    pts = lambda x, z: np.column_stack([x, np.zeros_like(x), np.full_like(x, z)])
    assert abs(flow.velocity("G", pts(xs, 0.0))[:, 2]).max() < 1e-9            # floor
    assert abs(flow.velocity("C", pts(xs, 5.5))[:, 2]).max() < 1e-9            # ceiling
    zs = np.linspace(0.0, 1.4, 57)
    side = np.column_stack([np.zeros_like(zs), np.zeros_like(zs), zs])
    assert abs(flow.velocity("G", side)[:, 0]).max() < 1e-9                     # front, below inlet
    top = flow.velocity("G", pts(np.linspace(0.7, 2.9, 45), 2.5))[:, 2]
    assert top == pytest.approx(flow.duct_velocity, rel=1e-9)


def test_swirl_follows_the_tip_speed_with_the_slip_factor(flow):
    """Mean swirl on circles round the flywheel = sigma Omega R^2 / r (the Rankine vortex; the
    correction has no circulation): within 0.2 % at r = 1.02-1.2 m, and it scales with the rotor
    speed; the air's mean radial velocity there is ~0 (the through-flow crosses the wheel)."""
    g = flow.geometry
    for r in (1.02, 1.1, 1.2):
        ur, ut = flow.circle_means("G", g.rotor_centre, r)
        # counter-clockwise in the (x, z) view: the flywheel turns down at the front
        assert ut == pytest.approx(flow.slip * flow.tip_speed * g.rotor_radius / r, rel=2e-3)
        assert abs(ur) < 0.01 * abs(ut)
    fast = MillAirFlow(speed_rpm=1250.0)
    assert fast.circle_means("G", g.rotor_centre, 1.1)[1] == pytest.approx(
        1.25 * flow.circle_means("G", g.rotor_centre, 1.1)[1], rel=1e-5)


def test_air_flow_parameter_and_the_fan_law_option():
    """The air flow is a parameter independent of the rotor speed (the seed's mass-flow inlet);
    the fan law Q ~ N is an option."""
    a, b = MillAirFlow(air_flow=3.0), MillAirFlow(air_flow=3.0, speed_rpm=1250.0)
    assert a.duct_velocity == b.duct_velocity == pytest.approx(3.0 / (1.0 * 2.4))
    assert fan_law_air_flow(1250.0) == pytest.approx(6.25)
    with pytest.raises(ValueError):
        MillAirFlow(air_flow=0.0)
    with pytest.raises(ValueError):
        MillAirFlow(spacing=0.07)
