"""TxDOT profiler files (``.PRO``, Tex-1001-S profiler output).

Layout, as read from a real file written by a Dynatest RSP Mark III (2015) and
from a public reader of such files (``docs/formats.md`` says what is confirmed,
and from where)::

    HEAD3,12182015,14,227,SH0130 ,0000 +00.000,K1        <- date MMDDYYYY, district,
                                                            county, highway, ref. marker, lane
    CMET3,RSP_5051_Mark_III,,,,200.0,123456789,03132013  <- profiler, surface, operator,
                                                            serial, cutoff [ft], cert. code,
                                                            cert. date
    Dynatest,mil,LR,3,i                                  <- manufacturer, elevation unit,
                                                            paths, sample interval, its unit
    30.400031,-97.580916,637,0,43                        <- lat, lon, alt, heading, speed
    Comment                                              <- free text
    -427,15,0,30.400031,-97.580916,637,0,43              <- left, right, event [, 5 GPS fields]
    -414,21,0
    ...

Comma-separated, CRLF line ends. Each data row holds one elevation per path
(``LR``: left then right; ``L`` or ``R``: one), an event code, and optionally
the same five GPS fields as line 4. Elevations are integers in the elevation
unit (``mil`` = 0.001 in).

Examples
--------
>>> import pathlib, tempfile
>>> import numpy as np
>>> from jointride.profile import Profile
>>> from jointride.io.pro import read_pro, write_pro
>>> p = Profile(np.array([[0.0, 1e-3], [5e-4, 0.0], [1e-3, -5e-4]]), 0.0762, ["left", "right"])
>>> with tempfile.TemporaryDirectory() as d:
...     write_pro(p, pathlib.Path(d) / "a.pro")  # 3 in interval, elevations in mils
...     q = read_pro(pathlib.Path(d) / "a.pro")
>>> q.channels, q.n_samples, round(q.spacing, 6), round(float(q.elevation[1, 0]) * 1e3, 4)
(['left', 'right'], 3, 0.0762, 0.508)
"""

from __future__ import annotations

import datetime
import io
import os
import re
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import FormatError, InputError
from ..profile import Profile
from .blocks import _LONE_CR, _last_newline, _too_long, _truncated, line_limit
from .safety import data_end, ends_with_line_end, open_regular, read_header_line
from .units import canonical_unit, length_factor

#: Record names of lines 1 and 2 (a letter prefix and a version digit, e.g. HEAD3, CMET3).
_HEAD = re.compile(r"^HEAD\d*$")
_CMET = re.compile(r"^CMET\d*$")

#: Field names of header lines 1-4, in order (line 1 and 2 start with the record name).
HEAD_FIELDS = ("record", "date", "district", "county", "highway", "reference_marker", "lane")
CMET_FIELDS = ("record", "profiler", "surface", "operator", "serial", "cutoff_ft",
               "certification_code", "certification_date")
SETUP_FIELDS = ("manufacturer", "elevation_unit", "paths", "interval", "interval_unit")
GPS_FIELDS = ("latitude_deg", "longitude_deg", "altitude", "heading_deg", "speed")

#: Unit codes of line 3 that are not plain unit names (confirmed: ``i`` = inch).
UNIT_CODES = {"i": "in"}

#: Channel name of each path letter of line 3.
PATH_NAMES = {"L": "left", "R": "right"}

_N_HEADER = 5
_N_GPS = len(GPS_FIELDS)

#: Bytes of the data block parsed at a time (whole lines). [byte]  The text readers
#: stream 16 MiB (:data:`jointride.io.blocks.STREAM_BYTES`) through the compiled parser;
#: PRO rows come in two widths, which that parser does not take, so each chunk goes to
#: pandas, whose tokenizer holds about 250 bytes per row of 8 fields while it works
#: (16 MiB of 11-byte rows: about 380 MB; 256 KiB: about 6 MB).  Measured under load on
#: a 15 MB two-path file: peak traced memory 47 MB (the elevations and events returned
#: are 38 MB) and 0.4 s at 256 KiB, against 413 MB and 2.0 s reading the block whole.
CHUNK_BYTES = 1 << 18


