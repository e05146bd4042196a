"""Grade-efficiency law of the beater mill fitted to its campaign records (the law, its form and
its bounds: :mod:`rom.classify`).

Two stages:

1. Per operating point, (ln d50, m) by weighted least squares of the coarse fraction
   T_i = 1 - k_i/n at each size d_i against T(d) = 1/(1 + (d50/d)^m) (scipy ``least_squares``,
   m bounded to ``M_BOUNDS``), each residual divided by its binomial standard error
   sqrt(p(1 - p)/n), with p shrunk to (k + 1/2)/(n + 1) so that a count of 0 or n (every size
   away from the model's sharp cut) keeps a finite weight. The standard deviation of ln d50 is
   the least-squares one, sqrt((J^T J)^-1), combined with the resolution of the size grid (the
   bracket of sizes round d50, half its log-width over sqrt 3: a sharp step is located only
   within its bracket).
2. Over the operating points, ln d50 linear in [1, x, x^2, y] (weighted by those standard
   deviations) and m linear in [1, x, y] (unweighted), x = ln(Q/5 m^3/s), y = ln(N/1000 rpm);
   leave-one-out errors from the hat matrix (e_i/(1 - h_ii)), as relative errors of d50.

The fitted speed exponent a3 = d ln d50/d ln N (at fixed air flow) and its standard error are
reported in the artifact's params (``speed_exponent``, ``speed_exponent_se``).
"""
import math

import numpy as np

from rom.classify import KIND, coarse_fraction, d50_features, m_features

M_BOUNDS = (1.0, 25.0)
Q_REF, N_REF = 5.0, 1000.0


def binomial_sd(passed, n):
    """sqrt(p(1 - p)/n) with p = (k + 1/2)/(n + 1) (module docstring)."""
    p = (np.asarray(passed, float) + 0.5) / (np.asarray(n, float) + 1.0)
    return np.sqrt(p * (1.0 - p) / n)


def fit_curve(d, passed, n, m_bounds=M_BOUNDS):
    """(ln d50, m, sd of ln d50) of one curve: counts ``passed`` of ``n`` at sizes ``d``."""
    from scipy.optimize import least_squares

    d, passed = np.asarray(d, float), np.asarray(passed, float)
    T = 1.0 - passed / n
    sd = binomial_sd(passed, n)
    ld = np.log(d)

    def resid(theta):
        return (coarse_fraction(d, math.exp(theta[0]), theta[1]) - T) / sd

    # start at the crossing of 0.5 (or the middle of the sizes) with several slopes: the cost of
    # a step-like curve has flat stretches in ln d50
    cross = np.flatnonzero((T[:-1] < 0.5) & (T[1:] >= 0.5))
    l0 = 0.5 * (ld[cross[0]] + ld[cross[0] + 1]) if len(cross) else 0.5 * (ld[0] + ld[-1])
    best = None
    for m0 in (2.0, 8.0, m_bounds[1]):
        r = least_squares(resid, [l0, min(max(m0, m_bounds[0]), m_bounds[1])],
                          bounds=([ld[0], m_bounds[0]], [ld[-1], m_bounds[1]]), x_scale=[0.1, 1.0])
        if best is None or r.cost < best.cost:
            best = r
    ln_d50, m = float(best.x[0]), float(best.x[1])
    J = best.jac[:, :1]                               # the sd of ln d50 at the fitted m
    var_ls = float(1.0 / max(J[:, 0] @ J[:, 0], 1e-300))
    k = int(np.clip(np.searchsorted(ld, ln_d50), 1, len(ld) - 1))
    grid = (ld[k] - ld[k - 1]) / 2.0 / math.sqrt(3.0)
    return ln_d50, m, math.sqrt(var_ls + grid * grid)


