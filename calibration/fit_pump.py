"""Pump correlations Q/(a³ω) = f(W/a) (and efficiency, force coefficients), per design.

:class:`PumpCorrelationFit`: each output is a Chebyshev polynomial of degree ``degree`` in
x̂ = unit(ln(W/a)) over the data's range, fitted by least squares; leave-one-out
cross-validation records, per output, the RMS and max of |Δ| / max|y| (errors relative to the
output's scale, so that a curve crossing zero does not blow the metric up). The
efficiency-optimal width is the maximiser of the fitted efficiency on a fine grid of the range
(refined by a parabola through the best three nodes); ``optimum_at_boundary_`` flags an
optimum on the edge of the data (then it is only a bound).
"""
import numpy as np

from rom.numerics import cheb_vander, to_unit
from rom.pump import KIND, optimum_from_coef


class PumpCorrelationFit:
    """Estimator: outputs y_k(W/a) as Chebyshev polynomials in unit ln(W/a)."""

    def __init__(self, degree=3, efficiency_key="efficiency"):
        self.degree = degree
        self.efficiency_key = efficiency_key

    def fit(self, width_over_a, **outputs):
        x = np.asarray(width_over_a, dtype=float).ravel()
        if not isinstance(self.degree, (int, np.integer)) or self.degree < 0:
            raise ValueError(f"degree = {self.degree!r} must be an integer >= 0")
        if np.any(~(x > 0)) or not np.all(np.isfinite(x)):
            raise ValueError("width_over_a must be positive and finite")
        if len(np.unique(x)) < self.degree + 2:
            raise ValueError(f"{len(np.unique(x))} distinct widths for degree {self.degree}: "
                             f"need at least degree + 2 for leave-one-out errors")
        if not outputs:
            raise ValueError("give at least one output array, e.g. Q_over_a3omega=...")
        self.log_x_range_ = (float(np.log(x.min())), float(np.log(x.max())))
        V = cheb_vander(to_unit(np.log(x), *self.log_x_range_), self.degree)
        pinv = np.linalg.pinv(V)
        H = V @ pinv
        h = np.diag(H)
        self.coef_, self.cv_errors_ = {}, {}
        for name, y in outputs.items():
            y = np.asarray(y, dtype=float).ravel()
            if y.size != x.size or not np.all(np.isfinite(y)):
                raise ValueError(f"output {name!r} must be finite, one value per width")
            c = pinv @ y
            loo = (y - V @ c) / np.clip(1.0 - h, 1e-12, None)
            scale = max(float(np.max(np.abs(y))), 1e-300)
            self.coef_[name] = c
            self.cv_errors_[f"{name}_loo_rms_rel"] = float(np.sqrt(np.mean(loo ** 2)) / scale)
            self.cv_errors_[f"{name}_loo_max_rel"] = float(np.max(np.abs(loo)) / scale)
            self.cv_errors_[f"{name}_scale"] = scale  # the errors above are relative to it
        self.x_range_ = (float(x.min()), float(x.max()))
        if self.efficiency_key in self.coef_:
            xo, eo, edge = optimum_from_coef(self.coef_[self.efficiency_key], self.log_x_range_)
            self.optimal_width_over_a_, self.optimal_efficiency_ = xo, eo
            self.optimum_at_boundary_ = edge
        return self

    def predict(self, width_over_a, name):
        V = cheb_vander(to_unit(np.log(np.asarray(width_over_a, float)), *self.log_x_range_),
                        self.degree)
        return V @ self.coef_[name]

    def to_arrays(self):
        return {f"coef_{k}": v for k, v in self.coef_.items()}

    def artifact_params(self, **fixed):
        out = {"log_x_range": list(self.log_x_range_), "outputs": sorted(self.coef_),
               "degree": self.degree, "efficiency_key": self.efficiency_key,
               "fixed_geometry": fixed,
               "form": "y = sum_k c_k T_k(unit(ln(W/a)))"}
        if hasattr(self, "optimal_width_over_a_"):
            out.update(optimal_width_over_a=self.optimal_width_over_a_,
                       optimal_efficiency=self.optimal_efficiency_,
                       optimum_at_boundary=self.optimum_at_boundary_)
        return out


def write_pump_artifact(path, fit, *, name, model, model_version, campaign_hash, design,
                        fixed_geometry=None, extra=None):
    """Write a ``pump_correlation`` artifact (``fixed_geometry``: e.g. {"height_over_a": 4})."""
    from .artifact_writer import write_artifact

    params = fit.artifact_params(**(fixed_geometry or {}))
    params["design"] = design
    return write_artifact(
        path, name=name, kind=KIND, model=model, model_version=model_version,
        domain={"width_over_a": {"lo": fit.x_range_[0], "hi": fit.x_range_[1], "log": True}},
        arrays=fit.to_arrays(), fit_errors=fit.cv_errors_, campaign_hash=campaign_hash,
        params=params, extra=extra)


def fit_campaign(records, out, spec, **hyper):
    """Registry fitter: records with param ``width_over_a`` and scalar outputs -> artifact.

    ``hyper``: ``degree``, ``outputs`` (names to fit; default every numeric output),
    ``design``, ``fixed_geometry``.
    """
    from .campaign import records_hash, records_model

    model, version = records_model(records)
    x = np.array([float(r.params["width_over_a"]) for r in records])
    names = hyper.get("outputs") or sorted(
        k for k, v in records[0].outputs.items() if isinstance(v, (int, float)))
    ys = {k: np.array([float(r.outputs[k]) for r in records]) for k in names}
    fit = PumpCorrelationFit(degree=hyper.get("degree", 3)).fit(x, **ys)
    return write_pump_artifact(out, fit, name=spec.artifact_name, model=model,
                               model_version=version,
                               campaign_hash=records_hash(records),
                               design=hyper.get("design", spec.artifact_name),
                               fixed_geometry=hyper.get("fixed_geometry"))


def surrogate(artifact, params):
    """Registry surrogate evaluator: params (width_over_a) -> every fitted output."""
    from rom.numerics import check_domain
    from rom.pump import evaluate_output

    x = float(params["width_over_a"])
    check_domain(artifact, {"width_over_a": x}, False)
    return {k: float(evaluate_output(artifact, k, x)) for k in artifact.params["outputs"]}
