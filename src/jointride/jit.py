"""The JIT policy in one place: when the compiled kernels run, their lock, their announcement.

The compiled (numba) kernels of the E1926 filter, the jerk simulation and the
profile parser are chosen per call by length (:mod:`jointride.standards._kernel`,
:mod:`jointride.io.blocks`); this module holds the policy they share, below the
readers and the kernels, importing nothing of the package:

- :data:`PARALLEL_LOCK`, the lock every parallel kernel runs under (numba's
  workqueue threading layer is not thread-safe);
- :func:`jit_forced`, :class:`compiled_engine`, :func:`force_compiled`: the switches
  (``JOINTRIDE_JIT=0|1``; within ``compiled_engine()`` the compiled kernels run for
  every length);
- :func:`use_compiled_parser`: the parser switch (by the numeric block's length);
- :func:`announce_compile`, :func:`has_compiled_code`: one stderr line before a
  one-time compilation, and the look into numba's disk cache it needs.

Compiling every kernel ahead of a batch is :func:`jointride.batch.warm_up` (it reads
a profile and runs the kernels, so it lives above them).
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

#: Numeric blocks of profile files at least this long are parsed by the compiled
#: parser even when it must be compiled first. [B]
PARSE_JIT_MIN_BYTES = 64 << 20
#: ... at least this long when it is in the disk cache.  Below, numpy's parser
#: (:func:`jointride.io.blocks._numpy_block`, about 80 MB/s) costs less than loading numba
#: and the parser (about 1 s); the bound matches the kernels' own switch
#: (:data:`jointride.standards._kernel.JIT_MIN_INTERVALS`: 2^21 rows of two columns are
#: about 48 MB of text), so a file short enough for the numpy kernels is read without
#: numba too. [B]
PARSE_CACHED_MIN_BYTES = 48 << 20

_ANNOUNCED: set[str] = set()
#: Serialises the launches of every parallel (``prange``) kernel of the project across
#: threads (E1926, jerk, and the parser in :mod:`jointride.io._fastparse`): numba's
#: ``workqueue`` threading layer, the one left when neither OpenMP nor TBB loads, aborts
#: the process on concurrent launches (the parser releases the GIL, so a parse and another
#: parallel kernel could otherwise start together, e.g. in the web app's threads). A launch
#: uses every core already, so waiting costs nothing.
PARALLEL_LOCK = threading.Lock()
#: (kernel name, cheap argument key) pairs known to have machine code: the check of
#: :func:`_is_compiled` (numba.typeof of every argument) runs once per kind of call.
_READY: set[tuple] = set()
#: Set by :class:`compiled_engine` and :func:`force_compiled`: ``True`` forces the
#: compiled kernels.
_FORCE: bool | None = None


def _args_key(args: tuple) -> tuple:
    """What numba's type of each argument depends on, cheaply (arrays: dtype, ndim, layout)."""
    return tuple(
        (a.dtype.str, a.ndim, a.flags.c_contiguous, a.flags.f_contiguous, a.flags.writeable,
         a.flags.aligned) if isinstance(a, np.ndarray) else type(a)
        for a in args
    )


def _is_compiled(disp: Any, args: tuple) -> bool:
    """True if ``disp`` has machine code for ``args`` in memory or in its disk cache.

    Reads numba's cache index (an internal API: any failure counts as "not cached",
    which only means the numpy path or an announced compilation).
    """
    try:
        import numba

        sig = tuple(numba.typeof(a) for a in args)
        if sig in disp.overloads:
            return True
        cache = disp._cache
        index = cache._cache_file._load_index()
        magic = disp.targetctx.codegen().magic_tuple()
        return any(key[0] == sig and key[1] == magic for key in index)
    except Exception:
        return False


def has_compiled_code(disp: Any) -> bool:
    """True if a numba dispatcher has machine code in memory or in its disk cache.

    Any signature for this machine counts (for kernels always called with the same
    types, such as the file parser).  Internal numba API: a failure counts as "no".

    Parameters
    ----------
    disp : numba dispatcher
        The compiled kernel.

    Returns
    -------
    bool
    """
    try:
        if disp.overloads:
            return True
        index = disp._cache._cache_file._load_index()
        magic = disp.targetctx.codegen().magic_tuple()
        return any(key[1] == magic for key in index)
    except Exception:
        return False


