"""Parsing values with units (a grammar, not an evaluator) and US customary output."""

import math
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.errors import InputError
from jointride.units import (
    MAX_TEXT,
    SI_UNITS,
    UNITS,
    m_per_km_to_in_per_mi,
    parse_number,
    parse_quantity,
)


@pytest.mark.parametrize(
    "text, kind, si",
    [
        ("3mm", "length", 0.003),
        ("0.12in", "length", 0.12 * 0.0254),
        ("15ft", "length", 15 * 0.3048),
        ("0.1mi", "length", 160.9344),
        ("80km/h", "speed", 80 / 3.6),
        ("50mph", "speed", 50 * 0.44704),
        ("220kPa", "pressure", 220e3),
        ("2.2bar", "pressure", 220e3),
        ("32psi", "pressure", 32 * 6894.757293168),
        ("4kN", "force", 4000.0),
        ("900lbf", "force", 900 * 4.4482216152605),
        ("2.5m/km", "roughness", 2.5),  # roughness is returned in m/km
        ("2.5mm/m", "roughness", 2.5),
        ("95in/mi", "roughness", 95 / 63.36),
        # the grammar's optional parts: spaces, sign, leading dot, exponent
        (" 80 km/h ", "speed", 80 / 3.6),
        ("3\tmm", "length", 0.003),
        ("+3mm", "length", 0.003),
        ("-3mm", "length", -0.003),  # a sign is grammar; the option's range refuses it
        (".5in", "length", 0.0127),
        ("1E3mm", "length", 1.0),
        ("1e-3m", "length", 1e-3),
        ("2.5e+1mm", "length", 0.025),
    ],
)
def test_parse(text, kind, si):
    # the expected values are the definitions (1 in = 25.4 mm, 1 mph = 0.44704 m/s,
    # 1 psi = 6894.757293168 Pa, 1 lbf = 4.4482216152605 N), not the code's table;
    # 1e-12 relative: one or two roundings of a product of two doubles
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize("kind, unit", [(k, u) for k, t in UNITS.items() for u in t])
def test_every_factor_agrees_with_pint(kind, unit):
    # pint's unit definitions are an independent source for every factor of the table;
    # 1e-12 relative: pint composes the factor from its base units in floating point
    pint = pytest.importorskip("pint")
    ureg = pint.UnitRegistry()
    pint_unit = {"km/h": "km/hour", "/s^2": "1/s^2", "/s": "1/s"}.get(unit, unit)
    expected = ureg.Quantity(1.0, pint_unit).to(SI_UNITS[kind]).magnitude
    assert parse_quantity(f"1{unit}", kind) == pytest.approx(expected, rel=1e-12)


#: Every value of the issue that was evaluated, misread or crashed, and more of the same.
REFUSED = [
    "10**10**10mm",  # hung: evaluated as a power tower
    "10**400mm",  # traceback: int too large to convert to float
    "3 mm 4",  # read as 12 mm (3 mm times 4)
    "--3mm",  # read as +3 mm
    "mm",  # read as 1 mm
    "3mm + 1m",  # read as 1.003 m
    "3mm;",
    "1_000mm",  # read as 1 m
    "3mm*2",
    "(3)mm",
    "3 m m",
    "3mm mm",
    "3mM",
    "3Mm",  # megametres: not a unit of the table, and case is significant
    "0x10mm",
    "1,5mm",
    "3.mm",
    "e3mm",
    "+-3mm",
    "\uff13mm",  # fullwidth digit: float() would take it
    "\u0663mm",  # Arabic-Indic digit
    "3mm\n",
    "3\u00a0mm",  # no-break space
    "nan mm",
    "inf mm",
    "1e400mm",  # not finite
    "1e308km",  # finite number, overflowing product
    "",
    "   ",
    "3",  # bare numbers are refused everywhere
    "1e1",
    "3kPa",  # a unit of another kind
    "1" * (MAX_TEXT + 1) + "mm",
]


@pytest.mark.parametrize("text", REFUSED)
def test_refused_quickly_with_field_and_value(text):
    t0 = time.perf_counter()
    with pytest.raises(InputError) as err:
        parse_quantity(text, "length", "--fault")
    # 1 s is 10,000 times what a refusal takes (generous for a loaded CI machine); the
    # evaluator this replaces never finished the first case
    assert time.perf_counter() - t0 < 1.0
    msg = str(err.value)
    assert msg.startswith("--fault=") and "expected a length" in msg and "\n" not in msg


