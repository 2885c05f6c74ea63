"""Section-level faulting and IRI as reported to FHWA under 23 CFR 490 (subpart C).

A profile is cut into fixed sections (nominally 0.1 mi = 160.9344 m,
23 CFR 490.309(b)(1)(i)(C); the last section may be shorter and is flagged).
For each section:

* faulting (jointed concrete pavements): the faults of every joint found in
  the section, pooled over the wheel paths surveyed; the metric is "the
  average height, in inches to the nearest 0.01 inch, of faulting between
  pavement slabs for the section" (23 CFR 490.311(b)(4)(iii)), here the mean
  of ``|fault|`` rounded to 0.01 in;
* IRI: per wheel path by :func:`jointride.profiles.segments.segment_iri` on the same
  sections, and the mean of the two wheel paths (MRI), reported in in/mi
  (23 CFR 490.311(b)(1)(ii));
* ratings (23 CFR 490.313(b)): IRI Good below 95 in/mi, Fair from 95 to 170,
  Poor above 170 (490.313(b)(1)); faulting Good below 0.10 in, Fair from 0.10
  to 0.15 in, Poor above 0.15 in (490.313(b)(3)).  The IRI rated is the MRI,
  or the single wheel path's IRI when only one was measured.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_positive, check_spacing
from ..errors import InputError
from ..standards.e1926 import base_samples
from ..units import IN_PER_MI_PER_M_PER_KM, UNITS, finite_or_none
from .faults import FaultSurvey

#: 23 CFR 490.313(b)(1): IRI Good below, Poor above these. [in/mi]
IRI_GOOD_BELOW_IN_PER_MI = 95.0
IRI_POOR_ABOVE_IN_PER_MI = 170.0
#: 23 CFR 490.313(b)(3): faulting Good below, Poor above these (jointed concrete). [in]
FAULT_GOOD_BELOW_IN = 0.10
FAULT_POOR_ABOVE_IN = 0.15


def iri_rating(iri_in_per_mi: float) -> str:
    """Good / Fair / Poor of a section's IRI, 23 CFR 490.313(b)(1); "" for NaN.

    Parameters
    ----------
    iri_in_per_mi : float
        Section IRI. [in/mi]

    Returns
    -------
    str
        ``"good"`` below 95, ``"fair"`` from 95 to 170 (both included),
        ``"poor"`` above 170.
    """
    v = float(iri_in_per_mi)
    if not math.isfinite(v):
        return ""
    if v < IRI_GOOD_BELOW_IN_PER_MI:
        return "good"
    return "fair" if v <= IRI_POOR_ABOVE_IN_PER_MI else "poor"


def faulting_metric(mean_abs_fault_in: float) -> float:
    """The 23 CFR 490.311(b)(4)(iii) faulting metric: mean fault to the nearest 0.01 in. [in]

    Half-way values round up (0.095 in -> 0.10 in); the rounding is done on
    hundredths of an inch so that 0.15 in stays 0.15 in.

    Parameters
    ----------
    mean_abs_fault_in : float
        Mean absolute joint fault of the section. [in]

    Returns
    -------
    float
        The metric, to 0.01 in; NaN for a NaN input. [in]

    Examples
    --------
    >>> faulting_metric(0.095), faulting_metric(0.15)
    (0.1, 0.15)
    """
    v = float(mean_abs_fault_in)
    if not math.isfinite(v):
        return float("nan")
    return math.floor(round(v * 100.0, 9) + 0.5) / 100.0


def faulting_rating(metric_in: float) -> str:
    """Good / Fair / Poor of a section's faulting metric, 23 CFR 490.313(b)(3); "" for NaN.

    Parameters
    ----------
    metric_in : float
        Faulting metric (:func:`faulting_metric`). [in]

    Returns
    -------
    str
        ``"good"`` below 0.10 in, ``"fair"`` from 0.10 to 0.15 in (both
        included), ``"poor"`` above 0.15 in.
    """
    v = float(metric_in)
    if not math.isfinite(v):
        return ""
    if v < FAULT_GOOD_BELOW_IN - 1e-12:
        return "good"
    return "fair" if v <= FAULT_POOR_ABOVE_IN + 1e-12 else "poor"


@dataclass
class SectionFaulting:
    """Faulting and IRI per fixed section, with the 23 CFR 490.313 ratings.

    Parameters
    ----------
    section_length : float
        Nominal section length. [m]
    start, end, length : ndarray
        Section boundaries and length (profile distance). [m]
    partial : ndarray of bool
        Last section shorter than nominal.
    n_joints : ndarray of int
        Joints found in the section (the most in any one wheel path). [-]
    n_faults : ndarray of int
        Finite faults measured in the section, all wheel paths. [-]
    mean_abs_fault, mean_fault, rms_fault : ndarray
        Mean |fault|, mean signed fault (approach minus leave, AASHTO R 36)
        and RMS fault of those faults; NaN without any. [m]
    iri : dict of str to ndarray
        Section IRI of each wheel path. [m/km]
    mri : ndarray
        Mean of the two wheel paths' IRI; NaN with one. [m/km]
    includes_cracks : bool
        Whether the faulting averages faulted cracks with the joints.
    wheel_paths : list of str
        Channels whose faults were pooled and whose IRI is reported.
    """

    section_length: float
    start: NDArray
    end: NDArray
    length: NDArray
    partial: NDArray
    n_joints: NDArray
    n_faults: NDArray
    mean_abs_fault: NDArray
    mean_fault: NDArray
    rms_fault: NDArray
    iri: dict[str, NDArray]
    mri: NDArray
    wheel_paths: list[str] = field(default_factory=list)
    includes_cracks: bool = True

    def __len__(self) -> int:
        return len(self.start)

    @property
    def rated_iri(self) -> NDArray:
        """IRI rated under 490.313(b)(1): the MRI, or the one wheel path's IRI. [m/km]"""
        if len(self.iri) == 1:
            return next(iter(self.iri.values()))
        return self.mri

    def records(self) -> list[dict[str, Any]]:
        """One dictionary per section, every number's unit in its key (NaN as None).

        Returns
        -------
        list of dict
            One dictionary per row; every number's unit is in its key.
        """

        out = []
        rated = self.rated_iri
        for j in range(len(self)):
            metric = faulting_metric(self.mean_abs_fault[j] / UNITS["length"]["in"])
            out.append({
                "section": j,
                "start_m": float(self.start[j]),
                "end_m": float(self.end[j]),
                "length_m": float(self.length[j]),
                "partial": bool(self.partial[j]),
                "n_joints": int(self.n_joints[j]),
                "n_faults": int(self.n_faults[j]),
                "mean_abs_fault_mm": finite_or_none(self.mean_abs_fault[j] * 1000.0),
                "mean_fault_mm": finite_or_none(self.mean_fault[j] * 1000.0),
                "rms_fault_mm": finite_or_none(self.rms_fault[j] * 1000.0),
                # 23 CFR 490.311(b)(4)(iii): rounded to 0.01 in, given here in mm
                "faulting_metric_mm": finite_or_none(metric * UNITS["length"]["in"] * 1000.0),
                "faulting_rating": faulting_rating(metric),
                "iri_by_channel": [{"channel": name, "iri_m_per_km": finite_or_none(v[j])}
                                   for name, v in self.iri.items()],
                "mri_m_per_km": finite_or_none(self.mri[j]),
                "iri_rating": iri_rating(rated[j] * IN_PER_MI_PER_M_PER_KM),
            })
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary: the section length and one record per section.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "section_length_m": float(self.section_length),
            "wheel_paths": list(self.wheel_paths),
            "standard": "23 CFR 490.311(b)(1), (b)(4)(iii); ratings 23 CFR 490.313(b)(1), (b)(3)",
            "faulting_averages": ("every joint of the layout (predicted ones included) and "
                                  "the faulted cracks" if self.includes_cracks else
                                  "every joint of the layout (predicted ones included); "
                                  "cracks left out"),
            "sections": self.records(),
        }

    def to_frame(self) -> Any:
        """One row per section (pandas); per wheel path ``iri_<channel>_m_per_km``.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        rows = []
        for rec in self.records():
            row = {k: v for k, v in rec.items() if k != "iri_by_channel"}
            for item in rec["iri_by_channel"]:
                row[f"iri_{item['channel']}_m_per_km"] = item["iri_m_per_km"]
            rows.append(row)
        return pd.DataFrame(rows)


def section_faulting(
    elevations: Mapping[str, ArrayLike],
    spacing: float,
    surveys: Mapping[str, FaultSurvey],
    section_length: float,
    *,
    start: float = 0.0,
    include_cracks: bool = True,
) -> SectionFaulting:
    """Faulting, IRI and their 23 CFR 490.313 ratings per fixed section of a profile.

    Parameters
    ----------
    elevations : mapping of str to array_like
        Wheel-path profiles by channel name (one or two; with two, the MRI is
        their mean), all of the same length; NaN = dropout. [m]
    spacing : float
        Sample interval. [m]
    surveys : mapping of str to FaultSurvey
        :func:`jointride.profiles.faults.fault_survey` of each channel (a channel
        without a survey contributes IRI only). [m]
    section_length : float
        Nominal section length, e.g. 0.1 mi = 160.9344 m (23 CFR
        490.309(b)(1)(i)(C)). [m]
    start : float
        Distance of the first sample. [m]
    include_cracks : bool
        Average the faulted cracks (origin ``"crack"``) with the joints, as AASHTO R 36
        measures faulting "across a transverse joint or crack" (clause 1.2); else joints only.
        Every joint of the layout counts, predicted ones (whose steps are too small to detect)
        included: the metric is the average over *all* the joints of the section
        (23 CFR 490.311(b)(4)(iii)).

    Returns
    -------
    SectionFaulting
        Sections as :func:`jointride.profiles.segments.segment_iri` cuts them (boundaries at
        the samples nearest to multiples of ``section_length``); a joint at
        ``x`` belongs to the section with ``start <= x < end`` (the last one
        also takes ``x == end``).  Time and memory O(n + M).
    """
    from .segments import segment_iri

    if not elevations:
        raise InputError("elevations: expected at least one wheel-path channel")
    sec_len = check_positive(section_length, "section_length")
    dx = check_spacing(spacing)
    shortest = base_samples(dx) * dx + dx  # the 250 mm slope base plus one interval
    if sec_len < shortest * (1 - 1e-9):
        raise InputError(f"section_length={sec_len!r} m: expected at least {shortest:.6g} m "
                         "(the 250 mm moving-average base of ASTM E1926 plus one sample)")
    unknown = [k for k in surveys if k not in elevations]
    if unknown:
        raise InputError(f"surveys: channel {unknown[0]!r} has no elevations; "
                         f"channels are {', '.join(elevations)}")
    lengths = {k: len(np.asarray(v)) for k, v in elevations.items()}
    if len(set(lengths.values())) > 1:
        raise InputError(f"elevations: channels differ in length ({lengths}); "
                         "expected one profile of several wheel paths")
    segs = {name: segment_iri(y, dx, sec_len, start=start, channel=name)
            for name, y in elevations.items()}
    first = next(iter(segs.values()))
    bounds = np.concatenate([first.start, first.end[-1:]]) - float(start)  # from first sample
    n_sec = len(first)
    n_joints = np.zeros(n_sec, dtype=np.int64)
    count = np.zeros(n_sec, dtype=np.int64)
    sum_abs = np.zeros(n_sec)
    sum_f = np.zeros(n_sec)
    sum_sq = np.zeros(n_sec)
    for sv in surveys.values():
        xj = np.asarray(sv.joints, dtype=float)
        f = np.asarray(sv.faults, dtype=float)
        if not include_cracks:
            joint = np.array([o != "crack" for o in sv.origins], dtype=bool)
            xj, f = xj[joint], f[joint]
        sec = np.clip(np.searchsorted(bounds, xj, side="right") - 1, 0, n_sec - 1)
        inside = (xj >= bounds[0]) & (xj <= bounds[-1])
        n_joints = np.maximum(n_joints, np.bincount(sec[inside], minlength=n_sec))
        ok = inside & np.isfinite(f)
        count += np.bincount(sec[ok], minlength=n_sec)
        sum_abs += np.bincount(sec[ok], np.abs(f[ok]), minlength=n_sec)
        sum_f += np.bincount(sec[ok], f[ok], minlength=n_sec)
        sum_sq += np.bincount(sec[ok], f[ok] ** 2, minlength=n_sec)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_abs = np.where(count > 0, sum_abs / count, np.nan)
        mean_f = np.where(count > 0, sum_f / count, np.nan)
        rms = np.where(count > 0, np.sqrt(sum_sq / count), np.nan)
    iri = {name: np.where(s.valid, s.iri, np.nan) for name, s in segs.items()}
    if len(iri) >= 2:
        a, b = list(iri.values())[:2]
        mri = (a + b) / 2.0
    else:
        mri = np.full(n_sec, np.nan)
    return SectionFaulting(
        section_length=sec_len,
        start=first.start.copy(),
        end=first.end.copy(),
        length=first.length.copy(),
        partial=first.partial.copy(),
        n_joints=n_joints,
        n_faults=count,
        mean_abs_fault=mean_abs,
        mean_fault=mean_f,
        rms_fault=rms,
        iri=iri,
        mri=mri,
        wheel_paths=list(elevations),
        includes_cracks=bool(include_cracks),
    )
