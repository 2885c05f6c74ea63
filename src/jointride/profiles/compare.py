"""Repeat runs and profiler certification: cross-correlation of IRI-filtered profiles.

Method (Karamihas & Gillespie 2002; Karamihas 2004)
---------------------------------------------------
Two measurements of the same wheel path are compared after both are passed
through the same filter, here the IRI filter: the 250 mm moving average and the
Golden Car at 80 km/h (ASTM E1926 clauses 8.2-8.4), whose output is the
*signed* suspension rate ``z1 - z3`` [m/m] -- the signal whose rectified mean
is the IRI.  The filtered signals are compared, not the elevations, because
elevation is dominated by long wavelengths that hardly affect IRI while the
features that matter for ride are short (Karamihas & Gillespie 2002, abstract).

The runs are aligned by the lag that maximises the agreement, searched within
``+- max_offset`` (a documented option, default :data:`DEFAULT_MAX_OFFSET`),
counted in samples from each run's first sample: the runs' start distances
(``Profile.start``) are not used, so two identical runs whose files start at 0 m
and at 1 m align at lag 0. The agreement at that lag is rated by

.. math::

    \\rho = \\frac{\\sum_i (p_i - \\bar p)(q_i - \\bar q)}
                {\\max\\left(\\sum_i (p_i - \\bar p)^2, \\sum_i (q_i - \\bar q)^2\\right)}
          = r_{pq}\\,\\frac{\\min(\\sigma_p, \\sigma_q)}{\\max(\\sigma_p, \\sigma_q)},

the ordinary correlation coefficient ``r`` multiplied by the ratio of the
smaller to the larger standard deviation, so that a difference in amplitude is
penalised as well as a difference in shape (a copy scaled by ``c`` scores
``min(c, 1/c)``, where ``r`` alone would give 1).  This is, to the project's
knowledge, the rating of Karamihas (2004) and of ProVAL's cross-correlation
module; the report reached (Karamihas & Gillespie, UMTRI, July 2002,
"Development of Cross Correlation for Objective Comparison of Profiles") was
read only in part and its equation not seen: docs/analyses/compare.md lists what
was and was not confirmed.

Repeatability is the mean of the scores of all pairs of repeat runs; accuracy
is the mean of the scores of each run against a reference run (both as
AASHTO R 56 uses them for inertial profiler certification).  Pass thresholds
are options with no default: the values commonly quoted for R 56 could not be
confirmed from the text of the standard (see the docs page).

A distance-measuring error stretches one run against the other: the best lag
then drifts along the section.  :func:`distance_scale` finds the lag in
windows along the section and fits a straight line; its slope is the relative
distance error ``s - 1``.

Units: SI inside (m; IRI m/km; rates m/m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import as_elevation, check_spacing, real_number
from ..errors import InputError
from ..standards import e1926
from ..units import finite_or_none, key_unit, to_us, units_map, us_key
from .dropouts import fill_dropouts

#: Default maximum offset searched when aligning two runs (project choice: several
#: profiler trigger errors of about 1 m; not a value from a standard). [m]
DEFAULT_MAX_OFFSET = 5.0
#: Default window of the lag-drift fit of :func:`distance_scale`. [m]
DEFAULT_SCALE_WINDOW = 50.0
#: Filters offered by :func:`filtered`.
FILTERS = ("iri",)

UNITS = {**units_map(dict.fromkeys((
    "lag_m", "correlation", "iri_m_per_km", "spacing_m", "length_m", "max_offset_m",
    "distance_scale", "scale_error_percent",
), 0.0)), "correlation": "-"}


# --------------------------------------------------------------------------- filtering


def _check_filter(name: str) -> str:
    if name not in FILTERS:
        raise InputError(f"filter={name!r}: expected one of {', '.join(map(repr, FILTERS))}")
    return name


def suspension_rate(
    elevation: ArrayLike,
    spacing: float,
    *,
    vehicle: str = "golden-car",
    speed: float = e1926.IRI_SPEED,
    init: str = "e1926",
) -> NDArray:
    """Signed IRI-filter output ``z1 - z3`` of every interval, exactly (ASTM E1926). [m/m]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile, finite values (fill dropouts first). [m]
    spacing : float
        Sample interval. [m]
    vehicle : str
        Quarter car, the Golden Car by default (ASTM E1926 clause 7).
    speed : float
        Simulated speed, 80 km/h for IRI. [m/s]
    init : {"e1926", "reference-program"}
        Start slope, :func:`jointride.standards.e1926.initial_state`.

    Returns
    -------
    ndarray (n - k,)
        ``z1 - z3`` after interval ``i`` (the 250 mm slope of clause 8.2 held over
        the interval, the exact state transition of clause 8.3, the 11 m start of
        clause 8.4); its mean absolute value times 1000 is the IRI. [m/m]
    """
    from ..standards.e1926 import linear_states as _linear_states

    y, dx = e1926.check_profile(elevation, spacing)
    st, pr = e1926.transition_matrices(dx, vehicle, speed)
    z0 = e1926.initial_state(y, dx, vehicle, init)
    slope = e1926.profile_slope(y, dx)
    xs = _linear_states(st, pr.reshape(4, 1), slope.reshape(-1, 1), z0)
    return np.asarray(xs[:, 0] - xs[:, 2])


def filtered(elevation: ArrayLike, spacing: float, filter: str = "iri") -> NDArray:
    """A profile passed through the comparison filter. [m/m]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile, finite values. [m]
    spacing : float
        Sample interval. [m]
    filter : {"iri"}
        ``"iri"``: the signed suspension rate of :func:`suspension_rate`.

    Returns
    -------
    ndarray
        Filtered signal, one value per interval. [m/m]
    """
    _check_filter(filter)
    return suspension_rate(elevation, spacing)


def resample(elevation: ArrayLike, spacing: float, new_spacing: float) -> NDArray:
    """A profile linearly interpolated to another sample interval. [m]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile, finite values. [m]
    spacing : float
        Its sample interval. [m]
    new_spacing : float
        Interval wanted. [m]

    Returns
    -------
    ndarray
        Elevations at ``0, h, 2h, ...`` up to the profile's length. [m]

    Notes
    -----
    No anti-alias filter is applied when the interval grows; the 250 mm moving
    average of the IRI filter (ASTM E1926 clause 8.2) smooths what follows.

    Examples
    --------
    >>> import numpy as np
    >>> resample(np.arange(5.0), 1.0, 0.5).tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
    """
    y = as_elevation(elevation)
    dx = check_spacing(spacing)
    h = check_spacing(new_spacing, "new_spacing")
    if h == dx:
        return y.copy()
    length = (len(y) - 1) * dx
    from ..budget import check_resample

    check_resample(length, h, 1, field="new_spacing")  # before the grid is allocated
    n = int(math.floor(length / h + 1e-9)) + 1
    return np.interp(np.arange(n) * h, np.arange(len(y)) * dx, y)


# --------------------------------------------------------------------------- correlation


def correlation_score(p: ArrayLike, q: ArrayLike) -> float:
    """Karamihas' agreement rating of two aligned, equally long signals. [-]

    Parameters
    ----------
    p, q : array_like, 1-D
        Filtered signals of the same length (any unit, the same for both).

    Returns
    -------
    float
        ``sum((p - mean p)(q - mean q)) / max(sum (p - mean p)^2, sum (q - mean q)^2)``:
        the correlation coefficient times ``min(sigma_p, sigma_q) / max(sigma_p,
        sigma_q)`` (Karamihas 2004).  1 only for identical signals (up to an
        offset); a copy scaled by ``c`` gives ``min(c, 1/c)``; NaN when both are
        constant. [-]

    Examples
    --------
    >>> correlation_score([1, 2, 3, 4], [1, 2, 3, 4])
    1.0
    >>> correlation_score([1, 2, 3, 4], [2, 4, 6, 8])  # same shape, twice the amplitude
    0.5
    """
    a = np.asarray(p, dtype=float)
    b = np.asarray(q, dtype=float)
    if a.ndim != 1 or a.shape != b.shape:
        raise InputError(f"p, q: expected two 1-D signals of one length, got shapes "
                         f"{a.shape} and {b.shape}")
    if a.size < 2:
        raise InputError(f"p: {a.size} value(s); expected at least 2")
    a = a - a.mean()
    b = b - b.mean()
    den = max(float(a @ a), float(b @ b))
    return float(a @ b) / den if den > 0 else math.nan


@dataclass
class Alignment:
    """Best alignment of one run against another.

    Parameters
    ----------
    lag : float
        Shift of the second run: its feature at ``x`` is the first run's at
        ``x - lag`` (positive: the second run starts early / reads late). [m]
    correlation : float
        Karamihas' rating at that lag. [-]
    lags : ndarray
        Lags searched. [m]
    scores : ndarray
        Rating at each lag. [-]
    overlap : float
        Length of signal compared at the best lag. [m]
    """

    lag: float
    correlation: float
    lags: NDArray
    scores: NDArray
    overlap: float


def _check_offset(value: Any, field: str = "max_offset") -> float:
    v = real_number(value, field, "m")
    if v < 0:
        raise InputError(f"{field}={value!r}: expected a distance >= 0 m")
    return v


def align(p: ArrayLike, q: ArrayLike, spacing: float,
          max_offset: float = DEFAULT_MAX_OFFSET) -> Alignment:
    """The lag within ``+- max_offset`` that maximises the agreement rating of two signals.

    Parameters
    ----------
    p, q : array_like, 1-D
        Filtered signals at the same interval (lengths may differ). [m/m]
    spacing : float
        Their sample interval. [m]
    max_offset : float
        Largest shift searched each way. [m]

    Returns
    -------
    Alignment
        The rating of :func:`correlation_score` over the overlap at every whole-sample
        lag ``l`` (``q[i]`` against ``p[i - l]``), and the best one.

    Notes
    -----
    Sums over the overlaps by FFT cross-correlation and cumulative sums:
    O(n log n) whatever the offset.
    """
    from scipy.signal import correlate

    a = np.asarray(p, dtype=float)
    b = np.asarray(q, dtype=float)
    dx = check_spacing(spacing)
    off = _check_offset(max_offset)
    if a.ndim != 1 or b.ndim != 1 or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b))):
        raise InputError("p, q: expected 1-D finite signals")
    na, nb = len(a), len(b)
    m = int(math.floor(off / dx + 1e-9))
    m = min(m, na - 2, nb - 2)
    if m < 0:
        raise InputError(f"p, q: {na} and {nb} values; expected at least 2 each")
    lags = np.arange(-m, m + 1)
    # overlap for lag l: q[i], p[i - l], i in [max(0, l), min(nb, na + l))
    lo = np.maximum(0, lags)
    hi = np.minimum(nb, na + lags)
    cnt = (hi - lo).astype(float)
    ca = np.concatenate(([0.0], np.cumsum(a)))
    ca2 = np.concatenate(([0.0], np.cumsum(a * a)))
    cb = np.concatenate(([0.0], np.cumsum(b)))
    cb2 = np.concatenate(([0.0], np.cumsum(b * b)))
    sb, sb2 = cb[hi] - cb[lo], cb2[hi] - cb2[lo]
    sa, sa2 = ca[hi - lags] - ca[lo - lags], ca2[hi - lags] - ca2[lo - lags]
    full = correlate(b, a, mode="full", method="auto")  # index (na - 1) + l: sum b[i] a[i - l]
    sab = full[na - 1 + lags]
    cov = sab - sa * sb / cnt
    va = np.maximum(sa2 - sa * sa / cnt, 0.0)
    vb = np.maximum(sb2 - sb * sb / cnt, 0.0)
    den = np.maximum(va, vb)
    with np.errstate(invalid="ignore", divide="ignore"):
        scores = np.where(den > 0, cov / den, np.nan)
    scores = np.clip(scores, -1.0, 1.0)  # |rating| <= 1 exactly; only round-off exceeds it
    if not np.any(np.isfinite(scores)):
        raise InputError("p, q: constant signals; nothing to correlate")
    best = int(np.nanargmax(scores))
    return Alignment(lag=float(lags[best] * dx), correlation=float(scores[best]),
                     lags=lags * dx, scores=scores, overlap=float(cnt[best] * dx))


@dataclass
class DistanceScale:
    """Distance-scale estimate of one run against another from the drift of the lag.

    Parameters
    ----------
    scale : float
        Metres the second run reports per metre of the first,
        ``1 / (1 - d lag / dx)`` with ``x`` the second run's distance. [-]
    lag_start : float
        Fitted lag at the start of the section. [m]
    positions, lags, scores : ndarray
        Window centres [m], best lag in each window [m], rating there [-].
    """

    scale: float
    lag_start: float
    positions: NDArray
    lags: NDArray
    scores: NDArray

    @property
    def error_percent(self) -> float:
        """Relative distance error ``100 (scale - 1)``. [%]"""
        return 100.0 * (self.scale - 1.0)


def distance_scale(p: ArrayLike, q: ArrayLike, spacing: float, *,
                   window: float = DEFAULT_SCALE_WINDOW,
                   max_offset: float = DEFAULT_MAX_OFFSET) -> DistanceScale:
    """Relative distance scale of run ``q`` against run ``p`` from the drift of the lag.

    Parameters
    ----------
    p, q : array_like, 1-D
        Filtered signals at one interval. [m/m]
    spacing : float
        Sample interval. [m]
    window : float
        Length of the windows in which the lag is found. [m]
    max_offset : float
        Largest lag searched in each window (the drift over the section must stay
        inside it). [m]

    Returns
    -------
    DistanceScale
        Least-squares line through the windows' lags (weighted by their rating,
        windows rated below 0.5 left out); ``scale = 1 / (1 - slope)``.  NaN scale
        with fewer than three usable windows.

    Notes
    -----
    If ``q`` reports ``s`` metres per true metre, its feature at true position
    ``X`` is at ``x = s X``, and the lag ``x - X`` grows as ``(1 - 1/s) x``.
    Each window of ``q`` is aligned against the whole of ``p`` within the
    offset.
    """
    a = np.asarray(p, dtype=float)
    b = np.asarray(q, dtype=float)
    dx = check_spacing(spacing)
    w = real_number(window, "window", "m")
    off = _check_offset(max_offset)
    if w <= 0:
        raise InputError(f"window={window!r}: expected a length > 0 m")
    nw = max(2, int(round(w / dx)))
    mo = int(math.floor(off / dx + 1e-9))
    pos, lags, scores = [], [], []
    for start in range(0, len(b) - nw + 1, nw):
        seg = b[start:start + nw]
        # p's windows start at i0 = start - lag, lag in [-mo, mo], inside p
        lo = max(0, start - mo)
        hi = min(len(a) - nw, start + mo)
        if hi < lo:
            continue
        sub = a[lo:hi + nw]
        num = np.correlate(sub, seg, mode="valid")  # sum_t sub[j + t] seg[t], j = 0 .. hi-lo
        c1 = np.concatenate(([0.0], np.cumsum(sub)))
        c2 = np.concatenate(([0.0], np.cumsum(sub * sub)))
        sa = c1[nw:] - c1[:-nw]
        va = np.maximum(c2[nw:] - c2[:-nw] - sa * sa / nw, 0.0)
        sb = float(seg.sum())
        vb = max(float(seg @ seg) - sb * sb / nw, 0.0)
        den = np.maximum(va, vb)
        with np.errstate(invalid="ignore", divide="ignore"):
            score = np.where(den > 0, (num - sa * sb / nw) / den, np.nan)
        if not np.any(np.isfinite(score)):
            continue
        j = int(np.nanargmax(score))
        pos.append((start + 0.5 * nw) * dx)
        lags.append((start - (lo + j)) * dx)
        scores.append(float(score[j]))
    P, L, S = np.array(pos), np.array(lags), np.array(scores)
    use = S >= 0.5
    if use.sum() < 3:
        return DistanceScale(math.nan, math.nan, P, L, S)
    wts = S[use]
    slope, icept = np.polyfit(P[use], L[use], 1, w=wts)
    # q's position x_q holds p's x_q - lag(x_q): dx_p/dx_q = 1 - slope, scale = dx_q/dx_p
    return DistanceScale(float(1.0 / (1.0 - slope)), float(icept), P, L, S)


# --------------------------------------------------------------------------- several runs


@dataclass
class PairScore:
    """Rating of one pair of runs: indices, best lag [m], rating [-].

    Parameters
    ----------
    first, second : int
        Indices of the two runs; ``first = -1`` is the reference run. [-]
    lag : float
        Best alignment lag of ``second`` against ``first`` (:func:`align`). [m]
    correlation : float
        Agreement rating at that lag (:func:`correlation_score`). [-]
    """

    first: int
    second: int
    lag: float
    correlation: float


@dataclass
class CompareResult:
    """Cross-correlation of repeat runs (and of each against a reference).

    Parameters
    ----------
    names : list of str
        Run names; the reference, if any, is ``reference_name``.
    spacing : float
        Common sample interval after resampling. [m]
    max_offset : float
        Largest lag searched. [m]
    pairs : list of PairScore
        Every pair of repeat runs.
    against_reference : list of PairScore
        Each run (``second``) against the reference (``first = -1``).
    iri : ndarray
        IRI of each run (ASTM E1926). [m/km]
    iri_reference : float
        IRI of the reference run, NaN without one. [m/km]
    repeatability : float
        Mean rating over the pairs; NaN with one run. [-]
    accuracy : float
        Mean rating against the reference; NaN without one. [-]
    repeatability_threshold, accuracy_threshold : float or None
        Pass thresholds given by the user (no default). [-]
    scales : list of DistanceScale
        Distance scale of each run against the first run (or the reference).
    reference_name : str
        Name of the reference run; ``""`` without one.
    channel : str
        Channel name.
    signals : list of ndarray
        Filtered signal of each run at ``spacing``. [m/m]
    reference_signal : ndarray or None
        Filtered signal of the reference run. [m/m]
    """

    names: list[str]
    spacing: float
    max_offset: float
    pairs: list[PairScore]
    against_reference: list[PairScore]
    iri: NDArray
    iri_reference: float
    repeatability: float
    accuracy: float
    repeatability_threshold: float | None = None
    accuracy_threshold: float | None = None
    reference_name: str = ""
    channel: str = ""
    scales: list[DistanceScale] = field(default_factory=list)
    signals: list[NDArray] = field(default_factory=list, repr=False)
    reference_signal: NDArray | None = field(default=None, repr=False)

    @property
    def repeatability_pass(self) -> bool | None:
        """Whether repeatability meets the given threshold (None without one)."""
        t = self.repeatability_threshold
        return None if t is None or not math.isfinite(self.repeatability) else bool(
            self.repeatability >= t)

    @property
    def accuracy_pass(self) -> bool | None:
        """Whether accuracy meets the given threshold (None without one or without reference)."""
        t = self.accuracy_threshold
        return None if t is None or not math.isfinite(self.accuracy) else bool(self.accuracy >= t)

    @property
    def iri_stats(self) -> dict[str, float]:
        """Agreement of IRI between runs: mean, standard deviation, CV, range [m/km, %]."""
        v = self.iri[np.isfinite(self.iri)]
        mean = float(v.mean()) if v.size else math.nan
        sd = float(v.std(ddof=1)) if v.size > 1 else math.nan
        return {
            "mean_iri_m_per_km": mean,
            "sd_iri_m_per_km": sd,
            "cv_iri_percent": 100.0 * sd / mean if mean and math.isfinite(sd) else math.nan,
            "range_iri_m_per_km": float(v.max() - v.min()) if v.size else math.nan,
            "mean_iri_minus_reference_m_per_km": mean - self.iri_reference,
        }

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """JSON-ready dictionary; every key carries its unit, ``units`` maps them.

        Parameters
        ----------
        units : {"si", "us"}
            Output units: SI (m, m/km, mm) or US customary (ft, in/mi, in),
            converted by key suffix.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """

        def pair(p: PairScore) -> dict[str, Any]:
            return {
                "run_1": self.reference_name if p.first < 0 else self.names[p.first],
                "run_2": self.names[p.second],
                "lag_m": finite_or_none(p.lag),
                "correlation": finite_or_none(p.correlation),
            }

        scales: list[DistanceScale | None] = list(self.scales) or [None] * len(self.names)
        out: dict[str, Any] = {
            "channel": self.channel,
            "runs": [
                {"name": n, "iri_m_per_km": finite_or_none(v),
                 "distance_scale": finite_or_none(s.scale) if s is not None else None,
                 "scale_error_percent": finite_or_none(s.error_percent) if s is not None else None}
                for n, v, s in zip(self.names, self.iri, scales, strict=True)
            ],
            "reference": self.reference_name or None,
            "iri_reference_m_per_km": finite_or_none(self.iri_reference),
            "spacing_m": self.spacing,
            "max_offset_m": self.max_offset,
            "filter": "iri",
            "pairs": [pair(p) for p in self.pairs],
            "against_reference": [pair(p) for p in self.against_reference],
            "repeatability_correlation": finite_or_none(self.repeatability),
            "accuracy_correlation": finite_or_none(self.accuracy),
            "repeatability_threshold": self.repeatability_threshold,
            "accuracy_threshold": self.accuracy_threshold,
            "repeatability_pass": self.repeatability_pass,
            "accuracy_pass": self.accuracy_pass,
            "iri_agreement": {k: finite_or_none(v) for k, v in self.iri_stats.items()},
            "units": dict(UNITS),
        }
        if units != "us":
            return out
        us: dict[str, Any] = to_us(out)
        us["units"] = {nk: key_unit(nk, "us") or v
                       for k, v in UNITS.items() for nk in [us_key(k)[0]]}
        return us

    def to_frame(self) -> Any:
        """One row per compared pair (repeat pairs, then against the reference).

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        rows = [dict(pair, kind="repeat") for pair in self.to_dict()["pairs"]]
        rows += [dict(pair, kind="reference") for pair in self.to_dict()["against_reference"]]
        frame = pd.DataFrame(rows, columns=["kind", "run_1", "run_2", "lag_m", "correlation"])
        frame.insert(0, "channel", self.channel)
        return frame


