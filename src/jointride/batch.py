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
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from .atomic import atomic_write, atomic_write_bytes, atomic_write_text, remove_stale_temps
from .errors import InputError
from .units import json_ready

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

#: Environment variables that cap the threads of BLAS/OpenMP/numba in a worker process.
THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
              "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS",
              "NUMBA_NUM_THREADS")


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


def check_input_file(path: str) -> None:
    """Raise :class:`~jointride.errors.InputError` unless ``path`` is a readable regular file.

    A directory, FIFO, device or missing path is refused by name before it is opened
    (a FIFO would block, ``/dev/zero`` never ends): :func:`jointride.io.text.check_regular_file`.

    Parameters
    ----------
    path : str
        The input file.

    Returns
    -------
    None

    Raises
    ------
    InputError
        Naming the path and what it is (missing, a directory, a FIFO ...).
    """
    from .io.text import check_regular_file

    check_regular_file(path)


# --------------------------------------------------------------------------- the driver


_THREADS_LIMITED = False


def limit_threads() -> None:
    """Cap BLAS, OpenMP and numba at one thread in this (worker) process.

    Parallelism comes from the worker processes, one per core; a multi-threaded BLAS in
    each would oversubscribe the cores (and tiny matrices are slower threaded anyway).
    Sets the usual environment variables for libraries loaded later, and limits the
    ones already loaded (threadpoolctl, numba).
    """
    global _THREADS_LIMITED
    if _THREADS_LIMITED:
        return
    for name in THREAD_ENV:
        os.environ[name] = "1"
    with contextlib.suppress(ImportError):
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=1)
    if "numba" in sys.modules:
        with contextlib.suppress(Exception):
            sys.modules["numba"].set_num_threads(1)
    _THREADS_LIMITED = True


def run_one(func: Callable[[str], Any], path: str,
            catch: tuple[type[BaseException], ...] = FILE_ERRORS) -> FileResult:
    """Run ``func(path)`` and turn any exception in ``catch`` into a failed :class:`FileResult`.

    Parameters
    ----------
    func : callable
        Called with ``path``; its return value becomes :attr:`FileResult.value`.
    path : str
        The input file.
    catch : tuple of exception types
        Errors that mark the file as bad [default: every ``Exception``].

    Returns
    -------
    FileResult
        ``ok=True`` with the value, or ``ok=False`` with the error's message and type.

    Examples
    --------
    >>> run_one(len, "abc.erd").value
    7
    >>> res = run_one(float, "abc.erd")
    >>> res.ok, res.error_type
    (False, 'ValueError')
    """
    try:
        value = func(path)
    except catch as exc:  # a bad file: record and carry on
        return FileResult(path, False, None, _reason(exc), _type_name(exc))
    samples = getattr(value, "n_samples", 0)
    return FileResult(path, True, value,
                      samples=int(samples) if isinstance(samples, int) else 0)


def run_chunk(func: Callable[[str], Any], paths: Sequence[str],
              catch: tuple[type[BaseException], ...] = FILE_ERRORS) -> list[FileResult]:
    """The task a worker runs: :func:`run_one` on each path, with threads capped at one.

    Parameters
    ----------
    func : callable
        Called with each path.
    paths : sequence of str
        The input files of this task.
    catch : tuple of exception types
        Errors that mark a file as bad.

    Returns
    -------
    list of FileResult
        One per path, in order.
    """
    limit_threads()
    if "threadpoolctl" in sys.modules:  # BLAS loaded since the first call (scipy.linalg)
        with contextlib.suppress(Exception):
            sys.modules["threadpoolctl"].threadpool_limits(limits=1)
    return [run_one(func, p, catch) for p in paths]


def default_workers() -> int:
    """Cores available to this process.

    Returns
    -------
    int
        CPU cores this process may run on (its affinity mask), at least 1.

    Examples
    --------
    >>> default_workers() >= 1
    True
    """
    with contextlib.suppress(AttributeError, OSError):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def _chunks(paths: list[str], size: int) -> list[list[str]]:
    return [paths[i:i + size] for i in range(0, len(paths), size)]


