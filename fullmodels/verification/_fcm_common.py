"""Shared set-up for the FCM verification cases (not a case module: leading underscore)."""
from __future__ import annotations

import math
import time

from fullmodels.fcm.theory import sigma_monopole


def cells_for(length, a, sigma_over_h):
    """Number of cells along ``length`` so that sigma1/h >= sigma_over_h."""
    return max(2, int(math.ceil(length * sigma_over_h / sigma_monopole(a) - 1e-9)))


def make_system(lengths, cells, periodic, a, mu=1.0, dipole=True, wall_rule="truncate", tol=1e-6,
                solver_tol=1e-8):
    """(mesh, StokesSolver, FCMSystem) on a box; returns also the set-up time."""
    from fullmodels.fcm import FCMSystem
    from fullmodels.fem.mesh import BoxMesh
    from fullmodels.fem.stokes import StokesSolver

    t0 = time.perf_counter()
    mesh = BoxMesh(tuple(lengths), tuple(cells), tuple(periodic))
    solver = StokesSolver(mesh, mu, tol=solver_tol)
    fcm = FCMSystem(solver, a, dipole=dipole, wall_rule=wall_rule, tol=tol)
    return mesh, solver, fcm, time.perf_counter() - t0


def run_info(res, mesh, fcm, t_setup, t_solve):
    return {"velocity_dofs": 3 * mesh.n_nodes, "sigma1_over_h": round(fcm.sigma_over_h, 4),
            "stokes_solves": res.stokes_solves, "stokes_iterations": res.stokes_iterations,
            "moment_cg_iterations": res.stresslet_iterations, "setup_s": round(t_setup, 2),
            "solve_s": round(t_solve, 2)}
