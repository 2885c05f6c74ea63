"""Excel workbooks of iri, faults, compare and sweep: the values of --json, units, layout."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st
from openpyxl import load_workbook

from jointride.cli import cli
from jointride.export import xlsx
from jointride.export.xlsx import Table, column_header, write_workbook
from jointride.io import write_csv
from jointride.profile import Profile
from jointride.profiles.synthetic import synthetic_jointed_profile
from jointride.standards import e1926

#: Cell against JSON number: openpyxl writes a double with 16 significant digits
#: ("%.16g"), one short of a round trip, so a value read back may differ from the
#: JSON's by one unit in the 16th digit (relative 1e-15 covers it; 1e-13 would not
#: catch a value written from float32).
REL = 1e-15


def same(cells, values):
    return cells == pytest.approx(values, rel=REL, abs=0.0)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("xlsx")
    a = synthetic_jointed_profile(240, 0.025, target_iri=1.5, faults=np.full(60, 0.003), rng=1)
    b = synthetic_jointed_profile(240, 0.025, target_iri=1.8, faults=np.full(60, 0.002), rng=2)
    paths = []
    for name, (ya, yb) in {"one": (a.elevation, b.elevation),
                           "two": (b.elevation, a.elevation)}.items():
        p = d / f"{name}.csv"
        write_csv(Profile(np.c_[ya, yb], 0.025, ["left", "right"]), p)
        paths.append(str(p))
    return {"paths": paths, "left": a.elevation, "right": b.elevation, "dir": d}


def run(args):
    return CliRunner().invoke(cli, args, catch_exceptions=False)


def test_iri_workbook_holds_the_json_values(files, tmp_path) -> None:
    book = tmp_path / "iri.xlsx"
    res = run(["iri", *files["paths"], "--json", "--threshold", "2.5m/km", "--workers", "1",
               "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    sheets = pd.read_excel(book, sheet_name=None)
    assert {"results", "run", "notes", "files", "channels", "segments", "localized roughness",
            "PSI", "warnings", "plots"} <= set(sheets)
    seg = sheets["segments"]
    json_segs = [s for f in doc["files"] for s in f["segments"]]
    assert len(seg) == len(json_segs)
    assert same(seg["IRI [m/km]"].tolist(), [s["iri_m_per_km"] for s in json_segs])
    assert same(seg["start [m]"].tolist(), [s["start_m"] for s in json_segs])
    assert seg["source"].tolist() == [f["source"] for f in doc["files"] for _ in f["segments"]]
    ch = sheets["channels"]
    left = ch[(ch["source"] == files["paths"][0]) & (ch["channel"] == "left")]
    # the independent value: ASTM E1926 IRI of the elevations written to the file
    # (rel 1e-9: the CSV holds the elevations to 1e-9 m and more)
    assert left["IRI [m/km]"].item() == pytest.approx(e1926.iri(files["left"], 0.025),
                                                      rel=1e-9)
    fl = sheets["files"]
    assert same(fl["MRI [m/km]"].tolist(), [f["mri_m_per_km"] for f in doc["files"]])


def test_iri_workbook_us_units(files, tmp_path) -> None:
    book = tmp_path / "iri_us.xlsx"
    res = run(["iri", files["paths"][0], "--json", "--units", "us", "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    (rec,) = json.loads(res.stdout)["files"]
    seg = pd.read_excel(book, sheet_name="segments")
    assert same(seg["IRI [in/mi]"].tolist(), [s["iri_in_per_mi"] for s in rec["segments"]])
    assert same(seg["end [ft]"].tolist(), [s["end_ft"] for s in rec["segments"]])
    # 0.1 mi = 528 ft segments by default with --units us, ends on the sample grid
    # (within one 25 mm = 0.082 ft interval)
    assert seg["end [ft]"].iloc[0] == pytest.approx(528.0, abs=0.025 / 0.3048)
    summary = pd.read_excel(book, sheet_name="run")
    assert summary.loc[summary["item"] == "units", "value"].item().startswith("US customary")


def test_layout_numbers_freeze_filter_images(files, tmp_path) -> None:
    book = tmp_path / "layout.xlsx"
    res = run(["iri", files["paths"][0], "--xlsx", str(book), "--threshold", "2m/km"])
    assert res.exit_code == 0, res.output
    wb = load_workbook(book)
    for ws in wb.worksheets:
        if ws.title == "plots":
            continue
        assert ws.freeze_panes == "A2", ws.title
        assert ws.auto_filter.ref and ws.auto_filter.ref.startswith("A1:"), ws.title
        header = [c.value for c in ws[1]]
        for j, label in enumerate(header):
            cells = [ws.cell(row=r, column=j + 1) for r in range(2, ws.max_row + 1)]
            values = [c.value for c in cells if c.value is not None]
            if values and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                              for v in values):
                # a numeric column: stored as numbers and labelled with a unit
                assert all(c.data_type == "n" for c in cells if c.value is not None)
                assert label.endswith("]") and "[" in label, (ws.title, label)
    seg = wb["segments"]
    header = [c.value for c in seg[1]]
    col = header.index("IRI [m/km]") + 1
    assert isinstance(seg.cell(row=2, column=col).value, float)
    # profile, segments and continuous IRI of the one file
    assert len(wb["plots"]._images) == 3


def test_faults_workbook_holds_the_json_joints(files, tmp_path) -> None:
    book = tmp_path / "faults.xlsx"
    res = run(["faults", files["paths"][0], "--json", "--section-length", "100m",
               "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    (rec,) = json.loads(res.stdout)["files"]
    sheets = pd.read_excel(book, sheet_name=None)
    joints = sheets["joints"]
    for name in ("left", "right"):
        mine = joints[joints["channel"] == name]
        want = rec["channels"][name]["joints"]
        assert same(mine["position [m]"].tolist(), [j["position_m"] for j in want])
        assert same(mine["fault [mm]"].tolist(), [j["fault_mm"] for j in want])
    ch = sheets["channels"].set_index("channel")
    # the synthetic faults: 3 mm on the left path, 2 mm on the right (0.3 mm: the
    # measurement's noise and curl bias on this 240 m profile)
    assert ch.loc["left", "mean |fault| [mm]"] == pytest.approx(3.0, abs=0.3)
    assert ch.loc["right", "mean |fault| [mm]"] == pytest.approx(2.0, abs=0.3)
    sec = sheets["sections"]
    assert same(sec["MRI [m/km]"].tolist(), [s["mri_m_per_km"]
                                             for s in rec["sections"]["sections"]])
    assert "left IRI [m/km]" in sec.columns


def test_compare_and_sweep_workbooks(files, tmp_path) -> None:
    book = tmp_path / "cmp.xlsx"
    a, b = files["paths"]
    res = run(["compare", a, a, "--json", "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    doc = json.loads(res.stdout)
    sheets = pd.read_excel(book, sheet_name=None)
    runs = sheets["runs"]
    assert same(runs["IRI [m/km]"].tolist(), [r["iri_m_per_km"] for c in doc["channels"]
                                              for r in c["runs"]])
    # a run against itself: rating 1 at lag 0 (1e-12: rounding of the normalised sum)
    assert sheets["pairs"]["correlation [-1 to 1]"].tolist() == pytest.approx([1.0, 1.0],
                                                                               abs=1e-12)
    book = tmp_path / "sweep.xlsx"
    res = run(["sweep", "fault", "--values", "0mm,2mm,4mm", "--json", "--units", "us",
               "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    rows = json.loads(res.stdout)["rows"]
    sweep = pd.read_excel(book, sheet_name="results")
    assert same(sweep["fault [in]"].tolist(), [r["fault_in"] for r in rows])
    assert sweep["fault [in]"].tolist() == pytest.approx([0.0, 2 / 25.4, 4 / 25.4], rel=1e-12)
    assert same(sweep["PSI total [0-5 scale]"].tolist(), [r["psi_total"] for r in rows])
    assert len(load_workbook(book)["plots"]._images) == 1


def test_output_failure_is_exit_3_and_results_print(files, tmp_path, monkeypatch) -> None:
    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(xlsx, "write_workbook", fail)
    res = run(["iri", files["paths"][0], "--workers", "1", "--xlsx", str(tmp_path / "a.xlsx")])
    assert res.exit_code == 3
    assert "IRI left" in res.stdout
    assert "a.xlsx" in res.stderr and "No space left" in res.stderr
    res = run(["compare", files["paths"][0], files["paths"][0],
               "--xlsx", str(tmp_path / "b.xlsx")])
    assert res.exit_code == 3 and "repeatability" in res.stdout


def test_bad_paths_are_usage_errors(files, tmp_path) -> None:
    res = run(["iri", files["paths"][0], "--xlsx", str(tmp_path / "a.csv")])
    assert res.exit_code == 2 and "expected a .xlsx file" in res.output
    res = run(["iri", files["paths"][0], "--xlsx", str(tmp_path / "no" / "a.xlsx")])
    assert res.exit_code == 2 and "does not exist" in res.output


def test_text_that_looks_like_a_formula_stays_text(tmp_path) -> None:
    out = tmp_path / "f.xlsx"
    write_workbook(out, {"t": Table([{"source": "=HYPERLINK(\"x\")", "iri_m_per_km": 1.5,
                                      "length_m": float("nan")}])})
    ws = load_workbook(out)["t"]
    assert ws["A2"].value == "=HYPERLINK(\"x\")" and ws["A2"].data_type == "s"
    assert ws["B2"].value == 1.5
    assert ws["C2"].value is None  # NaN: an empty cell (the JSON has null)


def test_column_headers() -> None:
    assert column_header("iri_m_per_km") == "IRI [m/km]"
    assert column_header("iri_in_per_mi", "us") == "IRI [in/mi]"
    assert column_header("fault_in", "us") == "fault [in]"
    assert column_header("sigma_j_m_per_s3") == "sigma J [m/s^3]"
    assert column_header("coverage_fraction") == "coverage [fraction]"
    assert column_header("n_joints") == "joints [count]"
    assert column_header("correlation") == "correlation [-1 to 1]"
    assert column_header("tire_pressure_kpa") == "tire pressure [kPa]"
    with pytest.raises(Exception, match="units="):
        column_header("x_m", "imperial")


def test_too_many_rows_is_a_clear_error(monkeypatch, tmp_path) -> None:
    monkeypatch.setattr(xlsx, "MAX_ROWS", 2)
    with pytest.raises(Exception, match="more than a worksheet holds"):
        write_workbook(tmp_path / "x.xlsx", {"joints": Table([{"a_m": 1.0}] * 3)})
    assert not (tmp_path / "x.xlsx").exists()


@given(st.lists(st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(
    min_value=-2**53, max_value=2**53), st.text(max_size=20), st.booleans(), st.none()),
    min_size=1, max_size=20))
def test_cells_round_trip(values) -> None:
    # numbers come back as the same number, non-finite as empty, text as text
    import io

    wb = xlsx.build_workbook({"t": Table([{"v_m": v} for v in values])})
    buf = io.BytesIO()
    wb.save(buf)
    ws = load_workbook(io.BytesIO(buf.getvalue()))["t"]
    got = [ws.cell(row=r + 2, column=1).value for r in range(len(values))]
    for v, g in zip(values, got, strict=True):
        if isinstance(v, float) and not np.isfinite(v):
            assert g is None
        elif isinstance(v, float) and abs(v) > xlsx.EXCEL_MAX:
            assert g == repr(v)  # beyond a numeric cell: the number as text
        elif isinstance(v, str):
            # control characters XML cannot hold are dropped, line ends become \n
            want = xlsx._clean_text(v)
            assert g == (want or None)
        elif isinstance(v, float):
            assert g == pytest.approx(v, rel=REL, abs=0.0)  # 16 digits, see REL
        elif isinstance(v, bool) or v is None:
            assert g is v
        else:  # integers up to 2**53: 16 digits hold them exactly
            assert g == v


def test_a_column_of_nulls_keeps_its_unit(tmp_path) -> None:
    out = tmp_path / "n.xlsx"
    write_workbook(out, {"t": Table([{"channel": "L", "iri_reference_m_per_km": None}])})
    ws = load_workbook(out)["t"]
    assert [c.value for c in ws[1]] == ["channel", "IRI reference [m/km]"]


# ----------------------------------------------------------------- the results sheet first

EXAMPLE = "src/jointride/data/example_jcp.erd"

#: 23 CFR 490.313(b)(1) IRI and (b)(3) faulting bands as the regulation states them
#: (in/mi, in), and the exact conversions (NIST SP 811).
IRI_GOOD, IRI_POOR, FAULT_GOOD, FAULT_POOR = 95.0, 170.0, 0.10, 0.15
IN_PER_MI_PER_M_PER_KM = 1609.344 / 1000.0 / 0.0254


def rating(value, good, poor):
    return "good" if value < good else ("fair" if value <= poor else "poor")


def header_field(path, keyword):
    """A keyword's value read straight from the ERD file's text (not through jointride)."""
    with open(path) as fh:
        for line in fh:
            if line.startswith(keyword):
                return line[8:].strip()
            if line.startswith("END"):
                return None


def table_of(ws):
    header = [c.value for c in ws[1]]
    rows = [dict(zip(header, r, strict=True)) for r in ws.iter_rows(min_row=2, values_only=True)]
    return header, rows


@pytest.mark.parametrize("units", ["si", "us"])
def test_faults_results_sheet_is_the_json(tmp_path, units) -> None:
    book = tmp_path / "f.xlsx"
    res = run(["faults", EXAMPLE, "--json", "--units", units, "--section-length", "0.1mi",
               "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    (rec,) = json.loads(res.stdout)["files"]
    wb = load_workbook(book)
    assert wb.sheetnames[0] == "results" and wb.active.title == "results"
    # metadata after the results and the tables
    assert wb.sheetnames.index("run") > wb.sheetnames.index("notes") > 1
    ws = wb["results"]
    header, rows = table_of(ws)
    lu, iu, fu = ("m", "m/km", "mm") if units == "si" else ("ft", "in/mi", "in")
    lk, ik, fk = ("_m", "_m_per_km", "_mm") if units == "si" else ("_ft", "_in_per_mi", "_in")
    assert header[:8] == ["source", "title", "survey date", "channel", f"length [{lu}]",
                          f"IRI [{iu}]", "IRI rating", "PSI [0-5 scale]"]
    assert f"mean |fault| [{fu}]" in header and "faulting rating" in header
    title, date = header_field(EXAMPLE, "TITLE"), header_field(EXAMPLE, "SURVDATE")
    to_in_per_mi = IN_PER_MI_PER_M_PER_KM if units == "si" else 1.0
    to_in = 1 / 25.4 if units == "si" else 1.0
    for row, (name, ch) in zip(rows[:2], rec["channels"].items(), strict=True):
        assert (row["title"], row["survey date"], row["channel"]) == (title, date, name)
        iri = ch["model"][f"iri_measured{ik}"]
        assert same([row[f"IRI [{iu}]"], row["PSI [0-5 scale]"], row[f"mean |fault| [{fu}]"],
                     row[f"length [{lu}]"]],
                    [iri, ch["model"]["psi_measured"], ch[f"mean_abs_fault{fk}"],
                     ch[f"length{lk}"]])
        assert row["joints [count]"] == ch["n_joints"]
        assert row["IRI rating"] == rating(iri * to_in_per_mi, IRI_GOOD, IRI_POOR)
        fault_in = round(ch[f"mean_abs_fault{fk}"] * to_in, 2)  # 490.311(b)(4)(iii)
        assert row["faulting rating"] == rating(fault_in, FAULT_GOOD, FAULT_POOR)
    both = rows[2]
    left, right = rec["channels"].values()
    mri = (left["model"][f"iri_measured{ik}"] + right["model"][f"iri_measured{ik}"]) / 2
    assert both["channel"].startswith("MRI")
    assert both[f"IRI [{iu}]"] == pytest.approx(mri, rel=1e-14)
    assert both["IRI rating"] == rating(mri * to_in_per_mi, IRI_GOOD, IRI_POOR)
    secs = rec["sections"]["sections"]
    counts = [sum(s["iri_rating"] == c for s in secs) for c in ("good", "fair", "poor")]
    assert both["sections by IRI"] == "{} good, {} fair, {} poor".format(*counts)
    # number formats: the precision each unit carries; the cells keep the full double
    fmt = {h: ws.cell(row=2, column=j + 1).number_format for j, h in enumerate(header)}
    assert fmt[f"IRI [{iu}]"] == ("0.00" if units == "si" else "0.0")
    assert fmt[f"mean |fault| [{fu}]"] == ("0.0" if units == "si" else "0.000")
    assert fmt["PSI [0-5 scale]"] == "0.00" and fmt["joints [count]"] == "0"
    assert ws.cell(row=2, column=header.index(f"IRI [{iu}]") + 1).data_type == "n"


def test_conventions_are_stated_once_and_columns_explained(tmp_path) -> None:
    book = tmp_path / "f.xlsx"
    res = run(["faults", EXAMPLE, "--json", "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    (rec,) = json.loads(res.stdout)["files"]
    wb = load_workbook(book)
    for ws in wb.worksheets:
        if ws.title in ("notes", "run", "plots"):
            continue
        header = [c.value for c in ws[1]]
        assert "sign" not in header, ws.title
        # no jargon left from the record keys
        for jargon in ("IRI smoothed folded", "IRI joints rule", "periodicity null",
                       "n slabs", "abs fault"):
            assert not any(jargon in str(h) for h in header), (ws.title, jargon)
    _, notes = table_of(wb["notes"])
    sign = [n for n in notes if n["record key (--json)"] == "sign"]
    assert len(sign) == 1 and sign[0]["meaning"] == rec["channels"]["LWP"]["sign"]
    model = {n["column"]: n for n in notes if n["sheet"] == "joint model"}
    assert "random-fault rule" in model["IRI from the faults, random-fault rule [m/km]"][
        "meaning"]
    assert model["IRI with the steps removed [m/km]"]["record key (--json)"] == \
        "iri_smoothed_direct_m_per_km"
    # every column of every table is in the notes with its record key
    for ws in wb.worksheets:
        if ws.title in ("notes", "run", "plots"):
            continue
        listed = {n["column"] for n in notes if n["sheet"] == ws.title}
        assert {c.value for c in ws[1]} <= listed, ws.title


def test_number_format_shows_what_the_value_carries() -> None:
    assert xlsx.number_format("iri_m_per_km", [1.23456]) == "0.00"
    assert xlsx.number_format("iri_in_per_mi", [88.4], "us") == "0.0"
    assert xlsx.number_format("fault_mm", [2.0327]) == "0.0"
    assert xlsx.number_format("n_joints", [3, 4]) == "0"
    # a model output of 1e-5 m/km: two significant digits, not 0.00
    fmt = xlsx.number_format("iri_increase_m_per_km", [1.2e-5, 3.4e-5])
    assert f"{3.4e-5:.{len(fmt) - 2}f}" == "0.000034"
    assert xlsx.number_format("x_m", [1e-12]) == "0.00E+00"


def test_iri_us_and_compare_and_sweep_results_first(files, tmp_path) -> None:
    book = tmp_path / "i.xlsx"
    res = run(["iri", files["paths"][0], "--json", "--units", "us", "--xlsx", str(book)])
    (rec,) = json.loads(res.stdout)["files"]
    header, rows = table_of(load_workbook(book)["results"])
    assert [r["channel"] for r in rows] == ["left", "right", "MRI (left, right)"]
    assert same([r["IRI [in/mi]"] for r in rows],
                [rec["channels"]["left"]["iri_in_per_mi"],
                 rec["channels"]["right"]["iri_in_per_mi"], rec["mri_in_per_mi"]])
    assert same([rows[0]["PSI [0-5 scale]"]], [rec["psi"]["left"]["psi"]])
    assert rows[0]["title"] is None  # a CSV file has no header title
    book = tmp_path / "c.xlsx"
    a, _ = files["paths"]
    res = run(["compare", a, a, "--json", "--xlsx", str(book)])
    doc = json.loads(res.stdout)
    wb = load_workbook(book)
    assert wb.sheetnames[0] == "results"
    _, rows = table_of(wb["results"])
    assert same([r["IRI [m/km]"] for r in rows],
                [r["iri_m_per_km"] for c in doc["channels"] for r in c["runs"]])
    assert [r["repeatability pass"] for r in rows] == [
        c["repeatability_pass"] for c in doc["channels"] for _ in c["runs"]]
    book = tmp_path / "s.xlsx"
    res = run(["sweep", "joint-width", "--values", "10mm,30mm", "--pattern", "aligned",
               "--json", "--xlsx", str(book)])
    assert res.exit_code == 0, res.output
    rows = json.loads(res.stdout)["rows"]
    ws = load_workbook(book)["results"]
    header = [c.value for c in ws[1]]
    j = header.index("IRI increase [m/km]") + 1
    got = [ws.cell(row=r + 2, column=j) for r in range(len(rows))]
    assert same([c.value for c in got], [r["iri_increase_m_per_km"] for r in rows])
    # aligned joints without a fault add some 1e-5 m/km: shown with two significant
    # digits of the largest, not as 0.00
    big = max(abs(r["iri_increase_m_per_km"]) for r in rows)
    assert big < 1e-3
    decimals = len(got[0].number_format) - 2
    assert got[0].number_format.startswith("0.") and big * 10 ** decimals >= 10
