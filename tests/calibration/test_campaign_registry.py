"""Every registered campaign is well formed (the campaign registry drives this test: a new
campaign is checked without editing a list). No full model runs here: plans, domains, holdout
points and the declared model specs are checked; tests/calibration/test_shipped_surrogates.py
runs the models (validation step)."""
import pytest

from calibration import registry
from fullmodels.model_spec import ModelSpec

NAMES = registry.names()


def test_the_physical_campaigns_are_registered():
    assert {"migration", "pump-peristaltic", "pump-gear"} <= set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_campaign_spec_is_consistent(name):
    spec = registry.get(name)
    assert spec.name == name and spec.artifact_name
    for plan in ("quick", "default"):
        points = spec.plans[plan].points()
        assert points, f"{name}/{plan} has no points"
        for p in points:
            # plan points may carry more inputs than the domain (positions): check the domain's
            assert spec.domain.contains({k: p[k] for k in spec.domain.names}), (name, plan, p)
    for p in spec.holdout(3, 0):
        assert spec.domain.contains({k: p[k] for k in spec.domain.names}), (name, p)
    assert isinstance(spec.model, ModelSpec) and spec.model.version
    assert callable(spec.model.run_point) and callable(spec.fitter) and callable(spec.surrogate)
    for plan in ("quick", "default"):
        res = spec.plans[plan].resolution
        assert not isinstance(res, str) or not spec.model.resolutions or \
            res in spec.model.resolutions, (name, plan, res)
    # every parameter a plan point hands the model is one the model declares
    declared = set(spec.model.parameters.names()) | {"design"}
    for p in spec.plans["quick"].points()[:3]:
        params = build_params(spec, p)
        assert set(params) <= declared, (name, sorted(set(params) - declared))
    assert spec.compare and spec.tolerance_factor > 0


def build_params(spec, point):
    from calibration.campaign import PointAdapter

    return (spec.adapter or PointAdapter()).to_model(point)


def test_quick_and_default_migration_plans_share_their_records():
    """Records are keyed by the model and the point, not by the plan: the 78 quick-plan points are
    among the default plan's 420 (their first Sobol' positions), so a default campaign after a
    quick one in the same folder computes only the 342 others."""
    spec = registry.get("migration")
    quick = set(registry.build_campaign(spec, "quick").keys())
    default = set(registry.build_campaign(spec, "default").keys())
    assert len(quick) == 78 and len(default) == 420 and quick <= default
