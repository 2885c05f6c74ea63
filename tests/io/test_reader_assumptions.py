"""Issue 18: budgets before allocation, assumptions in the records, decimal commas, gzip,
UTF-16 and long first lines. Expected values come from the example ERD read directly."""

import gzip
import time
import tracemalloc
from importlib.resources import files
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride import read_profile
from jointride.errors import FormatError, InputError
from jointride.io.decimal import decimal_comma
from jointride.io.text import read_text
from jointride.profiles.quality import quality_report, reading_notes
from jointride.profiles.segments import channel_iri

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")


@pytest.fixture(scope="module")
def erd():
    return read_profile(EXAMPLE)


@pytest.fixture(scope="module")
def truth(erd):
    """IRI of the example's LWP channel as the ERD reader gives it. [m/km]"""
    return channel_iri(erd.channel("LWP"), erd.spacing).iri


def test_truth_is_the_published_example(truth):
    assert truth == pytest.approx(1.396, abs=5e-4)  # the figure for this file


# ----------------------------------------------------------------------------- budgets


def test_resample_to_a_micrometre_refused_before_allocating(tmp_path, erd):
    path = tmp_path / "ex.csv"
    pd.DataFrame({"distance_m": erd.distance, "left_m": erd.channel("LWP")}).to_csv(
        path, index=False)
    read_text(path)  # the parser loaded (and compiled, the first time) before the clock starts
    tracemalloc.start()
    t0 = time.monotonic()
    with pytest.raises(InputError, match=r"resample=1e-06 m: would create 1e\+09 values .*"
                       r"limit of 3e\+07"):
        read_text(path, resample=1e-6)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert time.monotonic() - t0 < 10.0
    assert peak < 50e6  # bytes: the 5e8-sample grid was never allocated (4 GB)


def test_random_faults_time_domain_refused_before_sampling():
    from jointride.model.random_faults import random_faults

    with pytest.raises(InputError, match=r"joints=10000: would create 2.\d+e\+08 samples.*"
                       r"give at most \d+ joints"):
        random_faults(np.full(10_000, 0.003))


def test_compare_resample_refused_before_allocating():
    from jointride.profiles.compare import resample

    with pytest.raises(InputError, match="new_spacing="):
        resample(np.zeros(20001), 0.025, 1e-7)


def test_budget_counts():
    from jointride.budget import check_resample, grid_samples

    assert grid_samples(500.0, 0.025) == 20001
    assert check_resample(500.0, 0.25, 3) == 2001
    assert grid_samples(1.0, 1e-300) == 2**62  # no overflow, no allocation


# ----------------------------------------------------------------------------- assumptions


def _feet_file(tmp_path, erd):
    path = tmp_path / "ft.csv"  # stations in ft, elevations in m, no unit in the names
    pd.DataFrame({"station": erd.distance / 0.3048, "left": erd.channel("LWP"),
                  "right": erd.channel("RWP")}).to_csv(path, index=False)
    return path


def test_assumed_units_are_notes_and_the_feet_stations_a_warning(tmp_path, erd, truth):
    p = read_profile(_feet_file(tmp_path, erd))
    notes = reading_notes(p)
    assert {(n.code, n.details.get("field")) for n in notes} >= {
        ("unit_assumed", "distance_unit"), ("unit_assumed", "elevation_unit"),
        ("delimiter_inferred", "delimiter")}
    rep = quality_report(p)
    suspect = [w for w in rep.warnings if w.code == "distance_unit_suspect"]
    assert len(suspect) == 1 and suspect[0].details["suggested_distance_unit"] == "ft"
    assert suspect[0].details["spacing_if_suggested_m"] == pytest.approx(0.025, rel=1e-6)
    assert "--distance-unit ft" in suspect[0].message
    doc = rep.to_dict()
    assert any("distance unit not given" in n for n in doc["notes"])
    # the fix the warning gives gives the true IRI
    fixed = read_profile(_feet_file(tmp_path, erd), distance_unit="ft")
    assert channel_iri(fixed.channel("left"), fixed.spacing).iri == pytest.approx(truth,
                                                                                  rel=1e-4)
    assert not [w for w in quality_report(fixed).warnings if w.code == "distance_unit_suspect"]


