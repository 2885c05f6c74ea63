"""Roughness and ride quality of measured profiles.

What is computed, and from which source
---------------------------------------
* **IRI** of any channel, exactly as the ASTM E1926 reference program (see
  :mod:`jointride.standards.e1926`: 250 mm moving average, Golden Car at 80 km/h by its
  exact state-transition matrix, start from the 11 m slope, mean ``|z1 - z3|``),
  at any sample interval. [m/km]
* **MRI** -- mean of the left and right wheel-path IRI; **HRI** -- the half-car
  index, the IRI of the point-by-point average of the left and right profiles
  (Sayers 1989, TRR 1215; Sayers & Karamihas 1998, *The Little Book of
  Profiling*, "half-car roughness index").
* **Fixed-interval segments**: the filter runs once, continuously, over the
  whole profile (initialised per E1926 clause 8.4 at the start only) and the
  rectified suspension rate is averaged within each segment -- not the IRI of
  each cut-out piece, which would re-initialise the filter at every boundary.
  Sources: ProVAL's ride-quality / Smoothness Assurance inputs offer "Fixed
  Interval", "Long Continuous" and "Short Continuous" reports with a segment
  length (528 ft, i.e. 0.1 mi, and 25 ft in the User's Guide example); the
  FHWA smoothness specification (HMA Section 401.16, summarised at
  smoothpavements.com) uses fixed-interval IRI reports of 0.1 mi, and Iowa DOT
  specification 2317 reports MRI per 0.1 mi segment with *partial* segments
  prorated.  Sayers & Barrs (1990, TRR 1260, "Profiles of roughness") obtain
  a roughness profile by averaging the rectified output of one filter run.
  The public ProVAL documents reached do not state whether its fixed-interval
  report restarts the filter per segment; the continuous run used here is the
  specified convention of this package.
* **Continuous IRI** (a roughness profile): the mean rectified rate over a
  sliding window (default 7.62 m = 25 ft, the "short continuous" base length
  used by FHWA's localized-roughness specification and ProVAL's Smoothness
  Assurance module), computed from the cumulative sum of ``|rate|``; stretches
  above a threshold are **localized-roughness spots** (FHWA HMA spec 401.16:
  "localized roughness ... continuous IRI with a base length of 25 feet";
  Iowa DOT 2317: "Area of Localized Roughness ... continuous MRI computed
  over a 25-foot distance").

Ride Number (ASTM E1489) is *not* implemented: its filter constants and the
RN transform could not be confirmed from a public source.

Units: SI inside (m, s; IRI m/km).  Dropouts: see :mod:`jointride.profiles.dropouts`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import as_elevation, check_non_negative, check_spacing, real_number
from ..errors import InputError
from ..model.vehicle import QuarterCar
from ..standards import e1926
from ..standards.e1926 import (
    IRI_SPEED,
    base_samples,
    transition_matrices,
)
from ..units import (
    FT,
    MI,
)
from ..units import finite_or_none as _num
from .dropouts import _run_abs_rates, abs_rates, fill_dropouts

#: Default continuous-IRI window: 25 ft, FHWA localized roughness / ProVAL SAM. [m]
CONTINUOUS_WINDOW = 25 * FT
#: Default segment length of a fixed-interval report: 0.1 mi. [m]
SEGMENT_LENGTH_US = 0.1 * MI

# --------------------------------------------------------------------------- whole channel


#: Whole-path IRI policy of a channel with dropouts (see :func:`channel_iri`).
POLICY_VALID_LENGTH = (
    "valid length: mean rectified slope over the intervals computable between dropouts; "
    "the filter restarts per E1926 clause 8.4 (11 m slope) after each dropout"
)
#: Policy of a channel without dropouts (or with every dropout filled).
POLICY_WHOLE_LENGTH = "whole length (ASTM E1926)"
#: Policy with interior dropouts filled by ``fill="linear"``.
POLICY_FILLED = "whole length after filling dropouts linearly (fill='linear')"


@dataclass
class ChannelIRI:
    """IRI of one channel over its whole length, or over its valid length.

    Parameters
    ----------
    channel : str
    iri : float
        ASTM E1926 IRI over the valid length (see ``policy``); NaN only if no
        interval could be computed. [m/km]
    valid : bool
        True when ``iri`` is a number.
    reason : str
        Why not valid, ``""`` if valid.
    iri_excluding_dropouts : float
        Mean rectified rate over the intervals that could be computed (filter
        restarted after each dropout); the same number as ``iri``, kept under
        its older name. [m/km]
    length : float
        Profile length (n - 1) dx. [m]
    n_dropout : int
        NaN samples before any fill. [-]
    n_filled : int
        Samples filled by ``fill="linear"``. [-]
    coverage : float
        Fraction of the E1926 intervals (the ``n - k`` intervals that have a
        250 mm slope) whose rectified rate could be computed: 1 without
        dropouts. [-]
    policy : str
        How the whole-path value was obtained: :data:`POLICY_WHOLE_LENGTH`,
        :data:`POLICY_VALID_LENGTH` or :data:`POLICY_FILLED`.
    init : str
        E1926 start option used (:func:`jointride.standards.e1926.initial_state`).
    spacing : float
        Sample interval, for the valid length. [m]
    """

    channel: str
    iri: float
    valid: bool
    reason: str
    iri_excluding_dropouts: float
    length: float
    n_dropout: int
    n_filled: int
    coverage: float = 1.0
    policy: str = POLICY_WHOLE_LENGTH
    init: str = "e1926"
    spacing: float = math.nan

    @property
    def valid_length(self) -> float:
        """Length over which the IRI was averaged: coverage x (n - k) dx. [m]"""
        if not math.isfinite(self.spacing):
            return math.nan
        k = base_samples(self.spacing)
        n_int = round(self.length / self.spacing) + 1 - k
        return self.coverage * n_int * self.spacing

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the result.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "iri_m_per_km": _num(self.iri),
            "valid": self.valid,
            "reason": self.reason,
            "iri_excluding_dropouts_m_per_km": _num(self.iri_excluding_dropouts),
            "length_m": self.length,
            "valid_length_m": _num(self.valid_length),
            "coverage_fraction": float(self.coverage),
            "policy": self.policy,
            "init": self.init,
            "n_dropout": self.n_dropout,
            "n_filled": self.n_filled,
        }

    def to_frame(self) -> Any:
        """The result as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        return pd.DataFrame([self.to_dict()])


