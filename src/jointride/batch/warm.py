"""Compiling every kernel a measured profile needs, ahead of a batch of many small files."""

from __future__ import annotations

import sys
import time

from ..jit import compiled_engine


def warm_up(quiet: bool = False) -> float:
    """Compile (or load from the disk cache) every kernel a measured profile needs. [s]

    Runs the profile parser, the E1926 kernels (sequential and chunked, totals and
    block sums, contiguous and strided elevations) and the jerk kernels once on a
    short synthetic two-channel ERD file, with the argument types of real calls, so
    that later calls on files of any size use the compiled kernels without a pause.
    Worth it before a batch of many small files; a no-op cost (~0.5 s of loading)
    once cached.

    Parameters
    ----------
    quiet : bool
        Say nothing on stderr.

    Returns
    -------
    float
        The time taken. [s]
    """
    import tempfile
    from pathlib import Path

    import numpy as np

    from ..io import read_profile, write_profile
    from ..profile import Profile
    from ..profiles.jerk import _jerk_setup
    from ..standards._kernel import compile_kernels

    t0 = time.perf_counter()
    if not quiet:
        print("jointride: preparing the compiled kernels (once per install)", file=sys.stderr)
    dx = 0.025
    n = 120_000  # > 2 MB of text: the parser's multi-chunk (parallel) path too
    t = np.arange(n) * dx
    two = np.stack([1e-3 * np.sin(t), 1e-3 * np.cos(0.7 * t)], axis=1)
    with compiled_engine(), tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "warm.erd"
        write_profile(Profile(two * 1000.0, dx, ["left", "right"]), path)
        prof = read_profile(path)
        models = [_jerk_setup(prof.elevation[:, i], dx, 80.0 / 3.6, "liu-wang") for i in (0, 1)]
        compile_kernels(prof.elevation, dx, models)
    return time.perf_counter() - t0