def is_pro(path: str | os.PathLike) -> bool:
    """True if the first line of ``path`` starts with a ``HEAD<digits>,`` record.

    Parameters
    ----------
    path : path-like
        The file to sniff; only its first line (at most 256 bytes) is read.

    Returns
    -------
    bool
        True for a TxDOT ``.PRO`` header; False otherwise, also when the file
        cannot be opened.
    """
    try:
        with open(path, "rb") as handle:
            first = handle.readline(256)
    except OSError:
        return False
    text = first.removeprefix(b"\xef\xbb\xbf").decode("latin-1").strip()  # UTF-8 BOM
    return "," in text and bool(_HEAD.match(text.split(",", 1)[0].strip()))


def _split(line: str) -> list[str]:
    return [t.strip() for t in line.split(",")]


def _named(fields: list[str], names: tuple[str, ...]) -> dict[str, str]:
    out = {name: (fields[i] if i < len(fields) else "") for i, name in enumerate(names)}
    for j, extra in enumerate(fields[len(names):]):
        out[f"extra_{j + 1}"] = extra
    return out


def _unit(src: str, line: int, raw: str, what: str, override: str | None) -> str:
    if override is not None:
        return canonical_unit(override)
    code = raw.strip()
    if code in UNIT_CODES:
        return UNIT_CODES[code]
    try:
        return canonical_unit(code)
    except InputError:
        raise FormatError(src, line, f"{what} {raw!r}: unknown length unit; expected "
                          "mil, in (i), mm, m ... (or pass the unit to read_pro)") from None


def _iso_date(mmddyyyy: str) -> str | None:
    """``MMDDYYYY`` as ``YYYY-MM-DD``, or None if it is not a valid date."""
    if not re.fullmatch(r"\d{8}", mmddyyyy):
        return None
    month, day, year = int(mmddyyyy[:2]), int(mmddyyyy[2:4]), int(mmddyyyy[4:])
    try:
        return datetime.date(year, month, day).isoformat()
    except ValueError:
        return None


def _gps(values: NDArray) -> dict[str, float]:
    return {name: float(v) for name, v in zip(GPS_FIELDS, values, strict=True)}


def read_pro(
    path: str | os.PathLike,
    *,
    elevation_unit: str | None = None,
    distance_unit: str | None = None,
) -> Profile:
    """Read a TxDOT profiler file (``HEAD3`` / ``CMET3`` header, Tex-1001-S).

    Parameters
    ----------
    path : path-like
        The ``.PRO`` file.
    elevation_unit, distance_unit : str, optional
        Override the elevation unit or the sample-interval unit of line 3
        (``mil`` and ``i`` = inch in the files seen).

    Returns
    -------
    Profile
        Elevations [m] (one channel per path letter of line 3: ``left``,
        ``right``), spacing [m] (the sample interval of line 3), start 0 [m].
        ``metadata`` keeps every header field: ``pro_header`` (lines 1-5 as
        read), ``head`` and ``cmet`` (lines 1 and 2 by field name, plus
        ``survey_date`` as YYYY-MM-DD when the date is valid), ``setup``
        (line 3), ``gps`` (line 4, numbers; ``altitude`` and ``speed`` in the
        file's unconfirmed units), ``comment`` (line 5), ``gps_rows`` (each
        data row carrying GPS fields: ``row``, ``distance_m`` and the five
        fields), ``events`` (each non-zero event code: ``row``,
        ``distance_m``, ``code``), ``elevation_units``, ``distance_unit``,
        ``cutoff_wavelength_m`` (the CMET3 cutoff, given in ft).

    Raises
    ------
    FormatError
        Naming the file, the line and the problem: a missing or wrong record
        name on lines 1-2, an unknown unit or path code, a sample interval
        that is not a number > 0, a data row with the wrong number of values
        or a non-numeric value.
    """
    src = str(path)
    handle, _, _ = open_regular(path)  # a regular file, past a UTF-8 byte-order mark
    with handle:
        lines = [_header_line(handle, src, i + 1) for i in range(_N_HEADER)]
        return _read_open(src, handle, lines, elevation_unit, distance_unit)