def channel_iri(
    elevation: ArrayLike,
    spacing: float,
    *,
    channel: str = "",
    fill: str | None = None,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
    init: str = "e1926",
) -> ChannelIRI:
    """IRI of one channel (ASTM E1926), dropout-aware. [m/km]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    channel : str
        Name carried into the result.
    fill : {None, "linear"}
        Explicit dropout fill; default none.
    vehicle : str or QuarterCar
        IRI vehicle, the Golden Car by default.
    speed : float
        Simulated speed, 80 km/h for IRI. [m/s]
    init : {"e1926", "reference-program"}
        Start slope, see :func:`jointride.standards.e1926.initial_state`.

    Returns
    -------
    ChannelIRI
        Without dropouts exactly :func:`jointride.standards.e1926.iri`.  With dropouts
        (after any fill) the IRI over the valid length: the filter runs on each
        run of finite samples, restarted per E1926 clause 8.4 after every
        dropout, and the rectified slope is averaged over the intervals it
        could compute; ``coverage`` gives their fraction of the intervals
        and ``policy`` says so.  NaN only if nothing could be computed.
    """
    dx = check_spacing(spacing)
    e1926._check_init(init)
    y0 = as_elevation(elevation)
    n_drop = int(np.count_nonzero(~np.isfinite(y0)))
    if n_drop == 0:  # the common case: one kernel pass, no per-interval array
        value = e1926.iri(y0, dx, vehicle, speed, init=init)
        return ChannelIRI(channel=channel, iri=value, valid=True, reason="",
                          iri_excluding_dropouts=value, length=(len(y0) - 1) * dx,
                          n_dropout=0, n_filled=0, init=init, spacing=dx)
    y, filled = fill_dropouts(y0, fill)
    rates = abs_rates(y, dx, vehicle, speed, init=init)
    ok = np.isfinite(rates)
    coverage = float(ok.mean()) if len(ok) else 0.0
    partial = float(1000.0 * rates[ok].mean()) if ok.any() else math.nan
    remaining = int(np.count_nonzero(~np.isfinite(y)))
    if remaining == 0:
        policy = POLICY_FILLED
    else:
        policy = POLICY_VALID_LENGTH
    valid = bool(ok.any())
    reason = "" if valid else (
        f"{remaining} dropout sample(s) (NaN) leave no run long enough for one 250 mm "
        "base plus one interval"
    )
    return ChannelIRI(
        channel=channel,
        iri=partial,
        valid=valid,
        reason=reason,
        iri_excluding_dropouts=partial,
        length=(len(y) - 1) * dx,
        n_dropout=n_drop,
        n_filled=int(filled.sum()),
        coverage=coverage,
        policy=policy,
        init=init,
        spacing=dx,
    )


