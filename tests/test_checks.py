"""Argument checks written once (jointride.checks) and the library doors that use them."""

import csv
import io
import json
import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import jointride
from jointride import checks
from jointride.checks import RANGES, as_elevation, check_spacing, csv_cell, csv_frame, csv_json
from jointride.errors import InputError
from jointride.profiles import faults, jerk, segments
from jointride.profiles.faults import _common  # noqa: F401  (faults._common below)
from jointride.standards import e1926

DX = 0.25


def profile(n=2000, seed=3):
    """A random-walk profile of a few m/km [m] (0.25 m spacing, 500 m)."""
    return np.cumsum(np.random.default_rng(seed).normal(0.0, 1e-3, n))


# ------------------------------------------------------------------ spacing


@pytest.mark.parametrize("bad", [True, False, np.True_, "0.25", b"0.25", None, [0.25],
                                 np.array([0.25]), 0.25 + 0j, float("nan"), float("inf"),
                                 0.0, -0.25, 10**400])
def test_spacing_refused(bad):
    with pytest.raises(InputError, match="spacing"):
        check_spacing(bad)


@pytest.mark.parametrize("good, value", [(0.25, 0.25), (1, 1.0), (np.float32(0.25), 0.25),
                                         (np.int64(2), 2.0), (np.float64(0.1), 0.1)])
def test_spacing_accepted(good, value):
    out = check_spacing(good)
    assert type(out) is float and out == value


@pytest.mark.parametrize(
    "call",
    [
        lambda y, dx: jointride.iri(y, dx),
        lambda y, dx: segments.channel_iri(y, dx),
        lambda y, dx: segments.segment_iri(y, dx, 100.0),
        lambda y, dx: segments.continuous_iri(y, dx),
        lambda y, dx: faults.fault_survey(y, dx),
        lambda y, dx: faults.detect_joints(y, dx),
    ],
)
@pytest.mark.parametrize("bad", [True, "0.25", np.array([0.25])])
def test_library_doors_refuse_booleans_and_non_numbers_as_spacing(call, bad):
    # spacing=True was taken as 1 m and spacing="0.25" as 0.25 m
    with pytest.raises(InputError, match="spacing"):
        call(profile(), bad)


def test_segment_length_true_is_not_one_metre():
    with pytest.raises(InputError, match="segment_length"):
        segments.segment_iri(profile(), DX, True)


# ------------------------------------------------------------------ elevations


def masked_profile():
    """A profile with masked samples holding a logger's -9999, and its clean twin.

    The clean twin is linear across each masked sample, so linear filling of the
    masked samples gives it back exactly.
    """
    y = profile()
    idx = np.array([100, 101, 700, 1500])
    clean = y.copy()
    for a, b in ((99, 102), (699, 701), (1499, 1501)):  # make the gaps straight lines
        clean[a + 1 : b] = np.interp(np.arange(a + 1, b), [a, b], [clean[a], clean[b]])
    data = clean.copy()
    data[idx] = -9999.0  # what a logger writes under its "invalid" flag
    mask = np.zeros(len(y), dtype=bool)
    mask[idx] = True
    return np.ma.array(data, mask=mask), clean, idx


def test_iri_of_a_masked_array_is_refused_not_computed_on_the_masked_data():
    m, _, _ = masked_profile()
    # the masked data alone give thousands of m/km (the 8,142 instead of 8.02)
    assert e1926.iri(m.data, DX) > 1000
    with pytest.raises(InputError, match="elevation\\[100\\]=nan"):
        jointride.iri(m, DX)


def test_a_mask_is_honoured_as_dropouts():
    m, clean, idx = masked_profile()
    # filled linearly, the masked samples are the clean twin's straight lines, so the
    # result is the plain E1926 IRI of the clean twin; 1e-9 relative: the fill's
    # interpolation rounds differently from the twin's, by about one ulp per sample
    res = segments.channel_iri(m, DX, fill="linear")
    assert res.valid and res.n_dropout == len(idx)
    assert res.iri == pytest.approx(e1926.iri(clean, DX), rel=1e-9)
    # without a fill, the masked samples are dropouts, exactly as with NaN in their place
    # (IRI over the valid length, with its coverage)
    nan = np.where(m.mask, np.nan, m.data)
    a, b = segments.channel_iri(m, DX), segments.channel_iri(nan, DX)
    assert a.valid == b.valid and a.reason == b.reason and a.iri == b.iri
    assert a.coverage == b.coverage < 1.0
    assert a.iri_excluding_dropouts == b.iri_excluding_dropouts
    # the fault survey sees the same dropouts
    assert as_elevation(m).tolist() == pytest.approx(nan.tolist(), nan_ok=True)


