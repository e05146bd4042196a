"""Wall time and memory of one quasi-steady migration point (target: <= 60 s on 2 cores
with the velocity converged to 5%).

Runs ``fullmodels.migration.quasi_steady_velocity`` at the calibration resolution (coarse particle
mesh of 305 nodes, FEM wall mesh h = H/8, +Q and -Q runs) at beta = 0.3, Ca = 0.1, (y, z) =
(0.2, 0.1), then the same point at a finer particle mesh and a finer FEM mesh (and optionally a
lagged-update interval halved) as the reference for the 5% convergence statement. Reports wall
time, peak RSS and the relative differences. The baseline measured in the same run is the
free-space point (walls="none"), so the ratio shows what the wall correction costs.

Run: ``python bench/migration.py [--quick]`` (``--quick`` skips the finer references).
"""
import argparse
import json
import resource
import time

from fullmodels.migration import migration as mig


def peak_rss_gb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6


def point(**kw):
    t0 = time.perf_counter()
    r = mig.quasi_steady_velocity(0.3, 0.1, 0.2, 0.1, **kw)
    return r, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    # warm up numba caches and the FEM setup so that the timings are of the point itself
    mig.wall_correction("coarse")
    mig.quasi_steady_velocity(0.3, 0.1, 0.2, 0.1, walls="none", t_transient=0.1, t_window=0.1)
    out = {}
    base, tb = point(walls="none")
    out["free_space"] = dict(v_y=base["v_y"], v_z=base["v_z"], wall_time_s=tb)
    cal, tc = point()
    out["calibration"] = dict(v_y=cal["v_y"], v_z=cal["v_z"], v_error=cal["v_error"], wall_time_s=tc,
                              resolution=cal["resolution"], walls=cal["walls"],
                              n_nodes=cal["n_nodes"], ratio_to_free_space=tc / tb)
    out["wall_setup_s"] = mig.wall_correction("coarse").setup_time
    if not args.quick:
        for name, kw in (("particle_medium", dict(resolution="medium")),
                         ("fem_medium", dict(walls="medium")),
                         ("box_long", dict(walls="long")),
                         ("dt_half", dict(dt=0.01))):
            r, t = point(**kw)
            dv = ((r["v_y"] - cal["v_y"]) ** 2 + (r["v_z"] - cal["v_z"]) ** 2) ** 0.5
            out[name] = dict(v_y=r["v_y"], v_z=r["v_z"], wall_time_s=t,
                             rel_diff_to_calibration=dv / (cal["v_y"] ** 2 + cal["v_z"] ** 2) ** 0.5)
    out["peak_rss_gb"] = peak_rss_gb()
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
