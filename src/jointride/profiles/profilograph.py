"""California-type profilograph simulated on a measured profile: trace, Profile Index, bumps.

What is confirmed from public sources, and what is a parameter here:

* Frame: a 25 ft (7.62 m) wheelbase California-type profilograph
  (South Carolina DOT SC-T-124, "Operation of the Cox Model CS8500
  Electronic Profilograph", scope 1.1; Louisiana DOTD 501.10: "25-Foot
  (7.5 meter) California-Type").  A truss on wheel trucks at each end with a
  single recording wheel at the centre that records its height relative to
  the support wheels (FAA Airport Technology R&D, "California
  Profilograph").  The number and spacing of the wheels in each truck
  (California Test 526 describes a staggered multi-wheel layout) could not be
  confirmed, so the layout is a parameter: ``support_offsets``, the support
  wheels' distances from the recording wheel, default the two frame ends
  (-12.5 ft, +12.5 ft).
* Trace: ``t(x) = z(x) - mean_j z(x + d_j)``: the recording wheel's height
  above the reference the frame rests on, taken here as the mean of the
  support wheels' heights (a frame on equally loaded trucks, each truck's
  pivot at the mean of its wheels).  Wheels are points (no tyre envelope).
* Blanking band: 0.2 in (5 mm) wide is typical, 0.0 in also used
  (crcpavement.org glossary "Blanking Band"; UFGS 02753 and FHWA FP-96
  section 401: 0.2 in); centred on the trace "optimally between the highs and
  lows" (SC-T-124, 2.6), here on the trace's mean in each segment.
* Profile Index: the excursions ("scallops") of the trace outside the band,
  each counted by its peak height beyond the band edge, summed above and
  below, divided by the segment length: in/mi (SC-T-124 2.5, "inches per
  mile in excess of the blanking band") or mm/km.  Minimum scallop height and
  length to count (California Test 526 sets such minima; their values could not
  be confirmed) are parameters, default 0 (every scallop counts).
* Bumps: the bump template spans 1 in on a 1:300 trace (25 ft) with an offset
  of 0.4 in (10 mm) (UFGS 02753 and 02749 "Profilograph Testing"; FP-96 401:
  "bumps in excess of 0.4 inches in 25 feet").  Here: for every template
  placement, the chord of the trace over 25 ft; the bump height is the largest
  rise of the trace above that chord; placements above the offset are listed.

Closed form (tests): for ``z = A sin(2 pi x / lambda)`` and a symmetric layout
``d_j`` the trace is ``A (1 - mean_j cos(2 pi d_j / lambda)) sin(2 pi x / lambda)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import one_channel
from ..errors import InputError
from ..units import FT, UNITS, finite_or_none, units_map

IN = UNITS["length"]["in"]  # [m]

#: Template placements processed at once. [-]
_CHUNK = 4096

#: Frame length of a California-type profilograph, 25 ft. [m]
FRAME_LENGTH = 25 * FT
#: Default support layout: the two frame ends. [m]
DEFAULT_SUPPORTS = (-FRAME_LENGTH / 2, FRAME_LENGTH / 2)
#: Usual blanking band widths, 0.2 in and 0. [m]
BLANKING_BAND = 0.2 * IN
#: Bump template: span 25 ft and offset 0.4 in. [m]
BUMP_SPAN = 25 * FT
BUMP_HEIGHT = 0.4 * IN


@dataclass(frozen=True)
class ProfilographResult:
    """Profilograph trace of one channel, Profile Index per segment and bumps.

    Parameters
    ----------
    position : ndarray
        Recording-wheel positions of the trace. [m]
    trace : ndarray
        Recording wheel's height above the supports' mean (NaN over dropouts). [m]
    segments : list of dict
        Per segment: ``start_m``, ``end_m``, ``length_m``, ``n_scallops``,
        ``scallop_sum_mm``, ``profile_index_mm_per_km``,
        ``profile_index_in_per_mi``, ``band_centre_mm``.
    profile_index : float
        Over the whole trace (all scallops / trace length). [m/m]
    bumps : list of dict
        Runs of template placements over the bump height: ``start_m``,
        ``end_m``, ``position_m`` (of the highest point), ``bump_mm``.
    blanking_band : float
        Band width. [m]
    support_offsets : tuple of float
        Support wheels' distances from the recording wheel. [m]
    channel : str
    notes : list of str
    """

    position: NDArray
    trace: NDArray
    segments: list[dict[str, Any]]
    profile_index: float
    bumps: list[dict[str, Any]]
    blanking_band: float
    support_offsets: tuple[float, ...]
    channel: str = ""
    notes: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """Profile Index (whole and per segment) and bumps, keys ``<quantity>_<unit>``.

        Returns
        -------
        dict
            Scalar results; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "blanking_band_mm": self.blanking_band * 1000.0,
            "support_offsets_m": list(self.support_offsets),
            "trace_length_m": float(self.position[-1] - self.position[0])
            if len(self.position) else 0.0,
            "profile_index_mm_per_km": self.profile_index * 1e6,
            "segments": list(self.segments),
            "n_bumps": len(self.bumps),
            "bumps": list(self.bumps),
            "notes": list(self.notes),
            "units": PROFILOGRAPH_UNITS,
        }

    def to_dict(self) -> dict[str, Any]:
        """Summary plus the trace.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        out = self.summary()
        out["position_m"] = self.position.tolist()
        out["trace_mm"] = [finite_or_none(v * 1000.0) for v in self.trace]
        return out

    def to_frame(self) -> Any:
        """One row per segment.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        frame = pd.DataFrame(self.segments)
        frame.insert(0, "channel", self.channel)
        return frame


