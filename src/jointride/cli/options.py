"""Shared options, option types and output formatting of the ``jointride`` commands.

The options of the commands the web API also answers are made from the option schema
(:mod:`jointride.params`: names, value types with units, the plausible range of each
option, :data:`jointride.checks.RANGES`, defaults and help), which the web API reads
requests with; :func:`emit` prints a record as text with
units or as JSON with a ``units`` map, in SI or US customary units.
"""

from __future__ import annotations

import json
from typing import Any

import click

from .. import params as schema
from ..checks import RANGES
from ..errors import InputError, as_option
from ..units import document, to_us, units_map

# ---------------------------------------------------------------------------
# option types (click) over the option schema (jointride.params, shared with the web API)
# ---------------------------------------------------------------------------

class _Checked(click.ParamType):
    """A click parameter type over a value type of :mod:`jointride.params` (``value``)."""

    value: Any = None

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
        float, int or tuple
            The value (SI for a quantity), within its range.
        """
        try:
            return self.value.convert(value)
        except InputError as exc:
            self.fail(str(exc), param, ctx)


class Quantity(_Checked):
    """click parameter type for a value with units, in SI (:class:`jointride.params.Quantity`).

    ``limits`` (a :class:`jointride.checks.Range`) refuses values outside the
    plausible range of the option, with the range in the message.  ``minimum``
    refuses values below it (``strict``: also equal to it); it is kept for
    callers that give no range.
    """

    def __init__(self, kind: str, minimum: float | None = None, strict: bool = True,
                 limits: Any = None) -> None:
        self.value = schema.Quantity(kind, minimum, strict, limits)
        self.kind = self.name = kind
        self.limits = limits


class QuantityList(_Checked):
    """click parameter type for values with units, comma-separated (``params.QuantityList``).

    Each value is checked as :class:`Quantity` would (``limits``); e.g. a repeating joint
    pattern ``12ft,13ft,19ft,18ft`` -> ``(3.6576, 3.9624, 5.7912, 5.4864)``. [SI]
    """

    def __init__(self, kind: str, limits: Any = None, max_items: int = 8) -> None:
        self.value = schema.QuantityList(kind, limits, max_items)
        self.kind, self.name = kind, self.value.name


class Number(_Checked):
    """click parameter type for a plain number (:class:`jointride.params.Number`)."""

    name = "number"

    def __init__(self, limits: Any = None) -> None:
        self.value = schema.Number(limits)
        self.limits = limits


class Count(_Checked):
    """click parameter type for a whole number of ASCII digits (:class:`jointride.params.Count`)."""

    name = "integer"

    def __init__(self, limits: Any = None) -> None:
        self.value = schema.Count(limits)
        self.limits = limits


def click_type(value_type: Any) -> Any:
    """The click parameter type of a value type of :mod:`jointride.params`.

    Parameters
    ----------
    value_type : jointride.params value type or None
        :class:`jointride.params.Choice`, :class:`~jointride.params.Quantity`, ... or
        None (text).

    Returns
    -------
    click.ParamType or None
        ``click.Choice`` for a choice (its help lists the words), None for text.
    """
    if value_type is None or isinstance(value_type, schema.Text):
        return None
    if isinstance(value_type, schema.Choice):
        return click.Choice(value_type.choices, case_sensitive=value_type.case_sensitive)
    wrapped = _Checked()
    wrapped.value = value_type
    wrapped.name = value_type.name
    wrapped.kind = getattr(value_type, "kind", "")  # type: ignore[attr-defined]
    return wrapped


def click_option(opt: schema.Option) -> Any:
    """The click option of an option of the schema (:class:`jointride.params.Option`).

    Parameters
    ----------
    opt : jointride.params.Option
        The option: keyword, value type, default, help, check.

    Returns
    -------
    callable
        The ``click.option`` decorator; a check's message becomes ``click.BadParameter``.
    """
    decl = f"{opt.opt}/{opt.secondary}" if opt.secondary else opt.opt
    kw: dict[str, Any] = {"help": opt.help}
    if opt.show_default:
        kw["show_default"] = True
    if opt.metavar is not None:
        kw["metavar"] = opt.metavar
    if opt.required:
        kw["required"] = True
    if opt.is_flag:
        if opt.secondary:
            kw["default"] = bool(opt.default)
        else:
            kw["is_flag"] = True
            if opt.default:
                kw["default"] = True
    else:
        kw["type"] = click_type(opt.type)
        if opt.default is not None or not opt.required:  # click: a None default is a value
            kw["default"] = opt.default
        if opt.multiple:
            kw["multiple"] = True
    if opt.check is not None:
        kw["callback"] = click_check(opt.check, opt)
    return click.option(decl, opt.name, **kw)


def click_check(check: Any, opt: schema.Option | None = None) -> Any:
    """A click callback of a check of :mod:`jointride.params` (``positive``, ``columns``).

    Parameters
    ----------
    check : callable
        ``check(value, option)``: the value, or InputError with the message.
    opt : jointride.params.Option, optional
        The option it checks [default: one made of the click option's name and type].

    Returns
    -------
    callable
        ``callback(ctx, param, value)``; the message becomes ``click.BadParameter``.
    """

    def callback(ctx: Any, param: Any, value: Any) -> Any:
        option = opt if opt is not None else schema.Option(
            getattr(param, "name", "") or "", type=getattr(param, "type", None))
        try:
            return check(value, option)
        except InputError as exc:
            raise click.BadParameter(str(exc), ctx=ctx, param=param) from None

    return callback


def schema_options(options: tuple[schema.Option, ...]) -> Any:
    """A decorator adding the click options of a schema, in its order.

    Parameters
    ----------
    options : tuple of jointride.params.Option
        The options (:data:`jointride.params.GEOMETRY`, ...).

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(func: Any) -> Any:
        for opt in reversed(options):
            func = click_option(opt)(func)
        return func

    return decorate


VEHICLES = click_type(schema.VEHICLES)
#: ``--vehicle`` of joint, sweep and max-fault: a preset or ``custom`` (--k1 ... --ct).
CUSTOM_VEHICLES = click_type(schema.CUSTOM_VEHICLES)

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
    """Options that define a JointGeometry (and the tire): :data:`jointride.params.GEOMETRY`.

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added.
    """
    return schema_options(schema.GEOMETRY)(func)


def vehicle_options(func: Any) -> Any:
    """Options of the vehicle and speeds (jerk and PSI; the IRI simulation), and ``--k1 ...``.

    Parameters
    ----------
    func : callable
        The click command.

    Returns
    -------
    callable
        The command with the options added (:data:`jointride.params.CUSTOM_VEHICLE`,
        then :data:`jointride.params.VEHICLE`, in the order of the help).
    """
    return schema_options((*schema.CUSTOM_VEHICLE, *schema.VEHICLE))(func)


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
    return schema_options(schema.CUSTOM_VEHICLE)(func)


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
    func = click_option(schema.UNITS_OPTION)(func)
    func = click.option("--json", "as_json", is_flag=True, help="Print one JSON object.")(func)
    return func



__all__ = ["as_option", "click_check", "click_option", "click_type", "document", "emit",
           "geometry_options", "output_options", "schema_options", "to_us", "units_map",
           "vehicle_options"]
