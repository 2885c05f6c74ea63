"""Profile file readers and writers: ERD (UMTRI text ERD, as from LTPP / ProVAL), TxDOT PRO
and CSV/text.

- :func:`read_profile` / :func:`write_profile` -- pick the format from the file's content.
- :func:`read_erd`, :func:`write_erd` -- ERD files with text data.
- :func:`read_pro`, :func:`write_pro` -- TxDOT profiler files (Tex-1001-S).
- :func:`read_text`, :func:`write_csv` -- delimited text files.
- :func:`header_iri` -- the IRI values a file's header states, with their unit.

Every reader returns a :class:`~jointride.profile.Profile` in SI units (m) and
raises :class:`~jointride.errors.FormatError` (file, line, problem) for a
malformed file. Every writer writes atomically (temporary file + ``os.replace``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..errors import FormatError, InputError
from ..profile import Profile
from .erd import read_erd, write_erd
from .header import header_iri
from .pro import is_pro, read_pro, write_pro
from .safety import check_regular_file
from .text import read_text, write_csv
from .units import canonical_unit, length_factor

__all__ = [
    "canonical_unit",
    "detect_format",
    "header_iri",
    "is_erd",
    "is_gzip",
    "is_pro",
    "length_factor",
    "read_erd",
    "read_pro",
    "read_profile",
    "read_text",
    "write_csv",
    "write_erd",
    "write_pro",
    "write_profile",
]

#: Keyword arguments of :func:`read_text` that describe a delimited-text layout; an ERD or
#: PRO file states these itself, so they are refused for those formats.
TEXT_ONLY_OPTIONS = ("distance_column", "columns", "spacing", "delimiter", "header", "names",
                     "start", "spacing_tolerance", "resample")

#: Bytes read from the start of a file to decide its format.
_SNIFF_BYTES = 1 << 16


def is_erd(path: str | os.PathLike) -> bool:
    """True if ``path`` ends in ``.erd`` or its first line starts with ``ERDFILEV``.

    Parameters
    ----------
    path : path-like
        File to test; an unreadable or missing file is not ERD (unless named ``.erd``).

    Returns
    -------
    bool
        The file is (or is named as) a UMTRI text ERD file.

    Examples
    --------
    >>> from importlib.resources import files
    >>> is_erd(str(files("jointride") / "data" / "example_jcp.erd"))
    True
    >>> is_erd("no-such-file.csv")
    False
    """
    if Path(path).suffix.lower() == ".erd":
        return True
    try:
        with open(path, "rb") as handle:
            return handle.readline(64).lstrip().startswith(b"ERDFILEV")
    except OSError:
        return False


def _is_number(token: str) -> bool:
    from .columns import _is_number as number

    return number(token)


def _row_tokens(line: str, sep: str | None) -> list[str]:
    """The fields of a line split at ``sep`` (None: runs of whitespace)."""
    from .blocks import _tokens

    return _tokens(line, sep)


def _same_width(a: list[str], b: list[str]) -> bool:
    """Two rows have as many fields, with or without a trailing empty one (``1,2,``)."""
    def cut(t: list[str]) -> list[str]:
        return t[:-1] if len(t) > 1 and t[-1] == "" else t

    return len(a) == len(b) or len(cut(a)) == len(cut(b))


def detect_format(path: str | os.PathLike, delimiter: str | None = None) -> str:
    """The format of a profile file, decided from its content: ``"ERD"``, ``"PRO"`` or ``"text"``.

    ERD: the first line starts with ``ERDFILEV``. PRO: the first line is a
    ``HEAD3,...`` record. Text: after any ``#`` comment and blank lines, a row
    of numbers (or dropout tokens), or one header row followed by a row of
    numbers with as many fields. The extension is not used.

    Parameters
    ----------
    path : path-like
    delimiter : str, optional
        Field separator of a text file, as given to :func:`read_text`; default:
        ``,`` ``;`` or tab if the line has one, else whitespace.

    Returns
    -------
    str
        ``"ERD"``, ``"PRO"`` or ``"text"``.

    Raises
    ------
    FormatError
        ``not an ERD, PRO or CSV/text profile: first line ...`` for anything else
        (binary data, free text, a table whose first data row is not numeric).
    """
    src = str(path)
    from .safety import HEADER_LINE_LIMIT

    with open(path, "rb") as handle:
        head = handle.read(_SNIFF_BYTES)
        # a first line or comment longer than the sniff: read on (up to the header-line
        # limit) until two whole non-comment lines are in, so a long comment is not "no data"
        while len(head) < HEADER_LINE_LIMIT and _needs_more(head):
            more = handle.read(len(head))
            if not more:
                break
            head += more
        cut = bool(handle.read(1))
    encoding = _wide_encoding(head)
    if encoding:
        raise FormatError(src, 1, f"{encoding} text: not read; save the file as UTF-8 or "
                          "plain ASCII text (in Excel: Save As, CSV UTF-8)")
    if head.startswith(b"\xef\xbb\xbf"):
        head = head[3:]
    lines = head.decode("latin-1").splitlines()
    if cut and lines:
        lines = lines[:-1]  # the last line may be cut
    first = lines[0] if lines else ""

    def unknown(why: str) -> FormatError:
        shown = first if len(first) <= 60 else first[:57] + "..."
        return FormatError(src, 1, f"not an ERD, PRO or CSV/text profile: first line {shown!r} "
                           f"({why}; expected ERDFILEV2.00, a HEAD3 record, or rows of "
                           "numbers under at most one header row)")

    if not head.strip():
        raise FormatError(src, None, "empty file: not an ERD, PRO or CSV/text profile")
    if b"\x00" in head:
        raise unknown("binary data")
    if first.lstrip().startswith("ERDFILEV"):
        return "ERD"
    if is_pro(path):
        return "PRO"
    rows = [(i, s) for i, s in enumerate(lines)
            if s.strip() and not s.lstrip().startswith("#")]
    if not rows:
        raise FormatError(src, None, "no data: the file is empty or only comments")
    from .columns import _sniff

    # as read_text does: the first row's separator holds for all rows
    sep = delimiter if delimiter is not None else _sniff(rows[0][1])
    toks = _row_tokens(rows[0][1], sep)
    if toks and all(_is_number(t) for t in toks):
        return "text"
    if len(rows) < 2:
        raise unknown("a header row and no data row after it")
    data = _row_tokens(rows[1][1], sep)
    if _same_width(data, toks) and all(_is_number(t) for t in data):
        return "text"
    from .decimal import decimal_comma

    if delimiter is None and decimal_comma(path) is not None:  # 0;-2,668;-2,708
        return "text"
    raise unknown(f"line {rows[1][0] + 1} is {rows[1][1][:40]!r}, not {len(toks)} numbers")


def _needs_more(head: bytes) -> bool:
    """Whether fewer than two whole data (non-comment, non-blank) lines are in ``head``."""
    whole = head.split(b"\n")[:-1]
    rows = [s for s in whole if s.strip() and not s.lstrip().startswith(b"#")]
    return len(rows) < 2


def _wide_encoding(head: bytes) -> str:
    """``"UTF-16"``/``"UTF-32"`` (with its byte order) if the bytes look like it, else ``""``.

    By the byte-order mark, or, without one, by the zero bytes of ASCII text in a
    16-bit encoding (every other byte zero in the first 64 bytes).
    """
    for mark, name in ((b"\xff\xfe\x00\x00", "UTF-32 (little-endian)"),
                       (b"\x00\x00\xfe\xff", "UTF-32 (big-endian)"),
                       (b"\xff\xfe", "UTF-16 (little-endian)"),
                       (b"\xfe\xff", "UTF-16 (big-endian)")):
        if head.startswith(mark):
            return name
    probe = head[:64]
    if len(probe) >= 8 and len(probe) % 2 == 0:
        if not any(probe[1::2]) and all(probe[0::2]):
            return "UTF-16 (little-endian, no byte-order mark)"
        if not any(probe[0::2]) and all(probe[1::2]):
            return "UTF-16 (big-endian, no byte-order mark)"
    return ""


#: The first bytes of a gzip stream (RFC 1952 section 2.3.1).
GZIP_MAGIC = b"\x1f\x8b"


def is_gzip(path: str | os.PathLike) -> bool:
    """True if the file starts with the gzip magic bytes ``1f 8b`` (whatever its name).

    Parameters
    ----------
    path : path-like
        A regular file.

    Returns
    -------
    bool
        The file is gzip-compressed.

    Examples
    --------
    >>> is_gzip("no-such-file.csv.gz")
    False
    """
    try:
        with open(path, "rb") as handle:
            return handle.read(2) == GZIP_MAGIC
    except OSError:
        return False


def _read_gzip(path: str | os.PathLike, **kwargs: Any) -> Profile:
    """Decompress to a private temporary file (at most MAX_DECOMPRESSED_BYTES) and read it."""
    import gzip
    import tempfile
    import zlib

    from ..budget import MAX_DECOMPRESSED_BYTES

    src = str(path)
    name = Path(src).name
    inner = name[:-3] if name.lower().endswith(".gz") else name
    with tempfile.TemporaryDirectory(prefix="jointride-gz-") as tmp:
        target = os.path.join(tmp, inner or "profile")
        total = 0
        try:
            with gzip.open(src, "rb") as fin, open(target, "xb") as fout:
                while True:
                    chunk = fin.read(1 << 20)
                    if not chunk:
                        break
                    total += len(chunk)
                    if total > MAX_DECOMPRESSED_BYTES:
                        raise FormatError(src, None, f"gzip data larger than "
                                          f"{MAX_DECOMPRESSED_BYTES} bytes once decompressed "
                                          "(refused before it fills the disk)")
                    fout.write(chunk)
        except (OSError, EOFError, zlib.error) as exc:
            raise FormatError(src, None, f"damaged gzip data ({exc})") from None
        if is_gzip(target):
            raise FormatError(src, None, "gzip data inside gzip data: decompress it once "
                              "yourself")
        try:
            profile = read_profile(target, **kwargs)
        except FormatError as exc:  # named by the file the user gave, not the temporary one
            raise FormatError(src, exc.line, exc.problem.replace(target, src)) from None
        except InputError as exc:
            raise InputError(str(exc).replace(target, src)) from None
    profile.source = src
    profile.metadata["compression"] = "gzip"
    return profile


def read_profile(path: str | os.PathLike, **kwargs: Any) -> Profile:
    """Read a profile file, choosing the reader from its content (:func:`detect_format`).

    Parameters
    ----------
    path : path-like
        An ERD, PRO or CSV/text profile file.
    **kwargs
        Passed to :func:`read_erd`, :func:`read_pro` or :func:`read_text`. The
        text-layout options (:data:`TEXT_ONLY_OPTIONS`: ``spacing`` [m],
        ``distance_column``, ``columns``, ``delimiter``, ``resample`` ...) are refused
        for ERD and PRO files, whose headers state these.

    Returns
    -------
    Profile
        Elevations [m], spacing [m], start [m]. A gzip-compressed file (by its magic
        bytes, ``.erd.gz``, ``.csv.gz`` ...) is read decompressed, noted in
        ``metadata["compression"]``.

    Raises
    ------
    FormatError
        For a file that is no known format (``not an ERD, PRO or CSV/text
        profile: first line ...``) or a malformed one.
    InputError
        For a missing file, or a text-layout option given for an ERD or PRO file.

    Examples
    --------
    >>> from importlib.resources import files
    >>> p = read_profile(str(files("jointride") / "data" / "example_jcp.erd"))
    >>> p.channels, p.spacing, p.n_samples
    (['LWP', 'RWP'], 0.025, 20001)
    """
    check_regular_file(path)  # by name and kind, before anything is opened
    if is_gzip(path):  # .gz or not: by its magic bytes
        return _read_gzip(path, **kwargs)
    kind = detect_format(path, kwargs.get("delimiter"))
    if kind == "text":
        return read_text(path, **kwargs)
    given = [k for k in TEXT_ONLY_OPTIONS if kwargs.get(k) is not None]
    if given:
        raise InputError(f"{', '.join(f'{k}={kwargs[k]!r}' for k in given)}: {path} is a "
                         f"{kind} file, whose header gives its layout; these options apply to "
                         "CSV/text files only")
    kwargs = {k: v for k, v in kwargs.items() if k not in TEXT_ONLY_OPTIONS}
    if kind == "ERD":
        return read_erd(path, **kwargs)
    return read_pro(path, **kwargs)


def write_profile(profile: Profile, path: str | os.PathLike, **kwargs: Any) -> None:
    """Write a profile: ERD for a ``.erd`` path, PRO for ``.pro``, else CSV (atomically).

    Parameters
    ----------
    profile : Profile
        Elevations [m], spacing [m], start [m].
    path : path-like
        Target file; its suffix chooses the format.
    **kwargs
        Passed to :func:`write_erd`, :func:`write_pro` or :func:`write_csv`.

    Returns
    -------
    None

    Raises
    ------
    InputError
        If ``profile`` is not a :class:`~jointride.profile.Profile`.

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> import numpy as np
    >>> from jointride.profile import Profile
    >>> p = Profile(np.array([0.0, 0.001, 0.002, 0.001]), 0.25, ["left"])
    >>> with tempfile.TemporaryDirectory() as d:
    ...     path = os.path.join(d, "left.csv")
    ...     write_profile(p, path)
    ...     print(pathlib.Path(path).read_text().split())
    ...     back = read_profile(path)
    ['distance_m,left_m', '0,0', '0.25,0.001', '0.5,0.002', '0.75,0.001']
    >>> back.spacing, back.channel("left").tolist()
    (0.25, [0.0, 0.001, 0.002, 0.001])
    """
    if not isinstance(profile, Profile):
        raise InputError(f"profile: expected a Profile, got {type(profile).__name__}")
    suffix = Path(path).suffix.lower()
    if suffix == ".erd":
        write_erd(profile, path, **kwargs)
    elif suffix == ".pro":
        write_pro(profile, path, **kwargs)
    else:
        write_csv(profile, path, **kwargs)