# --------------------------------------------------------------------------- segments


@dataclass
class SegmentIRI:
    """Fixed-interval IRI report of one channel (or MRI/HRI).

    Segment ``j`` spans intervals ``b[j] .. b[j+1]-1`` of the profile with
    ``b[j] = round(j L / dx)``: its boundaries are the samples nearest to
    multiples of the segment length ``L`` from the first sample.

    Parameters
    ----------
    channel : str
    segment_length : float
        Nominal segment length L. [m]
    start, end : ndarray
        Segment boundaries (profile distance, incl. ``Profile.start``). [m]
    length : ndarray
        ``end - start``. [m]
    partial : ndarray of bool
        Last segment shorter than nominal (by more than half an interval).
    n_intervals : ndarray of int
        Suspension rates averaged in the segment; the last segment lacks the
        final ``k - 1`` intervals of the profile, which have no full 250 mm base
        (as in E1926, whose IRI also averages ``n - k`` rates). [-]
    iri : ndarray
        Mean ``|z1 - z3|`` over the segment, filter run continuously. [m/km]
    valid : ndarray of bool
    reason : list of str
    n_filled : ndarray of int
        Filled samples inside the segment. [-]
    """

    channel: str
    segment_length: float
    start: NDArray
    end: NDArray
    length: NDArray
    partial: NDArray
    n_intervals: NDArray
    iri: NDArray
    valid: NDArray
    reason: list[str]
    n_filled: NDArray

    def __len__(self) -> int:
        return len(self.iri)

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the result.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "segment_length_m": self.segment_length,
            "segments": [
                {
                    "segment": j,
                    "start_m": float(self.start[j]),
                    "end_m": float(self.end[j]),
                    "length_m": float(self.length[j]),
                    "partial": bool(self.partial[j]),
                    "n_intervals": int(self.n_intervals[j]),
                    "iri_m_per_km": _num(self.iri[j]),
                    "valid": bool(self.valid[j]),
                    "reason": self.reason[j],
                    "n_filled": int(self.n_filled[j]),
                }
                for j in range(len(self))
            ],
        }

    def to_frame(self) -> Any:
        """One row per segment; columns carry units (``_m``, ``_m_per_km``).

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        return segments_table([self])


def segments_table(results: list[SegmentIRI]) -> Any:
    """Segment tables of several channels stacked into one frame (long form).

    One row per segment and channel, in the order given; columns as
    :meth:`SegmentIRI.to_frame`. Built from concatenated columns: one frame, not one
    per channel and a concat.

    Parameters
    ----------
    results : list of SegmentIRI
        The channels' segment results (at least one).

    Returns
    -------
    pandas.DataFrame
        Columns ``channel``, ``segment``, ``start_m``, ``end_m``, ``length_m``,
        ``partial``, ``n_intervals``, ``iri_m_per_km`` [m/km], ``valid``, ``reason``,
        ``n_filled``.

    Examples
    --------
    >>> import numpy as np
    >>> y = 1e-3 * np.sin(np.arange(4001) * 0.025)
    >>> a = segment_iri(y, 0.025, 50.0, channel="left")
    >>> list(segments_table([a, a])["channel"].unique())
    ['left']
    >>> len(segments_table([a, a])) == 2 * len(a)
    True
    """
    import pandas as pd

    return pd.DataFrame({
        "channel": [s.channel for s in results for _ in range(len(s))],
        "segment": np.concatenate([np.arange(len(s)) for s in results]),
        "start_m": np.concatenate([s.start for s in results]),
        "end_m": np.concatenate([s.end for s in results]),
        "length_m": np.concatenate([s.length for s in results]),
        "partial": np.concatenate([s.partial for s in results]),
        "n_intervals": np.concatenate([s.n_intervals for s in results]),
        "iri_m_per_km": np.concatenate([s.iri for s in results]),
        "valid": np.concatenate([s.valid for s in results]),
        "reason": [r for s in results for r in s.reason],
        "n_filled": np.concatenate([s.n_filled for s in results]),
    })


def _check_length(value: float, field: str, spacing: float | None = None) -> float:
    """A positive length [m]; with ``spacing``, at least the 250 mm base plus one interval."""
    v = real_number(value, field, "m")  # booleans, text and arrays refused
    if v <= 0:
        raise InputError(f"{field}={value!r}: expected a length > 0 m")
    if spacing is not None:
        shortest = base_samples(spacing) * spacing + spacing
        if v < shortest * (1 - 1e-9):
            raise InputError(
                f"{field}={v!r} m: expected at least the 250 mm moving-average base plus one "
                f"sample interval ({shortest:.6g} m at {spacing:.6g} m spacing)"
            )
    return v


def _segment_bounds(n_intervals: int, dx: float, seg_len: float) -> tuple[NDArray, NDArray]:
    """Boundaries (interval indices) and nominal interval counts of each segment."""
    per = seg_len / dx
    nseg = max(1, int(math.ceil(n_intervals / per - 1e-9)))
    j = np.arange(nseg + 1)
    nominal_bounds = np.floor(j * per + 0.5).astype(np.int64)
    bounds = np.minimum(nominal_bounds, n_intervals)
    # drop empty tail segments created by rounding
    keep = np.concatenate(([True], np.diff(bounds) > 0))
    bounds = bounds[keep]
    nominal = np.diff(nominal_bounds)[: len(bounds) - 1]
    return bounds, nominal


def _segment_table(
    rates: NDArray,
    y: NDArray,
    filled: NDArray,
    dx: float,
    start: float,
    seg_len: float,
    channel: str,
    fast_sums: NDArray | None = None,
) -> SegmentIRI:
    n = len(y)
    nr = len(rates)
    bounds, nominal = _segment_bounds(n - 1, dx, seg_len)
    a, e = bounds[:-1], bounds[1:]
    ra, re_ = np.minimum(a, nr), np.minimum(e, nr)
    counts = re_ - ra
    if fast_sums is not None:
        sums = np.zeros(len(a))
        sums[: min(len(a), len(fast_sums))] = fast_sums[: len(a)]
        nan_rates = np.zeros(len(a), dtype=np.int64)
    else:
        bad = ~np.isfinite(rates)
        csum = np.concatenate(([0.0], np.cumsum(np.where(bad, 0.0, rates))))
        cbad = np.concatenate(([0], np.cumsum(bad)))
        sums = csum[re_] - csum[ra]
        nan_rates = cbad[re_] - cbad[ra]
    # samples a .. e inclusive; the cumulative counts only where there is anything to count
    bad_y = ~np.isfinite(y)
    if bad_y.any():
        nan_samples = np.concatenate(([0], np.cumsum(bad_y)))
        seg_nan = nan_samples[e + 1] - nan_samples[a]
    else:
        seg_nan = np.zeros(len(a), dtype=np.int64)
    if filled.any():
        cfill = np.concatenate(([0], np.cumsum(filled)))
        seg_filled = cfill[e + 1] - cfill[a]
    else:
        seg_filled = np.zeros(len(a), dtype=np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        iri = np.where(counts > 0, 1000.0 * sums / np.maximum(counts, 1), np.nan)
    valid = np.ones(len(a), dtype=bool)
    reasons = [""] * len(a)
    for j in range(len(a)):
        if seg_nan[j] > 0:
            valid[j] = False
            reasons[j] = f"dropout: {int(seg_nan[j])} NaN sample(s) in the segment"
        elif nan_rates[j] > 0:
            valid[j] = False
            reasons[j] = (
                "dropout within the 250 mm base at the segment end, or filter restart run too short"
            )
        elif counts[j] == 0:
            valid[j] = False
            reasons[j] = "segment shorter than the 250 mm moving-average base"
    iri = np.where(valid, iri, np.nan)
    length = (e - a) * dx
    partial = (e - a) < nominal - 0.5
    partial[:-1] = False
    return SegmentIRI(
        channel=channel,
        segment_length=seg_len,
        start=start + a * dx,
        end=start + e * dx,
        length=length,
        partial=partial,
        n_intervals=counts.astype(np.int64),
        iri=iri,
        valid=valid,
        reason=reasons,
        n_filled=seg_filled.astype(np.int64),
    )


def segment_iri(
    elevation: ArrayLike,
    spacing: float,
    segment_length: float,
    *,
    start: float = 0.0,
    channel: str = "",
    fill: str | None = None,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
) -> SegmentIRI:
    """Fixed-interval IRI: filter run over the whole profile, ``|rate|`` averaged per segment.

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN = dropout. [m]
    spacing : float
        Sample interval. [m]
    segment_length : float
        Nominal segment length, e.g. 100 m or 0.1 mi = 160.9344 m. [m]
    start : float
        Distance of the first sample. [m]
    channel : str
        Channel name carried into the result.
    fill : {None, "linear"}
        Explicit dropout fill (see module notes).
    vehicle : str or QuarterCar
        Reference vehicle; default the Golden Car (ASTM E1926).
    speed : float
        Simulated speed; default 80 km/h. [m/s]

    Notes
    -----
    The filter is initialised once, at the start of the profile (ASTM E1926
    clause 8.4), and after each dropout; it is *not* restarted at segment
    boundaries (fixed-interval report; see module notes on ProVAL).  The IRI
    of a single segment spanning the whole profile equals
    :func:`jointride.standards.e1926.iri`.  The last segment, if shorter than nominal,
    has ``partial=True`` and its own ``length``.

    Returns
    -------
    SegmentIRI
        One row per segment: distances [m], IRI [m/km], coverage.

    Examples
    --------
    >>> import numpy as np
    >>> segment_iri(np.zeros(4001), 0.025, 50.0).iri.tolist()
    [0.0, 0.0]
    """
    dx = check_spacing(spacing)
    seg_len = _check_length(segment_length, "segment_length", dx)
    y0 = as_elevation(elevation)
    if y0.ndim != 1:
        raise InputError(f"elevation: expected a 1-D array, got shape {y0.shape}")
    y, filled = fill_dropouts(y0, fill)
    per = seg_len / dx
    block = int(round(per))
    k = base_samples(dx)
    if (
        np.all(np.isfinite(y))
        and len(y) >= k + 2
        and block >= 1
        and abs(per - block) < 1e-9 * max(1.0, per)
    ):
        # Whole profile is one run and segments are whole blocks: the kernel's block sums.
        st, pr = transition_matrices(dx, vehicle, speed)
        sums = _run_abs_rates(y, dx, st, pr, block, vehicle)
        rates = np.empty(len(y) - k)  # only the length is used on this path
        return _segment_table(rates, y, filled, dx, float(start), seg_len, channel, sums)
    rates = abs_rates(y, dx, vehicle, speed)
    return _segment_table(rates, y, filled, dx, float(start), seg_len, channel)


# --------------------------------------------------------------------------- continuous IRI


@dataclass
class ContinuousIRI:
    """Continuous (sliding-window) IRI of one channel.

    Window ``i`` covers intervals ``i .. i+m-1`` (``m = round(window/dx)``),
    i.e. profile distance ``[start + i dx, start + (i+m) dx]``; its value is
    reported at the window centre.

    Parameters
    ----------
    channel : str
    window : float
        Window (base) length actually used, ``m dx``. [m]
    spacing : float
        Step between values = sample interval. [m]
    distance : ndarray
        Window centres. [m]
    iri : ndarray
        Mean ``|z1 - z3|`` over the window; NaN where the window needs a rate
        that could not be computed (dropout). [m/km]
    """

    channel: str
    window: float
    spacing: float
    distance: NDArray
    iri: NDArray

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the result.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "window_m": self.window,
            "spacing_m": self.spacing,
            "distance_m": self.distance.tolist(),
            "iri_m_per_km": [_num(v) for v in self.iri],
        }

    def to_frame(self) -> Any:
        """The result as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        return pd.DataFrame(
            {"channel": self.channel, "distance_m": self.distance, "iri_m_per_km": self.iri}
        )


