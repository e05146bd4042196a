r"""Branch-free exp, log and pow in plain arithmetic, so that numba/LLVM can vectorise the loops
that call them (this llvmlite has no SVML: ``math.exp`` / ``x ** y`` are scalar libm calls, which
keep a per-particle loop scalar).

- :func:`exp`: :math:`e^x = 2^n e^r`, :math:`n = \mathrm{round}(x/\ln 2)`,
  :math:`r = x - n\ln 2` in two parts (Cody–Waite, fdlibm ``e_exp.c`` constants), :math:`|r| \le
  \ln 2/2`; :math:`e^r` by its Taylor polynomial of degree 13 (truncation
  :math:`\le 0.347^{14}/14! < 4\times10^{-18}`), :math:`2^n` built from the exponent bits.
  Returns 0 below :math:`x = -708.39` (where libm gives a subnormal, :math:`< 2.3\times10^{-308}`)
  and inf above 709.78.
- :func:`log` for normal :math:`x > 0`: fdlibm ``e_log.c`` (Sun Microsystems 1993): reduction to
  :math:`m \in [\sqrt2/2, \sqrt2)`, :math:`s = f/(2+f)`, minimax polynomial Lg1..Lg7 in
  :math:`s^2` (error < 1 ulp in fdlibm).
- :func:`pow_pos`: :math:`x^y = e^{y \ln x}` for :math:`x \ge 0` (0 at x = 0 for y > 0). The
  relative error is about :math:`|y \ln x|` ulp of log plus that of exp; for the drag laws
  (Re^0.687, Re <= 2e5) below 3e-15 (``tests/fullmodels/dem/test_fastmath.py``).

No special-casing of NaN/inf inputs beyond the above; the callers pass finite arguments in the
documented ranges. Compiled with ``fastmath={'contract'}`` only (FMA): the rounding trick
``t = x/ln2 + 1.5 * 2**52`` must not be reassociated away.
"""
import math

import numba
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

_jit = numba.njit(cache=True, fastmath={"contract"}, error_model="numpy", forceinline=True)


@intrinsic
def f64_as_i64(typingctx, x):
    """Reinterpret the bits of a float64 as int64 (no conversion)."""
    sig = types.int64(types.float64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return sig, codegen


@intrinsic
def i64_as_f64(typingctx, x):
    """Reinterpret the bits of an int64 as float64 (no conversion)."""
    sig = types.float64(types.int64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return sig, codegen


_MAGIC = 6755399441055744.0          # 1.5 * 2**52: x + MAGIC rounds x to an integer in the low bits
_INV_LN2 = 1.44269504088896338700e+00
_LN2_HI = 6.93147180369123816490e-01  # fdlibm: ln2 upper 32 bits (n * LN2_HI exact)
_LN2_LO = 1.90821492927058770002e-10
_EXP_LO, _EXP_HI = -708.39, 709.78

# 1/k! for k = 2..13
_E2, _E3, _E4, _E5 = 1.0 / 2, 1.0 / 6, 1.0 / 24, 1.0 / 120
_E6, _E7, _E8, _E9 = 1.0 / 720, 1.0 / 5040, 1.0 / 40320, 1.0 / 362880
_E10, _E11, _E12, _E13 = 1.0 / 3628800, 1.0 / 39916800, 1.0 / 479001600, 1.0 / 6227020800

# fdlibm e_log.c
_LG1 = 6.666666666666735130e-01
_LG2 = 3.999999999940941908e-01
_LG3 = 2.857142874366239149e-01
_LG4 = 2.222219843214978396e-01
_LG5 = 1.818357216161805012e-01
_LG6 = 1.531383769920937332e-01
_LG7 = 1.479819860511658591e-01


@_jit
def exp(x):
    """e**x (see the module docstring for range and accuracy)."""
    xc = min(max(x, _EXP_LO), _EXP_HI)
    t = xc * _INV_LN2 + _MAGIC
    nf = t - _MAGIC
    r = (xc - nf * _LN2_HI) - nf * _LN2_LO
    # e^r = 1 + (r + r^2 Q(r)), Q = sum_{k=2..13} r^(k-2)/k! by Estrin's scheme; the small part is
    # summed first so that the last rounding is that of 1 + (...)
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    q0 = (_E2 + _E3 * r) + (_E4 + _E5 * r) * r2
    q1 = (_E6 + _E7 * r) + (_E8 + _E9 * r) * r2
    q2 = (_E10 + _E11 * r) + (_E12 + _E13 * r) * r2
    p = 1.0 + (r + r2 * ((q0 + q1 * r4) + q2 * r8))
    n = f64_as_i64(t) - f64_as_i64(_MAGIC)
    # 2**n as 2**(n >> 1) * 2**(n - (n >> 1)): both factors normal for n in [-1022, 1024]
    h = n >> 1
    y = p * i64_as_f64((h + 1023) << 52) * i64_as_f64((n - h + 1023) << 52)
    if x < _EXP_LO:
        y = 0.0
    if x > _EXP_HI:
        y = math.inf
    return y


@_jit
def log(x):
    """Natural log of a normal x > 0 (fdlibm algorithm; see the module docstring)."""
    ix = f64_as_i64(x)
    k = (ix >> 52) - 1023
    hx = (ix >> 32) & 0x000FFFFF
    i = (hx + 0x95F64) & 0x100000
    k += i >> 20
    f = i64_as_f64((ix & 0x000FFFFFFFFFFFFF) | ((i ^ 0x3FF00000) << 32)) - 1.0
    s = f / (2.0 + f)
    dk = float(k)
    z = s * s
    w = z * z
    t1 = w * (_LG2 + w * (_LG4 + w * _LG6))
    t2 = z * (_LG1 + w * (_LG3 + w * (_LG5 + w * _LG7)))
    R = t2 + t1
    hfsq = 0.5 * f * f
    return dk * _LN2_HI - ((hfsq - (s * (hfsq + R) + dk * _LN2_LO)) - f)


@_jit
def pow_pos(x, y):
    """x**y for x >= 0 (normal or 0) and y > 0: exp(y log x), 0 at x = 0."""
    xs = max(x, 2.2250738585072014e-308)
    r = exp(y * log(xs))
    if x == 0.0:
        r = 0.0
    return r


@intrinsic
def prefer_wide_vectors(typingctx):
    """Mark the enclosing compiled function ``"prefer-vector-width"="512"`` (clang's
    ``-mprefer-vector-width=512``): LLVM's default for AVX-512 server cores is 256-bit vectors;
    the numpy baseline's loops use 512-bit ones. A no-op where the CPU has no 512-bit vectors.
    (llvmlite's attribute set checks names against a list without string attributes, hence the
    plain ``set.add``.)"""
    sig = types.none()

    def codegen(context, builder, signature, args):
        try:
            set.add(builder.function.attributes, '"prefer-vector-width"="512"')
        except Exception:  # noqa: BLE001 -- another llvmlite: keep LLVM's default width
            pass
        return context.get_dummy_value()

    return sig, codegen
