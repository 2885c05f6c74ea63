"""The quarter car of ASTM E1926 and of the joint model: parameters, presets, state space.

All parameters are given per unit sprung mass (the usual normalisation of the
Golden Car, ASTM E1926 clause 7 / Sayers 1995).  The standard simulates it
(:mod:`jointride.standards.e1926`) and the joint model takes its frequency
responses (:mod:`jointride.model.vehicle`, Liu & Wang Eqs. 5-6); both use the
definitions here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError


@dataclass(frozen=True)
class QuarterCar:
    """Quarter-car parameters per unit sprung mass.

    Parameters
    ----------
    k1 : float
        Tire stiffness over sprung mass, kt/ms. [1/s^2]
    k2 : float
        Suspension stiffness over sprung mass, ks/ms. [1/s^2]
    c : float
        Suspension damping over sprung mass, cs/ms. [1/s]
    mu : float
        Unsprung over sprung mass, mu/ms. [-]
    ct : float, default 0
        Tire damping over sprung mass, ct/ms. [1/s]
    name : str
        Label used in reports.
    """

    k1: float
    k2: float
    c: float
    mu: float
    ct: float = 0.0
    name: str = "custom"

    def __post_init__(self) -> None:
        for field in ("k1", "k2", "mu"):
            value = getattr(self, field)
            if not np.isfinite(value) or value <= 0:
                raise InputError(f"vehicle {field}={value!r}: expected a finite value > 0")
        for field in ("c", "ct"):
            value = getattr(self, field)
            if not np.isfinite(value) or value < 0:
                raise InputError(f"vehicle {field}={value!r}: expected a finite value >= 0")

    def replace(self, **changes: float | str) -> QuarterCar:
        """Return a copy with some parameters changed.

        Parameters
        ----------
        **changes
            New values by parameter name (``k1=700.0``).

        Returns
        -------
        QuarterCar
        """
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, float | str]:
        """The parameters by name (per unit sprung mass, as the attributes).

        Returns
        -------
        dict
        """
        return dataclasses.asdict(self)


#: Presets, chosen by name (see :func:`get_vehicle`).
PRESETS: dict[str, QuarterCar] = {
    # ASTM E1926-08 clause 7.1 / Sayers (1995) TRR 1501: the Golden Car.
    "golden-car": QuarterCar(k1=653.0, k2=63.3, c=6.0, mu=0.15, ct=0.0, name="golden-car"),
    # Liu & Wang, text after Eq. 7 (citing Gillespie et al. 1980).
    "liu-wang": QuarterCar(k1=653.0, k2=62.3, c=6.0, mu=0.15, ct=0.1, name="liu-wang"),
}


def get_vehicle(vehicle: str | QuarterCar) -> QuarterCar:
    """Return a preset by name (``golden-car``, ``liu-wang``) or pass a QuarterCar through.

    Parameters
    ----------
    vehicle : str or QuarterCar
        Preset name, or a vehicle (returned as it is).

    Returns
    -------
    QuarterCar
        The vehicle (its parameters: :class:`QuarterCar`).

    Raises
    ------
    InputError
        For an unknown name; the message lists the valid names.

    Examples
    --------
    >>> get_vehicle("golden-car").name
    'golden-car'
    """
    if isinstance(vehicle, QuarterCar):
        return vehicle
    key = str(vehicle).strip().lower().replace("_", "-")
    if key not in PRESETS:
        raise InputError(
            f"vehicle={vehicle!r}: unknown vehicle; expected one of {', '.join(sorted(PRESETS))}"
        )
    return PRESETS[key]


def state_space(vehicle: QuarterCar) -> tuple[NDArray, NDArray, float]:
    """Continuous state-space model with the profile as input.

    State ``x = [zs, zs_dot, zu, w]`` with ``w = zu_dot - (ct/mu) z`` (the usual
    substitution that removes the input derivative when ct > 0); input ``z``,
    the profile elevation.

    Returns
    -------
    A : ndarray (4, 4)
        [1/s^2 and 1/s entries]
    B : ndarray (4,)
        Input vector.
    D_zu_dot : float
        Feedthrough of z into zu_dot: ``zu_dot = x[3] + D_zu_dot * z``. [1/s]

    Notes
    -----
    Physical form of Liu & Wang Eqs. 1-2 (ASTM E1926 clause 7 when ct = 0).

    Parameters
    ----------
    vehicle : QuarterCar
        The vehicle.
    """
    k1, k2, c, mu, ct = vehicle.k1, vehicle.k2, vehicle.c, vehicle.mu, vehicle.ct
    g = ct / mu  # feedthrough of z into zu_dot
    # zs_ddot = -k2 (zs - zu) - c (zs_dot - w - g z)
    # w_dot   = [k2 (zs - zu) + c (zs_dot - w - g z) + k1 (z - zu) - ct (w + g z)] / mu
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k2, -c, k2, c],
            [0.0, 0.0, 0.0, 1.0],
            [k2 / mu, c / mu, -(k1 + k2) / mu, -(c + ct) / mu],
        ]
    )
    b = np.array([0.0, c * g, g, (-c * g + k1 - ct * g) / mu])
    return a, b, g



__all__ = ["PRESETS", "QuarterCar", "get_vehicle", "state_space"]
