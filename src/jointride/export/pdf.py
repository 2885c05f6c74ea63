"""One-file PDF reports (matplotlib ``PdfPages``): results first, plots, long profiles paged.

Every report opens with a text page (:func:`pack` lays out its :class:`Block` items):
the section's title and survey date from the file's header, the file, its length
and extent, and the key results with their 23 CFR 490.313 ratings
(:func:`jointride.export.collect.key_results`, the workbook's ``results`` sheet);
then the summary table, the section table (``faults --section-length``) and the
warnings and notes, packed onto as few pages as they need -- a short last text
page goes below the first plot page instead of standing alone.  Every page is
numbered "page k of n" at its foot.  :func:`iri_pdf` (``jointride iri --pdf``)
then draws an overview page (profile, fixed-interval IRI, continuous IRI with
the localized-roughness spots) and, for a profile longer than one page length
(:data:`PAGE_LENGTH`: 1 mi with ``--units us``, 1.6 km in SI), one page per mile
(per 1.6 km) with the same three panels.  :func:`faults_pdf` (``jointride faults
--pdf``): the overview and per-mile pages of the profile with its joints and the
fault at each joint.  :func:`compare_pdf` and :func:`sweep_pdf` report
``compare`` and ``sweep``.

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
from dataclasses import dataclass, field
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

#: Lines of 8 pt text a text page holds below its title (table rows included).
PAGE_LINES = 44

#: Characters of 8 pt text across the page's width, less the cells' padding (table cells
#: wrap at their share of it).
LINE_CHARS = 150

#: Lines a table row may wrap to (longer cell text is cut with an ellipsis).
MAX_CELL_LINES = 3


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


def _page(title: str, nrows: int = 1) -> tuple[Any, list[Any]]:
    """A plot page: the title at the top left, ``nrows`` axes, room for the footer."""
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    fig = Figure(figsize=PAGE_SIZE)
    fig.set_layout_engine(ConstrainedLayoutEngine(rect=(0.0, 0.03, 1.0, 0.97)))
    fig.suptitle(title, fontsize=12, x=0.01, ha="left")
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


@dataclass
class Block:
    """A piece of a text page: a heading, lines of text or a table.

    Attributes
    ----------
    kind : {"heading", "title", "text", "table"}
        ``title`` is the report's large first line, ``heading`` a bold one.
    lines : list of str
        The text (``heading``, ``title``, ``text``), wrapped to the page's width.
    header : list of str
        Column labels (``table``).
    rows : list of list of str
        Cells, each wrapped to its column's width (``table``).
    widths : list of float
        Share of the page's width of each column (``table``).
    """

    kind: str
    lines: list[str] = field(default_factory=list)
    header: list[str] = field(default_factory=list)
    rows: list[list[str]] = field(default_factory=list)
    widths: list[float] = field(default_factory=list)

    def height(self) -> float:
        """Lines the block takes on the page (a title 2, a table row its wrapped lines).

        Returns
        -------
        float
            Height in lines of 8 pt text. [lines]
        """
        if self.kind == "title":
            return 2.0 * len(self.lines) + 0.5
        if self.kind == "heading":
            return 1.8
        if self.kind == "text":
            return float(len(self.lines)) + 0.4
        return 1.0 + sum(_row_lines(r) for r in self.rows) + 0.6


def _row_lines(row: Sequence[str]) -> int:
    return max([c.count("\n") + 1 for c in row] or [1])


def text_block(lines: Sequence[str], kind: str = "text") -> Block:
    """A text block: ``lines`` wrapped to the page's width.

    Parameters
    ----------
    lines : sequence of str
        Paragraphs (each wrapped on its own, continuation lines indented).
    kind : {"text", "heading", "title"}
        Plain text, a bold heading, or the report's large title.

    Returns
    -------
    Block
        The block. [-]
    """
    width = {"title": LINE_CHARS * 8 // 14, "heading": LINE_CHARS * 8 // 10}.get(kind,
                                                                             LINE_CHARS)
    out: list[str] = []
    for line in lines:
        out += textwrap.wrap(str(line), width, subsequent_indent="    ") or [""]
    return Block(kind, lines=out)


def fitted_widths(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[float]:
    """Column shares of the page fitted to the text: the longest cell or header word.

    Parameters
    ----------
    header : sequence of str
        Column labels (they may wrap between words).
    rows : sequence of sequence of str
        Cells.

    Returns
    -------
    list of float
        Share of the page's width of each column, summing to 1 (a column of short
        numbers gets at least 6 characters). [-]
    """
    need = []
    for j, h in enumerate(header):
        cells = [len(str(r[j])) for r in rows if j < len(r)]
        words = [len(w) for w in str(h).split()] or [1]
        need.append(max([6, max(words) + 1, min(len(str(h)), 18)] + [min(c, 40) + 1
                                                                       for c in cells]))
    total = float(sum(need)) or 1.0
    return [n / total for n in need]


def table_block(header: Sequence[str], rows: Sequence[Sequence[Any]],
                widths: Sequence[float] | None = None) -> Block:
    """A table block: each cell wrapped to its column's share of the page.

    Parameters
    ----------
    header : sequence of str
        Column labels.
    rows : sequence of sequence
        Cells (shown with ``str``).
    widths : sequence of float, optional
        Share of the page's width of each column [0-1]; equal shares by default
        (two columns: 0.38 and 0.62).

    Returns
    -------
    Block
        The block. [-]
    """
    n = len(header)
    if widths is None:
        widths = [0.38, 0.62] if n == 2 else [1.0 / max(n, 1)] * n
    chars = [max(6, int(LINE_CHARS * w) - 2) for w in widths]

    def wrap(text: Any, j: int) -> str:
        got = textwrap.wrap(str(text), chars[j]) or [""]
        if len(got) > MAX_CELL_LINES:
            got = got[:MAX_CELL_LINES]
            got[-1] = got[-1][: chars[j] - 1] + "…"
        return "\n".join(got)

    return Block("table", header=[wrap(h, j) for j, h in enumerate(header)],
                 rows=[[wrap(v, j) for j, v in enumerate(r)] for r in rows],
                 widths=list(widths))


def pack(blocks: Sequence[Block], capacity: float = PAGE_LINES) -> list[list[Block]]:
    """Blocks laid out on pages, in order: no page left near empty.

    A block goes on the current page if it fits; a table or text longer than the
    room left is split (a table repeats its header) when at least three of its lines
    fit, else it starts the next page; a heading moves with what follows it.

    Parameters
    ----------
    blocks : sequence of Block
        The text pages' content, in reading order.
    capacity : float
        Lines a page holds. [lines]

    Returns
    -------
    list of list of Block
        The blocks of each page. [-]
    """
    pages: list[list[Block]] = [[]]
    room = capacity
    todo = list(blocks)
    while todo:
        blk = todo.pop(0)
        h = blk.height()
        if blk.kind == "heading" and todo:  # keep it with the first lines of the next
            nxt = todo[0]
            h_next = 1.0 + (_row_lines(nxt.rows[0]) if nxt.kind == "table" and nxt.rows
                            else 1.0)
            if h + h_next > room and pages[-1]:
                pages.append([])
                room = capacity
        if h <= room:
            pages[-1].append(blk)
            room -= h
            continue
        head, rest = _split(blk, room)
        if head is None:
            if not pages[-1]:  # does not fit an empty page either: split at a full page
                head, rest = _split(blk, capacity)
                if head is None:  # one giant row: put it on its own page
                    head, rest = blk, None
            else:
                pages.append([])
                room = capacity
                todo.insert(0, blk)
                continue
        pages[-1].append(head)
        pages.append([])
        room = capacity
        if rest is not None:
            todo.insert(0, rest)
    return [p for p in pages if p]


def _split(blk: Block, room: float) -> tuple[Block | None, Block | None]:
    """The part of a block that fits ``room`` lines and the rest (None, blk: none fits)."""
    if blk.kind == "text":
        n = int(room - 0.4)
        if n < 3 or n >= len(blk.lines):
            return None, blk
        return Block("text", lines=blk.lines[:n]), Block("text", lines=blk.lines[n:])
    if blk.kind == "table":
        used, k = 1.6, 0
        while k < len(blk.rows) and used + _row_lines(blk.rows[k]) <= room:
            used += _row_lines(blk.rows[k])
            k += 1
        if k < 2 or k >= len(blk.rows):
            return None, blk
        return (Block("table", header=blk.header, rows=blk.rows[:k], widths=blk.widths),
                Block("table", header=blk.header, rows=blk.rows[k:], widths=blk.widths))
    return None, blk


def _text_page(title: str, blocks: Sequence[Block]) -> Any:
    """A text page: its title, then the blocks from the top, in lines of 8 pt text."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=PAGE_SIZE)
    fig.suptitle(title, fontsize=12, x=0.04, y=0.975, ha="left", va="top")
    _draw_blocks(fig.add_axes((0.04, 0.05, 0.92, 0.87)), blocks, PAGE_LINES)
    return fig


