"""Argument checks shared by the library and the command line, written once.

* :func:`real_number`, :func:`check_spacing`, :func:`check_positive`: scalars that
  must be finite real numbers (``True`` is not 1 m, ``"0.25"`` is not 0.25 m).
* :func:`as_elevation`: a profile channel as a 1-D float array of finite values
  or NaN (dropouts); a masked array's mask is honoured as dropouts.
* :class:`Range` and :data:`RANGES`: the plausible range of every option a user
  types, in one table, each with the reason for its bounds.
* :data:`SPACING_LEVELS`: the one table of plausible sample intervals, in three
  levels (a file refused, an option refused, a warning), each with its reason.
* :func:`csv_cell`, :func:`csv_frame`, :func:`csv_json`: text from file headers
  (channel names, sources) made safe for spreadsheets before it goes into a CSV.

Every error is an :class:`~jointride.errors.InputError` naming the field, the
value and what was expected.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InputError
from .units import UNITS

# ---------------------------------------------------------------------------
# scalars
# ---------------------------------------------------------------------------


def real_number(value: Any, field: str, unit: str = "") -> float:
    """A finite real number as float; booleans, text, arrays and complex refused.

    Parameters
    ----------
    value : int or float
        Python or NumPy real scalar.
    field : str
        Name used in error messages (e.g. ``"spacing"``).
    unit : str
        Unit the number is in, for the message (e.g. ``"m"``).

    Returns
    -------
    float
        ``float(value)``, finite. [unit]

    Raises
    ------
    InputError
        For ``bool``/``numpy.bool_``, anything that is not a real number
        (``str``, ``None``, complex, arrays) and NaN or infinity.
    """
    what = f"a finite number of {unit}" if unit else "a finite real number"
    if isinstance(value, (bool, np.bool_)):
        raise InputError(f"{field}={value!r}: a boolean is not a number; expected {what}")
    if not isinstance(value, numbers.Real):
        raise InputError(f"{field}={value!r}: expected {what} "
                         f"(int or float, got {type(value).__name__})")
    try:
        v = float(value)
    except (OverflowError, TypeError, ValueError):  # e.g. an int too large for a float
        raise InputError(f"{field}={value!r}: expected {what}") from None
    if not math.isfinite(v):
        raise InputError(f"{field}={value!r}: expected {what}")
    return v


def check_positive(value: Any, field: str, unit: str = "m") -> float:
    """A finite real number > 0 as float (see :func:`real_number`). [unit]

    Parameters
    ----------
    value : int or float
    field : str
        Name used in error messages.
    unit : str
        Unit for the message.

    Returns
    -------
    float
        The value, > 0. [unit]
    """
    v = real_number(value, field, unit)
    if v <= 0:
        raise InputError(f"{field}={value!r}: expected a number > 0 {unit}".rstrip())
    return v


def check_spacing(spacing: Any, field: str = "spacing") -> float:
    """A sample interval: a finite real number > 0 m, as float. [m]

    Parameters
    ----------
    spacing : int or float
        Sample interval. [m]
    field : str
        Name used in error messages.

    Returns
    -------
    float
        The sample interval. [m]

    Raises
    ------
    InputError
        For booleans (``spacing=True`` is not 1 m), text, arrays, NaN, infinity
        and values <= 0.
    """
    dx = real_number(spacing, field, "metres")
    if dx <= 0:
        raise InputError(f"{field}={spacing!r}: expected a sample interval > 0 m")
    return dx


# ---------------------------------------------------------------------------
# arrays
# ---------------------------------------------------------------------------


def as_elevation(elevation: Any, field: str = "elevation", allow_column: bool = False,
                 allow_2d: bool = False) -> NDArray:
    """One profile channel as a 1-D float array of finite values or NaN. [m]

    Parameters
    ----------
    elevation : array_like
        Elevations. [m]  A ``numpy.ma.MaskedArray`` has its masked samples set to
        NaN (dropouts: the functions that handle dropouts skip them, the others
        refuse NaN); a pandas Series with missing values (``pd.NA``) likewise.
    field : str
        Name used in error messages.
    allow_column : bool
        Accept an ``(n, 1)`` array as one channel.
    allow_2d : bool
        Accept an ``(n, channels)`` array too (returned as it is, 2-D).

    Returns
    -------
    ndarray
        A new or shared float64 array of shape ``(n,)`` (or ``(n, channels)``). [m]

    Raises
    ------
    InputError
        For booleans, complex numbers, text or objects that are not numbers,
        infinite values and arrays that are not one channel.
    """
    if np.ma.isMaskedArray(elevation):
        kind = elevation.dtype.kind
        if kind in "fiu":
            y = np.ma.filled(np.ma.asarray(elevation).astype(float), np.nan)
        else:
            y = np.asarray(elevation)  # refused below with its dtype
    elif type(elevation).__module__.startswith("pandas") and hasattr(elevation, "dtype"):
        kind = getattr(elevation.dtype, "kind", "O")
        if kind in "fiu":  # pandas, including the nullable Float64/Int64 types
            y = elevation.to_numpy(dtype=float, na_value=np.nan)
        else:
            y = np.asarray(elevation)
    else:
        try:
            y = np.asarray(elevation)
        except (TypeError, ValueError):  # ragged lists and the like
            raise InputError(f"{field}: expected a 1-D array of elevations in metres") from None
    kind = y.dtype.kind
    if kind == "b":
        raise InputError(f"{field}: booleans are not elevations; expected real numbers [m]")
    if kind == "c":
        raise InputError(f"{field}: complex values are not elevations; expected real numbers [m]")
    if kind == "O":  # e.g. a list holding None: None is a dropout, text is refused
        y = np.array([np.nan if v is None else real_number(v, f"{field}[{i}]", "m")
                      if not (isinstance(v, float) and math.isnan(v)) else np.nan
                      for i, v in enumerate(y.ravel())], dtype=float).reshape(y.shape)
    elif kind not in "fiu":
        raise InputError(f"{field}: expected real numbers [m], got an array of dtype {y.dtype}")
    y = np.asarray(y, dtype=float)
    if allow_column and y.ndim == 2 and y.shape[1] == 1:
        y = y[:, 0]
    if y.ndim != 1 and not (allow_2d and y.ndim == 2):
        raise InputError(
            f"{field}: expected a 1-D array of elevations [m], got shape {y.shape}; "
            "pass one channel, e.g. Profile.channel('left')"
        )
    inf = np.isinf(y)
    if inf.any():
        bad = int(np.flatnonzero(inf.ravel())[0])
        where = bad if y.ndim == 1 else tuple(int(i) for i in np.unravel_index(bad, y.shape))
        raise InputError(
            f"{field}[{where}]={float(y.ravel()[bad])!r}: expected finite values or NaN "
            "for dropouts"
        )
    return y


# ---------------------------------------------------------------------------
# plausible ranges of the options a user types
# ---------------------------------------------------------------------------


def _unit_factor(unit: str) -> float:
    for table in UNITS.values():
        if unit in table:
            return table[unit]
    return 1.0  # dimensionless, m/s^3, counts


def _number_text(x: float) -> str:
    """A bound as shown: 6 significant digits, whole numbers in full (2**32, not 4.29e+09)."""
    text = f"{x:.6g}"
    if "e" in text and x == int(x) and abs(x) < 1e16:
        text = str(int(x))
    return text


@dataclass(frozen=True)
class Range:
    """A plausible range of one option, in SI, with the reason for its bounds.

    Parameters
    ----------
    what : str
        What the value is, for messages (e.g. ``"slab length"``).
    low, high : float
        Bounds in SI (m, m/s, Pa, N, m/km; dimensionless for indices and counts).
    unit : str
        Unit the bounds are shown in (e.g. ``"mm"``); ``""`` for pure numbers.
    why : str
        Where the bounds come from.
    low_open, high_open : bool
        The bound itself is excluded.

    Examples
    --------
    >>> r = Range("slab length", 0.5, 31.0, "m", "typical jointed slabs")
    >>> r.contains(4.5), r.contains(40.0)
    (True, False)
    >>> r.text()
    '0.5-31 m'
    >>> r.check(4.5, "slab_length")
    4.5
    >>> r.check(40.0, "slab_length")
    Traceback (most recent call last):
    ...
    jointride.errors.InputError: slab_length=40.0: expected a slab length of 0.5-31 m (...)
    """

    what: str
    low: float
    high: float
    unit: str
    why: str
    low_open: bool = False
    high_open: bool = False

    def contains(self, value: float) -> bool:
        """True if ``value`` (SI) is finite and within the range.

        Parameters
        ----------
        value : float
            The value in SI (m, m/s, Pa ...; see the class).

        Returns
        -------
        bool
            ``value`` is finite and within the bounds (open bounds excluded).
        """
        if not math.isfinite(value):
            return False
        above = value > self.low if self.low_open else value >= self.low
        below = value < self.high if self.high_open else value <= self.high
        return above and below

    def text(self) -> str:
        """The range as shown to users, e.g. ``"0.5-31 m"`` or ``"> 0 and <= 25.4 mm"``.

        Returns
        -------
        str
            The bounds converted to :attr:`unit`, with the unit.
        """
        f = _unit_factor(self.unit)
        lo, hi = _number_text(self.low / f), _number_text(self.high / f)
        unit = f" {self.unit}" if self.unit else ""
        if not self.low_open and not self.high_open:
            return f"{lo}-{hi}{unit}"
        left = ">" if self.low_open else ">="
        right = "<" if self.high_open else "<="
        return f"{left} {lo} and {right} {hi}{unit}"

    def check(self, value: float, field: str = "", typed: Any = None) -> float:
        """Return ``value`` if in range, else raise InputError naming field, value and range.

        Parameters
        ----------
        value : float
            The value in SI.
        field : str
            Option or parameter name (``""`` when click adds it).
        typed : Any
            The value as the user typed it (shown in the message).

        Returns
        -------
        float
            ``value``.
        """
        if self.contains(value):
            return value
        prefix = f"{field}=" if field else ""
        shown = repr(typed) if typed is not None else f"{value!r}"
        f = _unit_factor(self.unit)
        got = f" ({value / f:.6g} {self.unit})" if (
            math.isfinite(value) and typed is not None and self.unit) else ""
        raise InputError(f"{prefix}{shown}{got}: expected {self.article()} {self.what} of "
                         f"{self.text()} ({self.why})")

    def article(self) -> str:
        """``"an"`` before a vowel sound (an IRI), else ``"a"``.

        Returns
        -------
        str
            ``"an"`` or ``"a"``, for the error message.
        """
        return "an" if self.what[:1].lower() in "aeiou" or self.what.startswith("IRI") else "a"


@dataclass(frozen=True)
class SpacingLevel:
    """One level of the table of plausible sample intervals, :data:`SPACING_LEVELS`.

    Parameters
    ----------
    low, high : float
        Bounds, both included. [m]
    outside : str
        What happens to an interval outside the bounds.
    why : str
        The reason for the bounds.
    why_low, why_high : str
        The reason for each bound, where they differ (the quality warning's); ``""``
        when ``why`` covers both.

    Examples
    --------
    >>> level = SPACING_LEVELS["warning"]
    >>> level.contains(0.025), level.contains(2.0)
    (True, False)
    """

    low: float
    high: float
    outside: str
    why: str
    why_low: str = ""
    why_high: str = ""

    def contains(self, spacing: float) -> bool:
        """Whether ``spacing`` [m] lies within the bounds (a NaN does not).

        Parameters
        ----------
        spacing : float
            Sample interval. [m]

        Returns
        -------
        bool
        """
        return bool(self.low <= spacing <= self.high)


#: The one table of plausible sample intervals [m], three nested levels:
#: ``"file"`` (a file's interval outside is refused, :func:`jointride.io.limits.check_spacing`),
#: ``"option"`` (``--spacing``/``--resample`` outside are refused, :data:`RANGES` ``["spacing"]``)
#: and ``"warning"`` (a profile outside is processed with a quality warning,
#: :func:`jointride.profiles.quality.spacing_warnings`).
SPACING_LEVELS: dict[str, SpacingLevel] = {
    "file": SpacingLevel(
        1e-6, 1e3, "the file is refused (FormatError naming the file, line and field)",
        "1 um to 1 km: wide enough to read any file in any unit, so that an unusual interval "
        "is warned about, not refused; outside it the field is corrupt or a unit slip of "
        "10^6 or more"),
    "option": SpacingLevel(
        1e-6, 10.0, "the option value is refused (exit status 2, nothing run)",
        "profilers sample at 25-300 mm; 1 um to 10 m spans every real file"),
    "warning": SpacingLevel(
        1e-3, 1.0, "the profile is processed, with a quality warning naming the distance "
        "unit that would make the interval usual",
        "road profilers sample every 25-300 mm; outside 1 mm-1 m the distances are usually "
        "in another unit than the one read",
        why_low="road profilers sample every 25 mm (LTPP) to 300 mm; a sub-millimetre "
        "interval is texture scale, usually distances in mm read as m or a unit mix-up",
        why_high="at 1 m the Golden Car's wheel-hop wavelength (about 2.3 m) is barely above "
        "the 2 m Nyquist wavelength, and E1926's 250 mm moving average is lost beyond "
        "0.25 m; a longer interval is usually distances in a too-large unit"),
}


#: Plausible range of every option value a user types (CLI options, list values).
#: SI bounds; the unit is the one the range is shown in.
RANGES: dict[str, Range] = {
    # Jointed plain concrete slabs are 3.6-6 m, jointed reinforced up to 100 ft
    # (30.5 m, FHWA TA 5040.30); crack spacing of CRCP 0.6-2.4 m (AASHTO 1993).
    "slab_length": Range("slab length", 0.5, 31.0, "m",
                         "CRCP crack spacing 0.6 m to JRCP slabs of 100 ft"),
    # Sawcut contraction joints are 3-10 mm wide, expansion joints up to about 25 mm
    # (ACPA); CRCP cracks, the shortest "slabs", open 0.1-1 mm.  Eq. 13 needs w0 << wc,
    # so anything beyond 50 mm is not a joint.
    "joint_width": Range("joint width", 1e-4, 0.05, "mm",
                         "CRCP cracks from 0.1 mm, sawcut joints 3-10 mm, expansion joints "
                         "up to about 25 mm"),
    # geometry.MAX_FAULT: Eq. 14 assumes h << R; 25.4 mm is three times the 23 CFR 490
    # "poor" band (0.15 in) and six times the grinding trigger (1/4 in).
    "fault": Range("fault depth", 0.0, UNITS["length"]["in"], "mm",
                   "Eq. 14 assumes a fault much smaller than the tire radius"),
    # geometry.MAX_CONTACT_LENGTH: passenger cars 80-200 mm, trucks up to about 300 mm;
    # 20 mm is below any road tire's contact patch.
    "contact_length": Range("tire contact length", 0.02, 0.5, "mm",
                            "passenger cars 80-200 mm, trucks up to about 300 mm"),
    # Bicycle tires aside, road tires run 150-900 kPa (cars 200-250, trucks 700-900).
    "tire_pressure": Range("tire pressure", 50e3, 1.5e6, "kPa",
                           "cars 200-250 kPa, trucks 700-900 kPa"),
    # A car wheel carries 3-5 kN, a truck's single tire up to about 40 kN (80 kN axle).
    "wheel_load": Range("wheel load", 0.1e3, 100e3, "kN",
                        "car wheels 3-5 kN, truck tires up to about 40 kN"),
    # Contact widths of road tires: 0.1 m (small cars) to 0.45 m (wide-base truck tires).
    "tire_width": Range("tire contact width", 0.02, 1.0, "mm",
                        "car treads 100-200 mm, wide-base truck tires about 450 mm"),
    # The paper's tire is 16 in (0.406 m); truck tires are about 0.5 m.
    "tire_radius": Range("tire radius", 0.1, 1.5, "m",
                         "car tires about 0.3 m, truck tires about 0.5 m"),
    # The jerk model is linear and frequency-domain: any road speed works, but below
    # walking pace or above twice a motorway limit the result describes no ride.
    "speed": Range("speed", 1.0 / 3.6, 200.0 / 3.6, "km/h",
                   "road traffic speeds"),
    # IRI is defined at 80 km/h (ASTM E1926 clause 3.1.4); other speeds are a study aid.
    "iri_speed": Range("IRI simulation speed", 1.0 / 3.6, 200.0 / 3.6, "km/h",
                       "IRI is defined at 80 km/h; other speeds only for study"),
    # IRI scale of Sayers, Gillespie & Queiroz (World Bank TP 46, 1986): new pavements
    # about 1 m/km, rough unpaved roads with erosion gullies about 20 m/km.
    "iri": Range("IRI", 0.0, 20.0, "m/km",
                 "0 for a perfect road to about 20 for rough unpaved roads, World Bank scale"),
    "iri_positive": Range("IRI", 0.0, 20.0, "m/km",
                          "0 for a perfect road to about 20 for rough unpaved roads, "
                          "World Bank scale", low_open=True),
    # PSI (and PSR) is defined on the 0-5 scale of the AASHO Road Test (Eq. 10).
    "psi": Range("PSI", 0.0, 5.0, "", "the AASHO Road Test's 0-5 serviceability scale"),
    "psi_positive": Range("PSI", 0.0, 5.0, "",
                          "the AASHO Road Test's 0-5 serviceability scale", low_open=True),
    # numpy.random.default_rng takes any integer >= 0; numpy's legacy RandomState and
    # MATLAB's rng take 0 .. 2**32 - 1, so seeds in that range stay portable.
    "seed": Range("seed", 0.0, 2.0**32, "", "an unsigned 32-bit integer", high_open=True),
    # The exact answer beside the rule of Eqs. 15-16 is linear in the number of joints
    # (about 1 s for 1,000 joints and 6 s for 4,000, under load); 10,000 joints are
    # 45 km of 4.5 m slabs, longer than any section a rule would be checked on.
    "joints": Range("number of joints", 1.0, 10_000.0, "",
                    "10,000 joints are 45 km of 4.5 m slabs"),
    # The sweep evaluates the model per value; 1,000 values already make a smooth curve.
    "sweep_values": Range("number of values", 1.0, 1_000.0, "",
                          "1,000 points give a smooth curve"),
    # Fixed-interval IRI: at least the 250 mm base plus one interval (checked again
    # against the spacing), at most 100 km (state networks report 0.1 mi to 1 km).
    # Profilers sample at 25-300 mm (Tex-1001-S allows up to 3 in); 1 um to 10 m spans
    # every plausible file and refuses a unit slip of 10^6 either way (SPACING_LEVELS).
    "spacing": Range("sample interval", SPACING_LEVELS["option"].low,
                     SPACING_LEVELS["option"].high, "mm", SPACING_LEVELS["option"].why),
    "segment_length": Range("segment length", 0.25, 100e3, "m",
                            "ASTM E1926's 250 mm base up to 100 km"),
    # Continuous IRI windows: 25 ft (7.62 m, FHWA localized roughness) to 0.1 mi.
    "continuous_window": Range("continuous-IRI window", 0.25, 1000.0, "m",
                               "the 250 mm base up to 1 km; FHWA uses 25 ft"),
    # Measured jerk intensities are 0.1-10 m/s^3; sigma_J0 (Eq. 10) about 3.8 m/s^3.
    "sigma_j": Range("jerk intensity", 0.0, 1000.0, "m/s^3",
                     "road rides give 0.1-10 m/s^3", low_open=True),
    # Custom quarter cars (--vehicle custom), per unit sprung mass (Liu & Wang Eq. 6).
    # The Golden Car (ASTM E1926 clause 7.1) has k1 653, k2 63.3 /s^2, c 6 /s, mu 0.15.
    # k1 = kt/ms: car tires 150-300 kN/m on 250-450 kg corners give 330-1200 /s^2,
    # trucks about the same; 10x either way spans every road vehicle.
    "k1": Range("tire stiffness over sprung mass", 50.0, 10_000.0, "/s^2",
                "road vehicles 300-1200 /s^2; the Golden Car 653"),
    # k2 = ks/ms = (2 pi f)^2 for a body bounce frequency f: 1-1.5 Hz for cars
    # (40-90 /s^2), up to 3 Hz for trucks (355 /s^2); 0.5-7 Hz around that.
    "k2": Range("suspension stiffness over sprung mass", 10.0, 2_000.0, "/s^2",
                "body bounce of 1-3 Hz, 40-360 /s^2; the Golden Car 63.3"),
    # c = cs/ms = 2 zeta sqrt(k2): damping ratios 0.2-0.5 at 1-3 Hz give 2.5-19 /s;
    # 0 (undamped) is allowed, 100 /s is a damping ratio above 1 at any k2 here.
    "c": Range("suspension damping over sprung mass", 0.0, 100.0, "/s",
               "damping ratios 0.2-0.5 give 2.5-19 /s; the Golden Car 6"),
    # mu = mu/ms: cars 0.1-0.2, heavy axles of trucks up to about 0.5.
    "mu": Range("unsprung over sprung mass", 0.01, 1.0, "",
                "cars 0.1-0.2, trucks up to about 0.5; the Golden Car 0.15"),
    # ct = ct/ms: tire damping is small, 0.1 /s in Liu & Wang (after Eq. 7).
    "ct": Range("tire damping over sprung mass", 0.0, 50.0, "/s",
                "tires damp little: Liu & Wang use 0.1 /s, the Golden Car 0"),
    # Eq. 10's Fechner slope is 2.80 in the paper; other fits lie within a factor of 5.
    "beta": Range("slope of Eq. 10", 0.0, 20.0, "", "the paper's value is 2.80",
                  low_open=True),
}


def check_range(value: float, name: str, field: str, typed: Any = None) -> float:
    """Check ``value`` (SI) against :data:`RANGES` ``[name]``; return it. [SI]

    Parameters
    ----------
    value : float
        The value in SI.
    name : str
        Key of :data:`RANGES`.
    field : str
        Option or parameter name for the message (e.g. ``"--fault"``).
    typed : Any
        The value as typed, shown in the message.

    Returns
    -------
    float
        ``value``.
    """
    return RANGES[name].check(value, field, typed)


# ---------------------------------------------------------------------------
# CSV cells from header text
# ---------------------------------------------------------------------------

#: First characters that make a spreadsheet read a cell as a formula (OWASP, "CSV
#: Injection": = + - @, and tab and carriage return, which some programs skip).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(text: str) -> str:
    """A text cell that a spreadsheet shows as text: a leading ``'`` if it could start a formula.

    Parameters
    ----------
    text : str
        Cell text from a file header (a channel name, a source path).

    Returns
    -------
    str
        ``"'" + text`` if ``text`` begins with one of :data:`FORMULA_STARTS`, else
        ``text`` unchanged.  jointride's CSV reader drops the quote again.
    """
    return "'" + text if text.startswith(FORMULA_STARTS) else text


def csv_frame(frame: Any) -> Any:
    """A copy of a DataFrame whose column names and text cells pass :func:`csv_cell`.

    Numbers are left alone (``-1.5`` is a number, not a formula); only ``str``
    values in object or string columns are neutralised.

    Parameters
    ----------
    frame : pandas.DataFrame

    Returns
    -------
    pandas.DataFrame
        The same frame if nothing needed a change, else a changed copy.
    """
    out = frame
    cols = [csv_cell(c) if isinstance(c, str) else c for c in frame.columns]
    if cols != list(frame.columns):
        out = frame.copy()
        out.columns = cols
    for i in range(out.shape[1]):
        col = out.iloc[:, i]
        if col.dtype.kind not in "OSUT" and str(col.dtype) != "string":
            continue
        fixed = col.map(lambda v: csv_cell(v) if isinstance(v, str) else v)
        if not fixed.equals(col):
            if out is frame:
                out = frame.copy()
            out.isetitem(i, fixed)
    return out


def csv_json(text: str) -> str:
    """JSON text for a CSV comment line whose cells cannot start a formula.

    A spreadsheet splits the line at commas (and ``;`` in many locales).  Between
    JSON values :func:`json.dumps` always writes ``", "``, so cells begin with a
    space; inside strings, ``,`` and ``;`` are written as ``\\u002c`` and
    ``\\u003b``, which decode to the same text.

    Parameters
    ----------
    text : str
        Output of :func:`json.dumps` with the default separators.

    Returns
    -------
    str
        Equivalent JSON (``json.loads`` gives the same object).
    """
    out = []
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
            elif ch == ",":
                out.append("\\u002c")
                continue
            elif ch == ";":
                out.append("\\u003b")
                continue
        elif ch == '"':
            in_string = True
        out.append(ch)
    return "".join(out)


__all__ = [
    "FORMULA_STARTS",
    "RANGES",
    "Range",
    "as_elevation",
    "check_positive",
    "check_range",
    "SPACING_LEVELS",
    "SpacingLevel",
    "check_spacing",
    "csv_cell",
    "csv_frame",
    "csv_json",
    "real_number",
]
