"""Where the server's CPU work runs: model cases in threads, long work in worker processes.

A joint case takes milliseconds; a time-domain sweep up to a few seconds and an upload
of a long profile many.  Run in the server's own threads, the long work holds the
interpreter lock most of the time (the readers, the fault detector, the documents), and a
joint case waits for it however many cores are free: with two sweeps and two uploads
running, ``/api/joint`` took p95 430-620 ms on two cores.  So:

* :class:`WorkPools` runs the model cases in threads of the server (at most one per
  core) and the long work (sweeps, uploads, reports) in a bounded pool of worker
  processes (:func:`default_processes`: one fewer than the cores, at least one), which
  queue beyond it; a core stays for the model cases, which share no lock with the long
  work.  ``processes=0`` runs the long work in threads too (the former behaviour).
* The long work's answer is serialised to JSON in the worker (:func:`json_body`), not in
  the server's event loop, which a 10 km profile's documents would hold for a while.
* The worker processes run at a lower priority (:data:`WORKER_NICE`): a model case is
  not slowed by long work on its core.
* The pools of worker processes are shared by the apps of one server process
  (:func:`process_pool`); a pool whose worker died (killed for memory) is replaced.
"""

from __future__ import annotations

import json
import os
import threading
from collections.abc import Callable
from typing import Any

#: Worker processes' start method: a fresh interpreter forked from a small server
#: (``forkserver``), never a fork of the server with its threads; ``spawn`` elsewhere.
START_METHOD = "forkserver"
#: Modules a new worker process starts with (imported once in the fork server).
PRELOAD = ("jointride.web.model", "jointride.web.uploads")

#: Niceness added to the worker processes: when a model case and long work want the same
#: core, the model case's thread gets it (the kernel's scheduler weighs nice 10 about a
#: tenth of nice 0); idle cores still run the long work at full speed.
WORKER_NICE = 10

_pools: dict[int, Any] = {}
_pools_lock = threading.Lock()


def cores() -> int:
    """The cores this process may run on (its CPU affinity).

    Returns
    -------
    int
        At least 1.

    Examples
    --------
    >>> cores() >= 1
    True
    """
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)  # pragma: no cover - no affinity on this system


def default_processes(n_cores: int | None = None) -> int:
    """Worker processes of the long work: one fewer than the cores, at least one.

    Parameters
    ----------
    n_cores : int, optional
        Cores [default: :func:`cores`].

    Returns
    -------
    int

    Examples
    --------
    >>> default_processes(2), default_processes(1), default_processes(8)
    (1, 1, 7)
    """
    return max(1, (cores() if n_cores is None else n_cores) - 1)


