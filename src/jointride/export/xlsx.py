"""Excel workbooks of command results: the results first, one sheet per table, notes, plots.

The tables are read from the JSON records the commands print with ``--json``
(:func:`iri_tables`, :func:`faults_tables`, :func:`compare_tables`,
:func:`sweep_tables`), so a workbook holds the same numbers as the JSON
output.  The first table, ``results``, is what an engineer reads first
(:func:`jointride.export.collect.key_results`: per file and channel the
length, IRI, PSI, joints, mean fault and their 23 CFR 490.313 ratings).
:func:`write_workbook` writes them with openpyxl: one header row whose labels
name each column in words with its unit in brackets, read from the record key
(``iri_m_per_km`` -> ``IRI [m/km]``, ``fault_in`` -> ``fault [in]`` with
``--units us``, ``iri_smoothed_direct_m_per_km`` -> ``IRI with the steps removed
[m/km]``; :func:`column_header`), numbers as numeric cells shown to the
precision they carry (a cell number format per unit, :func:`number_format`;
the cell keeps the full double), a NaN or missing value as an empty cell,
the header row frozen and an autofilter over each table.  Conventions that
hold for the whole run (the fault sign) are stated once, on the ``notes``
sheet, with the record key and meaning of every column; what was run, by
which version and when goes on the ``run`` sheet, and the plots as PNG images
on ``plots``.  Text that starts like a formula (``=``) is stored as text.

Examples
--------
>>> column_header("mean_abs_fault_mm"), column_header("n_joints"), column_header("psi")
('mean |fault| [mm]', 'joints [count]', 'PSI [0-5 scale]')
>>> number_format("iri_m_per_km", [1.4567]), number_format("fault_in", [0.08], "us")
('0.00', '0.000')
>>> tables = sweep_tables({"rows": [{"fault_mm": 2.0, "psi": 3.5}]})
>>> list(tables), tables["results"].rows
(['results'], [{'fault_mm': 2.0, 'psi': 3.5}])
"""

from __future__ import annotations

import io
import json
import math
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError
from ..units import (
    _US_LABELS,
    CORRELATION_UNIT,
    FRACTION_UNIT,
    PSI_UNIT,
    SUFFIXES,
    dimensionless_unit,
    key_unit,
)

#: Data rows a sheet holds below its header row (Excel's limit is 1,048,576 rows).
MAX_ROWS = 1_048_575

#: Largest magnitude of a numeric cell (Excel's limit, 9.99999999999999E+307); larger
#: values are written as text.
EXCEL_MAX = 9.99999999999999e307

#: Characters of one cell (Excel's limit).
MAX_CELL_CHARS = 32_767

#: Words of a column label written in capitals.
_ACRONYMS = {"iri", "mri", "hri", "psi", "rms", "p50", "p90", "p95", "p99", "p999", "cv",
             "sd", "e1926", "cfr", "psd", "pi"}

#: Short bracket text of the dimensionless unit labels.
_SHORT = {PSI_UNIT: "0-5 scale", FRACTION_UNIT: "fraction", CORRELATION_UNIT: "-1 to 1",
          "robust standard deviations": "robust SD"}

