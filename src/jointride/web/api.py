"""The browser app's JSON API and pages: :func:`create_app` (FastAPI).

The API is the contract the pages use:

* ``GET /api/joint`` takes the options of ``jointride joint`` by name, with units
  (``slab_length=4.5m&fault=3mm``), and returns the document of
  ``jointride joint --json``; ``GET /api/sweep`` and ``GET /api/max-fault`` the
  documents of ``jointride sweep --json`` and ``jointride max-fault --json``.
* ``GET /api/joint/shape`` and ``GET /api/joint/response``: the profile the tire
  follows (:func:`jointride.model.geometry.joint_profile`) and the quarter car's
  frequency response with the profile's harmonics (Liu & Wang Eqs. 3-4, 6, 9).
* ``POST /api/profiles`` (multipart: one or more files and the file options of
  ``jointride iri``/``faults``) returns the documents of ``jointride iri --json``
  and ``jointride faults --json`` and decimated series for the plots.

Query values are read with the commands' own option schema (:mod:`jointride.params`,
:mod:`jointride.web.params`), so an invalid value gets HTTP 422 with the command line's
one-line message (``detail``) and the option it names (``field``).  Uploads are refused
with 413 above the size limit, from the ``Content-Length`` header before any byte is
read and by counting the bytes as they are streamed to disk; each request's files live
in a private temporary directory, under names of the server's choosing, deleted after
the request.  Model cases run in the server's threads, sweeps, uploads and reports in
worker processes (:mod:`jointride.web.work`); nothing mutable is shared between
requests.
"""


import dataclasses
import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from importlib.resources import files
from typing import Any

import numpy as np

from .. import params as schema
from ..errors import InputError
from .params import OptionError, field_of, openapi_parameters, parse, refuse
from .params import run as _run

#: Default upload limit: 500 MB (the ``--max-upload`` default of ``jointride serve``). [bytes]
DEFAULT_MAX_UPLOAD = 500 * 10**6
#: Largest form field (an option value) accepted in an upload. [bytes]
MAX_FIELD_BYTES = 10_000
#: Most files in one upload.
MAX_FILES = 100
#: Buckets of the min/max decimation of the plotted series (two points each).
PLOT_BUCKETS = 2000
#: Frequency range of the plotted vehicle response. [Hz]
RESPONSE_HZ = (0.1, 100.0)
#: File name suffixes kept on the stored upload (the readers look at the content).
_SUFFIXES = (".erd", ".pro", ".csv", ".txt", ".dat", ".tsv")

def _without(params: dict[str, Any], *names: str) -> dict[str, Any]:
    return {k: v for k, v in params.items() if k not in names}


# --------------------------------------------------------------------------- joint model


