"""FCM spreading + averaging throughput in Gaussian point-evaluations per second (target >= 2e7 per
core), numba kernels vs a numpy baseline measured in the same run.

Grid: the peristaltic-pump channel of Liu, Maxey & Karniadakis (2004), section 3 (24 x 6 x 4 um,
periodic in x, walls in y and z), six beads a = 1.5 um at their t = 0 positions (eqs. 12-13), Q2
hexahedra at sigma1/h = 1.0 and 1.8 (around the accuracy levels of docs/architecture.md, FCM
layer: 1 % for rotations and stresslets needs sigma1/h >~ 1.1). A "Gaussian point evaluation" is one
quadrature point of one element near one bead: both envelopes Delta(sigma1), Delta(sigma2)
(Liu, Maxey & Karniadakis 2004, eq. 4) evaluated there and contracted with the 27 Q2 basis values and their gradients.

Timed phases (best of ``--repeat``, numba at 1 thread):
* ``build``: Gaussian evaluation + basis contraction for all beads + sparse operator assembly
  (:meth:`fullmodels.fcm.FCMSystem.stencil`, once per configuration);
* ``apply``: one spreading (monopoles + dipoles -> nodal load) and one averaging (V, grad u ->
  Omega, strain) with the built operators (done once per Stokes solve);
* ``kernel``: the numba moment kernels alone: ``points`` evaluates both Gaussians at every
  quadrature point (27 per element; the path for any mesh), ``tensor`` is the per-axis factorised
  kernel used on axis-aligned uniform boxes (same sums, 3 x 2 one-dimensional exponentials per element
  and axis); for ``tensor`` the rate counts the equivalent quadrature points;
* ``numpy baseline``: the same kernel written with numpy (np.exp + einsum) on the same points.
Throughput = stencil points / time. The headline is build + one apply (one configuration, one solve).

Run: ``python bench/fcm.py [--repeat 3]``
"""
import argparse
import math
import os
import time

os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")

import numpy as np  # noqa: E402


def numpy_moments(points, weights, centres, phi, dphi0, s1, s2):
    r2 = np.sum((points - centres[:, None, :]) ** 2, axis=-1)
    g1 = weights * (2 * math.pi * s1 * s1) ** -1.5 * np.exp(-0.5 * r2 / (s1 * s1))
    g2 = weights * (2 * math.pi * s2 * s2) ** -1.5 * np.exp(-0.5 * r2 / (s2 * s2))
    return g1 @ phi, np.einsum("eq,qaj->eaj", g2, dphi0, optimize=True), g1.sum(), g2.sum()


def best(fn, repeat):
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    import numba
    numba.set_num_threads(1)
    from fullmodels.fcm import FCMSystem
    from fullmodels.fcm import kernels as K
    from fullmodels.fem.mesh import BoxMesh

    a = 1.5
    s1 = a / math.sqrt(math.pi)
    n = np.arange(6)
    Y = np.stack([np.array([7, 9.7, 12.4, 15.1, 17.8, 20.5]), 1.5 * np.sin((n - 1) * np.pi / 2),
                  np.zeros(6)], axis=1)

    class _Solver:     # FCMSystem needs only mesh and viscosity for the stencil
        def __init__(self, mesh):
            self.mesh, self.viscosity = mesh, 1e-3

    print(f"{'sigma1/h':>8} {'nodes':>8} {'points':>9} {'build s':>9} {'apply s':>9} {'build+apply pts/s':>18} "
          f"{'points-kernel pts/s':>19} {'tensor pts/s':>13} {'numpy pts/s':>12} {'points/numpy':>12} "
          f"{'build(points) pts/s':>19}")
    for soh in (1.0, 1.8):
        h = s1 / soh
        L = (24.0, 6.0, 4.0)
        cells = tuple(int(math.ceil(x / h)) for x in L)
        mesh = BoxMesh(L, cells, (True, False, False), origin=(0.0, -3.0, -2.0))
        fcm = FCMSystem(_Solver(mesh), a)
        fcm.stencil(Y + 1e-9)                  # JIT warm-up (cached on disk after the first run)

        def build():
            fcm._cache_key = None
            return fcm.stencil(Y)
        t_build = best(build, args.repeat)
        st = fcm.stencil(Y)
        u = np.random.default_rng(0).standard_normal((mesh.n_nodes, 3))
        F = np.ones((6, 3))
        G = np.random.default_rng(1).standard_normal((6, 3, 3))
        t_apply = best(lambda: (st.spread(F, G), st.average(u)), args.repeat)
        # kernel alone and numpy baseline, on the same element lists
        data = []
        for Yn in Y:
            el, sh = mesh.elements_near(Yn, fcm.cutoff * s1)
            pts, w = mesh.element_quadrature(el)
            phi, dphi = mesh.basis_at_quadrature(el)
            data.append((pts, w, Yn[None] + sh, np.ascontiguousarray(phi), np.ascontiguousarray(dphi[0])))
        npts = sum(d[1].size for d in data)
        t_k = best(lambda: [K.envelope_moments_uniform(*d, s1, fcm.sigma2) for d in data], args.repeat)
        t_np = best(lambda: [numpy_moments(*d, s1, fcm.sigma2) for d in data], args.repeat)
        from fullmodels.fem import q2 as Q
        xi, wq = Q.gauss_1d(3)
        L1, dL1 = Q.q2_1d(xi)
        tens = []
        for Yn in Y:
            el, sh = mesh.elements_near(Yn, fcm.cutoff * s1)
            tens.append(np.ascontiguousarray(mesh.element_lower_corner(el) - (Yn[None] + sh)))
        hh = np.asarray(mesh.h)
        K.envelope_moments_tensor(tens[0], hh, xi, wq, L1, dL1, Q.Q2_LOCAL, s1, fcm.sigma2)
        t_t = best(lambda: [K.envelope_moments_tensor(o, hh, xi, wq, L1, dL1, Q.Q2_LOCAL, s1, fcm.sigma2)
                            for o in tens], args.repeat)
        fcm_p = FCMSystem(_Solver(mesh), a, kernel="points")
        fcm_p.stencil(Y + 1e-9)

        def build_p():
            fcm_p._cache_key = None
            return fcm_p.stencil(Y)
        t_build_p = best(build_p, args.repeat)
        c_ref = numpy_moments(*data[0], s1, fcm.sigma2)
        c_nb = K.envelope_moments_uniform(*data[0], s1, fcm.sigma2)
        assert np.allclose(c_ref[0], c_nb[0], rtol=1e-10, atol=1e-14)
        print(f"{soh:8.2f} {mesh.n_nodes:8d} {st.n_points:9d} {t_build:9.4f} {t_apply:9.4f} "
              f"{st.n_points / (t_build + t_apply):18.3e} {npts / t_k:19.3e} {npts / t_t:13.3e} {npts / t_np:12.3e} "
              f"{t_np / t_k:12.1f} {st.n_points / t_build_p:19.3e}")


if __name__ == "__main__":
    main()
