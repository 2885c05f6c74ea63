"""The pages in a real browser: headless Debian chromium driven by Playwright.

Run with the rest of the suite; select with ``-m browser``.  Without chromium they are
skipped, unless CI=true, where a missing browser is a failure (.ci/run installs it).
"""

import io
import json
import os
import shutil
import tempfile
from importlib.resources import files
from pathlib import Path

import pytest

from jointride.cli import main
from jointride.web import uploads

pytestmark = pytest.mark.browser

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")
#: The README's screenshots, rewritten by the browser tests only when asked
#: (``JOINTRIDE_REFRESH_SCREENSHOTS=1``); otherwise they go to a temporary folder, so a
#: test run leaves the tree as it was.
IMG = (Path(__file__).resolve().parents[2] / "docs" / "img"
       if os.environ.get("JOINTRIDE_REFRESH_SCREENSHOTS") == "1"
       else Path(tempfile.gettempdir()) / "jointride-screenshots")
#: Generous for a loaded 2-core machine; a joint case takes ~0.1 s, the example upload ~2 s.
TIMEOUT_MS = 60_000


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium")
    if chromium is None:
        if os.environ.get("CI") == "true":
            pytest.fail("chromium is not installed; .ci/run installs Debian's chromium")
        pytest.skip("Debian's chromium is not installed (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=chromium, headless=True,
                               args=["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"])
        yield b
        b.close()


@pytest.fixture()
def page(browser):
    ctx = browser.new_context(viewport={"width": 1400, "height": 1100}, accept_downloads=True)
    pg = ctx.new_page()
    pg.set_default_timeout(TIMEOUT_MS)
    errors = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    yield pg
    ctx.close()
    assert errors == [], errors  # no JavaScript error on the page


def cli_json(capsys, *args):
    assert main(list(args)) == 0
    return json.loads(capsys.readouterr().out)


def shown(v):
    """What the page shows for a number: 4 significant digits (JR.fmt)."""
    return float(f"{v:.4g}")


def card(page, key):
    return float(page.locator(f'.card[data-key="{key}"] .value').inner_text())


def wait_updated(page):
    page.wait_for_function(
        "document.getElementById('status').textContent.startsWith('Up to date')")


#: The README's example case ("Examples"), the page's starting case, on its base road.
README_CASE = ["--slab-length", "4.5m", "--joint-width", "10mm", "--fault", "3mm",
               "--pattern", "alternating", "--contact-length", "150mm", "--speed", "80km/h",
               "--vehicle", "golden-car"]
JOINT_KEYS = ("iri_gaussian_m_per_km", "iri_exact_m_per_km", "iri_e1926_m_per_km",
              "sigma_j_m_per_s3", "psi", "iri_increase_m_per_km", "psi_reduction")


def assert_cards(page, doc):
    for key in JOINT_KEYS:
        name = key.replace("_m_per_km", "").replace("_m_per_s3", "")
        assert card(page, name) == shown(doc[key]), key


def test_joint_page_opens_on_the_readme_case(page, live_server, capsys):
    """Item 2: the page starts on the README's case, not at fault 0 (everything 0, PSI 5)."""
    base, _ = live_server
    page.goto(base + "/joint")
    wait_updated(page)
    for name, value in (("slab_length", "4.5m"), ("joint_width", "10mm"), ("fault", "3mm"),
                        ("pattern", "alternating"), ("contact_length", "150mm"),
                        ("speed", "80km/h"), ("vehicle", "golden-car")):
        assert page.input_value(f'[name="{name}"]') == value, name
    assert page.is_checked('[name="tire_mode_ui"][value="contact"]')
    assert page.locator('[name="tire_pressure"]').is_disabled()
    doc = cli_json(capsys, "joint", *README_CASE, "--base-road", "1.0m/km", "--json")
    assert_cards(page, doc)
    assert 0 < doc["psi"] < 5 and doc["iri_exact_m_per_km"] > 0  # a case with something to see
    IMG.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMG / "joint-calculator.png"), full_page=True)