def _draw_blocks(ax: Any, blocks: Sequence[Block], lines: float) -> None:
    """Draw blocks from the top of ``ax``, whose height is ``lines`` lines of 8 pt text."""
    from matplotlib.patches import Rectangle

    ax.axis("off")
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(lines, 0.0)
    y = 0.0
    for blk in blocks:
        if blk.kind in ("title", "heading"):
            size, step = (15, 2.0) if blk.kind == "title" else (10, 1.8)
            for line in blk.lines:
                ax.text(0.0, y + 0.15, line, fontsize=size, fontweight="bold", va="top")
                y += step
            y += 0.5 if blk.kind == "title" else 0.0
        elif blk.kind == "text":
            ax.text(0.0, y, "\n".join(blk.lines), fontsize=8, va="top", linespacing=1.45)
            y += len(blk.lines) + 0.4
        else:
            x = np.concatenate([[0.0], np.cumsum(blk.widths)])
            hl = _row_lines(blk.header)
            ax.add_patch(Rectangle((0.0, y), x[-1], hl, facecolor="0.9", edgecolor="none"))
            for j, h in enumerate(blk.header):
                ax.text(x[j] + 0.004, y + 0.15, h, fontsize=8, fontweight="bold", va="top",
                        linespacing=1.45)
            y += hl
            for row in blk.rows:
                for j, c in enumerate(row):
                    ax.text(x[j] + 0.004, y + 0.15, c, fontsize=8, va="top", linespacing=1.45)
                y += _row_lines(row)
                ax.plot([0.0, x[-1]], [y, y], color="0.8", lw=0.5)
            y += 0.6


