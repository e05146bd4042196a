"""Fit the O(Re_p) lift surfaces c_L, c_v(β, y, z) (writes ``inertial-lift`` artifacts, kind
``lift_surface``; the form is documented in :mod:`rom.inertia_lift`).

Least squares (unweighted: the lift crosses zero on every line, so relative weights would chase
the roots) in the coefficients of the tensor Chebyshev form with the square's symmetries built
in. Each record gives two rows, (s, t, c_y) and, by the diagonal symmetry, (t, s, c_z).
K-fold cross-validation over records (seeded folds) gives the hold-out errors recorded in the
artifact, for both coefficients (X = L, v):

    c_X_cv_rmse = sqrt(mean over held-out records of |Δc|²),  |Δc|² = Δc_y² + Δc_z²,
    c_X_cv_max  = the largest held-out |Δc|,   c_X_rms = sqrt(mean |c|²) of the data,

and the training RMS ``c_X_train_rmse``.
"""
import numpy as np

from rom.inertia_lift import KIND, LiftSurface

from .fit_migration import _design, _ridge


def _terms(degree_s, degree_t, degree_beta):
    return np.array([(i, j, k, 0) for i in range(1, degree_s + 1, 2)
                     for j in range(0, degree_t + 1, 2) for k in range(degree_beta + 1)], dtype=int)


def _rows(y, z, beta, cy, cz, log_beta_range):
    d = 0.5 * (1.0 - beta)
    s, t = y / d, z / d
    u = (2.0 * np.log(beta) - sum(log_beta_range)) / (log_beta_range[1] - log_beta_range[0])
    return (np.concatenate([s, t]), np.concatenate([t, s]), np.concatenate([u, u]),
            np.concatenate([cy, cz]))


class LiftSurfaceFit:
    """Least-squares lift surfaces; ``fit`` returns ``self``, learned state ends in ``_``.

    degree_s, degree_t : max Chebyshev degree in s (odd terms) and t (even terms).
    degree_beta : max degree in unit ln β (<= number of distinct β - 1).
    alpha : ridge parameter on column-normalised basis functions. cv_folds, seed : K-fold CV.
    """

    def __init__(self, degree_s=7, degree_t=6, degree_beta=2, alpha=1e-12, cv_folds=5, seed=0):
        self.degree_s, self.degree_t, self.degree_beta = degree_s, degree_t, degree_beta
        self.alpha, self.cv_folds, self.seed = alpha, cv_folds, seed

    def _solve(self, terms, idx, data, lbr):
        y, z, beta = data["y"][idx], data["z"][idx], data["beta"][idx]
        out = {}
        for X in ("L", "v"):
            s, t, u, c = _rows(y, z, beta, data[f"c_{X}_y"][idx], data[f"c_{X}_z"][idx], lbr)
            A = _design(terms, s, t, u, np.zeros_like(u))
            out[X] = _ridge(A, c, self.alpha)
        return out

    def fit(self, y, z, beta, c_L_y, c_L_z, c_v_y, c_v_z):
        data = {k: np.asarray(v, dtype=float).ravel() for k, v in
                dict(y=y, z=z, beta=beta, c_L_y=c_L_y, c_L_z=c_L_z, c_v_y=c_v_y, c_v_z=c_v_z).items()}
        n = data["y"].size
        if any(v.size != n for v in data.values()) or n == 0:
            raise ValueError("y, z, beta and the four coefficients must have one common length >= 1")
        if not all(np.all(np.isfinite(v)) for v in data.values()):
            raise ValueError("fit data must be finite")
        betas = np.unique(data["beta"])
        if self.degree_beta > betas.size - 1:
            raise ValueError(f"degree_beta = {self.degree_beta} needs at least "
                             f"{self.degree_beta + 1} distinct beta; the data has {betas.size}")
        lo, hi = float(np.log(betas.min())), float(np.log(betas.max()))
        if hi - lo < 1e-9:
            lo, hi = lo - 1.0, hi + 1.0
        self.log_beta_range_ = (lo, hi)
        self.beta_range_ = (float(betas.min()), float(betas.max()))
        d = 0.5 * (1.0 - data["beta"])
        self.position_max_ = float(np.max(np.maximum(np.abs(data["y"]), np.abs(data["z"])) / d))
        terms = _terms(self.degree_s, self.degree_t, self.degree_beta)
        if terms.shape[0] > 2 * n:
            raise ValueError(f"{terms.shape[0]} terms for {2 * n} rows: lower the degrees")
        self.terms_ = terms[:, :3]
        all_idx = np.arange(n)
        self.coef_ = self._solve(terms, all_idx, data, self.log_beta_range_)
        model = self.model_()
        self.errors_ = {}
        folds = np.array_split(np.random.default_rng(self.seed).permutation(n), self.cv_folds)
        held = {X: np.zeros(n) for X in ("L", "v")}
        for f in folds:
            train = np.setdiff1d(all_idx, f)
            c = self._solve(terms, train, data, self.log_beta_range_)
            m = LiftSurface(self.terms_, c["L"], c["v"], self.log_beta_range_)
            for X, ev in (("L", m.force_coefficient), ("v", m.velocity_coefficient)):
                cy, cz = ev(data["y"][f], data["z"][f], data["beta"][f])
                held[X][f] = np.hypot(cy - data[f"c_{X}_y"][f], cz - data[f"c_{X}_z"][f])
        for X, ev in (("L", model.force_coefficient), ("v", model.velocity_coefficient)):
            cy, cz = ev(data["y"], data["z"], data["beta"])
            train = np.hypot(cy - data[f"c_{X}_y"], cz - data[f"c_{X}_z"])
            self.errors_[f"c_{X}_cv_rmse"] = float(np.sqrt(np.mean(held[X] ** 2)))
            self.errors_[f"c_{X}_cv_max"] = float(held[X].max())
            self.errors_[f"c_{X}_train_rmse"] = float(np.sqrt(np.mean(train ** 2)))
            self.errors_[f"c_{X}_rms"] = float(np.sqrt(np.mean(data[f"c_{X}_y"] ** 2
                                                               + data[f"c_{X}_z"] ** 2)))
        self.errors_["n_samples"] = float(n)
        return self

    def model_(self):
        return LiftSurface(self.terms_, self.coef_["L"], self.coef_["v"], self.log_beta_range_)


