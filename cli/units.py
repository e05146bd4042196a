"""Unit strings to SI at the CLI boundary, from a small hand-written table (no pint: cold start).

``parse_quantity("30 um", "length", "--diameter")`` returns ``3e-05``. A bare number is taken as
SI. Every failure raises :class:`cli.errors.UsageError` (exit 2) naming the argument, the value
and the units accepted for that kind of quantity; NaN and infinities are refused.

Kinds and their units (case-sensitive where SI prefixes need it, e.g. ``mPa.s`` vs ``MPa``):

=============  ===================================================================
length         m, cm, mm, um (µm, μm), nm
time           s, ms, us, min, h
frequency      Hz, kHz, MHz, rpm (revolutions per minute, 1 rpm = 1/60 Hz), 1/s
velocity       m/s, cm/s, mm/s, um/s, m/h, mm/h, mm/min, um/min
flow rate      m3/s, m^3/s, m3/h, m^3/h, m3/min, uL/min, ul/min, µL/min, mL/min, mL/h, uL/h,
               nL/h, nL/min, nL/s, pL/s, L/min, L/h (and lower-case l)
pressure       Pa, kPa, MPa, GPa, mPa (also used for shear moduli)
viscosity      Pa.s, Pa s, Pa*s, Pas, mPa.s, mPa s, mPas, cP, P
density        kg/m3, kg/m^3, g/cm3, g/cm^3, g/mL, g/L
field          V/m, kV/m, MV/m, V/cm, kV/cm, V/mm, V/um (electric field strength)
potential      V, mV, kV (electric potential, zeta potentials)
=============  ===================================================================
"""
import math
import re

from .errors import UsageError

_LITRE = 1e-3  # m^3

_UNITS = {
    "length": {
        "m": 1.0, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6, "nm": 1e-9,
    },
    "time": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0, "h": 3600.0},
    "frequency": {"Hz": 1.0, "kHz": 1e3, "MHz": 1e6, "rpm": 1.0 / 60.0, "1/s": 1.0},
    "velocity": {
        "m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3, "um/s": 1e-6, "µm/s": 1e-6, "μm/s": 1e-6,
        "m/h": 1.0 / 3600.0, "mm/h": 1e-3 / 3600.0, "mm/min": 1e-3 / 60.0,
        "um/min": 1e-6 / 60.0,
    },
    "flow_rate": {
        "m3/s": 1.0, "m^3/s": 1.0, "m3/h": 1.0 / 3600.0, "m^3/h": 1.0 / 3600.0,
        "m3/min": 1.0 / 60.0, "m^3/min": 1.0 / 60.0,
        "L/min": _LITRE / 60.0, "L/h": _LITRE / 3600.0, "L/s": _LITRE,
        "mL/min": 1e-3 * _LITRE / 60.0, "mL/h": 1e-3 * _LITRE / 3600.0, "mL/s": 1e-3 * _LITRE,
        "uL/min": 1e-6 * _LITRE / 60.0, "uL/h": 1e-6 * _LITRE / 3600.0, "uL/s": 1e-6 * _LITRE,
        "µL/min": 1e-6 * _LITRE / 60.0, "µL/h": 1e-6 * _LITRE / 3600.0,
        "μL/min": 1e-6 * _LITRE / 60.0, "μL/h": 1e-6 * _LITRE / 3600.0,
        "nL/min": 1e-9 * _LITRE / 60.0, "nL/h": 1e-9 * _LITRE / 3600.0, "nL/s": 1e-9 * _LITRE,
        "pL/s": 1e-12 * _LITRE, "pL/min": 1e-12 * _LITRE / 60.0,
    },
    "pressure": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9, "mPa": 1e-3},
    "viscosity": {
        "Pa.s": 1.0, "Pa s": 1.0, "Pa*s": 1.0, "Pas": 1.0, "Pa·s": 1.0,
        "mPa.s": 1e-3, "mPa s": 1e-3, "mPa*s": 1e-3, "mPas": 1e-3, "mPa·s": 1e-3,
        "cP": 1e-3, "cp": 1e-3, "P": 0.1,
    },
    "density": {
        "kg/m3": 1.0, "kg/m^3": 1.0, "g/cm3": 1e3, "g/cm^3": 1e3, "g/mL": 1e3, "g/ml": 1e3,
        "g/L": 1.0, "g/l": 1.0,
    },
    "field": {
        "V/m": 1.0, "kV/m": 1e3, "MV/m": 1e6, "V/cm": 1e2, "kV/cm": 1e5, "V/mm": 1e3,
        "V/um": 1e6, "V/µm": 1e6, "V/μm": 1e6,
    },
    "potential": {"V": 1.0, "mV": 1e-3, "kV": 1e3},
}
# litre written lower case as well ("ul/min", "ml/h", "nl/h")
for _name, _f in list(_UNITS["flow_rate"].items()):
    if "L/" in _name:
        _UNITS["flow_rate"][_name.replace("L/", "l/")] = _f
_UNITS["modulus"] = _UNITS["pressure"]
_UNITS["flowrate"] = _UNITS["flow_rate"]

KINDS = tuple(sorted(k for k in _UNITS if k != "flowrate"))

