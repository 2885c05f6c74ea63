"""Per-file jobs of ``jointride iri`` and ``jointride faults``: read, report, render.

A job is a picklable dataclass called with a path in a worker process
(:func:`jointride.batch.process_files`); it returns a :class:`jointride.batch.FileOutput`
with the file's ``--json`` record, its tables (``segments``; ``joints``, ``sections``),
its text and its plots.  The command line builds the jobs from its options and the web
app from a request (:func:`record_job`); neither front end is imported here.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import InputError
from .profiles.records import resample_note, verdict
from .units import UNITS, us_key

#: Distance and IRI unit and factor of the text reports, from the one suffix table.
_US_UNITS = {"si": ("m", "m/km", 1.0, 1.0),
             "us": ("ft", "in/mi", us_key("x_m")[1], us_key("x_m_per_km")[1])}



def _select(profile: Any, channels: tuple[str, ...]) -> list[str]:

    if not channels:
        return list(profile.channels)
    for name in channels:
        if name not in profile.channels:
            raise InputError(
                f"--channel={name!r}: not in {profile.source or 'file'}; "
                f"channels are {', '.join(profile.channels)}"
            )
    return list(channels)



def _fmt(value: float | None, unit: str, digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return f"n/a {unit}".rstrip()
    return f"{value:.{digits}f} {unit}".rstrip()



def _stem(path: str, used: set[str]) -> str:
    stem = Path(path).stem or "profile"
    name, i = stem, 1
    while name in used:
        i += 1
        name = f"{stem}-{i}"
    used.add(name)
    return name



#: Segment rows printed in text mode before the table is cut (use --csv for all of them).
MAX_SEGMENT_ROWS = 40



def _segment_rows(rep: Any, lf: float, lu: str, iff: float, iu: str) -> list[str]:
    """A segment table, one row per segment, one IRI column per channel (and MRI, HRI)."""
    names = list(rep.segments)
    if not names:
        return []
    first = rep.segments[names[0]]
    head = f"    {'from [' + lu + ']':>12} {'to [' + lu + ']':>12}" + "".join(
        f" {name + ' [' + iu + ']':>16}" for name in names)
    rows = [head]
    for j in range(min(len(first), MAX_SEGMENT_ROWS)):
        values = [rep.segments[n].iri[j] * iff if rep.segments[n].valid[j] else float("nan")
                  for n in names]
        cells = "".join(f" {v:>16.3f}" for v in values)
        flag = "  (partial)" if first.partial[j] else ""
        rows.append(f"    {first.start[j] * lf:>12.2f} {first.end[j] * lf:>12.2f}{cells}{flag}")
    if len(first) > MAX_SEGMENT_ROWS:
        rows.append(f"    ... {len(first) - MAX_SEGMENT_ROWS} more segments (--csv for all)")
    return rows



def _iri_text(path: str, rep: Any, units: str) -> list[str]:
    lu, iu, lf, iff = _US_UNITS[units]
    lines = [
        f"{path}: length {rep.length * lf:.2f} {lu}, sample interval "
        f"{rep.spacing * lf:.4g} {lu}, {len(rep.channels)} channel(s)"
    ]
    for name, ch in rep.channels.items():
        extra = "" if ch.valid else f"  [invalid: {ch.reason}]"
        if ch.valid and ch.coverage < 1.0:
            extra = (f"  (valid length: {ch.coverage:.1%} of the intervals, filter restarted "
                     "after each dropout)")
        lines.append(f"  IRI {name}: {_fmt(ch.iri * iff, iu)}{extra}")
    if rep.wheel_paths:
        wp = rep.wheel_paths
        lines.append(
            f"  MRI ({wp['left']}, {wp['right']}; by {wp['rule']}): {_fmt(rep.mri * iff, iu)}"
        )
        lines.append(f"  HRI: {_fmt(rep.hri * iff, iu)}")
    for name, seg in rep.segments.items():
        n_bad = int((~seg.valid).sum())
        tail = ""
        if len(seg) and seg.partial[-1]:
            tail = f", last segment partial ({seg.length[-1] * lf:.2f} {lu})"
        lines.append(
            f"  segments {name}: {len(seg)} x {seg.segment_length * lf:.4g} {lu}, "
            f"{n_bad} invalid{tail}"
        )
    lines.extend(_segment_rows(rep, lf, lu, iff, iu))
    for name, sp in rep.spots.items():
        lines.append(
            f"  localized roughness {name} (> {sp.threshold * iff:.3g} {iu}, window "
            f"{sp.window * lf:.3g} {lu}): {len(sp)} spot(s), {sp.total_length * lf:.2f} {lu}"
        )
    us = units == "us"
    jerk_u, jerk_f = ("ft/s^3", 1.0 / UNITS["length"]["ft"]) if us else ("m/s^3", 1.0)
    speed_u, speed_f = ("mph", 1.0 / UNITS["speed"]["mph"]) if us else ("km/h", 3.6)
    for name, p in rep.psi.items():
        if p.valid:
            lines.append(
                f"  PSI {name}: {p.psi:.2f} (0-5 scale; sigma_J {p.sigma_j * jerk_f:.4g} "
                f"{jerk_u} at {p.speed * speed_f:.0f} {speed_u}, {p.vehicle})"
            )
        else:
            lines.append(f"  PSI {name}: n/a [{p.reason}]")
    for h in getattr(rep, "header_iri", []):
        if h.get("header_iri_m_per_km") is not None:
            lines.append(
                f"  header {h['keyword']} ({h['channel']}): {h['header_value']:g} "
                f"{h['header_unit']} ({h['unit_source']}) = "
                f"{_fmt(h['header_iri_m_per_km'] * iff, iu)}, computed "
                f"{_fmt(h['computed_iri_m_per_km'] * iff, iu)}")
    lines.extend(f"  note: {n}" for n in rep.notes)
    lines.extend(f"  warning: {w.message}" for w in getattr(rep, "warnings", []))
    return lines



def _layout_note_lines(profile: Any) -> list[str]:
    """The stderr notes on how a text file's layout was read when inferred or resampled."""
    lines = []
    inferred = profile.metadata.get("distance_column_inferred")
    if inferred:
        lines.append(f"jointride: {profile.source}: distance column {inferred}")
    res = profile.metadata.get("resampled")
    if isinstance(res, dict):
        lines.append(f"jointride: {profile.source}: {resample_note(res)}")
    return lines




