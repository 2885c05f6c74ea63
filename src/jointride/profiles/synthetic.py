"""Synthetic road profiles with known ground truth, for validation and tests.

* :func:`synthetic_jointed_profile`: a jointed concrete pavement (slabs, faults,
  joint grooves, curl/warp, optional transition width of each step) on ISO 8608
  or heavy-tailed roughness;
* :func:`synthetic_layout_profile`: two wheel paths of a jointed pavement of any
  joint layout (repeating patterns of unequal slabs, sections of different
  layouts, saw-cut jitter, skewed joints, faulted mid-slab cracks, curl);
* :func:`heavy_tailed_roughness`: a random walk with Student-t increments (the
  white-slope model of ISO 8608 waviness 2, with the isolated large slope
  changes that real texture, cracks and spalls produce);
* :func:`add_events`: potholes, patches, transverse cracks and spikes;
* :func:`synthetic_unjointed_profile`: a profile with no joints at all
  (asphalt, continuously reinforced concrete), roughness plus events.

Every generator is seeded (``rng``) and returns its ground truth.  The
functions were moved here from :mod:`jointride.profiles.faults`, which still exports
them under their old names.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_non_negative, check_positive, real_number
from ..errors import InputError
from ..standards.e1926 import check_spacing

#: Event kinds produced by :func:`add_events`.
EVENT_KINDS = ("pothole", "patch", "crack", "spike")
#: Default event rates used by the validation (events per km).
DEFAULT_EVENT_RATES = {"pothole": 2.0, "patch": 3.0, "crack": 10.0, "spike": 5.0}


@dataclass
class SyntheticJoints:
    """A synthetic jointed-concrete profile and its ground truth.

    Parameters
    ----------
    elevation : ndarray
        Sampled elevations. [m]
    spacing : float
        Sample interval. [m]
    joints : ndarray
        True joint centres from the first sample. [m]
    faults : ndarray
        True faults, approach minus leave. [m]
    dip_depth, joint_width : ndarray
        Depth and width of each joint groove. [m]
    roughness_iri : float
        IRI of the random roughness alone (NaN if none). [m/km]
    transition_width : float
        Width over which each step is spread (0: an abrupt step). [m]
    events : list of dict
        Events added on top (see :func:`add_events`).
    """

    elevation: NDArray
    """Sampled elevations. [m]"""
    spacing: float
    """Sample interval. [m]"""
    joints: NDArray
    """True joint centres from the first sample. [m]"""
    faults: NDArray
    """True faults, approach minus leave. [m]"""
    dip_depth: NDArray
    """Depth of each joint groove. [m]"""
    joint_width: NDArray
    """Width of each joint groove. [m]"""
    roughness_iri: float
    """IRI of the random roughness alone (NaN if none). [m/km]"""
    transition_width: float = 0.0
    """Width over which each step is spread (0: an abrupt step). [m]"""
    events: list[dict[str, float | str]] = field(default_factory=list)
    """Events added on top (see :func:`add_events`)."""


@dataclass
class SyntheticProfile:
    """A synthetic profile without joints and its ground truth.

    Parameters
    ----------
    elevation : ndarray
        Sampled elevations. [m]
    spacing : float
        Sample interval. [m]
    roughness_iri : float
        IRI of the random roughness alone. [m/km]
    events : list of dict
        Events added (see :func:`add_events`).
    """

    elevation: NDArray
    """Sampled elevations. [m]"""
    spacing: float
    """Sample interval. [m]"""
    roughness_iri: float
    """IRI of the random roughness alone. [m/km]"""
    events: list[dict[str, float | str]] = field(default_factory=list)
    """Events added (see :func:`add_events`)."""


def default_fault_sampler(rng: np.random.Generator, n: int) -> NDArray:
    """Faults used by the validation: 10 % zero, 20 % negative, 70 % positive. [m]

    Zero faults are exactly 0; negative faults are uniform on -3.0..-0.3 mm;
    positive faults are 0.3 mm plus an exponential of mean 1.7 mm, capped at 8 mm.

    Parameters
    ----------
    rng : Generator
        Random number generator.
    n : int
        Number of faults.

    Returns
    -------
    ndarray
        Faults, approach minus leave. [m]
    """
    u = rng.uniform(size=n)
    f = np.where(
        u < 0.1,
        0.0,
        np.where(
            u < 0.3,
            -rng.uniform(0.3e-3, 3.0e-3, size=n),
            np.minimum(0.3e-3 + rng.exponential(1.7e-3, size=n), 8e-3),
        ),
    )
    return f


def heavy_tailed_roughness(
    n_samples: int,
    spacing: float,
    *,
    target_iri: float,
    df: float = 3.0,
    rng: np.random.Generator | int | None = None,
) -> NDArray:
    """Random walk with Student-t increments, scaled to an IRI. [m]

    The increments ``y[i] - y[i-1]`` are independent Student-t variables with
    ``df`` degrees of freedom (heavy tails: occasional large slope changes,
    as cracks, spalls and patches make); a random walk has a white slope,
    i.e. the displacement spectrum ~ n^-2 of ISO 8608 with waviness 2.  The
    linear trend is removed and the profile scaled so that its IRI (ASTM
    E1926, :func:`jointride.standards.e1926.iri`) is ``target_iri``.

    Parameters
    ----------
    n_samples : int
        Number of samples.
    spacing : float
        Sample interval. [m]
    target_iri : float
        IRI of the result. [m/km]
    df : float
        Degrees of freedom of the increments (> 2 for a finite variance). [-]
    rng : Generator, seed or None

    Returns
    -------
    ndarray
        Elevations. [m]
    """
    from ..standards.e1926 import iri as _iri

    dx = check_spacing(spacing)
    iri_target = check_positive(target_iri, "target_iri", "m/km")
    nu = check_positive(df, "df", "")
    if n_samples < 4:
        raise InputError(f"n_samples={n_samples!r}: expected at least 4")
    rng = np.random.default_rng(rng)
    r = np.cumsum(rng.standard_t(nu, size=int(n_samples)))
    i = np.arange(len(r))
    r = r - np.polyval(np.polyfit(i, r, 1), i)
    return np.asarray(r * iri_target / _iri(r, dx))


def add_events(
    elevation: ArrayLike,
    spacing: float,
    *,
    rates: dict[str, float] | None = None,
    rng: np.random.Generator | int | None = None,
) -> tuple[NDArray, list[dict[str, float | str]]]:
    """Add potholes, patches, transverse cracks and spikes at random positions.

    Events per kind are a Poisson number with mean ``rate * length / 1000``
    at uniform positions:

    * ``pothole``: a depression U(0.15, 0.8) m long and U(5, 30) mm deep with
      cosine-tapered edges (a quarter of its length each);
    * ``patch``: a plateau U(0.5, 3.0) m long raised or sunk by U(2, 8) mm,
      with abrupt ends (two steps of opposite sense);
    * ``crack``: a transverse crack, a groove U(3, 10) mm wide and U(2, 8) mm
      deep, faulted by U(-1.5, 1.5) mm (a step like a joint's, but isolated);
    * ``spike``: one sample moved by +-U(5, 30) mm (a sensor outlier).

    Parameters
    ----------
    elevation : array_like
        Profile to add events to. [m]
    spacing : float
        Sample interval. [m]
    rates : dict, optional
        Events per km for each kind in :data:`EVENT_KINDS`; default
        :data:`DEFAULT_EVENT_RATES`. [1/km]
    rng : Generator, seed or None

    Returns
    -------
    elevation : ndarray
        The profile with the events. [m]
    events : list of dict
        ``kind``, ``position_m`` and the event's size (``length_m``,
        ``depth_m``, ``height_m``, ``fault_m``).
    """
    dx = check_spacing(spacing)
    z = np.array(elevation, dtype=float)
    rng = np.random.default_rng(rng)
    rt = dict(DEFAULT_EVENT_RATES if rates is None else rates)
    for k in rt:
        if k not in EVENT_KINDS:
            raise InputError(f"rates: unknown event kind {k!r}; expected one of {EVENT_KINDS}")
    n = len(z)
    x = np.arange(n) * dx
    total = (n - 1) * dx
    events: list[dict[str, float | str]] = []
    for kind in EVENT_KINDS:
        rate = float(rt.get(kind, 0.0))
        if rate < 0 or not np.isfinite(rate):
            raise InputError(f"rates[{kind!r}]={rate!r}: expected events per km >= 0")
        count = int(rng.poisson(rate * total / 1000.0))
        for pos in rng.uniform(0.0, total, size=count):
            if kind == "pothole":
                length = rng.uniform(0.15, 0.8)
                depth = rng.uniform(5e-3, 30e-3)
                u = np.abs(x - pos) / (length / 2)
                taper = np.clip((1.0 - u) / 0.5, 0.0, 1.0)  # 1 in the middle half
                z -= depth * 0.5 * (1 - np.cos(np.pi * taper))
                events.append({"kind": kind, "position_m": float(pos), "length_m": length,
                               "depth_m": depth})
            elif kind == "patch":
                length = rng.uniform(0.5, 3.0)
                height = rng.choice([-1.0, 1.0]) * rng.uniform(2e-3, 8e-3)
                z[(x >= pos) & (x < pos + length)] += height
                events.append({"kind": kind, "position_m": float(pos), "length_m": length,
                               "height_m": float(height)})
            elif kind == "crack":
                width = rng.uniform(3e-3, 10e-3)
                depth = rng.uniform(2e-3, 8e-3)
                fault = rng.uniform(-1.5e-3, 1.5e-3)
                z[x > pos] -= fault
                z[np.abs(x - pos) < width / 2] -= depth
                events.append({"kind": kind, "position_m": float(pos), "width_m": width,
                               "depth_m": depth, "fault_m": fault})
            else:
                i = int(np.clip(round(pos / dx), 0, n - 1))
                height = rng.choice([-1.0, 1.0]) * rng.uniform(5e-3, 30e-3)
                z[i] += height
                events.append({"kind": kind, "position_m": float(i * dx),
                               "height_m": float(height)})
    return z, events


def synthetic_unjointed_profile(
    length: float,
    spacing: float,
    *,
    target_iri: float = 3.0,
    df: float = 3.0,
    rates: dict[str, float] | None = None,
    noise: float = 1e-4,
    rng: np.random.Generator | int | None = None,
) -> SyntheticProfile:
    """Profile of a pavement without joints: heavy-tailed roughness, events, noise.

    :func:`heavy_tailed_roughness` scaled to ``target_iri`` (the roughness
    alone), then :func:`add_events`, then white measurement noise of standard
    deviation ``noise``.

    Parameters
    ----------
    length : float
        Profile length. [m]
    spacing : float
        Sample interval. [m]
    target_iri : float
        IRI of the roughness alone. [m/km]
    df : float
        Degrees of freedom of the Student-t increments. [-]
    rates : dict, optional
        Events per km (see :func:`add_events`); ``{}`` for none. [1/km]
    noise : float
        Standard deviation of the white measurement noise. [m]
    rng : Generator, seed or None

    Returns
    -------
    SyntheticProfile

    Examples
    --------
    >>> p = synthetic_unjointed_profile(50.0, 0.25, rng=1)
    >>> len(p.elevation)
    201
    """
    from ..standards.e1926 import iri as _iri

    dx = check_spacing(spacing)
    total = check_positive(length, "length")
    rng = np.random.default_rng(rng)
    n = int(np.floor(total / dx)) + 1
    r = heavy_tailed_roughness(n, dx, target_iri=target_iri, df=df, rng=rng)
    rough_iri = _iri(r, dx)
    z, events = add_events(r, dx, rates=rates, rng=rng)
    if noise > 0:
        z += rng.normal(0.0, noise, size=n)
    return SyntheticProfile(z, dx, rough_iri, events)


def _fraction(value: Any, field_name: str) -> float:
    """A probability in [0, 1], or an InputError naming ``field_name``."""
    v = check_non_negative(value, field_name, "[-]")
    if v > 1:
        raise InputError(f"{field_name}={value!r}: expected a fraction in [0, 1]")
    return v


def _range(value: Any, field_name: str, unit: str = "m") -> tuple[float, float]:
    """A pair ``(lo, hi)`` with ``0 <= lo <= hi``, or an InputError naming ``field_name``."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise InputError(f"{field_name}={value!r}: expected a pair (low, high) of numbers "
                         f">= 0 {unit}") from None
    if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0 or hi < lo:
        raise InputError(f"{field_name}={value!r}: expected a pair (low, high) with "
                         f"0 <= low <= high {unit}")
    return lo, hi


