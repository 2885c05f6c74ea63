"""Plots of measured-profile results: profile with joints, segment IRI, continuous IRI.

Plotting is kept apart from computing: every function takes results from
:mod:`jointride.profiles` / :mod:`jointride.profiles.faults` and an optional ``ax``; without
one it makes a new :class:`matplotlib.figure.Figure` (no pyplot, no global
backend change, so it works headless -- the Agg canvas is used for PNG).
Axes are labelled with units; ``units="us"`` plots ft, in and in/mi.

Examples
--------
>>> import numpy as np
>>> from jointride.plotting.measured import plot_profile
>>> x = np.arange(0.0, 10.0, 0.25)  # [m]
>>> ax = plot_profile(x, 1e-3 * np.sin(x), joints=[4.5])
>>> ax.get_xlabel(), ax.get_ylabel()
('Distance [m]', 'Elevation [mm]')
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..units import us_key


def _scales(units: str) -> tuple[float, str, float, str, float, str]:
    """(distance factor, unit, elevation factor, unit, IRI factor, unit)."""
    if units == "si":
        return 1.0, "m", 1000.0, "mm", 1.0, "m/km"
    if units == "us":
        m_to_ft, mm_to_in = us_key("x_m")[1], us_key("x_mm")[1]
        return m_to_ft, "ft", 1000.0 * mm_to_in, "in", us_key("x_m_per_km")[1], "in/mi"
    raise InputError(f"units={units!r}: expected 'si' or 'us'")


def plain_ticks(ax: Any) -> Any:
    """Tick labels of the values themselves: no offset ("+1.4") and no "1e-5" multiplier.

    Matplotlib's default formatter moves a shared offset or power of ten into a
    corner text that is easily missed (values of 1e-5 then read as 0 to 1); the
    plots scale their values to a unit that needs neither (:func:`display_scale`).
    Linear axes only (a log axis keeps its own labels).

    Parameters
    ----------
    ax : matplotlib Axes
        The axes.

    Returns
    -------
    matplotlib Axes
        ``ax``.
    """
    for axis, scale in (("x", ax.get_xscale()), ("y", ax.get_yscale())):
        if scale == "linear":
            ax.ticklabel_format(axis=axis, style="plain", useOffset=False)
    return ax


def display_scale(values: ArrayLike, unit: str) -> tuple[float, str]:
    """The factor and unit to plot values in so their tick labels read without a multiplier.

    Parameters
    ----------
    values : array_like
        The values, in ``unit``.
    unit : str
        Their unit label (``"m/km"``, ``"in/mi"``, ``"mm"``, ...).

    Returns
    -------
    (float, str)
        ``(1.0, unit)`` when the largest magnitude is 0.01 or more (or there is
        nothing finite); else 1e3 or 1e6 with ``"mm/km"``, ``"µm/km"`` for m/km,
        ``"mil/mi"`` (0.001 in/mi) for in/mi, ``"10^-3 <unit>"``, ``"10^-6 <unit>"`` for
        other units: the first that brings the largest to 1 or more. [-]

    Examples
    --------
    >>> display_scale([1.2e-5, 3.4e-5], "m/km"), display_scale([0.5], "m/km")
    ((1000000.0, 'µm/km'), (1.0, 'm/km'))
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    big = float(np.max(np.abs(v))) if v.size else 0.0
    if big == 0.0 or big >= 0.01:
        return 1.0, unit
    names = {"m/km": ("mm/km", "µm/km"), "in/mi": ("mil/mi", "10^-6 in/mi")}.get(
        unit, (f"10^-3 {unit}", f"10^-6 {unit}"))
    for factor, name in zip((1e3, 1e6), names, strict=True):
        if big * factor >= 1.0:
            return factor, name
    return 1e6, names[1]


def new_axes(figsize: tuple[float, float] = (9.0, 3.5)) -> Any:
    """A fresh Axes on a new Figure (object-oriented API, no pyplot state).

    Parameters
    ----------
    figsize : (float, float)
        Figure width and height. [in]

    Returns
    -------
    matplotlib Axes
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot()


def save_png(fig: Any, path: str | os.PathLike, dpi: int = 120) -> None:
    """Write a figure as PNG atomically (temp file + os.replace).

    Parameters
    ----------
    fig : matplotlib Figure
    path : path-like
        Target file.
    dpi : int
        Resolution. [dots per inch]
    """
    from ..atomic import atomic_write_bytes

    atomic_write_bytes(path, png_bytes(fig, dpi))


def png_bytes(fig: Any, dpi: int = 120) -> bytes:
    """A figure as PNG bytes (for the reports, the web app and the batch outputs).

    Parameters
    ----------
    fig : matplotlib Figure
        The figure.
    dpi : int
        Resolution. [dots per inch]

    Returns
    -------
    bytes
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def _items(obj: Any) -> list[Any]:
    if isinstance(obj, Mapping):
        return list(obj.values())
    if isinstance(obj, (list, tuple)):
        return list(obj)
    return [obj]


