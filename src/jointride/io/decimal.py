"""Decimal commas in text profiles (``0;-2,668;-2,708``, or one value per row ``-2,668``).

:func:`decimal_comma` looks at the first :data:`DECIMAL_SNIFF_ROWS` data rows and says
whether, and how, a file writes decimal commas, or refuses a file where that cannot be told.
"""

from __future__ import annotations

import os
import re
from typing import Any

from ..errors import FormatError
from .blocks import _NA_SET, _NUMBER
from .safety import open_regular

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

    Three layouts are read (issue: European spreadsheets write ``-2,668`` for -2.668):

    * fields separated by ``;`` or tabs, values with a comma (``0;-2,668;-2,708``);
    * fields separated by spaces, every row's values numbers, with a comma in each row
      (``0,25 -2,668 -2,708``);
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
        ``{"separator": ";" | "\t" | " " | None, "reason": str}`` (``" "``: runs of
        whitespace; None: one column); None for a file with decimal points.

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
    tokens = [r.split() for r in data]
    if all(len(t) >= 2 for t in tokens) and all(
            _COMMA_NUMBER.fullmatch(v) or _NUMBER.fullmatch(v) or v in _NA_SET
            for t in tokens for v in t) and all(
            any(_COMMA_NUMBER.fullmatch(v) for v in t) for t in tokens):
        return {"separator": " ", "reason": "fields separated by whitespace hold numbers "
                "with a comma (as -2,668)"}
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