def process_pool(processes: int) -> Any:
    """The process-wide pool of ``processes`` worker processes, started on first use.

    Parameters
    ----------
    processes : int
        Its size (> 0).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with _pools_lock:
        pool = _pools.get(processes)
        if pool is None:
            method = (START_METHOD if START_METHOD in multiprocessing.get_all_start_methods()
                      else "spawn")
            ctx = multiprocessing.get_context(method)
            if method == "forkserver":
                ctx.set_forkserver_preload(list(PRELOAD))  # not the server's __main__
            if not _pools:
                import atexit

                atexit.register(close_pools)  # before the interpreter tears modules down
            pool = _pools[processes] = ProcessPoolExecutor(
                processes, mp_context=ctx, initializer=_worker_start, initargs=(os.getpid(),))
        return pool


def close_pools() -> None:
    """Stop the worker processes, after the work they have begun (the server's shutdown).

    uvicorn ends on SIGTERM by raising the signal again once it has shut down, so the
    interpreter's exit hooks, which would stop the workers, do not run.

    Returns
    -------
    None
    """
    with _pools_lock:
        pools = list(_pools.values())
        _pools.clear()
    for pool in pools:
        pool.shutdown(wait=True, cancel_futures=True)


def _worker_start(server_pid: int) -> None:
    """In a new worker process: lower its priority, and exit when the server is gone.

    :data:`WORKER_NICE` is added to its niceness.  A worker holds its own task pipe open,
    so it would not notice that the server was killed; it checks every 2 s.
    """
    import contextlib

    with contextlib.suppress(OSError, AttributeError):  # no os.nice on some systems
        os.nice(WORKER_NICE)

    def watch() -> None:
        import time

        while True:
            time.sleep(2.0)
            try:
                os.kill(server_pid, 0)
            except ProcessLookupError:
                os._exit(0)
            except PermissionError:  # pragma: no cover - the pid was reused by another user
                os._exit(0)

    threading.Thread(target=watch, name="jointride-watch-server", daemon=True).start()


def _drop_pool(processes: int, pool: Any) -> None:
    with _pools_lock:
        if _pools.get(processes) is pool:
            del _pools[processes]
    pool.shutdown(wait=False, cancel_futures=True)


def json_bytes(doc: Any) -> bytes:
    """A JSON-ready document as the UTF-8 bytes of a response (as Starlette renders it).

    Parameters
    ----------
    doc : dict or list
        Plain data (no NaN: :func:`jointride.batch.json_ready` made it ready).

    Returns
    -------
    bytes
        ``json.dumps`` with ``ensure_ascii=False``, ``allow_nan=False``, compact separators.

    Examples
    --------
    >>> json_bytes({"fault_mm": 3.0, "name": "é"})
    b'{"fault_mm":3.0,"name":"\\xc3\\xa9"}'
    """
    return json.dumps(doc, ensure_ascii=False, allow_nan=False, indent=None,
                      separators=(",", ":")).encode("utf-8")


def json_body(func: Callable[..., Any], *args: Any) -> bytes:
    """``func(*args)`` as the JSON bytes of the response (:func:`json_bytes`), in the worker.

    Parameters
    ----------
    func : callable
        A function returning a JSON-ready document (module level: it is pickled).
    *args
        Its arguments.

    Returns
    -------
    bytes
    """
    return json_bytes(func(*args))


class ProgressFile:
    """A job's progress, written by the process doing it and read by the server.

    A small JSON file replaced atomically (:func:`os.replace`) at each stage; the reader
    sees the previous stage or the next, never half of one.

    Parameters
    ----------
    path : str
        The file, in the job's private directory.

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as d:
    ...     p = ProgressFile(d + "/progress.json")
    ...     p(1, 4, "faults", "a.erd")
    ...     p.read()
    {'files_done': 1, 'files_total': 4, 'stage': 'faults', 'file': 'a.erd'}
    """

    def __init__(self, path: str) -> None:
        self.path = path

    def __call__(self, done: int, total: int, stage: str, name: str) -> None:
        """Record the stage now running (``progress`` of ``profile_documents``).

        Parameters
        ----------
        done : int
            Files finished.
        total : int
            Files in the job.
        stage : str
            The stage starting (``"faults"``).
        name : str
            The file (name as uploaded).

        Returns
        -------
        None
        """
        part = f"{self.path}.{os.getpid()}.part"
        with open(part, "w", encoding="utf-8") as fh:
            json.dump({"files_done": done, "files_total": total, "stage": stage,
                       "file": name}, fh)
        os.replace(part, self.path)

    def read(self) -> dict[str, Any] | None:
        """The last stage written, None before the first (or once the job's files are gone).

        Returns
        -------
        dict or None
            ``files_done``, ``files_total``, ``stage``, ``file``.
        """
        try:
            with open(self.path, encoding="utf-8") as fh:
                return dict(json.load(fh))
        except (OSError, ValueError):
            return None


def _warm_up() -> None:
    """Import what the long work needs (in a new worker process)."""
    import jointride.batch  # noqa: F401
    import jointride.jobs  # noqa: F401
    import jointride.model.records  # noqa: F401


class WorkPools:
    """The CPU work of one app: model cases in capped threads, long work in processes.

    Parameters
    ----------
    processes : int
        Worker processes of the long work (:func:`default_processes`); ``0`` runs it in
        the server's threads, at most one fewer than the cores at once.
    n_cores : int, optional
        Cores: threads of the model cases [default: :func:`cores`].
    """

    def __init__(self, processes: int, n_cores: int | None = None) -> None:
        if not (isinstance(processes, int) and not isinstance(processes, bool)
                and 0 <= processes <= 256):
            from ..errors import InputError

            raise InputError(f"processes={processes!r}: expected a whole number of worker "
                             "processes from 0 to 256 (0: threads)")
        self.processes = processes
        self.n_cores = cores() if n_cores is None else n_cores
        self._limiters: dict[tuple[str, int], Any] = {}

    def _limiter(self, kind: str) -> Any:
        import asyncio

        from anyio import CapacityLimiter

        key = (kind, id(asyncio.get_running_loop()))  # a limiter belongs to its loop
        if key not in self._limiters:
            self._limiters[key] = CapacityLimiter(
                self.n_cores if kind == "model" else max(1, self.n_cores - 1))
        return self._limiters[key]

    def warm(self) -> None:
        """Start the worker processes now (each imports the library once), without waiting.

        Returns
        -------
        None
        """
        if self.processes:
            pool = process_pool(self.processes)
            for _ in range(self.processes):
                pool.submit(_warm_up)

    async def model(self, func: Callable[..., Any], *args: Any) -> Any:
        """Run a quick model case in a thread of the server (one per core at most).

        Parameters
        ----------
        func : callable
            The function.
        *args
            Its arguments.

        Returns
        -------
        Any
            Its result.
        """
        from anyio import to_thread

        return await to_thread.run_sync(func, *args, limiter=self._limiter("model"))

    async def long(self, func: Callable[..., Any], *args: Any) -> Any:
        """Run long work (a sweep, an upload, a report) in a worker process.

        Queued beyond :attr:`processes`.  ``func`` and ``args`` are pickled: module-level
        functions and plain data only.

        Parameters
        ----------
        func : callable
            The function (module level).
        *args
            Its arguments.

        Returns
        -------
        Any
            Its result; its exception is raised here.

        Raises
        ------
        jointride.web.params.OptionError
            503 if the worker process died (the pool is replaced for the next request).
        """
        if self.processes == 0:
            from anyio import to_thread

            return await to_thread.run_sync(func, *args, limiter=self._limiter("long"))
        import asyncio
        from concurrent.futures.process import BrokenProcessPool

        pool = process_pool(self.processes)
        try:
            return await asyncio.wrap_future(pool.submit(func, *args))
        except BrokenProcessPool:
            _drop_pool(self.processes, pool)
            from .params import OptionError

            raise OptionError("the worker process stopped (out of memory?) before the "
                              "answer was ready; try again", "", status=503) from None


__all__ = ["PRELOAD", "START_METHOD", "WORKER_NICE", "ProgressFile", "WorkPools", "close_pools",
           "cores", "default_processes", "json_body", "json_bytes", "process_pool"]
