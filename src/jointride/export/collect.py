"""The records of a run gathered for a report, and the key results both reports lead with.

The command line and the web app both collect a run's ``--json`` records and its
plots here (:class:`WorkbookCollector`) and write them with
:func:`jointride.export.xlsx.write_workbook`.  :func:`key_results` is the one
table of what an engineer reads first -- per file and channel the length, IRI,
PSI, joints, mean fault and their ratings -- the first sheet of the workbook
and the first page of the PDF.  The ratings are those of 23 CFR 490.313(b)
(:mod:`jointride.profiles.sections`) applied to the whole file's IRI and mean
fault; the regulation rates 0.1 mi sections, which ``--section-length`` gives.

Examples
--------
>>> survey_header({"TITLE": "I-80 EB lane 1", "SURVDATE": "06/11/2024"})
{'title': 'I-80 EB lane 1', 'survey_date': '06/11/2024'}
>>> iri_class(1.2, "si"), iri_class(180.0, "us"), fault_class(2.0, "si")
('good', 'poor', 'good')
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from ..units import IN_PER_M, IN_PER_MI_PER_M_PER_KM, MM_PER_M, us_key

#: Files of a run whose plots are embedded in the workbook (each adds ~3 PNGs); beyond
#: this many input files the workbook holds the tables only (--plot DIR writes them all).
XLSX_PLOT_FILES = 20


def survey_header(metadata: Mapping[str, Any]) -> dict[str, str]:
    """The title and survey date a profile file's header holds.

    Parameters
    ----------
    metadata : dict
        :attr:`jointride.profile.Profile.metadata`: ERD ``TITLE`` and ``SURVDATE``
        (ProVAL ERD specification, header keywords); PPF/PRO ``head`` fields
        (highway, lane, ``survey_date`` or ``date``).

    Returns
    -------
    dict of str to str
        ``title`` and ``survey_date`` where the file has them (absent keys: not in the
        file); text as read, nothing parsed. [-]
    """
    out: dict[str, str] = {}
    title = metadata.get("TITLE")
    raw = metadata.get("head")
    head: Mapping[str, Any] = raw if isinstance(raw, Mapping) else {}
    if not title and head:
        title = " ".join(str(head[k]) for k in ("highway", "lane") if head.get(k))
    if title and str(title).strip():
        out["title"] = str(title).strip()
    date = metadata.get("SURVDATE") or head.get("survey_date") or head.get("date")
    if date and str(date).strip():
        out["survey_date"] = str(date).strip()
    return out


def _in_units(units: str, si_key: str) -> str:
    return us_key(si_key)[0] if units == "us" else si_key


def iri_class(iri: float | None, units: str) -> str:
    """Good / fair / poor of an IRI by 23 CFR 490.313(b)(1) (95 and 170 in/mi).

    Parameters
    ----------
    iri : float or None
        IRI (an MRI, or one wheel path's IRI). [m/km with ``units="si"``, in/mi with "us"]
    units : {"si", "us"}
        The unit of ``iri``.

    Returns
    -------
    str
        ``"good"``, ``"fair"``, ``"poor"``; ``""`` for a missing or non-finite value. [-]
    """
    from ..profiles.sections import iri_rating

    if iri is None or not math.isfinite(float(iri)):
        return ""
    return iri_rating(float(iri) * (IN_PER_MI_PER_M_PER_KM if units == "si" else 1.0))


def fault_class(mean_abs_fault: float | None, units: str) -> str:
    """Good / fair / poor of a mean |fault| by 23 CFR 490.313(b)(3) (0.10 and 0.15 in).

    The mean is first rounded to 0.01 in, the faulting metric of 490.311(b)(4)(iii)
    (:func:`jointride.profiles.sections.faulting_metric`).

    Parameters
    ----------
    mean_abs_fault : float or None
        Mean absolute joint fault. [mm with ``units="si"``, in with "us"]
    units : {"si", "us"}
        The unit of ``mean_abs_fault``.

    Returns
    -------
    str
        ``"good"``, ``"fair"``, ``"poor"``; ``""`` for a missing or non-finite value. [-]
    """
    from ..profiles.sections import faulting_metric, faulting_rating

    if mean_abs_fault is None or not math.isfinite(float(mean_abs_fault)):
        return ""
    inches = float(mean_abs_fault) * (IN_PER_M / MM_PER_M if units == "si" else 1.0)
    return faulting_rating(faulting_metric(inches))


def rating_note(units: str = "si") -> str:
    """The rating bands in words, in both unit systems, for the reports.

    Parameters
    ----------
    units : {"si", "us"}
        The system named first.

    Returns
    -------
    str
        IRI and faulting bands of 23 CFR 490.313(b)(1) and (b)(3). [-]

    Examples
    --------
    >>> rating_note("si")[:62]
    'IRI good below 1.50 m/km (95 in/mi), poor above 2.68 m/km (170'
    """
    from ..profiles.sections import (
        FAULT_GOOD_BELOW_IN,
        FAULT_POOR_ABOVE_IN,
        IRI_GOOD_BELOW_IN_PER_MI,
        IRI_POOR_ABOVE_IN_PER_MI,
    )

    def iri(v: float) -> str:
        si = f"{v / IN_PER_MI_PER_M_PER_KM:.2f} m/km"
        return f"{v:.0f} in/mi ({si})" if units == "us" else f"{si} ({v:.0f} in/mi)"

    def fault(v: float) -> str:
        si = f"{v / IN_PER_M * MM_PER_M:.2f} mm"
        return f"{v:.2f} in ({si})" if units == "us" else f"{si} ({v:.2f} in)"

    return (f"IRI good below {iri(IRI_GOOD_BELOW_IN_PER_MI)}, poor above "
            f"{iri(IRI_POOR_ABOVE_IN_PER_MI)} (23 CFR 490.313(b)(1)); faulting, the mean "
            f"|fault| to 0.01 in, good below {fault(FAULT_GOOD_BELOW_IN)}, poor above "
            f"{fault(FAULT_POOR_ABOVE_IN)} (490.313(b)(3)); fair between, limits included")


def _count_ratings(rows: Sequence[Mapping[str, Any]], key: str) -> str | None:
    got = [str(r.get(key) or "") for r in rows]
    if not any(got):
        return None
    return ", ".join(f"{got.count(c)} {c}" for c in ("good", "fair", "poor"))


def key_results(command: str, record: Mapping[str, Any], units: str = "si",
                survey: Mapping[str, str] | None = None) -> list[dict[str, Any]]:
    """The key results of one file: one row per channel and one for both wheel paths.

    Parameters
    ----------
    command : {"iri", "faults"}
        The command whose ``--json`` record ``record`` is.
    record : dict
        One file's record (``files`` entry of ``--json``), in ``units``.
    units : {"si", "us"}
        The record's unit system; the row keys carry it (``iri_m_per_km`` or
        ``iri_in_per_mi``).
    survey : dict, optional
        :func:`survey_header` of the file (title, survey date).

    Returns
    -------
    list of dict
        Keys ``source``, ``title``, ``survey_date``, ``channel``, ``length``, ``iri``
        (ASTM E1926; on the last row the MRI, mean of the wheel paths), ``iri_rating``,
        ``psi`` (Liu & Wang Eq. 10); for ``faults`` also ``n_joints``, ``slab_length``,
        ``mean_abs_fault``, ``faulting_rating`` (pooled over the wheel paths on the
        last row) and with ``--section-length`` the ``iri_sections`` and
        ``fault_sections`` counts of good / fair / poor sections. Units as the record. [-]

    Examples
    --------
    >>> rec = {"source": "a.erd", "length_m": 100.0, "mri_m_per_km": 1.6,
    ...        "wheel_paths": {"left": "L", "right": "R"},
    ...        "channels": {"L": {"iri_m_per_km": 1.4}, "R": {"iri_m_per_km": 1.8}}}
    >>> [(r["channel"], r["iri_m_per_km"], r["iri_rating"]) for r in key_results("iri", rec)]
    [('L', 1.4, 'good'), ('R', 1.8, 'fair'), ('MRI (L, R)', 1.6, 'fair')]
    """
    k = {q: _in_units(units, q) for q in ("length_m", "iri_m_per_km", "mri_m_per_km",
                                          "slab_length_m", "mean_abs_fault_mm")}
    base = {"source": record.get("source"), "title": (survey or {}).get("title"),
            "survey_date": (survey or {}).get("survey_date")}
    rows: list[dict[str, Any]] = []
    channels = record.get("channels", {})
    for name, ch in channels.items():
        row: dict[str, Any] = {**base, "channel": name}
        if command == "iri":
            iri, psi = ch.get(k["iri_m_per_km"]), record.get("psi", {}).get(name, {})
            row[k["length_m"]] = ch.get(k["length_m"], record.get(k["length_m"]))
            row[k["iri_m_per_km"]] = iri if ch.get("valid", True) else None
            row["iri_rating"] = iri_class(row[k["iri_m_per_km"]], units)
            row["psi"] = psi.get("psi") if psi.get("valid", True) else None
        else:
            model = ch.get("model") or {}
            iri = model.get(_in_units(units, "iri_measured_m_per_km"))
            row[k["length_m"]] = ch.get(k["length_m"])
            row[k["iri_m_per_km"]] = iri
            row["iri_rating"] = iri_class(iri, units)
            row["psi"] = model.get("psi_measured")
            row["n_joints"] = ch.get("n_joints")
            row[k["slab_length_m"]] = ch.get(k["slab_length_m"])
            row[k["mean_abs_fault_mm"]] = ch.get(k["mean_abs_fault_mm"])
            row["faulting_rating"] = fault_class(ch.get(k["mean_abs_fault_mm"]), units)
        rows.append(row)
    both = _both_paths(command, record, rows, units, k)
    if both is not None:
        rows.append({**base, **both})
    return rows


def _both_paths(command: str, record: Mapping[str, Any], rows: list[dict[str, Any]],
                units: str, k: Mapping[str, str]) -> dict[str, Any] | None:
    """The file's row over both wheel paths: MRI (Sayers 1989), pooled mean |fault|."""
    if command == "iri":
        wp = record.get("wheel_paths") or {}
        if not wp or record.get(k["mri_m_per_km"]) is None:
            return None
        mri = record[k["mri_m_per_km"]]
        return {"channel": f"MRI ({wp.get('left')}, {wp.get('right')})",
                k["length_m"]: record.get(k["length_m"]), k["iri_m_per_km"]: mri,
                "iri_rating": iri_class(mri, units)}
    if len(rows) != 2:
        return None
    iris = [r[k["iri_m_per_km"]] for r in rows]
    mri = sum(iris) / 2.0 if all(v is not None for v in iris) else None
    chans = record.get("channels", {})
    n = [(chans[r["channel"]].get("n_measured") or 0, r[k["mean_abs_fault_mm"]])
         for r in rows]
    total = sum(c for c, m in n if m is not None)
    pooled = sum(c * m for c, m in n if m is not None) / total if total else None
    out: dict[str, Any] = {
        "channel": f"MRI ({rows[0]['channel']}, {rows[1]['channel']})",
        k["length_m"]: rows[0][k["length_m"]], k["iri_m_per_km"]: mri,
        "iri_rating": iri_class(mri, units), "psi": None,
        "n_joints": None, k["slab_length_m"]: None, k["mean_abs_fault_mm"]: pooled,
        "faulting_rating": fault_class(pooled, units)}
    sec = record.get("sections")
    if isinstance(sec, Mapping):
        out["iri_sections"] = _count_ratings(sec.get("sections", []), "iri_rating")
        out["fault_sections"] = _count_ratings(sec.get("sections", []), "faulting_rating")
    return out



