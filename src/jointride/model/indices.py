"""Ride indices from a periodic profile's spectrum: sigma_J, PSI and IRI (Eqs. 9-12).

All functions take the complex Fourier coefficients ``c_n = A_n exp(-i phi_n)``
of :mod:`jointride.model.spectra` for harmonics n = 1..N of a profile of period P.
The speed ``v`` maps wavenumber to frequency, ``omega_n = 2 pi n v / P``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..standards.e1926 import BASE_LENGTH, IRI_SPEED
from .spectra import synthesize, wavenumbers
from .vehicle import Convention, QuarterCar, get_vehicle, relative_response, sprung_response

#: Fechner-law slope of PSI against log10 jerk intensity (Liu & Wang, after Eq. 10). [-]
BETA = 2.80

#: Jerk-intensity threshold sigma_J0 for the Golden Car at 80 km/h. [m/s^3]
#: Calibrated by :func:`jointride.model.calibration.calibrate_sigma_j0` against
#: Al-Omari & Darter (1994), PSR = 5 exp(-0.26 IRI), on ISO 8608 (w = 2)
#: random profiles with IRI 1-4 m/km; see docs/model.md.  The paper gives no value.
SIGMA_J0 = 3.791


def _check_speed(speed: float) -> float:
    if not np.isfinite(speed) or speed <= 0:
        raise InputError(f"speed={speed!r}: expected a speed > 0 m/s")
    return float(speed)


def moving_average_gain(k: ArrayLike, base: float = BASE_LENGTH) -> NDArray:
    """Complex gain of the E1926 slope-over-base smoothing on a harmonic of wavenumber k. [-]

    ``(y(x + b) - y(x)) / b`` applied to ``exp(ikx)`` gives
    ``ik exp(ikb/2) sinc(kb/2)`` times the harmonic; this returns the factor
    multiplying the plain slope ``ik``: ``exp(ikb/2) sin(kb/2)/(kb/2)``
    (ASTM E1926 clause 8.2; the 250 mm moving average).

    Parameters
    ----------
    k : array_like
        Wavenumbers. [rad/m]
    base : float
        Base length b of the slope, default 0.25 m (E1926). [m]

    Returns
    -------
    ndarray of complex
        Gain on each wavenumber. [-]

    Examples
    --------
    >>> import numpy as np
    >>> g = moving_average_gain([0.0, 2 * np.pi / 0.25])  # a 250 mm wave is removed
    >>> np.round(np.abs(g), 12).tolist()
    [1.0, 0.0]
    """
    k = np.asarray(k, dtype=float)
    return np.exp(0.5j * k * base) * np.sinc(k * base / (2.0 * np.pi))


def jerk_intensity(
    coefficients: ArrayLike,
    period: float,
    speed: float,
    vehicle: str | QuarterCar = "golden-car",
    convention: Convention = "physical",
) -> float:
    """Jerk intensity sigma_J of the sprung mass, Liu & Wang Eq. 9. [m/s^3]

    Parameters
    ----------
    coefficients : array_like of complex
        c_n for n = 1..N. [m]
    period : float
        Profile period P. [m]
    speed : float
        Vehicle speed v. [m/s]
    vehicle : str or QuarterCar
    convention : {"physical", "paper"}
        Sign of the tire damping (see :mod:`jointride.model.vehicle`).

    Returns
    -------
    float
        Jerk intensity sigma_J, the RMS of the sprung-mass jerk. [m/s^3]

    Notes
    -----
    .. math:: \\sigma_J^2 = \\sum_n \\omega_n^6 A_n^2
              \\frac{(k_s^2 + \\omega_n^2 c_s^2)(k_t^2 + \\omega_n^2 c_t^2)}{2\\Theta\\Theta^*}

    i.e. the mean square of the jerk (Eq. 8), the third time derivative of Eq. 6.

    Examples
    --------
    One harmonic of amplitude 1 mm on a 5 m period at 80 km/h:

    >>> round(jerk_intensity([0.001], 5.0, 80 / 3.6), 3)
    4.137
    """
    v = _check_speed(speed)
    c = np.asarray(coefficients)
    omega = wavenumbers(period, len(c)) * v
    hs = sprung_response(get_vehicle(vehicle), omega, convention)
    return float(np.sqrt(0.5 * np.sum(np.abs(c) ** 2 * omega**6 * np.abs(hs) ** 2)))


def psi(sigma_j: ArrayLike, sigma_j0: float | None = None, beta: float = BETA) -> NDArray:
    """Present Serviceability Index from jerk intensity, Liu & Wang Eq. 10. [0-5]

    Parameters
    ----------
    sigma_j : array_like
        Jerk intensity. [m/s^3]
    sigma_j0 : float, optional
        Threshold jerk; default :data:`SIGMA_J0`. [m/s^3]
    beta : float
        Slope, default 2.80 (the paper). [-]

    Returns
    -------
    ndarray or float
        ``PSI = 5 - beta log10(sigma_J / sigma_J0)``, clamped to [0, 5].

    Notes
    -----
    The paper writes ``log``; Fechner's law as used by Liu & Herman (1999) is
    in decimal logarithms, which is what this uses.
    """
    s0 = _eq10_constants(sigma_j0, beta)
    s = np.asarray(sigma_j, dtype=float)
    if np.any(s < 0) or np.any(~np.isfinite(s)):
        raise InputError(f"sigma_j={sigma_j!r}: expected finite values >= 0 m/s^3")
    with np.errstate(divide="ignore"):
        value = 5.0 - beta * np.log10(s / s0)
    out = np.clip(value, 0.0, 5.0)
    return out if out.ndim else float(out)  # type: ignore[return-value]


def _eq10_constants(sigma_j0: float | None, beta: float) -> float:
    """The threshold jerk sigma_J0 of Eq. 10 (default :data:`SIGMA_J0`) [m/s^3], with
    ``sigma_j0`` and ``beta`` checked > 0."""
    s0 = SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    if not np.isfinite(s0) or s0 <= 0:
        raise InputError(f"sigma_j0={sigma_j0!r}: expected a jerk > 0 m/s^3")
    if not np.isfinite(beta) or beta <= 0:
        raise InputError(f"beta={beta!r}: expected a slope > 0 (the paper's is 2.80)")
    return s0


def sigma_j_from_psi(psi_value: float, sigma_j0: float | None = None, beta: float = BETA) -> float:
    """Jerk intensity of a given PSI: the inverse of Liu & Wang Eq. 10. [m/s^3]

    ``sigma_J = sigma_J0 10^((5 - PSI) / beta)``, for ``0 < PSI <= 5`` (at PSI 0
    Eq. 10 is clamped, so its inverse is not defined there).

    Parameters
    ----------
    psi_value : float
        Present Serviceability Index, 0 < PSI <= 5. [-]
    sigma_j0 : float, optional
        Threshold jerk; default :data:`SIGMA_J0`. [m/s^3]
    beta : float
        Slope of Eq. 10, default 2.80. [-]

    Returns
    -------
    float
        Jerk intensity. [m/s^3]

    Examples
    --------
    >>> round(sigma_j_from_psi(5.0), 3), round(float(psi(sigma_j_from_psi(2.9))), 12)
    (3.791, 2.9)
    """
    s0 = _eq10_constants(sigma_j0, beta)
    p = float(psi_value)
    if not 0 < p <= 5:
        raise InputError(f"psi={psi_value!r}: expected 0 < PSI <= 5")
    return s0 * 10 ** ((5.0 - p) / beta)


def relative_slope_coefficients(
    coefficients: ArrayLike,
    period: float,
    speed: float = IRI_SPEED,
    vehicle: str | QuarterCar = "golden-car",
    moving_average: bool = True,
    convention: Convention = "physical",
) -> NDArray:
    """Fourier coefficients of the suspension rate d(zs - zu)/dx. [m/m]

    ``r_n = i k_n (H_s - H_u)(omega_n) c_n`` (the difference of Eqs. 6 and 5,
    differentiated), times the 250 mm moving-average gain when
    ``moving_average`` (ASTM E1926 clause 8.2).

    Parameters
    ----------
    coefficients : array_like of complex
        Profile coefficients c_n for n = 1..N. [m]
    period : float
        Profile period P. [m]
    speed : float
        Vehicle speed, default 80 km/h (E1926). [m/s]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car.
    moving_average : bool
        Apply the 250 mm moving-average gain of E1926.
    convention : {"physical", "paper"}
        Sign of the tire damping (see :mod:`jointride.model.vehicle`).

    Returns
    -------
    ndarray of complex
        Coefficients r_n of the suspension rate. [m/m]

    Examples
    --------
    >>> r = relative_slope_coefficients([0.001], 5.0)
    >>> round(float(abs(r[0])), 7)
    0.0014638
    """
    v = _check_speed(speed)
    c = np.asarray(coefficients)
    k = wavenumbers(period, len(c))
    r = 1j * k * relative_response(get_vehicle(vehicle), k * v, convention) * c
    if moving_average:
        r = r * moving_average_gain(k)
    return r


def iri_gaussian(
    coefficients: ArrayLike,
    period: float,
    speed: float = IRI_SPEED,
    vehicle: str | QuarterCar = "golden-car",
    moving_average: bool = False,
    convention: Convention = "physical",
) -> float:
    """IRI from the spectrum assuming a Gaussian suspension rate, Liu & Wang Eq. 12. [m/km]

    Notes
    -----
    .. math:: IRI = \\frac{1}{v}\\sqrt{\\frac{1}{\\pi}}\\left\\{\\sum_n
              \\frac{M_s^2\\omega_n^6 A_n^2 (k_t^2+\\omega_n^2c_t^2)}{\\Theta\\Theta^*}
              \\right\\}^{1/2}

    the mean of ``|X|`` for a zero-mean Gaussian X of the same variance as the
    suspension rate: ``sqrt(2/pi) * RMS``.  A periodic joint waveform is not
    Gaussian; :func:`iri_exact` gives the exact mean and the docs show the bias.
    ``moving_average=False`` is Eq. 12 as printed.

    Parameters
    ----------
    coefficients : array_like of complex
        Profile coefficients c_n for n = 1..N. [m]
    period : float
        Profile period P. [m]
    speed : float
        Vehicle speed, default 80 km/h (E1926). [m/s]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car.
    moving_average : bool
        Apply the 250 mm moving average of E1926 clause 8.2 (not in Eq. 12).
    convention : {"physical", "paper"}
        Sign of the tire damping (see :mod:`jointride.model.vehicle`).

    Returns
    -------
    float
        IRI under the Gaussian assumption. [m/km]

    Examples
    --------
    For one harmonic the suspension rate is a sinusoid, whose mean ``|.|`` is
    ``2/pi`` of its amplitude while the Gaussian rule gives ``1/sqrt(pi)``; the exact
    IRI is then ``2/sqrt(pi)`` = 1.1284 times this one:

    >>> g = iri_gaussian([0.001], 5.0)
    >>> round(g, 4), round(iri_exact([0.001], 5.0) / g, 4)
    (0.8293, 1.1284)
    """
    r = relative_slope_coefficients(coefficients, period, speed, vehicle, moving_average,
                                    convention)
    rms = np.sqrt(0.5 * np.sum(np.abs(r) ** 2))
    return float(1000.0 * np.sqrt(2.0 / np.pi) * rms)


def suspension_rate_waveform(
    coefficients: ArrayLike,
    period: float,
    speed: float = IRI_SPEED,
    vehicle: str | QuarterCar = "golden-car",
    moving_average: bool = False,
    oversample: int = 8,
    convention: Convention = "physical",
) -> NDArray:
    """Steady-state suspension rate over one period, synthesized from its harmonics. [m/m]

    The rate coefficients of :func:`relative_slope_coefficients` (Eqs. 5-6,
    differentiated) summed on a uniform grid by :func:`~jointride.model.spectra.synthesize`.

    Parameters
    ----------
    coefficients : array_like of complex
        Profile coefficients c_n for n = 1..N. [m]
    period : float
        Profile period P. [m]
    speed : float
        Vehicle speed, default 80 km/h (E1926). [m/s]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car.
    moving_average : bool
        Apply the 250 mm moving average of E1926 clause 8.2.
    oversample : int
        Grid points per harmonic and half-wave; the grid has a power of two >= 4096
        points.
    convention : {"physical", "paper"}
        Sign of the tire damping (see :mod:`jointride.model.vehicle`).

    Returns
    -------
    ndarray of float
        Suspension rate at ``x = j P / n_points``, j = 0..n_points-1. [m/m]

    Examples
    --------
    >>> w = suspension_rate_waveform([0.001], 5.0)
    >>> w.shape, round(float(abs(w).max()), 6)
    ((4096,), 0.00147)
    """
    r = relative_slope_coefficients(coefficients, period, speed, vehicle, moving_average,
                                    convention)
    n_points = 1 << int(np.ceil(np.log2(max(4096, oversample * 2 * len(r)))))
    return synthesize(r, period, n_points)


def iri_exact(
    coefficients: ArrayLike,
    period: float,
    speed: float = IRI_SPEED,
    vehicle: str | QuarterCar = "golden-car",
    moving_average: bool = False,
    convention: Convention = "physical",
) -> float:
    """IRI of the periodic steady state: the mean of |suspension rate| over a period. [m/km]

    Liu & Wang Eq. 11 evaluated exactly for a periodic profile: the rate
    waveform is synthesized from its harmonics (Eqs. 5-6) on a fine grid and
    ``|.|`` averaged.  With ``moving_average=True`` the 250 mm moving average of
    ASTM E1926 clause 8.2 is applied first; this is then the E1926 IRI of the
    infinitely long periodic pavement.

    Parameters
    ----------
    coefficients : array_like of complex
        Profile coefficients c_n for n = 1..N. [m]
    period : float
        Profile period P. [m]
    speed : float
        Vehicle speed, default 80 km/h (E1926). [m/s]
    vehicle : str or QuarterCar
        Vehicle model, default the Golden Car.
    moving_average : bool
        Apply the 250 mm moving average of E1926 clause 8.2 first.
    convention : {"physical", "paper"}
        Sign of the tire damping (see :mod:`jointride.model.vehicle`).

    Returns
    -------
    float
        IRI of the periodic steady state. [m/km]

    Examples
    --------
    One harmonic: the mean ``|.|`` of a sinusoid is ``2/pi`` of its amplitude.

    >>> import numpy as np
    >>> amp = abs(relative_slope_coefficients([0.001], 5.0, moving_average=False)[0])
    >>> round(float(iri_exact([0.001], 5.0) / (1000 * 2 / np.pi * amp)), 6)
    1.0
    """
    wave = suspension_rate_waveform(coefficients, period, speed, vehicle, moving_average,
                                    convention=convention)
    return float(1000.0 * np.mean(np.abs(wave)))
