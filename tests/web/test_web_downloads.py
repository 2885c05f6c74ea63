"""The pages' downloads and upload ids (issue 19 item 3): the calculator's workbook, reports
of the files that succeeded, and records matched to uploads by the server's id."""

import io
import json
import os
import shutil
from decimal import Decimal
from importlib.resources import files

import pytest
from fastapi.testclient import TestClient
from openpyxl import load_workbook

from jointride.cli import main
from jointride.export.joint_workbook import INPUTS
from jointride.web.api import FAILED_HEADER, create_app

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")
BAD_CSV = b"distance_m,elevation_m\n0,0\n0.25,x\n"
#: The joint calculator's starting case (README "Examples"), as query items.
README_CASE = {"slab_length": "4.5m", "joint_width": "10mm", "fault": "3mm",
               "pattern": "alternating", "contact_length": "150mm", "speed": "80km/h",
               "vehicle": "golden-car", "base_road": "1.0m/km"}


@pytest.fixture()
def client(tmp_path):
    root = tmp_path / "uploads"
    root.mkdir()
    with TestClient(create_app(temp_root=str(root))) as http:
        yield http, root


def example_bytes():
    with open(EXAMPLE, "rb") as fh:
        return fh.read()


def doubled_erd(data: bytes) -> bytes:
    """The ERD file with every elevation doubled, in exact decimal text (2 x -2.668 = -5.336)."""
    head, body = data.decode().split("END\n", 1)
    rows = [" ".join(str(2 * Decimal(v)) for v in line.split()) for line in body.splitlines()]
    return (head + "END\n" + "\n".join(rows) + "\n").encode()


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


def test_same_base_name_gets_its_own_id_and_records(client, tmp_path, capsys):
    """run1/profile.erd and run2/profile.erd: one id each; records and plots by id."""
    http, root = client
    one, two = example_bytes(), doubled_erd(example_bytes())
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


# --------------------------------------------------------------------------- partial reports


def sheet_values(data_or_path):
    wb = load_workbook(io.BytesIO(data_or_path) if isinstance(data_or_path, bytes)
                       else data_or_path)
    out = {}
    for ws in wb.worksheets:
        rows = [list(r) for r in ws.iter_rows(values_only=True)]
        if ws.title == "summary":
            rows = [r for r in rows if r[0] != "written (UTC)"]
        out[ws.title] = rows
    return out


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
    assert {r[0] for r in api["files"][1:]} == {"good.erd"}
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
    assert ["failed: bad.csv", failed[0].split(": ", 1)[1], None] in api["summary"]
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
