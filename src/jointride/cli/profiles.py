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
import os
from pathlib import Path
from typing import Any

import click

from .. import params as schema
from ..batch import EXIT_STATUS_HELP
from ..errors import InputError
from ..jobs import (
    _LAYOUT_OPTIONS,
    FaultsJob,
    IriJob,
    _iri_fields,
    _stem,
    _unit_note_lines,
    file_units,
    record_job,
)
from .options import click_check, click_option, schema_options
from .reports import report_options

#: click callbacks: a value > 0, >= 0 (:func:`jointride.params.positive`, ``non_negative``).
_positive_callback = click_check(schema.positive)
_non_negative_callback = click_check(schema.non_negative)


def _writable(ctx: Any, param: Any, value: Any) -> Any:
    """An output path whose directory exists, checked before any file is processed."""
    if value is not None:
        directory = os.path.dirname(os.path.abspath(value))
        if not os.path.isdir(directory):
            raise click.BadParameter(f"{value!r}: directory {directory!r} does not exist",
                                     ctx=ctx, param=param)
    return value


# --------------------------------------------------------------------------- iri


def _file_units(elevation_unit: str | None, distance_unit: str | None,
                layout: dict[str, Any] | None = None) -> dict[str, Any]:
    """:func:`jointride.jobs.file_units`, the layout options from the running command.

    The text-layout options (--spacing, --distance-column, --columns, --delimiter,
    --resample) are those :func:`file_options` keeps in the click context (or ``layout``).
    """
    if layout is None:
        ctx = click.get_current_context(silent=True)
        layout = dict(ctx.meta.get(_LAYOUT_KEY, {})) if ctx is not None else {}
    return file_units(elevation_unit, distance_unit, layout)


_LAYOUT_KEY = "jointride.file_layout"


def _unit_notes(profile: Any) -> None:
    """Say on stderr when a file's units were assumed (a wrong unit scales IRI 25-1000x)."""
    for line in _unit_note_lines(profile):
        click.echo(line, err=True)