def test_a_masked_array_without_masked_samples_is_its_data():
    y = profile()
    assert jointride.iri(np.ma.array(y), DX) == e1926.iri(y, DX)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.ones(50, dtype=bool), "booleans"),
        (np.ones(50) + 1j, "complex"),
        (np.array(["1.0"] * 50), "dtype"),
        (["1.0"] * 50, "dtype"),
        ([0.0] * 10 + ["x"] + [0.0] * 40, "dtype"),
        ([0.0] * 10 + [None, "x"] + [0.0] * 40, "elevation\\[11\\]"),
        ([0.0] * 10 + [float("inf")] + [0.0] * 40, "elevation\\[10\\]=inf"),
        (np.zeros((50, 2)), "1-D"),
        (np.ma.array(np.ones(50, dtype=bool)), "booleans"),
        (pd.Series([True] * 50), "booleans"),
        ([[0.0, 1.0], [2.0]], "1-D array"),
    ],
)
def test_elevations_must_be_real_finite_or_nan(bad, match):
    with pytest.raises(InputError, match=match):
        as_elevation(bad)


def test_elevations_accepted_forms():
    assert as_elevation([0, 1, 2]).dtype == np.float64
    assert np.isnan(as_elevation([0.0, None, 2.0])[1])
    assert as_elevation(np.zeros((5, 1)), allow_column=True).shape == (5,)
    s = pd.Series([0.0, None, 2.0], dtype="Float64")  # nullable: pd.NA is a dropout
    assert np.isnan(as_elevation(s)[1]) and as_elevation(s)[2] == 2.0
    y = np.arange(5.0)
    assert as_elevation(y) is y  # no copy when nothing changes


def test_fault_survey_refuses_booleans_and_honours_a_mask():
    with pytest.raises(InputError, match="booleans"):
        faults.fault_survey(np.zeros(4000, dtype=bool), DX)
    m, _, _ = masked_profile()
    assert np.isnan(faults._common._as_elevation(m)[100])


# ------------------------------------------------------------------ ranges


def test_every_range_is_a_range_with_a_reason():
    for name, r in RANGES.items():
        assert r.low < r.high and r.why and r.what, name
        assert r.contains((r.low + r.high) / 2)
        assert not r.contains(math.nan) and not r.contains(math.inf)


def test_range_text_and_message():
    assert RANGES["fault"].text() == "0-25.4 mm"
    assert RANGES["slab_length"].text() == "0.5-31 m"
    assert RANGES["psi"].text() == "0-5"
    assert RANGES["seed"].text() == ">= 0 and < 4294967296"
    assert RANGES["joint_width"].text() == "0.1-50 mm"
    assert RANGES["sigma_j"].text() == "> 0 and <= 1000 m/s^3"
    with pytest.raises(InputError) as err:
        checks.check_range(1e9, "slab_length", "--slab-length", "1e9m")
    assert str(err.value).startswith("--slab-length='1e9m' (1e+09 m): expected a slab length "
                                      "of 0.5-31 m (")


def test_fault_range_is_the_model_limit():
    from jointride.model.geometry import MAX_CONTACT_LENGTH, MAX_FAULT

    assert RANGES["fault"].high == MAX_FAULT
    assert RANGES["contact_length"].high == MAX_CONTACT_LENGTH


def test_max_fault_refuses_psi_limits_off_the_scale():
    from jointride.model.baseroad import base_road
    from jointride.model.geometry import JointGeometry
    from jointride.model.sweeps import max_fault

    geo, base = JointGeometry(fault=0.003), base_road(1.0)
    for target, limit in (("psi_total", 6.0), ("psi_total", -1.0), ("iri_total", -1.0),
                          ("psi_total", True), ("iri_total", "2")):
        with pytest.raises(InputError, match="limit"):
            max_fault(target, limit, geo, base)


# ------------------------------------------------------------------ CSV cells

DANGEROUS = ["=1+1", "+1", "-1", "@SUM(A1)", "\tx", "\rx", "=HYPERLINK(\"http://x\")"]


@pytest.mark.parametrize("text", DANGEROUS)
def test_csv_cell_neutralises_formula_starts(text):
    assert csv_cell(text) == "'" + text


@pytest.mark.parametrize("text", ["left", "LWP", "1.5", "", "a=b", "'quoted"])
def test_csv_cell_leaves_plain_text(text):
    assert csv_cell(text) == text


