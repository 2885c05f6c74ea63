"""Fault surveys of two wheel paths together: joints paired across the lane, the skew, and the
joints one path alone would miss.

A transverse joint crosses both wheel paths; a skewed joint (cut at an angle to the lane, as
many agencies do so that the two wheels of an axle do not cross it at once) meets the right
wheel path a fixed distance after the left one: ``skew x track width``.  The saw-cut
jitter of a joint is the same in both wheel paths.  So a joint whose step stands out in one
wheel path tells the other where that joint is, to within the small variation of the skew,
better than the layout's prediction does.  :func:`survey_wheel_paths` surveys each wheel path
(:func:`~jointride.profiles.faults.fault_survey`), pairs the joints (:func:`pair_joints`),
takes the typical offset (the skew), and measures in each path, at the paired position, every
joint detected in the other that this path only predicted or missed (origin ``"paired"``).  A
path whose own survey found no joints takes the other path's layout.

Positions are from the first sample. [m]
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import InputError
from ._common import DEFAULT_THRESHOLD, _as_elevation, _windows
from .measure import DEFAULT_EXCLUSION, DEFAULT_WINDOW, _check_estimator, _measure, _transition
from .survey import FaultSurvey, _origin_flags, fault_survey

#: Largest offset between the two wheel paths' crossings of one joint (a skew of about 1:2 over
#: a 1.8 m track). [m]
MAX_SKEW_OFFSET = 1.0
#: Half-width about the skew-corrected position within which a joint of the other wheel path
#: is the same joint. [m]
PAIR_TOLERANCE = 0.15


def pair_joints(a: ArrayLike, b: ArrayLike, offset: float = 0.0,
                tol: float = MAX_SKEW_OFFSET) -> tuple[NDArray, NDArray]:
    """One-to-one pairs of joints of two wheel paths, nearest first.

    Parameters
    ----------
    a, b : array_like
        Joint positions of the two wheel paths. [m]
    offset : float
        Expected position in ``b`` minus position in ``a`` (the skew offset). [m]
    tol : float
        Largest distance from ``a + offset`` to its pair in ``b``. [m]

    Returns
    -------
    ia, ib : ndarray of int
        Indices of the paired joints in ``a`` and ``b``, ascending in ``a``.
    """
    xa = np.asarray(a, dtype=float)
    xb = np.asarray(b, dtype=float)
    if xa.size == 0 or xb.size == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    order_b = np.argsort(xb)
    sb = xb[order_b]
    # the candidates in b of each joint of a: its two neighbours about a + offset
    t = xa + offset
    j = np.clip(np.searchsorted(sb, t), 1, max(sb.size - 1, 1))
    cand_i = np.concatenate([np.arange(xa.size), np.arange(xa.size)])
    cand_j = np.concatenate([np.minimum(j, sb.size - 1), j - 1])
    d = np.abs(sb[cand_j] - t[cand_i])
    ok = d <= tol
    cand_i, cand_j, d = cand_i[ok], cand_j[ok], d[ok]
    used_a = np.zeros(xa.size, dtype=bool)
    used_b = np.zeros(sb.size, dtype=bool)
    ia, ib = [], []
    for k in np.argsort(d, kind="stable"):
        i, jj = int(cand_i[k]), int(cand_j[k])
        if used_a[i] or used_b[jj]:
            continue
        used_a[i] = used_b[jj] = True
        ia.append(i)
        ib.append(int(order_b[jj]))
    ia_a = np.asarray(ia, dtype=np.int64)
    ib_a = np.asarray(ib, dtype=np.int64)
    order = np.argsort(ia_a)
    return ia_a[order], ib_a[order]


def _detected(survey: FaultSurvey) -> NDArray:
    """Positions of the joints a survey detected (not predicted, paired or cracks). [m]"""
    return np.asarray(survey.joints)[np.array([o == "detected" for o in survey.origins],
                                             dtype=bool)]


def skew_offset(first: FaultSurvey, second: FaultSurvey) -> float:
    """Typical offset between the two wheel paths' crossings of a joint (second - first). [m]

    The median offset over the pairs of joints detected in both paths (within
    ``MAX_SKEW_OFFSET``), refined once over the pairs within ``PAIR_TOLERANCE`` of it; NaN with
    fewer than three pairs.

    Parameters
    ----------
    first, second : FaultSurvey
        Surveys of the two wheel paths of one profile.

    Returns
    -------
    float
        Position in ``second`` minus position in ``first``. [m]
    """
    xa, xb = _detected(first), _detected(second)
    ia, ib = pair_joints(xa, xb)
    if ia.size < 3:
        return float("nan")
    off = float(np.median(xb[ib] - xa[ia]))
    ia, ib = pair_joints(xa, xb, off, PAIR_TOLERANCE)
    if ia.size < 3:
        return off
    return float(np.median(xb[ib] - xa[ia]))


@dataclass(frozen=True)
class _Meter:
    """The fault measurement of either wheel path with one set of settings (see ``_measure``)."""

    ys: dict[str, NDArray]
    dx: float
    exclusion: float
    window: float
    estimator: str
    transition: float
    noise: dict[str, tuple[float, float] | None]

    def __call__(self, name: str, x: ArrayLike) -> tuple[NDArray, list[str], NDArray]:
        """Faults [m], flags and exclusions [m] of wheel path ``name`` at the joints ``x``."""
        return _measure(self.ys[name], self.dx, np.asarray(x, dtype=float), self.exclusion,
                        self.window, self.estimator, self.transition, self.noise[name])


#: Largest distance between the two wheel paths' positions of one joint whose positions
#: disagree (beyond PAIR_TOLERANCE): the widest window about a predicted joint. [m]
CONFLICT_WINDOW = 0.6


def _reconcile(
    xs: dict[str, NDArray],
    orgs: dict[str, list[str]],
    names: tuple[str, str],
    off: float,
    meter: _Meter,
) -> int:
    """One position for a joint whose two wheel paths put it in different places.

    Joints of the two paths not paired within ``PAIR_TOLERANCE`` but within
    ``CONFLICT_WINDOW`` of each other (after the skew) are one joint placed twice: by a
    roughness step near it in one path, or by the layout's prediction.  The saw cut is where
    both paths step: of the two positions, the one with the larger ``min(|f_a|, |f_b|)`` (the
    faults measured there in both paths) is taken by both (the moved one's origin becomes
    ``"paired"``).  Cracks are left alone.  ``xs`` and ``orgs`` are updated in place.

    Returns
    -------
    int
        Joints moved.
    """
    na, nb = names
    xa, xb = xs[na], xs[nb]
    oa, ob = orgs[na], orgs[nb]
    ja = np.array([o != "crack" for o in oa], dtype=bool)
    jb = np.array([o != "crack" for o in ob], dtype=bool)
    ia, ib = pair_joints(xa, xb, off, PAIR_TOLERANCE)
    free_a = ja.copy()
    free_a[ia] = False
    free_b = jb.copy()
    free_b[ib] = False
    ua, ub = np.flatnonzero(free_a), np.flatnonzero(free_b)
    ca, cb = pair_joints(xa[ua], xb[ub], off, CONFLICT_WINDOW)
    if ca.size == 0:
        return 0
    ia2, ib2 = ua[ca], ub[cb]
    pa = xa[ia2]            # A's position, in A's frame
    pb = xb[ib2] - off      # B's position, in A's frame
    both = np.concatenate([pa, pb])
    fa = meter(na, both)[0]
    fb = meter(nb, both + off)[0]
    crit = np.minimum(np.abs(np.nan_to_num(fa)), np.abs(np.nan_to_num(fb)))
    k = ia2.size
    take_b = crit[k:] > crit[:k]
    for n_, i, j, use_b in zip(range(k), ia2, ib2, take_b, strict=True):
        if use_b:
            xa[i] = pb[n_]
            oa[i] = "paired"
        else:
            xb[j] = pa[n_] + off
            ob[j] = "paired"
    for name, x, o in ((na, xa, oa), (nb, xb, ob)):
        order = np.argsort(x, kind="stable")
        xs[name] = x[order]
        orgs[name] = [o[i] for i in order]
    return int(k)


def _coincident_slab_length(ys: dict[str, NDArray], spacing: float,
                            options: dict[str, Any]) -> tuple[float, str] | None:
    """A slab length from the strong candidates that both wheel paths show, or None. [m]

    Where neither path alone is found jointed (heavy-tailed roughness puts steps of its own
    among the joints of each path), the candidates of one path with a candidate of the other
    within ``MAX_SKEW_OFFSET`` are kept (roughness steps are independent across the lane,
    joints and cracks are not); their median offset is the skew, and those within
    ``PAIR_TOLERANCE`` of it must show a slab length (:func:`estimate_slab_length`) that passes
    the periodicity verdict (``z >= 8`` and ``F >= 0.3``, or at least half of them on its grid:
    faulted cracks cross the lane too).

    Returns
    -------
    (float, str) or None
        The slab length [m] and the verdict in words.
    """
    from .detect import find_joints
    from .layout import (
        MIN_PERIODIC_FRACTION,
        MIN_PERIODICITY_Z,
        _on_grid,
        estimate_slab_length,
        periodicity,
    )

    keys = ("threshold", "exclusion", "window", "min_spacing", "estimator")
    det_opts = {k: options[k] for k in keys if k in options}
    (na, ya), (nb, yb) = ys.items()
    xa = find_joints(ya, spacing, assume_jointed=True, **det_opts).positions
    xb = find_joints(yb, spacing, assume_jointed=True, **det_opts).positions
    ia, ib = pair_joints(xa, xb)
    if ia.size < 8:
        return None
    off = float(np.median(xb[ib] - xa[ia]))
    ia, ib = pair_joints(xa, xb, off, PAIR_TOLERANCE)
    if ia.size < 8:
        return None
    x = np.sort(0.5 * (xa[ia] + xb[ib] - off))
    length = estimate_slab_length(x, min_fit_fraction=0.2)
    if length is None:
        return None
    span = (ya.size - 1) * spacing
    tol = max(0.15, 0.05 * length)
    f, f0, z = periodicity(x, length, tol, span)
    on = float(_on_grid(x, length, tol).mean())
    if not (np.isfinite(z) and z >= MIN_PERIODICITY_Z
            and (f >= MIN_PERIODIC_FRACTION or on >= 0.5)):
        return None
    return float(length), (
        f"jointed by the candidates both wheel paths show ({x.size} within "
        f"{PAIR_TOLERANCE} m across the lane): {100 * f:.0f} % of their gaps fit a slab length "
        f"of {length:.2f} m against {100 * f0:.0f} % by chance (z = {z:.1f}), {100 * on:.0f} % "
        "on its grid")


def _lined_up(first: FaultSurvey, second: FaultSurvey, offset: float) -> bool:
    """Whether at least half the detected joints of the sparser path pair with the other's."""
    xa, xb = _detected(first), _detected(second)
    ia, _ = pair_joints(xa, xb, offset, PAIR_TOLERANCE)
    return bool(ia.size >= 0.5 * min(xa.size, xb.size) and ia.size >= 3)


