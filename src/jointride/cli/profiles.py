"""Command-line commands for measured profiles: ``jointride iri`` and ``jointride faults``.

Both take one or more profile files (ERD or CSV/text, read by
:func:`jointride.io.read_profile`), process each independently
(:func:`jointride.batch.process_files`: a bad file is reported with its reason
and the others go on), in parallel worker processes (``--workers``) or on a
Dask cluster (``--scheduler``).  Exit status (:data:`jointride.batch.EXIT_STATUS_HELP`):
0 all done, 1 some input files failed, 2 a bad command line or option value
(one line naming the option and the value; nothing run), 3 an output could not
be written, 130 interrupted.

Every number printed carries its unit, in the key (``iri_m_per_km``,
``start_ft``) or next to it in the text output.  ``--units us`` reports ft,
in and in/mi; input values always carry their own unit (``100m``, ``0.1mi``,
``160in/mi``).
"""

from __future__ import annotations

import functools
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from ..batch import EXIT_STATUS_HELP
from ..checks import RANGES
from ..errors import InputError
from ..units import us_key
from .options import Quantity
from .reports import report_options

#: Distance and IRI unit and factor of the text reports, from the one suffix table.
_US_UNITS = {"si": ("m", "m/km", 1.0, 1.0),
             "us": ("ft", "in/mi", us_key("x_m")[1], us_key("x_m_per_km")[1])}


def _positive(ctx: Any, param: Any, value: Any) -> Any:
    if value is not None and not (value > 0 and math.isfinite(value)):
        unit = getattr(param.type, "kind", "") if param is not None else ""
        si = {"length": " m", "speed": " m/s", "roughness": " m/km"}.get(unit, "")
        raise click.BadParameter(f"{value!r}{si}: expected a value > 0", ctx=ctx, param=param)
    return value


def _writable(ctx: Any, param: Any, value: Any) -> Any:
    """An output path whose directory exists, checked before any file is processed."""
    if value is not None:
        directory = os.path.dirname(os.path.abspath(value))
        if not os.path.isdir(directory):
            raise click.BadParameter(f"{value!r}: directory {directory!r} does not exist",
                                     ctx=ctx, param=param)
    return value


def _non_negative(ctx: Any, param: Any, value: Any) -> Any:
    if value is not None and not (value >= 0 and math.isfinite(value)):
        raise click.BadParameter(f"{value!r}: expected a value >= 0", ctx=ctx, param=param)
    return value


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


