"""The inertial-lift model's pieces on a coarse slit (fast; accuracy against the published lift
profile is the `inertia-slit-equilibrium` verification case and test_inertia_validation.py).

* NodalFlow backgrounds give the FCM averages of LinearFlow for a linear field and, for the plane
  Poiseuille profile, the FCM particle velocity u(Y) + (σ₁²/2)∇²u of a complete Gaussian
  (Liu, Maxey & Karniadakis (2004), eq. 7 applied to a quadratic field);
* the reciprocal-theorem integral equals the lateral velocity of the directly solved O(Re) Stokes
  problem (the body force −ρ f(u₀) applied to the force- and torque-free FCM sphere): the FCM form
  of the identity of Ho & Leal (1974) holds on the discrete fields;
* symmetry: the lift is odd in the distance from the centreline (zero on it).
"""
import math

import numpy as np
import pytest

from fullmodels.fcm import FCMSystem, LinearFlow, NodalFlow
from fullmodels.inertia import SlitLift
from fullmodels.inertia.reciprocal import inertial_load, reciprocal_integral


@pytest.fixture(scope="module")
def model():
    return SlitLift(0.3, box=3.0, sigma_over_h=0.6)


def test_nodal_background_matches_linear_flow(model):
    G = np.zeros((3, 3))
    G[0, 1] = 0.7
    G[2, 0] = -0.3
    lin = LinearFlow(G)
    nodal = NodalFlow(model.mesh.node_coordinates() @ G.T)
    Y = np.array([[0.1, 0.05, -0.2]])
    fcm = FCMSystem(model.solver, 0.3)
    a = fcm._background(Y, lin)
    b = fcm._background(Y, nodal)
    assert np.allclose(a, b, rtol=0, atol=3e-5)       # Gaussian cut at 5 sigma1 (mass 2e-5 left out)
    with pytest.raises(ValueError, match="NodalFlow"):
        fcm._background(Y, NodalFlow(np.zeros((5, 3))))


def test_poiseuille_particle_velocity_is_the_gaussian_average(model):
    # complete Gaussian (centre 0.7 from the wall = 4.1 sigma1): <1 - y^2> = 1 - Y^2 - sigma1^2
    fcm = FCMSystem(model.solver, 0.3)
    V, Om, E = fcm._nodal_averages(np.array([[0.0, 0.3, 0.0]]), model.background)
    assert V[0, 0] == pytest.approx(1.0 - 0.09 - fcm.sigma1 ** 2, abs=2e-4)
    assert Om[0, 2] == pytest.approx(0.3, abs=1e-4)          # half the vorticity -du/dy = 2 Y
    assert E[0, 0, 1] == pytest.approx(-0.3, abs=1e-4)


def test_reciprocal_integral_equals_the_direct_order_re_solve(model):
    s = 0.4
    Y = np.array([0.0, s, 0.0])
    dist = model.disturbance_fcm.mobility(Y[None], np.zeros((1, 3)), background=model.background)
    aux = model.aux_fcm.mobility(Y[None], np.array([[0.0, 1.0, 0.0]]))
    Up = dist.velocities[0] * np.array([1.0, 0.0, 0.0])
    rec = -reciprocal_integral(model.mesh, dist.velocity_field, aux.velocity_field, model.flow, Up, Y)["total"]
    # direct: Stokes flow of the body force -rho f, then the force-free FCM sphere in that flow
    b = inertial_load(model.mesh, dist.velocity_field, model.flow, Up)
    u1 = model.solver.solve(load=b, tol=1e-11).velocity
    fcm = FCMSystem(model.solver, 0.3, tol=1e-9)
    direct = fcm.mobility(Y[None], np.zeros((1, 3)), background=NodalFlow(u1)).velocities[0, 1]
    assert abs(rec) > 1e-5
    assert direct == pytest.approx(rec, rel=2e-4)


def test_lift_is_odd_about_the_centreline(model):
    up, down = model.lift(0.45), model.lift(-0.45)
    assert up["c4"] == pytest.approx(-down["c4"], rel=1e-4)
    assert abs(up["transverse_velocity"]) < 1e-8            # Stokes reversibility: no O(1) lateral drift
    with pytest.raises(ValueError, match="inside the slit"):
        model.lift(0.75)


class _Profile:
    """Stand-in for SlitLift with a known lift profile (quadratic: the root must be exact)."""

    def __init__(self, ny, radius, c4):
        from types import SimpleNamespace

        self.mesh = SimpleNamespace(cells=(2 * ny, ny, 2 * ny))
        self.radius = radius
        self.c4 = c4
        self.calls = []

    def lift(self, s):
        self.calls.append(s)
        return {"c4": self.c4(s)}


@pytest.mark.parametrize("root", [0.43, 0.58, 0.61])
def test_find_equilibrium_brackets_on_node_planes_and_is_exact_for_a_quadratic(root):
    from fullmodels.inertia.equilibrium import extrapolate_to_point_particle, find_equilibrium

    model = _Profile(16, 0.2, lambda s: (root - s) * (2.0 + s))
    s_eq, samples = find_equilibrium(model)
    assert s_eq == pytest.approx(root, abs=1e-12)
    assert all(abs((1 + s) * 16 - round((1 + s) * 16)) < 1e-9 for s in model.calls)
    assert len(samples) == len(set(model.calls)) <= 5
    lin, quad = extrapolate_to_point_particle([0.1, 0.2, 0.3], [0.6 - 0.1, 0.6 - 0.2, 0.6 - 0.3])
    assert lin == pytest.approx(0.6) and quad == pytest.approx(0.6)
    with pytest.raises(RuntimeError, match="sign change"):
        find_equilibrium(_Profile(16, 0.2, lambda s: 1.0))