def _steps(x: NDArray, joints: NDArray, faults: NDArray,
           transition_width: float) -> tuple[NDArray, NDArray, NDArray]:
    """Rigid slabs, each lower than the one before by the fault at the joint between.

    A sample at or beyond a joint belongs to the leave slab.  With
    ``transition_width > 0`` each step is a linear ramp of that width centred on its
    joint: the exact moving average of the step over the width, evaluated at each
    sample (an anti-alias filtered profiler, a rounded slab end); only the samples
    within the width of a joint are touched, so the cost is O(n + samples near joints).

    Parameters
    ----------
    x : ndarray
        Sample positions, increasing. [m]
    joints : ndarray
        Step positions, increasing. [m]
    faults : ndarray
        Fault at each step, approach minus leave. [m]
    transition_width : float
        Width of each ramp (0: abrupt steps). [m]

    Returns
    -------
    z : ndarray
        Elevation of the slabs at each sample. [m]
    offs : ndarray
        Level of each slab (``len(joints) + 1``), the first at 0. [m]
    slab_id : ndarray of int
        Slab of each sample (the rigid step, without the ramps).
    """
    offs = np.concatenate([[0.0], -np.cumsum(faults)])
    slab_id = np.searchsorted(joints, x, side="right")
    z = offs[slab_id].copy()
    tw = float(transition_width)
    if tw > 0:
        lo = np.searchsorted(x, joints - tw / 2, side="left")
        hi = np.searchsorted(x, joints + tw / 2, side="right")
        for j, xj in enumerate(joints):
            seg = x[lo[j]:hi[j]]
            ramp = np.clip((seg - xj) / tw + 0.5, 0.0, 1.0)
            z[lo[j]:hi[j]] += faults[j] * ((seg >= xj) - ramp)
    return z, offs, slab_id


