"""The grade-efficiency fit (calibration.fit_grade_efficiency) on synthetic counts drawn from a
known law T(d) = 1/(1 + (d50/d)^m): it recovers the law's coefficients, a sharp step's cut lies
in its bracket with m at its bound, and the leave-one-out errors see a point the form cannot
follow."""
import math

import numpy as np
import pytest

from calibration.fit_grade_efficiency import M_BOUNDS, GradeEfficiencyFit, binomial_sd, fit_curve
from rom.classify import coarse_fraction, d50_features, kappa

SIZES = np.geomspace(1e-6, 3e-4, 24)
Q = np.repeat([3.0, 4.0, 5.0, 6.5, 8.0], 3)
N = np.tile([800.0, 1000.0, 1250.0], 5)
A = np.array([math.log(50e-6), -0.2, -0.3, 0.1])        # ln d50 coefficients [1, x, x^2, y]


def _counts(d50, m, n, rng):
    return rng.binomial(n, 1.0 - coarse_fraction(SIZES, d50, m))


def test_recovers_a_known_law_from_binomial_counts():
    """400 particles per size, m = 4: the ln d50 coefficients within 3 of their standard errors
    (or 0.02), m within 0.5, and the leave-one-out error below 3 %."""
    rng = np.random.default_rng(7)
    d50 = np.exp(d50_features(Q, N, 5.0, 1000.0) @ A)
    passed = np.array([_counts(d, 4.0, 400, rng) for d in d50])
    fit = GradeEfficiencyFit().fit(Q, N, np.tile(SIZES, (len(Q), 1)), passed, np.full(len(Q), 400))
    se = np.sqrt(np.diag(fit.d50_cov_))
    assert np.all(np.abs(fit.d50_coef_ - A) <= np.maximum(3 * se, 0.02)), (fit.d50_coef_, se)
    assert fit.m_coef_[0] == pytest.approx(4.0, abs=0.5)
    assert abs(fit.m_coef_[1]) < 0.5 and abs(fit.m_coef_[2]) < 0.5
    assert fit.fit_errors_["d50_loo_rms_rel"] < 0.03
    a3, a3_se = fit.speed_exponent
    assert abs(a3 - 0.1) <= max(3 * a3_se, 0.02)


def test_a_sharp_step_puts_d50_in_its_bracket_and_m_at_its_bound():
    """Every particle passes below 60 um and none above 65 um (the model's cut): the fitted d50
    lies between 60 and 65 um, m is at the upper bound, and the sd of ln d50 is at least the
    bracket's resolution (half its log-width over sqrt 3)."""
    d = np.array([10, 30, 50, 55, 60, 65, 70, 100, 300]) * 1e-6
    passed = np.where(d <= 60e-6, 16, 0)
    ln_d50, m, sd = fit_curve(d, passed, 16)
    assert 60e-6 < math.exp(ln_d50) < 65e-6
    assert m == pytest.approx(M_BOUNDS[1])
    assert sd >= math.log(65 / 60) / 2 / math.sqrt(3)
    assert kappa(M_BOUNDS[1]) == pytest.approx(3 ** (-2 / 25))


def test_binomial_errors_are_finite_at_zero_and_all():
    sd = binomial_sd(np.array([0, 8, 16]), 16)
    assert np.all(sd > 0) and sd[1] == pytest.approx(math.sqrt(0.5 * 0.5 / 16), rel=1e-12)


def test_leave_one_out_sees_a_point_off_the_form():
    """One operating point's d50 moved by 30 %: its leave-one-out error exceeds 20 %."""
    rng = np.random.default_rng(3)
    d50 = np.exp(d50_features(Q, N, 5.0, 1000.0) @ A)
    d50[7] *= 1.3
    passed = np.array([_counts(d, 6.0, 400, rng) for d in d50])
    fit = GradeEfficiencyFit().fit(Q, N, np.tile(SIZES, (len(Q), 1)), passed, np.full(len(Q), 400))
    assert fit.fit_errors_["d50_loo_max_rel"] > 0.2
