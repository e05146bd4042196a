"""The shipped inertial-lift surface against the full model's own equilibria (surrogate check,
not a validation against an outside reference: that is test_inertia_duct_validation.py).

The duct study (docs/inertia.md, "Square duct"; `duct_equilibria`, root searches on node planes,
independent of the campaign's points) found the face-centred equilibrium at y = 0.2989 / 0.2895 H
and the diagonal one at r = 0.2454 / 0.2351 H for a/H = 0.075 / 0.1 (β = 0.15 / 0.2) at the same
resolutions as the campaign (20 / 16 cells per side). The fitted c_L surface must put its roots
there within 3e-3 H (a tenth of the distance between face and diagonal roots), with the face
point stable across its line and the diagonal point pushed off its line (a saddle), as the
study found. Tolerances stated a priori; measured: 0.2993 / 0.2897 and 0.2457 / 0.2353 H."""
import numpy as np
import pytest

STUDY = {0.15: (0.2989, 0.2454), 0.2: (0.2895, 0.2351)}


@pytest.fixture(scope="module")
def surface():
    from rom.artifact import default_artifact
    from rom.inertia_lift import lift_surface

    return lift_surface(default_artifact("inertial-lift", kind="lift_surface"))


@pytest.mark.parametrize("beta", sorted(STUDY))
def test_roots_of_the_surface_are_the_full_model_equilibria(surface, beta):
    from rom.attractors import _roots

    d = 0.5 * (1 - beta)
    face = _roots(lambda x: surface.force_coefficient(x, np.zeros_like(x), beta)[0], 1e-3 * d,
                  0.9 * d)
    diag = _roots(lambda x: surface.force_coefficient(x, x, beta)[0], 1e-3 * d, 0.9 * d)
    assert len(face) == 1 and len(diag) == 1, (face, diag)
    assert face[0] == pytest.approx(STUDY[beta][0], abs=3e-3)
    assert diag[0] == pytest.approx(STUDY[beta][1], abs=3e-3)
    h = 1e-3
    across_face = surface.force_coefficient(np.array([face[0]]), np.array([h]), beta)[1][0]
    cy, cz = surface.force_coefficient(np.array([diag[0] + h]), np.array([diag[0] - h]), beta)
    assert across_face < 0 and cy[0] - cz[0] > 0      # face: back to its line; diagonal: off it


def test_hold_out_errors_are_in_the_artifact():
    from rom.artifact import default_artifact

    fe = default_artifact("inertial-lift", kind="lift_surface").fit_errors
    assert fe["n_samples"] == 112
    # recorded at the fit (docs/inertia.md): c_v held out to 5 % of its RMS, c_L to 6 %
    assert fe["c_v_cv_rmse"] < 0.05 * fe["c_v_rms"] and fe["c_L_cv_rmse"] < 0.06 * fe["c_L_rms"]