#: Units of the keys of :meth:`ProfilographResult.to_dict`.
PROFILOGRAPH_UNITS = {**units_map(dict.fromkeys((
    "position_m", "trace_mm", "profile_index_mm_per_km", "blanking_band_mm", "bump_mm",
    "support_offsets_m",
), 0.0))}


def profilograph_trace(
    elevation: ArrayLike, spacing: float, support_offsets: tuple[float, ...] = DEFAULT_SUPPORTS
) -> tuple[NDArray, NDArray]:
    """Trace of a profilograph: recording wheel height above the mean of its support wheels.

    Parameters
    ----------
    elevation : array_like
        Elevations at constant spacing (NaN = dropout). [m]
    spacing : float
        Sample interval. [m]
    support_offsets : tuple of float
        Support wheels' distances from the recording wheel (negative behind), at
        any spacing: a support wheel between two samples stands on the straight line
        between them (linear interpolation), so the frame is 25 ft long exactly, not
        rounded to whole samples (7.60 m at 25 mm, 7.50 m at 0.25 m). [m]

    Returns
    -------
    index : ndarray of int
        Sample index of the recording wheel for each trace value.
    trace : ndarray
        ``z(x) - mean_j z(x + d_j)``. [m]

    Examples
    --------
    >>> import numpy as np
    >>> _, t = profilograph_trace(np.arange(40.0) ** 2, 1.0, (-2.5, 2.5))
    >>> float(t[0])  # -6.25 for the curve x^2; its chords between samples give -6.5
    -6.5
    """
    y, dx = one_channel(elevation, spacing)
    offs = np.asarray(support_offsets, dtype=float)
    if offs.ndim != 1 or len(offs) < 2 or not np.isfinite(offs).all():
        raise InputError(f"support_offsets={support_offsets!r}: expected at least two "
                         "finite distances [m]")
    f = offs / dx
    near = np.round(f)
    f = np.where(np.abs(f - near) <= 1e-9, near, f)  # on a sample within float rounding
    if (f >= 0).all() or (f <= 0).all():
        raise InputError(f"support_offsets={support_offsets!r}: expected support wheels "
                         "both behind and ahead of the recording wheel")
    k0 = np.floor(f).astype(int)
    w = f - k0
    lo, hi = -int(k0.min()), len(y) - 1 - int(np.ceil(f.max()))
    if hi < lo:
        raise InputError(f"profile of {(len(y) - 1) * dx:.3g} m: shorter than the "
                         f"profilograph ({(offs.max() - offs.min()):.3g} m)")
    idx = np.arange(lo, hi + 1)
    ref = np.zeros(len(idx))
    for kj, wj in zip(k0, w, strict=True):
        if wj == 0.0:
            ref += y[idx + kj]
        else:  # z(x + d) on the chord between the samples either side
            ref += (1.0 - wj) * y[idx + kj] + wj * y[idx + kj + 1]
    return idx, y[idx] - ref / len(k0)