def _curl(x: NDArray, bounds: NDArray, amplitudes: NDArray) -> NDArray:
    """Parabolic curl/warp of each slab, zero at its ends. [m]

    On the slab from ``a0`` to ``a1`` the surface is moved by
    ``A ((2 (x - a0) / (a1 - a0) - 1)^2 - 1)``: zero at both ends (the fault is
    unchanged), ``-A`` at mid-slab (curled up for ``A > 0``).

    Parameters
    ----------
    x : ndarray
        Sample positions, all within ``bounds[0] .. bounds[-1]``. [m]
    bounds : ndarray
        Slab ends, increasing. [m]
    amplitudes : ndarray
        Curl amplitude of each slab (``len(bounds) - 1``). [m]

    Returns
    -------
    ndarray
        Curl at each sample. [m]
    """
    k = np.clip(np.searchsorted(bounds, x, side="right") - 1, 0, len(bounds) - 2)
    a0 = bounds[k]
    a1 = bounds[k + 1]
    u = (2 * (x - a0) / (a1 - a0) - 1) ** 2 - 1.0
    return np.asarray(amplitudes[k] * u)


def _grooves(z: NDArray, x: NDArray, centres: NDArray, floors: NDArray, widths: NDArray,
             depths: NDArray, level: NDArray) -> None:
    """Cut point-sampled joint grooves into ``z`` in place.

    A sample within half a width of a groove centre is put ``depth`` below the
    groove's floor (the lower slab end) plus the sample's own departure from the
    rigid slab level (its curl), unless it is lower already.

    Parameters
    ----------
    z : ndarray
        Profile, modified in place. [m]
    x : ndarray
        Sample positions, increasing. [m]
    centres, floors, widths, depths : ndarray
        Centre, floor level, width and depth of each groove. [m]
    level : ndarray
        Rigid slab level at each sample (``offs[slab_id]`` of :func:`_steps`). [m]
    """
    dx = float(x[1] - x[0]) if len(x) > 1 else 1.0
    lo = np.searchsorted(x, centres - widths / 2 - dx, side="left")
    hi = np.searchsorted(x, centres + widths / 2 + dx, side="right")
    for j, xj in enumerate(centres):
        sl = slice(int(lo[j]), int(hi[j]))
        sel = np.abs(x[sl] - xj) < widths[j] / 2
        if sel.any():
            zz = z[sl]
            zz[sel] = np.minimum(zz[sel], floors[j] - depths[j] + (zz[sel] - level[sl][sel]))


