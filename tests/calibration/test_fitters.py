"""Fitters on synthetic data from known analytic surfaces/curves (checks of the fitters)."""
import numpy as np
import pytest

from calibration.fit_migration import FocusTableFit, MigrationSurfaceFit, migration_plan
from calibration.fit_power_law import PowerLawFit
from calibration.fit_pump import PumpCorrelationFit
from calibration.toy_models import analytic_pump_curves
from rom.migration import available_distance, focusing_quadrature


def _pure_power_field(y, z, beta, ca):
    """v_y = -2 β³ Ca_e sin(πs/2)(1 + 0.3 t²) with s = y/d, t = z/d: exactly the fitted form
    with p = 3, q = 1 and no parameter correction."""
    d = available_distance(beta)
    return -2.0 * beta ** 3 * ca * np.sin(0.5 * np.pi * y / d) * (1 + 0.3 * (z / d) ** 2)


def _samples(n, seed=0, field=_pure_power_field):
    rng = np.random.default_rng(seed)
    b = np.exp(rng.uniform(np.log(0.1), np.log(0.3), n))
    c = np.exp(rng.uniform(np.log(1e-3), np.log(0.1), n))
    d = available_distance(b)
    s = rng.uniform(0, 0.95, n)
    t = rng.uniform(0, 1, n) * s  # half-quadrant only
    y, z = s * d, t * d
    return y, z, b, c, field(y, z, b, c), field(z, y, b, c)


def test_recovers_power_law_exponents_and_surface():
    y, z, b, c, vy, vz = _samples(300)
    f = MigrationSurfaceFit(degree_s=9, degree_t=6, degree_params=0).fit(y, z, b, c, vy, vz)
    assert f.beta_exponent_ == pytest.approx(3.0, abs=2e-3)
    assert f.ca_exponent_ == pytest.approx(1.0, abs=1e-3)
    assert f.cv_errors_["surface_cv_nrmse"] < 1e-4
    # symmetry: trained on one eighth, right everywhere
    rng = np.random.default_rng(9)
    d = available_distance(0.2)
    Y, Z = rng.uniform(-0.9 * d, 0.9 * d, (2, 100))
    py, pz = f.predict(Y, Z, 0.2, 0.01)
    ey, ez = _pure_power_field(Y, Z, 0.2, 0.01), _pure_power_field(Z, Y, 0.2, 0.01)
    scale = np.max(np.abs(ey))
    assert np.max(np.abs(py - ey)) < 1e-4 * scale
    assert np.max(np.abs(pz - ez)) < 1e-4 * scale


def _plan_samples(field=_pure_power_field, n_positions=16):
    """Campaign-shaped data: a (β, Ca_e) grid times Sobol' positions plus diagonal points."""
    pts = migration_plan([0.1, 0.15, 0.2, 0.3], [1e-3, 3e-3, 1e-2, 3e-2, 1e-1], n_positions)
    y, z, b, c = (np.array([p[k] for p in pts]) for k in ("y", "z", "beta", "ca"))
    return y, z, b, c, field(y, z, b, c), field(z, y, b, c)


def test_fixed_exponents_are_kept():
    y, z, b, c, vy, vz = _plan_samples()
    f = MigrationSurfaceFit(beta_exponent=2.0, ca_exponent=1.0).fit(y, z, b, c, vy, vz)
    assert (f.beta_exponent_, f.ca_exponent_) == (2.0, 1.0)
    # the polynomial in ln(beta) absorbs the missing beta^1 only approximately
    exact = MigrationSurfaceFit(beta_exponent=3.0, ca_exponent=1.0).fit(y, z, b, c, vy, vz)
    assert exact.cv_errors_["surface_cv_nrmse"] < 1e-3 < f.cv_errors_["surface_cv_nrmse"] < 0.2


