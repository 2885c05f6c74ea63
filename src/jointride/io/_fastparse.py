"""Compiled (numba) parser of numeric text blocks and formatter of ERD data rows.

Parser
------
:func:`parse_block` turns the bytes of a data block (one row per line, ``ncols``
fields per row, separated by runs of spaces/tabs or by one separator byte) into a
float64 array ``(n_rows, ncols)``. The byte range is cut at newlines into chunks
that are parsed in parallel (``numba.prange``): pass 1 counts the lines of every
chunk, pass 2 parses each chunk into its own rows.

Numbers are converted with Clinger's fast path: the decimal digits are read as an
integer mantissa ``m`` (leading zeros skipped, at most 18 digits) and a decimal
exponent ``e``; when ``m <= 2**53`` and ``|e| <= 22`` both ``m`` and ``10**|e|`` are
exact doubles, so ``m * 10**e`` (or ``m / 10**-e``) is one correctly rounded IEEE
operation, i.e. exactly Python's ``float(token)``. A token of the same syntax
outside that range (more significant digits, a large exponent) is a *slow* token:
its bytes are collected and converted by numpy's string-to-float cast (David Gay's
correctly rounded ``strtod``, the same as ``float()``). Anything else (``inf``,
``0x10``, ``1e``, a short or long row, a lone ``\\r``, ...) is *bad*: the parser
does not guess and reports it, and the caller reads the block with its reference
(pandas) path, which then behaves exactly as before, errors included.

Accepted syntax (a subset of what both ``float()`` and pandas accept)::

    number := [+-] (digits [. [digits]] | . digits) [(e|E) [+-] digits]

NaN tokens are the exact strings given by the caller (``text.NA_TOKENS``); an
empty field and a blank (or whitespace-only) line are NaN.

Formatter
---------
:func:`format_rows` writes rows of float64 as ``%.{digits}g`` text (the output of
Python's ``"%.9g" % v``, byte for byte): the decimal digits are computed in double
arithmetic where that is provably exact, and by Python's own formatting for the rare
values close to a rounding tie or outside the exact range.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numba import prange
from numpy.typing import NDArray

from ..jit import PARALLEL_LOCK

#: Exact powers of ten 10**0 .. 10**22 (all representable in float64). [-]
_POW10 = np.array([10.0**k for k in range(23)])
#: Largest mantissa of the fast path: 2**53. [-]
_MAX_MANT = 2**53
#: Parsing statuses of a token.
_FAST, _SLOW, _NA, _BAD = 0, 1, 2, 3
#: Chunk size target of the parallel parser. [byte]
_CHUNK = 1 << 20
#: The lock of every parallel kernel launch (see
#: :data:`jointride.jit.PARALLEL_LOCK`): the parser's kernels release the GIL.
_PARALLEL = PARALLEL_LOCK


def na_table(tokens: list[str]) -> tuple[NDArray, NDArray]:
    """Concatenated bytes and offsets of the non-empty NaN tokens (for the kernels)."""
    toks = [t.encode("latin-1") for t in tokens if t]
    data = np.frombuffer(b"".join(toks), dtype=np.uint8).copy()
    off = np.zeros(len(toks) + 1, dtype=np.int64)
    off[1:] = np.cumsum([len(t) for t in toks])
    return data, off


@numba.njit(cache=True, nogil=True, inline="always")
def _number(buf, i, n, pow10):  # pragma: no cover - compiled
    """Longest number at ``buf[i:n]``: ``(status, value, end)``; ``i < n``.

    ``status`` is _FAST (``value`` exact), _SLOW (syntax accepted, value left to a
    correctly rounded strtod) or _BAD (no digits, or an exponent without digits).
    """
    c = buf[i]
    neg = c == 45  # '-'
    if c == 45 or c == 43:
        i += 1
    m = 0
    nd = 0
    e10 = 0
    while i < n:
        d = np.int64(buf[i]) - 48
        if d < 0 or d > 9:
            break
        m = m * 10 + d
        nd += 1
        i += 1
    if i < n and buf[i] == 46:  # '.'
        i += 1
        f0 = i
        while i < n:
            d = np.int64(buf[i]) - 48
            if d < 0 or d > 9:
                break
            m = m * 10 + d
            i += 1
        nd += i - f0
        e10 = f0 - i
    if nd == 0:
        return _BAD, 0.0, i
    if i < n and (buf[i] == 101 or buf[i] == 69):  # 'e' 'E'
        i += 1
        eneg = False
        if i < n and (buf[i] == 45 or buf[i] == 43):
            eneg = buf[i] == 45
            i += 1
        x0 = i
        x = 0
        while i < n:
            d = np.int64(buf[i]) - 48
            if d < 0 or d > 9:
                break
            if x < 100000:
                x = x * 10 + d
            i += 1
        if i == x0:
            return _BAD, 0.0, i
        e10 += -x if eneg else x
    if nd > 18:  # m may have overflowed; leading zeros count here (rare)
        return _SLOW, 0.0, i
    if m == 0:
        return _FAST, -0.0 if neg else 0.0, i
    if m > _MAX_MANT or e10 > 22 or e10 < -22:
        return _SLOW, 0.0, i
    v = np.float64(m)
    if e10 >= 0:
        v = v * pow10[e10]
    else:
        v = v / pow10[-e10]
    return _FAST, -v if neg else v, i


@numba.njit(cache=True, nogil=True, inline="always")
def _token(buf, s, e, na, na_off, pow10):  # pragma: no cover - compiled
    """Status and value of the whole token ``buf[s:e]`` (``s < e``)."""
    ln = e - s
    for k in range(na_off.size - 1):
        a = na_off[k]
        if na_off[k + 1] - a == ln:
            same = True
            for i in range(ln):
                if buf[s + i] != na[a + i]:
                    same = False
                    break
            if same:
                return _NA, np.nan
    st, v, q = _number(buf, s, e, pow10)
    if q != e:
        return _BAD, 0.0
    return st, v


@numba.njit(cache=True, nogil=True)
def _parse_chunk(
    buf, lo, hi, row, out, sep, trailing, na, na_off, pow10, rec_pos, rec_row, rec_col,
    rec_s, rec_e,
):  # pragma: no cover - compiled
    """Parse the lines starting in ``[lo, hi)`` into ``out[row:]``.

    Returns ``(n_slow, bad_row)``: the number of slow tokens and the row of the first
    bad line (-1 if none). Slow tokens are recorded from ``rec_pos`` on when the
    record arrays are not empty (their value is left NaN).
    """
    ncols = out.shape[1]
    n = buf.size
    nslow = 0
    record = rec_row.size > 0
    pos = lo
    if sep < 0:  # runs of spaces / tabs: scan and convert in one pass
        while pos < hi:
            p = pos
            j = 0
            nl = n
            while True:
                while p < n and (buf[p] == 32 or buf[p] == 9):
                    p += 1
                if p >= n:
                    break
                c = buf[p]
                if c == 10:
                    nl = p
                    break
                if c == 13 and (p + 1 >= n or buf[p + 1] == 10):
                    nl = p + 1
                    break
                st, v, q = _number(buf, p, n, pow10)
                ok = st != _BAD
                if ok and q < n:
                    c = buf[q]
                    ok = c == 32 or c == 9 or c == 10 or (
                        c == 13 and (q + 1 >= n or buf[q + 1] == 10)
                    )
                if not ok:  # NaN token, or not a number: the whole token decides
                    q = p
                    while q < n and buf[q] != 32 and buf[q] != 9 and buf[q] != 10:
                        q += 1
                    t = q
                    if t > p + 1 and buf[t - 1] == 13 and (t >= n or buf[t] == 10):
                        t -= 1
                        q = t
                    st, v = _token(buf, p, t, na, na_off, pow10)
                    if st == _BAD:
                        return nslow, row
                if j >= ncols:
                    return nslow, row
                if st == _SLOW:
                    if record:
                        rec_row[rec_pos + nslow] = row
                        rec_col[rec_pos + nslow] = j
                        rec_s[rec_pos + nslow] = p
                        rec_e[rec_pos + nslow] = q
                    nslow += 1
                    v = np.nan
                out[row, j] = v
                j += 1
                p = q
            if j == 0:  # blank (whitespace-only) line: every channel drops out
                for k in range(ncols):
                    out[row, k] = np.nan
            elif j != ncols:
                return nslow, row
            row += 1
            pos = nl + 1
        return nslow, -1
    while pos < hi:
        nl = pos
        while nl < n and buf[nl] != 10:
            nl += 1
        le = nl
        if le > pos and buf[le - 1] == 13:
            le -= 1
        # blank (space-only) line: every channel drops out (with a tab pandas differs)
        p = pos
        while p < le and buf[p] == 32:
            p += 1
        if p == le:
            for j in range(ncols):
                out[row, j] = np.nan
            row += 1
            pos = nl + 1
            continue
        j = 0
        # one separator byte; spaces/tabs around a value are ignored
        p = pos
        while True:
            tab_lead = False
            while p < le and (buf[p] == 32 or buf[p] == 9):
                tab_lead = tab_lead or buf[p] == 9
                p += 1
            s = p
            while p < le and buf[p] != sep:
                p += 1
            f_end = p
            t = p
            while t > s and (buf[t - 1] == 32 or buf[t - 1] == 9):
                t -= 1
            if t == s:  # empty field (pandas' handling of a tab in it is not emulated)
                if tab_lead:
                    return nslow, row
                v = np.nan
                st = _NA
            else:
                st, v = _token(buf, s, t, na, na_off, pow10)
                if st == _BAD or (st == _NA and (tab_lead or t < f_end)):
                    return nslow, row
            if j < ncols:
                if st == _SLOW:
                    if record:
                        rec_row[rec_pos + nslow] = row
                        rec_col[rec_pos + nslow] = j
                        rec_s[rec_pos + nslow] = s
                        rec_e[rec_pos + nslow] = t
                    nslow += 1
                    v = np.nan
                out[row, j] = v
            elif not (j == ncols and trailing and t == s):
                return nslow, row
            j += 1
            if p >= le:
                break
            p += 1  # skip the separator
        if j < ncols:
            return nslow, row
        row += 1
        pos = nl + 1
    return nslow, -1


@numba.njit(cache=True, nogil=True)
def _chunk_starts(buf, nchunks):  # pragma: no cover - compiled
    """Chunk boundaries: line starts near ``k * n / nchunks`` (last entry ``n``)."""
    n = buf.size
    starts = np.empty(nchunks + 1, dtype=np.int64)
    starts[0] = 0
    for k in range(1, nchunks):
        p = max(starts[k - 1], (n * k) // nchunks, 1)
        while p < n and buf[p - 1] != 10:
            p += 1
        starts[k] = p
    starts[nchunks] = n
    return starts


@numba.njit(cache=True, nogil=True)
def _count_newlines(b):  # pragma: no cover - compiled
    c = 0
    for i in range(b.size):
        c += b[i] == 10
    return c


@numba.njit(cache=True, nogil=True, parallel=True)
def _count_lines(buf, starts):  # pragma: no cover - compiled
    """Number of lines starting in each chunk."""
    nchunks = starts.size - 1
    n = buf.size
    counts = np.zeros(nchunks, dtype=np.int64)
    for k in prange(nchunks):
        c = _count_newlines(buf[starts[k] : starts[k + 1]])
        if starts[k] < starts[k + 1] and starts[k + 1] == n and buf[n - 1] != 10:
            c += 1
        counts[k] = c
    return counts


@numba.njit(cache=True, nogil=True, parallel=True)
def _parse_all(
    buf, starts, rows, out, sep, trailing, na, na_off, pow10, rec_off, rec_row, rec_col,
    rec_s, rec_e,
):  # pragma: no cover - compiled
    nchunks = starts.size - 1
    nslow = np.zeros(nchunks, dtype=np.int64)
    bad = np.full(nchunks, -1, dtype=np.int64)
    for k in prange(nchunks):
        ns, b = _parse_chunk(
            buf, starts[k], starts[k + 1], rows[k], out, sep, trailing, na, na_off, pow10,
            rec_off[k], rec_row, rec_col, rec_s, rec_e,
        )
        nslow[k] = ns
        bad[k] = b
    return nslow, bad


@numba.njit(cache=True, nogil=True)
def _gather(buf, s, e, width):  # pragma: no cover - compiled
    """Tokens ``buf[s[i]:e[i]]`` as rows of a zero-padded ``(k, width)`` byte array."""
    res = np.zeros((s.size, width), dtype=np.uint8)
    for i in range(s.size):
        for q in range(e[i] - s[i]):
            res[i, q] = buf[s[i] + q]
    return res


def parse_block(
    buf: NDArray, ncols: int, sep: str | None, trailing: bool, na: tuple[NDArray, NDArray],
    threads: int | None = None, *, max_rows: int | None = None, out: NDArray | None = None,
) -> tuple[NDArray | None, int]:
    """Parse a numeric text block; ``(values, -1)`` or ``(None, bad_row)``.

    Parameters
    ----------
    buf : ndarray of uint8
        The bytes of the block: whole lines, from the first data line to the last
        non-blank byte or to the line end of its last line (a final line end closes
        the last line, it does not add an empty one; blank lines before it are rows
        of NaN).
    ncols : int
        Values per row.
    sep : str or None
        One-character separator (``","`` or ``";"``), or None for runs of spaces/tabs.
    trailing : bool
        Whether a row may end with one extra, empty field (a trailing separator).
    na : (ndarray, ndarray)
        NaN tokens, from :func:`na_table`.
    threads : int, optional
        Chunks are made for this many threads (default numba's thread count).
    max_rows : int, optional
        Refuse (``(None, -3)``) a block of more lines, before allocating.
    out : ndarray, shape (m, ncols), optional
        C-contiguous float64 array to parse into when the block has at most ``m``
        lines (the values are then ``out[:n_rows]``).

    Returns
    -------
    values : ndarray, shape (n_rows, ncols), or None
        float64 values, each exactly ``float(token)``; NaN for NaN tokens, empty
        fields and blank lines. None if a line is outside the accepted syntax.
    bad_row : int
        0-based row of the first such line (-1 when ``values`` is given; it is the
        first bad row of its chunk, so not necessarily of the block).
    """
    if sep is not None and (len(sep) != 1 or sep in " \t\r\n.+-eE0123456789"):
        raise ValueError(f"sep={sep!r}: expected None or one separator character")
    sep_code = -1 if sep is None else ord(sep)
    n = int(buf.size)
    if n == 0:
        return np.empty((0, ncols)), -1
    nthreads = int(threads) if threads is not None else numba.get_num_threads()
    nchunks = max(1, min(n // _CHUNK, 4 * nthreads))
    starts = _chunk_starts(buf, nchunks)
    if nchunks == 1:  # small block: no thread launch
        # a final line end closes the last line; it does not start an empty one
        counts = np.array([_count_newlines(buf) + (buf[-1] != 10)], dtype=np.int64)
    else:
        with _PARALLEL:
            counts = _count_lines(buf, starts)
    rows = np.zeros(nchunks, dtype=np.int64)
    rows[1:] = np.cumsum(counts)[:-1]
    total = int(counts.sum())
    if max_rows is not None and total > max_rows:
        return None, -3
    if out is not None and out.shape[0] >= total and out.shape[1] == ncols:
        out = out[:total]
    else:
        out = np.empty((total, ncols))
    none = np.empty(0, dtype=np.int64)
    if nchunks == 1:
        ns, b = _parse_chunk(
            buf, 0, n, 0, out, sep_code, trailing, na[0], na[1], _POW10, 0, none, none, none,
            none,
        )
        nslow, bad = np.array([ns]), np.array([b])
    else:
        with _PARALLEL:
            nslow, bad = _parse_all(
                buf, starts, rows, out, sep_code, trailing, na[0], na[1], _POW10,
                np.zeros(nchunks, dtype=np.int64), none, none, none, none,
            )
    hit = bad[bad >= 0]
    if hit.size:
        return None, int(hit.min())
    k = int(nslow.sum())
    if k:
        off = np.zeros(nchunks, dtype=np.int64)
        off[1:] = np.cumsum(nslow)[:-1]
        rec = [np.empty(k, dtype=np.int64) for _ in range(4)]
        if nchunks == 1:
            _parse_chunk(buf, 0, n, 0, out, sep_code, trailing, na[0], na[1], _POW10, 0, *rec)
        else:
            with _PARALLEL:
                _parse_all(
                    buf, starts, rows, out, sep_code, trailing, na[0], na[1], _POW10, off,
                    *rec
                )
        r, c, s, e = rec
        width = int((e - s).max())
        # numpy's bytes -> float64 cast is a correctly rounded strtod (as float())
        with np.errstate(over="ignore"):  # 1e400 -> inf, rejected by the reader with its line
            out[r, c] = _gather(buf, s, e, width).view(f"S{width}").ravel().astype(np.float64)
    return out, -1


@numba.njit(cache=True, nogil=True)
def _count_fields(buf, sep):  # pragma: no cover - compiled
    """Fields of one line: runs of non-blank bytes (``sep < 0``) or ``sep`` count + 1."""
    n = buf.size
    if sep >= 0:
        c = 1
        for i in range(n):
            c += buf[i] == sep
        return c
    c = 0
    inside = False
    for i in range(n):
        b = buf[i]
        blank = b == 32 or b == 9 or b == 10 or b == 13 or b == 11 or b == 12
        if not blank and not inside:
            c += 1
        inside = not blank
    return c


def count_fields(line: bytes, sep: str | None) -> int:
    """Number of fields of one line, without splitting it (time linear, memory O(1)).

    Parameters
    ----------
    line : bytes
        One line.
    sep : str or None
        One-character separator, or None for runs of whitespace.

    Returns
    -------
    int
        Fields [-]: ``line.count(sep) + 1``, or the number of runs of non-whitespace
        bytes (0 for a blank line).
    """
    buf = np.frombuffer(line, dtype=np.uint8)
    if buf.size == 0:
        return 1 if sep is not None else 0
    return int(_count_fields(buf, -1 if sep is None else ord(sep)))


# --------------------------------------------------------------------------- writer


@numba.njit(cache=True, nogil=True)
def _digits_of(x, p, pow10):  # pragma: no cover - compiled
    """``(q, X, ok)`` with ``|x| ~ q * 10**(X - p + 1)``, ``10**(p-1) <= q < 10**p``.

    ``ok`` is False when the double arithmetic cannot be proven to round like an
    exact decimal conversion (near a tie, or a power of ten out of the exact range).
    """
    a = abs(x)
    X = int(np.floor(np.log10(a)))
    lo = 10.0 ** (p - 1)
    for _ in range(3):
        k = p - 1 - X
        if k > 22 or k < -22:
            return 0, X, False
        t = a * pow10[k] if k >= 0 else a / pow10[-k]
        frac = t - np.floor(t)
        # |t - exact| <= t * 2**-53 (one rounding): stay away from .5 by a margin, before the
        # digit count is judged (0.995 * 100 rounds to 99.5 and would carry into 100)
        if abs(frac - 0.5) <= t * 4.5e-16 + 1e-300:
            return 0, X, False
        q = np.floor(t + 0.5)
        if q >= lo * 10.0:
            X += 1
            continue
        if q < lo:
            X -= 1
            continue
        return np.int64(q), X, True
    return 0, X, False


@numba.njit(cache=True, nogil=True, parallel=True)
def _decompose(v, p, pow10, qs, xs, ok):  # pragma: no cover - compiled
    flat = v.size
    for i in prange(flat):
        x = v[i]
        if not np.isfinite(x) or x == 0.0:
            qs[i] = 0
            xs[i] = 0
            ok[i] = True
            continue
        q, X, good = _digits_of(x, p, pow10)
        qs[i] = q
        xs[i] = X
        ok[i] = good


@numba.njit(cache=True, nogil=True)
def _put_value(out, o, x, q, X, p):  # pragma: no cover - compiled
    """Write ``"%.{p}g" % x`` at ``out[o:]``; return the new offset."""
    if np.isnan(x):
        out[o] = 78
        out[o + 1] = 97
        out[o + 2] = 78
        return o + 3
    if x < 0 or (x == 0.0 and np.signbit(x)):
        out[o] = 45
        o += 1
    if np.isinf(x):
        out[o] = 105
        out[o + 1] = 110
        out[o + 2] = 102
        return o + 3
    if x == 0.0:
        out[o] = 48
        return o + 1
    dig = np.empty(20, dtype=np.uint8)
    for i in range(p - 1, -1, -1):
        dig[i] = 48 + q % 10
        q //= 10
    nd = p
    while nd > 1 and dig[nd - 1] == 48:
        nd -= 1
    if -4 <= X < p:  # fixed notation
        if X >= 0:
            for i in range(X + 1):
                out[o] = dig[i] if i < nd else 48
                o += 1
            if nd > X + 1:
                out[o] = 46
                o += 1
                for i in range(X + 1, nd):
                    out[o] = dig[i]
                    o += 1
        else:
            out[o] = 48
            out[o + 1] = 46
            o += 2
            for _ in range(-X - 1):
                out[o] = 48
                o += 1
            for i in range(nd):
                out[o] = dig[i]
                o += 1
    else:  # d.ddde+XX
        out[o] = dig[0]
        o += 1
        if nd > 1:
            out[o] = 46
            o += 1
            for i in range(1, nd):
                out[o] = dig[i]
                o += 1
        out[o] = 101
        o += 1
        out[o] = 45 if X < 0 else 43
        o += 1
        ax = -X if X < 0 else X
        if ax >= 100:
            out[o] = 48 + ax // 100
            o += 1
        out[o] = 48 + (ax // 10) % 10
        out[o + 1] = 48 + ax % 10
        o += 2
    return o


@numba.njit(cache=True, nogil=True, parallel=True)
def _format_block(v, qs, xs, p, sep, starts, out, width, used):  # pragma: no cover
    """Format rows ``starts[k]:starts[k+1]`` of ``v`` into ``out[k]``; lengths in ``used``."""
    ncols = v.shape[1]
    for k in prange(starts.size - 1):
        o = 0
        buf = out[k]
        for r in range(starts[k], starts[k + 1]):
            for j in range(ncols):
                if j:
                    buf[o] = sep
                    o += 1
                o = _put_value(buf, o, v[r, j], qs[r, j], xs[r, j], p)
            buf[o] = 10
            o += 1
        used[k] = o


def format_rows(values: NDArray, digits: int, sep: str = " ", block: int = 1 << 18) -> Any:
    """Yield the rows of a 2-D array as ``%.{digits}g`` text bytes, NaN as ``NaN``.

    The bytes are those of ``sep.join("%.{digits}g" % v for v in row) + "\\n"`` for
    each row (``"NaN"`` for NaN, ``"inf"``/``"-inf"`` for infinities), produced in
    blocks of ``block`` rows [-] so that memory stays bounded.

    Parameters
    ----------
    values : ndarray, shape (n, ncols)
    digits : int
        Significant digits, 1 .. 15 (above 15 the exactness argument of the double
        arithmetic does not hold; the caller uses Python formatting then).
    sep : str
        One-character separator.
    """
    if not 1 <= digits <= 15:
        raise ValueError(f"digits={digits}: expected 1 .. 15")
    v_all = np.asarray(values, dtype=np.float64)
    if v_all.ndim != 2:
        raise ValueError(f"values: expected a 2-D array, got shape {v_all.shape}")
    ncols = v_all.shape[1]
    width = ncols * (digits + 8) + 1  # sign . e+XXX per value, newline per row
    nthreads = numba.get_num_threads()
    for lo in range(0, v_all.shape[0], block):
        v = np.ascontiguousarray(v_all[lo : lo + block])
        qs = np.empty(v.shape, dtype=np.int64)
        xs = np.empty(v.shape, dtype=np.int64)
        ok = np.empty(v.shape, dtype=np.bool_)
        _decompose(v.ravel(), digits, _POW10, qs.ravel(), xs.ravel(), ok.ravel())
        if not ok.all():
            for r, c in zip(*np.nonzero(~ok), strict=True):
                mant, _, exp = f"{abs(float(v[r, c])):.{digits - 1}e}".partition("e")
                qs[r, c] = int(mant.replace(".", ""))
                xs[r, c] = int(exp)
        m = v.shape[0]
        nchunks = max(1, min(nthreads * 2, m // 1024))
        starts = (np.arange(nchunks + 1, dtype=np.int64) * m) // nchunks
        out = np.empty((nchunks, int((starts[1:] - starts[:-1]).max()) * width), np.uint8)
        used = np.zeros(nchunks, dtype=np.int64)
        _format_block(v, qs, xs, digits, ord(sep), starts, out, width, used)
        for k in range(nchunks):
            yield out[k, : used[k]].tobytes()
