"""Reports and background jobs of the web API: the CLI's workbook and PDF, upload progress;
the joint calculator's workbook, upload ids and reports of the files that succeeded."""

import io
import json
import os
import shutil
import time
import zipfile
from importlib.resources import files

import numpy as np
import pypdfium2 as pdfium
import pytest
from fastapi.testclient import TestClient
from openpyxl import load_workbook

from jointride.cli import main
from jointride.export.joint_workbook import INPUTS
from jointride.web.api import (
    FAILED_HEADER,
    JobStore,
    OptionError,
    UploadForm,
    create_app,
    profile_documents,
)

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")
#: Standard deviation of a page's grey levels (0-255) above which it is not blank: a white
#: page is 0, the sparsest page of these reports (a short notes page) is above 5.
NOT_BLANK = 2.0
BAD_CSV = b"distance_m,elevation_m\n0,0\n0.25,x\n"
#: The joint calculator's starting case (README "Examples"), as query items.
README_CASE = {"slab_length": "4.5m", "joint_width": "10mm", "fault": "3mm",
               "pattern": "alternating", "contact_length": "150mm", "speed": "80km/h",
               "vehicle": "golden-car", "base_road": "1.0m/km"}


@pytest.fixture()
def client(tmp_path):
    root = tmp_path / "uploads"
    root.mkdir()
    # as a context manager: one event loop for all requests, which a background job needs
    with TestClient(create_app(temp_root=str(root))) as http:
        yield http, root


def example_bytes():
    with open(EXAMPLE, "rb") as fh:
        return fh.read()


def sheet_values(data_or_path):
    """Every sheet's cell values; the summary's time of writing left out (it differs)."""
    wb = load_workbook(io.BytesIO(data_or_path) if isinstance(data_or_path, bytes)
                       else data_or_path)
    out = {}
    for ws in wb.worksheets:
        rows = [list(r) for r in ws.iter_rows(values_only=True)]
        if ws.title == "summary":
            rows = [r for r in rows if r[0] != "written (UTC)"]
        out[ws.title] = (rows, len(ws._images))
    return out


def cli_in(tmp_path, *args, names=("example_jcp.erd",)):
    """Run the CLI in a directory holding the example under ``names`` (as the upload)."""
    work = tmp_path / "cli"
    work.mkdir(exist_ok=True)
    for n in names:
        shutil.copy(EXAMPLE, work / n)
    cwd = os.getcwd()
    os.chdir(work)
    try:
        code = main([*args, "-q", "--workers", "1"])
    finally:
        os.chdir(cwd)
    assert code == 0
    return work


@pytest.mark.parametrize(("command", "opts", "cli_opts"), [
    ("iri", {"threshold": "2.5m/km", "segment_length": "50m"},
     ["--threshold", "2.5m/km", "--segment-length", "50m"]),
    ("faults", {"section_length": "0.1mi", "units": "us"},
     ["--section-length", "0.1mi", "--units", "us"]),
])
def test_workbook_is_the_clis(client, tmp_path, capsys, command, opts, cli_opts):
    http, root = client
    got = http.post("/api/reports/xlsx", data={"report": command, **opts},
                    files=[("files", ("example_jcp.erd", example_bytes()))])
    assert got.status_code == 200, got.text
    assert got.headers["content-type"].startswith("application/vnd.openxmlformats")
    assert f'filename="jointride-{command}.xlsx"' in got.headers["content-disposition"]
    work = cli_in(tmp_path, command, "example_jcp.erd", *cli_opts, "--xlsx", "cli.xlsx")
    capsys.readouterr()
    api, cli = sheet_values(got.content), sheet_values(str(work / "cli.xlsx"))
    assert api.keys() == cli.keys() and "plots" in api
    for name in cli:  # value for value: the same records written by the same code
        assert api[name] == cli[name], name
    assert api["plots"][1] >= 1  # the plots are embedded as on the CLI (<= 20 files)
    assert os.listdir(root) == []  # the private directory went with the response


def test_workbook_of_two_files(client, tmp_path, capsys):
    http, root = client
    up = [("files", ("a.erd", example_bytes())), ("files", ("b.erd", example_bytes()))]
    got = http.post("/api/reports/xlsx", data={"report": "faults", "model": "false"}, files=up)
    assert got.status_code == 200, got.text
    work = cli_in(tmp_path, "faults", "a.erd", "b.erd", "--no-model", "--xlsx", "cli.xlsx",
                  names=("a.erd", "b.erd"))
    capsys.readouterr()
    api, cli = sheet_values(got.content), sheet_values(str(work / "cli.xlsx"))
    assert api == cli
    sources = {r[0] for r in api["files"][0][1:]}
    assert sources == {"a.erd", "b.erd"}  # the uploaded names, never the server's
    assert os.listdir(root) == []


