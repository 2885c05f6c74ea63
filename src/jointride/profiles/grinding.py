"""Grinding simulation (smoothness assurance): where to grind, how deep, and what it buys.

The ground surface
------------------
A grinding machine rides on the pavement and its cutting head removes what
stands above the line the machine bridges; it cannot raise a dip.  Here the
machine is reduced to two numbers: a *head length* ``L`` [m], the distance
between the two supports it rides on (the head sits midway), and a *depth
limit* ``d`` [m] per zone.  The head's level is the chord between the
supports, ``s(x) = (y(x - L/2) + y(x + L/2)) / 2``, and grinding a zone to
depth ``d`` gives

.. math::

    g(x) = y(x) - \\min\\left(d, \\max(0,\\, y(x) - s(x))\\right),

i.e. high spots are cut down toward the bridged surface, never by more than
``d``, and nothing is added (``g <= y`` everywhere; ``g`` falls as ``d``
grows).  Zones are widened to where ``y <= s`` so that the cut starts and
ends at zero depth (no step at a zone's edge).  This is a simplified model of
our own, not the simulation of any program: a real machine's cut depends on
its bogie geometry and on the operator.

Finding the plan (greedy, documented)
-------------------------------------
The target is either a fixed-interval IRI per segment
(:func:`jointride.profiles.segments.segment_iri`, filter run continuously over
the whole profile) or a localized-roughness
threshold on the continuous IRI (:func:`jointride.profiles.segments.continuous_iri` and
:func:`jointride.profiles.segments.localized_roughness`; FHWA's localized-roughness
specification uses a 25 ft base, see :mod:`jointride.profiles.segments`).  With a depth cap
that starts at one ``step`` and rises by one step at a time up to ``max_depth``
(rounded down to whole steps), repeatedly:

1. take the worst violation (largest IRI above target) not yet given up at this
   cap -- for a segment target, the roughest stretch inside the worst segment;
2. deepen its zone by one ``step``, not below the cap;
3. keep the step if that violation's IRI fell; otherwise undo it and set the
   stretch aside: *blocked* if the cap stopped the
   cut, *rejected* (for good) if there was nothing left to cut or the cut did
   not help;
4. when every violation is set aside, raise the cap by one step and retry the
   blocked stretches; stop when none is blocked or the cap is ``max_depth``.

The plan returned is the state of the search with the least total excess over
the target (sum over segments, or over continuous-IRI windows; the earliest of
equals, i.e. the least material).  Small steps on the worst spot first remove
little material; the plan is not proven minimal (the problem is not convex).
It is monotone in the depth limit: the search with a larger limit runs through
every state of the search with a smaller one (the same deterministic steps, the
caps on one grid) and then goes on, so its best state is at least as good:
**less depth never gives a better result** (with ``max_iterations`` unset and
both limits at least one step).
The result reports whether every violation was fixed, recomputed from scratch
on the final ground profile.

Faulted joints
--------------
:func:`grind_faults` grinds only the faulted joints of a jointed pavement: at
each joint of a :func:`jointride.profiles.faults.fault_survey` the higher slab end
(the approach slab if the fault, approach minus leave per AASHTO R 36, is
positive) is cut by ``min(|f|, max_depth)`` at the joint, tapering linearly to
zero over the head length.  The IRI after that grinding is set beside the
paper's Eq. 17-18 estimate and the direct estimate (steps removed) of
:func:`jointride.profiles.survey.explain_faults`.

Units: SI inside (m; IRI m/km); depths reported in mm, removed area per unit
width in m^2 (equal to m^3 of material per metre of ground width).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import as_elevation, check_positive, check_spacing
from ..errors import InputError
from ..standards import e1926
from ..units import MI, finite_or_none, to_us, units_map
from .segments import (
    CONTINUOUS_WINDOW,
    continuous_iri,
    localized_roughness,
    segment_iri,
)

#: Default head (bridged) length: a project choice, not from a source; set the machine's. [m]
DEFAULT_HEAD_LENGTH = 3.0
#: Default depth limit, 1/4 in (a project choice, not from a source). [m]
DEFAULT_MAX_DEPTH = 0.00635
#: Default depth increment of the greedy search, 0.005 in (the default limit is 50 steps). [m]
DEFAULT_STEP = 0.000127

UNITS = {**units_map(dict.fromkeys((
    "start_m", "end_m", "length_m", "depth_mm", "max_depth_mm", "mean_depth_mm", "area_m2",
    "area_m2_per_km", "iri_m_per_km", "head_length_m", "target_iri_m_per_km", "fault_mm",
), 0.0))}


def _us(doc: dict[str, Any]) -> dict[str, Any]:
    """US customary view of a result dictionary, the ``units`` map's keys renamed too."""
    from ..units import key_unit, us_key

    out: dict[str, Any] = to_us(doc)
    out["units"] = {nk: key_unit(nk, "us") or v
                    for k, v in doc["units"].items() for nk in [us_key(k)[0]]}
    return out


