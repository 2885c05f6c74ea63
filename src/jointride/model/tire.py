"""The tire: contact length from inflation pressure, and the tire's envelope of a profile.

The joint model's profiles (Eqs. 13-14) are already what the tire follows.  A
measured profile is what a profiler's small laser spot sees, narrow joint
grooves included; before computing the jerk a passenger feels, it is passed
through :func:`tire_envelope` (a rigid rolling wheel that bridges narrow gaps,
then the average over the contact length), the sampled counterpart of the
enveloping that Eq. 14 assumes.

Examples
--------
Contact length W / (p b) of the default car tire, 4 kN at 220 kPa over 0.16 m:

>>> from jointride.model.tire import contact_length
>>> round(contact_length() * 1000, 1)  # [mm]
113.6
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import as_elevation, check_spacing
from ..errors import InputError

#: Tire radius used by the paper (16 in), text after Eq. 14. [m]
DEFAULT_TIRE_RADIUS = 0.406
#: Passenger-car defaults for the contact-length model.
DEFAULT_WHEEL_LOAD = 4000.0  # [N], about a quarter of a 1.6 t car
DEFAULT_TIRE_WIDTH = 0.16  # [m], tread contact width, about 0.8 x a 195 mm section
DEFAULT_TIRE_PRESSURE = 220e3  # [Pa], 32 psi


def contact_length(
    tire_pressure: float = DEFAULT_TIRE_PRESSURE,
    wheel_load: float = DEFAULT_WHEEL_LOAD,
    tire_width: float = DEFAULT_TIRE_WIDTH,
) -> float:
    """Tire contact length along the travel direction from inflation pressure. [m]

    Parameters
    ----------
    tire_pressure : float
        Inflation pressure p. [Pa]
    wheel_load : float
        Vertical load on the wheel W. [N]
    tire_width : float
        Contact (tread) width b; about 0.8 of the nominal section width. [m]

    Returns
    -------
    float
        ``wc = W / (p b)``. [m]

    Notes
    -----
    The contact pressure of a pneumatic tire is close to its inflation
    pressure, so the contact area is :math:`A = W/p` (Huang, *Pavement Analysis
    and Design*, 2nd ed., sec. 3.1.4; Wong, *Theory of Ground Vehicles*,
    ch. 1); a rectangular patch of width ``b`` then has length
    :math:`w_c = W/(p\\,b)`.  Carcass stiffness makes the real contact pressure
    somewhat higher at low inflation, so this slightly overestimates ``wc``
    for soft tires.  For 220 kPa, 4 kN, 0.16 m it gives 114 mm.
    """
    for name, value in (
        ("tire_pressure", tire_pressure),
        ("wheel_load", wheel_load),
        ("tire_width", tire_width),
    ):
        if not np.isfinite(value) or value <= 0:
            raise InputError(f"{name}={value!r}: expected a value > 0 (SI units)")
    return float(wheel_load / (tire_pressure * tire_width))


#: Contact length of the default passenger tire (220 kPa, 4 kN, 0.16 m). [m]
DEFAULT_CONTACT_LENGTH = DEFAULT_WHEEL_LOAD / (DEFAULT_TIRE_PRESSURE * DEFAULT_TIRE_WIDTH)


def tire_envelope(
    elevation: ArrayLike,
    spacing: float,
    contact: float = DEFAULT_CONTACT_LENGTH,
    radius: float = DEFAULT_TIRE_RADIUS,
) -> NDArray:
    r"""The profile a tire follows: rolling-wheel bridging, then the contact-length average. [m]

    Parameters
    ----------
    elevation : array_like
        Sampled profile (finite values). [m]
    spacing : float
        Sample interval. [m]
    contact : float
        Contact length wc; 0 disables the envelope. [m]
    radius : float
        Tire radius R. [m]

    Returns
    -------
    ndarray
        Same length as ``elevation``. [m]

    Notes
    -----
    1. Bridging: the lowest point of a rigid wheel of radius R centred over x,
       :math:`b(x) = \max_{|s| \le w_c} [\,y(x+s) - (R - \sqrt{R^2 - s^2})\,]`
       (the "rolling wheel" envelope; Gillespie et al. 1980, NCHRP Report 228;
       a grey dilation with a circular structuring element, scipy.ndimage);
       a joint groove of width w0 is bridged except for its sag ``w0^2/(8R)``.
    2. Enveloping: the average of ``b`` over the contact length (a centred
       moving average of ``round(wc/dx)`` samples), which turns a step into the
       ramp over ``wc`` of Liu & Wang Eq. 14.
    Ends are padded with the nearest value.
    """
    y = as_elevation(elevation)  # 1-D real; a mask's samples become NaN
    spacing = check_spacing(spacing)
    if not np.isfinite(contact) or contact < 0:
        raise InputError(f"contact={contact!r}: expected a contact length >= 0 m")
    if not np.isfinite(radius) or radius <= 0:
        raise InputError(f"radius={radius!r}: expected a tire radius > 0 m")
    n_contact = int(round(contact / spacing))
    if n_contact < 1:
        return y.copy()
    s = np.arange(-n_contact, n_contact + 1) * spacing
    s = s[np.abs(s) < radius]
    drop = radius - np.sqrt(radius**2 - s**2)
    import scipy.ndimage  # imported here: ~0.3 s that most commands do not need

    bridged = scipy.ndimage.grey_dilation(y, structure=-drop, mode="nearest")
    return scipy.ndimage.uniform_filter1d(bridged, size=n_contact, mode="nearest")


def envelope_gain(k: ArrayLike, contact: float = DEFAULT_CONTACT_LENGTH) -> NDArray:
    """Gain of the contact-length average on a harmonic of wavenumber k, sinc(k wc / 2 pi). [-]

    The linear part of :func:`tire_envelope` (bridging does not act on
    smooth random roughness of small amplitude); used for base-road jerk.

    Parameters
    ----------
    k : array_like
        Wavenumbers. [rad/m]
    contact : float
        Contact length wc. [m]

    Returns
    -------
    ndarray
        Gain, 1 at k = 0. [-]
    """
    return np.sinc(np.asarray(k, dtype=float) * contact / (2.0 * np.pi))


@dataclass(frozen=True)
class TireInputs:
    """The tire inputs of a contact length (:func:`jointride.model.tire.contact_length`).

    Attributes
    ----------
    tire_pressure : float
        Inflation pressure. [Pa]
    wheel_load : float
        Wheel load. [N]
    tire_width : float
        Tread contact width. [m]
    """

    tire_pressure: float
    wheel_load: float
    tire_width: float

    @property
    def contact_length(self) -> float:
        """``wc = W / (p b)`` (:func:`contact_length`). [m]"""
        return contact_length(self.tire_pressure, self.wheel_load, self.tire_width)

    def to_dict(self) -> dict[str, float]:
        """The record keys: ``tire_pressure_kpa``, ``wheel_load_n``, ``tire_width_mm``.

        Returns
        -------
        dict
        """
        return {"tire_pressure_kpa": self.tire_pressure / 1e3,
                "wheel_load_n": self.wheel_load,
                "tire_width_mm": self.tire_width / 1e-3}


def tire_inputs(tire_pressure: float | None = None, wheel_load: float | None = None,
                tire_width: float | None = None) -> TireInputs:
    """The tire inputs, defaults filled in (220 kPa, 4 kN, 0.16 m) and checked > 0.

    Parameters
    ----------
    tire_pressure : float, optional
        Inflation pressure p. [Pa]
    wheel_load : float, optional
        Wheel load W. [N]
    tire_width : float, optional
        Tread contact width b. [m]

    Returns
    -------
    TireInputs

    Raises
    ------
    InputError
        A value <= 0 (the message names the parameter).
    """
    p = DEFAULT_TIRE_PRESSURE if tire_pressure is None else tire_pressure
    w = DEFAULT_WHEEL_LOAD if wheel_load is None else wheel_load
    b = DEFAULT_TIRE_WIDTH if tire_width is None else tire_width
    for name, value in (("tire_pressure", p), ("wheel_load", w), ("tire_width", b)):
        if not value > 0:
            raise InputError(f"{name}={value!r}: expected a value > 0")
    return TireInputs(p, w, b)
