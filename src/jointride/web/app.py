"""The browser app: :func:`create_app` (FastAPI), its routes, pages and middleware.

The routes only parse requests (:mod:`jointride.web.params`, :mod:`jointride.web.uploads`),
call the documents' functions (:mod:`jointride.web.model`, :mod:`jointride.web.uploads`)
where the work belongs (:mod:`jointride.web.work`: model cases in threads, long work in
worker processes) and send the answers; :mod:`jointride.web.security` guards them.
"""

# no ``from __future__ import annotations``: FastAPI reads the routes' annotations
# (``Request``, imported in create_app) as objects
import os
import shutil
import tempfile
from importlib.resources import files
from typing import Any

from .. import params as schema
from ..errors import InputError
from .jobs import JOB_TTL_S, JobStore
from .model import (
    XLSX_MEDIA,
    joint_document,
    joint_response,
    joint_shape,
    joint_workbook_bytes,
    max_fault_document,
    sweep_document_of,
)
from .params import OptionError, openapi_parameters
from .uploads import (
    REPORT_KINDS,
    failed_header,
    profile_documents,
    profile_documents_json,
    profile_report,
    receive_upload,
)

#: Default upload limit: 500 MB (the ``--max-upload`` default of ``jointride serve``). [bytes]
DEFAULT_MAX_UPLOAD = 500 * 10**6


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



__all__ = ["DEFAULT_MAX_UPLOAD", "create_app"]
