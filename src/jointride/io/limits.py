"""The bounds of what a profile file may declare: its sample interval and its start.

A file whose interval or first distance is outside these is refused with the file,
the line, the value with its unit and the range accepted (``SPACING_LEVELS["file"]`` of
:mod:`jointride.checks`).
"""

from __future__ import annotations

import math

from ..checks import SPACING_LEVELS
from ..errors import FormatError

#: Sample interval a file may give, [m]: 1 um .. 1 km (``SPACING_LEVELS["file"]``).
SPACING_RANGE_M = (SPACING_LEVELS["file"].low, SPACING_LEVELS["file"].high)


#: Largest distance of a first sample accepted, in magnitude (100,000 km). [m]
MAX_START_M = 1e8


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
