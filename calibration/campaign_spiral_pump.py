"""The ``spiral-pump`` campaign: ``fullmodels.machines.spiral_pump_point.MODEL`` over (particle
diameter, density, rotor speed, flow rate).

The model's contract (Shi et al. 2025; docs/machines.md)::

    fullmodels.machines.spiral_pump_point.run_point({"particle_diameter", "density", "speed",
                                                     "flow_rate", "particles", "seed"})
        SI inputs (speed in Hz); returns impacts per particle, mean normal impact speed and the
        Finnie erosion indicator per surface kind (impeller, guide, hub, casing) with their
        standard errors.

Every point carries its own ``particles`` (:data:`PARTICLES`) and ``seed``, so its record is
deterministic and keyed by both. The default plan: the seed's four sizes (0.5, 1, 1.5, 2 mm
rubber, 1400 kg/m3) at the design point (3000 rpm, 30 m3/h) with seed 1 (the study of
docs/machines.md) and 16 scrambled Sobol' points of the box with seeds 101-116; at 40 particles a point costs 25-570 s on one core
(the small particles the most), the plan ~15 CPU min on an idle core (30 min of wall time with
two workers on the loaded machine). The quick plan is its first four points.
"""
from fullmodels.machines.spiral_pump_point import MODEL

from .fit_spiral_pump import fit_campaign, surrogate
from .plans import Dimension, Domain, latin_hypercube, sobol
from .registry import CampaignSpec, PlanChoice, register

PARTICLES = 40
DOMAIN = Domain.of(Dimension("particle_diameter", 0.5e-3, 2e-3, log=True, units="m"),
                   Dimension("density", 1100.0, 1600.0, log=True, units="kg/m^3"),
                   Dimension("speed", 2500.0 / 60.0, 3500.0 / 60.0, log=True, units="Hz"),
                   Dimension("flow_rate", 20.0 / 3600.0, 38.0 / 3600.0, log=True,
                             units="m^3/s"))
DESIGN = {"density": 1400.0, "speed": 50.0, "flow_rate": 30.0 / 3600.0}
ANCHORS = [{"particle_diameter": d, **DESIGN, "particles": PARTICLES, "seed": 1}
           for d in (0.5e-3, 1e-3, 1.5e-3, 2e-3)]


def _with_runs(points, first_seed):
    return [{**p, "particles": PARTICLES, "seed": first_seed + i} for i, p in enumerate(points)]


def default_points():
    return ANCHORS + _with_runs(sobol(DOMAIN, 16, seed=5), 101)


def holdout_points(n, seed=0):
    """``n`` fresh Latin-hypercube points of the box, seeds 201, 202, ..."""
    return _with_runs(latin_hypercube(DOMAIN, n, seed=30_000 + seed), 201)


def register_spiral_pump():
    return register(CampaignSpec(
        name="spiral-pump", model=MODEL, domain=DOMAIN,
        plans={"quick": PlanChoice(lambda: list(ANCHORS), None,
                                   "the seed's four sizes at the design point"),
               "default": PlanChoice(default_points, None,
                                     "the seed's four sizes at the design point + 16 "
                                     "Sobol' points, 40 particles each (~15 CPU min)")},
        fitter=fit_campaign, surrogate=surrogate, holdout=holdout_points,
        compare=("impacts_per_particle_impeller", "impacts_per_particle_guide"),
        artifact_name="spiral-pump", fit_hyper={"fixed": {"particles": PARTICLES}},
        tolerance_key="impacts_loo_max_log", tolerance_factor=2.0,
        description="impacts per particle and normal impact speed per surface kind in the "
                    "spiral-vane pump, Shi et al. (2025)"),
        replace=True)


register_spiral_pump()