# The accepted magnitude of every quantity of a kind, in SI (the SI unit, lo, hi): a physical
# envelope far wider than any design partrom is meant for, which keeps non-finite, overflowing
# and vanishing values (1e308 m, a 1e-320 Pa modulus) out of the arithmetic. Zero is judged by
# ``positive``; a nonzero magnitude below lo or above hi exits 2 naming the range. Arguments with
# a narrower physical range check it on top (a per-problem parameter table can tighten these).
ENVELOPE = {
    "length": ("m", 1e-10, 1e4),
    "time": ("s", 1e-12, 1e9),
    "frequency": ("Hz", 1e-9, 1e9),
    "velocity": ("m/s", 1e-12, 1e4),
    "flow_rate": ("m^3/s", 1e-21, 1e3),
    "pressure": ("Pa", 1e-3, 1e12),
    "viscosity": ("Pa.s", 1e-7, 1e9),
    "density": ("kg/m^3", 1e-3, 1e5),
}
ENVELOPE["modulus"] = ENVELOPE["pressure"]
ENVELOPE["flowrate"] = ENVELOPE["flow_rate"]

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def accepted_units(kind):
    """The unit strings accepted for ``kind``, as one comma-separated string (for messages)."""
    seen, out = set(), []
    for u in _UNITS[kind]:
        if u.lower() not in seen or u in ("mPa", "MPa", "P"):
            seen.add(u.lower())
            out.append(u)
    return ", ".join(out)


def parse_quantity(text, kind, name, positive=False):
    """Convert ``text`` (``"30um"``, ``"2 Hz"``, ``"1 mPa.s"``, ``"1e-5"``) to a float in SI units.

    Parameters
    ----------
    text : str or number
        A number followed by an optional unit of ``kind``; a bare number is SI already.
    kind : str
        One of :data:`KINDS` (``"length"``, ``"velocity"``, ``"flow_rate"``, ...).
    name : str
        The argument's name (``"--diameter"``), quoted in error messages.
    positive : bool
        Refuse zero and negative values.

    Raises
    ------
    cli.errors.UsageError
        For a malformed number, an unknown unit, NaN/inf, or a non-positive value when
        ``positive``; the message names the argument, the value and the accepted units.
    """
    if kind not in _UNITS:
        raise ValueError(f"unknown quantity kind {kind!r}; accepted: {', '.join(KINDS)}")
    table = _UNITS[kind]
    kind_label = kind.replace("_", " ")
    if isinstance(text, bool):
        raise UsageError(f"{name}: {text!r} is not a {kind_label}")
    if isinstance(text, (int, float)):
        value, unit = float(text), ""
    else:
        s = str(text)
        m = _NUMBER.match(s)
        if m is None:
            lowered = s.strip().lower()
            if lowered.lstrip("+-").startswith(("nan", "inf")):
                raise UsageError(f"{name}: {s!r} is not finite; give a finite {kind_label}")
            raise UsageError(
                f"{name}: cannot read {s!r} as a {kind_label}; write a number with an optional "
                f"unit ({accepted_units(kind)}), e.g. '1.5 {next(iter(table))}'")
        value, unit = float(m.group(1)), m.group(2)
    if unit:
        factor = table.get(unit)
        if factor is None:
            # tolerate an extra space around the slash or a dot-less 'Pa s'
            factor = table.get(re.sub(r"\s*/\s*", "/", unit))
        if factor is None:
            raise UsageError(
                f"{name}: unknown {kind_label} unit {unit!r} in {str(text)!r}; "
                f"accepted units: {accepted_units(kind)} (or a bare number in SI)")
        value = value * factor
    if not math.isfinite(value):
        raise UsageError(f"{name}: {str(text)!r} is not finite; give a finite {kind_label}")
    if positive and not value > 0.0:
        raise UsageError(f"{name}: {str(text)!r} must be positive (> 0)")
    env = ENVELOPE.get(kind)
    if env is not None and value != 0.0 and not env[1] <= abs(value) <= env[2]:
        si, lo, hi = env
        sign = "" if positive else "+/-"
        raise UsageError(f"{name}: {str(text)!r} is outside the accepted range "
                         f"{sign}[{lo:g}, {hi:g}] {si}")
    return value


def parse_parameter(text, name, parameter):
    """A dimensionless float checked against a row of a problem's parameter table
    (:class:`problems.parameters.Parameter`): its accepted range and open/closed ends."""
    return parse_number(text, name, parameter.lo, parameter.hi, lo_open=parameter.lo_open,
                        hi_open=parameter.hi_open)


def check_parameter(parameter, value, flag):
    """``value`` (SI, already parsed) inside a row of a problem's parameter table
    (:class:`problems.parameters.Parameter`), else :class:`UsageError` naming ``flag`` and the
    accepted range. Returns ``value``."""
    try:
        parameter.check(value, flag)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    return value


def check_count(text, parameter, flag):
    """An integer from the command line inside a row of a problem's parameter table, else
    :class:`UsageError` naming ``flag`` (not an integer, or outside the accepted range)."""
    try:
        value = int(str(text))
    except ValueError:
        raise UsageError(f"{flag} must be an integer, got {text!r}") from None
    return check_parameter(parameter, value, flag)


def parse_number(text, name, lo=None, hi=None, lo_open=False, hi_open=False):
    """A dimensionless float from the command line, finite, optionally within [lo, hi].

    Open ends (``lo_open``/``hi_open``) exclude the bound. Raises :class:`UsageError` naming
    the argument, the value and the accepted range.
    """
    try:
        value = float(str(text).strip())
    except (TypeError, ValueError):
        raise UsageError(f"{name}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise UsageError(f"{name}: {text!r} is not finite")
    bad_lo = lo is not None and (value <= lo if lo_open else value < lo)
    bad_hi = hi is not None and (value >= hi if hi_open else value > hi)
    if bad_lo or bad_hi:
        left = "(" if lo_open else "["
        right = ")" if hi_open else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        raise UsageError(f"{name}: {text!r} is outside the accepted range {left}{lo_s}, {hi_s}{right}")
    return value