def _header_line(handle: Any, src: str, line_no: int) -> str:
    """Header line ``line_no`` without its line end; a lone CR or a missing line refused."""
    pos = handle.tell()
    try:
        raw = read_header_line(handle, src, line_no)
    except FormatError:  # longer than a header line: a CR-only file says so first
        handle.seek(pos)
        if b"\r" in handle.read(1 << 16).replace(b"\r\n", b""):
            raise FormatError(src, line_no, _LONE_CR) from None
        raise
    if not raw:
        raise FormatError(src, line_no, f"file ends in the header: expected {_N_HEADER} "
                          "header lines (HEAD3, CMET3, units, GPS, comment)")
    body = raw.removesuffix(b"\n").removesuffix(b"\r") if raw.endswith(b"\n") else raw
    if b"\r" in body:
        raise FormatError(src, line_no, _LONE_CR)
    return body.decode("latin-1")


def _read_open(src: str, handle: Any, lines: list[str], elevation_unit: str | None,
               distance_unit: str | None) -> Profile:
    """:func:`read_pro` after the header lines, the data block still to read."""
    head, cmet, setup, gps = (_split(s) for s in lines[:4])
    if not _HEAD.match(head[0]):
        raise FormatError(src, 1, f"first field is {head[0][:20]!r}; expected HEAD3")
    if not _CMET.match(cmet[0]):
        raise FormatError(src, 2, f"first field is {cmet[0][:20]!r}; expected CMET3")
    if len(setup) < len(SETUP_FIELDS):
        raise FormatError(src, 3, f"line 3 has {len(setup)} values; expected 5: manufacturer, "
                          "elevation unit, paths, sample interval, interval unit")
    meta: dict[str, Any] = {"format": "PRO", "pro_header": list(lines)}
    meta["head"] = _named(head, HEAD_FIELDS)
    date = _iso_date(meta["head"]["date"])
    if date is not None:
        meta["head"]["survey_date"] = date
    meta["cmet"] = _named(cmet, CMET_FIELDS)
    meta["setup"] = _named(setup, SETUP_FIELDS)
    meta["comment"] = lines[4]
    meta["gps"] = {"raw": lines[3]}  # kept as text unless it is 5 numbers
    if len(gps) >= _N_GPS:
        try:
            meta["gps"] = _gps(np.array([float(t) for t in gps[:_N_GPS]]))
        except ValueError:
            pass
    try:
        cutoff_ft = float(meta["cmet"]["cutoff_ft"])
        meta["cutoff_wavelength_m"] = cutoff_ft * length_factor("ft")
    except ValueError:
        pass

    eunit = _unit(src, 3, setup[1], "elevation unit", elevation_unit)
    xunit = _unit(src, 3, setup[4], "interval unit", distance_unit)
    paths = setup[2].upper()
    if not paths or any(p not in PATH_NAMES for p in paths) or len(set(paths)) != len(paths):
        raise FormatError(src, 3, f"paths {setup[2]!r}: expected L, R or LR")
    try:
        interval = float(setup[3])
    except ValueError:
        raise FormatError(src, 3, f"sample interval {setup[3]!r}: expected a number") from None
    if not np.isfinite(interval) or interval <= 0:
        raise FormatError(src, 3, f"sample interval {setup[3]}: expected a number > 0")
    spacing = interval * length_factor(xunit)
    nchan = len(paths)

    elev, events, gps_rows, gps_values = _data(src, handle, handle.tell(), nchan)
    elev *= length_factor(eunit)  # in place: the same products as a new array
    rows = np.flatnonzero(np.isfinite(events) & (events != 0))
    meta["events"] = [{"row": int(r), "distance_m": float(r * spacing),
                       "code": int(events[r]) if events[r].is_integer() else float(events[r])}
                      for r in rows]
    meta["gps_rows"] = [{"row": int(r), "distance_m": float(r * spacing), **_gps(g)}
                        for r, g in zip(gps_rows, gps_values, strict=True)]
    meta["elevation_units"] = [eunit] * nchan
    meta["distance_unit"] = xunit
    return Profile(elevation=elev, spacing=spacing, channels=[PATH_NAMES[p] for p in paths],
                   start=0.0, metadata=meta, source=src)