def _unit_note_lines(profile: Any) -> list[str]:
    """The stderr notes: units assumed (a wrong unit scales IRI 25-1000x), layout inferred."""
    lines = _layout_note_lines(profile)
    assumed = profile.metadata.get("units_assumed") or []
    if assumed:
        lines.append(f"jointride: {profile.source}: {' and '.join(assumed)} unit not given in "
                     "the file or its column names; assumed m (use --elevation-unit/"
                     "--distance-unit)")
    return lines



#: Options of :func:`file_options` passed to the reader through the click context.
_LAYOUT_OPTIONS = ("spacing", "distance_column", "columns", "delimiter", "resample")




def _read(path: str, cwd: str | None, file_units: Any, check: Any, reader: Any) -> Any:
    """Read ``path`` (relative to ``cwd`` when given: a cluster worker's own working
    directory is not the caller's), reporting it under the name the user gave."""
    full = path if cwd is None or os.path.isabs(path) else os.path.join(cwd, path)
    check(full)
    profile = reader(full, **dict(file_units))
    if profile.source == full:
        profile.source = path
    return profile



def _open_job_file(job: Any, path: str) -> tuple[Any, Any, list[str]]:
    """The start of every file job: the profile, its output and the channels selected.

    The output is a :class:`jointride.batch.FileOutput` holding the unit notes.
    """
    from .batch import FileOutput, check_input_file
    from .export.collect import survey_header
    from .io import read_profile

    profile = _read(path, job.cwd, job.file_units, check_input_file, read_profile)
    if path in dict(getattr(job, "shown", ())):  # the web app's uploads: the user's name
        profile.source = dict(job.shown)[path]
    out = FileOutput(notes=_unit_note_lines(profile), survey=survey_header(profile.metadata))
    return profile, out, _select(profile, job.channels)



