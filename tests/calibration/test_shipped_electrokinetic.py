"""The shipped electrokinetic surrogate against fresh full-model runs (validation step).

At held-out Latin-hypercube points of the calibrated box the surrogate's exit position must agree
with the full model (`fullmodels.electrokinetic`, the same resolution as the campaign) within
max(2 x its stated uncertainty, 2 um) — the acceptance rule of the sorter's surrogate
(docs/electrokinetic.md, "Surrogate"). Two points: each is a soft-particle trajectory (one to three
minutes on one core)."""
import pytest

from fullmodels.electrokinetic.meshing import gmsh_available

pytestmark = pytest.mark.skipif(not gmsh_available(), reason="gmsh (optional extra) not importable")


@pytest.mark.validation
def test_surrogate_matches_fresh_full_model_runs():
    from calibration import registry
    from rom.artifact import default_artifact
    from rom.electrokinetic import exit_position

    art = default_artifact("electrokinetic", kind="electrokinetic_exit")
    report = registry.validate("electrokinetic", art, holdout=2, seed=0, workers=2)
    for row in report["points"]:
        p = row["parameters"]
        s = exit_position(p["shear_modulus"], p["field"], p["r1"], p["particle_radius"], art)
        full = row["full"]["exit_position_m"]
        assert abs(s.exit_position_m - full) <= max(2 * s.uncertainty_m, 2e-6), (p, full, s)
