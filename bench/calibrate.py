"""Campaign throughput and surrogate evaluation rate.

1. Campaign throughput (points per hour) on the toy model (calibration.toy_models, a point costs
   ``--cost`` seconds: ``spin`` burns CPU, ``sleep`` waits) with 1 and 2 local worker processes
   and a 2-worker dask LocalCluster; parallel efficiency = T(1 worker) / (2 T(2 workers)),
   target >= 80 %. The real full models are not plugged in yet: this measures the engine
   (scheduling, record writing), not a physics model.
2. Surrogate evaluation rate (evaluations per second, 1e6 points) of rom.migration_velocity
   (fixed and varying parameters), rom.focusing_length (table and quadrature) and
   rom.pump_flow_rate, on the shipped artifacts (toy ones before they ship); target >= 1e6/s.
3. Toy "full model" point vs one surrogate query (real full-model points: their records carry
   elapsed_s; run partrom calibrate NAME --plan quick).

    python bench/calibrate.py [--points 16] [--cost 0.25] [--mode spin|sleep] [--json]
"""
import argparse
import json
import os
import shutil
import sys
import tempfile
import time


def _throughput(n, cost, mode, tmp):
    from calibration.campaign import Campaign, run_campaign
    from calibration.toy_models import TOY_PUMP

    pts = [{"width_over_a": 2.0 + 0.5 * i} for i in range(n)]
    out = {}
    for label, kw in (("local, 1 worker", {"workers": 1}), ("local, 2 workers", {"workers": 2}),
                      ("dask LocalCluster, 2 workers", {"dask_local": 2})):
        c = Campaign("bench", TOY_PUMP, pts,
                     resolution={mode: cost, "bench": label})
        d = os.path.join(tmp, label.replace(" ", "_").replace(",", ""))
        t0 = time.perf_counter()
        try:
            r = run_campaign(c, d, **kw)
        except RuntimeError as exc:  # distributed missing
            out[label] = {"error": str(exc)}
            continue
        dt = time.perf_counter() - t0
        steady = dt - r.setup_s - r.teardown_s
        out[label] = {"seconds": dt, "setup_s": r.setup_s, "teardown_s": r.teardown_s,
                      "steady_s": steady, "points": len(r.ran),
                      "points_per_hour": len(r.ran) / dt * 3600,
                      "points_per_hour_steady": len(r.ran) / steady * 3600}
    t1 = out["local, 1 worker"].get("seconds")
    for label in ("local, 2 workers", "dask LocalCluster, 2 workers"):
        if t1 and "seconds" in out[label]:
            v = out[label]
            v["parallel_efficiency"] = t1 / (2 * v["seconds"])
            v["parallel_efficiency_steady"] = t1 / (2 * v["steady_s"])
    out["ideal_seconds_1_worker"] = n * cost
    return out