#: A last text page this short (lines) goes below the plots of the next page instead.
TAIL_LINES = 12.0


def _plot_page(title: str, nrows: int, tail: Sequence[Block] = ()) -> tuple[Any, list[Any]]:
    """A plot page, with ``tail`` (the text that would make a near-empty page) below."""
    if not tail:
        return _page(title, nrows)
    from matplotlib.figure import Figure
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    h = sum(b.height() for b in tail)
    share = h / PAGE_LINES  # of the text area's height
    fig = Figure(figsize=PAGE_SIZE)
    fig.set_layout_engine(ConstrainedLayoutEngine(rect=(0.0, 0.03 + 0.87 * share, 1.0,
                                                        0.97 - 0.87 * share)))
    fig.suptitle(title, fontsize=12, x=0.01, ha="left")
    axes = list(np.atleast_1d(fig.subplots(nrows, 1, squeeze=False)[:, 0]))
    _draw_blocks(fig.add_axes((0.04, 0.03, 0.92, 0.87 * share)), tail, h)
    return fig, axes


def _text_and_tail(title: str, blocks: Sequence[Block]) -> tuple[list[Any], list[Block]]:
    """The page makers of the packed text, and a short last page's blocks to go below
    the first plot page (:data:`TAIL_LINES`)."""
    packed = pack(blocks)
    tail: list[Block] = []
    if len(packed) > 1 and sum(b.height() for b in packed[-1]) <= TAIL_LINES:
        tail = packed.pop()
    makers = [lambda b=b, k=k: _text_page(title + (" (continued)" if k else ""), b)
              for k, b in enumerate(packed)]
    return makers, tail


