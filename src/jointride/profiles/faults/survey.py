"""The fault survey of one profile: :class:`FaultSurvey` and :func:`fault_survey`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ...checks import check_positive, check_spacing
from ...units import MM_PER_M, UNITS, finite_or_none
from ._common import (
    DEFAULT_ASSIST_THRESHOLD,
    DEFAULT_EXCLUSION,
    DEFAULT_MIN_SPACING,
    DEFAULT_SLAB_TOLERANCE,
    DEFAULT_THRESHOLD,
    DEFAULT_WINDOW,
    FLAG_OK,
    _as_elevation,
    _windows,
)
from .detect import find_joints
from .layout import JointEvidence
from .measure import (
    DEFAULT_ESTIMATOR,
    DEFAULT_TRANSITION,
    _check_estimator,
    _check_joints,
    _measure,
    _transition,
)
from .pattern import as_pattern

#: Metres per international mile.
METRES_PER_MILE = UNITS["length"]["mi"]

#: Fault thresholds counted in a survey summary: 23 CFR 490.313 JCP faulting bands
#: (0.10 in, 0.15 in) and the diamond-grinding guidance's "grind immediately" (1/4 in). [mm]
FAULT_THRESHOLDS_MM = (2.54, 3.81, 6.35)
#: Fault statistics of :attr:`FaultSurvey.stats` [m] and their record keys [mm].
_STAT_KEYS = {
    "mean": "mean_fault_mm",
    "rms": "rms_fault_mm",
    "mean_abs": "mean_abs_fault_mm",
    "p50_abs": "p50_abs_fault_mm",
    "p90_abs": "p90_abs_fault_mm",
    "p95_abs": "p95_abs_fault_mm",
}


# ----------------------------------------------------------------------------
# survey
# ----------------------------------------------------------------------------


@dataclass
class FaultSurvey:
    """Joints found in one profile and the fault at each.

    Attributes
    ----------
    joints : ndarray
        Joint positions from the first sample. [m]
    faults : ndarray
        Approach minus leave slab end (AASHTO R 36 sign); NaN where flagged. [m]
    flags : list of str
        ``"ok"`` or why the fault is NaN (see :func:`measure_faults`).
    length : float
        Length of profile surveyed, ``(n - 1) * spacing``. [m]
    spacing : float
        Sample interval. [m]
    slab_length : float or None
        Slab length used for detection (given or estimated). [m]
    parameters : dict
        Every window and threshold used.
    evidence : JointEvidence or None
        Whether the profile is a jointed pavement, and why (None when the
        joints were given).
    exclusions : ndarray
        Exclusion half-width used at each joint (wider where the step is
        spread over a transition zone; NaN where flagged). [m]
    origin : list of str or None
        How each joint was found (:attr:`origins`): ``"detected"`` (its step or groove stands
        out), ``"predicted"`` (where the layout puts a joint whose step is too small to detect;
        measured there all the same), ``"paired"`` (found in the other wheel path, measured
        here at the skew-corrected position), ``"crack"`` (a faulted transverse crack between
        joints, AASHTO R 36 clause 1.2: "across a transverse joint or crack"), ``"given"``.
        A measured joint's flag is its origin when not ``"detected"`` (``"predicted"``,
        ``"paired"``, ``"crack"``).
    noise : (float, float) or None
        ``(q, sn2)`` of the roughness model the faults were measured with
        (:func:`~jointride.profiles.faults.noise_model`). [m^2/m, m^2]
    pairing : dict or None
        With two wheel paths (:func:`~jointride.profiles.faults.survey_wheel_paths`): the other
        path, the skew offset [m], joints paired and recovered.
    pair_offsets : ndarray or None
        Per joint, the position of the same joint in the other wheel path minus its own (NaN
        when unpaired): the skew at each joint. [m]
    """

    joints: NDArray
    faults: NDArray
    flags: list[str]
    length: float
    spacing: float
    slab_length: float | None
    parameters: dict[str, Any] = field(default_factory=dict)
    evidence: JointEvidence | None = None
    exclusions: NDArray | None = None
    origin: list[str] | None = None
    noise: tuple[float, float] | None = None
    pairing: dict[str, Any] | None = None
    pair_offsets: NDArray | None = None

    @property
    def layout(self) -> dict[str, Any] | None:
        """The joint layout found (pattern, tolerance, counts), or None. [m]"""
        return None if self.evidence is None else self.evidence.layout

    @property
    def origins(self) -> list[str]:
        """How each joint was found: detected, predicted, crack, paired or given."""
        if self.origin is not None:
            return list(self.origin)
        return ["given" if self.evidence is None else "detected"] * self.count

    @property
    def jointed(self) -> bool:
        """Whether the profile was found to be (or was given as) a jointed pavement."""
        return True if self.evidence is None else bool(self.evidence.jointed)

    @property
    def count(self) -> int:
        """Number of joints found."""
        return int(len(self.joints))

    @property
    def n_measured(self) -> int:
        """Number of joints with a finite fault."""
        return int(np.isfinite(self.faults).sum())

    @property
    def stats(self) -> dict[str, float]:
        """Summary of the faults: mean, RMS, mean |f|, P50/P90/P95 of |f| [m]; rates per km/mile."""
        f = self.faults[np.isfinite(self.faults)]
        a = np.abs(f)
        nan = float("nan")
        km = self.length / 1000.0
        mi = self.length / METRES_PER_MILE
        return {
            "count": float(self.count),
            "n_measured": float(f.size),
            "mean": float(f.mean()) if f.size else nan,
            "rms": float(np.sqrt(np.mean(f**2))) if f.size else nan,
            "mean_abs": float(a.mean()) if f.size else nan,
            "p50_abs": float(np.percentile(a, 50)) if f.size else nan,
            "p90_abs": float(np.percentile(a, 90)) if f.size else nan,
            "p95_abs": float(np.percentile(a, 95)) if f.size else nan,
            "joints_per_km": self.count / km if km > 0 else nan,
            "joints_per_mile": self.count / mi if mi > 0 else nan,
        }

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary (lengths and faults in metres; NaN as None).

        Returns
        -------
        dict
            ``joints_m``, ``faults_m``, ``flags``, ``length_m``, ``spacing_m``,
            ``slab_length_m``, ``stats``, ``parameters``, ``jointed``, ``evidence``
            and ``exclusions_m``. [m]
        """

        return {
            "joints_m": [float(x) for x in self.joints],
            "faults_m": [finite_or_none(f) for f in self.faults],
            "flags": list(self.flags),
            "length_m": float(self.length),
            "spacing_m": float(self.spacing),
            "slab_length_m": None if self.slab_length is None else float(self.slab_length),
            "stats": {k: finite_or_none(v) for k, v in self.stats.items()},
            "parameters": dict(self.parameters),
            "jointed": self.jointed,
            "evidence": None if self.evidence is None else self.evidence.to_dict(),
            "exclusions_m": ([] if self.exclusions is None
                             else [finite_or_none(v) for v in self.exclusions]),
            "origins": self.origins,
            "counts": self.counts,
            "layout": self.layout,
            "pairing": self.pairing,
            "pair_offsets_m": ([] if self.pair_offsets is None
                               else [finite_or_none(v) for v in self.pair_offsets]),
        }

    @property
    def counts(self) -> dict[str, int]:
        """Joints by how they were found: detected, predicted, paired, crack, given. [-]"""
        org = self.origins
        return {f"n_{k}": sum(o == k for o in org)
                for k in ("detected", "predicted", "paired", "crack", "given")}

    def summary(self, start: float = 0.0, channel: str = "",
                slab_given: bool = False) -> dict[str, Any]:
        """The survey as a record whose every number has its unit in the key.

        What ``jointride faults --json`` prints per channel: joint positions along
        the profile [m] (``start`` added), faults [mm], the fault statistics [mm],
        joints per km and the counts of faults over the 23 CFR 490.313 bands
        (:data:`FAULT_THRESHOLDS_MM`).

        Parameters
        ----------
        start : float
            Distance of the profile's first sample (``Profile.start``). [m]
        channel : str
            Name of the channel surveyed.
        slab_given : bool
            Whether the slab length was given (else it was estimated).

        Returns
        -------
        dict
            ``n_joints``, ``slab_length_m``, ``joints`` (``position_m``,
            ``fault_mm``, ``flag``), ``mean_fault_mm`` ..., ``n_faults_over_*mm``;
            NaN as None. [m], [mm]
        """
        stats = self.stats
        out: dict[str, Any] = {
            "channel": channel,
            "n_joints": int(self.count),
            "n_measured": int(self.n_measured),
            "slab_length_m": None if self.slab_length is None else float(self.slab_length),
            "slab_length_source": "given (--slab-length)" if slab_given else "estimated",
            "length_m": float(self.length),
            "joints_per_km": finite_or_none(stats.get("joints_per_km", float("nan"))),
            **self.counts,
            "joints": [
                {"position_m": float(x + start), "fault_mm": finite_or_none(MM_PER_M * f),
                 "flag": flag, "origin": org,
                 **({} if po is None else {"skew_offset_m": finite_or_none(po)})}
                for x, f, flag, org, po in zip(
                    np.asarray(self.joints), np.asarray(self.faults), self.flags, self.origins,
                    [None] * self.count if self.pair_offsets is None else self.pair_offsets,
                    strict=True)
            ],
            "layout": _layout_from(self.layout, start),
            "pairing": self.pairing,
            "sign": ("approach minus leave slab (AASHTO R 36): positive = step down in "
                     "travel direction"),
            "jointed": bool(self.jointed),
            "joint_evidence": None if self.evidence is None else self.evidence.to_dict(),
        }
        for key, new in _STAT_KEYS.items():
            v = stats.get(key)
            out[new] = None if v is None else finite_or_none(MM_PER_M * v)
        f = np.abs(np.asarray(self.faults))
        f = f[np.isfinite(f)]
        for mm in FAULT_THRESHOLDS_MM:
            out[f"n_faults_over_{mm:g}mm"] = int(np.count_nonzero(MM_PER_M * f > mm))
        return out

    def to_frame(self) -> Any:
        """One row per joint: position, fault, flag, origin and skew offset (pandas).

        Returns
        -------
        pandas.DataFrame
            ``position_m`` from the first sample [m], ``fault_m`` [m], ``fault_mm`` [mm],
            ``flag``, ``origin`` and ``skew_offset_m`` (to the other wheel path; NaN). [m]
        """
        import pandas as pd

        return pd.DataFrame(
            {
                "position_m": self.joints,
                "fault_m": self.faults,
                "fault_mm": self.faults * 1000.0,
                "flag": self.flags,
                "origin": self.origins,
                "skew_offset_m": (np.full(self.count, np.nan) if self.pair_offsets is None
                                  else self.pair_offsets),
            }
        )