def pages(data):
    doc = pdfium.PdfDocument(data)
    try:
        return [np.asarray(doc[i].render(scale=0.5).to_pil().convert("L"), dtype=float)
                for i in range(len(doc))]
    finally:
        doc.close()


@pytest.mark.parametrize("command", ["iri", "faults"])
def test_pdf_renders_and_matches_the_cli(client, tmp_path, capsys, command):
    http, root = client
    got = http.post("/api/reports/pdf", data={"report": command},
                    files=[("files", ("I-35 NB.erd", example_bytes()))])
    assert got.status_code == 200, got.text
    assert got.headers["content-type"] == "application/pdf"
    assert "I-35%20NB.pdf" in got.headers["content-disposition"]
    api = pages(got.content)
    assert all(p.std() > NOT_BLANK for p in api)
    work = cli_in(tmp_path, command, "I-35 NB.erd", "--pdf", "cli.pdf", names=("I-35 NB.erd",))
    capsys.readouterr()
    cli = pages((work / "cli.pdf").read_bytes())
    # the same pages: same count and size, same drawing (the PDF's own creation
    # date differs, not what is drawn; renders of the same page are pixel-identical)
    assert len(api) == len(cli) >= 2
    for a, c in zip(api, cli, strict=True):
        assert a.shape == c.shape and np.array_equal(a, c)
    assert os.listdir(root) == []


def test_pdf_of_several_files_is_a_zip(client):
    http, root = client
    up = [("files", ("run.erd", example_bytes())), ("files", ("run.erd", example_bytes()))]
    got = http.post("/api/reports/pdf", data={"report": "iri"}, files=up)
    assert got.status_code == 200, got.text
    assert got.headers["content-type"] == "application/zip"
    with zipfile.ZipFile(io.BytesIO(got.content)) as zf:
        assert zf.namelist() == ["run.pdf", "run-2.pdf"]  # as --pdf DIR names them
        assert all(p.std() > NOT_BLANK for p in pages(zf.read("run.pdf")))
    assert os.listdir(root) == []


def test_report_errors_are_422(client):
    http, root = client
    bad = b"distance_m,elevation_m\n0,0.001\n0.25,abc\n0.5,0.002\n"
    got = http.post("/api/reports/xlsx", files=[("files", ("bad.csv", bad))])
    assert got.status_code == 422
    assert got.json()["detail"].startswith("bad.csv: FormatError: bad.csv, line 3: ")
    assert "upload-" not in got.text
    got = http.post("/api/reports/pdf", data={"segment_length": "100"},
                    files=[("files", ("a.erd", example_bytes()))])
    assert got.status_code == 422 and got.json()["field"] == "segment_length"
    assert "no unit" in got.json()["detail"]
    got = http.post("/api/reports/xlsx", data={"report": "compare"},
                    files=[("files", ("a.erd", example_bytes()))])
    assert got.status_code == 422 and got.json()["field"] == "report"
    got = http.post("/api/reports/docx", files=[("files", ("a.erd", example_bytes()))])
    assert got.status_code == 404 and got.json()["field"] == "kind"
    assert os.listdir(root) == []


# --------------------------------------------------------------------------- jobs


def wait(http, url, timeout=120.0):
    """Poll a job until it finishes; the states seen on the way."""
    seen = []
    deadline = time.monotonic() + timeout  # the example takes seconds; minutes under load
    while time.monotonic() < deadline:
        doc = http.get(url).json()
        seen.append(doc)
        if doc["state"] in ("done", "failed"):
            return seen
        time.sleep(0.05)
    raise AssertionError(f"job not finished in {timeout} s: {seen[-1]}")


def test_job_gives_the_synchronous_result(client):
    http, root = client
    up = [("files", ("a.erd", example_bytes())), ("files", ("b.erd", example_bytes()))]
    opts = {"section_length": "0.1mi"}
    sync = http.post("/api/profiles", data=opts, files=up).json()
    got = http.post("/api/jobs", data=opts, files=up)
    assert got.status_code == 202, got.text
    job = got.json()
    assert job["files_total"] == 2 and job["url"] == f"/api/jobs/{job['id']}"
    assert len(job["id"]) >= 22  # 16 random bytes, url-safe base64
    seen = wait(http, job["url"])
    last = seen[-1]
    assert last["state"] == "done" and last["status"] == 200 and last["files_done"] == 2
    assert last["result"] == sync
    assert os.listdir(root) == []  # the job's directory went when it finished
    for doc in seen[:-1]:
        assert doc["state"] in ("queued", "running") and "result" not in doc


