"""The spiral-pump impact fit (weighted least squares of ln y in the log inputs) and its numpy
evaluator (rom.impacts), on synthetic records of a known law: the full model costs ~30 CPU s a
point, so these test the machinery, not the physics (the shipped artifact against fresh full-model
runs: tests/rom/test_impacts_validation.py, validation step)."""
import math

import numpy as np
import pytest

from calibration import registry
from calibration.campaign import Record
from calibration.fit_spiral_pump import TERMS, fit_campaign, weighted_fit
from calibration.plans import latin_hypercube, sobol
from rom.impacts import SURFACE_KINDS

SPEC = registry.get("spiral-pump")
N = 40


def law(p, kind):
    """A stand-in inside the fit's form: rates quadratic in ln d, power laws in the others."""
    ld = math.log(p["particle_diameter"] / 1e-3)
    k = SURFACE_KINDS.index(kind)
    rate = (5.0 + 3 * k) * math.exp(-0.4 * ld * ld) * (p["speed"] / 50.0) ** 1.5 \
        * (p["density"] / 1400.0) ** 0.5 / (p["flow_rate"] * 120.0) ** 0.7
    vn = (0.3 + k) * (p["speed"] / 50.0) * (p["particle_diameter"] / 1e-3) ** 0.2
    e = 1e-6 * (1 + k) * (p["particle_diameter"] / 1e-3) ** 3
    return rate, vn, e


def records(points, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    meta = {"model": "spiral-pump", "model_version": "test"}
    out = []
    for i, p in enumerate(points):
        o = {}
        for kind in SURFACE_KINDS:
            rate, vn, e = law(p, kind)
            f = math.exp(noise * rng.standard_normal())
            c = int(round(rate * f * N))
            o.update({f"impacts_per_particle_{kind}": c / N,
                      f"impacts_per_particle_{kind}_stderr": 0.1 * c / N,
                      f"normal_speed_{kind}_m_per_s": vn * f, f"impacts_{kind}": c,
                      f"erosion_finnie_{kind}_J": e * f * c / N})
        out.append(Record(key=f"k{i}", params={**p, "particles": N, "seed": i}, outputs=o,
                          meta=meta))
    return out


@pytest.fixture(scope="module")
def artifact(tmp_path_factory):
    from rom.artifact import load_artifact

    out = tmp_path_factory.mktemp("sp")
    path = fit_campaign(records(SPEC.plans["default"].points(), noise=0.02), out, SPEC,
                        **SPEC.fit_hyper)
    return load_artifact(path, kind="spiral_pump_impacts")


def test_weighted_fit_leave_one_out_equals_explicit_refits():
    """The hat-matrix leave-one-out residual e_i/(1 - h_ii) of a weighted least-squares fit equals
    the residual of the refit without point i (exact identity; round-off tolerance)."""
    rng = np.random.default_rng(2)
    X = np.column_stack([np.ones(12), rng.uniform(-1, 1, (12, 2))])
    y, w = rng.standard_normal(12), rng.uniform(0.5, 2.0, 12)
    _, loo = weighted_fit(X, y, w)
    for i in range(12):
        keep = np.arange(12) != i
        c, _ = weighted_fit(X[keep], y[keep], w[keep])
        assert loo[i] == pytest.approx(y[i] - X[i] @ c, abs=1e-10)


def test_surrogate_recovers_the_law_at_fresh_points(artifact):
    """Fresh points of the box: impacts per particle within 6 % (2 % noise, the counts' rounding
    at 40 particles), normal speed and erosion per particle within 6 %; the leave-one-out errors
    in the artifact are of the noise's size."""
    from rom.impacts import impacts

    for p in latin_hypercube(SPEC.domain, 10, seed=4):
        got = {s.kind: s for s in impacts(p["particle_diameter"], p["density"], p["speed"],
                                          p["flow_rate"], artifact)}
        for kind in SURFACE_KINDS:
            rate, vn, e = law(p, kind)
            s = got[kind]
            assert s.impacts_per_particle == pytest.approx(rate, rel=0.06), kind
            assert s.normal_speed_m_per_s == pytest.approx(vn, rel=0.06), kind
            assert s.erosion_finnie_J_per_particle == pytest.approx(rate * e, rel=0.1), kind
            assert 0 < s.uncertainty_rel < 0.1 and 0 < s.normal_speed_uncertainty_rel < 0.1
    assert artifact.arrays["terms"].tolist() == TERMS.tolist()
    assert artifact.params["particles"] == N
    assert 0 < artifact.fit_errors["guide/impacts_per_particle_loo_rms_log"] < 0.06


def test_points_with_few_impacts_leave_the_speed_fit(tmp_path):
    """A surface kind with fewer than 3 impacts at a point has no mean speed there: that point
    leaves the speed and erosion fits (and with too few points left only the constant is fitted)."""
    from rom.artifact import load_artifact

    recs = records(sobol(SPEC.domain, 16, seed=2))
    for r in recs[:12]:
        r.outputs.update({"impacts_hub": 1, "impacts_per_particle_hub": 1 / N,
                          "normal_speed_hub_m_per_s": None})
    art = load_artifact(fit_campaign(recs, tmp_path, SPEC, **SPEC.fit_hyper))
    assert art.fit_errors["hub/normal_speed_m_per_s_points"] == 4.0
    row = art.arrays["coef"][art.params["outputs"].index("hub/normal_speed_m_per_s")]
    assert np.all(row[1:] == 0.0) and row[0] != 0.0
    assert art.fit_errors["hub/impacts_per_particle_points"] == 16.0


def test_out_of_box_is_refused_unless_extrapolating(artifact):
    from rom.errors import ExtrapolationWarning, OutOfDomain
    from rom.impacts import impacts

    with pytest.raises(OutOfDomain, match="particle_diameter"):
        impacts(3e-3, 1400.0, 50.0, 30 / 3600, artifact)
    with pytest.warns(ExtrapolationWarning):
        impacts(3e-3, 1400.0, 50.0, 30 / 3600, artifact, extrapolate=True)


def test_the_schema_refuses_coefficients_that_do_not_match_the_terms(artifact, tmp_path):
    from calibration.artifact_writer import write_artifact
    from rom.errors import ArtifactError

    m = artifact.meta
    kw = dict(name="spiral-pump", kind=m["kind"], model=m["model"],
              model_version=m["model_version"], domain=m["domain"], fit_errors=m["fit_errors"],
              campaign_hash=m["campaign_hash"], params=m["params"])
    coef = np.asarray(artifact.arrays["coef"])
    with pytest.raises(ArtifactError, match="terms but"):
        write_artifact(tmp_path, arrays={"terms": artifact.arrays["terms"],
                                         "coef": coef[:, :-1]}, **kw)
    with pytest.raises(ArtifactError, match="one output per row"):
        write_artifact(tmp_path, arrays={"terms": artifact.arrays["terms"], "coef": coef[:-1]},
                       **kw)
