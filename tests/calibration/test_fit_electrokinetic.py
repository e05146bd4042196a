"""The electrokinetic exit-position fit (scikit-learn GP) and its numpy evaluator (rom).

A synthetic smooth "exit position" over the campaign's domain stands in for the full model (which
takes minutes a point): the fitted artifact must reproduce it between the training points, its
numpy prediction must equal scikit-learn's (mean and predictive std, the same kernel), and its
leave-one-out errors must match explicit refits without each point."""
import numpy as np
import pytest

from calibration import registry
from calibration.campaign import Record
from calibration.fit_electrokinetic import ExitPositionFit, feature_rows, fit_campaign
from calibration.plans import latin_hypercube, sobol

SPEC = registry.get("electrokinetic")


def synthetic_exit(p):
    """A smooth stand-in: rises with the field and the particle radius, falls with softness."""
    ca = 7.08e-10 * p["field"] ** 2 / p["shear_modulus"]
    return (60e-6 + 20e-6 * (p["field"] - 30e3) / 20e3 - 80e-6 * ca
            + 30e-6 * (p["r1"] - 60e-6) / 30e-6 + 0.5 * (p["particle_radius"] - 10e-6))


def records(points, noise=0.0, seed=0):
    rng = np.random.default_rng(seed)
    meta = {"model": "electrokinetic", "model_version": "test"}
    return [Record(key=f"k{i}", params=p,
                   outputs={"exit_position_m": synthetic_exit(p) + noise * rng.standard_normal()},
                   meta=meta) for i, p in enumerate(points)]


@pytest.fixture(scope="module")
def artifact(tmp_path_factory):
    from rom.artifact import load_artifact

    out = tmp_path_factory.mktemp("ek")
    path = fit_campaign(records(sobol(SPEC.domain, 48, seed=1), noise=0.3e-6), out, SPEC,
                        **{**SPEC.fit_hyper, "restarts": 2})
    return load_artifact(path, kind="electrokinetic_exit")


def test_surrogate_reproduces_the_function_at_fresh_points(artifact):
    import rom

    fresh = latin_hypercube(SPEC.domain, 20, seed=7)
    err = [rom.exit_position(p["shear_modulus"], p["field"], p["r1"], p["particle_radius"],
                             artifact).exit_position_m - synthetic_exit(p) for p in fresh]
    # the stand-in varies by ~60 um over the box; a GP of 48 points recovers it to ~1 um
    assert np.sqrt(np.mean(np.square(err))) < 1.5e-6
    assert artifact.fit_errors["exit_loo_rms_m"] < 2e-6
    assert artifact.fit_errors["noise_std_m"] == pytest.approx(0.3e-6, rel=0.6)


def test_numpy_prediction_equals_scikit_learn(artifact):
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    from rom.electrokinetic import WIDTH, predict

    p = artifact.params
    kernel = (ConstantKernel(p["amplitude"]) * RBF(p["length_scales"]) + WhiteKernel(p["noise"]))
    X = artifact.arrays["train_x"]
    # the training targets, recovered from the dual coefficients: y = K alpha (normalised units)
    L = artifact.arrays["cholesky"]
    y = (L @ L.T @ artifact.arrays["alpha"]) * p["y_std"] + p["y_mean"]
    gp = GaussianProcessRegressor(kernel, optimizer=None, normalize_y=True).fit(X, y)
    pts = latin_hypercube(SPEC.domain, 5, seed=3)
    params = [SPEC.adapter.to_model(q) for q in pts]
    x = feature_rows(params, p)
    mean, std = predict(artifact, x)
    u = (x - np.array(p["feature_lo"])) / (np.array(p["feature_hi"]) - np.array(p["feature_lo"]))
    m_ref, s_ref = gp.predict(u, return_std=True)
    assert np.allclose(mean, m_ref, rtol=1e-9, atol=1e-12)
    assert np.allclose(std, s_ref, rtol=1e-6)
    assert WIDTH == 200e-6


def test_leave_one_out_residuals_equal_explicit_refits():
    rng = np.random.default_rng(0)
    x = rng.uniform(size=(15, 4))
    y = np.sin(3 * x[:, 0]) + x[:, 1] ** 2 + 0.01 * rng.standard_normal(15)
    fit = ExitPositionFit(restarts=0).fit(x, y, np.zeros(4), np.ones(4))
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

    for i in (0, 7):
        keep = np.arange(15) != i
        # explicit refit without point i at the same hyper-parameters (and the same y scaling
        # of the full fit, as the closed form assumes)
        k = (ConstantKernel(fit.amplitude_, "fixed") * RBF(fit.length_scales_, "fixed")
             + WhiteKernel(fit.noise_, "fixed"))
        yn = (y - fit.y_mean_) / fit.y_std_
        gp = GaussianProcessRegressor(k, optimizer=None).fit(x[keep], yn[keep])
        explicit = (yn[i] - gp.predict(x[i:i + 1])[0]) * fit.y_std_ * 200e-6
        assert fit.loo_residual_m_[i] == pytest.approx(explicit, rel=1e-6)


def test_outside_the_calibrated_box_is_refused(artifact):
    import rom

    with pytest.raises(rom.OutOfDomain, match="shear_modulus"):
        rom.exit_position(5.0, 30e3, 60e-6, 10e-6, artifact)
    with pytest.warns(rom.ExtrapolationWarning):
        rom.exit_position(5.0, 30e3, 60e-6, 10e-6, artifact, extrapolate=True)


def test_separation_and_the_weakest_field(artifact):
    import rom
    from rom.electrokinetic import SortingAnswer

    line = 130e-6
    low, high = SortingAnswer(20.0, "lower", 100e-6, 1e-6, line), SortingAnswer(200.0, "upper", 150e-6, 1e-6, line)
    assert rom.separation([low]) == (None, None)
    assert rom.separation([low, high]) == (True, pytest.approx(20e-6))
    assert rom.separation([low, low]) == (False, 0.0)
    # the stand-in's exit rises with the field and falls with softness: a weakest field exists
    E = rom.weakest_separating_field([10.0, 500.0], 60e-6, 10e-6, artifact)
    assert E is None or 10e3 <= E <= 50e3
    if E is not None:
        ans = [rom.exit_position(G, E * 1.0001, 60e-6, 10e-6, artifact) for G in (10.0, 500.0)]
        assert rom.separation(ans)[0]
