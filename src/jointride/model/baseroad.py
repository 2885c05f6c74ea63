"""Joints on a base road of given roughness: the IRI increase and PSI loss due to joints.

The base road is a Gaussian random profile with the ISO 8608 spectrum (an ISO
class, or scaled to a given IRI).  Its indices follow from the spectrum:

* suspension-rate variance :math:`\\sigma_r^2 = \\int G_d(n)\\,|k H_r(kv) M(k)|^2 dn`
  (``H_r`` Eq. 6 minus Eq. 5, ``M`` the E1926 moving average, ``k = 2 pi n``);
  for a Gaussian profile IRI = sqrt(2/pi) sigma_r exactly (the reasoning of Eq. 12);
* jerk variance :math:`\\sigma_J^2 = \\int G_d(n)\\,\\omega^6 |H_s|^2 dn` (Eq. 9 with a
  continuous spectrum).

Joints and base road are independent, so jerk variances add; the IRI of the
sum is the mean over one joint period of the folded-normal mean
:math:`E|\\mu + X|`, ``X ~ N(0, sigma_r^2)``, ``mu`` the joints' steady-state
rate waveform (Johnson, Kotz & Balakrishnan, *Continuous Univariate
Distributions*, folded normal):

.. math:: E|\\mu + X| = \\sigma\\sqrt{2/\\pi}\\,e^{-\\mu^2/2\\sigma^2}
          + \\mu\\,(1 - 2\\Phi(-\\mu/\\sigma)).

This is exact for a Gaussian base road and is checked against time-domain
simulation in ``tests/test_baseroad.py``.  It is this package's reading of the
paper's Figures 3 and 4 ("PSI reduction" and "increase of IRI" due to joints):
the paper computes the joints on a flat road and does not say what base road
its reductions are taken from.

Examples
--------
>>> from jointride.model.baseroad import base_road
>>> road = base_road(1.0)  # an ISO 8608 road (w = 2) of IRI 1 m/km
>>> road.label, round(float(road.gd0) * 1e6, 2)  # Gd(n0) [1e-6 m^3]
('IRI 1 m/km', 3.39)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import ndtr

from ..errors import InputError
from ..standards import e1926
from . import indices
from .geometry import JointGeometry
from .joints import JointResult, evaluate_joint, n_harmonics
from .roughness import DEFAULT_BAND, class_gd0, iso8608_psd
from .spectra import piecewise_linear_coefficients
from .tire import DEFAULT_CONTACT_LENGTH, envelope_gain
from .vehicle import QuarterCar, get_vehicle, relative_response, sprung_response

#: Points of the log-spaced quadrature grid over the band.
_GRID = 4001


@dataclass(frozen=True)
class BaseRoad:
    """A random base road: ISO 8608 spectrum ``Gd(n) = gd0 (n/0.1)^-w`` over ``band``.

    Attributes
    ----------
    gd0 : float
        Gd(n0) at n0 = 0.1 cycles/m. [m^3]
    waviness : float
        w. [-]
    band : (float, float)
        Spatial frequencies included. [cycles/m]
    label : str
    """

    gd0: float
    waviness: float = 2.0
    band: tuple[float, float] = DEFAULT_BAND
    label: str = ""

    def __post_init__(self) -> None:
        if not np.isfinite(self.gd0) or self.gd0 < 0:
            raise InputError(f"gd0={self.gd0!r}: expected a PSD level >= 0 m^3")
        lo, hi = self.band
        if not (0 < lo < hi):
            raise InputError(f"band={self.band!r}: expected 0 < low < high cycles/m")


def _grid(band: tuple[float, float]) -> np.ndarray:
    return np.geomspace(band[0], band[1], _GRID)


def _integrate(n: np.ndarray, f: np.ndarray) -> float:
    return float(np.trapezoid(f, n))


def rate_sigma(base: BaseRoad, vehicle: str | QuarterCar = "golden-car",
               speed: float = e1926.IRI_SPEED, moving_average: bool = True) -> float:
    """RMS suspension rate on the base road, sigma_r. [m/m]

    Parameters
    ----------
    base : BaseRoad
        ISO 8608 spectrum of the base road [m^3].
    vehicle : str or QuarterCar
        Vehicle (default the Golden Car).
    speed : float
        Speed. [m/s]
    moving_average : bool
        Apply the E1926 250 mm moving average (clause 8.2).

    Returns
    -------
    float
        sigma_r. [m/m]
    """
    n = _grid(base.band)
    k = 2.0 * np.pi * n
    h = k * relative_response(get_vehicle(vehicle), k * speed)
    if moving_average:
        h = h * indices.moving_average_gain(k)
    return float(np.sqrt(_integrate(n, iso8608_psd(n, base.gd0, base.waviness) * np.abs(h) ** 2)))


def base_iri(base: BaseRoad, vehicle: str | QuarterCar = "golden-car",
             speed: float = e1926.IRI_SPEED) -> float:
    """Expected E1926 IRI of the base road: 1000 sqrt(2/pi) sigma_r. [m/km]

    Parameters
    ----------
    base : BaseRoad
        ISO 8608 spectrum of the base road [m^3].
    vehicle : str or QuarterCar
        Vehicle (default the Golden Car).
    speed : float
        Speed. [m/s]

    Returns
    -------
    float
        IRI. [m/km]
    """
    return 1000.0 * np.sqrt(2.0 / np.pi) * rate_sigma(base, vehicle, speed)


def base_sigma_j(base: BaseRoad, vehicle: str | QuarterCar = "golden-car",
                 speed: float = e1926.IRI_SPEED,
                 contact_length: float = DEFAULT_CONTACT_LENGTH) -> float:
    """Jerk intensity on the base road (Eq. 9, continuous spectrum). [m/s^3]

    The roughness is seen through the tire's contact-length average
    (:func:`jointride.model.tire.envelope_gain`), as the joint profiles of Eqs. 13-14
    are; ``contact_length=0`` gives the bare profile.

    Parameters
    ----------
    base : BaseRoad
        ISO 8608 spectrum of the base road [m^3].
    vehicle : str or QuarterCar
        Vehicle (default the Golden Car).
    speed : float
        Speed. [m/s]
    contact_length : float
        Tire contact length of the envelope. [m]

    Returns
    -------
    float
        sigma_J. [m/s^3]
    """
    n = _grid(base.band)
    w = 2.0 * np.pi * n * speed
    # Gd(n) dn is the variance per cycles/m; jerk = (i w)^3 Hs z.
    hs = sprung_response(get_vehicle(vehicle), w) * envelope_gain(2.0 * np.pi * n, contact_length)
    f = iso8608_psd(n, base.gd0, base.waviness) * w**6 * np.abs(hs) ** 2
    return float(np.sqrt(_integrate(n, f)))


def base_road(spec: str | float, *, waviness: float = 2.0,
              band: tuple[float, float] = DEFAULT_BAND) -> BaseRoad:
    """A base road from an ISO 8608 class letter ("A"-"H") or a target IRI [m/km].

    For an IRI target the spectrum level is scaled so that :func:`base_iri`
    (Golden Car, 80 km/h) equals it (IRI is proportional to sqrt(gd0)).

    Parameters
    ----------
    spec : str or float
        ISO 8608 class letter, or the target IRI. [m/km]
    waviness : float
        Exponent w of ``Gd(n) = Gd(n0) (n/n0)^-w``. [-]
    band : (float, float)
        Spatial frequencies integrated over. [cycles/m]

    Returns
    -------
    BaseRoad
        Its ``gd0`` [m^3], ``waviness`` and ``band``.
    """
    if isinstance(spec, str) and spec.strip().upper() in "ABCDEFGH" and len(spec.strip()) == 1:
        return BaseRoad(class_gd0(spec), waviness, band, label=f"ISO 8608 class {spec.upper()}")
    try:
        target = float(spec)
    except (TypeError, ValueError):
        raise InputError(
            f"base road={spec!r}: expected an ISO 8608 class A-H or an IRI in m/km"
        ) from None
    if not np.isfinite(target) or target < 0:
        raise InputError(f"base road IRI={spec!r}: expected an IRI >= 0 m/km")
    unit = base_iri(BaseRoad(1e-6, waviness, band))
    return BaseRoad(1e-6 * (target / unit) ** 2, waviness, band, label=f"IRI {target:g} m/km")


def folded_normal_mean(mu: np.ndarray, sigma: float) -> np.ndarray:
    """E|mu + X| for X ~ N(0, sigma^2) (folded normal mean). [same unit as mu]

    Parameters
    ----------
    mu : ndarray
        Means. [any unit]
    sigma : float
        Standard deviation of X (0: ``|mu|``). [same unit]

    Returns
    -------
    ndarray
        ``sigma sqrt(2/pi) exp(-mu^2 / 2 sigma^2) + mu (1 - 2 Phi(-mu/sigma))``. [same unit]
    """
    mu = np.asarray(mu, dtype=float)
    if sigma <= 0:
        return np.abs(mu)
    return sigma * np.sqrt(2.0 / np.pi) * np.exp(-(mu**2) / (2 * sigma**2)) + mu * (
        1.0 - 2.0 * ndtr(-mu / sigma)
    )


@dataclass
class BaseRoadResult:
    """Indices of a base road with and without joints.

    IRI in m/km, sigma_J in m/s^3, PSI dimensionless.
    """

    base_label: str
    gd0: float
    iri_base: float
    iri_total: float
    sigma_j_base: float
    sigma_j_total: float
    psi_base: float
    psi_total: float
    joints: JointResult

    @property
    def iri_increase(self) -> float:
        """IRI due to the joints, iri_total - iri_base (0 below rounding). [m/km]"""
        d = self.iri_total - self.iri_base
        return 0.0 if abs(d) < 1e-12 * max(self.iri_base, 1.0) else float(d)

    @property
    def psi_reduction(self) -> float:
        """PSI lost to the joints, psi_base - psi_total; independent of sigma_J0. [-]"""
        return self.psi_base - self.psi_total

    def to_dict(self) -> dict[str, Any]:
        """The record, keys ``<quantity>_<unit>``; the joints' own record as ``joints_*``."""
        d: dict[str, Any] = {
            "base_label": self.base_label,
            "gd0_m3": float(self.gd0),
            "iri_base_m_per_km": self.iri_base,
            "iri_total_m_per_km": self.iri_total,
            "iri_increase_m_per_km": self.iri_increase,
            "sigma_j_base_m_per_s3": self.sigma_j_base,
            "sigma_j_total_m_per_s3": self.sigma_j_total,
            "psi_base": self.psi_base,
            "psi_total": self.psi_total,
            "psi_reduction": self.psi_reduction,
        }
        d.update({f"joints_{k}": v for k, v in self.joints.to_dict().items()})
        return d


