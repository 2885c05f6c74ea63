"""Command-line commands ``jointride compare`` (repeat runs) and ``jointride grind``.

:func:`register` adds both to a click group.  Files are read by
:func:`jointride.io.read_profile` with the file options of
:func:`jointride.cli.profiles.file_options` (--channel, units, CSV layout,
--json, --csv, --units, --plot).  ``compare`` needs every run, so a bad file
stops it (exit 2, the file and line named) and it runs serially in this process;
``grind`` processes each file independently through the many-file driver
(:class:`GrindJob`; ``--workers``, ``--scheduler``, ``--parquet``, ``--resume``:
a bad file is reported and the others go on, exit 1).
Every number printed carries its unit in its key or beside it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from ..batch import EXIT_STATUS_HELP
from ..checks import RANGES
from ..errors import InputError
from ..jobs import _select
from ..units import FT
from .analyses import ChannelJob
from .options import Quantity
from .profiles import (
    _file_units,
    _non_negative_callback,
    _positive_callback,
    _run_job,
    _unit_notes,
    batch_options,
    file_options,
)
from .reports import (
    exit_on_output_errors,
    pdf_single_file,
    report_options,
    write_compare_reports,
)

COMPARE_HELP = (
    "Channel to compare (repeatable) [default: every channel all runs share].",
    "Write one row per compared pair to this CSV file.",
    "Output units: si (m, m/km) or us (ft, in/mi).",
    "Write PNG plots (rating against lag, aligned filtered signals) into this directory.",
)
GRIND_HELP = (
    "Channel to grind (repeatable) [default: all].",
    "Write one row per grind zone (or joint, with --faults) of all files to this CSV file.",
    "Output units: si (m, mm, m/km) or us (ft, in, in/mi).",
    "Write PNG plots (profile with ground zones, IRI before/after) into this directory.",
)


def _rating(ctx: Any, param: Any, value: Any) -> Any:
    if value is not None and not -1.0 <= value <= 1.0:
        raise click.BadParameter(f"{value!r}: expected a rating between -1 and 1",
                                 ctx=ctx, param=param)
    return value


def _save_png(fig: Any, out: Path, name: str) -> None:
    from ..plotting.measured import save_png

    save_png(fig, out / f"{name}.png")


@click.command("compare")
@click.argument("runs", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--reference", type=click.Path(dir_okay=False), default=None,
              help="Reference run (e.g. a reference device) for the accuracy rating.")
@click.option("--max-offset", type=Quantity("length"), default="5m", show_default=True,
              callback=_non_negative_callback,
              help="Largest alignment lag searched each way, with unit.")
@click.option("--common-spacing", type=Quantity("length", limits=RANGES["spacing"]),
              default=None, callback=_positive_callback,
              help="Interval all runs are resampled to [default: the largest of the files'].")
@click.option("--repeatability-threshold", type=float, default=None, callback=_rating,
              help="Pass threshold on the mean pair rating [default: none; see docs].")
@click.option("--accuracy-threshold", type=float, default=None, callback=_rating,
              help="Pass threshold on the mean rating against --reference [default: none].")
@click.option("--fill", type=click.Choice(["none", "linear"]), default="none",
              show_default=True, help="Dropouts: none = refuse the run; linear = interpolate.")
@file_options(*COMPARE_HELP)
@report_options(one_pdf=True)
def compare_command(
    runs: tuple[str, ...],
    reference: str | None,
    max_offset: float,
    common_spacing: float | None,
    repeatability_threshold: float | None,
    accuracy_threshold: float | None,
    fill: str,
    channels: tuple[str, ...],
    as_json: bool,
    csv_out: str | None,
    units: str,
    plot_dir: str | None,
    elevation_unit: str | None,
    distance_unit: str | None,
    xlsx: str | None = None,
    pdf: str | None = None,
) -> None:
    """Cross-correlate repeat runs RUN1 RUN2 ... of one section (IRI filter, Karamihas rating).

    Repeatability is the mean rating of all pairs of runs; accuracy the mean
    rating of each run against --reference.  Also the IRI of every run.  The runs
    are one job (each is cross-correlated with the others), so compare runs in this
    process, serially: no --workers, --scheduler or --parquet.
    """
    from ..batch import dumps_json, write_frame_csv
    from ..io import read_profile
    from ..profiles.compare import compare_runs

    pdf_single_file(pdf)
    if len(runs) < 2 and reference is None:
        raise InputError(f"RUN: {len(runs)} run given; expected two or more, or --reference")
    file_units = _file_units(elevation_unit, distance_unit)
    profiles = []
    for path in runs:
        prof = read_profile(path, **file_units)
        _unit_notes(prof)
        profiles.append(prof)
    ref = None
    if reference is not None:
        ref = read_profile(reference, **file_units)
        _unit_notes(ref)
    every = profiles + ([ref] if ref is not None else [])
    if channels:
        names = [_select(p, channels) for p in every][0]
    else:
        names = [c for c in profiles[0].channels if all(c in p.channels for p in every)]
        if not names:
            raise InputError("--channel: the runs share no channel name; channels are "
                             + "; ".join(f"{p.source}: {', '.join(p.channels)}" for p in every))
    labels = [Path(p).stem or p for p in runs]
    results = []
    for ch in names:
        res = compare_runs(
            [p.channel(ch) for p in profiles], [p.spacing for p in profiles], names=labels,
            reference=None if ref is None else ref.channel(ch),
            reference_spacing=None if ref is None else ref.spacing,
            reference_name=Path(reference).stem if reference else "reference",
            common_spacing=common_spacing, max_offset=max_offset,
            repeatability_threshold=repeatability_threshold,
            accuracy_threshold=accuracy_threshold,
            fill=None if fill == "none" else fill, channel=ch,
        )
        results.append(res)
    if plot_dir is not None:
        from ..plotting.measured import new_axes
        from ..plotting.runs import plot_correlation, plot_filtered

        out = Path(plot_dir)
        os.makedirs(out, exist_ok=True)
        for res in results:
            ax = new_axes()
            plot_correlation(res, ax=ax, units=units)
            _save_png(ax.figure, out, f"compare-{res.channel}-correlation")
            ax = new_axes()
            plot_filtered(res, ax=ax, units=units)
            _save_png(ax.figure, out, f"compare-{res.channel}-filtered")
    if csv_out is not None:
        import pandas as pd

        from ..units import to_us

        frame = pd.concat([r.to_frame() for r in results], ignore_index=True)
        write_frame_csv(csv_out, to_us(frame) if units == "us" else frame)
    report_errors = write_compare_reports(results, units, xlsx, pdf)
    if as_json:
        doc = {"command": "compare", "units": units,
               "channels": [r.to_dict(units=units) for r in results]}
        click.echo(dumps_json(doc), nl=False)
        exit_on_output_errors(report_errors)
        return
    lag_u, iri_u = ("ft", "in/mi") if units == "us" else ("m", "m/km")
    for res in results:
        d = res.to_dict(units=units)
        lag_key = "lag_ft" if units == "us" else "lag_m"
        iri_key = "iri_in_per_mi" if units == "us" else "iri_m_per_km"
        lf = 1 / FT if units == "us" else 1.0
        click.echo(f"channel {res.channel} (IRI filter, common interval "
                   f"{res.spacing * lf:.4g} {lag_u}, max offset {res.max_offset * lf:.4g} "
                   f"{lag_u})")
        for run in d["runs"]:
            scale = run["scale_error_percent"]
            stext = "n/a" if scale is None else f"{scale:+.2f} %"
            click.echo(f"  {run['name']}: IRI {run[iri_key]:.3f} {iri_u}, "
                       f"distance scale error {stext}")
        for p in d["pairs"] + d["against_reference"]:
            click.echo(f"  {p['run_1']} / {p['run_2']}: rating {p['correlation']:.3f} "
                       f"at lag {p[lag_key]:.3f} {lag_u}")
        for what in ("repeatability", "accuracy"):
            v = d[f"{what}_correlation"]
            if v is None:
                continue
            verdict = d[f"{what}_pass"]
            vt = "" if verdict is None else (" pass" if verdict else " FAIL") + \
                f" (threshold {d[f'{what}_threshold']:g})"
            click.echo(f"  {what}: {v:.3f}{vt}")
    exit_on_output_errors(report_errors)


@dataclass(frozen=True, kw_only=True)
class GrindJob(ChannelJob):
    """One file of ``jointride grind`` (:func:`jointride.profiles.grinding.grind`, or
    :func:`jointride.profiles.grinding.grind_faults` with ``faults_only``); picklable.

    Attributes
    ----------
    target : float or None
        Segment IRI target [m/km].
    segment_length : float
        Segment length of ``target`` [m].
    threshold : float or None
        Continuous-IRI target [m/km].
    continuous_window : float
        Continuous-IRI window [m].
    faults_only : bool
        Grind the faulted joints only.
    head_length : float
        Length the grinding head bridges [m].
    max_depth, step : float
        Largest cut and depth increment [m].
    """

    target: float | None
    segment_length: float
    threshold: float | None
    continuous_window: float
    faults_only: bool
    head_length: float
    max_depth: float
    step: float

    def table_name(self) -> str:
        """``grind_joints`` with ``faults_only``, else ``grind_zones``.

        Returns
        -------
        str
        """
        return "grind_joints" if self.faults_only else "grind_zones"

    def analyse(self, profile: Any, name: str) -> Any:
        """The grinding of one channel (see :class:`jointride.cli.analyses.ChannelJob`)."""
        from ..profiles.grinding import grind, grind_faults

        y = profile.channel(name)
        if self.faults_only:
            return grind_faults(y, profile.spacing, head_length=self.head_length,
                                max_depth=self.max_depth, channel=name)
        return grind(y, profile.spacing, target_iri=self.target,
                     segment_length=self.segment_length, threshold=self.threshold,
                     window=self.continuous_window, head_length=self.head_length,
                     max_depth=self.max_depth, step=self.step, start=profile.start,
                     channel=name)

    def document(self, path: str, results: list[Any]) -> dict[str, Any]:
        """``source`` and the list of each channel's record in the output units."""
        return {"source": path, "channels": [r.to_dict(units=self.units) for r in results]}

    def lines(self, doc: dict[str, Any]) -> list[str]:
        """Full text (see :class:`jointride.cli.analyses.ChannelJob`)."""
        us = self.units == "us"
        iu, du, lu = ("in/mi", "in", "ft") if us else ("m/km", "mm", "m")
        sfx = "_in_per_mi" if us else "_m_per_km"
        out = []
        for d in doc["channels"]:
            out.append(_grind_head(doc["source"], d, sfx, iu))
            if d["mode"] == "faults":
                out.append(f"  joints ground {d['n_ground']} of {d['n_joints']}; "
                           f"Eq. 17 estimate {_f(d['iri_eq17' + sfx])} {iu}, steps "
                           f"removed {_f(d['iri_direct' + sfx])} {iu}")
                continue
            out.append(f"  target met: {'yes' if d['met'] else 'no'}; "
                       f"{len(d['zones'])} zone(s), ground length "
                       f"{d['ground_length_' + lu]:.1f} {lu}")
            out.extend(f"    {z['start_' + lu]:.2f}-{z['end_' + lu]:.2f} {lu}: "
                       f"max depth {z['max_depth_' + du]:.2f} {du}" for z in d["zones"][:20])
        return out

    def compact(self, doc: dict[str, Any]) -> str:
        """One line (see :class:`jointride.cli.analyses.ChannelJob`)."""
        us = self.units == "us"
        sfx, iu = ("_in_per_mi", "in/mi") if us else ("_m_per_km", "m/km")
        return "; ".join(_grind_head(doc["source"], d, sfx, iu) for d in doc["channels"])

    def plots(self, results: list[Any]) -> dict[str, bytes]:
        """Profile with the ground zones and, for an IRI target, the IRI before/after."""
        from ..plotting.measured import new_axes, png_bytes
        from ..plotting.runs import plot_grind_iri, plot_grinding

        out = {}
        for r in results:
            out[f"{r.channel}_grinding"] = png_bytes(
                plot_grinding(r, ax=new_axes(), units=self.units).figure)
            if not self.faults_only:
                out[f"{r.channel}_grinding_iri"] = png_bytes(
                    plot_grind_iri(r, ax=new_axes(), units=self.units).figure)
        return out


