"""Uploads of the web API: the multipart body streamed to disk, the profiles' documents.

``POST /api/profiles``, ``/api/jobs`` and ``/api/reports/{kind}``: :func:`receive_upload`
stores the files in the request's private directory under names of the server's
choosing; :func:`profile_documents` runs the per-file jobs of ``jointride iri`` and
``faults`` on them (in a worker process, :mod:`jointride.web.work`) and
:func:`profile_report` writes their workbook or PDFs.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import params as schema
from ..errors import InputError
from .params import OptionError, parse, refuse
from .params import run as _run

#: Largest form field (an option value) accepted in an upload. [bytes]
MAX_FIELD_BYTES = 10_000
#: Most files in one upload.
MAX_FILES = 100
#: Buckets of the min/max decimation of the plotted series (two points each).
PLOT_BUCKETS = 2000
#: File name suffixes kept on the stored upload (the readers look at the content).
_SUFFIXES = (".erd", ".pro", ".csv", ".txt", ".dat", ".tsv")


@dataclass
class Upload:
    """One uploaded file: the name the user gave (shown only) and where it was stored.

    Parameters
    ----------
    name : str
        The client's file name, last path component only, for display.
    stored : str
        The server's own name for it inside the request's temporary directory.
    size : int
        Bytes received. [bytes]
    id : str
        The server's id of this upload in its request (``f1``, ``f2``, ... in upload
        order): the documents of ``POST /api/profiles`` carry it as ``upload_id``, so
        that a page matches records, plots and failures to files by it, never by name
        (two files may share a name: ``run1/profile.erd``, ``run2/profile.erd``).
        ``""``: :func:`upload_id` of its position.
    """

    name: str
    stored: str
    size: int = 0
    id: str = ""


def upload_id(upload: Upload, index: int) -> str:
    """The id of an upload in its request: its own, else ``f<index + 1>``.

    Parameters
    ----------
    upload : Upload
        The file.
    index : int
        Its position in the upload (0-based).

    Returns
    -------
    str
        ``upload.id`` when set, else ``"f1"`` for the first file, ``"f2"`` ...

    Examples
    --------
    >>> upload_id(Upload("a.erd", "upload-0.erd"), 0), upload_id(Upload("b", "s", id="x"), 5)
    ('f1', 'x')
    """
    return upload.id or f"f{index + 1}"


@dataclass
class UploadForm:
    """The form of one upload request: option fields and files, in order.

    Parameters
    ----------
    fields : list of (str, str)
        Option names and values.
    uploads : list of Upload
        The files.
    """

    fields: list[tuple[str, str]] = field(default_factory=list)
    uploads: list[Upload] = field(default_factory=list)


def display_name(filename: str, index: int) -> str:
    """The name shown for an uploaded file: its last path component, printable, short.

    Parameters
    ----------
    filename : str
        The file name the client sent (may hold a path).
    index : int
        Position of the file in the upload (0-based), for a name when none is left.

    Returns
    -------
    str
        At most 120 characters; never used to write anything.

    Examples
    --------
    >>> display_name("C:\\\\data\\\\I-35 NB.erd", 0), display_name("../../", 2)
    ('I-35 NB.erd', 'file 3')
    """
    base = re.split(r"[/\\]", filename)[-1]
    base = "".join(ch for ch in base if ch.isprintable()).strip()
    if base in ("", ".", ".."):
        return f"file {index + 1}"
    return base[:120]


def _too_large(limit: int) -> OptionError:
    return OptionError(f"upload larger than the limit of {limit / 1e6:g} MB "
                       f"({limit} bytes; jointride serve --max-upload)", "files", status=413)


async def receive_upload(request: Any, directory: str, limit: int) -> UploadForm:
    """Stream a multipart upload to ``directory``, refusing it above ``limit`` bytes.

    The ``Content-Length`` header is checked before any byte is read, and the
    bytes are counted as they arrive (a client may send no length, or a wrong
    one).  Files are stored as ``upload-<n><suffix>``: no name from the request
    is used to write.

    Parameters
    ----------
    request : starlette.requests.Request
        The request.
    directory : str
        The request's private temporary directory.
    limit : int
        Largest body accepted. [bytes]

    Returns
    -------
    UploadForm
        The option fields and the stored files.

    Raises
    ------
    OptionError
        413 above the limit; 422 for a body that is not multipart/form-data, too
        many files, or an option value over :data:`MAX_FIELD_BYTES`.
    """
    from python_multipart.multipart import MultipartParser, parse_options_header

    length = request.headers.get("content-length")
    if length is not None and length.isdigit() and int(length) > limit:
        raise _too_large(limit)
    ctype, copts = parse_options_header(request.headers.get("content-type", ""))
    if ctype != b"multipart/form-data" or not copts.get(b"boundary"):
        raise OptionError("expected a multipart/form-data body with the profile files "
                          "(form field 'files')", "files")
    form = UploadForm()
    state: dict[str, Any] = {"headers": {}, "hname": b"", "hvalue": b"", "file": None,
                             "field": None, "buf": bytearray(), "upload": None}

    def on_part_begin() -> None:
        state.update(headers={}, file=None, field=None, buf=bytearray(), upload=None)

    def on_header_field(data: bytes, start: int, end: int) -> None:
        state["hname"] += data[start:end]

    def on_header_value(data: bytes, start: int, end: int) -> None:
        state["hvalue"] += data[start:end]

    def on_header_end() -> None:
        state["headers"][state["hname"].lower()] = state["hvalue"]
        state["hname"], state["hvalue"] = b"", b""

    def on_headers_finished() -> None:
        _, disp = parse_options_header(state["headers"].get(b"content-disposition", b""))
        name = disp.get(b"name", b"").decode("utf-8", "replace")
        filename = disp.get(b"filename")
        if filename is None:
            state["field"] = name
            return
        index = len(form.uploads)
        if index >= MAX_FILES:
            raise OptionError(f"files: more than {MAX_FILES} files in one upload", "files")
        shown = display_name(filename.decode("utf-8", "replace"), index)
        suffix = os.path.splitext(shown)[1].lower()
        stored = f"upload-{index}{suffix if suffix in _SUFFIXES else ''}"
        up = Upload(shown, stored, id=f"f{index + 1}")
        form.uploads.append(up)
        state["upload"] = up
        state["file"] = open(os.path.join(directory, stored), "xb")  # noqa: SIM115

    def on_part_data(data: bytes, start: int, end: int) -> None:
        if state["file"] is not None:
            state["file"].write(data[start:end])
            state["upload"].size += end - start
        elif state["field"] is not None:
            state["buf"] += data[start:end]
            if len(state["buf"]) > MAX_FIELD_BYTES:
                raise OptionError(f"{state['field']}: value longer than {MAX_FIELD_BYTES} "
                                  "bytes", state["field"])

    def on_part_end() -> None:
        if state["file"] is not None:
            state["file"].close()
            state["file"] = None
        elif state["field"] is not None:
            form.fields.append((state["field"], state["buf"].decode("utf-8", "replace")))

    callbacks: Any = {"on_part_begin": on_part_begin, "on_header_field": on_header_field,
                      "on_header_value": on_header_value, "on_header_end": on_header_end,
                      "on_headers_finished": on_headers_finished, "on_part_data": on_part_data,
                      "on_part_end": on_part_end}
    from anyio import to_thread
    from python_multipart.exceptions import FormParserError

    if len(copts[b"boundary"]) > 70:  # RFC 2046 section 5.1.1: 1 to 70 characters
        raise OptionError(f"multipart boundary of {len(copts[b'boundary'])} characters: "
                          "expected at most 70 (RFC 2046)", "files", status=400)
    total = 0
    try:
        parser = MultipartParser(copts[b"boundary"], callbacks)
        async for chunk in request.stream():
            total += len(chunk)
            if total > limit:
                raise _too_large(limit)
            await to_thread.run_sync(parser.write, chunk)  # disk writes off the event loop
        parser.finalize()
    except (FormParserError, ValueError) as exc:  # a malformed body: one line
        why = str(exc).splitlines()[0][:200] if str(exc) else type(exc).__name__
        raise OptionError(f"malformed multipart/form-data body ({why})", "files",
                          status=400) from None
    finally:
        if state["file"] is not None:
            state["file"].close()
    if not form.uploads:
        raise OptionError("files: no file in the upload; expected one or more ERD, PRO or "
                          "CSV/text profiles", "files")
    return form


def _rename(obj: Any, names: dict[str, str], pattern: Any = None) -> Any:
    """Replace the stored names by the shown ones in every string of a document.

    One pass, longest name first: ``upload-10`` is not read as ``upload-1`` and a ``0``,
    and a shown name that looks like a stored one is not replaced again.
    """
    if pattern is None:
        if not names:
            return obj
        pattern = re.compile("|".join(map(re.escape, sorted(names, key=len, reverse=True))))
    if isinstance(obj, dict):
        return {k: _rename(v, names, pattern) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_rename(v, names, pattern) for v in obj]
    if isinstance(obj, str):
        return pattern.sub(lambda m: names[m.group(0)], obj)
    return obj


def _decimate(x: np.ndarray, y: np.ndarray, buckets: int = PLOT_BUCKETS
              ) -> tuple[list[float], list[float | None]]:
    """Min/max decimation: the lowest and highest point of each bucket, in order (NaN kept)."""
    n = len(x)
    if n <= 2 * buckets:
        return x.tolist(), [None if not math.isfinite(v) else v for v in y.tolist()]
    edges = np.linspace(0, n, buckets + 1).astype(int)
    xs: list[float] = []
    ys: list[float | None] = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        seg = y[a:b]
        if not np.any(np.isfinite(seg)):
            xs.append(float(x[a]))
            ys.append(None)
            continue
        i, j = sorted((int(np.nanargmin(seg)), int(np.nanargmax(seg))))
        xs += [float(x[a + i]), float(x[a + j])]
        ys += [float(seg[i]), float(seg[j])]
    return xs, ys


def _plot_series(path: str, file_units: dict[str, Any], channels: tuple[str, ...],
                 window: float, fill: str | None, system: str) -> dict[str, Any]:
    """Decimated profile and continuous IRI per channel of one file, for the plots."""
    from ..io import read_profile
    from ..profiles.segments import continuous_iri
    from ..units import us_key

    profile = read_profile(path, **file_units)
    names = list(channels) or list(profile.channels)
    dist_key, dist_f = us_key("distance_m") if system == "us" else ("distance_m", 1.0)
    elev_key, elev_f = us_key("elevation_mm") if system == "us" else ("elevation_mm", 1.0)
    iri_key, iri_f = us_key("iri_m_per_km") if system == "us" else ("iri_m_per_km", 1.0)
    out: dict[str, Any] = {"profile": {}, "continuous": {}}
    for name in names:
        y = np.asarray(profile.channel(name), dtype=float)
        xs, ys = _decimate(np.asarray(profile.distance, dtype=float) * dist_f, y * 1e3 * elev_f)
        out["profile"][name] = {dist_key: xs, elev_key: ys}
        try:
            cont = continuous_iri(y, profile.spacing, window, start=profile.start,
                                  channel=name, fill=fill)
        except InputError:
            continue
        xs, ys = _decimate(np.asarray(cont.distance) * dist_f, np.asarray(cont.iri) * iri_f)
        out["continuous"][name] = {dist_key: xs, iri_key: ys}
    out["units"] = {dist_key: dist_key.rsplit("_", 1)[-1], elev_key: elev_key.rsplit("_", 1)[-1],
                    iri_key: "in/mi" if system == "us" else "m/km"}
    return out


def _split_fields(fields: list[tuple[str, str]]
                  ) -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
    """The form's options as items of ``iri`` and of ``faults`` (each takes its own)."""
    iri_items, faults_items = [], []
    for name, value in fields:
        refuse(name)
        key = name.replace("-", "_")
        in_iri = schema.find(schema.IRI, key) is not None
        in_faults = schema.find(schema.FAULTS, key) is not None
        if not (in_iri or in_faults):
            raise OptionError(f"No such option: --{key.replace('_', '-')} (the options of "
                              "jointride iri and jointride faults)", key)
        if in_iri:
            iri_items.append((name, value))
        if in_faults:
            faults_items.append((name, value))
    return iri_items, faults_items


