"""What every kernel module shares: the numba decorators, the force / wall / exit codes, and the
dispatch over a registry generated from it (drag laws, field kinds).

Dispatch (:func:`registry_select`, built from the registry, so a new drag law or field kind needs
no edit here): ``select(k, args)`` = ``functions[k](*args)``.

- Every driver is a closure variant per (drag law, field kind) (:func:`variant_cache`), so the
  law and kind reach its callees as compile-time constants. ``select`` then resolves to the one
  registry function while numba types the call, and only that function is compiled and
  inlined: a run compiles only the law and field it uses. (``numba.literally`` would not do:
  numba compiles the callees for the non-literal types before it retries with literals.)
- With a run-time ``k`` (the tests' vector entry points) it is a chain of compiled, not inlined,
  ``if k == K`` links (:func:`registry_dispatch` with ``inline=False``).

Why not an inlined chain for every ``k``: numba's IR-level inlining (``inline="always"``)
deep-copies the callee's IR at each call site, and inlining every law and field kind through
driver -> flow step -> forces -> dispatch made the general driver's first compilation take about
a minute (``bench/dem_compile.py``).
"""
import numba
from numba import types
from numba.extending import overload

from .. import forces as _forces

# fast-math without 'nnan'/'ninf' (NaN/inf tests must survive): reassociation, contraction (FMA),
# reciprocal and approximate-function flags. error_model="numpy": a division by zero gives inf or
# NaN as in numpy instead of a compiled test and ZeroDivisionError path at every division (inputs
# are checked in Python before a kernel runs; about 2 s of a driver's first compilation).
FASTMATH = {"reassoc", "contract", "arcp", "afn"}
jit = numba.njit(cache=True, fastmath=FASTMATH, error_model="numpy")
jit_inline = numba.njit(cache=True, inline="always", fastmath=FASTMATH, error_model="numpy")
# compiled functions called only from other kernels: no CPython or C wrapper to build (about a
# quarter of a small function's compile time), so they cannot be called from Python
jit_call = numba.njit(cache=True, fastmath=FASTMATH, no_cpython_wrapper=True,
                      no_cfunc_wrapper=True, error_model="numpy")


@jit_inline
def record_state(rec_x, rec_v, rec_w, r, x, v, w, active, i0, i1):
    """Record r of the positions and velocities (and spins, where ``rec_w`` has the records: it
    is empty unless spins were asked for) of the active particles i0..i1-1 (the drivers'
    trajectory output)."""
    spins = rec_w.shape[0] > r
    for i in range(i0, i1):
        if active[i]:
            for c in range(3):
                rec_x[r, i, c] = x[i, c]
                rec_v[r, i, c] = v[i, c]
                if spins:
                    rec_w[r, i, c] = w[i, c]


# force flags (bit set), from the force registry
F_PRESSURE = _forces.FORCES["pressure-gradient"].flag
F_VMASS = _forces.FORCES["virtual-mass"].flag
F_SAFFMAN = _forces.FORCES["saffman-mei"].flag
F_MAGNUS = _forces.FORCES["magnus"].flag
F_TORQUE = _forces.FORCES["viscous-torque"].flag
F_GRAVITY = _forces.FORCES["gravity"].flag
F_BUOYANCY = _forces.FORCES["buoyancy"].flag
NEEDS_GRAD = F_PRESSURE | F_VMASS | F_SAFFMAN | F_MAGNUS | F_TORQUE
# wall types (contacts.Plane/Cylinder/TriangleSurface/Outlet.wtype)
W_PLANE, W_CYLINDER, W_MESH, W_OUTLET = 0, 1, 2, 3
# exit codes of a particle (>= 0: index of the outlet it left through; EXIT_CONTACTS: stopped, it
# touched more groups of a mesh's triangles than the mesh has contact slots)
EXIT_NONE, EXIT_FIELD, EXIT_CONTACTS = -1, -2, -3


def registry_dispatch(functions, arity, inline=True):
    """Numba function ``call(k, args)`` = ``functions[k](*args)`` for a tuple ``args`` of
    ``arity`` (2 or 5) arguments, inlined into its callers or (``inline=False``) a compiled call;
    see the module docstring.

    Each link is a closure over its function (a compiled dispatcher, possibly itself inline) and
    its index, so it is not cached on its own: inlined, or compiled into its cached callers.
    (numba inlines no call with ``*args``, hence one link per arity.)"""
    functions = tuple(functions)
    apply = _APPLY[arity]
    decorate = (numba.njit(inline="always") if inline
                else numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True,
                                error_model="numpy"))

    def link(k0):
        head = apply(functions[k0])
        if k0 == len(functions) - 1:
            return head
        rest = link(k0 + 1)

        @decorate
        def call(k, args):
            if k == k0:
                return head(k, args)
            return rest(k, args)
        return call

    return link(0)


def _apply2(fn):
    @numba.njit(inline="always")
    def call(k, args):
        return fn(args[0], args[1])
    return call


def _apply5(fn):
    @numba.njit(inline="always")
    def call(k, args):
        return fn(args[0], args[1], args[2], args[3], args[4])
    return call


_APPLY = {2: _apply2, 5: _apply5}

def variant_cache(make):
    """``make(*constants)`` built once per process and per tuple of (integer) constants: the
    drivers specialised to one drag law, field kind, ... (numba caches each variant on disk: the
    closure constants are part of its cache key)."""
    built = {}

    def get(*constants):
        key = tuple(int(c) for c in constants)
        driver = built.get(key)
        if driver is None:
            driver = built[key] = make(*key)
        return driver

    get.__doc__ = make.__doc__
    get.__name__ = make.__name__.replace("_make_", "")
    return get


def registry_select(functions, arity, name):
    """Python stub ``select(k, args)`` = ``functions[k](*args)`` for numba code, resolved while
    numba types the call (see the module docstring): an integer-literal ``k`` calls (and
    inlines) that one function; a run-time ``k`` calls a chain of compiled links. ``name`` names
    the stub in numba's messages."""
    functions = tuple(functions)
    apply = _APPLY[arity]
    direct = tuple(apply(fn) for fn in functions)
    chain = registry_dispatch(functions, arity, inline=False)

    def select(k, args):
        raise TypeError(f"{name} is callable from numba code only")

    select.__name__ = select.__qualname__ = name

    @overload(select, inline="always", prefer_literal=True)
    def _select(k, args):
        if isinstance(k, types.IntegerLiteral):
            one = direct[min(k.literal_value, len(direct) - 1)]

            def call_one(k, args):
                return one(k, args)
            return call_one

        def call_chain(k, args):
            return chain(k, args)
        return call_chain

    return select