def _wall_steep_field(y, z, beta, ca):
    """Near-wall growth a degree-5 polynomial cannot follow: v_y = -β³ Ca_e (s + 30 s⁹)(1 + t²).
    Unweighted least squares spends the fit on the wall rows (|v| up to 30x the near-axis
    slope) and gets the near-axis slope, hence L_focus, wrong."""
    d = available_distance(beta)
    s, t = y / d, z / d
    return -beta ** 3 * ca * (s + 30 * s ** 9) * (1 + t ** 2)


def test_near_axis_slope_survives_a_steep_wall_region():
    y, z, b, c, vy, vz = _plan_samples(_wall_steep_field)
    f = MigrationSurfaceFit(degree_s=5, degree_t=4).fit(y, z, b, c, vy, vz)
    beta, ca = np.array([0.1, 0.2, 0.3]), np.array([1e-3, 1e-2, 0.1])
    r = 0.02 * available_distance(beta)
    slope_fit = f.predict(r, r, beta, ca)[0] / r
    slope_true = _wall_steep_field(r, r, beta, ca) / r
    assert np.max(np.abs(slope_fit / slope_true - 1)) < 0.1
    L_fit, _ = focusing_quadrature(f.model_().v_y, beta, ca)
    L_true, _ = focusing_quadrature(_wall_steep_field, beta, ca)
    assert np.max(np.abs(L_fit / L_true - 1)) < 0.1


def test_v_y_only_data():
    y, z, b, c, vy, _ = _samples(300)
    f = MigrationSurfaceFit(degree_params=0).fit(y, z, b, c, vy)
    assert f.cv_errors_["surface_cv_nrmse"] < 1e-3


def test_cross_validation_sees_noise():
    y, z, b, c, vy, vz = _samples(300)
    rng = np.random.default_rng(3)
    noisy = vy * (1 + 0.05 * rng.standard_normal(vy.size))
    f = MigrationSurfaceFit(degree_params=0).fit(y, z, b, c, noisy, vz)
    assert f.cv_errors_["surface_cv_rel_median"] > 0.01  # 5 % noise is visible in the CV error


@pytest.mark.parametrize("bad,msg", [
    (dict(degree_s=0), "degree_s"), (dict(cv_folds=1), "cv_folds"), (dict(alpha=-1), "alpha")])
def test_bad_hyperparameters(bad, msg):
    y, z, b, c, vy, vz = _samples(100)
    with pytest.raises(ValueError, match=msg):
        MigrationSurfaceFit(**bad).fit(y, z, b, c, vy, vz)


def test_bad_data():
    y, z, b, c, vy, vz = _samples(100)
    with pytest.raises(ValueError, match="available region"):
        MigrationSurfaceFit().fit(y + 0.5, z, b, c, vy, vz)
    with pytest.raises(ValueError, match="finite"):
        MigrationSurfaceFit().fit(y, z, b, c, vy * np.nan, vz)
    with pytest.raises(ValueError, match="basis functions"):
        MigrationSurfaceFit().fit(y[:10], z[:10], b[:10], c[:10], vy[:10], vz[:10])
    with pytest.raises(RuntimeError, match="not fitted"):
        MigrationSurfaceFit().predict(0.1, 0.1, 0.2, 0.01)


def test_focus_table_matches_quadrature():
    t = FocusTableFit(degree=4).fit(_pure_power_field, (0.1, 0.3), (1e-3, 0.1))
    assert t.max_rel_error_ < 1e-4
    L, T = t.predict(0.2, 0.01)
    Lq, Tq = focusing_quadrature(_pure_power_field, 0.2, 0.01)
    assert L == pytest.approx(Lq, rel=1e-4) and T == pytest.approx(Tq, rel=1e-4)


def test_focus_table_refuses_non_focusing_surface():
    def away(y, z, beta, ca):
        return 0.1 * y + 0 * beta

    with pytest.raises(ValueError, match="does not bring a particle to the centre"):
        FocusTableFit().fit(away, (0.1, 0.3), (1e-3, 0.1))