def test_cli_records_and_csv_carry_the_notes(tmp_path, erd):
    import json

    from click.testing import CliRunner

    from jointride.cli.profiles import faults_command, iri_command

    path = _feet_file(tmp_path, erd)
    out = tmp_path / "seg.csv"
    res = CliRunner().invoke(iri_command, [str(path), "--json", "--no-psi", "--csv", str(out)])
    assert res.exit_code == 0, res.output
    rec = json.loads(res.stdout)["files"][0]
    assert [a["code"] for a in rec["assumptions"]].count("unit_assumed") == 2
    assert any("assumed m" in n for n in rec["notes"])
    assert "distance_unit_suspect" in {w["code"] for w in rec["warnings"]}
    frame = pd.read_csv(out, keep_default_na=False)
    assert set(frame["notes"]) == {"unit_assumed; unit_assumed; delimiter_inferred"}
    res = CliRunner().invoke(faults_command, [str(path), "--json", "--no-model"])
    assert res.exit_code == 0, res.output
    rec = json.loads(res.stdout)["files"][0]
    assert [a["code"] for a in rec["assumptions"]].count("unit_assumed") == 2


def test_a_file_that_states_everything_has_no_unit_note(erd):
    assert [n.code for n in reading_notes(erd)] == []


# ----------------------------------------------------------------------------- decimal commas


def _comma(v, fmt="{:.3f}"):
    return fmt.format(v).replace(".", ",")


def test_one_column_of_decimal_commas_is_one_channel(tmp_path, erd, truth):
    path = tmp_path / "eu.txt"
    path.write_text("".join(_comma(v) + "\n" for v in erd.channel("LWP") * 1000))
    p = read_profile(path, spacing=0.025, elevation_unit="mm")
    assert len(p.channels) == 1  # not split into whole part and decimals
    assert channel_iri(p.channel(p.channels[0]), p.spacing).iri == pytest.approx(truth,
                                                                                  rel=2e-3)
    assert "decimal_comma" in {n.code for n in reading_notes(p)}


def test_semicolon_file_with_decimal_commas(tmp_path, erd, truth):
    path = tmp_path / "eu.csv"
    rows = "".join(f"{_comma(d)};{_comma(a)};{_comma(b)}\n" for d, a, b in zip(
        erd.distance, erd.channel("LWP") * 1000, erd.channel("RWP") * 1000, strict=True))
    path.write_text("distance;left;right\n" + rows)
    p = read_profile(path, elevation_unit="mm")
    assert p.channels == ["left", "right"] and p.spacing == pytest.approx(0.025)
    assert channel_iri(p.channel("left"), p.spacing).iri == pytest.approx(truth, rel=2e-3)


def test_whitespace_file_with_decimal_commas(tmp_path, erd, truth):
    # a European text export: "0,025 -2,668 -2,708", fields by spaces
    path = tmp_path / "eu.txt"
    rows = "".join(f"{_comma(d)}  {_comma(a)} {_comma(b)}\n" for d, a, b in zip(
        erd.distance, erd.channel("LWP") * 1000, erd.channel("RWP") * 1000, strict=True))
    path.write_text("distance left right\n" + rows)
    p = read_profile(path, elevation_unit="mm")
    assert p.channels == ["left", "right"] and p.spacing == pytest.approx(0.025)
    assert channel_iri(p.channel("left"), p.spacing).iri == pytest.approx(truth, rel=2e-3)
    assert "whitespace" in p.metadata["decimal_comma"]


def test_a_dos_end_of_file_mark_is_not_data(tmp_path, erd):
    # old DOS editors and profiler software end a file with Ctrl-Z (0x1A)
    src = Path(EXAMPLE).read_bytes()
    path = tmp_path / "dos.erd"
    path.write_bytes(src.replace(b"\n", b"\r\n") + b"\x1a")
    p = read_profile(path)
    np.testing.assert_array_equal(p.elevation, erd.elevation)
    # only as the last byte: a Ctrl-Z among the data is still refused, by line
    bad = tmp_path / "mid.erd"
    lines = src.splitlines(keepends=True)
    bad.write_bytes(b"".join(lines[:20]) + b"\x1a\n" + b"".join(lines[20:]))
    with pytest.raises(FormatError, match="line 21"):
        read_profile(bad)


