"""Shared options, option types and output formatting of the ``jointride`` commands.

Option types carry units and the plausible range of each option
(:data:`jointride.checks.RANGES`); :func:`emit` prints a record as text with
units or as JSON with a ``units`` map, in SI or US customary units.
"""

from __future__ import annotations

import json
import re
from typing import Any

import click

from ..checks import RANGES
from ..errors import InputError, as_option
from ..model import indices
from ..model.geometry import PATTERNS
from ..model.tire import (
    DEFAULT_TIRE_PRESSURE,
    DEFAULT_TIRE_RADIUS,
    DEFAULT_TIRE_WIDTH,
    DEFAULT_WHEEL_LOAD,
)
from ..model.vehicle import PRESETS
from ..units import (
    SI_UNITS,
    UNITS,
    _shown,
    document,
    parse_number,
    parse_quantity,
    to_us,
    units_map,
)

_DIGITS = re.compile(r"[0-9]+", re.ASCII)


# ---------------------------------------------------------------------------
# option types (click); the parsing itself is jointride.units
# ---------------------------------------------------------------------------

class _Checked(click.ParamType):
    """A click parameter type read by :meth:`parse` and checked against ``limits``."""

    limits: Any = None

    def parse(self, value: Any) -> Any:
        """The value as typed, read (raises InputError with the message).

        Parameters
        ----------
        value : str or number
            The value as typed (or already converted).

        Returns
        -------
        float or int
        """
        raise NotImplementedError

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        """Convert a command-line value (click's ``ParamType.convert``).

        Parameters
        ----------
        value : str or number
            The value as typed (or already converted).
        param : click.Parameter or None
            The option, for the message.
        ctx : click.Context or None
            The context, for the message.

        Returns
        -------
        float or int
            The value (SI for a quantity), within ``limits``.
        """
        try:
            number = self.parse(value)
            if self.limits is not None:
                self.limits.check(float(number), "", value)
        except InputError as exc:
            self.fail(str(exc), param, ctx)
        return number