#: Stages of one file in an upload, as :class:`Job` reports them.
STAGES = {"iri": "computing IRI", "faults": "detecting joints", "plots": "preparing plots",
          "done": "finishing"}


def _jobs_of(directory: str, form: UploadForm) -> dict[str, Any]:
    """The per-file jobs of ``iri`` and ``faults`` for the form's options (their schemas)."""
    from ..jobs import record_job

    iri_items, faults_items = _split_fields(form.fields)
    ip = parse(schema.IRI, iri_items)
    fp = parse(schema.FAULTS, faults_items)
    fp["section_cracks"] = fp["section_faults"] == "joints+cracks"  # as jointride faults
    shown = tuple((u.stored, u.name) for u in form.uploads)
    return {c: dataclasses.replace(_run(record_job, c, p, cwd=directory, tables=True),
                                   shown=shown)
            for c, p in (("iri", ip), ("faults", fp))}


def profile_documents(directory: str, form: UploadForm,
                      progress: Callable[[int, int, str, str], None] | None = None
                      ) -> tuple[dict[str, Any], str]:
    """The ``iri --json`` and ``faults --json`` documents of stored uploads, and plot series.

    Runs the commands' own per-file jobs (:func:`jointride.jobs.record_job`)
    in this thread, one file after the other (each file: IRI, joints, plot series).

    Parameters
    ----------
    directory : str
        The request's temporary directory holding the files.
    form : UploadForm
        The options and the stored files.
    progress : callable, optional
        Called as ``progress(files_done, files_total, stage, file_name)`` before each
        stage of each file (:data:`STAGES`) and once at the end (stage ``"done"``).

    Returns
    -------
    body : dict
        ``iri`` and ``faults`` (the CLI's documents, file names as uploaded; each file
        record with the ``upload_id`` of its upload, :func:`upload_id`),
        ``csv`` (the tables of ``--csv``: ``segments``, ``joints``, ``sections``),
        ``plots`` (per file: ``upload_id``, decimated profile and continuous IRI),
        ``uploads`` (per uploaded file, in order: ``upload_id``, ``name``,
        ``size_bytes`` [bytes], ``ok`` and its ``errors``) and ``errors`` (one CLI
        line per failed file).
    error : str
        The first failure line, ``""`` when every file was processed.
    """
    from ..batch import BatchResult, json_ready, run_one

    jobs = _jobs_of(directory, form)
    names = {os.path.join(directory, u.stored): u.name for u in form.uploads}  # in messages
    names.update({u.stored: u.name for u in form.uploads})
    body: dict[str, Any] = {"plots": [], "errors": [], "csv": {}}
    tables: dict[str, list[Any]] = {}
    batches = {command: BatchResult() for command in jobs}
    records: dict[str, list[Any]] = {command: [] for command in jobs}
    total = len(form.uploads)

    def say(done: int, stage: str, name: str) -> None:
        if progress is not None:
            progress(done, total, stage, name)

    uploads: list[dict[str, Any]] = []
    for i, up in enumerate(form.uploads):
        uid = upload_id(up, i)
        failures: list[str] = []
        for command, job in jobs.items():
            say(i, command, up.name)
            res = run_one(job, up.stored)
            batches[command].add(res, keep=False)
            if res.ok and res.value.record is not None:
                records[command].append({"upload_id": uid, **res.value.record})
                for name, frame in res.value.tables.items():
                    tables.setdefault(name, []).append(frame)
            elif not res.ok:
                failures.append(f"{res.path}: {res.error_type}: {res.error}")
        body["errors"] += failures
        uploads.append({"upload_id": uid, "name": up.name, "size_bytes": up.size,
                        "ok": not failures, "errors": list(dict.fromkeys(failures))})
        if failures:
            continue
        say(i, "plots", up.name)
        try:
            iri = jobs["iri"]
            series = _plot_series(os.path.join(directory, up.stored), dict(iri.file_units),
                                  iri.channels, iri.continuous_window, iri.fill, iri.units)
        except Exception as exc:  # the documents stand without their plots
            series = {"note": f"no plot series: {exc}"}
        body["plots"].append({"upload_id": uid, "source": up.stored, **series})
    body["uploads"] = uploads
    for command, job in jobs.items():
        body[command] = {"command": command, "units": job.units, "files": records[command],
                         "batch": batches[command].to_dict()}
    for name, frames in tables.items():  # as the CLI's --csv (batch.CsvStream) writes them
        columns = [str(c) for c in frames[0].columns]
        body["csv"][name] = "".join(f.reindex(columns=columns).to_csv(index=False, header=i == 0)
                                    for i, f in enumerate(frames))
    body["errors"] = list(dict.fromkeys(body["errors"]))
    body = _rename(json_ready(body), names)
    say(total, "done", "")
    return body, body["errors"][0] if body["errors"] else ""