def _continuous_from_rates(
    rates: NDArray, dx: float, window: float, start: float, channel: str
) -> ContinuousIRI:
    m = max(1, int(math.floor(window / dx + 0.5)))
    nr = len(rates)
    if nr < m:
        raise InputError(
            f"window={window!r}: longer than the {nr * dx:g} m of profile with "
            "computed suspension rates"
        )
    bad = ~np.isfinite(rates)
    any_bad = bool(bad.any())
    csum = np.empty(nr + 1)
    csum[0] = 0.0
    np.cumsum(np.where(bad, 0.0, rates) if any_bad else rates, out=csum[1:])
    iri = csum[m:] - csum[:-m]  # window sums, by slices (no index arrays)
    iri *= 1000.0 / m
    if any_bad:
        cbad = np.concatenate(([0], np.cumsum(bad)))
        iri[(cbad[m:] - cbad[:-m]) > 0] = np.nan
    # Guard tiny negative round-off from the cumulative difference (NaN stays NaN; the
    # window sums of a non-decreasing cumulative sum are never -inf).
    np.maximum(iri, 0.0, out=iri)
    # window centres start + (i + m/2) dx, the operations in that order, in place
    distance = np.arange(nr - m + 1, dtype=float)
    distance += 0.5 * m
    distance *= dx
    distance += start
    return ContinuousIRI(channel=channel, window=m * dx, spacing=dx, distance=distance,
                         iri=iri)