def file_options(channel_help: str, csv_help: str, units_help: str, plot_help: str) -> Any:
    """The options shared by the file commands: --channel, --json, --csv, --units, --plot.

    Also the file-layout options of CSV/text files (--spacing, --distance-column,
    --columns, --delimiter, --resample): they are taken out of the command's
    arguments and kept in the click context, where :func:`_file_units` finds them.

    Parameters
    ----------
    channel_help, csv_help, units_help, plot_help : str
        The help texts of --channel, --csv, --units and --plot.

    Returns
    -------
    callable
        The decorator adding the options to a command.
    """

    def decorate(func: Any) -> Any:
        @functools.wraps(func)
        def command(*args: Any, **kwargs: Any) -> Any:
            layout = {k: kwargs.pop(k, None) for k in _LAYOUT_OPTIONS}
            click.get_current_context().meta[_LAYOUT_KEY] = layout
            return func(*args, **kwargs)

        *reading, units = schema.file_options(channel_help, units_help)
        opts = [
            *(click_option(o) for o in reading),
            click.option("--json", "as_json", is_flag=True, help="Print the results as JSON."),
            click.option("--csv", "csv_out", type=click.Path(dir_okay=False), default=None,
                         callback=_writable, help=csv_help),
            click_option(units),
            click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None,
                         help=plot_help),
        ]
        for opt in reversed(opts):
            command = opt(command)
        return command

    return decorate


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
    """The options of the many-file commands: --workers, --scheduler, --parquet, --resume, -q.

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added.
    """
    opts = [
        click.option("--workers", type=click.IntRange(min=1), default=None, metavar="N",
                     help="Worker processes for the files [default: from the files' sizes, "
                     "up to all cores when a pool saves more than its start-up; "
                     "1 = in this process]."),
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


def _job_options(job: Any) -> str:
    """The options that shape a job's tables (not how it prints): the resume fingerprint."""
    import dataclasses

    if not dataclasses.is_dataclass(job):
        return type(job).__name__
    skip = {"plot", "text", "record", "cwd", "pdf", "shown"}
    return repr({f.name: getattr(job, f.name) for f in dataclasses.fields(job)
                 if f.name not in skip})


def _auto_workers(files: tuple[str, ...]) -> int:
    from ..batch import auto_workers

    return auto_workers(files)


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
    from ..batch import iter_results

    if resume and parquet_dir is None:
        raise click.UsageError("--resume needs --parquet DIR (the completed files are read "
                               "from there)")
    client = _connect(scheduler)
    if client is not None:
        job = _with_cwd(job)
    out = _Outputs(command, units, as_json, csv_out, parquet_dir, plot_dir, datasets,
                   len(files), quiet, xlsx, pdf)
    try:
        job = out.open(job)
        n_workers = _auto_workers(files) if workers is None else workers
        skip = out.sink.done if (resume and out.sink is not None) else None
        run = out.runner(job, client is None and n_workers > 1)
        for res in iter_results(files, run, workers=n_workers, scheduler=client, skip=skip):
            out.add(res)
        out.close()
    finally:
        out.abort()
        if client is not None:
            client.close()
    out.finish()


def _connect(scheduler: str | None) -> Any:
    """The Dask client of ``--scheduler``, or None without it."""
    from ..batch import connect

    if scheduler is None:
        return None
    try:
        return connect(scheduler)
    except InputError as exc:
        raise click.BadParameter(str(exc), param_hint="--scheduler") from None


def _with_cwd(job: Any) -> Any:
    """``job`` with this directory, for workers on other machines (relative paths)."""
    import dataclasses

    if dataclasses.is_dataclass(job) and not isinstance(job, type) and hasattr(job, "cwd"):
        return dataclasses.replace(job, cwd=os.getcwd())
    return job


class _Outputs:
    """The outputs of one run of a file command, written as each file's result arrives.

    :meth:`open` prepares them (Parquet sink, plot and PDF directories, CSV streams, the
    JSON document's head), :meth:`add` writes one file's result, :meth:`close` commits
    them (CSV renamed into place, workbook, JSON tail), :meth:`abort` drops what was not
    committed, :meth:`finish` prints the summary and exits with the batch's status.
    """

    def __init__(self, command: str, units: str, as_json: bool, csv_out: str | None,
                 parquet_dir: str | None, plot_dir: str | None, datasets: tuple[str, ...],
                 n_files: int, quiet: bool, xlsx: str | None, pdf: str | None) -> None:
        from ..batch import BatchResult, Progress
        from ..export.collect import WorkbookCollector
        from .reports import pdf_target

        self.command, self.units, self.as_json = command, units, as_json
        self.csv_out, self.parquet_dir, self.plot_dir = csv_out, parquet_dir, plot_dir
        self.datasets, self.xlsx = datasets, xlsx
        self.batch = BatchResult()
        self.sink: Any = None
        self.csvs: dict[str, Any] = {}  # dataset -> CsvStream: the first to --csv, others beside
        self.targets = {d: (csv_out if i == 0 else _dataset_csv(csv_out, d))
                        for i, d in enumerate(datasets)} if csv_out is not None else {}
        self.bar = Progress(n_files, enabled=False if quiet else None)
        self.pdf_to = pdf_target(pdf, n_files)
        self.book = WorkbookCollector(command, units) if xlsx is not None else None
        self.pdf_used: set[str] = set()
        self.used: set[str] = set()
        self.n_records = 0

    def fail(self, output: str, exc: BaseException | str, path: str = "") -> None:
        """Record an output that could not be written, and say so on stderr."""
        e = self.batch.add_output_failure(output, exc, path)
        kind = f"{e['error_type']}: " if e["error_type"] else ""
        where = f" (for {path})" if path else ""
        self.bar.echo(f"jointride: output {output} not written{where}: {kind}{e['error']}",
                      err=True)

    def _directory(self, path: str) -> bool:
        """Make an output directory and remove the files a killed run half-wrote."""
        from ..atomic import remove_stale_temps

        try:
            os.makedirs(path, exist_ok=True)
            remove_stale_temps(path)
        except OSError as exc:
            self.fail(path, exc)
            return False
        return True

    def open(self, job: Any) -> Any:
        """Prepare every output; returns ``job`` without the plots or PDFs that have no
        directory to go to."""
        import dataclasses

        from ..batch import CsvStream, ParquetSink

        if self.parquet_dir is not None:
            try:
                self.sink = ParquetSink(self.parquet_dir, self.datasets,
                                        options=_job_options(job))
            except InputError as exc:
                raise click.BadParameter(str(exc), param_hint="--parquet") from None
            except OSError as exc:
                self.fail(self.parquet_dir, exc)
        if self.plot_dir is not None and not self._directory(self.plot_dir):
            self.plot_dir = None
            job = dataclasses.replace(job, plot=self.book is not None and job.plot)
        if (self.pdf_to is not None and self.pdf_to[0] == "dir"
                and not self._directory(self.pdf_to[1])):
            self.pdf_to = None
            job = dataclasses.replace(job, pdf=False)
        for dataset, target in self.targets.items():
            try:
                self.csvs[dataset] = CsvStream(target)
            except (OSError, InputError) as exc:
                self.fail(target, exc)
        if self.as_json:
            click.echo(f'{{\n  "command": "{self.command}",\n  "units": "{self.units}",\n'
                       '  "files": [', nl=False)
        return job

    def runner(self, job: Any, in_workers: bool) -> Any:
        """What runs on each file: ``job``, writing its Parquet part itself in a worker."""
        if self.sink is not None and in_workers:  # parts written by workers
            from ..batch import WritingParquet

            return WritingParquet(job, self.sink, keep_tables=bool(self.csvs))
        return job

    def add(self, res: Any) -> None:
        """Write the outputs of one file's result (a failure is said on stderr)."""
        self.batch.add(res, keep=False)
        self.bar.update(res)
        if res.skipped:
            return
        if not res.ok:
            self.bar.echo(f"jointride: {res.path}: {res.error_type}: {res.error}", err=True)
            return
        out = res.value
        for line in out.notes:
            self.bar.echo(line, err=True)
        for msg in out.output_errors:
            self.fail(self.plot_dir or "plot", msg, res.path)
        self._plots(res.path, out)
        self._pdf(res.path, out)
        if self.book is not None:
            self.book.add(res.path, out.record, out.files, out.survey)
        self._tables(res.path, out)
        self._print(out)

    def _plots(self, path: str, out: Any) -> None:
        from ..batch import atomic_write_bytes

        if self.plot_dir is None or not out.files:
            return
        stem = _stem(path, self.used)
        for suffix, data in out.files.items():
            png = Path(self.plot_dir) / f"{stem}_{suffix}.png"
            try:
                atomic_write_bytes(png, data)
            except (OSError, InputError) as exc:
                self.fail(str(png), exc, path)
                break

    def _pdf(self, path: str, out: Any) -> None:
        from ..batch import atomic_write_bytes
        from .reports import pdf_file

        if self.pdf_to is None or "pdf" not in out.reports:
            return
        target = pdf_file(self.pdf_to, _stem(path, self.pdf_used))
        try:
            atomic_write_bytes(target, out.reports["pdf"])
        except (OSError, InputError) as exc:
            self.fail(target, exc, path)

    def _tables(self, path: str, out: Any) -> None:
        for dataset in [d for d in self.csvs if d in out.tables]:
            try:
                self.csvs[dataset].write(out.tables[dataset])
            except OSError as exc:
                self.fail(self.targets[dataset], exc)
                self.csvs.pop(dataset).abort()
        if self.sink is not None and out.parquet:  # written by the worker, or failed there
            self.fail(self.parquet_dir or "", out.parquet, path)
        elif self.sink is not None and out.parquet is None:
            try:
                self.sink.write(path, out.tables)
            except (OSError, InputError) as exc:
                self.fail(self.parquet_dir or "", exc, path)
                self.sink = None

    def _print(self, out: Any) -> None:
        import json

        from ..batch import json_ready

        if self.as_json and out.record is not None:
            text = json.dumps(json_ready(out.record), indent=2, allow_nan=False)
            sep = "," if self.n_records else ""
            click.echo(sep + "\n" + "\n".join("    " + ln for ln in text.splitlines()),
                       nl=False)
            self.n_records += 1
        elif not self.as_json:
            for line in out.text or ([out.compact] if out.compact else []):
                self.bar.echo(line)

    def close(self) -> None:
        """Commit the CSV files and the workbook, and end the JSON document."""
        import json

        from ..batch import json_ready

        self.bar.close()
        for dataset in list(self.csvs):
            csv_now = self.csvs.pop(dataset)
            if csv_now.rows == 0:
                csv_now.abort()
                if dataset == self.datasets[0]:
                    why = "no rows" if self.batch.n_processed else "no file was processed"
                    click.echo(f"jointride: no CSV written to {self.csv_out}: {why}", err=True)
            else:
                try:
                    csv_now.commit()
                except OSError as exc:
                    self.fail(self.targets[dataset], exc)
        if self.book is not None and self.xlsx is not None:
            try:
                self.book.write(self.xlsx, self.batch.to_dict())
            except (OSError, InputError) as exc:
                self.fail(self.xlsx, exc)
        if self.as_json:
            tail = json.dumps(json_ready(self.batch.to_dict()), indent=2).replace("\n", "\n  ")
            click.echo(("\n  ]" if self.n_records else "]") + f',\n  "batch": {tail}\n}}')

    def abort(self) -> None:
        """Drop the CSV files not committed (an interrupted or failed run)."""
        self.bar.close()
        for csv_left in self.csvs.values():
            csv_left.abort()

    def finish(self) -> None:
        """The summary line on stderr, and the batch's exit status."""
        batch = self.batch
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
    the plots, for up to :data:`jointride.export.collect.XLSX_PLOT_FILES` files); ``--pdf``
    the reports.
    """
    from ..export.collect import XLSX_PLOT_FILES
    from .reports import pdf_target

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
@schema_options(schema.IRI_FIRST)
@file_options(*IRI_HELP)
@schema_options(schema.IRI_LAST)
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


# --------------------------------------------------------------------------- faults


def _dataset_csv(csv_out: str, dataset: str) -> str:
    """A second table's CSV beside the first: ``x.csv`` -> ``x_sections.csv``."""
    root, ext = os.path.splitext(csv_out)
    return f"{root}_{dataset}{ext or '.csv'}"


@click.command("faults", epilog=EXIT_STATUS_HELP)
@click.argument("files", nargs=-1, required=True, type=click.Path())
@schema_options(schema.FAULTS_FIRST)
@file_options(*FAULTS_HELP)
@schema_options(schema.FAULTS_LAST)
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
    pattern: tuple[float, ...] | None = None,
    cracks: bool = True,
    section_faults: str = "joints+cracks",
    pair: bool = True,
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
        pattern=pattern, cracks=cracks, section_cracks=section_faults == "joints+cracks",
        pair=pair,
        xlsx=xlsx, pdf=pdf,
    )


__all__ = ["FaultsJob", "IriJob", "batch_options", "faults_command", "iri_command", "record_job"]
