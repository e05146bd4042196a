"""The mill's first-pass grade efficiency as one campaign point (Marijnissen & Rojek 2016;
docs/machines.md, "Grade efficiency").

``run_point({"rotor_speed", "air_flow", "sizes", "particles", "seed", "t_limit"?, "density"?,
"air_density"?, "air_viscosity"?, "dt"?})`` (SI: Hz, m³/s, m, s; the rows of
:data:`problems.mill.PARAMETERS`; ``sizes`` a list of increasing diameters) tracks ``particles``
coal particles per size from the inlet (injection positions from ``seed``) until their first pass
through the classifier has decided or ``t_limit`` has passed (:func:`.study.grade_efficiency`) and
returns per size the counts passed / rejected / undecided, the passed fraction with its binomial
standard error, the cut size d50 and sharpness (interpolated in log d between the sizes), and the
two anchors (:func:`.study.equilibrium_orbit_d50`, :func:`.study.elutriation_d50`).
"""
import time

import numpy as np

from problems.mill import PARAMETERS

from ...model_spec import ModelSpec

# Version of the model's results (part of every campaign record's key); bump it when results
# change (docs/migration.md, "Model version").
MODEL_VERSION = "mill-1.0.0"
DEFAULTS = {"t_limit": 5.0, "density": 1550.0, "air_density": 1.204, "air_viscosity": 1.81e-5,
            "dt": 5e-5}
REQUIRED = ("rotor_speed", "air_flow", "sizes", "particles", "seed")

OUTPUTS = {
    "diameters_m": ("m", "particle sizes (array)"),
    "passed": ("1", "particles per size that left through the outlet on their first pass (array)"),
    "rejected": ("1", "particles per size that fell back into the grinding chamber (array)"),
    "undecided": ("1", "particles per size still in the mill at t_limit (array; coarse)"),
    "passed_fraction": ("1", "passed / particles per size (array)"),
    "stderr": ("1", "binomial standard error of the passed fraction (array)"),
    "particles": ("1", "particles per size"),
    "d50_m": ("m", "size where the coarse fraction crosses 0.5, linear in log d (null if not "
                   "bracketed)"),
    "sharpness": ("1", "d25/d75 (null if not bracketed)"),
    "equilibrium_orbit_d50_m": ("m", "equilibrium-orbit cut size at the outlet tube (Barth 1956)"),
    "elutriation_d50_m": ("m", "gravity elutriation size of the classifier's mean up-flow"),
    "upflow_velocity_m_per_s": ("m/s", "the classifier's mean up-flow (the duct's plug flow)"),
    "wall_time_s": ("s", "wall time of the point"),
}


def run_point(params):
    """One grade-efficiency curve (module docstring); ``ValueError`` names a bad parameter."""
    from . import study
    from .airflow import MillAirFlow

    p = dict(params)
    if p.pop("resolution", None) is not None:
        raise ValueError("the mill model has no named resolutions: give 'dt' (s)")
    names = set(PARAMETERS.names()) - {"size", "t_end"}
    unknown = sorted(set(p) - names)
    if unknown:
        raise ValueError(f"run_point params: unknown key(s) {unknown}; accepted: "
                         f"{', '.join(sorted(names))}")
    missing = [k for k in REQUIRED if k not in p]
    if missing:
        raise ValueError(f"run_point params lack {missing}")
    sizes = [PARAMETERS["sizes"].check(d) for d in p.pop("sizes")]
    if not sizes or sorted(set(sizes)) != sizes:
        raise ValueError("sizes must be a non-empty increasing list without repeats")
    v = PARAMETERS.check(**{**DEFAULTS, **p})
    n, seed = int(v["particles"]), int(v["seed"])
    if n != v["particles"] or seed != v["seed"]:
        raise ValueError("particles and seed must be integers")
    flow = MillAirFlow(air_flow=v["air_flow"], speed_rpm=60.0 * v["rotor_speed"])
    t0 = time.perf_counter()
    ge = study.grade_efficiency(flow, sizes=sizes, particles=n, seed=seed, t_limit=v["t_limit"],
                                density=v["density"], air_density=v["air_density"],
                                air_viscosity=v["air_viscosity"], dt=v["dt"])
    rows = ge["rows"]
    d_orbit = study.equilibrium_orbit_d50(flow, v["density"], v["air_density"],
                                          v["air_viscosity"])[0]
    up = flow.duct_velocity

    def col(key, dtype=float):
        return np.array([r[key] for r in rows], dtype=dtype)

    return {"diameters_m": col("diameter_m"), "passed": col("passed", np.int64),
            "rejected": col("rejected", np.int64), "undecided": col("undecided", np.int64),
            "passed_fraction": col("passed_fraction"), "stderr": col("stderr"),
            "particles": n, "d50_m": ge["d50_m"], "sharpness": ge["sharpness"],
            "equilibrium_orbit_d50_m": d_orbit,
            "elutriation_d50_m": study.elutriation_d50(up, v["density"], v["air_density"],
                                                       v["air_viscosity"]),
            "upflow_velocity_m_per_s": up, "wall_time_s": time.perf_counter() - t0}


# the declaration campaigns run (fullmodels.model_spec)
MODEL = ModelSpec("mill", MODEL_VERSION, run_point, PARAMETERS, OUTPUTS,
                  citation="Marijnissen & Rojek (2016), §3-5 and fig. 7")