def _prepare(run: ArrayLike, spacing: float, h: float, field: str, fill: str | None) -> NDArray:
    y = as_elevation(run)
    if y.ndim != 1:
        raise InputError(f"{field}: expected a 1-D profile, got shape {y.shape}")
    y, _ = fill_dropouts(y, fill)
    if not np.all(np.isfinite(y)):
        bad = int(np.flatnonzero(~np.isfinite(y))[0])
        raise InputError(f"{field}[{bad}]: dropout (NaN); fill dropouts (fill='linear') "
                         "or trim the run before comparing")
    return resample(y, spacing, h)


def compare_runs(
    runs: Sequence[ArrayLike],
    spacing: float | Sequence[float],
    *,
    names: Sequence[str] | None = None,
    reference: ArrayLike | None = None,
    reference_spacing: float | None = None,
    reference_name: str = "reference",
    common_spacing: float | None = None,
    max_offset: float = DEFAULT_MAX_OFFSET,
    repeatability_threshold: float | None = None,
    accuracy_threshold: float | None = None,
    scale_window: float = DEFAULT_SCALE_WINDOW,
    fill: str | None = None,
    channel: str = "",
) -> CompareResult:
    """Cross-correlate repeat runs of one section (and each against a reference run).

    Parameters
    ----------
    runs : sequence of array_like
        Two or more profiles of the same wheel path, each 1-D. [m]
    spacing : float or sequence of float
        Sample interval of every run (one value for all, or one per run). [m]
    names : sequence of str, optional
        Run names [default: ``run 1``, ``run 2``, ...].
    reference : array_like, optional
        Reference profile (e.g. from a reference device) for the accuracy. [m]
    reference_spacing : float, optional
        Its interval [default: the first run's]. [m]
    reference_name : str
        Name of the reference run in the result.
    common_spacing : float, optional
        Interval all runs are resampled to [default: the largest interval given]. [m]
    max_offset : float
        Largest alignment lag searched each way. [m]
    repeatability_threshold, accuracy_threshold : float, optional
        Pass thresholds on the mean ratings; none by default (see module notes). [-]
    scale_window : float
        Window of the distance-scale fit (:func:`distance_scale`). [m]
    fill : {None, "linear"}
        Dropout fill before filtering; with None a dropout is refused.
    channel : str
        Channel name carried into the result.

    Returns
    -------
    CompareResult
        Pair ratings and lags, repeatability (mean over pairs), accuracy (mean
        against the reference), IRI of every run and their agreement.
    """
    ys = list(runs)
    if len(ys) < 1 or (len(ys) < 2 and reference is None):
        raise InputError(f"runs: {len(ys)} run(s); expected two or more, or one and a reference")
    if isinstance(spacing, (int, float)) and not isinstance(spacing, bool):
        dxs = [check_spacing(spacing)] * len(ys)
    else:
        sp = list(spacing)  # type: ignore[arg-type]
        if len(sp) != len(ys):
            raise InputError(f"spacing: {len(sp)} values for {len(ys)} runs; expected one each")
        dxs = [check_spacing(s, f"spacing[{i}]") for i, s in enumerate(sp)]
    run_names = [f"run {i + 1}" for i in range(len(ys))] if names is None else list(names)
    if len(run_names) != len(ys):
        raise InputError(f"names: {len(run_names)} names for {len(ys)} runs")
    ref_dx = dxs[0] if reference_spacing is None else check_spacing(
        reference_spacing, "reference_spacing")
    h = max(dxs + ([ref_dx] if reference is not None else [])) if common_spacing is None \
        else check_spacing(common_spacing, "common_spacing")
    off = _check_offset(max_offset)
    for name, t in (("repeatability_threshold", repeatability_threshold),
                    ("accuracy_threshold", accuracy_threshold)):
        if t is not None and not (-1.0 <= real_number(t, name) <= 1.0):
            raise InputError(f"{name}={t!r}: expected a rating between -1 and 1")
    prof = [_prepare(y, d, h, f"runs[{i}]", fill) for i, (y, d) in enumerate(zip(ys, dxs,
                                                                               strict=True))]
    sig = [filtered(y, h) for y in prof]
    iri = np.array([1000.0 * float(np.mean(np.abs(s))) for s in sig])
    pairs = []
    for i in range(len(sig)):
        for j in range(i + 1, len(sig)):
            al = align(sig[i], sig[j], h, off)
            pairs.append(PairScore(i, j, al.lag, al.correlation))
    ref_sig = None
    against: list[PairScore] = []
    iri_ref = math.nan
    if reference is not None:
        ref_sig = filtered(_prepare(reference, ref_dx, h, "reference", fill), h)
        iri_ref = 1000.0 * float(np.mean(np.abs(ref_sig)))
        for j, s in enumerate(sig):
            al = align(ref_sig, s, h, off)
            against.append(PairScore(-1, j, al.lag, al.correlation))
    base = ref_sig if ref_sig is not None else sig[0]
    scales = [distance_scale(base, s, h, window=scale_window, max_offset=off) for s in sig]
    rep = float(np.mean([p.correlation for p in pairs])) if pairs else math.nan
    acc = float(np.mean([p.correlation for p in against])) if against else math.nan
    return CompareResult(
        names=run_names, spacing=h, max_offset=off, pairs=pairs, against_reference=against,
        iri=iri, iri_reference=iri_ref, repeatability=rep, accuracy=acc,
        repeatability_threshold=None if repeatability_threshold is None
        else float(repeatability_threshold),
        accuracy_threshold=None if accuracy_threshold is None else float(accuracy_threshold),
        reference_name=reference_name if reference is not None else "",
        channel=channel, scales=scales, signals=sig, reference_signal=ref_sig,
    )


__all__ = [
    "DEFAULT_MAX_OFFSET",
    "Alignment",
    "CompareResult",
    "DistanceScale",
    "PairScore",
    "align",
    "compare_runs",
    "correlation_score",
    "distance_scale",
    "filtered",
    "resample",
    "suspension_rate",
]