def _render(pdf: Any, pages: Sequence[Any], footer: str) -> None:
    """Draw each page (a callable returning a Figure) with "page k of n" and save it."""
    n = len(pages)
    for k, make in enumerate(pages, 1):
        fig = make()
        mark = fig.text(0.99, 0.008, f"{footer}  |  page {k} of {n}", ha="right",
                        va="bottom", fontsize=7, color="0.35")
        pdf.savefig(fig)
        mark.remove()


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


def _shown(key: str, value: Any, units: str) -> str:
    """A number as text to the precision its unit carries (the workbook's number format)."""
    from .xlsx import number_format

    if value is None or isinstance(value, str) or isinstance(value, bool):
        return _fmt(value) if value is not None else ""
    if isinstance(value, float) and not math.isfinite(value):
        return "n/a"
    fmt = number_format(key, [value], units)
    if "E" in fmt:
        return f"{value:.2e}"
    return f"{value:.{len(fmt) - 2 if fmt.startswith('0.') else 0}f}"


def key_results_block(rows: Sequence[Mapping[str, Any]], units: str,
                      drop: Sequence[str] = ("source", "title", "survey_date")) -> Block:
    """The key results (:func:`jointride.export.collect.key_results`) as a table block.

    Parameters
    ----------
    rows : sequence of dict
        Rows of key results, keys in ``units``.
    units : {"si", "us"}
        Their unit system (the headers carry the units).
    drop : sequence of str
        Columns left out (the front page states the file, title and date above).

    Returns
    -------
    Block
        Headers as the workbook's results sheet, numbers to the precision they
        carry; columns empty in every row are left out. [-]
    """
    from .xlsx import column_header

    keys: dict[str, None] = {}
    for r in rows:
        keys.update(dict.fromkeys(k for k, v in r.items()
                                  if k not in drop and v not in (None, "")))
    cols = list(keys)
    numeric = {k: any(isinstance(r.get(k), (int, float)) and not isinstance(r.get(k), bool)
                      for r in rows) for k in cols}
    header = [column_header(k, units, numeric=numeric[k]) for k in cols]
    body = [[_shown(k, r.get(k), units) for k in cols] for r in rows]
    return table_block(header, body, fitted_widths(header, body))


