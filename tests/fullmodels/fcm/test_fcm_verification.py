"""The FCM verification cases: the full level under the validation marker (the fast level of every
case, with its README row, runs in tests/fullmodels/test_verification_registry.py)."""
import pytest

from fullmodels.verification import run_cases


def test_slit_periodic_image_term_is_lateral_size_independent():
    # the subtracted image term must make the result independent of the lateral period:
    # Lxy = 2.5H and 3H agree after the correction to the exponentially small remainder
    # (measured 0.08%; raw values differ by ~1.5%)
    from fullmodels.verification.fcm_wall_mobility import compute

    v2, i2 = compute("midplane", 2.0, 2.5, 0.9)
    v3, i3 = compute("midplane", 2.0, 3.0, 0.9)
    assert abs(i2["V_raw"] / i3["V_raw"] - 1) > 0.01
    assert v2 == pytest.approx(v3, rel=1.5e-3)


@pytest.mark.validation
@pytest.mark.parametrize("name", ["fcm-periodic-drag", "fcm-shear", "fcm-pair", "fcm-pair-monopole",
                                  "fcm-wall-mobility"])
def test_case_passes_full(name):
    # the README-table resolutions (minutes each on 2 cores; measured: periodic-drag ~1 min,
    # shear ~1 min, pair ~3 min, wall-mobility ~10 min)
    for r in run_cases([name], "full"):
        assert r.passed, (r.name, r.computed, r.reference, r.rel_error, r.tolerance)