def _recover(
    target: FaultSurvey, other: FaultSurvey, offset: float, x_max: float, edge: float
) -> tuple[NDArray, list[str]]:
    """The target path's joints with the other path's detected joints brought in. [m]

    A joint the target only predicted moves to the other path's detected joint (shifted by the
    offset) when one lies within ``PAIR_TOLERANCE``; a detected joint of the other path with no
    joint of the target within the tolerance is added.  Both get origin ``"paired"``.
    """
    if not target.jointed:
        # the other path's layout: its detected joints paired, its predicted ones predicted
        keep = np.array([o in ("detected", "paired", "predicted") for o in other.origins],
                        dtype=bool)
        x = np.asarray(other.joints, dtype=float)[keep] - offset
        org = ["predicted" if o == "predicted" else "paired"
               for o, k in zip(other.origins, keep, strict=True) if k]
        inside = (x >= edge) & (x <= x_max - edge)
        return x[inside], [o for o, i in zip(org, inside, strict=True) if i]
    x = np.asarray(target.joints, dtype=float).copy()
    org = list(target.origins)
    det_other = np.array([o == "detected" for o in other.origins], dtype=bool)
    xo = np.asarray(other.joints, dtype=float)[det_other] - offset
    if xo.size == 0:
        return x, org
    ia, ib = pair_joints(x, xo, 0.0, PAIR_TOLERANCE)
    paired_o = np.zeros(xo.size, dtype=bool)
    paired_o[ib] = True
    for i, j in zip(ia, ib, strict=True):
        if org[i] == "predicted":
            x[i] = xo[j]
            org[i] = "paired"
    # joints of the other path that the target has nothing for (nor a crack near them)
    add = xo[~paired_o]
    if x.size:
        jj = np.clip(np.searchsorted(np.sort(x), add), 1, max(x.size - 1, 1))
        sx = np.sort(x)
        near = np.minimum(np.abs(add - sx[np.minimum(jj, sx.size - 1)]), np.abs(add - sx[jj - 1]))
        add = add[near > 1.0]
    add = add[(add >= edge) & (add <= x_max - edge)]
    if add.size:
        x = np.concatenate([x, add])
        org += ["paired"] * add.size
    order = np.argsort(x, kind="stable")
    return x[order], [org[i] for i in order]


