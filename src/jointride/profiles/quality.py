"""Data quality of measured profiles: say what looks wrong, never a silently wrong number.

Every check here looks at a profile as read (elevations in m, spacing in m,
with the file's metadata) and returns structured warnings
(:class:`QualityWarning`: a ``code``, a ``message`` for people, the
``channel`` and, where there are any, the ``positions_m`` of what was found).
Nothing is changed or removed: the analyses run as before and the warnings
travel beside their numbers (``warnings`` in every file record of the CLI).

The checks, and why each threshold is what it is (the same table is
:data:`THRESHOLDS`, and docs/measured.md):

* **implausible IRI** -- an IRI above :data:`IRI_MAX` (20 m/km) or below
  :data:`IRI_MIN` (0.1 m/km) is nearly always a unit mistake (elevations in mm
  read as m give 1000 x the IRI); the warning says which elevation unit would
  make it plausible and what the IRI would then be;
* **sample interval** outside :data:`SPACING_MIN`..:data:`SPACING_MAX`
  (1 mm..1 m), with the distance unit that would make it usual;
* **elevations** beyond +-:data:`ELEVATION_ABS_MAX` (10 km), or a range wider
  than a road can climb over the profile length
  (:data:`ELEVATION_GRADE_MAX` x length + :data:`ELEVATION_RANGE_MARGIN`);
* **sensor faults**: a constant channel, a stuck (flat-lined) stretch of at
  least :data:`FLATLINE_LENGTH`, a saw-tooth (first differences alternating
  in sign for :data:`SAWTOOTH_RUN` samples in a row);
* **spikes**: single-sample excursions that leave and return to the local
  level, larger than :data:`SPIKE_K` times the local robust scale of the
  sample-to-sample differences (90th percentile of their absolute deviation
  from the median over :data:`SPIKE_WINDOW`, / 1.645, floored at the data's
  resolution), with their positions;
* **dropouts**: NaN runs of at least :data:`DROPOUT_LONG`, with positions, and
  an IRI coverage (fraction of the length used) below :data:`COVERAGE_MIN`;
* **header IRI** (ERD ``IRILWP``/``IRIRWP`` and the like) compared with the
  computed IRI: the header's unit from the file where it says (a unit after
  the number), else from the file's convention (an ERD with XUNITS ft/in/mi
  gives IRI in in/mi, one in m gives m/km, as UMTRI's sample IRI program for
  ERD files reports them), else inferred as the unit (m/km or in/mi) closest
  to the computed value; a difference beyond :data:`HEADER_IRI_REL_TOL` (5 %)
  or the header's rounding is a warning.
"""

from __future__ import annotations

import functools
import math
import re
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import SPACING_LEVELS
from ..errors import InputError
from ..io.units import LENGTH_UNITS
from ..units import IN_PER_MI_PER_M_PER_KM

# --------------------------------------------------------------------------- thresholds


@dataclass(frozen=True)
class Threshold:
    """One data-quality threshold: its value, unit and the reason for its size.

    Parameters
    ----------
    name : str
        Name of the module constant (e.g. ``"IRI_MAX"``).
    value : float
        Threshold, in ``unit``.
    unit : str
        Unit of ``value`` (e.g. ``"m/km"``, ``"m"``, ``"-"``).
    reason : str
        Why the threshold has this size.
    """

    name: str
    value: float
    unit: str
    reason: str


#: IRI above which a result is flagged as implausible. [m/km]
IRI_MAX = 20.0
#: IRI below which a result is flagged as implausible. [m/km]
IRI_MIN = 0.1
#: IRI at the middle of the usual range, used to rank unit suggestions. [m/km]
IRI_TYPICAL = 2.0
#: Smallest usual sample interval, below it a warning (``SPACING_LEVELS["warning"]``). [m]
SPACING_MIN = SPACING_LEVELS["warning"].low
#: Largest usual sample interval, above it a warning (``SPACING_LEVELS["warning"]``). [m]
SPACING_MAX = SPACING_LEVELS["warning"].high
#: Interval at the middle of the usual range, used to rank unit suggestions. [m]
SPACING_TYPICAL = 0.05
#: Largest plausible absolute elevation. [m]
ELEVATION_ABS_MAX = 10_000.0
#: Largest plausible mean grade over a profile. [-]
ELEVATION_GRADE_MAX = 0.15
#: Elevation range allowed on top of the grade allowance. [m]
ELEVATION_RANGE_MARGIN = 1.0
#: Spike: excursion larger than this many local robust scales. [-]
SPIKE_K = 30.0
#: Spike: the sample after must return to within this fraction of the excursion. [-]
SPIKE_RETURN = 0.25
#: Window of the local robust scale of the sample-to-sample differences. [m]
SPIKE_WINDOW = 10.0
#: Saw-tooth: this many consecutive sign alternations of the first difference. [-]
SAWTOOTH_RUN = 64
#: Stuck sensor: identical consecutive values over at least this length. [m]
FLATLINE_LENGTH = 2.0
#: ... and over at least this many samples. [-]
FLATLINE_MIN_SAMPLES = 16
#: Dropout (NaN run) length from which it is listed as long. [m]
DROPOUT_LONG = 1.0
#: IRI coverage below which a warning is given. [-]
COVERAGE_MIN = 0.9
#: Relative tolerance between a header IRI and the computed one. [-]
HEADER_IRI_REL_TOL = 0.05
#: Positions listed per warning (the count is always complete). [-]
MAX_POSITIONS = 100