def test_job_with_a_bad_file_fails_with_the_message(client):
    http, _ = client
    up = [("files", ("good.erd", example_bytes())), ("files", ("empty.csv", b""))]
    job = http.post("/api/jobs", data={"model": "false"}, files=up).json()
    last = wait(http, job["url"])[-1]
    assert last["state"] == "failed" and last["status"] == 422
    assert last["result"]["detail"].startswith("empty.csv: ")
    assert [f["source"] for f in last["result"]["iri"]["files"]] == ["good.erd"]
    job = http.post("/api/jobs", data={"segment_length": "100"},
                    files=[("files", ("a.erd", b"x"))]).json()
    last = wait(http, job["url"])[-1]
    assert last["status"] == 422 and last["result"]["field"] == "segment_length"


def test_unknown_job_is_404(client):
    http, _ = client
    got = http.get("/api/jobs/not-a-job")
    assert got.status_code == 404 and got.json()["field"] == "id"


def test_jobs_belong_to_their_app(tmp_path):
    a, b = create_app(temp_root=str(tmp_path)), create_app(temp_root=str(tmp_path))
    assert a.state.jobs is not b.state.jobs
    job = a.state.jobs.new(1)
    assert b.state.jobs.get(job.id) is None


def test_job_store_is_bounded_and_expires():
    now = [0.0]
    store = JobStore(max_jobs=2, ttl=10.0, clock=lambda: now[0])
    j1, j2 = store.new(1), store.new(1)
    assert j1.id != j2.id
    with pytest.raises(OptionError) as err:
        store.new(1)
    assert err.value.status == 503
    store.finish(j1, {"x": 1}, 200)
    now[0] = 10.0  # kept for the whole ttl
    assert store.get(j1.id) is j1 and j1.to_dict()["result"] == {"x": 1}
    now[0] = 10.5  # expired: its place is free, a running job never expires
    j3 = store.new(3)
    assert store.get(j1.id) is None and store.get(j2.id) is j2 and len(store) == 2
    assert j3.to_dict()["message"] == "file 1 of 3: waiting for a free worker"


def test_progress_reports_each_file_and_stage(tmp_path):
    for i in range(2):
        shutil.copy(EXAMPLE, tmp_path / f"upload-{i}.erd")
    from jointride.web.api import Upload

    form = UploadForm([("model", "false")], [Upload("a.erd", "upload-0.erd"),
                                               Upload("b.erd", "upload-1.erd")])
    calls = []
    body, error = profile_documents(str(tmp_path), form, lambda *a: calls.append(a))
    assert error == ""
    assert calls == [(0, 2, "iri", "a.erd"), (0, 2, "faults", "a.erd"), (0, 2, "plots", "a.erd"),
                     (1, 2, "iri", "b.erd"), (1, 2, "faults", "b.erd"), (1, 2, "plots", "b.erd"),
                     (2, 2, "done", "")]
    assert [f["source"] for f in body["faults"]["files"]] == ["a.erd", "b.erd"]


def test_openapi_documents_reports_and_jobs(client):
    http, _ = client
    paths = http.get("/openapi.json").json()["paths"]
    report = paths["/api/reports/{kind}"]["post"]
    props = report["requestBody"]["content"]["multipart/form-data"]["schema"]["properties"]
    assert props["report"]["enum"] == ["iri", "faults"] and "section_length" in props
    assert {"413", "422"} <= set(report["responses"])
    assert "202" in paths["/api/jobs"]["post"]["responses"]
    assert "404" in paths["/api/jobs/{job_id}"]["get"]["responses"]


def test_many_files_keep_their_own_names(client):
    """upload-10 is not upload-1 followed by 0; a name like a stored one is left alone."""
    http, root = client
    up = [("files", (f"road {100 - i}", b"")) for i in range(11)]
    up[1] = ("files", ("upload-10", b""))  # the client's name for file 1
    got = http.post("/api/profiles", files=up, data={"model": "false"})
    assert got.status_code == 422
    heads = [e.split(":")[0] for e in got.json()["errors"]]
    assert heads == ["road 100", "upload-10", *[f"road {100 - i}" for i in range(2, 11)]]
    assert os.listdir(root) == []


