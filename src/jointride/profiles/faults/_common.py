"""Argument checks, defaults and flags shared by fault measurement, detection and survey."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ... import checks
from ...errors import InputError

#: Default exclusion half-width about the joint: samples closer than this are not used. [m]
DEFAULT_EXCLUSION = 0.02
#: Default outer edge of the fitting window on each side of the joint. [m]
DEFAULT_WINDOW = 0.30
#: Default detection threshold on sqrt(S) for a joint on its own evidence. [-]
DEFAULT_THRESHOLD = 5.0
#: Default threshold on sqrt(S) inside a window predicted by the slab length. [-]
DEFAULT_ASSIST_THRESHOLD = 3.0
#: Default minimum distance between two joints. [m]
DEFAULT_MIN_SPACING = 1.0
#: Default tolerance on the slab length when predicting missed joints (fraction of L). [-]
DEFAULT_SLAB_TOLERANCE = 0.12
#: Range searched when estimating the slab length. [m]
SLAB_LENGTH_RANGE = (2.0, 25.0)
#: Minimum samples per side for a line fit. [-]
MIN_SIDE_SAMPLES = 3
#: Floor on the detectors' robust standard deviations (profiler resolution). [m]
SIGMA_FLOOR = 1e-5

#: Flags attached to each measured joint.
FLAG_OK = "ok"
FLAG_NAN = "nan_in_window"
FLAG_EDGE = "window_off_profile"
FLAG_FEW = "too_few_samples"


# ----------------------------------------------------------------------------
# argument checking
# ----------------------------------------------------------------------------


def _as_elevation(elevation: ArrayLike, field_name: str = "elevation") -> NDArray:
    return checks.as_elevation(elevation, field_name, allow_column=True)


def _windows(spacing: float, exclusion: Any, window: Any) -> tuple[float, float]:
    e = checks.check_non_negative(exclusion, "exclusion")
    w = checks.check_positive(window, "window")
    if w <= e:
        raise InputError(
            f"window={window!r}: expected the outer edge of the fitting window to exceed "
            f"the exclusion half-width {e} m"
        )
    n_side = int(np.floor((w + 1e-9) / spacing)) - int(np.ceil((e - 1e-9) / spacing)) + 1
    if n_side < MIN_SIDE_SAMPLES:
        raise InputError(
            f"window={window!r}: the {e}-{w} m window holds fewer than {MIN_SIDE_SAMPLES} "
            f"samples per side at spacing {spacing} m; widen it"
        )
    return e, w
#: Samples per block of the detectors' block-by-block passes (bounds their temporaries). [-]
_BLOCK = 1 << 14


def _robust_sigma(values: NDArray, keep: NDArray | None = None) -> float:
    """1.4826 x the median absolute deviation of the finite ``values`` (where ``keep``)."""
    ok = np.isfinite(values)
    if keep is not None:
        ok &= keep
    v = values[ok]  # a copy: worked on in place below
    del ok
    if v.size == 0:
        return float("nan")
    med = np.median(v, overwrite_input=True)
    v -= med
    np.abs(v, out=v)
    return float(1.4826 * np.median(v, overwrite_input=True))
