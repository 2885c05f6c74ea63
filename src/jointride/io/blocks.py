"""The numeric block of text and ERD files: the shared parser, its checks, and the writer.

The block is parsed by the compiled parser of :mod:`jointride.io._fastparse` (chosen by
:func:`jointride.jit.use_compiled_parser`), :data:`STREAM_BYTES` of whole lines at a time,
else by pandas' C parser, the reference path (:func:`read_block`); only when a line is
rejected does a line-by-line Python scan run, to name the offending line.
:func:`write_rows` writes such a block.
"""

from __future__ import annotations

import io
import math
import re
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import FormatError, InputError
from ..jit import announce_compile, has_compiled_code, use_compiled_parser
from .safety import data_end, ends_with_line_end

#: Tokens read as a dropout (NaN). An empty field (between two commas, or a blank
#: line) is a dropout too.
NA_TOKENS = ["", "NaN", "nan", "NAN", "-NaN", "-nan", "NA", "N/A", "n/a"]


_NA_SET = frozenset(NA_TOKENS)


#: Significant digits written for elevations and distances.
ELEVATION_DIGITS = 9


DISTANCE_DIGITS = 12


class _Window(io.RawIOBase):
    """Read-only view of the bytes ``[start, end)`` of an open binary file."""

    def __init__(self, handle: io.BufferedReader, start: int, end: int) -> None:
        super().__init__()
        self._f = handle
        self._pos = start
        self._end = end
        handle.seek(start)

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        n = min(len(buffer), self._end - self._pos)
        if n <= 0:
            return 0
        got = self._f.readinto(memoryview(buffer)[:n])
        self._pos += got
        return got


def _tokens(line: str, sep: str | None) -> list[str]:
    if sep is None:
        return line.split()
    return [t.strip() for t in line.split(sep)]


#: Number syntax of a data value (the syntax of :mod:`._fastparse`, which both
#: ``float()`` and pandas accept): no ``inf``, no ``_`` digit groups, no hex.
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


#: Spellings of infinity that ``float()`` accepts; refused as infinite values.
_INFINITE = frozenset({"inf", "infinity"})


def finite_number(text: str) -> float | None:
    """``float(text)`` if ``text`` is a finite number in the data-value syntax, else None.

    The syntax is ``[+-] (digits [. [digits]] | . digits) [(e|E) [+-] digits]``
    (surrounding blanks allowed): no ``nan``/``inf`` spellings, no ``_`` digit
    groups, no hexadecimal, and no value beyond float64 (``1e400``).

    Parameters
    ----------
    text : str
        One token.

    Returns
    -------
    float or None
        The value (in the token's own units), or None if the token is refused.
    """
    t = text.strip()
    if len(t) > 400 or not _NUMBER.fullmatch(t):
        return None
    value = float(t)
    return value if math.isfinite(value) else None


def _check_tokens(
    path: object, line_no: int, line: str, ncols: int, sep: str | None, trailing: bool
) -> None:
    """Raise FormatError if one data line is not ``ncols`` numbers or dropouts.

    The syntax is that of :mod:`._fastparse` (:data:`_NUMBER`, the NaN tokens of
    :data:`NA_TOKENS`); ``inf`` and values beyond float64 are refused as infinite.
    """
    if line.strip() == "":
        return  # a blank line: every channel drops out
    from ._fastparse import count_fields

    if len(line) < 65536:
        toks = _tokens(line, sep)
        nfields = len(toks)
        if trailing and toks and toks[-1] == "":
            nfields -= 1
    else:  # count without splitting: bounded memory for a pathological line
        raw = line.rstrip("\r\n").encode("latin-1")
        nfields = count_fields(raw, sep)
        if trailing and sep is not None and raw.rstrip(b" \t").endswith(sep.encode()):
            nfields -= 1
    if nfields != ncols:
        what = "short row" if nfields < ncols else "too many values"
        raise FormatError(
            path, line_no, f"{what}: found {nfields} values, expected {ncols}"
            + (" (write NaN for a dropout)" if nfields < ncols else "")
        )
    toks = _tokens(line, sep)
    for col, t in enumerate(toks[:ncols]):
        if t in _NA_SET:
            continue
        if _NUMBER.fullmatch(t):
            if len(t) <= 400 and math.isfinite(float(t)):
                continue
        elif t.lstrip("+-").lower() not in _INFINITE:
            shown = t if len(t) <= 40 else t[:40] + "..."
            raise FormatError(path, line_no, f"non-numeric value {shown!r}")
        raise FormatError(path, line_no,
                          f"value in column {col + 1} is infinite or out of range "
                          "(expected a finite number, or NaN for a dropout)")


