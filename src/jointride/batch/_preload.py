"""What the fork server of the worker pools loads once, for every worker it forks.

Imported by the fork server only (:data:`jointride.batch.backends.WORKER_PRELOAD`): what
every file command needs (numpy, numba, the project's readers and reports), and numba's
CPU target set up (its typing and lowering registries, which import
numba's numpy support and scipy.linalg on the first kernel a process loads: about 0.4 s
in each worker otherwise).  No kernel is compiled or run here: numba's thread pool must
not exist before the fork, and none does.  Anything that fails to load is left to the
workers, which then load it as they would have without this module.  What only some
jobs need (pandas for tables, pyarrow for Parquet parts) is named by the job itself
(its ``preload`` attribute: :class:`jointride.batch.WritingParquet`, the jobs of
:mod:`jointride.jobs`).
"""

from __future__ import annotations

import contextlib

with contextlib.suppress(ImportError):
    import numpy  # noqa: F401
with contextlib.suppress(ImportError):
    from .. import jobs  # noqa: F401
    from ..io import read_profile  # noqa: F401
    from ..profiles import reports  # noqa: F401

with contextlib.suppress(Exception):  # numba missing or changed: the workers do it
    from numba.core.registry import cpu_target

    cpu_target.typing_context.refresh()
    cpu_target.target_context.refresh()