#: Readable names of record quantities (the key less its unit suffix) and what they are;
#: the ``notes`` sheet gives the meaning of every renamed column.
NAMES: dict[str, tuple[str, str]] = {
    "mean_abs_fault": ("mean |fault|", "mean of the absolute joint faults"),
    "mean_fault": ("mean fault, signed", "mean of the signed joint faults (sign: see the "
                   "conventions)"),
    "rms_fault": ("RMS fault", "root mean square of the joint faults"),
    "p50_abs_fault": ("median |fault|", "50th percentile of the absolute joint faults"),
    "p90_abs_fault": ("90th percentile |fault|", "90th percentile of the absolute faults"),
    "p95_abs_fault": ("95th percentile |fault|", "95th percentile of the absolute faults"),
    "measured": ("joints with a fault measured", "joints whose fault could be measured"),
    "detected": ("joints detected", "joints found in this wheel path's profile"),
    "predicted": ("joints predicted", "joints placed from the joint layout, not seen"),
    "paired": ("joints from the other wheel path", "joints confirmed by or taken from the "
               "other wheel path"),
    "crack": ("cracks", "transverse cracks (a step off the joint layout)"),
    "given": ("joints given", "joints given with --joints"),
    "jointed": ("jointed", "the profile is judged a jointed pavement (joint evidence sheet)"),
    "slab_length_source": ("slab length from", "estimated from the profile, or given"),
    "iri_measured": ("IRI as measured", "ASTM E1926 IRI of the profile as measured"),
    "sigma_j_measured": ("sigma J as measured", "RMS sprung-mass jerk of the measured "
                         "profile (Liu & Wang Eq. 8)"),
    "psi_measured": ("PSI as measured", "PSI of the measured profile (Liu & Wang Eq. 10)"),
    "iri_joints": ("IRI from the faults", "IRI of the measured joints alone (Liu & Wang joint "
                   "model, each joint's own fault)"),
    "sigma_j_joints": ("sigma J from the faults", "RMS jerk of the measured joints alone"),
    "iri_joints_rule": ("IRI from the faults, random-fault rule", "IRI of the joints by the "
                        "random-fault rule from the mean and RMS fault (Liu & Wang Eq. 15)"),
    "sigma_j_joints_rule": ("sigma J from the faults, random-fault rule",
                            "RMS jerk of the joints by the random-fault rule"),
    "iri_smoothed": ("IRI after smoothing (Eq. 17)", "IRI once the faults are ground off, "
                     "estimated by Liu & Wang Eq. 17"),
    "iri_smoothed_folded": ("IRI after smoothing (folded-normal inverse)",
                            "the base IRI under the joints, by inverting the folded-normal "
                            "combination of the joints' rate waveform with the base road"),
    "sigma_j_smoothed": ("sigma J after smoothing (Eq. 18)", "RMS jerk once the faults are "
                         "ground off, Liu & Wang Eq. 18"),
    "psi_smoothed": ("PSI after smoothing (Eqs. 17-18)", "PSI of sigma J after smoothing"),
    "iri_smoothed_direct": ("IRI with the steps removed", "ASTM E1926 IRI of the profile with "
                            "the measured steps at the joints taken out"),
    "sigma_j_smoothed_direct": ("sigma J with the steps removed",
                                "RMS jerk of the profile with the steps taken out"),
    "psi_smoothed_direct": ("PSI with the steps removed",
                            "PSI of the profile with the steps taken out"),
    "contact_length": ("tire contact length", "length of the tire's contact patch, which "
                       "rounds off each step (Liu & Wang Eqs. 13-14)"),
    "periodicity": ("gaps fitting the slab length", "share of the gaps between strong "
                    "candidates that are a whole number of slab lengths"),
    "periodicity_null": ("gaps fitting by chance", "the same share expected of candidates "
                         "placed at random"),
    "periodicity_z": ("periodicity score", "how far the share is above chance"),
    "candidates": ("joint candidates", "steps strong enough to be joint candidates"),
    "slab_length_tested": ("slab length tested", "the slab length the periodicity is tested "
                           "against"),
    "grid_tolerance": ("joint grid tolerance", "how far a joint may be off the layout's grid"),
    "on_grid": ("candidates on the joint grid", "candidates within the tolerance of the grid"),
    "off_grid": ("candidates off the joint grid", "candidates outside it"),
    "z_step_p99": ("step score, 99th percentile", "99th percentile of the step detector's "
                   "score along the profile"),
    "z_step_p999": ("step score, 99.9th percentile", "99.9th percentile of the score"),
    "score_on_grid_p50": ("median score on the grid", "median detector score of the "
                          "candidates on the grid"),
    "score_off_grid_p50": ("median score off the grid", "median score of those off it"),
    "assist_threshold": ("assisted-detection threshold", "score a step needs where the "
                         "layout predicts a joint"),
    "strong_threshold": ("strong-candidate threshold", "score a step needs anywhere"),
    "iri_excluding_dropouts": ("IRI excluding dropouts", "IRI over the valid stretches only"),
    "dropout": ("dropout samples", "samples without a valid reading"),
    "filled": ("filled samples", "dropout samples filled (--fill)"),
    "spacing": ("sample interval", "distance between profile samples"),
    "mri": ("MRI", "mean of the two wheel paths' IRI (Sayers 1989)"),
    "hri": ("HRI", "IRI of the average of the two wheel paths (Sayers 1989)"),
    "iri_rating": ("IRI rating", "good / fair / poor of the whole length's IRI by 23 CFR "
                   "490.313(b)(1) (the bands: the conventions above)"),
    "faulting_rating": ("faulting rating", "good / fair / poor of the whole length's mean "
                        "|fault| to 0.01 in by 23 CFR 490.313(b)(3)"),
    "iri_sections": ("sections by IRI", "sections (--section-length) rated good, "
                     "fair, poor by their MRI"),
    "fault_sections": ("sections by faulting", "sections rated good, fair, poor "
                       "by their faulting metric"),
    "survey_date": ("survey date", "as the file's header states it (ERD SURVDATE)"),
    "title": ("title", "the file's header title (ERD TITLE)"),
}

#: Keys whose value holds for a whole run: stated once on the ``notes`` sheet, not per row.
CONVENTIONS: dict[str, str] = {"sign": "fault sign"}

#: Decimals a number is shown with, by the unit label of its column: the precision of a
#: profiler's measurement (IRI to 0.01 m/km or 0.1 in/mi, faults to 0.1 mm or 0.001 in,
#: distances to 0.01 m or 0.1 ft); other units 3.
DECIMALS: dict[str, int] = {
    "m/km": 2, "in/mi": 1, "mm/km": 1, "mm": 1, "in": 3, "m": 2, "ft": 1, "km": 3, "mi": 3,
    "count": 0, "0-5 scale": 2, "fraction": 3, "%": 2, "m/s^3": 2, "ft/s^3": 2,
    "robust SD": 1, "-1 to 1": 3, "1/km": 1, "1/mi": 1, "km/h": 1, "mph": 1, "m/s": 2,
    "s": 3, "kPa": 1, "lbf/in^2 (psi)": 2, "N": 0, "kN": 2, "lbf": 0, "-": 3,
}