#: A crack seen in one wheel path is confirmed by a step of the same sign in the other of at
#: least this fraction of its fault and at least CRACK_CONFIRM_MIN. [-]
CRACK_CONFIRM_FRACTION = 0.5
#: Least step in the other wheel path that confirms a crack. [m]
CRACK_CONFIRM_MIN = 0.0005


def _confirm_cracks(
    rec: dict[str, tuple[NDArray, list[str]]],
    meas: dict[str, tuple[NDArray, list[str], NDArray]],
    names: tuple[str, str],
    off: float,
    meter: _Meter,
) -> dict[str, int]:
    """Keep the cracks that step in both wheel paths; add them where the other path missed them.

    A transverse crack crosses the lane like a joint; a step of heavy-tailed roughness lies in
    one wheel path only.  A crack of one path is confirmed by a crack of the other within
    ``PAIR_TOLERANCE`` of the skew-corrected position, or by a measured step there of the same
    sign and at least ``CRACK_CONFIRM_FRACTION`` of its fault (and ``CRACK_CONFIRM_MIN``); a
    confirmed crack missing in the other path is added there (origin ``"crack"``), an
    unconfirmed one is dropped.  ``rec`` and ``meas`` are updated in place.

    Returns
    -------
    dict of str to int
        Cracks dropped per path.
    """
    na, nb = names
    dropped = {na: 0, nb: 0}
    adds: dict[str, list[float]] = {na: [], nb: []}
    keep: dict[str, NDArray] = {}
    for me, them, shift in ((na, nb, off), (nb, na, -off)):
        x, org = rec[me]
        f = meas[me][0]
        is_c = np.array([o == "crack" for o in org], dtype=bool)
        ok = np.ones(x.size, dtype=bool)
        if is_c.any():
            xt, ot = rec[them]
            tc = np.array([o == "crack" for o in ot], dtype=bool)
            ci = np.flatnonzero(is_c)
            ia, _ = pair_joints(x[ci], xt[tc], shift, PAIR_TOLERANCE)
            paired = np.zeros(ci.size, dtype=bool)
            paired[ia] = True
            rest = ci[~paired]
            if rest.size:
                ft = meter(them, x[rest] + shift)[0]
                conf = (np.isfinite(ft) & (np.sign(ft) == np.sign(f[rest]))
                        & (np.abs(ft) >= np.maximum(CRACK_CONFIRM_FRACTION * np.abs(f[rest]),
                                                    CRACK_CONFIRM_MIN)))
                ok[rest[~conf]] = False
                # confirmed and not a joint of the other path already
                for xi in x[rest[conf]] + shift:
                    if xt.size == 0 or np.min(np.abs(xt - xi)) > PAIR_TOLERANCE:
                        adds[them].append(float(xi))
        keep[me] = ok
        dropped[me] = int((~ok).sum())
    for me in (na, nb):
        x, org = rec[me]
        ok = keep[me]
        x2 = np.concatenate([x[ok], np.asarray(adds[me], dtype=float)])
        org2 = [o for o, k in zip(org, ok, strict=True) if k] + ["crack"] * len(adds[me])
        order = np.argsort(x2, kind="stable")
        x2 = x2[order]
        org2 = [org2[i] for i in order]
        rec[me] = (x2, org2)
        if adds[me] or not ok.all():
            meas[me] = meter(me, x2)
    return dropped


