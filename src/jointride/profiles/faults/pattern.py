"""Joint layouts: repeating patterns of slab lengths, the phase of each joint, and the joints the
layout predicts where no step stands out.

A *layout* is the sequence of joint positions of a jointed pavement.  It is described by a
:class:`Pattern`: the slab lengths met in order, repeating (one length for uniform slabs; e.g.
12-13-19-18 ft for the repeating random spacing several agencies built).  The joints found with
confidence (the *anchors*) are given a phase in the pattern by a Viterbi search
(:func:`assign_phases`); between two anchors the pattern says how many slabs lie between them
and where their joints are (:func:`fill_layout`); each such predicted joint is then placed on
the most likely sample near its predicted position (:func:`snap_predicted`), where its fault is
measured however small it is.  The section faulting metric of 23 CFR 490.311(b)(4)(iii) is the
average over *all* joints of a section, so the small faults count with the large ones.

All positions are from the first sample of the profile. [m]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...errors import InputError
from ...units import UNITS

#: Most slabs in one repeating pattern. [-]
MAX_PATTERN_SLABS = 8
#: Shortest and longest period of a layout searched (one slab or one repeat of a pattern). [m]
PERIOD_RANGE = (2.0, 25.0)
#: Cost of a joint the pattern says is there but no anchor marks (in units of a squared z/2). [-]
MISS_COST = 0.5
#: Largest stretch beyond the first and last anchors over which joints are predicted, as a
#: number of periods (at least 100 m). [-]
EXTEND_PERIODS = 10
#: Largest number of slabs between two anchors over which joints are predicted. [-]
MAX_FILL_SLABS = 40

_FT = UNITS["length"]["ft"]


@dataclass(frozen=True)
class Pattern:
    """A repeating sequence of slab lengths (one length: uniform slabs).

    Parameters
    ----------
    spacings : tuple of float
        Slab lengths in the order met in the direction of travel. [m]
    """

    spacings: tuple[float, ...]

    def __post_init__(self) -> None:
        s = tuple(float(v) for v in self.spacings)
        if not s or any(not np.isfinite(v) or v <= 0 for v in s):
            raise InputError(f"pattern={self.spacings!r}: expected one or more slab lengths > 0 m")
        if len(s) > MAX_PATTERN_SLABS:
            raise InputError(f"pattern={self.spacings!r}: expected at most {MAX_PATTERN_SLABS} "
                             "slab lengths in one repeat")
        object.__setattr__(self, "spacings", s)

    @property
    def m(self) -> int:
        """Slabs in one repeat. [-]"""
        return len(self.spacings)

    @property
    def period(self) -> float:
        """Length of one repeat of the pattern. [m]"""
        return float(sum(self.spacings))

    @property
    def uniform(self) -> bool:
        """Whether all slabs have the same length (within 1 mm)."""
        return max(self.spacings) - min(self.spacings) < 1e-3

    def hop(self, phase: int, n: int) -> float:
        """Distance from the joint of ``phase`` to the joint ``n`` slabs further. [m]

        The joint of phase ``p`` is the start of slab ``spacings[p]``.

        Parameters
        ----------
        phase : int
            Phase of the first joint (which slab of the pattern starts there). [-]
        n : int
            Slabs spanned. [-]

        Returns
        -------
        float
            The distance. [m]
        """
        m = self.m
        full, rest = divmod(int(n), m)
        s = full * self.period
        for t in range(rest):
            s += self.spacings[(phase + t) % m]
        return float(s)

    def rotated(self, phase: int) -> Pattern:
        """The same pattern starting at slab ``phase``.

        Parameters
        ----------
        phase : int
            The slab of this pattern that comes first. [-]

        Returns
        -------
        Pattern
        """
        k = int(phase) % self.m
        return Pattern(self.spacings[k:] + self.spacings[:k])

    def describe(self) -> str:
        """The pattern in words, in m and ft, e.g. ``"3.66-3.96-5.79-5.49 m (12-13-19-18 ft)"``."""
        m_txt = "-".join(f"{v:.2f}" for v in self.spacings)
        ft_txt = "-".join(f"{v / _FT:.1f}".rstrip("0").rstrip(".") for v in self.spacings)
        kind = "uniform" if self.uniform else "repeating pattern"
        return f"{kind} {m_txt} m ({ft_txt} ft)"

    def to_dict(self) -> dict[str, Any]:
        """``spacings_m``, ``period_m``, ``n_slabs``, ``uniform`` and ``description``. [m]"""
        return {"spacings_m": [float(v) for v in self.spacings], "period_m": self.period,
                "n_slabs": self.m, "uniform": self.uniform, "description": self.describe()}


def as_pattern(value: Any, field_name: str = "pattern") -> Pattern:
    """A :class:`Pattern` from a pattern, a number or a sequence of slab lengths.

    Parameters
    ----------
    value : Pattern, float or sequence of float
        Slab lengths in order, each at least 0.5 m. [m]
    field_name : str
        Name used in error messages.

    Returns
    -------
    Pattern
    """
    if isinstance(value, Pattern):
        return value
    try:
        arr = np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{field_name}={value!r}: expected slab lengths in m, e.g. "
                         "(3.66, 3.96, 5.79, 5.49)") from None
    if arr.ndim != 1:
        raise InputError(f"{field_name}={value!r}: expected a flat list of slab lengths [m]")
    if arr.size and (not np.all(np.isfinite(arr)) or np.any(arr < 0.5)):
        raise InputError(f"{field_name}={value!r}: expected slab lengths of at least 0.5 m")
    return Pattern(tuple(float(v) for v in arr))


def pattern_from_anchors(positions: ArrayLike, period: float, tol: float) -> Pattern | None:
    """The slab lengths of one period, from the joints found one period apart.

    For every anchor with another anchor one period later (within ``2 tol``), the joints in
    between cut the period into parts: the composition seen from that joint's phase.  The
    largest number of parts ``m`` seen in at least 10 % of the windows (and three) is taken (a
    missed joint merges two parts; an extra anchor, which needs partners a period away, is
    rare), the compositions with ``m`` parts are rotated onto
    the first of them (the rotation with the least total difference) and the median of each part
    is the pattern, scaled to sum to the period.  Parts that differ by less than ``2 tol`` from
    each other make uniform slabs.  None when no anchor has a partner one period away.

    Parameters
    ----------
    positions : array_like
        Anchors: joints found with confidence, ascending. [m]
    period : float
        Length of one repeat (from :func:`estimate_period`). [m]
    tol : float
        Half-width of the window about a predicted joint. [m]

    Returns
    -------
    Pattern or None
    """
    x = np.sort(np.asarray(positions, dtype=float))
    if x.size < 3:
        return None
    comps: dict[int, list[NDArray]] = {}
    j = np.searchsorted(x, x + period)
    for i in range(x.size):
        best = None
        for k in (j[i] - 1, j[i]):
            if i < k < x.size and abs(x[k] - x[i] - period) <= 2 * tol:
                if best is None or abs(x[k] - x[i] - period) < abs(x[best] - x[i] - period):
                    best = k
        if best is None:
            continue
        parts = np.diff(x[i : best + 1])
        if parts.size <= MAX_PATTERN_SLABS:
            comps.setdefault(parts.size, []).append(parts)
    if not comps:
        return None
    freq = {k: len(v) for k, v in comps.items()}
    total = sum(freq.values())
    m = max(k for k, v in freq.items() if v >= max(3, 0.1 * total) or v == max(freq.values()))
    rows = np.array(comps[m])
    ref = rows[0]
    # every composition rotated onto the first: the rotation of least total difference
    cols = (np.arange(m)[None, :] + np.arange(m)[:, None]) % m  # rotation s: columns s, s+1, ..
    diff = np.abs(rows[:, cols] - ref[None, None, :]).sum(axis=2)  # (rows, rotations)
    best = np.argmin(diff, axis=1)
    aligned = rows[np.arange(rows.shape[0])[:, None], cols[best]]
    a = np.median(aligned, axis=0)
    a = a * period / a.sum()
    if a.max() - a.min() < 2 * tol:
        return Pattern((period / m,))
    return Pattern(tuple(float(v) for v in a))


def period_partners(positions: ArrayLike, period: float, tol: float) -> NDArray:
    """Number of other candidates one, two and three periods away (within ``tol sqrt(k)``).

    The joints of a repeating pattern repeat every period, whatever the slabs in between; an
    isolated event (a crack, a pothole, a patch end) has a partner at a given distance only by
    chance.  Each of the six distances ``+-k P`` counts at most once. [-]

    Parameters
    ----------
    positions : array_like
        Candidate positions, ascending. [m]
    period : float
        Period of the layout. [m]
    tol : float
        Half-width of the window about one period. [m]

    Returns
    -------
    ndarray of int
        Partners of each candidate, 0 to 6.
    """
    x = np.asarray(positions, dtype=float)
    out = np.zeros(x.size, dtype=np.int64)
    if x.size < 2:
        return out
    for k in (1, 2, 3):
        half = tol * np.sqrt(k)
        for sgn in (-1.0, 1.0):
            target = x + sgn * k * period
            j = np.clip(np.searchsorted(x, target), 1, x.size - 1)
            d = np.minimum(np.abs(x[j] - target), np.abs(x[j - 1] - target))
            out += d <= half
    return out


def _hops(pattern: Pattern, n_max: int) -> NDArray:
    """``H[q, n]``: distance from the joint of phase ``q`` to the joint ``n`` slabs on. [m]"""
    m = pattern.m
    s = np.array(pattern.spacings)
    ext = np.concatenate([[0.0], np.cumsum(np.tile(s, n_max // m + 2))])
    q = np.arange(m)[:, None]
    n = np.arange(n_max + 1)[None, :]
    return np.asarray(ext[q + n] - ext[q])


def assign_phases(
    positions: ArrayLike, pattern: Pattern, sigma: float, *, n_max: int = MAX_FILL_SLABS
) -> tuple[NDArray, NDArray, NDArray]:
    """Phase of each anchor in the pattern, and the slabs between consecutive anchors.

    A Viterbi search over the anchors in order: the state is the phase of the joint (which slab
    of the pattern starts there); going from phase ``q`` over a gap ``g`` to phase ``q'`` means
    ``n`` slabs with ``n = q' - q (mod m)``, ``1 <= n <= n_max``, at the cost
    ``(g - H(q, n))^2 / (2 sigma^2 n) + MISS_COST (n - 1)`` (the gap's Gaussian misfit, its
    spread growing as ``sqrt(n)``, and the joints in between that no anchor marks).  The path of
    least total cost gives the phases.

    Parameters
    ----------
    positions : array_like
        Anchors, ascending. [m]
    pattern : Pattern
        The layout's slab lengths.
    sigma : float
        Standard deviation of a one-slab gap about its nominal length. [m]
    n_max : int
        Most slabs between two consecutive anchors. [-]

    Returns
    -------
    phases : ndarray of int
        Phase of each anchor. [-]
    slabs : ndarray of int, shape (n - 1,)
        Slabs between consecutive anchors. [-]
    residual : ndarray, shape (n - 1,)
        Gap minus the pattern's distance for those slabs, divided by ``sqrt(slabs)``. [m]
    """
    x = np.asarray(positions, dtype=float)
    m = pattern.m
    if x.size == 0:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    n_max = int(np.ceil(n_max / m) * m)  # whole repeats: every phase reachable alike
    h = _hops(pattern, n_max)
    g = np.diff(x)
    sig2 = max(float(sigma), 1e-6) ** 2
    nn = np.arange(1, n_max + 1)
    # c[k, q, n]: the cost of gap k from phase q over n slabs
    c = ((g[:, None, None] - h[None, :, 1:]) ** 2 / (2 * sig2 * nn[None, None, :])
         + MISS_COST * (nn - 1)[None, None, :])
    # per gap and start phase q, the best n of each residue j = (n - 1) mod m (destination
    # phase (q + 1 + j) mod m): n_max / m candidates each
    cr = c.reshape(g.size, m, n_max // m, m)
    best_k = np.argmin(cr, axis=2)  # (gap, q, j)
    colmin = np.take_along_axis(cr, best_k[:, :, None, :], axis=2)[:, :, 0, :]
    q_idx = np.arange(m)[:, None]
    jj = (np.arange(m)[None, :] - q_idx - 1) % m  # J[q, q']: residue from q to q'
    phases = np.zeros(x.size, dtype=np.int64)
    slabs = np.zeros(g.size, dtype=np.int64)
    if m == 1:  # no phases: each gap's best slab count on its own
        slabs[:] = best_k[:, 0, 0] + 1
    else:
        cost = np.zeros(m)
        back = np.zeros((g.size, m), dtype=np.int64)
        for k in range(g.size):
            vals = cost[:, None] + colmin[k][q_idx, jj]  # (q, q')
            back[k] = np.argmin(vals, axis=0)
            cost = vals[back[k], np.arange(m)]
        phases[-1] = int(np.argmin(cost))
        for k in range(g.size - 1, -1, -1):
            q = back[k, phases[k + 1]]
            j = (phases[k + 1] - q - 1) % m
            slabs[k] = best_k[k, q, j] * m + j + 1
            phases[k] = q
    resid = (g - h[phases[:-1], slabs]) / np.sqrt(slabs)
    return phases, slabs, resid


def fill_layout(
    positions: ArrayLike,
    phases: ArrayLike,
    slabs: ArrayLike,
    good: ArrayLike,
    pattern: Pattern,
    x_lo: float,
    x_hi: float,
) -> tuple[NDArray, NDArray]:
    """The joints the layout predicts between and beyond the anchors. [m]

    Between two consecutive anchors joined by a good link (``good``), the ``slabs - 1``
    joints of the pattern, each at its nominal distance scaled to the actual gap (so a
    distance-measurement drift or a longer/shorter stretch is shared out).  Beyond the first
    and last anchors, the pattern's joints outwards, at most ``EXTEND_PERIODS`` periods (at
    least 100 m), within ``[x_lo, x_hi]``.  Gaps with a bad link (the pattern does not fit)
    get no predicted joints: the layout is unknown there.

    Parameters
    ----------
    positions, phases, slabs, good : array_like
        Anchors [m], their phases and the slabs between consecutive ones, and whether each
        link fits (from :func:`assign_phases`).
    pattern : Pattern
        The layout.
    x_lo, x_hi : float
        Range in which joints are predicted. [m]

    Returns
    -------
    predicted : ndarray
        Predicted joint positions, ascending. [m]
    predicted_phases : ndarray of int
        Their phases. [-]
    """
    x = np.asarray(positions, dtype=float)
    ph = np.asarray(phases, dtype=np.int64)
    sl = np.asarray(slabs, dtype=np.int64)
    ok = np.asarray(good, dtype=bool)
    m = pattern.m
    out: list[float] = []
    out_ph: list[int] = []
    for k in range(x.size - 1):
        n = int(sl[k])
        if not ok[k] or n < 2:
            continue
        nominal = pattern.hop(int(ph[k]), n)
        scale = (x[k + 1] - x[k]) / nominal
        for t in range(1, n):
            out.append(float(x[k] + scale * pattern.hop(int(ph[k]), t)))
            out_ph.append(int((ph[k] + t) % m))
    if x.size:
        reach = max(EXTEND_PERIODS * pattern.period, 100.0)
        # backwards from the first anchor: the slab before phase p is spacings[p - 1]
        p, pos = int(ph[0]), float(x[0])
        while True:
            p = (p - 1) % m
            pos -= pattern.spacings[p]
            if pos < x_lo or x[0] - pos > reach:
                break
            out.append(pos)
            out_ph.append(p)
        p, pos = int(ph[-1]), float(x[-1])
        while True:
            pos += pattern.spacings[p]
            p = (p + 1) % m
            if pos > x_hi or pos - x[-1] > reach:
                break
            out.append(pos)
            out_ph.append(p)
    order = np.argsort(out, kind="stable")
    return np.asarray(out, dtype=float)[order], np.asarray(out_ph, dtype=np.int64)[order]


def snap_predicted(
    score: NDArray, dx: float, predicted: ArrayLike, half_width: float, sigma: float
) -> NDArray:
    """Most likely sample of each predicted joint: the prior about it times the step evidence.

    Over the samples within ``half_width`` of the prediction, the sample maximising
    ``S / 2 - d^2 / (2 sigma^2)`` (the detector's score ``S = z_step^2 + z_dip^2`` is about
    twice a log-likelihood ratio for a step there; ``d`` the distance to the prediction, the
    Gaussian prior of the saw-cut position); NaN scores (dropouts) are skipped.

    Parameters
    ----------
    score : ndarray
        Detector score at every sample (:class:`~jointride.profiles.faults.DetectionSignals`). [-]
    dx : float
        Sample interval. [m]
    predicted : array_like
        Predicted positions. [m]
    half_width : float
        Half-width of the window searched. [m]
    sigma : float
        Standard deviation of the position about its prediction. [m]

    Returns
    -------
    ndarray of int
        Sample index of each predicted joint.
    """
    p = np.asarray(predicted, dtype=float)
    n = score.size
    if p.size == 0:
        return np.zeros(0, dtype=np.int64)
    r = max(int(np.ceil(half_width / dx)), 0)
    centre = np.clip(np.round(p / dx).astype(np.int64), 0, n - 1)
    offs = np.arange(-r, r + 1)
    idx = np.clip(centre[:, None] + offs[None, :], 0, n - 1)
    d = idx * dx - p[:, None]
    s = score[idx]
    s = np.where(np.isfinite(s), s, 0.0)
    post = s / 2 - d**2 / (2 * max(sigma, 1e-6) ** 2)
    return np.asarray(idx[np.arange(p.size), np.argmax(post, axis=1)], dtype=np.int64)


__all__ = [
    "Pattern",
    "as_pattern",
    "assign_phases",
    "fill_layout",
    "pattern_from_anchors",
    "pattern_periodicity",
    "period_partners",
    "snap_predicted",
]


def pattern_periodicity(
    positions: ArrayLike, pattern: Pattern, tolerance: float, span: float
) -> tuple[float, float, float]:
    """How well joint candidates fit a repeating pattern, against chance.

    The pattern generalisation of :func:`~jointride.profiles.faults.periodicity`: the fraction
    ``F`` of the gaps between consecutive candidates that lie within ``tolerance * sqrt(n)`` of
    the distance ``H(q, n)`` from some phase ``q`` over ``n = 1 .. m + 1`` slabs (one missed
    joint allowed in a period), against the fraction ``F0`` that candidates at independent
    uniform positions of the same density would give (exponential gaps of rate
    ``lambda = n / span``; ``F0`` is their probability mass on the union of those windows),
    by the binomial ``z = (F - F0) / sqrt(F0 (1 - F0) / n_gaps)``.

    Parameters
    ----------
    positions : array_like
        Candidate joint positions. [m]
    pattern : Pattern
        The layout tested.
    tolerance : float
        Half-width of the window about a one-slab distance. [m]
    span : float
        Length of profile the candidates were sought in. [m]

    Returns
    -------
    fraction, null_fraction, z : float
        ``F``, ``F0`` and the z of their difference. [-]
    """
    p = np.sort(np.asarray(positions, dtype=float))
    nan = float("nan")
    if p.size < 2 or span <= 0:
        return nan, nan, nan
    n_max = pattern.m + 1
    h = _hops(pattern, n_max)[:, 1:]  # (q, n)
    half = tolerance * np.sqrt(np.arange(1, n_max + 1))[None, :] * np.ones_like(h)
    lo = (h - half).ravel()
    hi = (h + half).ravel()
    d = np.diff(p)
    fit = np.zeros(d.size, dtype=bool)
    for a, b in zip(lo, hi, strict=True):
        fit |= (d >= a) & (d <= b)
    f = float(fit.mean())
    # the union of the windows, merged, and its exponential probability mass
    order = np.argsort(lo)
    lam = p.size / span
    f0 = 0.0
    cur_a, cur_b = lo[order[0]], hi[order[0]]
    for i in order[1:]:
        if lo[i] <= cur_b:
            cur_b = max(cur_b, hi[i])
            continue
        f0 += float(np.exp(-lam * max(cur_a, 0.0)) - np.exp(-lam * cur_b))
        cur_a, cur_b = lo[i], hi[i]
    f0 += float(np.exp(-lam * max(cur_a, 0.0)) - np.exp(-lam * cur_b))
    f0 = min(max(f0, 1e-6), 1 - 1e-6)
    z = (f - f0) / np.sqrt(f0 * (1 - f0) / d.size)
    return f, f0, float(z)