def test_ambiguous_whole_number_pairs_refused_with_the_fix(tmp_path):
    path = tmp_path / "amb.csv"
    path.write_text("1,5\n2,25\n1,125\n")
    with pytest.raises(FormatError, match="--delimiter ,"):
        read_profile(path, spacing=0.025)
    p = read_profile(path, spacing=0.025, delimiter=",", distance_column=None)
    assert len(p.channels) == 2  # the fix: read as two columns


def test_increasing_first_numbers_are_a_distance_column(tmp_path):
    path = tmp_path / "int.csv"
    path.write_text("".join(f"{i},{(i * 7) % 5}\n" for i in range(50)))
    assert decimal_comma(path) is None
    p = read_profile(path)
    assert len(p.channels) == 1 and p.spacing == 1.0


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-50, 50, allow_nan=False), min_size=3, max_size=40))
def test_decimal_comma_values_read_as_written(tmp_path_factory, values):
    path = tmp_path_factory.mktemp("dc") / "v.csv"
    path.write_text("x;z\n" + "".join(f"{_comma(i * 0.25, '{:.2f}')};{_comma(v, '{:.4f}')}\n"
                                     for i, v in enumerate(values)))
    p = read_profile(path, distance_column="x")
    np.testing.assert_allclose(p.channel("z"), np.round(values, 4), atol=1e-12)


# ------------------------------------------------------------------- gzip, UTF-16, long lines


def test_gzip_read_by_magic_bytes(tmp_path, erd):
    from pathlib import Path

    data = Path(EXAMPLE).read_bytes()
    for name in ("ex.erd.gz", "noext"):
        path = tmp_path / name
        path.write_bytes(gzip.compress(data))
        p = read_profile(path)
        np.testing.assert_array_equal(p.elevation, erd.elevation)
        assert p.source == str(path) and p.metadata["compression"] == "gzip"


def test_gzip_bomb_refused(tmp_path, monkeypatch):
    import jointride.budget

    monkeypatch.setattr(jointride.budget, "MAX_DECOMPRESSED_BYTES", 1000)
    path = tmp_path / "bomb.csv.gz"
    path.write_bytes(gzip.compress(b"0,0\n" * 10_000))
    with pytest.raises(FormatError, match="larger than 1000 bytes once decompressed"):
        read_profile(path)


@pytest.mark.parametrize("codec,shown", [("utf-16", "UTF-16"), ("utf-16-le", "UTF-16"),
                                         ("utf-32", "UTF-32")])
def test_utf16_named_with_the_hint(tmp_path, codec, shown):
    path = tmp_path / "w.csv"
    path.write_bytes("distance_m,left_m\n0,0\n0.25,0.001\n".encode(codec))
    with pytest.raises(FormatError, match=f"{shown}.*save the file as UTF-8"):
        read_profile(path)


@pytest.mark.parametrize("where", ["comment", "header"])
def test_a_first_line_over_64_kib_is_read(tmp_path, erd, where):
    path = tmp_path / "long.csv"
    rows = "".join(f"{d:.3f},{z:.6f}\n" for d, z in zip(erd.distance, erd.channel("LWP"),
                                                        strict=True))
    if where == "comment":
        path.write_text("# " + "x" * 70_000 + "\ndistance_m,left_m\n" + rows)
    else:
        path.write_text("distance_m,left_m" + " " * 70_000 + "\n" + rows)
    p = read_profile(path)
    np.testing.assert_allclose(p.channel(p.channels[0]), erd.channel("LWP"), atol=1e-9)


# ------------------------------------------------- assumed units that look like another one


def _suspects(p):
    return [w for w in quality_report(p).warnings if w.code.endswith("_unit_suspect")]