def continuous_iri(
    elevation: ArrayLike,
    spacing: float,
    window: float = CONTINUOUS_WINDOW,
    *,
    start: float = 0.0,
    channel: str = "",
    fill: str | None = None,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
) -> ContinuousIRI:
    """Continuous IRI: sliding-window mean of ``|z1 - z3|`` with the filter run once. [m/km]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN = dropout. [m]
    spacing : float
        Sample interval. [m]
    window : float
        Base length; default 7.62 m = 25 ft (FHWA localized roughness, ProVAL
        Smoothness Assurance "short continuous"). Rounded to whole intervals. [m]
    start : float
        Distance of the first sample. [m]
    channel : str
        Channel name carried into the result.
    fill : {None, "linear"}
        Explicit dropout fill (see module notes).
    vehicle : str or QuarterCar
        Reference vehicle; default the Golden Car (ASTM E1926).
    speed : float
        Simulated speed; default 80 km/h. [m/s]

    Returns
    -------
    ContinuousIRI
        Window centres [m] and the IRI of each window [m/km].

    Notes
    -----
    Computed from the cumulative sum of the rectified rate (one pass of the
    E1926 filter, restarted only after dropouts), so window ``i`` equals the
    brute-force mean of the reference rates ``i .. i+m-1``.
    """
    return _continuous_and_rates(elevation, spacing, window, start, channel, fill, vehicle,
                                 speed)[0]