def _rates(tmp, n=10 ** 6):
    import numpy as np

    import rom
    from calibration.toy_models import build_toy_artifacts

    from rom.artifact import default_artifact_dir

    shipped = default_artifact_dir()
    if (shipped / "migration.json").exists() and (shipped / "pump-peristaltic.json").exists():
        mig, pump = rom.default_artifact("migration"), rom.default_artifact("pump-peristaltic")
    else:  # before the surrogates ship
        arts = build_toy_artifacts(tmp)
        mig, pump = rom.load_artifact(arts["migration"]), rom.load_artifact(arts["pump"])
    rng = np.random.default_rng(0)
    b = np.exp(rng.uniform(np.log(0.1), np.log(0.3), n))
    c = np.exp(rng.uniform(np.log(1e-3), np.log(0.1), n))
    from problems.migration import available_distance

    d = available_distance(b)
    y, z = rng.uniform(-0.9, 0.9, (2, n)) * d
    y2, z2 = rng.uniform(-0.9, 0.9, (2, n)) * 0.4
    W = rng.uniform(3.3e-6, 19.9e-6, n)  # inside the shipped pump domain, 3.2-20 um
    cases = {
        "migration_velocity, fixed (beta, ca)": (lambda: rom.migration_velocity(
            y2, z2, 0.2, 0.01, artifact=mig), n),
        "migration_velocity, varying (beta, ca)": (lambda: rom.migration_velocity(
            y, z, b, c, artifact=mig), n),
        "focusing_length, table": (lambda: rom.focusing_length(b, c, artifact=mig), n),
        "focusing_length, quadrature (48 nodes)": (lambda: rom.focusing_length(
            b[:20000], c[:20000], artifact=mig, method="quadrature"), 20000),
        "pump_flow_rate": (lambda: rom.pump_flow_rate("peristaltic", W, 1.5e-6, 2.0,
                                                     artifact=pump), n),
        "focusing_length, one scalar query": (lambda: rom.focusing_length(0.3, 0.1,
                                                                        artifact=mig), 1),
    }
    out = {"artifacts": [mig.id, pump.id]}
    for label, (f, m) in cases.items():
        f()
        reps = 1 if m > 1 else 2000
        t0 = time.perf_counter()
        for _ in range(reps):
            f()
        dt = (time.perf_counter() - t0) / reps
        out[label] = {"evaluations_per_s": m / dt, "seconds_per_call": dt, "n": m}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=16)
    ap.add_argument("--cost", type=float, default=0.25, help="seconds per toy point")
    ap.add_argument("--mode", choices=("spin", "sleep"), default="spin")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    tmp = tempfile.mkdtemp(prefix="partrom-bench-cal-")
    try:
        res = {"cpus": os.cpu_count(), "load_average": os.getloadavg(),
               "campaign": _throughput(a.points, a.cost, a.mode, tmp), "mode": a.mode,
               "surrogate": _rates(os.path.join(tmp, "arts"))}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    toy_cost = a.cost
    one = res["surrogate"]["focusing_length, one scalar query"]["seconds_per_call"]
    res["toy_model_vs_surrogate_time_ratio"] = toy_cost / one
    # real full-model points: the elapsed times the kept campaign records carry
    import glob
    here = os.path.dirname(os.path.abspath(__file__))
    times = [json.load(open(f, encoding="utf-8"))["elapsed_s"] for f in
             glob.glob(os.path.join(here, "..", "campaigns", "migration-default", "records",
                                    "*.json"))]
    if times:
        res["migration_point_mean_s"] = sum(times) / len(times)
        res["migration_point_vs_surrogate_time_ratio"] = res["migration_point_mean_s"] / one
    if a.json:
        print(json.dumps(res, indent=1))
        return 0
    print(f"campaign throughput: {a.points} toy points of {a.cost} s ({a.mode}), "
          f"{res['cpus']} cpus, load average {res['load_average'][0]:.1f}")
    for k, v in res["campaign"].items():
        if isinstance(v, dict) and "seconds" in v:
            eff = (f"  efficiency {100 * v['parallel_efficiency']:.0f} % "
                   f"({100 * v['parallel_efficiency_steady']:.0f} % without "
                   f"{v['setup_s']:.2f} s start + {v['teardown_s']:.2f} s shutdown)") \
                if "parallel_efficiency" in v else ""
            print(f"  {k:32s} {v['seconds']:6.2f} s  {v['points_per_hour']:9.0f} points/h{eff}")
        elif isinstance(v, dict):
            print(f"  {k:32s} {v['error']}")
    print(f"  (ideal with 1 worker: {res['campaign']['ideal_seconds_1_worker']:.2f} s; "
          f"target efficiency >= 80 %)")
    print(f"surrogate evaluation rate (target >= 1e6/s), artifacts {', '.join(res['surrogate']['artifacts'])}:")
    for k, v in res["surrogate"].items():
        if k == "artifacts":
            continue
        print(f"  {k:42s} {v['evaluations_per_s']:10.3g} /s  ({v['seconds_per_call'] * 1e3:.3g} "
              f"ms per call of {v['n']})")
    print(f"toy 'full model' point / one surrogate query: {res['toy_model_vs_surrogate_time_ratio']:.3g}"
          f" (toy point cost set by --cost)")
    if "migration_point_vs_surrogate_time_ratio" in res:
        print(f"migration full-model point (mean {res['migration_point_mean_s']:.1f} s over the "
              f"kept campaign records) / one focusing-length query: "
              f"{res['migration_point_vs_surrogate_time_ratio']:.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
