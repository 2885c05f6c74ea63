"""Rolling straightedge simulated on a measured profile.

Definition (the one used here, taken from the straightedge clause of the US
Unified Facilities Guide Specifications, sections 02753 and 02749 in the
public copies on ufgscriteriadocreport.tpub.com, "Straightedge Testing": the freestanding,
unleveled straightedge is placed on the surface, *resting upon the two
highest spots covered by its length*, and the surface irregularity is *the
maximum gap between the straightedge and the pavement surface in the area
between these two high points*):

* the straightedge of length ``L`` is centred at position ``x``; the samples
  under it are ``x - L/2 <= u <= x + L/2``;
* it rests on the two support points ``a < x <= b`` that make the line
  through them lie on or above every sample under it: the edge of the upper
  convex hull of those samples that spans the centre ``x`` (the centre of
  gravity lies between the supports, so gravity keeps it there);
* its deviation at ``x`` is the largest gap ``line(u) - z(u)`` between the
  supports; nothing is measured under cantilevered ends.

A profile sample at the centre that is the highest point under the
straightedge (a crest it balances on) is taken as the left support, so the
straightedge tips forward onto the next high point.

The support pair is found for all positions at once by alternating exact
maximisations: with the right support fixed, the left one is the sample that
raises the chord's height at the centre most, then the same for the right;
the chord's height at the centre increases at every step and the fixed point
is the hull edge over the centre (every sample is on or below it).

Limits: the simulation is as good as the profile's sample interval (a gap
narrower than the interval is missed) and treats the straightedge as
perfectly rigid and straight; the measuring wedge, the wheels of a rolling
device and transverse placement are not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_channel
from ..errors import InputError
from ..units import finite_or_none, units_map

#: Slopes closer than this are ties (rounding on a flat stretch). [m per sample]
_TIE = 1e-13

#: Positions processed at once (memory: chunk x window samples). [-]
_CHUNK = 4096


@dataclass(frozen=True)
class StraightedgeResult:
    """Deviation under a rolling straightedge at each position, and exceedances.

    Parameters
    ----------
    position : ndarray
        Centre of the straightedge at each placement. [m]
    deviation : ndarray
        Largest gap under it there (NaN where a dropout is under it). [m]
    support_left, support_right : ndarray
        Positions of the two high points it rests on. [m]
    gap_position : ndarray
        Position of the largest gap. [m]
    length : float
        Straightedge length used (a whole number of sample intervals). [m]
    threshold : float or None
        Deviation above which exceedances are listed. [m]
    exceedances : list of dict
        One per run of consecutive placements over the threshold:
        ``start_m``, ``end_m`` (centres), ``position_m`` (centre at the largest
        deviation), ``gap_position_m`` and ``deviation_mm``.
    channel : str
    notes : list of str
    """

    position: NDArray
    deviation: NDArray
    support_left: NDArray
    support_right: NDArray
    gap_position: NDArray
    length: float
    threshold: float | None
    exceedances: list[dict[str, Any]]
    channel: str = ""
    notes: list[str] = field(default_factory=list)

    @property
    def max_deviation(self) -> float:
        """Largest deviation over all placements (NaN if none is valid). [m]"""
        ok = np.isfinite(self.deviation)
        return float(np.max(self.deviation[ok])) if ok.any() else float("nan")

    def summary(self) -> dict[str, Any]:
        """Scalar results and the exceedances, keys ``<quantity>_<unit>``.

        Returns
        -------
        dict
            Scalar results; every number's unit is in its key.
        """
        ok = np.isfinite(self.deviation)
        i = int(np.nanargmax(np.where(ok, self.deviation, -np.inf))) if ok.any() else None
        return {
            "channel": self.channel,
            "straightedge_length_m": self.length,
            "threshold_mm": None if self.threshold is None else self.threshold * 1000.0,
            "n_positions": int(len(self.position)),
            "max_deviation_mm": None if i is None else float(self.deviation[i] * 1000.0),
            "max_deviation_position_m": None if i is None else float(self.position[i]),
            "n_exceedances": len(self.exceedances),
            "exceedances": list(self.exceedances),
            "notes": list(self.notes),
            "units": STRAIGHTEDGE_UNITS,
        }

    def to_dict(self) -> dict[str, Any]:
        """Summary plus deviation at every placement.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        out = self.summary()
        out["position_m"] = self.position.tolist()
        out["deviation_mm"] = [finite_or_none(v * 1000.0) for v in self.deviation]
        return out

    def to_frame(self) -> Any:
        """One row per placement: centre, deviation, supports and gap position.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        return pd.DataFrame({
            "channel": self.channel,
            "position_m": self.position,
            "deviation_mm": self.deviation * 1000.0,
            "support_left_m": self.support_left,
            "support_right_m": self.support_right,
            "gap_position_m": self.gap_position,
        })


#: Units of the keys of :meth:`StraightedgeResult.to_dict`.
STRAIGHTEDGE_UNITS = {**units_map(dict.fromkeys((
    "position_m", "deviation_mm", "straightedge_length_m", "threshold_mm", "max_deviation_mm",
), 0.0))}


def _supports(win: NDArray, c: int) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Supports (a, b), gap and gap index of windows ``win`` (rows) with centre column ``c``.

    Left candidates are columns 0..c, right ones c+1..m (m = last column).
    """
    rows, m1 = win.shape
    xs = np.arange(m1, dtype=float)
    left, right = xs[: c + 1], xs[c + 1:]
    r = np.arange(rows)
    a = np.argmax(win[:, : c + 1], axis=1)
    b = c + 1 + np.argmax(win[:, c + 1:], axis=1)
    for _ in range(4 * m1):  # each step is monotone; bounded by the number of samples
        # left support given b: the sample whose chord to b is least steep (the highest
        # chord at the centre, since b is right of it); then the right support given a:
        # the steepest chord from a (also right when a is the centre sample itself)
        zb = win[r, b]
        s_left = (zb[:, None] - win[:, : c + 1]) / (b[:, None] - left[None, :])
        # ties (a flat stretch it lies along): the outermost, so the whole contact is spanned
        a_new = np.argmax(s_left <= s_left.min(axis=1, keepdims=True) + _TIE, axis=1)
        za = win[r, a_new]
        s_right = (win[:, c + 1:] - za[:, None]) / (right[None, :] - a_new[:, None])
        tie = s_right >= s_right.max(axis=1, keepdims=True) - _TIE
        b_new = m1 - 1 - np.argmax(tie[:, ::-1], axis=1)
        if np.array_equal(a_new, a) and np.array_equal(b_new, b):
            break
        a, b = a_new, b_new
    za, zb = win[r, a], win[r, b]
    slope = (zb - za) / (b - a)
    line = za[:, None] + slope[:, None] * (xs[None, :] - a[:, None])
    gap = line - win
    between = (xs[None, :] >= a[:, None]) & (xs[None, :] <= b[:, None])
    gap = np.where(between, gap, -np.inf)
    k = np.argmax(gap, axis=1)
    return a, b, gap[r, k], k


