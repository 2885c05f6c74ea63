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
       (the "rolling wheel" envelope; Gillespie et al. 1980, NCHRP Report 228):
       a grey dilation with a circular structuring element
       (:func:`rolling_wheel`); a joint groove of width w0 is bridged except for
       its sag ``w0^2/(8R)``.
    2. Enveloping: the average of ``b`` over the contact length (a centred
       moving average of ``round(wc/dx)`` samples, :func:`moving_average`), which
       turns a step into the ramp over ``wc`` of Liu & Wang Eq. 14.
    Ends are padded with the nearest value.  Both steps are written in numpy (the
    same numbers as ``scipy.ndimage.grey_dilation`` and ``uniform_filter1d`` with
    ``mode="nearest"``, tested against them) so that a roughness report does not
    import ``scipy.ndimage`` (0.3-0.7 s of a command's start-up).  A NaN sample
    makes NaN the outputs whose windows reach it, and no others.
    """
    y = as_elevation(elevation)  # 1-D real; a mask's samples become NaN
    spacing = check_spacing(spacing)
    if not np.isfinite(contact) or contact < 0:
        raise InputError(f"contact={contact!r}: expected a contact length >= 0 m")
    if not np.isfinite(radius) or radius <= 0:
        raise InputError(f"radius={radius!r}: expected a tire radius > 0 m")
    n_contact = int(round(contact / spacing))
    if n_contact < 1 or y.size == 0:
        return y.copy()
    s = np.arange(-n_contact, n_contact + 1) * spacing
    s = s[np.abs(s) < radius]
    drop = radius - np.sqrt(radius**2 - s**2)
    return moving_average(rolling_wheel(y, drop), n_contact)


def _reaching(bad: NDArray, before: int, after: int) -> NDArray:
    """Outputs whose window ``i - before .. i + after`` holds a ``bad`` sample (the ends
    padded with the nearest sample, as the filters pad the signal)."""
    padded = np.pad(bad, (before, after), mode="edge")
    return np.convolve(padded, np.ones(before + after + 1), mode="valid") > 0


#: Samples per block of :func:`rolling_wheel` and :func:`moving_average` (a block's
#: shifted copies stay in the cache). [-]
_BLOCK = 32768


def _padded(y: NDArray, lo: int, hi: int) -> NDArray:
    """``y[lo:hi]`` of the signal extended at both ends with its nearest sample
    (``numpy.pad(mode="edge")``); a view of ``y`` where the range lies inside it."""
    n = y.shape[0]
    if lo >= 0 and hi <= n:
        return y[lo:hi]
    inner = y[min(max(lo, 0), n - 1):max(min(hi, n), 1)]
    if lo >= n:  # entirely past the end
        return np.full(hi - lo, y[-1])
    if hi <= 0:  # entirely before the start
        return np.full(hi - lo, y[0])
    return np.pad(inner, (max(0, -lo), max(0, hi - n)), mode="edge")


def rolling_wheel(y: NDArray, drop: NDArray) -> NDArray:
    """Grey dilation of a profile by a symmetric wheel rim: ``max_j (y[i+j] - drop[j])``. [m]

    Parameters
    ----------
    y : ndarray (N,)
        Profile, N >= 1. [m]
    drop : ndarray (2h+1,)
        Drop of the rim below its lowest point at offsets ``-h .. h`` samples,
        symmetric (``R - sqrt(R^2 - s^2)``). [m]

    Returns
    -------
    ndarray (N,)
        The rim's lowest point over each sample (ends padded with the nearest value);
        NaN where the rim's span reaches a NaN sample. [m]

    Notes
    -----
    Gillespie et al. (1980), NCHRP Report 228: the rolling-wheel envelope.  Each
    output is one addition and comparisons, so it equals
    ``scipy.ndimage.grey_dilation(y, structure=-drop, mode="nearest")`` bit for bit on
    finite input (a symmetric structure needs no reflection).  For a symmetric rim the
    offsets ``-k`` and ``k`` share one subtraction: ``max(y[i-k], y[i+k]) - drop[k]`` is
    the larger of the two differences (subtracting the same number is monotonic in
    floating point), and the profile is processed in blocks of :data:`_BLOCK`
    samples, so each block's shifted rims are read from the cache, not from memory.
    """
    y = np.asarray(y, dtype=np.float64)
    drop = np.asarray(drop, dtype=np.float64)
    n, width = y.shape[0], drop.shape[0]
    h = width // 2
    if n == 0:
        raise InputError("y: expected at least one sample")
    out = np.empty(n)
    tmp = np.empty(min(n, _BLOCK))
    # pairs (j, width - 1 - j) of equal drop share one subtraction; the others stay alone
    paired = [j for j in range(h) if drop[j] == drop[width - 1 - j]]
    single = [j for j in range(width) if j not in paired and width - 1 - j not in paired]
    for a in range(0, n, _BLOCK):
        b = min(a + _BLOCK, n)
        m = b - a
        src = _padded(y, a - h, b + h)  # src[j + i] is the sample at offset j - h of a + i
        o, t = out[a:b], tmp[:m]
        started = False
        for j in single:
            if started:
                np.fmax(o, np.subtract(src[j:j + m], drop[j], out=t), out=o)
            else:
                np.subtract(src[j:j + m], drop[j], out=o)
                started = True
        for j in paired:
            k = width - 1 - j
            if started:
                np.fmax(src[j:j + m], src[k:k + m], out=t)
                np.fmax(o, np.subtract(t, drop[j], out=t), out=o)
            else:
                np.subtract(np.fmax(src[j:j + m], src[k:k + m], out=o), drop[j], out=o)
                started = True
    bad = ~np.isfinite(y)
    if bad.any():  # fmax skips NaN: mark every span that reaches one
        out[_reaching(bad, h, h)] = np.nan
    return out


def moving_average(y: NDArray, size: int) -> NDArray:
    """Centred moving average of ``size`` samples, ends padded with the nearest value. [m]

    Parameters
    ----------
    y : ndarray (N,)
        Signal, N >= 1. [m]
    size : int
        Window, samples >= 1 (for an even ``size`` the window reaches ``size // 2``
        samples back and ``size // 2 - 1`` ahead, as ``scipy.ndimage.uniform_filter1d``).

    Returns
    -------
    ndarray (N,)
        The window means; NaN where a window holds a NaN sample. [m]

    Notes
    -----
    A running sum (``cumsum`` of the first window's sum and the entering minus the
    leaving sample, a sequential accumulation), divided by ``size``: the operation order
    of scipy 1.17's ``uniform_filter1d``, so the results agree bit for bit on finite
    input.  Its rounding error grows with the position ``i`` as about
    ``i * eps * max|y|`` at worst (1e-10 m after 10^6 samples of 1 m elevations), far
    below a profiler's resolution.  The entering and leaving samples are read from the
    signal itself (the padded ends only where a window passes an end), block by block.
    """
    y = np.asarray(y, dtype=np.float64)
    n, before = y.shape[0], size // 2
    after = size - before - 1
    if n == 0:
        raise InputError("y: expected at least one sample")
    bad = ~np.isfinite(y)
    any_bad = bool(bad.any())
    yz = np.where(bad, 0.0, y) if any_bad else y
    steps = np.empty(n)
    steps[0] = np.cumsum(_padded(yz, -before, size - before))[-1]
    # steps[1 + t] = entering - leaving = yp[t + size] - yp[t], yp the padded signal
    for a in range(0, n - 1, _BLOCK):
        b = min(a + _BLOCK, n - 1)
        np.subtract(_padded(yz, a + after + 1, b + after + 1), _padded(yz, a - before, b - before),
                    out=steps[1 + a:1 + b])
    out = np.cumsum(steps, out=steps)  # in place: the same sequential sums
    out /= size
    if any_bad:
        out[_reaching(bad, before, after)] = np.nan
    return out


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
