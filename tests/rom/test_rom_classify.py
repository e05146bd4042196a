"""rom.classify (the beater mill's grade-efficiency surrogate, numpy only) on the shipped
artifact: the law, the anchors against the full model's own (fullmodels.machines.mill.study),
the domain checks and the fan-law inversion."""
import math

import numpy as np
import pytest

import rom.classify as C
from rom.artifact import default_artifact
from rom.errors import ExtrapolationWarning, OutOfDomain


@pytest.fixture(scope="module")
def art():
    return default_artifact("mill", kind=C.KIND)


def test_the_law_crosses_one_half_at_d50_and_its_sharpness():
    """T(d50) = 1/2, T(d50 3^(1/m)) = 3/4 (so d25/d75 = 3^(-2/m)); no overflow at m = 25 far
    from the cut."""
    assert C.coarse_fraction(50e-6, 50e-6, 7.0) == pytest.approx(0.5)
    assert C.coarse_fraction(50e-6 * 3 ** (1 / 7), 50e-6, 7.0) == pytest.approx(0.75)
    assert C.kappa(7.0) == pytest.approx(3 ** (-2 / 7))
    T = C.coarse_fraction(np.array([1e-7, 1e-2]), 50e-6, 25.0)
    assert T[0] == pytest.approx(0.0, abs=1e-60) and T[1] == pytest.approx(1.0)


@pytest.mark.parametrize("air_flow", [3.0, 5.0, 8.0])
def test_anchors_are_the_full_models(art, air_flow):
    """Up-flow, equilibrium orbit (Barth 1956) and gravity elutriation (seed drag law, eq. 8)
    computed in rom from the artifact's geometry equal fullmodels.machines.mill.study's to 1e-9
    (the elutriation size to the bisection's 1e-9)."""
    from fullmodels.machines.mill import study as S
    from fullmodels.machines.mill.airflow import MillAirFlow

    flow = MillAirFlow(air_flow=air_flow)
    a = C.anchors(air_flow, artifact=art)
    d, r, ur, ut = S.equilibrium_orbit_d50(flow)
    assert (a.equilibrium_orbit_d50_m, a.classifier_radius_m) == (pytest.approx(d, rel=1e-12),
                                                                  r)
    assert a.classifier_radial_velocity_m_per_s == pytest.approx(ur, rel=1e-12)
    assert a.classifier_swirl_velocity_m_per_s == pytest.approx(ut, rel=1e-12)
    assert a.upflow_velocity_m_per_s == pytest.approx(flow.duct_velocity, rel=1e-12)
    assert a.elutriation_d50_m == pytest.approx(S.elutriation_d50(flow.duct_velocity), rel=1e-9)
    assert C.elutriation_d50(0.3, 1550.0, 1.204, 1.81e-5) == pytest.approx(
        S.elutriation_d50(0.3), rel=1e-9)


def test_default_operating_point_passes_the_fines_and_holds_the_coarse(art):
    """At 1000 rpm and 5 m^3/s: 1 um passes, 100 um does not (the passed fraction falls by at
    least 0.3 from 1 to 100 um, seed fig. 7's trend); d50 within a factor 2 of the equilibrium
    orbit (Barth 1956) and m inside its bounds."""
    a = C.grade_efficiency(1000.0, artifact=art)
    assert a.passed_fraction[0] - a.passed_fraction[2] >= 0.3
    assert a.passed_fraction[0] > 0.99 and a.passed_fraction[2] < 0.01
    orbit = C.anchors(5.0, artifact=art).equilibrium_orbit_d50_m
    assert 0.5 < a.d50_m / orbit < 2.0
    lo, hi = art.params["m_bounds"]
    assert lo <= a.sharpness_exponent <= hi and a.sharpness == pytest.approx(
        C.kappa(a.sharpness_exponent))
    assert a.uncertainty_rel == art.fit_errors["d50_loo_rms_rel"] > 0


def test_outside_the_domain_and_other_densities_refuse_unless_extrapolating(art):
    with pytest.raises(OutOfDomain, match="rotor_speed_rpm"):
        C.grade_efficiency(1500.0, artifact=art)
    with pytest.raises(OutOfDomain, match="air_flow"):
        C.grade_efficiency(1000.0, 10.0, artifact=art)
    with pytest.raises(OutOfDomain, match="1550"):
        C.grade_efficiency(1000.0, density=2500.0, artifact=art)
    with pytest.warns(ExtrapolationWarning):
        a = C.grade_efficiency(1000.0, density=2500.0, artifact=art, extrapolate=True)
    b = C.grade_efficiency(1000.0, artifact=art)
    assert a.d50_m / b.d50_m == pytest.approx(math.sqrt((1550 - 1.204) / (2500 - 1.204)))


def test_fan_law_inversion_returns_speeds_of_the_target(art):
    """Along Q = 5 m^3/s x N/1000 rpm, a d50 between the path's extremes is met at speeds whose
    d50 is the target (to 1e-9); one outside them has no root."""
    roots, (lo, hi) = C.speed_for_d50(1e-5, 5.0, artifact=art)
    assert roots == [] and lo < hi
    target = math.sqrt(lo * hi)
    roots, _ = C.speed_for_d50(target, 5.0, artifact=art)
    assert roots
    for n in roots:
        a = C.grade_efficiency(n, float(C.fan_law_air_flow(n, 5.0)), artifact=art)
        assert a.d50_m == pytest.approx(target, rel=1e-9)
