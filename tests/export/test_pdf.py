"""PDF reports: pages rendered to images are not blank; long profiles get per-mile pages."""

from __future__ import annotations

import math

import numpy as np
import pypdfium2 as pdfium
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.cli import cli
from jointride.export.pdf import PAGE_LENGTH, envelope, iri_pdf, page_windows
from jointride.io import write_csv
from jointride.profile import Profile
from jointride.profiles.reports import roughness_report
from jointride.profiles.synthetic import synthetic_jointed_profile, synthetic_unjointed_profile
from jointride.units import MI

#: Standard deviation of the grey levels (0-255) above which a page is not blank.  A
#: white page is 0; the sparsest real page here (a short warnings page) is above 5.
NOT_BLANK = 2.0


def pages(data: bytes, scale: float = 0.5) -> list[np.ndarray]:
    doc = pdfium.PdfDocument(data)
    try:
        return [np.asarray(doc[i].render(scale=scale).to_pil().convert("L"), dtype=float)
                for i in range(len(doc))]
    finally:
        doc.close()


def test_page_windows_cover_the_profile() -> None:
    w = page_windows(0.0, 10 * MI, "us")
    assert len(w) == 10
    assert w[0] == (0.0, MI) and w[-1][1] == pytest.approx(10 * MI, rel=1e-15)
    assert all(b - a <= MI * (1 + 1e-12) for a, b in w)
    assert all(w[i][1] == w[i + 1][0] for i in range(len(w) - 1))
    assert page_windows(100.0, 100.0 + PAGE_LENGTH["si"], "si") == []  # fits one page
    assert len(page_windows(0.0, 16_100.0, "si")) == 11  # 16.1 km / 1.6 km = 10.06


@settings(max_examples=50, deadline=None)
@given(st.integers(min_value=1, max_value=5000), st.integers(min_value=1, max_value=200),
       st.integers(min_value=0, max_value=2**31))
def test_envelope_keeps_every_extreme(n, buckets, seed) -> None:
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.01, 1.0, n))
    y = rng.standard_normal((n, 2))
    y[rng.random((n, 2)) < 0.05] = np.nan
    xe, ye = envelope(x, y, buckets)
    assert xe.shape[0] == ye.shape[0] <= max(n, 2 * buckets)
    assert np.all(np.diff(xe) >= 0) and set(xe) <= set(x)
    for j in range(2):
        if np.isfinite(y[:, j]).any():
            # the peaks a line plot shows: the same extremes as the samples
            assert np.nanmax(ye[:, j]) == np.nanmax(y[:, j])
            assert np.nanmin(ye[:, j]) == np.nanmin(y[:, j])


