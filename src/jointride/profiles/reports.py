"""The roughness report of a measured profile: channels, MRI, HRI, segments, continuous IRI, PSI.

Orchestrates :mod:`jointride.profiles.segments`, :mod:`jointride.profiles.jerk` and
:mod:`jointride.profiles.quality`; the wheel paths are chosen by :func:`wheel_paths`.
MRI is the mean of the left and right wheel-path IRI; HRI the IRI of their
point-by-point average (Sayers 1989, TRR 1215).  Units: SI inside (m, s; IRI m/km).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from ..model.vehicle import QuarterCar
from ..units import finite_or_none as _num
from ..units import (
    to_us,
)
from .channels import wheel_paths
from .dropouts import abs_rates, fill_dropouts
from .jerk import (
    PSI_SPEED,
    PSI_VEHICLE,
    JerkPSI,
    jerk_psi,
)
from .segments import (
    CONTINUOUS_WINDOW,
    ChannelIRI,
    ContinuousIRI,
    RoughSpots,
    SegmentIRI,
    _check_length,
    _continuous_and_rates,
    _continuous_from_rates,
    channel_iri,
    localized_roughness,
    segment_iri,
)

# --------------------------------------------------------------------------- report


@dataclass
class RoughnessReport:
    """Roughness of a measured profile: per channel, MRI, HRI, segments, continuous IRI, PSI.

    Parameters
    ----------
    source : str
    spacing, length, segment_length : float  [m]
    channels : dict[str, ChannelIRI]
        Whole-length IRI per analysed channel.
    wheel_paths : dict or None
        ``{"left", "right", "rule"}`` when two wheel paths exist.
    mri, hri : float
        Mean of the two wheel-path IRIs; IRI of their point-by-point average. [m/km]
    segments : dict[str, SegmentIRI]
        Per channel, plus ``"MRI"`` and ``"HRI"`` when available.
    continuous : dict[str, ContinuousIRI]
    spots : dict[str, RoughSpots]
        Only when a threshold was given.
    psi : dict[str, JerkPSI]
    notes : list of str
    start : float
        Distance of the first sample. [m]
    warnings : list of jointride.profiles.quality.QualityWarning
        Data-quality findings (implausible IRI or spacing, sensor faults,
        spikes, long dropouts, low coverage, header IRI disagreeing).
    header_iri : list of dict
        Header IRI fields beside the computed IRI
        (:func:`jointride.profiles.quality.compare_header_iri`).
    assumptions : list of jointride.profiles.quality.QualityWarning
        What the reader assumed (a unit, the delimiter, a resampling;
        :func:`jointride.profiles.quality.reading_notes`) and the wheel paths taken by
        position; their messages lead :attr:`notes`.
    """

    source: str
    spacing: float
    length: float
    segment_length: float
    channels: dict[str, ChannelIRI]
    wheel_paths: dict[str, str] | None
    mri: float
    hri: float
    segments: dict[str, SegmentIRI]
    continuous: dict[str, ContinuousIRI] = field(default_factory=dict)
    spots: dict[str, RoughSpots] = field(default_factory=dict)
    psi: dict[str, JerkPSI] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    start: float = 0.0
    warnings: list[Any] = field(default_factory=list)
    header_iri: list[dict[str, Any]] = field(default_factory=list)
    assumptions: list[Any] = field(default_factory=list)

    def to_dict(self, units: str = "si", include_continuous: bool = False) -> dict[str, Any]:
        """JSON-ready dictionary; every number's key carries its unit.

        ``units="us"`` converts (m -> ft, m/km -> in/mi) by key suffix.
        Continuous-IRI series are large; included only on request.

        Parameters
        ----------
        units : {"si", "us"}
            Output units: SI (m, m/km, mm) or US customary (ft, in/mi, in),
            converted by key suffix.
        include_continuous : bool
            Also write the continuous-IRI series of every channel.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        if units not in ("si", "us"):
            raise InputError(f"units={units!r}: expected 'si' or 'us'")
        out: dict[str, Any] = {
            "source": self.source,
            "spacing_m": self.spacing,
            "start_m": self.start,
            "length_m": self.length,
            "segment_length_m": self.segment_length,
            "channels": {k: v.to_dict() for k, v in self.channels.items()},
            "wheel_paths": self.wheel_paths,
            "mri_m_per_km": _num(self.mri),
            "hri_m_per_km": _num(self.hri),
            "segments": [{"channel": s.channel, **row} for s in self.segments.values()
                         for row in s.to_dict()["segments"]],
            "localized_roughness": {k: v.to_dict() for k, v in self.spots.items()},
            "psi": {k: v.to_dict() for k, v in self.psi.items()},
            "notes": list(self.notes),
            "warnings": [w.to_dict() for w in self.warnings],
            "header_iri": [dict(h) for h in self.header_iri],
            "assumptions": [a.to_dict() for a in self.assumptions],
        }
        if include_continuous:
            out["continuous"] = {k: v.to_dict() for k, v in self.continuous.items()}
        return to_us(out) if units == "us" else out

    def segments_frame(self) -> Any:
        """All segment tables stacked (long form, ``channel`` column).

        Returns
        -------
        pandas.DataFrame
            Long-form table, one row per segment and channel.
        """
        import pandas as pd

        from .segments import segments_table

        segs = list(self.segments.values())
        return segments_table(segs) if segs else pd.DataFrame()

    def to_frame(self) -> Any:
        """The segments table with the source file as a column, and the file's warnings.

        ``warnings`` holds ``code[channel]; ...`` of the whole file on every row
        (empty when there are none), ``notes`` the codes of what the reader assumed
        (``unit_assumed; delimiter_inferred``); the full entries are in :meth:`to_dict`.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        from .quality import warnings_column

        frame = self.segments_frame()
        frame.insert(0, "source", self.source)
        frame["warnings"] = warnings_column(self.warnings)
        frame["notes"] = warnings_column(self.assumptions)
        return frame


def _mri_segments(a: SegmentIRI, b: SegmentIRI) -> SegmentIRI:
    valid = a.valid & b.valid
    reasons = [
        "" if v else "; ".join(f"{s.channel}: {s.reason[j]}" for s in (a, b) if not s.valid[j])
        for j, v in enumerate(valid)
    ]
    return SegmentIRI(
        channel="MRI",
        segment_length=a.segment_length,
        start=a.start,
        end=a.end,
        length=a.length,
        partial=a.partial,
        n_intervals=a.n_intervals,
        iri=np.where(valid, 0.5 * (a.iri + b.iri), np.nan),
        valid=valid,
        reason=reasons,
        n_filled=a.n_filled + b.n_filled,
    )


def roughness_report(
    profile: Any,
    *,
    segment_length: float = 100.0,
    channels: list[str] | None = None,
    left: str | None = None,
    right: str | None = None,
    fill: str | None = None,
    continuous_window: float | None = CONTINUOUS_WINDOW,
    threshold: float | None = None,
    psi: bool = True,
    psi_speed: float = PSI_SPEED,
    psi_vehicle: str | QuarterCar = PSI_VEHICLE,
    vehicle: str | QuarterCar = "golden-car",
    quality: bool = True,
) -> RoughnessReport:
    """Roughness report of a :class:`~jointride.profile.Profile`.

    Parameters
    ----------
    profile : Profile
    segment_length : float
        Fixed-interval segment length, e.g. 100 m or 0.1 mi (160.9344 m). [m]
    channels : list of str, optional
        Channels analysed; default all.
    left, right : str, optional
        Wheel-path channels for MRI/HRI; default by name, else the first two
        analysed channels (see :func:`wheel_paths`).
    fill : {None, "linear"}
        Explicit dropout fill; default none (dropouts make segments invalid).
    continuous_window : float or None
        Continuous-IRI window, default 7.62 m (25 ft); None to skip. [m]
    threshold : float, optional
        Localized-roughness threshold on the continuous IRI. [m/km]
    psi : bool
        Compute PSI from jerk (needs :mod:`jointride.model.indices`).
    psi_speed : float
        Speed of the jerk simulation, default 80 km/h. [m/s]
    psi_vehicle : str or QuarterCar
        Vehicle of the jerk simulation, default the Golden Car (as ``indices.SIGMA_J0``).
    vehicle : str or QuarterCar
        IRI vehicle; the Golden Car unless you know why not.
    quality : bool
        Run the data-quality checks (:func:`jointride.profiles.quality.quality_report`)
        and compare header IRI values; default True.

    Returns
    -------
    RoughnessReport
        Channel IRI over the valid length with its coverage, MRI, HRI,
        segments, continuous IRI, PSI, notes and data-quality warnings.
    """
    names = list(profile.channels) if channels is None else list(channels)
    if not names:
        raise InputError("channels=[]: expected at least one channel")
    dx = float(profile.spacing)
    start = float(profile.start)
    seg_len = _check_length(segment_length, "segment_length", dx)
    data: dict[str, NDArray] = {
        name: np.asarray(profile.channel(name), dtype=float) for name in names
    }
    notes: list[str] = []
    wp_note: Any = None
    per: dict[str, ChannelIRI] = {}
    segs: dict[str, SegmentIRI] = {}
    cont: dict[str, ContinuousIRI] = {}
    spots: dict[str, RoughSpots] = {}
    psis: dict[str, JerkPSI] = {}
    rates: dict[str, NDArray] = {}  # |z1 - z3| per channel, from the continuous IRI [m/m]

    def analyse(name: str, y: NDArray) -> None:
        segs[name] = seg = segment_iri(
            y, dx, seg_len, start=start, channel=name, fill=fill, vehicle=vehicle
        )
        if seg.valid.all() and np.isfinite(y).all():
            # no dropouts: the whole-channel IRI is the interval-weighted mean of the
            # segments (the same filter run), which saves a second pass over the data
            n = seg.n_intervals
            value = float(np.sum(seg.iri * n) / np.sum(n))
            per[name] = ChannelIRI(channel=name, iri=value, valid=True, reason="",
                                   iri_excluding_dropouts=value, length=(len(y) - 1) * dx,
                                   n_dropout=0, n_filled=0, spacing=dx)
        else:
            per[name] = channel_iri(y, dx, channel=name, fill=fill, vehicle=vehicle)
        if continuous_window is not None:
            try:
                cont[name], rates[name] = _continuous_and_rates(
                    y, dx, continuous_window, start, name, fill, vehicle)
            except InputError as exc:
                notes.append(f"{name}: continuous IRI skipped: {exc}")
            else:
                if threshold is not None:
                    spots[name] = localized_roughness(cont[name], threshold)

    for name in names:
        analyse(name, data[name])

    wp = wheel_paths(names, left, right) if len(names) >= 2 or left or right else None
    mri = hri = math.nan
    wp_dict = None
    if wp is not None:
        lname, rname, rule = wp
        wp_dict = {"left": lname, "right": rname, "rule": rule}
        if rule == "first-two":
            from .quality import QualityWarning

            wp_note = QualityWarning(
                "wheel_paths_by_position", f"wheel paths not recognised by name; using the "
                f"first two channels ({lname!r} as left, {rname!r} as right)", None,
                details={"field": "wheel_paths", "value": [lname, rname]})
            notes.append(wp_note.message)
        mri = 0.5 * (per[lname].iri + per[rname].iri)
        segs["MRI"] = _mri_segments(segs[lname], segs[rname])
        yl, _ = fill_dropouts(data[lname], fill)
        yr, _ = fill_dropouts(data[rname], fill)
        half = np.add(yl, yr)
        half *= 0.5  # 0.5 * (yl + yr), one array
        hri_res = channel_iri(half, dx, channel="HRI", vehicle=vehicle)
        hri = hri_res.iri
        segs["HRI"] = segment_iri(half, dx, seg_len, start=start, channel="HRI", vehicle=vehicle)
        if continuous_window is not None:
            try:
                # the wheel paths' own rates (the same filled profiles), when computed above
                yl_rates = rates[lname] if lname in rates else abs_rates(yl, dx, vehicle)
                yr_rates = rates[rname] if rname in rates else abs_rates(yr, dx, vehicle)
                mean_rates = np.add(yl_rates, yr_rates)
                mean_rates *= 0.5  # 0.5 * (left + right), one array
                cont["MRI"] = _continuous_from_rates(
                    mean_rates, dx, continuous_window, start, "MRI"
                )
            except InputError as exc:
                notes.append(f"MRI: continuous IRI skipped: {exc}")
            else:
                if threshold is not None:
                    spots["MRI"] = localized_roughness(cont["MRI"], threshold)

    if psi:
        try:
            for name in names:
                psis[name] = jerk_psi(
                    data[name], dx, channel=name, speed=psi_speed, vehicle=psi_vehicle, fill=fill
                )
        except ImportError as exc:  # indices not available yet
            notes.append(f"PSI skipped: {exc}")
    qual = None
    if quality:
        from .quality import quality_report

        qual = quality_report(profile, iri=per, channels=names)
    from .quality import reading_notes

    assumed = (reading_notes(profile) if qual is None else qual.notes) + (
        [wp_note] if wp_note is not None else [])
    # what the reader assumed comes first among the notes
    notes = [a.message for a in assumed if a is not wp_note] + notes
    return RoughnessReport(
        source=str(getattr(profile, "source", "")),
        spacing=dx,
        length=float(profile.length),
        segment_length=seg_len,
        channels=per,
        wheel_paths=wp_dict,
        mri=mri,
        hri=hri,
        segments=segs,
        continuous=cont,
        spots=spots,
        psi=psis,
        notes=notes,
        start=start,
        warnings=[] if qual is None else qual.warnings,
        header_iri=[] if qual is None else qual.header_iri,
        assumptions=assumed,
    )
