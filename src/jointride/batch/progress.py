"""Progress of a batch on stderr: files done, failed and skipped, the rate and what is left."""

from __future__ import annotations

import sys
import time
from typing import Any

from .results import FileResult


class Progress:
    """A progress bar on stderr (tqdm): files done / total, samples per second, ETA.

    Parameters
    ----------
    total : int
        Files in the batch.
    enabled : bool or None
        ``None``: only when stderr is a terminal.  Off, every method is a no-op except
        :meth:`echo`, which prints.
    """

    def __init__(self, total: int, enabled: bool | None = None) -> None:
        if enabled is None:
            enabled = bool(getattr(sys.stderr, "isatty", lambda: False)())
        self._bar: Any = None
        self._samples = 0
        self._t0 = time.perf_counter()
        if enabled and total > 0:
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - tqdm is a dependency
                return
            self._bar = tqdm(total=total, unit="file", file=sys.stderr, dynamic_ncols=True,
                             leave=False)

    def update(self, res: FileResult) -> None:
        """Count one file (and its samples).

        Parameters
        ----------
        res : FileResult
            The file just done.

        Returns
        -------
        None
        """
        if self._bar is None:
            return
        self._samples += res.samples
        rate = self._samples / max(time.perf_counter() - self._t0, 1e-9)
        self._bar.set_postfix_str(f"{rate:.3g} samples/s", refresh=False)
        self._bar.update(1)

    def echo(self, line: str, err: bool = False) -> None:
        """Print a line (stdout, or stderr with ``err``) without breaking the bar.

        Parameters
        ----------
        line : str
            The text, without a line end.
        err : bool
            Print to stderr instead of stdout.

        Returns
        -------
        None
        """
        if self._bar is not None:
            self._bar.write(line, file=sys.stderr if err else sys.stdout)
        else:
            print(line, file=sys.stderr if err else sys.stdout, flush=True)

    def close(self) -> None:
        """Remove the bar (the progress line on stderr), if one is shown."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
