"""The shipped grade-efficiency surrogate of the beater mill against fresh full-model runs
(validation step).

At two held-out Latin-hypercube operating points of the calibrated box (800-1250 rpm, 3-8 m^3/s;
`registry.validate("mill", ...)`, the campaign's sizes, particles and seed) the surrogate's d50
must agree with the full model's (`fullmodels.machines.mill`, first pass <= 5 s) within 2 x its
stated relative uncertainty (the fit's leave-one-out RMS error, a one-sigma figure), and its
passed fraction at the campaign's sizes may differ from the tracked one only at the sizes next to
the cut (|difference| > 0.5 at most at the one or two sizes bracketing d50). About a minute per
point on one core, longer on a loaded machine."""
import numpy as np
import pytest


@pytest.mark.validation
def test_surrogate_matches_fresh_full_model_runs(tmp_path):
    from calibration import registry
    from calibration.campaign import load_records
    from rom.artifact import default_artifact
    from rom.classify import KIND, grade_efficiency

    art = default_artifact("mill", kind=KIND)
    report = registry.validate("mill", art, holdout=2, seed=0, out=tmp_path, workers=2)
    records = {tuple(sorted(r.params.items())): r for r in load_records(tmp_path)}
    for row in report["points"]:
        p = row["parameters"]
        s = grade_efficiency(p["rotor_speed_rpm"], p["air_flow"], artifact=art,
                             sizes=art.params["sizes_m"])
        full = row["full"]["d50_m"]
        assert abs(s.d50_m / full - 1.0) <= 2 * s.uncertainty_rel, (p, full, s.d50_m)
        rec = records[tuple(sorted(p.items()))]
        miss = np.abs(s.passed_fraction - rec.arrays["passed_fraction"]) > 0.5
        assert miss.sum() <= 2, (p, s.passed_fraction, rec.arrays["passed_fraction"])
