"""Where a batch's tables go as results arrive: one CSV stream, Parquet parts with a manifest.

Every part is written atomically; a Parquet manifest entry is written last, so a resumed
run (``resume=True``) skips exactly the files whose parts are complete.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..atomic import atomic_write, remove_stale_temps
from ..errors import InputError
from .results import _type_name


@dataclass
class FileOutput:
    """What a command computes for one file, ready to be written by the driver.

    Parameters
    ----------
    n_samples : int
        Elevation values processed (progress: samples per second).
    text : list of str
        The full text report.
    compact : str
        One line for the file (text output when tables go to --csv/--parquet).
    record : dict or None
        The JSON record of the file.
    tables : dict of str to DataFrame
        Rows per dataset (``"segments"``, ``"joints"``), with a ``source`` column.
    files : dict of str to bytes
        Rendered outputs (plots) by name suffix, written by the driver.
    output_errors : list of str
        Outputs that could not be rendered (e.g. a plot whose labels do not parse).
    notes : list of str
        Lines for stderr (assumed units, ...).
    reports : dict of str to bytes
        Report documents by kind (``"pdf"``), written by the driver (``--pdf``).
    parquet : str or None
        Set where the worker wrote the file's Parquet parts itself
        (:class:`WritingParquet`): ``""`` when written, else why not; None otherwise.
    survey : dict of str to str
        The title and survey date of the file's header
        (:func:`jointride.export.collect.survey_header`), for the reports.
    """

    n_samples: int = 0
    text: list[str] = field(default_factory=list)
    compact: str = ""
    record: dict[str, Any] | None = None
    tables: dict[str, Any] = field(default_factory=dict)
    files: dict[str, bytes] = field(default_factory=dict)
    output_errors: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    reports: dict[str, bytes] = field(default_factory=dict)
    parquet: str | None = None
    survey: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class WritingParquet:
    """A per-file job that also writes its file's Parquet parts, in the worker that ran it.

    With worker processes on this machine, writing the parts where the rows were made
    spares the parent process the conversion, the write and the fsync of every part (and
    the transfer of the tables), which it would otherwise do for all files on one core
    while the workers wait for it. The parts and the manifest entry are written exactly
    as :meth:`ParquetSink.write` writes them (atomically, the entry last). Not for a Dask
    cluster, whose workers may not see the directory: there the parent writes.

    Parameters
    ----------
    job : callable
        The per-file job; returns a :class:`FileOutput`.
    sink : ParquetSink
        Where the parts go (created by the parent, which made the folders).
    keep_tables : bool
        Keep the tables in the output (the parent also writes them to a CSV).

    Examples
    --------
    >>> import tempfile, pandas as pd
    >>> def job(path):
    ...     return FileOutput(tables={"segments": pd.DataFrame({"iri_m_per_km": [1.0]})})
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = WritingParquet(job, ParquetSink(d, ["segments"]), keep_tables=False)("a.erd")
    ...     (out.parquet, out.tables)
    ('', {})
    """

    job: Callable[[str], Any]
    sink: ParquetSink
    keep_tables: bool

    def __call__(self, path: str) -> Any:
        """Run the job on ``path``, then write its Parquet parts; returns its output."""
        return self.store(path, self.job(path))

    @property
    def preload(self) -> tuple[str, ...]:
        """What its workers import ahead (:func:`jointride.batch.backends.job_preload`):
        pandas and pyarrow for the parts, and the job's own."""
        from .backends import job_preload

        return ("pandas", "pyarrow.parquet", *job_preload(self.job))

    def stages(self) -> tuple[Callable[[str], Any], Callable[[str, Any], Any]]:
        """The two halves of a call: the job (``path -> output``) and :meth:`store`.

        :func:`jointride.batch.run_chunk` runs them as a pipeline in a worker: a file's
        parts are written (and fsync'ed, a few milliseconds of waiting on the disk)
        while the next file of the task is analysed.

        Returns
        -------
        tuple of callable
            ``(job, store)``; ``store(path, job(path))`` is ``self(path)``.
        """
        return self.job, self.store

    def store(self, path: str, out: Any) -> Any:
        """Write the Parquet parts of ``out`` (the job's output for ``path``); returns it.

        Parameters
        ----------
        path : str
            The input file.
        out : Any
            What the job returned; only a :class:`FileOutput` has parts to write.

        Returns
        -------
        Any
            ``out``, with :attr:`FileOutput.parquet` set (``""`` or why the parts were
            not written) and, unless ``keep_tables``, its tables dropped.
        """
        if isinstance(out, FileOutput):
            try:
                self.sink.write(path, out.tables)
                out.parquet = ""
            except (OSError, InputError) as exc:  # InputError: jointride.atomic's checks
                out.parquet = f"{_type_name(exc)}: {exc}"
            if not self.keep_tables:
                out.tables = {}
        return out


