"""International Roughness Index in the time domain, as ASTM E1926.

The computation is that of Sayers' reference program (ASTM E1926-08 clause 8
and its appendix; Sayers 1995, TRR 1501; Sayers, Gillespie & Queiroz 1986,
World Bank Technical Paper 46):

1. the profile is smoothed by a 250 mm moving average, taken as the slope over
   a base of ``k = max(1, round(0.25 / dx))`` intervals (clause 8.2);
2. the Golden Car is simulated at 80 km/h by its exact state-transition matrix
   over one sample interval, with the slope held constant over the interval
   (clause 8.3: this is exact for a linearly interpolated profile);
3. the state starts from the slope over the first 11 m (clause 8.4): the
   elevation difference over 11 m divided by 11 m (``init="e1926"``, the
   default); ``init="reference-program"`` divides by 11 m plus one sample
   interval instead, as the Fortran listing of Sayers (1995) does;
4. IRI is the running mean of the absolute suspension rate ``|z1 - z3|`` [m/m],
   reported in m/km.

Functions here work on one profile held as a NumPy array; the fast kernels in
:mod:`jointride.standards._kernel` give the same numbers at memory speed.  This
module is the one public door to them: :func:`abs_rate_sum`,
:func:`abs_rate_block_sums`, :func:`jerk_square_sum` and :func:`jerk_loop` are
imported from here, never from ``_kernel`` (which compiles with numba on first use
only).  The switches (``JOINTRIDE_JIT``, the compiled engine, the parallel lock, the
parser's switch) are the JIT policy's module, :mod:`jointride.jit`; compiling
everything ahead of a batch is :func:`jointride.batch.warm_up`.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import (
    as_elevation,
    check_spacing,  # noqa: F401  (re-exported for the profile modules)
)
from ..errors import InputError
from ._kernel import _linear_states as linear_states  # noqa: F401  (exact blocked states)
from ._kernel import (  # noqa: F401  (the public door to the kernels, module notes)
    _use_jit,
    abs_rate_block_sums,
    abs_rate_sum,
    jerk_square_sum,
)
from .quarter_car import PRESETS, QuarterCar, get_vehicle, state_space

#: IRI reference speed, ASTM E1926 clause 3.1.4. [m/s]
IRI_SPEED = 80.0 / 3.6
#: Moving-average base length, ASTM E1926 clause 8.2. [m]
BASE_LENGTH = 0.25
#: Length over which the initial slope is taken, ASTM E1926 clause 8.4. [m]
INIT_LENGTH = 11.0


def base_samples(spacing: float) -> int:
    """Number of sample intervals in the 250 mm moving-average base.

    ``k = max(1, round(0.25/dx))`` (ASTM E1926 clause 8.2; Sayers 1995). [-]

    Parameters
    ----------
    spacing : float
        Sample interval dx. [m]

    Returns
    -------
    int
        Intervals k in the base, at least 1. [-]

    Examples
    --------
    >>> base_samples(0.025), base_samples(1.0)
    (10, 1)
    """
    return max(1, int(np.floor(BASE_LENGTH / spacing + 0.5)))


#: Taylor degree of :func:`expm_small` after scaling to ``||M||_1 <= 1/2``. [-]
_EXPM_DEGREE = 18


def expm_small(m: ArrayLike) -> NDArray:
    """Matrix exponential of a small matrix (the 4-6 state models here). [-]

    Scaling and squaring (Moler & Van Loan 2003, "Nineteen dubious ways to compute
    the exponential of a matrix", SIAM Review 45, method 3): ``M / 2^s`` with
    ``||M / 2^s||_1 <= 1/2``, its Taylor series to degree 18 (remainder
    ``<= 0.5^19 / 19! * e^0.5 < 1e-22``, far below one rounding), then ``s``
    squarings.  Products by ``einsum`` loops, not BLAS: a 6x6 product costs about a
    microsecond and never waits for a multi-threaded BLAS pool.

    Parameters
    ----------
    m : array_like (n, n)
        Matrix, e.g. ``A dt`` of a state-space model. [-]

    Returns
    -------
    ndarray (n, n)
        ``exp(m)``. [-]
    """
    a = np.array(m, dtype=np.float64)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or not np.all(np.isfinite(a)):
        raise InputError(f"m: expected a finite square matrix, got shape {a.shape}")
    norm = float(np.max(np.sum(np.abs(a), axis=0))) if a.size else 0.0
    s = max(0, int(np.ceil(np.log2(norm / 0.5)))) if norm > 0.5 else 0
    a /= 2.0**s  # exact: a power of two
    eye = np.eye(a.shape[0])
    out = eye.copy()
    term = eye
    for j in range(1, _EXPM_DEGREE + 1):
        term = np.einsum("ij,jk->ik", term, a) / j
        out += term
    for _ in range(s):
        out = np.einsum("ij,jk->ik", out, out)
    return out


@lru_cache(maxsize=64)
def _discretised(vehicle: QuarterCar, dt: float) -> tuple[NDArray, NDArray, NDArray]:
    a, b, _ = state_space(vehicle)
    m = np.zeros((6, 6))
    m[:4, :4] = a * dt
    m[:4, 4] = b * dt
    m[4, 5] = dt
    e = expm_small(m)
    out = (e[:4, :4].copy(), e[:4, 4].copy(), e[:4, 5].copy())
    for arr in out:
        arr.setflags(write=False)
    return out


def discretise(vehicle: str | QuarterCar, dt: float) -> tuple[NDArray, NDArray, NDArray]:
    """The one exact discretisation of the quarter car for every time-domain path.

    For an input linear within each step (first-order hold),
    ``x[k+1] = PHI x[k] + F0 u[k] + F1 r[k]`` with ``r[k] = (u[k+1] - u[k]) / dt``:
    the exponential of ``[[A dt, B dt, 0], [0, 0, dt], [0, 0, 0]]`` (Franklin,
    Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., 6.3), with
    ``A, B`` of :func:`jointride.standards.quarter_car.state_space`.  ``PHI = e^{A dt}`` and
    ``F0 = A^-1 (PHI - I) B`` are E1926's ST and PR (input the slope, held over
    the interval, clause 8.3); the jerk simulation of measured profiles
    (:mod:`jointride.profiles.jerk`, input the elevation) uses all three.
    Computed once per (vehicle, dt); the arrays returned are read-only.

    Parameters
    ----------
    vehicle : str or QuarterCar
        The vehicle.
    dt : float
        Time step. [s]

    Returns
    -------
    PHI : ndarray (4, 4)
        State transition. [-]
    F0 : ndarray (4,)
        Response to the input held over the step. [s]
    F1 : ndarray (4,)
        Response to the input's rate within the step. [s^2]
    """
    if not np.isfinite(dt) or dt <= 0:
        raise InputError(f"dt={dt!r}: expected a time step > 0 s")
    return _discretised(get_vehicle(vehicle), float(dt))


@lru_cache(maxsize=64)
def _transition(vehicle: QuarterCar, spacing: float, speed: float) -> tuple[NDArray, NDArray]:
    """ST and PR for one (vehicle, dx, v): the first two of :func:`discretise` (read-only)."""
    st, pr, _ = _discretised(vehicle, spacing / speed)
    return st, pr


def transition_matrices(
    spacing: float,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
) -> tuple[NDArray, NDArray]:
    """State-transition matrix ST and input vector PR over one sample interval.

    Parameters
    ----------
    spacing : float
        Sample interval dx. [m]
    vehicle : str or QuarterCar
        Default the Golden Car (ASTM E1926 clause 7).
    speed : float
        Simulated speed; 80 km/h for IRI. [m/s]

    Returns
    -------
    ST : ndarray (4, 4)
        ``exp(A dt)``, ``dt = dx / v``. [-]
    PR : ndarray (4,)
        ``A^-1 (ST - I) B``: response to a unit slope held over the interval. [-]

    Notes
    -----
    The state is the distance derivative of ``[zs, zs_dot, zu, zu_dot]``,
    driven by the profile slope (Sayers 1995, Eqs. 3-6; ASTM E1926 clause 8.3).
    For ``ct > 0`` the fourth state is shifted by ``(ct/mu)`` times the slope,
    which does not change ``z1 - z3``.
    """
    dx = check_spacing(spacing)
    if not np.isfinite(speed) or speed <= 0:
        raise InputError(f"speed={speed!r}: expected a speed > 0 m/s")
    st, pr = _transition(get_vehicle(vehicle), dx, float(speed))
    return st.copy(), pr.copy()  # the cached pair stays unchanged whatever callers do


def profile_slope(elevation: NDArray, spacing: float) -> NDArray:
    """Slope over the 250 mm base: the moving-average-smoothed profile slope. [m/m]

    ``s[i] = (y[i+k] - y[i]) / (k dx)`` for ``i = 0 .. n-k-1`` (ASTM E1926 clause 8.2).

    Parameters
    ----------
    elevation : ndarray, shape (n,)
        Profile elevations. [m]
    spacing : float
        Sample interval dx. [m]

    Returns
    -------
    ndarray, shape (n - k,)
        Smoothed slopes, k = :func:`base_samples` (spacing). [m/m]

    Examples
    --------
    >>> import numpy as np
    >>> y = np.array([0.0, 0.001, 0.003, 0.006, 0.010])
    >>> profile_slope(y, 0.125).round(6).tolist()  # k = 2 intervals of 125 mm
    [0.012, 0.02, 0.028]
    """
    k = base_samples(spacing)
    y = np.asarray(elevation, dtype=float)
    return (y[k:] - y[:-k]) / (k * spacing)


#: Start-up options of :func:`initial_state`: the E1926 slope over 11 m, or the
#: divisor of the Fortran reference program (Sayers 1995, subroutine GETPI).
INIT_OPTIONS = ("e1926", "reference-program")


def _check_init(init: str) -> str:
    if init not in INIT_OPTIONS:
        raise InputError(f"init={init!r}: expected one of {', '.join(map(repr, INIT_OPTIONS))}")
    return init


def initial_state(
    elevation: NDArray,
    spacing: float,
    vehicle: str | QuarterCar = "golden-car",
    init: str = "e1926",
) -> NDArray:
    """Initial state from the slope over the first 11 m (ASTM E1926 clause 8.4). [-]

    Parameters
    ----------
    elevation : ndarray
        Profile elevations at equal intervals. [m]
    spacing : float
        Sample interval dx. [m]
    vehicle : str or QuarterCar
        Default the Golden Car.
    init : {"e1926", "reference-program"}
        ``"e1926"`` (default): ``s0 = (y[i11] - y[0]) / (i11 dx)``, the
        elevation difference over the first 11 m divided by the distance
        between the two samples (11 m when 11/dx is a whole number): the
        standard's slope over 11 m.  ``"reference-program"``: the same
        difference divided by ``(i11 + 1) dx``, i.e. 11 m plus one sample
        interval, as the published Fortran listing does (Sayers 1995, TRR
        1501, subroutine GETPI: ``ILEAD = NINT(XLEAD/DX) + 1``,
        ``XIN(1) = (PROF(ILEAD) - PROF(1)) / (DX*ILEAD)`` with 1-based
        indices).  The two differ by the factor ``i11 / (i11 + 1)`` in the
        start slope only; on measured profiles the IRI changes by about
        1e-5 relative (see docs/measured.md).

    Returns
    -------
    ndarray (4,)
        ``z = [s0, 0, s0, -(ct/mu) s0]`` with ``i11 = round(11/dx)``; a profile
        shorter than 11 m uses its whole length.  The fourth entry is the steady
        value of the shifted wheel-velocity state on a grade (0 for the Golden
        Car, whose ct = 0: the standard's ``[s0, 0, s0, 0]``). [-]
    """
    _check_init(init)
    y = np.asarray(elevation, dtype=float)
    i11 = min(int(np.floor(INIT_LENGTH / spacing + 0.5)), len(y) - 1)
    i11 = max(i11, 1)
    divisor = i11 if init == "e1926" else i11 + 1
    s0 = (y[i11] - y[0]) / (divisor * spacing)
    veh = get_vehicle(vehicle)
    return np.array([s0, 0.0, s0, -(veh.ct / veh.mu) * s0])


def check_profile(
    elevation: ArrayLike, spacing: float, allow_nan: bool = False
) -> tuple[NDArray, float]:
    """Validate one profile for E1926: 1-D, long enough for one base plus an interval.

    Returns the elevations as a float array [m] and the spacing [m]; NaN dropouts
    (and the masked samples of a ``numpy.ma`` array) are refused unless
    ``allow_nan``; infinite values, booleans and complex numbers always.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations. [m]
    spacing : float
        Sample interval. [m]
    allow_nan : bool
        Accept NaN dropouts.

    Returns
    -------
    elevation : ndarray of float, shape (n,)
        The elevations. [m]
    spacing : float
        The sample interval. [m]

    Raises
    ------
    InputError
        For a profile that is not 1-D, too short, or holds refused values.

    Examples
    --------
    >>> y, dx = check_profile([0.0, 0.001, 0.002, 0.0], 0.25)
    >>> y.tolist(), dx
    ([0.0, 0.001, 0.002, 0.0], 0.25)
    """
    dx = check_spacing(spacing)
    y = as_elevation(elevation)  # 1-D real; a masked array's mask becomes NaN dropouts
    k = base_samples(dx)
    if len(y) < k + 2:
        raise InputError(
            f"elevation: {len(y)} samples at spacing {dx} m is shorter than the "
            f"{BASE_LENGTH} m moving-average base plus one interval"
        )
    if not allow_nan and not np.all(np.isfinite(y)):
        bad = int(np.flatnonzero(~np.isfinite(y))[0])
        raise InputError(
            f"elevation[{bad}]={float(y[bad])!r}: expected finite values (NaN and masked "
            "samples are dropouts); "
            "split the profile at dropouts or fill them explicitly"
        )
    return y, dx


def suspension_rate_reference(
    elevation: ArrayLike,
    spacing: float,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
) -> NDArray:
    """Suspension rate ``z1 - z3`` after each interval, by the straightforward recursion. [m/m]

    A plain Python loop, written to read like Sayers' reference program; it is
    the yardstick the fast kernel is tested against, not for production use.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations, no dropouts. [m]
    spacing : float
        Sample interval. [m]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car (E1926).
    speed : float
        Simulated speed, default 80 km/h. [m/s]

    Returns
    -------
    ndarray
        Suspension rate after each interval of the smoothed profile. [m/m]

    Examples
    --------
    >>> import numpy as np
    >>> rate = suspension_rate_reference(np.zeros(9), 0.25)  # a flat road
    >>> rate.shape, float(abs(rate).max())
    ((8,), 0.0)
    """
    y, dx = check_profile(elevation, spacing)
    st, pr = transition_matrices(dx, vehicle, speed)
    slope = profile_slope(y, dx)
    z = initial_state(y, dx, vehicle)
    out = np.empty(len(slope))
    for i, s in enumerate(slope):
        z = st @ z + pr * s
        out[i] = z[0] - z[2]
    return out


def running_iri_reference(
    elevation: ArrayLike,
    spacing: float,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
) -> tuple[NDArray, NDArray]:
    """Running IRI along the profile by the reference recursion.

    Parameters
    ----------
    elevation : array_like, shape (n,)
        Profile elevations, no dropouts. [m]
    spacing : float
        Sample interval. [m]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car (E1926).
    speed : float
        Simulated speed, default 80 km/h. [m/s]

    Returns
    -------
    distance : ndarray
        Distance from the first sample to the end of the smoothed interval
        each value covers. [m]
    iri : ndarray
        Mean ``|z1 - z3|`` from the start to that distance. [m/km]

    Examples
    --------
    A constant grade has no roughness (E1926 IRI is blind to slope):

    >>> import numpy as np
    >>> d, r = running_iri_reference(0.01 * np.arange(41) * 0.25, 0.25)
    >>> float(d[-1]), round(float(abs(r).max()), 9)
    (10.0, 0.0)
    """
    rate = suspension_rate_reference(elevation, spacing, vehicle, speed)
    n = np.arange(1, len(rate) + 1)
    return n * float(spacing), 1000.0 * np.cumsum(np.abs(rate)) / n


def iri(
    elevation: ArrayLike,
    spacing: float,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = IRI_SPEED,
    init: str = "e1926",
) -> float:
    """International Roughness Index of one profile (ASTM E1926). [m/km]

    Parameters
    ----------
    elevation : array_like
        Profile elevations at equal intervals. [m]
    spacing : float
        Sample interval. [m]
    vehicle : str or QuarterCar
        ``"golden-car"`` (the standard) or another quarter car.
    speed : float
        Simulated speed; IRI is defined at 80 km/h (ASTM E1926 clause 3.1.4). [m/s]
    init : {"e1926", "reference-program"}
        Start slope: over 11 m (default) or over 11 m plus one interval as the
        Fortran reference program; see :func:`initial_state`.

    Returns
    -------
    float
        IRI. [m/km] (1 m/km = 63.36 in/mi)

    Examples
    --------
    A straight grade has no roughness (to rounding); one 10 mm step in 100 m
    averages to about 0.34 m/km:

    >>> import numpy as np
    >>> x = np.arange(4001) * 0.025
    >>> round(iri(0.01 * x, 0.025), 9)
    0.0
    >>> round(iri(np.where(x > 50.0, 0.01, 0.0), 0.025), 2)
    0.34
    """
    y, dx, fused = _iri_input(elevation, spacing)
    st, pr = transition_matrices(dx, vehicle, speed)
    with np.errstate(invalid="ignore", over="ignore"):  # unchecked samples: NaN passes on
        z0 = initial_state(y, dx, vehicle, _check_init(init))
    total, count = abs_rate_sum(y, dx, st, pr, z0)
    if fused and not math.isfinite(total):
        check_profile(elevation, spacing)  # raises at the first refused sample
    return 1000.0 * total / count


def _iri_input(elevation: ArrayLike, spacing: float) -> tuple[NDArray, float, bool]:
    """The profile of :func:`iri` and whether its value checks are fused into the kernel.

    A 1-D float64 ``numpy.ndarray`` long enough for the compiled kernel
    (:func:`jointride.standards._kernel._use_jit`) is not scanned before the pass: a NaN
    or an infinite sample makes the slope of every interval it enters non-finite
    (each sample enters at least one counted interval when the profile is longer than
    two bases), the Golden Car's state then stays non-finite, and ``|z1 - z3| >= 0``
    sums to ``inf`` or NaN (IEEE 754 arithmetic, no fast-math flags in the kernels:
    NaN and infinity propagate, ``0 * inf`` is NaN).  So a finite total proves every
    sample finite, and a non-finite one sends the profile to :func:`check_profile`,
    which names the first refused sample as for any other input (a finite profile
    whose sum overflows passes it and gives ``inf``, as before).  Other inputs are
    checked first by :func:`check_profile`.

    Parameters
    ----------
    elevation : array_like
        Profile elevations. [m]
    spacing : float
        Sample interval. [m]

    Returns
    -------
    elevation : ndarray
        The elevations. [m]
    spacing : float
        The sample interval. [m]
    fused : bool
        True when the value checks are left to the kernel's total.
    """
    if type(elevation) is np.ndarray and elevation.ndim == 1 and elevation.dtype == np.float64:
        dx = check_spacing(spacing)
        k = base_samples(dx)
        n = elevation.shape[0] - k
        if n >= k and _use_jit(n, "auto"):
            return elevation, dx, True
    y, dx = check_profile(elevation, spacing)
    return y, dx, False


GOLDEN_CAR = PRESETS["golden-car"]


def jerk_loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm) -> None:  # type: ignore[no-untyped-def]
    """Sequential quarter-car jerk history, compiled (first-order hold, Liu & Wang Eq. 8).

    Fills ``jp`` and ``jm`` with the jerk at the start and end of each interval
    [m/s^3]; the compiled loop is imported on first call, so importing this
    module does not import numba.  Arguments as
    :func:`jointride.standards._kernel.jerk_square_sum` (``z`` [m], ``dt`` [s]).

    Parameters
    ----------
    z : ndarray, shape (N,)
        Profile, float64. [m]
    dt : float
        Time step ``dx / v``. [s]
    phi, f0, f1 : ndarray, shapes (4, 4), (4,), (4,)
        First-order-hold discretisation of the quarter car.
    c, d, e : ndarray (4,), float, float
        Jerk output ``C x + D z + E dz/dt``.
    x0 : ndarray, shape (4,)
        Initial state ``[zs, zs_dot, zu, w]``.
    jp, jm : ndarray, shape (N - 1,)
        Output: jerk at the start and end of each interval, filled in place. [m/s^3]

    Returns
    -------
    None
    """
    from ._kernel_jit import _jerk_loop as loop

    loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm)