def _iri_fields(segment_length: float | None, units: str, channels: tuple[str, ...], fill: str,
                continuous_window: float, threshold: float | None, with_psi: bool,
                psi_speed: float) -> dict[str, Any]:
    """The :class:`IriJob` fields of the ``iri`` options (segment length by units)."""
    from .profiles.segments import SEGMENT_LENGTH_US

    seg_len = (
        segment_length
        if segment_length is not None
        else (100.0 if units == "si" else SEGMENT_LENGTH_US)
    )
    return {"segment_length": seg_len, "channels": tuple(channels),
            "fill": None if fill == "none" else fill, "continuous_window": continuous_window,
            "threshold": threshold, "psi": with_psi, "psi_speed": psi_speed}



def record_job(command: str, params: dict[str, Any], cwd: str | None = None,
               tables: bool = False) -> Any:
    """The per-file job of ``iri`` or ``faults`` that builds only the ``--json`` record.

    What the command runs on each file with ``--json``, from its options by parameter
    name (SI values, as the command line parses them); the web API runs it on uploads.

    Parameters
    ----------
    command : {"iri", "faults"}
        The command.
    params : dict
        Its parsed options (the output and batch options are not used).
    cwd : str, optional
        Directory that relative file paths are read from.
    tables : bool
        Also build the ``--csv`` tables (``segments``; ``joints``, ``sections``).

    Returns
    -------
    IriJob or FaultsJob
        Called with a path, returns a :class:`jointride.batch.FileOutput` whose
        ``record`` is the file's entry in the command's ``--json`` ``files`` list.

    Examples
    --------
    >>> p = {"elevation_unit": None, "distance_unit": None, "units": "si",
    ...      "segment_length": 50.0, "channels": (), "fill": "none",
    ...      "continuous_window": 7.62, "threshold": None, "with_psi": False,
    ...      "psi_speed": 22.2}
    >>> record_job("iri", p).segment_length
    50.0
    """
    p = params
    layout = {k: p.get(k) for k in _LAYOUT_OPTIONS}
    units = tuple(file_units(p["elevation_unit"], p["distance_unit"], layout).items())
    common = {"file_units": units, "units": p["units"], "plot": False, "text": "none",
              "record": True, "tables": tables, "cwd": cwd}
    if command == "iri":
        return IriJob(**common, **_iri_fields(
            p["segment_length"], p["units"], p["channels"], p["fill"], p["continuous_window"],
            p["threshold"], p["with_psi"], p["psi_speed"]))
    if command == "faults":
        return FaultsJob(**common, slab_length=p["slab_length"], channels=tuple(p["channels"]),
                         model=p["model"], contact_length=p["contact_length"],
                         section_length=p["section_length"], assume_jointed=p["assume_jointed"],
                         pattern=p.get("pattern"), cracks=p.get("cracks", True),
                         section_cracks=p.get("section_cracks", True), pair=p.get("pair", True))
    raise InputError(f"command={command!r}: expected 'iri' or 'faults'")



