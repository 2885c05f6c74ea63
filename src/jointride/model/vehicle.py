"""Quarter-car vehicle model: parameters, presets and frequency responses.

All parameters are given per unit sprung mass (the usual normalisation of the
Golden Car, ASTM E1926 clause 7 / Sayers 1995), so the model is independent of
the absolute mass.

Glossary (used across the package)
----------------------------------
k1   tire stiffness / sprung mass          kt/ms  [1/s^2]
k2   suspension stiffness / sprung mass    ks/ms  [1/s^2]
c    suspension damping / sprung mass      cs/ms  [1/s]
ct   tire damping / sprung mass            ct/ms  [1/s]
mu   unsprung mass / sprung mass           mu/ms  [-]
omega  angular frequency                         [rad/s]

Sign of the tire damping
------------------------
The paper's Eq. 2 reads ``Ms zs'' + Mu zu'' + ct (z' - zu') = kt (z - zu)``;
moving the tire-damping term to the right-hand side gives it the sign of a
*negative* damper (energy is fed into the wheel whenever it moves relative to
the road).  Newton's law for the wheel gives
``Ms zs'' + Mu zu'' = kt (z - zu) + ct (z' - zu')``.  The printed Eqs. 5-7
follow the printed Eq. 2 (``kt - i omega ct``).  This module uses the
physical sign by default; ``convention="paper"`` gives the printed form.  The
two coincide when ``ct = 0`` (the Golden Car), see ``tests/test_vehicle.py``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError

# the quarter car itself is the standard's (ASTM E1926 clause 7); its responses are here
from ..standards.quarter_car import PRESETS, QuarterCar, get_vehicle, state_space

Convention = Literal["physical", "paper"]
CONVENTIONS: tuple[str, ...] = ("physical", "paper")


def _check_convention(convention: str) -> None:
    if convention not in CONVENTIONS:
        raise InputError(
            f"convention={convention!r}: expected one of {', '.join(CONVENTIONS)}"
        )


def _impedances(
    vehicle: QuarterCar, omega: ArrayLike, convention: str
) -> tuple[NDArray, NDArray, NDArray]:
    """omega [rad/s], suspension (ks + i w cs)/ms and tire (kt +/- i w ct)/ms impedances."""
    _check_convention(convention)
    w = np.asarray(omega, dtype=float)
    sign = 1.0 if convention == "physical" else -1.0
    return w, vehicle.k2 + 1j * w * vehicle.c, vehicle.k1 + sign * 1j * w * vehicle.ct


def theta(vehicle: QuarterCar, omega: ArrayLike, convention: Convention = "physical") -> NDArray:
    """Characteristic polynomial Theta(omega) of the quarter car, per unit sprung mass squared.

    Parameters
    ----------
    vehicle : QuarterCar
    omega : array_like
        Angular frequency. [rad/s]
    convention : {"physical", "paper"}
        ``"paper"`` uses the printed sign of the tire damping.

    Returns
    -------
    ndarray of complex
        Theta / ms^2. [1/s^4]

    Notes
    -----
    Liu & Wang Eq. 7 with the physical sign of ct (see module notes):

    .. math:: \\Theta = (k_t - M_u\\omega^2 + i\\omega c_t)(k_s - M_s\\omega^2 + i\\omega c_s)
              - M_s\\omega^2 (k_s + i\\omega c_s)
    """
    w, s, t = _impedances(vehicle, omega, convention)
    return (t - vehicle.mu * w**2) * (s - w**2) - w**2 * s


def sprung_response(
    vehicle: QuarterCar, omega: ArrayLike, convention: Convention = "physical"
) -> NDArray:
    """Sprung-mass displacement per unit profile displacement, Hs = Zs/Z. [-]

    Parameters
    ----------
    vehicle : QuarterCar
        The vehicle.
    omega : array_like
        Angular frequency. [rad/s]
    convention : {"physical", "paper"}
        Sign of the tire damping (docs/model.md, deviation 1).

    Returns
    -------
    ndarray of complex
        Hs(omega). [-]

    Notes
    -----
    Liu & Wang Eq. 6 (physical sign of ct):
    :math:`H_s = (k_s + i\\omega c_s)(k_t + i\\omega c_t) / \\Theta`.
    """
    w, s, t = _impedances(vehicle, omega, convention)
    return s * t / theta(vehicle, w, convention)


def unsprung_response(
    vehicle: QuarterCar, omega: ArrayLike, convention: Convention = "physical"
) -> NDArray:
    """Unsprung-mass (axle) displacement per unit profile displacement, Hu = Zu/Z. [-]

    Parameters
    ----------
    vehicle : QuarterCar
        The vehicle.
    omega : array_like
        Angular frequency. [rad/s]
    convention : {"physical", "paper"}
        Sign of the tire damping (docs/model.md, deviation 1).

    Returns
    -------
    ndarray of complex
        Hu(omega). [-]

    Notes
    -----
    Liu & Wang Eq. 5 (physical sign of ct):
    :math:`H_u = (k_s - M_s\\omega^2 + i\\omega c_s)(k_t + i\\omega c_t) / \\Theta`.
    """
    w, s, t = _impedances(vehicle, omega, convention)
    return (s - w**2) * t / theta(vehicle, w, convention)


def relative_response(
    vehicle: QuarterCar, omega: ArrayLike, convention: Convention = "physical"
) -> NDArray:
    """Suspension stroke per unit profile displacement, (Zs - Zu)/Z. [-]

    Parameters
    ----------
    vehicle : QuarterCar
        The vehicle.
    omega : array_like
        Angular frequency. [rad/s]
    convention : {"physical", "paper"}
        Sign of the tire damping (docs/model.md, deviation 1).

    Returns
    -------
    ndarray of complex
        Hs(omega) - Hu(omega). [-]

    Notes
    -----
    Difference of Eqs. 6 and 5: :math:`H_s - H_u = M_s\\omega^2 (k_t + i\\omega c_t)/\\Theta`;
    its squared modulus times :math:`\\omega^2` is the summand of Eq. 12.
    """
    w, _, t = _impedances(vehicle, omega, convention)
    return w**2 * t / theta(vehicle, w, convention)


__all__ = ["CONVENTIONS", "PRESETS", "QuarterCar", "get_vehicle", "relative_response",
           "sprung_response", "state_space", "theta", "unsprung_response"]