# --------------------------------------------------------------------------- iri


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
    for name, p in rep.psi.items():
        if p.valid:
            lines.append(
                f"  PSI {name}: {p.psi:.2f} (0-5 scale; sigma_J {p.sigma_j:.4g} m/s^3 at "
                f"{p.speed * 3.6:.0f} km/h, {p.vehicle})"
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


LENGTH_UNIT = click.Choice(["m", "mm", "cm", "km", "in", "ft", "mi"], case_sensitive=False)


def _file_units(elevation_unit: str | None, distance_unit: str | None,
                layout: dict[str, Any] | None = None) -> dict[str, Any]:
    """Keyword arguments of :func:`jointride.io.read_profile` from the file options.

    The units, and the text-layout options (--spacing, --distance-column,
    --columns, --delimiter, --resample) that :func:`file_options` keeps in the
    click context of the running command (or ``layout`` when given).
    """
    out: dict[str, Any] = {}
    if elevation_unit:
        out["elevation_unit"] = elevation_unit
    if distance_unit:
        out["distance_unit"] = distance_unit
    if layout is None:
        ctx = click.get_current_context(silent=True)
        layout = dict(ctx.meta.get(_LAYOUT_KEY, {})) if ctx is not None else {}
    else:
        layout = dict(layout)
    if layout.get("spacing") is not None:  # given in SI [m]; read_text wants distance_unit
        if distance_unit:
            from ..io.units import length_factor

            layout["spacing"] = layout["spacing"] / length_factor(distance_unit)
        else:
            out["distance_unit"] = "m"
    out.update({k: v for k, v in layout.items() if v is not None})
    return out


_LAYOUT_KEY = "jointride.file_layout"


def _column(value: str) -> str | int:
    """A column given on the command line: a 0-based index if all digits, else a name."""
    text = value.strip()
    return int(text) if text.isdigit() else text


def _distance_column(ctx: Any, param: Any, value: Any) -> Any:
    return None if value is None else _column(value)


def _columns(ctx: Any, param: Any, value: Any) -> Any:
    if value is None:
        return None
    items = [v for v in (t.strip() for t in value.split(",")) if v]
    if not items:
        raise click.BadParameter(f"{value!r}: expected column names or 0-based indices, "
                                 "comma-separated", ctx=ctx, param=param)
    return [_column(v) for v in items]


_DELIMITERS = {"tab": "\t", "\\t": "\t", "comma": ",", "semicolon": ";", "pipe": "|"}


def _delimiter(ctx: Any, param: Any, value: Any) -> Any:
    if value is None:
        return None
    sep = _DELIMITERS.get(value.lower(), value)
    if len(sep) != 1 or sep in "\r\n\"'0123456789.-+eE":
        raise click.BadParameter(f"{value!r}: expected one character, or tab, comma, "
                                 "semicolon, pipe", ctx=ctx, param=param)
    return sep


def _layout_note_lines(profile: Any) -> list[str]:
    """The stderr notes on how a text file's layout was read when inferred or resampled."""
    lines = []
    inferred = profile.metadata.get("distance_column_inferred")
    if inferred:
        lines.append(f"jointride: {profile.source}: distance column {inferred}")
    res = profile.metadata.get("resampled")
    if isinstance(res, dict):
        lines.append(f"jointride: {profile.source}: {_resample_note(res)}")
    return lines


def _resample_note(res: dict[str, Any]) -> str:
    return (f"resampled from {res['n_stations']} irregular stations (mean interval "
            f"{res['mean_station_interval_m']:.4g} m, largest {res['max_station_interval_m']:.4g}"
            f" m) to {res['n_samples']} samples at {res['spacing_m']:.4g} m by {res['method']}")


def _unit_note_lines(profile: Any) -> list[str]:
    """The stderr notes: units assumed (a wrong unit scales IRI 25-1000x), layout inferred."""
    lines = _layout_note_lines(profile)
    assumed = profile.metadata.get("units_assumed") or []
    if assumed:
        lines.append(f"jointride: {profile.source}: {' and '.join(assumed)} unit not given in "
                     "the file or its column names; assumed m (use --elevation-unit/"
                     "--distance-unit)")
    return lines


def _unit_notes(profile: Any) -> None:
    """Say on stderr when a file's units were assumed (a wrong unit scales IRI 25-1000x)."""
    for line in _unit_note_lines(profile):
        click.echo(line, err=True)


def file_options(channel_help: str, csv_help: str, units_help: str, plot_help: str) -> Any:
    """The options shared by the file commands: --channel, --json, --csv, --units, --plot.

    Also the file-layout options of CSV/text files (--spacing, --distance-column,
    --columns, --delimiter, --resample): they are taken out of the command's
    arguments and kept in the click context, where :func:`_file_units` finds them.
    """

    def decorate(func: Any) -> Any:
        @functools.wraps(func)
        def command(*args: Any, **kwargs: Any) -> Any:
            layout = {k: kwargs.pop(k, None) for k in _LAYOUT_OPTIONS}
            click.get_current_context().meta[_LAYOUT_KEY] = layout
            return func(*args, **kwargs)

        opts = [
            click.option("--channel", "channels", multiple=True, metavar="NAME",
                         help=channel_help),
            click.option("--elevation-unit", type=LENGTH_UNIT, default=None,
                         help="Unit of the file's elevations (m, mm, in, ft, ...) [default: "
                         "from the file or its column names, else m]."),
            click.option("--distance-unit", type=LENGTH_UNIT, default=None,
                         help="Unit of the file's distances [default: as for elevations]."),
            click.option("--spacing", type=Quantity("length", limits=RANGES["spacing"]),
                         default=None, callback=_positive,
                         help="CSV/text without distances: sample interval with unit, e.g. "
                         "25mm or 0.082ft."),
            click.option("--distance-column", default=None, metavar="NAME|INDEX",
                         callback=_distance_column,
                         help="CSV/text: column of distances, by name or 0-based index "
                         "[default: a column named distance/station/...; in a file without "
                         "header row, the first column if it increases]."),
            click.option("--columns", default=None, metavar="A,B,...", callback=_columns,
                         help="CSV/text: elevation columns, by name or 0-based index, "
                         "comma-separated [default: all but distance]."),
            click.option("--delimiter", default=None, callback=_delimiter,
                         help="CSV/text: field separator (one character, or tab, comma, "
                         "semicolon, pipe) [default: , ; or tab if the first row has one, else "
                         "whitespace]."),
            click.option("--resample", type=Quantity("length", limits=RANGES["spacing"]),
                         default=None, callback=_positive,
                         help="CSV/text with irregularly spaced stations: resample them to this "
                         "interval by linear interpolation, e.g. 0.25m [default: refuse them]."),
            click.option("--json", "as_json", is_flag=True, help="Print the results as JSON."),
            click.option("--csv", "csv_out", type=click.Path(dir_okay=False), default=None,
                         callback=_writable, help=csv_help),
            click.option("--units", type=click.Choice(["si", "us"]), default="si",
                         show_default=True, help=units_help),
            click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None,
                         help=plot_help),
        ]
        for opt in reversed(opts):
            command = opt(command)
        return command

    return decorate


