"""The particle's interior viscosity ratio λ: λ = 0 (purely elastic, Villone 2019) against λ = 1
(the default), and what a point costs at each.

For every (β, Ca_e) asked for, one quasi-steady point on the focusing path (the diagonal at
``--fraction`` of the available distance, default 0.6) at the campaigns' resolution (coarse
particle, coarse FEM walls, ±Q) for both λ: the radial migration velocity v_r = (v_y + v_z)/√2
with its error estimate, the Taylor deformation, the orientation, the CPU time of the point
(``time.process_time``: one thread, independent of other jobs on the machine, unlike wall time)
and the RKC stage count. With ``--focus`` also the focusing length (7 diagonal points each,
``focusing_length``) of each (β, Ca_e) and λ. Prints a markdown table and, with ``--json``, the
rows as JSON.

Run single-threaded (the numbers in docs/migration.md were measured so)::

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 NUMBA_NUM_THREADS=1 \\
        python bench/migration_viscosity_ratio.py            # the four points of Villone (2019)
    ... --points 0.2:0.001 0.2:0.003 0.2:0.03                # the other Ca_e levels of the plan
    ... --focus                                              # + L_focus (~8 min per λ)
"""
import argparse
import json
import math
import time

from fullmodels.migration import migration as mig
from problems.migration import available_distance

SEED_POINTS = ("0.3:0.1", "0.3:0.01", "0.1:0.1", "0.1:0.01")   # Villone (2019)'s (β, Ca_e)
RATIOS = (1.0, 0.0)


def radial(r):
    return (r["v_y"] + r["v_z"]) / math.sqrt(2.0)


def point(beta, ca, fraction, lam):
    d = float(available_distance(beta))
    t0 = time.process_time()
    r = mig.quasi_steady_velocity(beta, ca, fraction * d, fraction * d,
                                  interior_viscosity_ratio=lam)
    return dict(v_r=radial(r), v_error=r["v_error"], deformation=r["deformation"],
                orientation_deg=r["orientation_deg"], stages=r["stages"],
                cpu_s=time.process_time() - t0, y=r["y"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", nargs="+", default=list(SEED_POINTS), metavar="BETA:CA")
    ap.add_argument("--fraction", type=float, default=0.6,
                    help="diagonal position, fraction of the available distance (default 0.6)")
    ap.add_argument("--focus", action="store_true", help="also the focusing lengths")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    rows = []
    for item in args.points:
        beta, ca = (float(v) for v in item.split(":"))
        row = dict(beta=beta, ca=ca, fraction=args.fraction)
        for lam in RATIOS:
            row[f"lambda={lam:g}"] = point(beta, ca, args.fraction, lam)
            if args.focus:
                t0 = time.process_time()
                f = mig.focusing_length(beta, ca, interior_viscosity_ratio=lam)
                row[f"lambda={lam:g}"].update(
                    L_focus=f["L_focus_over_H"], L_focus_error=f["L_focus_error"],
                    L_focus_point_error=f["L_focus_point_error"],
                    focus_cpu_s=time.process_time() - t0)
        rows.append(row)
    print("| β | Ca_e | y = z | v_r, λ = 1 | v_r, λ = 0 | ratio | D (λ = 1 / 0) | θ (°) | CPU s |"
          + (" L_focus λ = 1 | L_focus λ = 0 | ratio |" if args.focus else ""))
    print("|---" * (9 + 3 * args.focus) + "|")
    for row in rows:
        a, b = row["lambda=1"], row["lambda=0"]
        line = (f"| {row['beta']:g} | {row['ca']:g} | {a['y']:.4f} | {a['v_r']:.4e} ± "
                f"{a['v_error']:.1e} | {b['v_r']:.4e} ± {b['v_error']:.1e} | "
                f"{b['v_r'] / a['v_r']:.4f} | {a['deformation']:.4f} / {b['deformation']:.4f} | "
                f"{a['orientation_deg']:.1f} / {b['orientation_deg']:.1f} | "
                f"{a['cpu_s']:.1f} / {b['cpu_s']:.1f} |")
        if args.focus:
            line += (f" {a['L_focus']:.4g} | {b['L_focus']:.4g} | "
                     f"{b['L_focus'] / a['L_focus']:.4f} |")
        print(line)
    if args.json:
        print(json.dumps(rows))


if __name__ == "__main__":
    main()