#: Most decimals of a number format; smaller columns are shown in scientific notation.
MAX_DECIMALS = 9

#: Width of an embedded plot on the Plots sheet. [px]
PLOT_WIDTH_PX = 720

#: Height of a default worksheet row, to place images one below the other. [px]
_ROW_PX = 20


@dataclass
class Table:
    """One sheet's rows: a list of records with the same keys.

    Attributes
    ----------
    rows : list of dict
        One dict per row; keys ``<quantity>_<unit>`` (the JSON record keys).
    columns : list of str
        Columns to show when there are no rows (a table that is empty keeps its header).
    """

    rows: list[dict[str, Any]] = field(default_factory=list)
    columns: list[str] = field(default_factory=list)

    def keys(self) -> list[str]:
        """The columns of the sheet: the keys of the rows in first-seen order.

        Returns
        -------
        list of str
            Column keys; :attr:`columns` when there are no rows.
        """
        seen: dict[str, None] = {}
        for row in self.rows:
            seen.update(dict.fromkeys(row))
        return list(seen) if seen else list(self.columns)


def _strip_unit(key: str, system: str) -> tuple[str, str | None]:
    """The quantity of a key and its unit label, in the key's own unit system."""
    if key.startswith("n_"):
        return key[2:], "count"
    m = re.fullmatch(r"([a-z0-9]+)_n_(.+)", key)  # a count flattened from a nested record
    if m and dimensionless_unit(key) is None and key_unit(key, system) is None:
        return f"{m.group(1)}_{m.group(2)}", "count"
    dim = dimensionless_unit(key)
    if dim is not None:
        for tail in ("_fraction", "_percent", "_sigma"):
            if key.endswith(tail) and len(key) > len(tail):
                return key[: -len(tail)], _SHORT.get(dim, dim)
        return key, _SHORT.get(dim, dim)
    if system == "us":
        for us in sorted(_US_LABELS, key=len, reverse=True):
            if key.endswith(us):
                return key[: -len(us)], _US_LABELS[us]
        return key, None
    for suffix, label, _, _, _ in SUFFIXES:
        if key.endswith(suffix):
            return key[: -len(suffix)], label
    return key, None


def column_header(key: str, system: str = "si", numeric: bool = True) -> str:
    """The label of a column: its quantity in words and its unit in brackets.

    Parameters
    ----------
    key : str
        Record key ``<quantity>_<unit>`` (``iri_m_per_km``, ``fault_in``, ``n_joints``).
    system : {"si", "us"}
        The system the key is in (``--units``).
    numeric : bool
        The column holds numbers: the unit is shown.  Text and true/false columns
        (``source``, ``valid``) are labelled without one.

    Returns
    -------
    str
        ``"IRI [m/km]"``, ``"fault [in]"``, ``"joints [count]"``, ``"PSI [0-5 scale]"``;
        a numeric key whose unit is not known from its name gets ``[unit: see <x> unit]``
        when a sibling ``<x>_unit`` key names it (header values), else ``[-]``. [-]

    Examples
    --------
    >>> column_header("peak_iri_m_per_km"), column_header("start_ft", "us")
    ('peak IRI [m/km]', 'start [ft]')
    >>> column_header("channel", numeric=False)
    'channel'
    """
    if system not in ("si", "us"):
        raise InputError(f"units={system!r}: expected 'si' or 'us'")
    quantity, unit = _strip_unit(key, system) if numeric else (key, None)
    words = _words(quantity)
    if not numeric:
        return words or key
    if unit is None:
        unit = "-"
    return f"{words or key} [{unit}]"


def _words(quantity: str) -> str:
    """A quantity in words: its :data:`NAMES` entry, else the key's words."""
    if quantity in NAMES:
        return NAMES[quantity][0]
    over = re.fullmatch(r"faults_over_(.+)", quantity)
    if over:
        return f"joints with |fault| over {over.group(1)}"
    for prefix in ("layout_", "pairing_", "iri_agreement_"):
        if quantity.startswith(prefix) and quantity[len(prefix):] in NAMES:
            return f"{prefix[:-1].replace('_', ' ')} {NAMES[quantity[len(prefix):]][0]}"
    return " ".join(w.upper() if w in _ACRONYMS else ("J" if w == "j" else w)
                    for w in quantity.split("_") if w)


