"""The vehicle's frequency response and a joint profile's harmonics (the calculator's plot).

The sprung-mass response ``|Hs|`` (Liu & Wang Eq. 6, physical sign of the tire
damping) and its jerk gain ``omega^3 |Hs|``; the profile's harmonic amplitudes
``A_n = |c_n|`` (Eqs. 3-4) at the temporal frequencies ``f_n = n v / P``, and each
harmonic's jerk amplitude ``omega_n^3 |Hs(omega_n)| A_n``, whose root-sum-square over
sqrt 2 is sigma_J (Eq. 9).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .geometry import JointGeometry
from .vehicle import QuarterCar

#: Frequency band of the response curve [Hz]: below the sprung-mass mode (about 1 Hz) to
#: well above the wheel hop (about 10 Hz).
RESPONSE_BAND = (0.1, 100.0)


def harmonic_response(geometry: JointGeometry, vehicle: str | QuarterCar = "golden-car",
                      speed: float = 80.0 / 3.6, n_points: int = 300,
                      band: tuple[float, float] = RESPONSE_BAND) -> dict[str, Any]:
    """The vehicle's frequency response and the joint profile's harmonics at ``speed``.

    Parameters
    ----------
    geometry : JointGeometry
        The joints (:meth:`jointride.model.geometry.JointGeometry.profile`).
    vehicle : str or QuarterCar
        Vehicle of the response and jerk.
    speed : float
        Travel speed. [m/s]
    n_points : int
        Points of the response curve, log-spaced from ``band[0]`` to the higher of
        ``band[1]`` and the last harmonic's frequency.
    band : (float, float)
        Frequency band of the curve. [Hz]

    Returns
    -------
    dict
        ``frequency_hz`` [Hz], ``hs`` [-], ``jerk_gain_per_s3`` [1/s^3] of the curve;
        ``harmonic_frequency_hz`` [Hz], ``harmonic_amplitude_mm`` [mm],
        ``harmonic_jerk_m_per_s3`` [m/s^3] of the harmonics up to 200 cycles/m
        (:data:`jointride.model.joints.MAX_FREQUENCY`); ``sigma_j_m_per_s3`` (Eq. 9);
        ``vehicle``, ``speed_m_per_s`` [m/s], ``units``.

    Examples
    --------
    >>> r = harmonic_response(JointGeometry(fault=0.003), n_points=5)
    >>> len(r["frequency_hz"]), round(r["harmonic_frequency_hz"][0], 4)  # v / P [Hz]
    (5, 4.9273)
    """
    from .indices import jerk_intensity
    from .joints import n_harmonics
    from .spectra import piecewise_linear_coefficients
    from .vehicle import get_vehicle, sprung_response

    car = get_vehicle(vehicle)
    speed = float(speed)
    prof = geometry.profile()
    n = n_harmonics(prof.period)
    c = piecewise_linear_coefficients(prof, n)
    fn = np.arange(1, n + 1) * speed / prof.period
    f = np.geomspace(band[0], max(band[1], float(fn[-1])), max(2, int(n_points)))
    w = 2.0 * np.pi * f
    hs = np.abs(sprung_response(car, w))
    wn = 2.0 * np.pi * fn
    jerk = np.abs(c) * wn**3 * np.abs(sprung_response(car, wn))
    return {
        "frequency_hz": f.tolist(), "hs": hs.tolist(), "jerk_gain_per_s3": (w**3 * hs).tolist(),
        "harmonic_frequency_hz": fn.tolist(),
        "harmonic_amplitude_mm": (1e3 * np.abs(c)).tolist(),
        "harmonic_jerk_m_per_s3": jerk.tolist(),
        "sigma_j_m_per_s3": jerk_intensity(c, prof.period, speed, car),  # Eq. 9
        "vehicle": str(getattr(car, "name", car)), "speed_m_per_s": speed,
        "units": {"frequency_hz": "Hz", "hs": "-", "jerk_gain_per_s3": "1/s^3",
                  "harmonic_frequency_hz": "Hz", "harmonic_amplitude_mm": "mm",
                  "harmonic_jerk_m_per_s3": "m/s^3", "sigma_j_m_per_s3": "m/s^3",
                  "speed_m_per_s": "m/s"},
    }


__all__ = ["RESPONSE_BAND", "harmonic_response"]
