"""Columns of delimited-text profiles: the separator, the header, names and their units.

Which column holds distances (:data:`DISTANCE_NAMES`, an increasing first column), the
units column names carry (``LWP_mm``, ``distance [ft]``, ``elev (in)``), and the checks
on names (no repeated channel).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ..errors import FormatError, InputError
from .blocks import _NA_SET

#: Column names taken as the distance column when ``distance_column`` is not given.
DISTANCE_NAMES = ("distance", "dist", "d", "station", "chainage", "x")


#: Most columns a text file may have. [-]
MAX_COLUMNS = 100_000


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


def _increasing(column: NDArray) -> bool:
    """True if every value is finite and larger than the one before."""
    return bool(np.isfinite(column).all() and (np.diff(column) > 0).all())
