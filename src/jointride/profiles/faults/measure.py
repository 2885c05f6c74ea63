"""The fault at a joint: the two-line estimator (GLS under the roughness model), its filters, the
noise model and :func:`measure_faults` (see ``docs/faults.md``, "Measurement")."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...checks import check_spacing
from ...errors import InputError
from ._common import (
    DEFAULT_EXCLUSION,
    DEFAULT_WINDOW,
    FLAG_EDGE,
    FLAG_FEW,
    FLAG_NAN,
    FLAG_OK,
    MIN_SIDE_SAMPLES,
    SIGMA_FLOOR,
    _as_elevation,
    _robust_sigma,
    _windows,
)

# ----------------------------------------------------------------------------
# the two-line estimator
# ----------------------------------------------------------------------------


def side_masks(offsets: ArrayLike, exclusion: float, window: float) -> tuple[NDArray, NDArray]:
    """Which samples belong to the approach and to the leave slab of a joint.

    The one definition used by the detector and by :func:`measure_faults`:
    the approach slab holds the offsets ``s`` (sample position minus joint
    position) with ``exclusion <= -s <= window`` and ``s < 0``; the leave slab
    those with ``exclusion <= s <= window`` and ``s >= 0``.  The two are
    disjoint: with ``exclusion = 0`` a sample exactly at the joint belongs to
    the leave slab (as a station at a slab boundary does when slabs are
    numbered by ``searchsorted(joints, x, side="right")``).  Offsets within
    ``1e-9`` of the window's bounds (relative to the window) count as on them.

    Parameters
    ----------
    offsets : array_like
        Sample positions minus the joint position. [m]
    exclusion : float
        Half-width of the excluded zone about the joint. [m]
    window : float
        Outer edge of each fitting window. [m]

    Returns
    -------
    approach, leave : ndarray of bool
        Masks of the approach-slab and leave-slab samples.
    """
    s = np.asarray(offsets, dtype=float)
    tol = 1e-9 * max(float(window), 1e-300)
    on = np.abs(s) <= tol
    app = (s < 0) & ~on & (-s >= exclusion - tol) & (-s <= window + tol)
    lea = ((s > 0) | on) & (np.where(on, 0.0, s) >= exclusion - tol) & (s <= window + tol)
    return app, lea


def _side_intercept_weights(dist: NDArray, q: float, sn2: float) -> NDArray:
    """Weights giving the GLS intercept at distance 0 of a line through one slab's samples.

    Model (one side of a joint): ``y_i = a + b t_i + r(t_i) + e_i`` with
    ``t_i >= 0`` the distance from the joint, ``r`` a random walk anchored at
    the joint (covariance ``q min(t_i, t_j)``) and ``e`` white noise of
    variance ``sn2 > 0``.  The covariance is ``C = sn2 (I + rho L D L^T)``
    with ``rho = q / sn2``, ``L`` the lower-triangular matrix of ones (a
    cumulative sum) and ``D = diag(t_1, t_2 - t_1, ...)`` over the sorted
    distances, so ``C^-1 = L^-T M^-1 L^-1 / sn2`` with the tridiagonal
    ``M = L^-1 L^-T + rho D`` (diagonal ``1, 2, 2, ...`` plus ``rho D``,
    off-diagonals ``-1``), which is symmetric positive definite for any
    ``rho >= 0``.  ``C^-1 X`` is therefore one banded Cholesky solve
    (O(n)); the 2 x 2 normal equations are solved in closed form with the
    distances scaled by their largest value.  With ``q = 0`` this is the
    ordinary least-squares line.
    """
    from scipy.linalg import solveh_banded

    t = np.asarray(dist, dtype=float)
    order = np.argsort(t, kind="stable")
    ts = t[order]
    n = ts.size
    scale = float(ts[-1]) if n and ts[-1] > 0 else 1.0
    rho = float(q) / float(sn2)
    d = np.diff(ts, prepend=0.0)
    # banded storage (upper form) of M = B B^T + rho D, B the first-difference matrix
    ab = np.zeros((2, n))
    ab[1] = 2.0 + rho * d
    ab[1, 0] = 1.0 + rho * d[0]
    ab[0, 1:] = -1.0
    u = ts / scale
    rhs = np.zeros((n, 2))
    rhs[0, 0] = 1.0  # L^-1 applied to the column of ones
    rhs[:, 1] = np.diff(u, prepend=0.0)  # L^-1 applied to the scaled distances
    z = solveh_banded(ab, rhs, lower=False, check_finite=False)
    cix = z.copy()
    cix[:-1] -= z[1:]  # L^-T z: z_i - z_{i+1}
    a11 = float(cix[:, 0].sum())
    a12 = float(cix[:, 1].sum())
    a22 = float(u @ cix[:, 1])
    det = a11 * a22 - a12 * a12
    if not np.isfinite(det) or det <= 1e-14 * max(a11 * a22, 1e-300):
        raise InputError(
            "fault window: the samples of one slab do not determine a line "
            f"({n} samples at distances {ts[0]:.3g}..{ts[-1]:.3g} m from the joint)"
        )
    w_sorted = (a22 * cix[:, 0] - a12 * cix[:, 1]) / det
    w = np.empty(n)
    w[order] = w_sorted
    return w


def _gls_fault_weights(offsets: NDArray, leave: NDArray, q: float, sn2: float) -> NDArray:
    """Weights giving the fault (approach minus leave line at offset 0) by GLS.

    Model at the offsets ``s`` (``leave`` marks the leave side): one line per
    side, as the plain two-line fit, plus a random walk anchored at the joint
    (independent on the two sides, covariance ``q * min(|s_i|, |s_j|)`` on one
    side) plus white noise ``sn2``.  The sides are independent, so the fault
    is the difference of the two sides' GLS intercepts, each computed in
    O(n) by :func:`_side_intercept_weights`.  ``sn2`` is floored at
    ``SIGMA_FLOOR**2`` so that the system is well posed for any fitted
    levels; with ``q = 0`` these are the plain line-fit weights.
    """
    s = np.asarray(offsets, dtype=float)
    lea = np.asarray(leave, dtype=bool)
    sn2 = max(float(sn2), SIGMA_FLOOR**2)
    q = max(float(q), 0.0) if np.isfinite(q) else 0.0
    w = np.zeros(len(s))
    w[~lea] = _side_intercept_weights(np.abs(s[~lea]), q, sn2)
    w[lea] = -_side_intercept_weights(np.abs(s[lea]), q, sn2)
    return w


def _grid_filters(spacing: float, exclusion: float, window: float) -> tuple[NDArray, NDArray, int]:
    """FIR weights (length 2m+1, centred) of the approach and leave line extrapolations."""
    m = int(np.floor((window + 1e-9) / spacing))
    s = np.arange(-m, m + 1) * spacing
    app, lea = side_masks(s, exclusion, window)
    wa = np.zeros(len(s))
    wl = np.zeros(len(s))
    wa[app] = _side_intercept_weights(np.abs(s[app]), 0.0, 1.0)
    wl[lea] = _side_intercept_weights(np.abs(s[lea]), 0.0, 1.0)
    return wa, wl, m


def _step_filter(dx: float, exclusion: float, window: float, q: float, sn2: float, m: int,
                 half: bool = False) -> NDArray:
    """FIR weights of the GLS fault estimate for a joint at a sample (or midway to the next).

    ``out[i] = sum_k w[k] y[i + k - m]`` is the fault :func:`measure_faults`
    gives (without the transition search) for a joint at ``i * dx``, or at
    ``(i + 0.5) * dx`` with ``half=True`` (then ``len(w) = 2m + 2``); the
    samples are split into slabs by :func:`side_masks`, as there.
    """
    k = (np.arange(2 * m + 2) - m - 0.5) * dx if half else np.arange(-m, m + 1) * dx
    app, lea = side_masks(k, exclusion, window)
    use = app | lea
    wf = np.zeros(len(k))
    wf[use] = _gls_fault_weights(k[use], lea[use], q, sn2)
    return wf


def _correlate_valid(y: NDArray, w: NDArray) -> NDArray:
    """``out[i] = sum_k w[k] y[i + k]`` over the complete positions (FFT for long filters)."""
    if len(w) <= 256:
        return np.correlate(y, w, mode="valid")
    from scipy.signal import oaconvolve

    ref = float(np.median(y))  # FFT round-off scales with |y|: remove the level first
    return np.asarray(oaconvolve(y - ref, w[::-1], mode="valid")) + ref * float(w.sum())


def _filter(y: NDArray, w: NDArray, m: int) -> NDArray:
    """Centred correlation ``out[i] = sum_k w[k] y[i + k - m]``, NaN where incomplete."""
    out = np.full(len(y), np.nan)
    if len(y) >= len(w):
        out[m : len(y) - m] = _correlate_valid(y, w)
    return out


def _dilate(mask: NDArray, m: int) -> NDArray:
    """``True`` within ``m`` samples of any ``True`` of ``mask`` (O(n), a running maximum)."""
    from scipy.ndimage import maximum_filter1d

    if m <= 0:
        return np.asarray(mask, dtype=bool).copy()
    return np.asarray(maximum_filter1d(mask.view(np.uint8) if mask.dtype == bool else
                                       mask.astype(np.uint8), 2 * m + 1, mode="constant",
                                       cval=0) > 0)


#: Step estimators: generalised least squares under the roughness model, or plain line fits.
ESTIMATORS = ("gls", "lines")
#: Default step estimator.
DEFAULT_ESTIMATOR = "gls"
#: Longest lag used when fitting the roughness/noise model to the profile's increments. [m]
NOISE_MODEL_LAG = 0.10
#: Most lags used by the noise model (geometrically spaced when there are more). [-]
NOISE_MODEL_MAX_LAGS = 24


def _check_estimator(estimator: Any) -> str:
    if estimator not in ESTIMATORS:
        raise InputError(f"estimator={estimator!r}: expected one of {ESTIMATORS}")
    return str(estimator)


def resolution(elevation: ArrayLike) -> float:
    """Elevation resolution of a profile: its smallest non-zero step between samples. [m]

    Profilers write quantised elevations (e.g. 0.001 in, 0.01 mm); the
    smallest non-zero difference between consecutive finite samples is the
    quantisation step when one is present (on unquantised data it is merely
    small).  A quantised signal carries at least the quantisation noise of
    variance ``step**2 / 12`` (uniform rounding error; Widrow & Kollar,
    *Quantization Noise*, 2008, ch. 4), which floors the white-noise level
    of :func:`noise_model`.  Returns 0 for a constant profile.

    Parameters
    ----------
    elevation : array_like
        Profile elevations; NaN marks a dropout. [m]

    Returns
    -------
    float
        The smallest non-zero absolute difference of consecutive samples. [m]
    """
    y = _as_elevation(elevation)
    d = np.abs(np.diff(y))
    d = d[np.isfinite(d) & (d > 0)]
    return float(d.min()) if d.size else 0.0


def noise_model(elevation: ArrayLike, spacing: float) -> tuple[float, float]:
    """Roughness and measurement-noise levels of a profile, robustly. [m^2/m, m^2]

    Model: elevation = random walk (ISO 8608 roughness with waviness 2 has a
    displacement spectrum ~ n^-2, i.e. a white slope) + white noise, so the
    increments over ``k`` samples have variance ``k * dx * q + 2 * sn2``.
    The robust (MAD) variances of the increments for lags up to
    ``NOISE_MODEL_LAG`` (at least two lags; at most ``NOISE_MODEL_MAX_LAGS``,
    geometrically spaced) are fitted by least squares; joints and grooves are
    outliers of the increments and hardly count.

    Parameters
    ----------
    elevation : array_like
        Profile elevations; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]

    Returns
    -------
    q : float
        Random-walk variance per metre, >= 0. [m^2/m]
    sn2 : float
        White-noise variance, at least the quantisation noise ``step**2/12``
        of the data's own resolution (:func:`resolution`) and
        ``SIGMA_FLOOR**2``, so that it is never 0. [m^2]
    """
    y = _as_elevation(elevation)
    dx = check_spacing(spacing)
    floor = max(SIGMA_FLOOR**2, resolution(y) ** 2 / 12.0)
    n_lag = max(2, int(round(NOISE_MODEL_LAG / dx)))
    n_lag = min(n_lag, max(2, len(y) // 4))
    if len(y) <= n_lag + 2:
        return 0.0, floor
    if n_lag > NOISE_MODEL_MAX_LAGS:
        ks = np.unique(np.round(np.geomspace(1, n_lag, NOISE_MODEL_MAX_LAGS)).astype(int))
    else:
        ks = np.arange(1, n_lag + 1)
    v = np.array([_robust_sigma(y[k:] - y[:-k]) ** 2 for k in ks])
    if not np.all(np.isfinite(v)):
        return 0.0, floor
    a = np.column_stack([ks * dx, np.full(len(ks), 2.0)])
    # scale the columns: lags times dx can be 1e-6 m or 10 m, the noise column is 2
    cs = np.abs(a).max(axis=0)
    coef = np.linalg.lstsq(a / cs, v, rcond=None)[0] / cs
    q, sn2 = float(coef[0]), float(coef[1])
    if not np.isfinite(q) or q < 0:
        q = 0.0
    if not np.isfinite(sn2):
        sn2 = 0.0
    return q, max(sn2, floor)


#: Default largest extra exclusion tried for a step spread over a transition zone. [m]
DEFAULT_TRANSITION = 0.06
#: One-sided z a wider exclusion must beat to be preferred (spread step detected). [-]
TRANSITION_Z = 2.0


def _exclusion_steps(dx: float, exclusion: float, transition: float) -> NDArray:
    """Exclusions tried at each joint: ``exclusion`` then wider, up to ``+ transition``. [m]"""
    if transition <= 0:
        return np.array([exclusion])
    h = max(dx, 0.0125)
    k = int(np.floor(transition / h + 1e-9))
    return exclusion + h * np.arange(k + 1)


def _side_weights_rows(t: NDArray, q: float, sn2: float) -> NDArray:
    """:func:`_side_intercept_weights` of many slabs at once, each row one slab. [-]

    ``t`` holds each row's distances from its joint in ascending order (all rows
    the same number of samples); the tridiagonal system of
    :func:`_side_intercept_weights` is solved row-wise by the Thomas algorithm
    (the matrix is symmetric, diagonally dominant, so no pivoting is needed),
    vectorised over the rows.  Returns the weights in the same order.
    """
    rows, n = t.shape
    scale = t[:, -1].copy()
    scale[~(scale > 0)] = 1.0
    rho = float(q) / float(sn2)
    d = np.diff(t, axis=1, prepend=0.0)
    diag = 2.0 + rho * d
    diag[:, 0] = 1.0 + rho * d[:, 0]
    u = t / scale[:, None]
    r1 = np.diff(u, axis=1, prepend=0.0)  # L^-1 applied to the scaled distances
    cp = np.empty((rows, n))
    z0 = np.empty((rows, n))  # right-hand side e_0 (L^-1 applied to the ones)
    z1 = np.empty((rows, n))
    den = diag[:, 0].copy()
    cp[:, 0] = -1.0 / den
    z0[:, 0] = 1.0 / den
    z1[:, 0] = r1[:, 0] / den
    for i in range(1, n):  # forward sweep, off-diagonals -1
        den = diag[:, i] + cp[:, i - 1]
        cp[:, i] = -1.0 / den
        z0[:, i] = z0[:, i - 1] / den
        z1[:, i] = (r1[:, i] + z1[:, i - 1]) / den
    for i in range(n - 2, -1, -1):  # back substitution
        z0[:, i] -= cp[:, i] * z0[:, i + 1]
        z1[:, i] -= cp[:, i] * z1[:, i + 1]
    z0[:, :-1] -= z0[:, 1:].copy()  # L^-T z: z_i - z_{i+1}
    z1[:, :-1] -= z1[:, 1:].copy()
    a11 = z0.sum(axis=1)
    a12 = z1.sum(axis=1)
    a22 = (u * z1).sum(axis=1)
    det = a11 * a22 - a12 * a12
    bad = ~np.isfinite(det) | (det <= 1e-14 * np.maximum(a11 * a22, 1e-300))
    if bad.any():
        ts = t[int(np.argmax(bad))]
        raise InputError(
            "fault window: the samples of one slab do not determine a line "
            f"({n} samples at distances {ts[0]:.3g}..{ts[-1]:.3g} m from the joint)"
        )
    return np.asarray((a22[:, None] * z0 - a12[:, None] * z1) / det[:, None])


def _side_variance_rows(dist: NDArray, w: NDArray, q: float, sn2: float) -> NDArray:
    """Variance of ``w @ y`` for one side of many joints, one row each. [m^2]

    Under the random-walk-plus-noise model of :func:`_side_intercept_weights`,
    ``var = sn2 sum w_i^2 + q sum_k d_k (sum_{t_i >= t_k} w_i)^2`` over each
    row's sorted distances ``t`` (``w^T L D L^T w`` in that notation), O(n)
    per row; the rows need not be sorted.
    """
    order = np.argsort(dist, axis=1, kind="stable")
    ts = np.take_along_axis(dist, order, axis=1)
    ws = np.take_along_axis(w, order, axis=1)
    d = np.diff(ts, axis=1, prepend=0.0)
    tail = np.cumsum(ws[:, ::-1], axis=1)[:, ::-1]
    return np.asarray(sn2 * (ws * ws).sum(axis=1) + q * (d * tail**2).sum(axis=1))


def _measure(
    y: NDArray,
    dx: float,
    joints: NDArray,
    exclusion: float,
    window: float,
    estimator: str = DEFAULT_ESTIMATOR,
    transition: float = 0.0,
    noise: tuple[float, float] | None = None,
) -> tuple[NDArray, list[str], NDArray]:
    """Faults, flags and the exclusion used at each joint (see :func:`measure_faults`).

    Vectorised over the joints: the joints whose windows have the same extents
    (relative to their first sample) and the same approach/leave masks at every
    exclusion are measured together, each with the weights of its own offsets
    (one row-wise tridiagonal solve per side and exclusion, not one call per
    joint).  ``noise`` is the profile's :func:`noise_model` when the caller
    already has it.
    """
    n = len(y)
    xj = np.asarray(joints, dtype=float)
    nj = len(xj)
    faults = np.full(nj, np.nan)
    used = np.full(nj, np.nan)
    if nj == 0:
        return faults, [], used
    if estimator == "gls" or transition > 0:
        qv, sv = noise if noise is not None else noise_model(y, dx)
    else:
        qv, sv = 0.0, 1.0
    q, sn2 = (qv, sv) if estimator == "gls" else (0.0, 1.0)
    excl = _exclusion_steps(dx, exclusion, transition)
    ne = len(excl)
    w_outs = [window + (float(e) - exclusion) for e in excl]  # the same window length each
    lo = np.stack([np.ceil((xj - wo - 1e-9) / dx) for wo in w_outs], axis=1)
    hi = np.stack([np.floor((xj + wo + 1e-9) / dx) for wo in w_outs], axis=1)
    edge = (lo < 0) | (hi > n - 1)  # (joints, exclusions)
    code = np.zeros(nj, dtype=np.int8)  # 0 ok, 1 edge, 2 NaN, 3 too few (at exclusion 0)
    code[edge[:, 0]] = 1
    n_valid = np.where(edge.any(axis=1), np.argmax(edge, axis=1), ne)
    inside = np.flatnonzero(~edge[:, 0])
    if inside.size:
        lo_i = lo[inside].astype(np.int64)
        hi_i = hi[inside].astype(np.int64)
        # window extents relative to the first sample at the narrowest exclusion
        key = np.column_stack([lo_i - lo_i[:, :1], hi_i - lo_i[:, :1]])
        for rows in _groups(key):
            members = inside[rows]
            # the masks of every exclusion split the group further (joints whose offsets
            # straddle a mask's edge differently)
            pattern = np.concatenate(
                [np.concatenate(side_masks((lo_i[rows, k][:, None] + np.arange(
                    hi_i[rows[0], k] - lo_i[rows[0], k] + 1)[None, :]) * dx
                    - xj[members][:, None], float(excl[k]), w_outs[k]), axis=1)
                 for k in range(ne)], axis=1)
            for sub in _groups(pattern):
                _measure_rows(y, dx, xj, members[sub], lo, hi, excl, w_outs, q, sn2, qv, sv,
                              n_valid, code, faults, used)
    names = (FLAG_OK, FLAG_EDGE, FLAG_NAN, FLAG_FEW)
    return faults, [names[c] for c in code], used


def _groups(key: NDArray) -> list[NDArray]:
    """Row indices of ``key`` grouped by equal rows (each row compared as its bytes)."""
    k = np.packbits(key, axis=1) if key.dtype == bool else key
    k = np.ascontiguousarray(k)
    rows = k.view(np.dtype((np.void, k.dtype.itemsize * k.shape[1]))).ravel()
    _, group = np.unique(rows, return_inverse=True)
    group = np.asarray(group).ravel()
    order = np.argsort(group, kind="stable")
    return np.split(order, np.flatnonzero(np.diff(group[order])) + 1)


def _measure_rows(y: NDArray, dx: float, xj: NDArray, members: NDArray, lo: NDArray,
                  hi: NDArray, excl: NDArray, w_outs: list[float], q: float, sn2: float,
                  qv: float, sv: float, n_valid: NDArray, code: NDArray, faults: NDArray,
                  used: NDArray) -> None:
    """:func:`_measure` for joints of one window layout and mask pattern (in place)."""
    r = int(members[0])
    ne = len(excl)
    sn2 = max(float(sn2), SIGMA_FLOOR**2)
    q = max(float(q), 0.0) if np.isfinite(q) else 0.0
    sv_f = max(float(sv), SIGMA_FLOOR**2)
    qv_f = max(float(qv), 0.0) if np.isfinite(qv) else 0.0
    # per exclusion: offsets (rows x window), leave mask, used columns, full-window weights
    layouts: list[tuple[NDArray, NDArray, NDArray]] = []
    est = np.full((members.size, ne), np.nan)
    valid = n_valid[members].copy()
    for k in range(ne):
        alive = valid > k
        if not alive.any():
            break
        lo_k = lo[members, k].astype(np.int64)
        width = int(hi[r, k] - lo[r, k]) + 1
        xs = (lo_k[:, None] + np.arange(width)[None, :]) * dx - xj[members][:, None]
        app, lea = side_masks(xs[0], float(excl[k]), w_outs[k])  # the same in every row
        use = app | lea
        rows = np.flatnonzero(alive)
        ys = y[lo_k[rows][:, None] + np.flatnonzero(use)[None, :]]
        bad = np.isnan(ys).any(axis=1)
        if k == 0:
            code[members[rows[bad]]] = 2
        valid[rows[bad]] = k
        if app.sum() < MIN_SIDE_SAMPLES or lea.sum() < MIN_SIDE_SAMPLES:
            if k == 0:
                code[members[rows[~bad]]] = 3
            valid = np.minimum(valid, k)
            break
        full = np.zeros(xs.shape)
        ca, cl = np.flatnonzero(app), np.flatnonzero(lea)
        # approach distances grow towards the window's start, leave ones towards its end
        full[:, ca[::-1]] = _side_weights_rows(-xs[:, ca[::-1]], q, sn2)
        full[:, cl] = -_side_weights_rows(xs[:, cl], q, sn2)
        layouts.append((xs, lea, full))
        est[rows, k] = (full[rows][:, use] * ys).sum(axis=1)
    # the narrowest exclusion that no wider one beats: a step spread over a transition
    # zone puts samples between the two slab levels, which pulls the narrow estimate
    # towards zero; a wider exclusion is preferred only when its estimate exceeds the
    # narrow one, in its own sense, by TRANSITION_Z standard deviations of their
    # difference under the roughness model (a one-sided test)
    pick = np.full(members.size, -1)
    for b in range(ne):
        open_ = (pick < 0) & (valid > b)
        if not open_.any():
            break
        beaten = np.zeros(members.size, dtype=bool)
        for a in range(b + 1, int(valid[open_].max())):
            xs_a, lea_a, w_a = layouts[a]
            xs_b, _, w_b = layouts[b]
            off = int(round((xs_b[0, 0] - xs_a[0, 0]) / dx))  # the wider window holds the other
            wd = w_a.copy()
            wd[:, off : off + w_b.shape[1]] -= w_b
            dist = np.abs(xs_a)
            var = (_side_variance_rows(dist[:, ~lea_a], wd[:, ~lea_a], qv_f, sv_f)
                   + _side_variance_rows(dist[:, lea_a], wd[:, lea_a], qv_f, sv_f))
            sd = np.sqrt(np.maximum(var, 0.0))
            fa, fb = est[:, a], est[:, b]
            with np.errstate(invalid="ignore"):
                beaten |= (valid > a) & (np.sign(fa) * (fa - fb) > TRANSITION_Z * sd)
        pick[open_ & ~beaten] = b
    ok = pick >= 0
    faults[members[ok]] = est[ok, pick[ok]]
    used[members[ok]] = excl[pick[ok]]


def _transition(transition: Any) -> float:
    try:
        t = float(transition)
    except (TypeError, ValueError):
        raise InputError(f"transition={transition!r}: expected a distance >= 0 m") from None
    if not np.isfinite(t) or t < 0 or t > 1.0:
        raise InputError(f"transition={transition!r}: expected a distance in 0..1 m")
    return t


def _check_joints(joints: ArrayLike) -> NDArray:
    try:
        xj = np.atleast_1d(np.asarray(joints, dtype=float))
    except (TypeError, ValueError):
        raise InputError("joints: expected an array of joint positions in metres") from None
    if xj.ndim != 1:
        raise InputError(f"joints: expected a 1-D array of positions [m], got shape {xj.shape}")
    if not np.all(np.isfinite(xj)):
        bad = int(np.flatnonzero(~np.isfinite(xj))[0])
        raise InputError(f"joints[{bad}]={xj[bad]!r}: expected a finite position in metres")
    return xj


def measure_faults(
    elevation: ArrayLike,
    spacing: float,
    joints: ArrayLike,
    *,
    exclusion: float = DEFAULT_EXCLUSION,
    window: float = DEFAULT_WINDOW,
    estimator: str = DEFAULT_ESTIMATOR,
    transition: float = DEFAULT_TRANSITION,
    return_flags: bool = False,
) -> NDArray | tuple[NDArray, list[str]]:
    """Fault at each joint, approach minus leave slab end (AASHTO R 36 sign). [m]

    A least-squares line is fitted to the approach-slab samples ``x`` with
    ``exclusion <= x_j - x <= window`` and another to the leave-slab samples
    with ``exclusion <= x - x_j <= window``; the fault is the approach line
    minus the leave line, both evaluated at the joint ``x_j``.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations at equal intervals; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    joints : array_like
        Joint positions, measured from the first sample. [m]
    exclusion : float
        Half-width of the zone about the joint left out of both fits. [m]
    window : float
        Outer edge of each fitting window, measured from the joint. [m]
    estimator : {"gls", "lines"}
        ``"gls"`` (default): the two lines are fitted by generalised least
        squares with the covariance of the profile's own roughness (a random
        walk) and noise, estimated by :func:`noise_model`; ``"lines"``:
        ordinary least squares.  Both are exact for two lines plus a step.
    transition : float
        Largest widening of the exclusion tried for a step spread over a
        transition zone (anti-alias filtered profilers, rounded or spalled
        slab ends): the fault is also estimated with exclusions up to
        ``exclusion + transition`` (steps of ``max(spacing, 12.5 mm)``, the
        window's outer edge moved out by the same amount) and the narrowest
        exclusion that no wider one beats by ``TRANSITION_Z`` standard
        deviations (one-sided, in the wider estimate's sense, under the
        :func:`noise_model` covariance) is used.  0 switches this off. [m]
    return_flags : bool
        Also return one flag per joint: ``"ok"``, ``"nan_in_window"``,
        ``"window_off_profile"`` or ``"too_few_samples"``.

    Returns
    -------
    ndarray
        Faults; NaN where the flag is not ``"ok"``. [m]
    """
    y = _as_elevation(elevation)
    dx = check_spacing(spacing)
    e, w = _windows(dx, exclusion, window)
    xj = _check_joints(joints)
    est = _check_estimator(estimator)
    tr = _transition(transition)
    faults, flags, _ = _measure(y, dx, xj, e, w, est, tr)
    if return_flags:
        return faults, flags
    return faults