# ------------------------------------------------------------------ the calculator's workbook


def cell(wb, key):
    sheet, ref = INPUTS[key].split("!")
    return wb[sheet.strip("'")][ref.replace("$", "")].value


def all_cells(wb):
    return {ws.title: [list(r) for r in ws.iter_rows(values_only=True)] for ws in wb.worksheets}


# --------------------------------------------------------------------------- workbook


def test_joint_workbook_is_the_clis(client, tmp_path):
    """GET /api/joint/workbook: the inputs of the query in the cells, the CLI's book."""
    http, _ = client
    got = http.get("/api/joint/workbook", params=README_CASE)
    assert got.status_code == 200, got.text
    assert got.headers["content-type"] == (
        "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet")
    assert 'filename="jointride-joint.xlsx"' in got.headers["content-disposition"]
    wb = load_workbook(io.BytesIO(got.content))
    # the input cells are the query's values in the sheet's units (m, mm, km/h)
    expected = {"SlabLength": 4.5, "JointWidthMM": 10.0, "FaultMM": 3.0,
                "Pattern": "alternating", "ContactFrom": "contact length",
                "ContactMM": 150.0, "SpeedKMH": 80.0, "IRISpeedKMH": 80.0,
                "Jerk_k1": 653.0, "Jerk_k2": 63.3, "Jerk_c": 6.0, "Jerk_mu": 0.15,
                "BaseKind": "IRI", "BaseIRI": 1.0}
    for key, value in expected.items():
        assert cell(wb, key) == pytest.approx(value, rel=1e-12) if isinstance(value, float) \
            else cell(wb, key) == value, key
    path = tmp_path / "cli.xlsx"
    args = [f"--{k.replace('_', '-')}={v}" for k, v in README_CASE.items()]
    assert main(["joint", *args, "--no-time-domain", "--xlsx", str(path)]) == 0
    assert all_cells(wb) == all_cells(load_workbook(path))  # formula for formula


@pytest.mark.parametrize(("query", "field"), [
    ({"fault": "3"}, "fault"),
    ({"contact_length": "5mm"}, "contact_length"),
    ({"base_road": "Z"}, "base_road"),
])
def test_joint_workbook_bad_input_is_the_clis_422(client, capsys, query, field):
    http, _ = client
    got = http.get("/api/joint/workbook", params=query)
    assert got.status_code == 422
    body = got.json()
    args = [f"--{k.replace('_', '-')}={v}" for k, v in query.items()]
    assert main(["joint", *args]) == 2
    line = capsys.readouterr().err.strip().removeprefix("jointride: error: ")
    assert body["detail"] == line and "\n" not in line
    assert body["field"] == field


def test_joint_workbook_refuses_the_cli_path_option(client):
    http, _ = client
    got = http.get("/api/joint/workbook", params={"xlsx": "/tmp/x.xlsx"})
    assert got.status_code == 422 and got.json()["field"] == "xlsx"


# --------------------------------------------------------------------------- upload ids


def cli_iri(tmp_path, capsys, name, data):
    path = tmp_path / name
    path.write_bytes(data)
    assert main(["iri", str(path), "--json", "--workers", "1", "-q"]) == 0
    doc = json.loads(capsys.readouterr().out)
    return doc["files"][0]["channels"]


def test_same_base_name_gets_its_own_id_and_records(client, tmp_path, capsys,
                                                     doubled_example):
    """run1/profile.erd and run2/profile.erd: one id each; records and plots by id."""
    http, root = client
    one, two = example_bytes(), doubled_example
    got = http.post("/api/profiles", data={"model": "false"},
                    files=[("files", ("run1/profile.erd", one)),
                           ("files", ("run2/profile.erd", two))])
    assert got.status_code == 200, got.text
    body = got.json()
    ups = body["uploads"]
    assert [u["name"] for u in ups] == ["profile.erd", "profile.erd"]
    assert [u["size_bytes"] for u in ups] == [len(one), len(two)]
    ids = [u["upload_id"] for u in ups]
    assert len(set(ids)) == 2 and all(u["ok"] and u["errors"] == [] for u in ups)
    for command in ("iri", "faults"):
        assert [f["upload_id"] for f in body[command]["files"]] == ids
    assert [p["upload_id"] for p in body["plots"]] == ids
    by_id = {f["upload_id"]: f["channels"] for f in body["iri"]["files"]}
    for uid, (name, data) in zip(ids, (("a.erd", one), ("b.erd", two)), strict=True):
        cli = cli_iri(tmp_path, capsys, name, data)
        for ch in ("LWP", "RWP"):
            assert by_id[uid][ch]["iri_m_per_km"] == cli[ch]["iri_m_per_km"], (uid, ch)
    # IRI is linear in the profile: the doubled file's is twice the other's
    for ch in ("LWP", "RWP"):
        assert by_id[ids[1]][ch]["iri_m_per_km"] == pytest.approx(
            2 * by_id[ids[0]][ch]["iri_m_per_km"], rel=1e-9)
    plots = {p["upload_id"]: p for p in body["plots"]}
    z1 = plots[ids[0]]["profile"]["LWP"]["elevation_mm"]
    z2 = plots[ids[1]]["profile"]["LWP"]["elevation_mm"]
    assert z2 == pytest.approx([2 * z for z in z1], rel=1e-12)  # the plot is its own file's
    assert os.listdir(root) == []