def test_joint_page_follows_the_inputs(page, live_server, capsys):
    base, _ = live_server
    page.goto(base + "/joint")
    wait_updated(page)
    page.fill('[name="fault"]', "4mm")
    page.wait_for_function("new URL(location).searchParams.get('fault') === '4mm'")
    wait_updated(page)
    case = [a if a != "3mm" else "4mm" for a in README_CASE]
    doc = cli_json(capsys, "joint", *case, "--base-road", "1.0m/km", "--json")
    assert_cards(page, doc)
    mf = cli_json(capsys, "max-fault", *[a for a in README_CASE if a not in ("--fault", "3mm")],
                  "--target", "psi_reduction", "--limit", "0.5", "--base-road", "1.0m/km",
                  "--json")
    assert card(page, "max_fault") == shown(mf["max_fault_mm"])
    assert page.locator('.card[data-key="band"] .value').inner_text() in ("good", "fair", "poor")
    for plot in ("plot-sweep", "plot-shape", "plot-response"):
        assert page.locator(f"#{plot} .main-svg").count() > 0, plot  # plotly drew it
    # the link reproduces the state
    url = page.locator("#link").get_attribute("href")
    page.goto(base + url)
    wait_updated(page)
    assert page.input_value('[name="fault"]') == "4mm"
    assert page.is_checked('[name="tire_mode_ui"][value="contact"]')
    assert card(page, "psi") == shown(doc["psi"])
    # a link without contact_length takes it from the tire, as the command line does
    page.goto(base + "/joint?fault=3mm&pattern=staircase")
    wait_updated(page)
    assert page.is_checked('[name="tire_mode_ui"][value="tire"]')
    tire = cli_json(capsys, "joint", "--fault", "3mm", "--base-road", "1.0m/km", "--json")
    assert card(page, "psi") == shown(tire["psi"])
    # a US-unit case from the URL alone
    page.goto(base + "/joint?fault=0.1in&units=us&pattern=alternating")
    wait_updated(page)
    us = cli_json(capsys, "joint", "--fault", "0.1in", "--units", "us", "--pattern",
                  "alternating", "--base-road", "1.0m/km", "--json")
    assert card(page, "iri_exact") == shown(us["iri_exact_in_per_mi"])


def axis_title(page, plot, axis="xaxis"):
    """The axis title plotly drew with (its layout, as the page gave it)."""
    return page.evaluate(f"document.getElementById('{plot}').layout.{axis}.title.text")


def test_joint_page_custom_vehicle_and_us_plots(page, live_server, capsys):
    base, _ = live_server
    page.goto(base + "/joint?fault=3mm&pattern=staircase")  # the tire's contact length
    wait_updated(page)
    assert page.locator('[name="k1"]').is_disabled()  # presets: no parameters
    page.select_option('[name="vehicle"]', "custom")  # fills in the Golden Car
    page.wait_for_function("new URL(location).searchParams.get('vehicle') === 'custom'")
    wait_updated(page)
    assert page.input_value('[name="k1"]') == "653/s^2"
    doc = cli_json(capsys, "joint", "--fault", "3mm", "--base-road", "1.0m/km", "--json")
    assert card(page, "psi") == shown(doc["psi"])  # the Golden Car's constants: its numbers
    page.fill('[name="k2"]', "120/s^2")
    page.wait_for_function("new URL(location).searchParams.get('k2') === '120/s^2'")
    wait_updated(page)
    custom = cli_json(capsys, "joint", "--fault", "3mm", "--base-road", "1.0m/km",
                      "--vehicle", "custom", "--k1", "653/s^2", "--k2", "120/s^2",
                      "--c", "6/s", "--mu", "0.15", "--ct", "0/s", "--json")
    assert card(page, "sigma_j") == shown(custom["sigma_j_m_per_s3"])
    assert custom["sigma_j_m_per_s3"] != doc["sigma_j_m_per_s3"]
    page.fill('[name="k2"]', "1/s^2")  # out of range: the CLI's message at the field
    err = page.locator('[data-error-for="k2"]')
    err.wait_for(state="visible")
    assert "expected a suspension stiffness over sprung mass of 10-2000 /s^2" in err.inner_text()
    page.fill('[name="k2"]', "63.3/s^2")
    wait_updated(page)
    assert axis_title(page, "plot-shape") == "distance [m]"
    assert axis_title(page, "plot-shape", "yaxis") == "elevation [mm]"
    page.select_option('[name="units"]', "us")
    page.wait_for_function("new URL(location).searchParams.get('units') === 'us'")
    wait_updated(page)
    assert axis_title(page, "plot-shape") == "distance [ft]"
    assert axis_title(page, "plot-shape", "yaxis") == "elevation [in]"
    assert "cycles/ft" in axis_title(page, "plot-response")
    assert axis_title(page, "plot-response", "yaxis2") == "A_n [in]"
    # the drawn shape is the API's, converted: its last point is two periods in ft
    xs = page.evaluate("document.getElementById('plot-shape').data[0].x")
    assert xs[-1] == pytest.approx(2 * 4.51 / 0.3048, rel=1e-12)  # two 4.51 m periods
    api = page.evaluate("fetch('/api/joint/response?fault=3mm').then((r) => r.json())")
    amp = page.evaluate("document.getElementById('plot-response').data[1].y")
    # in = mm / 25.4 exactly; 1e-12 relative: one division in JavaScript
    assert amp == pytest.approx([a / 25.4 for a in api["harmonic_amplitude_mm"]], rel=1e-12)


