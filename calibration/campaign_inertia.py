"""The ``inertial-lift`` campaign: ``fullmodels.inertia.MODEL`` over (β, y, z).

The model's contract (docs/inertia.md; :mod:`fullmodels.inertia.campaign_point`)::

    fullmodels.inertia.run_point({"beta", "y", "z", "resolution"}) -> dict
        y, z: sphere centre in units of H (section centre at 0, walls at ±1/2);
        returns at least c_L_y, c_L_z (force) and c_v_y, c_v_z (velocity) lift coefficients.

Records are keyed by the model's name and ``MODEL_VERSION``, the resolution and the point. The
plans keep 0 <= z <= y <= 0.9 d, d = (1 - β)/2 (the other seven eighths of the section follow by
the square's symmetries, which the fit builds in), with extra points on the face-centred line
z = 0 and on the diagonal y = z, where the equilibria lie and the focusing path runs.

Cost (bench/inertia.py; docs/inertia.md): a point took 11–56 s (β = 0.3 to 0.15, 10 to 20 cells
per side) on the loaded machine the default plan was run on (load average 7–13 on 2 cores), 8.6 s
at β = 0.2 at load 1.4; the default plan (4 β × 28 positions) took 929 s with two workers there
(2915 s of point wall time); the quick plan (2 β × 14) is a subset of it.
"""
import numpy as np

from fullmodels.inertia import MODEL
from problems.inertia import PARAMETERS

from .fit_inertia import fit_campaign, surrogate
from .plans import Dimension, Domain
from .registry import CampaignSpec, PlanChoice, register

RESOLUTION = "validated"
POSITION_MAX = 0.9          # of the available distance d: the focusing path starts at 0.9 d
DOMAIN = Domain.of(Dimension("beta", *PARAMETERS["beta"].validated))
LINE_FRACTIONS = (0.15, 0.3, 0.45, 0.6, 0.75, 0.9)
QUICK = ((0.2, 0.3), 8, (0.3, 0.6, 0.9))
DEFAULT = ((0.15, 0.2, 0.25, 0.3), 16, LINE_FRACTIONS)


def available_distance(beta):
    return 0.5 * (1.0 - float(beta))


def lift_plan(betas, n_positions, line_fractions, seed=0, position_max=POSITION_MAX):
    """Points (beta, y, z): each β times ``n_positions`` scrambled Sobol' positions in the
    half-quadrant 0 <= z <= y <= position_max · d (a Sobol' prefix: a plan with fewer positions
    and the same seed takes the first of them), plus the face-line points (f d, 0) and the
    diagonal points (f d, f d) at the fractions ``line_fractions``."""
    from scipy.stats import qmc

    m = int(np.ceil(np.log2(max(n_positions, 1))))
    u = qmc.Sobol(d=2, scramble=True, seed=seed).random_base2(m)[:n_positions]
    s = [position_max * max(a, b) for a, b in u] + list(line_fractions) + list(line_fractions)
    t = [position_max * min(a, b) for a, b in u] + [0.0] * len(line_fractions) \
        + list(line_fractions)
    pts = []
    for b in betas:
        d = available_distance(b)
        for si, ti in zip(s, t):
            pts.append({"beta": float(b), "y": float(si * d), "z": float(ti * d)})
    return pts


def holdout_points(n, seed, position_max=POSITION_MAX):
    """``n`` fresh points: β and the position (s, t) by Latin hypercube, in the half-quadrant."""
    from scipy.stats import qmc

    u = qmc.LatinHypercube(d=3, seed=30_000 + int(seed)).random(n)
    dim = DOMAIN["beta"]
    pts = []
    for row in u:
        b = dim.from_unit(row[0])
        d = available_distance(b)
        pts.append({"beta": float(b), "y": float(position_max * max(row[1], row[2]) * d),
                    "z": float(position_max * min(row[1], row[2]) * d)})
    return pts


def register_inertia():
    return register(CampaignSpec(
        name="inertial-lift", model=MODEL, domain=DOMAIN,
        plans={"quick": PlanChoice(lambda: lift_plan(*QUICK), RESOLUTION,
                                   "2 beta x (8 Sobol' + 3 face-line + 3 diagonal positions)",
                                   fit_hyper={"surface": {"degree_s": 7, "degree_t": 4,
                                                          "degree_beta": 1}}),
               # degrees chosen by the K-fold cross-validation among 19 candidates
               # (docs/inertia.md, "The lift surface"): the lowest held-out error of c_v
               "default": PlanChoice(lambda: lift_plan(*DEFAULT), RESOLUTION,
                                     "4 beta x (16 Sobol' + 6 face-line + 6 diagonal positions)",
                                     fit_hyper={"surface": {"degree_s": 7, "degree_t": 4,
                                                            "degree_beta": 2}})},
        fitter=fit_campaign, surrogate=surrogate,
        holdout=lambda n, seed: holdout_points(n, seed),
        compare=("c_L_y", "c_L_z"), artifact_name="inertial-lift",
        tolerance_key="c_L_cv_rmse", tolerance_factor=2.0,
        # the lift crosses zero: errors are absolute (scale 1), like the tolerance they are
        # compared with (2 x the held-out RMS of |delta c_L|)
        error_scale=lambda art: 1.0,
        description="O(Re_p) lift coefficients c_L, c_v(beta, y, z) of a rigid sphere in a "
                    "square duct, Hood, Lee & Roper (2015)"),
        replace=True)


register_inertia()