def _continuous_and_rates(
    elevation: ArrayLike, spacing: float, window: float, start: float, channel: str,
    fill: str | None, vehicle: str | QuarterCar, speed: float = IRI_SPEED,
) -> tuple[ContinuousIRI, NDArray]:
    """:func:`continuous_iri` and the rectified rates it was computed from. [m/km], [m/m]

    The roughness report reuses the rates for the continuous MRI (one E1926 pass per
    wheel path, not two).
    """
    dx = check_spacing(spacing)
    w = _check_length(window, "window", dx)
    y, _ = fill_dropouts(elevation, fill)  # checked there (as_elevation)
    rates = abs_rates(y, dx, vehicle, speed)
    return _continuous_from_rates(rates, dx, w, float(start), channel), rates


@dataclass
class RoughSpots:
    """Localized-roughness spots: stretches where the continuous IRI exceeds a threshold.

    A spot made of windows ``i0 .. i1`` (all above threshold) runs from half an
    interval before the centre of window ``i0`` to half an interval after the
    centre of window ``i1``, so ``length = (i1 - i0 + 1) dx`` is the length of
    profile whose continuous IRI exceeds the threshold (the quantity FHWA's
    specification and ProVAL SAM sum as "length of localized roughness").

    Parameters
    ----------
    channel : str
    threshold : float  [m/km]
    window : float  [m]
    start, end, length : ndarray  [m]
    peak : ndarray
        Highest continuous IRI in the spot. [m/km]
    peak_at : ndarray
        Window centre of the peak. [m]
    """

    channel: str
    threshold: float
    window: float
    start: NDArray
    end: NDArray
    length: NDArray
    peak: NDArray
    peak_at: NDArray

    def __len__(self) -> int:
        return len(self.start)

    @property
    def total_length(self) -> float:
        """Sum of spot lengths. [m]"""
        return float(np.sum(self.length))

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the result.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "threshold_m_per_km": self.threshold,
            "window_m": self.window,
            "total_length_m": self.total_length,
            "spots": [
                {
                    "start_m": float(self.start[j]),
                    "end_m": float(self.end[j]),
                    "length_m": float(self.length[j]),
                    "peak_iri_m_per_km": float(self.peak[j]),
                    "peak_at_m": float(self.peak_at[j]),
                }
                for j in range(len(self))
            ],
        }

    def to_frame(self) -> Any:
        """The result as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        return pd.DataFrame(
            {
                "channel": [self.channel] * len(self),
                "start_m": self.start,
                "end_m": self.end,
                "length_m": self.length,
                "peak_iri_m_per_km": self.peak,
                "peak_at_m": self.peak_at,
            }
        )


def localized_roughness(cont: ContinuousIRI, threshold: float) -> RoughSpots:
    """Contiguous stretches of continuous IRI strictly above ``threshold`` [m/km].

    NaN (dropout) windows are never above threshold and split spots.

    Parameters
    ----------
    cont : ContinuousIRI
        From :func:`continuous_iri`.
    threshold : float
        IRI limit, >= 0. [m/km]

    Returns
    -------
    RoughSpots
        Start, end, length [m] and peak IRI [m/km] of each spot.

    Examples
    --------
    >>> import numpy as np
    >>> cont = continuous_iri(np.zeros(401), 0.25, 7.5)
    >>> len(localized_roughness(cont, 1.0).start)
    0
    """
    thr = check_non_negative(threshold, "threshold", "m/km")
    with np.errstate(invalid="ignore"):
        above = np.nan_to_num(cont.iri, nan=-np.inf) > thr
    edges = np.diff(np.concatenate(([0], above.astype(np.int8), [0])))
    i0 = np.flatnonzero(edges == 1)
    i1 = np.flatnonzero(edges == -1) - 1
    dx = cont.spacing
    peaks = np.array([cont.iri[a : b + 1].max() for a, b in zip(i0, i1, strict=True)])
    where = np.array(
        [
            cont.distance[a + int(np.argmax(cont.iri[a : b + 1]))]
            for a, b in zip(i0, i1, strict=True)
        ]
    )
    return RoughSpots(
        channel=cont.channel,
        threshold=thr,
        window=cont.window,
        start=cont.distance[i0] - 0.5 * dx if len(i0) else np.empty(0),
        end=cont.distance[i1] + 0.5 * dx if len(i1) else np.empty(0),
        length=(i1 - i0 + 1) * dx if len(i0) else np.empty(0),
        peak=peaks if len(i0) else np.empty(0),
        peak_at=where if len(i0) else np.empty(0),
    )


