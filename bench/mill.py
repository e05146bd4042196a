"""Cost of the beater mill's study (``fullmodels.machines.mill``): CPU and wall time of the seed's
three fractions (1, 10, 100 um, N particles each, 0.72 s, dt = 5e-5 s, one thread) and of one
grade-efficiency curve (12 sizes 1-300 um, K particles each, first pass up to 5 s), their
particle-steps per CPU second (flow steps of the tracked particles), and in the same run two
free-flight rates: 10 um particles in the grinding chamber's gridded field without walls (the
general driver with the midpoint scheme), so the ratio is the cost of the walls and the
zone-by-zone hand-over, and ``bench/dem.py``'s own free-flight cases (``analytic`` and
``gridded``: 1e4 particles of 1 mm in water in a solid-body rotation, the vectorised driver, one
thread), the engine's reference rate. The issue's target: the three-fraction study with 3000
particles in <= 3 min on 2 cores.

Run: ``python bench/mill.py [--particles 360] [--curve-particles 20] [--json]``.
"""
import argparse
import json
import os
import time

import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))   # bench/dem.py

import dem as dem_bench  # noqa: E402

from fullmodels.dem import fields  # noqa: E402
from fullmodels.dem import tracking as T  # noqa: E402
from fullmodels.machines.mill import study as S  # noqa: E402
from fullmodels.machines.mill.airflow import MillAirFlow  # noqa: E402
from fullmodels.machines.mill.tracking import inlet_positions, track_mill  # noqa: E402


def _steps(runs, dt):
    return float(sum(r.clock.sum() for r in runs) / dt)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=360)
    ap.add_argument("--curve-particles", type=int, default=20)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    flow, dt = MillAirFlow(), 5e-5
    load0 = os.getloadavg()[0]
    track_mill(flow, diameter=1e-5, particles=2, t_end=0.02)                   # compile / load
    runs = []
    c, w = time.process_time(), time.perf_counter()
    S.size_fraction_study(flow, particles=args.particles, seed=0, runs=runs)
    cpu_study, wall_study = time.process_time() - c, time.perf_counter() - w
    rate_study = _steps(runs, dt) / cpu_study
    curve_runs = []
    c, w = time.process_time(), time.perf_counter()
    ge = S.grade_efficiency(flow, particles=args.curve_particles, seed=0, runs=curve_runs)
    cpu_curve, wall_curve = time.process_time() - c, time.perf_counter() - w
    rate_curve = _steps(curve_runs, dt) / cpu_curve
    # bench/dem.py's free-flight cases, one thread (warm-up outside the timing)
    grid = fields.Gridded.sample(fields.SolidBodyRotation(dem_bench.OMEGA),
                                 (-dem_bench.BOX, -dem_bench.BOX, -dem_bench.ZGRID),
                                 (dem_bench.BOX, dem_bench.BOX, dem_bench.ZGRID), (65, 65, 65))
    dem_rates = {}
    for case, fld in (("analytic", None), ("gridded", grid)):
        dem_bench.time_numba(100, fld, 2, False, 1, 1)
        dem_rates[case] = dem_bench.time_numba(10_000, fld, 200, False, 1, 2)[0]
    # free flight: 10 um particles in the chamber's field, no walls, 0.1 s
    x = inlet_positions(flow.geometry, 1e-5, args.particles, 0)
    p = T.Particles.create(x, 1e-5, 1550.0, velocity=flow.velocity("G", x))
    kw = dict(dt=dt, drag="sphere-drag", forces=("gravity", "buoyancy"), scheme="midpoint",
              threads=1, record_every=2000)
    T.track(flow.zone_field("G"), T.AIR, p, t_end=2 * dt, **kw)
    c = time.process_time()
    free = T.track(flow.zone_field("G"), T.AIR, p, t_end=0.1, **kw)
    cpu_free = time.process_time() - c
    steps_free = float(np.sum(np.where(np.isnan(free.exit_time), free.t_end, free.exit_time))
                       / dt)
    out = {"particles": args.particles, "study_cpu_s": cpu_study, "study_wall_s": wall_study,
           "study_particle_steps_per_cpu_s": rate_study,
           "curve_particles": args.curve_particles, "curve_sizes": len(ge["rows"]),
           "curve_cpu_s": cpu_curve, "curve_wall_s": wall_curve, "curve_d50_m": ge["d50_m"],
           "curve_particle_steps_per_cpu_s": rate_curve,
           "free_flight_particle_steps_per_cpu_s": steps_free / cpu_free,
           "cost_ratio_vs_free_flight": (steps_free / cpu_free) / rate_study,
           "bench_dem_free_flight_particle_steps_per_cpu_s": dem_rates,
           "projected_study_cpu_min_for_3000_particles": cpu_study / args.particles * 3000 / 60,
           "load_average": [load0, os.getloadavg()[0]]}
    if args.json:
        print(json.dumps(out))
        return out
    print(f"seed study, 3 sizes x {args.particles} particles, 0.72 s: {cpu_study:.1f} CPU s, "
          f"{rate_study:.3g} particle-steps/s (free flight {out['free_flight_particle_steps_per_cpu_s']:.3g}, "
          f"x{out['cost_ratio_vs_free_flight']:.3g})")
    print(f"  wall {wall_study:.1f} s")
    print(f"grade-efficiency curve, {len(ge['rows'])} sizes x {args.curve_particles} particles: "
          f"{cpu_curve:.1f} CPU s, wall {wall_curve:.1f} s, {rate_curve:.3g} particle-steps/s "
          f"(d50 {ge['d50_m']})")
    print(f"bench/dem.py free flight (1e4 particles, one thread): analytic "
          f"{dem_rates['analytic']:.3g}, gridded {dem_rates['gridded']:.3g} particle-steps/s; "
          f"the mill's study x{dem_rates['gridded'] / rate_study:.3g} and curve "
          f"x{dem_rates['gridded'] / rate_curve:.3g} slower than gridded")
    print(f"3000 particles: {out['projected_study_cpu_min_for_3000_particles']:.1f} CPU min "
          f"projected (target <= 3 min on 2 cores); load {load0:.1f} -> "
          f"{out['load_average'][1]:.1f}")
    return out


if __name__ == "__main__":
    main()