def profile_documents_json(directory: str, form: UploadForm,
                           progress: Callable[[int, int, str, str], None] | None = None
                           ) -> tuple[bytes, str]:
    """The body of ``POST /api/profiles`` as JSON bytes (made in the worker process).

    Parameters
    ----------
    directory : str
        The request's temporary directory holding the files.
    form : UploadForm
        The options and the stored files.
    progress : callable, optional
        As for :func:`profile_documents`.

    Returns
    -------
    body : bytes
        :func:`profile_documents`' body; on a failed file, with ``detail`` (the first
        failure line) and ``field`` (``files``) first, the 422 body.
    error : str
        The first failure line, ``""`` when every file was processed.
    """
    from .work import json_bytes

    body, error = profile_documents(directory, form, progress)
    return json_bytes({"detail": error, "field": "files", **body} if error else body), error


#: The reports of ``POST /api/reports/{kind}``: media type and file name suffix.
REPORT_KINDS = {"xlsx": ("application/vnd.openxmlformats-officedocument.spreadsheetml.sheet",
                         ".xlsx"),
                "pdf": ("application/pdf", ".pdf")}


def profile_report(directory: str, form: UploadForm, kind: str
                   ) -> tuple[str, str, str, list[str]]:
    """Write the workbook or the PDF(s) of ``jointride iri|faults --xlsx|--pdf`` for an upload.

    The command is the form field ``report`` (``iri``, the default, or ``faults``); the
    other fields are the options of ``/api/profiles``.  As the command line does
    (:mod:`jointride.cli.reports`): the workbook gathers every file's ``--json`` record
    and, for up to :data:`jointride.export.collect.XLSX_PLOT_FILES` files, its plots; the
    PDF is one report per profile (several files: a zip of ``<name>.pdf``, named as
    ``--pdf DIR`` names them).  Records and reports carry the names as uploaded.  A file
    that cannot be processed is left out and named in ``failed``; the report holds the
    others (as the command line, which reports the files it could read).

    Parameters
    ----------
    directory : str
        The request's temporary directory holding the files; the report is written there.
    form : UploadForm
        The options and the stored files.
    kind : {"xlsx", "pdf"}
        The report.

    Returns
    -------
    path : str
        The file written in ``directory``.
    media_type : str
        Its media type.
    filename : str
        The name to download it as (``jointride-iri.xlsx``, ``<name>.pdf``,
        ``jointride-faults-pdf.zip``).
    failed : list of str
        The files left out of the report, one CLI line each (file, line, problem);
        the workbook's summary lists them too, as the command line's does.

    Raises
    ------
    OptionError
        A bad option, ``report`` or ``kind``, or no file that could be processed
        (the first file's line: file, line, problem).
    """
    import zipfile

    from ..batch import BatchResult, run_one
    from ..export.collect import XLSX_PLOT_FILES, WorkbookCollector
    from ..jobs import _stem

    if kind not in REPORT_KINDS:
        raise OptionError(f"kind={kind!r}: expected one of {', '.join(REPORT_KINDS)}", "kind")
    command = [v for k, v in form.fields if k == "report"] or ["iri"]
    if len(command) != 1 or command[0] not in ("iri", "faults"):
        raise OptionError(f"report={command!r}: expected iri or faults (one of them)",
                          "report")
    cmd = command[0]
    fields = [(k, v) for k, v in form.fields if k != "report"]
    job = _jobs_of(directory, UploadForm(fields, form.uploads))[cmd]
    names = {os.path.join(directory, u.stored): u.name for u in form.uploads}
    names.update({u.stored: u.name for u in form.uploads})
    if kind == "xlsx":
        job = dataclasses.replace(job, plot=len(form.uploads) <= XLSX_PLOT_FILES)
        book = WorkbookCollector(cmd, job.units)
    else:
        job = dataclasses.replace(job, pdf=True, record=False)
    batch = BatchResult()
    pdfs: list[tuple[str, bytes]] = []
    used: set[str] = set()
    failed: list[str] = []
    for up in form.uploads:
        res = run_one(job, up.stored)
        batch.add(res, keep=False)
        if not res.ok:  # left out of the report, named in ``failed``
            failed.append(_rename(f"{res.path}: {res.error_type}: {res.error}", names))
            continue
        out = res.value
        if out.output_errors:
            raise OptionError(f"{up.name}: {'; '.join(out.output_errors)}", "files")
        if kind == "xlsx":
            book.add(up.name, out.record, out.files, out.survey)
        else:
            pdfs.append((f"{_stem(up.name, used)}.pdf", out.reports["pdf"]))
    if len(failed) == len(form.uploads):  # nothing to report: the first file's line
        raise OptionError(failed[0], "files")
    media, suffix = REPORT_KINDS[kind]
    if kind == "xlsx":
        path = os.path.join(directory, "report.xlsx")
        _run(book.write, path, _rename(batch.to_dict(), names))  # its failures listed
        return path, media, f"jointride-{cmd}.xlsx", failed
    if len(pdfs) == 1:
        path = os.path.join(directory, "report.pdf")
        with open(path, "xb") as fh:
            fh.write(pdfs[0][1])
        return path, media, pdfs[0][0], failed
    path = os.path.join(directory, "reports.zip")
    with zipfile.ZipFile(path, "x", compression=zipfile.ZIP_DEFLATED) as zf:
        for name, data in pdfs:
            zf.writestr(name, data)
    return path, "application/zip", f"jointride-{cmd}-pdf.zip", failed


