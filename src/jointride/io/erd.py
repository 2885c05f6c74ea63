"""UMTRI ERD profile files (text data), as exported by LTPP and ProVAL.

Layout (see ``docs/formats.md`` for what is confirmed and from where)::

    ERDFILEV2.00
    NCHAN, NSAMP, F3, F4, KEY, STEP, F7,
    TITLE   free text
    SHORTNAMLeft    Right             <- keyword in columns 1-8, values from 9,
    UNITSNAMmm      mm                   per-channel values in 8-character fields
    XUNITS  m
    ...
    END
    v11 v12
    v21 v22                           <- NSAMP rows of NCHAN values

``KEY = 5`` marks text data; other KEY values mean binary data in a separate
``.bin`` file, which is rejected. ``STEP`` is the sample interval in XUNITS.
The meaning of F3, F4 and F7 is not confirmed: they are kept in metadata
(``LINE2``) and written back unchanged.

Examples
--------
>>> import pathlib, tempfile
>>> import numpy as np
>>> from jointride.profile import Profile
>>> from jointride.io.erd import read_erd, write_erd
>>> p = Profile(np.array([[0.0, 1e-3], [5e-4, 0.0], [1e-3, -5e-4]]), 0.25, ["left", "right"])
>>> with tempfile.TemporaryDirectory() as d:
...     write_erd(p, pathlib.Path(d) / "a.erd")
...     q = read_erd(pathlib.Path(d) / "a.erd")
>>> q.channels, q.spacing, q.n_samples
(['left', 'right'], 0.25, 3)
"""

from __future__ import annotations

import os
import re
from typing import Any

import numpy as np

from ..atomic import atomic_write
from ..errors import FormatError, InputError
from ..profile import Profile
from .blocks import _LONE_CR, ELEVATION_DIGITS, finite_number, line_limit, read_block
from .blocks import write_rows as _pandas_rows
from .header import iri_fields
from .limits import check_spacing, check_start
from .safety import data_end, open_regular, read_header_line
from .units import canonical_unit, length_factor

#: Keywords whose values are one 8-character field per channel.
PER_CHANNEL_KEYWORDS = frozenset({"SHORTNAM", "LONGNAME", "UNITSNAM", "GENNAME"})

#: KEY value of line 2 for text data.
KEY_TEXT = 5

#: Keyword (a jointride extension) holding the distance of the first sample, in XUNITS.
START_KEYWORD = "JRSTART"

#: Keywords :func:`write_erd` generates from the profile itself.
_GENERATED = frozenset({"SHORTNAM", "UNITSNAM", "XUNITS", START_KEYWORD})

_FIRST_LINE = re.compile(r"^ERDFILEV2\.\d+$")
_MAX_HEADER_LINES = 100_000
#: A field that spells a non-finite number (refused in line 2).
_NONFINITE = re.compile(r"[+-]?(nan|inf|infinity)", re.IGNORECASE)
#: A field that looks like a decimal number (checked to be finite in line 2).
_NUMBERISH = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def _fields(value: str) -> list[str]:
    """Split a keyword value into 8-character fields, each stripped."""
    value = value.rstrip()
    return [value[i : i + 8].strip() for i in range(0, len(value), 8)]


_INTEGER = re.compile(r"[+-]?[0-9]{1,18}")


def _int_field(path: str, raw: str, name: str, minimum: int) -> int:
    if not _INTEGER.fullmatch(raw):
        shown = raw if len(raw) <= 40 else raw[:40] + "..."
        raise FormatError(path, 2, f"{name}={shown!r}: expected an integer")
    value = int(raw)
    if value < minimum:
        raise FormatError(path, 2, f"{name}={value}: expected an integer >= {minimum}")
    return value


