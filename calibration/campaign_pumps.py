"""The ``pump-peristaltic`` and ``pump-gear`` campaigns: ``fullmodels.pumps.MODEL`` over W/a.

The model's contract (Liu, Maxey & Karniadakis (2004), sections 3-4, docs/pumps.md)::

    fullmodels.pumps.run_point({"design", "width", "radius", "frequency", "resolution", ...})
        SI inputs; returns at least Q_over_a3omega (time-averaged), efficiency, F1max, F2max
        (peak force components over 6πµωa²).

:class:`PumpPoint` adapts it: campaign points ``{"width_over_a"}``, bead radius a = 1.5 µm and
f = 1 Hz fixed (Q/(a³ω) does not depend on f in Stokes flow), the other geometry at the model's
defaults (channel height 6 µm: height_over_a = 4), and the derived output
``force_coefficient`` = max(F1max, F2max). Records are keyed by the model's parameters (design,
width, radius, frequency), so the two designs never share one.
"""
import numpy as np

from fullmodels.pumps import MODEL
from problems.pumps import BEAD_RADIUS, DESIGNS

from .campaign import PointAdapter
from .fit_pump import fit_campaign, surrogate
from .plans import Dimension, Domain, latin_hypercube
from .registry import CampaignSpec, PlanChoice, register

A = BEAD_RADIUS  # m (Liu, Maxey & Karniadakis 2004, section 3)
RESOLUTIONS = {"quick": "coarse", "default": "medium"}
FIXED = {"height_over_a": 6e-6 / A}
DOMAIN = Domain.of(Dimension("width_over_a", 3.2e-6 / A, 20e-6 / A, log=True))


class PumpPoint(PointAdapter):
    """``{"width_over_a"}`` -> the pump model's SI parameters for one design; adds
    ``force_coefficient`` = max(F1max, F2max) to its outputs."""

    def __init__(self, design):
        self.design = design

    def to_model(self, point):
        return {"design": self.design, "width": float(point["width_over_a"]) * A, "radius": A,
                "frequency": 1.0}

    def outputs(self, outputs):
        rec = dict(outputs)
        f1, f2 = rec.get("F1max"), rec.get("F2max")
        if f1 is not None and f2 is not None:
            rec["force_coefficient"] = float(max(f1, f2))
        return rec


def _widths(ws_m):
    return [{"width_over_a": float(w / A)} for w in ws_m]


def register_pumps():
    from rom.pump import q_error_scale

    out = []
    for design in DESIGNS:
        out.append(register(CampaignSpec(
            name=f"pump-{design}", model=MODEL, adapter=PumpPoint(design), domain=DOMAIN,
            legacy_models=(f"calibration.campaign_pumps:run_point_{design}",),
            plans={"quick": PlanChoice(lambda: _widths(np.array([3.2, 4.0, 10.0, 20.0]) * 1e-6),
                                       RESOLUTIONS["quick"], "the published widths 3.2, 4, 10, 20 um",
                                       fit_hyper={"degree": 2}),
                   "default": PlanChoice(lambda: _widths(np.geomspace(3.2e-6, 20e-6, 10)),
                                         RESOLUTIONS["default"], "10 widths 3.2-20 um")},
            fitter=fit_campaign, surrogate=surrogate,
            holdout=lambda n, seed: latin_hypercube(DOMAIN, n, seed=10_000 + seed),
            compare=("Q_over_a3omega",), artifact_name=f"pump-{design}",
            fit_hyper={"degree": 3, "design": design, "fixed_geometry": FIXED,
                       "outputs": ["Q_over_a3omega", "efficiency", "force_coefficient"]},
            tolerance_key="Q_over_a3omega_loo_max_rel", tolerance_factor=2.0,
            error_scale=q_error_scale,  # the LOO errors are relative to max |Q|
            description=f"{design} colloidal pump, Q/(a^3 omega) = f(W/a), Liu, Maxey & Karniadakis (2004)"),
            replace=True))
    return out


register_pumps()
