"""Command-line commands ``jointride psd``, ``jointride straightedge``, ``jointride profilograph``.

Each takes one or more profile files (read by :func:`jointride.io.read_profile`)
with the options of the other file commands (:func:`jointride.cli.profiles.file_options`:
``--channel``, ``--json``, ``--csv``, ``--plot DIR``, ``--units si|us`` and the
file-layout options) and of the many-file driver
(:func:`jointride.cli.profiles.batch_options`: ``--workers``, ``--scheduler``,
``--parquet DIR``, ``--resume``, ``--quiet``).  Each file is one job (a
:class:`ChannelJob`: picklable, run in this process, in worker processes or on a
Dask cluster); a bad file is reported with its reason and the others go on (exit
status 1); a bad option value is refused with one line (exit status 2).
:func:`register` adds the three commands to a click group.

Every number carries its unit in its key (``gd0_m3``, ``deviation_mm``,
``profile_index_mm_per_km``) and each record has a ``units`` map; ``--units us``
reports ft, in, in/mi, cycles/ft and ft^3 (:func:`jointride.units.to_us`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import click

from ..batch import EXIT_STATUS_HELP
from ..checks import RANGES
from ..errors import InputError
from ..jobs import _open_job_file
from ..plotting.measured import png_bytes
from ..units import FT, MI, parse_quantity, to_us, units_map
from .options import Quantity
from .profiles import _positive_callback, _run_job, batch_options, file_options


def _finish(record: dict[str, Any], units: str) -> dict[str, Any]:
    record = {k: v for k, v in record.items() if k != "units"}
    if units == "us":
        record = to_us(record)
    record["units"] = units_map(record, units, nested=True)
    return record


@dataclass(frozen=True, kw_only=True)
class ChannelJob:
    """One file of a per-channel analysis command; picklable for worker processes.

    The subclasses (:class:`PsdJob`, :class:`StraightedgeJob`,
    :class:`ProfilographJob`, :class:`jointride.cli.runs.GrindJob`) name their
    dataset and define :meth:`analyse` (one channel), the text, the table and the
    plots; calling the job on a path reads the file, runs every selected channel and
    returns a :class:`jointride.batch.FileOutput` for the driver
    (:func:`jointride.cli.profiles._drive`).

    Attributes
    ----------
    file_units : tuple of (str, object)
        Reader overrides (units, CSV layout) for :func:`jointride.io.read_profile`.
    channels : tuple of str
        Channels to analyse (empty: all).
    units : {"si", "us"}
        Output units.
    plot : bool
        Render the PNGs (written by the driver).
    text : {"full", "compact", "none"}
        Text report of the file: all of it, one line, or none (JSON output).
    record, tables : bool
        Build the JSON record; build the table (a ``source`` column first).
    cwd : str or None
        Directory relative paths are read from (set for a cluster run).
    """

    file_units: tuple[tuple[str, Any], ...]
    channels: tuple[str, ...]
    units: str
    plot: bool
    text: str
    record: bool
    tables: bool
    cwd: str | None = None

    #: Name of the table (the Parquet dataset; unique among the commands).
    dataset: ClassVar[str] = ""
    #: ``report(record, units)``: the full text of a file's record (see :meth:`lines`).
    report: ClassVar[Any] = None

    def table_name(self) -> str:
        """The dataset name of this job's table (``--parquet DIR/<name>``).

        Returns
        -------
        str
        """
        return self.dataset

    def analyse(self, profile: Any, name: str) -> Any:
        """The analysis of one channel of ``profile`` (a result with ``summary()``).

        Parameters
        ----------
        profile : jointride.profile.Profile
            The file read.
        name : str
            The channel.

        Returns
        -------
        object
            The library's result for the channel.
        """
        raise NotImplementedError

    def document(self, path: str, results: list[Any]) -> dict[str, Any]:
        """The file's JSON record: ``source`` and each channel's summary in the output units.

        Parameters
        ----------
        path : str
            The file, as given.
        results : list
            :meth:`analyse` of each channel, in order.

        Returns
        -------
        dict
        """
        return {"source": path,
                "channels": {r.channel: _finish(r.summary(), self.units) for r in results}}

    def frame(self, path: str, results: list[Any]) -> Any:
        """The file's table rows in SI (``source`` first), or None for no rows.

        Parameters
        ----------
        path : str
            The input file.
        results : list
            The analyses of its channels (:meth:`analyse`).

        Returns
        -------
        pandas.DataFrame or None
        """
        import pandas as pd

        frames = []
        for res in results:
            frame = res.to_frame()
            frame.insert(0, "source", path)
            frames.append(frame)
        return pd.concat(frames, ignore_index=True) if frames else None

    def lines(self, doc: dict[str, Any]) -> list[str]:
        """The full text report of :meth:`document`'s record.

        Parameters
        ----------
        doc : dict
            The record.

        Returns
        -------
        list of str
        """
        return list(type(self).report(doc, self.units))

    def compact(self, doc: dict[str, Any]) -> str:
        """One line for the file (the text output when the tables go to files).

        Parameters
        ----------
        doc : dict
            The record.

        Returns
        -------
        str
        """
        raise NotImplementedError

    def plots(self, results: list[Any]) -> dict[str, bytes]:
        """PNGs by file-name suffix (written as ``<stem>_<suffix>.png`` by the driver).

        Parameters
        ----------
        results : list
            :meth:`analyse` of each channel.

        Returns
        -------
        dict of str to bytes
        """
        return {}

    def __call__(self, path: str) -> Any:
        """Process one file; returns a :class:`jointride.batch.FileOutput`."""
        from ..batch.results import _type_name

        profile, out, names = _open_job_file(self, path)
        results = [self.analyse(profile, name) for name in names]
        out.n_samples = int(profile.elevation.shape[0]) * len(names)
        doc = self.document(path, results)
        if self.text == "full":
            out.text = self.lines(doc)
        elif self.text == "compact":
            out.compact = self.compact(doc)
        if self.record:
            out.record = doc
        if self.tables:
            frame = self.frame(path, results)
            if frame is not None and len(frame):
                out.tables[self.table_name()] = to_us(frame) if self.units == "us" else frame
        if self.plot:
            try:
                out.files = self.plots(results)
            except Exception as exc:  # e.g. a channel name matplotlib cannot typeset
                out.output_errors.append(f"plot: {_type_name(exc)}: {exc}")
        return out


def _fmt(v: Any, unit: str, digits: int = 3) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g} {unit}".rstrip()


def _pi(v: Any, unit: str) -> str:
    """A Profile Index in fixed point: whole mm/km, in/mi to 0.1 (``PI 1710 mm/km``)."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.1f} {unit}" if unit == "in/mi" else f"{v:.0f} {unit}"


