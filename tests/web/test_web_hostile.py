"""Hostile and unlucky requests: each refused quickly with one line, never a 500 (issue 18)."""

import time

import pytest

pytest.importorskip("fastapi")

from fastapi.testclient import TestClient  # noqa: E402

from jointride.web.api import JobStore, OptionError, create_app  # noqa: E402
from jointride.web.security import CSP, allowed_hosts  # noqa: E402


@pytest.fixture(scope="module")
def client():
    return TestClient(create_app(), raise_server_exceptions=False)


@pytest.fixture(scope="module")
def example_csv(tmp_path_factory):
    from jointride import read_profile, write_profile
    from jointride.demo import example_profile_path

    path = tmp_path_factory.mktemp("csv") / "example.csv"
    write_profile(read_profile(example_profile_path()), str(path), sidecar=False)
    return path


def test_resample_to_one_micrometre_is_422_within_a_second(client, example_csv):
    # 500 m at 1 um: 5e8 samples x 3 columns; before the budget the server was killed
    warm = client.post("/api/profiles", files={"files": ("example.csv",
                                                         example_csv.read_bytes())},
                       data={"resample": "0.05m"})  # imports and compiled kernels loaded
    assert warm.status_code == 200, warm.text
    t0 = time.monotonic()
    r = client.post("/api/profiles", files={"files": ("example.csv", example_csv.read_bytes())},
                    data={"resample": "0.001mm"})
    elapsed = time.monotonic() - t0
    assert r.status_code == 422
    assert "resample" in r.json()["detail"] and "limit" in r.json()["detail"]
    assert elapsed < 5.0  # under a second unloaded; 5 s on a shared CI machine


def test_sweep_time_domain_over_the_budget_is_422_before_running(client):
    values = ",".join(f"{i / 200:g}mm" for i in range(1000))
    t0 = time.monotonic()
    r = client.get("/api/sweep", params={"parameter": "fault", "values": values,
                                         "time_domain": "true"})
    assert r.status_code == 422, r.text
    assert r.json()["field"] == "values"
    assert "limit" in r.json()["detail"]
    assert time.monotonic() - t0 < 5.0  # it ran 37 s before


@pytest.mark.parametrize("param", ["--help", "--time-domain", "--version", "-h"])
def test_sweep_parameter_that_looks_like_an_option_is_4xx(client, param):
    r = client.get("/api/sweep", params={"parameter": param, "values": "0mm,1mm"})
    assert 400 <= r.status_code < 500, r.text
    assert "\n" not in r.json()["detail"]


@pytest.mark.parametrize("content_type,body", [
    ("multipart/form-data; boundary=abc", b"--xyz\r\nContent-Disposition: form-data; "
     b"name=\"files\"; filename=\"a.csv\"\r\n\r\n1,2\r\n--xyz--\r\n"),
    ("multipart/form-data; boundary=" + "b" * 300, b"--" + b"b" * 300 + b"\r\n"),
    ("multipart/form-data; boundary=abc", b"--abc\r\nX-Long: " + b"x" * 5000
     + b"\r\n\r\nx\r\n--abc--\r\n"),
    ("multipart/form-data; boundary=abc", b"--abc\r\nContent-Disposition: form-data; "
     b"name=\"files\"; filename=\"" + b"a" * 4300 + b".csv\"\r\n\r\n1,2\r\n--abc--\r\n"),
    ("multipart/form-data; boundary=abc", b"--abc\r\nContent-Disposition: form-data; "
     b"name=\"files\"; filename=\"a\nb.csv\"\r\n\r\n1,2\r\n--abc--\r\n"),
])
def test_malformed_multipart_is_4xx(client, content_type, body):
    r = client.post("/api/profiles", content=body, headers={"content-type": content_type})
    assert 400 <= r.status_code < 500, r.text
    assert "\n" not in r.json()["detail"]


def test_finished_jobs_do_not_count_toward_the_limit():
    store = JobStore(max_jobs=2)
    for _ in range(20):  # one person uploading 20 files one by one
        job = store.new(1)
        store.finish(job, {}, 200)
    store.new(1)
    store.new(1)
    with pytest.raises(OptionError, match=r"being processed \(2, 2 at most\)"):
        store.new(1)


def test_host_allow_list_and_same_origin_posts(example_csv):
    app = create_app(hosts=allowed_hosts("127.0.0.1"))
    c = TestClient(app, base_url="http://127.0.0.1:8050")
    assert c.get("/api/joint", params={"fault": "3mm", "no_time_domain": "true"}
                 ).status_code == 200
    rebound = c.get("/api/joint", params={"fault": "3mm"}, headers={"host": "evil.example"})
    assert rebound.status_code == 421
    files = {"files": ("example.csv", example_csv.read_bytes())}
    cross = c.post("/api/profiles", files=files, headers={"origin": "http://evil.example"})
    assert cross.status_code == 403
    same = c.post("/api/profiles", files=files, headers={"origin": "http://127.0.0.1:8050"})
    assert same.status_code == 200, same.text
    assert c.post("/api/profiles", files=files).status_code == 200  # curl: no Origin


def test_pages_carry_a_csp_without_inline_script(client):
    r = client.get("/profiles")
    assert r.headers["content-security-policy"] == CSP
    assert "script-src 'self'" in CSP and "unsafe-inline" not in CSP.split("script-src")[1] \
        .split(";")[0]
    assert "<script>" not in r.text  # every script is a file of the app


def test_allowed_hosts():
    assert allowed_hosts("127.0.0.1", 8050, ["road.lan"])[-1] == "road.lan"
    assert allowed_hosts("192.168.1.5") == ["192.168.1.5"]


@pytest.mark.parametrize("name", ["xlsx", "pdf"])
def test_report_paths_are_not_form_fields(client, example_csv, name):
    """Before: accepted and ignored, and the path's error told which directories exist."""
    r = client.post("/api/profiles", files={"files": ("example.csv", example_csv.read_bytes())},
                    data={name: "/etc/passwd.xlsx"})
    assert r.status_code == 422
    assert r.json()["field"] == name and "/etc" not in r.json()["detail"]
