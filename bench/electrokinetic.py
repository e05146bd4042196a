"""Electrokinetic full model: cost of one trajectory and of its Laplace solve.

1. One trajectory through the default sorter (r1 = 60, r2 = 120 um, r_p = 10 um, E = 30 kV/m)
   at the resolution checked in docs/electrokinetic.md (25 um far, 2 um at the particle),
   midpoint rule with 10 um steps: wall time, steps, positions solved (each position: gmsh mesh,
   one Laplace solve, one P2 gradient projection, one Stokes factorisation and four Stokes
   back-substitutions; a soft particle adds a mesh, a Laplace solve and a neo-Hookean Newton solve
   per shape iteration). Rigid by default, ``--shear-modulus G`` (Pa) for the soft particle.
   Target <= 2 min on 2 cores. ``--positions N`` instead times N rigid positions along the inlet
   channel and reports the per-position cost.
2. The Laplace solve of one position (scikit-fem P2 assembly + SuperLU) against a pyamg
   smoothed-aggregation solve of the P1 Poisson problem of the same number of unknowns on a
   square grid (pyamg.gallery.poisson), in the same run: ratio reported.

    python bench/electrokinetic.py [--positions N] [--json]
"""
import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _laplace_vs_pyamg():
    import numpy as np
    import pyamg

    from fullmodels.electrokinetic import geometry, meshing, potential
    from fullmodels.electrokinetic.discretisation import Discretisation

    dev = geometry.SortingDevice()
    c = (-160e-6, 20e-6)
    tagged = meshing.load_or_build(dev.domain(geometry.circle_hole(c, 10e-6), c), 25e-6, 2e-6, 4.0)
    disc = Discretisation(tagged)
    t0 = time.perf_counter()
    potential.solve_potential(disc, {"inlet": 1.0, "outlet_lower": 0.0, "outlet_upper": 0.0})
    t_fem = time.perf_counter() - t0
    n = int(np.sqrt(disc.scalar.N))
    A = pyamg.gallery.poisson((n, n), format="csr")
    b = np.ones(A.shape[0])
    t0 = time.perf_counter()
    ml = pyamg.smoothed_aggregation_solver(A)
    ml.solve(b, tol=1e-10)
    t_amg = time.perf_counter() - t0
    return {"unknowns_p2": int(disc.scalar.N), "unknowns_pyamg": int(A.shape[0]),
            "laplace_s": t_fem, "pyamg_poisson_s": t_amg, "ratio": t_fem / t_amg}


def _trajectory(positions, shear_modulus=None):
    import numpy as np

    from fullmodels.electrokinetic import geometry, trajectory
    from fullmodels.electrokinetic.model import Electrokinetics

    dev = geometry.SortingDevice()
    t0 = time.perf_counter()
    if positions:
        phi0 = trajectory.inlet_potential(dev, 30e3, 25e-6)
        for k in range(positions):
            trajectory.velocity_at(dev, Electrokinetics(), 10e-6, (-200e-6 + 10e-6 * k, 20e-6), phi0,
                                   25e-6, 2e-6)
        wall = time.perf_counter() - t0
        return {"positions": positions, "wall_s": wall, "per_position_s": wall / positions}
    tr = trajectory.particle_trajectory(dev, 10e-6, (-160e-6, 20e-6), 30e3, h=25e-6,
                                        h_particle=2e-6, step=10e-6, shear_modulus=shear_modulus)
    wall = time.perf_counter() - t0
    return {"shear_modulus_Pa": shear_modulus, "steps": len(tr.t), "positions": tr.solves,
            "shape_iterations": tr.shape_iterations, "wall_s": wall,
            "per_position_s": wall / tr.solves, "outlet": tr.outlet,
            "exit_position_m": tr.exit_position_m, "target_s": 120.0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--positions", type=int, default=0, help="time N positions instead of a full path")
    ap.add_argument("--shear-modulus", type=float, default=None,
                    help="Pa: time the soft particle's path (default: rigid)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    out = {"load_average": os.getloadavg()[0], "laplace": _laplace_vs_pyamg(),
           "trajectory": _trajectory(a.positions, a.shear_modulus)}
    print(json.dumps(out, indent=None if a.json else 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
