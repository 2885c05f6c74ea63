"""What the fork server of the worker pools loads once, for every worker it forks.

Imported by the fork server only (:data:`jointride.batch.backends.WORKER_PRELOAD`): what
every file command needs (numpy, the project's readers and reports).  The job's own module
(:mod:`jointride.jobs`, a layer above this package) and what only some batches need are
named by the job itself (its ``preload`` attribute,
:func:`jointride.batch.backends.job_preload`): numba and its CPU
target for a batch on the compiled kernels (:mod:`jointride.batch._preload_jit`), pandas
for tables (the jobs of :mod:`jointride.jobs`), pyarrow for Parquet parts
(:class:`jointride.batch.WritingParquet`).  Anything that fails to load is left to the
workers, which then load it as they would have without this module.
"""

from __future__ import annotations

import contextlib

with contextlib.suppress(ImportError):
    import numpy  # noqa: F401

with contextlib.suppress(ImportError):
    from ..io import read_profile  # noqa: F401
    from ..profiles import reports  # noqa: F401
