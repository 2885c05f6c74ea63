"""What the fork server loads for a batch on the compiled kernels: numba and its CPU target.

Named by :class:`jointride.batch.run._Compiled` (its ``preload``), so only a batch of
:data:`jointride.batch.COMPILED_MIN_FILES` files or more loads numba ahead; a shorter
batch runs on the numpy paths, without numba.  numba's CPU target is set up here (its
typing and lowering registries, which import numba's numpy support and scipy.linalg on
the first kernel a process loads: about 0.4 s in each worker otherwise).  No kernel is
compiled or run: numba's thread pool must not exist before the fork, and none does.
Anything that fails is left to the workers, which then do it as they would have without
this module.
"""

from __future__ import annotations

import contextlib

with contextlib.suppress(Exception):  # numba missing or changed: the workers do it
    from numba.core.registry import cpu_target

    cpu_target.typing_context.refresh()
    cpu_target.target_context.refresh()
