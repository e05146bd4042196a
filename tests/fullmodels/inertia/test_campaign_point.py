"""The duct lift as a campaign point (fullmodels.inertia.MODEL): the square's symmetries at a
coarse point, the velocity coefficient as the mobility applied to the force coefficient, the
resolution rule and the refusals. (Accuracy: test_inertia_duct_validation.py, -m validation.)"""
import math

import numpy as np
import pytest

from fullmodels.inertia import MODEL
from fullmodels.inertia.campaign_point import cells_across


def test_resolution_rule_gives_the_duct_study_cells():
    # σ₁/h >= 0.84: 20 and 16 cells at a/H = 0.075 and 0.1 (the study's), 10 at 0.15 (study: 12)
    assert [cells_across(a, 0.84) for a in (0.075, 0.1, 0.125, 0.15)] == [20, 16, 12, 10]
    for a in (0.075, 0.1, 0.125, 0.15):
        n = cells_across(a, 0.84)
        assert a * n / math.sqrt(math.pi) >= 0.84 and n % 2 == 0


def test_diagonal_point_is_symmetric_and_cv_is_the_mobility_times_cL():
    r = MODEL.run({"beta": 0.3, "y": 0.12, "z": 0.12}, resolution="coarse")
    # on the diagonal y = z the two components are one number (mesh mirror-symmetric about it)
    assert r["c_L_y"] == pytest.approx(r["c_L_z"], rel=1e-4)
    M = np.array(r["mobility_ratio"])
    assert np.allclose(M, M.T, atol=1e-6 * np.abs(M).max())            # reciprocal mobility
    np.testing.assert_allclose([r["c_v_y"], r["c_v_z"]], M @ [r["c_L_y"], r["c_L_z"]], rtol=1e-12)
    assert 0 < M[0, 0] < 1                                               # hindered by the walls
    assert r["c_L_y"] > 0                                                # shear-gradient lift, outward


def test_bad_points_are_refused():
    with pytest.raises(ValueError, match="lack"):
        MODEL.run({"beta": 0.2, "y": 0.1})
    with pytest.raises(ValueError, match="unknown key"):
        MODEL.run({"beta": 0.2, "y": 0.1, "z": 0.0, "re": 10})
    with pytest.raises(ValueError, match="on or outside a wall"):
        MODEL.run({"beta": 0.2, "y": 0.45, "z": 0.0})
    with pytest.raises(ValueError, match="beta = 0.6 is outside"):
        MODEL.run({"beta": 0.6, "y": 0.1, "z": 0.0})
    with pytest.raises(ValueError, match="resolution"):
        MODEL.run({"beta": 0.2, "y": 0.1, "z": 0.0}, resolution="fine")