def _scan(
    path: object,
    handle: io.BufferedReader,
    start: int,
    end: int,
    first_line: int,
    ncols: int,
    sep: str | None,
    trailing: bool,
    rows: NDArray | None = None,
) -> None:
    """Check data lines one by one (slow path); only ``rows`` if given.

    Raises FormatError at the first bad line; returns if none is bad. Lines are read
    at most :func:`line_limit` bytes at a time, so a huge line costs bounded memory.
    """
    handle.seek(start)
    wanted = None if rows is None else set(int(r) for r in rows)
    last = -1 if rows is None else int(max(rows))
    limit = line_limit(ncols)
    pos = start
    i = 0
    while pos < end:
        raw = handle.readline(limit + 1)
        if not raw:
            break
        pos += len(raw)
        if len(raw) > limit and not raw.endswith(b"\n"):
            raise FormatError(path, first_line + i, _too_long(limit, ncols))
        if wanted is not None and i not in wanted:
            if i > last:
                break
            i += 1
            continue
        line = raw.decode("latin-1")
        _check_tokens(path, first_line + i, line, ncols, sep, trailing)
        if wanted is not None and i >= last:
            break
        i += 1


def line_limit(ncols: int) -> int:
    """Longest data line accepted for ``ncols`` values: 64 KiB + 256 bytes per value. [byte]

    Parameters
    ----------
    ncols : int
        Values per row [-].

    Returns
    -------
    int
        The limit [byte]; a longer line is refused as not a data row, after one pass.
    """
    return 65536 + 256 * int(ncols)


_LONE_CR = ("lone carriage returns (CR) as line ends, as in classic Mac OS files, are not "
            "supported; convert the line ends to LF or CR LF")


def _too_long(limit: int, ncols: int) -> str:
    return (f"line longer than {limit} bytes, the most a data row of {ncols} values "
            "may take: not a data row (a damaged file?)")


#: Separators the compiled parser handles (None: runs of spaces/tabs).
_FAST_SEPS = (None, ",", ";")


_NA_TABLE: tuple[NDArray, NDArray] | None = None


#: Bytes of the data block read and parsed at a time (whole lines). [byte]
STREAM_BYTES = 1 << 24


def _too_dense(path: object, line: int, rows: int, ncols: int, nbytes: int) -> FormatError:
    return FormatError(
        path, line, f"{rows} rows of {ncols} values need more than the {nbytes} bytes "
        "of data the file holds (every value takes at least one byte): the declared "
        "size or column count is wrong, or the file is truncated")


#: Bytes that end a line for pandas or split fields for ``str.split`` but not for the
#: compiled parser; a rejected line holding one goes to the reference path.
_ODD_BLANKS = re.compile(rb"[\r\x0b\x0c\x1c-\x1f\x85\xa0]")


def _parser_cached() -> bool:
    """Whether the compiled parser's kernels are in numba's disk cache (imports numba)."""
    from . import _fastparse

    return all(has_compiled_code(d) for d in (_fastparse._parse_chunk, _fastparse._parse_all))


