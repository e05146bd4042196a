"""The ``electrokinetic`` campaign: ``fullmodels.electrokinetic.MODEL`` over (G, E, r1, r_p).

The model's contract (Zhou et al. 2016, eqs. 1-14; docs/electrokinetic.md)::

    fullmodels.electrokinetic.run_point({"field", "r1", "r2", "particle_radius",
                                         "shear_modulus", "start_x", "start_y", "step", "mesh"})
        SI inputs; returns the outlet and exit_position_m (above the lower outlet wall).

:class:`SorterPoint` adapts it: campaign points ``{"shear_modulus", "field", "r1",
"particle_radius"}``; r2 = 180 um - r1 (every case of Zhou et al. 2016), the particle starting
with a gap d_p = 10 um above the lower wall 100 um upstream of the hump's foot (x = -r1 - 100 um),
10 um steps, 25 um mesh (2 r_p/10 at the particle). The fit works in the dimensionless groups of
:mod:`rom.electrokinetic`; the domain is kept in the physical inputs the CLI takes.
"""
import itertools

from fullmodels.electrokinetic import MODEL
from fullmodels.electrokinetic.model import Electrokinetics

from .campaign import PointAdapter
from .fit_electrokinetic import fit_campaign, surrogate
from .plans import Dimension, Domain, latin_hypercube, sobol
from .registry import CampaignSpec, PlanChoice, register

HUMP_SUM = 180e-6           # m, r1 + r2 (Zhou et al. 2016, all cases)
GAP = 10e-6                 # m, d_p: the start's gap to the lower wall
UPSTREAM = 100e-6           # m, start upstream of the hump's foot x = -r1
FIXED = {"r1_plus_r2_m": HUMP_SUM, "start_gap_m": GAP, "start_upstream_of_hump_m": UPSTREAM,
         "step_m": 10e-6, "mesh_m": 25e-6}
DOMAIN = Domain.of(Dimension("shear_modulus", 10.0, 500.0, log=True, units="Pa"),
                   Dimension("field", 10e3, 50e3, units="V/m"),
                   Dimension("r1", 30e-6, 90e-6, units="m"),
                   Dimension("particle_radius", 5e-6, 15e-6, units="m"))
_P = Electrokinetics()
CONSTANTS = {"permittivity": _P.permittivity, "viscosity": _P.viscosity,
             "zeta_wall": _P.zeta_wall, "zeta_particle": _P.zeta_particle}
CORNERS = [dict(zip([d.name for d in DOMAIN.dims], c))
           for c in itertools.product(*[(d.lo, d.hi) for d in DOMAIN.dims])]


class SorterPoint(PointAdapter):
    """``{"shear_modulus", "field", "r1", "particle_radius"}`` -> the model's SI parameters."""

    def to_model(self, point):
        r1, rp = float(point["r1"]), float(point["particle_radius"])
        return {"field": float(point["field"]), "r1": r1, "r2": HUMP_SUM - r1,
                "particle_radius": rp, "shear_modulus": float(point["shear_modulus"]),
                "start_x": -r1 - UPSTREAM, "start_y": rp + GAP, "step": FIXED["step_m"],
                "mesh": FIXED["mesh_m"]}


SEED_POINTS = [{"shear_modulus": G, "field": 30e3, "r1": 60e-6, "particle_radius": 10e-6}
               for G in (20.0, 200.0)]


def register_electrokinetic():
    return register(CampaignSpec(
        name="electrokinetic", model=MODEL, adapter=SorterPoint(), domain=DOMAIN,
        plans={"quick": PlanChoice(lambda: SEED_POINTS + sobol(DOMAIN, 8, seed=3), None,
                                   "the seed's fig. 4 pair + 8 Sobol' points"),
               # the Sobol' prefixes nest: the quick plan's records are the default's first points
               "default": PlanChoice(lambda: SEED_POINTS + sobol(DOMAIN, 50, seed=3, exact=True), None,
                                     "the seed's fig. 4 pair + 50 Sobol' points")},
        fitter=fit_campaign, surrogate=surrogate,
        holdout=lambda n, seed: latin_hypercube(DOMAIN, n, seed=20_000 + seed),
        compare=("exit_position_m",), artifact_name="electrokinetic",
        fit_hyper={"constants": CONSTANTS, "corners": CORNERS, "fixed": FIXED},
        tolerance_key="exit_loo_max_m", tolerance_factor=2.0,
        # exit positions cross the dividing line: errors are absolute, in metres (scale 1 m)
        error_scale=lambda art: 1.0,
        description="exit position of a soft particle from the electrokinetic sorter, "
                    "Zhou et al. (2016)"),
        replace=True)


register_electrokinetic()