def fault_survey(
    elevation: ArrayLike,
    spacing: float,
    *,
    slab_length: float | None = None,
    joints: ArrayLike | None = None,
    exclusion: float = DEFAULT_EXCLUSION,
    window: float = DEFAULT_WINDOW,
    threshold: float = DEFAULT_THRESHOLD,
    assist_threshold: float = DEFAULT_ASSIST_THRESHOLD,
    min_spacing: float = DEFAULT_MIN_SPACING,
    slab_tolerance: float = DEFAULT_SLAB_TOLERANCE,
    estimator: str = DEFAULT_ESTIMATOR,
    transition: float = DEFAULT_TRANSITION,
    assume_jointed: bool = False,
    pattern: Any = None,
    cracks: bool = True,
    crack_threshold: float | None = None,
    jointed: bool | None = None,
) -> FaultSurvey:
    """Find the joints of a profile (unless ``joints`` is given) and measure their faults.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations at equal intervals; NaN marks a dropout. [m]
    spacing : float
        Sample interval. [m]
    slab_length : float, optional
        Nominal slab length; detection is constrained to it when given. [m]
    joints : array_like, optional
        Joint positions to measure instead of detecting them. [m]
    exclusion, window, estimator, transition
        As :func:`measure_faults`. [m]
    threshold, assist_threshold, min_spacing, slab_tolerance, assume_jointed
        As :func:`find_joints`.
    pattern : Pattern or sequence of float, optional
        Repeating slab lengths in order, when the layout is known (:func:`find_joints`). [m]
    cracks : bool
        Also find and measure faulted transverse cracks between the joints.
    crack_threshold : float, optional
        Detector level of a crack (:func:`find_joints`). [-]
    jointed : bool, optional
        The jointed-or-not verdict when known from elsewhere (:func:`find_joints`).

    Returns
    -------
    FaultSurvey
        With the jointed-or-not evidence (:class:`JointEvidence`) when the
        joints were detected; no joints when the profile is not jointed.
    """
    y = _as_elevation(elevation)
    dx = check_spacing(spacing)
    e, w = _windows(dx, exclusion, window)
    tr = _transition(transition)
    evidence: JointEvidence | None = None
    noise: tuple[float, float] | None = None
    if joints is None:
        det = find_joints(
            y,
            dx,
            slab_length=slab_length,
            threshold=threshold,
            assist_threshold=assist_threshold,
            exclusion=e,
            window=w,
            min_spacing=min_spacing,
            slab_tolerance=slab_tolerance,
            assume_jointed=assume_jointed,
            estimator=estimator,
            pattern=pattern,
            cracks=cracks,
            crack_threshold=crack_threshold,
            jointed=jointed,
        )
        xj, length, evidence = det.positions, det.slab_length, det.evidence
        origin = det.origin
        noise = det.noise  # the detector's noise model serves the measurement too
    else:
        xj = np.sort(_check_joints(joints))
        length = None if slab_length is None else check_positive(slab_length, "slab_length")
        origin = ["given"] * int(np.size(xj))
    est = _check_estimator(estimator)
    faults, flags, used = _measure(y, dx, np.asarray(xj, dtype=float), e, w, est, tr, noise)
    if origin is None:
        origin = ["detected"] * len(flags)
    flags = _origin_flags(flags, origin)
    params = {
        "exclusion_m": e,
        "window_m": w,
        "transition_m": tr,
        "threshold": float(threshold),
        "assist_threshold": float(assist_threshold),
        "min_spacing_m": float(min_spacing),
        "slab_tolerance": float(slab_tolerance),
        "estimator": est,
        "joints_given": joints is not None,
        "assume_jointed": bool(assume_jointed),
        "pattern_given_m": (None if pattern is None
                            else [float(v) for v in as_pattern(pattern).spacings]),
        "cracks": bool(cracks),
        "sign": "approach minus leave (AASHTO R 36): positive = step down in travel direction",
    }
    return FaultSurvey(
        joints=np.asarray(xj, dtype=float),
        faults=faults,
        flags=flags,
        length=(len(y) - 1) * dx,
        spacing=dx,
        slab_length=length,
        parameters=params,
        evidence=evidence,
        exclusions=used,
        origin=list(origin),
        noise=noise,
    )


def _layout_from(layout: dict[str, Any] | None, start: float) -> dict[str, Any] | None:
    """The layout record with its sections' ends along the profile (``start`` added). [m]"""
    if layout is None:
        return None
    out = dict(layout)
    if out.get("sections"):
        out["sections"] = [{**s, "start_m": s["start_m"] + start, "end_m": s["end_m"] + start}
                           for s in out["sections"]]
    return out


def _origin_flags(flags: list[str], origin: list[str]) -> list[str]:
    """A measured joint's flag: ``"ok"`` when detected or given, else how it was found."""
    return [o if f == FLAG_OK and o not in ("detected", "given") else f
            for f, o in zip(flags, origin, strict=True)]
