"""Processing many profile files: one bad file never stops the others.

:func:`iter_results` applies a function to each path independently and yields
one :class:`FileResult` per path, in input order, as soon as it is known.  The
work runs in this process (``workers=1``), in a pool of worker processes
(``workers=N``) or on a Dask distributed cluster (``scheduler="tcp://host:port"``);
the results are the same in all three.  Any exception a file raises (of any
type: :class:`~jointride.errors.FormatError`, :class:`MemoryError`,
:class:`OverflowError`, a plotting error, ...) is caught at the file boundary and
recorded with its type and message; the batch goes on.  A worker process that
dies (killed, out of memory) loses no result: the files it held are run again,
one at a time, and a file that kills a worker on its own is reported as failed.
:func:`process_files` collects a :class:`BatchResult` from it.

Outputs are written atomically (:func:`atomic_write_text`): a temporary file in
the destination directory, flushed and fsync'ed, then ``os.replace``'d onto
the target, so a reader never sees a half-written CSV/JSON/Parquet part and an
interrupted run leaves the previous file intact.  :class:`ParquetSink` writes
one part per file as results arrive, with a manifest entry written last, so
``resume=True`` skips the files already complete.

Exit status of the file commands (:data:`EXIT_STATUS_HELP`): 0 all files
processed and all outputs written; 1 some input files failed (each reported,
the others done); 2 invalid command line or option value (nothing run);
3 an output could not be written (results computed are still printed);
130 interrupted.

The package's modules: :mod:`.results` (exit codes, :class:`FileResult`,
:class:`BatchResult`), :mod:`.run` (the driver), :mod:`.backends` (serial, process
pool, Dask), :mod:`.progress`, :mod:`.sinks` (CSV stream, Parquet parts),
:mod:`.outputs` (JSON and CSV files) and :mod:`.warm` (:func:`warm_up`, compiling the
kernels ahead of a batch).
"""

from __future__ import annotations

from ..atomic import atomic_write_bytes, atomic_write_text
from ..units import json_ready
from .backends import (
    auto_workers,
    connect,
    default_workers,
    estimate_file_seconds,
    limit_threads,
    pick_workers,
    run_chunk,
    run_one,
)
from .outputs import dumps_json, write_frame_csv, write_json
from .progress import Progress
from .results import (
    EXIT_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_OUTPUT,
    EXIT_STATUS_HELP,
    EXIT_USAGE,
    FILE_ERRORS,
    BatchResult,
    FileResult,
)
from .run import COMPILED_MIN_FILES, check_input_file, iter_results, process_files
from .sinks import CsvStream, FileOutput, ParquetSink, WritingParquet
from .warm import warm_up

__all__ = [
    "COMPILED_MIN_FILES",
    "EXIT_INPUT",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_OUTPUT",
    "EXIT_STATUS_HELP",
    "EXIT_USAGE",
    "FILE_ERRORS",
    "BatchResult",
    "CsvStream",
    "FileOutput",
    "FileResult",
    "ParquetSink",
    "Progress",
    "WritingParquet",
    "atomic_write_bytes",
    "atomic_write_text",
    "auto_workers",
    "check_input_file",
    "connect",
    "default_workers",
    "dumps_json",
    "estimate_file_seconds",
    "iter_results",
    "json_ready",
    "limit_threads",
    "pick_workers",
    "process_files",
    "run_chunk",
    "run_one",
    "warm_up",
    "write_frame_csv",
    "write_json",
]