def number_format(key: str, values: Sequence[Any], system: str = "si") -> str:
    """The Excel number format of a numeric column: decimals its unit carries.

    Parameters
    ----------
    key : str
        Record key ``<quantity>_<unit>``; the unit sets the decimals (:data:`DECIMALS`).
    values : sequence
        The column's values; a column of whole numbers gets ``"0"``, and one whose
        largest magnitude would show fewer than two significant digits gets the
        decimals that show two (model outputs of 1e-5 m/km), scientific notation
        beyond :data:`MAX_DECIMALS`.
    system : {"si", "us"}
        The system the key is in.

    Returns
    -------
    str
        ``"0.00"`` (IRI in m/km), ``"0.0"`` (in/mi, mm), ``"0.000"`` (in), ``"0"``
        (counts). The cell keeps its full value; only the display is rounded. [-]

    Examples
    --------
    >>> number_format("iri_increase_m_per_km", [1.2e-5, 3.4e-5]), number_format("n_joints", [3])
    ('0.000000', '0')
    """
    nums = [float(v) for v in values if _is_number(v) and math.isfinite(float(v))]
    if nums and all(isinstance(v, int) for v in values if _is_number(v)):
        return "0"
    unit = _strip_unit(key, system)[1]
    decimals = DECIMALS.get(unit or "-", 3)
    big = max((abs(v) for v in nums), default=0.0)
    if big > 0.0:
        decimals = max(decimals, 1 - math.floor(math.log10(big)))
    if decimals > MAX_DECIMALS:
        return "0.00E+00"
    return "0" if decimals <= 0 else "0." + "0" * decimals


def _unknown_unit_note(key: str, keys: Sequence[str]) -> str | None:
    """For a numeric key whose unit is not in its name: the sibling key that holds it."""
    stem = key.rsplit("_", 1)[0] if "_" in key else key
    for cand in (f"{stem}_unit", f"{key}_unit"):
        if cand in keys:
            return cand
    return None


def _cell(value: Any) -> Any:
    """A JSON value as a cell value: numbers stay numbers, non-finite ones empty cells."""
    if value is None or isinstance(value, bool):
        return value
    if isinstance(value, int):
        return value if abs(value) <= EXCEL_MAX else str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return None
        if abs(value) > EXCEL_MAX:  # beyond what a cell holds: the number as text
            return repr(value)
        return value
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):  # numpy scalar
        return _cell(value.item())
    if isinstance(value, (list, tuple)):
        text = "; ".join("" if v is None else (f"{v:.6g}" if isinstance(v, float) else str(v))
                         for v in value)
    elif isinstance(value, Mapping):
        text = json.dumps(value, default=str)
    else:
        text = str(value)
    return _clean_text(text)