def _data(src: str, handle: Any, start: int,
          nchan: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """The data rows, streamed in :data:`CHUNK_BYTES` chunks of whole lines.

    Returns the ``nchan`` elevations of every row (shape ``(rows, nchan)``, in the file's
    unit), the event codes, the rows that carry the 5 GPS fields and those fields.
    Memory: the output arrays (sized by a first pass that counts the lines) and one
    chunk.  The other readers' rules (:mod:`jointride.io.text`): lone CR line ends are
    refused, a last row without its line end is a truncated file, the trailing blank
    lines end the file and a blank line inside the data is refused.
    """
    first_line = _N_HEADER + 1
    end = data_end(handle, start)
    if end <= start:
        raise FormatError(src, first_line, "no data rows after the 5 header lines")
    unterminated = not ends_with_line_end(handle, end)
    n_rows = _count_lines(handle, start, end)
    elev = np.empty((n_rows, nchan))
    events = np.empty(n_rows)
    limit = line_limit(nchan + 1 + _N_GPS)
    buf = np.empty(min(end - start, max(CHUNK_BYTES, 2 * limit)), dtype=np.uint8)
    gps_rows: list[NDArray] = []
    gps_parts: list[NDArray] = []
    rows, pos = 0, start
    while pos < end:
        want = min(end - pos, buf.size)
        handle.seek(pos)
        if handle.readinto(buf.data[:want]) != want:
            raise FormatError(src, first_line + rows, "the file shrank while it was read")
        cut = want
        if pos + want < end:  # whole lines only; the last chunk ends at the data's end
            nl = _last_newline(buf[:want])
            if nl < 0:
                raise FormatError(src, first_line + rows,
                                  _too_long(limit, nchan + 1 + _N_GPS))
            cut = nl + 1
        last = pos + cut >= end
        try:
            values, gps = _chunk(src, buf[:cut], first_line + rows, nchan)
        except FormatError as exc:  # a cut inside the last row reads as a bad row
            n_here = int(np.count_nonzero(buf[:cut] == ord("\n")))
            if last and unterminated and exc.line == first_line + rows + n_here:
                raise _truncated(src, exc.line) from None
            raise
        k = values.shape[0]
        if rows + k > n_rows:  # pandas found more rows than line ends: never expected
            raise FormatError(src, first_line + rows, "could not parse the data rows")
        elev[rows:rows + k] = values[:, :nchan]
        events[rows:rows + k] = values[:, nchan]
        if gps.size:
            gps_rows.append(gps + rows)
            gps_parts.append(values[gps, nchan + 1:])
        rows += k
        pos += cut
    if unterminated:
        raise _truncated(src, first_line + rows - 1)
    if rows != n_rows:
        raise FormatError(src, first_line + rows, "could not parse the data rows")
    g_rows = np.concatenate(gps_rows) if gps_rows else np.empty(0, dtype=np.int64)
    g_vals = np.concatenate(gps_parts) if gps_parts else np.empty((0, _N_GPS))
    return elev, events, g_rows, g_vals


def _count_lines(handle: Any, start: int, end: int) -> int:
    """Lines in the bytes ``[start, end)``, the last one without its line end. [-]"""
    handle.seek(start)
    n, pos = 1, start
    while pos < end:
        chunk = handle.read(min(CHUNK_BYTES, end - pos))
        if not chunk:
            break
        n += chunk.count(b"\n")
        pos += len(chunk)
    return n


def _chunk(src: str, buf: NDArray, first_line: int, nchan: int) -> tuple[NDArray, NDArray]:
    """One chunk of whole data lines as floats (nchan elevations, the event, 5 GPS fields,
    NaN where absent) and the rows that carry GPS fields; ``first_line`` is its first."""
    lf = buf == ord("\n")
    cr = np.flatnonzero(buf == ord("\r"))
    lone = cr[(cr + 1 >= buf.size) | ~lf[np.minimum(cr + 1, buf.size - 1)]] if cr.size else cr
    if lone.size:
        raise FormatError(src, first_line + int(np.count_nonzero(lf[: lone[0]])), _LONE_CR)
    # line structure: count the commas of every line, so a short or long row is named
    ends = np.flatnonzero(lf)
    if buf[-1] != ord("\n"):
        ends = np.append(ends, buf.size)
    starts = np.concatenate(([0], ends[:-1] + 1))
    commas = np.concatenate(([0], np.cumsum(buf == ord(","))))
    per_line = commas[ends] - commas[starts]
    blank = (ends - starts) <= 1  # "" or "\r"
    ok = ((per_line == nchan) | (per_line == nchan + _N_GPS)) & ~blank
    bad = np.flatnonzero(~ok)
    if bad.size:
        i = int(bad[0])
        found = 0 if blank[i] else int(per_line[i]) + 1
        raise FormatError(src, first_line + i,
                          f"found {found} values, expected {nchan + 1} ({nchan} elevation(s) "
                          f"and an event code) or {nchan + 1 + _N_GPS} (with the 5 GPS fields)")
    import pandas as pd  # here: ~0.3 s of import that reading an ERD file does not need

    names = list(range(nchan + 1 + _N_GPS))
    data = buf.tobytes()
    try:
        frame = pd.read_csv(io.BytesIO(data), header=None, names=names, dtype=np.float64,
                            engine="c", skip_blank_lines=False, keep_default_na=False,
                            na_values=["", "NaN", "nan"])
    except (ValueError, pd.errors.ParserError):
        _first_bad_value(src, data, first_line)
        raise FormatError(src, first_line, "could not parse the data rows") from None
    del data
    values = frame.to_numpy(dtype=np.float64, copy=True)
    del frame
    gps_part = values[:, nchan + 1:]
    nan_gps = np.isnan(gps_part)
    partial = np.flatnonzero(nan_gps.any(axis=1) & ~nan_gps.all(axis=1))
    if partial.size:
        raise FormatError(src, first_line + int(partial[0]), "GPS field is empty")
    if np.isinf(values).any():
        row = int(np.nonzero(np.isinf(values))[0][0])
        raise FormatError(src, first_line + row, "value is infinite or out of range")
    return values, np.flatnonzero(~nan_gps[:, 0])


def _first_bad_value(src: str, block: bytes, first_line: int) -> None:
    """Raise FormatError at the first data line with a non-numeric value (slow path)."""
    for i, raw in enumerate(block.split(b"\n")):
        for tok in raw.decode("latin-1").strip().split(","):
            tok = tok.strip()
            if tok in ("", "NaN", "nan"):
                continue
            try:
                float(tok)
            except ValueError:
                raise FormatError(src, first_line + i, f"non-numeric value {tok!r}") from None


def _inches(spacing: float) -> str:
    """The sample interval [m] as inch text: 12 significant digits if they give it back to
    1e-12, else full float precision (``0.0762`` m -> ``3``, not ``2.9999999999999996``)."""
    inches = spacing / length_factor("in")
    short = f"{inches:.12g}"
    if abs(float(short) * length_factor("in") - spacing) <= 1e-12 * spacing:
        return short
    return repr(float(inches))


def write_pro(
    profile: Profile,
    path: str | os.PathLike,
    *,
    comment: str | None = None,
) -> None:
    """Write a one- or two-channel profile as a TxDOT ``.PRO`` file (CRLF), atomically.

    Elevations are written as integers in mil (0.001 in = 25.4 um), rounded to
    the nearest mil, as profilers write them; so a write/read round trip
    changes elevations by up to 12.7 um. The sample interval is written in
    inches (``i``), to 12 significant digits where they give the interval back
    to 1e-12 (else with full float precision). Lines 1, 2 and 4 come from
    ``metadata["pro_header"]`` when the profile came from a ``.PRO`` file
    (else ``HEAD3`` and ``CMET3`` records with empty fields and a zero GPS
    line); line 3 is generated; event codes and GPS fields of the data rows
    are written back from ``metadata["events"]`` and ``metadata["gps_rows"]``.

    Parameters
    ----------
    profile : Profile
        One or two channels; with two, the first is written as the left path.
    path : path-like
        The ``.PRO`` file to write.
    comment : str, optional
        Line 5; default the stored comment, else ``jointride``.

    Returns
    -------
    None
        The file is written to a temporary file and renamed to ``path``.

    Raises
    ------
    InputError
        More than two channels, or a dropout (NaN), which the format cannot hold.
    """
    from ..atomic import atomic_write

    nchan = profile.elevation.shape[1]
    if nchan not in (1, 2):
        raise InputError(f"profile: {nchan} channels; a .PRO file holds 1 or 2 (left, right)")
    paths = "LR" if nchan == 2 else ("R" if profile.channels[0].lower().startswith("r") else "L")
    mils = profile.elevation / length_factor("mil")
    if not np.isfinite(mils).all():
        row = int(np.nonzero(~np.isfinite(mils))[0][0])
        raise InputError(f"profile: sample {row} is a dropout (NaN); a .PRO file has no "
                         "dropout code (fill or cut the profile first)")
    if np.abs(mils).max(initial=0.0) >= 2**53:
        raise InputError("profile: elevations too large to write as integers in mil")
    meta = profile.metadata
    stored = meta.get("pro_header") if meta.get("format") == "PRO" else None
    if not (isinstance(stored, list) and len(stored) == _N_HEADER):
        stored = ["HEAD3,,,,,,", "CMET3,,,,,,,", "", "0,0,0,0,0", "jointride"]
    setup = _split(stored[2]) if stored[2] else []
    manufacturer = setup[0] if setup else "jointride"
    lines = [stored[0], stored[1], f"{manufacturer},mil,{paths},{_inches(profile.spacing)},i",
             stored[3], comment if comment is not None else stored[4]]
    for text in lines:
        if "\n" in text or "\r" in text:
            raise InputError(f"header line {text[:30]!r} contains a newline")
    ints = np.rint(mils).astype(np.int64)
    events = np.zeros(profile.n_samples, dtype=np.int64)
    for ev in meta.get("events", []) if isinstance(meta.get("events"), list) else []:
        r = ev.get("row") if isinstance(ev, dict) else None
        if isinstance(r, int) and 0 <= r < profile.n_samples:
            events[r] = int(ev.get("code", 0))
    gps_rows = {}
    for g in meta.get("gps_rows", []) if isinstance(meta.get("gps_rows"), list) else []:
        r = g.get("row") if isinstance(g, dict) else None
        if isinstance(r, int) and 0 <= r < profile.n_samples:
            gps_rows[r] = ",".join(repr(float(g[k])) for k in GPS_FIELDS)

    def write(handle: Any) -> None:
        import pandas as pd

        handle.write("\r\n".join(lines) + "\r\n")
        frame = pd.DataFrame(np.c_[ints, events], copy=False)
        text = frame.to_csv(header=False, index=False, lineterminator="\r\n")
        if gps_rows:
            out = text.split("\r\n")
            for r, gps in gps_rows.items():
                out[r] = f"{out[r]},{gps}"
            text = "\r\n".join(out)
        handle.write(text)

    with atomic_write(path, "w", encoding="latin-1", newline="") as handle:
        write(handle)