def _front(kind: str, src: str, survey: Mapping[str, str], profile: Any, units: str,
           rows: Sequence[Mapping[str, Any]]) -> list[Block]:
    """The first page's blocks: title, survey date, file, lengths, key results, ratings."""
    from .collect import rating_note

    f, lu = _scale_us(units)
    x = np.asarray(profile.distance, dtype=float)
    chans = ", ".join(str(c) for c in profile.channels)
    dl = "length_m" if units == "si" else "length_ft"
    if x.size:
        extent = (f"length {_shown(dl, (x[-1] - x[0]) * f, units)} {lu} (from "
                  f"{_shown(dl, x[0] * f, units)} to {_shown(dl, x[-1] * f, units)} {lu}), "
                  f"{x.size} samples every "
                  f"{_shown('spacing_' + dl[7:], profile.spacing * f, units)} {lu}; "
                  f"channels {chans}")
    else:
        extent = f"no samples; channels {chans}"
    blocks = [text_block([survey.get("title") or src], "title"),
              text_block([f"{kind}", f"File: {src}",
                          "Survey date: " + (survey.get("survey_date")
                                             or "not stated in the file's header"),
                          extent[:1].upper() + extent[1:]]),
              text_block(["Key results"], "heading"), key_results_block(rows, units)]
    secs = [r for r in rows if r.get("iri_sections") or r.get("fault_sections")]
    notes = ["IRI: ASTM E1926 quarter car (Golden Car) at 80 km/h; MRI = mean of the wheel "
             "paths (Sayers 1989); PSI from the sprung-mass jerk (Liu & Wang Eqs. 8, 10).",
             "Ratings (whole length): " + rating_note(units) + "; the regulation rates "
             "0.1 mi sections" + (", given below." if secs else " (--section-length).")]
    blocks.append(text_block(notes))
    return blocks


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
        The PDF file: the first page (title, survey date, file, lengths, key results
        and ratings), summary, warnings and notes; overview; one page per mile
        (1.6 km) when longer. [-]
    """
    from .collect import key_results, survey_header

    record = report.to_dict(units=units)
    names = list(report.channels)
    src = str(record.get("source") or "profile")
    survey = survey_header(getattr(profile, "metadata", {}) or {})
    x = np.asarray(profile.distance, dtype=float)
    windows = page_windows(float(x[0]), float(x[-1]), units) if x.size else []
    f, lu = _scale_us(units)
    blocks = _front("Roughness report (jointride iri)", src, survey, profile, units,
                    key_results("iri", record, units, survey))
    blocks += [text_block(["Summary"], "heading"),
               table_block(["item", "value"], iri_summary(record, units)),
               text_block(["Warnings and notes"], "heading"),
               text_block(_quality_lines(record) or ["None."])]

    text, tail = _text_and_tail(f"Roughness report: {src}", blocks)

    def overview() -> Any:
        fig, axes = _plot_page(f"Overview: {src}", 3, tail)
        _iri_panels(axes, profile, report, names, units, threshold, None)
        return fig

    def detail(i: int, a: float, b: float) -> Any:
        fig, axes = _page(f"{src}: {a * f:.0f} to {b * f:.0f} {lu} (detail {i + 1} of "
                          f"{len(windows)})", 3)
        _iri_panels(axes, profile, report, names, units, threshold, (a, b))
        return fig

    pages = text + [overview] + [
        (lambda i=i, a=a, b=b: detail(i, a, b)) for i, (a, b) in enumerate(windows)]

    def build(pdf: Any) -> None:
        _render(pdf, pages, f"jointride iri: {src}")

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


def _by_channel(rows: Sequence[tuple[str, str]], names: Sequence[str]) -> Block:
    """A summary's ``"<channel>: item"`` rows as one table: an item per row, a column
    per channel (half the lines of two wheel paths one below the other)."""
    items: dict[str, dict[str, str]] = {}
    for label, value in rows:
        name = next((n for n in names if label.startswith(f"{n}: ")), None)
        if name is None:
            items.setdefault(label, {})[""] = value
        else:
            items.setdefault(label[len(name) + 2:], {})[name] = value
    if len(names) < 2:
        return table_block(["item", "value"], rows)
    body = [[item] + ([got[""]] + [""] * (len(names) - 1) if "" in got
                      else [got.get(n, "") for n in names]) for item, got in items.items()]
    share = 0.62 / len(names)
    return table_block(["item", *names], body, [0.38] + [share] * len(names))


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
        The PDF: the first page (title, survey date, file, lengths, key results and
        ratings), summary, sections, warnings; overview (profile with joints, fault per
        joint); one page per mile (1.6 km) when longer. [-]
    """
    from ..plotting.measured import plot_profile
    from ..plotting.reports import plot_faults
    from .collect import key_results, survey_header

    shown = to_us(dict(record)) if units == "us" else dict(record)
    src = str(record.get("source") or "profile")
    survey = survey_header(getattr(profile, "metadata", {}) or {})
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

    blocks = _front("Joints and faults (jointride faults)", src, survey, profile, units,
                    key_results("faults", shown, units, survey))
    blocks += [text_block(["Summary"], "heading"),
               _by_channel(faults_summary(shown, units), list(shown.get("channels", {}))),
               text_block(["Fault sign: AASHTO R 36 (approach minus leave slab). Model: the "
                           "Liu-Wang joint model (Eq. 15; smoothing: measured steps removed, "
                           "and Eqs. 17-18)."])]
    sec = shown.get("sections")
    if isinstance(sec, Mapping):
        header, rows = _section_rows(sec, units)
        blocks += [text_block([f"Sections (ratings: {sec.get('standard', '23 CFR 490.313')})"],
                              "heading"), table_block(header, rows)]
    blocks += [text_block(["Warnings and notes"], "heading"),
               text_block(_quality_lines(record) or ["None."])]

    text, tail = _text_and_tail(f"Joints and faults: {src}", blocks)

    def overview() -> Any:
        fig, axes = _plot_page(f"Overview: {src}", 2, tail)
        panels(axes, None)
        return fig

    def detail(i: int, a: float, b: float) -> Any:
        fig, axes = _page(f"{src}: {a * f:.0f} to {b * f:.0f} {lu} (detail {i + 1} of "
                          f"{len(windows)})", 2)
        panels(axes, (a, b))
        return fig

    pages = text + [overview] + [
        (lambda i=i, a=a, b=b: detail(i, a, b)) for i, (a, b) in enumerate(windows)]

    def build(pdf: Any) -> None:
        _render(pdf, pages, f"jointride faults: {src}")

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
        The PDF: the key results (IRI, rating and distance scale error of each run,
        repeatability and accuracy with pass/fail) and per channel the pairs' ratings
        and lags, packed; per channel a page with the rating against lag and the
        aligned signals. [-]
    """
    from ..plotting.runs import plot_correlation, plot_filtered
    from .xlsx import compare_tables

    docs = [res.to_dict(units=units) for res in results]
    runs = compare_tables({"channels": docs})["results"].rows
    blocks = [text_block(["Repeat-run comparison"], "title"),
              text_block([f"Runs: {', '.join(str(r.get('name')) for r in docs[0]['runs'])}"
                          if docs else "No channels compared.",
                          "Rating: cross-correlation of the IRI-filtered profiles at the lag "
                          "that maximises it (Karamihas 2004; AASHTO R 56)."]),
              text_block(["Key results"], "heading"), key_results_block(runs, units, ())]
    for d in docs:
        rows = [(f"run {r['name']}: IRI, distance scale error",
                 f"{_kv(r, 'iri_m_per_km', units, 2)}, "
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
        blocks += [text_block([f"Channel {d.get('channel')}"], "heading"),
                   table_block(["item", "value"], rows)]

    def plots(res: Any, tail: Sequence[Block]) -> Any:
        fig, axes = _plot_page(f"Cross-correlation, channel {res.channel}", 2, tail)
        plot_correlation(res, ax=axes[0], units=units)
        plot_filtered(res, ax=axes[1], units=units)
        return fig

    text, tail = _text_and_tail("Repeat runs", blocks)
    pages = text + [(lambda r=r, k=k: plots(r, tail if k == 0 else ()))
                    for k, r in enumerate(results)]

    def build(pdf: Any) -> None:
        _render(pdf, pages, "jointride compare")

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
        The PDF: the table (its main columns), then the figure. [-]
    """
    from ..export.xlsx import _strip_unit, column_header

    first = list(rows[0]) if rows else []
    keys = first[:1] + [k for q in _SWEEP_SHOWN for k in first[1:]
                        if _strip_unit(k, units)[0] == q]
    header = [column_header(k, units, numeric=not isinstance(rows[0].get(k), str))
              for k in keys]
    body = [[_shown(k, r.get(k), units) if not isinstance(r.get(k), str) else str(r.get(k))
             for k in keys] for r in rows]
    blocks = [text_block([title], "title"),
              text_block(["The Liu & Wang joint model: IRI by Eq. 12 and the exact periodic "
                          "IRI (Eq. 11), sigma J and PSI (Eqs. 9-10), on the base road and "
                          "with the joints. Main columns; all of them: --xlsx or --csv."]),
              table_block(header, body)]

    def figure_page() -> Any:
        figure.set_size_inches(*PAGE_SIZE)
        return figure

    pages = [lambda b=b: _text_page(title, b) for b in pack(blocks)] + [figure_page]

    def build(pdf: Any) -> None:
        _render(pdf, pages, "jointride sweep")

    return _pdf_bytes(title, build)


__all__ = ["ENVELOPE_BUCKETS", "PAGE_LENGTH", "PAGE_LINES", "PAGE_SIZE", "Block",
           "compare_pdf", "envelope", "faults_pdf", "faults_summary", "iri_pdf", "iri_summary",
           "key_results_block", "pack", "page_windows", "sweep_pdf", "table_block",
           "text_block"]