def test_failed_upload_is_listed_with_its_id(client):
    http, _ = client
    got = http.post("/api/profiles", data={"model": "false"},
                    files=[("files", ("good.erd", example_bytes())),
                           ("files", ("bad.csv", BAD_CSV))])
    assert got.status_code == 422
    ups = got.json()["uploads"]
    assert [(u["name"], u["ok"]) for u in ups] == [("good.erd", True), ("bad.csv", False)]
    assert len(ups[1]["errors"]) == 1
    assert ups[1]["errors"][0].startswith("bad.csv: FormatError: bad.csv, line 3: ")
    assert [f["upload_id"] for f in got.json()["iri"]["files"]] == [ups[0]["upload_id"]]


# ----------------------------------------------------- reports of the files that succeeded


def test_workbook_of_the_files_that_succeeded(client, tmp_path, capsys):
    """One bad file: the report of the others, the bad one named in the header and sheet."""
    http, root = client
    got = http.post("/api/reports/xlsx", data={"report": "iri"},
                    files=[("files", ("good.erd", example_bytes())),
                           ("files", ("bad.csv", BAD_CSV))])
    assert got.status_code == 200, got.text
    failed = json.loads(got.headers[FAILED_HEADER])
    assert len(failed) == 1
    assert failed[0].startswith("bad.csv: FormatError: bad.csv, line 3: ")
    api = sheet_values(got.content)
    assert {r[0] for r in api["files"][0][1:]} == {"good.erd"}
    # the command line given the same two files writes the same book (and exits 1)
    work = tmp_path / "cli"
    work.mkdir()
    shutil.copy(EXAMPLE, work / "good.erd")
    (work / "bad.csv").write_bytes(BAD_CSV)
    cwd = os.getcwd()
    os.chdir(work)
    try:
        with pytest.raises(SystemExit) as exited:  # a failed file: exit status 1
            main(["iri", "good.erd", "bad.csv", "--xlsx", "cli.xlsx", "-q", "--workers", "1"])
        assert exited.value.code == 1
    finally:
        os.chdir(cwd)
    capsys.readouterr()
    assert api == sheet_values(str(work / "cli.xlsx"))
    assert ["failed: bad.csv", failed[0].split(": ", 1)[1], None] in api["summary"][0]
    assert os.listdir(root) == []


def test_pdf_of_the_files_that_succeeded(client):
    http, root = client
    got = http.post("/api/reports/pdf", data={"report": "faults"},
                    files=[("files", ("bad.csv", BAD_CSV)),
                           ("files", ("good.erd", example_bytes()))])
    assert got.status_code == 200, got.text
    assert got.headers["content-type"] == "application/pdf"
    assert 'filename="good.pdf"' in got.headers["content-disposition"]
    assert got.content[:5] == b"%PDF-"
    assert json.loads(got.headers[FAILED_HEADER])[0].startswith("bad.csv: FormatError: ")
    assert os.listdir(root) == []


def test_report_with_no_file_that_succeeded_is_422(client):
    http, root = client
    got = http.post("/api/reports/xlsx", files=[("files", ("bad.csv", BAD_CSV)),
                                                ("files", ("empty.csv", b""))])
    assert got.status_code == 422
    assert got.json()["detail"].startswith("bad.csv: FormatError: bad.csv, line 3: ")
    assert got.json()["field"] == "files"
    got = http.post("/api/reports/xlsx", files=[("files", ("good.erd", example_bytes()))])
    assert got.status_code == 200 and FAILED_HEADER not in got.headers
    assert os.listdir(root) == []
