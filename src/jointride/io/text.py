"""Delimited-text profile files (CSV, whitespace), and the fast numeric-block parser.

The numeric block of both text and ERD files is parsed by pandas' C parser
(:func:`read_block`); only when that parser rejects the block, or a row may be
short, does a line-by-line Python scan run, to name the offending line.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
import stat
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..checks import SPACING_LEVELS, csv_cell
from ..errors import FormatError, InputError
from ..profile import Profile
from .units import canonical_unit, length_factor

#: Tokens read as a dropout (NaN). An empty field (between two commas, or a blank
#: line) is a dropout too.
NA_TOKENS = ["", "NaN", "nan", "NAN", "-NaN", "-nan", "NA", "N/A", "n/a"]
_NA_SET = frozenset(NA_TOKENS)

#: Default tolerance of :func:`read_text` on the distance column: the largest
#: allowed departure of any distance from the uniform grid ``d0 + i*dx``, as a
#: fraction of ``dx``.
SPACING_TOLERANCE = 0.1

#: Column names taken as the distance column when ``distance_column`` is not given.
DISTANCE_NAMES = ("distance", "dist", "d", "station", "chainage", "x")

#: Significant digits written for elevations and distances.
ELEVATION_DIGITS = 9
DISTANCE_DIGITS = 12

#: Longest header or comment line read. [byte]
HEADER_LINE_LIMIT = 1 << 24
#: Most columns a text file may have. [-]
MAX_COLUMNS = 100_000
#: Sample interval a file may give, [m]: 1 um .. 1 km (``SPACING_LEVELS["file"]``).
SPACING_RANGE_M = (SPACING_LEVELS["file"].low, SPACING_LEVELS["file"].high)
#: Largest distance of a first sample accepted, in magnitude (100,000 km). [m]
MAX_START_M = 1e8

_BOM_UTF8 = b"\xef\xbb\xbf"
_BOM_OTHER = {
    b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32",
    b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16",
}


def open_regular(path: str | os.PathLike) -> tuple[io.BufferedReader, int, int]:
    """Open a regular file for reading, without ever blocking on a FIFO or device.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    handle : binary file
        Open at offset ``bom`` (just after a UTF-8 byte-order mark, if any).
    size : int
        File size. [byte]
    bom : int
        Length of the UTF-8 byte-order mark at the start: 3 or 0. [byte]

    Raises
    ------
    InputError
        The path does not exist, is not a regular file (a directory, FIFO, socket or
        device, named with its kind), or cannot be read.
    FormatError
        The file starts with a UTF-16 or UTF-32 byte-order mark.
    """
    src = str(path)
    check_regular_file(path)
    try:  # O_NONBLOCK: if a FIFO replaced the file since the stat, open does not block
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        raise InputError(f"{src}: cannot read the file ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"{src}: not a regular file (a {_kind(info.st_mode)}); "
                             "expected a profile file")
        handle = os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise
    head = handle.read(4)
    bom = 3 if head.startswith(_BOM_UTF8) else 0
    for mark, name in _BOM_OTHER.items():
        if head.startswith(mark):
            handle.close()
            raise FormatError(src, 1, f"{name} text (byte-order mark {mark.hex(' ')}); "
                              "save the file as UTF-8 or plain ASCII text")
    handle.seek(bom)
    return handle, int(info.st_size), bom  # type: ignore[return-value]


def check_regular_file(path: str | os.PathLike) -> None:
    """Refuse, by name and kind, a path that is not a readable regular file.

    Nothing is opened: a FIFO would block and ``/dev/zero`` never ends.

    Parameters
    ----------
    path : path-like
        The file.

    Raises
    ------
    InputError
        ``path=...: no such file``, ``... is a directory``, ``... not a regular file
        (a FIFO (named pipe))`` and the like, or ``... cannot read the file``.
    """
    src = str(path)
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise InputError(f"path={src!r}: no such file") from None
    except OSError as exc:
        raise InputError(f"path={src!r}: cannot read the file ({exc.strerror or exc})") from None
    if stat.S_ISDIR(info.st_mode):
        raise InputError(f"path={src!r}: is a directory, expected a profile file")
    if not stat.S_ISREG(info.st_mode):
        raise InputError(f"path={src!r}: not a regular file (a {_kind(info.st_mode)}); "
                         "expected a profile file")
    if not os.access(path, os.R_OK):
        raise InputError(f"path={src!r}: permission denied (not readable)")


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "directory"), (stat.S_ISFIFO, "FIFO (named pipe)"),
                       (stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"),
                       (stat.S_ISSOCK, "socket")):
        if test(mode):
            return name
    return "special file"


def read_header_line(handle: io.BufferedReader, path: object, line_no: int) -> bytes:
    """One header line (with its line end), at most :data:`HEADER_LINE_LIMIT` bytes.

    Parameters
    ----------
    handle : binary file
        The open file, at the start of the line.
    path : path-like
        File name, for the error message.
    line_no : int
        1-based number of the line, for the error message.

    Returns
    -------
    bytes
        The line (empty at the end of the file).

    Raises
    ------
    FormatError
        If the line is longer.
    """
    raw = handle.readline(HEADER_LINE_LIMIT + 1)
    if len(raw) > HEADER_LINE_LIMIT and not raw.endswith(b"\n"):
        raise FormatError(path, line_no, f"header line longer than {HEADER_LINE_LIMIT} "
                          "bytes: not a profile file header (a damaged file?)")
    return raw


def check_spacing(path: object, line: int | None, what: str, value: float, unit: str,
                  factor: float, raw: str | None = None) -> float:
    """``value * factor`` [m] if a file may give it as its sample interval.

    The bounds are the ``"file"`` level of :data:`jointride.checks.SPACING_LEVELS`
    (:data:`SPACING_RANGE_M`).

    Parameters
    ----------
    path : object
        File named in the message.
    line : int or None
        Line number named in the message (None: no line).
    what : str
        Field named in the message (e.g. ``"spacing"``).
    value : float
        The value as read. [unit]
    unit : str
        The unit of ``value``, for the message.
    factor : float
        Size of one ``unit`` in metres. [m]
    raw : str, optional
        Text shown in the message instead of ``value``.

    Returns
    -------
    float
        ``value * factor``. [m]

    Raises
    ------
    FormatError
        Naming ``what``, the value and its unit, and the accepted range.

    Examples
    --------
    >>> check_spacing("a.csv", 2, "spacing", 1.0, "in", 0.0254)
    0.0254
    >>> check_spacing("a.csv", 2, "spacing", 0.0, "in", 0.0254)
    Traceback (most recent call last):
    ...
    jointride.errors.FormatError: a.csv, line 2: spacing=0.0 in: expected a sample interval ...
    """
    level = SPACING_LEVELS["file"]
    lo, hi = level.low, level.high
    metres = value * factor
    if not (math.isfinite(metres) and level.contains(metres)):
        shown = repr(raw) if raw is not None else repr(value)
        raise FormatError(path, line, f"{what}={shown} {unit}: expected a sample interval "
                          f"from {lo:g} m to {hi:g} m")
    return metres


def check_start(path: object, line: int | None, what: str, value: float, unit: str,
                factor: float, raw: str | None = None) -> float:
    """``value * factor`` [m] if it is a finite distance within +-:data:`MAX_START_M`.

    Parameters
    ----------
    path : object
        File named in the message.
    line : int or None
        Line number named in the message (None: no line).
    what : str
        Field named in the message (e.g. ``"spacing"``).
    value : float
        The value as read. [unit]
    unit : str
        The unit of ``value``, for the message.
    factor : float
        Size of one ``unit`` in metres. [m]
    raw : str, optional
        Text shown in the message instead of ``value``.

    Returns
    -------
    float
        ``value * factor``. [m]

    Raises
    ------
    FormatError
        Naming ``what``, the value and its unit, and the accepted range.

    Examples
    --------
    >>> round(check_start("a.pro", 3, "start", 3.0, "ft", 0.3048), 6)
    0.9144
    """
    metres = value * factor
    if not (math.isfinite(metres) and abs(metres) <= MAX_START_M):
        shown = repr(raw) if raw is not None else repr(value)
        raise FormatError(path, line, f"{what}={shown} {unit}: expected a finite distance "
                          f"of at most {MAX_START_M:g} m in magnitude")
    return metres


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


def data_end(handle: io.BufferedReader, start: int) -> int:
    """Byte offset just after the last non-whitespace byte at or after ``start``. [byte]

    Parameters
    ----------
    handle : io.BufferedReader
        A seekable binary file; its position is moved.
    start : int
        Byte offset the data begins at. [byte]

    Returns
    -------
    int
        End of the data, ``start`` for data that is all whitespace. [byte]

    Examples
    --------
    >>> import io
    >>> data_end(io.BufferedReader(io.BytesIO(b"1 2\\n3 4\\n\\n  \\n")), 0)
    7
    """
    handle.seek(0, os.SEEK_END)
    end = handle.tell()
    block = 65536
    while end > start:
        lo = max(start, end - block)
        handle.seek(lo)
        chunk = handle.read(end - lo)
        stripped = chunk.rstrip()
        if stripped:
            return lo + len(stripped)
        end = lo
    return start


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
    from ..standards import e1926 as _kernel

    if not _kernel.use_compiled_parser(end - start):
        return None  # the reference path costs less than loading or compiling the parser
    from . import _fastparse

    _kernel.announce_compile(_fastparse._parse_chunk, "profile parser")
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


def ends_with_line_end(handle: io.BufferedReader, end: int) -> bool:
    """Whether a line end (LF) follows the last non-blank byte, at offset ``end``.

    Parameters
    ----------
    handle : binary file
        The open file.
    end : int
        Offset just after the last non-blank byte (:func:`data_end`). [byte]

    Returns
    -------
    bool
        True if the blank bytes after ``end`` hold a ``\\n``.
    """
    handle.seek(end)
    while True:
        chunk = handle.read(65536)
        if not chunk:
            return False
        if b"\n" in chunk:
            return True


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


def atomic_write(path: str | os.PathLike, write: Any) -> None:
    """Call ``write(text_file)`` on a temporary file beside ``path``, then move it into place.

    :func:`jointride.atomic.atomic_write` with the profile files' text encoding
    (latin-1, ``\\n`` line ends); on any error ``path`` is left untouched.

    Parameters
    ----------
    path : path-like
        Target file; its directory must exist.
    write : callable
        Called once with the open text file.

    Returns
    -------
    None

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     target = os.path.join(d, "p.txt")
    ...     atomic_write(target, lambda f: f.write("0 0.001"))
    ...     print(pathlib.Path(target).read_text())
    0 0.001
    """
    from ..atomic import atomic_write as _atomic

    with _atomic(path, "w", encoding="latin-1", newline="\n") as handle:
        write(handle)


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


def _is_number(tok: str) -> bool:
    if tok in _NA_SET:
        return True
    try:
        float(tok)
    except ValueError:
        return False
    return True


def _sniff(line: str) -> str | None:
    for sep in (",", ";", "\t"):
        if sep in line:
            return sep
    return None


def _pick(spec: str | int, names: list[str], what: str, src: str = "") -> int:
    where = f"{src}: " if src else ""
    if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        if not -len(names) <= int(spec) < len(names):
            raise InputError(f"{where}{what}={spec!r}: file has {len(names)} columns")
        return int(spec) % len(names)
    if spec in names:
        return names.index(spec)
    lowered = [n.lower() for n in names]
    if str(spec).lower() in lowered:
        return lowered.index(str(spec).lower())
    raise InputError(f"{where}{what}={spec!r}: no such column; columns are {', '.join(names)}")


def _no_duplicates(src: str, line: int | None, what: str, names: Sequence[str]) -> None:
    """Refuse repeated names (a repeated channel would hide the other one)."""
    seen: set[str] = set()
    dup = []
    for n in names:
        if n in seen and n not in dup:
            dup.append(n)
        seen.add(n)
    if dup:
        raise FormatError(src, line, f"duplicate {what} {', '.join(repr(d) for d in dup)} "
                          "(every channel needs its own name)")


def _written_fields(src: str, line: int | None, written: dict[str, Any]) -> dict[str, Any]:
    """The ``# jointride:`` fields, checked: units known, numbers finite, names unique.

    Returns the validated ``n_samples`` (when present) under that key.
    """
    out: dict[str, Any] = {}
    for key in ("elevation_unit", "distance_unit"):
        if key in written:
            value = written[key]
            try:
                if not isinstance(value, str):
                    raise InputError(str(value))
                canonical_unit(value)
            except InputError:
                raise FormatError(src, line, f"'# jointride:' {key}={value!r}: expected a "
                                  "length unit such as 'm' or 'mm'") from None
    for key in ("start_m", "spacing_m"):
        if key in written:
            value = written[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    finite_number(repr(value)) is not None):
                raise FormatError(src, line, f"'# jointride:' {key}={value!r}: expected a "
                                  "finite number")
    if "start_m" in written:
        check_start(src, line, "'# jointride:' start_m", float(written["start_m"]), "m", 1.0)
    if "spacing_m" in written:
        check_spacing(src, line, "'# jointride:' spacing_m", float(written["spacing_m"]), "m",
                      1.0)
    if "n_samples" in written:
        n = written["n_samples"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise FormatError(src, line, f"'# jointride:' n_samples={n!r}: expected an "
                              "integer >= 0")
        out["n_samples"] = n
    if "channels" in written:
        chans = written["channels"]
        if not isinstance(chans, list) or not all(isinstance(c, str) for c in chans):
            raise FormatError(src, line, f"'# jointride:' channels={chans!r}: expected a "
                              "list of names")
        _no_duplicates(src, line, "channel names in the '# jointride:' line", chans)
    return out


def unit_from_name(name: str) -> str | None:
    """Length unit carried by a column name, e.g. ``LWP_mm``, ``distance [ft]``, ``elev (in)``.

    Parameters
    ----------
    name : str
        A column name from a file header.

    Returns
    -------
    str or None
        The canonical unit symbol (see :func:`jointride.io.units.canonical_unit`), or
        None when the name carries none.

    Examples
    --------
    >>> unit_from_name("LWP_mm"), unit_from_name("distance [ft]"), unit_from_name("left")
    ('mm', 'ft', None)
    """
    from .units import _ALIASES

    text = name.strip().lower()
    for open_, close in (("[", "]"), ("(", ")")):
        if text.endswith(close) and open_ in text:
            candidate = text[text.rindex(open_) + 1 : -1].strip()
            return _ALIASES.get(candidate)
    if "_" in text:
        return _ALIASES.get(text.rsplit("_", 1)[1])
    return None


def _infer_unit(src: str, names: list[str], what: str) -> str | None:
    """The one unit the named columns carry, None if none does; an error if they disagree."""
    units = {n: unit_from_name(n) for n in names}
    found = {u for u in units.values() if u is not None}
    if len(found) > 1:
        raise FormatError(src, None, f"{what} columns carry different units in their names "
                          f"({', '.join(f'{n}: {u}' for n, u in units.items() if u)}); "
                          f"give {what}_unit= explicitly")
    return found.pop() if found else None


def base_name(name: str) -> str:
    """A column name without its unit, lower case: ``"Station [ft]"`` -> ``"station"``.

    Parameters
    ----------
    name : str
        A column name as in the file.

    Returns
    -------
    str
        The name up to its first ``[``, ``(`` or ``_``, stripped and lower case.
    """
    base = name.strip().lower()
    for cut in ("[", "(", "_"):
        base = base.split(cut)[0].strip()
    return base


#: A number written with a decimal comma (``-2,668``, ``,5``, ``1,5e-3``).
_COMMA_NUMBER = re.compile(r"[+-]?[0-9]*,[0-9]+(?:[eE][+-]?[0-9]+)?")
#: A row of exactly two whole numbers joined by a comma (``-2,668``).
_INT_COMMA_INT = re.compile(r"\s*([+-]?[0-9]+),([0-9]+)\s*")
#: Data rows looked at to decide on decimal commas.
DECIMAL_SNIFF_ROWS = 1000


def _sample_rows(path: str | os.PathLike, n: int) -> tuple[list[str], list[str]]:
    """The first non-blank, non-comment lines: (all of them, up to n + 1; the same without a
    first line that is not numbers-like, taken as a header)."""
    handle, _, bom = open_regular(path)
    rows: list[str] = []
    with handle:
        budget = 1 << 22  # 4 MiB looked at, at most
        while len(rows) <= n and budget > 0:
            raw = handle.readline(1 << 20)
            if not raw:
                break
            budget -= len(raw)
            text = raw.decode("utf-8" if bom else "latin-1", errors="replace").strip()
            if text and not text.startswith("#"):
                rows.append(text)
    if not rows:
        return rows, rows
    numeric = re.compile(r"[0-9+\-.,;\teE\s]+|.*(nan|NaN|NA).*")
    data = rows[1:] if not numeric.fullmatch(rows[0]) else rows
    return rows, data


def decimal_comma(path: str | os.PathLike) -> dict[str, Any] | None:
    """How a file writes decimal commas, if it does: its separator and why; None if not.

    Two layouts are read (issue: European spreadsheets write ``-2,668`` for -2.668):

    * fields separated by ``;`` or tabs, values with a comma (``0;-2,668;-2,708``);
    * one value per row: every row two whole numbers joined by a comma
      (``-2,668``), under a header of one name, or without a header when the
      first numbers do not increase (a distance column would) and every second
      number has the same count of digits (the decimals of a fixed format).

    Parameters
    ----------
    path : path-like
        A text profile.

    Returns
    -------
    dict or None
        ``{"separator": ";" | "\t" | None, "reason": str}``; None for a file with
        decimal points.

    Raises
    ------
    FormatError
        When every row is two whole numbers joined by a comma and it cannot be told
        whether they are one value with a decimal comma or two columns.
    """
    rows, data = _sample_rows(path, DECIMAL_SNIFF_ROWS)
    src = str(path)
    if not data or not any("," in r for r in data):
        return None
    for sep in (";", "\t"):
        if all(sep in r for r in data):
            fields = [t.strip() for r in data for t in r.split(sep)]
            if any(_COMMA_NUMBER.fullmatch(t) for t in fields) and all(
                    _COMMA_NUMBER.fullmatch(t) or _NUMBER.fullmatch(t) or t in _NA_SET
                    for t in fields):
                return {"separator": sep, "reason": f"fields separated by {sep!r} hold "
                        "numbers with a comma (as -2,668)"}
            return None
    pairs = [_INT_COMMA_INT.fullmatch(r) for r in data]
    if not all(pairs) or len(data) < 2:
        return None
    header = rows[0] if rows[0] is not data[0] else None
    if header is not None:
        names = [t for t in header.split(",") if t.strip()]
        if len(names) == 1:
            return {"separator": None, "reason": f"one column ({header.strip()!r}) and every "
                    "row two whole numbers joined by a comma"}
        return None  # a header of two names: two columns
    whole = [int(m.group(1)) for m in pairs if m]
    digits = {len(m.group(2)) for m in pairs if m}
    if all(b > a for a, b in zip(whole, whole[1:], strict=False)):
        return None  # the first numbers increase: a distance column and a value
    if len(digits) == 1:
        return {"separator": None, "reason": "every row two whole numbers joined by a comma, "
                f"the first not increasing, the second always {digits.pop()} digits"}
    raise FormatError(src, None, "every row is two whole numbers joined by a comma "
                      f"({data[0]!r}): one value with a decimal comma, or two columns? Give "
                      "--delimiter , to read two columns, or save the file with a point as "
                      "the decimal mark")


def _read_decimal_comma(path: str | os.PathLike, how: dict[str, Any], kwargs: dict[str, Any]
                        ) -> Profile:
    """Read a decimal-comma file through a converted private copy (``,`` -> ``.``)."""
    import tempfile

    src = str(path)
    sep = how["separator"]
    with tempfile.TemporaryDirectory(prefix="jointride-comma-") as tmp:
        target = os.path.join(tmp, os.path.basename(src) or "profile")
        handle, _, _ = open_regular(path)
        with handle, open(target, "xb") as out:
            for raw in handle:
                if raw.lstrip().startswith(b"#"):
                    out.write(raw)
                else:
                    out.write(raw.replace(b",", b"."))
        try:
            profile = read_text(target, **{**kwargs, "delimiter": sep if sep else ","},
                                _decimal=False)
        except FormatError as exc:  # named by the file the user gave
            raise FormatError(src, exc.line, exc.problem.replace(target, src)) from None
        except InputError as exc:
            raise InputError(str(exc).replace(target, src)) from None
    profile.source = src
    profile.metadata["decimal_comma"] = how["reason"] + "; read with ',' as the decimal mark"
    profile.metadata["delimiter"] = {"value": {None: None, "\t": "\\t"}.get(sep, sep),
                                     "inferred": True}
    return profile


def read_text(
    path: str | os.PathLike,
    *,
    distance_column: str | int | None = None,
    columns: Sequence[str | int] | None = None,
    spacing: float | None = None,
    elevation_unit: str | None = None,
    distance_unit: str | None = None,
    delimiter: str | None = None,
    header: bool | None = None,
    names: Sequence[str] | None = None,
    start: float | None = None,
    spacing_tolerance: float = SPACING_TOLERANCE,
    resample: float | None = None,
    _decimal: bool = True,
) -> Profile:
    """Read a profile from a CSV or whitespace-delimited text file.

    Decimal commas (``0;-2,668;-2,708``, or one value per row ``-2,668``) are
    detected when no ``delimiter`` is given (:func:`decimal_comma`) and read as
    such, noted in ``metadata["decimal_comma"]``; a file where that cannot be told
    is refused with the fix.

    Lines starting with ``#`` before the data are comments; a comment
    ``# metadata: {...}`` (as written by older versions of :func:`write_csv`)
    is read as JSON into ``Profile.metadata``. A sidecar ``<path>.json``
    written by :func:`write_csv` is read the same way when its recorded
    columns match the file's.

    Parameters
    ----------
    path : path-like
        The file.
    distance_column : str or int, optional
        Column of distances (name or 0-based index). If omitted and ``spacing``
        is omitted, a column whose name starts with one of
        :data:`DISTANCE_NAMES` is used; in a file without a header row, the
        first column when it strictly increases (noted in
        ``metadata["distance_column_inferred"]``).
    columns : sequence of str or int, optional
        Elevation columns (names or indices); default every column but distance.
    spacing : float, optional
        Sample interval, in ``distance_unit``, when there is no distance column.
    elevation_unit, distance_unit : str, optional
        Units of the elevation and distance values (``"m"``, ``"mm"``, ``"in"``,
        ``"ft"`` ...); values are converted to metres. Default: the units recorded
        by :func:`write_csv`, else the unit the column names carry (``LWP_mm``,
        ``distance [ft]``, ``elev (in)``), else ``"m"`` -- listed in
        ``metadata["units_assumed"]`` so reports can say so.
    delimiter : str, optional
        Field separator; default: ``,`` ``;`` or tab if the first data line has
        one, else runs of whitespace.
    header : bool, optional
        Whether the first non-comment line holds column names; default: yes
        if any of its fields is not a number.
    names : sequence of str, optional
        Column names when the file has no header row.
    start : float, optional
        Distance of the first sample, in ``distance_unit``, when there is no
        distance column; default 0 (or the value stored by :func:`write_csv`).
    spacing_tolerance : float
        Largest allowed departure of a distance from the uniform grid
        ``d0 + i*dx``, as a fraction of ``dx``; distances must also increase.
    resample : float, optional
        Sample interval [m] onto which irregularly spaced stations are
        resampled by linear interpolation between the two neighbouring
        stations (a station next to a dropout gives a dropout), from the first
        station to the last; instead of refusing them.
        ``metadata["resampled"]`` records the method, the source stations and
        their largest interval. Needs a distance column.
    _decimal : bool
        Internal: look for decimal commas (False on the second read of such a file).

    Returns
    -------
    Profile
        Elevations [m], spacing [m], start [m].

    Raises
    ------
    FormatError
        Malformed file (names file, line, problem): among others a last line
        without its line end or fewer rows than the ``n_samples`` written by
        :func:`write_csv` (a truncated file), repeated column or channel names,
        non-numeric or infinite values, distances that are not a plausible grid.
    InputError
        Bad arguments (naming the file), or a path that is missing, unreadable or
        not a regular file.
    """
    src = str(path)
    if _decimal and delimiter is None:
        how = decimal_comma(path)
        if how is not None:
            return _read_decimal_comma(path, how, dict(
                distance_column=distance_column, columns=columns, spacing=spacing,
                elevation_unit=elevation_unit, distance_unit=distance_unit, header=header,
                names=names, start=start, spacing_tolerance=spacing_tolerance,
                resample=resample))
    metadata: dict[str, Any] = {}
    written: dict[str, Any] = {}  # what write_csv recorded about the file itself
    written_line: int | None = None
    handle, _, bom = open_regular(path)
    encoding = "utf-8" if bom else "latin-1"
    with handle:
        line_no = 0
        offset = bom
        first_data: str | None = None
        while True:
            raw = read_header_line(handle, src, line_no + 1)
            if not raw:
                break
            line_no += 1
            text = raw.decode(encoding, errors="replace").rstrip("\r\n")
            if text.lstrip().startswith("#"):
                body = text.lstrip()[1:].strip()
                for tag, target in (("metadata:", metadata), ("jointride:", written)):
                    if body.startswith(tag):
                        try:
                            loaded = json.loads(body[len(tag):])
                        except json.JSONDecodeError as exc:
                            raise FormatError(src, line_no, f"bad {tag} JSON: {exc}") from None
                        except RecursionError:
                            raise FormatError(src, line_no,
                                              f"bad {tag} JSON: nested too deeply") from None
                        if not isinstance(loaded, dict):
                            raise FormatError(src, line_no, f"{tag} expected a JSON object")
                        target.update(loaded)
                        if tag == "jointride:":
                            written_line = line_no
                offset += len(raw)
                continue
            if text.strip() == "":
                offset += len(raw)
                continue
            first_data = text
            break
        if first_data is None:
            raise FormatError(src, None, "no data: the file is empty or only comments")
        if "\r" in first_data:
            raise FormatError(src, line_no, _LONE_CR)
        sep = delimiter if delimiter is not None else _sniff(first_data)
        from ._fastparse import count_fields

        nfields = count_fields(first_data.encode("utf-8", errors="replace"), sep)
        if nfields > MAX_COLUMNS:
            raise FormatError(src, line_no, f"{nfields} columns: expected at most {MAX_COLUMNS}")
        toks = _tokens(first_data, sep)
        if sep is not None and toks and toks[-1] == "":
            toks = toks[:-1]
        has_header = header if header is not None else not all(_is_number(t) for t in toks)
        if has_header:
            col_names = [t.strip().strip('"').strip("'") for t in toks]
            if names is not None:
                raise InputError(f"{src}: names: give names only for a file without a header row")
            data_offset = offset + len(raw)
            data_line = line_no + 1
        else:
            col_names = list(names) if names is not None else [str(i) for i in range(len(toks))]
            data_offset = offset
            data_line = line_no
        ncols = len(col_names)
        if ncols == 0:
            raise FormatError(src, line_no, "no columns found")
        _no_duplicates(src, line_no, "column names", col_names)
        side = _read_sidecar(src, col_names, written, metadata)
        stated = _written_fields(src, written_line if side is None else None, written)
        # how this read split the fields (a sidecar's entry was an earlier read's); a file
        # write_csv wrote has its own delimiter, not a guess
        metadata["delimiter"] = {"value": {None: None, "\t": "\\t"}.get(sep, sep),
                                 "inferred": delimiter is None and not written}
        values = read_block(src, handle, data_offset, data_line, ncols, sep,
                            require_line_end=True, expected_rows=stated.get("n_samples"))
    if "n_samples" in stated and values.shape[0] != stated["n_samples"]:
        what = "truncated data" if values.shape[0] < stated["n_samples"] else "extra data rows"
        where = (f"its metadata sidecar {side}" if side is not None
                 else f"the '# jointride:' line (line {written_line})")
        hint = " (the file is cut, or was edited: remove the sidecar to read it as it is)"
        raise FormatError(
            src, data_line + values.shape[0] - 1,
            f"{what}: found {values.shape[0]} data rows, {where} gives "
            f"n_samples={stated['n_samples']}" + (hint if side is not None else ""))
    if values.shape[0] < 2:
        raise FormatError(src, data_line, f"found {values.shape[0]} data rows, need at least 2")
    # distance column
    dcol: int | None = None
    if distance_column is not None:
        dcol = _pick(distance_column, col_names, "distance_column", src)
        if spacing is not None:
            raise InputError(f"{src}: spacing: give either distance_column or spacing, not both")
    elif spacing is None:
        for i, n in enumerate(col_names):
            if base_name(n) in DISTANCE_NAMES:
                dcol = i
                break
        if dcol is None and not has_header and ncols >= 2 and _increasing(values[:, 0]):
            dcol = 0
            metadata["distance_column_inferred"] = (
                "0 (the file has no header row and its first column increases)")
        if dcol is None:
            raise InputError(
                f"{src}: no distance column found among {', '.join(col_names)}; "
                "give distance_column= or spacing= (CLI: --distance-column or --spacing)"
            )
    elif columns is None:
        named = [n for n in col_names if base_name(n) in DISTANCE_NAMES]
        if named:
            raise InputError(
                f"spacing={spacing!r}: {src} has a distance column {named[0]!r}; give "
                "distance_column= or spacing=, not both (or list the elevation columns= )")
    if resample is not None:
        if dcol is None:
            raise InputError(f"resample={resample!r}: needs a distance column, not spacing=")
        if not (np.isfinite(resample) and resample > 0):
            raise InputError(f"resample={resample!r}: expected a sample interval > 0 m")
    if columns is None:
        ecols = [i for i in range(ncols) if i != dcol]
    else:
        ecols = [_pick(c, col_names, "columns", src) for c in columns]
        if dcol is not None and dcol in ecols:
            raise InputError(f"{src}: columns={list(columns)!r}: includes the distance column")
    if not ecols:
        raise InputError(f"{src}: no elevation columns; columns are {', '.join(col_names)}")

    # units: given, else recorded by write_csv, else carried by the column names, else metres
    assumed = []
    if elevation_unit is None:
        elevation_unit = written.get("elevation_unit") or _infer_unit(
            src, [col_names[i] for i in ecols], "elevation")
        if elevation_unit is None:
            elevation_unit = "m"
            assumed.append("elevation")
    if distance_unit is None:
        distance_unit = written.get("distance_unit") or (
            _infer_unit(src, [col_names[dcol]], "distance") if dcol is not None else None)
        if distance_unit is None:
            distance_unit = "m"
            assumed.append("distance")
    elevation_unit, distance_unit = str(elevation_unit), str(distance_unit)
    efac = length_factor(elevation_unit)
    dfac = length_factor(distance_unit)

    if dcol is not None:
        with np.errstate(over="ignore"):  # an overflow is refused just below
            dist = values[:, dcol] * dfac
        bad = np.flatnonzero(np.isinf(dist) | (np.abs(dist) > 1e12))
        if bad.size:
            raise FormatError(src, data_line + int(bad[0]),
                              f"distance {float(values[int(bad[0]), dcol])!r} "
                              f"{distance_unit} is out of range (at most 1e12 m)")
        bad = np.flatnonzero(~np.isfinite(dist))
        if bad.size:
            raise FormatError(src, data_line + int(bad[0]), "distance value is missing (NaN)")
        steps = np.diff(dist)
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            i = int(bad[0]) + 1
            raise FormatError(
                src, data_line + i,
                f"distance {float(values[i, dcol])!r} does not increase from "
                f"{float(values[i - 1, dcol])!r}",
            )
        dx = (dist[-1] - dist[0]) / (len(dist) - 1)
        dev = np.abs(dist - (dist[0] + dx * np.arange(len(dist))))
        worst = int(np.argmax(dev))
        typical = float(np.median(steps))
        jumps = np.flatnonzero(np.abs(steps - typical) > spacing_tolerance * typical)
        if resample is not None:
            values, dist, metadata["resampled"] = _resample(values, dist, dcol, float(resample))
            dx = float(resample)
        elif jumps.size:  # the first station whose interval is off the typical one
            i = int(jumps[0]) + 1
            raise FormatError(
                src, data_line + i,
                f"distances are not evenly spaced: distance {float(values[i, dcol])!r} is "
                f"{steps[i - 1] / dfac:.6g} {distance_unit} after {float(values[i - 1, dcol])!r}"
                f", the typical interval being {typical / dfac:.6g} {distance_unit} (tolerance "
                f"{spacing_tolerance:g} interval); resample them explicitly with resample= "
                "(CLI: --resample)",
            )
        elif dev[worst] > spacing_tolerance * dx:
            raise FormatError(
                src, data_line + worst,
                f"distances are not evenly spaced: distance {float(values[worst, dcol])!r} is "
                f"{dev[worst] / dx:.3g} intervals off the grid of mean interval "
                f"{dx / dfac:.6g} {distance_unit} (tolerance {spacing_tolerance:g} interval); "
                "resample them explicitly with resample= (CLI: --resample)",
            )
        if not np.isfinite(dx) or not np.isfinite(dev[worst]):
            raise FormatError(src, data_line, f"distances from {float(values[0, dcol])!r} to "
                              f"{float(values[-1, dcol])!r} {distance_unit} are out of range")
        check_spacing(src, data_line, "mean distance interval", float(dx / dfac),
                      distance_unit, dfac)
        check_start(src, data_line, "first distance", float(values[0, dcol]), distance_unit,
                    dfac)
        step = float(dx)
        first = float(dist[0])
        # write_csv records the exact spacing and start: use them when they agree
        exact_dx, exact_x0 = written.get("spacing_m"), written.get("start_m")
        if (resample is None and isinstance(exact_dx, (int, float))
                and isinstance(exact_x0, (int, float))):
            if abs(exact_dx - step) <= 1e-6 * step and abs(exact_x0 - first) <= 1e-3 * step:
                step, first = float(exact_dx), float(exact_x0)
    else:
        if (isinstance(spacing, bool) or not isinstance(spacing, (int, float, np.number))
                or not np.isfinite(spacing) or spacing <= 0):
            raise InputError(f"{src}: spacing={spacing!r}: expected a sample interval > 0")
        try:
            check_spacing(src, None, "spacing", float(spacing), distance_unit, dfac)
            step = float(spacing) * dfac
            if start is not None:
                if isinstance(start, bool) or not isinstance(start, (int, float, np.number)):
                    raise InputError(f"{src}: start={start!r}: expected a distance")
                check_start(src, None, "start", float(start), distance_unit, dfac)
                first = float(start) * dfac
            else:
                first = float(written.get("start_m", 0.0))
        except FormatError as exc:
            raise InputError(str(exc)) from None
    elev = values[:, ecols]
    del values
    if efac != 1.0:
        with np.errstate(over="ignore"):  # an overflow is refused just below
            elev *= efac
        big = np.flatnonzero(np.isinf(elev).any(axis=1))
        if big.size:
            raise FormatError(src, data_line + int(big[0]), f"elevation out of range in "
                              f"{elevation_unit} (beyond float64 in metres)")
    metadata.update(
        {
            "format": "text",
            "columns": col_names,
            "elevation_unit": canonical_unit(elevation_unit),
            "distance_unit": canonical_unit(distance_unit),
            "units_assumed": assumed,
        }
    )
    channels = [col_names[i] for i in ecols]
    stored = written.get("channels")
    if columns is None and isinstance(stored, list) and len(stored) == len(channels):
        channels = [str(c) for c in stored]
    return Profile(
        elevation=elev, spacing=step, channels=channels, start=first,
        metadata=metadata, source=src,
    )


def _increasing(column: NDArray) -> bool:
    """True if every value is finite and larger than the one before."""
    return bool(np.isfinite(column).all() and (np.diff(column) > 0).all())


def _resample(
    values: NDArray, dist: NDArray, dcol: int, spacing: float
) -> tuple[NDArray, NDArray, dict[str, Any]]:
    """Linear interpolation of every column but ``dcol`` onto a uniform grid.

    ``dist`` [m] are the (strictly increasing) stations; the grid runs from
    ``dist[0]`` in steps of ``spacing`` [m] up to ``dist[-1]``. A grid point
    between stations j and j+1 is ``(1 - w) y_j + w y_{j+1}``,
    ``w = (x - d_j) / (d_{j+1} - d_j)``; a point on a station (within 1e-9
    of the interval, so that float rounding of the grid does not matter) takes
    its value exactly; a NaN neighbour with non-zero weight gives NaN.
    """
    # the last grid point may lie up to 1e-6 interval past the last station (printed
    # distances are rounded); it then takes that station's value
    from ..budget import check_resample

    # counted before anything is allocated: 1 um over 500 m would be 5e8 samples
    n_out = check_resample(float(dist[-1] - dist[0]), spacing, values.shape[1])
    if n_out < 2:
        raise InputError(f"resample={spacing!r} m: longer than the stations' extent "
                         f"{dist[-1] - dist[0]:.6g} m")
    grid = dist[0] + spacing * np.arange(n_out)
    j = np.clip(np.searchsorted(dist, grid, side="right") - 1, 0, len(dist) - 2)
    w = (grid - dist[j]) / (dist[j + 1] - dist[j])
    w[w < 1e-9] = 0.0  # a grid point within 1e-9 interval of a station is on it (float grid)
    w[w > 1.0 - 1e-9] = 1.0
    out = np.empty((n_out, values.shape[1]))
    for c in range(values.shape[1]):
        if c == dcol:
            out[:, c] = grid
            continue
        y0, y1 = values[j, c], values[j + 1, c]
        out[:, c] = np.where(w <= 0.0, y0, np.where(w >= 1.0, y1, (1.0 - w) * y0 + w * y1))
    steps = np.diff(dist)
    info = {
        "method": "linear interpolation between the two neighbouring stations",
        "spacing_m": float(spacing),
        "n_stations": int(len(dist)),
        "n_samples": int(n_out),
        "mean_station_interval_m": float(steps.mean()),
        "max_station_interval_m": float(steps.max()),
        "first_station_m": float(dist[0]),
        "last_station_m": float(dist[-1]),
    }
    return out, grid, info


def sidecar_path(path: str | os.PathLike) -> str:
    """The metadata sidecar :func:`write_csv` writes beside a CSV file: ``<path>.json``.

    Parameters
    ----------
    path : path-like
        The CSV file.

    Returns
    -------
    str
        Path of its sidecar.

    Examples
    --------
    >>> sidecar_path("run/left.csv")
    'run/left.csv.json'
    """
    return os.fspath(path) + ".json"


#: Metadata keys that describe how a file was read; from a sidecar they describe an earlier
#: read, and are kept under ``<key>_before``.
_READ_KEYS = ("resampled", "distance_column_inferred", "sidecar_ignored", "decimal_comma",
              "compression")


def _read_sidecar(
    src: str, col_names: list[str], written: dict[str, Any], metadata: dict[str, Any],
) -> str | None:
    """Fill ``written`` and ``metadata`` from the sidecar of ``src``, if it has one that fits.

    A sidecar whose recorded columns differ from the file's (the CSV was
    rewritten by another program) is ignored, and ``metadata["sidecar_ignored"]``
    says why. A sidecar that fits gives the row count the data must have
    (``n_samples``), so a CSV cut at a line end is detected.

    Returns
    -------
    str or None
        The sidecar's path when it was used, else None.
    """
    side = sidecar_path(src)
    if not os.path.isfile(side):
        return None
    try:
        with open(side, encoding="utf-8") as handle:
            doc = json.load(handle)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise FormatError(side, None, f"unreadable metadata sidecar of {src}: {exc}") from None
    own = doc.get("jointride") if isinstance(doc, dict) else None
    meta = doc.get("metadata") if isinstance(doc, dict) else None
    if not isinstance(own, dict) or not isinstance(meta, dict):
        raise FormatError(side, None, "metadata sidecar: expected a JSON object with "
                          "'jointride' and 'metadata' objects")
    if own.get("columns") not in (None, col_names):
        metadata["sidecar_ignored"] = (f"{side}: its columns {own.get('columns')} differ "
                                       f"from the file's {col_names}")
        return None
    written.update(own)
    for key in _READ_KEYS:
        if key in meta:
            meta[f"{key}_before"] = meta.pop(key)
    metadata.update(meta)
    return str(side)


def write_csv(
    profile: Profile,
    path: str | os.PathLike,
    *,
    elevation_unit: str = "m",
    distance_unit: str = "m",
    digits: int = ELEVATION_DIGITS,
    sidecar: bool = True,
) -> None:
    """Write a profile as CSV: a distance column, then one column per channel.

    The first row names the columns with their units, e.g.
    ``distance_m,left_m``; then one row per sample. Dropouts are written as
    ``NaN``. So a plain ``pandas.read_csv(path)`` loads it. The metadata go
    to a JSON sidecar ``<path>.json`` (:func:`sidecar_path`):
    ``{"jointride": {...}, "metadata": {...}}``, the first holding channel
    names, exact start and spacing [m], units, columns and sample count, the
    second ``Profile.metadata`` (its JSON-serialisable values only).
    :func:`read_text` reads the sidecar back. Both files are written atomically.

    Parameters
    ----------
    profile : Profile
    path : path-like
    elevation_unit, distance_unit : str
        Units to write (converted from metres).
    digits : int
        Significant digits of the elevations (distances get
        :data:`DISTANCE_DIGITS`).
    sidecar : bool
        Write the metadata sidecar (default); without it the CSV alone still
        reads back, with channel names and units from its column names.
    """
    eu, du = canonical_unit(elevation_unit), canonical_unit(distance_unit)
    efac, dfac = length_factor(eu), length_factor(du)
    for ch in profile.channels:
        if "," in ch or "\n" in ch:
            raise InputError(f"channels: name {ch!r} contains a comma or newline")
    meta = _jsonable(profile.metadata)
    own = {
        "channels": list(profile.channels),
        "n_samples": int(profile.n_samples),
        "start_m": float(profile.start),
        "spacing_m": float(profile.spacing),
        "elevation_unit": eu,
        "distance_unit": du,
    }
    columns = [f"distance_{du}"] + [f"{c}_{eu}" for c in profile.channels]
    if len(set(columns)) != len(columns):
        raise InputError(f"channels: names {profile.channels} give duplicate columns")
    own["columns"] = columns
    own["n_samples"] = profile.n_samples
    # channel names are header text: neutralised so a spreadsheet shows them as text
    header = ",".join(csv_cell(c) for c in columns)
    dist = profile.distance / dfac
    elev = profile.elevation / efac

    def write(handle: Any) -> None:
        import pandas as pd

        handle.write(header + "\n")
        block = 1 << 18
        for lo in range(0, profile.n_samples, block):
            hi = min(lo + block, profile.n_samples)
            frame = pd.DataFrame({"d": np.char.mod(f"%.{DISTANCE_DIGITS}g", dist[lo:hi])})
            for j in range(elev.shape[1]):
                frame[j] = elev[lo:hi, j]
            frame.to_csv(
                handle, header=False, index=False, float_format=f"%.{digits}g",
                na_rep="NaN", lineterminator="\n",
            )

    atomic_write(path, write)
    if sidecar:
        from ..atomic import atomic_write_text

        doc = {"jointride": own, "metadata": meta}
        atomic_write_text(sidecar_path(path), json.dumps(doc, ensure_ascii=True, indent=1) + "\n")


def _jsonable(meta: dict[str, Any]) -> dict[str, Any]:
    """The JSON-serialisable part of a metadata dict (numpy scalars converted)."""
    out: dict[str, Any] = {}
    for key, value in meta.items():
        if isinstance(value, np.generic):
            value = value.item()
        try:
            json.dumps(value)
        except (TypeError, ValueError):
            continue
        out[str(key)] = value
    return out