#: Every threshold with its reason (docs/measured.md shows the same table).
THRESHOLDS: tuple[Threshold, ...] = (
    Threshold("IRI_MAX", IRI_MAX, "m/km",
              "paved roads in service lie at about 1-10 m/km and rough unpaved roads reach "
              "about 20 m/km; above it a car cannot keep 80 km/h, so a larger value is "
              "almost always a unit mistake (mm read as m gives 1000 x)"),
    Threshold("IRI_MIN", IRI_MIN, "m/km",
              "the smoothest new pavements measure about 0.5 m/km; below 0.1 m/km the "
              "channel is flat (a sensor fault) or its elevations are scaled too small"),
    Threshold("SPACING_MIN", SPACING_MIN, "m", SPACING_LEVELS["warning"].why_low),
    Threshold("SPACING_MAX", SPACING_MAX, "m", SPACING_LEVELS["warning"].why_high),
    Threshold("ELEVATION_ABS_MAX", ELEVATION_ABS_MAX, "m",
              "no road lies 10 km above or below the datum; larger values are a unit "
              "mistake or a corrupt column"),
    Threshold("ELEVATION_GRADE_MAX", ELEVATION_GRADE_MAX, "-",
              "sustained road grades stay below about 10-12 %; a range wider than 15 % of "
              "the length (+ 1 m) is not a road"),
    Threshold("ELEVATION_RANGE_MARGIN", ELEVATION_RANGE_MARGIN, "m",
              "allowance for short profiles, whose grade allowance is tiny"),
    Threshold("SPIKE_K", SPIKE_K, "-",
              "heavy-tailed synthetic roughness (random walks with Student-t increments, "
              "nu = 1.5-3, 20 km at 25-250 mm) reaches at most 23 local scales; in two public "
              "profiler files (an ERD run, a TxDOT PRO run) 5 single-sample excursions of "
              "9-22 mm exceed 30 (up to 61)"),
    Threshold("SPIKE_RETURN", SPIKE_RETURN, "-",
              "a spike leaves the profile and comes back; a step (a faulted joint, with or "
              "without its groove sample) does not come back and is not a spike"),
    Threshold("SPIKE_WINDOW", SPIKE_WINDOW, "m",
              "long enough for a stable robust scale (400 samples at 25 mm), short enough "
              "to follow changes of roughness along a run"),
    Threshold("SAWTOOTH_RUN", SAWTOOTH_RUN, "samples",
              "first differences of white noise alternate in sign with probability 2/3, so "
              "64 alternations in a row happen by chance about once in 2e11 samples; the "
              "public profiler files show at most 19"),
    Threshold("FLATLINE_LENGTH", FLATLINE_LENGTH, "m",
              "at 0.01 mm resolution a road surface changes by more than one quantum "
              "within 2 m unless its slope is below 5e-6; a stuck sensor repeats its value"),
    Threshold("FLATLINE_MIN_SAMPLES", FLATLINE_MIN_SAMPLES, "samples",
              "a few repeated values are ordinary quantisation at coarse intervals"),
    Threshold("DROPOUT_LONG", DROPOUT_LONG, "m",
              "longer than the 250 mm base and a few laser misses: a real loss of data "
              "(wet patch, bridge joint, sensor off) worth locating"),
    Threshold("COVERAGE_MIN", COVERAGE_MIN, "-",
              "below 90 % of the length the valid-length IRI may not represent the section"),
    Threshold("HEADER_IRI_REL_TOL", HEADER_IRI_REL_TOL, "-",
              "the public ERD run's header values (whole in/mi) agree with the computed IRI "
              "within 0.2 %, the built-in example's within their rounding; a profiler's "
              "header value may come from its own start-up or section ends, and 5 % plus the "
              "header's rounding leaves room for that, not for a unit (x 63.36) or a wheel "
              "path mix-up"),
)

# --------------------------------------------------------------------------- warnings


@dataclass
class QualityWarning:
    """One data-quality finding.

    Parameters
    ----------
    code : str
        Stable identifier, e.g. ``"implausible_iri"``, ``"spike"``.
    message : str
        One sentence for people, with units.
    channel : str or None
        The channel concerned; None for the whole file.
    positions : list of float
        Distances of what was found (at most :data:`MAX_POSITIONS`). [m]
    count : int
        Number of occurrences (may exceed the positions listed). [-]
    details : dict
        Further values, each key carrying its unit (``iri_m_per_km``).
    """

    code: str
    message: str
    channel: str | None = None
    positions: list[float] = field(default_factory=list)
    count: int = 1
    details: dict[str, Any] = field(default_factory=dict)

    @property
    def label(self) -> str:
        """Short form for a CSV column: ``code[channel]`` or ``code``."""
        return f"{self.code}[{self.channel}]" if self.channel else self.code

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary; numbers carry their unit in the key.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        out: dict[str, Any] = {"code": self.code, "message": self.message,
                               "channel": self.channel, "count": int(self.count)}
        if self.positions:
            out["positions_m"] = [float(p) for p in self.positions]
        out.update(self.details)
        return out


def warnings_column(warnings: list[QualityWarning]) -> str:
    # also the notes column: the codes of :func:`reading_notes`
    """The warnings of one file as one CSV cell: ``code[channel]; ...`` (empty if none).

    Parameters
    ----------
    warnings : list of QualityWarning
        The findings of one file.

    Returns
    -------
    str
        Labels joined by ``"; "``; ``""`` for no warnings.

    Examples
    --------
    >>> warnings_column([])
    ''
    """
    return "; ".join(w.label for w in warnings)


# --------------------------------------------------------------------------- helpers


def _runs(mask: NDArray) -> tuple[NDArray, NDArray]:
    """Start indices and lengths of the runs of True in a boolean array.

    The positions where the mask changes (one boolean comparison and one
    ``flatnonzero``, no integer copy of the mask) alternate between the starts and
    the ends of the runs, once a start at 0 and an end at ``len(mask)`` are added
    where the mask begins or ends True.
    """
    m = np.asarray(mask, dtype=bool)
    if m.size == 0:
        return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
    edges = np.flatnonzero(m[1:] != m[:-1]) + 1
    if m[0]:
        edges = np.concatenate(([0], edges))
    if m[-1]:
        edges = np.concatenate((edges, [m.size]))
    starts, stops = edges[0::2], edges[1::2]
    return starts, stops - starts


def _fmt_length(x: float) -> str:
    ax = abs(x)
    if ax >= 1.0 or ax == 0.0:
        return f"{x:.4g} m"
    if ax >= 1e-3:
        return f"{x * 1e3:.4g} mm"
    return f"{x * 1e6:.4g} um"


def _unit_of(profile: Any, name: str, kind: str) -> str:
    """Unit the reader used for a channel's elevations or for distances (default m)."""
    meta = getattr(profile, "metadata", {}) or {}
    if kind == "distance":
        unit = meta.get("distance_unit")
        return str(unit) if unit in LENGTH_UNITS else "m"
    units = meta.get("elevation_units")
    if isinstance(units, list) and name in profile.channels:
        j = profile.channels.index(name)
        if j < len(units) and units[j] in LENGTH_UNITS:
            return str(units[j])
    unit = meta.get("elevation_unit")
    return str(unit) if unit in LENGTH_UNITS else "m"


def _suggest(value: float, read_unit: str, low: float, high: float, typical: float,
             candidates: tuple[str, ...]) -> list[tuple[str, float]]:
    """Units that would bring a length-proportional ``value`` into [low, high], best first."""
    out = []
    for unit in candidates:
        if unit == read_unit:
            continue
        alt = value * LENGTH_UNITS[unit] / LENGTH_UNITS[read_unit]
        if low <= alt <= high:
            out.append((unit, alt))
    out.sort(key=lambda ua: abs(math.log(ua[1] / typical)))
    return out


_ELEVATION_CANDIDATES = ("m", "cm", "mm", "um", "in", "ft", "mil")
_DISTANCE_CANDIDATES = ("m", "cm", "mm", "in", "ft")


# --------------------------------------------------------------------------- single checks


