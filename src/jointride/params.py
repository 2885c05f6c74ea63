"""The options of the commands the browser app also answers, as plain data.

One schema for the command line and the web API: each :class:`Option` has its name,
its value type (a quantity kind with units, a plain number, a count, a choice, text),
its plausible range (:data:`jointride.checks.RANGES`), its default and its help.
:mod:`jointride.cli.options` makes the click options of ``jointride joint``, ``sweep``,
``max-fault``, ``iri`` and ``faults`` from it, and :mod:`jointride.web` reads query and
form values with it (:func:`parse`), so that both give the same ranges and the same
one-line messages (click's wording: ``Invalid value for '--fault': ...``).

No click here: the value types raise :class:`jointride.errors.InputError` with the
message, :func:`invalid` words it as the command line does.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from .checks import RANGES
from .errors import InputError
from .model import indices
from .model.geometry import PATTERNS
from .model.records import SWEEP_KINDS
from .model.tire import (
    DEFAULT_TIRE_PRESSURE,
    DEFAULT_TIRE_RADIUS,
    DEFAULT_TIRE_WIDTH,
    DEFAULT_WHEEL_LOAD,
)
from .model.vehicle import PRESETS
from .units import SI_UNITS, UNITS, _shown, parse_number, parse_quantity

_DIGITS = re.compile(r"[0-9]+", re.ASCII)


# --------------------------------------------------------------------------- value types


class Quantity:
    """A value with units, converted to SI and checked against ``limits``.

    Parameters
    ----------
    kind : str
        Quantity kind (:data:`jointride.units.UNITS`: ``length``, ``speed``, ...).
    minimum : float, optional
        Values below it are refused (``strict``: also equal to it). [SI]
    strict : bool
        Whether ``minimum`` itself is refused.
    limits : jointride.checks.Range, optional
        The plausible range, named in the message.

    Examples
    --------
    >>> Quantity("length", limits=RANGES["fault"]).convert("3mm")
    0.003
    """

    def __init__(self, kind: str, minimum: float | None = None, strict: bool = True,
                 limits: Any = None) -> None:
        if kind not in UNITS:
            raise InputError(f"kind={kind!r}: expected one of {', '.join(UNITS)}")
        self.kind = kind
        self.name = kind
        self.minimum = minimum
        self.strict = strict
        self.limits = limits

    def parse(self, value: Any) -> float:
        """A value with units in SI (:func:`jointride.units.parse_quantity`), above ``minimum``.

        Parameters
        ----------
        value : str or float
            The value as typed (a float is already SI).

        Returns
        -------
        float
        """
        si = value if isinstance(value, float) else parse_quantity(value, self.kind, "")
        if self.minimum is not None and (
            si < self.minimum or (self.strict and si == self.minimum)
        ):
            bound = ">" if self.strict else ">="
            raise InputError(f"{value!r}: expected a {self.kind} {bound} {self.minimum:g} "
                             f"{SI_UNITS[self.kind]}")
        return float(si)

    def convert(self, value: Any) -> Any:
        """The value read by :meth:`parse` and checked against ``limits``.

        Parameters
        ----------
        value : str or number
            The value as typed (or already converted).

        Returns
        -------
        float or int
            The value (SI for a quantity).

        Raises
        ------
        jointride.errors.InputError
            With the message (without the option's name).
        """
        number = self.parse(value)
        if self.limits is not None:
            self.limits.check(float(number), "", value)
        return number


class _Plain(Quantity):
    """A value without units, checked against ``limits`` (a :class:`jointride.checks.Range`)."""

    def __init__(self, limits: Any = None) -> None:
        self.limits = limits
        self.kind = ""
        self.minimum = None


class Number(_Plain):
    """A plain number (PSI, Eq. 10's slope, a jerk in m/s^3), checked against ``limits``.

    Read by :func:`jointride.units.parse_number` (no expressions, no ``nan``/``inf``).

    Parameters
    ----------
    limits : jointride.checks.Range, optional
        The plausible range.

    Examples
    --------
    >>> Number(RANGES["beta"]).convert("0.9")
    0.9
    """

    name = "number"

    def parse(self, value: Any) -> float:
        """A plain number (:func:`jointride.units.parse_number`).

        Parameters
        ----------
        value : str or float
            The value as typed.

        Returns
        -------
        float
        """
        return float(value if isinstance(value, float) else parse_number(str(value), ""))


class Count(_Plain):
    """A whole number (a count, a seed): ASCII digits only, checked against ``limits``.

    ``1e9``, ``1_000``, ``-1`` and ``+3`` are refused by the grammar; the value is
    checked against ``limits`` before any memory is spent on it.

    Parameters
    ----------
    limits : jointride.checks.Range, optional
        The plausible range.

    Examples
    --------
    >>> Count(RANGES["joints"]).convert("50")
    50
    """

    name = "integer"

    def parse(self, value: Any) -> int:
        """A whole number of ASCII digits.

        Parameters
        ----------
        value : str or int
            The value as typed.

        Returns
        -------
        int
        """
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        text = str(value).strip(" \t")
        if not (0 < len(text) <= 20 and _DIGITS.fullmatch(text)):
            what = f"{self.limits.what} as " if self.limits is not None else ""
            rng = f", {self.limits.text()}" if self.limits is not None else ""
            raise InputError(f"{_shown(value)}: expected {what}a whole number{rng} "
                             "(digits only)")
        return int(text)


class QuantityList:
    """Comma-separated values with units, converted to SI, each checked as :class:`Quantity`.

    E.g. a repeating joint pattern ``12ft,13ft,19ft,18ft`` ->
    ``(3.6576, 3.9624, 5.7912, 5.4864)``. [SI]

    Parameters
    ----------
    kind : str
        Quantity kind of each value.
    limits : jointride.checks.Range, optional
        Plausible range of each value.
    max_items : int
        Most values.
    """

    def __init__(self, kind: str, limits: Any = None, max_items: int = 8) -> None:
        self.item = Quantity(kind, limits=limits)
        self.kind = kind
        self.name = f"{kind} list"
        self.max_items = max_items

    def convert(self, value: Any) -> tuple[float, ...]:
        """The values in SI.

        Parameters
        ----------
        value : str or tuple
            ``12ft,13ft,19ft,18ft`` (or the values already converted).

        Returns
        -------
        tuple of float
            The values. [SI]

        Raises
        ------
        jointride.errors.InputError
            With the message (without the option's name).
        """
        if isinstance(value, tuple):
            return value
        parts = [v.strip() for v in str(value).split(",")]
        if not parts or any(not v for v in parts):
            raise InputError(f"{value!r}: expected comma-separated values with units, e.g. "
                             "12ft,13ft,19ft,18ft")
        if len(parts) > self.max_items:
            raise InputError(f"{value!r}: expected at most {self.max_items} values")
        return tuple(self.item.convert(v) for v in parts)


class Choice:
    """One of a few words (click's ``Choice``, with its message).

    Parameters
    ----------
    choices : iterable of str
        The words.
    case_sensitive : bool
        Whether ``MM`` is refused for ``mm`` (else the listed spelling is returned).

    Examples
    --------
    >>> Choice(["si", "us"]).convert("us")
    'us'
    >>> Choice(["si", "us"]).convert("uk")
    Traceback (most recent call last):
    ...
    jointride.errors.InputError: 'uk' is not one of 'si', 'us'.
    """

    def __init__(self, choices: Iterable[str], case_sensitive: bool = True) -> None:
        self.choices = tuple(choices)
        self.case_sensitive = case_sensitive
        self.name = "choice"

    def convert(self, value: Any) -> str:
        """The word, as listed.

        Parameters
        ----------
        value : str
            The word as typed.

        Returns
        -------
        str

        Raises
        ------
        jointride.errors.InputError
            ``'x' is not one of 'a', 'b'.``, click's words.
        """
        text = str(value)
        for c in self.choices:
            if text == c or (not self.case_sensitive and text.casefold() == c.casefold()):
                return c
        listed = ", ".join(repr(c) for c in self.choices)
        raise InputError(f"{text!r} is not one of {listed}.")


class Text:
    """Any text (checked, if at all, by the option's ``check``)."""

    name = "text"

    def convert(self, value: Any) -> str:
        """The text.

        Parameters
        ----------
        value : str
            As typed.

        Returns
        -------
        str
        """
        return str(value)


# --------------------------------------------------------------------------- checks


def positive(value: Any, option: Option) -> Any:
    """``value`` if > 0 and finite (None passes); the message gives the SI unit.

    Parameters
    ----------
    value : float or None
        The converted value. [SI]
    option : Option
        The option (its type's kind gives the unit of the message).

    Returns
    -------
    float or None

    Examples
    --------
    >>> positive(0.0, Option("spacing", type=Quantity("length")))
    Traceback (most recent call last):
    ...
    jointride.errors.InputError: 0.0 m: expected a value > 0
    """
    if value is not None and not (value > 0 and math.isfinite(value)):
        unit = getattr(option.type, "kind", "")
        si = {"length": " m", "speed": " m/s", "roughness": " m/km"}.get(unit, "")
        raise InputError(f"{value!r}{si}: expected a value > 0")
    return value


def non_negative(value: Any, option: Option) -> Any:
    """``value`` if >= 0 and finite (None passes).

    Parameters
    ----------
    value : float or None
        The converted value. [SI]
    option : Option
        The option.

    Returns
    -------
    float or None
    """
    if value is not None and not (value >= 0 and math.isfinite(value)):
        raise InputError(f"{value!r}: expected a value >= 0")
    return value


def column(value: str) -> str | int:
    """A column given by name or by 0-based index (all digits).

    Parameters
    ----------
    value : str
        As typed.

    Returns
    -------
    str or int

    Examples
    --------
    >>> column(" 2 "), column("left")
    (2, 'left')
    """
    text = value.strip()
    return int(text) if text.isdigit() else text


def distance_column(value: Any, option: Option) -> Any:
    """``--distance-column``: a name or a 0-based index (None passes).

    Parameters
    ----------
    value : str or None
        As typed.
    option : Option
        The option.

    Returns
    -------
    str, int or None
    """
    return None if value is None else column(value)


def columns(value: Any, option: Option) -> Any:
    """``--columns``: names or 0-based indices, comma-separated (None passes).

    Parameters
    ----------
    value : str or None
        As typed.
    option : Option
        The option.

    Returns
    -------
    list of (str or int) or None
    """
    if value is None:
        return None
    items = [v for v in (t.strip() for t in value.split(",")) if v]
    if not items:
        raise InputError(f"{value!r}: expected column names or 0-based indices, "
                         "comma-separated")
    return [column(v) for v in items]


#: Names of the field separators ``--delimiter`` takes besides one character.
DELIMITERS = {"tab": "\t", "\\t": "\t", "comma": ",", "semicolon": ";", "pipe": "|"}


def delimiter(value: Any, option: Option) -> Any:
    """``--delimiter``: one character, or tab, comma, semicolon, pipe (None passes).

    Parameters
    ----------
    value : str or None
        As typed.
    option : Option
        The option.

    Returns
    -------
    str or None
        The character.

    Examples
    --------
    >>> delimiter("semicolon", DELIMITER)
    ';'
    """
    if value is None:
        return None
    sep = DELIMITERS.get(value.lower(), value)
    if len(sep) != 1 or sep in "\r\n\"'0123456789.-+eE":
        raise InputError(f"{value!r}: expected one character, or tab, comma, semicolon, pipe")
    return sep


# --------------------------------------------------------------------------- options


@dataclass(frozen=True)
class Option:
    """One option of a command: its keyword, value type, default, help and check.

    Parameters
    ----------
    name : str
        The keyword the command's function receives (``slab_length``, ``with_psi``).
    flag : str
        The option on the command line [default: ``--`` and ``name`` with dashes].
    type : value type, optional
        :class:`Quantity`, :class:`Number`, :class:`Count`, :class:`QuantityList`,
        :class:`Choice` or :class:`Text` [default: text]; unused for a flag.
    default : Any
        The default, as typed (``"4.5m"``, converted as a given value is) or None.
    help : str
        The help text.
    required : bool
        Whether it must be given.
    is_flag : bool
        An on/off flag (``--time-domain``; with ``secondary``, ``--psi/--no-psi``).
    secondary : str
        The flag that turns it off (``--no-psi``), or ``""``.
    check : callable, optional
        ``check(value, option)`` after the conversion: the value, or InputError.
    show_default : bool
        Whether the help shows the default.
    metavar : str, optional
        The value's name in the help.
    multiple : bool
        Repeatable (``--channel A --channel B``): a tuple.
    """

    name: str
    flag: str = ""
    type: Any = None
    default: Any = None
    help: str = ""
    required: bool = False
    is_flag: bool = False
    secondary: str = ""
    check: Callable[[Any, Option], Any] | None = None
    show_default: bool = False
    metavar: str | None = None
    multiple: bool = False

    @property
    def opt(self) -> str:
        """The option on the command line (``--slab-length``).

        Returns
        -------
        str
        """
        return self.flag or "--" + self.name.replace("_", "-")

    @property
    def query(self) -> str:
        """Its name in a query or a form (``slab_length``; ``no_time_domain``).

        Returns
        -------
        str
        """
        return self.opt.lstrip("-").replace("-", "_")

    def convert(self, value: Any) -> Any:
        """A given value converted and checked (raises InputError without the name).

        Parameters
        ----------
        value : str
            As typed (a tuple of them for a repeatable option).

        Returns
        -------
        Any
            The value (SI for a quantity).
        """
        kind = self.type if self.type is not None else Text()
        if self.multiple:
            out: Any = tuple(kind.convert(v) for v in value)
        else:
            out = None if value is None else kind.convert(value)
        return self.check(out, self) if self.check is not None else out

    def default_value(self) -> Any:
        """The default as the command's function receives it (converted as click does).

        Returns
        -------
        Any
        """
        if self.is_flag:
            return bool(self.default)
        if self.multiple:
            return ()
        return self.convert(self.default) if self.default is not None else self.convert(None)


def invalid(option: Option, message: str) -> str:
    """The command line's one line for a bad value: ``Invalid value for '--fault': ...``.

    Parameters
    ----------
    option : Option
        The option.
    message : str
        What is wrong (the value type's or the check's message).

    Returns
    -------
    str
        click's wording (``click.BadParameter``), so that the web API says the same.

    Examples
    --------
    >>> invalid(FAULT, "'3': no unit given")
    "Invalid value for '--fault': '3': no unit given"
    """
    return f"Invalid value for '{option.opt}': {message}"


def no_such_option(flag: str, options: Iterable[Option]) -> str:
    """The command line's line for an unknown option, with the close matches click offers.

    Parameters
    ----------
    flag : str
        The option given (``--slab-lenght``).
    options : iterable of Option
        The command's options.

    Returns
    -------
    str
        ``No such option '--x'.``, then ``Did you mean '--y'?`` or ``(Did you mean one
        of: ...?)`` (:func:`difflib.get_close_matches`, as ``click.NoSuchOption``).

    Examples
    --------
    >>> no_such_option("--slab-lenght", JOINT)
    "No such option '--slab-lenght'. (Did you mean one of: '--contact-length', '--slab-length'?)"
    """
    from difflib import get_close_matches

    flags = [f for o in options for f in (o.opt, o.secondary) if f.startswith("--")]
    close = sorted(get_close_matches(flag, flags))
    text = f"No such option '{flag}'."
    if len(close) == 1:
        return f"{text} Did you mean {close[0]!r}?"
    if close:
        return f"{text} (Did you mean one of: {', '.join(repr(c) for c in close)}?)"
    return text


LENGTH_UNITS = Choice(["m", "mm", "cm", "km", "in", "ft", "mi"], case_sensitive=False)
#: ``--vehicle`` of joint, sweep and max-fault: a preset or ``custom`` (--k1 ... --ct).
VEHICLES = Choice(sorted(PRESETS))
CUSTOM_VEHICLES = Choice([*sorted(PRESETS), "custom"])

SLAB_LENGTH = Option("slab_length", type=Quantity("length", limits=RANGES["slab_length"]),
                     default="4.5m", show_default=True, help="Slab length L between joints.")
FAULT = Option("fault", type=Quantity("length", limits=RANGES["fault"]), default="0mm",
               show_default=True, help="Vertical fault h at each joint.")

#: The options that define a JointGeometry (and the tire).
GEOMETRY = (
    SLAB_LENGTH,
    Option("joint_width", type=Quantity("length", limits=RANGES["joint_width"]),
           default="10mm", show_default=True, help="Joint opening w0."),
    FAULT,
    Option("pattern", type=Choice(PATTERNS), default="staircase", show_default=True,
           help="aligned (Eq. 13), alternating (Eq. 14), staircase (real faulting)."),
    Option("contact_length", type=Quantity("length", limits=RANGES["contact_length"]),
           help="Tire contact length wc [default: from the tire pressure]."),
    Option("tire_pressure", type=Quantity("pressure", limits=RANGES["tire_pressure"]),
           help=f"Inflation pressure [default {DEFAULT_TIRE_PRESSURE / 1e3:g} kPa]; "
           "wc = load / (pressure x width)."),
    Option("wheel_load", type=Quantity("force", limits=RANGES["wheel_load"]),
           help=f"Wheel load [default {DEFAULT_WHEEL_LOAD / 1e3:g} kN]."),
    Option("tire_width", type=Quantity("length", limits=RANGES["tire_width"]),
           help=f"Tread contact width [default {DEFAULT_TIRE_WIDTH * 1e3:g} mm]."),
    Option("tire_radius", type=Quantity("length", limits=RANGES["tire_radius"]),
           help=f"Tire radius R (Eq. 13) [default {DEFAULT_TIRE_RADIUS} m]."),
)

SPEED = Quantity("speed", limits=RANGES["speed"])
JERK = Number(RANGES["sigma_j"])

#: The options of the vehicle and speeds of ``jointride joint`` (jerk and PSI; IRI).
VEHICLE = (
    Option("vehicle", type=CUSTOM_VEHICLES, default="golden-car", show_default=True,
           help="Vehicle for jerk and PSI (custom: --k1 ...)."),
    Option("speed", type=SPEED, default="80km/h", show_default=True,
           help="Speed for jerk and PSI."),
    Option("iri_vehicle", type=VEHICLES, default="golden-car", show_default=True,
           help="Vehicle for IRI; anything but golden-car is non-standard."),
    Option("iri_speed", type=Quantity("speed", limits=RANGES["iri_speed"]),
           help="Non-standard IRI speed (IRI is defined at 80 km/h)."),
    Option("sigma_j0", type=JERK,
           help=f"Jerk threshold of Eq. 10 in m/s^3 [default {indices.SIGMA_J0}]."),
    Option("beta", type=Number(RANGES["beta"]), default=indices.BETA, show_default=True,
           help="Slope of Eq. 10."),
)

#: The custom quarter car's options (per unit sprung mass), of ``--vehicle custom``.
CUSTOM_VEHICLE = (
    Option("k1", type=Quantity("stiffness", limits=RANGES["k1"]),
           help="Custom vehicle: tire stiffness over sprung mass kt/ms, e.g. 653/s^2."),
    Option("k2", type=Quantity("stiffness", limits=RANGES["k2"]),
           help="Custom vehicle: suspension stiffness over sprung mass ks/ms, e.g. 63.3/s^2."),
    Option("c", type=Quantity("damping", limits=RANGES["c"]),
           help="Custom vehicle: suspension damping over sprung mass cs/ms, e.g. 6/s."),
    Option("mu", type=Number(RANGES["mu"]),
           help="Custom vehicle: unsprung over sprung mass, e.g. 0.15."),
    Option("ct", type=Quantity("damping", limits=RANGES["ct"]),
           help="Custom vehicle: tire damping over sprung mass ct/ms [default 0/s]."),
)

#: ``--units`` of the model commands (keyword ``system``).
UNITS_OPTION = Option("system", "--units", type=Choice(["si", "us"]), default="si",
                      show_default=True, help="Output units: SI or US customary.")

#: The vehicle and speed of sweep and max-fault (IRI is the Golden Car's at 80 km/h).
SWEEP_VEHICLE = (
    Option("vehicle", type=CUSTOM_VEHICLES, default="golden-car", show_default=True,
           help="Vehicle for jerk and PSI (IRI: Golden Car; custom: --k1 ...)."),
    *CUSTOM_VEHICLE,
    Option("speed", type=SPEED, default="80km/h", show_default=True,
           help="Speed for jerk and PSI (IRI: 80 km/h)."),
)

#: ``jointride joint`` (the web's ``/api/joint``), without its ``--xlsx`` and ``--json``.
JOINT = (
    *GEOMETRY, *CUSTOM_VEHICLE, *VEHICLE,
    Option("base_road", help="Add the joints to a base road: an ISO 8608 class (A-H) or an "
           "IRI (e.g. 1.0m/km); reports the IRI increase and PSI reduction."),
    Option("no_time_domain", is_flag=True, help="Skip the E1926 time-domain simulation."),
    UNITS_OPTION,
)

_SWEPT = sorted(k.replace("_", "-") for k in SWEEP_KINDS)
#: The swept parameter of ``jointride sweep PARAMETER`` (an argument: named by its choices,
#: as click names it in a message).
SWEEP_PARAMETER = Option("parameter", "{" + "|".join(_SWEPT) + "}", type=Choice(_SWEPT),
                         required=True, help="The swept parameter.")

#: ``jointride sweep`` (``/api/sweep``), without the parameter, its files and ``--json``.
SWEEP = (
    Option("values_text", "--values", required=True,
           help="Comma-separated values with units, e.g. 0mm,1mm,2mm or 180kPa,240kPa."),
    *GEOMETRY, *SWEEP_VEHICLE,
    Option("base_road", default="1.0m/km", show_default=True, metavar="CLASS|IRI",
           help="ISO 8608 class (A-H) or IRI of the road the joints are added to."),
    Option("time_domain", is_flag=True,
           help="Also run the E1926 simulation per row (column iri_e1926)."),
)

#: ``jointride max-fault`` (``/api/max-fault``), without ``--json``.
MAX_FAULT = (
    Option("target", type=Choice(["iri_increase", "iri_total", "psi_total", "psi_reduction"]),
           required=True, help="Index to keep within the limit."),
    Option("limit_text", "--limit", required=True, metavar="IRI|PSI",
           help="Limit: an IRI with units (e.g. 0.5m/km, 30in/mi) or a PSI value."),
    *GEOMETRY, *SWEEP_VEHICLE,
    Option("base_road", default="1.0m/km", show_default=True, metavar="CLASS|IRI",
           help="ISO 8608 class (A-H) or IRI of the road the joints are on."),
    UNITS_OPTION,
)

SPACING = Quantity("length", limits=RANGES["spacing"])
DELIMITER = Option("delimiter", check=delimiter,
                   help="CSV/text: field separator (one character, or tab, comma, semicolon, "
                   "pipe) [default: , ; or tab if the first row has one, else whitespace].")


def file_options(channel_help: str, units_help: str) -> tuple[Option, ...]:
    """The options of ``iri`` and ``faults`` that say how to read the files, and ``--units``.

    Parameters
    ----------
    channel_help : str
        Help of ``--channel``.
    units_help : str
        Help of ``--units``.

    Returns
    -------
    tuple of Option
    """
    return (
        Option("channels", "--channel", multiple=True, metavar="NAME", help=channel_help),
        Option("elevation_unit", type=LENGTH_UNITS,
               help="Unit of the file's elevations (m, mm, in, ft, ...) [default: from the "
               "file or its column names, else m]."),
        Option("distance_unit", type=LENGTH_UNITS,
               help="Unit of the file's distances [default: as for elevations]."),
        Option("spacing", type=SPACING, check=positive,
               help="CSV/text without distances: sample interval with unit, e.g. 25mm or "
               "0.082ft."),
        Option("distance_column", metavar="NAME|INDEX", check=distance_column,
               help="CSV/text: column of distances, by name or 0-based index [default: a "
               "column named distance/station/...; in a file without header row, the first "
               "column if it increases]."),
        Option("columns", metavar="A,B,...", check=columns,
               help="CSV/text: elevation columns, by name or 0-based index, comma-separated "
               "[default: all but distance]."),
        DELIMITER,
        Option("resample", type=SPACING, check=positive,
               help="CSV/text with irregularly spaced stations: resample them to this "
               "interval by linear interpolation, e.g. 0.25m [default: refuse them]."),
        Option("units", type=Choice(["si", "us"]), default="si", show_default=True,
               help=units_help),
    )


#: ``jointride iri``'s own options (``POST /api/profiles``), before and after the file ones.
IRI_FIRST = (
    Option("segment_length", type=Quantity("length", limits=RANGES["segment_length"]),
           check=positive, help="Fixed-interval segment length with unit, e.g. 100m or "
           "0.1mi [default: 100m, or 0.1mi with --units us]."),
)
IRI_FILES = file_options("Channel to analyse (repeatable) [default: all].",
                         "Output units: si (m, m/km) or us (ft, in/mi).")
IRI_LAST = (
    Option("continuous_window", type=Quantity("length", limits=RANGES["continuous_window"]),
           default="7.62m", show_default=True, check=positive,
           help="Continuous-IRI window (25 ft = 7.62 m, FHWA localized roughness)."),
    Option("threshold", type=Quantity("roughness", limits=RANGES["iri"]), check=non_negative,
           help="Localized-roughness threshold on the continuous IRI, e.g. 2.5m/km or "
           "160in/mi."),
    Option("fill", type=Choice(["none", "linear"]), default="none", show_default=True,
           help="Dropouts (NaN): none = segments touched are invalid; linear = interpolate."),
    Option("with_psi", "--psi", is_flag=True, secondary="--no-psi", default=True,
           show_default=True, help="PSI from sprung-mass jerk (Liu & Wang Eqs. 8, 10)."),
    Option("psi_speed", type=SPEED, default="80km/h", show_default=True, check=positive,
           help="Speed of the jerk simulation."),
)
IRI = (*IRI_FIRST, *IRI_FILES, *IRI_LAST)

#: ``jointride faults``' own options (``POST /api/profiles``), before and after the file ones.
FAULTS_FIRST = (
    Option("slab_length", type=Quantity("length", limits=RANGES["slab_length"]),
           check=positive, help="Slab (joint spacing) length with unit, e.g. 4.5m or 15ft "
           "[default: estimated]."),
)
FAULTS_FILES = file_options("Channel to survey (repeatable) [default: all].",
                            "Output units: si (m, mm) or us (ft, in).")
FAULTS_LAST = (
    Option("model", is_flag=True, secondary="--no-model", default=True, show_default=True,
           help="Also give the IRI and PSI the faults explain and those after smoothing the "
           "joints."),
    Option("contact_length", type=Quantity("length", limits=RANGES["contact_length"]),
           check=positive,
           help="Tire contact length for the joint model and the jerk [default 114 mm]."),
    Option("section_length", type=Quantity("length", limits=RANGES["segment_length"]),
           check=positive, help="Also report faulting and IRI per section of this length, "
           "e.g. 0.1mi (the HPMS section), rated Good/Fair/Poor by 23 CFR 490.313; with --csv "
           "the sections go to CSV_sections.csv beside it."),
    Option("assume_jointed", is_flag=True, help="List joints without first deciding whether "
           "the profile is a jointed pavement."),
    Option("pattern", type=QuantityList("length", limits=RANGES["slab_length"]),
           help="Repeating slab lengths in order, with units, e.g. 12ft,13ft,19ft,18ft: "
           "detection is constrained to that layout [default: found from the data, uniform "
           "or a pattern]."),
    Option("cracks", is_flag=True, secondary="--no-cracks", default=True, show_default=True,
           help="Also measure faulted transverse cracks between the joints (flag 'crack'; "
           "with two wheel paths only cracks that step in both)."),
    Option("section_faults", type=Choice(["joints+cracks", "joints"]), default="joints+cracks",
           show_default=True, help="What the 23 CFR 490 section faulting averages: joints "
           "and faulted cracks (as AASHTO R 36 measures faulting 'across a transverse joint "
           "or crack'), or joints only."),
    Option("pair", is_flag=True, secondary="--no-pair", default=True, show_default=True,
           help="Pair the joints of the two wheel paths (skew; joints one path misses "
           "measured at the other's position)."),
)
FAULTS = (*FAULTS_FIRST, *FAULTS_FILES, *FAULTS_LAST)

#: The schemas of the commands the web API answers, by command name.
COMMANDS: dict[str, tuple[Option, ...]] = {"joint": JOINT, "sweep": SWEEP,
                                           "max-fault": MAX_FAULT, "iri": IRI,
                                           "faults": FAULTS}


def find(options: Iterable[Option], name: str) -> Option | None:
    """The option of a query or form name (``slab_length``, ``slab-length``, ``no_psi``).

    Parameters
    ----------
    options : iterable of Option
        A command's schema.
    name : str
        The name, with ``_`` or ``-``.

    Returns
    -------
    Option or None

    Examples
    --------
    >>> find(IRI, "no-psi").name, find(JOINT, "units").name, find(JOINT, "x") is None
    ('with_psi', 'system', True)
    """
    flag = "--" + name.replace("_", "-")
    for o in options:
        if flag in (o.opt, o.secondary):
            return o
    return None


__all__ = ["COMMANDS", "CUSTOM_VEHICLE", "CUSTOM_VEHICLES", "DELIMITERS", "FAULTS", "GEOMETRY",
           "IRI", "JOINT", "LENGTH_UNITS", "MAX_FAULT", "SWEEP", "SWEEP_PARAMETER", "VEHICLE",
           "VEHICLES", "Choice", "Count", "Number", "Option", "Quantity", "QuantityList",
           "Text", "column", "columns", "delimiter", "distance_column", "file_options", "find",
           "invalid", "no_such_option", "non_negative", "positive"]