def plot_profile(
    distance: ArrayLike,
    elevation: ArrayLike,
    *,
    joints: ArrayLike | None = None,
    labels: Iterable[str] | None = None,
    ax: Any = None,
    units: str = "si",
) -> Any:
    """Elevation against distance, joints marked by vertical lines.

    Parameters
    ----------
    distance : array_like (n,)
        [m]
    elevation : array_like (n,) or (n, nchan)
        NaN (dropouts) leave gaps. [m]
    joints : array_like, optional
        Joint positions on the same distance axis. [m]
    labels : iterable of str, optional
        One per channel.
    ax : matplotlib Axes, optional
    units : {"si", "us"}

    Returns
    -------
    Axes
    """
    fd, du, fe, eu, _, _ = _scales(units)
    ax = new_axes() if ax is None else ax
    x = np.asarray(distance, dtype=float)
    y = np.asarray(elevation, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    if y.shape[0] != x.shape[0]:
        raise InputError(
            f"elevation: {y.shape[0]} samples, expected {x.shape[0]} to match distance"
        )
    names = list(labels) if labels is not None else [None] * y.shape[1]
    for j in range(y.shape[1]):
        ax.plot(x * fd, y[:, j] * fe, lw=0.8, label=names[j] if j < len(names) else None)
    if joints is not None:
        xj = np.asarray(joints, dtype=float) * fd
        for i, xv in enumerate(xj):
            ax.axvline(xv, color="0.4", lw=0.6, ls="--", label="joint" if i == 0 else None)
    ax.set_xlabel(f"Distance [{du}]")
    ax.set_ylabel(f"Elevation [{eu}]")
    ax.set_title("Profile" + (" and joints" if joints is not None else ""))
    if any(n is not None for n in names) or joints is not None:
        ax.legend(loc="best", fontsize="small")
    plain_ticks(ax)
    return ax


def plot_segments(
    segments: Any,
    *,
    threshold: float | None = None,
    ax: Any = None,
    units: str = "si",
) -> Any:
    """Bar chart of fixed-interval IRI (one or several
    :class:`~jointride.profiles.segments.SegmentIRI`).

    Bars span each segment (width = its length); several channels are drawn
    side by side within the segment.  Invalid segments are drawn as an
    outlined, hatched bar of zero height marker ("x"); the partial last segment
    is labelled.  ``threshold`` [m/km] draws a horizontal line.  The legend goes
    beside the axes, where it covers no bar.

    Parameters
    ----------
    segments : SegmentIRI, or a list/dict of them
    threshold : float, optional
        [m/km]
    ax : matplotlib Axes, optional
        A new Figure's Axes without one.
    units : {"si", "us"}
        m and m/km, or ft and in/mi.

    Returns
    -------
    matplotlib Axes
    """
    fd, du, _, _, fi, iu = _scales(units)
    ax = new_axes() if ax is None else ax
    segs = _items(segments)
    nch = max(len(segs), 1)
    for c, seg in enumerate(segs):
        width = np.asarray(seg.length) * fd / nch
        left = np.asarray(seg.start) * fd + c * width
        height = np.where(seg.valid, np.asarray(seg.iri) * fi, 0.0)
        ax.bar(
            left,
            height,
            width=width,
            align="edge",
            label=seg.channel or None,
            edgecolor="k",
            linewidth=0.4,
        )
        bad = ~np.asarray(seg.valid, dtype=bool)
        if bad.any():
            ax.plot(
                left[bad] + 0.5 * width[bad],
                np.zeros(bad.sum()),
                "rx",
                label="invalid (dropout)" if c == 0 else None,
            )
        if len(seg) and bool(seg.partial[-1]) and c == 0:
            ax.annotate(
                f"partial\n{seg.length[-1] * fd:.1f} {du}",
                (float(seg.start[-1] * fd), 0.0),
                xytext=(2, 4),
                textcoords="offset points",
                fontsize="x-small",
            )
    if threshold is not None:
        ax.axhline(threshold * fi, color="r", lw=1.0, ls="--", label="threshold")
    ax.set_xlabel(f"Distance [{du}]")
    ax.set_ylabel(f"IRI [{iu}]")
    length = segs[0].segment_length * fd if segs else float("nan")
    ax.set_title(f"Fixed-interval IRI, {length:g} {du} segments")
    # beside the axes: the bars fill the plot, so no place inside is free of data
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
              fontsize="small")
    plain_ticks(ax)
    return ax


def plot_continuous(
    continuous: Any,
    *,
    threshold: float | None = None,
    spots: Any = None,
    ax: Any = None,
    units: str = "si",
) -> Any:
    """Continuous IRI against distance, threshold line and localized-roughness spots shaded.

    Parameters
    ----------
    continuous : ContinuousIRI, or a list/dict of them
    threshold : float, optional
        [m/km]
    spots : RoughSpots, or a list/dict of them, optional
    ax : matplotlib Axes, optional
        A new Figure's Axes without one.
    units : {"si", "us"}
        m and m/km, or ft and in/mi.

    Returns
    -------
    matplotlib Axes
    """
    fd, du, _, _, fi, iu = _scales(units)
    ax = new_axes() if ax is None else ax
    conts = _items(continuous)
    for cont in conts:
        ax.plot(
            np.asarray(cont.distance) * fd,
            np.asarray(cont.iri) * fi,
            lw=0.8,
            label=cont.channel or None,
        )
    if threshold is not None:
        ax.axhline(threshold * fi, color="r", lw=1.0, ls="--", label="threshold")
    first = True
    for sp in _items(spots) if spots is not None else []:
        for a, b in zip(np.asarray(sp.start) * fd, np.asarray(sp.end) * fd, strict=True):
            ax.axvspan(
                a, b, color="r", alpha=0.15, lw=0, label="localized roughness" if first else None
            )
            first = False
    window = conts[0].window * fd if conts else float("nan")
    ax.set_xlabel(f"Distance [{du}]")
    ax.set_ylabel(f"IRI [{iu}]")
    ax.set_title(f"Continuous IRI, {window:.3g} {du} window")
    ax.legend(loc="best", fontsize="small")
    plain_ticks(ax)
    return ax


__all__ = ["new_axes", "plot_continuous", "plot_profile", "plot_segments", "png_bytes",
           "save_png"]