def test_joint_page_shows_the_error_at_the_field(page, live_server, capsys):
    base, _ = live_server
    page.goto(base + "/joint")
    wait_updated(page)
    page.fill('[name="fault"]', "40mm")
    err = page.locator('[data-error-for="fault"]')
    err.wait_for(state="visible")
    assert main(["joint", "--fault", "40mm"]) == 2
    assert err.inner_text() == capsys.readouterr().err.strip().removeprefix("jointride: error: ")
    assert "bad" in page.locator('[name="fault"]').get_attribute("class")


def analyse(page, uploads):
    """Put ``(name, bytes)`` files in the file field, press Analyse, wait until done."""
    page.set_input_files("#files", files=[{"name": n, "mimeType": "text/plain", "buffer": b}
                                          for n, b in uploads])
    page.click("#analyse")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Done')")


def test_profile_page_reports_the_example(page, live_server, capsys):
    base, _ = live_server
    page.goto(base + "/profiles")
    page.set_input_files("#files", EXAMPLE)  # a real upload through the file field
    page.click("#analyse")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Done')")
    faults = cli_json(capsys, "faults", EXAMPLE, "--section-length", "0.1mi", "--json",
                      "--workers", "1", "-q")
    iri = cli_json(capsys, "iri", EXAMPLE, "--json", "--workers", "1", "-q")
    ch = faults["files"][0]["channels"]
    for name in ("LWP", "RWP"):
        assert page.locator(f'.card[data-joints="{name}"] .value').inner_text() == str(
            ch[name]["n_joints"])
        assert float(page.locator(f'.card[data-iri="{name}"] .value').inner_text()) == shown(
            iri["files"][0]["channels"][name]["iri_m_per_km"])
    n_sections = len(faults["files"][0]["sections"]["sections"])
    assert page.locator("table.sections tr").count() == 1 + n_sections
    assert page.locator("#smoothing tr").count() == 3  # header + two wheel paths
    for i in ("profile", "segments", "continuous", "faults"):
        assert page.locator(f"#p-{i}-0 .main-svg").count() > 0, i
    with page.expect_download() as dl:  # the workbook of jointride iri --xlsx
        page.click("#dl-xlsx")
    assert dl.value.suggested_filename == "jointride-iri.xlsx"
    from openpyxl import load_workbook

    with open(dl.value.path(), "rb") as fh:  # the download has no suffix of its own
        wb = load_workbook(io.BytesIO(fh.read()))
    rows = list(wb["channels"].iter_rows(values_only=True))
    col = [str(h) for h in rows[0]].index("IRI [m/km]")
    # cells hold 16 significant digits (docs/reports.md): equal to 1e-15 relative
    assert [r[col] for r in rows[1:]] == pytest.approx(
        [iri["files"][0]["channels"][n]["iri_m_per_km"] for n in ("LWP", "RWP")], rel=1e-15)
    with page.expect_download() as dl:  # the PDF of jointride faults --pdf
        page.click("#dl-pdf-faults")
    assert dl.value.suggested_filename == "example_jcp.pdf"
    assert Path(dl.value.path()).read_bytes()[:5] == b"%PDF-"
    with page.expect_download() as dl:
        page.click("#dl-joints")
    lines = Path(dl.value.path()).read_text().strip().splitlines()
    assert len(lines) == 1 + sum(c["n_joints"] for c in ch.values())
    IMG.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(IMG / "profile-report.png"), full_page=True)