def _roughness(
    n: int,
    dx: float,
    kind: str,
    target_iri: float | None,
    *,
    gd0: float = 0.0,
    waviness: float = 2.0,
    df: float = 3.0,
    fast: bool = False,
    rng: np.random.Generator,
) -> tuple[NDArray | None, float]:
    """Random roughness of one wheel path and its IRI (None, NaN when there is none).

    ``"student_t"``: :func:`heavy_tailed_roughness` scaled to ``target_iri``;
    ``"iso8608"``: :func:`jointride.model.roughness.random_profile` (band 0.01
    cycles/m to the Nyquist frequency, level ``gd0`` or 1e-6 m^3) scaled to
    ``target_iri`` when given; none when neither ``gd0`` nor ``target_iri`` is set.

    Parameters
    ----------
    n : int
        Number of samples.
    dx : float
        Sample interval. [m]
    kind : {"iso8608", "student_t"}
    target_iri : float or None
        IRI of the result (ASTM E1926). [m/km]
    gd0 : float
        ISO 8608 Gd(n0). [m^3]
    waviness : float
        ISO 8608 waviness. [-]
    df : float
        Degrees of freedom of the Student-t increments. [-]
    fast : bool
        ISO 8608: draw the profile at the next FFT-friendly length
        (:func:`scipy.fft.next_fast_len`) and keep its first ``n`` samples (so it
        is not periodic over its length), and scale by one IRI computation (IRI
        is proportional to the profile's scale).
    rng : Generator

    Returns
    -------
    r : ndarray or None
        Roughness. [m]
    iri : float
        Its IRI. [m/km]
    """
    from ..model.roughness import random_profile
    from ..standards.e1926 import iri as _iri

    if kind == "student_t":
        r = heavy_tailed_roughness(n, dx, target_iri=float(target_iri or 0.0), df=df, rng=rng)
        return r, _iri(r, dx)
    if gd0 > 0 or target_iri is not None:
        base = gd0 if gd0 > 0 else 1e-6
        if fast:
            from scipy.fft import next_fast_len

            m = int(next_fast_len(n, real=True))
            r = random_profile(m, dx, base, waviness=waviness, band=(0.01, 0.5 / dx),
                               rng=rng)[:n]
            if target_iri is None:
                return r, _iri(r, dx)
            scale = float(target_iri) / _iri(r, dx)
            return r * scale, float(target_iri)
        r = random_profile(n, dx, base, waviness=waviness, band=(0.01, 0.5 / dx), rng=rng)
        if target_iri is not None:
            r *= float(target_iri) / _iri(r, dx)
        return r, _iri(r, dx)
    return None, float("nan")