class GradeEfficiencyFit:
    """Estimator: per-point curves, then ln d50 and m over (air flow, speed) (module docstring)."""

    def __init__(self, m_bounds=M_BOUNDS, q_ref=Q_REF, n_ref=N_REF):
        self.m_bounds, self.q_ref, self.n_ref = tuple(m_bounds), q_ref, n_ref

    def fit(self, air_flow, speed_rpm, sizes, passed, particles):
        """``sizes`` (P, S) [m], ``passed`` (P, S) counts of ``particles`` per size (P,)."""
        Q, N = np.asarray(air_flow, float), np.asarray(speed_rpm, float)
        if len(Q) < 6:
            raise ValueError(f"{len(Q)} operating points: need >= 6 for the 4 + 3 coefficients "
                             f"and leave-one-out errors")
        curves = np.array([fit_curve(d, k, n, self.m_bounds)
                           for d, k, n in zip(sizes, passed, particles)])
        self.ln_d50_, self.m_, self.ln_d50_sd_ = curves.T
        X = d50_features(Q, N, self.q_ref, self.n_ref)
        w = 1.0 / self.ln_d50_sd_
        Xw, yw = X * w[:, None], self.ln_d50_ * w
        self.d50_coef_, *_ = np.linalg.lstsq(Xw, yw, rcond=None)
        cov = np.linalg.inv(Xw.T @ Xw)
        resid = self.ln_d50_ - X @ self.d50_coef_
        dof = len(Q) - X.shape[1]
        chi2 = float(((resid * w) ** 2).sum()) / max(dof, 1)
        h = np.einsum("ij,jk,ik->i", Xw, cov, Xw)
        loo = resid / np.clip(1.0 - h, 1e-12, None)
        # the coefficient covariance scaled by the residual scatter when it exceeds the weights'
        self.d50_cov_ = cov * max(chi2, 1.0)
        M = m_features(Q, N, self.q_ref, self.n_ref)
        self.m_coef_, *_ = np.linalg.lstsq(M, self.m_, rcond=None)
        self.air_flow_, self.speed_rpm_ = Q, N
        self.loo_ln_ = loo
        self.fit_errors_ = {
            "d50_loo_rms_rel": float(np.sqrt(np.mean(np.expm1(loo) ** 2))),
            "d50_loo_max_rel": float(np.max(np.abs(np.expm1(loo)))),
            "d50_residual_rms_rel": float(np.sqrt(np.mean(np.expm1(resid) ** 2))),
            "d50_point_sd_rms_rel": float(np.sqrt(np.mean(self.ln_d50_sd_ ** 2))),
            "m_residual_rms": float(np.sqrt(np.mean((self.m_ - M @ self.m_coef_) ** 2))),
        }
        return self

    @property
    def speed_exponent(self):
        return float(self.d50_coef_[3]), float(math.sqrt(self.d50_cov_[3, 3]))


def _plain(v):
    return [float(x) for x in v]


def fit_campaign(records, out, spec, **hyper):
    """Registry fitter: records (``rotor_speed_rpm``, ``air_flow``; counts per size) -> the
    ``mill`` artifact (kind ``grade_efficiency``)."""
    from fullmodels.machines.mill.airflow import AIR_DENSITY, AIR_VISCOSITY, MillAirFlow
    from fullmodels.machines.mill.campaign_point import DEFAULTS

    from .artifact_writer import write_artifact
    from .campaign import records_hash, records_model

    model, version = records_model(records)
    recs = sorted(records, key=lambda r: (r.params["air_flow"], r.params["rotor_speed_rpm"]))
    Q = np.array([float(r.params["air_flow"]) for r in recs])
    N = np.array([float(r.params["rotor_speed_rpm"]) for r in recs])
    sizes = np.array([r.arrays["diameters_m"] for r in recs])
    passed = np.array([r.arrays["passed"] for r in recs])
    n = np.array([int(r.outputs["particles"]) for r in recs])
    fit = GradeEfficiencyFit(hyper.get("m_bounds", M_BOUNDS)).fit(Q, N, sizes, passed, n)
    model_params = [spec.adapter.to_model(r.params) for r in recs]
    flow = MillAirFlow()
    g = flow.geometry
    a3, a3_se = fit.speed_exponent
    domain = {d.name: {"lo": d.lo, "hi": d.hi, "units": d.units, "log": d.log}
              for d in spec.domain.dims}
    return write_artifact(
        out, name=spec.artifact_name, kind=KIND, model=model, model_version=version,
        domain=domain, campaign_hash=records_hash(records), fit_errors=fit.fit_errors_,
        arrays={"d50_coef": fit.d50_coef_, "m_coef": fit.m_coef_,
                "point_air_flow": Q, "point_speed_rpm": N, "point_d50_m": np.exp(fit.ln_d50_),
                "point_ln_d50_sd": fit.ln_d50_sd_, "point_m": fit.m_,
                "point_loo_rel": np.expm1(fit.loo_ln_)},
        params={"q_ref": fit.q_ref, "n_ref": fit.n_ref, "m_bounds": list(fit.m_bounds),
                "speed_exponent": a3, "speed_exponent_se": a3_se,
                "default_air_flow": flow.air_flow,
                "density": float(model_params[0].get("density", DEFAULTS["density"])),
                "air_density": AIR_DENSITY, "air_viscosity": AIR_VISCOSITY,
                "passage_width_m": g.width, "duct_area_m2": g.duct_area,
                "outlet_radius_m": g.outlet_radius, "flap_angle_deg": flow.flap_angle,
                "sizes_m": _plain(model_params[0]["sizes"]),
                "particles": int(model_params[0]["particles"]),
                "seed": int(model_params[0]["seed"]), "t_limit_s": model_params[0]["t_limit"],
                "form": "T(d) = 1/(1 + (d50/d)^m); ln d50 = a . [1, x, x^2, y], "
                        "m = clip(b . [1, x, y], m_bounds); x = ln(Q/q_ref), y = ln(N/n_ref)"})


def surrogate(artifact, params):
    """Registry surrogate evaluator: campaign point -> d50 (m), its uncertainty and sharpness."""
    from rom.classify import grade_efficiency

    a = grade_efficiency(params["rotor_speed_rpm"], params["air_flow"], artifact=artifact)
    return {"d50_m": a.d50_m, "uncertainty_rel": a.uncertainty_rel, "sharpness": a.sharpness}
