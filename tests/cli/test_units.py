"""cli.units: unit strings to SI, and the errors it raises (always UsageError)."""
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cli.errors import UsageError
from cli.units import KINDS, _UNITS, parse_number, parse_quantity


@pytest.mark.parametrize("text,kind,si", [
    ("30um", "length", 30e-6),
    ("30 µm", "length", 30e-6),
    ("100 um", "length", 1e-4),
    ("1.5cm", "length", 1.5e-2),
    ("2 mm", "length", 2e-3),
    ("500nm", "length", 5e-7),
    ("0.01", "length", 0.01),
    ("2 Hz", "frequency", 2.0),
    ("3kHz", "frequency", 3e3),
    ("60 rpm", "frequency", 1.0),
    ("1cm/s", "velocity", 1e-2),
    ("5 mm/s", "velocity", 5e-3),
    ("200 um/s", "velocity", 2e-4),
    ("10uL/min", "flow_rate", 10e-9 / 60),
    ("10 ul/min", "flow_rate", 10e-9 / 60),
    ("1 mL/h", "flow_rate", 1e-6 / 3600),
    ("7 nL/h", "flow_rate", 7e-12 / 3600),
    ("1e-12 m3/s", "flow_rate", 1e-12),
    ("1kPa", "pressure", 1e3),
    ("2.5 MPa", "modulus", 2.5e6),
    ("1 mPa.s", "viscosity", 1e-3),
    ("1 mPa s", "viscosity", 1e-3),
    ("1 Pa s", "viscosity", 1.0),
    ("1.2 cP", "viscosity", 1.2e-3),
    ("1000kg/m3", "density", 1000.0),
    ("998 kg/m^3", "density", 998.0),
    ("1.26g/cm3", "density", 1260.0),
    ("1.05 g/cm^3", "density", 1050.0),
    ("1 g/mL", "density", 1000.0),
    ("-3 um", "length", -3e-6),
    ("1e3 Pa", "pressure", 1e3),
    (".5 mm", "length", 5e-4),
    (2.0, "length", 2.0),
])
def test_known_units(text, kind, si):
    assert parse_quantity(text, kind, "--x") == pytest.approx(si, rel=1e-12)


def test_case_matters_for_prefixes():
    # mPa (milli) vs MPa (mega): a factor 1e9 apart
    assert parse_quantity("1 MPa", "pressure", "--g") / parse_quantity("1 mPa", "pressure", "--g") \
        == pytest.approx(1e9)


@pytest.mark.parametrize("text", ["nan", "NaN um", "inf", "-inf", "1e400", "1e400 um"])
def test_nonfinite_refused(text):
    with pytest.raises(UsageError, match="--height"):
        parse_quantity(text, "length", "--height")


@pytest.mark.parametrize("text,needle", [
    ("30 furlongs", "accepted units: m, cm, mm, um"),
    ("30 Hz", "unknown length unit 'Hz'"),
    ("abc", "cannot read 'abc'"),
    ("", "cannot read"),
    ("1,5 um", "unknown length unit"),
])
def test_bad_units_name_argument_value_and_units(text, needle):
    with pytest.raises(UsageError) as info:
        parse_quantity(text, "length", "--diameter")
    msg = str(info.value)
    assert msg.startswith("--diameter:")
    assert needle in msg


@pytest.mark.parametrize("text", ["0", "0 um", "-1 um"])
def test_positive(text):
    with pytest.raises(UsageError, match="must be positive"):
        parse_quantity(text, "length", "--height", positive=True)


def test_parse_number_ranges():
    assert parse_number("0.3", "--beta", 0, 1, True, True) == 0.3
    for bad in ("1", "0", "1.5", "nan", "x", "inf"):
        with pytest.raises(UsageError, match="--beta"):
            parse_number(bad, "--beta", 0, 1, True, True)


def test_every_table_unit_parses():
    for kind in KINDS:
        for unit, factor in _UNITS[kind].items():
            assert parse_quantity(f"2 {unit}", kind, "--x") == pytest.approx(2 * factor)


@settings(max_examples=150, deadline=None)
@given(st.one_of(st.text(max_size=20),
                 st.builds(lambda x, u: f"{x}{u}", st.floats(allow_nan=True, allow_infinity=True),
                           st.sampled_from(["", " ", "um", " mPa.s", "uL/min", "Hz", "µm", "zz"]))),
       st.sampled_from(KINDS), st.booleans())
def test_fuzz_only_usage_error(text, kind, positive):
    try:
        v = parse_quantity(text, kind, "--arg", positive=positive)
    except UsageError as exc:
        assert str(exc).startswith("--arg:")
    else:
        assert math.isfinite(v)
        if positive:
            assert v > 0


def test_electric_field_and_potential_units():
    assert parse_quantity("30kV/m", "field", "--field") == pytest.approx(3e4)
    assert parse_quantity("300 V/cm", "field", "--field") == pytest.approx(3e4)
    assert parse_quantity("30 V/mm", "field", "--field") == pytest.approx(3e4)
    assert parse_quantity("-60mV", "potential", "--zeta-wall") == pytest.approx(-0.06)
    assert parse_quantity("24 V", "potential", "--phi0") == 24.0
    with pytest.raises(UsageError, match="--field.*kV/m"):
        parse_quantity("30 kV", "field", "--field")
