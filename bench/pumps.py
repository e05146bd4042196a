"""Pump model timing: wall time per period and per Stokes solve at each resolution.

Target: the converged peristaltic figure (dipole on, >= 16 phase points) in <= 2 min on 2 cores.
Baseline measured in the same run: one plain Stokes solve (uniform body force, cold start) on the same
mesh, so the FCM overhead is reported as a ratio (FCM-coupled solve time / plain solve time).

    python bench/pumps.py                         # coarse, medium, fine; 16 phases; peristaltic
    python bench/pumps.py --resolutions fine --phases 16 --design peristaltic --json
    python bench/pumps.py --design gear --resolutions coarse,medium --phases 8   # figure-8 cavity
"""
import argparse
import json
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--design", default="peristaltic", choices=("peristaltic", "gear"))
    ap.add_argument("--resolutions", default="coarse,medium,fine")
    ap.add_argument("--phases", type=int, default=16)
    ap.add_argument("--no-dipole", action="store_true")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    from fullmodels.pumps.model import build_kinematics, build_mesh, get_solver, run_pump

    rows = []
    for res in args.resolutions.split(","):
        params = dict(design=args.design, resolution=res, phases=args.phases, dipole=not args.no_dipole)
        if args.design == "gear":
            params["cavity"] = "figure8"
        kin = build_kinematics(params)
        mesh = build_mesh(kin, res, cavity="figure8" if args.design == "gear" else "none")
        t0 = time.perf_counter()
        solver = get_solver(mesh, 1e-3)            # cached: run_pump below reuses it
        setup = time.perf_counter() - t0
        sol = solver.solve(uniform_force=(1.0, 0.0, 0.0))
        plain = sol.info["solve_time"]
        rec = run_pump(params)
        per_solve = rec["solve_time_s"] / max(rec["n_stokes_solves"], 1)
        window = rec["window_over_T"]
        rows.append(dict(
            design=args.design, resolution=res, cells=rec["cells"], n_dofs=rec["n_dofs"],
            sigma1_over_h=rec["sigma1_over_h"], phases=args.phases, setup_s=setup,
            plain_solve_s=plain, plain_solve_iterations=sol.info["iterations"],
            fcm_stokes_solves=rec["n_stokes_solves"], fcm_per_solve_s=per_solve,
            fcm_per_solve_over_plain=per_solve / plain,
            krylov_iterations_per_solve=rec["stokes_iterations"] / max(rec["n_stokes_solves"], 1),
            wall_time_window_s=rec["wall_time_s"], window_over_T=window,
            wall_time_full_period_equivalent_s=rec["wall_time_s"] / window,
            Q_over_a3omega=rec["Q_over_a3omega"],
        ))
        r = rows[-1]
        if not args.json:
            print(f"{res:7s} cells {r['cells']} dofs {r['n_dofs']:7d} sigma1/h {r['sigma1_over_h']:.2f} | "
                  f"setup {setup:6.2f}s plain solve {plain:6.3f}s ({r['plain_solve_iterations']} it) | "
                  f"FCM {r['fcm_stokes_solves']} solves, {per_solve:6.3f}s/solve "
                  f"(x{r['fcm_per_solve_over_plain']:.2f} plain, {r['krylov_iterations_per_solve']:.0f} it) | "
                  f"{args.phases} phases over {window:g}T: {rec['wall_time_s']:7.1f}s | "
                  f"Q/(a3w) {rec['Q_over_a3omega']:.4f}", flush=True)
    if args.json:
        print(json.dumps({"python": sys.version.split()[0], "cpus": os.cpu_count(), "rows": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
