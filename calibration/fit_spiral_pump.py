"""Impact surrogate of the spiral-vane pump: weighted least squares of ln y in the log inputs.

Form (:mod:`rom.impacts`): ln y = Σ_j c_j φ_j(u), u the inputs' logarithms mapped to [-1, 1] over
the calibrated box, φ = 1, u_d, u_d², u_ρ, u_n, u_Q (:data:`TERMS`). Per surface kind K three
outputs, each with weights from the records' own statistical errors:

- ln(impacts per particle + 0.5/N): weight 1/σ², σ = the standard error over the particles
  (at least 0.5/N) over (rate + 0.5/N), the delta method;
- ln(mean normal impact speed) and ln(mean Finnie indicator per impact): weight = the impacts
  behind the mean (the variance of a mean over c impacts, their relative spread taken as common);
  points with fewer than :data:`MIN_IMPACTS` impacts on K are left out (no mean worth fitting);
  with fewer points than terms + 2, only the constant is fitted (the hubs: a few impacts a run).

The hold-out error in the artifact (``fit_errors``): per output the leave-one-out residual of ln y
from the hat matrix of the weighted fit, e_i/(1 − h_ii), its RMS and largest value
(``<output>_loo_rms_log``, ``<output>_loo_max_log``), and the number of points fitted.
"""
import numpy as np

from rom.impacts import (INPUTS, KIND, QUANTITIES, SURFACE_KINDS, basis, log_unit,
                         output_name)

TERMS = np.array([[0, 0, 0, 0], [1, 0, 0, 0], [2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0],
                  [0, 0, 0, 1]], dtype=np.int64)
MIN_IMPACTS = 3


def weighted_fit(X, y, w):
    """Coefficients of the weighted least squares X c ≈ y (weights w) and the leave-one-out
    residuals e_i / (1 − h_ii) (h the weighted hat matrix's diagonal)."""
    sw = np.sqrt(w)
    A, b = X * sw[:, None], y * sw
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    Q, _ = np.linalg.qr(A)
    h = np.sum(Q * Q, axis=1)
    resid = y - X @ c
    return c, resid / np.maximum(1.0 - h, 1e-12)


def training_rows(records, kind, quantity):
    """(indices, ln y, weights) of the records usable for one output (module docstring)."""
    idx, y, w = [], [], []
    for i, r in enumerate(records):
        o = r.outputs
        n = float(r.params["particles"])
        if quantity == "impacts_per_particle":
            rate = float(o[f"impacts_per_particle_{kind}"])
            se = o[f"impacts_per_particle_{kind}_stderr"]
            se = max(0.5 / n, 0.0 if se is None else float(se))
            idx.append(i)
            y.append(np.log(rate + 0.5 / n))
            w.append(((rate + 0.5 / n) / se) ** 2)
            continue
        c = int(o[f"impacts_{kind}"])
        if c < MIN_IMPACTS:
            continue
        v = (float(o[f"normal_speed_{kind}_m_per_s"]) if quantity == "normal_speed_m_per_s"
             else float(o[f"erosion_finnie_{kind}_J"]) * n / c)
        if not v > 0:
            continue
        idx.append(i)
        y.append(np.log(v))
        w.append(float(c))
    return np.array(idx, dtype=int), np.array(y), np.array(w)


def fit_campaign(records, out, spec, **hyper):
    """Registry fitter: records of the ``spiral-pump`` campaign -> the ``spiral-pump`` artifact."""
    from .artifact_writer import write_artifact
    from .campaign import records_hash, records_model

    if len(records) < len(hyper.get("terms", TERMS)) + 2:
        raise ValueError(f"need >= {len(hyper.get('terms', TERMS)) + 2} records, got "
                         f"{len(records)}")
    particles = {int(r.params["particles"]) for r in records}
    if len(particles) != 1:
        raise ValueError(f"records of one particle count only, got {sorted(particles)}")
    model, version = records_model(records)
    domain = {d.name: {"lo": d.lo, "hi": d.hi, "units": d.units, "log": d.log}
              for d in spec.domain.dims}
    terms = np.asarray(hyper.get("terms", TERMS), dtype=np.int64)
    values = {k: [float(r.params[k]) for r in records] for k in INPUTS}
    X = basis(log_unit(values, domain), terms)
    names, coef, errors = [], [], {}
    for kind in SURFACE_KINDS:
        for q in QUANTITIES:
            idx, y, w = training_rows(records, kind, q)
            if len(idx) < 2:
                raise ValueError(f"{output_name(kind, q)}: {len(idx)} usable records")
            full = len(idx) >= len(terms) + 2
            cols = slice(None) if full else slice(0, 1)
            c, loo = weighted_fit(X[idx][:, cols], y, w)
            row = np.zeros(len(terms))
            row[cols] = c
            names.append(output_name(kind, q))
            coef.append(row)
            errors[f"{names[-1]}_loo_rms_log"] = float(np.sqrt(np.mean(loo ** 2)))
            errors[f"{names[-1]}_loo_max_log"] = float(np.max(np.abs(loo)))
            errors[f"{names[-1]}_points"] = float(len(idx))
    errors["impacts_loo_max_log"] = max(errors[f"{output_name(k, 'impacts_per_particle')}"
                                               f"_loo_max_log"] for k in ("impeller", "guide"))
    return write_artifact(
        out, name=spec.artifact_name, kind=KIND, model=model, model_version=version,
        domain=domain, campaign_hash=records_hash(records), fit_errors=errors,
        arrays={"terms": terms, "coef": np.array(coef)},
        params={"outputs": names, "particles": particles.pop(), "inputs": list(INPUTS),
                "min_impacts": MIN_IMPACTS, "fixed": hyper.get("fixed", {}),
                "form": "ln y = sum_j coef_j prod_i u_i^terms_ji, u = ln x mapped to [-1, 1] "
                        "over the domain; weighted least squares"})


def surrogate(artifact, params):
    """Registry surrogate evaluator: campaign point -> the compared outputs."""
    from rom.impacts import impacts

    out = {}
    for s in impacts(params["particle_diameter"], params["density"], params["speed"],
                     params["flow_rate"], artifact):
        out[f"impacts_per_particle_{s.kind}"] = s.impacts_per_particle
        out[f"normal_speed_{s.kind}_m_per_s"] = s.normal_speed_m_per_s
    return out