@dataclass(frozen=True)
class IriJob:
    """One file of ``jointride iri``: read, report, render; picklable for worker processes.

    Attributes
    ----------
    file_units : tuple of (str, str)
        ``elevation_unit``/``distance_unit`` overrides for the reader.
    segment_length, continuous_window : float  [m]
    channels : tuple of str
        Channels to analyse (empty: all).
    fill : str or None
    threshold : float or None  [m/km]
    psi : bool
    psi_speed : float  [m/s]
    units : {"si", "us"}
    plot : bool
        Render the PNGs (written by the driver).
    text : {"full", "compact", "none"}
    record, tables : bool
        Build the JSON record; build the segments table.
    """

    file_units: tuple[tuple[str, str], ...]
    segment_length: float
    channels: tuple[str, ...]
    fill: str | None
    continuous_window: float
    threshold: float | None
    psi: bool
    psi_speed: float
    units: str
    plot: bool
    text: str
    record: bool
    tables: bool
    cwd: str | None = None
    pdf: bool = False
    #: (path, name) pairs: the name records and reports give a path (the web app's uploads).
    shown: tuple[tuple[str, str], ...] = ()

    @property
    def preload(self) -> tuple[str, ...]:
        """Modules worth importing once in a pool's fork server for this job: this module
        (above :mod:`jointride.batch`, which may not import it), and pandas when it builds
        tables (:func:`jointride.batch.backends.job_preload`)."""
        return (__name__, "pandas") if self.tables else (__name__,)

    def __call__(self, path: str) -> Any:
        """Process one file; returns a :class:`jointride.batch.FileOutput`."""
        from .batch.results import _type_name
        from .profiles.reports import roughness_report
        from .units import to_us

        profile, out, names = _open_job_file(self, path)
        rep = roughness_report(
            profile,
            segment_length=self.segment_length,
            channels=names,
            fill=self.fill,
            continuous_window=self.continuous_window,
            threshold=self.threshold,
            psi=self.psi,
            psi_speed=self.psi_speed,
        )
        if not rep.source:
            rep.source = path
        out.n_samples = int(profile.elevation.shape[0]) * len(names)
        if self.text == "full":
            out.text = _iri_text(path, rep, self.units)
        elif self.text == "compact":
            out.compact = _iri_compact(path, rep, self.units)
        if self.record:
            out.record = rep.to_dict(units=self.units)
        if self.tables:
            frame = rep.to_frame()
            out.tables["segments"] = to_us(frame) if self.units == "us" else frame
        if self.plot:
            try:
                out.files = _iri_plots(profile, rep, self.units, self.threshold)
            except Exception as exc:  # e.g. a channel name matplotlib cannot typeset
                out.output_errors.append(f"plot: {_type_name(exc)}: {exc}")
        if self.pdf:
            try:
                from .export.pdf import iri_pdf

                out.reports["pdf"] = iri_pdf(profile, rep, units=self.units,
                                             threshold=self.threshold)
            except Exception as exc:  # as for the plots: the results still print
                out.output_errors.append(f"pdf: {_type_name(exc)}: {exc}")
        return out



def _iri_compact(path: str, rep: Any, units: str) -> str:
    """One line per file: length, IRI per channel, MRI, segments (tables in --csv/--parquet)."""
    lu, iu, lf, iff = _US_UNITS[units]
    parts = [f"{path}: length {rep.length * lf:.2f} {lu}"]
    parts += [f"IRI {name}: {_fmt(ch.iri * iff, iu)}" for name, ch in rep.channels.items()]
    if rep.wheel_paths:
        parts.append(f"MRI: {_fmt(rep.mri * iff, iu)}")
    n_seg = max((len(seg) for seg in rep.segments.values()), default=0)
    parts.append(f"{n_seg} segments")
    return ", ".join(parts)



def _iri_plots(
    profile: Any, rep: Any, units: str, threshold: float | None
) -> dict[str, bytes]:
    from .plotting.measured import plot_continuous, plot_profile, plot_segments, png_bytes

    names = list(rep.channels)
    out: dict[str, bytes] = {}
    ax = plot_profile(
        profile.distance,
        profile.elevation[:, [profile.channels.index(n) for n in names]],
        labels=names,
        units=units,
    )
    out["profile"] = png_bytes(ax.figure)
    ax = plot_segments([s for k, s in rep.segments.items() if k != "HRI"], units=units)
    out["segments"] = png_bytes(ax.figure)
    if rep.continuous:
        ax = plot_continuous(
            rep.continuous, threshold=threshold, spots=rep.spots or None, units=units
        )
        out["continuous"] = png_bytes(ax.figure)
    return out




def _model_text(m: dict[str, Any], units: str) -> list[str]:
    if "iri_measured_m_per_km" not in m and "iri_measured_in_per_mi" not in m:
        return [f"    model: {m.get('note', '')}"]
    u = "in/mi" if units == "us" else "m/km"
    k = "_in_per_mi" if units == "us" else "_m_per_km"
    return [
        f"    IRI measured {_fmt(m.get('iri_measured' + k), u, 2)}, explained by the faults "
        f"{_fmt(m.get('iri_joints' + k), u, 2)} "
        f"(Eq. 15: {_fmt(m.get('iri_joints_rule' + k), u, 2)})",
        f"    after smoothing the joints (best estimate: measured steps removed): IRI "
        f"{_fmt(m.get('iri_smoothed_direct' + k), u, 2)}, PSI "
        f"{_fmt(m.get('psi_measured'), '', 2)} -> {_fmt(m.get('psi_smoothed_direct'), '', 2)}",
        f"      (paper's Eqs. 17-18: IRI {_fmt(m.get('iri_smoothed' + k), u, 2)}, biased high; "
        f"exact inverse {_fmt(m.get('iri_smoothed_folded' + k), u, 2)}; PSI via jerk "
        f"{_fmt(m.get('psi_smoothed'), '', 2)})",
    ] + ([f"    note: {m['note']}"] if m.get("note") else [])