class WorkbookCollector:
    """The records and plots of a many-file run, gathered for one workbook.

    Parameters
    ----------
    command : {"iri", "faults"}
        Selects the table builder (:func:`jointride.export.xlsx.iri_tables` ...).
    units : {"si", "us"}
        ``--units`` of the run (the records are in it).
    """

    def __init__(self, command: str, units: str) -> None:
        self.command = command
        self.units = units
        self.records: list[dict[str, Any]] = []
        self.images: list[tuple[str, bytes]] = []
        self.surveys: list[dict[str, str]] = []
        self._plotted = 0

    def add(self, path: str, record: dict[str, Any] | None, pngs: dict[str, bytes],
            survey: Mapping[str, str] | None = None) -> None:
        """Keep one file's JSON record, its header's title and date, and its plots.

        Parameters
        ----------
        path : str
            The input file.
        record : dict or None
            Its JSON record (as ``--json`` prints it).
        pngs : dict of str to bytes
            Plots (PNG data) by name.
        survey : dict, optional
            :func:`survey_header` of the file.

        Returns
        -------
        None
        """
        if record is not None:
            from ..units import json_ready

            self.records.append(json_ready(record))
            self.surveys.append(dict(survey or {}))
        if pngs and self._plotted < XLSX_PLOT_FILES:  # bounded, also with --plot DIR
            self._plotted += 1
            self.images += [(f"{path}: {name}", data) for name, data in pngs.items()]

    def write(self, target: str, batch: dict[str, Any]) -> None:
        """Write the workbook of everything collected (atomically).

        Parameters
        ----------
        target : str
            The ``.xlsx`` file.
        batch : dict
            :meth:`jointride.batch.BatchResult.to_dict` of the run (summary sheet).

        Returns
        -------
        None
        """
        from ..export.xlsx import faults_tables, iri_tables, summary_rows, write_workbook

        build = iri_tables if self.command == "iri" else faults_tables
        extra = []
        if batch.get("n_files", 0) > XLSX_PLOT_FILES:
            extra.append(("plots", f"embedded for at most {XLSX_PLOT_FILES} input files "
                          "(all of them as PNG files: --plot DIR)", ""))
        write_workbook(target, build(self.records, self.surveys), system=self.units,
                       summary=summary_rows(self.command, self.units, batch, extra),
                       images=self.images)



__all__ = ["XLSX_PLOT_FILES", "WorkbookCollector", "fault_class", "iri_class", "key_results",
           "rating_note", "survey_header"]