def read_erd(
    path: str | os.PathLike,
    *,
    elevation_unit: str | None = None,
    distance_unit: str | None = None,
) -> Profile:
    """Read an ERD file with text data (KEY = 5).

    Parameters
    ----------
    path : path-like
        The ``.erd`` file.
    elevation_unit, distance_unit : str, optional
        Override the elevation units (UNITSNAM) or distance units (XUNITS) of
        the file, e.g. when a file lacks them.

    Returns
    -------
    Profile
        Elevations [m] (NaN for dropouts: NaN tokens, empty comma-separated
        fields and blank lines), spacing [m], start [m] (0 unless the file has
        a ``JRSTART`` line). Channel names come from SHORTNAM when it names
        every channel uniquely, else ``ch1``, ``ch2`` ... ``metadata`` holds
        every header field as read: ``ERDFILE`` (line 1), ``LINE2`` (the line-2
        fields as strings), each keyword's value (a list of 8-character fields
        for the per-channel keywords SHORTNAM, LONGNAME, UNITSNAM, GENNAME; a
        string otherwise; a list of strings if the keyword repeats) and
        ``erd_header`` (every keyword line as ``[keyword, raw value]``, in
        order), plus ``elevation_units`` and ``distance_unit`` as used, and
        ``header_iri`` (IRILWP / IRIRWP with their unit where the file states
        it: :func:`jointride.io.header.iri_fields`).

    Raises
    ------
    FormatError
        Naming the file, the line and the problem, for a wrong first line,
        bad line 2 (counts not plain integers, KEY, a STEP that is not a finite
        number giving 1 um .. 1 km, a non-finite field 3, 4 or 7), NCHAN x NSAMP
        more values than the bytes after END can hold (checked before anything
        is allocated), missing END, unknown units, a JRSTART that is not a finite
        distance, non-numeric or infinite values, short rows, a last line without
        its line end (a truncated file), or a row count differing from NSAMP.
    InputError
        The path is missing, unreadable or not a regular file (directory, FIFO,
        device), named without being opened for a blocking read.
    """
    src = str(path)
    meta: dict[str, Any] = {"format": "ERD"}
    header: list[list[str]] = []
    unit_lines: dict[str, int] = {}
    repeated: set[str] = set()
    handle, _, bom = open_regular(path)
    with handle:
        first = handle.readline(256)
        if not first:
            raise FormatError(src, 1, "empty file; expected first line ERDFILEV2.00")
        line1 = first.decode("latin-1").strip()
        if "\r" in line1 and line1.startswith("ERDFILEV"):
            raise FormatError(src, 1, _LONE_CR)
        if not _FIRST_LINE.match(line1):
            raise FormatError(src, 1, f"first line is {line1[:40]!r}; expected ERDFILEV2.00")
        meta["ERDFILE"] = line1
        second = read_header_line(handle, src, 2)
        if not second:
            raise FormatError(src, 2, "missing line 2 (NCHAN, NSAMP, ?, ?, KEY, STEP, ?)")
        raw2 = [t.strip() for t in second.decode("latin-1").strip().split(",")]
        while raw2 and raw2[-1] == "":
            raw2.pop()
        if len(raw2) < 6:
            raise FormatError(
                src, 2, f"line 2 has {len(raw2)} values; expected 7: NCHAN, NSAMP, ?, ?, KEY, "
                "STEP, ?"
            )
        meta["LINE2"] = raw2
        nchan = _int_field(src, raw2[0], "NCHAN", 1)
        nsamp = _int_field(src, raw2[1], "NSAMP", 1)
        key = _int_field(src, raw2[4], "KEY", -(10**9))
        if key != KEY_TEXT:
            raise FormatError(
                src, 2, f"KEY={key}: binary data (kept in a separate .bin file); only text "
                f"data (KEY={KEY_TEXT}) can be read"
            )
        step_value = finite_number(raw2[5])
        if step_value is None:
            shown = raw2[5] if len(raw2[5]) <= 40 else raw2[5][:40] + "..."
            raise FormatError(src, 2, f"STEP={shown!r}: expected a finite number")
        step = step_value
        if step <= 0:
            raise FormatError(src, 2, f"STEP={raw2[5]}: expected a sample interval > 0")
        for i in (2, 3, 6):
            field = raw2[i] if i < len(raw2) else ""
            if _NONFINITE.fullmatch(field) or (
                    _NUMBERISH.fullmatch(field) and finite_number(field) is None):
                shown = field if len(field) <= 40 else field[:40] + "..."
                raise FormatError(src, 2, f"field {i + 1} of line 2 is {shown!r}: expected a "
                                  "finite number")

        line_no = 2
        offset = bom + len(first) + len(second)
        found_end = False
        while True:
            raw = read_header_line(handle, src, line_no + 1)
            if not raw:
                break
            line_no += 1
            offset += len(raw)
            text = raw.decode("latin-1").rstrip("\r\n")
            keyword = text[:8].strip()
            if keyword == "END" and text[8:].strip() == "":
                found_end = True
                break
            if text.strip() == "":
                continue
            if line_no > _MAX_HEADER_LINES:
                break
            value = text[8:]
            header.append([keyword, value])
            if keyword in PER_CHANNEL_KEYWORDS:
                parsed: Any = _fields(value)
            else:
                parsed = value.strip()
            if keyword in repeated:
                meta[keyword].append(parsed)
            elif keyword in meta:
                meta[keyword] = [meta[keyword], parsed]
                repeated.add(keyword)
            else:
                meta[keyword] = parsed
            unit_lines.setdefault(keyword, line_no)
        if not found_end:
            raise FormatError(src, line_no, "missing END line: the header never ends")
        meta["erd_header"] = header
        # the declared size must fit in the file before anything is sized by it
        nbytes = data_end(handle, offset) - offset
        if nbytes <= 0:
            raise FormatError(src, line_no, "truncated data: found 0 data rows after END, "
                              f"line 2 gives NSAMP={nsamp}")
        if nsamp * nchan > nbytes + 1:
            raise FormatError(
                src, 2, f"NCHAN={nchan} x NSAMP={nsamp} = {nsamp * nchan} values cannot fit "
                f"in the {nbytes} bytes after END (every value takes at least one byte): "
                "the header is wrong or the file is truncated")

        # units
        if elevation_unit is not None:
            eunits = [canonical_unit(elevation_unit)] * nchan
        else:
            names = meta.get("UNITSNAM")
            if names is None:
                raise FormatError(
                    src, None, "no UNITSNAM line: elevation units unknown "
                    "(pass elevation_unit= to read_erd)"
                )
            if "UNITSNAM" in repeated:
                names = names[0]
            names = list(names)
            uline = unit_lines["UNITSNAM"]
            while len(names) > nchan and names[-1] == "":
                names.pop()
            if len(names) == 1 and nchan > 1:
                names = names * nchan
            if len(names) != nchan:
                raise FormatError(
                    src, uline, f"UNITSNAM has {len(names)} 8-character fields; expected NCHAN="
                    f"{nchan}"
                )
            eunits = []
            for n in names:
                try:
                    eunits.append(canonical_unit(n))
                except InputError:
                    raise FormatError(src, uline, f"UNITSNAM: unknown length unit {n!r}") from None
        if distance_unit is not None:
            xunit = canonical_unit(distance_unit)
        else:
            xraw = meta.get("XUNITS")
            if xraw is None:
                raise FormatError(
                    src, None, "no XUNITS line: distance units unknown "
                    "(pass distance_unit= to read_erd)"
                )
            xraw = xraw[0] if isinstance(xraw, list) else xraw
            try:
                xunit = canonical_unit(xraw)
            except InputError:
                raise FormatError(
                    src, unit_lines["XUNITS"], f"XUNITS: unknown length unit {xraw!r}"
                ) from None
        xfac = length_factor(xunit)
        check_spacing(src, 2, "STEP", step, xunit, xfac, raw=raw2[5])
        if (nsamp - 1) * step * xfac > 1e12:
            raise FormatError(src, 2, f"NSAMP={nsamp} x STEP={step!r} {xunit}: a profile "
                              "longer than 1e12 m")
        start = 0.0
        if START_KEYWORD in meta:
            sline = unit_lines[START_KEYWORD]
            sraw = meta[START_KEYWORD]
            start_value = finite_number(sraw) if isinstance(sraw, str) else None
            if start_value is None:
                shown = repr(sraw)[:60]
                raise FormatError(src, sline, f"{START_KEYWORD}={shown}: expected a finite "
                                  f"number (the distance of the first sample, in {xunit})")
            start = check_start(src, sline, START_KEYWORD, start_value, xunit, xfac, raw=sraw)

        # data
        handle.seek(offset)
        probe = b""
        for _ in range(64):
            probe = handle.readline(line_limit(nchan) + 1)
            if not probe or probe.strip():
                break
        sep = "," if b"," in probe else None
        values = read_block(src, handle, offset, line_no + 1, nchan, sep,
                            require_line_end=True, expected_rows=nsamp)
    if values.shape[0] != nsamp:
        what = "truncated data" if values.shape[0] < nsamp else "extra data rows"
        raise FormatError(
            src, line_no + values.shape[0],
            f"{what}: found {values.shape[0]} data rows after END, line 2 gives NSAMP={nsamp}",
        )
    for j, unit in enumerate(eunits):
        factor = length_factor(unit)
        if factor != 1.0:
            with np.errstate(over="ignore"):  # an overflow is refused just below
                values[:, j] *= factor
            big = np.flatnonzero(np.isinf(values[:, j]) if factor > 1.0 else [])
            if big.size:
                raise FormatError(src, line_no + 1 + int(big[0]), f"value in column {j + 1} "
                                  f"is out of range in {unit} (beyond float64 in metres)")
    meta["elevation_units"] = eunits
    meta["distance_unit"] = xunit
    meta["header_iri"] = iri_fields(meta)  # IRILWP / IRIRWP with their unit, if stated
    short = meta.get("SHORTNAM")
    channels = [f"ch{j + 1}" for j in range(nchan)]
    if "SHORTNAM" in repeated and isinstance(short, list):
        short = short[0]
    if isinstance(short, list):
        cand = list(short[:nchan])
        if len(cand) == nchan and all(cand) and len(set(cand)) == nchan:
            channels = cand
    return Profile(
        elevation=values, spacing=step * xfac, channels=channels, start=start,
        metadata=meta, source=src,
    )


