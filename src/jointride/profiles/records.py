"""The record of ``jointride faults`` for one profile, as a library function.

:func:`faults_record` runs what the command runs on each file: the quality checks
(:mod:`jointride.profiles.quality`), the joint detection and fault survey of each
channel (:func:`jointride.profiles.faults.fault_survey`), the joint model's reading
of it (:func:`jointride.profiles.survey.explain_faults`) and, with a section length,
the 23 CFR 490 section table (:mod:`jointride.profiles.sections`).  The result
has ``to_dict(units=...)`` (the file's entry in ``--json``), ``to_frame(units=...)``
(the joints table of ``--csv``) and ``sections_frame(units=...)``.

Examples
--------
>>> from jointride.io import read_profile
>>> from jointride.demo import example_profile_path
>>> rec = faults_record(read_profile(example_profile_path()), model=False)
>>> rec.to_dict()["channels"]["LWP"]["n_joints"] > 0
True
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError
from ..units import to_us

_VERDICT_SLAB = re.compile(r"slab length of [-+0-9.eE]+ m\b")


def resample_note(res: dict[str, Any]) -> str:
    """The sentence saying how an irregular profile was resampled (its metadata record).

    Parameters
    ----------
    res : dict
        ``profile.metadata["resampled"]``: ``n_stations``, ``mean_station_interval_m``,
        ``max_station_interval_m`` [m], ``n_samples``, ``spacing_m`` [m], ``method``.

    Returns
    -------
    str
    """
    return (f"resampled from {res['n_stations']} irregular stations (mean interval "
            f"{res['mean_station_interval_m']:.4g} m, largest {res['max_station_interval_m']:.4g}"
            f" m) to {res['n_samples']} samples at {res['spacing_m']:.4g} m by {res['method']}")


def verdict(ev: dict[str, Any], units: str) -> str:
    """The jointed-or-not sentence of a channel's evidence, its slab length in ``units``.

    ``ev`` is the evidence record already in the output units (``slab_length_tested_ft``
    with ``units="us"``, :func:`jointride.units.to_us`); the sentence's number is replaced
    by that field, so it is the record's value, not one parsed back from the text.

    Parameters
    ----------
    ev : dict
        A channel's ``joint_evidence`` record.
    units : {"si", "us"}
        Units of the record.

    Returns
    -------
    str
    """
    reason = str(ev["reason"])
    ft = ev.get("slab_length_tested_ft")
    if units == "us" and ft is not None:
        reason = _VERDICT_SLAB.sub(f"slab length of {ft:.2f} ft", reason)
    return reason


def _explain(y: Any, dx: float, survey: Any, name: str, contact: float | None,
             iri: float | None = None) -> dict[str, Any]:
    """The joint model's reading of a survey (:mod:`jointride.profiles.survey`), or why not.

    ``iri`` [m/km]: the channel's E1926 IRI when already computed.
    """
    from ..model.tire import DEFAULT_CONTACT_LENGTH
    from .survey import explain_faults

    try:
        ex = explain_faults(y, dx, survey, channel=name,
                            contact_length=DEFAULT_CONTACT_LENGTH if contact is None else contact,
                            iri_measured=iri)
    except InputError as exc:
        return {"note": str(exc)}
    return ex.to_dict()


def _sections(profile: Any, names: list[str], surveys: dict[str, Any],
              section_length: float, include_cracks: bool = True) -> Any:
    """Section faulting of the wheel paths among ``names`` (:mod:`jointride.profiles.sections`)."""
    from .channels import wheel_paths
    from .sections import section_faulting

    wp = wheel_paths(names)
    paths = [wp[0], wp[1]] if wp else names[:1]
    return section_faulting({n: profile.channel(n) for n in paths}, profile.spacing,
                            {n: surveys[n] for n in paths if n in surveys}, section_length,
                            start=profile.start, include_cracks=include_cracks)


@dataclass
class FaultsRecord:
    """The fault survey of one profile: its ``--json`` record and its tables.

    Attributes
    ----------
    record : dict
        SI record: ``source``, ``start_m`` [m], ``channels`` (per channel: the survey
        summary, ``model`` when explained, or ``error``), the quality keys,
        ``resampled`` and ``sections`` when present.
    surveys : dict
        :class:`jointride.profiles.faults.FaultSurvey` by channel.
    frames : list of pandas.DataFrame
        The joints of each surveyed channel (``source``, ``channel``, positions [m]).
    quality : QualityReport
        The quality checks (:func:`jointride.profiles.quality.quality_report`).
    sections : SectionTable or None
        The 23 CFR 490 sections, with a section length.
    joints : list of ndarray
        Joint positions of each surveyed channel. [m]
    """

    record: dict[str, Any]
    surveys: dict[str, Any]
    frames: list[Any]
    quality: Any
    sections: Any = None
    joints: list[Any] = field(default_factory=list)

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """The file's entry of ``jointride faults --json`` in SI or US customary units.

        Parameters
        ----------
        units : {"si", "us"}
            Unit system; with ``"us"`` the verdict sentences give the slab length in ft.

        Returns
        -------
        dict
        """
        if units != "us":
            return dict(self.record)
        doc = to_us(self.record)
        for d in doc["channels"].values():  # the verdict sentence's slab length too
            ev = d.get("joint_evidence") or {}
            if ev.get("reason"):
                ev["reason"] = verdict(ev, units)
        return doc

    def to_frame(self, units: str = "si") -> Any:
        """The joints table of ``--csv`` (all channels, with the quality warnings).

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values and column names.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        from .quality import warnings_column

        frame = pd.concat(self.frames, ignore_index=True)
        frame["warnings"] = warnings_column(self.quality.warnings)
        frame["notes"] = warnings_column(self.quality.notes)
        return to_us(frame) if units == "us" else frame

    def sections_frame(self, units: str = "si") -> Any:
        """The sections table of ``--csv`` (None without a section length).

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values and column names.

        Returns
        -------
        pandas.DataFrame or None
        """
        if self.sections is None:
            return None
        frame = self.sections.to_frame()
        frame.insert(0, "source", self.record["source"])
        return to_us(frame) if units == "us" else frame


