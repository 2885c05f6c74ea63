"""Where a batch's files run: in this process, a pool of worker processes, a Dask cluster.

The three give the same results in the same order; a worker that dies loses no result
(its files run again one at a time). :func:`run_one` is what runs one file anywhere,
with every exception caught at the file boundary.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from ..errors import InputError
from .results import FILE_ERRORS, FileResult, _reason, _type_name

#: Environment variables that cap the threads of BLAS/OpenMP/numba in a worker process.
THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
              "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS",
              "NUMBA_NUM_THREADS")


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

    A ``func`` with ``stages()`` (:meth:`jointride.batch.WritingParquet.stages`) runs as a
    pipeline: each file's outputs are written in a thread while the next file is
    analysed (:func:`_run_pipelined`), with the same results.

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
    _cap_threads()
    stages = getattr(func, "stages", None)
    split = stages() if stages is not None and len(paths) > 1 else None
    if split is None:
        return [run_one(func, p, catch) for p in paths]
    return _run_pipelined(split[0], split[1], paths, catch)


def _cap_threads() -> None:
    """One thread for BLAS, OpenMP and numba in this worker (:func:`limit_threads`), and
    again for BLAS libraries loaded since (scipy.linalg on the first file)."""
    limit_threads()
    if "threadpoolctl" in sys.modules:
        with contextlib.suppress(Exception):
            sys.modules["threadpoolctl"].threadpool_limits(limits=1)


def _run_pipelined(compute: Callable[[str], Any], store: Callable[[str, Any], Any],
                   paths: Sequence[str], catch: tuple[type[BaseException], ...],
                   ) -> list[FileResult]:
    """:func:`run_one` of ``store(p, compute(p))`` on each path, each file's ``store``
    (its outputs written and fsync'ed) in a thread while the next file is computed.

    The results are those of the plain loop: an error in either stage marks its file
    failed with that error (the other files go on); every ``store`` has finished when
    this returns.
    """
    from concurrent.futures import Future, ThreadPoolExecutor

    results: list[FileResult] = []

    def settle(i: int, fut: Future) -> None:
        try:
            results[i].value = fut.result()
        except catch as exc:  # as run_one would record it
            results[i] = FileResult(results[i].path, False, None, _reason(exc), _type_name(exc))

    pending: tuple[int, Future] | None = None
    with ThreadPoolExecutor(1, thread_name_prefix="jointride-store") as writer:
        for p in paths:
            res = run_one(compute, p, catch)
            if pending is not None:
                settle(*pending)
                pending = None
            results.append(res)
            if res.ok:
                pending = (len(results) - 1, writer.submit(store, p, res.value))
        if pending is not None:
            settle(*pending)
    return results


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


#: Measured start-up cost of a worker pool over running the files in this process, on
#: the reference machine (2-core AMD EPYC Zen 1 VM, bytecode compiled, see
#: docs/performance.md "Batches on this CPU"): the fork server's interpreter and its
#: import of jointride.batch (0.30 s), the tasks' round trips and the wait for the last
#: result (0.05 s).  The libraries and kernels a file needs (about 1.5 s of CPU, loaded
#: once by the fork server for all its workers: :data:`WORKER_PRELOAD`) are not in it:
#: this process loads them too when it runs the files itself. [s]
POOL_START_S = 0.35

#: Time of one file's analysis per MB of profile text, compiled kernels, one core
#: (``iri`` with the default report on 1 km two-channel ERD files: 40 ms per 0.88 MB
#: with its Parquet part, reference machine). [s/MB]
FILE_S_PER_MB = 0.045

#: Time of one file's analysis that does not grow with its size (open, sniff, tables). [s]
FILE_S_FIXED = 0.005

#: A pool is chosen only when its estimated time, start-up counted this many times, is
#: still shorter than running in this process: an estimate from file sizes is rough
#: (other commands, compressed files, a busy machine).
POOL_MARGIN = 2.0


def estimate_file_seconds(size_bytes: int) -> float:
    """Estimated time of one file of a batch from its size, one core. [s]

    ``FILE_S_FIXED + FILE_S_PER_MB * size / 1e6``: the measured cost of ``iri`` on the
    reference machine (:data:`FILE_S_PER_MB`, :data:`FILE_S_FIXED`).

    Parameters
    ----------
    size_bytes : int
        File size (0 for a file that cannot be read: it fails fast). [bytes]

    Returns
    -------
    float
        Estimated time. [s]

    Examples
    --------
    >>> round(estimate_file_seconds(880_000), 4)
    0.0446
    """
    return FILE_S_FIXED + FILE_S_PER_MB * max(0, int(size_bytes)) / 1e6


def pick_workers(sizes_bytes: Sequence[int], cores: int, *,
                 start_s: float = POOL_START_S, margin: float = POOL_MARGIN) -> int:
    """Worker processes for a batch: a pool only where it beats this process by a margin.

    With ``n`` workers the batch takes about ``start_s + max_w(sum of its files' times)``
    (files dealt out in order, largest share ``ceil(k / n)`` files of the mean time),
    in this process ``sum of the files' times`` (:func:`estimate_file_seconds` of each
    size).  The count chosen is the ``n <= min(cores, files)`` with the shortest time,
    where a pool's start-up is counted ``margin`` times; ``1`` (this process) unless a
    pool saves more than that.  On the reference machine: 4 files of 1 km take
    0.18 s in this process and would save 0.09 s on 2 workers against 0.35 s of
    start-up, so 1; 40 and 200 files of 1 km (1.8 s, 8.9 s) take 2.

    Parameters
    ----------
    sizes_bytes : sequence of int
        The input files' sizes. [bytes]
    cores : int
        Cores available (:func:`default_workers`).
    start_s : float
        A pool's start-up cost (:data:`POOL_START_S`). [s]
    margin : float
        Factor on ``start_s`` (:data:`POOL_MARGIN`).

    Returns
    -------
    int
        Between 1 and ``max(1, min(cores, len(sizes_bytes)))``.

    Examples
    --------
    >>> pick_workers([880_000] * 4, cores=2), pick_workers([880_000] * 200, cores=2)
    (1, 2)
    """
    n_files = len(sizes_bytes)
    times = [estimate_file_seconds(b) for b in sizes_bytes]
    total = sum(times)
    best, best_t = 1, total
    for n in range(2, max(1, min(int(cores), n_files)) + 1):
        share = math.ceil(n_files / n) * (total / n_files)
        t = margin * start_s + share
        if t < best_t:
            best, best_t = n, t
    return best


def auto_workers(paths: Sequence[str | os.PathLike], cores: int | None = None) -> int:
    """The default worker count of the many-file commands, from the files' sizes.

    :func:`pick_workers` on the sizes of ``paths`` (a file that cannot be stat'ed counts
    as empty: it fails at once) and the cores of :func:`default_workers`.

    Parameters
    ----------
    paths : sequence of path-like
        The input files.
    cores : int, optional
        Cores to use at most [default: :func:`default_workers`].

    Returns
    -------
    int
        Worker processes, at least 1.
    """
    sizes = []
    for p in paths:
        try:
            sizes.append(os.stat(p).st_size)
        except (OSError, ValueError, TypeError):
            sizes.append(0)
    return pick_workers(sizes, default_workers() if cores is None else cores)


def _chunks(paths: list[str], size: int) -> list[list[str]]:
    return [paths[i:i + size] for i in range(0, len(paths), size)]


def _guided_chunks(paths: list[str], workers: int, largest: int = 16) -> list[list[str]]:
    """Tasks that shrink as the batch runs: each a quarter of the remaining files per
    worker, at most ``largest``, at least 1, so the last tasks are single files and both
    workers finish together (the tail of a batch is one file's time, not one task's)."""
    out, i, n = [], 0, len(paths)
    while i < n:
        size = max(1, min(largest, -(-(n - i) // (4 * max(1, workers)))))
        out.append(paths[i:i + size])
        i += size
    return out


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

#: Modules the fork server imports once, so that every worker forked from it starts with
#: them loaded instead of loading them itself (numpy, the readers, jobs and reports:
#: :mod:`jointride.batch._preload`).  A job adds what only it needs by its ``preload``
#: attribute (a tuple of module names): numba and its CPU target for a batch on the
#: compiled kernels, pandas for tables, pyarrow for Parquet parts; together about 1.4 s
#: of CPU per worker otherwise.  A module that cannot be imported is skipped
#: (multiprocessing's preload ignores ImportError).
WORKER_PRELOAD = ("jointride.batch", "jointride.batch._preload")


def job_preload(func: Any) -> tuple[str, ...]:
    """The modules a job's workers need beyond :data:`WORKER_PRELOAD`: its ``preload``.

    Parameters
    ----------
    func : callable
        The per-file job.

    Returns
    -------
    tuple of str
        Its ``preload`` attribute's module names (anything else is ignored).

    Examples
    --------
    >>> job_preload(len)
    ()
    """
    names = getattr(func, "preload", ())
    if not isinstance(names, (tuple, list)):
        return ()
    return tuple(n for n in names if isinstance(n, str) and n)


def _mp_context(preload: Sequence[str] = ()) -> Any:
    """Worker processes forked from a clean server process, or spawned where there is none.

    Never a plain fork of this process (it may hold BLAS, OpenMP or numba threads).  The
    fork server is started once, with the thread caps of :data:`THREAD_ENV` in its
    environment and :data:`WORKER_PRELOAD` and ``preload`` (the first pool's job's
    modules) imported, so each worker starts in milliseconds with its libraries loaded
    and single-threaded; it serves every later pool of this process too (whose workers
    import what else their job needs themselves).
    """
    global _FORKSERVER_READY
    import multiprocessing as mp

    if "forkserver" not in mp.get_all_start_methods():
        return mp.get_context("spawn")
    ctx = mp.get_context("forkserver")
    if not _FORKSERVER_READY:
        from multiprocessing import forkserver

        ctx.set_forkserver_preload(list(dict.fromkeys([*WORKER_PRELOAD, *preload])))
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


def _iter_pool(paths: list[str], func: Callable[[str], Any], workers: int,
               chunksize: int | None, catch: tuple[type[BaseException], ...],
               ) -> Iterator[FileResult]:
    import concurrent.futures as cf
    from concurrent.futures.process import BrokenProcessPool

    ctx = _mp_context(job_preload(func))

    def new_pool() -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(workers, mp_context=ctx, initializer=limit_threads)

    chunks = _guided_chunks(paths, workers) if chunksize is None else _chunks(paths, chunksize)
    # Tasks in flight: results are yielded in input order, so a worker that finished its
    # task early must find queued ones (small tasks at the end: more of them).
    window = 4 * workers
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