#: Blocks up to this size that the compiled parser does not read (it is not loaded) are
#: tried with numpy's text parser before pandas': importing pandas costs 0.3-1.5 s of a
#: command's start-up, loading numba and the compiled parser about 1 s; numpy parses
#: about 80 MB/s (:data:`jointride.jit.PARSE_CACHED_MIN_BYTES` sets where the compiled
#: parser takes over). [byte]
NUMPY_BLOCK_MAX = 64 << 20
#: The bytes a block read by numpy may hold: digits, signs, points, exponents, blanks.
_PLAIN_NUMERIC = b"0123456789+-.eE \t\n"


def _fields_per_line(marks: NDArray, nl: NDArray, per_line: int) -> NDArray | None:
    """The sorted positions ``marks`` as a ``(rows, per_line)`` table, one row per line,
    or None when some line does not hold exactly ``per_line`` of them.

    ``nl`` are the positions of the line ends (the block has no final one), so line
    ``i`` runs from ``nl[i-1] + 1`` to ``nl[i] - 1``: with ``rows * per_line`` marks in
    all, line ``i`` holds exactly its share when its first mark lies after ``nl[i-1]`` and
    its last before ``nl[i]``."""
    rows = nl.size + 1
    if marks.size != rows * per_line:
        return None
    table = marks.reshape(rows, per_line)
    if per_line and rows > 1 and not ((table[1:, 0] > nl).all()
                                      and (table[:-1, -1] < nl).all()):
        return None
    return table


def _numpy_block(handle: io.BufferedReader, start: int, end: int, ncols: int,
                 sep: str | None) -> NDArray | None:
    """The block ``[start, end)`` by ``numpy.fromstring``, or None to leave it to pandas.

    Only a block of plain decimal numbers is taken: every byte a digit, sign, point,
    exponent letter, blank, line end or ``sep``, CR only before LF, no blank line, every
    row ``ncols`` values.  NaN tokens, empty fields, blank lines (dropout rows),
    trailing separators and every malformed row go to pandas' C parser (the reference
    path), which reads or names them.  The layout is checked by positions before
    parsing (:func:`_fields_per_line`): every line holds ``ncols`` runs of non-blank
    bytes and, with a separator, ``ncols - 1`` separators each lying between two of
    those runs (so no field is empty: numpy's parser reads an empty field as -1).  The
    parse must then read every run as one number (numpy's warning on a token it cannot
    read is an error here) and give ``rows * ncols`` values.  On such a block both
    parsers round each token correctly to the nearest float64 (tested against the
    reference path), so the values are the same.
    """
    if end - start > NUMPY_BLOCK_MAX:
        return None
    handle.seek(start)
    raw = handle.read(end - start)
    if b"\r" in raw:
        raw = raw.replace(b"\r\n", b"\n")
    if raw.endswith(b"\n"):
        raw = raw[:-1]
    extra = sep.encode("ascii") if sep else b""
    if not raw or raw.translate(None, _PLAIN_NUMERIC + extra):
        return None
    if sep:
        seps = np.flatnonzero(np.frombuffer(raw, dtype=np.uint8) == extra[0])
        raw = raw.replace(extra, b" ")
    data = np.frombuffer(raw, dtype=np.uint8)
    nl = np.flatnonzero(data == 10)
    filled = data > 32  # not a space, tab or line end (the only bytes <= 32 left)
    runs = np.flatnonzero(filled[1:] & ~filled[:-1]) + 1  # where a non-blank run starts
    if filled[0]:
        runs = np.concatenate(([0], runs))
    table = _fields_per_line(runs, nl, ncols)  # a blank line has no run
    if table is None:
        return None
    if sep:
        between = _fields_per_line(seps, nl, ncols - 1)
        if between is None or not ((table[:, :-1] < between).all()
                                   and (between < table[:, 1:]).all()):
            return None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            values = np.fromstring(raw, dtype=np.float64, sep=" ")
    except (ValueError, DeprecationWarning):
        return None
    if values.size != table.size:
        return None
    return values.reshape(table.shape)