def _scallop_list(t: NDArray, half_band: float, min_height: float,
                  min_samples: int) -> list[tuple[int, float]]:
    """(peak index, height beyond the band edge) of each excursion of ``t`` outside
    ``[-half_band, half_band]``, each once, in the order found."""
    out = []
    for sign in (1.0, -1.0):
        e = sign * t - half_band
        over = np.isfinite(e) & (e > 0)
        padded = np.concatenate([[False], over, [False]]).astype(np.int8)
        edges = np.flatnonzero(np.diff(padded))
        for s, f in zip(edges[0::2], edges[1::2], strict=True):
            j = s + int(np.argmax(e[s:f]))
            h = float(e[j])
            if h >= min_height and (f - s) >= min_samples:
                out.append((j, h))
    return out


def _scallops(t: NDArray, half_band: float, min_height: float,
              min_samples: int) -> tuple[int, float]:
    """Count and summed height of the excursions of ``t`` outside ``[-half_band, half_band]``."""
    found = _scallop_list(t, half_band, min_height, min_samples)
    return len(found), float(sum(h for _, h in found))


def _bumps(t: NDArray, pos: NDArray, span_samples: int, height: float) -> list[dict[str, Any]]:
    from numpy.lib.stride_tricks import sliding_window_view

    if span_samples >= len(t):
        return []
    win = sliding_window_view(t, span_samples + 1)
    frac = np.arange(span_samples + 1) / span_samples
    best = np.empty(len(win))
    k = np.empty(len(win), dtype=int)
    for lo in range(0, len(win), _CHUNK):  # chunks keep the memory at _CHUNK x span
        w = win[lo: lo + _CHUNK]
        rise = w - (w[:, :1] + (w[:, -1:] - w[:, :1]) * frac[None, :])
        rise = np.where(np.isfinite(rise), rise, -np.inf)
        k[lo: lo + _CHUNK] = np.argmax(rise, axis=1)
        best[lo: lo + _CHUNK] = np.max(rise, axis=1)
    over = best > height
    padded = np.concatenate([[False], over, [False]]).astype(np.int8)
    edges = np.flatnonzero(np.diff(padded))
    out = []
    for s, f in zip(edges[0::2], edges[1::2], strict=True):
        j = s + int(np.argmax(best[s:f]))
        out.append({"start_m": float(pos[s]), "end_m": float(pos[f - 1 + span_samples]),
                    "position_m": float(pos[j + k[j]]), "bump_mm": float(best[j] * 1000.0)})
    return out


