"""The tracking model as one campaign point: a scenario -> its ensemble statistics.

``run_point({"scenario": {...}})`` takes the tables of a scenario TOML file as a dict
(:mod:`fullmodels.dem.scenario`: ``run``, ``fluid``, ``field``, ``forces``, ``particles``,
``walls``, ``particle_contacts``; paths relative to ``params["base"]``, default the working
directory), runs it and returns :meth:`~fullmodels.dem.tracking.TrackResult.ensemble` (exits per
surface, residence times, impact statistics, max particle Re) plus the per-particle arrays
``residence_time_s`` and ``n_impacts``. The scenario fixes its own discretisation (``dt``,
``contact_fraction``), so the model has no named resolutions. Campaigns over machine designs (the
spiral-vane pump, the beater mill) vary the scenario tables through a point adapter.
"""
from pathlib import Path

import numpy as np

from problems.tracking import SCENARIO

from ..model_spec import ModelSpec

# Version of the model's results: part of the key of every campaign record. Bump it when a change
# of the physics or numerics changes results (docs/migration.md, "Model version", the project's
# rule); refactors that give the same numbers keep it.
MODEL_VERSION = "dem-1.0.0"

OUTPUTS = {
    "n_particles": ("1", "particles tracked"),
    "exits": ("1", "particles per exit surface ('inside': still in the domain at t_end)"),
    "exit_fractions": ("1", "per exit surface: fraction, binomial standard error, Wilson 95 % "
                            "interval"),
    "surfaces": ("1", "per wall (group): impacts, impact speeds (m/s), energy (J), peak force (N), "
                      "erosion indicators (J), every impact counted"),
    "residence_time": ("s", "mean, min, max and median residence time"),
    "impacts": ("1", "total and mean wall impacts, mean normal / tangential impact speed (m/s), "
                     "largest peak contact force (N)"),
    "re_max": ("1", "largest particle Reynolds number"),
    "residence_time_s": ("s", "per-particle residence time (array)"),
    "n_impacts": ("1", "per-particle wall impacts (array)"),
}


def run_point(params):
    """One scenario run (module docstring); ``ValueError`` names a bad key or value."""
    from .scenario import parse_scenario

    p = dict(params)
    doc = p.pop("scenario", None)
    base = Path(p.pop("base", "."))
    if p.pop("resolution", None) is not None:
        raise ValueError("the tracking model has no named resolutions: set dt and "
                         "contact_fraction in the scenario's [run] table")
    if p:
        raise ValueError(f"run_point params: unknown key(s) {sorted(p)}; give 'scenario' "
                         f"(and 'base')")
    if not isinstance(doc, dict):
        raise ValueError("run_point params need 'scenario': the tables of a scenario TOML file")
    res = parse_scenario(doc, base).run()
    out = dict(res.ensemble())
    out["residence_time_s"] = np.asarray(res.residence_time(), dtype=float)
    out["n_impacts"] = np.asarray(res.n_impacts, dtype=np.int64)
    return out


# the declaration campaigns run (fullmodels.model_spec)
MODEL = ModelSpec("dem", MODEL_VERSION, run_point, SCENARIO, OUTPUTS,
                  citation="one-way CFD-DEM tracking as in Shi et al. (2025) and Marijnissen & "
                           "Rojek (2016); Hertz-Mindlin contacts")
