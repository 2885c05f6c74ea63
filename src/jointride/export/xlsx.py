"""Excel workbooks of command results: a summary sheet, one sheet per table, the plots.

The tables are read from the JSON records the commands print with ``--json``
(:func:`iri_tables`, :func:`faults_tables`, :func:`compare_tables`,
:func:`sweep_tables`), so a workbook holds the same numbers as the JSON
output.  :func:`write_workbook` writes them with openpyxl: one header row
whose labels carry the unit of each numeric column, read from the record key
(``iri_m_per_km`` -> ``IRI [m/km]``, ``fault_in`` -> ``fault [in]`` with
``--units us``; :func:`jointride.units.key_unit`), numbers as numeric cells
(a NaN or missing value is an empty cell), the header row frozen, an
autofilter over each table, and the plots embedded as PNG images on a
``Plots`` sheet.  Text that starts like a formula (``=``) is stored as text.

Examples
--------
>>> column_header("mean_abs_fault_mm"), column_header("n_joints"), column_header("psi")
('mean abs fault [mm]', 'joints [count]', 'PSI [0-5 scale]')
>>> tables = sweep_tables({"rows": [{"fault_mm": 2.0, "psi": 3.5}]})
>>> list(tables), tables["sweep"].rows
(['sweep'], [{'fault_mm': 2.0, 'psi': 3.5}])
"""

from __future__ import annotations

import io
import json
import math
import os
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
    words = " ".join(w.upper() if w in _ACRONYMS else ("J" if w == "j" else w)
                     for w in quantity.split("_") if w)
    if not numeric:
        return words or key
    if unit is None:
        unit = "-"
    return f"{words or key} [{unit}]"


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
            "notes": Table(notes, ["source", "note"])}


def iri_tables(records: Sequence[Mapping[str, Any]]) -> dict[str, Table]:
    """The tables of ``jointride iri`` records (the ``files`` of its ``--json`` output).

    Parameters
    ----------
    records : sequence of dict
        One :meth:`jointride.profiles.reports.RoughnessReport.to_dict` record per file, in
        the units of the run (keys ``_m``, ``_m_per_km`` or ``_ft``, ``_in_per_mi``).

    Returns
    -------
    dict of str to Table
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
    tables = {"files": Table(files), "channels": Table(channels),
              "segments": Table(segments, ["source", "channel", "segment", "start_m", "end_m",
                                           "iri_m_per_km"]),
              "localized roughness": Table(spots, ["source", "channel", "start_m", "end_m",
                                                   "peak_iri_m_per_km"]),
              "PSI": Table(psi, ["source", "channel", "sigma_j_m_per_s3", "psi"])}
    tables.update(_quality_tables(records))
    return tables


def faults_tables(records: Sequence[Mapping[str, Any]]) -> dict[str, Table]:
    """The tables of ``jointride faults`` records (the ``files`` of its ``--json`` output).

    Parameters
    ----------
    records : sequence of dict
        One record per file as ``jointride faults --json`` prints it, in the units of
        the run.

    Returns
    -------
    dict of str to Table
        ``files``, ``channels`` (joints, slab length, fault statistics per channel),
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
    tables = {"files": Table(files), "channels": Table(channels),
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
    summary, runs, pairs = [], [], []
    for ch in doc.get("channels", []):
        name = ch.get("channel")
        summary.append(_scalars(ch))
        runs += [{"channel": name, **r} for r in ch.get("runs", [])]
        pairs += [{"channel": name, "kind": "repeatability", **p} for p in ch.get("pairs", [])]
        pairs += [{"channel": name, "kind": "accuracy", **p}
                  for p in ch.get("against_reference", [])]
    return {"channels": Table(summary), "runs": Table(runs),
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
        ``{"sweep": Table}``. [-]
    """
    return {"sweep": Table([dict(r) for r in doc.get("rows", [])])}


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


def _write_rows(ws: Any, header: list[Any], rows: Iterable[Sequence[Any]]) -> None:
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
                widths[j] = max(widths[j], 12)
    ws.freeze_panes = "A2"
    if header:
        ws.auto_filter.ref = f"A1:{get_column_letter(len(header))}{max(ws.max_row, 1)}"
    for j, w in enumerate(widths):
        ws.column_dimensions[get_column_letter(j + 1)].width = min(max(w, 8), 62) + 2


def build_workbook(
    tables: Mapping[str, Table],
    *,
    system: str = "si",
    summary: Sequence[tuple[str, Any, str]] = (),
    images: Sequence[tuple[str, bytes]] = (),
) -> Any:
    """An openpyxl Workbook: the summary sheet, one sheet per table, the plots.

    Parameters
    ----------
    tables : mapping of str to Table
        Sheet name -> rows (from :func:`iri_tables` etc.), in sheet order.
    system : {"si", "us"}
        The unit system of the record keys (``--units``).
    summary : sequence of (str, value, str)
        Rows of the ``summary`` sheet: item, value, unit (``""`` for none).
    images : sequence of (str, bytes)
        Caption and PNG data of each plot, placed one below the other on ``Plots``.

    Returns
    -------
    openpyxl.Workbook
        Not yet saved (:func:`write_workbook` saves it atomically). [-]

    Raises
    ------
    InputError
        A table longer than a sheet holds (:data:`MAX_ROWS`).
    """
    from openpyxl import Workbook
    from openpyxl.drawing.image import Image

    wb = Workbook()
    ws = wb.active
    ws.title = "summary"
    used = {"summary"}
    _write_rows(ws, ["item", "value", "unit"],
                ([_clean_text(str(item)), _cell(value), _clean_text(str(unit))]
                 for item, value, unit in summary))
    for name, table in tables.items():
        if len(table.rows) > MAX_ROWS:
            raise InputError(f"{name}: {len(table.rows)} rows, more than a worksheet holds "
                             f"({MAX_ROWS}); use --csv or --parquet for this table")
        keys = table.keys()
        # numeric: holds a number, or holds nothing (an empty table, a column of nulls)
        # under a key whose name carries a unit
        numeric = {k: any(_is_number(r.get(k)) for r in table.rows)
                   or (all(r.get(k) is None for r in table.rows)
                       and _strip_unit(k, system)[1] is not None) for k in keys}
        header = []
        for k in keys:
            label = column_header(k, system, numeric=numeric[k])
            if numeric[k] and label.endswith("[-]") and _strip_unit(k, system)[1] is None:
                sib = _unknown_unit_note(k, keys)
                if sib is not None:
                    label = label[:-3] + f"[unit: see {column_header(sib, numeric=False)}]"
            header.append(label)
        sheet = wb.create_sheet(_sheet_name(name, used))
        _write_rows(sheet, header, ([_cell(r.get(k)) for k in keys] for r in table.rows))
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
    """The rows of a workbook's ``summary`` sheet: what was run, by what, on how many files.

    Parameters
    ----------
    command : str
        The command (``"iri"``, ``"faults"`` ...).
    system : {"si", "us"}
        ``--units``.
    batch : dict, optional
        :meth:`jointride.batch.BatchResult.to_dict` of a many-file run: files processed,
        failed and why.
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
        ("units", "US customary (ft, in, in/mi)" if system == "us" else "SI (m, mm, m/km)",
         ""),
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


__all__ = ["MAX_ROWS", "PLOT_WIDTH_PX", "Table", "build_workbook", "column_header",
           "compare_tables", "faults_tables", "iri_tables", "summary_rows", "sweep_tables",
           "write_workbook"]