def write_rows(handle: Any, values: Any, digits: int, sep: str = " ") -> None:
    """Write a 2-D array as ``"%.{digits}g"`` text rows, NaN as ``NaN``.

    The text is byte for byte that of :func:`jointride.io.blocks.write_rows` (pandas);
    for 1 <= digits <= 15 it is formatted by compiled code in parallel
    (:func:`jointride.io._fastparse.format_rows`, ~20x faster), otherwise by pandas.

    Parameters
    ----------
    handle : text file
        Open for writing; its binary layer (``handle.buffer``) is used when it has one.
    values : array_like, shape (n, m)
        One text row per row of ``values``, in the caller's units.
    digits : int
        Significant digits (``"%.{digits}g"``).
    sep : str
        Field separator.

    Returns
    -------
    None
    """
    if not (isinstance(digits, (int, np.integer)) and 1 <= digits <= 15 and len(sep) == 1):
        _pandas_rows(handle, values, digits, sep=sep)
        return
    from ._fastparse import format_rows

    raw = getattr(handle, "buffer", None)  # the binary layer of a text file
    handle.flush()
    for chunk in format_rows(values, int(digits), sep=sep):
        if raw is not None:
            raw.write(chunk)
        else:
            handle.write(chunk.decode("latin-1"))


def _field8(text: str) -> str:
    return f"{text[:8]:<8}"


