"""The detectors' signals: the step and dip detectors normalised by robust local statistics,
their local maxima, and the placement of a joint on its groove or step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...checks import check_spacing
from ...errors import InputError
from ._common import (
    _BLOCK,
    DEFAULT_EXCLUSION,
    DEFAULT_WINDOW,
    SIGMA_FLOOR,
    _as_elevation,
    _robust_sigma,
    _windows,
)
from .measure import (
    DEFAULT_ESTIMATOR,
    DEFAULT_TRANSITION,
    _check_estimator,
    _correlate_valid,
    _dilate,
    _grid_filters,
    _step_filter,
    noise_model,
)

#: Block length of the robust local scale of the detectors. [m]
LOCAL_BLOCK = 25.0


class _LocalScale:
    """Robust (MAD) standard deviation of ``values`` per block, interpolated between blocks.

    Only samples with ``keep`` count; a block with fewer than a quarter of its
    samples usable takes ``global_sigma``.  Each block's value is at least
    half the global one (a locally smooth stretch, e.g. an interpolated
    dropout, must not make every small response a detection).  The scale at
    samples ``a..b-1`` is :meth:`at` (a linear interpolation between the block
    centres, evaluated block by block, so no array of the profile's length is
    kept). [same as values]
    """

    def __init__(self, values: NDArray, keep: NDArray | None, block: int,
                 global_sigma: float) -> None:
        n = len(values)
        nb = n // block
        self.constant: float | None = None
        if nb < 2:
            self.constant = float(global_sigma)
            return
        centres = []
        sig = []
        for b in range(nb):
            lo = b * block
            hi = n if b == nb - 1 else (b + 1) * block
            ok = np.isfinite(values[lo:hi])
            if keep is not None:
                ok &= keep[lo:hi]
            centres.append(0.5 * (lo + hi - 1))
            sig.append(_robust_sigma(values[lo:hi][ok]) if ok.sum() >= 0.25 * (hi - lo)
                       else global_sigma)
        sa = np.asarray(sig)
        sa = np.where(np.isfinite(sa), sa, global_sigma)
        self.sigma = np.maximum(sa, max(0.5 * global_sigma, SIGMA_FLOOR))
        self.centres = np.asarray(centres)

    def at(self, a: int, b: int) -> NDArray:
        """The scale at samples ``a .. b - 1``. [same as values]"""
        if self.constant is not None:
            return np.full(b - a, self.constant)
        return np.asarray(np.interp(np.arange(a, b), self.centres, self.sigma))


# ----------------------------------------------------------------------------
# detection
# ----------------------------------------------------------------------------


@dataclass
class DetectionSignals:
    """Per-sample detector outputs (see :func:`detection_signals`)."""

    step: NDArray
    """Two-line step estimate at each sample (approach minus leave); with the GLS estimator the
    better-scoring of a joint at sample ``i`` and a joint midway between ``i`` and ``i + 1``. [m]"""
    dip: NDArray
    """Depth of each sample below the lower of the two line extrapolations (>= 0 is a dip). [m]"""
    z_step: NDArray
    """``step`` over its robust standard deviation. [-]"""
    z_dip: NDArray
    """``dip`` over its robust standard deviation, clipped at 0. [-]"""
    score: NDArray
    """``z_step**2 + z_dip**2``; 0 where the filter touches a NaN. [-]"""
    sigma_step: float
    """Robust standard deviation of ``step`` away from joints. [m]"""
    sigma_dip: float
    """Robust standard deviation of the dip residual away from joints. [m]"""
    noise: tuple[float, float] | None = None
    """``(q, sn2)`` of :func:`noise_model` used by the GLS step detector [m^2/m, m^2];
    None with the plain two-line fit."""


def _half_step(yf: NDArray, wh: NDArray, m: int, bad: NDArray | None, a: int, b: int) -> NDArray:
    """Samples ``a..b-1`` of the half-sample step ``out[i] = sum_k wh[k] yf[i + k - m]``.

    NaN where the filter (``2m + 2`` taps) runs off the profile or where ``bad``;
    computed block by block (each block one direct correlation, the same values as
    over the whole profile). [m]
    """
    n = len(yf)
    out = np.full(b - a, np.nan)
    for a0 in range(a, b, _BLOCK):
        b0 = min(a0 + _BLOCK, b)
        lo, hi = max(a0, m), min(b0, n - m - 1)
        if hi > lo:
            out[lo - a : hi - a] = np.correlate(yf[lo - m : hi + m + 1], wh, mode="valid")
    if bad is not None:
        out[bad[a:b]] = np.nan
    return out


def detection_signals(
    elevation: ArrayLike,
    spacing: float,
    *,
    exclusion: float = DEFAULT_EXCLUSION,
    window: float = DEFAULT_WINDOW,
    estimator: str = DEFAULT_ESTIMATOR,
) -> DetectionSignals:
    """Step and dip detector outputs at every sample; see the module docstring.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations at equal intervals; NaN marks a dropout (interpolated
        for the filters, and every sample whose filter touches one scores 0). [m]
    spacing : float
        Sample interval. [m]
    exclusion, window : float
        Geometry of the two-line step detector (as :func:`measure_faults`). [m]
    estimator : {"gls", "lines"}
        Step detector: generalised least squares under the profile's own
        roughness/noise model (:func:`noise_model`), or the plain two-line fit.

    Returns
    -------
    DetectionSignals
        Step [m], dip [m], their robust z-scores [-], the score [-] and the
        global robust standard deviations [m], all per sample.

    Notes
    -----
    Memory: the five outputs, one more array of the profile's length (the
    half-sample step) and blocks of ``_BLOCK`` samples; every filter and
    element-wise pass runs block by block (the same values as whole-array
    operations).
    """
    y = _as_elevation(elevation)
    dx = check_spacing(spacing)
    e, w = _windows(dx, exclusion, window)
    est = _check_estimator(estimator)
    n = len(y)
    bad = np.isnan(y)
    if bad.all():
        raise InputError("elevation: every sample is NaN")
    yf = y
    if bad.any():
        yf = y.copy()
        idx = np.flatnonzero(bad)
        good = np.flatnonzero(~bad)
        yf[idx] = np.interp(idx, good, y[good])
    q, sn2 = noise_model(y, dx) if est == "gls" else (0.0, 1.0)
    wa, wl, m = _grid_filters(dx, e, w)
    w_step = _step_filter(dx, e, w, q, sn2, m) if est == "gls" else None
    step = np.full(n, np.nan)
    dip = np.full(n, np.nan)
    if n >= len(wa):
        long = len(wa) > 256  # fine spacings: FFT correlations over the whole profile
        ya_all = _correlate_valid(yf, wa) if long else None
        yl_all = _correlate_valid(yf, wl) if long else None
        st_all = _correlate_valid(yf, w_step) if long and w_step is not None else None
        for j0 in range(0, n - 2 * m, _BLOCK):
            j1 = min(j0 + _BLOCK, n - 2 * m)
            seg = yf[j0 : j1 + 2 * m]
            ya = ya_all[j0:j1] if ya_all is not None else np.correlate(seg, wa, mode="valid")
            yl = yl_all[j0:j1] if yl_all is not None else np.correlate(seg, wl, mode="valid")
            if w_step is None:
                step[m + j0 : m + j1] = ya - yl
            elif st_all is not None:
                step[m + j0 : m + j1] = st_all[j0:j1]
            else:
                step[m + j0 : m + j1] = np.correlate(seg, w_step, mode="valid")
            dip[m + j0 : m + j1] = np.minimum(ya, yl) - yf[m + j0 : m + j1]
        del ya_all, yl_all, st_all
    # a sample is unusable if any NaN lies within the filter support
    touched: NDArray | None = None
    if bad.any():
        touched = _dilate(bad, m)
        step[touched] = np.nan
        dip[touched] = np.nan
    del bad
    # robust noise, two passes: exclude +-window about strong responses
    s_step = _robust_sigma(step)
    s_dip = _robust_sigma(dip)
    s_step = max(s_step, SIGMA_FLOOR) if np.isfinite(s_step) else SIGMA_FLOOR
    s_dip = max(s_dip, SIGMA_FLOOR) if np.isfinite(s_dip) else SIGMA_FLOOR
    strong = np.zeros(n, dtype=bool)
    with np.errstate(invalid="ignore"):
        for a in range(0, n, _BLOCK):
            b = min(a + _BLOCK, n)
            strong[a:b] = (np.abs(step[a:b]) > 5 * s_step) | (dip[a:b] > 5 * s_dip)
    near: NDArray | None = None
    if strong.any():
        near = _dilate(strong, m)
        if (~near).sum() > 10:
            s2 = _robust_sigma(step, ~near)
            d2 = _robust_sigma(dip, ~near)
            s_step = max(s2, SIGMA_FLOOR) if np.isfinite(s2) else s_step
            s_dip = max(d2, SIGMA_FLOOR) if np.isfinite(d2) else s_dip
    del strong
    # robust *local* scale: the MAD in blocks of LOCAL_BLOCK, away from strong responses, so
    # that a rougher stretch (a patched or worn section) does not turn into a row of joints
    block = max(int(round(LOCAL_BLOCK / dx)), 10 * (2 * m + 1))
    keep = None if near is None else ~near
    l_step = _LocalScale(step, keep, block, s_step)
    l_dip = _LocalScale(dip, keep, block, s_dip)
    del keep
    sh: NDArray | None = None  # the half-sample step, whole (FFT path) or None
    half: tuple[NDArray, NDArray | None] | None = None  # its filter and NaN support
    sig_h = s_step
    if est == "gls":
        # the same estimator for a joint midway between samples i and i + 1: at coarse
        # spacings it uses the two samples nearest the joint, which the on-sample filter
        # (sample i inside the exclusion zone) leaves out; keep whichever scores higher
        wh = _step_filter(dx, e, w, q, sn2, m, half=True)
        # support of sample i's and of sample i + 1's filter
        h_bad = None if touched is None else touched | np.append(touched[1:], True)
        half = (wh, h_bad)
        if len(wh) > 256:  # fine spacings: one FFT correlation over the whole profile
            sh = np.full(n, np.nan)
            if n >= len(wh):
                sh[m : n - m - 1] = _correlate_valid(yf, wh)
            if h_bad is not None:
                sh[h_bad] = np.nan
            whole = sh
        else:  # block by block, here for its scale and again in the score pass below
            whole = _half_step(yf, wh, m, h_bad, 0, n)
        sig_h = (_robust_sigma(whole) if near is None or (~near).sum() <= 10
                 else _robust_sigma(whole, ~near))
        sig_h = max(sig_h, SIGMA_FLOOR) if np.isfinite(sig_h) else SIGMA_FLOOR
        del whole
    del touched, near
    z_step = np.empty(n)
    z_dip = np.empty(n)
    score = np.empty(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        for a in range(0, n, _BLOCK):
            b = min(a + _BLOCK, n)
            ls = l_step.at(a, b)
            zs = step[a:b] / ls
            zd = np.clip(dip[a:b] / l_dip.at(a, b), 0.0, None)
            sc = zs**2 + zd**2
            sc[~np.isfinite(sc)] = 0.0
            if half is not None:
                shb = sh[a:b] if sh is not None else _half_step(yf, half[0], m, half[1], a, b)
                zh = shb / (ls * (sig_h / s_step))
                zh[~np.isfinite(zh)] = 0.0
                better = zh**2 > sc
                sc = np.where(better, zh**2, sc)
                zs = np.where(better, zh, zs)
                step[a:b] = np.where(better, shb, step[a:b])
            z_step[a:b] = zs
            z_dip[a:b] = zd
            score[a:b] = sc
    return DetectionSignals(step, dip, z_step, z_dip, score, s_step, s_dip,
                            (q, sn2) if est == "gls" else None)


def _local_maxima(score: NDArray, height: float, distance: int) -> NDArray:
    from scipy.signal import find_peaks

    peaks, _ = find_peaks(score, height=height, distance=max(1, distance))
    return peaks


def _refine_position(
    y: NDArray, dx: float, i: int, sig: DetectionSignals, exclusion: float
) -> float:
    """Joint position near sample ``i``: the dip sample, else the centre of the step.

    The step detector is flat within the exclusion zone (the step is excluded
    from both fits there), so the dip search covers
    ``i +- (ceil(exclusion/dx) + 1)``.  Without a dip the position is midway
    across the largest de-trended step in the detected sense; when the step
    is spread over several samples (a transition zone) it is the centre of
    the run of consecutive differences of at least half the largest, searched
    up to ``DEFAULT_TRANSITION`` further out. [m]
    """
    n = len(y)
    r = int(np.ceil(exclusion / dx)) + 1
    lo, hi = max(i - r, 0), min(i + r, n - 1)
    zd = sig.z_dip[lo : hi + 1]
    if zd.size and np.nanmax(zd) >= 3.5:
        return float((lo + int(np.nanargmax(zd))) * dx)
    r_out = r + int(np.ceil(DEFAULT_TRANSITION / dx))
    lo_o, hi_o = max(i - r_out, 0), min(i + r_out, n - 1)
    seg = y[lo_o : hi_o + 1]
    if seg.size < 3 or np.isnan(seg).any():
        return float(i * dx)
    # de-trend by the local slope (median difference over the fitting windows)
    m = max(int(round(DEFAULT_WINDOW / dx)), r_out + 2)
    wide = y[max(i - m, 0) : min(i + m, n - 1) + 1]
    slope = float(np.nanmedian(np.diff(wide))) if wide.size > 2 else 0.0
    sgn = np.sign(sig.step[i]) if np.isfinite(sig.step[i]) and sig.step[i] != 0 else 1.0
    # a positive fault is a drop: the sign-corrected drop of each pair of samples
    drop = -sgn * (np.diff(seg) - slope)
    inner = slice(lo - lo_o, hi - lo_o)  # pairs within the exclusion zone of the peak
    k = (lo - lo_o) + int(np.argmax(drop[inner]))
    half = 0.5 * drop[k]
    a = b = k
    while a - 1 >= 0 and drop[a - 1] >= half:
        a -= 1
    while b + 1 < len(drop) and drop[b + 1] >= half:
        b += 1
    return float((lo_o + 0.5 * (a + b) + 0.5) * dx)


def _refine_positions(
    y: NDArray, dx: float, idx: NDArray, sig: DetectionSignals, exclusion: float
) -> NDArray:
    """:func:`_refine_position` of every joint sample in ``idx``, vectorised. [m]

    The joints whose de-trending window lies inside the profile are placed
    together (one gather of their windows: the same arithmetic as
    :func:`_refine_position`, row by row); the few near the ends one by one.
    """
    idx = np.asarray(idx, dtype=np.int64)
    n = len(y)
    out = np.empty(idx.size)
    r = int(np.ceil(exclusion / dx)) + 1
    r_out = r + int(np.ceil(DEFAULT_TRANSITION / dx))
    m = max(int(round(DEFAULT_WINDOW / dx)), r_out + 2)
    inner = (idx >= m) & (idx <= n - 1 - m)
    for j in np.flatnonzero(~inner):
        out[j] = _refine_position(y, dx, int(idx[j]), sig, exclusion)
    ii = idx[inner]
    if ii.size == 0:
        return out
    res = np.empty(ii.size)
    # the dip sample, where one is seen
    zd = sig.z_dip[ii[:, None] + np.arange(-r, r + 1)[None, :]]
    zd[np.isnan(zd)] = -np.inf
    k_dip = np.argmax(zd, axis=1)
    dip = zd[np.arange(ii.size), k_dip] >= 3.5
    res[dip] = (ii[dip] - r + k_dip[dip]) * dx
    # otherwise the centre of the step: the largest de-trended drop and its run
    rest = np.flatnonzero(~dip)
    i2 = ii[rest]
    seg = y[i2[:, None] + np.arange(-r_out, r_out + 1)[None, :]]
    has_nan = np.isnan(seg).any(axis=1)
    res[rest[has_nan]] = i2[has_nan] * dx
    rest, i2, seg = rest[~has_nan], i2[~has_nan], seg[~has_nan]
    if rest.size:
        wide = np.diff(y[i2[:, None] + np.arange(-m, m + 1)[None, :]], axis=1)
        with np.errstate(invalid="ignore"):
            slope = np.nanmedian(wide, axis=1)
        st = sig.step[i2]
        sgn = np.where(np.isfinite(st) & (st != 0), np.sign(st), 1.0)
        drop = (-sgn)[:, None] * (np.diff(seg, axis=1) - slope[:, None])
        rows = np.arange(rest.size)
        k = (r_out - r) + np.argmax(drop[:, r_out - r : r_out + r], axis=1)
        half = 0.5 * drop[rows, k]
        low = drop < half[:, None]
        cols = np.arange(drop.shape[1])[None, :]
        a = np.where(low & (cols < k[:, None]), cols, -1).max(axis=1) + 1
        b = np.where(low & (cols > k[:, None]), cols, drop.shape[1]).min(axis=1) - 1
        res[rest] = (i2 - r_out + 0.5 * (a + b) + 0.5) * dx
    out[inner] = res
    return out