def survey_wheel_paths(
    elevations: Mapping[str, ArrayLike],
    spacing: float,
    *,
    pair: bool = True,
    **options: Any,
) -> dict[str, FaultSurvey]:
    """Fault surveys of the wheel paths of one profile, joints paired across the lane.

    Each wheel path is surveyed on its own (:func:`~jointride.profiles.faults.fault_survey`
    with ``options``).  With two paths and ``pair``, the joints detected in both are paired
    and their typical offset is the skew (:func:`skew_offset`); then in each path every joint
    it only predicted, and every joint detected in the other path that it missed, is measured
    at the other path's position shifted by the skew (origin and flag ``"paired"``; the saw cut
    is where the other wheel path saw its step).  A path found not jointed takes the other's
    joints.  Where neither path alone is jointed, a slab length both show (their coincident
    candidates, :func:`_coincident_slab_length`) is tried on each.  A crack is kept only where it
    steps in both wheel paths (:func:`_confirm_cracks`).
    Each survey's ``pairing`` says what was done; ``pair_offsets`` gives, per joint, the
    position of its pair in the other path minus its own (NaN when unpaired).

    Parameters
    ----------
    elevations : mapping of str to array_like
        Wheel-path profiles by name (one or two), all of the same length; NaN = dropout. [m]
    spacing : float
        Sample interval. [m]
    pair : bool
        Pair the joints across the wheel paths (with two paths).
    **options
        Keyword arguments of :func:`~jointride.profiles.faults.fault_survey` (``joints``
        excluded).

    Returns
    -------
    dict of str to FaultSurvey
        One survey per wheel path, in the order given.
    """
    if not elevations:
        raise InputError("elevations: expected one or two wheel-path channels")
    if "joints" in options:
        raise InputError("joints: not an option of survey_wheel_paths (give joints to "
                         "fault_survey, one wheel path at a time)")
    ys = {k: _as_elevation(v, f"elevations[{k!r}]") for k, v in elevations.items()}
    lengths = {k: v.size for k, v in ys.items()}
    if len(set(lengths.values())) > 1:
        raise InputError(f"elevations: wheel paths differ in length ({lengths}); expected one "
                         "profile of several wheel paths")
    if pair and len(ys) == 2 and options.get("cracks", True):
        # cracks are confirmed across the wheel paths below, so each path lists them from the
        # base threshold, not only from the strong candidates' level
        options = {"crack_threshold": options.get("threshold", DEFAULT_THRESHOLD), **options}
    out = {k: fault_survey(y, spacing, **options) for k, y in ys.items()}
    if not pair or len(out) != 2:
        return out
    if not any(s.jointed for s in out.values()) and options.get("slab_length") is None \
            and options.get("pattern") is None and not options.get("assume_jointed"):
        found = _coincident_slab_length(ys, spacing, options)
        if found is not None:  # each path again, on the slab length both show
            length, why = found
            again = {k: fault_survey(y, spacing, **{**options, "slab_length": length,
                                                    "jointed": True})
                     for k, y in ys.items()}
            for s in again.values():
                if s.evidence is not None and s.jointed:
                    s.evidence.reason = f"{why}; {s.evidence.reason}"
            if any(s.jointed for s in again.values()):
                out = again
    (na, sa), (nb, sb) = out.items()
    dx = sa.spacing
    e, w = _windows(dx, options.get("exclusion", DEFAULT_EXCLUSION),
                    options.get("window", DEFAULT_WINDOW))
    est = _check_estimator(options.get("estimator", "gls"))
    tr = _transition(options.get("transition", 0.06))
    meter = _Meter(ys, dx, e, w, est, tr, {na: sa.noise, nb: sb.noise})
    if sa.jointed and sb.jointed:
        off = skew_offset(sa, sb)
        if not np.isfinite(off) or not _lined_up(sa, sb, off):
            # the two paths' joints do not line up across the lane (not one lane's wheel
            # paths, or a layout too irregular to pair): each path as surveyed, said so
            note = {"other_wheel_path": "", "paired": False,
                    "reason": ("not paired: fewer than half of the joints detected in both "
                               "wheel paths line up across the lane (within "
                               f"{PAIR_TOLERANCE} m after the skew)")}
            return {na: replace(sa, pairing={**note, "other_wheel_path": nb}),
                    nb: replace(sb, pairing={**note, "other_wheel_path": na})}
    elif sa.jointed or sb.jointed:
        off = 0.0  # nothing to pair: the other path's joints as they are
    else:
        return out
    n_moved = 0
    if sa.jointed and sb.jointed:
        xs = {na: sa.joints.copy(), nb: sb.joints.copy()}
        orgs = {na: sa.origins, nb: sb.origins}
        n_moved = _reconcile(xs, orgs, (na, nb), off, meter)
        sa = replace(sa, joints=xs[na], origin=orgs[na])
        sb = replace(sb, joints=xs[nb], origin=orgs[nb])
    rec = {na: _recover(sa, sb, off, sa.length, e + w),
           nb: _recover(sb, sa, -off, sb.length, e + w)}
    meas = {k: meter(k, rec[k][0]) for k in (na, nb)}
    n_dropped = _confirm_cracks(rec, meas, (na, nb), off, meter)
    new: dict[str, FaultSurvey] = {}
    for name, target, other, shift in ((na, sa, sb, off), (nb, sb, sa, -off)):
        x, org = rec[name]
        faults, flags, used = meas[name]
        n_rec = sum(o == "paired" for o in org)
        flags = _origin_flags(flags, org)
        pairing = {
            "other_wheel_path": nb if name == na else na,
            "skew_offset_m": float(shift),
            "n_paired": 0,
            "n_recovered": int(n_rec),
            "n_cracks_unconfirmed_dropped": int(n_dropped[name]),
            "n_conflicts_resolved": int(n_moved),
            "paired": True,
            "layout_from_other_path": bool(not target.jointed),
        }
        evidence, slab = target.evidence, target.slab_length
        if not target.jointed and evidence is not None and other.evidence is not None:
            evidence = replace(evidence, jointed=True, layout=other.evidence.layout,
                               reason=(f"jointed, by the layout of the other wheel path "
                                       f"({pairing['other_wheel_path']}): "
                                       f"{other.evidence.reason}; this path alone: "
                                       f"{evidence.reason}"))
            slab = other.slab_length
        new[name] = replace(target, joints=x, faults=faults, flags=flags, exclusions=used,
                            origin=org, pairing=pairing, evidence=evidence, slab_length=slab)
    # per-joint offsets to the pair in the other path, after recovery
    a, b = new[na], new[nb]
    ia, ib = pair_joints(a.joints, b.joints, off, PAIR_TOLERANCE)
    for s, i_s, i_o, sign in ((a, ia, ib, 1.0), (b, ib, ia, -1.0)):
        po = np.full(s.count, np.nan)
        other_x = (b if s is a else a).joints
        po[i_s] = other_x[i_o] - s.joints[i_s]
        s.pair_offsets = po
        assert s.pairing is not None
        s.pairing["n_paired"] = int(i_s.size)
        s.pairing["skew_offset_p50_m"] = (float(np.median(sign * po[i_s])) * sign
                                          if i_s.size else float("nan"))
    return new


__all__ = ["MAX_SKEW_OFFSET", "PAIR_TOLERANCE", "pair_joints", "skew_offset",
           "survey_wheel_paths"]