class _Bad(Exception):
    """The compiled parser rejected a line that the reference (pandas) path may accept."""


def _stream_fast(
    path: object, handle: io.BufferedReader, start: int, end: int, first_line: int,
    ncols: int, sep: str | None, trailing: bool, unterminated: bool,
    expected_rows: int | None = None,
) -> NDArray | None:
    """The block ``[start, end)`` parsed by :mod:`._fastparse`, :data:`STREAM_BYTES` at a time.

    Memory: one chunk of bytes plus the values. A line the compiled parser rejects is
    checked by :func:`_check_tokens`, which raises the error at its line; if that check
    passes (a syntax only pandas reads), :class:`_Bad` asks for the reference path.
    """
    global _NA_TABLE
    if not use_compiled_parser(end - start, _parser_cached):
        return None  # the reference path costs less than loading or compiling the parser
    from . import _fastparse

    announce_compile(_fastparse._parse_chunk, "profile parser")
    if _NA_TABLE is None:
        _NA_TABLE = _fastparse.na_table(NA_TOKENS)
    limit = line_limit(ncols)
    parts: list[NDArray] = []
    rows = 0
    pos = start
    # the declared row count has been checked against the size: parse into one array
    whole = np.empty((expected_rows, ncols)) if expected_rows else None
    # one buffer, reused for every chunk (the parsed values never refer to it)
    buf = np.empty(min(end - start, max(STREAM_BYTES, 2 * limit)), dtype=np.uint8)
    while pos < end:
        want = min(end - pos, buf.size)
        handle.seek(pos)
        got = handle.readinto(buf.data[:want])
        if got != want:
            raise FormatError(path, first_line + rows, "the file shrank while it was read")
        cut = want
        if pos + want < end:
            nl = _last_newline(buf[:want])
            if nl < 0:
                raise FormatError(path, first_line + rows, _too_long(limit, ncols))
            cut = nl + 1
        arr = buf[:cut]
        room = max(0, ((pos + cut - start) + 1) // ncols - rows)  # one byte per value
        dest = whole[rows:] if whole is not None and rows < whole.shape[0] else None
        values, bad = _fastparse.parse_block(arr, ncols, sep, trailing, _NA_TABLE,
                                             max_rows=room, out=dest)
        if values is None and bad == -3:
            raise _too_dense(path, first_line + rows, rows + room + 1, ncols, end - start)
        if values is None:
            nls = np.flatnonzero(arr == 10)
            lo = 0 if bad == 0 else int(nls[bad - 1]) + 1
            hi = int(nls[bad]) if bad < nls.size else cut
            line_no = first_line + rows + bad
            last = pos + hi >= end
            if hi - lo > limit:
                exc = FormatError(path, line_no, _too_long(limit, ncols))
                raise _truncated(path, line_no, exc.problem) if last and unterminated else exc
            line = bytes(arr[lo:hi])
            if _ODD_BLANKS.search(line.rstrip(b"\r\n") if sep is None else
                                  line.rstrip(b"\n")[:-1]):
                raise _Bad  # a line end or blank only pandas (or str.split) knows
            if b'"' in line or b"'" in line:
                raise _Bad  # quoted fields: pandas' quoting rules decide
            try:
                _check_tokens(path, line_no, line.decode("latin-1"), ncols, sep, trailing)
            except FormatError as exc:
                if exc.problem.startswith("too many") and hi - lo <= limit and all(
                        t in _NA_SET for t in _tokens(line.decode("latin-1"), sep)[ncols:]):
                    raise _Bad from None  # extra empty/NaN fields: pandas' rules decide
                if last and unterminated:
                    raise _truncated(path, line_no, exc.problem) from None
                raise
            raise _Bad
        if dest is None or values.base is not whole:
            parts.append(values)
        rows += values.shape[0]
        pos += cut
    if whole is not None:
        filled = min(rows, whole.shape[0]) if not parts else rows - sum(
            p.shape[0] for p in parts)
        if not parts:
            return whole[:filled] if filled < whole.shape[0] else whole
        parts.insert(0, whole[:filled])
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts) if parts else np.empty((0, ncols))


