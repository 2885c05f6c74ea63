"""Whole output files of a batch, written atomically: JSON documents and CSV tables."""

from __future__ import annotations

import json
import os
from typing import Any

from ..atomic import atomic_write_text
from ..units import json_ready


def dumps_json(obj: Any) -> str:
    """Strict JSON text (no NaN), indented.

    Parameters
    ----------
    obj : Any
        Made JSON-ready by :func:`json_ready`.

    Returns
    -------
    str
        JSON text with a final line end.

    Examples
    --------
    >>> print(dumps_json({"psi": float("nan")}), end="")
    {
      "psi": null
    }
    """
    return json.dumps(json_ready(obj), indent=2, allow_nan=False) + "\n"


def write_json(path: str | os.PathLike, obj: Any) -> None:
    """Write ``obj`` as strict JSON, atomically.

    Parameters
    ----------
    path : path-like
        Target file; its directory must exist.
    obj : Any
        Made JSON-ready by :func:`json_ready`.

    Returns
    -------
    None

    Examples
    --------
    >>> import json, os, pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_json(os.path.join(d, "r.json"), {"iri_m_per_km": 1.5})
    ...     print(json.loads(pathlib.Path(d, "r.json").read_text()))
    {'iri_m_per_km': 1.5}
    """
    atomic_write_text(path, dumps_json(obj))


def write_frame_csv(path: str | os.PathLike, frame: Any) -> None:
    """Write a pandas DataFrame as CSV (no index), atomically.

    Text cells and column names that a spreadsheet would read as a formula
    (``=``, ``+``, ``-``, ``@``, tab, CR first) get a leading ``'``
    (:func:`jointride.checks.csv_cell`); numbers are written as they are.

    Parameters
    ----------
    path : path-like
        Target file; its directory must exist.
    frame : pandas.DataFrame
        The table.

    Returns
    -------
    None

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> import pandas as pd
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_frame_csv(os.path.join(d, "t.csv"), pd.DataFrame({"source": ["=cmd"]}))
    ...     print(pathlib.Path(os.path.join(d, "t.csv")).read_text().split())
    ['source', "'=cmd"]
    """
    from ..checks import csv_frame

    atomic_write_text(path, csv_frame(frame).to_csv(index=False))