def synthetic_jointed_profile(
    length: float,
    spacing: float,
    *,
    slab_length: float = 4.5,
    slab_jitter: float = 0.0,
    saw_cut_jitter: float = 0.02,
    faults: ArrayLike | None = None,
    joint_width: tuple[float, float] = (0.005, 0.015),
    dip_depth: tuple[float, float] = (0.0, 0.005),
    curl: float = 0.0005,
    gd0: float = 0.0,
    target_iri: float | None = None,
    waviness: float = 2.0,
    noise: float = 1e-4,
    sampling: str = "point",
    transition_width: float = 0.0,
    roughness: str = "iso8608",
    df: float = 3.0,
    event_rates: dict[str, float] | None = None,
    rng: np.random.Generator | int | None = None,
) -> SyntheticJoints:
    """Jointed concrete pavement profile with known joints and faults.

    Model: slabs of length ``slab_length * (1 + U(-slab_jitter, slab_jitter))``,
    each joint then moved by ``U(-saw_cut_jitter, saw_cut_jitter)`` (so the
    joints do not all fall at the same phase of the sample grid);
    each slab is a rigid block, the leave slab at each joint lower by the fault
    (approach minus leave); with ``transition_width > 0`` each step is spread
    linearly over that width, centred on the joint (an anti-alias filtered
    profiler, a rounded or spalled slab end); each slab carries a parabolic
    curl/warp of amplitude ``U(-curl, curl)`` (zero at the slab ends, so the
    fault is unchanged; the centre lower by the amplitude when it is
    positive, i.e. curled up); each joint is a groove of width
    ``U(*joint_width)`` and depth ``U(*dip_depth)`` below the lower slab;
    random roughness scaled so that its own IRI is ``target_iri``: ISO 8608
    (``roughness="iso8608"``, :func:`jointride.model.roughness.random_profile`,
    band 0.01 cycles/m to the Nyquist frequency) or a random walk with
    Student-t increments (``"student_t"``, :func:`heavy_tailed_roughness`);
    optional events (:func:`add_events`); white measurement noise of
    standard deviation ``noise``.  ``sampling="point"`` samples the surface at
    each station (a laser with a small footprint: the groove is seen only
    when a sample lands in it); ``"average"`` averages the joint geometry
    over each sample interval.

    Parameters
    ----------
    length : float
        Profile length. [m]
    spacing : float
        Sample interval. [m]
    slab_length : float
        Nominal slab length. [m]
    slab_jitter : float
        Relative spread of the slab lengths. [-]
    saw_cut_jitter : float
        Spread of each joint position. [m]
    faults : array_like, optional
        Faults, one per joint (cycled); default :func:`default_fault_sampler`. [m]
    joint_width, dip_depth : (float, float)
        Ranges of the groove width and depth. [m]
    curl : float
        Largest curl/warp amplitude. [m]
    gd0 : float
        ISO 8608 Gd(n0) of the roughness, e.g. ``ISO_CLASSES["A"]``. [m^3]
    target_iri : float, optional
        Scale the roughness to this IRI. [m/km]
    waviness : float
        ISO 8608 waviness. [-]
    noise : float
        Standard deviation of the measurement noise. [m]
    sampling : {"point", "average"}
    transition_width : float
        Width over which each step is spread. [m]
    roughness : {"iso8608", "student_t"}
    df : float
        Degrees of freedom of the Student-t increments. [-]
    event_rates : dict, optional
        Events per km added (see :func:`add_events`); default none. [1/km]
    rng : Generator, seed or None

    Returns
    -------
    SyntheticJoints
    """
    dx = check_spacing(spacing)
    total = check_positive(length, "length")
    slab = check_positive(slab_length, "slab_length")
    if not 0 <= slab_jitter < 1:
        raise InputError(f"slab_jitter={slab_jitter!r}: expected a fraction in [0, 1)")
    if sampling not in ("point", "average"):
        raise InputError(f"sampling={sampling!r}: expected 'point' or 'average'")
    if roughness not in ("iso8608", "student_t"):
        raise InputError(f"roughness={roughness!r}: expected 'iso8608' or 'student_t'")
    tw = float(transition_width)
    if not np.isfinite(tw) or tw < 0:
        raise InputError(f"transition_width={transition_width!r}: expected a width >= 0 m")
    rng = np.random.default_rng(rng)
    n = int(np.floor(total / dx)) + 1
    x = np.arange(n) * dx
    # joint positions: random phase, then slabs
    edges = [rng.uniform(0.3, 0.7) * slab]
    while edges[-1] < x[-1]:
        edges.append(edges[-1] + slab * (1 + rng.uniform(-slab_jitter, slab_jitter)))
    edges_a = np.array(edges)
    edges_a = edges_a + rng.uniform(-saw_cut_jitter, saw_cut_jitter, size=len(edges_a))
    joints = np.sort(edges_a[edges_a < x[-1] - 0.5])
    nj = len(joints)
    if faults is None:
        f = default_fault_sampler(rng, nj)
    else:
        fa = np.atleast_1d(np.asarray(faults, dtype=float))
        f = np.resize(fa, nj)
    widths = rng.uniform(joint_width[0], joint_width[1], size=nj)
    depths = rng.uniform(dip_depth[0], dip_depth[1], size=nj)
    # slab offsets: elevation of each slab relative to the first
    z, offs, slab_id = _steps(x, joints, f, tw)
    if tw <= 0 and sampling == "average":
        # fraction of each sample interval beyond each joint
        for j, xj in enumerate(joints):
            lo = int(max(0, np.floor((xj - dx) / dx)))
            hi = int(min(n - 1, np.ceil((xj + dx) / dx)))
            for i in range(lo, hi + 1):
                frac = np.clip((x[i] + dx / 2 - xj) / dx, 0, 1)
                z[i] = offs[j] * (1 - frac) + offs[j + 1] * frac
    # curl / warp per slab
    bounds = np.concatenate([[x[0] - slab], joints, [x[-1] + slab]])
    amps = rng.uniform(-curl, curl, size=len(bounds) - 1)
    z += _curl(x, bounds, amps)
    # joint grooves, below the lower slab end
    if sampling == "point":
        _grooves(z, x, joints, np.minimum(offs[:-1], offs[1:]), widths, depths, offs[slab_id])
    else:
        for j, xj in enumerate(joints):
            half = widths[j] / 2
            i0 = int(max(0, np.floor((xj - half - dx) / dx)))
            i1 = int(min(n - 1, np.ceil((xj + half + dx) / dx)))
            for i in range(i0, i1 + 1):
                ov = max(0.0, min(x[i] + dx / 2, xj + half) - max(x[i] - dx / 2, xj - half))
                z[i] -= depths[j] * ov / dx
    if roughness == "student_t" and target_iri is None:
        raise InputError("target_iri: required with roughness='student_t'")
    r, rough_iri = _roughness(n, dx, roughness, target_iri, gd0=gd0, waviness=waviness, df=df,
                              rng=rng)
    if r is not None:
        z += r
    events: list[dict[str, float | str]] = []
    if event_rates:
        z, events = add_events(z, dx, rates=event_rates, rng=rng)
    if noise > 0:
        z += rng.normal(0.0, noise, size=n)
    return SyntheticJoints(z, dx, joints, f, depths, widths, rough_iri, tw, events)


#: Wheel paths of :func:`synthetic_layout_profile`.
LAYOUT_CHANNELS = ("left", "right")
#: No joint or crack is built within this distance of either end of a profile. [m]
LAYOUT_EDGE = 0.5


