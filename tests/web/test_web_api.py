"""The JSON API is the CLI's contract: same documents, same one-line errors, safe uploads."""

import json
import os
import re
from concurrent.futures import ThreadPoolExecutor
from importlib.resources import files

import pytest
from fastapi.testclient import TestClient

from jointride.cli import main
from jointride.web.api import create_app, display_name, field_of

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")


@pytest.fixture()
def client(tmp_path):
    return TestClient(create_app(temp_root=str(tmp_path)))


def cli_json(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def cli_error(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 2 and err.startswith("jointride: error: "), err
    return err.strip()[len("jointride: error: "):]


def without_ids(doc):
    """The document without the server's ``upload_id`` of each file (f1, f2, ... in order)."""
    ids = [f.pop("upload_id") for f in doc["files"]]
    assert ids == [f"f{i + 1}" for i in range(len(ids))]
    return doc


def as_args(query):
    out = []
    for k, v in query.items():
        flag = "--" + k.replace("_", "-")
        out += [flag] if v == "true" else [flag, v]
    return out


JOINT_CASES = [
    {},
    {"fault": "3mm", "base_road": "1.0m/km"},
    {"fault": "0.12in", "slab_length": "15ft", "pattern": "alternating", "units": "us"},
    {"fault": "2mm", "tire_pressure": "250kPa", "wheel_load": "5kN", "speed": "100km/h",
     "vehicle": "liu-wang", "base_road": "C", "no_time_domain": "true"},
    {"fault": "4mm", "contact_length": "150mm", "pattern": "aligned", "sigma_j0": "4.2",
     "beta": "3", "iri_speed": "60km/h"},
]


@pytest.mark.parametrize("query", JOINT_CASES, ids=lambda q: ",".join(q) or "defaults")
def test_joint_is_the_cli_document(client, capsys, query):
    expected = cli_json(capsys, "joint", *as_args(query), "--json")
    got = client.get("/api/joint", params=query)
    assert got.status_code == 200, got.text
    assert got.json() == expected  # the same document, value for value (same code path)


BAD = [
    {"fault": "40mm"},  # outside the plausible range (checks.RANGES)
    {"fault": "3"},  # no unit
    {"pattern": "zigzag"},  # not a choice
    {"contact_length": "100mm", "tire_pressure": "200kPa"},  # InputError of build_geometry
    {"base_road": "Z"},  # InputError of the base road
    {"speed": "80kph"},  # unknown unit
]


@pytest.mark.parametrize("query", BAD, ids=lambda q: ",".join(f"{k}={v}" for k, v in q.items()))
def test_bad_values_get_the_cli_message(client, capsys, query):
    expected = cli_error(capsys, "joint", *as_args(query), "--no-time-domain")
    got = client.get("/api/joint", params={**query, "no_time_domain": "true"})
    assert got.status_code == 422
    assert got.json()["detail"] == expected
    assert got.json()["field"] in query  # the field the page marks


def test_custom_vehicle_as_the_cli(client, capsys):
    golden = {"vehicle": "custom", "k1": "653/s^2", "k2": "63.3/s^2", "c": "6/s", "mu": "0.15",
              "fault": "3mm", "no_time_domain": "true"}
    got = client.get("/api/joint", params=golden)
    assert got.status_code == 200, got.text
    assert got.json() == cli_json(capsys, "joint", *as_args(golden), "--json")
    preset = cli_json(capsys, "joint", "--fault", "3mm", "--no-time-domain", "--json")
    assert {k: v for k, v in got.json().items() if k != "vehicle"} == {
        k: v for k, v in preset.items() if k != "vehicle"}  # the Golden Car's constants
    for endpoint in ("/api/joint/response", "/api/max-fault"):
        vehicle = {k: v for k, v in golden.items() if k not in ("fault", "no_time_domain")}
        query = {**vehicle, "target": "psi_reduction", "limit": "0.5"} if "max" in endpoint \
            else golden
        assert client.get(endpoint, params=query).status_code == 200
    bad = {**golden, "k2": "63.3"}
    got = client.get("/api/joint", params=bad)
    assert got.status_code == 422 and got.json() == {
        "detail": cli_error(capsys, "joint", *as_args(bad)), "field": "k2"}
    got = client.get("/api/joint", params={"k1": "653/s^2"})
    assert got.status_code == 422 and got.json()["field"] == "k1"


def test_unknown_and_refused_options(client):
    got = client.get("/api/joint", params={"slab_lenght": "4m"})
    assert got.status_code == 422 and "No such option" in got.json()["detail"]
    assert got.json()["field"] == "slab_lenght"
    got = client.get("/api/joint", params={"json": "true"})
    assert got.status_code == 422 and got.json()["field"] == "json"
    got = client.get("/api/joint", params={"no_time_domain": "maybe"})
    assert got.status_code == 422 and "expected true or false" in got.json()["detail"]


def test_max_fault_and_sweep_are_the_cli_documents(client, capsys):
    q = {"target": "psi_total", "limit": "2.5", "base_road": "B", "slab_length": "6m"}
    assert client.get("/api/max-fault", params=q).json() == cli_json(
        capsys, "max-fault", *as_args(q), "--json")
    q = {"values": "0mm,1mm,5mm", "base_road": "1.5m/km", "units": "us"}
    assert client.get("/api/sweep", params={"parameter": "fault", **q}).json() == cli_json(
        capsys, "sweep", "fault", *as_args(q), "--json")
    got = client.get("/api/max-fault", params={"target": "psi_total", "limit": "7"})
    assert got.status_code == 422
    assert got.json()["detail"] == cli_error(capsys, "max-fault", "--target", "psi_total",
                                             "--limit", "7")
    assert got.json()["field"] == "limit"


def test_joint_shape_closed_form(client):
    """The shapes of the model's Notes: staircase bottom -h(1 - wc/P); aligned dip (Eq. 13)."""
    q = {"slab_length": "4.5m", "joint_width": "10mm", "fault": "3mm",
         "tire_pressure": "220kPa", "wheel_load": "4kN", "tire_width": "160mm"}
    shape = client.get("/api/joint/shape", params=q).json()
    period, wc = 4.5 + 0.010, 4000.0 / (220e3 * 0.160)  # P = L + w0; wc = load/(p b) [m]
    assert shape["period_m"] == pytest.approx(period, rel=1e-12)  # sums of inputs: rounding
    assert shape["distance_m"][-1] == pytest.approx(2 * period, rel=1e-12)
    assert min(shape["elevation_mm"]) == pytest.approx(-3.0 * (1 - wc / period), rel=1e-12)
    assert wc in [pytest.approx(x, rel=1e-12) for x in shape["distance_m"]]
    aligned = client.get("/api/joint/shape", params={**q, "pattern": "aligned",
                                                     "tire_radius": "0.406m"}).json()
    dip_mm = 1e3 * 0.010**3 / (24 * 0.406 * wc)  # Eq. 13: w0^3 / (24 R wc)
    assert min(aligned["elevation_mm"]) == pytest.approx(-dip_mm, rel=1e-12)


def test_response_harmonics_give_sigma_j(client):
    """Eq. 9 from the served harmonics reproduces the joint document's sigma_J."""
    q = {"fault": "3mm", "speed": "80km/h", "no_time_domain": "true"}
    doc = client.get("/api/joint", params=q).json()
    rsp = client.get("/api/joint/response", params=q).json()
    jerk = rsp["harmonic_jerk_m_per_s3"]
    sigma = (0.5 * sum(j * j for j in jerk)) ** 0.5
    # same harmonics (200 cycles/m), summed in another order: rounding only
    assert sigma == pytest.approx(doc["sigma_j_m_per_s3"], rel=1e-9)
    # first harmonic at v / P = (80/3.6) / 4.51 Hz (closed form)
    assert rsp["harmonic_frequency_hz"][0] == pytest.approx(80 / 3.6 / 4.51, rel=1e-12)
    # a quarter car follows a slow road: |Hs| -> 1 as f -> 0; at 0.1 Hz, ~10x below the
    # Golden Car's ~1 Hz body mode, |Hs| - 1 is of order (0.1)^2 = 1 %
    assert rsp["hs"][0] == pytest.approx(1.0, abs=0.03)


def _rename(obj, old, new):
    if isinstance(obj, dict):
        return {k: _rename(v, old, new) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_rename(v, old, new) for v in obj]
    return obj.replace(old, new) if isinstance(obj, str) else obj


def test_upload_gives_the_cli_documents(client, capsys, tmp_path):
    with open(EXAMPLE, "rb") as fh:
        data = fh.read()
    opts = {"section_length": "0.1mi", "threshold": "2.5m/km", "units": "us"}
    got = client.post("/api/profiles", files=[("files", ("example_jcp.erd", data))], data=opts)
    assert got.status_code == 200, got.text
    body = got.json()
    iri = cli_json(capsys, "iri", EXAMPLE, "--threshold", "2.5m/km", "--units", "us",
                   "--json", "--workers", "1", "-q")
    faults = cli_json(capsys, "faults", EXAMPLE, "--section-length", "0.1mi", "--units", "us",
                      "--json", "--workers", "1", "-q")
    assert without_ids(body["iri"]) == _rename(iri, EXAMPLE, "example_jcp.erd")
    assert without_ids(body["faults"]) == _rename(faults, EXAMPLE, "example_jcp.erd")
    assert body["errors"] == []
    # the CSV tables of --csv, one row per joint (the survey's joints)
    n_joints = sum(c["n_joints"] for c in faults["files"][0]["channels"].values())
    assert len(body["csv"]["joints"].strip().splitlines()) == 1 + n_joints
    plot = body["plots"][0]
    assert set(plot["profile"]) == {"LWP", "RWP"}
    assert len(plot["profile"]["LWP"]["distance_ft"]) <= 4000  # decimated to 2 x 2000
    assert os.listdir(tmp_path) == []  # the request's temporary directory is gone


def test_malformed_upload_names_file_and_line(client, tmp_path):
    bad = b"distance_m,elevation_m\n0,0.001\n0.25,abc\n0.5,0.002\n"
    got = client.post("/api/profiles", files=[("files", ("C:\\survey\\bad.csv", bad))])
    assert got.status_code == 422
    detail = got.json()["detail"]
    assert re.fullmatch(r"bad\.csv: FormatError: bad\.csv, line 3: .*abc.*", detail), detail
    assert got.json()["field"] == "files"
    assert "upload-" not in got.text and str(tmp_path) not in got.text  # no server paths
    assert os.listdir(tmp_path) == []


def test_bad_upload_option_gets_the_cli_message(client, capsys):
    got = client.post("/api/profiles", files=[("files", ("a.erd", b"x"))],
                      data={"segment_length": "100"})
    expected = cli_error(capsys, "iri", EXAMPLE, "--segment-length", "100")
    assert got.status_code == 422 and got.json() == {"detail": expected,
                                                     "field": "segment_length"}
    got = client.post("/api/profiles", files=[("files", ("a.erd", b"x"))],
                      data={"workers": "4"})
    assert got.status_code == 422 and got.json()["field"] == "workers"


def test_too_large_by_content_length(tmp_path):
    client = TestClient(create_app(max_upload_bytes=1000, temp_root=str(tmp_path)))
    got = client.post("/api/profiles", files=[("files", ("big.erd", b"0" * 5000))])
    assert got.status_code == 413 and "1000 bytes" in got.json()["detail"]
    assert os.listdir(tmp_path) == []


def test_too_large_while_streaming(tmp_path):
    """A body sent without Content-Length is counted as it arrives and cut at the limit."""
    client = TestClient(create_app(max_upload_bytes=10_000, temp_root=str(tmp_path)))
    boundary = "jrboundary"

    def body():
        yield (f"--{boundary}\r\nContent-Disposition: form-data; name=\"files\"; "
               f"filename=\"big.erd\"\r\n\r\n").encode()
        for _ in range(1000):  # 1 MB offered, no Content-Length: refused on counting
            yield b"1" * 1000
        yield f"\r\n--{boundary}--\r\n".encode()

    got = client.post("/api/profiles", content=body(),
                      headers={"content-type": f"multipart/form-data; boundary={boundary}"})
    assert got.status_code == 413
    assert os.listdir(tmp_path) == []


def test_file_names_never_write(client, tmp_path):
    got = client.post("/api/profiles", files=[("files", ("../../escape.erd", b"nonsense\n"))])
    assert got.status_code == 422
    assert got.json()["detail"].startswith("escape.erd: ")
    assert not (tmp_path.parent / "escape.erd").exists()
    assert not os.path.exists(os.path.join(os.path.dirname(str(tmp_path)), "..", "escape.erd"))
    assert os.listdir(tmp_path) == []


def test_display_name():
    assert display_name("/a/b/c.erd", 0) == "c.erd"
    assert display_name("..", 1) == "file 2"
    assert display_name("x\x00y.erd", 0) == "xy.erd"
    assert field_of("Invalid value for '--tire-width': ...") == "tire_width"


def test_concurrent_requests_do_not_share_state(live_server):
    """20 joint cases at once each get their own answer (the one they get alone)."""
    import httpx

    base, _ = live_server
    faults = [f"{0.5 * i:g}mm" for i in range(20)]
    with httpx.Client(base_url=base, timeout=120) as c:
        alone = {f: c.get("/api/joint", params={"fault": f}).json() for f in faults}

    def ask(f):
        with httpx.Client(base_url=base, timeout=120) as c:
            return f, c.get("/api/joint", params={"fault": f}).json()

    with ThreadPoolExecutor(max_workers=20) as pool:
        together = dict(pool.map(ask, faults))
    assert together == alone


def test_pages_load_nothing_from_elsewhere(client):
    assert client.get("/redoc").status_code == 404  # FastAPI's own docs pages use a CDN
    for page in ("/joint", "/profiles", "/docs"):
        html = client.get(page).text
        assert not re.search(r"(src|href)=\"(https?:)?//", html), page
    js = client.get("/static/plotly.min.js")
    assert js.status_code == 200 and len(js.content) > 1_000_000  # the full plotly bundle
    spec = client.get("/openapi.json").json()
    names = {p["name"] for p in spec["paths"]["/api/joint"]["get"]["parameters"]}
    assert {"slab_length", "fault", "pattern", "base_road", "units"} <= names
    assert "/api/profiles" in spec["paths"]


def test_page_band_thresholds_are_the_regulation():
    """The joint page's 23 CFR 490.313(b)(1) band uses the library's thresholds."""
    from jointride.profiles import sections
    from jointride.units import IN_PER_MI_PER_M_PER_KM

    js = (files("jointride") / "web" / "static" / "joint.js").read_text()
    m = re.search(r"IRI_GOOD_BELOW_IN_PER_MI = ([0-9.]+), IRI_POOR_ABOVE_IN_PER_MI = ([0-9.]+), "
                  r"IN_PER_MI_PER_M_PER_KM = ([0-9.]+)", js)
    assert m, "thresholds not found in joint.js"
    assert float(m.group(1)) == sections.IRI_GOOD_BELOW_IN_PER_MI
    assert float(m.group(2)) == sections.IRI_POOR_ABOVE_IN_PER_MI
    assert float(m.group(3)) == pytest.approx(IN_PER_MI_PER_M_PER_KM, rel=1e-12)


def test_serve_command_options(monkeypatch, capsys):
    import uvicorn

    seen = {}
    monkeypatch.setattr(uvicorn, "run", lambda app, **kw: seen.update(kw, app=app))
    import jointride.web.api as api

    made = {}
    real = api.create_app
    monkeypatch.setattr(api, "create_app", lambda **kw: made.update(kw) or real(**kw))
    assert main(["serve", "--port", "8123", "--max-upload", "2MB"]) == 0
    assert seen["host"] == "127.0.0.1" and seen["port"] == 8123
    assert made["max_upload_bytes"] == 2_000_000  # 2 MB, SI prefix
    assert "127.0.0.1:8123" in capsys.readouterr().err
    assert main(["serve", "--max-upload", "500"]) == 2
    assert "expected a size with a unit" in capsys.readouterr().err


def test_upload_directory_is_private(tmp_path, monkeypatch):
    """While a request runs, its files sit in a directory only the server's user can open."""
    import jointride.web.uploads as api

    seen = {}
    real = api.profile_documents

    def spy(directory, form, progress=None):
        seen["mode"] = os.stat(directory).st_mode & 0o777
        seen["files"] = sorted(os.listdir(directory))
        return real(directory, form, progress)

    monkeypatch.setattr(api, "profile_documents", spy)
    # long work in this process's threads (a worker process would not see the spy)
    client = TestClient(create_app(temp_root=str(tmp_path), long_workers=0))
    with open(EXAMPLE, "rb") as fh:
        got = client.post("/api/profiles", files=[("files", ("a b.erd", fh.read()))],
                          data={"model": "false"})
    assert got.status_code == 200
    assert seen == {"mode": 0o700, "files": ["upload-0.erd"]}  # the server's own name
    assert got.json()["iri"]["files"][0]["source"] == "a b.erd"
    assert os.listdir(tmp_path) == []


def test_one_bad_file_among_good_ones(client):
    with open(EXAMPLE, "rb") as fh:
        good = fh.read()
    got = client.post("/api/profiles", data={"model": "false"},
                      files=[("files", ("good.erd", good)), ("files", ("empty.csv", b""))])
    assert got.status_code == 422
    body = got.json()
    assert body["detail"].startswith("empty.csv: ")
    assert [f["source"] for f in body["iri"]["files"]] == ["good.erd"]
    assert body["iri"]["batch"]["n_failed"] == 1 and body["iri"]["batch"]["n_processed"] == 1
    assert [p["source"] for p in body["plots"]] == ["good.erd"]


def test_text_upload_with_file_options(client, capsys, tmp_path):
    """A CSV without distances, in mm: the layout options go to the reader as on the CLI."""
    import numpy as np

    rng = np.random.default_rng(7)
    z = np.cumsum(rng.normal(0.0, 0.2, (4001, 2)), axis=0)  # [mm], 25 mm apart = 100 m
    path = tmp_path / "run.csv"
    path.write_text("left;right\n" + "".join(f"{a:.4f};{b:.4f}\n" for a, b in z))
    opts = {"spacing": "25mm", "elevation_unit": "mm", "delimiter": "semicolon",
            "segment_length": "50m", "psi": "false"}
    got = client.post("/api/profiles", files=[("files", ("run.csv", path.read_bytes()))],
                      data=opts)
    assert got.status_code == 200, got.text
    iri = cli_json(capsys, "iri", str(path), "--spacing", "25mm", "--elevation-unit", "mm",
                   "--delimiter", "semicolon", "--segment-length", "50m", "--no-psi",
                   "--json", "--workers", "1", "-q")
    assert without_ids(got.json()["iri"]) == _rename(iri, str(path), "run.csv")
    os.remove(path)


def test_section_faults_joints_only_is_the_cli_document(client, capsys):
    """``section_faults=joints`` reaches the job (it once was dropped on the way)."""
    with open(EXAMPLE, "rb") as fh:
        data = fh.read()
    form = {"section_length": "100m", "section_faults": "joints", "model": "false"}
    got = client.post("/api/profiles", files=[("files", ("ex.erd", data))], data=form)
    assert got.status_code == 200, got.text
    expected = cli_json(capsys, "faults", EXAMPLE, "--section-length", "100m",
                        "--section-faults", "joints", "--no-model", "--json", "--workers",
                        "1", "-q")
    doc = json.loads(json.dumps(got.json()["faults"]["files"][0]).replace("ex.erd", EXAMPLE))
    doc.pop("upload_id")  # the web's own key
    assert doc == expected["files"][0]
    assert "cracks left out" in json.dumps(doc)
