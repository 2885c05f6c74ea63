"""What a batch gives: the exit codes of the file commands and the per-file and whole results.

:class:`FileResult` is one file's outcome (its value, or the error's type and message);
:class:`BatchResult` the batch's (every file, the output failures, the exit code).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

#: Exceptions that mark a *file* as bad (recorded, batch continues): all of them.
#: ``KeyboardInterrupt`` and ``SystemExit`` are not ``Exception`` and still stop the run.
FILE_ERRORS: tuple[type[BaseException], ...] = (Exception,)


#: Process exit status: everything done.
EXIT_OK = 0


#: Process exit status: some input files failed (each reported, the others done).
EXIT_INPUT = 1


#: Process exit status: invalid command line or option value (nothing run; click's own).
EXIT_USAGE = 2


#: Process exit status: an output (``--csv``, ``--json`` file, ``--parquet``, ``--plot``)
#: could not be written; the results computed are still printed.  Takes precedence over 1.
EXIT_OUTPUT = 3


#: Process exit status: interrupted (Ctrl-C; 128 + SIGINT).  Outputs being written are
#: left as they were (temporary files removed), Parquet parts already complete are kept.
EXIT_INTERRUPTED = 130


EXIT_STATUS_HELP = (
    "Exit status: 0 all files processed and all outputs written; "
    "1 some input files failed (each reported on stderr, the others done); "
    "2 invalid command line or option value (nothing run); "
    "3 an output could not be written (results computed are still printed); "
    "130 interrupted."
)


@dataclass
class FileResult:
    """Outcome for one file.

    Parameters
    ----------
    path : str
        The input file.
    ok : bool
        The file was processed (or skipped) without error.
    value : Any
        What the function returned (None on failure or when skipped).
    error : str
        The reason, ``""`` on success.
    error_type : str
        Exception class name, ``""`` on success.
    skipped : bool
        True when the file was already complete (``resume``) and was not run.
    samples : int
        Elevation values processed, from the value's ``n_samples`` attribute (progress).

    Examples
    --------
    >>> FileResult("a.erd", False, error="line 3: not a number", error_type="FormatError")
    ... # doctest: +ELLIPSIS
    FileResult(path='a.erd', ok=False, value=None, error='line 3: not a number', ...)
    """

    path: str
    ok: bool
    value: Any = None
    error: str = ""
    error_type: str = ""
    skipped: bool = False
    samples: int = 0

    def to_dict(self) -> dict[str, Any]:
        """The outcome without the value: ``path``, ``ok``, ``error``, ``error_type``.

        Returns
        -------
        dict
            JSON-ready keys ``path``, ``ok``, ``error``, ``error_type``.

        Examples
        --------
        >>> FileResult("a.erd", True, value=1.25).to_dict()
        {'path': 'a.erd', 'ok': True, 'error': '', 'error_type': ''}
        """
        return {
            "path": self.path,
            "ok": self.ok,
            "error": self.error,
            "error_type": self.error_type,
        }


@dataclass
class BatchResult:
    """Outcomes of a batch: counts, failures, and (when kept) every result in input order.

    Parameters
    ----------
    results : list of FileResult
        Every result, in input order (only when the batch keeps them; the CLI does not).
    failures : list of FileResult
        Input files that failed, without their values.
    output_failures : list of dict
        Outputs that could not be written: ``path`` (input file or ""), ``output``,
        ``error``, ``error_type``.
    n_files, n_processed, n_skipped : int
        Files seen, processed without error, and skipped (already complete).
    samples : int
        Elevation values processed in all files.

    Examples
    --------
    >>> batch = BatchResult()
    >>> batch.add(FileResult("a.erd", True, value=1.0, samples=100))
    >>> batch.add(FileResult("b.erd", False, error="empty file", error_type="FormatError"))
    >>> batch.summary(), batch.exit_code, batch.samples
    ('2 files: 1 processed, 1 failed', 1, 100)
    """

    results: list[FileResult] = field(default_factory=list)
    failures: list[FileResult] = field(default_factory=list)
    output_failures: list[dict[str, str]] = field(default_factory=list)
    n_files: int = 0
    n_processed: int = 0
    n_skipped: int = 0
    samples: int = 0

    def add(self, res: FileResult, keep: bool = True) -> None:
        """Count one result (and keep it in :attr:`results` if ``keep``).

        Parameters
        ----------
        res : FileResult
            The outcome of one file.
        keep : bool
            Keep ``res`` in :attr:`results` (failures are always kept, without values).

        Returns
        -------
        None
        """
        self.n_files += 1
        if res.skipped:
            self.n_skipped += 1
        elif res.ok:
            self.n_processed += 1
            self.samples += res.samples
        else:
            self.failures.append(FileResult(res.path, False, None, res.error, res.error_type))
        if keep:
            self.results.append(res)

    def add_output_failure(self, output: str, exc: BaseException | str, path: str = "") -> dict:
        """Record that ``output`` (a file or folder) could not be written.

        Parameters
        ----------
        output : str
            The output file or folder.
        exc : BaseException or str
            The error, or its text.
        path : str
            The input file the output was for (``""``: the whole batch).

        Returns
        -------
        dict
            The entry added to :attr:`output_failures`: ``path``, ``output``, ``error``,
            ``error_type``.

        Examples
        --------
        >>> batch = BatchResult()
        >>> batch.add_output_failure("out.csv", PermissionError("read-only"))["error_type"]
        'PermissionError'
        >>> batch.exit_code
        3
        """
        if isinstance(exc, BaseException):
            entry = {"path": path, "output": output, "error": _reason(exc),
                     "error_type": _type_name(exc)}
        else:
            entry = {"path": path, "output": output, "error": exc, "error_type": ""}
        self.output_failures.append(entry)
        return entry

    @property
    def succeeded(self) -> list[FileResult]:
        """Kept results of the files processed (not skipped)."""
        return [r for r in self.results if r.ok and not r.skipped]

    @property
    def ok(self) -> bool:
        """True if every file succeeded and every output was written."""
        return not self.failures and not self.output_failures

    @property
    def exit_code(self) -> int:
        """Process exit status: 3 if an output failed, else 1 if a file failed, else 0."""
        if self.output_failures:
            return EXIT_OUTPUT
        return EXIT_INPUT if self.failures else EXIT_OK

    def summary(self) -> str:
        """One line, e.g. ``"3 files: 2 processed, 1 failed"``.

        Returns
        -------
        str
            Counts of files processed, failed, skipped and outputs not written.
        """
        n = self.n_files
        text = (f"{n} file{'s' if n != 1 else ''}: {self.n_processed} processed, "
                f"{len(self.failures)} failed")
        if self.n_skipped:
            text += f", {self.n_skipped} skipped (already complete)"
        if self.output_failures:
            k = len(self.output_failures)
            text += f"; {k} output{'s' if k != 1 else ''} not written"
        return text

    def to_dict(self) -> dict[str, Any]:
        """Counts and failures as a JSON-ready dictionary.

        Returns
        -------
        dict
            ``n_files``, ``n_processed``, ``n_failed``, ``n_skipped``, ``failures`` (list
            of :meth:`FileResult.to_dict`) and ``output_failures``.

        Examples
        --------
        >>> BatchResult().to_dict()["n_failed"]
        0
        """
        return {
            "n_files": self.n_files,
            "n_processed": self.n_processed,
            "n_failed": len(self.failures),
            "n_skipped": self.n_skipped,
            "failures": [r.to_dict() for r in self.failures],
            "output_failures": list(self.output_failures),
        }


def _type_name(exc: BaseException) -> str:
    """The exception's class name, or its first public base (numpy's ``_ArrayMemoryError``)."""
    for cls in type(exc).__mro__:
        if not cls.__name__.startswith("_"):
            return cls.__name__
    return type(exc).__name__  # pragma: no cover


def _reason(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror if exc.filename is None else f"{exc.strerror}: {exc.filename}"
    return str(exc) or _type_name(exc)
