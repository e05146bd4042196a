"""What every kernel module shares: the numba decorators, the force / wall / exit codes, and the
dispatch over a registry generated from it (drag laws, field kinds).

Dispatch, two forms built from the registry (so a new drag law or field kind needs no edit here):

- ``registry_dispatch(functions, arity, inline=False)`` -- a chain of compiled (not inlined)
  functions ``call(k, args)`` = ``functions[k](*args)``, one ``if k == K`` test each. The general
  and pair drivers use it: the drag law and field kind are run-time values, so one compiled driver
  serves every law and field.
- ``registry_dispatch(functions, arity)`` -- the same chain inlined, for the vectorised driver,
  where ``k`` is a compile-time constant and LLVM folds the chain to the one call (so its loops
  stay branch-free and vectorise).

Why the general path does not inline: numba's IR-level inlining (``inline="always"``) deep-copies
the callee's IR at every call site, and nesting it (driver -> flow step -> forces -> field / drag
dispatch -> kernel) made the first compilation of the general driver take about a minute
(``bench/dem_compile.py``); LLVM still inlines the small callees of a compiled call.
"""
import numba

from .. import forces as _forces

# fast-math without 'nnan'/'ninf' (NaN/inf tests must survive): reassociation, contraction (FMA),
# reciprocal and approximate-function flags
FASTMATH = {"reassoc", "contract", "arcp", "afn"}
jit = numba.njit(cache=True, fastmath=FASTMATH)
jit_inline = numba.njit(cache=True, inline="always", fastmath=FASTMATH)
# compiled functions called only from other kernels: no CPython or C wrapper to build (about a
# quarter of a small function's compile time), so they cannot be called from Python
jit_call = numba.njit(cache=True, fastmath=FASTMATH, no_cpython_wrapper=True, no_cfunc_wrapper=True)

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
# exit codes of a particle (>= 0: index of the outlet it left through)
EXIT_NONE, EXIT_FIELD = -1, -2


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
                else numba.njit(no_cpython_wrapper=True, no_cfunc_wrapper=True))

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
