"""Profiles of jointed concrete pavements as the tire sees them (Liu & Wang Eqs. 13-14).

Each function returns one period of a periodic profile as a
:class:`~jointride.model.spectra.PiecewiseLinear`, so its spectrum is exact.

Patterns (``pattern=``):

``aligned``
    No fault; the tire dips into the joint gap (Eq. 13); period ``L + w0``.
``alternating``
    The paper's faulted pattern (Eq. 14): slabs alternately high and low by
    ``h``, so one joint steps down and the next steps up; period ``2(L + w0)``.
``staircase``
    One-directional faulting as in the field: every joint steps down by ``h``
    in the direction of travel, each step enveloped over the contact length as
    in Eq. 14.  After removing the grade ``h / (L + w0)`` (which changes neither
    IRI nor jerk) it is a sawtooth of period ``L + w0``.

Tire contact length (``wc``) is the base of the envelope; it follows from tire
pressure, wheel load and tire width through :func:`jointride.model.tire.contact_length`.

Examples
--------
The dip of an aligned joint (Eq. 13), w0^3 / (24 R wc), for a 10 mm joint, a 114 mm
contact and a 0.406 m tire:

>>> from jointride.model.geometry import aligned_dip_depth
>>> round(aligned_dip_depth(0.01, 0.114, 0.406) * 1e6, 3)  # [um]
0.9
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..units import UNITS
from .spectra import PiecewiseLinear
from .tire import DEFAULT_CONTACT_LENGTH, DEFAULT_TIRE_RADIUS

Pattern = Literal["aligned", "alternating", "staircase"]
PATTERNS: tuple[str, ...] = ("aligned", "alternating", "staircase")

#: Longest tire contact accepted (truck tires are about 0.3 m). [m]
MAX_CONTACT_LENGTH = 0.5
#: Largest fault accepted: Eq. 14 assumes h << R and a tire that envelopes the step. [m]
MAX_FAULT = UNITS["length"]["in"]


@dataclass(frozen=True)
class JointGeometry:
    """Geometry of a jointed pavement and the tire crossing it.

    Attributes
    ----------
    slab_length : float
        Slab length L between joints. [m]
    joint_width : float
        Joint opening w0. [m]
    fault : float
        Vertical fault h at each joint (>= 0; for the staircase the step down
        in the direction of travel). [m]
    contact_length : float
        Tire contact length wc, the base of the enveloped step. [m]
    pattern : {"aligned", "alternating", "staircase"}
    tire_radius : float
        Tire radius R (Eq. 13). [m]
    """

    slab_length: float = 4.5
    joint_width: float = 0.01
    fault: float = 0.0
    contact_length: float = DEFAULT_CONTACT_LENGTH
    pattern: str = "staircase"
    tire_radius: float = DEFAULT_TIRE_RADIUS

    def __post_init__(self) -> None:
        check_geometry(self)

    @property
    def joint_spacing(self) -> float:
        """Distance between successive joints, L + w0. [m]"""
        return self.slab_length + self.joint_width

    @property
    def period(self) -> float:
        """Spatial period of the profile. [m]"""
        factor = 2.0 if self.pattern == "alternating" else 1.0
        return factor * self.joint_spacing

    def profile(self) -> PiecewiseLinear:
        """One period of the profile the tire follows (see :func:`joint_profile`)."""
        return joint_profile(self)

    def to_dict(self) -> dict[str, float | str]:
        """The fields by name (lengths in m, as the attributes).

        Returns
        -------
        dict
        """
        return asdict(self)


def check_geometry(g: JointGeometry) -> None:
    """Raise InputError naming the first parameter that is out of range.

    Parameters
    ----------
    g : JointGeometry
        Lengths [m] and the pattern.

    Returns
    -------
    None
    """
    for name in ("slab_length", "joint_width", "fault", "contact_length", "tire_radius"):
        value = getattr(g, name)
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
            raise InputError(f"{name}={value!r}: expected a number in metres (SI); "
                             "parse text with units by jointride.units.parse_quantity")
    if g.pattern not in PATTERNS:
        raise InputError(f"pattern={g.pattern!r}: expected one of {', '.join(PATTERNS)}")
    positive = {
        "slab_length": g.slab_length,
        "joint_width": g.joint_width,
        "contact_length": g.contact_length,
        "tire_radius": g.tire_radius,
    }
    for name, value in positive.items():
        if not np.isfinite(value) or value <= 0:
            raise InputError(f"{name}={value!r}: expected a length > 0 m")
    if not np.isfinite(g.fault) or g.fault < 0:
        raise InputError(f"fault={g.fault!r}: expected a fault depth >= 0 m")
    if g.fault > MAX_FAULT:
        raise InputError(
            f"fault={g.fault!r} m: larger than {MAX_FAULT} m (1 in) is outside the model "
            "(Eq. 14 assumes a fault much smaller than the tire radius)"
        )
    if g.joint_width >= g.contact_length:
        raise InputError(
            f"joint_width={g.joint_width!r} m: expected less than the contact length "
            f"{g.contact_length} m (Eq. 13 assumes w0 << wc)"
        )
    if g.contact_length > MAX_CONTACT_LENGTH:
        raise InputError(
            f"contact_length={g.contact_length!r} m: longer than {MAX_CONTACT_LENGTH} m is not a "
            "tire contact patch (passenger cars 0.08-0.2 m, trucks up to about 0.3 m)"
        )
    if g.contact_length >= g.slab_length:
        raise InputError(
            f"contact_length={g.contact_length!r} m: expected less than the slab length "
            f"{g.slab_length} m"
        )


def aligned_dip_depth(joint_width: float, contact_length: float, tire_radius: float) -> float:
    """Depth of the tire's dip at an aligned joint, w0^3 / (24 R wc). [m]

    Liu & Wang Eq. 13: the mean sag of a wheel of radius R over a gap of
    width w0, spread over the contact length wc.

    Parameters
    ----------
    joint_width : float
        Joint width w0. [m]
    contact_length : float
        Tire contact length wc. [m]
    tire_radius : float
        Tire radius R. [m]

    Returns
    -------
    float
        Dip depth. [m]
    """
    return joint_width**3 / (24.0 * tire_radius * contact_length)


def joint_profile(g: JointGeometry) -> PiecewiseLinear:
    """One period of the joint profile for ``g.pattern``.

    Parameters
    ----------
    g : JointGeometry
        Slab length, joint width, fault, contact length, tire radius [m] and pattern.

    Returns
    -------
    PiecewiseLinear
        Breakpoints [m] and elevations [m].

    Notes
    -----
    * aligned, Eq. 13: ``z = -w0^3/(24 R wc)`` on ``[0, wc]``, 0 up to ``L + w0``.
    * alternating, Eq. 14: ``h/2 -> -h/2`` on ``[0, wc)``, ``-h/2`` to
      ``L1 = L + w0``, ``-h/2 -> h/2`` on ``[L1, L2)``, ``L2 = L1 + wc``,
      ``h/2`` to ``2(L + w0)``.
    * staircase: a step of ``-h`` over ``[0, wc]`` every ``P = L + w0``, with
      the grade ``h/P`` removed: ``0 -> -h(1 - wc/P)`` on ``[0, wc]``, then a
      rise back to 0 at ``P``.
    """
    h, wc = g.fault, g.contact_length
    if g.pattern == "aligned":
        d = aligned_dip_depth(g.joint_width, wc, g.tire_radius)
        p = g.joint_spacing
        return PiecewiseLinear(np.array([0.0, wc, p]), np.array([-d, 0.0]), np.array([-d, 0.0]))
    if g.pattern == "alternating":
        l1 = g.joint_spacing
        l2 = l1 + wc
        p = 2.0 * l1
        x = np.array([0.0, wc, l1, l2, p])
        zl = np.array([h / 2, -h / 2, -h / 2, h / 2])
        zr = np.array([-h / 2, -h / 2, h / 2, h / 2])
        return PiecewiseLinear(x, zl, zr)
    p = g.joint_spacing
    bottom = -h * (1.0 - wc / p)
    return PiecewiseLinear(np.array([0.0, wc, p]), np.array([0.0, bottom]), np.array([bottom, 0.0]))


def sample_profile(profile: PiecewiseLinear, spacing: float, n_periods: int = 1) -> NDArray:
    """Sample ``n_periods`` periods of a profile at ``spacing``. [m]

    The period should be a multiple of the spacing for a seamless repetition;
    samples are at ``u = j dx``, ``j = 0 .. n_periods * P / dx - 1``.

    Parameters
    ----------
    profile : PiecewiseLinear
        One period. [m]
    spacing : float
        Sample interval dx. [m]
    n_periods : int
        Periods sampled.

    Returns
    -------
    ndarray
        Elevations. [m]
    """
    n = int(round(n_periods * profile.period / spacing))
    return profile(np.arange(n) * spacing)


def fault_sequence_profile(
    faults: ArrayLike,
    slab_length: float,
    joint_width: float,
    contact_length: float,
    pattern: str = "staircase",
    *,
    positions: ArrayLike | None = None,
    length: float | None = None,
) -> PiecewiseLinear:
    """One period of a pavement whose M joints have the given faults.

    Parameters
    ----------
    faults : array_like, shape (M,)
        Fault at each joint, approach minus leave (AASHTO R 36 sign): for the
        staircase each joint steps down by its fault (a negative fault steps
        up); for ``alternating`` the joints step down and up in turn by
        ``|fault|`` (M must then be even). [m]
    slab_length, joint_width, contact_length : float
        As in :class:`JointGeometry`; the step is a ramp over the contact
        length (Eq. 14). [m]
    pattern : {"staircase", "alternating"}
        Fault pattern.
    positions : array_like, shape (M,), optional
        Joint positions (staircase only), e.g. from a fault survey; default
        every ``L + w0``.  Each ramp is centred on its joint. [m]
    length : float, optional
        Period; default ``M (L + w0)``, or with ``positions`` the mean joint
        spacing times M. [m]

    Returns
    -------
    PiecewiseLinear
        Grade removed: for the staircase the total drop ``sum(h)`` is spread
        as a constant slope over the period, which changes neither IRI nor
        jerk.  Used for the random-fault check of Eqs. 15-16 and to model the
        joints of a measured profile.
    """
    h = np.asarray(faults, dtype=float)
    if h.ndim != 1 or len(h) < 1:
        raise InputError("faults: expected a 1-D array of at least one fault depth")
    bad = (~np.isfinite(h)) | (np.abs(h) > MAX_FAULT)
    if np.any(bad):
        raise InputError(
            f"faults: value {h[bad][0]!r} m; expected a finite fault of at most {MAX_FAULT} m"
        )
    if pattern not in ("staircase", "alternating"):
        raise InputError(f"pattern={pattern!r}: expected 'staircase' or 'alternating'")
    if pattern == "alternating" and len(h) % 2:
        raise InputError(f"faults: {len(h)} joints; the alternating pattern needs an even number")
    if pattern == "alternating" and positions is not None:
        raise InputError("positions: only the staircase pattern takes joint positions")
    JointGeometry(slab_length, joint_width, 0.0, contact_length, "staircase")  # validates
    m = len(h)
    wc = contact_length
    if positions is None:
        starts = np.arange(m) * (slab_length + joint_width)
        total = m * (slab_length + joint_width) if length is None else float(length)
    else:
        pos = np.asarray(positions, dtype=float)
        if pos.shape != h.shape or np.any(~np.isfinite(pos)):
            raise InputError(f"positions: expected {m} finite joint positions, one per fault")
        if m > 1 and np.any(np.diff(pos) <= wc):
            raise InputError("positions: expected increasing joints more than a contact "
                             f"length ({wc} m) apart")
        starts = pos - wc / 2.0 - (pos[0] - wc / 2.0)
        mean_gap = float(np.mean(np.diff(pos))) if m > 1 else slab_length + joint_width
        total = m * mean_gap if length is None else float(length)
    if not np.isfinite(total) or starts[-1] + wc >= total:
        raise InputError(f"length={total!r} m: expected more than the span of the joints "
                         f"({starts[-1] + wc:.6g} m)")
    step = -h if pattern == "staircase" else np.abs(h) * np.where(np.arange(m) % 2 == 0, -1.0, 1.0)
    level = np.concatenate([[0.0], np.cumsum(step)])  # level before joint i, after last
    grade = level[-1] / total
    x = np.empty(2 * m + 1)
    x[0:-1:2] = starts
    x[1::2] = starts + wc
    x[-1] = total
    zl = np.empty(2 * m)
    zr = np.empty(2 * m)
    zl[0::2] = level[:-1]
    zr[0::2] = level[1:]
    zl[1::2] = level[1:]
    zr[1::2] = level[1:]
    # remove the grade, and for the alternating pattern centre the levels
    zl = zl - grade * x[:-1]
    zr = zr - grade * x[1:]
    if pattern == "alternating":
        zl = zl + abs(h[0]) / 2.0
        zr = zr + abs(h[0]) / 2.0
    return PiecewiseLinear(x, zl, zr)