def _last_newline(arr: NDArray) -> int:
    """Index of the last LF byte of ``arr``, or -1; searched backwards 64 KiB at a time."""
    hi = arr.size
    while hi > 0:
        lo = max(0, hi - 65536)
        hit = np.flatnonzero(arr[lo:hi] == 10)
        if hit.size:
            return lo + int(hit[-1])
        hi = lo
    return -1


def _truncated(path: object, line: int, detail: str | None = None) -> FormatError:
    extra = f" ({detail})" if detail else ""
    return FormatError(
        path, line, "file looks truncated: its last line has no line end" + extra
        + "; a complete file ends every line with a line end")


def read_block(
    path: object,
    handle: io.BufferedReader,
    start: int,
    first_line: int,
    ncols: int,
    sep: str | None,
    *,
    engine: str = "auto",
    require_line_end: bool = False,
    expected_rows: int | None = None,
) -> NDArray:
    """Parse the numeric block of a file into float64, one column per field.

    With ``engine="auto"`` the compiled parser of :mod:`jointride.io._fastparse`
    reads the block, :data:`STREAM_BYTES` of whole lines at a time (memory: one
    chunk plus the values); every value is exactly ``float(token)``. A line it
    does not accept is checked in Python, which names it (a non-numeric value, a
    short or long row, ``inf``); a line outside its syntax that the check passes
    (a separator other than ``,`` ``;`` or whitespace, a tab in an empty field
    ...) sends the block to pandas' C parser (``engine="pandas"``), the reference
    path; only then does a line-by-line scan name the offending line.

    Parameters
    ----------
    path : path-like
        File name, for error messages.
    handle : binary file
        The open file.
    start : int
        Byte offset of the first data line. [byte]
    first_line : int
        1-based line number of that line.
    ncols : int
        Values per row.
    sep : str or None
        Field separator; None for runs of whitespace.
    engine : {"auto", "pandas"}
        ``"pandas"`` skips the compiled parser.
    require_line_end : bool
        Refuse a block whose last line has no line end, as a truncated file.
    expected_rows : int, optional
        Rows the header declares; checked against the size of the block before
        anything is allocated (every value takes at least one byte).

    Returns
    -------
    ndarray, shape (n_rows, ncols)
        Values; NaN for dropouts (NaN tokens, empty fields, blank lines).
        Trailing whitespace at the end of the file is ignored.

    Raises
    ------
    FormatError
        Naming the line of a non-numeric value, a short row or a row with too
        many values, an infinite value, a line too long to be a data row, a
        declared size the file cannot hold, or (``require_line_end``) a last
        line without its line end.
    """
    if engine not in ("auto", "pandas"):
        raise InputError(f"engine={engine!r}: expected 'auto' or 'pandas'")
    end = data_end(handle, start)
    if end > start and expected_rows is not None and expected_rows * ncols > (end - start) + 1:
        raise _too_dense(path, first_line, expected_rows, ncols, end - start)
    if end <= start:
        return np.empty((0, ncols))
    unterminated = require_line_end and not ends_with_line_end(handle, end)
    handle.seek(start)
    limit = line_limit(ncols)
    first = handle.readline(limit + 1).decode("latin-1").rstrip("\r\n")
    trailing = sep is not None and first.rstrip().endswith(sep)
    values: NDArray | None = None
    if engine == "auto" and sep in _FAST_SEPS:
        try:
            values = _stream_fast(path, handle, start, end, first_line, ncols, sep, trailing,
                                  unterminated, expected_rows)
        except _Bad:
            values = None
    if values is None and engine == "auto" and sep in _FAST_SEPS and not trailing:
        values = _numpy_block(handle, start, end, ncols, sep)
    if values is None:
        values = _pandas_block(path, handle, start, end, first_line, ncols, sep, trailing)
    values = _reject_infinite(path, values, first_line)
    if unterminated:
        raise _truncated(path, first_line + values.shape[0] - 1)
    return values


