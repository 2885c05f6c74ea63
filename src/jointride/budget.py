"""Memory and work budgets of input-driven allocations: refuse before allocating.

An option a user types can ask for far more samples than any file holds: a
``--resample`` interval of 1 um turns 500 m into 5e8 samples (about 100 GB
through the analyses), a time-domain sweep of 1,000 values simulates 8e8
samples. Each such request is checked here *before* anything is allocated,
and refused with an :class:`~jointride.errors.InputError` naming the option,
the count it would create and the limit.

* :data:`MAX_VALUES` -- values (samples x columns) that resampling may create.
* :data:`MAX_SIMULATED_SAMPLES` -- samples one time-domain E1926 simulation may
  allocate (random faults).
* :data:`WEB_MAX_SIMULATED_SAMPLES` -- samples all time-domain simulations of one
  web request may run (the server's per-request CPU budget).
"""

from __future__ import annotations

import math

from .errors import InputError

#: Values (samples x columns) resampling may create: 3e7, i.e. 240 MB of float64, or
#: 250 km of a two-channel profile at 25 mm (a day of network survey). [-]
MAX_VALUES = 30_000_000
#: Samples one time-domain simulation may allocate: 4e7, 320 MB of float64 per array
#: (the simulation holds about four such arrays), 20 km of profile at 0.5 mm. [-]
MAX_SIMULATED_SAMPLES = 40_000_000
#: Samples all the time-domain simulations of one web request may run: 2e7, about 1 s of
#: one core, so that one request cannot hold a worker for minutes. [-]
WEB_MAX_SIMULATED_SAMPLES = 20_000_000
#: Bytes a gzip-compressed profile may hold once decompressed: 1 GiB, the size of the
#: largest text profiles (a gzip bomb of 1 MB would otherwise fill a disk). [byte]
MAX_DECOMPRESSED_BYTES = 1 << 30


def check_count(field: str, shown: str, count: int, limit: int, what: str,
                fix: str = "") -> int:
    """``count`` if it is within ``limit``; else an InputError naming the option.

    Parameters
    ----------
    field : str
        The option, as the library names it (``resample``); the CLI turns
        ``resample=...`` into ``--resample=...``.
    shown : str
        The option's value as the user gave it (``1e-06 m``).
    count : int
        What the request would create (samples, or values). [-]
    limit : int
        The most allowed. [-]
    what : str
        What is counted, for the message (``"samples x columns"``).
    fix : str, optional
        How to stay within the limit, appended to the message.

    Returns
    -------
    int
        ``count``.

    Raises
    ------
    InputError
        ``resample=1e-06 m: would create 1.5e+09 samples x columns, more than the
        limit of 3e+07 ...``.

    Examples
    --------
    >>> check_count("resample", "0.25 m", 6000, MAX_VALUES, "values")
    6000
    >>> check_count("resample", "1e-06 m", 1_500_000_003, MAX_VALUES, "values")
    Traceback (most recent call last):
    ...
    jointride.errors.InputError: resample=1e-06 m: would create 1.5e+09 values, more than ...
    """
    if count > limit:
        raise InputError(f"{field}={shown}: would create {count:.3g} {what}, more than the "
                         f"limit of {limit:.3g} (refused before allocating)"
                         + (f"; {fix}" if fix else ""))
    return int(count)


def grid_samples(length: float, spacing: float) -> int:
    """Samples of a uniform grid ``0, h, 2h, ...`` up to ``length``: ``floor(L / h) + 1``. [-]

    Parameters
    ----------
    length : float
        Extent of the grid. [m]
    spacing : float
        Its interval, > 0. [m]

    Returns
    -------
    int
        The count (a float estimate capped at 2**62 for absurd ratios).

    Examples
    --------
    >>> grid_samples(500.0, 0.025)
    20001
    """
    ratio = length / spacing
    if not math.isfinite(ratio) or ratio > 2.0**62:
        return 2**62
    return int(math.floor(ratio + 1e-6)) + 1


def check_resample(length: float, spacing: float, columns: int, field: str = "resample",
                   limit: int = MAX_VALUES) -> int:
    """Samples a resampling to ``spacing`` creates, refused above ``limit`` values.

    Parameters
    ----------
    length : float
        Extent of the stations resampled. [m]
    spacing : float
        The interval asked for. [m]
    columns : int
        Columns resampled (the distance column included). [-]
    field : str
        The option named in the message.
    limit : int
        Most values (samples x columns). [-]

    Returns
    -------
    int
        Samples per column. [-]

    Raises
    ------
    InputError
        Naming ``field``, the values it would create, the limit and the shortest
        interval that stays within it.

    Examples
    --------
    >>> check_resample(500.0, 0.25, 3)
    2001
    """
    n = grid_samples(length, spacing)
    cols = max(1, int(columns))
    shortest = length / max(1.0, limit / cols - 1.0)
    check_count(field, f"{spacing:g} m", n * cols, limit,
                f"values ({n:.3g} samples x {cols} columns over {length:.6g} m)",
                f"give an interval of at least {shortest:.3g} m")
    return n


__all__ = ["MAX_DECOMPRESSED_BYTES", "MAX_SIMULATED_SAMPLES", "MAX_VALUES",
           "WEB_MAX_SIMULATED_SAMPLES", "check_count", "check_resample", "grid_samples"]