#: The slab length in the detector's jointed-or-not sentence, which it words in metres.


def _layout_text(d: dict[str, Any], units: str) -> list[str]:
    """The layout found, how the joints were found, and the skew, in words and ``units``."""
    lines = []
    lay = d.get("layout") or {}
    u = "ft" if units == "us" else "m"
    for sec in lay.get("sections") or []:
        a, b = sec.get(f"start_{u}"), sec.get(f"end_{u}")
        if a is not None and b is not None:
            lines.append(f"    layout {a:.1f}-{b:.1f} {u}: {sec.get('description', '')}")
    if not lay.get("sections") and lay.get("description"):
        lines.append(f"    layout: {lay['description']}")
    n = {k: int(d.get(f"n_{k}", 0) or 0) for k in ("detected", "predicted", "paired", "crack")}
    if any(n.values()):
        lines.append(f"    {n['detected']} joints detected, {n['paired']} from the other wheel "
                     f"path, {n['predicted']} predicted by the layout (step too small to "
                     f"detect, measured there), {n['crack']} faulted cracks")
    pr = d.get("pairing") or {}
    if pr and not pr.get("paired", True):
        lines.append(f"    wheel paths {pr.get('reason', 'not paired')}")
    skew = pr.get(f"skew_offset_{u}")
    if skew is not None:
        lines.append(f"    skew: {pr.get('other_wheel_path', 'the other path')} meets each joint "
                     f"{skew:+.2f} {u} from here ({pr.get('n_paired', 0)} joints paired)")
    return lines


def _fault_text(path: str, per: dict[str, dict[str, Any]], units: str) -> list[str]:
    lines = [f"{path}:"]
    for name, d in per.items():
        if "error" in d:
            lines.append(f"  {name}: not surveyed: {d['error']}")
            continue
        if units == "us":
            slab = d.get("slab_length_ft")
            lines.append(
                f"  {name}: {d['n_joints']} joints ({d['n_measured']} measured), slab length "
                f"{_fmt(slab, 'ft', 2)}, mean |fault| {_fmt(d.get('mean_abs_fault_in'), 'in', 3)},"
                f" P90 |fault| {_fmt(d.get('p90_abs_fault_in'), 'in', 3)}"
            )
        else:
            lines.append(
                f"  {name}: {d['n_joints']} joints ({d['n_measured']} measured), slab length "
                f"{_fmt(d.get('slab_length_m'), 'm', 2)}, mean |fault| "
                f"{_fmt(d.get('mean_abs_fault_mm'), 'mm', 2)}, P90 |fault| "
                f"{_fmt(d.get('p90_abs_fault_mm'), 'mm', 2)}"
            )
        ev = d.get("joint_evidence") or {}
        if ev.get("reason"):
            lines.append(f"    {verdict(ev, units)}")
        lines.extend(_layout_text(d, units))
        src = d.get("slab_length_source", "")
        if src.startswith("given"):
            lines.append("    (slab length as given by --slab-length, used as a detection hint)")
        from .profiles.faults import FAULT_THRESHOLDS_MM

        inch = us_key("x_mm")[1]
        counts = ", ".join(
            f"{d.get(f'n_faults_over_{mm:g}mm', 0)} over {mm * inch:.2f} in ({mm:g} mm)"
            if units == "us" else f"{d.get(f'n_faults_over_{mm:g}mm', 0)} over {mm:g} mm "
            f"({mm * inch:.2f} in)" for mm in FAULT_THRESHOLDS_MM)
        lines.append(f"    joints with |fault| {counts}")
        if "model" in d:
            lines.extend(_model_text(d["model"], units))
    return lines




