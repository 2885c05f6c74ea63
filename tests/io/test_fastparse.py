"""Compiled block parser and row formatter: exactness, fallbacks, equality with pandas."""

from __future__ import annotations

import io
import os
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import jointride
from jointride.errors import FormatError
from jointride.io import _fastparse as fp
from jointride.io import blocks as text
from jointride.io import read_erd
from jointride.io.blocks import NA_TOKENS, read_block, write_rows

DATA = Path(__file__).parent / "data"
EXAMPLE = Path(jointride.__file__).parent / "data" / "example_jcp.erd"
NA = fp.na_table(NA_TOKENS)


def _parse(body: str, ncols: int, sep: str | None = None, trailing: bool = False):
    buf = np.frombuffer(body.encode("latin-1"), dtype=np.uint8).copy()
    return fp.parse_block(buf, ncols, sep, trailing, NA)


def _bits(a) -> np.ndarray:
    return np.asarray(a, dtype=np.float64).view(np.int64)


def _block(body: str, ncols: int, sep: str | None, engine: str):
    handle = io.BufferedReader(io.BytesIO(body.encode("latin-1")))  # type: ignore[arg-type]
    try:
        return read_block("f", handle, 0, 1, ncols, sep, engine=engine)
    except FormatError as exc:
        return str(exc)


def _same_as_pandas(body: str, ncols: int, sep: str | None = None):
    new, ref = _block(body, ncols, sep, "auto"), _block(body, ncols, sep, "pandas")
    if isinstance(ref, str):
        assert isinstance(new, str) and new == ref
    else:
        assert not isinstance(new, str), new
        assert new.shape == ref.shape
        np.testing.assert_array_equal(np.isnan(new), np.isnan(ref))
        ok = ~np.isnan(ref)
        assert np.array_equal(_bits(new[ok]), _bits(ref[ok]))
    return new


# ------------------------------------------------------------------ exactness

mantissa = st.integers(0, 2**53)
exponent = st.integers(-22, 22)


@st.composite
def fast_tokens(draw) -> str:
    """A token in fast-path form: <= 2**53 mantissa digits, decimal exponent within 22."""
    m = draw(mantissa)
    e = draw(exponent)
    sign = draw(st.sampled_from(["", "-", "+"]))
    digits = str(m)
    style = draw(st.integers(0, 3))
    if style == 0:  # m e<e>
        return f"{sign}{digits}{draw(st.sampled_from('eE'))}{e}"
    if style == 1 and e < 0:  # point inside / before the digits
        k = -e
        if k >= len(digits):
            return f"{sign}{draw(st.sampled_from(['0', '']))}.{'0' * (k - len(digits))}{digits}"
        return f"{sign}{digits[:-k]}.{digits[-k:]}"
    if style == 2:
        return f"{sign}{digits}."
    return f"{sign}{digits}"


@settings(max_examples=150, deadline=None)
@given(st.lists(fast_tokens(), min_size=2, max_size=40))
def test_fast_path_is_float_exact(tokens: list[str]) -> None:
    if len(tokens) % 2:
        tokens = tokens[:-1]
    body = "\n".join(f"{a} {b}" for a, b in zip(tokens[::2], tokens[1::2], strict=True))
    values, bad = _parse(body, 2)
    assert bad == -1 and values is not None
    assert np.array_equal(_bits(values.ravel()), _bits([float(t) for t in tokens]))


finite = st.floats(allow_nan=False, allow_infinity=False)


@settings(max_examples=120, deadline=None)
@given(st.lists(finite, min_size=1, max_size=30), st.sampled_from(
    ["%.4f", "%.9g", "%e", "%.3e", "%.15g", "%.17g", "%r", "%.6f", "%g"]
))
def test_formatted_floats_are_float_exact(xs: list[float], fmt: str) -> None:
    # %.17g and repr usually leave the fast path: the slow path must be exact too
    tokens = [repr(x) if fmt == "%r" else fmt % x for x in xs]
    values, bad = _parse("\n".join(tokens), 1)
    assert bad == -1 and values is not None
    assert np.array_equal(_bits(values[:, 0]), _bits([float(t) for t in tokens]))


@pytest.mark.parametrize(
    "token",
    [
        "0.1234567890123456789012", "12345678901234567890", "9007199254740993",
        "1e300", "-1e-300", "4.9e-324", "1e-400", "1e400", "0e500", "1e23", "123e-23",
        "0.000000000000000000000000001", "-0", "+.5", "5.", "1E+05", "2e-0",
    ],
)
def test_slow_and_edge_tokens_are_float_exact(token: str) -> None:
    values, bad = _parse(f"{token} 1\n2 {token}", 2)
    assert bad == -1 and values is not None
    assert _bits(values[0, 0]) == _bits(float(token)) == _bits(values[1, 1])
    _same_as_pandas(f"1 2\n{token} 1\n2 {token}\n", 2)