class CsvStream:
    """One CSV file written as results arrive, atomically renamed into place at the end.

    Rows go to a temporary file beside ``path``; :meth:`commit` renames it onto ``path``,
    :meth:`abort` removes it.  Columns are those of the first table written.  Leftover
    temporary files of an interrupted run for the same target are removed on opening.

    Parameters
    ----------
    path : path-like
        The target CSV file; its directory must exist.

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> import pandas as pd
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = CsvStream(os.path.join(d, "iri.csv"))
    ...     out.write(pd.DataFrame({"source": ["a.erd"], "iri_m_per_km": [1.25]}))
    ...     out.write(pd.DataFrame({"iri_m_per_km": [2.5], "source": ["b.erd"]}))
    ...     out.commit()
    ...     print(pathlib.Path(os.path.join(d, "iri.csv")).read_text().split())
    ['source,iri_m_per_km', 'a.erd,1.25', 'b.erd,2.5']
    """

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = os.fspath(path)
        self.rows = 0
        self._columns: list[str] | None = None
        directory = os.path.dirname(os.path.abspath(self.path)) or "."
        remove_stale_temps(directory, os.path.basename(self.path))
        self._cm: Any = atomic_write(self.path, "w", encoding="utf-8", newline="")
        self._handle = self._cm.__enter__()

    def write(self, frame: Any) -> None:
        """Append the rows of a DataFrame (the header with the first).

        Parameters
        ----------
        frame : pandas.DataFrame
            Rows to append; columns are matched by name to those of the first frame.

        Returns
        -------
        None
        """
        if self._columns is None:
            self._columns = [str(c) for c in frame.columns]
            header = True
        else:
            frame = frame.reindex(columns=self._columns)
            header = False
        self._handle.write(frame.to_csv(index=False, header=header))
        self.rows += len(frame)

    def commit(self) -> None:
        """Flush, fsync and rename onto the target."""
        cm, self._cm = self._cm, None
        if cm is not None:
            cm.__exit__(None, None, None)

    def abort(self) -> None:
        """Remove the temporary file; an existing target is left as it was."""
        cm, self._cm = self._cm, None
        if cm is not None:
            err = RuntimeError("aborted")
            with contextlib.suppress(BaseException):
                cm.__exit__(RuntimeError, err, None)


def _part_key(path: str) -> str:
    return hashlib.sha1(os.path.abspath(path).encode("utf-8", "surrogateescape")).hexdigest()[:16]


def _safe_stem(path: str) -> str:
    stem = os.path.splitext(os.path.basename(path))[0] or "profile"
    keep = "".join(c if c.isalnum() or c in "-_" else "_" for c in stem)
    return keep[:60] or "profile"