def _pandas_block(
    path: object, handle: io.BufferedReader, start: int, end: int, first_line: int,
    ncols: int, sep: str | None, trailing: bool,
) -> NDArray:
    """The block parsed by pandas' C parser (the reference path)."""
    import pandas as pd  # the reference path only: ~0.4 s the compiled path does not need

    names = list(range(ncols + 1 if trailing else ncols))
    window = io.BufferedReader(_Window(handle, start, end), buffer_size=1 << 20)
    kwargs: dict[str, Any] = dict(
        header=None,
        names=names,
        index_col=False,
        dtype=np.float64,
        engine="c",
        skip_blank_lines=False,
        keep_default_na=False,
        na_values=NA_TOKENS,
    )
    if sep is None:
        kwargs["sep"] = r"\s+"
    else:
        kwargs.update(sep=sep, skipinitialspace=True)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            frame = pd.read_csv(window, **kwargs)
    except (ValueError, pd.errors.ParserError, pd.errors.ParserWarning, TypeError):
        _scan(path, handle, start, end, first_line, ncols, sep, trailing)
        raise FormatError(path, first_line, "could not parse the data block") from None
    values = frame.to_numpy(dtype=np.float64)
    del frame
    if not values.flags.writeable:  # a view of pandas' (copy-on-write) buffer
        values = values.copy()
    if trailing:
        if not np.isnan(values[:, -1]).all():
            _scan(path, handle, start, end, first_line, ncols, sep, trailing)
        values = values[:, :ncols]
    # A short row is read as NaN in its last field(s): check the rows that could be.
    suspect = np.flatnonzero(np.isnan(values[:, -1]))
    if suspect.size:
        _scan(path, handle, start, end, first_line, ncols, sep, trailing, rows=suspect)
    return values


def _reject_infinite(path: object, values: NDArray, first_line: int) -> NDArray:
    """Refuse infinite values (``inf``, or numbers beyond float64 such as ``1e400``).

    NaN is a dropout; an infinite elevation is a damaged file, reported with its line.
    """
    inf = np.isinf(values)
    if inf.any():
        row, col = (int(i[0]) for i in np.nonzero(inf))
        raise FormatError(path, first_line + row,
                          f"value in column {col + 1} is infinite or out of range "
                          "(expected a finite number, or NaN for a dropout)")
    return values


def write_rows(handle: Any, values: NDArray, digits: int, sep: str = " ") -> None:
    """Write a 2-D array as delimited text with ``digits`` significant digits, NaN as ``NaN``.

    Written in blocks by pandas, so memory stays bounded and speed near C.

    Parameters
    ----------
    handle : text file
        Open for writing.
    values : ndarray, shape (n, m)
        The rows. [any unit]
    digits : int
        Significant digits of each number.
    sep : str
        Field separator.

    Returns
    -------
    None

    Examples
    --------
    >>> import io
    >>> import numpy as np
    >>> out = io.StringIO()
    >>> write_rows(out, np.array([[0.0, 0.0015], [0.25, np.nan]]), 4, ",")
    >>> out.getvalue().split()
    ['0,0.0015', '0.25,NaN']
    """
    import pandas as pd

    block = 1 << 18
    for lo in range(0, values.shape[0], block):
        pd.DataFrame(values[lo : lo + block], copy=False).to_csv(
            handle, sep=sep, header=False, index=False, float_format=f"%.{digits}g",
            na_rep="NaN", lineterminator="\n",
        )
