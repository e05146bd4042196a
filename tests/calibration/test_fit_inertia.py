"""The lift-surface fit (calibration.fit_inertia) and its numpy evaluator (rom.inertia_lift) on a
synthetic stand-in for the full model (which takes 1-50 s a point): a smooth lift with the
square's symmetries, odd in y, even in z, c_z(y, z) = c_y(z, y), is recovered between the training
points, the evaluator keeps the symmetries exactly, the hold-out errors land in the artifact,
and the campaign's plans nest (the quick plan's points are among the default's)."""
import numpy as np
import pytest

from calibration import registry
from calibration.campaign import Record
from calibration.campaign_inertia import holdout_points, lift_plan
from calibration.fit_inertia import fit_campaign

SPEC = registry.get("inertial-lift")


def synthetic(beta, y, z):
    """c_y: zero on the axis, a root near 0.6 of the available distance, a polynomial in ln β as the fit is."""
    d = 0.5 * (1.0 - beta)
    s, t = y / d, z / d
    cy = s * (1.0 - (s / 0.6) ** 2) * (3.0 + 0.5 * np.log(beta)) * (1.0 - 0.3 * t ** 2)
    return cy


def records(points):
    meta = {"model": "inertial-lift", "model_version": "test"}
    out = []
    for i, p in enumerate(points):
        cy, cz = synthetic(p["beta"], p["y"], p["z"]), synthetic(p["beta"], p["z"], p["y"])
        out.append(Record(key=f"k{i}", params=p, meta=meta,
                          outputs={"c_L_y": cy, "c_L_z": cz, "c_v_y": 0.5 * cy, "c_v_z": 0.5 * cz}))
    return out


@pytest.fixture(scope="module")
def artifact(tmp_path_factory):
    from rom.artifact import load_artifact

    out = tmp_path_factory.mktemp("lift")
    path = fit_campaign(records(lift_plan((0.15, 0.2, 0.3), 16, (0.3, 0.6, 0.9))), out, SPEC,
                        surface={"degree_s": 5, "degree_t": 4, "degree_beta": 2})
    return load_artifact(path, kind="lift_surface")


def test_surface_recovers_the_stand_in_and_its_symmetries(artifact):
    from rom.inertia_lift import lift_coefficients

    fresh = holdout_points(20, seed=3)
    b = np.array([p["beta"] for p in fresh])
    y = np.array([p["y"] for p in fresh])
    z = np.array([p["z"] for p in fresh])
    r = lift_coefficients(y, z, b, artifact=artifact)
    # the stand-in is a polynomial of the fitted degrees: recovered to round-off
    np.testing.assert_allclose(r["c_L_y"], synthetic(b, y, z), atol=1e-8)
    np.testing.assert_allclose(r["c_v_z"], 0.5 * synthetic(b, z, y), atol=1e-8)
    m = lift_coefficients(-y, z, b, artifact=artifact)
    np.testing.assert_array_equal(m["c_L_y"], -r["c_L_y"])            # odd in y
    np.testing.assert_array_equal(m["c_L_z"], r["c_L_z"])             # even in y
    sw = lift_coefficients(z, y, b, artifact=artifact)
    np.testing.assert_allclose(sw["c_L_y"], r["c_L_z"], rtol=0, atol=1e-14)   # y <-> z
    fe = artifact.fit_errors
    assert fe["c_L_cv_rmse"] < 1e-6 and fe["c_L_rms"] > 1 and fe["n_samples"] == 3 * 22


def test_domain_is_enforced(artifact):
    from rom.errors import OutOfDomain
    from rom.inertia_lift import lift_coefficients

    with pytest.raises(OutOfDomain, match="beta = 0.1 outside"):
        lift_coefficients(0.1, 0.0, 0.1, artifact=artifact)
    with pytest.raises(OutOfDomain, match="position"):
        lift_coefficients(0.95 * 0.4, 0.0, 0.2, artifact=artifact)
    with pytest.raises(ValueError, match="within"):
        lift_coefficients(0.45, 0.0, 0.2, artifact=artifact)


def test_cross_validation_sees_a_too_rough_stand_in(tmp_path):
    """Noise the surface cannot follow shows up in the held-out error, not the training error."""
    from rom.artifact import load_artifact

    rec = records(lift_plan((0.15, 0.2, 0.3), 16, (0.3, 0.6, 0.9)))
    rng = np.random.default_rng(0)
    for r in rec:
        r.outputs["c_L_y"] += 0.1 * rng.standard_normal()
    art = load_artifact(fit_campaign(rec, tmp_path, SPEC, surface={"degree_s": 5, "degree_t": 4,
                                                                  "degree_beta": 2}))
    fe = art.fit_errors
    assert 0.1 < fe["c_L_cv_rmse"] < 1.0 and fe["c_L_train_rmse"] < fe["c_L_cv_rmse"]


def test_quick_plan_is_inside_the_default_plan():
    quick = registry.build_campaign(SPEC, "quick")
    default = registry.build_campaign(SPEC, "default")
    assert set(quick.keys()) <= set(default.keys())
    for p in default.points:
        d = 0.5 * (1.0 - p["beta"])
        assert 0.0 <= p["z"] <= p["y"] + 1e-15 and p["y"] <= 0.9 * d + 1e-12


def test_schema_refuses_terms_without_the_symmetry(tmp_path):
    from calibration.artifact_writer import write_artifact
    from rom.errors import ArtifactError

    with pytest.raises(ArtifactError, match="odd in s"):
        write_artifact(tmp_path, name="x", kind="lift_surface", model="m", model_version="1",
                       domain={"beta": {"lo": 0.15, "hi": 0.3}, "position": {"lo": 0, "hi": 0.9}},
                       arrays={"terms": np.array([[2, 0, 0]]), "coef_L": np.ones(1),
                               "coef_v": np.ones(1)},
                       fit_errors={}, campaign_hash="h", params={"log_beta_range": [-2.0, -1.0]})