def test_profile_page_shows_progress_of_two_files(page, live_server):
    """Two files: the page reports the server's progress per file, then both reports."""
    base, temp_root = live_server
    page.goto(base + "/profiles")
    page.evaluate("""() => { window.seen = []; new MutationObserver(() =>
        window.seen.push(document.getElementById('status').textContent)).observe(
        document.getElementById('status'), {childList: true, characterData: true,
        subtree: true}); }""")
    data = Path(EXAMPLE).read_bytes()
    analyse(page, [("north.erd", data), ("south.erd", data)])
    seen = page.evaluate("window.seen")
    steps = [t for t in seen if t.startswith(("file 1 of 2: ", "file 2 of 2: "))]
    assert steps, seen  # the first poll comes right after the upload: at least one step
    assert all(t.split(":")[1].split("...")[0].strip() in (
        "waiting for a free worker", *uploads.STAGES.values())  # "finishing" too, when
        for t in steps), steps  # a file is done before the next poll
    heads = [h for h in page.locator("#report h2").all_inner_texts() if " m, sample" in h]
    assert [h.split(":")[0] for h in heads] == ["north.erd", "south.erd"]
    assert page.locator("#p-profile-1 .main-svg").count() > 0  # the second file's plots
    assert os.listdir(temp_root) == []


def test_profile_page_shows_a_malformed_file(page, live_server):
    base, temp_root = live_server
    page.goto(base + "/profiles")
    page.set_input_files("#files", files=[{"name": "bad.csv", "mimeType": "text/csv",
                                           "buffer": b"distance_m,elevation_m\n0,0\n0.25,x\n"}])
    page.click("#analyse")
    err = page.locator('[data-error-for="files"]')
    err.wait_for(state="visible")
    assert err.inner_text().startswith("bad.csv: FormatError: bad.csv, line 3: ")
    assert os.listdir(temp_root) == []  # the upload's directory is gone


def test_example_button_in_us_units_and_api_page(page, live_server, capsys):
    base, _ = live_server
    page.goto(base + "/profiles")
    page.select_option('[name="units"]', "us")
    page.click("#example")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Done')")
    assert page.locator("h2").first.inner_text().startswith("example_jcp.erd: 1640 ft")
    iri = cli_json(capsys, "iri", EXAMPLE, "--units", "us", "--json", "--workers", "1", "-q")
    mri = page.locator('.card[data-key="MRI"]')
    assert float(mri.locator(".value").inner_text()) == shown(iri["files"][0]["mri_in_per_mi"])
    assert mri.locator(".unit").inner_text() == "in/mi"
    for i in ("profile", "segments", "continuous", "faults"):
        assert page.locator(f"#p-{i}-0 .main-svg").count() > 0, i
    page.goto(base + "/docs")
    page.locator("h2", has_text="GET /api/joint").first.wait_for()
    assert page.locator("td", has_text="slab_length").count() >= 1


def test_channel_names_are_text_not_markup(page, live_server):
    """A channel named as markup is shown as text; no script of it runs (issue 18)."""
    base, _ = live_server
    name = "<img src=x onerror=window.__xss=1>"
    rows = "".join(f"{0.025 * i:.3f},{0.001 * ((i * 7) % 11 - 5):.4f},"
                   f"{0.001 * ((i * 5) % 13 - 6):.4f}\n" for i in range(4001))
    body = f"distance_m,{name},right_m\n{rows}".encode()
    page.goto(base + "/profiles")
    page.set_input_files("#files", files=[{"name": "x.csv", "mimeType": "text/csv",
                                           "buffer": body}])
    page.click("#analyse")
    page.wait_for_selector(".card[data-iri]")
    assert page.evaluate("window.__xss") is None
    assert page.locator("#report img").count() == 0
    assert name in page.locator("#report").inner_text()


# --------------------------------------------------------------------------- issue 19 item 3

#: Records, in the page, every change of the status line and of the results: the status
#: text, the results' state, the fault in its field and the PSI card at that moment.
LOG = """() => { window.log = []; const rec = () => window.log.push({
    status: document.getElementById('status').textContent,
    state: document.getElementById('results').dataset.state,
    fault: document.querySelector('[name=fault]').value,
    psi: (document.querySelector('.card[data-key=psi] .value') || {}).textContent || null});
  for (const id of ['status', 'results']) new MutationObserver(rec).observe(
    document.getElementById(id), {childList: true, characterData: true, subtree: true,
    attributes: true}); }"""


def state(page):
    return page.evaluate("""() => ({state: document.getElementById('results').dataset.state,
        plots: document.getElementById('plots').dataset.state,
        status: document.getElementById('status').textContent,
        note: document.getElementById('stale-note').textContent,
        opacity: Number(getComputedStyle(document.getElementById('results')).opacity),
        json: document.getElementById('dl-json').disabled})""")