#: Response header of ``POST /api/reports/{kind}`` naming the files left out of the report.
FAILED_HEADER = "X-Jointride-Failed"
#: Characters of one failure line kept in :data:`FAILED_HEADER`.
FAILED_LINE_CHARS = 300


def failed_header(failed: list[str]) -> dict[str, str]:
    """The response header naming the files a report left out, with their one-line errors.

    Parameters
    ----------
    failed : list of str
        One CLI line per failed file (``bad.csv: FormatError: bad.csv, line 3: ...``).

    Returns
    -------
    dict
        ``{FAILED_HEADER: <JSON list of the lines>}`` (ASCII, each line cut at
        :data:`FAILED_LINE_CHARS` characters), empty when no file failed.

    Examples
    --------
    >>> import json
    >>> value = failed_header(["b\u00e4d.csv: FormatError: line 3"])[FAILED_HEADER]
    >>> value.isascii(), json.loads(value)
    (True, ['b\u00e4d.csv: FormatError: line 3'])
    >>> failed_header([])
    {}
    """
    import json

    if not failed:
        return {}
    return {FAILED_HEADER: json.dumps([f[:FAILED_LINE_CHARS] for f in failed])}



__all__ = ["FAILED_HEADER", "MAX_FIELD_BYTES", "MAX_FILES", "PLOT_BUCKETS", "REPORT_KINDS",
           "STAGES", "Upload", "UploadForm", "display_name", "failed_header",
           "profile_documents", "profile_documents_json", "profile_report", "receive_upload",
           "upload_id"]
