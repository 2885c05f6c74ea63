"""Calibration of the jerk threshold sigma_J0 of Eq. 10 (the paper gives no value).

sigma_J0 is chosen so that PSI from jerk (Eq. 10) best fits, in least squares,
the PSR-IRI relation of Al-Omari & Darter (1994, TRR 1435, pp. 130-136):

.. math:: PSR = 5\\,e^{-0.26\\,IRI}\\qquad (IRI\\ \\text{in m/km})

on Gaussian random roads with the ISO 8608 displacement spectrum (waviness 2)
whose IRI spans 1-4 m/km, at the chosen speed and vehicle.  Jerk intensity
and IRI of such roads follow from the spectrum (:mod:`jointride.model.baseroad`);
both are proportional to the square root of the spectrum level, so their ratio
is one number per vehicle and speed and the fit is one-dimensional.

PSI *reductions* relative to a base road, ``beta log10(sigma_total/sigma_base)``,
do not depend on sigma_J0 at all.

Examples
--------
>>> from jointride.model.calibration import psr_al_omari_darter
>>> float(psr_al_omari_darter(0.0)), round(float(psr_al_omari_darter(2.0)), 3)  # PSR at 0, 2 m/km
(5.0, 2.973)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar

from ..errors import InputError
from ..standards import e1926
from . import indices
from .baseroad import BaseRoad, base_iri, base_sigma_j
from .tire import DEFAULT_CONTACT_LENGTH
from .vehicle import QuarterCar, get_vehicle

#: Al-Omari & Darter (1994) PSR-IRI coefficient, IRI in m/km. [km/m]
AL_OMARI_DARTER_COEFFICIENT = 0.26


def psr_al_omari_darter(iri: np.ndarray) -> np.ndarray:
    """Present Serviceability Rating from IRI, PSR = 5 exp(-0.26 IRI). [-]

    IRI in m/km (Al-Omari & Darter 1994; in in/mi the coefficient is 0.0041).

    Parameters
    ----------
    iri : ndarray
        IRI. [m/km]

    Returns
    -------
    ndarray
        PSR, 0-5. [-]
    """
    return 5.0 * np.exp(-AL_OMARI_DARTER_COEFFICIENT * np.asarray(iri, dtype=float))


@dataclass
class CalibrationResult:
    """Result of :func:`calibrate_sigma_j0`.

    Attributes
    ----------
    sigma_j0 : float
        Fitted threshold. [m/s^3]
    rms_residual, max_residual : float
        Of PSI(jerk) - PSR over the IRI grid. [PSI units]
    jerk_per_iri : float
        sigma_J / IRI on ISO (w = 2) roads for this vehicle and speed. [(m/s^3)/(m/km)]
    table : DataFrame
        iri [m/km], sigma_j [m/s^3], psr, psi.
    """

    sigma_j0: float
    rms_residual: float
    max_residual: float
    jerk_per_iri: float
    vehicle: str
    speed: float
    table: pd.DataFrame

    def to_dict(self) -> dict[str, Any]:
        """The record of ``jointride calibrate`` (keys ``<quantity>_<unit>``, SI).

        Returns
        -------
        dict
        """
        return {
            "sigma_j0_m_per_s3": self.sigma_j0,
            "psi_rms_residual": self.rms_residual,
            "psi_max_residual": self.max_residual,
            "jerk_per_iri_km_per_s3": self.jerk_per_iri,
            "vehicle": self.vehicle,
            "speed_m_per_s": self.speed,
        }


def calibrate_sigma_j0(
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    iri_range: tuple[float, float] = (1.0, 4.0),
    n_points: int = 31,
    beta: float = indices.BETA,
    waviness: float = 2.0,
    contact_length: float = DEFAULT_CONTACT_LENGTH,
) -> CalibrationResult:
    """Fit sigma_J0 of Eq. 10 to Al-Omari & Darter's PSR-IRI relation (see module notes).

    Parameters
    ----------
    vehicle : str or QuarterCar
        Vehicle for the jerk (IRI is always the Golden Car at 80 km/h).
    speed : float
        Speed for the jerk. [m/s]
    iri_range : (float, float)
        IRI span of the random roads. [m/km]
    n_points : int
        IRI grid points, equally spaced.
    beta : float
        Eq. 10 slope.
    waviness : float
        Exponent w of the random roads' ISO 8608 spectrum ``Gd(n0) (n/n0)^-w``. [-]
    contact_length : float
        Tire contact length through which the jerk sees the road. [m]

    Returns
    -------
    CalibrationResult
    """
    lo, hi = iri_range
    if not (0 < lo < hi) or not np.isfinite(hi):
        raise InputError(f"iri_range={iri_range!r}: expected 0 < low < high m/km")
    if n_points < 2:
        raise InputError(f"n_points={n_points!r}: expected at least 2")
    veh = get_vehicle(vehicle)
    unit = BaseRoad(1e-6, waviness)
    ratio = base_sigma_j(unit, veh, speed, contact_length) / base_iri(unit)
    iri = np.linspace(lo, hi, n_points)
    sj = ratio * iri
    psr = psr_al_omari_darter(iri)

    def cost(log_s0: float) -> float:
        return float(np.sum((indices.psi(sj, 10.0**log_s0, beta) - psr) ** 2))

    # Unclamped least squares in log10(sigma_J0) as the starting bracket.
    guess = float(np.mean(np.log10(sj) - (5.0 - psr) / beta))
    best = minimize_scalar(cost, bracket=(guess - 0.5, guess + 0.5), tol=1e-12)
    s0 = float(10.0**best.x)
    psi_fit = indices.psi(sj, s0, beta)
    resid = psi_fit - psr
    table = pd.DataFrame({"iri_m_per_km": iri, "sigma_j_m_per_s3": sj, "psr": psr, "psi": psi_fit})
    return CalibrationResult(
        sigma_j0=s0,
        rms_residual=float(np.sqrt(np.mean(resid**2))),
        max_residual=float(np.max(np.abs(resid))),
        jerk_per_iri=float(ratio),
        vehicle=veh.name,
        speed=float(speed),
        table=table,
    )