def _default_chunksize(n: int, workers: int) -> int:
    """Files per task: enough to amortise the task overhead, small enough to balance."""
    return max(1, min(16, n // max(1, workers * 8)))


def _failed_chunk(chunk: Sequence[str], exc: BaseException, what: str) -> list[FileResult]:
    msg = f"{what}: {_reason(exc)}"
    return [FileResult(p, False, None, msg, _type_name(exc)) for p in chunk]


def _iter_serial(paths: list[str], func: Callable[[str], Any],
                 catch: tuple[type[BaseException], ...]) -> Iterator[FileResult]:
    # BLAS at one thread while a file runs, as in the workers: per-file linear algebra is
    # tiny (6x6 matrices), where threads only cost, and the results then do not depend on
    # where the file ran.  numba's own threads (the parallel kernels) are left alone.
    # The libraries are scanned again only when modules were imported since (a scan reads
    # every loaded shared object: about 1.5 ms, more than the limit itself).
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        ThreadpoolController = None
    controller: Any = None
    n_modules = -1
    for p in paths:
        if ThreadpoolController is None:
            res = run_one(func, p, catch)
        else:
            if controller is None or len(sys.modules) != n_modules:
                controller, n_modules = ThreadpoolController(), len(sys.modules)
            with controller.limit(limits=1, user_api="blas"):
                res = run_one(func, p, catch)
        yield res


_FORKSERVER_READY = False


def _mp_context() -> Any:
    """Worker processes forked from a clean server process, or spawned where there is none.

    Never a plain fork of this process (it may hold BLAS, OpenMP or numba threads).  The
    fork server is started once, with the thread caps of :data:`THREAD_ENV` in its
    environment and jointride imported, so each worker starts in milliseconds with its
    libraries already single-threaded; it serves every later pool of this process too.
    """
    global _FORKSERVER_READY
    import multiprocessing as mp

    if "forkserver" not in mp.get_all_start_methods():
        return mp.get_context("spawn")
    ctx = mp.get_context("forkserver")
    if not _FORKSERVER_READY:
        from multiprocessing import forkserver

        ctx.set_forkserver_preload(["jointride.batch"])
        saved = {k: os.environ.get(k) for k in THREAD_ENV}
        os.environ.update({k: "1" for k in THREAD_ENV})
        try:
            forkserver.ensure_running()
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        _FORKSERVER_READY = True
    return ctx


def _noop() -> bool:
    return True


def _pool_works(pool: Any) -> bool:
    """True if ``pool`` runs a task that does nothing (its workers can start)."""
    try:
        return bool(pool.submit(_noop).result(timeout=120))
    except Exception:
        return False


def _iter_pool(paths: list[str], func: Callable[[str], Any], workers: int, chunksize: int,
               catch: tuple[type[BaseException], ...]) -> Iterator[FileResult]:
    import concurrent.futures as cf
    from concurrent.futures.process import BrokenProcessPool

    ctx = _mp_context()

    def new_pool() -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(workers, mp_context=ctx, initializer=limit_threads)

    chunks = _chunks(paths, chunksize)
    window = 2 * workers
    pool = new_pool()
    futures: dict[int, cf.Future] = {}
    next_submit = next_yield = 0
    try:
        while next_yield < len(chunks):
            while next_submit < len(chunks) and next_submit - next_yield < window:
                try:
                    futures[next_submit] = pool.submit(run_chunk, func, chunks[next_submit],
                                                       catch)
                except BrokenProcessPool as exc:  # handled below, with the chunks in flight
                    broken: cf.Future = cf.Future()
                    broken.set_exception(exc)
                    futures[next_submit] = broken
                next_submit += 1
            fut = futures.pop(next_yield)
            try:
                results = fut.result()
            except BrokenProcessPool:
                # A worker died: this chunk and every chunk in flight are run again one file
                # at a time, so the file that kills a worker is found and the others kept.
                pool.shutdown(wait=True, cancel_futures=True)
                redo = [next_yield, *sorted(futures)]
                futures.clear()
                pool = new_pool()
                if next_yield == 0 and not _pool_works(pool):
                    # Workers cannot start at all (e.g. a main script read from stdin):
                    # the files are run in this process instead.
                    import warnings

                    warnings.warn("jointride.batch: worker processes could not start; "
                                  "running the files in this process", RuntimeWarning,
                                  stacklevel=2)
                    pool.shutdown(wait=True, cancel_futures=True)
                    yield from _iter_serial(paths, func, catch)
                    return
                for k in redo:
                    singles = []
                    for p in chunks[k]:
                        try:
                            singles.extend(pool.submit(run_chunk, func, [p], catch).result())
                        except BrokenProcessPool as exc:
                            singles.extend(_failed_chunk(
                                [p], exc, "worker process died (killed or out of memory) "
                                "while processing this file"))
                            pool.shutdown(wait=True, cancel_futures=True)
                            pool = new_pool()
                        except Exception as exc:  # the result could not come back
                            singles.extend(_failed_chunk([p], exc, "worker error"))
                    if k == next_yield:
                        results = singles
                    else:
                        done: cf.Future = cf.Future()
                        done.set_result(singles)
                        futures[k] = done
            except Exception as exc:  # e.g. a value that cannot be pickled back
                results = _failed_chunk(chunks[next_yield], exc, "worker error")
            yield from results
            next_yield += 1
    finally:
        for fut in futures.values():
            fut.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


def connect(scheduler: str, timeout: float = 10.0) -> Any:
    """A ``distributed.Client`` for the Dask scheduler at ``scheduler`` (``tcp://host:port``).

    Parameters
    ----------
    scheduler : str
        Scheduler address, as ``dask scheduler`` prints it.
    timeout : float
        Time to wait for the scheduler. [s]

    Returns
    -------
    distributed.Client
        A client not set as Dask's default; the caller closes it.

    Raises
    ------
    InputError
        Dask is not installed (``pip install "jointride[dask]"``) or the scheduler does
        not answer within ``timeout`` [s].
    """
    import re

    if not isinstance(scheduler, str) or not re.fullmatch(
            r"(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):\d{1,5}",
            scheduler):
        raise InputError(f"scheduler={scheduler!r}: expected an address tcp://host:port "
                         "(as 'dask scheduler' prints it)")
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"scheduler={scheduler!r}: needs dask.distributed "
                         "(pip install \"jointride[dask]\")") from None
    try:
        return Client(scheduler, timeout=timeout, set_as_default=False)
    except Exception as exc:
        raise InputError(f"scheduler={scheduler!r}: cannot connect ({_reason(exc)})") from None


def _iter_dask(paths: list[str], func: Callable[[str], Any], client: Any, chunksize: int | None,
               catch: tuple[type[BaseException], ...]) -> Iterator[FileResult]:
    nthreads = max(1, sum(client.nthreads().values()))
    size = chunksize or _default_chunksize(len(paths), nthreads)
    chunks = _chunks(paths, size)
    window = 2 * nthreads
    futures: dict[int, Any] = {}
    next_submit = next_yield = 0
    try:
        while next_yield < len(chunks):
            while next_submit < len(chunks) and next_submit - next_yield < window:
                # pure=False: a file is run again if it changed; a lost worker's tasks are
                # rescheduled by the scheduler (distributed.scheduler.allowed-failures).
                futures[next_submit] = client.submit(run_chunk, func, chunks[next_submit],
                                                     catch, pure=False)
                next_submit += 1
            fut = futures.pop(next_yield)
            try:
                results = fut.result()
            except Exception as exc:  # KilledWorker after repeated losses, or a transfer error
                results = _failed_chunk(chunks[next_yield], exc, "cluster task failed")
            fut.release()
            yield from results
            next_yield += 1
    finally:
        for fut in futures.values():
            fut.cancel()


#: From this many files on, every file of a batch runs on the compiled kernels
#: (:class:`jointride.standards.e1926.compiled_engine`): loading them once per process costs
#: less than the numpy path on many short profiles, and the choice is the same in
#: this process, a worker and a Dask worker, so the results do not depend on where
#: a file ran.
COMPILED_MIN_FILES = 8


class _Compiled:
    """``func`` run with the compiled kernels (picklable when ``func`` is)."""

    def __init__(self, func: Callable[[str], Any]) -> None:
        self.func = func

    def __call__(self, path: str) -> Any:
        from .standards.e1926 import compiled_engine

        with compiled_engine():
            return self.func(path)


def iter_results(
    paths: Iterable[str | os.PathLike],
    func: Callable[[str], Any],
    *,
    workers: int | None = 1,
    scheduler: Any = None,
    chunksize: int | None = None,
    catch: Sequence[type[BaseException]] = FILE_ERRORS,
    skip: Callable[[str], bool] | None = None,
) -> Iterator[FileResult]:
    """Yield ``func(path)`` for each path as a :class:`FileResult`, in input order.

    Parameters
    ----------
    paths : iterable of path-like
    func : callable
        Called with the path as ``str``.  With ``workers > 1`` or a scheduler it must be
        picklable (a module-level function, or an instance of a module-level class).
    workers : int or None
        Worker processes; ``1`` runs in this process, ``None`` uses all cores.  Never more
        than the number of files.  Wherever a file runs, BLAS runs on one thread meanwhile
        (in a worker process OpenMP and numba too, one process per core).
    scheduler : str or distributed.Client, optional
        A Dask scheduler address (``tcp://host:port``) or a connected client; the work
        runs on that cluster instead (``workers`` is ignored).  A client given is not
        closed; one made from an address is.
    chunksize : int, optional
        Files per task [default: up to 16, about 8 tasks per worker].
    catch : sequence of exception types
        Errors that mark the file as bad [default: every ``Exception``].
    skip : callable, optional
        ``skip(path)`` true: the file is not run, its result has ``skipped=True``.
        From :data:`COMPILED_MIN_FILES` files to run on, every file uses the compiled
        kernels, wherever it runs.

    Yields
    ------
    FileResult
        One per path, in input order, as soon as it and those before it are known.
    """
    items = [os.fspath(p) for p in paths]
    catch_t = tuple(catch)
    todo = items
    if skip is not None:
        todo = [p for p in items if not skip(p)]
    if len(todo) >= COMPILED_MIN_FILES:
        func = _Compiled(func)
    runner: Iterator[FileResult]
    own_client = None
    if not todo:
        runner = iter(())
    elif scheduler is not None:
        client = scheduler
        if isinstance(scheduler, str):
            client = own_client = connect(scheduler)
        runner = _iter_dask(todo, func, client, chunksize, catch_t)
    else:
        n = default_workers() if workers is None else int(workers)
        if n < 1:
            raise InputError(f"workers={workers!r}: expected an integer >= 1")
        n = min(n, len(todo))
        if n == 1:
            runner = _iter_serial(todo, func, catch_t)
        else:
            runner = _iter_pool(todo, func, n, chunksize or _default_chunksize(len(todo), n),
                                catch_t)
    try:
        todo_set = set(todo) if len(todo) != len(items) else None
        for p in items:
            if todo_set is not None and p not in todo_set:
                yield FileResult(p, True, None, skipped=True)
                continue
            yield next(runner)
    finally:
        close = getattr(runner, "close", None)
        if close is not None:
            close()
        if own_client is not None:
            own_client.close()


def process_files(
    paths: Iterable[str | os.PathLike],
    func: Callable[[str], Any],
    *,
    catch: Sequence[type[BaseException]] = FILE_ERRORS,
    on_result: Callable[[FileResult], None] | None = None,
    workers: int | None = 1,
    scheduler: Any = None,
    chunksize: int | None = None,
    skip: Callable[[str], bool] | None = None,
    keep: bool = True,
    progress: bool | None = False,
) -> BatchResult:
    """Apply ``func(path)`` to each path independently (see :func:`iter_results`).

    Parameters
    ----------
    paths : iterable of path-like
    func : callable
        Called with the path as ``str``; its return value is kept.
    catch : sequence of exception types
        Errors that mark the file as bad [default: every ``Exception``].
    on_result : callable, optional
        Called with each :class:`FileResult` as soon as it is known (in input order).
    workers, scheduler, chunksize, skip
        As for :func:`iter_results`.
    keep : bool
        Keep every result in :attr:`BatchResult.results`; ``False`` keeps only counts and
        failures (memory flat in the number of files; use ``on_result`` for the values).
    progress : bool or None
        A progress bar on stderr; ``None``: when stderr is a terminal.

    Returns
    -------
    BatchResult
    """
    items = [os.fspath(p) for p in paths]
    batch = BatchResult()
    with Progress(len(items), enabled=progress) as bar:
        for res in iter_results(items, func, workers=workers, scheduler=scheduler,
                                chunksize=chunksize, catch=catch, skip=skip):
            batch.add(res, keep=keep)
            bar.update(res)
            if on_result is not None:
                on_result(res)
    return batch


class Progress:
    """A progress bar on stderr (tqdm): files done / total, samples per second, ETA.

    Parameters
    ----------
    total : int
        Files in the batch.
    enabled : bool or None
        ``None``: only when stderr is a terminal.  Off, every method is a no-op except
        :meth:`echo`, which prints.
    """

    def __init__(self, total: int, enabled: bool | None = None) -> None:
        if enabled is None:
            enabled = bool(getattr(sys.stderr, "isatty", lambda: False)())
        self._bar: Any = None
        self._samples = 0
        self._t0 = time.perf_counter()
        if enabled and total > 0:
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is a dependency
                return
            self._bar = tqdm(total=total, unit="file", file=sys.stderr, dynamic_ncols=True,
                             leave=False)

    def update(self, res: FileResult) -> None:
        """Count one file (and its samples).

        Parameters
        ----------
        res : FileResult
            The file just done.

        Returns
        -------
        None
        """
        if self._bar is None:
            return
        self._samples += res.samples
        rate = self._samples / max(time.perf_counter() - self._t0, 1e-9)
        self._bar.set_postfix_str(f"{rate:.3g} samples/s", refresh=False)
        self._bar.update(1)

    def echo(self, line: str, err: bool = False) -> None:
        """Print a line (stdout, or stderr with ``err``) without breaking the bar.

        Parameters
        ----------
        line : str
            The text, without a line end.
        err : bool
            Print to stderr instead of stdout.

        Returns
        -------
        None
        """
        if self._bar is not None:
            self._bar.write(line, file=sys.stderr if err else sys.stdout)
        else:
            print(line, file=sys.stderr if err else sys.stdout, flush=True)

    def close(self) -> None:
        """Remove the bar (the progress line on stderr), if one is shown."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


# --------------------------------------------------------------------------- outputs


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
        out = self.job(path)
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


# --------------------------------------------------------------------------- atomic output


def dumps_json(obj: Any) -> str:
    """Strict JSON text (no NaN), indented.

    Parameters
    ----------
    obj : Any
        Made JSON-ready by :func:`json_ready`.

    Returns
    -------
    str
        JSON text with a final line end.

    Examples
    --------
    >>> print(dumps_json({"psi": float("nan")}), end="")
    {
      "psi": null
    }
    """
    return json.dumps(json_ready(obj), indent=2, allow_nan=False) + "\n"


def write_json(path: str | os.PathLike, obj: Any) -> None:
    """Write ``obj`` as strict JSON, atomically.

    Parameters
    ----------
    path : path-like
        Target file; its directory must exist.
    obj : Any
        Made JSON-ready by :func:`json_ready`.

    Returns
    -------
    None

    Examples
    --------
    >>> import json, os, pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_json(os.path.join(d, "r.json"), {"iri_m_per_km": 1.5})
    ...     print(json.loads(pathlib.Path(d, "r.json").read_text()))
    {'iri_m_per_km': 1.5}
    """
    atomic_write_text(path, dumps_json(obj))


def write_frame_csv(path: str | os.PathLike, frame: Any) -> None:
    """Write a pandas DataFrame as CSV (no index), atomically.

    Text cells and column names that a spreadsheet would read as a formula
    (``=``, ``+``, ``-``, ``@``, tab, CR first) get a leading ``'``
    (:func:`jointride.checks.csv_cell`); numbers are written as they are.

    Parameters
    ----------
    path : path-like
        Target file; its directory must exist.
    frame : pandas.DataFrame
        The table.

    Returns
    -------
    None

    Examples
    --------
    >>> import os, pathlib, tempfile
    >>> import pandas as pd
    >>> with tempfile.TemporaryDirectory() as d:
    ...     write_frame_csv(os.path.join(d, "t.csv"), pd.DataFrame({"source": ["=cmd"]}))
    ...     print(pathlib.Path(os.path.join(d, "t.csv")).read_text().split())
    ['source', "'=cmd"]
    """
    from .checks import csv_frame

    atomic_write_text(path, csv_frame(frame).to_csv(index=False))


__all__ = [
    "WritingParquet",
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
    "atomic_write_bytes",
    "atomic_write_text",
    "check_input_file",
    "connect",
    "default_workers",
    "dumps_json",
    "iter_results",
    "json_ready",
    "limit_threads",
    "process_files",
    "run_chunk",
    "run_one",
    "write_frame_csv",
    "write_json",
]