def test_csv_frame_changes_text_not_numbers():
    frame = pd.DataFrame({"channel": ["=1+1", "left"], "fault_mm": [-1.5, 2.0],
                          "=col": ["a", "-b"]})
    out = csv_frame(frame)
    assert out["channel"].tolist() == ["'=1+1", "left"]
    assert out["fault_mm"].tolist() == [-1.5, 2.0]  # negative numbers stay numbers
    assert list(out.columns) == ["channel", "fault_mm", "'=col"]
    assert out["'=col"].tolist() == ["a", "'-b"]
    assert frame["channel"].tolist() == ["=1+1", "left"]  # the input is not changed


def cells(text):
    """Every cell of a CSV text, split at commas and (as many locales do) at semicolons."""
    out = []
    for row in csv.reader(io.StringIO(text)):
        for cell in row:
            out.extend(cell.split(";"))
    return out


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.text(max_size=8), st.one_of(
    st.text(max_size=12), st.lists(st.text(max_size=6), max_size=3),
    st.floats(allow_nan=False), st.integers())))
def test_csv_json_decodes_the_same_and_starts_no_cell_with_a_formula(obj):
    text = csv_json(json.dumps(obj, ensure_ascii=True))
    assert json.loads(text) == obj
    line = "# metadata: " + text
    for cell in cells(line)[1:]:
        assert not cell.startswith(checks.FORMULA_STARTS), (line, cell)


def test_write_csv_header_and_comment_cells_are_text(tmp_path):
    from jointride import Profile
    from jointride.io import read_profile, write_csv

    names = ["=1+1", "@SUM(A1)", "-x", "left"]
    p = Profile(elevation=np.zeros((20, 4)), spacing=DX, channels=names,
                metadata={"note": "a,=HYPERLINK(1);-2", "operator": "+me"})
    path = tmp_path / "p.csv"
    write_csv(p, path)
    text = path.read_text()
    for cell in cells(text):
        assert not cell.startswith(checks.FORMULA_STARTS), cell
    back = read_profile(path)  # the reader gives the names back unchanged
    assert back.channels == names
    assert back.metadata["note"] == "a,=HYPERLINK(1);-2"


def test_batch_csv_cells_are_text(tmp_path):
    from jointride.batch import write_frame_csv

    frame = pd.DataFrame({"source": ["=cmd|' /C calc'!A0"], "channel": ["@x"],
                          "fault_mm": [-2.5]})
    path = tmp_path / "f.csv"
    write_frame_csv(path, frame)
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[1][:2] == ["'=cmd|' /C calc'!A0", "'@x"]
    assert float(rows[1][2]) == -2.5


def test_docs_list_every_range():
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "options.md").read_text()
    for name, r in RANGES.items():
        assert f"| {r.what} | {r.text()} |" in text, name


def test_jerk_history_refuses_a_mask_it_cannot_honour_and_boolean_speed():
    m, _, _ = masked_profile()
    with pytest.raises(InputError, match="finite"):
        jerk.jerk_history(m, DX)
    with pytest.raises(InputError, match="speed"):
        jerk.jerk_history(profile(), DX, speed=True)


def test_profile_honours_a_mask_and_refuses_boolean_spacing():
    from jointride import Profile

    m, _, _ = masked_profile()
    p = Profile(elevation=m, spacing=DX, channels=["left"])
    assert np.isnan(p.channel("left")[100]) and p.channel("left")[99] == m.data[99]
    two = np.ma.column_stack([m, m])
    assert np.isnan(Profile(elevation=two, spacing=DX, channels=["l", "r"]).elevation[700, 1])
    for bad in (True, "0.25"):
        with pytest.raises(InputError, match="spacing"):
            Profile(elevation=m, spacing=bad, channels=["left"])
    with pytest.raises(InputError, match="start"):
        Profile(elevation=m, spacing=DX, channels=["left"], start=False)


def test_tire_envelope_and_explain_faults_see_the_mask():
    from jointride.model.tire import tire_envelope
    from jointride.profiles.survey import explain_faults

    m, _, _ = masked_profile()
    assert np.isnan(tire_envelope(m, DX)[100])
    with pytest.raises(InputError, match="spacing"):
        tire_envelope(profile(), True)
    y = profile(n=8000)
    survey = faults.fault_survey(y, 0.025)
    with pytest.raises(InputError, match="dropouts"):
        explain_faults(np.ma.array(y, mask=np.arange(8000) == 10), 0.025, survey)