def _compact(doc: dict[str, Any], part: Any) -> str:
    """``source: channel: ...; channel: ...`` with ``part(record)`` for each channel."""
    return f"{doc['source']}: " + "; ".join(f"{name}: {part(c)}"
                                           for name, c in doc["channels"].items())


# --------------------------------------------------------------------------- psd


def _psd_text(d: dict[str, Any], units: str) -> list[str]:
    """The full text report of one file's record (:meth:`ChannelJob.lines`).

    Parameters
    ----------
    d : dict
        The file's record, in the output units.
    units : {"si", "us"}
        The output units.

    Returns
    -------
    list of str
    """
    lines = [f"{d['source']}:"]
    e_u, s_u = ("in", "in/mi") if units == "us" else ("mm", "m/km")
    e_k, s_k = ("_in", "_in_per_mi") if units == "us" else ("_mm", "_m_per_km")
    for name, c in d["channels"].items():
        lines.append(
            f"  {name}: ISO 8608 class {c['iso_class']}, Gd(n0) "
            + (f"{c['gd0_ft3'] * 1e6:.4g}e-6 ft^3 " if units == "us" else
               f"{c['gd0_m3'] * 1e6:.4g}e-6 m^3 ")
            + f"(n0 = 0.1 cycles/m), waviness w {c['waviness']:.2f}; IRI band "
            f"{c['iri_band_shortest_wavelength' + ('_ft' if units == 'us' else '_m')]:.3g}-"
            f"{c['iri_band_longest_wavelength' + ('_ft' if units == 'us' else '_m')]:.3g} "
            f"{'ft' if units == 'us' else 'm'}: RMS elevation "
            f"{_fmt(c['rms_elevation_iri_band' + e_k], e_u)}, RMS slope "
            f"{_fmt(c['rms_slope_iri_band' + s_k], s_u)}; Golden Car weighted slope RMS "
            f"{_fmt(c['iri_weighted_slope_rms' + s_k], s_u)}, IRI of a Gaussian profile with "
            f"this spectrum {_fmt(c['iri_spectral' + s_k], s_u)}")
        lines.extend(f"    note: {n}" for n in c["notes"])
    return lines