@dataclass
class SyntheticLayout:
    """A two-wheel-path jointed-concrete profile of a given joint layout, and its ground truth.

    Parameters
    ----------
    elevation : ndarray
        Elevations, shape ``(2, n)``: the wheel paths of :attr:`channels`. [m]
    spacing : float
        Sample interval. [m]
    channels : (str, str)
        Wheel-path names, ``("left", "right")``.
    joints : list of ndarray
        Per wheel path: true positions of every joint and faulted crack, sorted,
        from the first sample. [m]
    faults : list of ndarray
        Per wheel path: true fault at each, approach minus leave (AASHTO R 36). [m]
    kinds : list of ndarray
        Per wheel path: ``"joint"`` or ``"crack"`` for each entry.
    nominal : ndarray
        Nominal stations of the joints built (before jitter), sorted; the left
        wheel path meets joint ``i`` at ``nominal[i]`` plus its jitter. [m]
    layout : dict
        What was built: ``sections`` [(start_m, end_m, spacings_m)], ``jitter_m``,
        ``skew``, ``track_width_m``, ``skew_offset_m``, ``curl_m``, ``crack_rate``,
        ``transition_width_m``, ``roughness``, ``target_iri_m_per_km``,
        ``edge_margin_m``, ``section_of_nominal`` (layout section of each nominal
        joint), ``nominal_index`` (per wheel path, the nominal joint of each entry;
        for a crack, the joint at the start of its slab) and ``events`` (per wheel
        path, see :func:`add_events`).
    roughness_iri : (float, float)
        IRI of each wheel path's roughness alone (0 without roughness). [m/km]
    """

    elevation: NDArray
    """Elevations, shape ``(2, n)``. [m]"""
    spacing: float
    """Sample interval. [m]"""
    channels: tuple[str, str]
    """Wheel-path names."""
    joints: list[NDArray]
    """Per wheel path: true joint and crack positions, sorted. [m]"""
    faults: list[NDArray]
    """Per wheel path: true faults, approach minus leave. [m]"""
    kinds: list[NDArray]
    """Per wheel path: ``"joint"`` or ``"crack"`` for each entry."""
    nominal: NDArray
    """Nominal joint stations (before jitter). [m]"""
    layout: dict[str, Any]
    """What was built (see the class docstring)."""
    roughness_iri: tuple[float, float]
    """IRI of each wheel path's roughness alone. [m/km]"""

    def path(self, channel: str | int) -> dict[str, Any]:
        """One wheel path's elevation and ground truth.

        Parameters
        ----------
        channel : str or int
            ``"left"``, ``"right"`` or 0, 1.

        Returns
        -------
        dict
            ``elevation_m``, ``joints_m``, ``faults_m``, ``kinds``.
        """
        if isinstance(channel, str):
            if channel not in self.channels:
                raise InputError(f"channel={channel!r}: expected one of {self.channels}")
            k = self.channels.index(channel)
        else:
            k = int(channel)
            if k not in (0, 1):
                raise InputError(f"channel={channel!r}: expected 0 or 1")
        return {"elevation_m": self.elevation[k], "joints_m": self.joints[k],
                "faults_m": self.faults[k], "kinds": self.kinds[k]}


def _pattern(value: Any, field_name: str) -> tuple[float, ...]:
    """A non-empty sequence of slab lengths > 0 [m], or an InputError naming the field."""
    try:
        vals = tuple(float(v) for v in np.atleast_1d(np.asarray(value, dtype=float)))
    except (TypeError, ValueError):
        raise InputError(f"{field_name}={value!r}: expected slab lengths > 0 m") from None
    if not vals or not all(np.isfinite(v) and v > 0 for v in vals):
        raise InputError(f"{field_name}={value!r}: expected one or more slab lengths > 0 m")
    return vals


def _layout_sections(
    total: float, pattern: Any, sections: Any
) -> list[tuple[float, float, tuple[float, ...]]]:
    """Layout sections ``(start, end, spacings)`` covering ``0 .. total`` [m]."""
    if sections is None:
        return [(0.0, total, _pattern(pattern, "pattern"))]
    try:
        items = list(sections)
    except TypeError:
        raise InputError(f"sections={sections!r}: expected a list of "
                         "(section_length_m, pattern)") from None
    if not items:
        raise InputError("sections=[]: expected at least one (section_length_m, pattern)")
    out = []
    start = 0.0
    for k, item in enumerate(items):
        try:
            length, pat = item
        except (TypeError, ValueError):
            raise InputError(f"sections[{k}]={item!r}: expected (section_length_m, "
                             "pattern)") from None
        sec_len = check_positive(length, f"sections[{k}] length")
        out.append((start, start + sec_len, _pattern(pat, f"sections[{k}] pattern")))
        start += sec_len
    if start < total * (1 - 1e-9):
        raise InputError(f"sections: cover {start:.6g} m, expected at least length={total:.6g} m")
    kept = [(a, min(b, total), p) for a, b, p in out if a < total]
    return kept


def _stations(
    secs: list[tuple[float, float, tuple[float, ...]]],
    lo: float,
    hi: float,
    rng: np.random.Generator,
) -> tuple[NDArray, NDArray, list[int]]:
    """Nominal joint stations from below ``lo`` to beyond ``hi`` [m].

    Each section's slabs follow its pattern from a random phase (a random slab of
    the pattern first); the slab that starts at a station takes the pattern of the
    section holding that station (the first section extends down to ``lo``, the
    last up to ``hi``).  The grid's offset from 0 is uniform over a slab.
    """
    stations: list[NDArray] = []
    owner: list[NDArray] = []
    phases = []
    p0 = np.asarray(secs[0][2])
    k0 = int(rng.integers(len(p0)))
    pos = lo - rng.uniform(0.0, 1.0) * p0[k0]
    for k, (_, b, pat) in enumerate(secs):
        end = hi if k == len(secs) - 1 else b
        p = np.asarray(pat)
        phase = k0 if k == 0 else int(rng.integers(len(p)))
        phases.append(phase)
        if pos >= end:
            continue
        m = int(np.ceil((end - pos) / p.min())) + 2
        st = pos + np.concatenate([[0.0], np.cumsum(p[(phase + np.arange(m)) % len(p)])])
        keep = int(np.searchsorted(st, end, side="left"))
        stations.append(st[:keep])
        owner.append(np.full(keep, k, dtype=np.int64))
        pos = float(st[keep])
    return np.concatenate(stations), np.concatenate(owner), phases


