"""Long model requests in a separate process, so they cannot hold the server's GIL.

A time-domain sweep runs for up to a second of one core (its budget,
:data:`jointride.budget.WEB_MAX_SIMULATED_SAMPLES`), much of it in Python; in a
thread of the server it would take the interpreter lock from the quick joint cases
of other users. :func:`run_in_process` runs it in a small pool of worker processes
(``spawn``: no state of the server is copied), one fewer than the cores, at least one.
"""

from __future__ import annotations

import asyncio
import multiprocessing
import os
import threading
from concurrent.futures import ProcessPoolExecutor
from typing import Any

_POOL: ProcessPoolExecutor | None = None
_LOCK = threading.Lock()


def _cores() -> int:
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def pool() -> ProcessPoolExecutor:
    """The shared worker pool, created on first use.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        ``max(1, cores - 1)`` spawned workers.
    """
    global _POOL
    with _LOCK:
        if _POOL is None:
            _POOL = ProcessPoolExecutor(max_workers=max(1, _cores() - 1),
                                        mp_context=multiprocessing.get_context("spawn"))
        return _POOL


async def run_in_process(func: Any, *args: Any) -> Any:
    """``func(*args)`` in a worker process; its exception is raised here.

    Parameters
    ----------
    func : callable
        A module-level function (picklable), its arguments picklable too.
    *args
        Its arguments.

    Returns
    -------
    Any
        What ``func`` returns.
    """
    return await asyncio.get_running_loop().run_in_executor(pool(), func, *args)


__all__ = ["pool", "run_in_process"]