def _section_text(sec: dict[str, Any], units: str) -> list[str]:
    """Compact section table: extent, joints, faults, IRI and the 23 CFR 490.313 ratings."""
    us = units == "us"
    lu, fu, iu = ("ft", "in", "in/mi") if us else ("m", "mm", "m/km")
    ln = "_ft" if us else "_m"
    fk = "_in" if us else "_mm"
    ik = "_in_per_mi" if us else "_m_per_km"
    length = sec.get("section_length" + ln)
    rows = sec.get("sections", [])
    lines = [f"  sections of {_fmt(length, lu, 2)} (ratings: 23 CFR 490.313; faulting metric "
             "= mean |fault| to 0.01 in, 490.311(b)(4)(iii)):"]
    names = [c["channel"] for c in rows[0]["iri_by_channel"]] if rows else []
    head = (f"    {'from [' + lu + ']':>11} {'to [' + lu + ']':>11} {'joints':>6} "
            f"{'|f| [' + fu + ']':>10} {'f [' + fu + ']':>10} {'rms [' + fu + ']':>10} "
            f"{'metric [' + fu + ']':>11} {'fault':>5}"
            + "".join(f" {n[:10] + ' [' + iu + ']':>17}" for n in names)
            + (f" {'MRI [' + iu + ']':>14}" if len(names) > 1 else "") + f" {'IRI':>5}")
    lines.append(head)
    digits = 3 if us else 2

    def cell(v: Any, width: int, d: int = digits) -> str:
        return f"{'n/a':>{width}}" if v is None else f"{v:>{width}.{d}f}"

    for r in rows[:MAX_SEGMENT_ROWS]:
        line = (f"    {r['start' + ln]:>11.2f} {r['end' + ln]:>11.2f} {r['n_joints']:>6d} "
                f"{cell(r.get('mean_abs_fault' + fk), 10)} {cell(r.get('mean_fault' + fk), 10)} "
                f"{cell(r.get('rms_fault' + fk), 10)} {cell(r.get('faulting_metric' + fk), 11)} "
                f"{r['faulting_rating'] or 'n/a':>5}"
                + "".join(f" {cell(c.get('iri' + ik), 17)}" for c in r["iri_by_channel"])
                + (f" {cell(r.get('mri' + ik), 14)}" if len(names) > 1 else "")
                + f" {r['iri_rating'] or 'n/a':>5}" + ("  (short)" if r["partial"] else ""))
        lines.append(line)
    if len(rows) > MAX_SEGMENT_ROWS:
        lines.append(f"    ... {len(rows) - MAX_SEGMENT_ROWS} more sections (--json or --csv "
                     "for all)")
    return lines



