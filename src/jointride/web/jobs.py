"""Upload jobs of the web API (``POST /api/jobs``): a bounded, expiring store per app.

A job's upload is processed in a worker process while ``GET /api/jobs/{id}`` reports its
file and stage (:class:`jointride.web.work.ProgressFile`), then its result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .params import OptionError
from .uploads import STAGES

#: Upload jobs an app processes at once (queued or running; finished ones do not count).
MAX_JOBS = 16
#: Finished jobs whose results are kept at once (the oldest go first beyond it).
MAX_FINISHED_JOBS = 256
#: Seconds a finished job's result is kept for its ``GET /api/jobs/{id}``. [s]
JOB_TTL_S = 600.0


@dataclass
class Job:
    """One upload processed in the background (``POST /api/jobs``): its state and result.

    Parameters
    ----------
    id : str
        Unguessable id (:func:`secrets.token_urlsafe`, 128 bits).
    files_total : int
        Files in the upload.
    state : {"queued", "running", "done", "failed"}
        ``done``: every file processed; ``failed``: a bad option or file (``result``
        holds the 422 body, with the documents of the files that could be read).
    files_done : int
        Files processed so far.
    stage : str
        What is being done now (``"detecting joints"``), ``""`` when finished.
    file : str
        The file being processed (name as uploaded).
    result : dict or None
        The body of ``POST /api/profiles`` once finished.
    status : int
        The HTTP status ``POST /api/profiles`` would have given (200, 422).
    finished : float or None
        :func:`time.monotonic` when it finished. [s]
    task : asyncio.Task or None
        The task processing it (held so that it is not collected).
    progress : jointride.web.work.ProgressFile or None
        Where the process doing it writes its stage.
    """

    id: str
    files_total: int
    state: str = "queued"
    files_done: int = 0
    stage: str = "queued"
    file: str = ""
    result: dict[str, Any] | None = None
    status: int = 200
    finished: float | None = None
    task: Any = None
    progress: Any = None

    def to_dict(self, seen: dict[str, Any] | None = None) -> dict[str, Any]:
        """The job as ``GET /api/jobs/{id}`` answers: state, progress, and the result.

        Parameters
        ----------
        seen : dict, optional
            The stage last reported by the process doing it (``files_done``, ``stage``
            as in :data:`STAGES`, ``file``: :meth:`jointride.web.work.ProgressFile.read`);
            ignored once the job has finished.

        Returns
        -------
        dict
            ``id``, ``state``, ``files_done``, ``files_total``, ``stage``, ``file``,
            ``message`` (``"file 2 of 4: detecting joints"``), ``status`` and, once
            finished, ``result``.

        Examples
        --------
        >>> Job("x", 4, state="running", files_done=1, stage="detecting joints").to_dict()[
        ...     "message"]
        'file 2 of 4: detecting joints'
        >>> Job("x", 4).to_dict({"files_done": 2, "stage": "plots", "file": "c.erd"})[
        ...     "message"]
        'file 3 of 4: preparing plots'
        """
        if seen and self.finished is None:
            self.state = "running"
            self.files_done = int(seen.get("files_done", self.files_done))
            self.stage = STAGES.get(str(seen.get("stage")), str(seen.get("stage")))
            self.file = str(seen.get("file", ""))
        if self.state in ("queued", "running"):
            n = min(self.files_done + 1, self.files_total)
            message = f"file {n} of {self.files_total}: " + (
                self.stage if self.state == "running" else "waiting for a free worker")
        else:
            message = f"{self.files_done} of {self.files_total} files processed"
        out = {"id": self.id, "state": self.state, "files_done": self.files_done,
               "files_total": self.files_total, "stage": self.stage, "file": self.file,
               "message": message, "status": self.status}
        if self.result is not None:
            out["result"] = self.result
        return out


class JobStore:
    """The upload jobs of one app: bounded in number, expiring, ids unguessable.

    Parameters
    ----------
    max_jobs : int
        Jobs queued or running at once; a new one beyond it is refused (HTTP 503).
        Finished jobs do not count (at most :data:`MAX_FINISHED_JOBS` are kept).
    ttl : float
        Seconds a finished job is kept. [s]
    clock : callable
        Monotonic clock [s] (tests pass their own).

    Examples
    --------
    >>> store = JobStore(max_jobs=1)
    >>> job = store.new(2)
    >>> len(job.id) >= 22, store.get(job.id) is job, store.get("guess") is None
    (True, True, True)
    >>> store.new(1)
    Traceback (most recent call last):
    ...
    jointride.web.params.OptionError: too many uploads being processed (1, 1 at most); try ...
    """

    def __init__(self, max_jobs: int = MAX_JOBS, ttl: float = JOB_TTL_S,
                 clock: Callable[[], float] | None = None) -> None:
        import threading
        import time

        self.max_jobs = max_jobs
        self.ttl = ttl
        self.clock = clock or time.monotonic
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def _expire(self) -> None:
        now = self.clock()
        for key in [k for k, j in self._jobs.items()
                    if j.finished is not None and now - j.finished > self.ttl]:
            del self._jobs[key]

    def new(self, files_total: int) -> Job:
        """A new queued job.

        Parameters
        ----------
        files_total : int
            Files in its upload.

        Returns
        -------
        Job
            Held until it expires.

        Raises
        ------
        OptionError
            HTTP 503 when :attr:`max_jobs` jobs are queued or running.
        """
        import secrets

        with self._lock:
            self._expire()
            running = sum(1 for j in self._jobs.values() if j.finished is None)
            if running >= self.max_jobs:
                raise OptionError(f"too many uploads being processed ({running}, "
                                  f"{self.max_jobs} at most); try again when one has "
                                  "finished", "files", status=503)
            finished = sorted((j.finished, k) for k, j in self._jobs.items()
                              if j.finished is not None)
            for _, key in finished[: max(0, len(finished) - MAX_FINISHED_JOBS + 1)]:
                del self._jobs[key]  # the oldest results go first, not the new upload
            job = Job(secrets.token_urlsafe(16), files_total)
            self._jobs[job.id] = job
            return job

    def get(self, job_id: str) -> Job | None:
        """The job of an id, None when unknown or expired.

        Parameters
        ----------
        job_id : str
            From ``POST /api/jobs``.

        Returns
        -------
        Job or None
        """
        with self._lock:
            self._expire()
            return self._jobs.get(job_id)

    def finish(self, job: Job, body: dict[str, Any], status: int) -> None:
        """Store a job's result and start its expiry clock.

        Parameters
        ----------
        job : Job
            The job.
        body : dict
            Its result (the body of ``POST /api/profiles``).
        status : int
            200 or the error's status.

        Returns
        -------
        None
        """
        with self._lock:
            job.result, job.status = body, status
            job.state = "done" if status == 200 else "failed"
            job.stage, job.file = "", ""
            job.finished = self.clock()

    def __len__(self) -> int:
        with self._lock:
            return len(self._jobs)



__all__ = ["JOB_TTL_S", "MAX_FINISHED_JOBS", "MAX_JOBS", "Job", "JobStore"]