def _runs(mask: NDArray) -> list[tuple[int, int]]:
    padded = np.concatenate([[False], mask, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    return [(int(s), int(e)) for s, e in zip(edges[0::2], edges[1::2], strict=True)]


def rolling_straightedge(
    elevation: ArrayLike,
    spacing: float,
    length: float = 3.0,
    *,
    threshold: float | None = None,
    step: float | None = None,
    start: float = 0.0,
    channel: str = "",
) -> StraightedgeResult:
    """Simulate a straightedge rolled along a profile: the largest gap under it at each place.

    Parameters
    ----------
    elevation : array_like
        Elevations at constant spacing; NaN marks a dropout (placements over one
        have NaN deviation). [m]
    spacing : float
        Sample interval. [m]
    length : float
        Straightedge length, e.g. 3 m or 10 ft = 3.048 m; rounded to a whole
        even number of sample intervals. [m]
    threshold : float, optional
        Deviation above which exceedances are listed (e.g. 3 mm, 1/8 in). [m]
    step : float, optional
        Distance between placements, rounded to whole samples [m]; default one
        sample (a rolling straightedge); half the length gives the
        "moved ahead one-half the length" procedure of a hand straightedge.
    start : float
        Distance of the first sample. [m]
    channel : str
        Name carried into the result.

    Returns
    -------
    StraightedgeResult
        See the module docstring for the definition and its source.

    Examples
    --------
    >>> import numpy as np
    >>> y = np.zeros(41)
    >>> y[20] = -0.005  # a 5 mm dip at 2.0 m
    >>> s = rolling_straightedge(y, 0.1, 3.0).summary()
    >>> s["n_positions"], s["max_deviation_mm"], s["max_deviation_position_m"]
    (11, 5.0, 1.5)
    """
    y, dx = one_channel(elevation, spacing)
    if not (np.isfinite(length) and length > 0):
        raise InputError(f"length={length!r}: expected a straightedge length > 0 m")
    half = int(round(length / (2.0 * dx)))
    if half < 1:
        raise InputError(f"length={length!r} m: shorter than two sample intervals "
                         f"({2 * dx:g} m); expected a longer straightedge or a finer profile")
    m = 2 * half
    if m > len(y) - 1:
        raise InputError(f"length={length!r} m: longer than the profile "
                         f"({max(len(y) - 1, 0) * dx:.3g} m)")
    if threshold is not None and not (np.isfinite(threshold) and threshold >= 0):
        raise InputError(f"threshold={threshold!r}: expected a deviation >= 0 m")
    k_step = 1 if step is None else int(round(step / dx))
    if step is not None and not (np.isfinite(step) and k_step >= 1):
        raise InputError(f"step={step!r}: expected a distance of at least one sample "
                         f"interval ({dx:g} m)")
    notes = []
    if abs(m * dx - length) > 1e-9 * max(length, 1.0):
        notes.append(f"straightedge length {m * dx:.4g} m: {length:.4g} m rounded to "
                     f"{m} sample intervals")
    starts = np.arange(0, len(y) - m, k_step)
    dev = np.full(len(starts), np.nan)
    sup_a = np.full(len(starts), np.nan)
    sup_b = np.full(len(starts), np.nan)
    gap_at = np.full(len(starts), np.nan)
    from numpy.lib.stride_tricks import sliding_window_view

    windows = sliding_window_view(y, m + 1)
    for lo in range(0, len(starts), _CHUNK):
        idx = starts[lo: lo + _CHUNK]
        win = windows[idx]
        ok = np.isfinite(win).all(axis=1)
        if not ok.any():
            continue
        a, b, gap, k = _supports(np.ascontiguousarray(win[ok]), half)
        sl = np.flatnonzero(ok) + lo
        dev[sl] = np.maximum(gap, 0.0)  # rounding of a flat profile never gives < 0
        sup_a[sl] = start + (idx[ok] + a) * dx
        sup_b[sl] = start + (idx[ok] + b) * dx
        gap_at[sl] = start + (idx[ok] + k) * dx
    position = start + (starts + half) * dx
    if np.isnan(dev).any():
        notes.append(f"{int(np.isnan(dev).sum())} placement(s) over dropouts: deviation n/a")
    exceed: list[dict[str, Any]] = []
    if threshold is not None:
        over = np.where(np.isfinite(dev), dev, -np.inf) > threshold
        for s, e in _runs(over):
            j = s + int(np.argmax(dev[s:e]))
            exceed.append({
                "start_m": float(position[s]), "end_m": float(position[e - 1]),
                "position_m": float(position[j]), "gap_position_m": float(gap_at[j]),
                "deviation_mm": float(dev[j] * 1000.0),
            })
    return StraightedgeResult(position=position, deviation=dev, support_left=sup_a,
                              support_right=sup_b, gap_position=gap_at, length=m * dx,
                              threshold=threshold, exceedances=exceed, channel=channel,
                              notes=notes)


__all__ = ["STRAIGHTEDGE_UNITS", "StraightedgeResult", "rolling_straightedge"]