@dataclass(frozen=True, kw_only=True)
class PsdJob(ChannelJob):
    """One file of ``jointride psd`` (:func:`jointride.profiles.psd.profile_psd`).

    Attributes
    ----------
    segment_length : float or None
        Welch segment length [m] (None: the library's default).
    overlap : float
        Segment overlap, a fraction of a segment.
    """

    segment_length: float | None
    overlap: float

    dataset: ClassVar[str] = "spectra"
    report: ClassVar[Any] = staticmethod(_psd_text)

    def analyse(self, profile: Any, name: str) -> Any:
        """Welch PSD of one channel (see :class:`ChannelJob`)."""
        from ..profiles.psd import profile_psd

        return profile_psd(profile.channel(name), profile.spacing,
                           segment_length=self.segment_length, overlap=self.overlap,
                           channel=name)

    def compact(self, doc: dict[str, Any]) -> str:
        """One line (see :class:`ChannelJob`)."""
        s_u, s_k = ("in/mi", "_in_per_mi") if self.units == "us" else ("m/km", "_m_per_km")
        return _compact(doc, lambda c: f"ISO 8608 class {c['iso_class']}, waviness "
                        f"{c['waviness']:.2f}, IRI of the spectrum "
                        f"{_fmt(c['iri_spectral' + s_k], s_u)}")

    def plots(self, results: list[Any]) -> dict[str, bytes]:
        """Elevation and slope PSD, all channels on one plot each (see :class:`ChannelJob`)."""
        from ..plotting.analyses import plot_psd

        return {"psd": png_bytes(plot_psd(results).figure),
                "psd_slope": png_bytes(plot_psd(results, quantity="slope").figure)}


