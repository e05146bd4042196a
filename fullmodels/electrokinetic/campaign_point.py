"""The sorter as one campaign point: a particle path through the device -> outlet and exit position.

``run_point({"field", "r1", "r2", "particle_radius", "start_x"?, "start_y"?, "step"?, "mesh"?})``
(SI, the rows of :data:`problems.electrokinetic.PARAMETERS`; defaults: start (-160, 20) µm, step
10 µm, mesh 25 µm) integrates :func:`~fullmodels.electrokinetic.trajectory.rigid_trajectory` and
returns the outlet (``"lower"``/``"upper"``), ``exit_position_m`` (from the lower outlet wall),
the path and its cost. The particle is rigid (the stiff limit): the neo-Hookean deformation of
Zhou et al. (2016, eqs. 12-14) is not modelled yet, and the version says so. Each position needs
gmsh (optional extra) and a Laplace and Stokes solve: minutes per point.
"""
import time

import numpy as np

from problems.electrokinetic import PARAMETERS

from ..model_spec import ModelSpec

# Version of the model's results (part of every campaign record's key); bump it when results
# change (docs/migration.md, "Model version", the project's rule). "rigid": no deformation yet.
MODEL_VERSION = "electrokinetic-0.1.0-rigid"
DEFAULTS = {"start_x": -160e-6, "start_y": 20e-6, "step": 10e-6, "mesh": 25e-6}

OUTPUTS = {
    "outlet": ("1", "outlet the particle leaves through: lower or upper"),
    "exit_position_m": ("m", "centre height above the lower outlet wall at the end of the path"),
    "centres_m": ("m", "path: particle centres (array, n x 2)"),
    "t_s": ("s", "path: times (array)"),
    "positions_solved": ("1", "potential and flow solves along the path"),
    "wall_time_s": ("s", "wall time of the point"),
}


def run_point(params):
    """One path (module docstring); ``ValueError`` names a bad or missing parameter."""
    from . import geometry, trajectory

    p = dict(params)
    resolution = p.pop("resolution", None)
    if resolution is not None:
        raise ValueError("the electrokinetic model has no named resolutions: give 'mesh' and "
                         "'step' (m)")
    unknown = sorted(set(p) - set(PARAMETERS.names()))
    if unknown:
        raise ValueError(f"run_point params: unknown key(s) {unknown}; accepted: "
                         f"{', '.join(PARAMETERS.names())}")
    missing = [k for k in ("field", "r1", "r2", "particle_radius") if k not in p]
    if missing:
        raise ValueError(f"run_point params lack {missing}")
    v = PARAMETERS.check(**{**DEFAULTS, **p})
    device = geometry.SortingDevice(r1=v["r1"], r2=v["r2"])
    start = (v["start_x"], v["start_y"])
    if not device.contains_disc(start, v["particle_radius"]):
        raise ValueError(f"start {start} m puts the particle on or outside a wall")
    t0 = time.perf_counter()
    tr = trajectory.rigid_trajectory(device, v["particle_radius"], start, v["field"], h=v["mesh"],
                                     h_particle=v["particle_radius"] / 5, step=v["step"])
    return {"outlet": tr.outlet, "exit_position_m": float(tr.exit_position_m),
            "centres_m": np.asarray(tr.centres, dtype=float), "t_s": np.asarray(tr.t, dtype=float),
            "positions_solved": int(tr.solves), "wall_time_s": time.perf_counter() - t0}


# the declaration campaigns run (fullmodels.model_spec)
MODEL = ModelSpec("electrokinetic", MODEL_VERSION, run_point, PARAMETERS, OUTPUTS,
                  citation="Zhou, Yeh, Li, Mauroy & Joo (2016), eqs. 1-10 (rigid particle)")
