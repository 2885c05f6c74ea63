"""One-file PDF reports (matplotlib ``PdfPages``): summary, plots, warnings; long profiles paged.

:func:`iri_pdf` (``jointride iri --pdf``): a summary table (length, IRI per
channel, MRI, HRI, PSI, localized roughness), an overview page (profile,
fixed-interval IRI, continuous IRI with the localized-roughness spots), then,
for a profile longer than one page length (:data:`PAGE_LENGTH`: 1 mi with
``--units us``, 1.6 km in SI), one page per mile (per 1.6 km) with the same
three panels, and the warnings and notes.  :func:`faults_pdf` (``jointride
faults --pdf``): summary (joints, slab length, fault statistics, the joint
model's reading), overview and per-mile pages of the profile with its joints
and the fault at each joint, the section table (``--section-length``) and the
warnings.  :func:`compare_pdf` and :func:`sweep_pdf` report ``compare`` and
``sweep``.

Lines are drawn from a min/max envelope of at most :data:`ENVELOPE_BUCKETS`
buckets per panel (:func:`envelope`): every peak stays visible and a 10-mile
profile at 25 mm does not put 640,000 points on each page.

Examples
--------
>>> import numpy as np
>>> page_windows(0.0, 5000.0, "si")[:2]
[(0.0, 1600.0), (1600.0, 3200.0)]
>>> xe, ye = envelope(np.arange(10.0), np.arange(10.0)[:, None], 2)
>>> xe.tolist(), ye[:, 0].tolist()
([0.0, 0.0, 5.0, 5.0], [0.0, 4.0, 5.0, 9.0])
"""

from __future__ import annotations

import io
import math
import textwrap
from collections.abc import Mapping, Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..units import MI, MM_PER_M, key_unit, to_us, us_key

#: Page size of the reports: US letter, landscape. [in]
PAGE_SIZE = (11.0, 8.5)

#: Distance each detail page covers: 1 mi with ``units="us"``, 1.6 km in SI. [m]
PAGE_LENGTH = {"us": MI, "si": 1600.0}

#: Buckets of the min/max envelope drawn per panel (2 points each).
ENVELOPE_BUCKETS = 2000

#: Text lines per page of the warnings and notes.
LINES_PER_PAGE = 44

#: Rows per page of a table page.
ROWS_PER_PAGE = 28

#: Characters of 8 pt text across the page's width, less the cells' padding (table cells
#: wrap at their share of it).
LINE_CHARS = 140


def page_windows(start: float, end: float, units: str = "si") -> list[tuple[float, float]]:
    """The distance range of each detail page: consecutive :data:`PAGE_LENGTH` windows.

    Parameters
    ----------
    start, end : float
        The profile's first and last distance. [m]
    units : {"si", "us"}
        1 mi pages (``"us"``) or 1.6 km pages (``"si"``).

    Returns
    -------
    list of (float, float)
        ``[(start, start + L), ...]`` up to ``end`` (the last window may be shorter);
        empty when the profile fits one page (no detail pages needed). [m]
    """
    if units not in PAGE_LENGTH:
        raise InputError(f"units={units!r}: expected 'si' or 'us'")
    if not (math.isfinite(start) and math.isfinite(end)) or end < start:
        raise InputError(f"profile extent {start!r} to {end!r} m: expected finite, end >= start")
    step = PAGE_LENGTH[units]
    if end - start <= step * (1 + 1e-9):
        return []
    n = int(math.ceil((end - start) / step - 1e-9))
    return [(start + i * step, min(start + (i + 1) * step, end)) for i in range(n)]


