"""Fluid velocity fields in the kernels: the ``kernel`` functions of the field kinds of
:data:`fullmodels.dem.fields.FIELD_KINDS`, compiled by numba and dispatched by kind index.

``field_eval(kind, fp, grid, x0, x1, x2)`` -> ``(ok, u0, u1, u2, J00, J01, J02, J10, ..., J22)``
(``J[i][j] = du_i/dx_j``; ``ok`` False outside a gridded field's box);
``field_velocity(...)`` -> ``(ok, u0, u1, u2)`` written without early returns where the kind
provides ``kernel_velocity`` (the vectorised driver). ``kind`` is
:func:`fullmodels.dem.fields.kind_id` of the field's name.
"""
import numba
import numpy as np

from .. import fields as _fields
from .common import jit, jit_call, jit_inline, registry_select

_KINDS = tuple(_fields.FIELD_KINDS.values())
_EVAL = tuple((jit_inline if getattr(cls, "kernel_inline", True) else jit)(cls.kernel)
              for cls in _KINDS)
_eval_select = registry_select(_EVAL, 5, "field_eval_select")


def _first_four(evaluate):
    @numba.njit(inline="always")
    def velocity(fp, grid, x0, x1, x2):
        r = evaluate(fp, grid, x0, x1, x2)
        return r[0], r[1], r[2], r[3]
    return velocity


_velocity_select = registry_select(
    (jit_inline(cls.kernel_velocity) if hasattr(cls, "kernel_velocity") else _first_four(ev)
     for cls, ev in zip(_KINDS, _EVAL)), 5, "field_velocity_select")


@jit_call
def field_eval(kind, fp, grid, x0, x1, x2):
    """Velocity and gradient of field kind ``kind`` at one point (only that kind's kernel is
    compiled where ``kind`` is a compile-time constant: :func:`.common.registry_select`)."""
    return _eval_select(kind, (fp, grid, x0, x1, x2))


@jit_inline
def field_velocity(kind, fp, grid, x0, x1, x2):
    """(ok, u0, u1, u2) of field kind ``kind`` at one point, branch-free where the kind allows
    (the vectorised driver passes ``kind`` as a compile-time constant, so only that kind's kernel
    is inlined: :func:`.common.registry_select`)."""
    return _velocity_select(kind, (fp, grid, x0, x1, x2))


@jit
def field_eval_many(kind, fp, grid, x):
    """``field_eval`` at the points ``x (n, 3)``: ``u (n, 3)``, ``J (n, 3, 3)``, NaN where not ok
    (the tests' entry point)."""
    n = x.shape[0]
    u = np.empty((n, 3))
    J = np.empty((n, 3, 3))
    for i in range(n):
        r = field_eval(kind, fp, grid, x[i, 0], x[i, 1], x[i, 2])
        if not r[0]:
            u[i, :] = np.nan
            J[i, :, :] = np.nan
            continue
        u[i, 0], u[i, 1], u[i, 2] = r[1], r[2], r[3]
        J[i, 0, 0], J[i, 0, 1], J[i, 0, 2] = r[4], r[5], r[6]
        J[i, 1, 0], J[i, 1, 1], J[i, 1, 2] = r[7], r[8], r[9]
        J[i, 2, 0], J[i, 2, 1], J[i, 2, 2] = r[10], r[11], r[12]
    return u, J