def write_erd(
    profile: Profile,
    path: str | os.PathLike,
    *,
    elevation_unit: str = "mm",
    distance_unit: str = "m",
    digits: int = ELEVATION_DIGITS,
    title: str | None = None,
) -> None:
    """Write a profile as an ERD file with text data (KEY = 5), atomically.

    Line 2 is ``NCHAN, NSAMP, F3, F4, 5, STEP, F7,``; F3, F4, F7 are taken
    from ``metadata["LINE2"]`` when the profile came from an ERD file, else
    ``-1, 1, -1`` as in LTPP exports. STEP is written with full float
    precision. SHORTNAM (channel names, cut to 8 characters), UNITSNAM and
    XUNITS are generated; every other keyword line in
    ``metadata["erd_header"]`` is written back unchanged. A non-zero start is
    written as a ``JRSTART`` line (a jointride extension, in XUNITS).
    Dropouts are written as ``NaN``.

    Parameters
    ----------
    profile : Profile
        Elevations [m], spacing [m] and start [m] to write.
    path : path-like
        The ``.erd`` file to write.
    elevation_unit : str
        Units of the written elevations (``"mm"``, ``"in"``, ``"m"`` ...).
    distance_unit : str
        XUNITS (``"m"``, ``"ft"`` ...).
    digits : int
        Significant digits of the elevations (``"%.{digits}g"``; 1 .. 15 are
        formatted by :func:`jointride.io._fastparse.format_rows`, byte for byte the
        same text as Python's ``%`` formatting, others by pandas).
    title : str, optional
        TITLE line; default the profile's TITLE, else its channel names.

    Returns
    -------
    None
        The file is written to a temporary file and renamed to ``path``.
    """
    eu, du = canonical_unit(elevation_unit), canonical_unit(distance_unit)
    efac, dfac = length_factor(eu), length_factor(du)
    meta = profile.metadata
    line2 = meta.get("LINE2")
    f3, f4, f7 = "-1", "1", "-1"
    if isinstance(line2, list) and len(line2) >= 6:
        f3, f4 = str(line2[2]), str(line2[3])
        f7 = str(line2[6]) if len(line2) > 6 else "-1"
    nchan = profile.elevation.shape[1]
    step = profile.spacing / dfac
    lines = [
        "ERDFILEV2.00",
        f"{nchan:7d},{profile.n_samples:11d},{f3:>7},{f4:>7},{KEY_TEXT:7d},"
        f"{repr(float(step)):>14},{f7:>7},",
    ]
    stored = meta.get("erd_header")
    stored = [
        (str(item[0]), str(item[1])) for item in (stored if isinstance(stored, list) else [])
        if isinstance(item, (list, tuple)) and len(item) == 2
    ]
    has_title = any(kw == "TITLE" for kw, _ in stored)
    if title is not None or not has_title:
        lines.append(f"{'TITLE':<8}{title if title is not None else ' '.join(profile.channels)}")
    generated = {
        "SHORTNAM": "SHORTNAM" + "".join(_field8(c) for c in profile.channels).rstrip(),
        "UNITSNAM": "UNITSNAM" + "".join(_field8(eu) for _ in profile.channels).rstrip(),
        "XUNITS": f"{'XUNITS':<8}{du}",
    }
    if profile.start != 0.0:
        generated[START_KEYWORD] = f"{START_KEYWORD:<8}{repr(float(profile.start / dfac))}"
    for kw, value in stored:  # keep the stored order; generated lines take their place
        if kw in _GENERATED:
            if kw in generated:
                lines.append(generated.pop(kw))
            continue
        if kw == "TITLE" and title is not None:
            continue
        lines.append(f"{kw:<8}{value}")
    lines.extend(generated.values())
    lines.append("END")
    for text in lines:
        if "\n" in text or "\r" in text:
            raise InputError(f"metadata: header line {text[:30]!r} contains a newline")
    data = profile.elevation / efac

    def write(handle: Any) -> None:
        handle.write("\n".join(lines) + "\n")
        write_rows(handle, data, digits, sep=" ")

    with atomic_write(path, "w", encoding="latin-1", newline="\n") as handle:
        write(handle)
