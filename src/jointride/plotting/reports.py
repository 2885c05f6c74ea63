"""Plots of the PDF reports that :mod:`jointride.plotting.measured` does not have: faults per joint.

Like the other plotting modules: results in, an ``ax`` optional, labels with
units, ``units="us"`` for ft and in; no pyplot.

Examples
--------
>>> from jointride.plotting.reports import plot_faults
>>> ax = plot_faults({"LWP": ([4.5, 9.0], [0.002, -0.001])})
>>> ax.get_xlabel(), ax.get_ylabel()
('Distance [m]', 'Fault [mm]')
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .measured import _scales, new_axes, plain_ticks


def plot_faults(
    faults: Mapping[str, tuple[ArrayLike, ArrayLike]],
    *,
    thresholds: Sequence[float] = (),
    xlim: tuple[float, float] | None = None,
    ax: Any = None,
    units: str = "si",
) -> Any:
    """The fault at each joint against distance, one marker series per channel.

    Parameters
    ----------
    faults : mapping of str to (array_like, array_like)
        Channel -> (joint positions [m], faults [m]; AASHTO R 36 sign: approach minus
        leave slab, positive = step down in the direction of travel).
    thresholds : sequence of float
        Fault levels drawn as dashed lines at plus and minus each. [m]
    xlim : (float, float), optional
        Distance range shown; only the joints in it are drawn. [m]
    ax : matplotlib Axes, optional
        A new Figure's Axes without one.
    units : {"si", "us"}
        m and mm, or ft and in.

    Returns
    -------
    matplotlib Axes
    """
    fd, du, ff, fu, _, _ = _scales(units)  # m or ft; faults in mm or in, as elevations
    ax = new_axes() if ax is None else ax
    for name, (pos, val) in faults.items():
        x = np.asarray(pos, dtype=float)
        y = np.asarray(val, dtype=float)
        if x.shape != y.shape:
            raise InputError(f"faults[{name!r}]: {x.size} positions but {y.size} faults")
        if xlim is not None:
            keep = (x >= xlim[0]) & (x <= xlim[1])
            x, y = x[keep], y[keep]
        ax.vlines(x * fd, 0.0, y * ff, lw=0.6, alpha=0.6)
        ax.plot(x * fd, y * ff, "o", ms=2.5, label=name)
    for i, t in enumerate(thresholds):
        for sign in (1.0, -1.0):
            ax.axhline(sign * t * ff, color="r", lw=0.7, ls="--",
                       label=f"|fault| {t * ff:.3g} {fu}" if (sign > 0 and i == 0) else None)
    ax.axhline(0.0, color="0.3", lw=0.5)
    if xlim is not None:
        ax.set_xlim(xlim[0] * fd, xlim[1] * fd)
    ax.set_xlabel(f"Distance [{du}]")
    ax.set_ylabel(f"Fault [{fu}]")
    ax.set_title("Fault at each joint (AASHTO R 36 sign)")
    if faults:
        ax.legend(loc="best", fontsize="small")
    plain_ticks(ax)
    return ax


__all__ = ["plot_faults"]
