"""The numeric-block parser's numpy path (small blocks, no pandas import) against the
reference path (pandas' C parser) and Python's ``float``."""

import io

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.io import blocks


def _reader(raw: bytes) -> io.BufferedReader:
    return io.BufferedReader(io.BytesIO(raw))


@settings(max_examples=80, deadline=None)
@given(n=st.integers(1, 200), ncols=st.integers(1, 3), sep=st.sampled_from([None, ",", ";"]),
       fmt=st.sampled_from(["%.3f", "%.9g", "%.17g", "%.6e", "%.12f"]),
       scale=st.floats(1e-6, 1e6), crlf=st.booleans(), seed=st.integers(0, 2**32 - 1))
def test_numpy_path_equals_the_reference_path(n, ncols, sep, fmt, scale, crlf, seed):
    vals = np.random.default_rng(seed).normal(scale=scale, size=(n, ncols))
    joiner = sep or "  "
    raw = "\n".join(joiner.join(fmt % v for v in row) for row in vals).encode()
    if crlf:
        raw = raw.replace(b"\n", b"\r\n")
    got = blocks._numpy_block(_reader(raw), 0, len(raw), ncols, sep)
    ref = blocks._pandas_block("x.csv", _reader(raw), 0, len(raw), 1, ncols, sep, False)
    assert got is not None
    np.testing.assert_array_equal(got, ref)
    # each value is the nearest float64 to its token, as Python's float gives it
    tokens = raw.replace(b"\r", b"").replace(b",", b" ").replace(b";", b" ").split()
    assert got.ravel().tolist() == [float(t) for t in tokens]


@pytest.mark.parametrize("raw", [
    b"1 2\n\n3 4",        # a blank line is a row of dropouts (reference path)
    b"1 NaN\n3 4",        # NaN tokens
    b"1,,2\n3,4,5",       # an empty field
    b"1 2\n3",            # a short row (the reference path names it)
    b"1 2 3\n4 5 6",      # more values than columns
    b"1e 2\n3 4",         # not a number
    b"0x1 2\n3 4",        # letters
    b"1 2\r3 4",          # a lone CR
])
def test_anything_but_plain_rows_goes_to_the_reference_path(raw):
    sep = "," if b"," in raw else None
    assert blocks._numpy_block(_reader(raw), 0, len(raw), 2 if sep is None else 3, sep) is None


@pytest.mark.parametrize("raw, ncols, sep", [
    (b"1 2\n   \n3 4", 2, None),     # a line of blanks only
    (b"1 2\n3 4\n\n5 6", 2, None),   # a blank line inside
    (b"1 2 3\n4\n5 6", 2, None),     # six fields in three lines, but not two per line
    (b"1,2,3\n4\n5,6", 2, ","),      # the same with separators
    (b"1;2\n \n3;4", 2, ";"),        # a line of blanks in a separated block
    (b"1\n\n2", 1, ";"),             # a blank line in a one-column separated block
    (b"1\n \n2", 1, ";"),            # a line of blanks in it
    (b"1-2 3\n4 5", 2, None),        # two numbers run together: one field
    (b"1.2.3 4\n5 6", 2, None),      # not a number
    (b"1,2\n3,", 2, ","),            # an empty last field
])
def test_misplaced_fields_go_to_the_reference_path(raw, ncols, sep):
    assert blocks._numpy_block(_reader(raw), 0, len(raw), ncols, sep) is None


def test_a_final_line_end_and_leading_blanks_are_read():
    raw = b"  1.5   -2\n3e-3\t4\n"
    got = blocks._numpy_block(_reader(raw), 0, len(raw), 2, None)
    np.testing.assert_array_equal(got, [[1.5, -2.0], [3e-3, 4.0]])


@settings(max_examples=300, deadline=None)
@given(n=st.integers(1, 12), ncols=st.integers(1, 3), sep=st.sampled_from([None, ",", ";"]),
       edits=st.lists(st.tuples(st.integers(0, 10**6),
                                st.sampled_from(["", " ", "  ", "\n", "\n\n", ",", ";", ", ,",
                                                 "-", "+", ".", "e", "E", "1", "\t", "\r\n",
                                                 " \n ", "0.5"])),
                      min_size=1, max_size=4),
       seed=st.integers(0, 2**32 - 1))
def test_a_mutated_block_is_read_as_the_reference_reads_it_or_refused(n, ncols, sep, edits,
                                                                       seed):
    """Whatever is inserted or removed, the numpy path either leaves the block to the
    reference path (None) or gives exactly the reference path's values: never a number
    of its own (numpy's own parser reads an empty field as -1)."""
    vals = np.random.default_rng(seed).normal(scale=10.0, size=(n, ncols))
    text = "\n".join((sep or " ").join(f"{v:.6g}" for v in row) for row in vals)
    for pos, piece in edits:
        p = pos % (len(text) + 1)
        if piece == "":  # delete one character
            text = text[:p] + text[p + 1:]
        else:
            text = text[:p] + piece + text[p:]
    raw = text.encode()
    got = blocks._numpy_block(_reader(raw), 0, len(raw), ncols, sep)
    if got is None:
        return
    ref = blocks._pandas_block("x.csv", _reader(raw), 0, len(raw), 1, ncols, sep, False)
    np.testing.assert_array_equal(got, ref)