# ------------------------------------------------------------------ fallbacks


@pytest.mark.parametrize(
    "body",
    [
        "inf 1\n2 3", "1 -inf\n2 3", "Infinity 1\n2 3", "1e 2\n1 2", "0x10 1\n1 2",
        "1_0 2\n1 2", "1.0e5.0 1\n1 2", "x6 1\n1 2", "1 2\n3\n4 5", "1 2\n3 4 5\n6 7",
        "1 2\r3 4", "1\x0b2\n3 4", "1 2\f\n3 4", "+nan 1\n1 2", ". 1\n1 2", "- 1\n2 3",
        '"1" 2\n3 4', "1 2\n\x00 3",
    ],
)
def test_fallback_keeps_the_reference_behaviour(body: str) -> None:
    values, _ = _parse(body, 2)
    assert values is None
    _same_as_pandas(body, 2)


@pytest.mark.parametrize(
    "body, sep",
    [
        ("1,2\n,\n3,4", ","), ("1,2\n  \n3,4", ","), ("1 ,2\n3,4", ","), ("NaN ,2\n3,4", ","),
        ("1,,\n3,4,", ","), ("1,2,\n3,4", ","), ("1,2,\n3,4,5", ","), ("1,2,\n3,4, ", ","),
        (" 1, 2\n3 ,4", ","), ("1.0, 2.0\n, 4.0\n5.0,\n7.0, 8.0", ","), ("1;2\n3;4", ";"),
        ("1,2\n3,4\t", ","), ("1, \t2\n3,4", ","), ("1,\tNaN\n3,4", ","), ("1, NaN\n3,4", ","),
        ("1,\t\n3,4", ","), ("1,2\n\t\n3,4", ","), ("1, 2 3\n4,5", ","), ("1,2\r\n3,4\r\n", ","),
        ("1,2,NaN\n3,4,", ","), ("1,2\n3", ","), ("1,x\n3,4", ","), ("1,inf\n3,4", ","),
    ],
)
def test_separated_fields_match_pandas(body: str, sep: str) -> None:
    _same_as_pandas(body, 2, sep)


def test_nan_tokens_blank_lines_and_crlf() -> None:
    toks = [t for t in NA_TOKENS if t]
    body = "\n".join(f"{t} 1.5" for t in toks) + "\n\n   \n\t\n-2.25 3"
    values = _same_as_pandas(body, 2)
    assert np.isnan(values[: len(toks), 0]).all()
    assert np.isnan(values[len(toks) : len(toks) + 3]).all()
    assert values[-1].tolist() == [-2.25, 3.0]
    crlf = _same_as_pandas(body.replace("\n", "\r\n") + "\r\n", 2)
    np.testing.assert_array_equal(crlf, values)
    padded = _same_as_pandas("\n".join("  " + line + " \t" for line in body.split("\n")), 2)
    np.testing.assert_array_equal(padded, values)


def test_many_chunks(monkeypatch) -> None:
    """Rows land in the right place across chunk boundaries; a late bad line is seen."""
    rng = np.random.default_rng(3)
    vals = np.round(rng.normal(size=(5000, 3)), 4)
    lines = [" ".join(f"{v:.4f}" for v in row) for row in vals]
    lines[1234] = ""
    vals[1234] = np.nan
    body = "\r\n".join(lines)
    monkeypatch.setattr(fp, "_CHUNK", 97)
    out, bad = _parse(body, 3)
    assert bad == -1 and out is not None
    np.testing.assert_array_equal(out, vals)
    for threads in (1, 3, 16):
        buf = np.frombuffer(body.encode(), dtype=np.uint8).copy()
        again, _ = fp.parse_block(buf, 3, None, False, NA, threads=threads)
        np.testing.assert_array_equal(again, vals)
    lines[4990] = "1 2"
    out, bad = _parse("\n".join(lines), 3)
    assert out is None and bad >= 0


# ------------------------------------------------------------ files vs pandas


