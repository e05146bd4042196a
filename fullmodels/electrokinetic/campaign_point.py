"""The sorter as one campaign point: a particle path through the device -> outlet and exit position.

``run_point({"field", "r1", "r2", "particle_radius", "shear_modulus"?, "start_x"?, "start_y"?,
"step"?, "mesh"?})`` (SI, the rows of :data:`problems.electrokinetic.PARAMETERS`; defaults: start
(-160, 20) µm, step 10 µm, mesh 25 µm) integrates
:func:`~fullmodels.electrokinetic.trajectory.particle_trajectory` and returns the outlet
(``"lower"``/``"upper"``), ``exit_position_m`` (from the lower outlet wall), the path and its
cost. With ``shear_modulus`` the particle is the incompressible neo-Hookean disc of Zhou et al.
(2016, eqs. 12-14) in its quasi-static shape; without it, rigid. Each position needs gmsh
(optional extra), a few Laplace and elastic solves and one Stokes solve: about a minute per point
on one core (docs/electrokinetic.md).
"""
import time

import numpy as np

from problems.electrokinetic import PARAMETERS

from ..model_spec import ModelSpec

# Version of the model's results (part of every campaign record's key); bump it when results
# change (docs/migration.md, "Model version", the project's rule). 0.2.0: the neo-Hookean particle;
# 0.2.1: the elastic load is balanced (its discretisation residue of net force and torque removed);
# 0.2.2: paths end 100 um before the outlet plane (trajectory.STOP_BEFORE_OUTLET), not 2 r_p.
MODEL_VERSION = "electrokinetic-0.2.2"
DEFAULTS = {"start_x": -160e-6, "start_y": 20e-6, "step": 10e-6, "mesh": 25e-6}

OUTPUTS = {
    "outlet": ("1", "outlet the particle leaves through: lower or upper"),
    "exit_position_m": ("m", "centre height above the lower outlet wall at the end of the path"),
    "max_deformation": ("1", "largest Taylor deformation along the path (0 when rigid)"),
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
    tr = trajectory.particle_trajectory(device, v["particle_radius"], start, v["field"], h=v["mesh"],
                                        h_particle=v["particle_radius"] / 5, step=v["step"],
                                        shear_modulus=v.get("shear_modulus"))
    return {"outlet": tr.outlet, "exit_position_m": float(tr.exit_position_m),
            "max_deformation": float(max(tr.deformation, default=0.0)),
            "centres_m": np.asarray(tr.centres, dtype=float), "t_s": np.asarray(tr.t, dtype=float),
            "positions_solved": int(tr.solves), "wall_time_s": time.perf_counter() - t0}


# the declaration campaigns run (fullmodels.model_spec)
MODEL = ModelSpec("electrokinetic", MODEL_VERSION, run_point, PARAMETERS, OUTPUTS,
                  citation="Zhou, Yeh, Li, Mauroy & Joo (2016), eqs. 1-14")
