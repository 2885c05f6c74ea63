"""Joint layouts: slab length from the candidates' autocorrelation, periodicity of the
candidates (the jointed-or-not verdict) and the slab grid tests."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...units import finite_or_none
from ._common import SLAB_LENGTH_RANGE

#: Standard deviation of the pulses of :func:`estimate_slab_length`'s joint train. [m]
PULSE_SD = 0.15
#: Truncation of those pulses, in standard deviations (``scipy.ndimage``'s default). [-]
PULSE_TRUNCATE = 4.0


def _pulse_kernel(sd: float) -> tuple[NDArray, int]:
    """The discrete Gaussian of ``scipy.ndimage.gaussian_filter1d`` (sd in samples), radius."""
    from scipy.ndimage import gaussian_filter1d

    r = int(PULSE_TRUNCATE * sd + 0.5)
    unit = np.zeros(2 * r + 1)
    unit[r] = 1.0
    return np.asarray(gaussian_filter1d(unit, sd, mode="constant", truncate=PULSE_TRUNCATE)), r


def _pulse_window(c: NDArray, w: NDArray, a0: int, a1: int, g: NDArray, r: int) -> NDArray:
    """``T[a0:a1]`` of the pulse train ``T[t] = sum_i w_i g[t - c_i + r]``."""
    sel = (c >= a0 - r) & (c < a1 + r)
    imp = np.zeros(a1 - a0 + 2 * r)
    np.add.at(imp, c[sel] - a0 + r, w[sel])
    return np.asarray(np.convolve(imp, g, mode="valid"))


def _pulse_autocorrelation(idx: NDArray, wts: NDArray, n: int, sd: float, lag_lo: int,
                           lag_hi: int) -> NDArray:
    """Autocorrelation ``sum_t T[t] T[t + lag]`` of a smoothed pulse train, lags lag_lo..lag_hi.

    ``T`` is ``scipy.ndimage.gaussian_filter1d`` (mode ``"reflect"``) of the
    length-``n`` train with weight ``wts[i]`` at sample ``idx[i]``; the sum
    runs over ``0 <= t < n - lag``.  Computed from the pulses themselves in
    O(pulses x neighbours + lags) time and memory, not on the length-``n``
    grid: with ``G[s] = sum_u g[u] g[u + s]`` the kernel's own
    autocorrelation (``|s| <= 2r``, ``r`` the kernel radius) and
    ``D[d] = sum w_a w_b`` over the ordered pulse pairs ``c_b - c_a = d``
    (the reflections of the pulses within ``r`` of an end added as pulses at
    ``-1 - c`` and ``2n - 1 - c``, which is what mode ``"reflect"`` does),
    the sum over all ``t`` is ``A[lag] = sum_d D[d] G[lag - d]``; the terms
    with ``t < 0`` or ``t + lag >= n`` lie within ``2r`` of an end and are
    subtracted exactly from two short dense windows.  Requires ``n > 2r``.
    """
    g, r = _pulse_kernel(sd)
    if n <= 2 * r or lag_hi < lag_lo:
        raise ValueError("pulse train shorter than its kernel")
    # one pulse per grid sample (coincident pulses add, as on the grid), plus reflections
    c, inv = np.unique(np.asarray(idx, dtype=np.int64), return_inverse=True)
    w = np.bincount(inv, weights=np.asarray(wts, dtype=float), minlength=c.size)
    left, right = c < r, c >= n - r
    c = np.concatenate([-1 - c[left][::-1], c, 2 * n - 1 - c[right][::-1]])
    w = np.concatenate([w[left][::-1], w, w[right][::-1]])
    d_lo, d_hi = lag_lo - 2 * r, lag_hi + 2 * r
    # D[d] for 0 <= d <= max(|d_lo|, d_hi): pairs a < b of the sorted, distinct positions
    d_max = max(abs(d_lo), d_hi)
    dpos = np.zeros(d_max + 1)
    dpos[0] = float(w @ w)
    for k in range(1, c.size):
        d = c[k:] - c[:-k]
        near = d <= d_max
        if not near.any():
            break
        dpos += np.bincount(d[near], weights=w[k:][near] * w[:-k][near], minlength=d_max + 1)
    dd = dpos[np.abs(np.arange(d_lo, d_hi + 1))]
    gg = np.correlate(g, g, mode="full")  # G[s], s = -2r..2r
    full = np.convolve(dd, gg, mode="valid")  # A[lag], lag = lag_lo..lag_hi
    # the terms with t < 0 (window T[-2r:lag_hi]) and with t + lag >= n (T[n-lag_hi:n+2r])
    t_left = _pulse_window(c, w, -2 * r, lag_hi, g, r)
    e_left = np.correlate(t_left, t_left[: 2 * r], mode="valid")[lag_lo:]
    t_right = _pulse_window(c, w, n - lag_hi, n + 2 * r, g, r)
    e_right = np.correlate(t_right, t_right[-2 * r :], mode="valid")[::-1][lag_lo:]
    return np.asarray(full - e_left - e_right)


def distances_near(positions: NDArray, period: float, frac: float = 0.15) -> NDArray:
    """Distances between any two sorted positions within ``frac`` of ``period``. [m]

    Parameters
    ----------
    positions : ndarray
        Positions, ascending. [m]
    period : float
        The distance sought. [m]
    frac : float
        Half-width of the window about it, as a fraction of it. [-]

    Returns
    -------
    ndarray
        The distances, by neighbour offset. [m]
    """
    p = np.asarray(positions, dtype=float)
    dd = []
    for k in range(1, p.size):
        dk = p[k:] - p[:-k]
        if dk.size == 0 or dk.min() > (1 + frac) * period:
            break
        dd.append(dk[np.abs(dk - period) <= frac * period])
    return np.concatenate(dd) if dd else np.zeros(0)


def estimate_slab_length(
    positions: ArrayLike,
    *,
    weights: ArrayLike | None = None,
    length_range: tuple[float, float] = SLAB_LENGTH_RANGE,
    resolution: float = 0.01,
    min_fit_fraction: float = 0.5,
    refine_pairs: bool = False,
) -> float | None:
    """Slab length from the autocorrelation of a train of detected joints. [m]

    The joints (optionally weighted) are placed as Gaussian pulses (sd 0.15 m)
    on a 10 mm grid and autocorrelated (unbiased, per unit overlap; computed
    from the pairs of pulses less than ``3 * length_range[1]`` apart, so the
    cost grows with the number of joints, not with the grid).  Each
    trial length ``T`` in ``length_range`` is scored by the mean of the
    autocorrelation at ``T, 2T, 3T`` above its median level (a harmonic comb:
    the true length and its multiples score alike, a half length scores
    half), and the shortest trial whose peak score reaches 80 % of the best
    is taken, so missed joints, which favour ``2L``, do not double it.  The
    estimate is refined as the median of ``d / round(d / L)`` over the joint-to-joint
    distances ``d``
    that lie within 15 % of a multiple of it.  Returns None when fewer than
    four joints are given or when less than ``min_fit_fraction`` of the
    consecutive distances fit the estimate (no periodicity).

    Parameters
    ----------
    positions : array_like
        Joint positions. [m]
    weights : array_like, optional
        Weight of each joint in the pulse train. [-]
    length_range : (float, float)
        Slab lengths searched. [m]
    resolution : float
        Grid of the pulse train. [m]
    min_fit_fraction : float
        Least fraction of the consecutive distances that must fit. [-]
    refine_pairs : bool
        Refine by the median distance between any two joints within 15 % of the estimate
        instead (the period of a repeating pattern, which consecutive joints do not span); no
        consecutive-fit test then.

    Returns
    -------
    float or None
        The slab length, or None. [m]
    """
    p = np.sort(np.asarray(positions, dtype=float))
    if p.size < 4:
        return None
    wts = (
        np.ones_like(p)
        if weights is None
        else np.asarray(weights, dtype=float)[np.argsort(np.asarray(positions, dtype=float))]
    )
    lo, hi = length_range
    span = p[-1] - p[0]
    if span < 2 * lo:
        return None
    from scipy.signal import find_peaks

    # the train's grid, np.arange(0, span + 1, resolution): ceil((span + 1) / resolution)
    # values (numpy's own length rule), not allocated
    n_grid = max(int(np.ceil((span + 1.0) / resolution)), 0)
    idx = np.clip(np.round((p - p[0] + 0.5) / resolution).astype(int), 0, n_grid - 1)
    i_lo = int(lo / resolution)
    i_hi = min(int(hi / resolution), int(0.5 * span / resolution))
    if i_hi <= i_lo + 2:
        return None
    # the autocorrelation at the lags the comb and its median use: i_lo .. 3 i_hi, from the
    # pulses (O(joints)), not by an FFT over the whole grid (O(span), 16 bytes per 10 mm)
    lag_hi = min(3 * i_hi, n_grid - 1)
    sd = PULSE_SD / resolution
    if n_grid > 2 * _pulse_kernel(sd)[1]:
        ac = _pulse_autocorrelation(idx, wts, n_grid, sd, i_lo, lag_hi)
    else:  # a train shorter than its kernel: the grid itself is short
        from scipy.ndimage import gaussian_filter1d

        train = np.zeros(n_grid)
        np.add.at(train, idx, wts)
        train = gaussian_filter1d(train, sd, truncate=PULSE_TRUNCATE)
        ac = np.array([train[lag:] @ train[: n_grid - lag] for lag in range(i_lo, lag_hi + 1)])
    ac = ac / (n_grid - np.arange(i_lo, lag_hi + 1))  # unbiased: per unit of overlap
    base = float(np.median(ac[: 2 * i_hi + 1 - i_lo]))
    lags = np.arange(i_lo, i_hi + 1)
    total = np.zeros(len(lags))
    count = np.zeros(len(lags))
    for k in (1, 2, 3):
        ok = (k * lags <= lag_hi) & (k * lags * resolution <= span / 2)
        total[ok] += ac[k * lags[ok] - i_lo]
        count[ok] += 1
    comb = np.full(len(lags), np.nan)
    np.divide(total, count, out=comb, where=count > 0)
    comb -= base
    pk, _ = find_peaks(comb)
    if pk.size == 0 or comb[pk].max() <= 0:
        return None
    best = comb[pk].max()
    first = pk[comb[pk] >= 0.8 * best][0]
    est = float(lags[first] * resolution)
    if not refine_pairs:
        # few detections (rough profiles) make the comb's estimate a multiple of the slab
        # length by chance: of the estimate and its fractions 1/2 .. 1/6, the one whose
        # consecutive gaps fit it best against chance (the largest z of periodicity, each over
        # the same reach of three estimates).
        # A fraction is taken only when the joints fill its grid evenly: counted along the
        # profile in steps of the fraction, the candidates fall in the k classes of the
        # estimate's grid about equally (the least at least half the most, tested with at
        # least five candidates per class); mid-slab cracks at
        # the same place in many slabs fill one class of the half grid, not two.
        best_k, best_z = 1, -np.inf
        for k in range(1, 7):
            lk = est / k
            if lk < lo:
                break
            if k > 1 and p.size >= 5 * k:  # (fewer candidates fill a grid unevenly anyway)
                steps = np.concatenate([[0], np.cumsum(np.round(np.diff(p) / lk))]).astype(int)
                classes = np.bincount(steps % k, minlength=k)
                if classes.min() < 0.5 * classes.max():
                    continue
            zk = periodicity(p, lk, max(0.15, 0.05 * lk), span, k_max=3 * k)[2]
            if np.isfinite(zk) and zk > best_z:
                best_k, best_z = k, zk
        est /= best_k
    if refine_pairs:
        # a repeating pattern: the distances from each joint to the joints about one period on
        near = distances_near(p, est)
        return float(np.median(near)) if near.size >= 3 else None
    d = np.diff(p)
    mult = np.round(d / est)
    ok = (mult >= 1) & (np.abs(d - mult * est) <= 0.15 * est)
    if ok.sum() < min_fit_fraction * d.size or not ok.any():
        return None
    return float(np.median(d[ok] / mult[ok]))


#: Joint-to-joint distances fitting a multiple of the slab length: multiples 1, 2 and 3.
GRID_MULTIPLES = (1, 2, 3)
#: Predicted windows in a row without a joint that end the walk outwards from the grid. [-]
WALK_MISSES = 4
#: Least number of candidate-to-candidate gaps needed to decide periodicity. [-]
MIN_PERIODIC_GAPS = 3
#: Least fraction of the gaps that must fit the slab length. [-]
MIN_PERIODIC_FRACTION = 0.3
#: Least binomial z of the fitting fraction against its value for aperiodic candidates. [-]
MIN_PERIODICITY_Z = 8.0
#: Levels (multiples of the threshold) tried for the strong candidates of the verdict. [-]
THRESHOLD_LEVELS = (1.0, 1.25, 1.5, 2.0, 2.5, 3.0)
#: Expected false detections per predicted window used to set the assist threshold. [-]
ASSIST_FALSE_RATE = 0.03


@dataclass
class JointEvidence:
    """Whether a profile is a jointed pavement, and the evidence (see :func:`find_joints`).

    Attributes
    ----------
    jointed : bool
        The verdict: joints are listed only when True.
    reason : str
        The verdict in words.
    n_candidates : int
        Strong candidates (``sqrt(S) >= threshold``).
    candidates_per_km : float
        Strong candidates per km of profile. [1/km]
    slab_length : float or None
        Slab length tested (given, or estimated from the candidates). [m]
    slab_length_given : bool
        Whether ``slab_length`` was given.
    periodicity_fraction : float
        Fraction of the gaps between consecutive strong candidates within the
        tolerance of 1, 2 or 3 slab lengths. [-]
    periodicity_null_fraction : float
        The same fraction expected for candidates at random (Poisson)
        positions with the same density. [-]
    periodicity_z : float
        Binomial z of ``periodicity_fraction`` against the null fraction. [-]
    tolerance : float
        Half-width of the window about a multiple of the slab length. [m]
    n_on_grid, n_off_grid : int
        Strong candidates with / without another strong candidate 1-3 slab
        lengths away; off-grid ones (isolated events: potholes, patches,
        cracks, spikes) are not listed as joints.
    z_step_p99, z_step_p999 : float
        99th and 99.9th percentiles of ``|z_step|`` over the profile, in robust
        standard deviations (a Gaussian roughness gives 2.58 and 3.29; larger
        values are the profile's own heavy tails). [-]
    score_on_grid_p50, score_off_grid_p50 : float
        Median ``sqrt(S)`` of the on-grid and off-grid strong candidates. [-]
    assist_threshold : float
        ``sqrt(S)`` used inside predicted windows: the given assist threshold,
        raised until the off-grid local maxima of the profile itself would
        put fewer than ``ASSIST_FALSE_RATE`` false joints in a window. [-]
    strong_threshold : float
        ``sqrt(S)`` of the strong candidates: ``threshold`` times the level of
        ``THRESHOLD_LEVELS`` whose candidates are the most periodic. [-]
    layout : dict or None
        The layout found (pattern of slab lengths, tolerance, anchors, predicted joints and
        cracks; see :func:`~jointride.profiles.faults.detect.find_joints`). [m]
    """

    jointed: bool
    reason: str
    n_candidates: int
    candidates_per_km: float
    slab_length: float | None
    slab_length_given: bool
    periodicity_fraction: float
    periodicity_null_fraction: float
    periodicity_z: float
    tolerance: float
    n_on_grid: int
    n_off_grid: int
    z_step_p99: float
    z_step_p999: float
    score_on_grid_p50: float
    score_off_grid_p50: float
    assist_threshold: float
    strong_threshold: float
    layout: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary; keys ``<quantity>_<unit>`` (``_sigma``: robust SDs).

        Returns
        -------
        dict
            Every field of the evidence; lengths [m], rates per km, z-scores and
            thresholds in robust standard deviations [-]; NaN as None.
        """

        return {
            "jointed": bool(self.jointed),
            "reason": self.reason,
            "n_candidates": int(self.n_candidates),
            "candidates_per_km": finite_or_none(self.candidates_per_km),
            "slab_length_tested_m": finite_or_none(self.slab_length),
            "slab_length_given": bool(self.slab_length_given),
            "periodicity_fraction": finite_or_none(self.periodicity_fraction),
            "periodicity_null_fraction": finite_or_none(self.periodicity_null_fraction),
            "periodicity_z_sigma": finite_or_none(self.periodicity_z),
            "grid_tolerance_m": finite_or_none(self.tolerance),
            "n_on_grid": int(self.n_on_grid),
            "n_off_grid": int(self.n_off_grid),
            "z_step_p99_sigma": finite_or_none(self.z_step_p99),
            "z_step_p999_sigma": finite_or_none(self.z_step_p999),
            "score_on_grid_p50_sigma": finite_or_none(self.score_on_grid_p50),
            "score_off_grid_p50_sigma": finite_or_none(self.score_off_grid_p50),
            "assist_threshold_sigma": finite_or_none(self.assist_threshold),
            "strong_threshold_sigma": finite_or_none(self.strong_threshold),
            "layout": None if self.layout is None else dict(self.layout),
        }


def _gap_fit(d: NDArray, length: float, tol: float, k_max: int = GRID_MULTIPLES[-1]) -> NDArray:
    """Whether each gap is within ``tol * sqrt(k)`` of ``k`` slab lengths, k in 1..k_max."""
    k = np.round(d / length)
    ok = (k >= GRID_MULTIPLES[0]) & (k <= k_max)
    return np.asarray(ok & (np.abs(d - k * length) <= tol * np.sqrt(np.maximum(k, 1))))


def periodicity(
    positions: ArrayLike, length: float, tolerance: float, span: float,
    k_max: int = GRID_MULTIPLES[-1],
) -> tuple[float, float, float]:
    """How well joint candidates fit a slab length, against chance.

    The fraction ``F`` of the gaps between consecutive candidates that lie
    within ``tolerance * sqrt(k)`` of ``k`` slab lengths (``k`` = 1, 2, 3:
    missed joints double or triple a gap; the spread of ``k`` jittered slabs
    grows as ``sqrt(k)``) is compared with the fraction ``F0`` expected for
    the same number of candidates at independent uniform (Poisson)
    positions, whose gaps are exponential with rate ``lambda = n / span``:
    ``F0 = sum_k exp(-lambda (k L - t_k)) - exp(-lambda (k L + t_k))``; the
    binomial ``z = (F - F0) / sqrt(F0 (1 - F0) / n_gaps)``.

    Parameters
    ----------
    positions : array_like
        Candidate joint positions. [m]
    length : float
        Slab length tested. [m]
    tolerance : float
        Half-width of the window about one slab length. [m]
    span : float
        Length of profile the candidates were sought in. [m]
    k_max : int
        Largest multiple of the slab length a gap may span (3; larger to compare a length
        with its multiples over the same reach). [-]

    Returns
    -------
    fraction, null_fraction, z : float
        ``F``, ``F0`` and the z of their difference. [-]
    """
    p = np.sort(np.asarray(positions, dtype=float))
    if p.size < 2 or span <= 0:
        return float("nan"), float("nan"), float("nan")
    d = np.diff(p)
    f = float(_gap_fit(d, length, tolerance, k_max).mean())
    lam = p.size / span
    f0 = 0.0
    for k in range(GRID_MULTIPLES[0], k_max + 1):
        t = tolerance * np.sqrt(k)
        f0 += float(np.exp(-lam * max(k * length - t, 0.0)) - np.exp(-lam * (k * length + t)))
    f0 = min(max(f0, 1e-6), 1 - 1e-6)
    z = (f - f0) / np.sqrt(f0 * (1 - f0) / d.size)
    return f, f0, float(z)


def _phase_matches(p: NDArray, anchors: NDArray, length: float, tol: float) -> NDArray:
    """Whether each position is on the grid of the anchors within 3 slab lengths, by majority.

    For each position the anchors between 0.5 L and ``3 L + tol sqrt(3)``
    away are taken (so a position never counts itself); the position is on the grid if at
    least one of them, and at least half, lie within ``tol * sqrt(k)`` of
    ``k`` slab lengths (``k`` = 1, 2, 3).  The majority keeps a second,
    phase-shifted grid (mid-slab cracks at the same place in successive
    slabs, or chance pairs of events) off the joints' grid.
    """
    a = np.sort(np.asarray(anchors, dtype=float))
    out = np.zeros(p.size, dtype=bool)
    if a.size == 0 or p.size == 0:
        return out
    reach = GRID_MULTIPLES[-1] * length + tol * np.sqrt(GRID_MULTIPLES[-1])
    lo = np.searchsorted(a, p - reach, side="left")
    hi = np.searchsorted(a, p + reach, side="right")
    # the k-th anchor in reach of every position at once (a few slab lengths hold few anchors)
    n_near = np.zeros(p.size, dtype=np.int64)
    n_fit = np.zeros(p.size, dtype=np.int64)
    for k in range(int((hi - lo).max()) if p.size else 0):
        j = lo + k
        inside = j < hi
        d = np.abs(a[np.minimum(j, a.size - 1)] - p)
        near = inside & (d >= 0.5 * length)
        n_near += near
        n_fit += near & _gap_fit(d, length, tol)
    out[:] = (n_fit > 0) & (n_fit >= 0.5 * n_near)
    return out


def _on_grid(positions: NDArray, length: float, tol: float) -> NDArray:
    """Whether each candidate is on the grid of the others (see :func:`_phase_matches`)."""
    p = np.asarray(positions, dtype=float)
    return _phase_matches(p, p, length, tol)


def _fits_anchors(positions: NDArray, anchors: NDArray, length: float, tol: float) -> NDArray:
    """Whether each position is on the grid of the anchors (see :func:`_phase_matches`)."""
    return _phase_matches(np.asarray(positions, dtype=float), anchors, length, tol)


def _grid_residual(xp: NDArray, accepted: NDArray, length: float) -> NDArray:
    """Distance of each position to the nearest joint the accepted joints predict. [m]"""
    a = np.sort(accepted)
    out = np.full(xp.size, np.inf)
    if a.size == 0:
        return out
    preds = [a]
    for lo, hi in zip(a[:-1], a[1:], strict=True):
        k = int(np.round((hi - lo) / length))
        if k >= 2:
            preds.append(lo + (hi - lo) * np.arange(1, k) / k)
    preds.append(a[0] - length * np.arange(1, 4))
    preds.append(a[-1] + length * np.arange(1, 4))
    pr = np.sort(np.concatenate(preds))
    j = np.clip(np.searchsorted(pr, xp), 1, len(pr) - 1) if len(pr) > 1 else np.zeros(xp.size, int)
    out = np.minimum(np.abs(xp - pr[j]), np.abs(xp - pr[np.maximum(j - 1, 0)]))
    return np.asarray(out)


def _spacing_tolerance(positions: NDArray, length: float, tol_frac: float, dx: float) -> float:
    """Half-width of a predicted-joint window. [m]

    ``3.5`` robust standard deviations of the strong joints' spacing about
    multiples of the slab length (plus two samples), between 0.15 m and
    ``tol_frac * length``: regular slabs get narrow windows, irregular ones wide.
    """
    hi = max(0.15, tol_frac * length)
    p = np.sort(positions)
    if p.size < 6:
        return hi
    d = np.diff(p)
    mult = np.round(d / length)
    ok = (mult >= 1) & (np.abs(d - mult * length) <= 0.15 * length)
    if ok.sum() < 5:
        return hi
    r = (d[ok] - mult[ok] * length) / np.sqrt(mult[ok])
    spread = 1.4826 * float(np.median(np.abs(r - np.median(r))))
    return float(np.clip(3.5 * spread + 2 * dx, 0.15, hi))