def spacing_warnings(spacing: float, distance_unit: str = "m") -> list[QualityWarning]:
    """Warn when the sample interval is outside what road profilers use.

    Parameters
    ----------
    spacing : float
        Sample interval as read. [m]
    distance_unit : str
        Unit the file's distances were read in (to name a better one).

    Returns
    -------
    list of QualityWarning
        ``"spacing"`` when ``spacing`` is below :data:`SPACING_MIN` or above
        :data:`SPACING_MAX`, naming the distance unit that would make it usual.
    """
    dx = float(spacing)
    if SPACING_LEVELS["warning"].contains(dx):
        return []
    side = "below" if dx < SPACING_MIN else "above"
    limit = SPACING_MIN if dx < SPACING_MIN else SPACING_MAX
    read = distance_unit if distance_unit in LENGTH_UNITS else "m"
    alts = _suggest(dx, read, SPACING_MIN, SPACING_MAX, SPACING_TYPICAL, _DISTANCE_CANDIDATES)
    msg = (f"sample interval {_fmt_length(dx)} is {side} {_fmt_length(limit)}, outside what road "
           "profilers use")
    details: dict[str, Any] = {"spacing_m": dx, "limit_m": limit,
                               "distance_unit_read": read}
    if alts:
        unit, alt = alts[0]
        msg += (f": distances look like {unit}, not {read}: the interval would be "
                f"{_fmt_length(alt)} (read with --distance-unit {unit})")
        details["suggested_distance_unit"] = unit
        details["spacing_if_suggested_m"] = alt
    return [QualityWarning("spacing", msg, None, details=details)]


def check_iri(value: float, *, channel: str | None = None,
              elevation_unit: str = "m") -> list[QualityWarning]:
    """Warn when an IRI is outside what roads have, and name the unit that would fit.

    IRI is proportional to the elevation scale, so elevations read in the
    wrong unit scale it by the unit ratio (mm read as m: x 1000).

    Parameters
    ----------
    value : float
        IRI as computed. [m/km]
    channel : str, optional
    elevation_unit : str
        Unit the elevations were read in.

    Returns
    -------
    list of QualityWarning
        ``"implausible_iri"`` above :data:`IRI_MAX` or below :data:`IRI_MIN`
        (not for a NaN or a zero IRI of a constant channel, which has its own
        warning), with ``suggested_elevation_unit`` and
        ``iri_if_suggested_m_per_km`` when one unit brings it into range.
    """
    v = float(value)
    if not math.isfinite(v) or v == 0.0 or IRI_MIN <= v <= IRI_MAX:
        return []
    read = elevation_unit if elevation_unit in LENGTH_UNITS else "m"
    side = "above" if v > IRI_MAX else "below"
    limit = IRI_MAX if v > IRI_MAX else IRI_MIN
    alts = _suggest(v, read, IRI_MIN, IRI_MAX, IRI_TYPICAL, _ELEVATION_CANDIDATES)
    where = f"{channel}: " if channel else ""
    msg = f"{where}IRI {v:.4g} m/km is implausible ({side} {limit:g} m/km)"
    details: dict[str, Any] = {"iri_m_per_km": v, "limit_m_per_km": limit,
                               "elevation_unit_read": read}
    if alts:
        unit, alt = alts[0]
        msg += (f": elevations look like {unit}, not {read}: IRI would be {alt:.4g} m/km "
                f"(read with --elevation-unit {unit})")
        details["suggested_elevation_unit"] = unit
        details["iri_if_suggested_m_per_km"] = alt
        if len(alts) > 1:
            details["alternatives"] = [{"elevation_unit": u, "iri_m_per_km": a}
                                       for u, a in alts[1:]]
    else:
        msg += ": no length unit brings it into range; check the file's columns"
    return [QualityWarning("implausible_iri", msg, channel, details=details)]


def _block_scales(d: NDArray, window: int, abs_d: NDArray | None = None) -> NDArray:
    """The robust local scale of :func:`_local_scale`, one value per block. [m]

    Blocks of ``window`` values of ``d`` from the start, the remainder joining the last
    block (one block when ``d`` is shorter than ``window``); value ``j`` holds for the
    entries ``j * window ..`` of block ``j``: see :func:`_block_of`.  ``abs_d`` is
    ``np.abs(d)`` when the caller has it."""
    n = len(d)
    all_finite = bool(np.isfinite(d).all())
    if all_finite:  # the smallest non-zero |d| without a copy of the non-zero values
        finite = d
        smallest = np.min(np.abs(d) if abs_d is None else abs_d, where=d != 0,
                          initial=np.inf)
        resolution = float(smallest) if np.isfinite(smallest) else 0.0
    else:
        finite = d[np.isfinite(d)]
        nz = np.abs(finite[finite != 0])
        resolution = float(nz.min()) if nz.size else 0.0

    @functools.cache
    def whole_scale() -> float:  # the whole-channel value, only where a block needs it
        return _robust_scale(finite) if finite.size else math.nan

    nb = n // window
    if nb == 0:  # shorter than one window: one block
        body, tail = d[:0], d
    elif nb * window == n:
        body, tail = d, d[:0]
    else:  # the remainder joins the last block
        body, tail = d[: (nb - 1) * window], d[(nb - 1) * window :]
    blocks = body.reshape(-1, window) if body.size else np.empty((0, window))
    scale = np.empty(blocks.shape[0] + (1 if tail.size else 0))
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN blocks: replaced below
        if blocks.shape[0]:
            if all_finite:  # the common case: the faster non-NaN path
                q = _robust_scale(blocks)
            else:
                med = np.nanmedian(blocks, axis=1, keepdims=True)
                q = np.nanquantile(np.abs(blocks - med), 0.9, axis=1) / 1.645
                counts = np.isfinite(blocks).sum(axis=1)
                if (counts < 16).any():
                    q = np.where(counts >= 16, q, whole_scale())
            scale[: blocks.shape[0]] = q
        if tail.size:
            ft = tail[np.isfinite(tail)]
            scale[-1] = _robust_scale(ft) if ft.size >= 16 else whole_scale()
    if not all_finite and np.isnan(scale).any():
        whole = whole_scale()
        scale = np.nan_to_num(scale, nan=whole if math.isfinite(whole) else 0.0)
    return np.maximum(scale, resolution)


