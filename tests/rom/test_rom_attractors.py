"""The combined lateral velocity (rom.attractors): the shipped migration surface plus a lift
surface fitted to a synthetic stand-in with a known root (the full model takes 1-50 s a point).

* Re = 0: the centre is the only fixed point, stable, and the diagonal start's focusing length is
  the inertialess surface's L_focus (rom.focusing_length by quadrature), to 1e-4;
* a lift much stronger than the drift: the face-centred fixed point sits at the lift's own root
  (0.6 of the available distance, the stand-in's), stable, the diagonal one is where the stand-in
  puts it, the centre is unstable;
* the regime is computed with this lift (the ratio scales with Re).
"""
import numpy as np
import pytest

from calibration.toy_models import LIFT_DIAGONAL_ROOT as DIAGONAL_ROOT, LIFT_ROOT as ROOT
from calibration.toy_models import build_lift_stand_in


@pytest.fixture(scope="module")
def lift(tmp_path_factory):
    from rom.artifact import load_artifact

    return load_artifact(build_lift_stand_in(tmp_path_factory.mktemp("lift")), kind="lift_surface")


def test_without_inertia_the_centre_attracts_and_L_is_the_surface_s(lift):
    import rom
    from rom.attractors import attractors

    a = attractors(0.2, 0.01, 0.0, lift_artifact=lift)
    assert [p.kind for p in a.fixed_points] == ["centre"] and a.fixed_points[0].stable
    assert a.focus.reached.kind == "centre"
    ref = rom.focusing_length(0.2, 0.01, method="quadrature").L_over_H
    assert a.focus.L_over_H == pytest.approx(ref, rel=1e-4)
    assert a.inertia.regime == "deformability" and a.coupling == 0.0


def test_a_dominant_lift_puts_the_attractors_at_its_roots(lift):
    from rom.attractors import attractors

    beta = 0.2
    d = 0.5 * (1 - beta)
    a = attractors(beta, 0.001, 1e4, lift_artifact=lift)
    kinds = {p.kind: p for p in a.fixed_points}
    assert not kinds["centre"].stable and not kinds["centre"].saddle     # pushed out both ways
    face = kinds["face"]
    # stand-in root 0.6 d; the drift (1e-3 of the lift here) moves it by < 1e-3 d
    assert face.y_over_H == pytest.approx(ROOT * d, abs=2e-3 * d) and face.stable
    diag = kinds["diagonal"]
    assert diag.y_over_H == pytest.approx(DIAGONAL_ROOT * d, abs=2e-3 * d) and diag.saddle
    assert a.focus.reached.kind == "diagonal" and np.isfinite(a.focus.L_over_H)
    assert a.inertia.regime == "inertial" and a.reynolds_extrapolated


def test_regime_ratio_scales_with_reynolds(lift):
    from rom.attractors import attractors

    r1 = attractors(0.2, 0.01, 0.1, lift_artifact=lift).inertia
    r2 = attractors(0.2, 0.01, 0.2, lift_artifact=lift).inertia
    assert r2.inertial_to_deformability_ratio == pytest.approx(
        2 * r1.inertial_to_deformability_ratio, rel=1e-9)


def test_domain_and_input_checks(lift):
    from rom.attractors import attractors
    from rom.errors import OutOfDomain

    with pytest.raises(OutOfDomain, match="beta = 0.12"):
        attractors(0.12, 0.01, 1.0, lift_artifact=lift)        # inside migration's, not the lift's
    with pytest.raises(ValueError, match="reynolds"):
        attractors(0.2, 0.01, -1.0, lift_artifact=lift)