@pytest.mark.parametrize(
    "text, kind, match",
    [("3", "length", "no unit"), ("3kPa", "length", "wrong kind"),
     ("3kg", "length", "unknown"), ("fast", "speed", "cannot"),
     ("2.5", "roughness", "no unit"), ("3mm", "colour", "kind")],
)
def test_errors_name_field_value_and_expectation(text, kind, match):
    with pytest.raises(InputError, match=match) as err:
        parse_quantity(text, kind, "--fault")
    if kind != "colour":
        assert "--fault" in str(err.value) and repr(text) in str(err.value)


def test_python_numbers_are_si_but_booleans_and_nan_are_refused():
    assert parse_quantity(0.003, "length") == 0.003
    assert parse_quantity(3, "length") == 3.0
    for bad in (True, False, float("nan"), float("inf"), None, [3.0]):
        with pytest.raises(InputError):
            parse_quantity(bad, "length", "fault")


@pytest.mark.parametrize("text, value", [("2.5", 2.5), (" -1e-3 ", -1e-3), ("+5", 5.0),
                                         (".5", 0.5)])
def test_parse_number(text, value):
    assert parse_number(text, "--limit") == value


@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400", "2**3", "1_0", "2.5 psi",
                                  "", "0x1", "٣"])
def test_parse_number_refuses(text):
    with pytest.raises(InputError, match="--limit"):
        parse_number(text, "--limit")


# ------------------------------------------------------------------ properties

NUMBERS = st.floats(min_value=-1e300, max_value=1e300, allow_nan=False, allow_infinity=False)
UNIT_PAIRS = st.sampled_from([(k, u) for k, t in UNITS.items() for u in t])


@settings(max_examples=200, deadline=None)
@given(NUMBERS, UNIT_PAIRS, st.sampled_from(["", " "]))
def test_a_number_and_a_unit_read_back_exactly(x, pair, space):
    kind, unit = pair
    si = x * UNITS[kind][unit]
    text = f"{x!r}{space}{unit}"
    if math.isfinite(si):
        assert parse_quantity(text, kind) == si  # repr round-trips a double exactly
    else:
        with pytest.raises(InputError, match="finite"):
            parse_quantity(text, kind)


#: Text near the grammar: digits, signs, exponents, operators, separators, unit pieces.
PIECES = st.sampled_from(["0", "1", "9", "10", ".", "e", "E", "+", "-", "*", "**", "/", "_",
                          " ", ";", ",", "(", ")", "mm", "m", "km", "in", "ft", "mi", "h",
                          "km/h", "m/s", "Pa", "psi", "nan", "inf", "x", "\t", "\u00a0"])


@settings(max_examples=300, deadline=None)
@given(st.lists(PIECES, max_size=12).map("".join), st.sampled_from(sorted(UNITS)))
def test_fuzzed_text_gives_a_finite_float_or_an_input_error_fast(text, kind):
    t0 = time.perf_counter()
    try:
        value = parse_quantity(text, kind, "--x")
    except InputError as exc:
        assert str(exc).startswith("--x=")
    else:
        assert isinstance(value, float) and math.isfinite(value)
    # 1 s: parsing is one regular expression over at most 64 characters (~10 us); the
    # bound only catches evaluation or backtracking, with room for a loaded machine
    assert time.perf_counter() - t0 < 1.0


def test_in_per_mi():
    # 1 m/km = 63.36 in/mi exactly (63360 in per mile / 1000)
    assert m_per_km_to_in_per_mi(1.0) == pytest.approx(63.36)
    assert m_per_km_to_in_per_mi(95 / 63.36) == pytest.approx(95.0)


def test_units_module_does_not_load_click():
    import subprocess
    import sys

    code = "import sys, jointride.profiles.reports, jointride.units; print('click' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_result_unit_tables_come_from_the_key_names():
    """The analyses' ``units`` maps are units_map of their keys (two PSD labels say more)."""
    from jointride.profiles import compare, grinding, profilograph, psd, straightedge
    from jointride.units import key_unit

    for table in (psd.SPECTRUM_UNITS, straightedge.STRAIGHTEDGE_UNITS,
                  profilograph.PROFILOGRAPH_UNITS, compare.UNITS, grinding.UNITS):
        for key, unit in table.items():
            if key not in ("psd_elevation_m3", "psd_slope_m", "correlation"):
                assert unit == key_unit(key), key
    assert psd.SPECTRUM_UNITS["psd_elevation_m3"] == "m^3 (m^2 per cycle/m)"
    assert straightedge.STRAIGHTEDGE_UNITS["deviation_mm"] == "mm"
    assert profilograph.PROFILOGRAPH_UNITS["profile_index_mm_per_km"] == "mm/km"
    assert grinding.UNITS["area_m2_per_km"] == "m^2/km"
