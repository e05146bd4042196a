"""StokesSolver: exact patch solutions, periodic solvability, warm starts, failure modes."""
import numpy as np
import pytest

from fullmodels.fem import BoxMesh, StokesSolver, fields


def test_gradient_body_force_gives_rest_and_that_pressure():
    """f = grad(phi) with phi linear (in Q1): the exact discrete solution is u = 0, p = phi - mean."""
    m = BoxMesh((1.0, 1.5, 1.0), (3, 3, 3), origin=(0.2, -0.5, 0.0))
    S = StokesSolver(m, 0.7, tol=1e-10)
    g = np.array([1.0, -2.0, 0.5])
    sol = S.solve(body_force=lambda x: np.broadcast_to(g, x.shape))
    Xv = m.vertex_coordinates()
    w = S.vertex_weights
    phi = Xv @ g - (w @ (Xv @ g)) / w.sum()
    assert np.abs(sol.velocity).max() < 1e-8 * np.abs(g).max()
    assert np.allclose(sol.pressure, phi, atol=1e-8)


def test_periodic_cube_zero_net_force_and_shear_wave():
    """Fully periodic: f = (F0 + A sin(2 pi y/L), 0, 0). The mean F0 is removed (uniform back-pressure
    gradient); the rest gives the exact Stokes solution u_x = A sin(k y)/(mu k^2), zero-mean velocity."""
    L, mu, A, F0 = 2.0, 0.5, 3.0, 1.7
    m = BoxMesh((L, L, L), (6, 6, 6), periodic=(True, True, True))
    S = StokesSolver(m, mu, tol=1e-10)
    k = 2 * np.pi / L
    f = lambda x: np.stack([F0 + A * np.sin(k * x[:, 1]), 0 * x[:, 0], 0 * x[:, 0] - 0.3], axis=1)
    sol = S.solve(body_force=f)
    assert np.allclose(sol.info["removed_force_density"], [F0, 0.0, -0.3], atol=1e-12)
    assert np.abs(fields.volume_average(m, sol.velocity)).max() < 1e-12
    pts = np.random.default_rng(0).uniform(0, L, (50, 3))
    u = fields.evaluate(m, sol.velocity, pts)
    exact = A * np.sin(k * pts[:, 1]) / (mu * k**2)
    # Q2 on 6 cells per wavelength (kh = 1.05): measured max error 0.8% of the amplitude
    assert np.abs(u[:, 0] - exact).max() < 1.5e-2 * A / (mu * k**2)
    assert np.abs(u[:, 1:]).max() < 1e-8
    # the load really has zero net force after the projection: a pure constant force gives u = 0
    rest = S.solve(uniform_force=(1.0, 2.0, 3.0))
    assert np.abs(rest.velocity).max() < 1e-12


def test_residual_of_returned_solution():
    m = BoxMesh((1.0, 1.0, 1.0), (4, 4, 4), periodic=(True, False, False))
    S = StokesSolver(m, 1.3, tol=1e-9)
    rng = np.random.default_rng(2)
    load = rng.standard_normal((m.n_nodes, 3))
    sol = S.solve(load=load)
    mom, cont = S.apply(sol.velocity, sol.pressure)
    rhs = load[S.free]
    rel = np.sqrt(np.sum((mom - rhs) ** 2) + np.sum(cont**2)) / np.linalg.norm(rhs)
    assert rel <= 1e-9 * 1.0001
    assert np.abs(sol.velocity[m.wall_nodes()]).max() == 0.0
    assert abs(S.vertex_weights @ sol.pressure) < 1e-10 * np.abs(sol.pressure).max()


def test_reuse_and_warm_start():
    m = BoxMesh((1.0, 1.0, 1.0), (6, 6, 6), periodic=(True, False, False))
    S = StokesSolver(m, 1.0, tol=1e-8)
    f = lambda x: np.stack([1 + np.sin(3 * x[:, 1]), np.cos(2 * x[:, 0]) * x[:, 2], x[:, 0] * x[:, 1]], 1)
    s1 = S.solve(body_force=f)
    # same right-hand side from the converged solution: nothing to do
    s2 = S.solve(body_force=f, x0=s1)
    assert s2.info["iterations"] == 0
    assert np.allclose(s2.velocity, s1.velocity)
    # a slightly perturbed right-hand side converges in fewer iterations from the old solution
    g = lambda x: f(x) * (1 + 1e-3 * x[:, :1])
    cold = S.solve(body_force=g)
    warm = S.solve(body_force=g, x0=(s1.velocity, s1.pressure))
    assert warm.info["iterations"] < cold.info["iterations"]
    assert np.allclose(warm.velocity, cold.velocity, atol=1e-6 * np.abs(cold.velocity).max())
    # a mean pressure gradient is minus a uniform force
    a = S.solve(uniform_force=(2.0, 0.0, 0.0))
    b = S.solve(pressure_gradient=(-2.0, 0.0, 0.0))
    assert np.allclose(a.velocity, b.velocity, rtol=0, atol=1e-12)
    # linearity across repeated solves with one hierarchy
    s3 = S.solve(body_force=lambda x: 2.0 * f(x))
    assert np.allclose(s3.velocity, 2 * s1.velocity, atol=1e-6 * np.abs(s1.velocity).max())
    u, p, info = s1           # unpacking
    assert u.shape == (m.n_nodes, 3) and p.shape == (m.n_vertices,) and info["converged"]


