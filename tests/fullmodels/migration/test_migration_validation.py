"""Slow checks of the migration model with the FEM wall correction (pytest -m validation).

Numbers reported in docs/migration.md come from these functions (and bench/migration.py)."""
import math

import pytest

from fullmodels.migration import migration as mig

pytestmark = pytest.mark.validation


def _radial(r):
    return (r["v_y"] * r["y"] + r["v_z"] * r["z"]) / math.hypot(r["y"], r["z"])


def test_walls_migration_points_towards_the_centreline_everywhere():
    """Seed 003 §4.1 (Fig. 3): in a Newtonian liquid the centreline is the only attractor, from every
    start in the quadrant. 6 points of the quadrant at beta = 0.3, Ca = 0.1."""
    for y, z in [(0.3, 0.05), (0.05, 0.3), (0.3, 0.3), (0.15, 0.25), (0.1, 0.02), (0.25, 0.15)]:
        r = mig.quasi_steady_velocity(0.3, 0.1, y, z)
        assert _radial(r) < 0 and abs(_radial(r)) > 3 * r["v_error"], r


def test_walls_faster_at_larger_beta_larger_ca_and_nearer_the_wall():
    """Seed 003 §4.1: migration is faster for larger beta, larger Ca_e and closer to the wall."""
    d = mig.available_distance(0.3)
    ref = mig.quasi_steady_velocity(0.3, 0.1, 0.5 * d, 0.5 * d)
    near = mig.quasi_steady_velocity(0.3, 0.1, 0.8 * d, 0.8 * d)
    small_ca = mig.quasi_steady_velocity(0.3, 0.02, 0.5 * d, 0.5 * d)
    small_beta = mig.quasi_steady_velocity(0.15, 0.1, 0.5 * d, 0.5 * d)
    assert abs(_radial(near)) > abs(_radial(ref)) > abs(_radial(small_ca))
    assert abs(_radial(ref)) > abs(_radial(small_beta))


def test_rigid_limit_and_ca_exponent():
    """Rigid limit: a rigid sphere does not migrate in Stokes flow (seed 003 §4.1; reversibility):
    |v(Ca_e = 1e-4)| < 2% of |v(Ca_e = 0.1)| at the same point (issue 4). Also q in v ~ Ca^q
    between Ca 1e-3 and 1e-2: small-deformation theory (deformation ~ Ca, drift linear in the
    deformation, e.g. Chan & Leal 1979 for drops) gives q = 1; tolerance 0.1."""
    v = {}
    for ca in (1e-4, 1e-3, 1e-2, 0.1):
        r = mig.quasi_steady_velocity(0.3, ca, 0.2, 0.1)
        v[ca] = math.hypot(r["v_y"], r["v_z"])
    print("speed by Ca", v)
    assert v[1e-4] < 0.02 * v[0.1]
    q = math.log(v[1e-2] / v[1e-3]) / math.log(10.0)
    print(f"q = {q:.3f}")
    assert q == pytest.approx(1.0, abs=0.1)


def test_convergence_under_particle_and_fem_refinement():
    """Convergence of v at one point (issue 4): particle mesh 305 -> 598 -> 1035 nodes, FEM
    h = H/8 -> H/12, box 2H -> 4H, dt (and lag) halved: each within 5% of the calibration setting."""
    base = mig.quasi_steady_velocity(0.3, 0.1, 0.2, 0.1)
    vb = math.hypot(base["v_y"], base["v_z"])
    for kw in (dict(resolution="medium"), dict(resolution="fine"), dict(walls="medium"),
               dict(walls="long"), dict(dt=0.01)):
        r = mig.quasi_steady_velocity(0.3, 0.1, 0.2, 0.1, **kw)
        dv = math.hypot(r["v_y"] - base["v_y"], r["v_z"] - base["v_z"])
        print(kw, r["v_y"], r["v_z"], dv / vb)
        assert dv < 0.05 * vb, kw


@pytest.mark.parametrize("beta,ca", [(0.3, 0.1), (0.1, 0.1), (0.3, 0.01), (0.1, 0.01)])
def test_focusing_length_against_seed003_eq15(beta, ca):
    """L_focus from our quasi-steady diagonal trajectory (90% -> 1% of the available distance) next
    to seed 003 eq. 15, L_focus ~ 0.29/(beta^3 Ca_e) (a two-parameter fit to the seed's purely
    elastic particles; ours is Kelvin-Voigt with interior viscosity = fluid's). Not tuned.
    Measured (docs/migration.md): ratios 0.74, 0.32, 0.65, 0.27 for the four cases: the Ca
    dependence agrees (L ~ Ca^-0.93), the beta dependence is weaker (beta^-2.2): an explained gap
    (curvature-driven migration ~ beta^2 dominates near the axis at beta = 0.1). Tolerance:
    within a factor 4 (order of magnitude of the design law), plus the quadrature error < 3%."""
    r = mig.focusing_length(beta, ca)
    law = 0.29 / (beta**3 * ca)
    print(f"beta={beta} Ca={ca}: L_focus = {r['L_focus_over_H']:.4g} +- {r['L_focus_error']:.2g}, "
          f"law {law:.4g}, ratio {r['L_focus_over_H'] / law:.3f}")
    assert 0.25 < r["L_focus_over_H"] / law < 4.0
    assert r["L_focus_error"] < 0.03 * r["L_focus_over_H"]