@pytest.mark.parametrize("path", [EXAMPLE, *sorted(DATA.glob("*.erd"))], ids=lambda p: p.name)
def test_files_match_pandas_path(path: Path, monkeypatch) -> None:
    fast = read_erd(path)
    monkeypatch.setattr(text, "_FAST_SEPS", ())
    ref = read_erd(path)
    assert fast.elevation.shape == ref.elevation.shape
    np.testing.assert_array_equal(np.isnan(fast.elevation), np.isnan(ref.elevation))
    ok = ~np.isnan(ref.elevation)
    assert np.array_equal(_bits(fast.elevation[ok]), _bits(ref.elevation[ok]))
    assert fast.metadata == ref.metadata


def test_errors_name_the_line(tmp_path: Path) -> None:
    head = (
        "ERDFILEV2.00\n      2,      4,     -1,      1,      5,       0.0250,     -1,\n"
        "UNITSNAMmm      mm\nXUNITS  m\nEND\n"
    )
    path = tmp_path / "bad.erd"
    path.write_text(head + "1 2\n3 4\n5 1e\n7 8\n")
    with pytest.raises(FormatError, match=r"line 8: non-numeric value '1e'"):
        read_erd(path)
    path.write_text(head + "1 2\n3 4\n5 6\n7\n")
    with pytest.raises(FormatError, match=r"line 9: short row"):
        read_erd(path)


# ------------------------------------------------------------------ formatter


def _pandas_text(values: np.ndarray, digits: int) -> bytes:
    out = io.StringIO()
    write_rows(out, values, digits, sep=" ")
    return out.getvalue().encode("latin-1")


@pytest.mark.parametrize("digits", [1, 4, 6, 9, 12, 15])
def test_format_rows_is_percent_g(digits: int) -> None:
    rng = np.random.default_rng(digits)
    v = rng.normal(scale=3.0, size=(3000, 2)) * 10.0 ** rng.integers(-8, 8, size=(3000, 2))
    special = [
        np.nan, np.inf, -np.inf, 0.0, -0.0, 1e300, -1e-310, 5e-324, 9.9999999995, 0.5, 2.5,
        123456789.5, 1e-5, 9.99995e-5, 1e16, 0.1, 1 / 3, 2.0**60, 999999999.5,
    ]
    v[: len(special), 0] = special
    v[: len(special), 1] = -np.asarray(special)
    got = b"".join(fp.format_rows(v, digits, block=700))
    assert got == _pandas_text(v, digits)


def test_format_rows_near_a_tie_that_carries():
    # 0.995 is 0.99499999999999999556: two digits are 0.99; the double product 0.995 * 100
    # rounds to 99.5 exactly, whose rounding carries into 100 (a digit more) and gave "1"
    v = np.array([[0.995], [0.0995], [9.995], [99.95]])
    assert b"".join(fp.format_rows(v, 2)) == _pandas_text(v, 2)
    assert b"".join(fp.format_rows(v, 3)) == _pandas_text(v, 3)


@settings(max_examples=100, deadline=None)
@given(st.lists(finite, min_size=1, max_size=20), st.integers(1, 15))
def test_format_rows_property(xs: list[float], digits: int) -> None:
    v = np.asarray(xs)[:, None]
    assert b"".join(fp.format_rows(v, digits)) == _pandas_text(v, digits)


def test_parallel_parser_from_threads_with_the_workqueue_layer():
    """Two threads parsing multi-chunk blocks at once under numba's ``workqueue`` threading
    layer (not thread-safe: concurrent launches abort the process) finish, with the values
    of a parse alone: the parser serialises its parallel launches (``_PARALLEL``)."""
    import subprocess
    import sys

    code = (
        "import threading, numpy as np\n"
        "from jointride.io import _fastparse as F\n"
        "rows = 300_000\n"
        "text = ''.join(f'{i * 0.001:.3f} {i % 97 * 0.01:.2f}\\n' for i in range(rows)).encode()\n"
        "buf = np.frombuffer(text, dtype=np.uint8)\n"
        "na = F.na_table(['NaN'])\n"
        "alone, bad = F.parse_block(buf, 2, None, False, na)\n"
        "assert bad == -1 and alone.shape == (rows, 2)\n"
        "out = [None, None]\n"
        "def run(j):\n"
        "    for _ in range(20):\n"
        "        out[j] = F.parse_block(buf, 2, None, False, na)[0]\n"
        "ts = [threading.Thread(target=run, args=(j,)) for j in range(2)]\n"
        "[t.start() for t in ts]; [t.join() for t in ts]\n"
        "import numba\n"
        "assert numba.threading_layer() == 'workqueue', numba.threading_layer()\n"
        "assert all(np.array_equal(o, alone) for o in out)\n"
        "print('ok')\n"
    )
    env = {**os.environ, "NUMBA_THREADING_LAYER": "workqueue"}
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                         timeout=600, check=False)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-2000:]