@dataclass(frozen=True)
class FaultsJob:
    """One file of ``jointride faults``: read, survey, explain, render; picklable.

    Attributes
    ----------
    file_units : tuple of (str, str)
    slab_length : float or None  [m]
    channels : tuple of str
    model : bool
    contact_length : float or None  [m]
    units : {"si", "us"}
    plot : bool
    text : {"full", "compact", "none"}
    record, tables : bool
    section_length : float or None  [m]
        Also the 23 CFR 490 section table (:mod:`jointride.profiles.sections`).
    assume_jointed : bool
        List joints without first deciding whether the profile is jointed.
    pattern : tuple of float or None
        Repeating slab lengths when the layout is known. [m]
    cracks : bool
        Also measure faulted cracks between the joints.
    section_cracks : bool
        The section faulting averages cracks with the joints (else joints only).
    pair : bool
        Survey the two wheel paths together
        (:func:`jointride.profiles.faults.survey_wheel_paths`).
    """

    file_units: tuple[tuple[str, str], ...]
    slab_length: float | None
    channels: tuple[str, ...]
    model: bool
    contact_length: float | None
    units: str
    plot: bool
    text: str
    record: bool
    tables: bool
    section_length: float | None = None
    assume_jointed: bool = False
    pattern: tuple[float, ...] | None = None
    cracks: bool = True
    section_cracks: bool = True
    pair: bool = True
    cwd: str | None = None
    pdf: bool = False
    #: (path, name) pairs: the name records and reports give a path (the web app's uploads).
    shown: tuple[tuple[str, str], ...] = ()

    @property
    def preload(self) -> tuple[str, ...]:
        """Modules worth importing once in a pool's fork server for this job: this module
        (above :mod:`jointride.batch`, which may not import it), and pandas when it builds
        tables (:func:`jointride.batch.backends.job_preload`)."""
        return (__name__, "pandas") if self.tables else (__name__,)

    def __call__(self, path: str) -> Any:
        """Process one file; returns a :class:`jointride.batch.FileOutput`."""
        from .batch.results import _type_name
        from .profiles.records import faults_record

        profile, out, names = _open_job_file(self, path)
        path = dict(self.shown).get(path, path)  # from here on, the name to show
        rec = faults_record(profile, names, source=path, slab_length=self.slab_length,
                            model=self.model, contact_length=self.contact_length,
                            section_length=self.section_length,
                            assume_jointed=self.assume_jointed, pattern=self.pattern,
                            cracks=self.cracks, section_cracks=self.section_cracks,
                            pair=self.pair)
        if self.text != "none":
            out.notes += [f"jointride: {path}: warning: {w.message}"
                          for w in rec.quality.warnings]
        out.n_samples = int(profile.elevation.shape[0]) * len(names)
        if self.pdf:
            try:
                from .export.pdf import faults_pdf
                from .profiles.faults import FAULT_THRESHOLDS_MM
                from .units import MM_PER_M

                out.reports["pdf"] = faults_pdf(
                    profile, rec.record, units=self.units,
                    thresholds=[t / MM_PER_M for t in FAULT_THRESHOLDS_MM[:1]])
            except Exception as exc:  # as for the plots: the results still print
                out.output_errors.append(f"pdf: {_type_name(exc)}: {exc}")
        doc = rec.to_dict(self.units)
        if self.text == "full":
            out.text = _fault_text(path, doc["channels"], self.units)
            if "sections" in doc:
                out.text += _section_text(doc["sections"], self.units)
        elif self.text == "compact":
            out.compact = _fault_compact(path, doc["channels"], self.units)
        if self.record:
            out.record = doc
        if self.tables:
            out.tables["joints"] = rec.to_frame(self.units)
            if rec.sections is not None:
                out.tables["sections"] = rec.sections_frame(self.units)
        if self.plot:
            try:
                from .plotting.measured import plot_profile, png_bytes

                idx = [profile.channels.index(n) for n in names]
                ax = plot_profile(
                    profile.distance,
                    profile.elevation[:, idx],
                    labels=names,
                    joints=rec.joints[0] if rec.joints else None,
                    units=self.units,
                )
                out.files = {"joints": png_bytes(ax.figure)}
            except Exception as exc:  # e.g. a channel name matplotlib cannot typeset
                out.output_errors.append(f"plot: {_type_name(exc)}: {exc}")
        return out


def _fault_compact(path: str, per: dict[str, dict[str, Any]], units: str) -> str:
    """One line per file: joints and mean |fault| per channel (joints in --csv/--parquet)."""
    key, unit, digits = ("mean_abs_fault_in", "in", 3) if units == "us" else (
        "mean_abs_fault_mm", "mm", 2)
    parts = []
    for name, d in per.items():
        if "error" in d:
            parts.append(f"{name}: not surveyed")
        else:
            parts.append(f"{name}: {d['n_joints']} joints, mean |fault| "
                         f"{_fmt(d.get(key), unit, digits)}")
    return f"{path}: " + "; ".join(parts)



def file_units(elevation_unit: str | None, distance_unit: str | None,
               layout: dict[str, Any]) -> dict[str, Any]:
    """Keyword arguments of :func:`jointride.io.read_profile` from the file options.

    Parameters
    ----------
    elevation_unit, distance_unit : str or None
        The units the file's columns are in, when its header does not say.
    layout : dict
        The text-layout options (``spacing`` [m], ``distance_column``, ``columns``,
        ``delimiter``, ``resample``); None values are left out.

    Returns
    -------
    dict
    """
    out: dict[str, Any] = {}
    if elevation_unit:
        out["elevation_unit"] = elevation_unit
    if distance_unit:
        out["distance_unit"] = distance_unit
    layout = dict(layout)
    if layout.get("spacing") is not None:  # given in SI [m]; read_text wants distance_unit
        if distance_unit:
            from .io.units import length_factor

            layout["spacing"] = layout["spacing"] / length_factor(distance_unit)
        else:
            out["distance_unit"] = "m"
    out.update({k: v for k, v in layout.items() if v is not None})
    return out


__all__ = ["FaultsJob", "IriJob", "file_units", "record_job"]