def synthetic_layout_profile(
    length: float,
    spacing: float,
    *,
    pattern: ArrayLike = (4.572,),
    sections: list[tuple[float, ArrayLike]] | None = None,
    jitter: float = 0.0,
    skew: float = 0.0,
    track_width: float = 1.8,
    curl: float = 0.0,
    fault_mean: float = 0.002,
    fault_sd: float = 0.001,
    negative_fraction: float = 0.0,
    path_fault_sd: float = 0.0002,
    crack_rate: float = 0.0,
    crack_fault: tuple[float, float] = (0.0005, 0.003),
    crack_dip_depth: tuple[float, float] | None = None,
    transition_width: float = 0.0,
    target_iri: float = 1.0,
    roughness: str = "iso8608",
    df: float = 3.0,
    joint_width: tuple[float, float] = (0.005, 0.015),
    dip_depth: tuple[float, float] = (0.0, 0.003),
    noise: float = 1e-4,
    event_rates: dict[str, float] | None = None,
    rng: np.random.Generator | int | None = None,
) -> SyntheticLayout:
    """Two wheel paths of a jointed concrete pavement of a given joint layout.

    Model (every random draw seeded by ``rng``):

    * **Layout.** Nominal joint stations repeat ``pattern`` (slab lengths in
      order; one value: uniform slabs), from a random phase: a random slab of the
      pattern first, the grid's offset from the start uniform over a slab.
      ``sections`` = ``[(section_length, pattern), ...]`` changes the pattern
      along the profile (the slab starting at a station in a section takes that
      section's pattern, from a random phase); the sections must cover the profile.
    * **Saw cuts.** Each joint is moved by U(-jitter, jitter) about its nominal
      station (no accumulation).  The left wheel path meets it there; the joint
      crosses the lane at a slope ``skew`` (along per across), so the right wheel
      path meets it ``skew * track_width`` further.
    * **Faults** (approach minus leave, AASHTO R 36): per joint a common fault
      N(fault_mean, fault_sd), its sign flipped with probability
      ``negative_fraction``, plus in each wheel path an independent
      N(0, path_fault_sd).  Each slab is rigid, the leave slab lower by the fault.
    * **Cracks.** With probability ``crack_rate`` a slab has one transverse crack
      at a uniform position in the middle 60 % of the slab, at the same skew,
      faulted by U(*crack_fault) with a random sign plus the per-path term: a step
      like a joint's, with a groove of depth U(*crack_dip_depth) (default
      ``dip_depth``).
    * **Curl/warp.** Each slab (joint to joint) carries a parabolic curl of
      amplitude U(-curl, curl), the same in both wheel paths, zero at the slab
      ends (so the faults are unchanged), the centre lower when it is positive.
    * **Steps** spread linearly over ``transition_width`` centred on the joint
      (0: abrupt); **grooves** of width U(*joint_width) and depth U(*dip_depth)
      below the lower slab end, point-sampled (a sample sees a groove only when it
      lands in it).
    * **Roughness** independent per wheel path, each scaled so its own IRI (ASTM
      E1926) is ``target_iri``: ISO 8608 (``"iso8608"``,
      :func:`jointride.model.roughness.random_profile`, waviness 2, band 0.01
      cycles/m to the Nyquist frequency) or a random walk with Student-t
      increments (``"student_t"``, :func:`heavy_tailed_roughness`); then optional
      events (:func:`add_events`) and white noise of standard deviation ``noise``.

    No joint or crack is built within :data:`LAYOUT_EDGE` (0.5 m) of either end.
    Time O(n + joints x samples per groove or transition): about 0.2 s for two
    1.6 km paths at 10 mm.

    Parameters
    ----------
    length : float
        Profile length. [m]
    spacing : float
        Sample interval. [m]
    pattern : array_like
        Slab lengths of the repeating pattern, in order, e.g. 12-13-19-18 ft =
        (3.6576, 3.9624, 5.7912, 5.4864). [m]
    sections : list of (float, array_like), optional
        ``(section_length, pattern)`` in order along the profile, overriding
        ``pattern``. [m]
    jitter : float
        Largest saw-cut displacement from the nominal station (less than half the
        shortest slab). [m]
    skew : float
        Joint slope across the lane (0.1667 for 1:6); negative: the right wheel
        path meets the joint first. [-]
    track_width : float
        Distance between the wheel paths. [m]
    curl : float
        Largest curl/warp amplitude. [m]
    fault_mean, fault_sd : float
        Mean and standard deviation of the common joint fault. [m]
    negative_fraction : float
        Probability that a joint's fault has its sign flipped. [-]
    path_fault_sd : float
        Standard deviation of each wheel path's own fault departure. [m]
    crack_rate : float
        Probability that a slab has a faulted transverse crack. [-]
    crack_fault : (float, float)
        Range of the crack faults' magnitude. [m]
    crack_dip_depth : (float, float), optional
        Range of the crack grooves' depth; default ``dip_depth``. [m]
    transition_width : float
        Width over which each step is spread. [m]
    target_iri : float
        IRI of each wheel path's roughness alone; 0 for none. [m/km]
    roughness : {"iso8608", "student_t"}
    df : float
        Degrees of freedom of the Student-t increments. [-]
    joint_width, dip_depth : (float, float)
        Ranges of the joint grooves' width and depth. [m]
    noise : float
        Standard deviation of the measurement noise. [m]
    event_rates : dict, optional
        Events per km added to each wheel path (see :func:`add_events`). [1/km]
    rng : Generator, seed or None

    Returns
    -------
    SyntheticLayout

    Examples
    --------
    >>> s = synthetic_layout_profile(100.0, 0.025, pattern=(3.6576, 3.9624, 5.7912, 5.4864),
    ...                              skew=1 / 6, rng=1)
    >>> s.elevation.shape
    (2, 4001)
    >>> round(float(s.joints[1][0] - s.joints[0][0]), 3)
    0.3
    """
    dx = check_spacing(spacing)
    total = check_positive(length, "length")
    secs = _layout_sections(total, pattern, sections)
    jit = check_non_negative(jitter, "jitter")
    shortest = min(min(p) for _, _, p in secs)
    if 2 * jit >= shortest:
        raise InputError(f"jitter={jitter!r}: expected less than half the shortest slab "
                         f"({shortest / 2:.6g} m)")
    sk = real_number(skew, "skew", "[-]")
    track = check_positive(track_width, "track_width")
    offset = sk * track
    amp = check_non_negative(curl, "curl")
    mean = real_number(fault_mean, "fault_mean")
    sd = check_non_negative(fault_sd, "fault_sd")
    neg = _fraction(negative_fraction, "negative_fraction")
    psd = check_non_negative(path_fault_sd, "path_fault_sd")
    crate = _fraction(crack_rate, "crack_rate")
    cf = _range(crack_fault, "crack_fault")
    wr = _range(joint_width, "joint_width")
    dr = _range(dip_depth, "dip_depth")
    cdr = dr if crack_dip_depth is None else _range(crack_dip_depth, "crack_dip_depth")
    tw = check_non_negative(transition_width, "transition_width")
    iri_target = check_non_negative(target_iri, "target_iri", "m/km")
    if roughness not in ("iso8608", "student_t"):
        raise InputError(f"roughness={roughness!r}: expected 'iso8608' or 'student_t'")
    nu = check_positive(df, "df", "[-]")
    sigma = check_non_negative(noise, "noise")
    n = int(np.floor(total / dx)) + 1
    if n < 4:
        raise InputError(f"length={length!r}: expected at least 4 samples of {dx:g} m")
    rng = np.random.default_rng(rng)
    x = np.arange(n) * dx
    end = float(x[-1])

    # nominal stations, beyond both ends so that every slab in the profile has two ends
    margin = max(max(p) for _, _, p in secs) + abs(offset) + jit + LAYOUT_EDGE
    st, owner, phases = _stations(secs, -margin, end + margin, rng)
    ns = len(st)
    cut = st + rng.uniform(-jit, jit, size=ns)  # left wheel path
    common = rng.normal(mean, sd, size=ns)
    common = np.where(rng.uniform(size=ns) < neg, -common, common)
    widths = rng.uniform(wr[0], wr[1], size=ns)
    depths = rng.uniform(dr[0], dr[1], size=ns)
    # cracks: slab i runs from cut[i] to cut[i + 1]
    has = rng.uniform(size=ns - 1) < crate
    where = rng.uniform(0.2, 0.8, size=ns - 1)
    c_fault = rng.uniform(cf[0], cf[1], size=ns - 1) * rng.choice([-1.0, 1.0], size=ns - 1)
    c_width = rng.uniform(wr[0], wr[1], size=ns - 1)
    c_depth = rng.uniform(cdr[0], cdr[1], size=ns - 1)
    ci = np.nonzero(has)[0]
    c_pos = cut[ci] + where[ci] * (cut[ci + 1] - cut[ci])
    amps = rng.uniform(-amp, amp, size=ns - 1)

    built = np.zeros(ns, dtype=bool)
    elev = np.empty((2, n))
    joints, faults, kinds, index, events = [], [], [], [], []
    rough_iri = []
    for k in range(2):
        shift = offset if k == 1 else 0.0
        pos = np.concatenate([cut + shift, c_pos + shift])
        f = np.concatenate([common, c_fault[ci]]) + rng.normal(0.0, psd, size=ns + len(ci))
        kind = np.array(["joint"] * ns + ["crack"] * len(ci))
        idx = np.concatenate([np.arange(ns), ci])
        w = np.concatenate([widths, c_width[ci]])
        d = np.concatenate([depths, c_depth[ci]])
        inside = (pos >= LAYOUT_EDGE) & (pos <= end - LAYOUT_EDGE)
        order = np.argsort(pos[inside], kind="stable")
        pos, f, kind, idx, w, d = (a[inside][order] for a in (pos, f, kind, idx, w, d))
        built[idx[kind == "joint"]] = True
        z, offs, slab_id = _steps(x, pos, f, tw)
        z += _curl(x, cut + shift, amps)
        _grooves(z, x, pos, np.minimum(offs[:-1], offs[1:]), w, d, offs[slab_id])
        if iri_target > 0:
            r, ri = _roughness(n, dx, roughness, iri_target, df=nu, fast=True, rng=rng)
            assert r is not None
            z += r
        else:
            ri = 0.0
        ev: list[dict[str, float | str]] = []
        if event_rates:
            z, ev = add_events(z, dx, rates=event_rates, rng=rng)
        if sigma > 0:
            z += rng.normal(0.0, sigma, size=n)
        elev[k] = z
        joints.append(pos)
        faults.append(f)
        kinds.append(kind)
        index.append(idx)
        events.append(ev)
        rough_iri.append(float(ri))
    renumber = np.cumsum(built) - 1
    layout: dict[str, Any] = {
        "sections": [(float(a), float(b), tuple(p)) for a, b, p in secs],
        "phases": phases,
        "jitter_m": jit,
        "skew": sk,
        "track_width_m": track,
        "skew_offset_m": offset,
        "curl_m": amp,
        "fault_mean_m": mean,
        "fault_sd_m": sd,
        "negative_fraction": neg,
        "path_fault_sd_m": psd,
        "crack_rate": crate,
        "crack_fault_m": cf,
        "transition_width_m": tw,
        "roughness": roughness,
        "target_iri_m_per_km": iri_target,
        "edge_margin_m": LAYOUT_EDGE,
        "section_of_nominal": owner[built],
        "nominal_index": [np.asarray(renumber[i]) for i in index],
        "events": events,
    }
    return SyntheticLayout(
        elevation=elev,
        spacing=dx,
        channels=LAYOUT_CHANNELS,
        joints=joints,
        faults=faults,
        kinds=kinds,
        nominal=st[built],
        layout=layout,
        roughness_iri=(rough_iri[0], rough_iri[1]),
    )