@click.command("psd", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@file_options(
    "Channel to analyse (repeatable) [default: all].",
    "Write the spectra (one row per wavenumber, channel and file) to this CSV file.",
    "Output units: si (m, mm, cycles/m, m^3) or us (ft, in, cycles/ft, ft^3).",
    "Write log-log PNGs of the elevation PSD (with the ISO 8608 classes) and slope PSD.",
)
@click.option("--segment-length", type=Quantity("length", limits=RANGES["segment_length"]),
              default=None, callback=_positive_callback,
              help="Welch segment length with unit, e.g. 200m [default: 200 m or half the "
              "profile, the shorter].")
@click.option("--overlap", type=click.FloatRange(0.0, 0.9), default=0.5, show_default=True,
              help="Welch segment overlap as a fraction of a segment.")
@batch_options
def psd_command(files: tuple[str, ...], segment_length: float | None, overlap: float,
                **shared: Any) -> None:
    """PSD of elevation and slope (Welch), ISO 8608 class, Gd(n0), waviness, IRI band of FILE...

    Hann window, linear detrend per segment, mean of the periodograms, one-sided;
    fit of Gd(n0) (n/n0)^-w over one-third-octave bands of 0.011-2.83 cycles/m.
    Files run in parallel (--workers) or on a Dask cluster (--scheduler); with
    --csv or --parquet the text output is one line per file.
    """
    _run_job(PsdJob, files, command="psd", datasets=(PsdJob.dataset,), **shared,
             segment_length=segment_length, overlap=overlap)


# --------------------------------------------------------------------------- straightedge


def _se_text(d: dict[str, Any], units: str) -> list[str]:
    """The full text report of one file's record (:meth:`ChannelJob.lines`).

    Parameters
    ----------
    d : dict
        The file's record, in the output units.
    units : {"si", "us"}
        The output units.

    Returns
    -------
    list of str
    """
    lu, du = ("ft", "in") if units == "us" else ("m", "mm")
    lk, dk = ("_ft", "_in") if units == "us" else ("_m", "_mm")
    lines = [f"{d['source']}:"]
    for name, c in d["channels"].items():
        thr = c.get("threshold" + dk)
        lines.append(
            f"  {name}: {_fmt(c['straightedge_length' + lk], lu, 4)} straightedge, largest "
            f"deviation {_fmt(c.get('max_deviation' + dk), du)} at "
            f"{_fmt(c.get('max_deviation_position' + lk), lu, 6)}"
            + ("" if thr is None else f"; {c['n_exceedances']} place(s) over "
               f"{_fmt(thr, du)}"))
        for ex in c["exceedances"][:40]:
            lines.append(f"    {ex['start' + lk]:.2f}-{ex['end' + lk]:.2f} {lu}: "
                         f"{ex['deviation' + dk]:.3g} {du} (gap at "
                         f"{ex['gap_position' + lk]:.2f} {lu})")
        if len(c["exceedances"]) > 40:
            lines.append(f"    ... {len(c['exceedances']) - 40} more (--json or --csv for all)")
        lines.extend(f"    note: {n}" for n in c["notes"])
    return lines


@dataclass(frozen=True, kw_only=True)
class StraightedgeJob(ChannelJob):
    """One file of ``jointride straightedge``
    (:func:`jointride.profiles.straightedge.rolling_straightedge`).

    Attributes
    ----------
    length : float
        Straightedge length [m].
    threshold : float or None
        Deviation listed above [m] (None: no list).
    step : float or None
        Distance between placements [m] (None: every sample).
    """

    length: float
    threshold: float | None
    step: float | None

    dataset: ClassVar[str] = "exceedances"
    report: ClassVar[Any] = staticmethod(_se_text)

    def analyse(self, profile: Any, name: str) -> Any:
        """The rolling straightedge on one channel (see :class:`ChannelJob`)."""
        from ..profiles.straightedge import rolling_straightedge

        return rolling_straightedge(profile.channel(name), profile.spacing, self.length,
                                    threshold=self.threshold, step=self.step,
                                    start=profile.start, channel=name)

    def frame(self, path: str, results: list[Any]) -> Any:
        """One row per place over the threshold (see :class:`ChannelJob`)."""
        import pandas as pd

        rows = [{"source": path, "channel": res.channel, **ex}
                for res in results for ex in res.exceedances]
        return pd.DataFrame(rows) if rows else None

    def compact(self, doc: dict[str, Any]) -> str:
        """One line (see :class:`ChannelJob`)."""
        du, dk = ("in", "_in") if self.units == "us" else ("mm", "_mm")
        return _compact(doc, lambda c: f"largest deviation "
                        f"{_fmt(c.get('max_deviation' + dk), du)}"
                        + ("" if c.get("threshold" + dk) is None else
                           f", {c['n_exceedances']} place(s) over the threshold"))

    def plots(self, results: list[Any]) -> dict[str, bytes]:
        """The deviation along each channel (see :class:`ChannelJob`)."""
        from ..plotting.analyses import plot_straightedge
        from ..plotting.measured import new_axes

        return {f"{res.channel}_straightedge":
                png_bytes(plot_straightedge(res, ax=new_axes(), units=self.units).figure)
                for res in results}


@click.command("straightedge", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@file_options(
    "Channel to analyse (repeatable) [default: all].",
    "Write the places over the threshold (all files) to this CSV file.",
    "Output units: si (m, mm) or us (ft, in).",
    "Write a PNG of the deviation along each profile into this directory.",
)
@click.option("--length", "se_length", type=Quantity("length"), default=None,
              callback=_positive_callback,
              help="Straightedge length with unit, e.g. 3m or 10ft [default: 3m, or 10ft with "
              "--units us].")
@click.option("--threshold", type=Quantity("length"), default=None,
              help="List the places where the deviation exceeds this, e.g. 3mm or 0.125in "
              "[default: none listed; specifications differ].")
@click.option("--step", type=Quantity("length"), default=None, callback=_positive_callback,
              help="Distance between placements [default: every sample, a rolling "
              "straightedge]; half the length for a hand straightedge moved by half its length.")
@batch_options
def straightedge_command(files: tuple[str, ...], se_length: float | None,
                         threshold: float | None, step: float | None, **shared: Any) -> None:
    """Rolling straightedge on FILE...: largest gap under it, resting on the high points.

    At each place the straightedge rests on the two highest points under it that
    hold it (the upper convex hull edge over its centre); the deviation is the
    largest gap between those supports (UFGS 02753 straightedge testing).
    Files run in parallel (--workers) or on a Dask cluster (--scheduler); with
    --csv or --parquet the text output is one line per file.
    """
    if threshold is not None and not (threshold >= 0 and math.isfinite(threshold)):
        raise click.BadParameter(f"{threshold!r} m: expected a deviation >= 0",
                                 param_hint="--threshold")
    length = se_length if se_length is not None else (
        3.0 if shared["units"] == "si" else 10 * FT)
    _run_job(StraightedgeJob, files, command="straightedge",
             datasets=(StraightedgeJob.dataset,), **shared, length=length,
             threshold=threshold, step=step)


# --------------------------------------------------------------------------- profilograph


def _offsets(ctx: Any, param: Any, value: Any) -> Any:
    if value is None:
        return None
    try:
        offs = tuple(parse_quantity(t.strip(), "length", "--support-offsets")
                     for t in value.split(",") if t.strip())
    except InputError as exc:
        raise click.BadParameter(str(exc), ctx=ctx, param=param) from None
    if len(offs) < 2 or not (min(offs) < 0 < max(offs)):
        raise click.BadParameter(f"{value!r}: expected two or more distances with unit, some "
                                 "behind (negative) and some ahead of the recording wheel",
                                 ctx=ctx, param=param)
    return offs


def _non_negative_length(ctx: Any, param: Any, value: Any) -> Any:
    if value is not None and not (value >= 0 and math.isfinite(value)):
        raise click.BadParameter(f"{value!r} m: expected a value >= 0", ctx=ctx, param=param)
    return value


def _pg_text(d: dict[str, Any], units: str) -> list[str]:
    """The full text report of one file's record (:meth:`ChannelJob.lines`).

    Parameters
    ----------
    d : dict
        The file's record, in the output units.
    units : {"si", "us"}
        The output units.

    Returns
    -------
    list of str
    """
    us = units == "us"
    lu, pu = ("ft", "in/mi") if us else ("m", "mm/km")
    lk, pk, bk = ("_ft", "_in_per_mi", "_in") if us else ("_m", "_mm_per_km", "_mm")
    lines = [f"{d['source']}:"]
    for name, c in d["channels"].items():
        lines.append(
            f"  {name}: Profile Index {_pi(c['profile_index' + pk], pu)} "
            f"(blanking band {_fmt(c['blanking_band' + bk], 'in' if us else 'mm')}, "
            f"trace {_fmt(c['trace_length' + lk], lu, 5)}), {c['n_bumps']} bump(s) over the "
            "template")
        for s in c["segments"][:40]:
            lines.append(f"    {s['start' + lk]:>10.2f}-{s['end' + lk]:<10.2f} {lu}: PI "
                         f"{_pi(s['profile_index' + pk], pu)}, {s['n_scallops']} scallop(s)")
        if len(c["segments"]) > 40:
            lines.append(f"    ... {len(c['segments']) - 40} more segments (--csv for all)")
        for b in c["bumps"][:40]:
            lines.append(f"    bump at {b['position' + lk]:.2f} {lu}: {b['bump' + bk]:.3g} "
                         f"{'in' if us else 'mm'}")
        lines.extend(f"    note: {n}" for n in c["notes"])
    return lines


@dataclass(frozen=True, kw_only=True)
class ProfilographJob(ChannelJob):
    """One file of ``jointride profilograph``
    (:func:`jointride.profiles.profilograph.profilograph`).

    Attributes
    ----------
    blanking_band : float
        Blanking band width [m].
    segment_length : float
        Profile Index segment length [m].
    support_offsets : tuple of float
        Support wheels' distances from the recording wheel [m].
    min_scallop_height, min_scallop_length : float
        Smallest scallop counted: height beyond the band, length outside it [m].
    bump_height, bump_span : float
        Bump template offset and span [m].
    """

    blanking_band: float
    segment_length: float
    support_offsets: tuple[float, ...]
    min_scallop_height: float
    min_scallop_length: float
    bump_height: float
    bump_span: float

    dataset: ClassVar[str] = "profile_index"
    report: ClassVar[Any] = staticmethod(_pg_text)

    def analyse(self, profile: Any, name: str) -> Any:
        """The profilograph trace of one channel (see :class:`ChannelJob`)."""
        from ..profiles.profilograph import profilograph

        return profilograph(profile.channel(name), profile.spacing,
                            blanking_band=self.blanking_band, segment_length=self.segment_length,
                            support_offsets=self.support_offsets,
                            min_scallop_height=self.min_scallop_height,
                            min_scallop_length=self.min_scallop_length,
                            bump_span=self.bump_span, bump_height=self.bump_height,
                            start=profile.start, channel=name)

    def compact(self, doc: dict[str, Any]) -> str:
        """One line (see :class:`ChannelJob`)."""
        pu, pk = ("in/mi", "_in_per_mi") if self.units == "us" else ("mm/km", "_mm_per_km")
        return _compact(doc, lambda c: f"Profile Index {_pi(c['profile_index' + pk], pu)}, "
                        f"{c['n_bumps']} bump(s) over the template")

    def plots(self, results: list[Any]) -> dict[str, bytes]:
        """The trace of each channel (see :class:`ChannelJob`)."""
        from ..plotting.analyses import plot_profilograph
        from ..plotting.measured import new_axes

        return {f"{res.channel}_profilograph":
                png_bytes(plot_profilograph(res, ax=new_axes(), units=self.units).figure)
                for res in results}


@click.command("profilograph", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@file_options(
    "Channel to analyse (repeatable) [default: all].",
    "Write the Profile Index per segment (all files) to this CSV file.",
    "Output units: si (m, mm, mm/km) or us (ft, in, in/mi).",
    "Write a PNG of each channel's trace with the blanking band and bumps.",
)
@click.option("--blanking-band", type=Quantity("length"), default="0.2in", show_default=True,
              callback=_non_negative_length, help="Blanking band width, e.g. 0.2in, 5mm or 0mm.")
@click.option("--segment-length", type=Quantity("length", limits=RANGES["segment_length"]),
              default=None, callback=_positive_callback,
              help="Profile Index per segment of this length [default: 0.1km, or 0.1mi with "
              "--units us].")
@click.option("--support-offsets", default="-12.5ft,12.5ft", show_default=True,
              callback=_offsets,
              help="Support wheels' distances from the recording wheel, comma-separated with "
              "units (the default is the two ends of a 25 ft frame; the wheel layout of "
              "California Test 526 is not built in).")
@click.option("--min-scallop-height", type=Quantity("length"), default="0mm",
              show_default=True, callback=_non_negative_length,
              help="Smallest scallop counted (height beyond the band).")
@click.option("--min-scallop-length", type=Quantity("length"), default="0mm",
              show_default=True, callback=_non_negative_length,
              help="Shortest scallop counted (length outside the band).")
@click.option("--bump-height", type=Quantity("length"), default="0.4in", show_default=True,
              callback=_non_negative_length, help="Bump template offset.")
@click.option("--bump-span", type=Quantity("length"), default="25ft", show_default=True,
              callback=_positive_callback, help="Bump template span.")
@batch_options
def profilograph_command(files: tuple[str, ...], blanking_band: float,
                         segment_length: float | None, support_offsets: tuple[float, ...],
                         min_scallop_height: float, min_scallop_length: float,
                         bump_height: float, bump_span: float, **shared: Any) -> None:
    """California-type profilograph on FILE...: trace, Profile Index and bumps.

    The recording wheel at the centre of a 25 ft frame records its height above
    the mean of the support wheels; scallops outside the blanking band are summed
    per segment (Profile Index, mm/km and in/mi); bumps over the template listed.
    Files run in parallel (--workers) or on a Dask cluster (--scheduler); with
    --csv or --parquet the text output is one line per file.
    """
    seg = segment_length if segment_length is not None else (
        100.0 if shared["units"] == "si" else 0.1 * MI)
    _run_job(ProfilographJob, files, command="profilograph",
             datasets=(ProfilographJob.dataset,), **shared, blanking_band=blanking_band,
             segment_length=seg, support_offsets=tuple(support_offsets),
             min_scallop_height=min_scallop_height, min_scallop_length=min_scallop_length,
             bump_height=bump_height, bump_span=bump_span)


def register(group: click.Group) -> None:
    """Add the ``psd``, ``straightedge`` and ``profilograph`` commands to a click group.

    Parameters
    ----------
    group : click.Group
        E.g. the ``jointride`` command group.
    """
    group.add_command(psd_command, "psd")
    group.add_command(straightedge_command, "straightedge")
    group.add_command(profilograph_command, "profilograph")


__all__ = ["ChannelJob", "ProfilographJob", "PsdJob", "StraightedgeJob", "profilograph_command",
           "psd_command", "register", "straightedge_command"]
