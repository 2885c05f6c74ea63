"""Quantities with units at the edges: parsing user input and US customary output.

Inside jointride everything is SI (m, s, Pa, N; IRI in m/km, jerk in m/s^3).
This module turns ``"3mm"``, ``"0.12in"``, ``"80km/h"``, ``"32psi"`` into SI
floats and converts results to US customary units for display.

Parsing is a grammar, not an evaluator: a value is one decimal number, an
optional exponent and one unit from the set allowed for its kind,

.. code-block:: text

    value  := space* sign? mantissa exponent? space* unit space*
    sign   := "+" | "-"
    mantissa := digits ("." digits)? | "." digits
    exponent := ("e" | "E") sign? digits
    digits := [0-9]+          (ASCII digits only; no "_" separators)
    space  := " " | "\\t"
    unit   := one key of UNITS[kind]   (case-sensitive: "Mm" is not "mm")

and the factor to SI comes from the table :data:`UNITS`.  Nothing is
evaluated: ``10**10**10mm``, ``3mm + 1m``, ``3 mm 4`` and ``1_000mm`` are
refused, as are bare numbers, a unit without a number and results that are
not finite (``1e400mm``, ``1e308km``).
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from .errors import InputError

#: Longest value text accepted (a number with 17 significant digits, an exponent and
#: a unit fit in 40 characters; anything longer is not a value someone typed).
MAX_TEXT = 64

#: Size of one unit in SI, by quantity kind and unit symbol.  Every factor is exact
#: by definition: 1 in = 0.0254 m, 1 ft = 0.3048 m, 1 mi = 1609.344 m (international
#: yard and pound agreement, 1959); 1 lbf = 4.4482216152605 N (NIST SP 811, B.8);
#: 1 psi = 1 lbf/in^2; 1 bar = 1e5 Pa.  Roughness (IRI) is returned in m/km.
UNITS: dict[str, dict[str, float]] = {
    "length": {
        "mm": 1e-3, "cm": 1e-2, "m": 1.0, "km": 1e3,
        "in": 0.0254, "ft": 0.3048, "mi": 1609.344,
    },
    "speed": {
        "km/h": 1.0 / 3.6, "m/s": 1.0, "mph": 1609.344 / 3600.0,
    },
    "pressure": {
        "Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "bar": 1e5,
        "psi": 4.4482216152605 / 0.0254**2,
    },
    "force": {
        "N": 1.0, "kN": 1e3, "lbf": 4.4482216152605,
    },
    "roughness": {
        "m/km": 1.0, "mm/m": 1.0, "in/mi": 0.0254 / 1609.344 * 1e3,
    },
    # Quarter-car parameters per unit sprung mass (Liu & Wang Eq. 6, ASTM E1926 clause
    # 7.1): a stiffness over a mass is 1/s^2 (N/m/kg), a damping over a mass 1/s.
    # Written "/s^2" ("653/s^2"): "1/s^2" would make "6531/s^2" ambiguous.
    "stiffness": {
        "/s^2": 1.0, "s^-2": 1.0,
    },
    "damping": {
        "/s": 1.0, "s^-1": 1.0,
    },
}

#: SI unit each kind is returned in (roughness: m/km).
SI_UNITS: dict[str, str] = {
    "length": "m",
    "speed": "m/s",
    "pressure": "Pa",
    "force": "N",
    "roughness": "m/km",
    "stiffness": "1/s^2",
    "damping": "1/s",
}

#: Kinds accepted by :func:`parse_quantity` (kept for callers of the former pint table).
DIMENSIONS: tuple[str, ...] = tuple(UNITS)

EXAMPLES: dict[str, str] = {
    "length": "3mm, 0.12in, 4.5m, 15ft",
    "speed": "80km/h, 50mph",
    "pressure": "220kPa, 32psi",
    "force": "4kN, 900lbf",
    "roughness": "2.5m/km, 160in/mi",
    "stiffness": "653/s^2",
    "damping": "6/s",
}

#: 1 m/km in in/mi (exact: 1e-3 * 63360).
IN_PER_MI_PER_M_PER_KM = 63.36
#: 1 m in inches.
IN_PER_M = 1.0 / 0.0254
#: Millimetres per metre (an SI prefix, for keys ``*_mm`` built from values in m).
MM_PER_M = 1000.0
#: 1 ft in m (exact, international foot).
FT = 0.3048
#: 1 mi in m (exact, international mile).
MI = 1609.344

_NUMBER = r"[+-]?(?:[0-9]+(?:\.[0-9]+)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_VALUE = re.compile(rf"[ \t]*(?P<number>{_NUMBER})[ \t]*(?P<unit>[^ \t].*?)?[ \t]*", re.ASCII)
_BARE = re.compile(rf"[ \t]*{_NUMBER}[ \t]*", re.ASCII)


def parse_number(text: str, field: str = "value") -> float:
    """Parse a plain decimal number (no unit) by the grammar of this module. [-]

    For dimensionless options (PSI, Eq. 10's slope): the same number grammar as
    :func:`parse_quantity`, without a unit; nothing is evaluated.

    Parameters
    ----------
    text : str
        E.g. ``"2.5"``, ``"-1e-3"``.
    field : str
        Name used in error messages (e.g. ``"--limit"``).

    Returns
    -------
    float
        The finite number.

    Raises
    ------
    InputError
        Naming the field, the value and what was expected.
    """
    prefix = f"{field}=" if field else ""
    if not isinstance(text, str) or len(text) > MAX_TEXT or not _BARE.fullmatch(text):
        shown = _shown(text)
        raise InputError(f"{prefix}{shown}: expected a plain number such as 2.5 or 1e-3")
    value = float(text)
    if not math.isfinite(value):
        raise InputError(f"{prefix}{text!r}: expected a finite number")
    return value


def _shown(text: Any) -> str:
    """The value as quoted in an error message, cut to a readable length."""
    shown = repr(text)
    return shown if len(shown) <= MAX_TEXT + 2 else shown[: MAX_TEXT - 1] + "...'"


def parse_quantity(text: str | float, kind: str, field: str = "value") -> float:
    """Parse a value with units into SI by the grammar of this module.

    Parameters
    ----------
    text : str or float
        E.g. ``"3mm"``, ``"80 km/h"``: one number and one unit of :data:`UNITS`
        ``[kind]``.  A bare number in text is refused (ambiguous); a Python
        ``int`` or ``float`` (not ``bool``) is taken as already SI.
    kind : {"length", "speed", "pressure", "force", "roughness", "stiffness", "damping"}
    field : str
        Name used in error messages (e.g. ``"--fault"``).

    Returns
    -------
    float
        The finite value in :data:`SI_UNITS` ``[kind]``.

    Raises
    ------
    InputError
        Naming the field, the value and what was expected.
    """
    if kind not in UNITS:
        raise InputError(f"kind={kind!r}: expected one of {', '.join(UNITS)}")
    prefix = f"{field}=" if field else ""
    units = UNITS[kind]
    expected = f"a {kind} with one of the units {', '.join(units)}, e.g. {EXAMPLES[kind]}"
    if isinstance(text, bool) or isinstance(text, np.bool_):
        raise InputError(f"{prefix}{text!r}: expected {expected}")
    if isinstance(text, (int, float, np.integer, np.floating)):
        value = float(text)
        if not math.isfinite(value):
            raise InputError(f"{prefix}{text!r}: expected a finite {kind} "
                             f"[{SI_UNITS[kind]}]")
        return value
    if not isinstance(text, str):
        raise InputError(f"{prefix}{_shown(text)}: expected {expected}")
    if len(text) > MAX_TEXT:
        raise InputError(f"{prefix}{_shown(text)}: too long ({len(text)} characters) for "
                         f"a value; expected {expected}")
    match = _VALUE.fullmatch(text)
    if match is None:
        raise InputError(f"{prefix}{text!r}: cannot read it (one number, then one unit); "
                         f"expected {expected}")
    unit = match.group("unit")
    if unit is None:
        raise InputError(f"{prefix}{text!r}: no unit given; expected {expected}")
    if unit not in units:
        kinds = [k for k, table in UNITS.items() if unit in table]
        why = (f"wrong kind of unit: {unit!r} is a {kinds[0]} unit" if kinds
               else f"unknown unit {unit!r}")
        raise InputError(f"{prefix}{text!r}: {why}; expected {expected}")
    value = float(match.group("number")) * units[unit]
    if not math.isfinite(value):
        raise InputError(f"{prefix}{text!r}: not a finite {kind}; expected {expected}")
    return value


def m_per_km_to_in_per_mi(value: Any) -> Any:
    """IRI from m/km to in/mi (x 63.36); scalars or arrays. [in/mi]

    Parameters
    ----------
    value : float or array_like
        IRI. [m/km]

    Returns
    -------
    float or ndarray
        IRI. [in/mi]

    Examples
    --------
    >>> m_per_km_to_in_per_mi(1.0)
    63.36
    """
    if np.ndim(value):
        return np.asarray(value, dtype=float) * IN_PER_MI_PER_M_PER_KM
    return float(value) * IN_PER_MI_PER_M_PER_KM


def in_per_mi_to_m_per_km(value: Any) -> Any:
    """IRI from in/mi to m/km (/ 63.36); scalars or arrays. [m/km]

    Parameters
    ----------
    value : float or array_like
        IRI. [in/mi]

    Returns
    -------
    float or ndarray
        IRI. [m/km]
    """
    if np.ndim(value):
        return np.asarray(value, dtype=float) / IN_PER_MI_PER_M_PER_KM
    return float(value) / IN_PER_MI_PER_M_PER_KM


def m_to_in(length: float) -> float:
    """Length from m to in. [in]

    Parameters
    ----------
    length : float
        Length. [m]

    Returns
    -------
    float
        Length. [in]
    """
    return length * IN_PER_M


# --------------------------------------------------------------------------- record keys

#: The one suffix table of record keys (``<quantity>_<unit>``): SI key suffix ->
#: (SI unit label, US key suffix, US unit label, factor from SI to US).  Longest
#: suffix first, so ``_m_per_km`` is found before ``_km`` and ``_m``.  Lengths in
#: m go to ft and lengths in mm (faults, joint widths, contact lengths) to in.
#: Pressures are never ``psi`` in a key (that is the index): ``_lbf_per_in2``.
#: Factors from the exact definitions (NIST SP 811, Appendix B): 1 in = 0.0254 m,
#: 1 ft = 0.3048 m, 1 mi = 1609.344 m, 1 lbf = 4.4482216152605 N.
SUFFIXES: tuple[tuple[str, str, str, str, float], ...] = (
    # jerk per IRI, (m/s^3)/(m/km) = km/s^3 (calibration)
    ("_km_per_s3", "(m/s^3)/(m/km)", "_ft_per_s3_per_in_per_mi", "(ft/s^3)/(in/mi)",
     1.0 / UNITS["length"]["ft"] * UNITS["roughness"]["in/mi"]),
    ("_m_per_km", "m/km", "_in_per_mi", "in/mi", 1.0 / UNITS["roughness"]["in/mi"]),
    # profilograph Profile Index, mm/km -> in/mi
    ("_mm_per_km", "mm/km", "_in_per_mi", "in/mi",
     UNITS["length"]["mm"] / UNITS["roughness"]["in/mi"]),
    # material ground off a wheel path (depth x length, per m of width), and per km
    ("_m2_per_km", "m^2/km", "_ft2_per_mi", "ft^2/mi",
     UNITS["length"]["mi"] / UNITS["length"]["km"] / UNITS["length"]["ft"] ** 2),
    ("_m2", "m^2", "_ft2", "ft^2", UNITS["length"]["ft"] ** -2),
    # wavenumbers of spectra, cycles/m -> cycles/ft
    ("_cycles_per_m", "cycles/m", "_cycles_per_ft", "cycles/ft", UNITS["length"]["ft"]),
    ("_m_per_s3", "m/s^3", "_ft_per_s3", "ft/s^3", 1.0 / UNITS["length"]["ft"]),
    ("_km_per_h", "km/h", "_mph", "mph", UNITS["speed"]["km/h"] / UNITS["speed"]["mph"]),
    ("_m_per_s", "m/s", "_mph", "mph", 1.0 / UNITS["speed"]["mph"]),
    ("_per_km", "1/km", "_per_mi", "1/mi", UNITS["length"]["mi"] / UNITS["length"]["km"]),
    ("_kpa", "kPa", "_lbf_per_in2", "lbf/in^2 (psi)",
     UNITS["pressure"]["kPa"] / UNITS["pressure"]["psi"]),
    ("_pa", "Pa", "_lbf_per_in2", "lbf/in^2 (psi)", 1.0 / UNITS["pressure"]["psi"]),
    ("_kn", "kN", "_lbf", "lbf", UNITS["force"]["kN"] / UNITS["force"]["lbf"]),
    ("_n", "N", "_lbf", "lbf", 1.0 / UNITS["force"]["lbf"]),
    ("_m3", "m^3", "_ft3", "ft^3", UNITS["length"]["ft"] ** -3),
    ("_mm", "mm", "_in", "in", 1.0 / (UNITS["length"]["in"] / UNITS["length"]["mm"])),
    ("_km", "km", "_mi", "mi", UNITS["length"]["km"] / UNITS["length"]["mi"]),
    ("_m", "m", "_ft", "ft", 1.0 / UNITS["length"]["ft"]),
    ("_s", "s", "_s", "s", 1.0),
)

#: Unit labels of the US key suffixes (to read back a converted record).
_US_LABELS: dict[str, str] = {us: label for _, _, us, label, _ in SUFFIXES}

#: US unit label of each SI unit label.
_US_OF_SI_LABEL: dict[str, str] = {si: label for _, si, _, label, _ in SUFFIXES}

#: Label of the Present Serviceability Index (dimensionless, Eq. 10), never a pressure.
PSI_UNIT = "PSI, 0-5 scale"
#: Label of dimensionless ratios (``*_fraction``, and ``beta``, the slope of Eq. 10).
FRACTION_UNIT = "fraction (0.01 = 1 %)"

#: Label of a cross-correlation rating of two profiles (Karamihas 2004), at most 1.
CORRELATION_UNIT = "correlation (-1 to 1)"

#: Dimensionless keys, documented in docs/nomenclature.md: ``psi`` and keys starting
#: with ``psi_`` (the index), ``*_fraction``, ``n_*`` counts, and these names.
DIMENSIONLESS: tuple[str, ...] = ("psi", "beta", "segment", "section", "seed", "index",
                                  "harmonics", "waviness", "distance_scale")


def dimensionless_unit(key: str) -> str | None:
    """Unit label of a dimensionless key, or None if the key is not dimensionless.

    Parameters
    ----------
    key : str
        A record key.

    Returns
    -------
    str or None
        :data:`PSI_UNIT` for ``psi`` and ``psi_*``; :data:`FRACTION_UNIT` for
        ``*_fraction``; ``"count"`` for ``n_*``; ``"robust standard deviations"``
        for ``*_sigma`` (detector scores in units of a robust local scale);
        ``"%"`` for ``*_percent``; :data:`CORRELATION_UNIT` for ``correlation`` and
        ``*_correlation`` (the cross-correlation rating of repeat runs);
        ``"-"`` for the other names of :data:`DIMENSIONLESS`. [-]

    Examples
    --------
    >>> dimensionless_unit("psi_limit"), dimensionless_unit("fault_mm")
    ('PSI, 0-5 scale', None)
    """
    if key == "psi" or key.startswith("psi_"):
        return PSI_UNIT
    if key.endswith("_fraction"):
        return FRACTION_UNIT
    if key.startswith("n_"):
        return "count"
    if key.endswith("_sigma"):
        return "robust standard deviations"
    if key.endswith("_percent"):
        return "%"
    if key == "correlation" or key.endswith("_correlation"):
        return CORRELATION_UNIT
    if key in DIMENSIONLESS:
        return "-"
    return None


def key_unit(key: str, system: str = "si") -> str | None:
    """Unit label of a record key, read from its suffix (``fault_mm`` -> ``"mm"``).

    Parameters
    ----------
    key : str
        A record key following ``<quantity>_<unit>``.
    system : {"si", "us"}
        The system the key is in (``fault_in`` is read in ``"us"``).

    Returns
    -------
    str or None
        The unit label, or None for a key without a known unit. [-]

    Examples
    --------
    >>> key_unit("iri_m_per_km"), key_unit("iri_in_per_mi", "us"), key_unit("psi")
    ('m/km', 'in/mi', 'PSI, 0-5 scale')
    """
    dim = dimensionless_unit(key)
    if dim is not None:
        return dim
    if system == "us":
        for us in sorted(_US_LABELS, key=len, reverse=True):
            if key.endswith(us):
                return _US_LABELS[us]
        return None
    for suffix, label, _, _, _ in SUFFIXES:
        if key.endswith(suffix):
            return label
    return None


def split_key(key: str) -> tuple[str, str | None]:
    """Quantity and unit label of a key in either system (``"fault_in"`` -> ``("fault", "in")``).

    Parameters
    ----------
    key : str
        A record key, SI or US customary.

    Returns
    -------
    (str, str or None)
        The key without its unit suffix, and the unit label (None if unknown). [-]

    Examples
    --------
    >>> split_key("iri_increase_in_per_mi")
    ('iri_increase', 'in/mi')
    """
    dim = dimensionless_unit(key)
    if dim is not None:
        return key, dim
    pairs = [(si, label) for si, label, _, _, _ in SUFFIXES]
    pairs += sorted(_US_LABELS.items(), key=lambda kv: len(kv[0]), reverse=True)
    for suffix, label in pairs:
        if key.endswith(suffix):
            return key[: -len(suffix)], label
    return key, None


def us_key(key: str) -> tuple[str, float]:
    """The US customary key of an SI key and the factor of its value.

    Parameters
    ----------
    key : str
        SI key, e.g. ``"slab_length_m"``.

    Returns
    -------
    (str, float)
        ``("slab_length_ft", 1 / 0.3048)``; a key without an SI suffix (or a
        dimensionless one) is returned with factor 1. [-]
    """
    if dimensionless_unit(key) is None:
        for suffix, _, us, _, factor in SUFFIXES:
            if key.endswith(suffix):
                return key[: -len(suffix)] + us, factor
    return key, 1.0


def _scaled(value: Any, factor: float) -> Any:
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, (int, float, np.floating, np.integer)):
        return float(value) * factor
    if isinstance(value, (list, tuple)):
        return [_scaled(v, factor) for v in value]
    if isinstance(value, np.ndarray):
        return value * factor
    return value


def to_us(obj: Any) -> Any:
    """Convert an SI record (dict, list of dicts or DataFrame) to US customary units.

    The only SI-to-US converter of the package, driven by the unit in each key
    (:data:`SUFFIXES`): ``iri_m_per_km`` -> ``iri_in_per_mi`` (x 63.36),
    ``slab_length_m`` -> ``slab_length_ft``, ``fault_mm`` -> ``fault_in``,
    ``speed_m_per_s`` -> ``speed_mph``, ``tire_pressure_kpa`` ->
    ``tire_pressure_lbf_per_in2``, ``sigma_j_m_per_s3`` -> ``sigma_j_ft_per_s3``.
    Dimensionless keys and keys without a unit are left alone; a ``units`` map is
    rebuilt from the converted keys.

    Parameters
    ----------
    obj : dict, list or pandas.DataFrame
        Record(s) in SI, keys ``<quantity>_<unit>``. [SI units]

    Returns
    -------
    Same type as ``obj``, in US customary units. [US units]

    Examples
    --------
    >>> rec = to_us({"fault_mm": 25.4, "iri_m_per_km": 1.0, "psi": 3.0})
    >>> {key: round(value, 9) for key, value in rec.items()}
    {'fault_in': 1.0, 'iri_in_per_mi': 63.36, 'psi': 3.0}
    """
    if isinstance(obj, dict):
        res: dict[str, Any] = {}
        for key, value in obj.items():
            if key == "units" and isinstance(value, dict):
                continue
            if key == "units" and isinstance(value, str):  # one label for the record
                res[key] = _US_OF_SI_LABEL.get(value, value)
                continue
            new, factor = us_key(str(key))
            res[new] = _scaled(value, factor) if factor != 1.0 else to_us(value)
        if "units" in obj and isinstance(obj["units"], dict):
            res["units"] = units_map(res, "us")
        return res
    if isinstance(obj, list):
        return [to_us(v) for v in obj]
    if type(obj).__name__ == "DataFrame":
        out = obj.copy()
        renames = {}
        for col in out.columns:
            new, factor = us_key(str(col))
            if new != col:
                out[col] = out[col] * factor
                renames[col] = new
        return out.rename(columns=renames)
    return obj


def units_map(record: dict[str, Any], system: str = "si",
              nested: bool = False) -> dict[str, str]:
    """The unit of every numeric key of a record, from the key names.

    Parameters
    ----------
    record : dict
        A record. [any units]
    system : {"si", "us"}
        The system its keys are in.
    nested : bool
        Also the keys of the records nested in it (dicts and lists of dicts), in
        one flat map; an existing ``units`` entry is skipped.

    Returns
    -------
    dict
        Key -> unit label, for every numeric key with a known unit. [-]
    """
    out: dict[str, str] = {}
    for key, value in record.items():
        if nested and key != "units" and isinstance(value, (dict, list)):
            for item in (value if isinstance(value, list) else [value]):
                if isinstance(item, dict):
                    out.update(units_map(item, system, nested=True))
        if isinstance(value, bool) or not isinstance(value, (int, float, type(None), list)):
            continue
        unit = key_unit(key, system)
        if unit is not None:
            out[key] = unit
    return dict(sorted(out.items())) if nested else out


def finite_or_none(value: Any) -> float | None:
    """A float for JSON: NaN and inf become None (the one NaN-to-None of the package).

    Parameters
    ----------
    value : float or None
        Any number. [any unit]

    Returns
    -------
    float or None
        ``float(value)``, or None when it is None or not finite. [same unit]

    Examples
    --------
    >>> finite_or_none(2), finite_or_none(float("nan")), finite_or_none(None)
    (2.0, None, None)
    """
    if value is None:
        return None
    v = float(value)
    return v if math.isfinite(v) else None


def json_ready(obj: Any) -> Any:
    """Recursively replace NaN/inf floats by None and NumPy scalars/arrays by Python types.

    Parameters
    ----------
    obj : Any
        Dicts, lists, tuples, arrays and scalars, nested.

    Returns
    -------
    Any
        The same structure of plain Python types (dict keys as ``str``).

    Examples
    --------
    >>> import numpy as np
    >>> json_ready({"iri_m_per_km": np.float64(1.5), "fault_mm": np.array([1.0, np.nan])})
    {'iri_m_per_km': 1.5, 'fault_mm': [1.0, None]}
    """
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [json_ready(v) for v in obj.tolist()]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def document(record: dict[str, Any], system: str = "si",
             units: dict[str, str] | None = None) -> dict[str, Any]:
    """The ``--json`` document of a record: its values in ``system`` and a ``units`` map.

    What the command line prints with ``--json`` and the web API serves.

    Parameters
    ----------
    record : dict
        SI record, keys ``<quantity>_<unit>``.
    system : {"si", "us"}
        Output units (:func:`to_us` for ``"us"``).
    units : dict, optional
        Overrides the units read from the key names.

    Returns
    -------
    dict
        JSON-ready (NaN as None): the record's keys and ``units``.

    Examples
    --------
    >>> document({"fault_mm": 3.0}, "si")
    {'fault_mm': 3.0, 'units': {'fault_mm': 'mm'}}
    """
    rec = to_us(record) if system == "us" else dict(record)
    units = {**units_map(rec, system), **(units or {})}
    return json_ready({**rec, "units": units})