def joint_document(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride joint --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` by name with units (``[("fault", "3mm")]``).

    Returns
    -------
    dict
        The document: SI (or ``units=us``) record and its ``units`` map.

    Examples
    --------
    >>> doc = joint_document([("fault", "3mm"), ("no_time_domain", "true")])
    >>> doc["fault_mm"], doc["units"]["iri_exact_m_per_km"]
    (3.0, 'm/km')
    """
    from ..model.records import joint_record_of

    p = parse(schema.JOINT, items)
    record = _run(joint_record_of, _without(p, "system"))
    return record.document(p["system"])


#: Media type of the joint calculator's workbook (``GET /api/joint/workbook``).
XLSX_MEDIA = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"


def joint_workbook_bytes(items: list[tuple[str, str]]) -> bytes:
    """The live workbook of ``jointride joint ... --xlsx FILE`` for the query items.

    The options are parsed and checked as ``jointride joint`` does (its click types and
    ranges, then the case's own record, :func:`jointride.model.records.joint_record_of`,
    without the time-domain run), and the workbook is the CLI's:
    :func:`jointride.export.joint_workbook.joint_workbook_args` and
    :func:`jointride.export.joint_workbook.joint_workbook` (inputs in cells, every
    result a formula: Eqs. 3-4, 9, 10, 12, base road, fault sweep).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` by name with units (``[("fault", "3mm")]``);
        ``no_time_domain`` and ``units`` are accepted and change nothing in the book.

    Returns
    -------
    bytes
        The ``.xlsx`` file.

    Raises
    ------
    OptionError
        422 with the command line's one-line message for a bad value.

    Examples
    --------
    >>> joint_workbook_bytes([("fault", "3")])  # checked before the seconds of writing
    Traceback (most recent call last):
    ...
    jointride.web.params.OptionError: Invalid value for '--fault': '3': no unit ...
    """
    import io

    from ..export.joint_workbook import joint_workbook, joint_workbook_args
    from ..model.records import joint_record_of

    p = _without(parse(schema.JOINT, items), "system")
    _run(joint_record_of, {**p, "no_time_domain": True})  # the CLI's checks of the case
    geo, kwargs = _run(joint_workbook_args, p)
    buffer = io.BytesIO()
    _run(joint_workbook, geo, **kwargs).save(buffer)
    return buffer.getvalue()


def max_fault_document(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride max-fault --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride max-fault`` (``target``, ``limit``, geometry, ...).

    Returns
    -------
    dict
        ``max_fault_mm`` [mm] (``max_fault_in`` with ``units=us``), the indices
        at that fault and ``units``.

    Examples
    --------
    >>> doc = max_fault_document([("target", "psi_reduction"), ("limit", "0.5")])
    >>> doc["status"], doc["units"]["max_fault_mm"]
    ('ok', 'mm')
    """
    from ..model.records import max_fault_record_of

    p = parse(schema.MAX_FAULT, items)
    record = _run(max_fault_record_of, _without(p, "system"))
    return record.document(p["system"])


def sweep_document_of(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride sweep --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        ``parameter`` (``fault``, ``slab-length``, ...), ``values`` with units and
        the other options of ``jointride sweep``.

    Returns
    -------
    dict
        ``rows`` (one per value) and ``units``.

    Examples
    --------
    >>> doc = sweep_document_of([("parameter", "fault"), ("values", "0mm,2mm")])
    >>> [r["fault_mm"] for r in doc["rows"]]
    [0.0, 2.0]
    """
    from ..model.records import sweep_record_of

    rest = [(k, v) for k, v in items if k != "parameter"]
    parameter = [v for k, v in items if k == "parameter"]
    if len(parameter) != 1:
        raise OptionError("parameter: give one swept parameter, e.g. parameter=fault",
                          "parameter")
    p = parse((*schema.SWEEP, schema.UNITS_OPTION), rest)
    # a value such as "--help" or "--time-domain" is the parameter's (refused by its
    # choices), never an option
    p["parameter"] = _sweep_parameter(parameter[0])
    from .security import check_sweep_budget

    _run(check_sweep_budget, p["parameter"], p)  # the CPU budget, before anything runs
    rec = _run(sweep_record_of, _without(p, "system"))
    return rec.to_dict(p["system"])


def _sweep_parameter(value: str) -> str:
    """The swept parameter (``fault``), with the command line's message for another word."""
    opt = schema.SWEEP_PARAMETER
    try:
        return str(opt.convert(value))
    except InputError as exc:
        raise OptionError(schema.invalid(opt, str(exc)), "parameter") from None


def _joint_inputs(items: list[tuple[str, str]]) -> tuple[Any, dict[str, Any]]:
    """JointGeometry and vehicle keywords from ``jointride joint``'s options."""
    from ..model.records import joint_inputs_of

    p = parse(schema.JOINT, items)
    return _run(joint_inputs_of, _without(p, "system", "base_road", "no_time_domain"))


def joint_shape(items: list[tuple[str, str]], periods: int = 2) -> dict[str, Any]:
    """The profile the tire follows over ``periods`` periods, as a polyline.

    The joint profile of :func:`jointride.model.geometry.joint_profile` (the paper's
    Figure 2: slabs, joint opening bridged by the tire contact, fault steps).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` (geometry and tire).
    periods : int
        Periods drawn.

    Returns
    -------
    dict
        ``distance_m`` [m] and ``elevation_mm`` [mm] of the polyline's vertices
        (two per breakpoint where the profile steps), ``period_m`` [m], ``units``.

    Examples
    --------
    >>> shape = joint_shape([("fault", "3mm"), ("pattern", "aligned")], periods=1)
    >>> shape["distance_m"][0], shape["distance_m"][-1]
    (0.0, 4.51)
    """
    geo, _ = _joint_inputs(items)
    prof = geo.profile()
    x, zl, zr = (np.asarray(a, dtype=float) for a in (prof.x, prof.z_left, prof.z_right))
    period = float(x[-1])
    xs: list[float] = []
    zs: list[float] = []
    for k in range(max(1, int(periods))):
        for i in range(len(zl)):
            xs += [k * period + float(x[i]), k * period + float(x[i + 1])]
            zs += [1e3 * float(zl[i]), 1e3 * float(zr[i])]
    return {"distance_m": xs, "elevation_mm": zs, "period_m": period, "pattern": geo.pattern,
            "units": {"distance_m": "m", "elevation_mm": "mm", "period_m": "m"}}


def joint_response(items: list[tuple[str, str]], n_points: int = 300) -> dict[str, Any]:
    """The vehicle's frequency response and the joint profile's harmonics at the speed.

    :func:`jointride.model.response.harmonic_response` of the request's joint.  The
    sprung-mass response ``|Hs|`` (Liu & Wang Eq. 6, physical sign of the tire
    damping) and its jerk gain ``omega^3 |Hs|``; the profile's harmonic amplitudes
    ``A_n = |c_n|`` (Eqs. 3-4, :func:`jointride.model.spectra.piecewise_linear_coefficients`)
    at the temporal frequencies ``f_n = n v / P``, and each harmonic's jerk amplitude
    ``omega_n^3 |Hs(omega_n)| A_n``, whose root-sum-square over sqrt 2 is sigma_J (Eq. 9).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` (geometry, tire, vehicle, speed).
    n_points : int
        Points of the response curve, log-spaced from :data:`RESPONSE_HZ` ``[0]`` to
        the higher of its ``[1]`` and the last harmonic's frequency.

    Returns
    -------
    dict
        ``frequency_hz`` [Hz], ``hs`` [-], ``jerk_gain_per_s3`` [1/s^3] of the curve;
        ``harmonic_frequency_hz`` [Hz], ``harmonic_amplitude_mm`` [mm],
        ``harmonic_jerk_m_per_s3`` [m/s^3] of the harmonics up to 200 cycles/m
        (:data:`jointride.model.joints.MAX_FREQUENCY`); ``sigma_j_m_per_s3`` (Eq. 9);
        ``vehicle``, ``speed_m_per_s`` [m/s], ``units``.

    Examples
    --------
    >>> r = joint_response([("fault", "3mm"), ("speed", "80km/h")], n_points=5)
    >>> len(r["frequency_hz"]), round(r["harmonic_frequency_hz"][0], 4)  # v / P [Hz]
    (5, 4.9273)
    """
    from ..model.response import harmonic_response

    geo, vk = _joint_inputs(items)
    return harmonic_response(geo, vk["vehicle"], vk["speed"], n_points, RESPONSE_HZ)


# --------------------------------------------------------------------------- uploads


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
            book.add(up.name, out.record, out.files)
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


# --------------------------------------------------------------------------- the app


#: Upload jobs an app processes at once (queued or running; finished ones do not count).
MAX_JOBS = 16
#: Finished jobs whose results are kept at once (the oldest go first beyond it).
MAX_FINISHED_JOBS = 256
#: Seconds a finished job's result is kept for its ``GET /api/jobs/{id}``. [s]
JOB_TTL_S = 600.0


@dataclass
class Job:
    """One upload processed in the background (``POST /api/jobs``): its state and result.

    Parameters
    ----------
    id : str
        Unguessable id (:func:`secrets.token_urlsafe`, 128 bits).
    files_total : int
        Files in the upload.
    state : {"queued", "running", "done", "failed"}
        ``done``: every file processed; ``failed``: a bad option or file (``result``
        holds the 422 body, with the documents of the files that could be read).
    files_done : int
        Files processed so far.
    stage : str
        What is being done now (``"detecting joints"``), ``""`` when finished.
    file : str
        The file being processed (name as uploaded).
    result : dict or None
        The body of ``POST /api/profiles`` once finished.
    status : int
        The HTTP status ``POST /api/profiles`` would have given (200, 422).
    finished : float or None
        :func:`time.monotonic` when it finished. [s]
    task : asyncio.Task or None
        The task processing it (held so that it is not collected).
    progress : jointride.web.work.ProgressFile or None
        Where the process doing it writes its stage.
    """

    id: str
    files_total: int
    state: str = "queued"
    files_done: int = 0
    stage: str = "queued"
    file: str = ""
    result: dict[str, Any] | None = None
    status: int = 200
    finished: float | None = None
    task: Any = None
    progress: Any = None

    def to_dict(self, seen: dict[str, Any] | None = None) -> dict[str, Any]:
        """The job as ``GET /api/jobs/{id}`` answers: state, progress, and the result.

        Parameters
        ----------
        seen : dict, optional
            The stage last reported by the process doing it (``files_done``, ``stage``
            as in :data:`STAGES`, ``file``: :meth:`jointride.web.work.ProgressFile.read`);
            ignored once the job has finished.

        Returns
        -------
        dict
            ``id``, ``state``, ``files_done``, ``files_total``, ``stage``, ``file``,
            ``message`` (``"file 2 of 4: detecting joints"``), ``status`` and, once
            finished, ``result``.

        Examples
        --------
        >>> Job("x", 4, state="running", files_done=1, stage="detecting joints").to_dict()[
        ...     "message"]
        'file 2 of 4: detecting joints'
        >>> Job("x", 4).to_dict({"files_done": 2, "stage": "plots", "file": "c.erd"})[
        ...     "message"]
        'file 3 of 4: preparing plots'
        """
        if seen and self.finished is None:
            self.state = "running"
            self.files_done = int(seen.get("files_done", self.files_done))
            self.stage = STAGES.get(str(seen.get("stage")), str(seen.get("stage")))
            self.file = str(seen.get("file", ""))
        if self.state in ("queued", "running"):
            n = min(self.files_done + 1, self.files_total)
            message = f"file {n} of {self.files_total}: " + (
                self.stage if self.state == "running" else "waiting for a free worker")
        else:
            message = f"{self.files_done} of {self.files_total} files processed"
        out = {"id": self.id, "state": self.state, "files_done": self.files_done,
               "files_total": self.files_total, "stage": self.stage, "file": self.file,
               "message": message, "status": self.status}
        if self.result is not None:
            out["result"] = self.result
        return out


class JobStore:
    """The upload jobs of one app: bounded in number, expiring, ids unguessable.

    Parameters
    ----------
    max_jobs : int
        Jobs queued or running at once; a new one beyond it is refused (HTTP 503).
        Finished jobs do not count (at most :data:`MAX_FINISHED_JOBS` are kept).
    ttl : float
        Seconds a finished job is kept. [s]
    clock : callable
        Monotonic clock [s] (tests pass their own).

    Examples
    --------
    >>> store = JobStore(max_jobs=1)
    >>> job = store.new(2)
    >>> len(job.id) >= 22, store.get(job.id) is job, store.get("guess") is None
    (True, True, True)
    >>> store.new(1)
    Traceback (most recent call last):
    ...
    jointride.web.params.OptionError: too many uploads being processed (1, 1 at most); try ...
    """

    def __init__(self, max_jobs: int = MAX_JOBS, ttl: float = JOB_TTL_S,
                 clock: Callable[[], float] | None = None) -> None:
        import threading
        import time

        self.max_jobs = max_jobs
        self.ttl = ttl
        self.clock = clock or time.monotonic
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def _expire(self) -> None:
        now = self.clock()
        for key in [k for k, j in self._jobs.items()
                    if j.finished is not None and now - j.finished > self.ttl]:
            del self._jobs[key]

    def new(self, files_total: int) -> Job:
        """A new queued job.

        Parameters
        ----------
        files_total : int
            Files in its upload.

        Returns
        -------
        Job
            Held until it expires.

        Raises
        ------
        OptionError
            HTTP 503 when :attr:`max_jobs` jobs are queued or running.
        """
        import secrets

        with self._lock:
            self._expire()
            running = sum(1 for j in self._jobs.values() if j.finished is None)
            if running >= self.max_jobs:
                raise OptionError(f"too many uploads being processed ({running}, "
                                  f"{self.max_jobs} at most); try again when one has "
                                  "finished", "files", status=503)
            finished = sorted((j.finished, k) for k, j in self._jobs.items()
                              if j.finished is not None)
            for _, key in finished[: max(0, len(finished) - MAX_FINISHED_JOBS + 1)]:
                del self._jobs[key]  # the oldest results go first, not the new upload
            job = Job(secrets.token_urlsafe(16), files_total)
            self._jobs[job.id] = job
            return job

    def get(self, job_id: str) -> Job | None:
        """The job of an id, None when unknown or expired.

        Parameters
        ----------
        job_id : str
            From ``POST /api/jobs``.

        Returns
        -------
        Job or None
        """
        with self._lock:
            self._expire()
            return self._jobs.get(job_id)

    def finish(self, job: Job, body: dict[str, Any], status: int) -> None:
        """Store a job's result and start its expiry clock.

        Parameters
        ----------
        job : Job
            The job.
        body : dict
            Its result (the body of ``POST /api/profiles``).
        status : int
            200 or the error's status.

        Returns
        -------
        None
        """
        with self._lock:
            job.result, job.status = body, status
            job.state = "done" if status == 200 else "failed"
            job.stage, job.file = "", ""
            job.finished = self.clock()

    def __len__(self) -> int:
        with self._lock:
            return len(self._jobs)


def _static_dir() -> str:
    return str(files("jointride") / "web" / "static")


def _plotly_js() -> str:
    import plotly

    path = os.path.join(os.path.dirname(plotly.__file__), "package_data", "plotly.min.js")
    if not os.path.isfile(path):  # pragma: no cover - a plotly install without its bundle
        raise InputError(f"plotly.min.js not found in the plotly package ({path})")
    return path


def create_app(max_upload_bytes: int = DEFAULT_MAX_UPLOAD, temp_root: str | None = None,
               hosts: list[str] | None = None, long_workers: int | None = None,
               read_timeout: float | None = None) -> Any:
    """The FastAPI application: the two pages, their static files and the JSON API.

    Parameters
    ----------
    max_upload_bytes : int
        Largest upload accepted; larger ones get HTTP 413. [bytes]
    temp_root : str, optional
        Parent of the per-request temporary directories [default: the system's].
    hosts : list of str, optional
        ``Host`` names answered (:func:`jointride.web.security.allowed_hosts`; ``["*"]``:
        any) [default: the loopback names, and ``testserver`` of the test client].
    long_workers : int, optional
        Worker processes of sweeps, uploads and reports (``jointride serve
        --long-workers``; 0: the server's threads) [default: one fewer than the cores,
        at least one: :func:`jointride.web.work.default_processes`].
    read_timeout : float, optional
        Grace of a request body before it must keep up
        :data:`jointride.web.security.BODY_MIN_RATE` (``jointride serve
        --read-timeout``) [default :data:`jointride.web.security.READ_TIMEOUT_S`]. [s]

    Returns
    -------
    fastapi.FastAPI
        Serve it with uvicorn (``jointride serve``).

    Examples
    --------
    >>> from fastapi.testclient import TestClient
    >>> client = TestClient(create_app())
    >>> client.get("/api/joint", params={"fault": "3mm", "no_time_domain": "true"}).json()[
    ...     "fault_mm"]
    3.0
    >>> client.get("/api/joint", params={"fault": "3"}).status_code
    422
    """
    from fastapi import FastAPI, Request
    from fastapi.responses import FileResponse, JSONResponse, RedirectResponse, Response
    from fastapi.staticfiles import StaticFiles

    from .work import ProgressFile, WorkPools, default_processes, json_body

    # quick model cases run in the server's threads (one per core); sweeps, uploads and
    # reports in worker processes (one fewer than the cores), so that they neither hold
    # the interpreter lock the model cases need nor take the last core (jointride.web.work)
    work = WorkPools(default_processes() if long_workers is None else long_workers)
    from .security import READ_TIMEOUT_S

    read_timeout = READ_TIMEOUT_S if read_timeout is None else read_timeout

    if not (isinstance(max_upload_bytes, int) and max_upload_bytes > 0):
        raise InputError(f"max_upload_bytes={max_upload_bytes!r}: expected a whole number of "
                         "bytes > 0")
    from contextlib import asynccontextmanager

    @asynccontextmanager
    async def lifespan(_: Any) -> Any:
        work.warm()  # the worker processes start with the server, not with its first sweep
        yield
        from .work import close_pools

        close_pools()

    app = FastAPI(docs_url=None, redoc_url=None,  # their pages load scripts from a CDN
                  lifespan=lifespan,
                  title="jointride", summary="Joint model and measured profiles: the JSON API "
                  "behind the joint calculator and the profile report.",
                  description="Values take units as on the command line (`fault=3mm`, "
                  "`speed=50mph`); an invalid value gets HTTP 422 with the command line's "
                  "message in `detail` and the option in `field`.")
    from .security import BodyDeadlineMiddleware, GuardMiddleware, allowed_hosts

    app.add_middleware(BodyDeadlineMiddleware, grace=read_timeout)  # inside the guard
    app.add_middleware(GuardMiddleware, hosts=hosts if hosts is not None else [
        *allowed_hosts("127.0.0.1"), "testserver"])
    static = _static_dir()
    plotly_path = _plotly_js()
    error_doc = {"description": "Invalid value: `detail` is the command line's one-line "
                 "message, `field` the option it names."}

    @app.exception_handler(OptionError)
    async def _option_error(request: Request, exc: OptionError) -> JSONResponse:
        return JSONResponse({"detail": exc.message, "field": exc.field}, status_code=exc.status)

    def items(request: Request) -> list[tuple[str, str]]:
        return list(request.query_params.multi_items())

    def joint_params(skip: tuple[str, ...] = ()) -> dict[str, Any]:
        return {"parameters": openapi_parameters(schema.JOINT, skip)}

    @app.get("/api/joint", openapi_extra=joint_params(), responses={422: error_doc},
             tags=["joint model"])
    async def api_joint(request: Request) -> Any:
        """The document of `jointride joint --json`: IRI three ways (Eq. 12, exact, E1926),
        sigma_J (Eq. 9), PSI (Eq. 10) and, with `base_road`, the IRI increase and PSI loss."""
        return await work.model(joint_document, items(request))

    @app.get("/api/joint/workbook", openapi_extra=joint_params(("no_time_domain",)),
             response_class=Response, tags=["joint model"],
             responses={200: {"content": {XLSX_MEDIA: {}}, "description": "The workbook of "
                              "`jointride joint ... --xlsx FILE` (`jointride-joint.xlsx`)."},
                         422: error_doc})
    async def api_joint_workbook(request: Request) -> Any:
        """The live workbook of `jointride joint ... --xlsx FILE` for the same options: the
        inputs in cells, every result a formula of them (Eqs. 3-4, 9, 10, 12, the base
        road, the fault sweep)."""
        data = await work.long(joint_workbook_bytes, items(request))
        return Response(data, media_type=XLSX_MEDIA, headers={
            "Content-Disposition": 'attachment; filename="jointride-joint.xlsx"'})

    @app.get("/api/max-fault", openapi_extra={"parameters": openapi_parameters(
        schema.MAX_FAULT)}, responses={422: error_doc}, tags=["joint model"])
    async def api_max_fault(request: Request) -> Any:
        """The document of `jointride max-fault --json`: the largest fault that keeps
        `target` within `limit` (the QC/QA inverse)."""
        return await work.model(max_fault_document, items(request))

    sweep_params = [{"name": "parameter", "in": "query", "required": True,
                     "description": "The swept parameter.", "schema": {"type": "string"}},
                    *openapi_parameters((*schema.SWEEP, schema.UNITS_OPTION))]

    @app.get("/api/sweep", openapi_extra={"parameters": sweep_params},
             responses={422: error_doc}, tags=["joint model"])
    async def api_sweep(request: Request) -> Any:
        """The document of `jointride sweep PARAMETER --json`: one row per value (the
        paper's Figures 3 and 4 for `parameter=fault`)."""
        return Response(await work.long(json_body, sweep_document_of, items(request)),
                        media_type="application/json")

    @app.get("/api/joint/shape", openapi_extra=joint_params(), responses={422: error_doc},
             tags=["joint model"])
    async def api_shape(request: Request) -> Any:
        """The profile the tire follows, two periods (`distance_m`, `elevation_mm`)."""
        return await work.model(joint_shape, items(request))

    @app.get("/api/joint/response", openapi_extra=joint_params(), responses={422: error_doc},
             tags=["joint model"])
    async def api_response(request: Request) -> Any:
        """The vehicle's sprung-mass response |Hs| (Eq. 6) and jerk gain, with the
        profile's harmonics at the speed and each one's jerk (Eq. 9)."""
        return await work.model(joint_response, items(request))

    upload_doc = {
        "requestBody": {"required": True, "content": {"multipart/form-data": {"schema": {
            "type": "object", "required": ["files"],
            "properties": {"files": {"type": "array", "items": {"type": "string",
                                                               "format": "binary"},
                                     "description": "ERD, PRO or CSV/text profiles."},
                           **{p["name"]: {**p["schema"], "description": p["description"]}
                              for c in ("iri", "faults") for p in _profile_params(c)}}}}}},
    }

    @app.post("/api/profiles", openapi_extra=upload_doc, tags=["measured profiles"],
              responses={413: {"description": "Upload above the size limit."},
                         422: {"description": "Invalid option value or malformed file: "
                               "`detail` names the file, line and problem; the documents "
                               "of the other files are in the body."}})
    async def api_profiles(request: Request) -> Any:
        """The documents of `jointride iri --json` (`iri`) and `jointride faults --json`
        (`faults`) of the uploaded files, with decimated plot series (`plots`)."""
        with tempfile.TemporaryDirectory(prefix="jointride-upload-", dir=temp_root) as tmp:
            form = await receive_upload(request, tmp, max_upload_bytes)
            body, error = await work.long(profile_documents_json, tmp, form)
        return Response(body, status_code=422 if error else 200, media_type="application/json")

    report_props: dict[str, Any] = {
        "report": {"type": "string", "enum": ["iri", "faults"], "default": "iri",
                   "description": "The command whose report it is."},
        "files": {"type": "array", "items": {"type": "string", "format": "binary"},
                  "description": "ERD, PRO or CSV/text profiles."},
        **{p["name"]: {**p["schema"], "description": p["description"]}
           for c in ("iri", "faults") for p in _profile_params(c)}}
    report_doc = {"requestBody": {"required": True, "content": {"multipart/form-data": {
        "schema": {"type": "object", "required": ["files"], "properties": report_props}}}}}

    def _private_dir() -> str:
        return tempfile.mkdtemp(prefix="jointride-upload-", dir=temp_root)  # mode 0700

    @app.post("/api/reports/{kind}", openapi_extra=report_doc, tags=["measured profiles"],
              response_class=FileResponse,
              responses={200: {"content": {m: {} for m, _ in REPORT_KINDS.values()} | {
                  "application/zip": {}}, "description": "The workbook, the PDF, or (several "
                  "files, kind=pdf) a zip of one PDF per file."},
                  413: {"description": "Upload above the size limit."},
                  422: {"description": "Invalid option or malformed file: `detail` is the "
                        "command line's message (file, line, problem)."}})
    async def api_report(kind: str, request: Request) -> Any:
        """The report of `jointride iri|faults FILES --xlsx FILE` (`kind=xlsx`) or `--pdf`
        (`kind=pdf`) for the uploaded files and options (form field `report`: `iri` or
        `faults`), written in the request's private directory and streamed back; the
        directory is removed once sent. Files that cannot be processed are left out and
        named, with their one-line errors, in the `X-Jointride-Failed` header (a JSON
        list); 422 when no file can be."""
        from starlette.background import BackgroundTask

        if kind not in REPORT_KINDS:
            raise OptionError(f"kind={kind!r}: expected xlsx or pdf (/api/reports/xlsx, "
                              "/api/reports/pdf)", "kind", status=404)
        tmp = _private_dir()
        try:
            form = await receive_upload(request, tmp, max_upload_bytes)
            path, media, name, failed = await work.long(profile_report, tmp, form, kind)
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise
        return FileResponse(path, media_type=media, filename=name, headers=failed_header(failed),
                            background=BackgroundTask(shutil.rmtree, tmp, ignore_errors=True))

    jobs = JobStore()
    app.state.jobs = jobs

    @app.post("/api/jobs", openapi_extra=upload_doc, tags=["measured profiles"],
              status_code=202,
              responses={202: {"description": "Accepted: `id` and `url` of the job; "
                               "`GET /api/jobs/{id}` gives its progress, then its result."},
                         413: {"description": "Upload above the size limit."},
                         503: {"description": "Too many uploads in progress."}})
    async def api_jobs(request: Request) -> Any:
        """`POST /api/profiles` in the background: the upload is received, then processed
        in the server's thread pool while `GET /api/jobs/{id}` reports the file and stage
        (`file 2 of 4: detecting joints`); its `result` is then the body of
        `POST /api/profiles`."""
        import asyncio

        tmp = _private_dir()
        try:
            form = await receive_upload(request, tmp, max_upload_bytes)
            job = jobs.new(len(form.uploads))
        except BaseException:
            shutil.rmtree(tmp, ignore_errors=True)
            raise

        job.progress = ProgressFile(os.path.join(tmp, "progress.json"))

        async def work_on() -> None:
            try:
                body, error = await work.long(profile_documents, tmp, form, job.progress)
                result, status = (({"detail": error, "field": "files", **body}, 422) if error
                                  else (body, 200))
            except OptionError as exc:
                result, status = {"detail": exc.message, "field": exc.field}, exc.status
            except Exception as exc:  # noqa: BLE001 - reported to the job's owner
                result, status = {"detail": f"{type(exc).__name__}: {exc}", "field": ""}, 500
            finally:
                job.to_dict(job.progress.read())  # its last stage, before its files go
                shutil.rmtree(tmp, ignore_errors=True)  # gone before the result is shown
            jobs.finish(job, result, status)

        job.task = asyncio.get_running_loop().create_task(work_on())
        return JSONResponse({"id": job.id, "url": f"/api/jobs/{job.id}",
                             "files_total": job.files_total}, status_code=202)

    @app.get("/api/jobs/{job_id}", tags=["measured profiles"],
             responses={404: {"description": "No such job (unknown or expired)."}})
    async def api_job(job_id: str) -> Any:
        """A job's `state` (queued, running, done, failed), `files_done` of `files_total`,
        `stage` and `message`; once finished, `result` (the body of `POST /api/profiles`)
        and `status` (the HTTP status it would have had). Finished jobs are kept 10 min."""
        job = jobs.get(job_id)
        if job is None:
            raise OptionError(f"job {job_id[:40]!r}: no such job (unknown, or finished more "
                              f"than {JOB_TTL_S / 60:g} min ago)", "id", status=404)
        return job.to_dict(job.progress.read() if job.progress is not None else None)

    @app.get("/api/example-profile", tags=["measured profiles"],
             response_class=FileResponse)
    async def example_profile() -> Any:
        """The built-in example profile (ERD, 500 m of jointed concrete, 4.5 m slabs)."""
        from ..demo import example_profile_path

        return FileResponse(example_profile_path(), media_type="text/plain",
                            filename="example_jcp.erd")

    @app.get("/", include_in_schema=False)
    async def index() -> Any:
        return RedirectResponse("/joint")

    @app.get("/joint", include_in_schema=False)
    async def joint_page() -> Any:
        return FileResponse(os.path.join(static, "joint.html"))

    @app.get("/docs", include_in_schema=False)
    async def api_page() -> Any:
        return FileResponse(os.path.join(static, "api.html"))

    @app.get("/profiles", include_in_schema=False)
    async def profiles_page() -> Any:
        return FileResponse(os.path.join(static, "profiles.html"))

    @app.get("/static/plotly.min.js", include_in_schema=False)
    async def plotly_js() -> Any:
        return FileResponse(plotly_path, media_type="text/javascript")

    app.mount("/static", StaticFiles(directory=static), name="static")
    return app


def _profile_params(command: str) -> list[dict]:
    return openapi_parameters(schema.IRI if command == "iri" else schema.FAULTS)


__all__ = ["DEFAULT_MAX_UPLOAD", "JOB_TTL_S", "MAX_JOBS", "REPORT_KINDS", "STAGES", "Job",
           "JobStore", "OptionError", "profile_report", "Upload", "UploadForm", "create_app",
           "FAILED_HEADER", "XLSX_MEDIA", "display_name", "failed_header", "field_of",
           "joint_document", "joint_response", "joint_shape", "joint_workbook_bytes",
           "max_fault_document", "profile_documents", "profile_documents_json",
           "receive_upload", "sweep_document_of", "upload_id"]
