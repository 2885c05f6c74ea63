"""Opening profile files safely: regular files only, never blocking, bounded header lines.

A FIFO, a device or a directory is refused by name and kind before anything is read
(``/dev/zero`` never ends, a FIFO blocks); UTF-16/32 files are refused by their byte-order
mark with the fix; a header line is read at most :data:`HEADER_LINE_LIMIT` bytes.
"""

from __future__ import annotations

import io
import os
import stat

from ..errors import FormatError, InputError

#: Longest header or comment line read. [byte]
HEADER_LINE_LIMIT = 1 << 24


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


def data_end(handle: io.BufferedReader, start: int) -> int:
    """Byte offset just after the last non-whitespace byte at or after ``start``. [byte]

    One DOS end-of-file mark (Ctrl-Z, byte 0x1A) as the file's last non-blank byte, as
    old DOS editors and profiler software write, is not data.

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
    mark = True  # a Ctrl-Z may still come (only the last non-blank byte can be one)
    while end > start:
        lo = max(start, end - block)
        handle.seek(lo)
        chunk = handle.read(end - lo)
        stripped = chunk.rstrip()
        if mark and stripped.endswith(b"\x1a"):
            stripped, mark = stripped[:-1].rstrip(), False
        if stripped:
            return lo + len(stripped)
        end = lo
    return start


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