class compiled_engine:  # noqa: N801 - used as a context manager, like a function
    """Within ``with compiled_engine():`` the compiled kernels run for every length.

    For batches: loading the compiled kernels once per process costs less than the
    numpy path on many short profiles, and the batch driver uses this wherever a file
    runs (in this process, a worker or a Dask worker), so a batch gives the same bits
    whatever the number of workers. ``JOINTRIDE_JIT=0`` still wins (the numpy path).
    """

    def __enter__(self) -> compiled_engine:
        global _FORCE
        self._old = _FORCE
        if os.environ.get("JOINTRIDE_JIT", "") != "0":
            _FORCE = True
        return self

    def __exit__(self, *exc: object) -> None:
        global _FORCE
        _FORCE = self._old


@contextmanager
def force_compiled() -> Iterator[None]:
    """Within ``with force_compiled():`` the compiled kernels run, ``JOINTRIDE_JIT=0`` or not.

    For compiling them ahead of use (:func:`jointride.standards._kernel.compile_kernels`).

    Yields
    ------
    None
    """
    global _FORCE
    old, _FORCE = _FORCE, True
    try:
        yield
    finally:
        _FORCE = old


def jit_forced() -> bool | None:
    """``True``/``False`` when compiled kernels are forced on/off (:func:`force_compiled`,
    :class:`compiled_engine`, ``JOINTRIDE_JIT=1``/``0``), else None (the automatic choice).

    Returns
    -------
    bool or None
    """
    if _FORCE is not None:
        return _FORCE
    env = os.environ.get("JOINTRIDE_JIT", "")
    return (env == "1") if env in ("0", "1") else None


def use_compiled_parser(size: int, cached: Callable[[], bool]) -> bool:
    """Whether a numeric block of ``size`` bytes goes to the compiled parser.

    Yes when forced (:func:`jit_forced`), for blocks of :data:`PARSE_JIT_MIN_BYTES`
    or more, when the parser module is already imported in this process (by
    :func:`jointride.batch.warm_up`, a long file, the ERD writer or a caller that uses
    it directly), or for blocks of :data:`PARSE_CACHED_MIN_BYTES` or more when it is in
    the disk cache; otherwise the reference (pandas) parser reads the block, with the
    same values.

    Parameters
    ----------
    size : int
        Length of the numeric block. [bytes]
    cached : callable
        ``cached()`` is True when the compiled parser is in the disk cache (asked only
        for blocks between the two thresholds: it imports numba).

    Returns
    -------
    bool
    """
    forced = jit_forced()
    if forced is not None:
        return forced
    if size >= PARSE_JIT_MIN_BYTES or "jointride.io._fastparse" in sys.modules:
        return True
    if size < PARSE_CACHED_MIN_BYTES:
        return False
    return bool(cached())


def announce_compile(disp: Any, what: str, args: tuple | None = None) -> None:
    """One line on stderr before a one-time compilation of ``disp`` (for ``args``).

    Parameters
    ----------
    disp : numba dispatcher
        The kernel about to be compiled.
    what : str
        What it is, for the message (``"E1926 kernel"``, ``"profile parser"``).
    args : tuple, optional
        The call's arguments (their types select the signature); default any signature.
    """
    if what in _ANNOUNCED:
        return
    key = (what, None if args is None else _args_key(args))
    if key in _READY:
        return
    if (args is None and has_compiled_code(disp)) or (
        args is not None and _is_compiled(disp, args)
    ):
        _READY.add(key)
        return
    _ANNOUNCED.add(what)
    try:
        where = str(disp._cache._cache_path)
    except Exception:
        where = os.environ.get("NUMBA_CACHE_DIR") or "numba's cache directory"
    print(
        f"jointride: compiling the {what} kernel for this machine (once; cached in {where})",
        file=sys.stderr,
        flush=True,
    )


__all__ = ["PARALLEL_LOCK", "PARSE_CACHED_MIN_BYTES", "PARSE_JIT_MIN_BYTES",
           "announce_compile", "compiled_engine", "force_compiled", "has_compiled_code",
           "jit_forced", "use_compiled_parser"]
