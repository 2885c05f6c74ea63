"""Delimited-text profile files (CSV, whitespace): :func:`read_text` and :func:`write_csv`.

The file's parts have their own modules: opening it safely (:mod:`.safety`), the numeric
block (:mod:`.blocks`), the columns and their units (:mod:`.columns`), decimal commas
(:mod:`.decimal`), the bounds of a declared interval and start (:mod:`.limits`), what
:func:`write_csv` recorded (:mod:`.sidecar`) and resampling irregular stations
(:mod:`.resample`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from ..atomic import atomic_write, atomic_write_text
from ..checks import csv_cell
from ..errors import FormatError, InputError
from ..profile import Profile
from .blocks import (
    _LONE_CR,
    DISTANCE_DIGITS,
    ELEVATION_DIGITS,
    _tokens,
    read_block,
)
from .columns import (
    DISTANCE_NAMES,
    MAX_COLUMNS,
    _increasing,
    _infer_unit,
    _is_number,
    _no_duplicates,
    _pick,
    _sniff,
    base_name,
)
from .decimal import decimal_comma
from .limits import check_spacing, check_start
from .resample import _resample
from .safety import open_regular, read_header_line
from .sidecar import _jsonable, _read_sidecar, _written_fields, sidecar_path
from .units import canonical_unit, length_factor

#: Default tolerance of :func:`read_text` on the distance column: the largest
#: allowed departure of any distance from the uniform grid ``d0 + i*dx``, as a
#: fraction of ``dx``.
SPACING_TOLERANCE = 0.1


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
            delimiter = None if sep == " " else sep if sep else ","  # None: whitespace
            profile = read_text(target, **{**kwargs, "delimiter": delimiter}, _decimal=False)
        except FormatError as exc:  # named by the file the user gave
            raise FormatError(src, exc.line, exc.problem.replace(target, src)) from None
        except InputError as exc:
            raise InputError(str(exc).replace(target, src)) from None
    profile.source = src
    profile.metadata["decimal_comma"] = how["reason"] + "; read with ',' as the decimal mark"
    shown = {None: None, " ": None, "\t": "\\t"}.get(sep, sep)  # None: whitespace
    profile.metadata["delimiter"] = {"value": shown, "inferred": True}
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

    with atomic_write(path, "w", encoding="latin-1", newline="\n") as handle:
        write(handle)
    if sidecar:

        doc = {"jointride": own, "metadata": meta}
        atomic_write_text(sidecar_path(path), json.dumps(doc, ensure_ascii=True, indent=1) + "\n")
