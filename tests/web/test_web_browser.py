"""The pages in a real browser: headless Debian chromium driven by Playwright.

Run with the rest of the suite; select with ``-m browser``.  Without chromium they are
skipped, unless CI=true, where a missing browser is a failure (.ci/run installs it).
"""

import io
import json
import os
import shutil
from importlib.resources import files
from pathlib import Path

import pytest

from jointride.cli import main

pytestmark = pytest.mark.browser

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")
IMG = Path(__file__).resolve().parents[2] / "docs" / "img"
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
    page.set_input_files("#files", files=[
        {"name": "north.erd", "mimeType": "text/plain", "buffer": data},
        {"name": "south.erd", "mimeType": "text/plain", "buffer": data}])
    page.click("#analyse")
    page.wait_for_function("document.getElementById('status').textContent.startsWith('Done')")
    seen = page.evaluate("window.seen")
    steps = [t for t in seen if t.startswith(("file 1 of 2: ", "file 2 of 2: "))]
    assert steps, seen  # the first poll comes right after the upload: at least one step
    assert all(t.split(":")[1].split("...")[0].strip() in (
        "waiting for a free worker", "computing IRI", "detecting joints", "preparing plots")
        for t in steps), steps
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