def test_power_law_exact_and_intervals():
    b = np.repeat([0.1, 0.2, 0.3], 3)
    c = np.tile([1e-3, 1e-2, 1e-1], 3)
    L = 0.29 / (b ** 3 * c)
    f = PowerLawFit().fit(b, c, L)
    assert (f.C_, f.p_, f.q_) == pytest.approx((0.29, 3.0, 1.0), rel=1e-9)
    rng = np.random.default_rng(0)
    hits = {"C": 0, "p": 0, "q": 0}
    trials = 200
    for _ in range(trials):
        noisy = L * np.exp(0.05 * rng.standard_normal(L.size))
        g = PowerLawFit(confidence=0.95).fit(b, c, noisy)
        hits["C"] += g.ci_["C"][0] <= 0.29 <= g.ci_["C"][1]
        hits["p"] += g.ci_["p"][0] <= 3.0 <= g.ci_["p"][1]
        hits["q"] += g.ci_["q"][0] <= 1.0 <= g.ci_["q"][1]
    for k, v in hits.items():  # nominal 95 % coverage (binomial sd ~1.5 %)
        assert 0.89 <= v / trials <= 0.995, (k, v)


def test_power_law_fixed_exponents_and_extra_terms():
    b = np.repeat([0.1, 0.2, 0.3], 3)
    c = np.tile([1e-3, 1e-2, 1e-1], 3)
    L = 0.5 / (b ** 2 * c) * np.exp(0.1 * np.log(b) ** 2)
    f = PowerLawFit(fixed_p=3, fixed_q=1).fit(b, c, L)
    assert f.names_ == ["lnC"] and f.residual_rel_rms_ > 0.1  # the wrong form shows
    g = PowerLawFit(extra_terms=("lnb2",)).fit(b, c, L)
    assert g.residual_rel_rms_ < 1e-10 and g.p_ == pytest.approx(2.0)
    with pytest.raises(ValueError, match="valid"):
        PowerLawFit(extra_terms=("x",)).fit(b, c, L)
    with pytest.raises(ValueError, match="positive"):
        PowerLawFit().fit(b, c, -L)


def test_pump_fit_and_optimum():
    x = np.geomspace(2, 14, 14)
    q, eff, force = analytic_pump_curves(x)
    f = PumpCorrelationFit(degree=6).fit(x, Q_over_a3omega=q, efficiency=eff,
                                         force_coefficient=force)
    xt = np.geomspace(2.1, 13, 50)
    qt, et, _ = analytic_pump_curves(xt)
    assert np.max(np.abs(f.predict(xt, "Q_over_a3omega") - qt)) / np.max(np.abs(qt)) \
        < 3 * f.cv_errors_["Q_over_a3omega_loo_max_rel"]
    assert f.optimal_width_over_a_ == pytest.approx(6.7, rel=0.02)
    assert not f.optimum_at_boundary_
    with pytest.raises(ValueError, match="degree"):
        PumpCorrelationFit(degree=20).fit(x, Q_over_a3omega=q)


def test_records_state_one_interior_viscosity_ratio():
    """The artifact records the particle of its records (``params.interior_viscosity_ratio``):
    a point's parameter, else its output, else 1 (records from before the parameter); a mix of
    particles is refused."""
    from calibration.campaign import Record
    from calibration.fit_migration import records_viscosity_ratio

    legacy = Record("a", {"beta": 0.3}, {"v_y": 0.0})
    zero = Record("b", {"beta": 0.3, "interior_viscosity_ratio": 0.0}, {"v_y": 0.0})
    out_zero = Record("c", {"beta": 0.3}, {"v_y": 0.0, "interior_viscosity_ratio": 0.0})
    assert records_viscosity_ratio([legacy, legacy]) == 1.0
    assert records_viscosity_ratio([zero, out_zero]) == 0.0
    with pytest.raises(ValueError, match="mix interior viscosity ratios"):
        records_viscosity_ratio([legacy, zero])
