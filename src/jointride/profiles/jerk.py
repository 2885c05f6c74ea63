"""Ride quality (PSI) from jerk on measured profiles.

* **Ride quality (PSI) from jerk**: the sprung-mass jerk time history of a
  quarter car driven over the measured profile (time-domain form, Liu & Wang
  Eq. 8), its RMS ``sigma_J`` [m/s^3], and ``PSI = indices.psi(sigma_J)``
  (Eq. 10) with the joint model's calibrated ``sigma_J0``.

Units: SI inside (m, s; jerk m/s^3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import as_elevation, check_positive, check_spacing
from ..errors import InputError
from ..model.tire import DEFAULT_CONTACT_LENGTH, DEFAULT_TIRE_RADIUS, tire_envelope
from ..model.vehicle import QuarterCar, get_vehicle, state_space
from ..standards import e1926
from ..standards.e1926 import initial_state
from ..units import finite_or_none as _num
from .dropouts import fill_dropouts

#: Default speed of the jerk (PSI) simulation, 80 km/h. [m/s]
PSI_SPEED = 80.0 / 3.6
#: Default vehicle of the jerk (PSI) simulation: the Golden Car, the vehicle the joint
#: model's ``indices.SIGMA_J0`` is calibrated for (Golden Car at 80 km/h).
PSI_VEHICLE = "golden-car"


# --------------------------------------------------------------------------- jerk / PSI


def jerk_output(vehicle: str | QuarterCar) -> tuple[NDArray, float, float]:
    """Sprung-mass jerk as an output of the state-space model of :func:`vehicle.state_space`.

    With ``x_dot = A x + B z`` and ``zs_ddot = A[1] x + B[1] z``,

    .. math:: \\dddot z_s = (A_1 A)\\,x + (A_1 B)\\,z + B_1\\,\\dot z,

    Parameters
    ----------
    vehicle : str or QuarterCar
        Vehicle name (e.g. ``"golden-car"``, ``"liu-wang"``) or parameters.

    Returns
    -------
    C : ndarray (4,)
        ``A[1] @ A``. [1/s^3 ...]
    D : float
        ``A[1] @ B``, feedthrough of elevation. [1/s^3]
    E : float
        ``B[1] = c ct / mu``, feedthrough of the profile *rate* ``dz/dt``; zero
        when ``ct = 0`` (Golden Car), non-zero for the joint model's car
        (``liu-wang``, ct = 0.1 1/s). [1/s^2]

    Examples
    --------
    >>> C, D, E = jerk_output("golden-car")
    >>> C.shape, E
    ((4,), 0.0)
    """
    a, b, _ = state_space(get_vehicle(vehicle))
    return a[1] @ a, float(a[1] @ b), float(b[1])


def _foh_cached(vehicle: QuarterCar, dt: float) -> tuple[NDArray, NDArray, NDArray]:
    # the one discretisation of the vehicle (shared with E1926's ST and PR)
    return e1926.discretise(vehicle, dt)


def _foh_matrices(vehicle: QuarterCar, dt: float) -> tuple[NDArray, NDArray, NDArray]:
    """Exact discretisation for an input linear within each step (first-order hold).

    ``x[k+1] = PHI x[k] + F0 z[k] + F1 r[k]`` with ``r[k] = (z[k+1]-z[k])/dt``: the
    exponential of the augmented matrix ``[[A dt, B dt, 0], [0, 0, dt], [0, 0, 0]]``
    (:func:`jointride.standards.e1926.discretise`, the one discretisation of the
    vehicle; cached there); the caller gets its own copies.
    """
    return tuple(arr.copy() for arr in _foh_cached(vehicle, float(dt)))  # type: ignore[return-value]


def _jerk_loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm) -> None:
    """Sequential jerk history (compiled; :func:`jointride.standards._kernel_jit._jerk_loop`).

    Kept here as a thin wrapper so that importing this module does not import numba.
    """
    from ..standards.e1926 import jerk_loop as loop

    loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm)


@dataclass
class JerkHistory:
    """Sprung-mass jerk along the profile.

    Parameters
    ----------
    time : ndarray
        Time of each sample, ``i dx / v``. [s]
    jerk : ndarray
        Jerk at each sample (mean of the one-sided limits where the profile
        rate changes). [m/s^3]
    jerk_start, jerk_end : ndarray, length n-1
        Jerk at the start and end of each interval (one-sided limits). [m/s^3]
    dt : float
        Time step. [s]
    """

    time: NDArray
    jerk: NDArray
    jerk_start: NDArray
    jerk_end: NDArray
    dt: float

    def mean_square(self, skip_time: float = 0.0) -> float:
        """Time-mean of jerk^2 over ``t >= skip_time``, trapezoidal per interval. [m^2/s^6]

        Parameters
        ----------
        skip_time : float
            Initial time left out (start transient), >= 0. [s]

        Returns
        -------
        float
            Mean square jerk. [m^2/s^6]
        """
        if not math.isfinite(skip_time) or skip_time < 0:
            raise InputError(f"skip_time={skip_time!r}: expected a time >= 0 s")
        i0 = int(math.ceil(skip_time / self.dt - 1e-9))
        if i0 >= len(self.jerk_start):
            raise InputError(f"skip_time={skip_time!r}: not shorter than the simulation")
        js, je = self.jerk_start[i0:], self.jerk_end[i0:]
        return float(np.mean(0.5 * (js * js + je * je)))

    def rms(self, skip_time: float = 0.0) -> float:
        """RMS jerk sigma_J. [m/s^3]

        Parameters
        ----------
        skip_time : float
            Initial time left out (start transient), >= 0. [s]

        Returns
        -------
        float
            ``sqrt(mean_square(skip_time))``. [m/s^3]
        """
        return math.sqrt(self.mean_square(skip_time))


def _jerk_setup(
    elevation: ArrayLike, spacing: float, speed: float, vehicle: str | QuarterCar
) -> tuple[NDArray, float, NDArray, NDArray, NDArray, NDArray, float, float, NDArray, float]:
    """Checked profile and the model of :func:`jerk_history`.

    Returns ``z, dt, PHI, F0, F1, C, D, E, x0, ct/mu``.
    """
    dx = check_spacing(spacing)
    speed = check_positive(speed, "speed", "m/s")
    veh = get_vehicle(vehicle)
    z = np.ascontiguousarray(as_elevation(elevation))  # a mask's samples become NaN
    if z.ndim != 1 or len(z) < 2:
        raise InputError(f"elevation: expected a 1-D array of >= 2 samples, got shape {z.shape}")
    if not np.all(np.isfinite(z)):
        raise InputError("elevation: expected finite values; fill or split dropouts first")
    dt = dx / float(speed)
    phi, f0, f1 = _foh_matrices(veh, dt)
    c, d, e = jerk_output(veh)
    s0 = initial_state(z, dx)[0]
    g = veh.ct / veh.mu
    x0 = np.array([z[0], speed * s0, z[0], speed * s0 - g * z[0]])
    return z, dt, phi, f0, f1, np.ascontiguousarray(c), d, e, x0, g


def _skip_start(skip_time: float, dt: float, n_intervals: int) -> int:
    """First interval counted after ``skip_time``, as :meth:`JerkHistory.mean_square`."""
    if not math.isfinite(skip_time) or skip_time < 0:
        raise InputError(f"skip_time={skip_time!r}: expected a time >= 0 s")
    i0 = int(math.ceil(skip_time / dt - 1e-9))
    if i0 >= n_intervals:
        raise InputError(f"skip_time={skip_time!r}: not shorter than the simulation")
    # slice semantics of ``jerk_start[i0:]`` (a negative i0 counts from the end)
    return slice(i0, None).indices(n_intervals)[0]


def _jerk_mean_square(
    elevation: ArrayLike,
    spacing: float,
    *,
    speed: float = PSI_SPEED,
    vehicle: str | QuarterCar = PSI_VEHICLE,
    skip_time: float = 0.0,
    threads: int | None = None,
    fast: bool = True,
) -> float:
    """``jerk_history(...).mean_square(skip_time)`` without the history. [m^2/s^6]

    Sum of the trapezoidal jerk^2 per interval by
    :func:`jointride.standards.e1926.jerk_square_sum`
    (chunked, warm-up exact to float64 on long profiles; ``fast=False`` sequential).
    """
    from ..standards.e1926 import jerk_square_sum

    z, dt, phi, f0, f1, c, d, e, x0, g = _jerk_setup(elevation, spacing, speed, vehicle)
    start = _skip_start(skip_time, dt, len(z) - 1)
    total, count = jerk_square_sum(
        z, dt, phi, f0, f1, c, d, e, x0, g, start=start, threads=threads, fast=fast
    )
    return total / count


def jerk_history(
    elevation: ArrayLike,
    spacing: float,
    *,
    speed: float = PSI_SPEED,
    vehicle: str | QuarterCar = PSI_VEHICLE,
) -> JerkHistory:
    """Simulate the quarter car over the profile and return the sprung-mass jerk.

    Parameters
    ----------
    elevation : array_like, 1-D, finite
        Profile. [m]
    spacing : float
        Sample interval. [m]
    speed : float
        Travel speed. [m/s]
    vehicle : str or QuarterCar
        Default the Golden Car (the vehicle ``indices.SIGMA_J0`` is calibrated
        for); ``"liu-wang"`` has tire damping ct > 0, which adds the
        input-derivative term ``E dz/dt`` to the jerk.

    Returns
    -------
    JerkHistory
        Time [s], jerk at each sample and one-sided limits per interval [m/s^3].

    Notes
    -----
    The profile is taken as linear between samples, so the state update over
    each step ``dt = dx/v`` is exact (augmented matrix exponential, first-order
    hold).  Jerk is the output ``C x + D z + E dz/dt`` of :func:`jerk_output`
    (Liu & Wang Eq. 8 in the time domain); with ``ct > 0`` the ``E dz/dt`` term
    makes the jerk jump where the profile slope changes, so both one-sided
    values are kept and the mean square is integrated per interval.  The
    vehicle starts as if it had been travelling on the slope of the first 11 m
    (as ASTM E1926 clause 8.4): ``zs = zu = z[0]``, ``zs_dot = zu_dot = v s0``.

    Examples
    --------
    >>> import numpy as np
    >>> h = jerk_history(np.zeros(401), 0.25)
    >>> len(h.time), h.rms()
    (401, 0.0)
    """
    z, dt, phi, f0, f1, c, d, e, x0, _ = _jerk_setup(elevation, spacing, speed, vehicle)
    jp = np.empty(len(z) - 1)
    jm = np.empty(len(z) - 1)
    _jerk_loop(z, dt, phi, f0, f1, c, d, e, x0, jp, jm)
    jerk = np.empty(len(z))
    jerk[0] = jp[0]
    jerk[-1] = jm[-1]
    jerk[1:-1] = 0.5 * (jm[:-1] + jp[1:])
    return JerkHistory(time=np.arange(len(z)) * dt, jerk=jerk, jerk_start=jp, jerk_end=jm, dt=dt)


def jerk_rms_frequency(vehicle: str | QuarterCar, omega: ArrayLike, amplitude: ArrayLike) -> float:
    """RMS jerk of a sum of sinusoids by the frequency-domain form. [m/s^3]

    ``sigma_J^2 = sum |(i w)^3 Hs(w)|^2 |Z(w)|^2 / 2`` for components of
    amplitude ``|Z|`` [m] at angular frequency ``w`` [rad/s] (Liu & Wang,
    Eq. 8 in the frequency domain, physical sign of ct).

    Parameters
    ----------
    vehicle : str or QuarterCar
        Vehicle name or parameters.
    omega : array_like
        Angular frequency of each component. [rad/s]
    amplitude : array_like
        Elevation amplitude ``|Z|`` of each component, same shape. [m]

    Returns
    -------
    float
        RMS sprung-mass jerk sigma_J. [m/s^3]

    Examples
    --------
    >>> import math
    >>> round(jerk_rms_frequency("golden-car", [2 * math.pi], [0.001]), 4)
    0.3209
    """
    from ..model.vehicle import sprung_response

    w = np.asarray(omega, dtype=float)
    amp = np.asarray(amplitude, dtype=float)
    h = sprung_response(get_vehicle(vehicle), w)
    return float(np.sqrt(np.sum(np.abs((1j * w) ** 3 * h) ** 2 * amp**2 / 2.0)))


@dataclass
class JerkPSI:
    """PSI from sprung-mass jerk on a measured profile.

    Parameters
    ----------
    channel : str
    sigma_j : float
        RMS jerk. [m/s^3]
    psi : float
        Present Serviceability Index from ``indices.psi`` (Liu & Wang Eq. 10). [0-5]
    speed : float  [m/s]
    vehicle : str
    sigma_j0 : float
        Reference jerk intensity used. [m/s^3]
    beta : float  [-]
    valid : bool
    reason : str
    """

    channel: str
    sigma_j: float
    psi: float
    speed: float
    vehicle: str
    sigma_j0: float
    beta: float
    valid: bool
    reason: str

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the result.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "sigma_j_m_per_s3": _num(self.sigma_j),
            "psi": _num(self.psi),
            "psi_scale": "0-5",
            "speed_m_per_s": self.speed,
            "vehicle": self.vehicle,
            "sigma_j0_m_per_s3": _num(self.sigma_j0),
            "beta": self.beta,
            "valid": self.valid,
            "reason": self.reason,
        }

    def to_frame(self) -> Any:
        """The result as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        return pd.DataFrame([self.to_dict()])