def _clean_text(text: str) -> str:
    from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE

    text = ILLEGAL_CHARACTERS_RE.sub("", text).replace("\r\n", "\n").replace("\r", "\n")
    if len(text) > MAX_CELL_CHARS:
        text = text[: MAX_CELL_CHARS - 1] + "…"
    return text


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _scalars(record: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The scalar items of a record; nested dicts flattened one level (``<dict>_<key>``)."""
    out: dict[str, Any] = {}
    for key, value in record.items():
        if key == "units":
            continue
        if isinstance(value, Mapping):
            if not prefix:
                out.update(_scalars(value, prefix=f"{key}_"))
            continue
        if isinstance(value, list) and (not value or isinstance(value[0], (dict, list))):
            continue
        out[prefix + key] = value
    return out


def _with_source(source: Any, rows: Iterable[Mapping[str, Any]],
                 **extra: Any) -> list[dict[str, Any]]:
    return [{"source": source, **extra, **dict(row)} for row in rows]


def _quality_tables(records: Sequence[Mapping[str, Any]]) -> dict[str, Table]:
    """Warnings and header-IRI checks of every file (:mod:`jointride.profiles.quality`)."""
    warnings: list[dict[str, Any]] = []
    header: list[dict[str, Any]] = []
    notes: list[dict[str, Any]] = []
    for rec in records:
        src = rec.get("source")
        warnings += _with_source(src, rec.get("warnings", []))
        header += _with_source(src, rec.get("header_iri", []))
        notes += [{"source": src, "note": n} for n in rec.get("notes", [])]
        if rec.get("resampled"):
            notes.append({"source": src, "note": rec["resampled"]})
    return {"warnings": Table(warnings, ["source", "code", "message", "channel", "count"]),
            "header IRI": Table(header, ["source", "keyword", "channel", "header_value"]),
            "file notes": Table(notes, ["source", "note"])}


def _units_of(records: Sequence[Mapping[str, Any]]) -> str:
    """The unit system of records: ``"us"`` when a key carries a US suffix."""
    for rec in records:
        for key in rec:
            if key.endswith(("_ft", "_in_per_mi")):
                return "us"
            if key.endswith(("_m", "_m_per_km")):
                return "si"
    return "si"


def _results(command: str, records: Sequence[Mapping[str, Any]],
             surveys: Sequence[Mapping[str, str]]) -> Table:
    from .collect import key_results

    units = _units_of(records)
    rows = []
    for i, rec in enumerate(records):
        rows += key_results(command, rec, units, surveys[i] if i < len(surveys) else None)
    return Table(rows, ["source", "channel"])


def iri_tables(records: Sequence[Mapping[str, Any]],
               surveys: Sequence[Mapping[str, str]] = ()) -> dict[str, Table]:
    """The tables of ``jointride iri`` records (the ``files`` of its ``--json`` output).

    Parameters
    ----------
    records : sequence of dict
        One :meth:`jointride.profiles.reports.RoughnessReport.to_dict` record per file, in
        the units of the run (keys ``_m``, ``_m_per_km`` or ``_ft``, ``_in_per_mi``).
    surveys : sequence of dict
        Title and survey date of each file (:func:`jointride.export.collect.survey_header`),
        in the order of ``records``; missing ones leave the cells empty.

    Returns
    -------
    dict of str to Table
        ``results`` (:func:`jointride.export.collect.key_results` of every file),
        ``files`` (one row per file: length, interval, MRI, HRI), ``channels`` (IRI per
        channel), ``segments``, ``localized roughness`` (one row per spot), ``PSI``,
        ``warnings``, ``header IRI`` and ``notes``; every row has a ``source`` column. [-]

    Examples
    --------
    >>> rec = {"source": "a.erd", "length_m": 100.0, "mri_m_per_km": 1.2,
    ...        "channels": {"L": {"channel": "L", "iri_m_per_km": 1.1}}}
    >>> iri_tables([rec])["channels"].rows
    [{'source': 'a.erd', 'channel': 'L', 'iri_m_per_km': 1.1}]
    """
    files, channels, segments, spots, psi = [], [], [], [], []
    for rec in records:
        src = rec.get("source")
        files.append({"source": src, **{k: v for k, v in _scalars(rec).items()
                                        if k != "source"},
                      "n_channels": len(rec.get("channels", {})),
                      "n_warnings": len(rec.get("warnings", []))})
        channels += _with_source(src, (_scalars(ch) for ch in rec.get("channels", {}).values()))
        segments += _with_source(src, rec.get("segments", []))
        for name, lr in rec.get("localized_roughness", {}).items():
            head = {k: v for k, v in lr.items() if k not in ("spots", "channel")}
            spots += _with_source(src, lr.get("spots", []), channel=name, **head)
        psi += _with_source(src, (_scalars(p) for p in rec.get("psi", {}).values()))
    tables = {"results": _results("iri", records, surveys),
              "files": Table(files), "channels": Table(channels),
              "segments": Table(segments, ["source", "channel", "segment", "start_m", "end_m",
                                           "iri_m_per_km"]),
              "localized roughness": Table(spots, ["source", "channel", "start_m", "end_m",
                                                   "peak_iri_m_per_km"]),
              "PSI": Table(psi, ["source", "channel", "sigma_j_m_per_s3", "psi"])}
    tables.update(_quality_tables(records))
    return tables


def faults_tables(records: Sequence[Mapping[str, Any]],
                  surveys: Sequence[Mapping[str, str]] = ()) -> dict[str, Table]:
    """The tables of ``jointride faults`` records (the ``files`` of its ``--json`` output).

    Parameters
    ----------
    records : sequence of dict
        One record per file as ``jointride faults --json`` prints it, in the units of
        the run.
    surveys : sequence of dict
        Title and survey date of each file, as for :func:`iri_tables`.

    Returns
    -------
    dict of str to Table
        ``results`` (:func:`jointride.export.collect.key_results`), ``files``,
        ``channels`` (joints, slab length, fault statistics per channel),
        ``joints`` (one row per joint: position, fault, flag, origin, skew offset),
        ``joint layouts`` (one row per part of the layout: pattern, period, ends),
        ``joint evidence``,
        ``joint model`` (the paper's reading, with ``--model``), ``sections``
        (with ``--section-length``; the IRI of each wheel path in its own column),
        ``warnings``, ``header IRI`` and ``notes``. [-]

    Examples
    --------
    >>> rec = {"source": "a.erd", "channels": {"L": {"channel": "L", "n_joints": 1,
    ...        "joints": [{"position_m": 4.5, "fault_mm": 2.0, "flag": "ok"}]}}}
    >>> faults_tables([rec])["joints"].rows
    [{'source': 'a.erd', 'channel': 'L', 'position_m': 4.5, 'fault_mm': 2.0, 'flag': 'ok'}]
    """
    files, channels, joints, evidence, model, sections = [], [], [], [], [], []
    layouts: list[dict[str, Any]] = []
    for rec in records:
        src = rec.get("source")
        per = rec.get("channels", {})
        files.append({"source": src, **{k: v for k, v in _scalars(rec).items()
                                        if k != "source"},
                      "n_channels": len(per), "n_warnings": len(rec.get("warnings", []))})
        for name, ch in per.items():
            row = {k: v for k, v in ch.items() if not isinstance(v, (dict, list))}
            channels.append({"source": src, "channel": name, **row})
            joints += _with_source(src, ch.get("joints", []), channel=name)
            if isinstance(ch.get("joint_evidence"), Mapping):
                evidence.append({"source": src, "channel": name,
                                 **_scalars(ch["joint_evidence"])})
            lay = ch.get("layout")
            if isinstance(lay, Mapping):  # one row per part of the layout along the profile
                for part in lay.get("sections") or [lay]:
                    layouts.append({"source": src, "channel": name,
                                    **{k: (", ".join(f"{v:.3f}" for v in val)
                                           if isinstance(val, list) else val)
                                       for k, val in part.items()
                                       if k != "sections" and not isinstance(val, dict)}})
            if isinstance(ch.get("model"), Mapping):
                model.append({"source": src, "channel": name,
                              **{k: v for k, v in _scalars(ch["model"]).items()
                                 if k != "channel"}})
        sec = rec.get("sections")
        if isinstance(sec, Mapping):
            head = {k: v for k, v in sec.items() if not isinstance(v, (dict, list))}
            for row in sec.get("sections", []):
                flat = {k: v for k, v in row.items() if k != "iri_by_channel"}
                for c in row.get("iri_by_channel", []):
                    for k, v in c.items():
                        if k != "channel":
                            flat[f"{c['channel']}_{k}"] = v
                sections.append({"source": src, **flat, **head})
    tables = {"results": _results("faults", records, surveys),
              "files": Table(files), "channels": Table(channels),
              "joints": Table(joints, ["source", "channel", "position_m", "fault_mm", "flag",
                                       "origin"]),
              "joint layouts": Table(layouts, ["source", "channel", "description"]),
              "joint evidence": Table(evidence), "joint model": Table(model)}
    if sections:
        tables["sections"] = Table(sections)
    tables.update(_quality_tables(records))
    return {k: t for k, t in tables.items() if t.rows or t.columns}


def compare_tables(doc: Mapping[str, Any]) -> dict[str, Table]:
    """The tables of ``jointride compare --json`` (one entry per channel compared).

    Parameters
    ----------
    doc : dict
        The whole JSON document of ``jointride compare`` (``{"channels": [...]}``).

    Returns
    -------
    dict of str to Table
        ``results`` (one row per run and channel: IRI and its 23 CFR 490.313 rating,
        distance scale error, the channel's repeatability and accuracy with pass/fail),
        ``channels`` (repeatability, accuracy, pass/fail, IRI agreement per channel),
        ``runs`` (IRI and distance scale of each run) and ``pairs`` (rating and lag of
        each compared pair; ``kind`` is ``repeatability`` or ``accuracy``). [-]

    Examples
    --------
    >>> doc = {"channels": [{"channel": "L", "runs": [{"name": "a", "iri_m_per_km": 1.0}],
    ...        "pairs": [], "against_reference": []}]}
    >>> compare_tables(doc)["runs"].rows
    [{'channel': 'L', 'name': 'a', 'iri_m_per_km': 1.0}]
    """
    from .collect import iri_class

    summary, runs, pairs, results = [], [], [], []
    for ch in doc.get("channels", []):
        name = ch.get("channel")
        summary.append(_scalars(ch))
        units = "us" if any(k.endswith("_in_per_mi") for r in ch.get("runs", [])
                            for k in r) else "si"
        iri_key = "iri_in_per_mi" if units == "us" else "iri_m_per_km"
        verdicts = {k: ch.get(k) for k in ("repeatability_correlation", "repeatability_pass",
                                           "accuracy_correlation", "accuracy_pass")}
        results += [{"channel": name, "run": r.get("name"), iri_key: r.get(iri_key),
                     "iri_rating": iri_class(r.get(iri_key), units),
                     "scale_error_percent": r.get("scale_error_percent"), **verdicts}
                    for r in ch.get("runs", [])]
        runs += [{"channel": name, **r} for r in ch.get("runs", [])]
        pairs += [{"channel": name, "kind": "repeatability", **p} for p in ch.get("pairs", [])]
        pairs += [{"channel": name, "kind": "accuracy", **p}
                  for p in ch.get("against_reference", [])]
    return {"results": Table(results), "channels": Table(summary), "runs": Table(runs),
            "pairs": Table(pairs, ["channel", "kind", "run_1", "run_2", "correlation"])}


def sweep_tables(doc: Mapping[str, Any]) -> dict[str, Table]:
    """The table of ``jointride sweep --json``: one row per swept value.

    Parameters
    ----------
    doc : dict
        The JSON document of ``jointride sweep`` (``{"rows": [...], "units": {...}}``).

    Returns
    -------
    dict of str to Table
        ``{"results": Table}``: the sweep table is the result. [-]
    """
    return {"results": Table([dict(r) for r in doc.get("rows", [])])}


def _sheet_name(name: str, used: set[str]) -> str:
    bad = '[]:*?/\\'
    base = "".join("_" if c in bad else c for c in name).strip("'")[:31] or "sheet"
    out, i = base, 1
    while out.lower() in used:
        i += 1
        tail = f" ({i})"
        out = base[: 31 - len(tail)] + tail
    used.add(out.lower())
    return out


def _write_rows(ws: Any, header: list[Any], rows: Iterable[Sequence[Any]],
                formats: Sequence[str | None] = ()) -> None:
    from openpyxl.styles import Font
    from openpyxl.utils import get_column_letter

    ws.append([_clean_text(str(h)) for h in header])
    for c in ws[1]:
        c.font = Font(bold=True)
    widths = [len(str(h)) for h in header]
    for row in rows:
        ws.append(list(row))
        r = ws.max_row
        for j, value in enumerate(row):
            if isinstance(value, str):
                cell = ws.cell(row=r, column=j + 1)
                cell.data_type = "s"  # text that looks like a formula stays text
                widths[j] = max(widths[j], min(len(value), 60))
            elif value is not None:
                fmt = formats[j] if j < len(formats) else None
                if fmt is not None and _is_number(value):
                    ws.cell(row=r, column=j + 1).number_format = fmt
                widths[j] = max(widths[j], 10)
    ws.freeze_panes = "A2"
    if header:
        ws.auto_filter.ref = f"A1:{get_column_letter(len(header))}{max(ws.max_row, 1)}"
    for j, w in enumerate(widths):
        ws.column_dimensions[get_column_letter(j + 1)].width = min(max(w, 8), 62) + 2


def _headers(keys: Sequence[str], numeric: Mapping[str, bool], system: str) -> list[str]:
    header = []
    for k in keys:
        label = column_header(k, system, numeric=numeric[k])
        if numeric[k] and label.endswith("[-]") and _strip_unit(k, system)[1] is None:
            sib = _unknown_unit_note(k, keys)
            if sib is not None:
                label = label[:-3] + f"[unit: see {column_header(sib, numeric=False)}]"
        header.append(label)
    return header


def _meaning(key: str, system: str) -> str:
    quantity = _strip_unit(key, system)[0]
    for q in (quantity, key):
        if q in NAMES:
            return NAMES[q][1]
    over = re.fullmatch(r"faults_over_(.+)", quantity)
    if over:
        return f"joints whose |fault| exceeds {over.group(1)} (23 CFR 490.313 bands)"
    return ""


def _system_text(system: str) -> str:
    return "US customary (ft, in, in/mi)" if system == "us" else "SI (m, mm, m/km)"


def build_workbook(
    tables: Mapping[str, Table],
    *,
    system: str = "si",
    summary: Sequence[tuple[str, Any, str]] = (),
    images: Sequence[tuple[str, bytes]] = (),
) -> Any:
    """An openpyxl Workbook: the tables (results first), the notes, the run, the plots.

    Parameters
    ----------
    tables : mapping of str to Table
        Sheet name -> rows (from :func:`iri_tables` etc.), in sheet order; the first is
        the first sheet (``results``).
    system : {"si", "us"}
        The unit system of the record keys (``--units``).
    summary : sequence of (str, value, str)
        Rows of the ``run`` sheet (what was run, by which version, when, on how many
        files; :func:`summary_rows`): item, value, unit (``""`` for none).
    images : sequence of (str, bytes)
        Caption and PNG data of each plot, placed one below the other on ``plots``.

    Returns
    -------
    openpyxl.Workbook
        Not yet saved (:func:`write_workbook` saves it atomically).  After the tables
        come ``notes`` (the conventions of the run, stated once -- the columns of
        :data:`CONVENTIONS` are taken out of the tables -- then every column's sheet,
        header, record key and meaning) and ``run``. [-]

    Raises
    ------
    InputError
        A table longer than a sheet holds (:data:`MAX_ROWS`).
    """
    from openpyxl import Workbook
    from openpyxl.drawing.image import Image

    wb = Workbook()
    wb.remove(wb.active)
    used: set[str] = set()
    conventions: dict[str, dict[str, None]] = {}
    columns: list[list[Any]] = []
    for name, table in tables.items():
        if len(table.rows) > MAX_ROWS:
            raise InputError(f"{name}: {len(table.rows)} rows, more than a worksheet holds "
                             f"({MAX_ROWS}); use --csv or --parquet for this table")
        keys = [k for k in table.keys() if k not in CONVENTIONS]
        for k in CONVENTIONS:
            for r in table.rows:
                if r.get(k) is not None:
                    conventions.setdefault(k, {})[str(r[k])] = None
        # numeric: holds a number, or holds nothing (an empty table, a column of nulls)
        # under a key whose name carries a unit
        numeric = {k: any(_is_number(r.get(k)) for r in table.rows)
                   or (all(r.get(k) is None for r in table.rows)
                       and _strip_unit(k, system)[1] is not None) for k in keys}
        header = _headers(keys, numeric, system)
        formats = [number_format(k, [r.get(k) for r in table.rows], system)
                   if numeric[k] else None for k in keys]
        sheet = wb.create_sheet(_sheet_name(name, used))
        _write_rows(sheet, header, ([_cell(r.get(k)) for k in keys] for r in table.rows),
                    formats)
        if not columns:  # the results: printed landscape, one page wide
            sheet.page_setup.orientation = "landscape"
            sheet.page_setup.fitToWidth, sheet.page_setup.fitToHeight = 1, 0
            sheet.sheet_properties.pageSetUpPr.fitToPage = True
            sheet.print_options.gridLines = True
        columns += [[sheet.title, h, k, _meaning(k, system)]
                    for h, k in zip(header, keys, strict=True)]
    notes = [["all sheets", "units", "", _system_text(system) + "; each column's unit is in "
              "its header, in brackets; numbers are shown rounded to the precision they "
              "carry, the cells hold the full values (as --json)"]]
    notes += [["all sheets", CONVENTIONS[k], k, "; ".join(v)] for k, v in conventions.items()]
    if any(k in ("iri_rating", "faulting_rating") for t in tables.values() for k in t.keys()):
        from .collect import rating_note

        notes.append(["all sheets", "ratings", "", rating_note(system) + ". The regulation "
                      "rates 0.1 mi sections (--section-length); the results sheet applies "
                      "the bands to each file's whole length"])
    ws = wb.create_sheet(_sheet_name("notes", used))
    _write_rows(ws, ["sheet", "column", "record key (--json)", "meaning"],
                ([_clean_text(str(c)) for c in row] for row in notes + columns))
    ws = wb.create_sheet(_sheet_name("run", used))
    _write_rows(ws, ["item", "value", "unit"],
                ([_clean_text(str(item)), _cell(value), _clean_text(str(unit))]
                 for item, value, unit in summary))
    if images:
        sheet = wb.create_sheet(_sheet_name("plots", used))
        row = 1
        for caption, png in images:
            sheet.cell(row=row, column=1, value=_clean_text(caption))
            img = Image(io.BytesIO(png))
            if img.width:
                scale = PLOT_WIDTH_PX / img.width
                img.width, img.height = PLOT_WIDTH_PX, int(round(img.height * scale))
            sheet.add_image(img, f"A{row + 1}")
            row += 2 + int(math.ceil(img.height / _ROW_PX))
    wb.active = 0
    return wb


def write_workbook(
    path: str | os.PathLike[str],
    tables: Mapping[str, Table],
    *,
    system: str = "si",
    summary: Sequence[tuple[str, Any, str]] = (),
    images: Sequence[tuple[str, bytes]] = (),
) -> None:
    """Write an Excel workbook atomically (temporary file, then renamed into place).

    Parameters
    ----------
    path : path-like
        Target ``.xlsx`` file; its directory must exist.
    tables, system, summary, images
        As for :func:`build_workbook`.

    Returns
    -------
    None

    Examples
    --------
    >>> import os, tempfile
    >>> from openpyxl import load_workbook
    >>> with tempfile.TemporaryDirectory() as d:
    ...     out = os.path.join(d, "r.xlsx")
    ...     write_workbook(out, {"segments": Table([{"iri_m_per_km": 1.25}])})
    ...     ws = load_workbook(out)["segments"]
    ...     print(ws["A1"].value, ws["A2"].value, ws.freeze_panes)
    IRI [m/km] 1.25 A2
    """
    from ..atomic import atomic_write

    wb = build_workbook(tables, system=system, summary=summary, images=images)
    with atomic_write(path, "wb") as handle:
        wb.save(handle)


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("jointride")
    except Exception:  # not installed (a source checkout)
        return "unknown"


def summary_rows(command: str, system: str, batch: Mapping[str, Any] | None = None,
                 extra: Sequence[tuple[str, Any, str]] = ()) -> list[tuple[str, Any, str]]:
    """The rows of a workbook's ``run`` sheet: what was run, by what, on how many files.

    Parameters
    ----------
    command : str
        The command (``"iri"``, ``"faults"`` ...).
    system : {"si", "us"}
        ``--units``.
    batch : dict, optional
        :meth:`jointride.batch.BatchResult.to_dict` of a many-file run: files processed,
        failed and why (the ``run`` sheet).
    extra : sequence of (str, value, str)
        More rows (item, value, unit).

    Returns
    -------
    list of (str, value, str)
        Item, value, unit. [-]

    Examples
    --------
    >>> summary_rows("iri", "si")[0]
    ('command', 'jointride iri', '')
    """
    from datetime import datetime, timezone

    rows: list[tuple[str, Any, str]] = [
        ("command", f"jointride {command}", ""),
        ("jointride version", _version(), ""),
        ("written (UTC)", datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M:%S"), ""),
        ("units", _system_text(system), ""),
        ("unit of each column", "in its header, in brackets", ""),
    ]
    if batch is not None:
        for key, label in (("n_files", "input files"), ("n_processed", "files processed"),
                           ("n_failed", "files failed"), ("n_skipped", "files skipped")):
            if key in batch:
                rows.append((label, batch[key], "count"))
        for f in batch.get("failures", []):
            rows.append(("failed: " + str(f.get("path", "")), f"{f.get('error_type', '')}: "
                         f"{f.get('error', '')}", ""))
        for f in batch.get("output_failures", []):
            rows.append(("output not written: " + str(f.get("output", "")),
                         str(f.get("error", "")), ""))
    rows.extend(extra)
    return rows


__all__ = ["CONVENTIONS", "DECIMALS", "MAX_ROWS", "NAMES", "PLOT_WIDTH_PX", "Table",
           "build_workbook", "column_header", "compare_tables", "faults_tables", "iri_tables",
           "number_format", "summary_rows", "sweep_tables", "write_workbook"]
