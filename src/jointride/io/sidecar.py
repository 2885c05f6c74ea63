"""What :func:`jointride.io.text.write_csv` records about a file, read back and checked.

The JSON sidecar ``<path>.json`` and the older ``# jointride:`` comment line hold the
channel names, the exact start and spacing [m], the units, the columns and the row count;
a sidecar whose columns differ from the file's is ignored (and said so).
"""

from __future__ import annotations

import json
import os
from typing import Any

import numpy as np

from ..errors import FormatError, InputError
from .blocks import finite_number
from .columns import _no_duplicates
from .limits import check_spacing, check_start
from .units import canonical_unit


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