def jerk_psi(
    elevation: ArrayLike,
    spacing: float,
    *,
    channel: str = "",
    speed: float = PSI_SPEED,
    vehicle: str | QuarterCar = PSI_VEHICLE,
    sigma_j0: float | None = None,
    beta: float = 2.8,
    fill: str | None = None,
    skip_time: float = 0.0,
    contact_length: float = DEFAULT_CONTACT_LENGTH,
    tire_radius: float = DEFAULT_TIRE_RADIUS,
) -> JerkPSI:
    """PSI of a measured profile from the RMS sprung-mass jerk (Liu & Wang Eqs. 8, 10).

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile; NaN = dropout. [m]
    spacing : float
        Sample interval. [m]
    channel : str
        Channel name carried into the result.
    speed : float
        Default 80 km/h. [m/s]
    vehicle : str or QuarterCar
        Default the Golden Car, for which ``indices.SIGMA_J0`` is calibrated;
        another vehicle with the default ``sigma_j0`` mixes calibrations.
    sigma_j0 : float, optional
        Reference jerk intensity; default ``jointride.model.indices.SIGMA_J0``. [m/s^3]
    beta : float
        Exponent of Eq. 10. [-]
    fill : {None, "linear"}
        A channel with remaining dropouts gives NaN (``valid=False``).
    skip_time : float
        Initial time left out of the RMS (start transient). [s]
    contact_length, tire_radius : float
        The profile is first passed through :func:`jointride.model.tire.tire_envelope`
        (bridging of narrow joint grooves by the rolling wheel, then the
        contact-length average), so the jerk is that of the profile the tire
        follows, as in the joint model; ``contact_length=0`` uses the raw
        profile. [m]

    Returns
    -------
    JerkPSI
        RMS jerk [m/s^3], PSI [0-5] and whether the channel could be analysed.

    Notes
    -----
    ``sigma_j`` is ``jerk_history(...).rms(skip_time)``, computed without the
    history by :func:`jointride.standards.e1926.jerk_square_sum` (chunked and parallel on
    long profiles, same numbers to ~1e-14 relative; docs/performance.md).

    Examples
    --------
    >>> import numpy as np
    >>> r = jerk_psi(np.zeros(4001), 0.25)
    >>> r.sigma_j, r.psi, r.valid
    (0.0, 5.0, True)
    """
    from ..model.indices import SIGMA_J0
    from ..model.indices import psi as psi_from_jerk

    veh = get_vehicle(vehicle)
    s0 = SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    y, _ = fill_dropouts(elevation, fill)  # checked there (as_elevation)
    if not np.all(np.isfinite(y)):
        n_bad = int(np.count_nonzero(~np.isfinite(y)))
        return JerkPSI(
            channel,
            math.nan,
            math.nan,
            float(speed),
            veh.name,
            s0,
            beta,
            False,
            f"{n_bad} dropout sample(s) (NaN); pass fill='linear' to interpolate",
        )
    y = tire_envelope(y, spacing, contact_length, tire_radius)
    # only the mean square is needed: chunked kernel, no history (see docs/performance.md)
    sigma = math.sqrt(_jerk_mean_square(y, spacing, speed=speed, vehicle=veh, skip_time=skip_time))
    value = float(psi_from_jerk(sigma, sigma_j0=s0, beta=beta))
    return JerkPSI(channel, sigma, value, float(speed), veh.name, s0, beta, True, "")