def envelope(x: ArrayLike, y: ArrayLike, buckets: int = ENVELOPE_BUCKETS
             ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Min/max envelope of samples in equal-count buckets: what a line plot of them shows.

    Parameters
    ----------
    x : array_like (n,)
        Distances, increasing. [m]
    y : array_like (n,) or (n, k)
        Values (NaN = gap; a bucket of NaN only stays a gap). [any unit]
    buckets : int
        Buckets; with ``n <= 2 * buckets`` the samples are returned as they are.

    Returns
    -------
    (ndarray, ndarray)
        ``x`` of each bucket's first sample twice, and the bucket's minimum then maximum
        per column (shape ``(2 * buckets, k)``). [same units]
    """
    xa = np.asarray(x, dtype=float)
    ya = np.asarray(y, dtype=float)
    if ya.ndim == 1:
        ya = ya[:, None]
    if ya.shape[0] != xa.shape[0]:
        raise InputError(f"y: {ya.shape[0]} samples, expected {xa.shape[0]} to match x")
    n = xa.shape[0]
    if buckets < 1:
        raise InputError(f"buckets={buckets!r}: expected at least 1")
    if n <= 2 * buckets:
        return xa, ya
    edges = np.linspace(0, n, buckets + 1).astype(int)[:-1]
    with np.errstate(invalid="ignore"):
        lo = np.fmin.reduceat(ya, edges, axis=0)
        hi = np.fmax.reduceat(ya, edges, axis=0)
    xe = np.repeat(xa[edges], 2)
    ye = np.empty((2 * buckets, ya.shape[1]))
    ye[0::2], ye[1::2] = lo, hi
    return xe, ye


def _window(x: NDArray[np.float64], a: float, b: float) -> slice:
    i = int(np.searchsorted(x, a, side="left"))
    j = int(np.searchsorted(x, b, side="right"))
    return slice(max(i - 1, 0), min(j + 1, x.size))


def _page(title: str, footer: str, nrows: int = 1) -> tuple[Any, list[Any]]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=PAGE_SIZE, layout="constrained")
    fig.suptitle(title, fontsize=12, x=0.01, ha="left")
    fig.text(0.99, 0.995, footer, ha="right", va="top", fontsize=7, color="0.4")
    axes = list(np.atleast_1d(fig.subplots(nrows, 1, squeeze=False)[:, 0]))
    return fig, axes


def _fmt(value: Any, unit: str = "", digits: int = 3) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return f"{value:d}" + (f" {unit}" if unit and unit != "count" else "")
    if isinstance(value, (float, np.floating)):
        return f"{value:.{digits}f}" + (f" {unit}" if unit else "")
    return str(value)


def _kv(record: Mapping[str, Any], si_key: str, units: str, digits: int = 3) -> str:
    """A record value by its SI key, formatted with the unit of the run's key."""
    key = us_key(si_key)[0] if units == "us" else si_key
    return _fmt(record.get(key), key_unit(key, units) or "", digits)


def _table_page(pdf: Any, title: str, footer: str, header: Sequence[str],
                rows: Sequence[Sequence[str]], note: str = "") -> int:
    """Pages of a text table (``ROWS_PER_PAGE`` rows each); returns the pages written."""
    chunks = [rows[i:i + ROWS_PER_PAGE] for i in range(0, len(rows), ROWS_PER_PAGE)] or [[]]
    for k, chunk in enumerate(chunks):
        fig, (ax,) = _page(title + (f" ({k + 1}/{len(chunks)})" if len(chunks) > 1 else ""),
                           footer)
        ax.axis("off")
        if chunk:
            n = len(header)
            widths = [0.38, 0.62] if n == 2 else [1.0 / n] * n
            chars = [max(8, int(LINE_CHARS * w * (8 if n <= 6 else 7) / 8)) for w in widths]
            text = [["\n".join(textwrap.wrap(str(v), chars[j])[:3]) for j, v in enumerate(r)]
                    for r in chunk]
            tab = ax.table(cellText=text, colLabels=list(header), colWidths=widths,
                           loc="upper left", cellLoc="left", colLoc="left")
            tab.auto_set_font_size(False)
            tab.set_fontsize(8 if len(header) <= 6 else 7)
            tab.scale(1.0, 1.25)
            cells = tab.get_celld()
            for (r, _), cell in cells.items():
                if r == 0:
                    cell.set_text_props(fontweight="bold")
                    cell.set_facecolor("0.9")
                else:  # a row as high as its most wrapped cell
                    lines = max(t.count("\n") + 1 for t in text[r - 1])
                    cell.set_height(cell.get_height() * lines)
        else:
            ax.text(0.0, 1.0, "(none)", va="top", transform=ax.transAxes)
        if note:
            ax.text(0.0, 0.0, note, va="bottom", fontsize=7, transform=ax.transAxes,
                    wrap=True)
        pdf.savefig(fig)
    return len(chunks)


def _text_pages(pdf: Any, title: str, footer: str, lines: Sequence[str]) -> int:
    wrapped: list[str] = []
    for line in lines or ["None."]:
        wrapped += textwrap.wrap(line, 150, subsequent_indent="    ") or [""]
    chunks = [wrapped[i:i + LINES_PER_PAGE] for i in range(0, len(wrapped), LINES_PER_PAGE)]
    for k, chunk in enumerate(chunks):
        fig, (ax,) = _page(title + (f" ({k + 1}/{len(chunks)})" if len(chunks) > 1 else ""),
                           footer)
        ax.axis("off")
        ax.text(0.0, 1.0, "\n".join(chunk), va="top", ha="left", fontsize=8,
                family="monospace", transform=ax.transAxes)
        pdf.savefig(fig)
    return len(chunks)


def _pdf_bytes(title: str, build: Any) -> bytes:
    from matplotlib.backends.backend_pdf import PdfPages

    buf = io.BytesIO()
    with PdfPages(buf, metadata={"Title": title, "Creator": "jointride"}) as pdf:
        build(pdf)
    return buf.getvalue()


def _scale_us(units: str) -> tuple[float, str]:
    """The distance factor and unit of ``units`` (:func:`jointride.plotting.measured._scales`)."""
    from ..plotting.measured import _scales

    f, unit, *_ = _scales(units)
    return f, unit


def _quality_lines(record: Mapping[str, Any]) -> list[str]:
    lines = [f"warning [{w.get('code', '')}{'/' + w['channel'] if w.get('channel') else ''}]: "
             f"{w.get('message', '')}" for w in record.get("warnings", [])]
    lines += [f"note: {n}" for n in record.get("notes", [])]
    if record.get("resampled"):
        lines.append(f"note: {record['resampled']}")
    for h in record.get("header_iri", []):
        if "agrees" in h:
            lines.append(f"header {h.get('keyword')} ({h.get('channel')}): "
                         f"{'agrees' if h['agrees'] else 'DOES NOT agree'} with the computed "
                         "IRI")
    return lines


# --------------------------------------------------------------------------- iri


def _iri_panels(axes: Sequence[Any], profile: Any, report: Any, names: list[str],
                units: str, threshold: float | None, window: tuple[float, float] | None
                ) -> None:
    from ..plotting.measured import plot_continuous, plot_profile, plot_segments

    x = np.asarray(profile.distance, dtype=float)
    sl = slice(None) if window is None else _window(x, *window)
    y = profile.elevation[sl][:, [profile.channels.index(n) for n in names]]
    xe, ye = envelope(x[sl], y)
    plot_profile(xe, ye, labels=names, ax=axes[0], units=units)
    segs = [s for k, s in report.segments.items() if k != "HRI"]
    if segs:
        plot_segments(segs, threshold=threshold, ax=axes[1], units=units)
    conts = []
    for c in report.continuous.values():
        d = np.asarray(c.distance, dtype=float)
        cs = slice(None) if window is None else _window(d, *window)
        de, ie = envelope(d[cs], np.asarray(c.iri, dtype=float)[cs])
        conts.append(SimpleNamespace(distance=de, iri=ie[:, 0], channel=c.channel,
                                     window=c.window))
    spots = None
    if report.spots:
        spots = []
        for sp in report.spots.values():
            a, b = np.asarray(sp.start, dtype=float), np.asarray(sp.end, dtype=float)
            keep = np.ones(a.shape, bool) if window is None else (b >= window[0]) & (
                a <= window[1])
            spots.append(SimpleNamespace(start=a[keep], end=b[keep]))
    if conts:
        plot_continuous(conts, threshold=threshold, spots=spots, ax=axes[2], units=units)
    else:
        axes[2].axis("off")
    if window is not None:
        f, _ = _scale_us(units)
        for ax in axes:
            ax.set_xlim(window[0] * f, window[1] * f)


def iri_summary(record: Mapping[str, Any], units: str = "si") -> list[tuple[str, str]]:
    """The summary table of an IRI report: item and value with its unit, as text.

    Parameters
    ----------
    record : dict
        :meth:`jointride.profiles.reports.RoughnessReport.to_dict` in ``units``
        (the ``--json`` record of one file).
    units : {"si", "us"}
        The record's unit system.

    Returns
    -------
    list of (str, str)
        Rows: file, length, interval, IRI per channel, MRI, HRI, PSI, localized
        roughness, warnings. [-]

    Examples
    --------
    >>> iri_summary({"source": "a.erd", "length_m": 500.0, "mri_m_per_km": 1.456})[1:3]
    [('length', '500.000 m'), ('sample interval', 'n/a')]
    """
    rows = [("file", str(record.get("source", ""))),
            ("length", _kv(record, "length_m", units)),
            ("sample interval", _kv(record, "spacing_m", units, 4)),
            ("segment length", _kv(record, "segment_length_m", units))]
    for name, ch in record.get("channels", {}).items():
        text = _kv(ch, "iri_m_per_km", units)
        if not ch.get("valid", True):
            text += f" (invalid: {ch.get('reason', '')})"
        elif ch.get("coverage_fraction") is not None and ch["coverage_fraction"] < 1.0:
            text += f" (valid on {ch['coverage_fraction']:.1%} of the length)"
        rows.append((f"IRI {name} (ASTM E1926)", text))
    if "wheel_paths" in record and record["wheel_paths"]:
        wp = record["wheel_paths"]
        rows.append((f"MRI ({wp.get('left')}, {wp.get('right')})",
                     _kv(record, "mri_m_per_km", units)))
        rows.append(("HRI", _kv(record, "hri_m_per_km", units)))
    for name, p in record.get("psi", {}).items():
        if p.get("valid", True):
            rows.append((f"PSI {name} (Liu-Wang Eq. 10, from jerk)",
                         f"{_fmt(p.get('psi'), '', 2)} (0-5 scale; sigma_J "
                         f"{_kv(p, 'sigma_j_m_per_s3', units, 3)})"))
        else:
            rows.append((f"PSI {name}", f"n/a ({p.get('reason', '')})"))
    for name, lr in record.get("localized_roughness", {}).items():
        rows.append((f"localized roughness {name} (> {_kv(lr, 'threshold_m_per_km', units, 3)}"
                     f", window {_kv(lr, 'window_m', units, 2)})",
                     f"{len(lr.get('spots', []))} spot(s), "
                     f"{_kv(lr, 'total_length_m', units, 2)}"))
    rows.append(("warnings", str(len(record.get("warnings", [])))))
    return rows


def iri_pdf(profile: Any, report: Any, *, units: str = "si",
            threshold: float | None = None) -> bytes:
    """The PDF report of one profile's roughness (``jointride iri --pdf``).

    Parameters
    ----------
    profile : Profile
        The profile as read (distances and elevations [m]).
    report : RoughnessReport
        :func:`jointride.profiles.reports.roughness_report` of it.
    units : {"si", "us"}
        Units of the text and axes; also the detail page length (:data:`PAGE_LENGTH`).
    threshold : float, optional
        Localized-roughness threshold drawn on the IRI plots. [m/km]

    Returns
    -------
    bytes
        The PDF file: summary, overview, one page per mile (1.6 km) when longer,
        warnings and notes. [-]
    """
    record = report.to_dict(units=units)
    names = list(report.channels)
    src = str(record.get("source") or "profile")
    x = np.asarray(profile.distance, dtype=float)
    windows = page_windows(float(x[0]), float(x[-1]), units) if x.size else []
    f, lu = _scale_us(units)

    def build(pdf: Any) -> None:
        footer = f"jointride iri: {src}"
        _table_page(pdf, f"Roughness report: {src}", footer, ["item", "value"],
                    iri_summary(record, units),
                    note="IRI: ASTM E1926 quarter car (Golden Car) at 80 km/h; MRI = mean of "
                    "the wheel paths, HRI = IRI of their average (Sayers 1989); PSI from "
                    "sprung-mass jerk (Liu & Wang Eqs. 8, 10).")
        fig, axes = _page(f"Overview: {src}", footer, 3)
        _iri_panels(axes, profile, report, names, units, threshold, None)
        pdf.savefig(fig)
        for i, (a, b) in enumerate(windows):
            fig, axes = _page(f"{src}: {a * f:.0f} to {b * f:.0f} {lu} (page {i + 1} of "
                              f"{len(windows)})", footer, 3)
            _iri_panels(axes, profile, report, names, units, threshold, (a, b))
            pdf.savefig(fig)
        _text_pages(pdf, f"Warnings and notes: {src}", footer, _quality_lines(record))

    return _pdf_bytes(f"Roughness report {src}", build)


# --------------------------------------------------------------------------- faults


def _joint_series(record: Mapping[str, Any]) -> dict[str, tuple[NDArray[np.float64],
                                                                 NDArray[np.float64]]]:
    """Channel -> (joint positions [m], faults [m]) from an SI faults record."""
    out = {}
    for name, ch in record.get("channels", {}).items():
        joints = ch.get("joints") or []
        pos = np.array([j.get("position_m", np.nan) for j in joints], dtype=float)
        val = np.array([np.nan if j.get("fault_mm") is None else j["fault_mm"]
                        for j in joints], dtype=float) / MM_PER_M
        out[name] = (pos, val)
    return out


def faults_summary(record: Mapping[str, Any], units: str = "si") -> list[tuple[str, str]]:
    """The summary table of a fault survey: item and value with its unit, as text.

    Parameters
    ----------
    record : dict
        One file's record of ``jointride faults --json`` in ``units``.
    units : {"si", "us"}
        The record's unit system.

    Returns
    -------
    list of (str, str)
        Rows per channel: joints, slab length, mean and P90 |fault|, counts over
        the thresholds, the joint model's IRI and PSI. [-]

    Examples
    --------
    >>> ch = {"n_joints": 3, "n_measured": 3, "mean_abs_fault_mm": 2.0}
    >>> faults_summary({"source": "a", "channels": {"L": ch}})[1:3]
    [('L: joints (measured)', '3 (3)'), ('L: slab length', 'n/a')]
    """
    rows = [("file", str(record.get("source", "")))]
    for name, d in record.get("channels", {}).items():
        if "error" in d:
            rows.append((f"{name}", f"not surveyed: {d['error']}"))
            continue
        rows.append((f"{name}: joints (measured)",
                     f"{d.get('n_joints', 'n/a')} ({d.get('n_measured', 'n/a')})"))
        if any(k in d for k in ("n_predicted", "n_paired", "n_crack")):
            rows.append((f"{name}: detected / from the other wheel path / predicted / cracks",
                         f"{d.get('n_detected', 0)} / {d.get('n_paired', 0)} / "
                         f"{d.get('n_predicted', 0)} / {d.get('n_crack', 0)}"))
        lay = d.get("layout") or {}
        parts = lay.get("sections") or ([lay] if lay.get("description") else [])
        if parts:
            rows.append((f"{name}: joint layout", "; ".join(
                str(s.get("description", "")) for s in parts)))
        rows.append((f"{name}: slab length", _kv(d, "slab_length_m", units, 2)
                     + (f" ({d['slab_length_source']})" if d.get("slab_length_source") and
                        d.get("slab_length_m", d.get("slab_length_ft")) is not None else "")))
        digits = 3 if units == "us" else 2
        rows.append((f"{name}: mean |fault|, P90 |fault|",
                     f"{_kv(d, 'mean_abs_fault_mm', units, digits)}, "
                     f"{_kv(d, 'p90_abs_fault_mm', units, digits)}"))
        over = [(k, v) for k, v in d.items() if k.startswith("n_faults_over_")]
        if over:
            rows.append((f"{name}: joints with |fault| over",
                         ", ".join(f"{k[len('n_faults_over_'):]}: {v}" for k, v in over)))
        m = d.get("model") or {}
        if m.get("iri_measured_m_per_km", m.get("iri_measured_in_per_mi")) is not None:
            rows.append((f"{name}: IRI measured / explained by faults (model)",
                         f"{_kv(m, 'iri_measured_m_per_km', units, 2)} / "
                         f"{_kv(m, 'iri_joints_m_per_km', units, 2)}"))
            rows.append((f"{name}: after smoothing the joints: IRI, PSI",
                         f"{_kv(m, 'iri_smoothed_direct_m_per_km', units, 2)}, "
                         f"{_fmt(m.get('psi_measured'), '', 2)} -> "
                         f"{_fmt(m.get('psi_smoothed_direct'), '', 2)}"))
    rows.append(("warnings", str(len(record.get("warnings", [])))))
    return rows


def _section_rows(sec: Mapping[str, Any], units: str) -> tuple[list[str], list[list[str]]]:
    us = units == "us"
    lk, fk, ik = ("_ft", "_in", "_in_per_mi") if us else ("_m", "_mm", "_m_per_km")
    lu, fu, iu = ("ft", "in", "in/mi") if us else ("m", "mm", "m/km")
    d = 3 if us else 2
    header = [f"from [{lu}]", f"to [{lu}]", "joints [count]", f"mean |fault| [{fu}]",
              f"faulting metric [{fu}]", "faulting rating", f"MRI [{iu}]", "IRI rating"]
    rows = []
    for r in sec.get("sections", []):
        rows.append([_fmt(r.get("start" + lk), "", 1), _fmt(r.get("end" + lk), "", 1),
                     _fmt(r.get("n_joints")), _fmt(r.get("mean_abs_fault" + fk), "", d),
                     _fmt(r.get("faulting_metric" + fk), "", d),
                     str(r.get("faulting_rating") or "n/a"),
                     _fmt(r.get("mri" + ik), "", 2), str(r.get("iri_rating") or "n/a")
                     + (" (short)" if r.get("partial") else "")])
    return header, rows


def faults_pdf(profile: Any, record: Mapping[str, Any], *, units: str = "si",
               thresholds: Sequence[float] = ()) -> bytes:
    """The PDF report of one profile's joints and faults (``jointride faults --pdf``).

    Parameters
    ----------
    profile : Profile
        The profile as read (distances and elevations [m]).
    record : dict
        Its record of ``jointride faults`` in SI (keys ``position_m``, ``fault_mm``).
    units : {"si", "us"}
        Units of the text and axes; also the detail page length (:data:`PAGE_LENGTH`).
    thresholds : sequence of float
        Fault levels drawn on the fault plots. [m]

    Returns
    -------
    bytes
        The PDF: summary, overview (profile with joints, fault per joint), one page
        per mile (1.6 km) when longer, sections, warnings. [-]
    """
    from ..plotting.measured import plot_profile
    from ..plotting.reports import plot_faults

    shown = to_us(dict(record)) if units == "us" else dict(record)
    src = str(record.get("source") or "profile")
    series = _joint_series(record)
    names = [n for n in series if n in profile.channels]
    x = np.asarray(profile.distance, dtype=float)
    windows = page_windows(float(x[0]), float(x[-1]), units) if x.size else []
    f, lu = _scale_us(units)
    first_joints = series[names[0]][0] if names else None

    def panels(axes: Sequence[Any], window: tuple[float, float] | None) -> None:
        sl = slice(None) if window is None else _window(x, *window)
        y = profile.elevation[sl][:, [profile.channels.index(n) for n in names]]
        xe, ye = envelope(x[sl], y)
        joints = first_joints
        if joints is not None and window is not None:
            joints = joints[(joints >= window[0]) & (joints <= window[1])]
        if joints is not None and window is None and joints.size > 200:
            joints = None  # hundreds of lines hide the profile; the detail pages show them
        plot_profile(xe, ye, labels=names, joints=joints, ax=axes[0], units=units)
        plot_faults({n: series[n] for n in names}, thresholds=thresholds, ax=axes[1],
                    units=units, xlim=window)
        if window is not None:
            for ax in axes:
                ax.set_xlim(window[0] * f, window[1] * f)

    def build(pdf: Any) -> None:
        footer = f"jointride faults: {src}"
        _table_page(pdf, f"Joints and faults: {src}", footer, ["item", "value"],
                    faults_summary(shown, units),
                    note="Fault sign: AASHTO R 36 (approach minus leave slab). Model: the "
                    "Liu-Wang joint model (Eq. 15; smoothing: measured steps removed, and "
                    "Eqs. 17-18).")
        fig, axes = _page(f"Overview: {src}", footer, 2)
        panels(axes, None)
        pdf.savefig(fig)
        for i, (a, b) in enumerate(windows):
            fig, axes = _page(f"{src}: {a * f:.0f} to {b * f:.0f} {lu} (page {i + 1} of "
                              f"{len(windows)})", footer, 2)
            panels(axes, (a, b))
            pdf.savefig(fig)
        sec = shown.get("sections")
        if isinstance(sec, Mapping):
            header, rows = _section_rows(sec, units)
            _table_page(pdf, f"Sections: {src}", footer, header, rows,
                        note=f"Ratings: {sec.get('standard', '23 CFR 490.313')}.")
        _text_pages(pdf, f"Warnings and notes: {src}", footer, _quality_lines(record))

    return _pdf_bytes(f"Joints and faults {src}", build)


# --------------------------------------------------------------------------- compare, sweep


def compare_pdf(results: Sequence[Any], *, units: str = "si") -> bytes:
    """The PDF report of ``jointride compare``: per channel a summary and the two plots.

    Parameters
    ----------
    results : sequence of CompareResult
        :func:`jointride.profiles.compare.compare_runs`, one per channel.
    units : {"si", "us"}
        Units of the text and axes.

    Returns
    -------
    bytes
        The PDF: per channel a table page (IRI of each run, distance scale, ratings,
        pass/fail) and a page with the rating against lag and the aligned signals. [-]
    """
    from ..plotting.runs import plot_correlation, plot_filtered

    def build(pdf: Any) -> None:
        footer = "jointride compare"
        for res in results:
            d = res.to_dict(units=units)
            rows = [(f"run {r['name']}: IRI, distance scale error",
                     f"{_kv(r, 'iri_m_per_km', units)}, "
                     f"{_fmt(r.get('scale_error_percent'), '%', 2)}")
                    for r in d.get("runs", [])]
            rows += [(f"{p['run_1']} / {p['run_2']}",
                      f"rating {_fmt(p.get('correlation'))} at lag {_kv(p, 'lag_m', units)}")
                     for p in d.get("pairs", []) + d.get("against_reference", [])]
            for what in ("repeatability", "accuracy"):
                v = d.get(f"{what}_correlation")
                if v is None:
                    continue
                verdict = d.get(f"{what}_pass")
                rows.append((what, _fmt(v) + ("" if verdict is None else
                             f" ({'pass' if verdict else 'FAIL'}, threshold "
                             f"{d.get(f'{what}_threshold'):g})")))
            _table_page(pdf, f"Repeat runs, channel {res.channel}", footer, ["item", "value"],
                        rows, note="Rating: cross-correlation of the IRI-filtered profiles "
                        "at the lag that maximises it (Karamihas 2004; AASHTO R 56).")
            fig, axes = _page(f"Cross-correlation, channel {res.channel}", footer, 2)
            plot_correlation(res, ax=axes[0], units=units)
            plot_filtered(res, ax=axes[1], units=units)
            pdf.savefig(fig)

    return _pdf_bytes("Repeat-run comparison", build)


#: Columns of the sweep table on its PDF page (quantities; the unit follows ``units``).
_SWEEP_SHOWN = ("iri_base", "iri_increase", "iri_total", "iri_exact", "sigma_j_total",
                "psi_base", "psi_reduction", "psi_total")


def sweep_pdf(figure: Any, rows: Sequence[Mapping[str, Any]], *, units: str = "si",
              title: str = "Sweep") -> bytes:
    """The PDF report of ``jointride sweep``: the sweep figure and the table.

    Parameters
    ----------
    figure : matplotlib Figure
        :func:`jointride.plotting.joints.sweep_figure` of the table.
    rows : sequence of dict
        The sweep table's rows in ``units`` (the ``rows`` of ``--json``).
    units : {"si", "us"}
        The rows' unit system (column headers carry the unit of each key).
    title : str
        Title of the table page.

    Returns
    -------
    bytes
        The PDF: the figure page, then the table (its main columns). [-]
    """
    from ..export.xlsx import _strip_unit, column_header

    def build(pdf: Any) -> None:
        figure.set_size_inches(*PAGE_SIZE)
        pdf.savefig(figure)
        first = list(rows[0]) if rows else []
        keys = first[:1] + [k for q in _SWEEP_SHOWN for k in first[1:]
                            if _strip_unit(k, units)[0] == q]
        header = [column_header(k, units, numeric=not isinstance(rows[0].get(k), str))
                  for k in keys]
        body = [[_fmt(r.get(k), "", 4) if not isinstance(r.get(k), str) else str(r.get(k))
                 for k in keys] for r in rows]
        _table_page(pdf, title, "jointride sweep", header, body,
                    note="All columns: --xlsx or --csv.")

    return _pdf_bytes(title, build)


__all__ = ["ENVELOPE_BUCKETS", "PAGE_LENGTH", "PAGE_SIZE", "compare_pdf", "envelope",
           "faults_pdf", "faults_summary", "iri_pdf", "iri_summary", "page_windows",
           "sweep_pdf"]