def faults_record(profile: Any, channels: list[str] | None = None, *,
                  source: str | None = None, slab_length: float | None = None,
                  model: bool = True, contact_length: float | None = None,
                  section_length: float | None = None,
                  assume_jointed: bool = False, pattern: Any = None, cracks: bool = True,
                  section_cracks: bool = True, pair: bool = True) -> FaultsRecord:
    """Joints, faults (AASHTO R 36 sign), quality and sections of one profile.

    Parameters
    ----------
    profile : Profile
        The measured profile (:func:`jointride.io.read_profile`).
    channels : list of str, optional
        Channels to survey (default all).
    source : str, optional
        The name the record gives the profile (default ``profile.source``).
    slab_length : float, optional
        Known slab length [m]; else estimated per channel.
    model : bool
        Also the joint model's reading of each survey (:mod:`jointride.profiles.survey`).
    contact_length : float, optional
        Tire contact length of that reading. [m]
    section_length : float, optional
        Also the 23 CFR 490 section table (:mod:`jointride.profiles.sections`). [m]
    assume_jointed : bool
        List joints without first deciding whether the profile is jointed.
    pattern : sequence of float, optional
        Repeating slab lengths in order, when the layout is known. [m]
    cracks : bool
        Also measure faulted transverse cracks between the joints.
    section_cracks : bool
        The section faulting averages the faulted cracks with the joints (AASHTO R 36).
    pair : bool
        Survey the two wheel paths together
        (:func:`jointride.profiles.faults.survey_wheel_paths`: pairing, skew, the joints one
        path misses, cracks confirmed in both).

    Returns
    -------
    FaultsRecord

    Raises
    ------
    InputError
        When no channel could be surveyed (the message joins each channel's reason).
    """
    from .channels import wheel_paths
    from .faults import fault_survey, survey_wheel_paths
    from .quality import quality_report
    from .segments import channel_iri

    names = list(channels) if channels else list(profile.channels)
    path = profile.source if source is None else source
    # each channel's IRI once: the quality checks and the model explanation share it
    iris: dict[str, Any] = {}
    for name in names:
        try:
            iris[name] = channel_iri(profile.channel(name), profile.spacing, channel=name)
        except InputError:  # reported by the quality checks and the survey
            pass
    qual = quality_report(profile, channels=names, iri=iris)
    per: dict[str, dict[str, Any]] = {}
    frames = []
    joints = []
    surveys: dict[str, Any] = {}
    options = dict(slab_length=slab_length, assume_jointed=assume_jointed, pattern=pattern,
                   cracks=cracks)
    paired: dict[str, Any] = {}
    wp = wheel_paths(names)
    if pair and wp and not assume_jointed:
        try:  # the two wheel paths together: pairing, skew, the joints one path misses
            paired = survey_wheel_paths({n: profile.channel(n) for n in wp[:2]},
                                        profile.spacing, **options)
        except InputError:  # surveyed one at a time below, each error on its channel
            paired = {}
    for name in names:
        try:
            survey = paired.get(name) or fault_survey(profile.channel(name), profile.spacing,
                                                      **options)
        except InputError as exc:  # one unusable channel does not lose the others
            per[name] = {"channel": name, "error": f"channel {name!r}: {exc}"}
            continue
        per[name] = survey.summary(profile.start, name, slab_length is not None)
        surveys[name] = survey
        if model:
            ch_iri = iris.get(name)
            known = None if ch_iri is None or ch_iri.n_dropout or not ch_iri.valid else (
                float(ch_iri.iri))
            per[name]["model"] = _explain(profile.channel(name), profile.spacing, survey,
                                          name, contact_length, known)
        frame = survey.to_frame()
        frame["position_m"] = frame["position_m"] + profile.start
        frame = frame.drop(columns=[c for c in ("fault_m",) if c in frame.columns])
        frame.insert(0, "channel", name)
        frame.insert(0, "source", path)
        frames.append(frame)
        joints.append(survey.joints + profile.start)
    if not frames:
        raise InputError("; ".join(d["error"] for d in per.values()))
    doc: dict[str, Any] = {"source": path, "start_m": float(profile.start), "channels": per,
                           **qual.to_dict()}
    if isinstance(profile.metadata.get("resampled"), dict):
        doc["resampled"] = resample_note(profile.metadata["resampled"])
    sec = None
    if section_length is not None:
        sec = _sections(profile, names, surveys, section_length, section_cracks)
        doc["sections"] = sec.to_dict()
    return FaultsRecord(doc, surveys, frames, qual, sec, joints)


__all__ = ["FaultsRecord", "faults_record", "resample_note", "verdict"]