def _grind_head(path: str, d: dict[str, Any], sfx: str, iu: str) -> str:
    return (f"{path} [{d['channel']}] {d['mode']}: IRI {d['iri_before' + sfx]:.3f} -> "
            f"{d['iri_after' + sfx]:.3f} {iu}")


@click.command("grind", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--target", type=Quantity("roughness", limits=RANGES["iri"]), default=None,
              callback=_positive_callback,
              help="Fixed-interval target: every segment's IRI at most this, e.g. 1.5m/km.")
@click.option("--segment-length", type=Quantity("length", limits=RANGES["segment_length"]),
              default="0.1mi", show_default=True, callback=_positive_callback,
              help="Segment length of --target.")
@click.option("--threshold", type=Quantity("roughness", limits=RANGES["iri"]), default=None,
              callback=_positive_callback,
              help="Localized-roughness target: continuous IRI at most this, e.g. 160in/mi.")
@click.option("--continuous-window",
              type=Quantity("length", limits=RANGES["continuous_window"]), default="7.62m",
              show_default=True, callback=_positive_callback,
              help="Continuous-IRI window of --threshold.")
@click.option("--faults", "faults_only", is_flag=True,
              help="Jointed pavement: grind the faulted joints only (no IRI target).")
@click.option("--head-length", type=Quantity("length"), default=None, callback=_positive_callback,
              help="Length the grinding head bridges (the taper length with --faults) "
              "[default: 3 m].")
