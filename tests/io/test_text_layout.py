"""Text files from the wild: headerless columns, distance-less CSV, irregular stations,
the CSV writer's pandas-readable output and sidecar, and header IRI values with their unit."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from jointride.errors import FormatError, InputError
from jointride.io import header_iri, read_profile, read_text, write_csv, write_erd
from jointride.io.sidecar import sidecar_path
from jointride.profile import Profile
from jointride.standards import e1926

DATA = Path(__file__).parent / "data"
#: Real two-column profiles (station [m], elevation [m]) from michalsorel/iri (MIT licence):
#: regular 0.25 m sampling, and the same road at irregular stations (see data/README.md).
SOREL_REGULAR = DATA / "sorel_profile_1.txt"
SOREL_IRREGULAR = DATA / "sorel_profile_2.txt"


def _write(tmp_path: Path, text: str, name: str = "p.csv") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


# ------------------------------------------------------ headerless and distance-less


def test_real_headerless_two_column_file() -> None:
    ref = np.loadtxt(SOREL_REGULAR)  # an independent parser of the same file
    p = read_profile(SOREL_REGULAR)
    assert ref.shape == (2177, 2)
    assert p.n_samples == 2177 and p.spacing == pytest.approx(0.25, rel=1e-12)
    assert p.start == 478.0 and p.length == pytest.approx(544.0)
    np.testing.assert_array_equal(p.channel(0), ref[:, 1])
    assert "no header row" in p.metadata["distance_column_inferred"]
    assert sorted(p.metadata["units_assumed"]) == ["distance", "elevation"]
    explicit = read_profile(SOREL_REGULAR, distance_column=0)
    np.testing.assert_array_equal(explicit.elevation, p.elevation)
    assert "distance_column_inferred" not in explicit.metadata


def test_headerless_first_column_not_increasing_is_not_a_distance(tmp_path: Path) -> None:
    path = _write(tmp_path, "0.1 0.2\n0.0 0.3\n0.2 0.1\n", "z.txt")
    with pytest.raises(InputError, match="--distance-column or --spacing"):
        read_profile(path)
    p = read_profile(path, spacing=0.025)
    assert p.channels == ["0", "1"] and p.spacing == 0.025


def test_left_right_csv_with_spacing(tmp_path: Path) -> None:
    rng = np.random.default_rng(2)
    y = np.cumsum(rng.normal(scale=1e-4, size=(4000, 2)), axis=0)
    path = tmp_path / "lr.csv"
    pd.DataFrame(y, columns=["LEFT", "RIGHT"]).to_csv(path, index=False, float_format="%.9g")
    with pytest.raises(InputError, match="no distance column"):
        read_profile(path)
    p = read_profile(path, spacing=25, distance_unit="mm")
    assert p.channels == ["LEFT", "RIGHT"] and p.spacing == pytest.approx(0.025, rel=1e-15)
    assert e1926.iri(p.channel("RIGHT"), p.spacing) == pytest.approx(
        e1926.iri(y[:, 1], 0.025), rel=1e-6)  # 9 printed digits of 1e-4..1e-2 m values


def test_spacing_and_a_distance_column_conflict(tmp_path: Path) -> None:
    path = _write(tmp_path, "station_m,z\n0,1\n1,2\n2,3\n")
    with pytest.raises(InputError, match="distance column 'station_m'"):
        read_text(path, spacing=1.0)
    assert read_text(path, spacing=1.0, columns=["z"]).channels == ["z"]


# ------------------------------------------------------ irregular stations


def test_irregular_stations_refused_at_the_first_bad_interval(tmp_path: Path) -> None:
    path = _write(tmp_path, "d,z\n0,1\n0.25,2\n0.5,3\n0.9,4\n1.0,5\n1.25,6\n")
    with pytest.raises(FormatError) as info:
        read_text(path)
    msg = str(info.value)
    assert "line 5:" in msg and "distance 0.9 is 0.4 m after 0.5" in msg, msg
    assert "typical interval being 0.25 m" in msg and "resample" in msg


def test_real_irregular_file_resampled_explicitly() -> None:
    with pytest.raises(FormatError, match="line 2: distances are not evenly spaced"):
        read_profile(SOREL_IRREGULAR)
    raw = np.loadtxt(SOREL_IRREGULAR)
    p = read_profile(SOREL_IRREGULAR, resample=0.25)
    res = p.metadata["resampled"]
    assert res["method"] == "linear interpolation between the two neighbouring stations"
    assert res["n_stations"] == 2177 and res["spacing_m"] == 0.25
    assert res["max_station_interval_m"] == pytest.approx(np.diff(raw[:, 0]).max())
    grid = 478.0 + 0.25 * np.arange(2177)
    assert p.start == 478.0 and p.n_samples == 2177 and p.spacing == 0.25
    # numpy's interpolation of the same stations; both are the same straight lines,
    # computed by different float formulae on ~583 m values: agreement to 1e-9 m
    np.testing.assert_allclose(p.channel(0), np.interp(grid, raw[:, 0], raw[:, 1]), rtol=0,
                               atol=1e-9)
    # the same road as the regular file (its README: the irregular one was interpolated
    # from it): IRI within 10 % (measured: 3.12 vs 3.34 m/km, interpolation smooths)
    regular = read_profile(SOREL_REGULAR)
    assert e1926.iri(p.channel(0), 0.25) == pytest.approx(
        e1926.iri(regular.channel(0), 0.25), rel=0.10)


def test_resample_dropouts_and_exact_stations(tmp_path: Path) -> None:
    path = _write(tmp_path, "d,z\n0,0\n0.3,3\n0.5,nan\n1.0,10\n1.2,12\n")
    p = read_text(path, resample=0.1)
    expected = [0, 1, 2, 3, np.nan, np.nan, np.nan, np.nan, np.nan, np.nan, 10, 11, 12]
    np.testing.assert_allclose(p.channel("z"), expected, rtol=0, atol=1e-12)
    with pytest.raises(InputError, match="needs a distance column"):
        read_text(path, resample=0.1, spacing=0.1, columns=["z"])
    with pytest.raises(InputError, match="resample=-1"):
        read_text(path, resample=-1)


# ------------------------------------------------------ writer: pandas and sidecar


def test_write_csv_loads_with_plain_pandas_and_round_trips(tmp_path: Path) -> None:
    rng = np.random.default_rng(4)
    y = rng.normal(scale=1e-3, size=(500, 2))
    y[10, 1] = np.nan
    p = Profile(y, 0.0762, ["left", "right"], start=12.5,
                metadata={"TITLE": "run 1", "head": {"district": "14"}})
    path = tmp_path / "out.csv"
    write_csv(p, path, elevation_unit="mm")
    frame = pd.read_csv(path)
    assert list(frame.columns) == ["distance_m", "left_mm", "right_mm"]
    assert len(frame) == 500 and np.isnan(frame["right_mm"][10])
    np.testing.assert_allclose(frame["distance_m"], 12.5 + 0.0762 * np.arange(500), rtol=1e-12)
    np.testing.assert_allclose(frame["left_mm"], y[:, 0] * 1000, rtol=5e-9)  # 9 digits
    side = json.loads(Path(sidecar_path(path)).read_text())
    assert side["jointride"]["columns"] == ["distance_m", "left_mm", "right_mm"]
    q = read_profile(path)
    assert q.channels == ["left", "right"] and q.spacing == 0.0762 and q.start == 12.5
    assert q.metadata["TITLE"] == "run 1" and q.metadata["head"] == {"district": "14"}
    np.testing.assert_allclose(q.elevation, y, rtol=5e-9)


def test_csv_without_sidecar_and_with_a_stale_one(tmp_path: Path) -> None:
    p = Profile(np.arange(6.0)[:, None] * 1e-3, 0.5, ["z"])
    path = tmp_path / "a.csv"
    write_csv(p, path, sidecar=False)
    assert not Path(sidecar_path(path)).exists()
    q = read_profile(path)
    assert q.spacing == pytest.approx(0.5) and q.channels == ["z_m"]
    assert q.metadata["units_assumed"] == []  # units come from the column names
    write_csv(p, path)
    pd.DataFrame({"d": [0, 1, 2], "other": [1, 2, 3]}).to_csv(path, index=False)
    stale = read_profile(path)
    assert "differ from the file's" in stale.metadata["sidecar_ignored"]
    assert stale.channels == ["other"]
    write_csv(p, path)
    pd.read_csv(path).iloc[:4].to_csv(path, index=False)  # same columns, rows cut
    # a cut at a line end is what truncation looks like: refused, never read short
    with pytest.raises(FormatError, match="truncated data: found 4 data rows, its metadata "
                       "sidecar .* gives n_samples=6"):
        read_profile(path)


def test_a_resampled_profile_written_and_read_back_is_not_resampled_again(tmp_path) -> None:
    p = read_profile(SOREL_IRREGULAR, resample=0.25)
    path = tmp_path / "regular.csv"
    write_csv(p, path)
    q = read_profile(path)
    assert "resampled" not in q.metadata  # this read did not resample
    assert q.metadata["resampled_before"]["n_stations"] == 2177  # but the history is kept
    np.testing.assert_allclose(q.elevation, p.elevation, rtol=5e-9)  # 9 digits


def test_bad_sidecar_is_named(tmp_path: Path) -> None:
    path = _write(tmp_path, "d,z\n0,1\n1,2\n")
    Path(sidecar_path(path)).write_text("{not json")
    with pytest.raises(FormatError, match=r"p\.csv\.json: unreadable metadata sidecar"):
        read_profile(path)


def test_old_comment_header_files_still_read(tmp_path: Path) -> None:
    own = {"channels": ["left"], "start_m": 2.0, "spacing_m": 0.025, "elevation_unit": "mm",
           "distance_unit": "m"}
    text = ("# jointride profile\n# jointride: " + json.dumps(own) + "\n"
            '# metadata: {"TITLE": "old"}\ndistance_m,left_mm\n2,1\n2.025,2\n2.05,3\n')
    p = read_profile(_write(tmp_path, text))
    assert p.channels == ["left"] and p.metadata["TITLE"] == "old" and p.spacing == 0.025
    np.testing.assert_allclose(p.channel("left"), [1e-3, 2e-3, 3e-3], rtol=1e-15)


# ------------------------------------------------------ header IRI


def _erd(tmp_path: Path, xunits: str, units: str, lwp: str, rwp: str | None = None) -> Path:
    meta = {"erd_header": [["TITLE", "t"], ["IRILWP", f"  {lwp}"]]}
    if rwp is not None:
        meta["erd_header"].append(["IRIRWP", f"  {rwp}"])
    p = Profile(np.zeros((20, 2)), 0.3048 if xunits == "ft" else 0.25, ["L", "R"],
                metadata=meta)
    path = tmp_path / "h.erd"
    write_erd(p, path, elevation_unit=units, distance_unit=xunits)
    return path


def test_header_iri_us_convention(tmp_path: Path) -> None:
    # the layout of a real US-profiler ERD: XUNITS ft, UNITSNAM ft, IRILWP 183, IRIRWP 163
    p = read_profile(_erd(tmp_path, "ft", "ft", "183", "163"))
    h = header_iri(p)
    assert h["IRILWP"]["unit"] == "in/mi" and h["IRILWP"]["value"] == 183.0
    assert h["IRILWP"]["iri_m_per_km"] == pytest.approx(183 / 63.36, rel=1e-15)  # 63.36 exact
    assert h["IRIRWP"]["wheel_path"] == "right" and h["IRIRWP"]["raw"] == "163"
    assert "XUNITS ft" in h["IRILWP"]["unit_source"]
    assert p.metadata["header_iri"] == h


def test_header_iri_metric_mixed_and_explicit(tmp_path: Path) -> None:
    assert header_iri(read_profile(_erd(tmp_path, "m", "mm", "1.40")))["IRILWP"]["unit"] == "m/km"
    mixed = header_iri(read_profile(_erd(tmp_path, "m", "in", "95")))["IRILWP"]
    assert mixed["unit"] is None and mixed["iri_m_per_km"] is None and mixed["value"] == 95.0
    assert "mixed units" in mixed["unit_source"]
    told = header_iri(read_profile(_erd(tmp_path, "ft", "in", "2.9 m/km")))["IRILWP"]
    assert told["unit"] == "m/km" and told["iri_m_per_km"] == 2.9
    odd = header_iri(read_profile(_erd(tmp_path, "m", "mm", "n/a")))["IRILWP"]
    assert odd["value"] is None and odd["unit"] is None


def test_header_iri_of_the_example_file_matches_its_profile() -> None:
    from jointride.io.erd import read_erd

    example = Path(__file__).parents[2] / "src" / "jointride" / "data" / "example_jcp.erd"
    p = read_erd(example)
    for key, ch in (("IRILWP", "LWP"), ("IRIRWP", "RWP")):
        h = header_iri(p)[key]
        assert h["unit"] == "m/km"  # XUNITS m, UNITSNAM mm
        # the header holds the IRI rounded to 0.01 m/km (make_example.py)
        assert e1926.iri(p.channel(ch), p.spacing) == pytest.approx(h["iri_m_per_km"], abs=0.005)


def test_header_iri_empty_for_text_and_pro(tmp_path: Path) -> None:
    assert header_iri(read_profile(SOREL_REGULAR)) == {}
    assert header_iri(read_profile(DATA / "txdot_style.pro")) == {}


# ------------------------------------------------------ properties


@settings(max_examples=30, deadline=None)
@given(
    y=arrays(np.float64, st.tuples(st.integers(2, 50), st.integers(1, 3)),
             elements=st.floats(-1.0, 1.0, allow_nan=False)),
    spacing=st.sampled_from([0.025, 0.0762, 0.25, 0.3048]),
    start=st.sampled_from([0.0, 478.0, -12.5]),
)
def test_write_csv_pandas_and_resample_identity(tmp_path_factory, y, spacing, start) -> None:
    p = Profile(y, spacing, [f"c{j}" for j in range(y.shape[1])], start=start)
    path = tmp_path_factory.mktemp("w") / "p.csv"
    write_csv(p, path, digits=17)
    frame = pd.read_csv(path)  # plain pandas, no options
    assert list(frame.columns) == ["distance_m"] + [f"c{j}_m" for j in range(y.shape[1])]
    np.testing.assert_array_equal(frame.iloc[:, 1:].to_numpy(), y)  # 17 digits: exact
    q = read_profile(path)
    np.testing.assert_array_equal(q.elevation, y)
    assert q.spacing == spacing and q.start == start
    # resampling uniform stations at their own interval is the identity (every grid point
    # is a station); the distances are printed with 12 digits, hence the 1e-9 relative snap
    r = read_text(path, resample=spacing)
    assert r.n_samples == p.n_samples
    np.testing.assert_array_equal(r.elevation, y)