def head_surface(elevation: ArrayLike, spacing: float, head_length: float) -> NDArray:
    """Level a grinding head sets at each position: the chord between its two supports. [m]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile, finite values. [m]
    spacing : float
        Sample interval. [m]
    head_length : float
        Distance between the machine's supports (the length it bridges); the head
        sits midway.  Rounded to an even number of intervals ``2h``. [m]

    Returns
    -------
    ndarray
        ``s[i] = (y[i - h] + y[i + h]) / 2``; within ``h`` samples of an end the
        chord shortens symmetrically (a support cannot leave the profile), so a
        constant grade is never ground. [m]

    Examples
    --------
    >>> head_surface([0.0, 0.0, 0.001, 0.0, 0.0], 1.0, 2.0).tolist()
    [0.0, 0.0005, 0.0, 0.0005, 0.0]
    """
    y = as_elevation(elevation)
    dx = check_spacing(spacing)
    L = check_positive(head_length, "head_length")
    h = max(1, int(round(L / (2 * dx))))
    n = len(y)
    i = np.arange(n)
    hi = np.minimum(h, np.minimum(i, n - 1 - i))  # shorter, still centred, at the ends
    return 0.5 * (y[i - hi] + y[i + hi])


def ground_profile(elevation: ArrayLike, spacing: float, depth: ArrayLike,
                   head_length: float = DEFAULT_HEAD_LENGTH) -> NDArray:
    """Profile after grinding with a per-sample depth limit (module notes). [m]

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile. [m]
    spacing : float
        Sample interval. [m]
    depth : float or array_like
        Depth limit at every sample (0 = not ground), >= 0. [m]
    head_length : float
        Bridged length of the head. [m]

    Returns
    -------
    ndarray
        ``y - min(depth, max(0, y - s))`` with ``s`` from :func:`head_surface`. [m]
    """
    y = as_elevation(elevation)
    d = np.broadcast_to(np.asarray(depth, dtype=float), y.shape)
    if not np.all(np.isfinite(d)) or np.any(d < 0):
        raise InputError("depth: expected finite depths >= 0 m")
    s = head_surface(y, spacing, head_length)
    return np.asarray(y - np.minimum(d, np.maximum(0.0, y - s)))