def test_joint_results_are_greyed_while_not_current(page, live_server, capsys):
    """Item 1: an invalid input or a pending recompute greys the results at once; the
    status says "Up to date" only over the numbers of the inputs shown."""
    base, _ = live_server
    page.goto(base + "/joint")
    wait_updated(page)
    s = state(page)
    assert s["state"] == s["plots"] == "current" and s["opacity"] == 1.0 and not s["json"]
    assert s["note"] == ""
    page.evaluate(LOG)
    page.fill('[name="fault"]', "3")  # no unit: refused
    s = state(page)  # at once, before the 250 ms of the recompute
    assert s["state"] == s["plots"] == "updating" and s["status"].startswith("Updating")
    assert s["opacity"] < 0.6 and s["json"] and s["note"].startswith("updating")
    page.locator('[data-error-for="fault"]').wait_for(state="visible")
    s = state(page)
    assert s["state"] == "invalid" and s["status"].startswith("Not computed")
    assert s["note"].startswith("not computed") and s["opacity"] < 0.6 and s["json"]
    assert page.locator('.card[data-key="psi"]').count() == 1  # the old case, greyed
    page.fill('[name="fault"]', "5mm")
    s = state(page)
    assert s["state"] == "updating" and not s["status"].startswith("Up to date")
    wait_updated(page)
    # a change while a request is under way makes its answer obsolete
    page.fill('[name="fault"]', "6mm")
    page.wait_for_function("document.getElementById('status').textContent"
                           ".startsWith('Updating: computing')")
    page.fill('[name="fault"]', "7mm")
    assert state(page)["state"] == "updating"
    wait_updated(page)
    s = state(page)
    assert s["state"] == "current" and s["opacity"] == 1.0 and s["note"] == ""
    log = page.evaluate("window.log")
    psi = {}
    for entry in log:
        up_to_date = entry["status"].startswith("Up to date")
        assert up_to_date == (entry["state"] == "current"), entry
        if not up_to_date:
            continue
        fault = entry["fault"]
        if fault not in psi:
            case = [a if a != "3mm" else fault for a in README_CASE]
            psi[fault] = cli_json(capsys, "joint", *case, "--base-road", "1.0m/km",
                                  "--no-time-domain", "--json")["psi"]
        assert float(entry["psi"]) == shown(psi[fault]), entry  # the numbers of the inputs
    assert set(psi) == {"5mm", "7mm"}  # 3 was refused; 6mm's answer came too late
    assert log[-1]["fault"] == "7mm" and log[-1]["state"] == "current"


def test_joint_workbook_download_has_the_page_inputs(page, live_server):
    """Item 5: the workbook of jointride joint --xlsx for the inputs shown; 422 shown."""
    from openpyxl import load_workbook

    from jointride.export.joint_workbook import INPUTS
    from jointride.units import parse_quantity

    base, _ = live_server
    page.goto(base + "/joint")
    wait_updated(page)
    page.fill('[name="fault"]', "4.5mm")
    page.select_option('[name="pattern"]', "staircase")
    page.fill('[name="speed"]', "50mph")
    wait_updated(page)
    with page.expect_download(timeout=4 * TIMEOUT_MS) as dl:  # seconds of openpyxl
        page.click("#dl-xlsx")
    assert dl.value.suggested_filename == "jointride-joint.xlsx"
    wb = load_workbook(io.BytesIO(Path(dl.value.path()).read_bytes()))  # no suffix of its own

    def cell(key):
        sheet, ref = INPUTS[key].split("!")
        return wb[sheet.strip("'")][ref.replace("$", "")].value

    def q(name, kind):
        return parse_quantity(page.input_value(f'[name="{name}"]'), kind)

    assert cell("SlabLength") == pytest.approx(q("slab_length", "length"), rel=1e-12)
    assert cell("JointWidthMM") == pytest.approx(1e3 * q("joint_width", "length"), rel=1e-12)
    assert cell("FaultMM") == pytest.approx(1e3 * q("fault", "length"), rel=1e-12)
    assert cell("ContactMM") == pytest.approx(1e3 * q("contact_length", "length"), rel=1e-12)
    assert cell("SpeedKMH") == pytest.approx(3.6 * q("speed", "speed"), rel=1e-12)
    assert cell("SpeedKMH") == pytest.approx(50 * 1.609344, rel=1e-12)  # 50 mph
    assert cell("Pattern") == page.input_value('[name="pattern"]') == "staircase"
    assert cell("ContactFrom") == "contact length"
    assert (cell("BaseKind"), cell("BaseIRI")) == ("IRI", 1.0)  # the page's 1.0m/km
    assert cell("Beta") == float(page.input_value('[name="beta"]'))
    assert page.locator("#dl-status").inner_text().startswith("Saved jointride-joint.xlsx")
    page.fill('[name="fault"]', "3")  # refused as the command line refuses it
    page.click("#dl-xlsx")
    page.wait_for_function("document.getElementById('dl-status').textContent"
                           ".startsWith('No workbook: ')")
    assert "Invalid value for '--fault': '3': no unit" in page.locator("#dl-status").inner_text()