def test_inch_stations_in_feet_a_warning_naming_the_column_and_the_fix(tmp_path, erd):
    # a 1-inch profiler writing stations in ft: steps of 1/12 = 0.0833 "m"
    n = 4000
    path = tmp_path / "inch.csv"
    pd.DataFrame({"station": np.arange(n) / 12.0,
                  "left": erd.channel("LWP")[:n]}).to_csv(path, index=False)
    p = read_profile(path)
    (w,) = _suspects(p)
    assert w.code == "distance_unit_suspect"
    assert w.details["suggested_distance_unit"] == "ft"
    assert w.details["spacing_if_suggested_m"] == pytest.approx(0.0254, rel=1e-9)  # 1 in
    assert w.details["column"] == "station"
    assert "distance column `station` has no unit; assumed m, but its steps of 0.08333" in \
        w.message
    assert "give `--distance-unit ft` or name the column `station_ft`" in w.message
    # both fixes the message gives read the file at 1 in
    assert read_profile(path, distance_unit="ft").spacing == pytest.approx(0.0254, rel=1e-9)
    renamed = tmp_path / "renamed.csv"
    renamed.write_text(path.read_text().replace("station,", "station_ft,", 1))
    q = read_profile(renamed)
    assert q.spacing == pytest.approx(0.0254, rel=1e-9) and not _suspects(q)


def test_the_warning_is_in_the_json_record(tmp_path, erd):
    import json

    from click.testing import CliRunner

    from jointride.cli.profiles import iri_command

    res = CliRunner().invoke(iri_command, [str(_feet_file(tmp_path, erd)), "--json", "--no-psi"])
    assert res.exit_code == 0, res.output
    (w,) = [w for w in json.loads(res.stdout)["files"][0]["warnings"]
            if w["code"] == "distance_unit_suspect"]
    assert "`--distance-unit ft` or name the column `station_ft`" in w["message"]


@pytest.mark.parametrize("dx", [0.025, 0.25 * 0.3048, 0.3048, 0.25])
def test_metre_files_on_usual_grids_have_no_unit_warning(tmp_path, erd, dx):
    # 25 mm, 0.25 ft and 1 ft expressed in m, 0.25 m: usual intervals in metres
    n = 3000
    path = tmp_path / "m.csv"
    pd.DataFrame({"station": np.arange(n) * dx,
                  "left": erd.channel("LWP")[:n]}).to_csv(path, index=False)
    assert _suspects(read_profile(path)) == []


def test_the_shipped_example_as_unitless_csv_has_no_unit_warning(tmp_path, erd):
    path = tmp_path / "ex.csv"
    pd.DataFrame({"station": erd.distance, "left": erd.channel("LWP"),
                  "right": erd.channel("RWP")}).to_csv(path, index=False)
    p = read_profile(path)
    assert p.metadata["units_assumed"] == ["elevation", "distance"]
    assert _suspects(p) == []


def test_inch_elevations_a_warning_with_the_iri_they_would_give(tmp_path, erd, truth):
    path = tmp_path / "in.csv"
    pd.DataFrame({"distance_m": erd.distance,
                  "left": erd.channel("LWP") / 0.0254}).to_csv(path, index=False)
    p = read_profile(path)
    (w,) = _suspects(p)
    assert (w.code, w.channel) == ("elevation_unit_suspect", "left")
    assert w.details["suggested_elevation_unit"] == "in"
    # IRI is linear in the elevations: the IRI as read, times one inch, is the true one
    assert w.details["iri_m_per_km"] == pytest.approx(truth / 0.0254, rel=1e-6)
    assert w.details["iri_if_suggested_m_per_km"] == pytest.approx(truth, rel=1e-6)
    assert "give `--elevation-unit in` or name the column `left_in`" in w.message
    assert "implausible_iri" not in {x.code for x in quality_report(p).warnings}
    fixed = read_profile(path, elevation_unit="in")
    assert channel_iri(fixed.channel("left"), fixed.spacing).iri == pytest.approx(truth,
                                                                                  rel=1e-6)
    assert _suspects(fixed) == []


def test_stated_elevation_units_keep_the_plain_implausible_iri(tmp_path, erd):
    path = tmp_path / "mm.csv"  # the unit is stated (m) and wrong: no unit was assumed
    pd.DataFrame({"distance_m": erd.distance,
                  "left_m": erd.channel("LWP") * 1000}).to_csv(path, index=False)
    codes = {w.code for w in quality_report(read_profile(path)).warnings}
    assert "implausible_iri" in codes and "elevation_unit_suspect" not in codes
