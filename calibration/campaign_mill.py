"""The ``mill`` campaign: ``fullmodels.machines.mill.MODEL`` over flywheel speed and air flow.

The model's contract (Marijnissen & Rojek 2016 §3-5; docs/machines.md, "Grade efficiency")::

    fullmodels.machines.mill.run_point({"rotor_speed", "air_flow", "sizes", "particles", "seed",
                                        "t_limit"})
        SI inputs (Hz, m^3/s, m, s); returns per size the particles passed / rejected / undecided
        on their first pass through the classifier and the binomial standard error.

:class:`MillPoint` adapts it: campaign points ``{"rotor_speed_rpm", "air_flow"}``; every point
tracks the same :data:`SIZES` (16 sizes 1-300 um, 5 um apart over 30-70 um where the cut lies
at 3-8 m^3/s) with :data:`PARTICLES` particles per size from injection seed :data:`SEED`, first
pass at most 5 s, coal (1550 kg/m^3) in air at 20 C. The seed and the particle count are explicit
model parameters, so they are part of every record's key.
"""
from fullmodels.machines.mill import MODEL

from .campaign import PointAdapter
from .plans import Dimension, Domain, latin_hypercube
from .registry import CampaignSpec, PlanChoice, register

SIZES = tuple(d * 1e-6 for d in (1, 3, 10, 20, 30, 35, 40, 45, 50, 55, 60, 65, 70, 80, 120, 300))
PARTICLES = 16
SEED = 1
T_LIMIT = 5.0
DOMAIN = Domain.of(Dimension("rotor_speed_rpm", 800.0, 1250.0, units="rpm"),
                   Dimension("air_flow", 3.0, 8.0, log=True, units="m^3/s"))
SPEEDS = (800.0, 1000.0, 1250.0)
AIR_FLOWS = (3.0, 4.0, 5.0, 6.5, 8.0)


class MillPoint(PointAdapter):
    """``{"rotor_speed_rpm", "air_flow"}`` -> the mill model's SI parameters (fixed sizes,
    particles, seed and first-pass limit)."""

    def to_model(self, point):
        return {"rotor_speed": float(point["rotor_speed_rpm"]) / 60.0,
                "air_flow": float(point["air_flow"]), "sizes": list(SIZES),
                "particles": PARTICLES, "seed": SEED, "t_limit": T_LIMIT}


def _grid(speeds, flows):
    return [{"rotor_speed_rpm": n, "air_flow": q} for n in speeds for q in flows]


def register_mill():
    from .fit_grade_efficiency import fit_campaign, surrogate

    return register(CampaignSpec(
        name="mill", model=MODEL, adapter=MillPoint(), domain=DOMAIN,
        plans={"quick": PlanChoice(lambda: _grid((800.0, 1250.0), (3.0, 5.0, 8.0)), None,
                                   "800 and 1250 rpm at 3, 5 and 8 m^3/s (the fewest points the "
                                   "fit takes: 6)"),
               # the quick plan's points are points of the default grid (their records reused)
               "default": PlanChoice(lambda: _grid(SPEEDS, AIR_FLOWS), None,
                                     "800, 1000, 1250 rpm x 3, 4, 5, 6.5, 8 m^3/s")},
        fitter=fit_campaign, surrogate=surrogate,
        holdout=lambda n, seed: latin_hypercube(DOMAIN, n, seed=30_000 + seed),
        compare=("d50_m",), artifact_name="mill",
        fit_hyper={},
        tolerance_key="d50_loo_max_rel", tolerance_factor=2.0,
        description="first-pass grade efficiency of the beater mill's classifier, "
                    "Marijnissen & Rojek (2016)"),
        replace=True)


register_mill()