def test_profile_page_same_base_name_matched_by_upload_id(page, live_server, capsys,
                                                          tmp_path, doubled_example):
    """Item 4: run1/profile.erd and run2/profile.erd (different content) each get their
    own faults and plots."""
    base, _ = live_server
    one, two = Path(EXAMPLE).read_bytes(), doubled_example
    page.goto(base + "/profiles")
    analyse(page, [("profile.erd", one), ("profile.erd", two)])
    sections = page.locator("#report .file")
    assert sections.count() == 2
    ids = [sections.nth(i).get_attribute("data-upload") for i in range(2)]
    assert len(set(ids)) == 2
    for i, data in enumerate((one, two)):
        path = tmp_path / f"run{i + 1}.erd"
        path.write_bytes(data)
        iri = cli_json(capsys, "iri", str(path), "--json", "--workers", "1", "-q")
        faults = cli_json(capsys, "faults", str(path), "--section-length", "0.1mi", "--json",
                          "--workers", "1", "-q")
        sec = sections.nth(i)
        assert sec.locator("h2").first.inner_text().startswith("profile.erd: ")
        for name in ("LWP", "RWP"):
            assert float(sec.locator(f'.card[data-iri="{name}"] .value').inner_text()) == shown(
                iri["files"][0]["channels"][name]["iri_m_per_km"])
            assert float(sec.locator(f'.card[data-key="mean |fault| {name}"] .value')
                         .inner_text()) == shown(
                faults["files"][0]["channels"][name]["mean_abs_fault_mm"]), (i, name)
    # each file's plot is its own: the second profile is twice the first
    y0, y1 = (page.evaluate(f"document.getElementById('p-profile-{i}').data[0].y")
              for i in (0, 1))
    assert y1 == pytest.approx([2 * v for v in y0], rel=1e-12)
    # and the joints marked on it are its own file's
    j0, j1 = (page.evaluate(f"document.getElementById('p-profile-{i}').data[2].text")
              for i in (0, 1))
    assert j0 != j1


def test_profile_page_reports_the_files_that_succeeded(page, live_server, capsys, tmp_path):
    """Item 3: one failed file: reports of the others, the failure listed by the buttons."""
    from openpyxl import load_workbook

    base, _ = live_server
    bad = b"distance_m,elevation_m\n0,0\n0.25,x\n"
    (tmp_path / "bad.csv").write_bytes(bad)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert main(["iri", "bad.csv", "-q", "--workers", "1"]) != 0
    except SystemExit as exc:
        assert exc.code != 0
    finally:
        os.chdir(cwd)
    cli_line = [line.removeprefix("jointride: ") for line in capsys.readouterr().err
                .splitlines() if line.startswith("jointride: bad.csv: ")][0]
    page.goto(base + "/profiles")
    analyse(page, [("good.erd", Path(EXAMPLE).read_bytes()), ("bad.csv", bad)])
    assert "1 of 2 files processed" in page.locator("#status").inner_text()
    for b in ("#dl-xlsx", "#dl-xlsx-faults", "#dl-pdf", "#dl-pdf-faults"):
        assert page.locator(b).is_enabled(), b
    items = page.locator("#dl-failures li:not(.head)").all_inner_texts()
    assert items == [cli_line]  # the command line's one line for the failed file
    assert page.locator("#dl-failures").is_visible()
    with page.expect_download() as dl:
        page.click("#dl-xlsx")
    wb = load_workbook(io.BytesIO(Path(dl.value.path()).read_bytes()))  # no suffix of its own
    sources = [r[0] for r in wb["files"].iter_rows(min_row=2, values_only=True)]
    assert sources == ["good.erd"]
    summary = {r[0]: r[1] for r in wb["run"].iter_rows(values_only=True)}
    assert summary["failed: bad.csv"] == cli_line.split(": ", 1)[1]
    assert "1 file left out" in page.locator("#dl-status").inner_text()
    with page.expect_download() as dl:
        page.click("#dl-pdf-faults")
    assert dl.value.suggested_filename == "good.pdf"
    assert Path(dl.value.path()).read_bytes()[:5] == b"%PDF-"