def records_to_arrays(records):
    """Records (params beta, y, z; outputs c_L_*, c_v_*) -> arrays, sorted by (beta, y, z) so the
    folds depend on the points only."""
    keys = ("c_L_y", "c_L_z", "c_v_y", "c_v_z")
    cols = {k: [] for k in ("beta", "y", "z") + keys}
    for r in sorted(records, key=lambda r: tuple(float(r.params[k]) for k in ("beta", "y", "z"))):
        for k in ("beta", "y", "z"):
            cols[k].append(float(r.params[k]))
        for k in keys:
            if k not in r.outputs:
                raise ValueError(f"record {r.key} lacks output {k!r}")
            cols[k].append(float(r.outputs[k]))
    return {k: np.array(v) for k, v in cols.items()}


def fit_campaign(records, out, spec, **hyper):
    """Registry fitter: campaign records -> ``inertial-lift`` artifact in ``out``; its path."""
    from .artifact_writer import write_artifact
    from .campaign import records_hash, records_model

    model, version = records_model(records)
    a = records_to_arrays(records)
    fit = LiftSurfaceFit(**hyper.get("surface", {})).fit(
        a["y"], a["z"], a["beta"], a["c_L_y"], a["c_L_z"], a["c_v_y"], a["c_v_z"])
    c = fit.coef_
    params = {"log_beta_range": list(fit.log_beta_range_),
              "degrees": {"s": fit.degree_s, "t": fit.degree_t, "beta": fit.degree_beta}}
    domain = {"beta": {"lo": fit.beta_range_[0], "hi": fit.beta_range_[1], "log": True},
              "position": {"lo": 0.0, "hi": fit.position_max_,
                           "units": "fraction of (1 - beta)/2"}}
    return write_artifact(out, name=spec.artifact_name, kind=KIND, model=model,
                          model_version=version, domain=domain,
                          arrays={"terms": fit.terms_, "coef_L": c["L"], "coef_v": c["v"]},
                          fit_errors=fit.errors_, campaign_hash=records_hash(records),
                          params=params)


def surrogate(artifact, params):
    """Registry surrogate evaluator: params (beta, y, z) -> c_L_y, c_L_z, c_v_y, c_v_z."""
    from rom.inertia_lift import lift_coefficients

    r = lift_coefficients(params["y"], params["z"], params["beta"], artifact=artifact)
    return {k: float(r[k]) for k in ("c_L_y", "c_L_z", "c_v_y", "c_v_z")}