class ParquetSink:
    """Parquet datasets written one part per file, atomically, with a manifest written last.

    ``directory/<dataset>/part-<stem>-<key>.parquet`` holds one file's rows of each dataset
    (``segments``, ``joints``, ...), with a ``source`` column; the whole folder reads as one
    dataset (``pyarrow.dataset.dataset(directory / "segments")``, ``pandas.read_parquet``).
    Each part goes to a hidden temporary name and is renamed into place, so no
    half-written part is ever visible under its final name (readers skip names starting
    with ``.`` or ``_``).  ``directory/_manifest/<key>.json`` is written after all of a
    file's parts: it marks the file complete (its size and modification time are recorded,
    so a changed file is run again; so are the options, so a run with other options does
    not take the old parts as its own).  ``<dataset-names>`` is the datasets joined by
    ``+``: ``iri`` and ``faults`` can share one directory.

    Parameters
    ----------
    directory : path-like
        Created if missing.
    datasets : sequence of str
        Dataset names (sub-folders).
    options : str
        What produced the rows (e.g. the command's options); part of completeness.
    """

    def __init__(self, directory: str | os.PathLike, datasets: Sequence[str],
                 options: str = "") -> None:
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise InputError(f"parquet={os.fspath(directory)!r}: needs pyarrow "
                             "(pip install \"jointride[parquet]\")") from None
        self.directory = os.fspath(directory)
        self.datasets = tuple(datasets)
        self.options = options
        self._manifest = os.path.join("_manifest", "+".join(self.datasets))
        for sub in (*self.datasets, self._manifest):
            folder = os.path.join(self.directory, sub)
            os.makedirs(folder, exist_ok=True)
            remove_stale_temps(folder)

    def _marker(self, path: str) -> str:
        return os.path.join(self.directory, self._manifest, _part_key(path) + ".json")

    def done(self, path: str) -> bool:
        """True if ``path`` is complete in the datasets and unchanged since.

        Parameters
        ----------
        path : str
            The input file.

        Returns
        -------
        bool
            Its manifest entry exists, matches the file's size, modification time and
            the options, and names parts that all exist.
        """
        try:
            with open(self._marker(path), encoding="utf-8") as handle:
                entry = json.load(handle)
            st = os.stat(path)
        except (OSError, ValueError):
            return False
        if entry.get("size") != st.st_size or entry.get("mtime_ns") != st.st_mtime_ns:
            return False
        if entry.get("options", "") != self.options:
            return False
        return all(os.path.exists(os.path.join(self.directory, part))
                   for part in entry.get("parts", []))

    def write(self, path: str, tables: dict[str, Any]) -> None:
        """Write one file's tables (a part per non-empty dataset), then its manifest entry.

        Parameters
        ----------
        path : str
            The input file the rows come from.
        tables : dict of str to pandas.DataFrame
            Rows per dataset name; a missing or empty one removes the file's old part.

        Returns
        -------
        None
        """
        import pyarrow as pa
        import pyarrow.parquet as pq

        key = _part_key(path)
        name = f"part-{_safe_stem(path)}-{key}.parquet"
        parts, rows = [], {}
        for ds in self.datasets:
            frame = tables.get(ds)
            target = os.path.join(self.directory, ds, name)
            if frame is None or len(frame) == 0:
                rows[ds] = 0
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(target)  # a part from an earlier run of a changed file
                continue
            if "source" not in frame.columns:
                frame = frame.copy()
                frame.insert(0, "source", path)
            table = pa.Table.from_pandas(frame, preserve_index=False)
            with atomic_write(target, "wb") as handle:
                pq.write_table(table, handle)
            parts.append(os.path.join(ds, name))
            rows[ds] = len(frame)
        size: int | None
        mtime: int | None
        try:
            st = os.stat(path)
            size, mtime = st.st_size, st.st_mtime_ns
        except OSError:  # the file lives on the workers only
            size = mtime = None
        entry = {"source": path, "size": size, "mtime_ns": mtime, "options": self.options,
                 "parts": parts, "rows": rows}
        # The parts are on disk (fsync'ed) before the entry names them; the entry itself
        # needs no fsync: lost on a power loss, the file is only run again.
        with atomic_write(self._marker(path), "w", fsync=False, encoding="utf-8") as handle:
            handle.write(json.dumps(entry) + "\n")