def test_non_convergence_raises_naming_residual():
    m = BoxMesh((1.0, 1.0, 1.0), (6, 6, 6), periodic=(True, False, False))
    S = StokesSolver(m, 1.0, maxiter=1)
    f = lambda x: np.stack([np.sin(3 * x[:, 1]), x[:, 2], x[:, 0] * x[:, 1]], 1)
    with pytest.raises(RuntimeError, match=r"relative residual \d\.\d+e[-+]\d+"):
        S.solve(body_force=f)


@pytest.mark.parametrize("kw, match", [
    (dict(viscosity=0.0), r"viscosity = 0.0 .*\(0, inf\)"),
    (dict(viscosity=-1.0), r"viscosity"),
    (dict(viscosity=float("inf")), r"viscosity"),
    (dict(viscosity=1.0, tol=0.0), r"tol = 0.0 .*\(0, 1"),
    (dict(viscosity=1.0, tol=2.0), r"tol"),
    (dict(viscosity=1.0, maxiter=0), r"maxiter"),
    (dict(viscosity=1.0, aggregation="foo"), r"aggregation"),
])
def test_bad_solver_input(kw, match):
    m = BoxMesh((1.0, 1.0, 1.0), (2, 2, 2))
    with pytest.raises(ValueError, match=match):
        StokesSolver(m, **kw)


def test_bad_solve_input():
    m = BoxMesh((1.0, 1.0, 1.0), (2, 2, 2))
    S = StokesSolver(m, 1.0)
    with pytest.raises(ValueError, match="load must have shape"):
        S.solve(load=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="uniform_force"):
        S.solve(uniform_force=(1.0, 2.0))
    with pytest.raises(ValueError, match="pressure_gradient"):
        S.solve(pressure_gradient=(1.0, float("nan"), 0.0))
    with pytest.raises(ValueError, match="body_force"):
        S.solve(body_force=lambda x: np.zeros((1, 3)))
    with pytest.raises(ValueError, match="x0"):
        S.solve(uniform_force=(1, 0, 0), x0=(np.zeros((2, 3)), np.zeros(2)))


def test_element_route_matches_tensor_route():
    """A BoxMesh flagged non-affine takes the element-assembly route a mapped (gear-pump) mesh uses;
    on the same box both routes must give the same solution."""
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class ElementRouteBox(BoxMesh):
        @property
        def is_affine_uniform(self):
            return False

    args = ((1.0, 0.8, 1.2), (4, 3, 4), (True, False, False))
    f = lambda x: np.stack([1 + np.sin(3 * x[:, 1]), np.cos(2 * x[:, 0]) * x[:, 2], x[:, 0] * x[:, 1]], 1)
    a = StokesSolver(BoxMesh(*args), 0.9, tol=1e-10).solve(body_force=f)
    s = StokesSolver(ElementRouteBox(*args), 0.9, tol=1e-10)
    b = s.solve(body_force=f)
    assert np.allclose(a.velocity, b.velocity, atol=1e-8 * np.abs(a.velocity).max())
    assert np.allclose(a.pressure, b.pressure, atol=1e-8 * np.abs(a.pressure).max())
    lo, hi = s.Mp_bounds          # estimated spectrum of D^-1 M_p brackets Wathen's [1/8, 27/8]
    assert lo <= 1 / 8 + 1e-3 and hi >= 27 / 8 * 0.9


def test_wall_velocity_couette_and_rigid_translation_exact():
    """Moving walls: plane Couette u = (U y, 0, 0) (periodic in x, data U y on every wall) and a closed
    box whose walls all translate at V (u = V) are both in the Q2 space, so the discrete solution
    is exact up to the solver tolerance."""
    U = 2.5
    m = BoxMesh((1.0, 1.0, 0.8), (3, 4, 3), periodic=(True, False, False))
    S = StokesSolver(m, 0.7, tol=1e-11)
    sol = S.solve(wall_velocity=lambda x: np.stack([U * x[:, 1], 0 * x[:, 0], 0 * x[:, 0]], 1))
    X = m.node_coordinates()
    assert np.abs(sol.velocity[:, 0] - U * X[:, 1]).max() < 1e-9 * U
    assert np.abs(sol.velocity[:, 1:]).max() < 1e-9 * U
    assert abs(sol.info["wall_flux"]) < 1e-12
    assert np.abs(sol.pressure).max() < 1e-8
    V = np.array([0.3, -1.0, 0.5])
    box = BoxMesh((1.0, 1.2, 1.0), (2, 3, 2))
    S2 = StokesSolver(box, 1.0, tol=1e-11)
    s2 = S2.solve(wall_velocity=np.broadcast_to(V, (box.n_nodes, 3)))
    assert np.allclose(s2.velocity, V, atol=1e-9)


def test_wall_velocity_net_outflow_is_reported():
    # g = (x, 0, 0) on the walls of the unit cube leaks: net outflow = int_{x=1} 1 dA = 1 m^3/s
    box = BoxMesh((1.0, 1.0, 1.0), (2, 2, 2))
    S = StokesSolver(box, 1.0)
    sol = S.solve(wall_velocity=lambda x: np.stack([x[:, 0], 0 * x[:, 0], 0 * x[:, 0]], 1))
    assert np.isclose(sol.info["wall_flux"], 1.0, rtol=1e-12)
    with pytest.raises(ValueError, match="no walls"):
        StokesSolver(BoxMesh((1, 1, 1), (2, 2, 2), periodic=(True, True, True)), 1.0).solve(
            wall_velocity=lambda x: x)
    with pytest.raises(ValueError, match="wall_velocity"):
        S.solve(wall_velocity=np.zeros((3, 3)))