@dataclass
class GrindZone:
    """One stretch ground: start, end, length [m]; max and mean depth [m]; area [m^2].

    Parameters
    ----------
    start, end, length : float
        Where the stretch begins and ends, and its length. [m]
    max_depth, mean_depth : float
        Deepest and mean cut over the stretch. [m]
    area : float
        Cut depth integrated along the stretch. [m^2]
    """

    start: float
    end: float
    length: float
    max_depth: float
    mean_depth: float
    area: float

    def to_dict(self) -> dict[str, float]:
        """Keys with units; depths in mm.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {"start_m": self.start, "end_m": self.end, "length_m": self.length,
                "max_depth_mm": 1000.0 * self.max_depth,
                "mean_depth_mm": 1000.0 * self.mean_depth, "area_m2": self.area}


def _zones(removal: NDArray, dx: float, start: float, merge: float = 0.0) -> list[GrindZone]:
    """Stretches where material is removed; gaps shorter than ``merge`` [m] are bridged.

    A machine does not lift its head over a gap shorter than its length, so such
    gaps are counted in the zone's length (their removal is what it is, often 0).
    """
    cut = removal > 0
    edges = np.diff(np.concatenate(([0], cut.astype(np.int8), [0])))
    i0 = np.flatnonzero(edges == 1).tolist()
    i1 = np.flatnonzero(edges == -1).tolist()  # exclusive
    runs: list[list[int]] = []
    for a, b in zip(i0, i1, strict=True):
        if runs and (a - runs[-1][1]) * dx < merge:
            runs[-1][1] = b
        else:
            runs.append([a, b])
    out = []
    for a, b in runs:
        r = removal[a:b]
        out.append(GrindZone(start=start + (a - 0.5) * dx, end=start + (b - 0.5) * dx,
                             length=(b - a) * dx, max_depth=float(r.max()),
                             mean_depth=float(r.mean()), area=float(r.sum() * dx)))
    return out


@dataclass
class GrindResult:
    """A grinding plan and the profile after it.

    Parameters
    ----------
    elevation, ground : ndarray
        Profile before and after. [m]
    depth : ndarray
        Depth limit set at each sample by the plan. [m]
    spacing, start : float
        Sample interval and distance of the first sample. [m]
    mode : {"segment", "continuous"}
    target : float
        Segment IRI target or continuous-IRI threshold. [m/km]
    base_length : float
        Segment length or continuous-IRI window. [m]
    head_length, max_depth, step : float  [m]
    zones : list of GrindZone
    iri_before, iri_after : float
        Whole-profile IRI (ASTM E1926). [m/km]
    index_before, index_after : ndarray
        Segment IRI, or continuous IRI, before and after. [m/km]
    index_distance : ndarray
        Segment starts, or window centres. [m]
    met : bool
        No violation left, recomputed from scratch on ``ground``.
    unmet : list of dict
        Violations left (start_m, end_m, iri_m_per_km).
    iterations : int
        Trial steps taken by the search. [-]
    channel : str
        Channel name.
    """

    elevation: NDArray
    ground: NDArray
    depth: NDArray
    spacing: float
    start: float
    mode: str
    target: float
    base_length: float
    head_length: float
    max_depth: float
    step: float
    zones: list[GrindZone]
    iri_before: float
    iri_after: float
    index_before: NDArray
    index_after: NDArray
    index_distance: NDArray
    met: bool
    unmet: list[dict[str, float]] = field(default_factory=list)
    iterations: int = 0
    channel: str = ""

    @property
    def removal(self) -> NDArray:
        """Material removed at each sample, ``elevation - ground`` (>= 0). [m]"""
        return np.asarray(self.elevation - self.ground)

    @property
    def length(self) -> float:
        """Profile length. [m]"""
        return (len(self.elevation) - 1) * self.spacing

    @property
    def removed_area(self) -> float:
        """Integral of the removal along the profile, per metre of width. [m^2]"""
        return float(self.removal.sum() * self.spacing)

    @property
    def ground_length(self) -> float:
        """Total length ground. [m]"""
        return float(sum(z.length for z in self.zones))

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """JSON-ready dictionary; units in every key and a ``units`` map.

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
        km = self.length / 1000.0

        out: dict[str, Any] = {
            "channel": self.channel,
            "mode": self.mode,
            ("target_iri_m_per_km" if self.mode == "segment"
             else "threshold_iri_m_per_km"): self.target,
            ("segment_length_m" if self.mode == "segment" else "window_m"): self.base_length,
            "head_length_m": self.head_length,
            "max_depth_mm": 1000.0 * self.max_depth,
            "step_mm": 1000.0 * self.step,
            "met": self.met,
            "n_iterations": self.iterations,
            "iri_before_m_per_km": finite_or_none(self.iri_before),
            "iri_after_m_per_km": finite_or_none(self.iri_after),
            "length_m": self.length,
            "ground_length_m": self.ground_length,
            "removed_area_m2": self.removed_area,
            "area_m2_per_km": self.removed_area / km if km > 0 else None,
            "zones": [z.to_dict() for z in self.zones],
            "unmet": list(self.unmet),
            "units": dict(UNITS),
        }
        if self.mode == "segment":
            out["segments"] = [
                {"start_m": float(x), "iri_before_m_per_km": finite_or_none(b),
                 "iri_after_m_per_km": finite_or_none(a)}
                for x, b, a in zip(self.index_distance, self.index_before, self.index_after,
                                   strict=True)
            ]
        return _us(out) if units == "us" else out

    def to_frame(self) -> Any:
        """One row per grind zone (pandas).

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        rows = [z.to_dict() for z in self.zones]
        frame = pd.DataFrame(rows, columns=["start_m", "end_m", "length_m", "max_depth_mm",
                                            "mean_depth_mm", "area_m2"])
        frame.insert(0, "channel", self.channel)
        return frame


class _Evaluator:
    """Signed IRI-filter output of the current ground profile, updated locally per trial.

    The filter is linear: grinding ``Δg`` on samples ``[a, b)`` changes the rate by
    the zero-state response to the change of the 250 mm slope, which starts at
    ``a - k`` and decays after ``b``; it is computed until ``||ST^T|| < 1e-14``
    (below round-off), so the update equals a full recomputation to ~1e-14.  A
    change that touches the E1926 start (samples 0 or ``i11``, clause 8.4) is
    recomputed in full.
    """

    def __init__(self, y: NDArray, dx: float) -> None:
        from .compare import suspension_rate

        self.dx = dx
        self.k = e1926.base_samples(dx)
        self.st, self.pr = e1926.transition_matrices(dx)
        self.i11 = max(1, min(int(np.floor(e1926.INIT_LENGTH / dx + 0.5)), len(y) - 1))
        p, t = self.st.copy(), 1
        while np.max(np.abs(p)) > 1e-14 and t < 1 << 24:
            p, t = p @ p, 2 * t
        self.tail = t
        self.full = suspension_rate
        self.rate = suspension_rate(y, dx)

    def local(self, dg: NDArray, a: int) -> tuple[int, int, NDArray]:
        """Rate change of a profile change ``dg`` on samples ``[a, a + len(dg))``.

        Returns ``(i0, iend, new)``: the new signed rate on intervals ``[i0, iend)``;
        outside them the rate is unchanged (to ~1e-14 relative).  Needs
        ``a > 0`` and the change clear of sample ``i11`` (see :meth:`touches_start`). [m/m]
        """
        from ..standards.e1926 import linear_states as _linear_states

        k, nr = self.k, len(self.rate)
        b = a + len(dg)
        i0 = max(0, a - k)
        i1 = min(nr, b)
        iend = min(nr, i1 + self.tail)
        full = np.zeros(i1 + k - i0)
        full[a - i0:b - i0] = dg
        ds = np.zeros(iend - i0)
        ds[: i1 - i0] = (full[k:k + i1 - i0] - full[: i1 - i0]) / (k * self.dx)
        xs = _linear_states(self.st, self.pr.reshape(4, 1), ds.reshape(-1, 1), np.zeros(4))
        return i0, iend, self.rate[i0:iend] + (xs[:, 0] - xs[:, 2])

    def touches_start(self, a: int, b: int) -> bool:
        """Whether samples [a, b) include those of the E1926 start slope (0 or i11)."""
        return a <= 0 or a <= self.i11 < b

    def trial(self, g: NDArray, g_new: NDArray, a: int, b: int) -> NDArray:
        """Signed rate of ``g_new``, which differs from ``g`` only on samples [a, b). [m/m]"""
        from ..standards.e1926 import linear_states as _linear_states

        if a <= 0 or (a <= self.i11 < b):
            return np.asarray(self.full(g_new, self.dx))
        k, nr = self.k, len(self.rate)
        dg = g_new - g
        i0 = max(0, a - k)
        i1 = min(nr, b)
        iend = min(nr, i1 + self.tail)
        ds = np.zeros(iend - i0)
        ds[: i1 - i0] = (dg[i0 + k:i1 + k] - dg[i0:i1]) / (k * self.dx)
        xs = _linear_states(self.st, self.pr.reshape(4, 1), ds.reshape(-1, 1), np.zeros(4))
        out = self.rate.copy()
        out[i0:iend] += xs[:, 0] - xs[:, 2]
        return out


class _Planner:
    """The planner's running view of the target's index, updated locally per trial.

    Holds the signed filter output (:class:`_Evaluator`) and, for a segment target,
    every segment's IRI (the segments of :func:`jointride.profiles.segments.segment_iri`), or,
    for a threshold, the continuous IRI (as :func:`jointride.profiles.segments.continuous_iri`).
    A trial changes them only over the intervals its filter response reaches.
    """

    def __init__(self, y: NDArray, dx: float, mode: str, target: float, base: float) -> None:
        from .segments import _segment_bounds

        self.ev = _Evaluator(y, dx)
        self.dx, self.mode, self.target, self.n = dx, mode, target, len(y)
        self.arate = np.abs(self.ev.rate)
        nr = len(self.arate)
        if mode == "segment":
            bounds, _ = _segment_bounds(len(y) - 1, dx, base)
            self.bounds = bounds
            self.ra = np.minimum(bounds[:-1], nr)
            self.re = np.minimum(bounds[1:], nr)
            c = np.concatenate(([0.0], np.cumsum(self.arate)))
            cnt = self.re - self.ra
            with np.errstate(invalid="ignore", divide="ignore"):
                self.index = np.where(cnt > 0, 1000.0 * (c[self.re] - c[self.ra])
                                      / np.maximum(cnt, 1), np.nan)
        else:
            self.m = max(1, int(math.floor(base / dx + 0.5)))
            c = np.concatenate(([0.0], np.cumsum(self.arate)))
            self.index = 1000.0 * (c[self.m:] - c[:-self.m]) / self.m

    def violations(self, index: NDArray) -> list[tuple[float, int, int]]:
        """(excess [m/km], first sample, end sample) of every violation of an index."""
        t = self.target
        if self.mode == "segment":
            over = np.flatnonzero(np.nan_to_num(index, nan=-np.inf) > t)
            return [(float(index[j] - t), int(self.bounds[j]),
                     min(self.n, int(self.bounds[j + 1]) + 1)) for j in over.tolist()]
        above = np.nan_to_num(index, nan=-np.inf) > t
        edges = np.diff(np.concatenate(([0], above.astype(np.int8), [0])))
        w0 = np.flatnonzero(edges == 1).tolist()
        w1 = (np.flatnonzero(edges == -1) - 1).tolist()
        return [(float(index[a:b + 1].max() - t), max(0, a - 1), min(self.n, b + self.m + 2))
                for a, b in zip(w0, w1, strict=True)]

    def trial(self, g: NDArray, g_new_slice: NDArray, a: int
              ) -> tuple[tuple[int, int, NDArray], NDArray]:
        """Rate change and the new index for ``g`` changed on [a, a + len(slice))."""
        b = a + len(g_new_slice)
        if self.ev.touches_start(a, b):
            g_new = g.copy()
            g_new[a:b] = g_new_slice
            new = self.ev.full(g_new, self.dx)
            i0, iend = 0, len(new)
        else:
            i0, iend, new = self.ev.local(g_new_slice - g[a:b], a)
        anew = np.abs(new)
        index = self.index.copy()
        if self.mode == "segment":
            js = np.flatnonzero((self.ra < iend) & (self.re > i0))
            for j in js.tolist():
                lo, hi = int(self.ra[j]), int(self.re[j])
                if hi <= lo:
                    continue
                seg = self.arate[lo:hi].copy()
                o0, o1 = max(lo, i0), min(hi, iend)
                seg[o0 - lo:o1 - lo] = anew[o0 - i0:o1 - i0]
                index[j] = 1000.0 * float(seg.mean())
        else:
            m = self.m
            lo = max(0, i0 - m + 1)
            hi = min(len(index), iend)  # windows lo .. hi - 1 change
            loc = self.arate[lo:hi + m - 1].copy()
            loc[i0 - lo:iend - lo] = anew[: min(iend, hi + m - 1) - i0]
            c = np.concatenate(([0.0], np.cumsum(loc)))
            index[lo:hi] = 1000.0 * (c[m:m + hi - lo] - c[: hi - lo]) / m
        return (i0, iend, new), index

    def objective(self, index: NDArray) -> float:
        """Total excess over the target: sum over segments, or windows times dx. [m/km]"""
        ex = float(np.sum(np.maximum(0.0, np.nan_to_num(index, nan=0.0) - self.target)))
        return ex if self.mode == "segment" else ex * self.dx

    def commit(self, change: tuple[int, int, NDArray], index: NDArray) -> None:
        """Accept a trial's rate change and index."""
        i0, iend, new = change
        self.ev.rate[i0:iend] = new
        self.arate[i0:iend] = np.abs(new)
        self.index = index

    def roughest(self, a0: int, b0: int, window: float, skip: NDArray
                 ) -> tuple[int, int] | None:
        """Samples [a, b) of the roughest window centred in [a0, b0), not skipped."""
        m = max(1, int(math.floor(window / self.dx + 0.5)))
        nr = len(self.arate)
        lo = max(0, a0 - m // 2)
        hi = min(nr - m + 1, b0 - m // 2)
        if hi <= lo:
            return None
        c = np.concatenate(([0.0], np.cumsum(self.arate[lo:hi + m - 1])))
        vals = c[m:m + hi - lo] - c[: hi - lo]
        centres = np.minimum(np.arange(lo, hi) + m // 2, len(skip) - 1)
        vals = np.where(skip[centres], -np.inf, vals)
        j = int(np.argmax(vals))
        if not np.isfinite(vals[j]):
            return None
        return lo + j, min(self.n, lo + j + m + 1)


def _segment_violations(seg: Any, dx: float, target: float, n: int
                        ) -> list[tuple[float, int, int]]:
    out = []
    for j in range(len(seg)):
        v = seg.iri[j]
        if seg.valid[j] and v > target:
            a = int(round(seg.start[j] / dx))
            b = int(round(seg.end[j] / dx)) + 1
            out.append((float(v - target), a, min(b, n)))
    return out


def _spot_violations(cont: Any, dx: float, target: float, n: int
                     ) -> list[tuple[float, int, int]]:
    spots = localized_roughness(cont, target)
    out = []
    half = 0.5 * cont.window
    for j in range(len(spots)):
        a = int(math.floor((spots.start[j] - half) / dx))
        b = int(math.ceil((spots.end[j] + half) / dx)) + 1
        out.append((float(spots.peak[j] - target), max(a, 0), min(b, n)))
    return out


def _violations(g: NDArray, dx: float, mode: str, target: float, base: float
                ) -> tuple[list[tuple[float, int, int]], NDArray, NDArray]:
    """(excess, first sample, end sample) of every violation, from scratch; index, positions."""
    if mode == "segment":
        seg = segment_iri(g, dx, base)
        return _segment_violations(seg, dx, target, len(g)), seg.iri, seg.start
    cont = continuous_iri(g, dx, base)
    return _spot_violations(cont, dx, target, len(g)), cont.iri, cont.distance


def _widen(a: int, b: int, above: NDArray) -> tuple[int, int]:
    """Widen [a, b) to the nearest samples where the profile is not above the head surface."""
    n = len(above)
    while a > 0 and above[a]:
        a -= 1
    while b < n and above[b - 1]:
        b += 1
    return a, b


def grind(
    elevation: ArrayLike,
    spacing: float,
    *,
    target_iri: float | None = None,
    segment_length: float = 0.1 * MI,
    threshold: float | None = None,
    window: float = CONTINUOUS_WINDOW,
    head_length: float = DEFAULT_HEAD_LENGTH,
    max_depth: float = DEFAULT_MAX_DEPTH,
    step: float = DEFAULT_STEP,
    max_iterations: int | None = None,
    start: float = 0.0,
    channel: str = "",
) -> GrindResult:
    """Plan grinding so that a profile meets an IRI target with little material removed.

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile, finite values (fill dropouts first). [m]
    spacing : float
        Sample interval. [m]
    target_iri : float, optional
        Fixed-interval target: every segment's IRI at most this. [m/km]
    segment_length : float
        Segment length of the fixed-interval target [default 0.1 mi]. [m]
    threshold : float, optional
        Localized-roughness target: continuous IRI at most this (give exactly one
        of ``target_iri`` and ``threshold``). [m/km]
    window : float
        Continuous-IRI base length [default 25 ft]. [m]
    head_length : float
        Length the grinding head bridges (module notes). [m]
    max_depth : float
        Largest cut anywhere; rounded down to a whole number of steps (reported as
        ``max_depth``). [m]
    step : float
        Depth increment of the greedy search, and of its depth caps. [m]
    max_iterations : int, optional
        Stop after this many trial steps [default: none; the search ends anyway, as
        every step either deepens a cut within its limit or gives a stretch up]. [-]
    channel : str
        Channel name carried into the result.
    start : float
        Distance of the first sample (reported positions only). [m]

    Returns
    -------
    GrindResult
        Zones, depths, removed area, IRI before and after, and whether the target is
        met on the ground profile recomputed from scratch.
    """
    y, dx = _one_profile(elevation, spacing)
    if (target_iri is None) == (threshold is None):
        raise InputError("target_iri, threshold: give exactly one (a segment IRI target or a "
                         "continuous-IRI threshold) [m/km]")
    mode = "segment" if target_iri is not None else "continuous"
    target = check_positive(target_iri if target_iri is not None else threshold,
                       "target_iri" if mode == "segment" else "threshold", "m/km")
    base = check_positive(segment_length if mode == "segment" else window,
                     "segment_length" if mode == "segment" else "window")
    L = check_positive(head_length, "head_length")
    dmax = check_positive(max_depth, "max_depth")
    dstep = check_positive(step, "step")
    if max_iterations is not None and (not isinstance(max_iterations, (int, np.integer))
                                       or max_iterations < 0):
        raise InputError(f"max_iterations={max_iterations!r}: expected None or an integer >= 0")
    s = head_surface(y, dx, L)
    above = y > s
    excess0 = np.maximum(0.0, y - s)
    depth = np.zeros_like(y)
    given_up = np.zeros(len(y), dtype=bool)

    win = max(L, CONTINUOUS_WINDOW)
    half_head = int(round(0.5 * L / dx))
    g = y.copy()
    _, index0, where = _violations(g, dx, mode, target, base)
    plan = _Planner(y, dx, mode, target, base)
    viol = plan.violations(plan.index)
    dstep = min(dstep, dmax)  # a limit below one step is one step of that depth
    n_caps = max(1, int(math.floor(dmax / dstep + 1e-9)))
    dmax = n_caps * dstep  # whole steps: the guarantee below needs the caps on one grid
    level = 1
    steps = np.zeros(len(y), dtype=np.int64)  # depth limit in whole steps
    best_objective = plan.objective(plan.index)
    best_depth = depth.copy()
    rejected = np.zeros(len(y), dtype=bool)  # stretches this head cannot improve
    blocked = np.zeros(len(y), dtype=bool)  # stretches stopped by the current cap
    it = 0
    while max_iterations is None or it < max_iterations:
        cap = level * dstep
        if mode == "segment":
            open_v = [v for v in viol if not given_up[(v[1] + v[2] - 1) // 2]]
        else:
            open_v = [v for v in viol
                      if not (rejected | blocked)[(v[1] + v[2] - 1) // 2]]
        if not open_v:
            if not viol or level >= n_caps or not blocked.any():
                break
            level += 1  # retry what the cap stopped, one step deeper
            blocked[:] = False
            given_up[:] = False
            continue
        ex, a0, b0 = max(open_v)
        if mode == "segment":
            # the roughest stretch of the worst segment first (continuous IRI over the
            # head length or 25 ft, whichever is longer), not the whole segment
            zone = plan.roughest(a0, b0, win, rejected | blocked)
            if zone is None:
                given_up[a0:b0] = True
                continue
            za, zb = zone
        else:
            za, zb = a0, b0
        a, b = _widen(max(0, za - half_head), min(len(y), zb + half_head), above)
        it += 1
        k_new = np.minimum(level, steps[a:b] + 1)  # whole steps: exact on the cap grid
        d_new = k_new * dstep
        g_new = y[a:b] - np.minimum(d_new, excess0[a:b])
        changed = bool(np.any(g_new != g[a:b]))
        accept = False
        if changed:
            change, index = plan.trial(g, g_new, a)
            new_viol = plan.violations(index)
            # the violation's new excess: that of a violation still covering its middle
            mid = (a0 + b0 - 1) // 2
            here = [v[0] for v in new_viol if v[1] <= mid < v[2]]
            new_ex = max(here) if here else 0.0
            accept = new_ex < ex
        if accept:
            steps[a:b], depth[a:b], g[a:b] = k_new, d_new, g_new
            plan.commit(change, index)
            viol = new_viol
            objective = plan.objective(index)
            if objective < best_objective:  # the best state so far (ties: the earliest)
                best_objective, best_depth = objective, depth.copy()
            continue
        lo, hi = (za, zb) if mode == "segment" else (a0, b0)
        capped = not changed and bool(np.any((steps[a:b] >= level) & (excess0[a:b] > cap)))
        if capped:  # a deeper cap may help: retried at the next level
            blocked[lo:hi] = True
        else:  # nothing left to cut, or the cut did not help: given up for good
            rejected[lo:hi] = True
    depth = best_depth
    g = y - np.minimum(depth, excess0)
    final, index1, _ = _violations(g, dx, mode, target, base)
    unmet = [{"start_m": start + v[1] * dx, "end_m": start + (v[2] - 1) * dx,
              "iri_m_per_km": v[0] + target} for v in final]
    return GrindResult(
        elevation=y, ground=g, depth=depth, spacing=dx, start=float(start), mode=mode,
        target=target, base_length=base, head_length=L, max_depth=dmax, step=dstep,
        zones=_zones(y - g, dx, float(start), L), iri_before=e1926.iri(y, dx),
        iri_after=e1926.iri(g, dx), index_before=index0, index_after=index1,
        index_distance=start + where, met=not final, unmet=unmet, iterations=it,
        channel=channel,
    )


# --------------------------------------------------------------------------- faulted joints


@dataclass
class FaultGrindResult:
    """Grinding the faulted joints only, beside the Eq. 17-18 and direct estimates.

    Parameters
    ----------
    elevation, ground : ndarray
        Profile before and after. [m]
    spacing, head_length, max_depth : float  [m]
    joints, faults : ndarray
        Joint positions [m] and faults (approach minus leave, AASHTO R 36) [m].
    depths : ndarray
        Cut at each joint, ``min(|f|, max_depth)`` (0 where the fault is NaN). [m]
    residual : ndarray
        Fault left, ``sign(f) (|f| - depth)``. [m]
    iri_before, iri_after : float
        ASTM E1926 IRI before and after this grinding. [m/km]
    iri_eq17 : float
        Paper's Eq. 17 estimate (``sqrt(IRI_m^2 - IRI_o^2)``). [m/km]
    iri_direct : float
        Steps taken out of the profile (each leave slab raised by its fault). [m/km]
    psi_before, psi_after, psi_eq18, psi_direct : float
        PSI from the sprung-mass jerk (Liu & Wang Eqs. 8, 10; Eq. 18 through jerk). [-]
    note : str
        Why an estimate is NaN, if one is (from
        :func:`jointride.profiles.survey.explain_faults`).
    channel : str
        Channel name.
    """

    elevation: NDArray
    ground: NDArray
    spacing: float
    head_length: float
    max_depth: float
    joints: NDArray
    faults: NDArray
    depths: NDArray
    residual: NDArray
    iri_before: float
    iri_after: float
    iri_eq17: float
    iri_direct: float
    psi_before: float
    psi_after: float
    psi_eq18: float
    psi_direct: float
    note: str = ""
    channel: str = ""

    @property
    def removed_area(self) -> float:
        """Integral of the removal along the profile, per metre of width. [m^2]"""
        return float(np.sum(self.elevation - self.ground) * self.spacing)

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """JSON-ready dictionary; units in every key and a ``units`` map.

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

        length = (len(self.elevation) - 1) * self.spacing
        ground = self.depths > 0
        out: dict[str, Any] = {
            "channel": self.channel,
            "mode": "faults",
            "head_length_m": self.head_length,
            "max_depth_mm": 1000.0 * self.max_depth,
            "n_joints": int(len(self.joints)),
            "n_ground": int(ground.sum()),
            "ground_length_m": float(ground.sum() * self.head_length),
            "removed_area_m2": self.removed_area,
            "area_m2_per_km": self.removed_area / (length / 1000.0) if length > 0 else None,
            "iri_before_m_per_km": finite_or_none(self.iri_before),
            "iri_after_m_per_km": finite_or_none(self.iri_after),
            "iri_eq17_m_per_km": finite_or_none(self.iri_eq17),
            "iri_direct_m_per_km": finite_or_none(self.iri_direct),
            "psi_before": finite_or_none(self.psi_before),
            "psi_after": finite_or_none(self.psi_after),
            "psi_eq18": finite_or_none(self.psi_eq18),
            "psi_direct": finite_or_none(self.psi_direct),
            "note": self.note,
            "joints": [
                {"position_m": float(x), "fault_mm": finite_or_none(1000.0 * f),
                 "depth_mm": float(1000.0 * d), "residual_fault_mm": finite_or_none(1000.0 * r),
                 "side": "approach" if f > 0 else ("leave" if f < 0 else "none")}
                for x, f, d, r in zip(self.joints, self.faults, self.depths, self.residual,
                                      strict=True)
            ],
            "units": dict(UNITS, position_m="m", residual_fault_mm="mm"),
        }
        return _us(out) if units == "us" else out

    def to_frame(self) -> Any:
        """One row per joint (pandas).

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        frame = pd.DataFrame(self.to_dict()["joints"],
                             columns=["position_m", "fault_mm", "depth_mm",
                                      "residual_fault_mm", "side"])
        frame.insert(0, "channel", self.channel)
        return frame


def fault_removal(n: int, spacing: float, joints: ArrayLike, faults: ArrayLike,
                  head_length: float = DEFAULT_HEAD_LENGTH,
                  max_depth: float = DEFAULT_MAX_DEPTH) -> NDArray:
    """Material removed by grinding the higher slab end of every faulted joint. [m]

    Parameters
    ----------
    n : int
        Number of profile samples (first at distance 0). [-]
    spacing : float
        Sample interval. [m]
    joints, faults : array_like
        Joint positions [m] and faults (approach minus leave, AASHTO R 36) [m];
        NaN faults are left alone.
    head_length : float
        Length of the taper from full depth at the joint to zero. [m]
    max_depth : float
        Largest cut. [m]

    Returns
    -------
    ndarray (n,)
        ``min(|f|, max_depth) (1 - u / L)`` at distance ``u < L`` from the joint on
        the higher side (before it if ``f > 0``, after it if ``f < 0``); where tapers
        of neighbouring joints overlap the deeper cut is kept (one surface). [m]
    """
    dx = check_spacing(spacing)
    L = check_positive(head_length, "head_length")
    dmax = check_positive(max_depth, "max_depth")
    xj = np.asarray(joints, dtype=float)
    f = np.asarray(faults, dtype=float)
    if xj.shape != f.shape:
        raise InputError(f"faults: expected {len(xj)} values, one per joint")
    x = np.arange(n) * dx
    out = np.zeros(n)
    for xi, fi in zip(xj.tolist(), f.tolist(), strict=True):
        if not math.isfinite(fi) or fi == 0:
            continue
        d = min(abs(fi), dmax)
        u = (xi - x) if fi > 0 else (x - xi)  # distance into the higher slab
        i0 = max(0, int(math.floor((xi - L) / dx)))
        i1 = min(n, int(math.ceil((xi + L) / dx)) + 1)
        uu = u[i0:i1]
        cut = np.where((uu >= 0) & (uu < L), d * (1.0 - uu / L), 0.0)
        np.maximum(out[i0:i1], cut, out=out[i0:i1])
    return out


def grind_faults(
    elevation: ArrayLike,
    spacing: float,
    *,
    survey: Any = None,
    head_length: float = DEFAULT_HEAD_LENGTH,
    max_depth: float = DEFAULT_MAX_DEPTH,
    contact_length: float | None = None,
    channel: str = "",
    **survey_options: Any,
) -> FaultGrindResult:
    """Grind only the faulted joints, and compare with the Eq. 17-18 and direct estimates.

    Parameters
    ----------
    elevation : array_like, 1-D
        One wheel path of a jointed pavement, finite values. [m]
    spacing : float
        Sample interval. [m]
    survey : FaultSurvey, optional
        Joints and faults (:func:`jointride.profiles.faults.fault_survey`); found here when
        not given, with ``survey_options``.
    head_length : float
        Taper length of each cut (default :data:`DEFAULT_HEAD_LENGTH`, a project
        choice; IRI after grinding depends strongly on it, see docs). [m]
    max_depth : float
        Largest cut; a larger fault keeps the rest. [m]
    contact_length : float, optional
        Tire contact length for jerk and the joint model [default
        :data:`jointride.model.tire.DEFAULT_CONTACT_LENGTH`]. [m]
    channel : str
        Channel name carried into the result.
    **survey_options
        Keyword arguments of :func:`jointride.profiles.faults.fault_survey`, used
        only when ``survey`` is not given.

    Returns
    -------
    FaultGrindResult
        Profile after grinding by :func:`fault_removal`, its IRI and PSI, and the
        estimates of :func:`jointride.profiles.survey.explain_faults` (Eq. 17, Eq. 18 through
        jerk, and the measured steps taken out).
    """
    from ..model.tire import DEFAULT_CONTACT_LENGTH
    from .faults import fault_survey
    from .jerk import jerk_psi
    from .survey import explain_faults

    y, dx = _one_profile(elevation, spacing)
    cl = DEFAULT_CONTACT_LENGTH if contact_length is None else check_positive(
        contact_length, "contact_length")
    sv = fault_survey(y, dx, **survey_options) if survey is None else survey
    L = check_positive(head_length, "head_length")
    dmax = check_positive(max_depth, "max_depth")
    removal = fault_removal(len(y), dx, sv.joints, sv.faults, L, dmax)
    g = y - removal
    f = np.asarray(sv.faults, dtype=float)
    depths = np.where(np.isfinite(f), np.minimum(np.abs(np.nan_to_num(f)), dmax), 0.0)
    residual = np.sign(f) * (np.abs(f) - depths)
    ex = explain_faults(y, dx, sv, channel=channel, contact_length=cl)
    after = jerk_psi(g, dx, contact_length=cl)
    return FaultGrindResult(
        elevation=y, ground=g, spacing=dx, head_length=L, max_depth=dmax,
        joints=np.asarray(sv.joints, dtype=float), faults=f, depths=depths,
        residual=residual, iri_before=ex.iri_measured, iri_after=e1926.iri(g, dx),
        iri_eq17=ex.iri_smoothed, iri_direct=ex.iri_smoothed_direct,
        psi_before=ex.psi_measured, psi_after=after.psi, psi_eq18=ex.psi_smoothed,
        psi_direct=ex.psi_smoothed_direct, note=ex.note, channel=channel,
    )



def _one_profile(elevation: ArrayLike, spacing: float) -> tuple[NDArray, float]:
    """One channel's elevations [m] (1-D, long enough for E1926) and its spacing [m]."""
    y = as_elevation(elevation)
    if y.ndim != 1:
        raise InputError(f"elevation: expected a 1-D profile, got shape {y.shape}")
    return e1926.check_profile(y, spacing)


__all__ = [
    "DEFAULT_HEAD_LENGTH",
    "DEFAULT_MAX_DEPTH",
    "FaultGrindResult",
    "GrindResult",
    "GrindZone",
    "fault_removal",
    "grind",
    "grind_faults",
    "ground_profile",
    "head_surface",
]