def profilograph(
    elevation: ArrayLike,
    spacing: float,
    *,
    blanking_band: float = BLANKING_BAND,
    segment_length: float | None = None,
    support_offsets: tuple[float, ...] = DEFAULT_SUPPORTS,
    min_scallop_height: float = 0.0,
    min_scallop_length: float = 0.0,
    bump_span: float = BUMP_SPAN,
    bump_height: float = BUMP_HEIGHT,
    start: float = 0.0,
    channel: str = "",
) -> ProfilographResult:
    """Simulate a California-type profilograph: trace, Profile Index and bumps.

    Parameters
    ----------
    elevation : array_like
        Elevations at constant spacing (NaN = dropout: trace values over one are
        NaN and count no scallop). [m]
    spacing : float
        Sample interval. [m]
    blanking_band : float
        Band width, e.g. 0.2 in = 5.08 mm or 0. [m]
    segment_length : float, optional
        Report the Profile Index per segment of this length (e.g. 0.1 mi) [m];
        default one segment over the whole trace. The segments partition the trace:
        segment i holds the samples ``start + i L <= x < start + (i + 1) L`` (the
        last one its end sample too), its band is centred on the mean of those
        samples, and each scallop -- found once over the whole trace against that
        piecewise band -- counts in the segment of its peak, so a scallop across a
        boundary counts once. A last segment shorter than ``L`` is flagged
        ``partial``; one shorter than a tenth of ``L`` also gets a note (its Profile
        Index rests on a few metres). The whole-run Profile Index is that of one
        band over the whole trace, whatever ``L``.
    support_offsets : tuple of float
        Support wheels' distances from the recording wheel. [m]
    min_scallop_height : float
        Smallest scallop counted, height beyond the band edge. [m]
    min_scallop_length : float
        Shortest scallop counted, length outside the band. [m]
    bump_span, bump_height : float
        Bump template span and offset. [m]
    start : float
        Distance of the first sample. [m]
    channel : str
        Name carried into the result.

    Returns
    -------
    ProfilographResult
        See the module docstring for the definitions and their sources.

    Examples
    --------
    >>> import numpy as np
    >>> s = profilograph(np.zeros(2001), 0.05).summary()
    >>> s["profile_index_mm_per_km"], s["n_bumps"]
    (0.0, 0)
    """
    for name, v in (("blanking_band", blanking_band), ("min_scallop_height", min_scallop_height),
                    ("min_scallop_length", min_scallop_length), ("bump_height", bump_height)):
        if not (np.isfinite(v) and v >= 0):
            raise InputError(f"{name}={v!r}: expected a value >= 0 m")
    if not (np.isfinite(bump_span) and bump_span > 0):
        raise InputError(f"bump_span={bump_span!r}: expected a length > 0 m")
    idx, t = profilograph_trace(elevation, spacing, support_offsets)
    dx = float(spacing)
    pos = start + idx * dx
    notes: list[str] = []
    if np.isnan(t).any():
        notes.append(f"{int(np.isnan(t).sum())} trace sample(s) over dropouts: not counted")
    seg_n = len(t) - 1 if segment_length is None else int(round(segment_length / dx))
    if segment_length is not None and not (np.isfinite(segment_length) and seg_n >= 1):
        raise InputError(f"segment_length={segment_length!r}: expected a length of at least "
                         f"one sample interval ({dx:g} m)")
    seg_n = max(seg_n, 1)
    min_samples = max(int(np.ceil(min_scallop_length / dx - 1e-9)), 1)
    half = blanking_band / 2.0
    n_int = max(len(t) - 1, 1)
    # the partition: segment of each sample, half-open [s, s + seg_n), the end sample in the last
    starts = np.arange(0, n_int, seg_n)
    seg_of = np.minimum(np.arange(len(t)) // seg_n, len(starts) - 1)
    centres = np.zeros(len(starts))
    for i in range(len(starts)):
        piece = t[seg_of == i]
        centres[i] = float(np.nanmean(piece)) if np.isfinite(piece).any() else 0.0
    found = _scallop_list(t - centres[seg_of], half, min_scallop_height, min_samples)
    counts = np.zeros(len(starts), dtype=int)
    sums = np.zeros(len(starts))
    for j, h in found:
        counts[seg_of[j]] += 1
        sums[seg_of[j]] += h
    segments = []
    for i, s0 in enumerate(starts):
        s = int(s0)
        e = int(min(s + seg_n, len(t) - 1))
        length = (e - s) * dx
        pi = sums[i] / length if length > 0 else float("nan")
        partial = segment_length is not None and e - s < seg_n
        segments.append({
            "start_m": float(pos[s]), "end_m": float(pos[e]), "length_m": length,
            "partial": bool(partial),
            "n_scallops": int(counts[i]), "scallop_sum_mm": float(sums[i]) * 1000.0,
            "profile_index_mm_per_km": pi * 1e6,
            "band_centre_mm": centres[i] * 1000.0,
        })
        if partial and e - s < 0.1 * seg_n:
            notes.append(f"last segment {pos[s]:.3f}-{pos[e]:.3f} m is {length:.3g} m long, "
                         f"less than a tenth of the {seg_n * dx:g} m segment length: its "
                         "Profile Index rests on little data")
    whole = t - (float(np.nanmean(t)) if np.isfinite(t).any() else 0.0)
    _, total_sum = _scallops(whole, half, min_scallop_height, min_samples)
    total_len = (len(t) - 1) * dx
    span_n = int(round(bump_span / dx))
    if span_n < 2:
        raise InputError(f"bump_span={bump_span!r} m: expected at least two sample intervals")
    bumps = _bumps(t, pos, span_n, bump_height)
    pi_all = total_sum / total_len if total_len > 0 else float("nan")
    offs = tuple(float(v) for v in support_offsets)  # exact: interpolated between samples
    return ProfilographResult(position=pos, trace=t, segments=segments, profile_index=pi_all,
                              bumps=bumps, blanking_band=float(blanking_band),
                              support_offsets=offs, channel=channel, notes=notes)


__all__ = ["BLANKING_BAND", "BUMP_HEIGHT", "BUMP_SPAN", "DEFAULT_SUPPORTS", "FRAME_LENGTH",
           "PROFILOGRAPH_UNITS", "ProfilographResult",
           "profilograph", "profilograph_trace"]