@click.option("--max-depth", type=Quantity("length"), default="6.35mm", show_default=True,
              callback=_positive_callback, help="Largest cut.")
@click.option("--step", type=Quantity("length"), default="0.127mm", show_default=True,
              callback=_positive_callback, help="Depth increment of the greedy search.")
@file_options(*GRIND_HELP)
@batch_options
def grind_command(
    files: tuple[str, ...],
    target: float | None,
    segment_length: float,
    threshold: float | None,
    continuous_window: float,
    faults_only: bool,
    head_length: float | None,
    max_depth: float,
    step: float,
    **shared: Any,
) -> None:
    """Grinding simulation of FILE...: where to grind, how deep, and the IRI after.

    Give --target (segment IRI), --threshold (localized roughness on the
    continuous IRI) or --faults (grind the faulted joints of a jointed pavement).
    Files run in parallel (--workers) or on a Dask cluster (--scheduler); with
    --csv or --parquet the text output is one line per file.
    """
    from ..profiles.grinding import DEFAULT_HEAD_LENGTH

    modes = [m for m, on in (("--target", target is not None),
                             ("--threshold", threshold is not None),
                             ("--faults", faults_only)) if on]
    if len(modes) != 1:
        raise InputError(f"{', '.join(modes) or 'target'}: give exactly one of --target, "
                         "--threshold, --faults")
    _run_job(GrindJob, files, command="grind",
             datasets=("grind_joints" if faults_only else "grind_zones",), **shared,
             target=target, segment_length=segment_length, threshold=threshold,
             continuous_window=continuous_window, faults_only=faults_only,
             head_length=head_length or DEFAULT_HEAD_LENGTH, max_depth=max_depth, step=step)


def _f(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.3f}"


def register(group: click.Group) -> None:
    """Add ``compare`` and ``grind`` to a click group (e.g. the ``jointride`` CLI).

    Parameters
    ----------
    group : click.Group
        The group.
    """
    group.add_command(compare_command, "compare")
    group.add_command(grind_command, "grind")