def test_iri_pdf_pages_are_not_blank(tmp_path) -> None:
    p = synthetic_jointed_profile(400, 0.025, target_iri=2.0, rng=3)
    path = tmp_path / "a.csv"
    write_csv(Profile(np.c_[p.elevation, p.elevation[::-1]], 0.025, ["left", "right"]), path)
    res = CliRunner().invoke(cli, ["iri", str(path), "--threshold", "2m/km",
                                   "--pdf", str(tmp_path / "a.pdf")], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    imgs = pages((tmp_path / "a.pdf").read_bytes())
    assert len(imgs) == 2  # results, summary and warnings; overview (400 m fits one page)
    for i, img in enumerate(imgs):
        assert img.std() > NOT_BLANK, f"page {i + 1} is blank"


def test_long_profile_has_a_page_per_mile() -> None:
    length = 10 * MI + 100.0  # 10 mi and 100 m: 11 mile pages, the last one short
    sp = synthetic_unjointed_profile(length, 0.25, target_iri=2.0, rng=5)
    y = sp.elevation
    prof = Profile(np.c_[y, np.roll(y, 7)], 0.25, ["left", "right"])
    rep = roughness_report(prof, segment_length=0.1 * MI, threshold=3.0)
    data = iri_pdf(prof, rep, units="us", threshold=3.0)
    n_miles = math.ceil(prof.distance[-1] / MI)
    assert n_miles == 11
    imgs = pages(data, scale=0.3)
    # the text pages (results, summary, the localized-roughness notes), the overview,
    # one page per mile
    overview = next(i for i, t in enumerate(texts(data)) if "Overview:" in t)
    assert 1 <= overview <= 2 and len(imgs) == overview + 1 + n_miles
    for i, img in enumerate(imgs):
        assert img.std() > NOT_BLANK, f"page {i + 1} is blank"
    # the mile pages show different stretches: no two of them render alike
    detail = imgs[overview + 1:]
    diffs = [np.abs(detail[i] - detail[i + 1]).mean() for i in range(n_miles - 1)]
    assert min(diffs) > 1.0
    si = texts(iri_pdf(prof, rep, units="si", threshold=3.0))
    overview = next(i for i, t in enumerate(si) if "Overview:" in t)
    assert len(si) == overview + 1 + math.ceil(prof.distance[-1] / 1600.0)  # 1.6 km pages


def test_faults_pdf_directory_one_per_file(tmp_path) -> None:
    files = []
    for k in range(2):
        p = synthetic_jointed_profile(200, 0.025, target_iri=1.5, faults=np.full(45, 0.003),
                                      rng=10 + k)
        path = tmp_path / f"run{k}.csv"
        write_csv(Profile(np.c_[p.elevation], 0.025, ["left"]), path)
        files.append(str(path))
    out = tmp_path / "reports"
    res = CliRunner().invoke(cli, ["faults", *files, "--section-length", "100m", "--workers",
                                   "1", "--pdf", str(out)], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    made = sorted(f.name for f in out.iterdir())
    assert made == ["run0.pdf", "run1.pdf"]
    imgs = pages((out / "run0.pdf").read_bytes())
    assert len(imgs) == 2  # results, summary, sections and warnings; overview
    assert all(img.std() > NOT_BLANK for img in imgs)


def test_pdf_write_failure_is_exit_3(tmp_path) -> None:
    p = synthetic_jointed_profile(60, 0.025, rng=1)
    path = tmp_path / "x.csv"
    write_csv(Profile(np.c_[p.elevation], 0.025, ["left"]), path)
    out = tmp_path / "pdfs"
    (out / "x.pdf").mkdir(parents=True)  # a directory where the report should go
    res = CliRunner().invoke(cli, ["iri", str(path), "--workers", "1", "--pdf", str(out)],
                             catch_exceptions=False)
    assert res.exit_code == 3
    assert "IRI left" in res.stdout and "x.pdf" in res.stderr
    res = CliRunner().invoke(cli, ["iri", str(path), str(path), "--pdf",
                                   str(tmp_path / "one.pdf")])
    assert res.exit_code == 2 and "give a directory" in res.output


def test_compare_and_sweep_pdf(tmp_path) -> None:
    p = synthetic_jointed_profile(150, 0.025, rng=2)
    path = tmp_path / "r.csv"
    write_csv(Profile(np.c_[p.elevation], 0.025, ["left"]), path)
    res = CliRunner().invoke(cli, ["compare", str(path), str(path), "--pdf",
                                   str(tmp_path / "c.pdf")], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    imgs = pages((tmp_path / "c.pdf").read_bytes())
    assert len(imgs) == 2 and all(i.std() > NOT_BLANK for i in imgs)  # results, plots
    res = CliRunner().invoke(cli, ["sweep", "fault", "--values", "0mm,2mm", "--pdf",
                                   str(tmp_path / "s.pdf")], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    imgs = pages((tmp_path / "s.pdf").read_bytes())
    assert len(imgs) == 2 and all(i.std() > NOT_BLANK for i in imgs)  # table, figure
    res = CliRunner().invoke(cli, ["sweep", "fault", "--values", "0mm", "--pdf",
                                   str(tmp_path / "s.png")])
    assert res.exit_code == 2 and "expected a .pdf file" in res.output


def test_reports_of_a_profile_with_dropouts_and_a_dead_channel(tmp_path) -> None:
    a = synthetic_jointed_profile(300, 0.025, target_iri=1.5, faults=np.full(70, 0.003),
                                  rng=1).elevation
    b = a.copy()
    b[2000:2400] = np.nan  # a 10 m dropout
    dead = np.full_like(a, np.nan)
    path = tmp_path / "drop.csv"
    write_csv(Profile(np.c_[a, b, dead], 0.025, ["left", "right", "dead"]), path)
    for cmd in ("iri", "faults"):
        out = tmp_path / f"{cmd}.pdf"
        book = tmp_path / f"{cmd}.xlsx"
        res = CliRunner().invoke(cli, [cmd, str(path), "--units", "us", "--pdf", str(out),
                                       "--xlsx", str(book)], catch_exceptions=False)
        assert res.exit_code == 0, res.output
        imgs = pages(out.read_bytes())
        assert len(imgs) >= 2 and all(i.std() > NOT_BLANK for i in imgs)
        check_pages(out.read_bytes())  # numbered, none near empty
    import pandas as pd

    ch = pd.read_excel(tmp_path / "iri.xlsx", sheet_name="channels").set_index("channel")
    assert bool(ch.loc["dead", "valid"]) is False
    assert pd.isna(ch.loc["dead", "IRI [in/mi]"])  # no IRI: an empty cell, not 0 or text
    ch = pd.read_excel(tmp_path / "faults.xlsx", sheet_name="channels").set_index("channel")
    assert "every sample is NaN" in ch.loc["dead", "error"]


# ----------------------------------------------------------------- the first page, page numbers

EXAMPLE = "src/jointride/data/example_jcp.erd"

#: Lines of text every page holds at least (a page of one table row and its heading has 5).
MIN_LINES = 5


def texts(data: bytes) -> list[str]:
    """The text of each page, as pdfium extracts it."""
    doc = pdfium.PdfDocument(data)
    try:
        return [doc[i].get_textpage().get_text_range() for i in range(len(doc))]
    finally:
        doc.close()


def header_field(path, keyword):
    """A keyword's value read straight from the ERD file's text (not through jointride)."""
    with open(path) as fh:
        for line in fh:
            if line.startswith(keyword):
                return line[8:].strip()
    return None


def check_pages(data: bytes) -> list[str]:
    pages_text = texts(data)
    n = len(pages_text)
    for k, t in enumerate(pages_text, 1):
        assert f"page {k} of {n}" in t, (k, t[-200:])
        lines = [ln for ln in t.splitlines() if ln.strip()]
        assert len(lines) >= MIN_LINES, (k, lines)
    return pages_text


@pytest.mark.parametrize("units", ["si", "us"])
def test_faults_first_page_has_title_date_and_rated_results(tmp_path, units) -> None:
    import json

    out = tmp_path / "f.pdf"
    res = CliRunner().invoke(cli, ["faults", EXAMPLE, "--json", "--units", units,
                                   "--pdf", str(out)], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    (rec,) = json.loads(res.stdout)["files"]
    first, *rest = check_pages(out.read_bytes())
    assert header_field(EXAMPLE, "TITLE") in first
    assert f"Survey date: {header_field(EXAMPLE, 'SURVDATE')}" in first
    assert f"File: {EXAMPLE}" in first
    ik, d = ("_m_per_km", 2) if units == "si" else ("_in_per_mi", 1)
    lk = "_m" if units == "si" else "_ft"
    # the key results: IRI as measured and the joints of each wheel path, rated
    to_in_per_mi = 63.36 if units == "si" else 1.0
    for name, ch in rec["channels"].items():
        iri = ch["model"][f"iri_measured{ik}"]
        grade = "good" if iri * to_in_per_mi < 95 else "fair" if iri * to_in_per_mi <= 170 \
            else "poor"
        assert any(line.startswith(f"{name} ") and f" {iri:.{d}f} {grade} " in line
                   and f" {ch['n_joints']} " in line for line in first.splitlines()), name
    length = rec["channels"]["LWP"][f"length{lk}"]
    assert f"{length:.{2 if units == 'si' else 1}f}" in first
    assert "Ratings (whole length)" in first and "23 CFR 490.313" in first
    # the warnings and notes are not a page of their own
    assert len(rest) == 1  # the overview (500 m fit one page)


def test_iri_compare_sweep_pages_are_numbered_and_full(tmp_path) -> None:
    out = tmp_path / "i.pdf"
    res = CliRunner().invoke(cli, ["iri", EXAMPLE, "--units", "us", "--pdf", str(out)],
                             catch_exceptions=False)
    assert res.exit_code == 0, res.output
    first = check_pages(out.read_bytes())[0]
    assert header_field(EXAMPLE, "TITLE") in first and "Warnings and notes" in first
    assert "MRI (LWP, RWP)" in first and "[in/mi]" in first
    res = CliRunner().invoke(cli, ["compare", EXAMPLE, EXAMPLE, "--pdf",
                                   str(tmp_path / "c.pdf")], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    assert "Repeat-run comparison" in check_pages((tmp_path / "c.pdf").read_bytes())[0]
    res = CliRunner().invoke(cli, ["sweep", "fault", "--values", "0mm,2mm", "--pdf",
                                   str(tmp_path / "s.pdf")], catch_exceptions=False)
    assert res.exit_code == 0, res.output
    check_pages((tmp_path / "s.pdf").read_bytes())


def test_pack_fills_pages_and_splits_long_tables() -> None:
    from jointride.export.pdf import PAGE_LINES, pack, table_block, text_block

    rows = [[str(i), "x"] for i in range(100)]
    blocks = [text_block(["Title"], "title"), text_block(["a", "b"]),
              table_block(["n", "v"], rows), text_block(["Notes"], "heading"),
              text_block(["one line"])]
    pages_ = pack(blocks)
    # every row once, in order, across the pages; no page over its height
    got = [r[0] for p in pages_ for b in p if b.kind == "table" for r in b.rows]
    assert got == [str(i) for i in range(100)]
    assert all(sum(b.height() for b in p) <= PAGE_LINES for p in pages_)
    # 100 one-line rows plus the title need three pages; the heading and its line
    # follow the table's last rows on the last page, which is not near empty
    assert len(pages_) == 3
    assert [b.kind for b in pages_[-1]][-2:] == ["heading", "text"]
    assert sum(b.height() for b in pages_[-1]) >= MIN_LINES
