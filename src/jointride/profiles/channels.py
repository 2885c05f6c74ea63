"""Which channels of a profile file are the wheel paths (left and right).

Used by the roughness report (MRI, HRI), the quality checks and the section table.
"""

from __future__ import annotations

import re

from ..errors import InputError

_LEFT = re.compile(r"^(left|l)(?=$|[^a-z]|wp|elev|wheel)", re.IGNORECASE)



_RIGHT = re.compile(r"^(right|r)(?=$|[^a-z]|wp|elev|wheel)", re.IGNORECASE)



def wheel_paths(
    channels: list[str], left: str | None = None, right: str | None = None
) -> tuple[str, str, str] | None:
    """Choose the left and right wheel-path channels.

    Rule, in order: explicit ``left``/``right``; else by name -- exactly one
    name matching ``left``/``l`` and one matching ``right``/``r`` (followed by
    nothing, a non-letter, ``wp``, ``elev`` or ``wheel``: ``Left``, ``L``,
    ``LWP``, ``LElev``, ``left_wheel``); else the first two channels.  Returns
    ``(left, right, rule)`` or None for fewer than two channels.

    Parameters
    ----------
    channels : list of str
        Channel names of the file, in file order.
    left, right : str, optional
        Explicit wheel-path channels; give both or neither.

    Returns
    -------
    tuple of (str, str, str) or None
        ``(left, right, rule)``, rule one of ``"explicit"``, ``"name"``,
        ``"first-two"``; None for fewer than two channels.

    Examples
    --------
    >>> wheel_paths(["LWP", "RWP", "Center"])
    ('LWP', 'RWP', 'name')
    >>> wheel_paths(["a", "b"])
    ('a', 'b', 'first-two')
    """
    if left is not None or right is not None:
        if left is None or right is None:
            raise InputError(f"left={left!r}, right={right!r}: give both wheel paths or neither")
        for name, value in (("left", left), ("right", right)):
            if value not in channels:
                raise InputError(
                    f"{name}={value!r}: unknown channel; expected one of {', '.join(channels)}"
                )
        return left, right, "explicit"
    lefts = [c for c in channels if _LEFT.match(c)]
    rights = [c for c in channels if _RIGHT.match(c)]
    if len(lefts) == 1 and len(rights) == 1 and lefts[0] != rights[0]:
        return lefts[0], rights[0], "name"
    if len(channels) >= 2:
        return channels[0], channels[1], "first-two"
    return None


__all__ = ["wheel_paths"]
