"""The batch driver: :func:`iter_results` and :func:`process_files` over many profile files.

Picks the back-end (:mod:`.backends`) from ``workers`` and ``scheduler``, skips the files
a resumed run has done, and runs a batch of :data:`COMPILED_MIN_FILES` or more files on
the compiled kernels wherever they run.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Any

from ..errors import InputError
from .backends import (
    _iter_dask,
    _iter_pool,
    _iter_serial,
    connect,
    default_workers,
)
from .progress import Progress
from .results import FILE_ERRORS, BatchResult, FileResult


def check_input_file(path: str) -> None:
    """Raise :class:`~jointride.errors.InputError` unless ``path`` is a readable regular file.

    A directory, FIFO, device or missing path is refused by name before it is opened
    (a FIFO would block, ``/dev/zero`` never ends): :func:`jointride.io.safety.check_regular_file`.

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
    from ..io.safety import check_regular_file

    check_regular_file(path)


#: From this many files on, every file of a batch runs on the compiled kernels
#: (:class:`jointride.jit.compiled_engine`): loading them once per process costs
#: less than the numpy path on many short profiles, and the choice is the same in
#: this process, a worker and a Dask worker, so the results do not depend on where
#: a file ran.
COMPILED_MIN_FILES = 8


class _Compiled:
    """``func`` run with the compiled kernels (picklable when ``func`` is)."""

    def __init__(self, func: Callable[[str], Any]) -> None:
        self.func = func

    def __call__(self, path: str) -> Any:
        from ..jit import compiled_engine

        with compiled_engine():
            return self.func(path)

    @property
    def preload(self) -> tuple[str, ...]:
        """The modules ``func``'s workers need (its ``preload``), and numba with its CPU
        target set up (:mod:`jointride.batch._preload_jit`)."""
        from .backends import job_preload

        return ("jointride.batch._preload_jit", *job_preload(self.func))

    def stages(self) -> tuple[Callable[[str], Any], Callable[[str, Any], Any]] | None:
        """``func``'s stages (:meth:`WritingParquet.stages`), its first one compiled."""
        inner = getattr(self.func, "stages", None)
        if inner is None:
            return None
        compute, store = inner()
        return _Compiled(compute), store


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
        Files per task [default: tasks that shrink as the batch runs, each a quarter of
        the remaining files per worker, from at most 16 down to 1 at the end].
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
            runner = _iter_pool(todo, func, n, chunksize, catch_t)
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
