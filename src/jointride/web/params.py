"""Request values read with the commands' option schema (:mod:`jointride.params`).

A query or form item ``slab_length=4.5m`` is the option ``--slab-length 4.5m``; a flag
takes ``true``/``false`` (``no_time_domain=true``, ``psi=false``).  The values are
converted and checked by the same value types as the command line's, and a bad one gets
HTTP 422 with the command line's one-line message (``detail``, click's wording) and the
option it names (``field``).  No click here.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from typing import Any

from ..errors import InputError, as_option
from ..params import Option, find, invalid, no_such_option

#: Options that write files, pick workers or print text: not available over HTTP.
REFUSED = ("json", "help", "version", "csv", "plot", "parquet", "resume", "workers",
           "scheduler", "quiet", "xlsx", "pdf")  # reports: POST /api/reports/{kind}

_FIELD = re.compile(r"'--([a-z0-9-]+)'|^--([a-z0-9-]+)")
_TRUE = ("", "true", "1", "on", "yes")
_FALSE = ("false", "0", "off", "no")


class OptionError(Exception):
    """A bad request value: the CLI's one-line ``message`` and the ``field`` it names.

    Parameters
    ----------
    message : str
        The message ``jointride`` prints after ``jointride: error:``.
    field : str
        The option (query or form name, ``fault``; ``files`` for an upload).
    status : int
        HTTP status (422 for a bad value, 413 for an upload above the limit).
    """

    def __init__(self, message: str, field: str = "", status: int = 422) -> None:
        super().__init__(message)
        self.message = message
        self.field = field or field_of(message)
        self.status = status

    def __reduce__(self) -> Any:  # raised in a worker process, re-raised in the server
        return (OptionError, (self.message, self.field, self.status))


def field_of(message: str) -> str:
    """The option a CLI message names, as a query name: ``--slab-length`` -> ``slab_length``.

    Parameters
    ----------
    message : str
        A one-line message of the command line.

    Returns
    -------
    str
        The option's name with underscores, ``""`` if the message names none.

    Examples
    --------
    >>> field_of("Invalid value for '--fault': '40mm' (40 mm): expected ...")
    'fault'
    >>> field_of("--contact-length: give either a contact length or ...")
    'contact_length'
    """
    m = _FIELD.search(message)
    return (m.group(1) or m.group(2)).replace("-", "_") if m else ""


def refuse(name: str) -> None:
    """Raise for an option of the command line that the web API does not take.

    Parameters
    ----------
    name : str
        The query or form name.

    Returns
    -------
    None

    Raises
    ------
    OptionError
        When ``name`` is one of :data:`REFUSED`.
    """
    key = name.replace("-", "_")
    if key in REFUSED:
        raise OptionError(f"--{key.replace('_', '-')}: not an option of the web API "
                          "(it answers in JSON and writes no files)", key)


def parse(options: Iterable[Option], items: Iterable[tuple[str, str]],
          unknown: Callable[[str], str] | None = None) -> dict[str, Any]:
    """The values of a command's options from request items, as its function receives them.

    As the command line does: the given values are converted in the order given (the
    last of a repeated option wins, a repeatable one collects them), then the defaults;
    a missing required option is refused.

    Parameters
    ----------
    options : iterable of Option
        The command's schema (:data:`jointride.params.JOINT`, ...).
    items : iterable of (str, str)
        Query or form items, names with ``_`` or ``-``.
    unknown : callable, optional
        The message for a name that is no option [default: click's,
        :func:`jointride.params.no_such_option`].

    Returns
    -------
    dict
        Every option's keyword and value (SI for a quantity).

    Raises
    ------
    OptionError
        With the command line's one-line message and the field.

    Examples
    --------
    >>> from jointride.params import JOINT
    >>> p = parse(JOINT, [("fault", "3mm"), ("no_time_domain", "true")])
    >>> p["fault"], p["no_time_domain"], p["slab_length"]
    (0.003, True, 4.5)
    >>> parse(JOINT, [("fault", "3")])
    Traceback (most recent call last):
    ...
    jointride.web.params.OptionError: Invalid value for '--fault': '3': no unit given; ...
    """
    schema = list(options)
    given: dict[str, Any] = {}
    for name, value in items:
        refuse(name)
        key = name.replace("-", "_")
        opt = find(schema, key)
        if opt is None:
            flag = "--" + key.replace("_", "-")
            raise OptionError(unknown(flag) if unknown else no_such_option(flag, schema), key)
        if opt.is_flag:
            v = value.strip().lower()
            if v not in _TRUE + _FALSE:
                raise OptionError(f"--{key.replace('_', '-')}={value!r}: expected true or "
                                  "false", key)
            on = v in _TRUE
            given[opt.name] = (not on) if "--" + key.replace("_", "-") == opt.secondary else on
        elif opt.multiple:
            given[opt.name] = (*given.get(opt.name, ()), value)
        else:
            given.pop(opt.name, None)  # the last one given wins, in its place
            given[opt.name] = value
    out: dict[str, Any] = {}
    by_name = {o.name: o for o in schema}
    for name, value in given.items():
        opt = by_name[name]
        out[name] = value if opt.is_flag else _convert(opt, value)
    for opt in schema:
        if opt.name in out:
            continue
        if opt.required:
            raise OptionError(f"Missing option '{opt.opt}'.", opt.query)
        out[opt.name] = _default(opt)
    return out


def _convert(opt: Option, value: Any) -> Any:
    try:
        return opt.convert(value)
    except InputError as exc:
        raise OptionError(invalid(opt, str(exc)), opt.query) from None


def _default(opt: Option) -> Any:
    try:
        return opt.default_value()
    except InputError as exc:  # pragma: no cover - the schema's defaults are valid
        raise OptionError(invalid(opt, str(exc)), opt.query) from None


def run(func: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """Call a library function; its InputError is the CLI's one line (``as_option``).

    Parameters
    ----------
    func : callable
        A record function of the library.
    *args, **kwargs
        Its arguments.

    Returns
    -------
    Any
        Its result.

    Raises
    ------
    OptionError
        For the library's InputError, worded as the command line words it.
    """
    try:
        return func(*args, **kwargs)
    except InputError as exc:
        raise OptionError(as_option(str(exc))) from None


def openapi_parameters(options: Iterable[Option], skip: tuple[str, ...] = ()) -> list[dict]:
    """OpenAPI query parameters of a command's options: name, help, default, choices.

    Parameters
    ----------
    options : iterable of Option
        The command's schema.
    skip : tuple of str
        Keywords left out.

    Returns
    -------
    list of dict
        One OpenAPI parameter object per option.
    """
    params = []
    for o in options:
        if o.name in skip:
            continue
        default = o.default if isinstance(o.default, str | int | float | bool) else None
        schema: dict[str, Any] = {"type": "boolean" if o.is_flag else "string"}
        if getattr(o.type, "choices", None) and not o.is_flag:
            schema["enum"] = list(o.type.choices)
        if o.is_flag:
            default = bool(o.default)
        if default is not None:
            schema["default"] = default
        params.append({"name": o.query, "in": "query", "required": o.required,
                       "description": o.help, "schema": schema})
    return params


__all__ = ["REFUSED", "OptionError", "field_of", "openapi_parameters", "parse", "refuse", "run"]
