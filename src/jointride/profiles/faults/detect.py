"""Joint detection: candidates, the jointed-or-not verdict, the grid filter and the search of
predicted windows (:func:`find_joints`, :func:`detect_joints`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...checks import check_positive, check_spacing
from ...errors import InputError
from ._common import (
    _BLOCK,
    DEFAULT_ASSIST_THRESHOLD,
    DEFAULT_EXCLUSION,
    DEFAULT_MIN_SPACING,
    DEFAULT_SLAB_TOLERANCE,
    DEFAULT_THRESHOLD,
    DEFAULT_WINDOW,
    _as_elevation,
)
from .layout import (
    ASSIST_FALSE_RATE,
    MIN_PERIODIC_FRACTION,
    MIN_PERIODIC_GAPS,
    MIN_PERIODICITY_Z,
    THRESHOLD_LEVELS,
    WALK_MISSES,
    JointEvidence,
    _fits_anchors,
    _grid_residual,
    _on_grid,
    _spacing_tolerance,
    distances_near,
    estimate_slab_length,
    periodicity,
)
from .measure import DEFAULT_ESTIMATOR
from .pattern import (
    PERIOD_RANGE,
    Pattern,
    as_pattern,
    assign_phases,
    fill_layout,
    pattern_from_anchors,
    pattern_periodicity,
    period_partners,
    snap_predicted,
)
from .signals import DetectionSignals, _local_maxima, _refine_positions, detection_signals


def _n_candidates(n: int) -> str:
    return "1 strong candidate is" if n == 1 else f"the {n} strong candidates are"


@dataclass
class JointDetection:
    """Joints found in a profile, the slab length used and the evidence (:func:`find_joints`)."""

    positions: NDArray
    """Joint positions from the first sample, ascending. [m]"""
    slab_length: float | None
    """Slab length used (given or estimated; None when none was found). [m]"""
    evidence: JointEvidence
    """Whether the profile is jointed, and why."""
    noise: tuple[float, float] | None = None
    """``(q, sn2)`` of :func:`noise_model` when the GLS detector computed it [m^2/m, m^2]."""
    origin: list[str] | None = None
    """How each joint was found: ``"detected"`` (its step or groove stands out), ``"predicted"``
    (where the layout puts a joint whose step is too small to detect), ``"crack"`` (a faulted
    transverse crack between the joints of a jointed layout)."""


def find_joints(
    elevation: ArrayLike,
    spacing: float,
    *,
    slab_length: float | None = None,
    threshold: float = DEFAULT_THRESHOLD,
    assist_threshold: float = DEFAULT_ASSIST_THRESHOLD,
    exclusion: float = DEFAULT_EXCLUSION,
    window: float = DEFAULT_WINDOW,
    min_spacing: float = DEFAULT_MIN_SPACING,
    slab_tolerance: float = DEFAULT_SLAB_TOLERANCE,
    use_periodicity: bool = True,
    assume_jointed: bool = False,
    estimator: str = DEFAULT_ESTIMATOR,
    pattern: Any = None,
    cracks: bool = True,
    crack_threshold: float | None = None,
    jointed: bool | None = None,
    _depth: int = 0,
) -> JointDetection:
    """Decide whether a profile is a jointed pavement, and find its joints.

    1. Local maxima of the detector score ``S`` (:func:`detection_signals`,
       normalised by robust local statistics) at least ``min_spacing`` apart;
       those with ``sqrt(S) >= level * threshold`` are the strong candidates,
       the level (``THRESHOLD_LEVELS``, 1 to 3) chosen where they are the most
       periodic (largest z in step 3): heavy-tailed roughness puts many
       candidates just above the threshold, while joints stand above it.
    2. Slab length: the given one, or :func:`estimate_slab_length` of the
       strong candidates.
    3. Jointed or not (:func:`periodicity`): a jointed pavement puts its
       strong candidates at multiples of the slab length; the fraction of
       consecutive gaps that fit must be at least ``MIN_PERIODIC_FRACTION``,
       exceed the fraction expected for aperiodic candidates of the same
       density with a binomial z of at least ``MIN_PERIODICITY_Z``, over at
       least ``MIN_PERIODIC_GAPS`` gaps.  Otherwise no joints are listed
       (asphalt, continuously reinforced concrete, or too little evidence)
       and the evidence says why.
    4. On a jointed profile only strong candidates on the grid (another strong
       candidate 1-3 slab lengths away) are joints; isolated events are not.
       Missed joints are then sought inside the windows the slab length
       predicts (``_assist``) with a threshold at least ``assist_threshold``
       and high enough that the profile's own off-grid local maxima would
       give fewer than ``ASSIST_FALSE_RATE`` false joints per window.
    5. Each joint is placed on its groove (dip) or at the centre of its step.

    With ``slab_length`` given, detection is constrained to that grid (no
    other length is tried); ``assume_jointed=True`` skips step 3 (and keeps
    the off-grid strong candidates, the behaviour before the verdict existed).

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations at equal intervals; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    slab_length : float, optional
        Nominal slab (joint) spacing. [m]
    threshold, assist_threshold : float
        ``sqrt(S)`` on its own evidence and inside a predicted window. [-]
    exclusion, window : float
        Geometry of the step detector (as :func:`measure_faults`). [m]
    min_spacing : float
        Minimum distance between two joints. [m]
    slab_tolerance : float
        Largest half-width of a predicted window, as a fraction of the slab
        length. [-]
    use_periodicity : bool
        Use the slab length to look for missed joints.
    assume_jointed : bool
        List joints without deciding whether the profile is jointed.
    estimator : {"gls", "lines"}
        Step detector (see :func:`detection_signals`).
    pattern : Pattern or sequence of float, optional
        Repeating slab lengths, in order (e.g. 12-13-19-18 ft as ``(3.6576, 3.9624, 5.7912,
        5.4864)``): detection is constrained to that layout. [m]
    cracks : bool
        Also list faulted transverse cracks between the joints (flag ``"crack"``).
    crack_threshold : float, optional
        ``sqrt(S)`` a crack's step must reach [default: the strong candidates' level, which
        heavy-tailed roughness raises; a lower one, e.g. ``threshold``, where the cracks are
        confirmed otherwise, as :func:`~jointride.profiles.faults.survey_wheel_paths` does
        across the wheel paths]. [-]
    jointed : bool, optional
        The verdict when it is known from elsewhere (``True``: jointed, e.g. by the
        candidates both wheel paths show, :func:`~jointride.profiles.faults.survey_wheel_paths`;
        the grid filter and the layout still apply, unlike ``assume_jointed``); default: decided
        here.
    _depth : int
        Internal: the depth of the profile's segmentation into layouts (a stretch of
        another layout is looked at again on its own, at most
        :data:`MAX_LAYOUT_DEPTH` deep).

    Returns
    -------
    JointDetection
    """
    depth = _depth
    jointed_given = bool(jointed)  # the verdict from elsewhere; `jointed` is decided below
    y = _as_elevation(elevation)
    dx = check_spacing(spacing)
    t_hi = check_positive(threshold, "threshold", "")
    t_lo = check_positive(assist_threshold, "assist_threshold", "")
    if t_lo > t_hi:
        raise InputError(
            f"assist_threshold={assist_threshold!r}: expected a value <= threshold={threshold!r}"
        )
    min_sp = check_positive(min_spacing, "min_spacing")
    tol_frac = check_positive(slab_tolerance, "slab_tolerance", "(fraction of the slab length)")
    if tol_frac >= 0.5:
        raise InputError(f"slab_tolerance={slab_tolerance!r}: expected a fraction < 0.5")
    given = slab_length is not None
    if slab_length is not None:
        slab_length = check_positive(slab_length, "slab_length")
        if slab_length < min_sp:
            raise InputError(
                f"slab_length={slab_length!r}: expected at least min_spacing={min_sp} m"
            )
    sig = detection_signals(y, dx, exclusion=exclusion, window=window, estimator=estimator)
    span = max((len(y) - 1) * dx, dx)
    peaks = _local_maxima(sig.score, t_lo**2, int(round(min_sp / dx)))
    strong = peaks[sig.score[peaks] >= t_hi**2]
    xs = strong * dx
    # percentiles of |z_step| over its finite values, in place (z_step is not used again):
    # NaN moved past the finite values by a partition, then the finite part's percentiles
    az = sig.z_step
    np.abs(az, out=az)
    n_fin = len(az)
    for a in range(0, len(az), _BLOCK):
        blk = az[a : a + _BLOCK]
        nan_blk = np.isnan(blk)
        n_fin -= int(np.count_nonzero(nan_blk))
        blk[nan_blk] = np.inf
    if 0 < n_fin < len(az):
        az.partition(n_fin)
    p99, p999 = ((float(v) for v in np.percentile(az[:n_fin], [99, 99.9],
                                                   overwrite_input=True))
                 if n_fin else (float("nan"), float("nan")))
    del az
    nan = float("nan")

    def test_level(cands: NDArray) -> tuple[float | None, float, float, float, float]:
        xc = cands * dx
        lc = slab_length
        if lc is None:
            lc = estimate_slab_length(xc, min_fit_fraction=0.2)
            if lc is not None and lc < min_sp:
                lc = None
        if lc is None:
            return None, nan, nan, nan, nan
        tc = _spacing_tolerance(xc, lc, tol_frac, dx)
        fc, f0c, zc = periodicity(xc, lc, tc, span)
        return lc, tc, fc, f0c, zc

    # the profile's own tails decide which candidates are strong: the level (threshold times
    # LEVELS) whose candidates are the most periodic; heavy-tailed roughness puts many
    # candidates just above the threshold, the joints' steps stand above it
    length, tol, frac, frac0, z = test_level(strong)
    t_strong = t_hi
    if not assume_jointed:
        for factor in THRESHOLD_LEVELS[1:]:
            cands = peaks[sig.score[peaks] >= (factor * t_hi) ** 2]
            if cands.size < MIN_PERIODIC_GAPS + 1:
                break
            res = test_level(cands)
            if res[0] is not None and np.isfinite(res[4]) and (not np.isfinite(z) or res[4] > z):
                strong = cands
                t_strong = factor * t_hi
                length, tol, frac, frac0, z = res
    xs = strong * dx
    on = np.ones(strong.size, dtype=bool)
    if length is not None:
        on = _on_grid(xs, length, tol)
    n_gaps = max(strong.size - 1, 0)
    if assume_jointed:
        jointed, reason = True, "assumed jointed (assume_jointed=True)"
        on = np.ones(strong.size, dtype=bool)
    elif strong.size == 0:
        jointed, reason = False, "no joints found: no step or groove stands out of the roughness"
    elif length is None:
        jointed = False
        reason = (f"no joints found: {_n_candidates(strong.size)} not periodic "
                  "(no slab length fits)")
    elif n_gaps < MIN_PERIODIC_GAPS:
        jointed = False
        reason = (f"no joints found: {_n_candidates(strong.size)} too few to show a "
                  f"slab length (at least {MIN_PERIODIC_GAPS + 1} needed)")
    elif z < MIN_PERIODICITY_Z or (frac < MIN_PERIODIC_FRACTION and on.mean() < 0.5):
        # (long slabs with many faulted cracks between the joints break the consecutive gaps
        # but leave most strong candidates on the grid: jointed when at least half are on it)
        jointed = False
        reason = (f"no joints found: {100 * frac:.0f} % of the gaps between strong candidates "
                  f"fit a slab length of {length:.2f} m, against {100 * frac0:.0f} % by chance "
                  f"(z = {z:.1f}; jointed needs >= {100 * MIN_PERIODIC_FRACTION:.0f} % and "
                  f"z >= {MIN_PERIODICITY_Z:g})")
    else:
        jointed = True
        reason = (f"jointed: {100 * frac:.0f} % of the gaps between strong candidates fit a slab "
                  f"length of {length:.2f} m, against {100 * frac0:.0f} % by chance "
                  f"(z = {z:.1f})")
        if frac < MIN_PERIODIC_FRACTION:
            reason += (f"; {100 * on.mean():.0f} % of them lie on its grid (the others between "
                       "the joints: cracks or other events)")
    if jointed_given and not jointed and not assume_jointed and length is not None \
            and strong.size:
        jointed = True
        reason = (f"jointed, as given (a verdict from elsewhere); this profile alone: "
                  f"{reason}")
    sc = np.sqrt(sig.score[strong])
    on_p50 = float(np.median(sc[on])) if on.any() else nan
    off_p50 = float(np.median(sc[~on])) if (~on).any() else nan
    t_eff = t_lo
    accepted: set[int] = set()
    if jointed:
        accepted = set(int(i) for i in strong[on])
        if not assume_jointed and t_strong > t_hi:
            # candidates between the threshold and the verdict's level join when they fit the
            # grid of the on-grid strong ones (anchored to them, not to each other)
            rest = peaks[(sig.score[peaks] >= t_hi**2) & (sig.score[peaks] < t_strong**2)]
            if length is not None:
                fit = _fits_anchors(rest * dx, strong[on] * dx, length, tol)
                accepted |= set(int(i) for i in rest[fit])
    pat: Pattern | None = None
    layout_doc: dict[str, Any] | None = None
    # (uniform slabs whose gaps fit, 80 % of them within 0.2 m, need no pattern search)
    if not assume_jointed and use_periodicity and (pattern is not None or not given) and (
            pattern is not None or not jointed or tol > 0.2 or frac < 0.8):
        hyp = _pattern_hypothesis(peaks, sig.score, dx, span, t_hi, pattern, tol_frac,
                                  (length, tol, frac, frac0, z) if jointed else None)
        if hyp is not None:
            pat, p_tol, p_frac, p_frac0, p_z, p_strong, p_level = hyp
            jointed, length, tol, frac, frac0, z = True, None, p_tol, p_frac, p_frac0, p_z
            strong, t_strong = p_strong, p_level
            xs = strong * dx
            on = period_partners(xs, pat.period, tol) >= 2
            reason = (f"jointed: {100 * frac:.0f} % of the gaps between strong candidates fit "
                      f"the {pat.describe()}, against {100 * frac0:.0f} % by chance "
                      f"(z = {z:.1f})")
            accepted = set(int(i) for i in strong[on])
            rest = peaks[(sig.score[peaks] >= t_hi**2) & (sig.score[peaks] < t_strong**2)]
            both = np.sort(np.concatenate([strong[on], rest]))
            fit = period_partners(both * dx, pat.period, tol) >= 2
            accepted |= set(int(i) for i in both[fit])
            sc = np.sqrt(sig.score[strong])
            on_p50 = float(np.median(sc[on])) if on.any() else nan
            off_p50 = float(np.median(sc[~on])) if (~on).any() else nan
        elif pattern is not None:
            jointed = False
            reason = ("no joints found: the strong candidates do not fit the given pattern "
                      f"{as_pattern(pattern).describe()}")
            accepted = set()
    if jointed and use_periodicity and length is not None and peaks.size and t_lo < t_hi:
        acc = np.array(sorted(accepted), dtype=int)
        # the profile's own rate of off-grid local maxima above each level sets the threshold
        resid = _grid_residual(peaks * dx, acc * dx, length)
        off = resid > 2 * tol
        n_pred = max(int(round(span / length)), 1)
        off_len = max(span - n_pred * 4 * tol, 0.1 * span)
        speaks = np.sort(np.sqrt(sig.score[peaks[off]]))[::-1]
        # smallest level s >= t_lo with rate(s) * 2 tol <= ASSIST_FALSE_RATE
        n_allowed = int(np.floor(ASSIST_FALSE_RATE * off_len / (2 * tol)))
        if speaks.size > n_allowed:
            t_eff = float(min(max(t_lo, speaks[n_allowed]), t_hi))
        if t_eff < t_hi:
            cand = peaks[sig.score[peaks] >= t_eff**2]
            accepted = _assist(sig.score, cand, accepted, dx, length, tol, len(y))
    idx = np.array(sorted(accepted), dtype=int)
    e_used = float(exclusion)
    origin = np.array(["detected"] * idx.size, dtype=object)
    if jointed and not assume_jointed and use_periodicity and idx.size:
        if pat is None and length is not None:
            pat = Pattern((length,))
        if pat is not None:
            idx, origin, t_eff, layout_doc = _layout_stage(
                idx, peaks, sig, dx, len(y), pat, tol, t_eff, t_strong, t_lo, t_hi,
                min_sp, float(exclusion) + float(window), cracks,
                t_strong if crack_threshold is None else check_positive(crack_threshold,
                                                                   "crack_threshold", ""))
    pos = np.empty(idx.size)
    found = origin != "predicted"
    pos[found] = _refine_positions(y, dx, idx[found], sig, e_used)
    pos[~found] = idx[~found] * dx
    order = np.argsort(pos, kind="stable")
    pos, origin = pos[order], origin[order]
    evidence = JointEvidence(
        jointed=jointed,
        reason=reason,
        n_candidates=int(strong.size),
        candidates_per_km=1000.0 * strong.size / span,
        slab_length=length,
        slab_length_given=given,
        periodicity_fraction=frac,
        periodicity_null_fraction=frac0,
        periodicity_z=z,
        tolerance=tol,
        n_on_grid=int(on.sum()),
        n_off_grid=int((~on).sum()),
        z_step_p99=p99,
        z_step_p999=p999,
        score_on_grid_p50=on_p50,
        score_off_grid_p50=off_p50,
        assist_threshold=t_eff,
        strong_threshold=t_strong,
        layout=layout_doc,
    )
    if (jointed and not assume_jointed and use_periodicity and pat is not None and not given
            and pattern is None and depth < MAX_LAYOUT_DEPTH and pos.size
            and layout_doc is not None):
        sub_options = dict(threshold=threshold, assist_threshold=assist_threshold,
                           exclusion=exclusion, window=window, min_spacing=min_spacing,
                           slab_tolerance=slab_tolerance, estimator=estimator, cracks=cracks,
                           crack_threshold=crack_threshold)
        cands = peaks[sig.score[peaks] >= t_hi**2]  # the base threshold, not the verdict's
        pos, origin, sections = _segment(y, dx, pos, origin, cands * dx, pat, tol, span,
                                         layout_doc, sub_options, depth)
        layout_doc["sections"] = sections
    return JointDetection(pos, length if jointed else (length if given else None), evidence,
                          sig.noise, [str(o) for o in origin])


def detect_joints(
    elevation: ArrayLike,
    spacing: float,
    *,
    slab_length: float | None = None,
    threshold: float = DEFAULT_THRESHOLD,
    assist_threshold: float = DEFAULT_ASSIST_THRESHOLD,
    exclusion: float = DEFAULT_EXCLUSION,
    window: float = DEFAULT_WINDOW,
    min_spacing: float = DEFAULT_MIN_SPACING,
    slab_tolerance: float = DEFAULT_SLAB_TOLERANCE,
    use_periodicity: bool = True,
    assume_jointed: bool = False,
    estimator: str = DEFAULT_ESTIMATOR,
    return_slab_length: bool = False,
) -> NDArray | tuple[NDArray, float | None]:
    """Positions of transverse joints in a profile. [m]

    :func:`find_joints` without its evidence: an empty array when the profile
    is not found to be a jointed pavement.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations at equal intervals; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    slab_length : float, optional
        Nominal slab (joint) spacing; estimated from the strong detections
        when not given (:func:`estimate_slab_length`). [m]
    threshold : float
        ``sqrt(S)`` a joint needs on its own evidence, in robust standard
        deviations of the detectors. [-]
    assist_threshold : float
        ``sqrt(S)`` a joint needs inside a window predicted by the slab
        length. Set equal to ``threshold`` to switch the assistance off. [-]
    exclusion, window : float
        Geometry of the two-line step detector (as :func:`measure_faults`). [m]
    min_spacing : float
        Minimum distance between two joints. [m]
    slab_tolerance : float
        Half-width of a predicted window as a fraction of the slab length
        (at least 0.15 m). [-]
    use_periodicity : bool
        Use the slab length to look for missed joints.
    assume_jointed : bool
        Skip the jointed-or-not verdict (see :func:`find_joints`).
    estimator : {"gls", "lines"}
        Step detector: generalised least squares under the profile's own
        roughness/noise model (:func:`noise_model`), or the plain two-line fit.
    return_slab_length : bool
        Also return the slab length used (given, estimated, or None).

    Returns
    -------
    ndarray
        Joint positions from the first sample, ascending. [m]
    """
    det = find_joints(
        elevation,
        spacing,
        slab_length=slab_length,
        threshold=threshold,
        assist_threshold=assist_threshold,
        exclusion=exclusion,
        window=window,
        min_spacing=min_spacing,
        slab_tolerance=slab_tolerance,
        use_periodicity=use_periodicity,
        assume_jointed=assume_jointed,
        estimator=estimator,
    )
    if return_slab_length:
        return det.positions, det.slab_length
    return det.positions


def _assist(
    score: NDArray,
    peaks: NDArray,
    accepted: set[int],
    dx: float,
    length: float,
    tol: float,
    n: int,
) -> set[int]:
    """Add the best weak peak inside each window (half-width ``tol``) the slab length predicts."""
    xp = peaks * dx
    acc = set(accepted)

    def best_in(lo: float, hi: float) -> int | None:
        sel = (xp >= lo) & (xp <= hi)
        if not sel.any():
            return None
        cand = peaks[sel]
        cand = cand[[int(c) not in acc for c in cand]]
        if cand.size == 0:
            return None
        return int(cand[np.argmax(score[cand])])

    if not acc:
        return acc
    for _ in range(3):
        pts = sorted(acc)
        added = False
        # interior gaps holding one or more missed joints
        for a, b in zip(pts[:-1], pts[1:], strict=True):
            gap = (b - a) * dx
            k = int(np.round(gap / length))
            if k < 2:
                continue
            for j in range(1, k):
                pred = a * dx + j * gap / k
                c = best_in(pred - tol, pred + tol)
                if c is not None:
                    acc.add(c)
                    added = True
        # walk outwards from the first and last joints
        for start, direction in ((min(acc), -1), (max(acc), +1)):
            pred = start * dx
            misses = 0
            while misses < WALK_MISSES:
                pred = pred + direction * length
                if pred < -tol or pred > (n - 1) * dx + tol:
                    break
                half = tol * np.sqrt(1 + misses)  # the spread of 1 + misses slab lengths
                c = best_in(pred - half, pred + half)
                if c is None:
                    misses += 1
                    continue
                acc.add(c)
                added = True
                pred = c * dx
                misses = 0
        if not added:
            break
    return acc


def _period_tolerance(positions: NDArray, period: float, dx: float) -> float:
    """Half-width of the window about one period, from the spread of the distances near it. [m]

    ``3.5`` robust standard deviations of the distances between candidates within 0.5 m of one
    period, about the period (plus two samples), between 0.15 m and 0.5 m (the chance pairs of
    false candidates, spread over the whole neighbourhood, would widen it).
    """
    p = np.sort(positions)
    r = distances_near(p, period) - period
    r = r[np.abs(r) <= 0.5]  # the peak about the period, not the chance pairs beside it
    if r.size < 5:
        return 0.5
    spread = 1.4826 * float(np.median(np.abs(r - np.median(r))))
    return float(np.clip(3.5 * spread + 2 * dx, 0.15, 0.5))


def _pattern_hypothesis(
    peaks: NDArray,
    score: NDArray,
    dx: float,
    span: float,
    t_hi: float,
    pattern: Any,
    tol_frac: float,
    uniform: tuple[Any, float, float, float, float] | None,
) -> tuple[Pattern, float, float, float, float, NDArray, float] | None:
    """The repeating-pattern layout that best explains the strong candidates, if any.

    At each level of ``THRESHOLD_LEVELS`` the period is estimated from the strong candidates'
    autocorrelation over ``PERIOD_RANGE`` (or taken from the given pattern), the candidates on
    that period's grid give the pattern (:func:`pattern_from_anchors`), and the fit of the gaps
    between consecutive strong candidates to the pattern is tested against chance
    (:func:`pattern_periodicity`); of the levels that pass the verdict's thresholds, the one
    with the largest z is kept.  Without a given
    pattern the hypothesis replaces a uniform verdict only when it is not itself uniform and
    its z exceeds the uniform one's by 20 % (the pattern has more freedom), or it fits as many
    gaps within half the uniform tolerance.

    Returns
    -------
    tuple or None
        ``(pattern, tolerance [m], F, F0, z, strong candidate samples, level)``.
    """
    given = as_pattern(pattern) if pattern is not None else None
    best: tuple[Pattern, float, float, float, float, NDArray, float] | None = None
    for factor in THRESHOLD_LEVELS:
        cands = peaks[score[peaks] >= (factor * t_hi) ** 2]
        if cands.size < 2 * MIN_PERIODIC_GAPS + 2:
            break
        xc = cands * dx
        if given is not None:
            period: float | None = given.period
        else:
            period = estimate_slab_length(xc, length_range=PERIOD_RANGE, refine_pairs=True)
        if period is None:
            continue
        tol = _period_tolerance(xc, period, dx)
        on = period_partners(xc, period, tol) >= 2
        pat = given if given is not None else pattern_from_anchors(xc[on], period, tol)
        if pat is None:
            continue
        tol = min(tol, max(0.15, tol_frac * min(pat.spacings)))
        f, f0, zz = pattern_periodicity(xc, pat, tol, span)
        if not np.isfinite(zz) or f < MIN_PERIODIC_FRACTION or zz < MIN_PERIODICITY_Z:
            continue
        if best is None or zz > best[4]:
            best = (pat, tol, f, f0, zz, cands, factor * t_hi)
    if best is None:
        return None
    if given is None and uniform is not None:
        # a pattern replaces uniform slabs when it is not itself uniform and it explains the
        # gaps better: a z 20 % larger, or as many gaps within half the tolerance (the uniform
        # fit of, e.g., 12-15-13-14 ft needs a window of +-0.5 m about 13.5 ft)
        tighter = best[1] <= 0.5 * uniform[1] and best[2] >= uniform[2] - 0.05
        if best[0].uniform or not (best[4] >= 1.2 * uniform[4] or tighter):
            return None
    return best


def _layout_stage(
    idx: NDArray,
    peaks: NDArray,
    sig: DetectionSignals,
    dx: float,
    n: int,
    pat: Pattern,
    tol: float,
    t_eff: float,
    t_strong: float,
    t_lo: float,
    t_hi: float,
    min_sp: float,
    edge: float,
    cracks: bool,
    t_crack: float,
) -> tuple[NDArray, NDArray, float, dict[str, Any]]:
    """Every joint of the layout: the anchors, the joints the pattern predicts, the cracks.

    The anchors (joints found on the layout's grid) get their phases in the pattern
    (:func:`assign_phases`; an anchor neither of whose links fits the pattern is dropped as off
    the layout); the pattern then predicts the joints between them and beyond them
    (:func:`fill_layout`), each placed on its most likely sample (:func:`snap_predicted`) and
    counted as detected when its score there reaches the assist threshold (raised, as for the
    uniform grid, until the profile's own local maxima off the layout would give fewer than
    ``ASSIST_FALSE_RATE`` false joints per window).  With ``cracks``, step candidates at least
    ``min_sp`` from every joint, with no other such step of the opposite sign within 3 m (a
    patch or a pothole) and a step of their own (``S - z_dip^2 >= assist_threshold^2``, not only
    the dip of a spike), are faulted cracks when
    ``sqrt(S)`` reaches ``t_crack``.  (Heavy-tailed roughness has steps of its own
    between the joints that one wheel path cannot tell from cracks; with two wheel paths
    :func:`~jointride.profiles.faults.survey_wheel_paths` keeps only the cracks that step in
    both.)

    Returns
    -------
    idx : ndarray of int
        Samples of the joints and cracks, ascending.
    origin : ndarray of str
        ``"detected"``, ``"predicted"`` or ``"crack"`` for each.
    assist : float
        The assist threshold used. [-]
    layout : dict
        The layout found: pattern, tolerance and counts (for the evidence).
    """
    score = sig.score
    xa = idx * dx
    sigma = max(tol / 3.5, dx)
    n_dropped = 0
    while True:
        ph, sl, res = assign_phases(xa, pat, sigma)
        good = np.abs(res) <= tol
        bad_left = np.concatenate([[True], ~good])
        bad_right = np.concatenate([~good, [True]])
        drop = bad_left & bad_right if xa.size > 2 else np.zeros(xa.size, dtype=bool)
        if not drop.any():
            break
        n_dropped += int(drop.sum())
        idx, xa = idx[~drop], xa[~drop]
    x_hi = (n - 1) * dx - edge
    pred, pph = fill_layout(xa, ph, sl, good, pat, edge, x_hi)
    if pred.size and xa.size:
        j = np.clip(np.searchsorted(xa, pred), 1, max(xa.size - 1, 1))
        near = np.minimum(np.abs(pred - xa[np.minimum(j, xa.size - 1)]),
                          np.abs(pred - xa[j - 1]))
        pred = pred[near >= 0.5 * min_sp]
    layout_x = np.sort(np.concatenate([xa, pred]))
    # the assist threshold from the profile's own local maxima off the layout
    if layout_x.size and peaks.size and t_lo < t_hi:
        xp = peaks * dx
        j = np.clip(np.searchsorted(layout_x, xp), 1, max(layout_x.size - 1, 1))
        resid = np.minimum(np.abs(xp - layout_x[np.minimum(j, layout_x.size - 1)]),
                           np.abs(xp - layout_x[j - 1]))
        off = resid > 2 * tol
        span = (n - 1) * dx
        off_len = max(span - layout_x.size * 4 * tol, 0.1 * span)
        speaks = np.sort(np.sqrt(score[peaks[off]]))[::-1]
        n_allowed = int(np.floor(ASSIST_FALSE_RATE * off_len / (2 * tol)))
        t_eff = float(min(max(t_lo, speaks[n_allowed]), t_hi)) if speaks.size > n_allowed \
            else t_lo
    # the prior spread of a saw cut about its prediction: the anchors' spread that set the
    # tolerance (3.5 robust SDs plus two samples, see _spacing_tolerance)
    ip = snap_predicted(score, dx, pred, tol, max((tol - 2 * dx) / 3.5, 0.5 * dx))
    det = np.nan_to_num(score[ip], nan=0.0) >= t_eff**2
    all_idx = np.concatenate([idx, ip])
    org = np.concatenate([np.full(idx.size, "detected", dtype=object),
                          np.where(det, "detected", "predicted").astype(object)])
    # one joint per sample (a prediction snapped onto an anchor): the first (anchor) kept
    order = np.argsort(all_idx, kind="stable")
    all_idx, org = all_idx[order], org[order]
    keep = np.concatenate([[True], np.diff(all_idx) > 0]) if all_idx.size else np.zeros(0, bool)
    all_idx, org = all_idx[keep], org[keep]
    n_cracks = 0
    if cracks and all_idx.size >= 2:
        strong = peaks[score[peaks] >= t_crack**2]
        xs = strong * dx
        xj = all_idx * dx
        j = np.clip(np.searchsorted(xj, xs), 1, xj.size - 1)
        dist = np.minimum(np.abs(xs - xj[j]), np.abs(xs - xj[j - 1]))
        zd = np.nan_to_num(sig.z_dip[strong], nan=0.0)
        step_like = score[strong] - zd**2 >= t_lo**2  # a step, not only a dip (a spike)
        inside = (xs > xj[0]) & (xs < xj[-1])
        sign = np.sign(sig.step[strong])
        off_layout = dist >= min_sp
        lone = np.ones(strong.size, dtype=bool)
        for k in np.flatnonzero(off_layout):
            # a patch or a pothole: two steps of opposite sign off the layout, close together
            near = off_layout & (np.abs(xs - xs[k]) <= 3.0)
            near[k] = False
            if np.any(near & (sign == -sign[k])):
                lone[k] = False
        is_crack = off_layout & step_like & inside & lone
        if is_crack.any():
            all_idx = np.concatenate([all_idx, strong[is_crack]])
            org = np.concatenate([org, np.full(int(is_crack.sum()), "crack", dtype=object)])
            order = np.argsort(all_idx, kind="stable")
            all_idx, org = all_idx[order], org[order]
            n_cracks = int(is_crack.sum())
    doc: dict[str, Any] = {
        **pat.rotated(int(ph[0]) if ph.size else 0).to_dict(),
        "tolerance_m": float(tol),
        "n_anchors": int(xa.size),
        "n_anchors_dropped": n_dropped,
        "n_links_off_pattern": int((~good).sum()),
        "n_predicted_detected": int(det.sum()),
        "n_predicted": int(np.count_nonzero(org == "predicted")),
        "n_cracks": n_cracks,
    }
    return all_idx, org, t_eff, doc


#: Deepest nesting of layouts found inside the stretches another layout does not explain. [-]
MAX_LAYOUT_DEPTH = 2
#: Least number of strong candidates in a window that another layout may explain. [-]
MIN_FOREIGN_CANDIDATES = 6


def _segment(
    y: NDArray,
    dx: float,
    pos: NDArray,
    origin: NDArray,
    xs: NDArray,
    pat: Pattern,
    tol: float,
    span: float,
    layout_doc: dict[str, Any],
    options: dict[str, Any],
    depth: int,
) -> tuple[NDArray, NDArray, list[dict[str, Any]]]:
    """Stretches of the profile with a layout of their own (a new section, approach slabs).

    Windows of ``max(10 periods, 80 m)``, a quarter window apart, in which at least
    ``MIN_FOREIGN_CANDIDATES`` candidates (``sqrt(S)`` at least the base threshold) lie and
    fewer than half of them are within ``2 tol`` of a joint of the layout found are
    *foreign*; each run of foreign windows is surveyed on its own (:func:`find_joints` of that
    stretch), and when it shows a layout of its own its joints replace the first layout's
    there.  A stretch that shows none keeps the first layout's joints (a bridge deck or an
    asphalt patch inside a jointed section is not told apart: known limit).

    Returns
    -------
    positions, origin : ndarray
        The joints with the stretches' own, ascending. [m]
    sections : list of dict
        ``start_m``, ``end_m`` and the layout of each part, in order. [m]
    """
    lay = np.sort(pos[origin != "crack"])
    if lay.size == 0 or xs.size == 0:
        return pos, origin, []
    j = np.clip(np.searchsorted(lay, xs), 1, max(lay.size - 1, 1))
    dist = np.minimum(np.abs(xs - lay[np.minimum(j, lay.size - 1)]), np.abs(xs - lay[j - 1]))
    explained = dist <= 2 * tol
    width = max(10.0 * pat.period, 80.0)
    step = width / 4.0
    starts = np.arange(0.0, max(span - 0.5 * width, 0.0) + step, step)
    lo = np.searchsorted(xs, starts)
    hi = np.searchsorted(xs, starts + width)
    cum = np.concatenate([[0], np.cumsum(explained)])
    n_s = hi - lo
    n_e = cum[hi] - cum[lo]
    foreign = (n_s >= MIN_FOREIGN_CANDIDATES) & (n_e < 0.5 * n_s)
    regions: list[list[float]] = []
    for k in np.flatnonzero(foreign):
        a, b = float(starts[k]), float(min(starts[k] + width, span))
        if regions and a <= regions[-1][1]:
            regions[-1][1] = b
        else:
            regions.append([a, b])
    main: dict[str, Any] = {"start_m": 0.0, "end_m": float(span), **{k: layout_doc[k] for k in
            ("description", "spacings_m", "period_m", "uniform") if k in layout_doc}}
    if not regions:
        return pos, origin, [main]
    keep = np.ones(pos.size, dtype=bool)
    add_pos: list[NDArray] = []
    add_org: list[NDArray] = []
    sections: list[dict[str, Any]] = []
    prev = 0.0
    for a, b in regions:
        ia, ib = int(np.floor(a / dx)), min(int(np.ceil(b / dx)), y.size - 1)
        if ib - ia < 16:
            continue
        inside = (pos >= ia * dx) & (pos <= ib * dx)
        try:
            sub = find_joints(y[ia : ib + 1], dx, _depth=depth + 1, **options)
        except InputError:
            continue
        sub_lay = sub.evidence.layout or {}
        if sub.evidence.jointed and _same_layout(sub_lay, layout_doc, tol):
            continue  # the same layout, found again: the first one's joints stay
        if prev < a:
            sections.append({**main, "start_m": prev, "end_m": a})
        if sub.evidence.jointed and sub.positions.size:
            keep &= ~inside
            add_pos.append(sub.positions + ia * dx)
            add_org.append(np.asarray(sub.origin, dtype=object))
            if sub_lay.get("sections"):  # the stretch's own parts, nested
                sections += [{**s, "start_m": a + s["start_m"], "end_m": a + s["end_m"]}
                             for s in sub_lay["sections"]]
            else:
                sections.append({"start_m": a, "end_m": b, **{k: sub_lay[k] for k in
                                 ("description", "spacings_m", "period_m", "uniform")
                                 if k in sub_lay}})
        else:  # no layout of its own: the first layout's joints stay (said in the record)
            sections.append({**main, "start_m": a, "end_m": b,
                             "description": main.get("description", "") + " (this stretch "
                             "alone shows no layout of its own)"})
        prev = b
    if prev < span:
        sections.append({**main, "start_m": prev, "end_m": float(span)})
    # neighbouring parts of one layout are one section
    merged: list[dict[str, Any]] = []
    for s in sections:
        if merged and _same_layout(s, merged[-1], tol) and \
                s.get("description") == merged[-1].get("description"):
            merged[-1] = {**merged[-1], "end_m": s["end_m"]}
        else:
            merged.append(s)
    sections = merged
    pos = np.concatenate([pos[keep]] + add_pos)
    origin = np.concatenate([origin[keep]] + add_org)
    order = np.argsort(pos, kind="stable")
    pos, origin = pos[order], origin[order]
    # one joint per min-spacing at the seams: a detected one over a predicted one
    if pos.size > 1:
        close = np.flatnonzero(np.diff(pos) < 0.5 * options["min_spacing"])
        drop = np.zeros(pos.size, dtype=bool)
        for k in close:
            if drop[k] or drop[k + 1]:
                continue
            drop[k + 1 if origin[k + 1] == "predicted" or origin[k] != "predicted" else k] = True
        pos, origin = pos[~drop], origin[~drop]
    return pos, origin, sections


def _same_layout(a: dict[str, Any], b: dict[str, Any], tol: float) -> bool:
    """Whether two layout records hold the same pattern (some rotation, each slab within
    ``max(2 tol, 2 %)``)."""
    sa, sb = a.get("spacings_m"), b.get("spacings_m")
    if not sa or not sb or len(sa) != len(sb):
        return False
    pa, pb = np.asarray(sa, dtype=float), np.asarray(sb, dtype=float)
    lim = np.maximum(2 * tol, 0.02 * pb)
    return any(bool(np.all(np.abs(np.roll(pa, k) - pb) <= lim)) for k in range(pa.size))
