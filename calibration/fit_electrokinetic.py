"""Exit-position surrogate of the electrokinetic sorter: a Gaussian process (scikit-learn).

:class:`ExitPositionFit` regresses exit / w on the dimensionless groups of
:mod:`rom.electrokinetic` (ln(eps E^2/G), E r_p/(zeta_p - zeta_w), r1/w, r_p/w), mapped to the
unit box of the calibrated domain, with scikit-learn's ``GaussianProcessRegressor`` (constant x
anisotropic RBF kernel plus white noise: the noise absorbs the full model's mesh-to-mesh and step
scatter, ~1 um, instead of fitting it). The artifact stores the training inputs, the dual
coefficients and the Cholesky factor, so :mod:`rom.electrokinetic` predicts the mean and the
predictive standard deviation with numpy alone. Leave-one-out errors use the closed form for a
GP with fixed hyper-parameters, r_i = [K^-1 y]_i / [K^-1]_ii (Rasmussen & Williams 2006, eq. 5.12),
in metres: the exit position crosses the dividing line, so errors are absolute, not relative.
"""
import numpy as np

from rom.electrokinetic import KIND, WIDTH, gp_predict, groups

FEATURES = ("ln_maxwell_over_modulus", "dep_over_electrophoresis", "r1_over_w", "rp_over_w")


def feature_rows(params, constants):
    """Rows of the dimensionless groups for SI parameter dicts (the campaign's points)."""
    return np.array([groups(constants, p["shear_modulus"], p["field"], p["r1"],
                            p["particle_radius"]) for p in params], dtype=float)


class ExitPositionFit:
    """Estimator: exit / w = GP(unit(features)). Hyper-parameters: ``restarts`` of the marginal
    likelihood optimiser, ``seed``."""

    def __init__(self, restarts=8, seed=0):
        self.restarts = restarts
        self.seed = seed

    def fit(self, x, y, lo, hi):
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

        x, y = np.asarray(x, float), np.asarray(y, float).ravel()
        if len(y) < 6 or x.shape != (len(y), len(FEATURES)):
            raise ValueError(f"need >= 6 points with {len(FEATURES)} features, got {x.shape}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            raise ValueError("features and exit positions must be finite")
        self.lo_, self.hi_ = np.asarray(lo, float), np.asarray(hi, float)
        u = (x - self.lo_) / (self.hi_ - self.lo_)
        kernel = (ConstantKernel(1.0, (1e-3, 1e3)) * RBF(np.ones(len(FEATURES)), (0.05, 50.0))
                  + WhiteKernel(1e-3, (1e-8, 1e-1)))
        gp = GaussianProcessRegressor(kernel, normalize_y=True, n_restarts_optimizer=self.restarts,
                                      random_state=self.seed).fit(u, y)
        k = gp.kernel_
        self.amplitude_ = float(k.k1.k1.constant_value)
        self.length_scales_ = np.atleast_1d(k.k1.k2.length_scale).astype(float)
        self.noise_ = float(k.k2.noise_level)
        self.y_mean_, self.y_std_ = float(gp._y_train_mean), float(gp._y_train_std)
        self.train_x_, self.alpha_, self.cholesky_ = u, np.asarray(gp.alpha_).ravel(), gp.L_
        # closed-form leave-one-out residuals (normalised units) -> metres
        Kinv = np.linalg.inv(self.cholesky_ @ self.cholesky_.T)
        loo = self.alpha_ / np.diag(Kinv) * self.y_std_ * WIDTH
        loo_std = np.sqrt(1.0 / np.diag(Kinv)) * self.y_std_ * WIDTH
        self.loo_residual_m_ = loo
        self.cv_errors_ = {
            "exit_loo_rms_m": float(np.sqrt(np.mean(loo ** 2))),
            "exit_loo_max_m": float(np.max(np.abs(loo))),
            "exit_loo_within_2sigma": float(np.mean(np.abs(loo) <= 2 * loo_std)),
            "noise_std_m": float(np.sqrt(self.noise_) * self.y_std_ * WIDTH),
        }
        return self

    def predict(self, x):
        u = (np.atleast_2d(x) - self.lo_) / (self.hi_ - self.lo_)
        return gp_predict(u, self.train_x_, self.length_scales_, self.amplitude_, self.alpha_,
                          self.y_mean_, self.y_std_)[0]


def fit_campaign(records, out, spec, **hyper):
    """Registry fitter: records (SI params via the campaign's adapter, ``exit_position_m``) ->
    the ``electrokinetic`` artifact."""
    from .artifact_writer import write_artifact
    from .campaign import records_hash, records_model

    constants = hyper["constants"]
    model, version = records_model(records)
    params = [spec.adapter.to_model(r.params) for r in records]
    x = feature_rows(params, constants)
    y = np.array([float(r.outputs["exit_position_m"]) for r in records]) / WIDTH
    box = feature_rows([spec.adapter.to_model(c) for c in hyper["corners"]], constants)
    fit = ExitPositionFit(hyper.get("restarts", 8), hyper.get("seed", 0)).fit(
        x, y, box.min(axis=0), box.max(axis=0))
    domain = {d.name: {"lo": d.lo, "hi": d.hi, "units": d.units, "log": d.log}
              for d in spec.domain.dims}
    return write_artifact(
        out, name=spec.artifact_name, kind=KIND, model=model, model_version=version,
        domain=domain, campaign_hash=records_hash(records), fit_errors=fit.cv_errors_,
        arrays={"train_x": fit.train_x_, "alpha": fit.alpha_, "cholesky": fit.cholesky_},
        params={"features": list(FEATURES), "feature_lo": fit.lo_.tolist(),
                "feature_hi": fit.hi_.tolist(), "length_scales": fit.length_scales_.tolist(),
                "amplitude": fit.amplitude_, "noise": fit.noise_, "y_mean": fit.y_mean_,
                "y_std": fit.y_std_, "output": "exit_position_m / w", "width_m": WIDTH,
                **constants, "fixed": hyper.get("fixed", {}),
                "form": "GP: constant x anisotropic RBF + white noise on the unit feature box"})


def surrogate(artifact, params):
    """Registry surrogate evaluator: campaign point -> exit position (m) and its uncertainty."""
    from rom.electrokinetic import exit_position

    a = exit_position(params["shear_modulus"], params["field"], params["r1"],
                      params["particle_radius"], artifact)
    return {"exit_position_m": a.exit_position_m, "uncertainty_m": a.uncertainty_m}
