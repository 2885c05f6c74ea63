"""Exceptions raised by jointride.

Every error a user can cause is an :class:`InputError` (a ``ValueError``) whose
message names the field, the value and what was expected.
"""

from __future__ import annotations

import re


class InputError(ValueError):
    """Bad input: the message names the field, the value and what was expected."""


class FormatError(InputError):
    """A malformed file: the message names the file, the line and the problem."""

    def __init__(self, path: object, line: int | None, problem: str) -> None:
        self.path = str(path)
        self.line = line
        self.problem = problem
        where = f"{self.path}, line {line}" if line is not None else self.path
        super().__init__(f"{where}: {problem}")


#: Parameter names of the library whose command-line option is not ``--`` + the name with dashes.
OPTION_NAMES = {"n_joints": "--joints", "values_text": "--values", "limit_text": "--limit"}

#: Parameter names translated wherever they stand as a word (besides ``name=`` and a leading
#: ``name:``): the multi-word ones and the custom quarter car's (k1, k2, c, mu, ct).
_WORDS = re.compile(r"(?<![\w./-])([a-z][a-z0-9]*_[a-z0-9_]+)(?![\w(.])"
                    r"|(?<![\w./-])(k1|k2|mu|ct|psi|(?<=[ (,])c(?=[ ,;)]))(?![\w(/])")
#: One-word parameters of the model's record functions (a leading ``name:`` is one of them).
_ONE_WORD = ("k1", "k2", "c", "mu", "ct", "psi", "vehicle", "fault", "faults", "limit", "values",
             "mean", "sd", "target", "parameter", "speed", "pattern", "beta", "seed")
_ALTERNATIVE = re.compile(r"(--[a-z0-9-]+)/([a-z][a-z0-9]*_[a-z0-9_]+)(?![\w(.])")
_ASSIGNED = re.compile(r"(?<![\w./-])([a-z][a-z0-9_]*)(?==)")
_HEAD = re.compile(r"^([a-z][a-z0-9_]*)(?=[=:])")


def option_of(name: str) -> str:
    """The command-line option of a library parameter: ``slab_length`` -> ``--slab-length``.

    Parameters
    ----------
    name : str
        A parameter name.

    Returns
    -------
    str

    Examples
    --------
    >>> option_of("slab_length"), option_of("n_joints")
    ('--slab-length', '--joints')
    """
    return OPTION_NAMES.get(name, "--" + name.replace("_", "-"))


def as_option(message: str) -> str:
    """A library message as the command line says it: parameters named as their options.

    The leading ``name=`` or ``name:``, every ``name=`` and every multi-word parameter name
    (``tire_pressure``) become options (``--tire-pressure``), so that a message of the
    library (worded with parameter names) reads with the options a user typed.

    Parameters
    ----------
    message : str
        An error message of the library.

    Returns
    -------
    str

    Examples
    --------
    >>> as_option("slab_length=0.1 m: expected 0.5-31 m")
    '--slab-length=0.1 m: expected 0.5-31 m'
    >>> as_option("contact_length: give either a contact length or tire_pressure/wheel_load")
    '--contact-length: give either a contact length or --tire-pressure/--wheel-load'
    """
    if message.startswith("-"):
        return message
    head = _HEAD.match(message)
    if head and message[head.end()] == ":" and "_" not in head.group(1) and (
            head.group(1) not in _ONE_WORD):
        head = None  # "elevation: ..." is a sentence, not a parameter
    rest = message[head.end():] if head else message
    rest = _ASSIGNED.sub(lambda m: option_of(m.group(1)), rest)
    rest = _WORDS.sub(lambda m: option_of(m.group(1) or m.group(2)), rest)
    while m := _ALTERNATIVE.search(rest):  # "--tire-pressure/wheel_load"
        rest = rest[:m.start(2)] + option_of(m.group(2)) + rest[m.end(2):]
    return (option_of(head.group(1)) if head else "") + rest