def _block_of(index: NDArray, window: int, n_blocks: int) -> NDArray:
    """Block (of :func:`_block_scales`) of each entry ``index`` of the differences."""
    return np.minimum(np.asarray(index) // window, n_blocks - 1)


def _local_scale(d: NDArray, window: int) -> NDArray:
    """Robust local scale of the differences ``d``: per block of ``window`` values, the
    90th percentile of ``|d - median|`` / 1.645 (= sigma for Gaussian data), floored at the
    data's resolution (smallest non-zero ``|d|``) and filled with the whole-channel value
    where a block has too few finite values. Same length as ``d``. [m]

    :func:`_block_scales` repeated over each block's entries."""
    n = len(d)
    scale = _block_scales(d, window)
    if not scale.size:
        return np.empty(0)
    counts = np.full(len(scale), window)
    counts[-1] = n - window * (len(scale) - 1)
    return np.repeat(scale, counts)


def _robust_scale(values: NDArray) -> Any:
    """90th percentile of ``|v - median|`` / 1.645 along the last axis (NaN-free input). [m]

    The median and the 90th percentile (numpy's default linear interpolation) are
    taken from partitions of one working copy rather than full sorts: each
    partition places one order statistic, and the neighbouring one is the largest
    value before it (the lower middle value) or the smallest after it (the percentile's
    upper neighbour), with no second selection.  The absolute deviations are written
    over the partitioned copy: per row the same values as ``|values - median|`` in
    another order, so the same order statistics."""
    v = np.array(values, dtype=float)  # the working copy partitioned in place
    m = v.shape[-1]
    v.partition(m // 2, axis=-1)
    upper = np.array(v[..., m // 2])  # a copy: v is overwritten below
    if m % 2:
        med = upper
    else:  # the largest value below the upper middle one is the lower middle one
        med = 0.5 * (v[..., : m // 2].max(axis=-1) + upper)
    med = np.asarray(med)[..., None]
    np.subtract(v, med, out=v)
    dev = np.abs(v, out=v)
    pos = 0.9 * (m - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, m - 1)
    dev.partition(lo, axis=-1)
    at_lo = dev[..., lo]
    at_hi = dev[..., hi:].min(axis=-1) if hi > lo else at_lo
    frac = pos - lo
    q = at_lo + frac * (at_hi - at_lo)
    out = q / 1.645
    return float(out) if np.ndim(out) == 0 else out


def find_spikes(elevation: ArrayLike, spacing: float) -> tuple[NDArray, NDArray]:
    """Single-sample spikes: excursions far beyond the local roughness that come back.

    Sample ``i`` is a spike when the differences into and out of it,
    ``a = y[i] - y[i-1]`` and ``b = y[i+1] - y[i]``, have opposite signs, the
    smaller of ``|a|, |b|`` (the excursion) exceeds :data:`SPIKE_K` local
    robust scales of the differences (see :func:`_local_scale`, window
    :data:`SPIKE_WINDOW`), and the profile returns: ``|a + b|`` at most
    :data:`SPIKE_RETURN` of the excursion (so a step, such as a faulted
    joint, is not a spike).

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN dropouts are skipped. [m]
    spacing : float
        Sample interval. [m]

    Returns
    -------
    index : ndarray of int
        Sample indices of the spikes.
    height : ndarray
        Signed excursion of each (positive = up). [m]
    """
    y = np.asarray(elevation, dtype=float)
    if y.ndim != 1 or len(y) < 3:
        return np.empty(0, dtype=int), np.empty(0)
    d = np.diff(y)
    return _spikes(d, float(spacing), _opposite_signs(d))


def _opposite_signs(d: NDArray) -> NDArray:
    """``d[i]`` and ``d[i + 1]`` non-zero and of opposite signs (False at a NaN).

    The same as ``np.sign(d[:-1]) * np.sign(d[1:]) < 0``, on booleans."""
    up, down = d > 0, d < 0
    return (up[:-1] & down[1:]) | (down[:-1] & up[1:])


def _spikes(d: NDArray, dx: float, opposite: NDArray) -> tuple[NDArray, NDArray]:
    """:func:`find_spikes` from the differences ``d`` (>= 2) and their
    :func:`_opposite_signs`.

    The test of every sample, ``min(|a|, |b|) > SPIKE_K * max(scale[i-1], scale[i])``,
    can only hold where both ``|a|`` and ``|b|`` exceed ``SPIKE_K`` times the smallest
    local scale (rounding is monotonic), so the full test runs on those candidates only:
    the same operations on the same values as on every sample."""
    window = max(64, int(round(SPIKE_WINDOW / dx)))
    abs_d = np.abs(d)
    scale = _block_scales(d, window, abs_d)
    with np.errstate(invalid="ignore"):
        big = abs_d > SPIKE_K * np.fmin.reduce(scale)
    cand = np.flatnonzero(big[:-1] & big[1:] & opposite)
    a, b = d[cand], d[cand + 1]
    with np.errstate(invalid="ignore"):
        excursion = np.minimum(np.abs(a), np.abs(b))
        sc = np.maximum(scale[_block_of(cand, window, len(scale))],
                        scale[_block_of(cand + 1, window, len(scale))])
        hit = ((np.abs(a + b) <= SPIKE_RETURN * excursion)
               & (excursion > SPIKE_K * sc) & (sc > 0))
    return cand[hit] + 1, np.sign(a[hit]) * excursion[hit]


def check_elevations(
    elevation: ArrayLike, spacing: float, *, channel: str | None = None, start: float = 0.0,
) -> list[QualityWarning]:
    """Sensor-fault and plausibility checks of one channel's elevations.

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    channel : str, optional
    start : float
        Distance of the first sample, added to every position. [m]

    Returns
    -------
    list of QualityWarning
        Codes ``"elevation_magnitude"``, ``"elevation_range"``,
        ``"constant_channel"``, ``"flatline"``, ``"sawtooth"``, ``"spike"``,
        ``"long_dropout"`` (see the module docstring for the thresholds).
    """
    y = np.asarray(elevation, dtype=float)
    if y.ndim != 1:
        raise InputError(f"elevation: expected a 1-D array, got shape {y.shape}")
    dx = float(spacing)
    where = f"{channel}: " if channel else ""
    out: list[QualityWarning] = []
    finite = np.isfinite(y)
    all_finite = bool(finite.all())
    yf = y if all_finite else y[finite]
    length = (len(y) - 1) * dx

    def pos(idx: NDArray) -> list[float]:
        return [float(start + dx * i) for i in np.asarray(idx)[:MAX_POSITIONS]]

    if yf.size == 0:
        out.append(QualityWarning("long_dropout", f"{where}every sample is a dropout (NaN)",
                                  channel, count=len(y)))
        return out
    top, bottom = float(yf.max()), float(yf.min())
    peak = max(top, -bottom)  # max |y|
    if peak > ELEVATION_ABS_MAX:
        out.append(QualityWarning(
            "elevation_magnitude",
            f"{where}elevations reach {peak:.4g} m, beyond +-{ELEVATION_ABS_MAX:g} m: a unit "
            "mistake or a corrupt column",
            channel, details={"max_abs_elevation_m": peak}))
    span = top - bottom  # np.ptp
    allowed = ELEVATION_GRADE_MAX * length + ELEVATION_RANGE_MARGIN
    if span > allowed:
        out.append(QualityWarning(
            "elevation_range",
            f"{where}elevations span {span:.4g} m over {length:.4g} m of profile, more than a "
            f"road climbs ({ELEVATION_GRADE_MAX:.0%} grade + {ELEVATION_RANGE_MARGIN:g} m = "
            f"{allowed:.4g} m): check the elevation unit",
            channel, details={"elevation_range_m": span, "limit_m": allowed}))
    if span == 0.0:
        out.append(QualityWarning(
            "constant_channel",
            f"{where}every elevation is {yf[0]:.6g} m: the channel is constant (a sensor "
            "fault or an empty column); its IRI is 0",
            channel, details={"value_m": float(yf[0])}))
        return out
    d = np.diff(y)
    # stuck sensor: identical consecutive values
    starts, lens = _runs(d == 0.0)
    need = max(FLATLINE_MIN_SAMPLES, int(math.ceil(FLATLINE_LENGTH / dx)))
    keep = lens >= need
    if keep.any():
        s, n = starts[keep], lens[keep]
        out.append(QualityWarning(
            "flatline",
            f"{where}{int(keep.sum())} stretch(es) of identical values over at least "
            f"{FLATLINE_LENGTH:g} m (longest {float(n.max() * dx):.4g} m, from "
            f"{start + dx * float(s[np.argmax(n)]):.2f} m): a stuck sensor",
            channel, pos(s), int(keep.sum()),
            details={"stretches": [{"start_m": float(start + dx * a),
                                    "end_m": float(start + dx * (a + m))}
                                   for a, m in zip(s[:MAX_POSITIONS], n[:MAX_POSITIONS],
                                                   strict=True)]}))
    # saw-tooth: first differences alternating in sign
    alt = _opposite_signs(d)
    starts, lens = _runs(alt)
    keep = lens >= SAWTOOTH_RUN
    if keep.any():
        s, n = starts[keep], lens[keep]
        total = float((n + 2).sum() * dx)
        out.append(QualityWarning(
            "sawtooth",
            f"{where}saw-tooth: the elevation alternates up and down sample after sample in "
            f"{int(keep.sum())} stretch(es), {total:.4g} m in all ({SAWTOOTH_RUN} or more "
            "alternations in a row): interleaved or faulty sensor readings",
            channel, pos(s), int(keep.sum()),
            details={"length_m": total,
                     "stretches": [{"start_m": float(start + dx * a),
                                    "end_m": float(start + dx * (a + m + 1))}
                                   for a, m in zip(s[:MAX_POSITIONS], n[:MAX_POSITIONS],
                                                   strict=True)]}))
    # spikes
    idx, height = find_spikes(y, dx) if len(y) < 3 else _spikes(d, dx, alt)
    if idx.size:
        big = float(np.max(np.abs(height)))
        out.append(QualityWarning(
            "spike",
            f"{where}{idx.size} single-sample spike(s) beyond {SPIKE_K:g} x the local roughness "
            f"(largest {big * 1e3:.3g} mm): sensor spikes, or features narrower than a sample "
            "interval (a crack, groove or stone) that a tire bridges; they enter IRI as measured",
            channel, pos(idx), int(idx.size),
            details={"heights_mm": [float(h * 1e3) for h in height[:MAX_POSITIONS]],
                     "largest_mm": big * 1e3}))
    # long dropouts
    starts, lens = _runs(np.zeros(0, dtype=bool) if all_finite else ~finite)
    keep = lens * dx >= DROPOUT_LONG
    if keep.any():
        s, n = starts[keep], lens[keep]
        out.append(QualityWarning(
            "long_dropout",
            f"{where}{int(keep.sum())} dropout(s) (NaN) of {DROPOUT_LONG:g} m or more, "
            f"{float(n.sum() * dx):.4g} m in all (longest {float(n.max() * dx):.4g} m)",
            channel, pos(s), int(keep.sum()),
            details={"dropout_length_m": float(n.sum() * dx),
                     "stretches": [{"start_m": float(start + dx * a),
                                    "end_m": float(start + dx * (a + m - 1))}
                                   for a, m in zip(s[:MAX_POSITIONS], n[:MAX_POSITIONS],
                                                   strict=True)]}))
    return out


def check_coverage(coverage: float, *, channel: str | None = None,
                   policy: str = "") -> list[QualityWarning]:
    """Warn when a whole-path IRI used less than :data:`COVERAGE_MIN` of the length.

    Parameters
    ----------
    coverage : float
        Fraction of the E1926 intervals used
        (see :class:`jointride.profiles.segments.ChannelIRI`). [-]
    channel : str, optional
    policy : str
        The policy the value was computed by, quoted in the message.

    Returns
    -------
    list of QualityWarning
        ``"low_coverage"`` when ``coverage < COVERAGE_MIN``.
    """
    c = float(coverage)
    if not math.isfinite(c) or c >= COVERAGE_MIN:
        return []
    where = f"{channel}: " if channel else ""
    return [QualityWarning(
        "low_coverage",
        f"{where}the IRI covers only {c:.1%} of the length (dropouts; {policy})",
        channel, details={"coverage_fraction": c, "limit_fraction": COVERAGE_MIN})]


# --------------------------------------------------------------------------- header IRI

#: IRI units a header may use, and the size of one unit in m/km.
HEADER_IRI_UNITS: dict[str, float] = {"m/km": 1.0, "in/mi": 1.0 / IN_PER_MI_PER_M_PER_KM}
_UNIT_SPELLINGS = {"m/km": "m/km", "mm/m": "m/km", "in/mi": "in/mi", "ipm": "in/mi",
                   "inch/mile": "in/mi", "inches/mile": "in/mi"}
_HEADER_KEY = re.compile(r"^IRI([A-Z0-9_]*)$", re.IGNORECASE)
_VALUE = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def _header_entries(
    profile: Any,
) -> list[tuple[str, Any, str | None, str | None, str, str]]:
    """(keyword, raw value, unit or None, channel or None, unit source, note) of each field.

    Read from ``metadata["header_iri"]``, which the readers fill with
    :func:`jointride.io.header.iri_fields` (the unit as the value or the file's
    units convention gives it), and from metadata keywords ``IRI<suffix>`` with
    a numeric value that the readers did not interpret.
    """
    meta = getattr(profile, "metadata", {}) or {}
    out: list[tuple[str, Any, str | None, str | None, str, str]] = []
    seen: set[str] = set()
    structured = meta.get("header_iri")
    if not isinstance(structured, dict) and str(meta.get("format", "")).upper() == "ERD":
        from ..io.header import iri_fields

        structured = iri_fields(meta)
    if isinstance(structured, dict):
        for key, val in structured.items():
            if isinstance(val, dict):
                note = str(val.get("unit_source") or "")
                source = "file" if note.startswith("stated") else "convention"
                raw = val.get("raw", val.get("value"))
                out.append((str(key), raw, val.get("unit"), val.get("channel"), source, note))
            else:
                out.append((str(key), val, None, None, "file", "unit given in the file"))
            seen.add(str(key).upper())
    for key, val in meta.items():
        if not isinstance(key, str) or key.upper() in seen or not _HEADER_KEY.match(key):
            continue
        if isinstance(val, list):
            val = val[0] if val else None
        if isinstance(val, list):  # per-channel fields: not a single value
            continue
        if isinstance(val, (int, float)) or (isinstance(val, str) and _VALUE.match(val)):
            out.append((key, val, None, None, "file", "unit given in the file"))
    return out


def _parse_value(raw: Any) -> tuple[float, str | None, float]:
    """Number, unit written after it (or None), and half its last digit (rounding)."""
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        v = float(raw)
        return v, None, 0.0
    m = _VALUE.match(str(raw))
    if not m:
        raise ValueError(raw)
    num, rest = m.group(1), m.group(2)
    mantissa = num.lower().split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exp = int(num.lower().split("e")[1]) if "e" in num.lower() else 0
    unit = _UNIT_SPELLINGS.get(rest.strip().lower()) if rest else None
    return float(num), unit, 0.5 * 10.0 ** (exp - decimals)


def _channel_for(suffix: str, channels: list[str]) -> str | None:
    from .channels import wheel_paths

    s = suffix.strip("_").upper()
    for name in channels:
        if name.upper() == s:
            return name
    if len(channels) == 1:
        return channels[0]
    wp = wheel_paths(channels)
    if wp is None:
        return None
    if s in ("LWP", "L", "LEFT", "LEFTWP"):
        return wp[0]
    if s in ("RWP", "R", "RIGHT", "RIGHTWP"):
        return wp[1]
    return None


def _closest_unit(value: float, computed: float) -> str | None:
    if not (math.isfinite(value) and math.isfinite(computed)) or value <= 0 or computed <= 0:
        return None
    return min(HEADER_IRI_UNITS,
               key=lambda u: abs(math.log(value * HEADER_IRI_UNITS[u] / computed)))


def compare_header_iri(
    profile: Any, computed: dict[str, float],
) -> tuple[list[dict[str, Any]], list[QualityWarning]]:
    """Header IRI values of a file beside the IRI computed from its profile.

    Parameters
    ----------
    profile : Profile
        As read; its metadata holds the header fields (see :func:`_header_entries`).
    computed : dict of str to float
        Computed IRI per channel. [m/km]

    Returns
    -------
    records : list of dict
        One per header field: ``keyword``, ``channel``, ``header_value`` (as
        written), ``header_unit``, ``unit_source`` (``"file"``, ``"convention"``,
        ``"inferred"`` or ``"unknown"``), ``unit_note``, ``header_iri_m_per_km``,
        ``computed_iri_m_per_km``, ``difference_m_per_km`` (header - computed),
        ``difference_fraction`` (of the computed), ``tolerance_m_per_km``,
        ``agrees``; ``inferred_unit`` (the unit closest to the computed value).
    warnings : list of QualityWarning
        ``"header_iri_mismatch"`` where the difference exceeds the tolerance
        (:data:`HEADER_IRI_REL_TOL` of the computed value or the header's
        rounding, whichever is larger); ``"header_iri_unit_unknown"`` where no
        unit could be settled.
    """
    records: list[dict[str, Any]] = []
    warns: list[QualityWarning] = []
    channels = list(getattr(profile, "channels", []))
    for key, raw, unit, chan, given_source, given_note in _header_entries(profile):
        try:
            value, written_unit, half_digit = _parse_value(raw)
        except (TypeError, ValueError):
            continue
        m = _HEADER_KEY.match(key)
        name = chan if chan in channels else _channel_for(m.group(1) if m else "", channels)
        comp = float(computed.get(name, math.nan)) if name is not None else math.nan
        inferred = _closest_unit(value, comp)
        given = _UNIT_SPELLINGS.get(str(unit).strip().lower()) if unit else None
        if written_unit:
            use, source, note = written_unit, "file", "unit given in the file"
        elif given:
            use, source, note = given, given_source, given_note
        elif inferred:
            use, source = inferred, "inferred"
            note = (f"no unit in the file: {inferred} is the unit (m/km or in/mi) that brings "
                    "the header value closest to the computed IRI")
        else:
            use, source, note = None, "unknown", "no unit in the file and nothing to compare with"
        rec: dict[str, Any] = {
            "keyword": key, "channel": name, "header_value": value, "header_unit": use,
            "unit_source": source, "unit_note": note, "inferred_unit": inferred,
            "computed_iri_m_per_km": comp if math.isfinite(comp) else None,
        }
        if use is None or not math.isfinite(comp):
            rec.update({"header_iri_m_per_km": None, "difference_m_per_km": None,
                        "difference_fraction": None, "tolerance_m_per_km": None,
                        "agrees": None})
            records.append(rec)
            if name is None:
                note = f"{key} = {raw!r}: no channel of this file matches the keyword"
            warns.append(QualityWarning(
                "header_iri_unit_unknown",
                f"header {key} = {value:g}: not compared ({note})", name,
                details={"keyword": key}))
            continue
        header = value * HEADER_IRI_UNITS[use]
        tol = max(HEADER_IRI_REL_TOL * comp, half_digit * HEADER_IRI_UNITS[use])
        diff = header - comp
        agrees = abs(diff) <= tol
        rec.update({
            "header_iri_m_per_km": header, "difference_m_per_km": diff,
            "difference_fraction": diff / comp if comp else None,
            "tolerance_m_per_km": tol, "agrees": bool(agrees),
        })
        records.append(rec)
        if not agrees:
            msg = (f"{name}: header {key} = {value:g} {use} ({source}) is {header:.4g} m/km, "
                   f"computed {comp:.4g} m/km: differs by {diff:+.3g} m/km "
                   f"({diff / comp:+.1%}; tolerance {tol:.3g} m/km)")
            if inferred and inferred != use:
                alt = value * HEADER_IRI_UNITS[inferred]
                msg += f"; read in {inferred} it would be {alt:.4g} m/km"
            warns.append(QualityWarning(
                "header_iri_mismatch", msg, name,
                details={"keyword": key, "header_iri_m_per_km": header,
                         "computed_iri_m_per_km": comp, "difference_m_per_km": diff}))
    return records, warns


# ------------------------------------------------------------------- what the reader assumed

#: Sample intervals road profilers use, in metres: 5, 10, 12.5, 20, 25, 50, 100, 125, 150,
#: 250 mm and 1/2, 1, 2, 3, 6 in and 1 ft (ASTM E950 classes, ProVAL and LTPP files). [m]
COMMON_INTERVALS_M = (0.005, 0.01, 0.0125, 0.02, 0.025, 0.05, 0.1, 0.125, 0.15, 0.25,
                      0.0127, 0.0254, 0.0508, 0.0762, 0.1524, 0.3048)
#: Relative tolerance of a match with :data:`COMMON_INTERVALS_M` (printed stations are
#: rounded). [-]
INTERVAL_MATCH_TOL = 2e-3


def _common_interval(dx: float) -> float | None:
    for c in COMMON_INTERVALS_M:
        if abs(dx - c) <= INTERVAL_MATCH_TOL * c:
            return c
    return None


def reading_notes(profile: Any) -> list[QualityWarning]:
    """What the reader assumed about a file, as structured notes for the records.

    Read from ``Profile.metadata`` as the readers write it: a unit assumed for
    the distances or elevations (``units_assumed``), a distance column inferred, a
    delimiter found in the first data row, a decimal comma, a resampling onto a
    grid, a gzip-compressed file. Each is a :class:`QualityWarning` (``code``,
    ``message`` for people, ``details`` with the value assumed and the option that
    changes it), so the ``--json`` records (``notes``, ``assumptions``), the
    CSV/Parquet tables (``notes`` column), the workbook, the PDF and the web page
    carry it, not only the command line's stderr.

    Parameters
    ----------
    profile : Profile
        As read.

    Returns
    -------
    list of QualityWarning
        Codes ``unit_assumed``, ``distance_column_inferred``, ``delimiter_inferred``,
        ``decimal_comma``, ``resampled``, ``decompressed``; empty when the file stated
        everything.

    Examples
    --------
    >>> import numpy as np
    >>> from jointride.profile import Profile
    >>> p = Profile(np.zeros(3), 0.25, ["left"], metadata={"units_assumed": ["elevation"]})
    >>> [(n.code, n.details["field"]) for n in reading_notes(p)]
    [('unit_assumed', 'elevation_unit')]
    """
    meta = getattr(profile, "metadata", {}) or {}
    src = str(getattr(profile, "source", "") or "the file")
    notes: list[QualityWarning] = []
    for kind in meta.get("units_assumed") or []:
        if kind not in ("elevation", "distance"):
            continue
        option = f"--{kind}-unit"
        notes.append(QualityWarning(
            "unit_assumed", f"{kind} unit not given in {src} or its column names: assumed m "
            f"(give {option} if it is another)", None,
            details={"field": f"{kind}_unit", "value": "m", "option": option}))
    inferred = meta.get("distance_column_inferred")
    if inferred:
        notes.append(QualityWarning(
            "distance_column_inferred", f"distance column {inferred} (give --distance-column "
            "or --spacing if it is not)", None,
            details={"field": "distance_column", "value": str(inferred).split(" ")[0],
                     "option": "--distance-column"}))
    delim = meta.get("delimiter")
    if isinstance(delim, dict) and delim.get("inferred"):
        shown = {None: "whitespace", "\t": "tab"}.get(delim.get("value"), delim.get("value"))
        notes.append(QualityWarning(
            "delimiter_inferred", f"fields separated by {shown!r}, as found in the first data "
            "row (give --delimiter if it is another)", None,
            details={"field": "delimiter", "value": shown, "option": "--delimiter"}))
    if meta.get("decimal_comma"):
        notes.append(QualityWarning(
            "decimal_comma", f"decimal commas: {meta['decimal_comma']}", None,
            details={"field": "decimal", "value": ","}))
    res = meta.get("resampled")
    if isinstance(res, dict) and "n_stations" in res:
        notes.append(QualityWarning(
            "resampled", f"resampled from {res['n_stations']} irregular stations (mean interval "
            f"{res['mean_station_interval_m']:.4g} m, largest "
            f"{res['max_station_interval_m']:.4g} m) to {res['n_samples']} samples at "
            f"{res['spacing_m']:.4g} m by {res['method']}", None,
            details={"field": "resample", "value_m": float(res["spacing_m"]),
                     "option": "--resample"}))
    if meta.get("compression"):
        notes.append(QualityWarning(
            "decompressed", f"read through {meta['compression']} decompression", None,
            details={"field": "compression", "value": str(meta["compression"])}))
    return notes


def _distance_column_name(profile: Any) -> str | None:
    """Name of the column the distances were read from, from ``metadata["columns"]``.

    The column that is no channel (the one named like a distance if several are not),
    or None when that cannot be told (a file without a header row has numbered columns).
    """
    from ..io.columns import DISTANCE_NAMES, base_name

    meta = getattr(profile, "metadata", {}) or {}
    columns = [str(c) for c in meta.get("columns") or []]
    others = [c for c in columns if c not in set(profile.channels)]
    named = [c for c in others if base_name(c) in DISTANCE_NAMES]
    pick = named[0] if named else (others[0] if len(others) == 1 else None)
    return None if pick is None or pick.isdigit() else pick


def _rename_fix(column: str | None, unit: str) -> str:
    """`` or name the column `<column>_<unit>``` when the column has a name, else ``""``."""
    return f" or name the column `{column}_{unit}`" if column else ""


def check_assumed_units(profile: Any) -> list[QualityWarning]:
    """Warn when the distance unit was assumed and the stations look like another one.

    Distances read as m (no unit given) whose interval is no usual interval in
    metres, but is one in feet or inches (:data:`COMMON_INTERVALS_M`): stations
    0.082 "m" apart are 0.082 ft = 25 mm, 0.0833 "m" apart are 0.0833 ft = 1 in, and
    reading them as metres lengthens the road 3.28 times and lowers IRI by about half.
    A metre file on a foot grid (0.0762 m = 0.25 ft, 0.3048 m = 1 ft) is no warning:
    those are usual intervals in metres. When the elevations were assumed m too, the
    warning says they are likely in the same unit (IRI is proportional to the
    elevation scale: ft read as m is 3.28 x).

    Parameters
    ----------
    profile : Profile
        As read (``metadata["units_assumed"]``, ``metadata["columns"]``, spacing [m]).

    Returns
    -------
    list of QualityWarning
        ``"distance_unit_suspect"`` with ``suggested_distance_unit``,
        ``spacing_if_suggested_m`` and the fix (the option, and the column name with
        the unit); empty otherwise.

    Examples
    --------
    >>> import numpy as np
    >>> from jointride.profile import Profile
    >>> p = Profile(np.zeros(9), 0.0820210, ["z"], metadata={"units_assumed": ["distance"]})
    >>> check_assumed_units(p)[0].details["suggested_distance_unit"]
    'ft'
    """
    meta = getattr(profile, "metadata", {}) or {}
    assumed = meta.get("units_assumed") or []
    if "distance" not in assumed:
        return []
    dx = float(profile.spacing)
    if _common_interval(dx) is not None:
        return []
    for unit in ("ft", "in", "mm", "cm"):
        alt = dx * LENGTH_UNITS[unit]
        hit = _common_interval(alt)
        if hit is None:
            continue
        both = "elevation" in assumed
        column = _distance_column_name(profile)
        what = f"distance column `{column}`" if column else "the distance column"
        msg = (f"{what} has no unit; assumed m, but its steps of {dx:.4g} look like {unit} "
               f"({_fmt_length(alt)}): give `--distance-unit {unit}`{_rename_fix(column, unit)}"
               + (f" (and `--elevation-unit {unit}` if the elevations are in {unit} too: "
                  f"IRI scales with them)" if both else ""))
        return [QualityWarning("distance_unit_suspect", msg, None, details={
            "spacing_m": dx, "distance_unit_read": "m", "suggested_distance_unit": unit,
            "spacing_if_suggested_m": alt, "elevation_unit_assumed": both,
            "column": column, "option": "--distance-unit"})]
    return []


def check_assumed_elevation(iri: float, profile: Any, channel: str) -> list[QualityWarning]:
    """Warn when the elevation unit was assumed and the channel's roughness looks like another.

    IRI is the average rectified slope of the profile (ASTM E1926 clause 3.1.3), so it
    measures the elevations' magnitude independently of their datum: elevations read
    in m whose IRI is implausible (:data:`IRI_MIN`, :data:`IRI_MAX`) while in another
    unit it is a usual one (:func:`check_iri`'s candidates, nearest to
    :data:`IRI_TYPICAL`) were likely written in that unit: inches read as m give
    39.4 x the IRI, feet 3.28 x (detected when the true IRI is above
    ``IRI_MAX / 3.28`` = 6.1 m/km), mm 1000 x. Replaces :func:`check_iri`'s
    ``"implausible_iri"`` for such a channel (same details, plus the fix).

    Parameters
    ----------
    iri : float
        The channel's IRI as computed from the elevations read as m. [m/km]
    profile : Profile
        As read (``metadata["units_assumed"]``).
    channel : str
        The channel (the column name without a unit).

    Returns
    -------
    list of QualityWarning
        ``"elevation_unit_suspect"`` with ``suggested_elevation_unit`` and
        ``iri_if_suggested_m_per_km``; empty when the unit was not assumed or the IRI
        is plausible or no unit explains it.

    Examples
    --------
    >>> import numpy as np
    >>> from jointride.profile import Profile
    >>> p = Profile(np.zeros((9, 1)), 0.25, ["left"], metadata={"units_assumed": ["elevation"]})
    >>> check_assumed_elevation(55.0, p, "left")[0].details["suggested_elevation_unit"]
    'in'
    """
    meta = getattr(profile, "metadata", {}) or {}
    if "elevation" not in (meta.get("units_assumed") or []):
        return []
    out = []
    for w in check_iri(iri, channel=channel, elevation_unit="m"):
        unit = w.details.get("suggested_elevation_unit")
        if unit is None:
            continue
        alt = w.details["iri_if_suggested_m_per_km"]
        msg = (f"elevation column `{channel}` has no unit; assumed m, but its IRI "
               f"{float(iri):.4g} m/km looks like {unit} (IRI {alt:.4g} m/km): give "
               f"`--elevation-unit {unit}`{_rename_fix(channel, unit)}")
        out.append(QualityWarning("elevation_unit_suspect", msg, channel,
                                  details={**w.details, "option": "--elevation-unit"}))
    return out


# --------------------------------------------------------------------------- whole profile


@dataclass
class QualityReport:
    """The data-quality findings of one profile.

    Parameters
    ----------
    warnings : list of QualityWarning
    header_iri : list of dict
        Header IRI fields beside the computed IRI (:func:`compare_header_iri`).
    notes : list of QualityWarning
        What the reader assumed (:func:`reading_notes`).
    """

    warnings: list[QualityWarning] = field(default_factory=list)
    header_iri: list[dict[str, Any]] = field(default_factory=list)
    notes: list[QualityWarning] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """``{"warnings": [...], "header_iri": [...], "notes": [...], "assumptions": [...]}``.

        ``notes`` are the messages of :attr:`notes`, ``assumptions`` their structured
        form (``code``, ``message``, ``field``, ``value``, ``option``).

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {"warnings": [w.to_dict() for w in self.warnings],
                "header_iri": list(self.header_iri),
                "notes": [n.message for n in self.notes],
                "assumptions": [n.to_dict() for n in self.notes]}


def quality_report(
    profile: Any,
    *,
    iri: dict[str, Any] | None = None,
    channels: list[str] | None = None,
) -> QualityReport:
    """Every data-quality check of a profile: spacing, elevations, IRI, coverage, header IRI.

    Parameters
    ----------
    profile : Profile
        As read (elevations [m], spacing [m], metadata with the units read).
    iri : dict, optional
        Channel name -> :class:`jointride.profiles.segments.ChannelIRI` (or IRI [m/km]) already
        computed; computed here (valid-length E1926 IRI) when not given.
    channels : list of str, optional
        Channels checked; default all.

    Returns
    -------
    QualityReport
    """
    names = list(profile.channels) if channels is None else list(channels)
    dx = float(profile.spacing)
    start = float(getattr(profile, "start", 0.0))
    rep = QualityReport(notes=reading_notes(profile))
    suspect = check_assumed_units(profile)
    rep.warnings.extend(suspect)
    if not suspect:  # the unit warning already says what the interval would be
        rep.warnings.extend(spacing_warnings(dx, _unit_of(profile, "", "distance")))
    computed: dict[str, float] = {}
    for name in names:
        y = np.asarray(profile.channel(name), dtype=float)
        elev = check_elevations(y, dx, channel=name, start=start)
        rep.warnings.extend(elev)
        res: Any = None if iri is None else iri.get(name)
        if res is None:
            from .segments import channel_iri

            try:
                res = channel_iri(y, dx, channel=name)
            except InputError:
                res = None
        if res is None:
            continue
        value = float(getattr(res, "iri", res))
        computed[name] = value
        if not any(w.code == "constant_channel" for w in elev):
            rep.warnings.extend(check_assumed_elevation(value, profile, name) or check_iri(
                value, channel=name, elevation_unit=_unit_of(profile, name, "elevation")))
        if hasattr(res, "coverage"):
            rep.warnings.extend(check_coverage(res.coverage, channel=name,
                                               policy=getattr(res, "policy", "")))
    rep.header_iri, header_warns = compare_header_iri(profile, computed)
    rep.warnings.extend(header_warns)
    return rep


__all__ = [
    "COVERAGE_MIN",
    "HEADER_IRI_REL_TOL",
    "IRI_MAX",
    "IRI_MIN",
    "SPACING_MAX",
    "SPACING_MIN",
    "THRESHOLDS",
    "QualityReport",
    "QualityWarning",
    "Threshold",
    "check_coverage",
    "check_elevations",
    "check_iri",
    "check_assumed_elevation",
    "check_assumed_units",
    "spacing_warnings",
    "compare_header_iri",
    "find_spikes",
    "quality_report",
    "reading_notes",
    "warnings_column",
]
