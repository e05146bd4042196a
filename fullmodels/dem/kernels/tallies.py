"""Per-wall impact tallies accumulated in the kernels, one row per (particle, wall), nothing
capped (the per-particle impact log keeps only the first ``max_impacts``).

Columns (``T_*``, :mod:`fullmodels.dem.tally_layout`): impact count; sum, sum of squares and maximum of the normal impact speed
(``-v_n`` at first contact, as logged) and of the tangential one; the sum of the impact kinetic
energy ½ m (v_n² + v_t²) of the relative motion; the largest normal contact force over every
sub-step in contact; then one column per erosion model of :data:`fullmodels.dem.erosion.
EROSION_MODELS` (the sum of its indicator; every registered model is tallied, the code adding
them is generated from the registry). Rows of one particle are written only by the thread that
advances it, so the drivers' parallel blocks need no atomics; :func:`fullmodels.dem.tracking.track`
reduces them over the particles.
"""
import numba

from .. import erosion as _erosion
from ..tally_layout import (N_TALLY, T_COUNT, T_ENERGY, T_EROSION, T_FORCE_MAX,  # noqa: F401
                            T_VN, T_VN2, T_VN_MAX, T_VT, T_VT2, T_VT_MAX)
from .common import jit_inline

_MODELS = sorted(_erosion.EROSION_MODELS.values(), key=lambda m: m.model_id)
assert [m.model_id for m in _MODELS] == list(range(len(_MODELS)))


def _erosion_adder(functions):
    """``add(tally, i, k, m, vn, vt)``: tally[i, k, T_EROSION + e] += functions[e](m, vn, vt) for
    every model e, as a chain of inlined links (one per registry entry)."""
    functions = tuple(functions)

    def link(e):
        fn = functions[e]
        col = T_EROSION + e
        if e == len(functions) - 1:
            @numba.njit(inline="always")
            def add(tally, i, k, m, vn, vt):
                tally[i, k, col] += fn(m, vn, vt)
            return add
        rest = link(e + 1)

        @numba.njit(inline="always")
        def add(tally, i, k, m, vn, vt):
            tally[i, k, col] += fn(m, vn, vt)
            rest(tally, i, k, m, vn, vt)
        return add

    return link(0)


# inlined into the chain: no dispatcher of their own to compile (one call site each)
_add_erosion = _erosion_adder(jit_inline(m.indicator_fn) for m in _MODELS)


@jit_inline
def tally_impact(tally, i, k, m, vn, vt):
    """A new contact of particle i (mass m) with wall k at normal speed vn (> 0 approaching) and
    tangential speed vt."""
    tally[i, k, T_COUNT] += 1.0
    tally[i, k, T_VN] += vn
    tally[i, k, T_VN2] += vn * vn
    if vn > tally[i, k, T_VN_MAX]:
        tally[i, k, T_VN_MAX] = vn
    tally[i, k, T_VT] += vt
    tally[i, k, T_VT2] += vt * vt
    if vt > tally[i, k, T_VT_MAX]:
        tally[i, k, T_VT_MAX] = vt
    tally[i, k, T_ENERGY] += 0.5 * m * (vn * vn + vt * vt)
    _add_erosion(tally, i, k, m, max(vn, 0.0), vt)
