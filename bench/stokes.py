"""Benchmark of the Q2-Q1 Stokes solver against a pyamg SA-CG Poisson solve of the same size.

Each grid size runs in its own subprocess so that the peak resident memory (``ru_maxrss``) belongs
to that size alone. Problem: square duct H = 1, periodic in x, n x n x n cubic cells (length 1 along
x too), viscosity 1, a body force with a non-gradient and a gradient part,
f = (1 + sin(2 pi y) cos(3 z), cos(2 pi x) z, x y), FGMRES to relative residual 1e-8.
Baseline, measured in the same subprocess right after: pyamg smoothed-aggregation solver on the
7-point Poisson matrix (``pyamg.gallery.poisson``) with about as many unknowns as the Stokes system,
CG acceleration, tolerance 1e-8, set-up and solve timed separately.

Wall-clock and process CPU times are both printed: the CPU shares the machine with other jobs, so
the load average before each size is printed too (CPU time is the less load-sensitive figure; BLAS is
limited to one thread inside the solver, pyamg's Poisson set-up may use more).

Targets: iterations grow < 30% per 8x DOFs; Stokes (set-up + solve) <= 4x Poisson;
<= 2 kB peak memory per DOF; 1M DOFs to 1e-8 in <= 30 s of set-up + solve on 2 cores.
"Set-up" = assembly + AMG set-up.

    python bench/stokes.py                    # cells 12 18 24 36 (41k ... 1.1M DOFs)
    python bench/stokes.py --cells 8 12 16    # quick
    python bench/stokes.py --json out.json
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time


def _one(n):
    import numpy as np

    from fullmodels.fem import BoxMesh, StokesSolver

    import pyamg  # noqa: F401  (imported before the baseline reading)

    base_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    mesh = BoxMesh((1.0, 1.0, 1.0), (n, n, n), periodic=(True, False, False))
    c0 = time.process_time()
    solver = StokesSolver(mesh, 1.0, tol=1e-8)
    c1 = time.process_time()

    def f(x):
        return np.stack([1 + np.sin(2 * np.pi * x[:, 1]) * np.cos(3 * x[:, 2]),
                         np.cos(2 * np.pi * x[:, 0]) * x[:, 2], x[:, 0] * x[:, 1]], axis=1)

    load = solver.body_force_load(f)
    c2 = time.process_time()
    sol = solver.solve(load=load)
    c3 = time.process_time()
    rss_stokes = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024   # Linux: kB
    out = {"cells": n, "dofs": int(solver.n_unknowns), "assembly_s": solver.timings["assembly"],
           "amg_setup_s": solver.timings["amg_setup"], "iterations": int(sol.info["iterations"]),
           "solve_s": sol.info["solve_time"], "residual": sol.info["residual"],
           "peak_rss_bytes": int(rss_stokes), "baseline_rss_bytes": int(base_rss), "amg_levels": solver.amg.n_levels,
           "amg_operator_complexity": solver.amg.operator_complexity,
           "setup_cpu_s": c1 - c0, "solve_cpu_s": c3 - c2}
    del solver, sol, load

    import pyamg

    m = max(2, round(out["dofs"] ** (1.0 / 3.0)))
    A = pyamg.gallery.poisson((m, m, m), format="csr")
    b = np.random.default_rng(0).standard_normal(A.shape[0])
    c0 = time.process_time()
    t0 = time.perf_counter()
    ml = pyamg.smoothed_aggregation_solver(A)
    t1 = time.perf_counter()
    res = []
    ml.solve(b, tol=1e-8, accel="cg", residuals=res, maxiter=500)
    t2 = time.perf_counter()
    c2 = time.process_time()
    out.update({"poisson_unknowns": int(A.shape[0]), "poisson_setup_s": t1 - t0, "poisson_solve_s": t2 - t1,
                "poisson_iterations": len(res) - 1, "poisson_cpu_s": c2 - c0})
    print("RESULT " + json.dumps(out), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cells", type=int, nargs="+", default=[12, 18, 24, 36])
    ap.add_argument("--one", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--json", help="also write the rows to this JSON file")
    args = ap.parse_args(argv)
    if args.one is not None:
        _one(args.one)
        return 0
    env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1"))
    rows = []
    for n in args.cells:
        load = os.getloadavg()[0]
        p = subprocess.run([sys.executable, __file__, "--one", str(n)], capture_output=True, text=True, env=env)
        line = [ln for ln in p.stdout.splitlines() if ln.startswith("RESULT ")]
        if p.returncode != 0 or not line:
            print(p.stdout, p.stderr, file=sys.stderr)
            raise SystemExit(f"size {n} failed (exit {p.returncode})")
        r = json.loads(line[0][7:])
        r["load_before"] = load
        rows.append(r)
        st = r["assembly_s"] + r["amg_setup_s"] + r["solve_s"]
        po = r["poisson_setup_s"] + r["poisson_solve_s"]
        print(f"cells {n:3d}  DOFs {r['dofs']:>9,d}  assembly {r['assembly_s']:6.2f} s  AMG setup "
              f"{r['amg_setup_s']:6.2f} s  its {r['iterations']:3d}  solve {r['solve_s']:6.2f} s  "
              f"peak {r['peak_rss_bytes'] / 1e9:5.2f} GB ({r['peak_rss_bytes'] / r['dofs']:5.0f} B/DOF)  | "
              f"Poisson {r['poisson_unknowns']:,d}: setup {r['poisson_setup_s']:5.2f} s solve "
              f"{r['poisson_solve_s']:5.2f} s ({r['poisson_iterations']} its)  | Stokes/Poisson "
              f"{st / po:4.2f}  | CPU s: Stokes {r['setup_cpu_s'] + r['solve_cpu_s']:.1f}, Poisson "
              f"{r['poisson_cpu_s']:.1f}  | load {load:.1f}", flush=True)
    print("\ntargets:")
    import math
    for i, a in enumerate(rows):
        for b in rows[i + 1:]:
            ratio = b["dofs"] / a["dofs"]
            if 6 <= ratio <= 11:
                g = (b["iterations"] / a["iterations"]) ** (math.log(8) / math.log(ratio)) - 1
                print(f"  iteration growth per 8x DOFs ({a['dofs']:,d} -> {b['dofs']:,d}): {100 * g:+.0f}% "
                      f"(target < +30%)")
    for r in rows:
        st = r["assembly_s"] + r["amg_setup_s"] + r["solve_s"]
        po = r["poisson_setup_s"] + r["poisson_solve_s"]
        print(f"  {r['dofs']:>9,d} DOFs: Stokes/Poisson (setup+solve) {st / po:.2f} (target <= 4); "
              f"{r['peak_rss_bytes'] / r['dofs'] / 1e3:.2f} kB/DOF (target <= 2; "
              f"{(r['peak_rss_bytes'] - r['baseline_rss_bytes']) / r['dofs'] / 1e3:.2f} net of the "
              f"{r['baseline_rss_bytes'] / 1e9:.2f} GB interpreter baseline); setup+solve {st:.1f} s"
              + (" (target <= 30 s at 1M)" if r["dofs"] >= 1e6 else ""))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