class Quantity(_Checked):
    """click parameter type for a value with units, converted to SI.

    ``limits`` (a :class:`jointride.checks.Range`) refuses values outside the
    plausible range of the option, with the range in the message.  ``minimum``
    refuses values below it (``strict``: also equal to it); it is kept for
    callers that give no range.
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


class QuantityList(click.ParamType):
    """click parameter type for comma-separated values with units, converted to SI.

    Each value is checked as :class:`Quantity` would (``limits``); e.g. a repeating joint
    pattern ``12ft,13ft,19ft,18ft`` -> ``(3.6576, 3.9624, 5.7912, 5.4864)``. [SI]
    """

    def __init__(self, kind: str, limits: Any = None, max_items: int = 8) -> None:
        self.item = Quantity(kind, limits=limits)
        self.name = f"{kind} list"
        self.max_items = max_items

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[float, ...]:
        """The values in SI, each checked as :class:`Quantity` checks one.

        Parameters
        ----------
        value : str or tuple
            ``12ft,13ft,19ft,18ft`` (or the values already converted).
        param : click.Parameter
            The option (for the message).
        ctx : click.Context
            The command's context (for the message).

        Returns
        -------
        tuple of float
            The values, in SI. [SI]
        """
        if isinstance(value, tuple):
            return value
        parts = [v.strip() for v in str(value).split(",")]
        if not parts or any(not v for v in parts):
            self.fail(f"{value!r}: expected comma-separated values with units, e.g. "
                      "12ft,13ft,19ft,18ft", param, ctx)
        if len(parts) > self.max_items:
            self.fail(f"{value!r}: expected at most {self.max_items} values", param, ctx)
        return tuple(self.item.convert(v, param, ctx) for v in parts)


class Number(_Checked):
    """click parameter type for a plain number (PSI, Eq. 10's slope, a jerk in m/s^3).

    Read by :func:`parse_number` (no expressions, no ``nan``/``inf``) and checked
    against ``limits`` (a :class:`jointride.checks.Range`).
    """

    name = "number"

    def __init__(self, limits: Any = None) -> None:
        self.limits = limits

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


class Count(_Checked):
    """click parameter type for a whole number (a count, a seed): ASCII digits only.

    ``1e9``, ``1_000``, ``-1`` and ``+3`` are refused by the grammar; the value is
    checked against ``limits`` before any memory is spent on it.
    """

    name = "integer"

    def __init__(self, limits: Any = None) -> None:
        self.limits = limits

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


VEHICLES = click.Choice(sorted(PRESETS))
#: ``--vehicle`` of joint, sweep and max-fault: a preset or ``custom`` (--k1 ... --ct).
CUSTOM_VEHICLES = click.Choice([*sorted(PRESETS), "custom"])

#: Option types with the plausible range of each option (jointride.checks.RANGES).
SLAB_LENGTH = Quantity("length", limits=RANGES["slab_length"])
JOINT_WIDTH = Quantity("length", limits=RANGES["joint_width"])
FAULT = Quantity("length", limits=RANGES["fault"])
CONTACT = Quantity("length", limits=RANGES["contact_length"])
TIRE_PRESSURE = Quantity("pressure", limits=RANGES["tire_pressure"])
WHEEL_LOAD = Quantity("force", limits=RANGES["wheel_load"])
TIRE_WIDTH = Quantity("length", limits=RANGES["tire_width"])
TIRE_RADIUS = Quantity("length", limits=RANGES["tire_radius"])
SPEED_RANGE = Quantity("speed", limits=RANGES["speed"])
IRI_SPEED = Quantity("speed", limits=RANGES["iri_speed"])
IRI = Quantity("roughness", limits=RANGES["iri"])
IRI_MEASURED = Quantity("roughness", limits=RANGES["iri_positive"])
JERK = Number(RANGES["sigma_j"])
SLOPE = Number(RANGES["beta"])
PSI_MEASURED = Number(RANGES["psi_positive"])
JOINT_COUNT = Count(RANGES["joints"])
SEED = Count(RANGES["seed"])


# ---------------------------------------------------------------------------
# output helpers
# ---------------------------------------------------------------------------

def is_psi_index(key: str) -> bool:
    """True if an output key names the Present Serviceability Index (``psi``, ``psi_limit``).

    No pressure key contains the word ``psi``: pressures are ``_kpa`` in SI and
    ``_lbf_per_in2`` in US units (:data:`jointride.units.SUFFIXES`).

    Parameters
    ----------
    key : str
        An output key.

    Returns
    -------
    bool
    """
    return key == "psi" or key.startswith("psi_")


def emit(record: dict[str, Any], as_json: bool, system: str,
         units: dict[str, str] | None = None) -> None:
    """Print a record as JSON (with a units map) or as aligned text with units.

    Parameters
    ----------
    record : dict
        SI record, keys ``<quantity>_<unit>``.
    as_json : bool
        One JSON object (else aligned text).
    system : {"si", "us"}
        Output units (:func:`jointride.units.to_us` for ``"us"``).
    units : dict, optional
        Overrides the units read from the key names.
    """
    if as_json:
        click.echo(json.dumps(document(record, system, units), indent=2))
        return
    rec = to_us(record) if system == "us" else dict(record)
    units = {**units_map(rec, system), **(units or {})}
    width = max(len(k) for k in rec)
    for key, value in rec.items():
        if isinstance(value, float):
            text = f"{value:.6g}"
        else:
            text = str(value)
        unit = units.get(key, "")
        click.echo(f"{key:<{width}}  {text} {unit}".rstrip())


# ---------------------------------------------------------------------------
# shared options
# ---------------------------------------------------------------------------

def geometry_options(func: Any) -> Any:
    """Options that define a JointGeometry (and the tire).

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added.
    """
    opts = [
        click.option("--slab-length", type=SLAB_LENGTH, default="4.5m", show_default=True,
                     help="Slab length L between joints."),
        click.option("--joint-width", type=JOINT_WIDTH, default="10mm", show_default=True,
                     help="Joint opening w0."),
        click.option("--fault", type=FAULT, default="0mm", show_default=True,
                     help="Vertical fault h at each joint."),
        click.option("--pattern", type=click.Choice(PATTERNS), default="staircase",
                     show_default=True,
                     help="aligned (Eq. 13), alternating (Eq. 14), staircase (real faulting)."),
        click.option("--contact-length", type=CONTACT, default=None,
                     help="Tire contact length wc [default: from the tire pressure]."),
        click.option("--tire-pressure", type=TIRE_PRESSURE, default=None,
                     help=f"Inflation pressure [default {DEFAULT_TIRE_PRESSURE / 1e3:g} kPa]; "
                     "wc = load / (pressure x width)."),
        click.option("--wheel-load", type=WHEEL_LOAD, default=None,
                     help=f"Wheel load [default {DEFAULT_WHEEL_LOAD / 1e3:g} kN]."),
        click.option("--tire-width", type=TIRE_WIDTH, default=None,
                     help=f"Tread contact width [default {DEFAULT_TIRE_WIDTH * 1e3:g} mm]."),
        click.option("--tire-radius", type=TIRE_RADIUS, default=None,
                     help=f"Tire radius R (Eq. 13) [default {DEFAULT_TIRE_RADIUS} m]."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


def vehicle_options(func: Any) -> Any:
    """Options of the vehicle and speeds (jerk and PSI; the IRI simulation).

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added.
    """
    opts = [
        click.option("--vehicle", type=CUSTOM_VEHICLES, default="golden-car",
                     show_default=True, help="Vehicle for jerk and PSI (custom: --k1 ...)."),
        click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
                     help="Speed for jerk and PSI."),
        click.option("--iri-vehicle", type=VEHICLES, default="golden-car", show_default=True,
                     help="Vehicle for IRI; anything but golden-car is non-standard."),
        click.option("--iri-speed", type=IRI_SPEED, default=None,
                     help="Non-standard IRI speed (IRI is defined at 80 km/h)."),
        click.option("--sigma-j0", type=JERK, default=None,
                     help=f"Jerk threshold of Eq. 10 in m/s^3 [default {indices.SIGMA_J0}]."),
        click.option("--beta", type=SLOPE, default=indices.BETA, show_default=True,
                     help="Slope of Eq. 10."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return custom_vehicle_options(func)


#: The custom quarter car's options: name, option type, help (per unit sprung mass).
CUSTOM_VEHICLE_OPTIONS = (
    ("k1", Quantity("stiffness", limits=RANGES["k1"]),
     "Custom vehicle: tire stiffness over sprung mass kt/ms, e.g. 653/s^2."),
    ("k2", Quantity("stiffness", limits=RANGES["k2"]),
     "Custom vehicle: suspension stiffness over sprung mass ks/ms, e.g. 63.3/s^2."),
    ("c", Quantity("damping", limits=RANGES["c"]),
     "Custom vehicle: suspension damping over sprung mass cs/ms, e.g. 6/s."),
    ("mu", Number(RANGES["mu"]),
     "Custom vehicle: unsprung over sprung mass, e.g. 0.15."),
    ("ct", Quantity("damping", limits=RANGES["ct"]),
     "Custom vehicle: tire damping over sprung mass ct/ms [default 0/s]."),
)


def custom_vehicle_options(func: Any) -> Any:
    """The ``--k1 --k2 --c --mu --ct`` options of ``--vehicle custom``.

    Parameters
    ----------
    func : callable
        The click command (it also has ``--vehicle`` with :data:`CUSTOM_VEHICLES`).

    Returns
    -------
    callable
        The command with the options added (keywords ``k1`` ... ``ct``, None if not given).
    """
    for name, kind, text in reversed(CUSTOM_VEHICLE_OPTIONS):
        func = click.option(f"--{name}", name, type=kind, default=None, help=text)(func)
    return func


def output_options(func: Any) -> Any:
    """The ``--units`` and ``--json`` options.

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added.
    """
    func = click.option("--units", "system", type=click.Choice(["si", "us"]), default="si",
                        show_default=True, help="Output units: SI or US customary.")(func)
    func = click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(func)
    return func



__all__ = ["as_option", "document", "emit", "geometry_options", "output_options", "to_us",
           "units_map", "vehicle_options"]
