"""Irregularly spaced stations onto a uniform grid, by linear interpolation (``resample=``).

The grid's size is counted before anything is allocated (:func:`jointride.budget.check_resample`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError


def _resample(
    values: NDArray, dist: NDArray, dcol: int, spacing: float
) -> tuple[NDArray, NDArray, dict[str, Any]]:
    """Linear interpolation of every column but ``dcol`` onto a uniform grid.

    ``dist`` [m] are the (strictly increasing) stations; the grid runs from
    ``dist[0]`` in steps of ``spacing`` [m] up to ``dist[-1]``. A grid point
    between stations j and j+1 is ``(1 - w) y_j + w y_{j+1}``,
    ``w = (x - d_j) / (d_{j+1} - d_j)``; a point on a station (within 1e-9
    of the interval, so that float rounding of the grid does not matter) takes
    its value exactly; a NaN neighbour with non-zero weight gives NaN.
    """
    # the last grid point may lie up to 1e-6 interval past the last station (printed
    # distances are rounded); it then takes that station's value
    from ..budget import check_resample

    # counted before anything is allocated: 1 um over 500 m would be 5e8 samples
    n_out = check_resample(float(dist[-1] - dist[0]), spacing, values.shape[1])
    if n_out < 2:
        raise InputError(f"resample={spacing!r} m: longer than the stations' extent "
                         f"{dist[-1] - dist[0]:.6g} m")
    grid = dist[0] + spacing * np.arange(n_out)
    j = np.clip(np.searchsorted(dist, grid, side="right") - 1, 0, len(dist) - 2)
    w = (grid - dist[j]) / (dist[j + 1] - dist[j])
    w[w < 1e-9] = 0.0  # a grid point within 1e-9 interval of a station is on it (float grid)
    w[w > 1.0 - 1e-9] = 1.0
    out = np.empty((n_out, values.shape[1]))
    for c in range(values.shape[1]):
        if c == dcol:
            out[:, c] = grid
            continue
        y0, y1 = values[j, c], values[j + 1, c]
        out[:, c] = np.where(w <= 0.0, y0, np.where(w >= 1.0, y1, (1.0 - w) * y0 + w * y1))
    steps = np.diff(dist)
    info = {
        "method": "linear interpolation between the two neighbouring stations",
        "spacing_m": float(spacing),
        "n_stations": int(len(dist)),
        "n_samples": int(n_out),
        "mean_station_interval_m": float(steps.mean()),
        "max_station_interval_m": float(steps.max()),
        "first_station_m": float(dist[0]),
        "last_station_m": float(dist[-1]),
    }
    return out, grid, info