#: Options of :func:`file_options` passed to the reader through the click context.
_LAYOUT_OPTIONS = ("spacing", "distance_column", "columns", "delimiter", "resample")


IRI_HELP = (
    "Channel to analyse (repeatable) [default: all].",
    "Write the segments table of all files to this CSV file.",
    "Output units: si (m, m/km) or us (ft, in/mi).",
    "Write PNG plots (profile, segments, continuous IRI) into this directory.",
)
FAULTS_HELP = (
    "Channel to survey (repeatable) [default: all].",
    "Write one row per joint (all files) to this CSV file.",
    "Output units: si (m, mm) or us (ft, in).",
    "Write a PNG of each profile with its joints into this directory.",
)


def batch_options(func: Any) -> Any:
    """The options of the many-file commands: --workers, --scheduler, --parquet, --resume, -q."""
    opts = [
        click.option("--workers", type=click.IntRange(min=1), default=None, metavar="N",
                     help="Worker processes for the files [default: all cores, at most one "
                     "per 4 files; 1 = in this process]."),
        click.option("--scheduler", default=None, metavar="ADDRESS",
                     help="Run the files on this Dask cluster (tcp://host:port, as "
                     "'dask scheduler' prints); needs jointride[dask]."),
        click.option("--parquet", "parquet_dir", type=click.Path(file_okay=False), default=None,
                     metavar="DIR", help="Write the tables as Parquet datasets in DIR, one "
                     "part per file as it finishes (needs pyarrow)."),
        click.option("--resume", is_flag=True,
                     help="With --parquet: skip the files already complete in DIR."),
        click.option("--quiet", "-q", is_flag=True,
                     help="No progress bar (shown only when stderr is a terminal)."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


def _png(fig: Any, dpi: int = 120) -> bytes:
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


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
    from ..batch import FileOutput, check_input_file
    from ..io import read_profile

    profile = _read(path, job.cwd, job.file_units, check_input_file, read_profile)
    if path in dict(getattr(job, "shown", ())):  # the web app's uploads: the user's name
        profile.source = dict(job.shown)[path]
    return profile, FileOutput(notes=_unit_note_lines(profile)), _select(profile, job.channels)


def _job_options(job: Any) -> str:
    """The options that shape a job's tables (not how it prints): the resume fingerprint."""
    import dataclasses

    if not dataclasses.is_dataclass(job):
        return type(job).__name__
    skip = {"plot", "text", "record", "cwd", "pdf", "shown"}
    return repr({f.name: getattr(job, f.name) for f in dataclasses.fields(job)
                 if f.name not in skip})


def _auto_workers(n_files: int) -> int:
    from ..batch import default_workers

    return max(1, min(default_workers(), n_files // 4))


def _drive(
    files: tuple[str, ...],
    job: Any,
    *,
    command: str,
    units: str,
    as_json: bool,
    csv_out: str | None,
    parquet_dir: str | None,
    plot_dir: str | None,
    datasets: tuple[str, ...],
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    quiet: bool,
    xlsx: str | None = None,
    pdf: str | None = None,
) -> None:
    """Run ``job`` on every file and write its outputs as each file finishes.

    Text and JSON stream to stdout in input order; the CSV grows in a temporary file
    renamed into place at the end; Parquet parts and plots are written per file.  Nothing
    of a file is kept once written.  Input failures go to stderr as they happen, output
    failures as output failures; the exit status follows :data:`batch.EXIT_STATUS_HELP`.
    ``--xlsx`` gathers the records (and plots) of all files into one workbook written at
    the end; ``--pdf`` writes each file's report as it finishes (:mod:`.reports`).
    """
    import dataclasses
    import json

    from ..atomic import remove_stale_temps
    from ..batch import (
        BatchResult,
        CsvStream,
        ParquetSink,
        Progress,
        atomic_write_bytes,
        connect,
        iter_results,
        json_ready,
    )
    from .reports import WorkbookCollector, pdf_file, pdf_target

    if resume and parquet_dir is None:
        raise click.UsageError("--resume needs --parquet DIR (the completed files are read "
                               "from there)")
    batch = BatchResult()
    client = None
    if scheduler is not None:
        try:
            client = connect(scheduler)
        except InputError as exc:
            raise click.BadParameter(str(exc), param_hint="--scheduler") from None
        if dataclasses.is_dataclass(job) and not isinstance(job, type) and hasattr(job, "cwd"):
            job = dataclasses.replace(job, cwd=os.getcwd())
    sink: Any = None
    csvs: dict[str, Any] = {}  # dataset -> CsvStream: the first to --csv, others beside it
    targets = {d: (csv_out if i == 0 else _dataset_csv(csv_out, d))
               for i, d in enumerate(datasets)} if csv_out is not None else {}
    bar = Progress(len(files), enabled=False if quiet else None)
    pdf_to = pdf_target(pdf, len(files))
    book = WorkbookCollector(command, units) if xlsx is not None else None
    pdf_used: set[str] = set()

    def out_fail(output: str, exc: BaseException | str, path: str = "") -> None:
        e = batch.add_output_failure(output, exc, path)
        kind = f"{e['error_type']}: " if e["error_type"] else ""
        where = f" (for {path})" if path else ""
        bar.echo(f"jointride: output {output} not written{where}: {kind}{e['error']}", err=True)

    try:
        if parquet_dir is not None:
            try:
                sink = ParquetSink(parquet_dir, datasets, options=_job_options(job))
            except InputError as exc:
                raise click.BadParameter(str(exc), param_hint="--parquet") from None
            except OSError as exc:
                out_fail(parquet_dir, exc)
        if plot_dir is not None:
            try:
                os.makedirs(plot_dir, exist_ok=True)
                remove_stale_temps(plot_dir)  # PNGs half-written by a killed run
            except OSError as exc:
                out_fail(plot_dir, exc)
                plot_dir = None
                job = dataclasses.replace(job, plot=book is not None and job.plot)
        if pdf_to is not None and pdf_to[0] == "dir":
            try:
                os.makedirs(pdf_to[1], exist_ok=True)
                remove_stale_temps(pdf_to[1])
            except OSError as exc:
                out_fail(pdf_to[1], exc)
                pdf_to = None
                job = dataclasses.replace(job, pdf=False)
        for dataset, target in targets.items():
            try:
                csvs[dataset] = CsvStream(target)
            except (OSError, InputError) as exc:
                out_fail(target, exc)
        if as_json:
            click.echo(f'{{\n  "command": "{command}",\n  "units": "{units}",\n  "files": [',
                       nl=False)
        n_records = 0
        used: set[str] = set()
        n_workers = _auto_workers(len(files)) if workers is None else workers
        skip = sink.done if (resume and sink is not None) else None
        run = job
        if sink is not None and client is None and n_workers > 1:  # parts written by workers
            from ..batch import WritingParquet

            run = WritingParquet(job, sink, keep_tables=bool(csvs))
        for res in iter_results(files, run, workers=n_workers, scheduler=client, skip=skip):
            batch.add(res, keep=False)
            bar.update(res)
            if res.skipped:
                continue
            if not res.ok:
                bar.echo(f"jointride: {res.path}: {res.error_type}: {res.error}", err=True)
                continue
            out = res.value
            for line in out.notes:
                bar.echo(line, err=True)
            for msg in out.output_errors:
                out_fail(plot_dir or "plot", msg, res.path)
            if plot_dir is not None and out.files:
                stem = _stem(res.path, used)
                for suffix, data in out.files.items():
                    png = Path(plot_dir) / f"{stem}_{suffix}.png"
                    try:
                        atomic_write_bytes(png, data)
                    except (OSError, InputError) as exc:
                        out_fail(str(png), exc, res.path)
                        break
            if pdf_to is not None and "pdf" in out.reports:
                target = pdf_file(pdf_to, _stem(res.path, pdf_used))
                try:
                    atomic_write_bytes(target, out.reports["pdf"])
                except (OSError, InputError) as exc:
                    out_fail(target, exc, res.path)
            if book is not None:
                book.add(res.path, out.record, out.files)
            for dataset in [d for d in csvs if d in out.tables]:
                try:
                    csvs[dataset].write(out.tables[dataset])
                except OSError as exc:
                    out_fail(targets[dataset], exc)
                    csvs.pop(dataset).abort()
            if sink is not None and out.parquet:  # written by the worker, or failed there
                out_fail(parquet_dir or "", out.parquet, res.path)
            elif sink is not None and out.parquet is None:
                try:
                    sink.write(res.path, out.tables)
                except (OSError, InputError) as exc:
                    out_fail(parquet_dir or "", exc, res.path)
                    sink = None
            if as_json and out.record is not None:
                text = json.dumps(json_ready(out.record), indent=2, allow_nan=False)
                sep = "," if n_records else ""
                click.echo(sep + "\n" + "\n".join("    " + ln for ln in text.splitlines()),
                           nl=False)
                n_records += 1
            elif not as_json:
                for line in out.text or ([out.compact] if out.compact else []):
                    bar.echo(line)
        bar.close()
        for dataset in list(csvs):
            csv_now = csvs.pop(dataset)
            if csv_now.rows == 0:
                csv_now.abort()
                if dataset == datasets[0]:
                    why = "no rows" if batch.n_processed else "no file was processed"
                    click.echo(f"jointride: no CSV written to {csv_out}: {why}", err=True)
            else:
                try:
                    csv_now.commit()
                except OSError as exc:
                    out_fail(targets[dataset], exc)
        if book is not None and xlsx is not None:
            try:
                book.write(xlsx, batch.to_dict())
            except (OSError, InputError) as exc:
                out_fail(xlsx, exc)
        if as_json:
            tail = json.dumps(json_ready(batch.to_dict()), indent=2).replace("\n", "\n  ")
            click.echo(("\n  ]" if n_records else "]") + f',\n  "batch": {tail}\n}}')
    finally:
        bar.close()
        for csv_left in csvs.values():
            csv_left.abort()
        if client is not None:
            client.close()
    if batch.n_files > 1 or batch.failures or batch.output_failures or batch.n_skipped:
        click.echo(f"jointride: {batch.summary()}", err=True)
    if batch.exit_code:
        raise SystemExit(batch.exit_code)


def _run_job(
    job_cls: Any,
    files: tuple[str, ...],
    *,
    command: str,
    datasets: tuple[str, ...],
    elevation_unit: str | None,
    distance_unit: str | None,
    units: str,
    as_json: bool,
    csv_out: str | None,
    parquet_dir: str | None,
    plot_dir: str | None,
    workers: int | None,
    scheduler: str | None,
    resume: bool,
    quiet: bool,
    xlsx: str | None = None,
    pdf: str | None = None,
    **fields: Any,
) -> None:
    """Build ``job_cls`` from a command's own ``fields`` and the shared options; drive it.

    The job runs through :func:`_drive` over ``files``.  Its output mode follows the
    options every file command shares: text is ``"none"`` with ``--json``, ``"compact"``
    with ``--csv`` or ``--parquet``, else ``"full"``.  ``--xlsx`` needs the records (and
    the plots, for up to :data:`.reports.XLSX_PLOT_FILES` files); ``--pdf`` the reports.
    """
    from .reports import XLSX_PLOT_FILES, pdf_target

    pdf_target(pdf, len(files))  # a bad --pdf is a usage error before anything runs
    tables = csv_out is not None or parquet_dir is not None
    job = job_cls(
        file_units=tuple(_file_units(elevation_unit, distance_unit).items()),
        units=units,
        plot=plot_dir is not None or (xlsx is not None and len(files) <= XLSX_PLOT_FILES),
        text="none" if as_json else ("compact" if tables else "full"),
        record=as_json or xlsx is not None,
        tables=tables,
        **({"pdf": True} if pdf is not None else {}),  # jobs without --pdf need no field
        **fields,
    )
    _drive(files, job, command=command, units=units, as_json=as_json, csv_out=csv_out,
           parquet_dir=parquet_dir, plot_dir=plot_dir, datasets=datasets,
           workers=workers, scheduler=scheduler, resume=resume, quiet=quiet,
           xlsx=xlsx, pdf=pdf)


@click.command("iri", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option(
    "--segment-length",
    type=Quantity("length", limits=RANGES["segment_length"]),
    default=None,
    callback=_positive,
    help="Fixed-interval segment length with unit, e.g. 100m or 0.1mi "
    "[default: 100m, or 0.1mi with --units us].",
)
@file_options(*IRI_HELP)
@click.option(
    "--continuous-window",
    type=Quantity("length", limits=RANGES["continuous_window"]),
    default="7.62m",
    show_default=True,
    callback=_positive,
    help="Continuous-IRI window (25 ft = 7.62 m, FHWA localized roughness).",
)
@click.option(
    "--threshold",
    type=Quantity("roughness", limits=RANGES["iri"]),
    default=None,
    callback=_non_negative,
    help="Localized-roughness threshold on the continuous IRI, e.g. 2.5m/km or 160in/mi.",
)
@click.option(
    "--fill",
    type=click.Choice(["none", "linear"]),
    default="none",
    show_default=True,
    help="Dropouts (NaN): none = segments touched are invalid; linear = interpolate.",
)
@click.option(
    "--psi/--no-psi",
    "with_psi",
    default=True,
    show_default=True,
    help="PSI from sprung-mass jerk (Liu & Wang Eqs. 8, 10).",
)
@click.option(
    "--psi-speed",
    type=Quantity("speed", limits=RANGES["speed"]),
    default="80km/h",
    show_default=True,
    callback=_positive,
    help="Speed of the jerk simulation.",
)
@batch_options
@report_options()
def iri_command(
    files: tuple[str, ...],
    segment_length: float | None,
    channels: tuple[str, ...],
    as_json: bool,
    csv_out: str | None,
    units: str,
    plot_dir: str | None,
    continuous_window: float,
    threshold: float | None,
    fill: str,
    with_psi: bool,
    psi_speed: float,
    elevation_unit: str | None,
    distance_unit: str | None,
    workers: int | None,
    scheduler: str | None,
    parquet_dir: str | None,
    resume: bool,
    quiet: bool,
    xlsx: str | None = None,
    pdf: str | None = None,
) -> None:
    """IRI (ASTM E1926), MRI, HRI, fixed-interval segments, continuous IRI and PSI of FILE...

    The filter runs continuously over each profile; segment IRI is the mean
    rectified suspension rate within each segment (fixed-interval report).
    Files run in parallel (--workers) or on a Dask cluster (--scheduler); text
    and JSON stream as files finish, in input order.  With --csv or --parquet
    the text output is one line per file (the tables are in the files).
    """
    _run_job(
        IriJob, files, command="iri", datasets=("segments",),
        elevation_unit=elevation_unit, distance_unit=distance_unit, units=units,
        as_json=as_json, csv_out=csv_out, parquet_dir=parquet_dir, plot_dir=plot_dir,
        workers=workers, scheduler=scheduler, resume=resume, quiet=quiet,
        **_iri_fields(segment_length, units, channels, fill, continuous_window, threshold,
                      with_psi, psi_speed),
        xlsx=xlsx, pdf=pdf,
    )


def _iri_fields(segment_length: float | None, units: str, channels: tuple[str, ...], fill: str,
                continuous_window: float, threshold: float | None, with_psi: bool,
                psi_speed: float) -> dict[str, Any]:
    """The :class:`IriJob` fields of the ``iri`` options (segment length by units)."""
    from ..profiles.segments import SEGMENT_LENGTH_US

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

    What the command runs on each file with ``--json``, from the options as click
    parsed them (``command.make_context(...).params``); the web API runs it on uploads.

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
    >>> ctx = iri_command.make_context("iri", ["x.erd", "--segment-length=50m"])
    >>> record_job("iri", ctx.params).segment_length
    50.0
    """
    p = params
    layout = {k: p.get(k) for k in _LAYOUT_OPTIONS}
    file_units = tuple(_file_units(p["elevation_unit"], p["distance_unit"], layout).items())
    common = {"file_units": file_units, "units": p["units"], "plot": False, "text": "none",
              "record": True, "tables": tables, "cwd": cwd}
    if command == "iri":
        return IriJob(**common, **_iri_fields(
            p["segment_length"], p["units"], p["channels"], p["fill"], p["continuous_window"],
            p["threshold"], p["with_psi"], p["psi_speed"]))
    if command == "faults":
        return FaultsJob(**common, slab_length=p["slab_length"], channels=tuple(p["channels"]),
                         model=p["model"], contact_length=p["contact_length"],
                         section_length=p["section_length"], assume_jointed=p["assume_jointed"])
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

    def __call__(self, path: str) -> Any:
        """Process one file; returns a :class:`jointride.batch.FileOutput`."""
        from ..batch import _type_name
        from ..profiles.reports import roughness_report
        from ..units import to_us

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
                from ..export.pdf import iri_pdf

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
    from ..plotting.measured import plot_continuous, plot_profile, plot_segments

    names = list(rep.channels)
    out: dict[str, bytes] = {}
    ax = plot_profile(
        profile.distance,
        profile.elevation[:, [profile.channels.index(n) for n in names]],
        labels=names,
        units=units,
    )
    out["profile"] = _png(ax.figure)
    ax = plot_segments([s for k, s in rep.segments.items() if k != "HRI"], units=units)
    out["segments"] = _png(ax.figure)
    if rep.continuous:
        ax = plot_continuous(
            rep.continuous, threshold=threshold, spots=rep.spots or None, units=units
        )
        out["continuous"] = _png(ax.figure)
    return out


# --------------------------------------------------------------------------- faults

def _explain(y: Any, dx: float, survey: Any, name: str, contact: float | None,
             iri: float | None = None) -> dict[str, Any]:
    """The joint model's reading of a survey (see :mod:`jointride.profiles.survey`), or why not.

    ``iri`` [m/km]: the channel's E1926 IRI when already computed.
    """
    from ..model.tire import DEFAULT_CONTACT_LENGTH
    from ..profiles.survey import explain_faults

    try:
        ex = explain_faults(y, dx, survey, channel=name,
                            contact_length=DEFAULT_CONTACT_LENGTH if contact is None else contact,
                            iri_measured=iri)
    except InputError as exc:
        return {"note": str(exc)}
    return ex.to_dict()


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
_VERDICT_SLAB = re.compile(r"slab length of [-+0-9.eE]+ m\b")


def _verdict(ev: dict[str, Any], units: str) -> str:
    """The jointed-or-not sentence of a channel's evidence, its slab length in ``units``.

    ``ev`` is the evidence record already in the output units (``slab_length_tested_ft``
    with ``--units us``, :func:`jointride.units.to_us`); the sentence's number is replaced
    by that field, so it is the record's value, not one parsed back from the text.
    """
    reason = str(ev["reason"])
    ft = ev.get("slab_length_tested_ft")
    if units == "us" and ft is not None:
        reason = _VERDICT_SLAB.sub(f"slab length of {ft:.2f} ft", reason)
    return reason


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
            lines.append(f"    {_verdict(ev, units)}")
        src = d.get("slab_length_source", "")
        if src.startswith("given"):
            lines.append("    (slab length as given by --slab-length, used as a detection hint)")
        from ..profiles.faults import FAULT_THRESHOLDS_MM

        inch = us_key("x_mm")[1]
        counts = ", ".join(
            f"{d.get(f'n_faults_over_{mm:g}mm', 0)} over {mm * inch:.2f} in ({mm:g} mm)"
            if units == "us" else f"{d.get(f'n_faults_over_{mm:g}mm', 0)} over {mm:g} mm "
            f"({mm * inch:.2f} in)" for mm in FAULT_THRESHOLDS_MM)
        lines.append(f"    joints with |fault| {counts}")
        if "model" in d:
            lines.extend(_model_text(d["model"], units))
    return lines


def _sections(profile: Any, names: list[str], surveys: dict[str, Any],
              section_length: float) -> Any:
    """Section faulting of the wheel paths among ``names`` (:mod:`jointride.profiles.sections`)."""
    from ..profiles.reports import wheel_paths
    from ..profiles.sections import section_faulting

    wp = wheel_paths(names)
    paths = [wp[0], wp[1]] if wp else names[:1]
    return section_faulting({n: profile.channel(n) for n in paths}, profile.spacing,
                            {n: surveys[n] for n in paths if n in surveys}, section_length,
                            start=profile.start)


def _dataset_csv(csv_out: str, dataset: str) -> str:
    """A second table's CSV beside the first: ``x.csv`` -> ``x_sections.csv``."""
    root, ext = os.path.splitext(csv_out)
    return f"{root}_{dataset}{ext or '.csv'}"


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


@click.command("faults", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path())
@click.option(
    "--slab-length",
    type=Quantity("length", limits=RANGES["slab_length"]),
    default=None,
    callback=_positive,
    help="Slab (joint spacing) length with unit, e.g. 4.5m or 15ft [default: estimated].",
)
@file_options(*FAULTS_HELP)
@click.option(
    "--model/--no-model",
    default=True,
    show_default=True,
    help="Also give the IRI and PSI the faults explain and those after smoothing the joints.",
)
@click.option(
    "--contact-length",
    type=Quantity("length", limits=RANGES["contact_length"]),
    default=None,
    callback=_positive,
    help="Tire contact length for the joint model and the jerk [default 114 mm].",
)
@click.option(
    "--section-length",
    type=Quantity("length", limits=RANGES["segment_length"]),
    default=None,
    callback=_positive,
    help="Also report faulting and IRI per section of this length, e.g. 0.1mi (the HPMS "
    "section), rated Good/Fair/Poor by 23 CFR 490.313; with --csv the sections go to "
    "CSV_sections.csv beside it.",
)
@click.option(
    "--assume-jointed",
    is_flag=True,
    default=False,
    help="List joints without first deciding whether the profile is a jointed pavement.",
)
@batch_options
@report_options()
def faults_command(
    files: tuple[str, ...],
    slab_length: float | None,
    channels: tuple[str, ...],
    as_json: bool,
    csv_out: str | None,
    units: str,
    plot_dir: str | None,
    model: bool,
    contact_length: float | None,
    elevation_unit: str | None,
    distance_unit: str | None,
    workers: int | None,
    scheduler: str | None,
    parquet_dir: str | None,
    resume: bool,
    quiet: bool,
    section_length: float | None,
    assume_jointed: bool,
    xlsx: str | None = None,
    pdf: str | None = None,
) -> None:
    """Find the transverse joints of FILE... and measure the fault at each (AASHTO R 36 sign).

    Files run in parallel (--workers) or on a Dask cluster (--scheduler); text
    and JSON stream as files finish, in input order.  With --csv or --parquet
    the text output is one line per file (the joints are in the files).
    """
    datasets = ("joints", "sections") if section_length is not None else ("joints",)
    _run_job(
        FaultsJob, files, command="faults", datasets=datasets,
        elevation_unit=elevation_unit, distance_unit=distance_unit, units=units,
        as_json=as_json, csv_out=csv_out, parquet_dir=parquet_dir, plot_dir=plot_dir,
        workers=workers, scheduler=scheduler, resume=resume, quiet=quiet,
        slab_length=slab_length,
        channels=tuple(channels),
        model=model,
        contact_length=contact_length,
        section_length=section_length,
        assume_jointed=assume_jointed,
        xlsx=xlsx, pdf=pdf,
    )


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
    cwd: str | None = None
    pdf: bool = False
    #: (path, name) pairs: the name records and reports give a path (the web app's uploads).
    shown: tuple[tuple[str, str], ...] = ()

    def __call__(self, path: str) -> Any:
        """Process one file; returns a :class:`jointride.batch.FileOutput`."""
        import pandas as pd

        from ..batch import _type_name
        from ..profiles.faults import fault_survey
        from ..units import to_us

        slab_length, contact_length, model = self.slab_length, self.contact_length, self.model
        profile, out, names = _open_job_file(self, path)
        path = dict(self.shown).get(path, path)  # from here on, the name to show
        from ..profiles.quality import quality_report, warnings_column
        from ..profiles.segments import channel_iri

        assume_jointed, section_length = self.assume_jointed, self.section_length
        # each channel's IRI once: the quality checks and the model explanation share it
        iris: dict[str, Any] = {}
        for name in names:
            try:
                iris[name] = channel_iri(profile.channel(name), profile.spacing, channel=name)
            except InputError:  # reported by the quality checks and the survey
                pass
        qual = quality_report(profile, channels=names, iri=iris)  # said before a long survey
        if self.text != "none":
            out.notes += [f"jointride: {path}: warning: {w.message}" for w in qual.warnings]
        per: dict[str, dict[str, Any]] = {}
        frames = []
        joints_for_plot = []
        surveys: dict[str, Any] = {}
        for name in names:
            try:
                survey = fault_survey(profile.channel(name), profile.spacing,
                                      slab_length=slab_length, assume_jointed=assume_jointed)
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
            joints_for_plot.append(survey.joints + profile.start)
        if not frames:
            raise InputError("; ".join(d["error"] for d in per.values()))
        out.n_samples = int(profile.elevation.shape[0]) * len(names)
        doc: dict[str, Any] = {"source": path, "start_m": float(profile.start), "channels": per,
                               **qual.to_dict()}
        if isinstance(profile.metadata.get("resampled"), dict):
            doc["resampled"] = _resample_note(profile.metadata["resampled"])
        sec = None
        if section_length is not None:
            sec = _sections(profile, names, surveys, section_length)
            doc["sections"] = sec.to_dict()
        if self.pdf:
            try:
                from ..export.pdf import faults_pdf
                from ..profiles.faults import FAULT_THRESHOLDS_MM
                from ..units import MM_PER_M

                out.reports["pdf"] = faults_pdf(
                    profile, doc, units=self.units,
                    thresholds=[t / MM_PER_M for t in FAULT_THRESHOLDS_MM[:1]])
            except Exception as exc:  # as for the plots: the results still print
                out.output_errors.append(f"pdf: {_type_name(exc)}: {exc}")
        if self.units == "us":
            doc = to_us(doc)
            for d in doc["channels"].values():  # the verdict sentence's slab length too
                ev = d.get("joint_evidence") or {}
                if ev.get("reason"):
                    ev["reason"] = _verdict(ev, self.units)
        if self.text == "full":
            out.text = _fault_text(path, doc["channels"], self.units)
            if "sections" in doc:
                out.text += _section_text(doc["sections"], self.units)
        elif self.text == "compact":
            out.compact = _fault_compact(path, doc["channels"], self.units)
        if self.record:
            out.record = doc
        if self.tables:
            frame = pd.concat(frames, ignore_index=True)
            frame["warnings"] = warnings_column(qual.warnings)
            frame["notes"] = warnings_column(qual.notes)
            out.tables["joints"] = to_us(frame) if self.units == "us" else frame
            if sec is not None:
                sec_frame = sec.to_frame()
                sec_frame.insert(0, "source", path)
                out.tables["sections"] = to_us(sec_frame) if self.units == "us" else sec_frame
        if self.plot:
            try:
                from ..plotting.measured import plot_profile

                idx = [profile.channels.index(n) for n in names]
                ax = plot_profile(
                    profile.distance,
                    profile.elevation[:, idx],
                    labels=names,
                    joints=joints_for_plot[0] if joints_for_plot else None,
                    units=self.units,
                )
                out.files = {"joints": _png(ax.figure)}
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


__all__ = ["FaultsJob", "IriJob", "batch_options", "faults_command", "iri_command", "record_job"]
