"""The browser app's JSON API and pages: :func:`create_app` (FastAPI), and its parts' names.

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

The parts: :mod:`jointride.web.params` (request values, the option schema's),
:mod:`jointride.web.model` (the joint model's documents), :mod:`jointride.web.uploads`
(multipart bodies, the profiles' documents and reports), :mod:`jointride.web.jobs`
(background uploads), :mod:`jointride.web.work` (threads and worker processes),
:mod:`jointride.web.security` (guards, read timeouts), :mod:`jointride.web.app` (the
routes).  This module gathers their public names.
"""

from __future__ import annotations

from .app import DEFAULT_MAX_UPLOAD, create_app
from .jobs import JOB_TTL_S, MAX_JOBS, Job, JobStore
from .model import (
    XLSX_MEDIA,
    joint_document,
    joint_response,
    joint_shape,
    joint_workbook_bytes,
    max_fault_document,
    sweep_document_of,
)
from .params import OptionError, field_of
from .uploads import (
    FAILED_HEADER,
    REPORT_KINDS,
    STAGES,
    Upload,
    UploadForm,
    display_name,
    failed_header,
    profile_documents,
    profile_documents_json,
    profile_report,
    receive_upload,
    upload_id,
)

__all__ = ["DEFAULT_MAX_UPLOAD", "FAILED_HEADER", "JOB_TTL_S", "MAX_JOBS", "REPORT_KINDS",
           "STAGES", "XLSX_MEDIA", "Job", "JobStore", "OptionError", "Upload", "UploadForm",
           "create_app", "display_name", "failed_header", "field_of", "joint_document",
           "joint_response", "joint_shape", "joint_workbook_bytes", "max_fault_document",
           "profile_documents", "profile_documents_json", "profile_report", "receive_upload",
           "sweep_document_of", "upload_id"]