def joints_on_base_road(
    geometry: JointGeometry,
    base: BaseRoad,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
    time_domain: bool = False,
) -> BaseRoadResult:
    """IRI increase and PSI reduction that joints add to a base road (Figures 3-4).

    Parameters
    ----------
    geometry : JointGeometry
        Joints [m]; its contact length also filters the base road's jerk.
    base : BaseRoad
        The random base road (ISO 8608 spectrum) [m^3].
    vehicle, speed
        Vehicle and speed [m/s] for jerk and PSI; IRI uses the Golden Car at 80 km/h.
    sigma_j0 : float, optional
        Eq. 10 threshold [m/s^3]. PSI reductions do not depend on it.
    beta : float
        Eq. 10 slope. [-]
    time_domain : bool
        Also the E1926 time-domain IRI of the joints alone.

    Returns
    -------
    BaseRoadResult
        IRI [m/km], sigma_J [m/s^3] and PSI with and without the joints.
    """
    joint = evaluate_joint(geometry, vehicle=vehicle, speed=speed, sigma_j0=sigma_j0,
                           beta=beta, time_domain=time_domain)
    profile = geometry.profile()
    c = piecewise_linear_coefficients(profile, n_harmonics(profile.period))
    wave = indices.suspension_rate_waveform(c, profile.period, moving_average=True)
    sr = rate_sigma(base)
    iri_total = 1000.0 * float(np.mean(folded_normal_mean(wave, sr)))
    sj_base = base_sigma_j(base, vehicle, speed, geometry.contact_length)
    sj_total = float(np.hypot(sj_base, joint.sigma_j))
    s0 = joint.sigma_j0
    return BaseRoadResult(
        base_label=base.label,
        gd0=base.gd0,
        iri_base=1000.0 * np.sqrt(2.0 / np.pi) * sr,
        iri_total=iri_total,
        sigma_j_base=sj_base,
        sigma_j_total=sj_total,
        psi_base=float(indices.psi(sj_base, s0, beta)),
        psi_total=float(indices.psi(sj_total, s0, beta)),
        joints=joint,
    )
