"""Data-quality warnings: each triggered by a crafted profile, none on clean ones."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

import jointride
from jointride.cli.profiles import faults_command, iri_command
from jointride.io import write_erd
from jointride.model.roughness import random_profile
from jointride.profile import Profile
from jointride.profiles import quality, reports, segments
from jointride.profiles.synthetic import synthetic_jointed_profile
from jointride.standards import e1926

EXAMPLE = Path(jointride.__file__).with_name("data") / "example_jcp.erd"


def rough(n: int, dx: float, seed: int = 0) -> np.ndarray:
    """Gaussian random walk plus white noise: IRI about 1.5-3 m/km at 25-250 mm. [m]"""
    rng = np.random.default_rng(seed)
    walk = np.cumsum(rng.normal(0.0, 1.0, n)) * 2e-4 * math.sqrt(dx / 0.05)
    return walk + 5e-5 * rng.normal(size=n)


def codes(warnings: list[quality.QualityWarning]) -> list[str]:
    return [w.code for w in warnings]


def example() -> Profile:
    return jointride.read_profile(EXAMPLE)


# --------------------------------------------------------------------------- clean profiles


def test_no_warning_on_the_builtin_example() -> None:
    p = example()
    rep = quality.quality_report(p)
    assert rep.warnings == []
    # its header IRI (m/km, XUNITS m) is compared and agrees
    assert [h["keyword"] for h in rep.header_iri] == ["IRILWP", "IRIRWP"]
    assert all(h["agrees"] and h["unit_source"] == "convention" for h in rep.header_iri)


@pytest.mark.parametrize("dx", [0.025, 0.0762, 0.25])
@pytest.mark.parametrize("seed", [1, 2])
def test_no_warning_on_clean_synthetic_profiles(dx: float, seed: int) -> None:
    n = int(round(1000.0 / dx)) + 1
    iso = random_profile(n, dx, 16e-6, rng=seed)  # ISO 8608 class A/B
    prof = Profile(np.c_[rough(n, dx, seed), iso], dx, ["left", "right"])
    assert quality.quality_report(prof).warnings == []


def test_no_warning_on_synthetic_jointed_profile() -> None:
    s = synthetic_jointed_profile(300, 0.025, target_iri=1.5, rng=3)
    assert quality.quality_report(Profile(s.elevation, 0.025, ["left"])).warnings == []


@pytest.mark.parametrize("nu", [1.5, 2.0, 3.0])
def test_no_spike_on_heavy_tailed_roughness(nu: float) -> None:
    """The SPIKE_K reason: Student-t random walks stay below 30 local scales."""
    rng = np.random.default_rng(int(nu * 10))
    for dx in (0.025, 0.0762, 0.25):
        n = int(2000 / dx)
        y = np.cumsum(rng.standard_t(nu, n)) * 1.5e-4 * math.sqrt(dx / 0.025)
        idx, _ = quality.find_spikes(y + 3e-5 * rng.normal(size=n), dx)
        assert idx.size == 0


# --------------------------------------------------------------------------- each warning


def test_mm_read_as_m_is_flagged_with_the_plausible_iri() -> None:
    """The example's elevations in mm read as m: IRI x 1000, and the warning says so."""
    p = example()
    wrong = Profile(p.elevation * 1000.0, p.spacing, p.channels, source="mm.csv")
    rep = quality.quality_report(wrong)
    hits = [w for w in rep.warnings if w.code == "implausible_iri"]
    assert [w.channel for w in hits] == ["LWP", "RWP"]
    for w in hits:
        true_iri = e1926.iri(p.channel(w.channel), p.spacing)  # the file read correctly
        assert w.details["iri_m_per_km"] == pytest.approx(1000 * true_iri, rel=1e-9)
        assert w.details["suggested_elevation_unit"] == "mm"
        assert w.details["iri_if_suggested_m_per_km"] == pytest.approx(true_iri, rel=1e-9)
        assert "elevations look like mm" in w.message and f"{true_iri:.4g} m/km" in w.message


def test_too_small_iri_names_the_larger_unit() -> None:
    # elevations in m read as mm: IRI / 1000
    (w,) = quality.check_iri(0.0015, channel="L", elevation_unit="mm")
    assert w.code == "implausible_iri" and w.details["suggested_elevation_unit"] == "m"
    assert w.details["iri_if_suggested_m_per_km"] == pytest.approx(1.5)
    assert quality.check_iri(2.0) == [] and quality.check_iri(math.nan) == []


@pytest.mark.parametrize(
    ("dx", "unit", "suggested", "alt"),
    [(2.5e-5, "mm", "m", 0.025),  # XUNITS mm with STEP 0.025: 25 um
     (25.0, "m", "mm", 0.025),  # 25 mm intervals written as 25 with no unit
     (1.5e-4, "m", None, None)],  # nothing brings 0.15 mm into range by a unit
)
def test_spacing_outside_profiler_range(dx, unit, suggested, alt) -> None:
    (w,) = quality.spacing_warnings(dx, unit)
    assert w.code == "spacing" and w.details["spacing_m"] == dx
    assert w.details.get("suggested_distance_unit") == suggested
    if alt is not None:
        assert w.details["spacing_if_suggested_m"] == pytest.approx(alt)
    assert quality.spacing_warnings(0.025) == [] and quality.spacing_warnings(0.3048 / 4) == []


def test_xunits_mm_file_is_flagged(tmp_path) -> None:
    """An ERD whose header says XUNITS mm with STEP 0.025 (the unit mistake of the issue)."""
    p = example()
    path = tmp_path / "mm.erd"
    write_erd(Profile(p.elevation[:2001], p.spacing / 1000.0, p.channels), path,
              distance_unit="mm")
    got = quality.quality_report(jointride.read_profile(path))
    (w,) = [w for w in got.warnings if w.code == "spacing"]
    assert w.details["suggested_distance_unit"] == "m"
    assert w.details["spacing_if_suggested_m"] == pytest.approx(0.025)


def test_elevation_magnitude_and_range() -> None:
    dx = 0.05
    y = rough(2001, dx)  # 100 m
    got = quality.check_elevations(y + 2.0e4, dx, channel="a")
    assert codes(got) == ["elevation_magnitude"]
    ramp = y + 0.5 * dx * np.arange(2001)  # a 50 % grade: 50 m over 100 m
    (w,) = quality.check_elevations(ramp, dx, channel="a")
    assert w.code == "elevation_range"
    assert w.details["limit_m"] == pytest.approx(0.15 * 100 + 1)
    # 10 % grade: a road
    assert quality.check_elevations(y + 0.10 * dx * np.arange(2001), dx) == []


def test_constant_channel_and_no_iri_warning_for_it() -> None:
    prof = Profile(np.c_[np.zeros(2001), rough(2001, 0.05)], 0.05, ["dead", "ok"])
    rep = quality.quality_report(prof)
    assert [(w.code, w.channel) for w in rep.warnings] == [("constant_channel", "dead")]


def test_flatline_found_with_its_position() -> None:
    dx = 0.025
    y = rough(8001, dx, seed=3)
    y[4000:4121] = y[4000]  # 120 intervals = 3 m stuck
    (w,) = quality.check_elevations(y, dx, channel="L", start=10.0)
    assert w.code == "flatline" and w.count == 1
    assert w.positions == [pytest.approx(10.0 + 4000 * dx)]
    assert w.details["stretches"][0]["end_m"] == pytest.approx(10.0 + 4120 * dx)
    y[4000:4041] = rough(41, dx, 9) + y[4000]  # now only 2 m - 1 interval stuck: not flagged
    y[4041:4121] = y[4041]
    assert quality.check_elevations(y, dx) == []


def test_sawtooth_found() -> None:
    dx = 0.025
    y = rough(8001, dx, seed=4)
    i = np.arange(2000, 2400)  # 10 m
    y[i] += 5e-4 * (-1.0) ** i
    (w,) = quality.check_elevations(y, dx, channel="R")
    assert w.code == "sawtooth" and w.count == 1
    # chance alternations of the roughness next to the stretch join it (each with
    # probability about 1/2), so its ends are known to a few samples: 10 allowed
    assert w.positions[0] == pytest.approx(2000 * dx, abs=10 * dx)
    assert w.details["length_m"] == pytest.approx(400 * dx, abs=20 * dx)


def test_spikes_found_at_their_positions_and_steps_are_not_spikes() -> None:
    dx = 0.025
    y = rough(20001, dx, seed=5)
    where = [3000, 9000, 15000]
    y[where] += [0.010, -0.008, 0.006]  # 10, -8, 6 mm single samples (30 scales: 4.5 mm)
    y[12000:] += 0.005  # a 5 mm step (a fault): not a spike
    y[17000] -= 0.002  # a groove sample at a faulted joint: dip, then 3 mm step down
    y[17001:] -= 0.003
    (w,) = quality.check_elevations(y, dx, channel="L", start=100.0)
    assert w.code == "spike" and w.count == 3
    assert w.positions == [pytest.approx(100.0 + i * dx) for i in where]
    np.testing.assert_allclose(w.details["heights_mm"], [10, -8, 6], atol=0.3)  # +- roughness


def test_long_dropout_and_low_coverage() -> None:
    dx = 0.025
    y = rough(8001, dx, seed=6)
    y[1000:1010] = np.nan  # 0.25 m: short, not listed
    y[5000:5080] = np.nan  # 2 m
    (w,) = quality.check_elevations(y, dx, channel="L")
    assert w.code == "long_dropout" and w.count == 1
    assert w.positions == [pytest.approx(5000 * dx)]
    assert w.details["dropout_length_m"] == pytest.approx(80 * dx)
    y[6000:7500] = np.nan
    ch = segments.channel_iri(y, dx, channel="L")
    assert ch.coverage < quality.COVERAGE_MIN
    (c,) = quality.check_coverage(ch.coverage, channel="L", policy=ch.policy)
    assert c.code == "low_coverage" and c.details["coverage_fraction"] == ch.coverage


# --------------------------------------------------------------------------- header IRI


def _with_header(p: Profile, meta: dict) -> Profile:
    m = dict(p.metadata)
    m.pop("header_iri", None)  # derived by the reader from the raw keywords replaced here
    m.update(meta)
    return Profile(p.elevation, p.spacing, p.channels, metadata=m, source=p.source)


def test_header_iri_in_in_per_mi_by_the_ft_convention(tmp_path) -> None:
    """A US-profiler style ERD: XUNITS ft, header IRI as whole in/mi."""
    p = example()
    iri_l = e1926.iri(p.channel("LWP"), p.spacing)
    header = [["IRILWP", f"{round(iri_l * 63.36)}"], ["IRIRWP", "1"]]
    path = tmp_path / "us.erd"
    write_erd(Profile(p.elevation, p.spacing, p.channels, metadata={"erd_header": header}),
              path, elevation_unit="in", distance_unit="ft")
    rep = quality.quality_report(jointride.read_profile(path))
    left, right = rep.header_iri
    assert left["header_unit"] == "in/mi" and left["unit_source"] == "convention"
    assert left["header_iri_m_per_km"] == pytest.approx(round(iri_l * 63.36) / 63.36)
    assert left["agrees"] and left["tolerance_m_per_km"] == pytest.approx(0.05 * iri_l, rel=1e-3)
    assert not right["agrees"]  # 1 in/mi against about 96 in/mi
    (w,) = [w for w in rep.warnings if w.code == "header_iri_mismatch"]
    assert w.channel == "RWP"


def test_header_iri_unit_inferred_when_the_file_does_not_say() -> None:
    p = example()
    iri_l = e1926.iri(p.channel("LWP"), p.spacing)
    iri_r = e1926.iri(p.channel("RWP"), p.spacing)
    text = _with_header(p, {"format": "CSV", "IRILWP": f"{iri_l * 63.36:.0f}",
                            "IRIRWP": f"{iri_r:.2f}"})
    left, right = quality.quality_report(text).header_iri
    assert (left["unit_source"], left["header_unit"]) == ("inferred", "in/mi")
    assert (right["unit_source"], right["header_unit"]) == ("inferred", "m/km")
    assert left["agrees"] and right["agrees"]
    assert right["difference_m_per_km"] == pytest.approx(round(iri_r, 2) - iri_r)


def test_header_iri_unit_written_in_the_file_wins_and_mismatch_names_the_other() -> None:
    p = example()
    iri_l = e1926.iri(p.channel("LWP"), p.spacing)
    # XUNITS m says m/km, but the value is in in/mi: a mismatch that names in/mi
    rep = quality.quality_report(_with_header(p, {"IRILWP": f"{iri_l * 63.36:.1f}",
                                                  "IRIRWP": "1.52 m/km"}))
    left, right = rep.header_iri
    assert left["unit_source"] == "convention" and not left["agrees"]
    assert left["inferred_unit"] == "in/mi"
    (w,) = [w for w in rep.warnings if w.code == "header_iri_mismatch"]
    assert "read in in/mi" in w.message
    assert right["unit_source"] == "file" and right["agrees"]


def test_header_iri_without_a_channel_is_reported_not_compared() -> None:
    rep = quality.quality_report(_with_header(example(), {"IRIXYZ": "2.0"}))
    (h,) = [h for h in rep.header_iri if h["keyword"] == "IRIXYZ"]
    assert h["channel"] is None and h["agrees"] is None
    assert "header_iri_unit_unknown" in codes(rep.warnings)


# --------------------------------------------------------------------------- records


def test_report_to_dict_us_units_convert_warning_fields() -> None:
    p = example()
    wrong = Profile(p.elevation * 1000.0, p.spacing, p.channels)
    rep = reports.roughness_report(wrong, psi=False, continuous_window=None)
    si, us = rep.to_dict(), rep.to_dict(units="us")
    w_si, w_us = si["warnings"][0], us["warnings"][0]
    assert w_us["iri_in_per_mi"] == pytest.approx(w_si["iri_m_per_km"] * 63.36)
    assert rep.to_frame()["warnings"].iloc[0] == "implausible_iri[LWP]; implausible_iri[RWP]"


def test_thresholds_table_is_complete() -> None:
    names = {t.name for t in quality.THRESHOLDS}
    for name in ("IRI_MAX", "IRI_MIN", "SPACING_MIN", "SPACING_MAX", "SPIKE_K",
                 "SAWTOOTH_RUN", "FLATLINE_LENGTH", "DROPOUT_LONG", "COVERAGE_MIN",
                 "HEADER_IRI_REL_TOL", "ELEVATION_ABS_MAX", "ELEVATION_GRADE_MAX"):
        assert name in names
        assert getattr(quality, name) == next(t.value for t in quality.THRESHOLDS
                                              if t.name == name)
    assert all(t.reason and t.unit for t in quality.THRESHOLDS)


@pytest.fixture(scope="module")
def two_files(tmp_path_factory):
    d = tmp_path_factory.mktemp("q")
    p = example()
    mm = d / "mm.csv"  # the example in mm without units: read as m
    pd.DataFrame({"distance": p.distance, "left": p.channel("LWP") * 1000,
                  "right": p.channel("RWP") * 1000}).to_csv(mm, index=False)
    return [str(EXAMPLE), str(mm)]


def test_cli_iri_json_and_csv_carry_warnings(two_files, tmp_path) -> None:
    out = tmp_path / "seg.csv"
    res = CliRunner().invoke(iri_command, [*two_files, "--json", "--no-psi", "--csv", str(out)])
    assert res.exit_code == 0, res.output
    files = json.loads(res.stdout)["files"]
    assert len(files) == 2 and all(isinstance(f["warnings"], list) for f in files)
    assert files[0]["warnings"] == []
    # no unit in the column names: assumed m, and the IRI says mm, with the fix
    assert {w["code"] for w in files[1]["warnings"]} == {"elevation_unit_suspect"}
    assert files[0]["channels"]["LWP"]["coverage_fraction"] == 1.0
    assert [h["keyword"] for h in files[0]["header_iri"]] == ["IRILWP", "IRIRWP"]
    frame = pd.read_csv(out, keep_default_na=False)
    assert set(frame.loc[frame["source"] == two_files[0], "warnings"]) == {""}
    assert set(frame.loc[frame["source"] == two_files[1], "warnings"]) == {
        "elevation_unit_suspect[left]; elevation_unit_suspect[right]"}


def test_cli_faults_json_carries_warnings(two_files) -> None:
    res = CliRunner().invoke(faults_command, [*two_files, "--json", "--no-model"])
    assert res.exit_code == 0, res.output
    files = json.loads(res.stdout)["files"]
    assert len(files) == 2 and all(isinstance(f["warnings"], list) for f in files)
    assert files[0]["warnings"] == []
    assert {w["code"] for w in files[1]["warnings"]} == {"elevation_unit_suspect"}


def test_docs_table_shows_every_threshold() -> None:
    """docs/measured.md carries the thresholds table generated from THRESHOLDS."""
    doc = (Path(__file__).parents[2] / "docs" / "measured.md").read_text(encoding="utf-8")
    for t in quality.THRESHOLDS:
        value = f"{t.value:g}" + ("" if t.unit == "-" else f" {t.unit}")
        assert f"| `{t.name}` | {value} | {t.reason} |" in doc, t.name


@settings(max_examples=25, deadline=None)
@given(st.floats(0.3, 15.0), st.sampled_from(["mm", "cm", "in", "ft"]))
def test_unit_suggestion_undoes_the_unit_mistake(iri_true: float, unit: str) -> None:
    """Elevations in `unit` read as m scale IRI by 1/size(unit); the suggestion undoes it,
    whenever `unit` is the candidate closest to 2 m/km among those in range."""
    from jointride.io.units import LENGTH_UNITS

    read_as_m = iri_true / LENGTH_UNITS[unit]
    hits = quality.check_iri(read_as_m)
    if quality.IRI_MIN <= read_as_m <= quality.IRI_MAX:
        assert hits == []  # within range: nothing to say (e.g. 15 m/km in ft -> 49 m/km)
        return
    (w,) = hits
    suggested = w.details["suggested_elevation_unit"]
    assert w.details["iri_if_suggested_m_per_km"] == pytest.approx(
        read_as_m * LENGTH_UNITS[suggested], rel=1e-12)
    options = {suggested} | {a["elevation_unit"] for a in w.details.get("alternatives", [])}
    assert unit in options  # the true unit is always among the plausible ones


@settings(max_examples=20, deadline=None)
@given(st.floats(-100.0, 100.0), st.floats(0.01, 100.0), st.integers(0, 10_000))
def test_spikes_invariant_to_offset_and_scale(offset: float, scale: float, seed: int) -> None:
    """Spikes are judged against the local roughness: an offset or a common scale of the
    elevations (a different unit) does not change which samples are spikes."""
    dx = 0.05
    y = rough(4001, dx, seed)
    y[[500, 2500]] += [0.02, -0.03]
    base, _ = quality.find_spikes(y, dx)
    assert list(base) == [500, 2500]
    moved, _ = quality.find_spikes(scale * y + offset, dx)
    assert list(moved) == list(base)


# ----------------------------------------------- the fast checks against the plain formulas
# The checks were rewritten for speed (one difference pass shared by the flat-line,
# saw-tooth and spike checks, runs from the mask's changes, block scales from one
# partition each, the full spike test only on candidates).  Each is compared here, bit
# for bit, with the straightforward formulation it replaced: the same operations on the
# same values, only reordered or restricted to where they can matter.


def _ref_runs(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    m = np.concatenate(([0], np.asarray(mask, dtype=np.int8), [0]))
    edges = np.diff(m)
    starts = np.flatnonzero(edges == 1)
    return starts, np.flatnonzero(edges == -1) - starts


def _ref_robust_scale(values: np.ndarray) -> np.ndarray:
    """90th percentile of |v - median| / 1.645 from full sorts: the middle value(s), then
    the two order statistics around 0.9 (n - 1) linearly interpolated."""
    m = values.shape[-1]
    v = np.sort(values, axis=-1)
    med = v[..., m // 2] if m % 2 else 0.5 * (v[..., m // 2 - 1] + v[..., m // 2])
    dev = np.sort(np.abs(values - np.asarray(med)[..., None]), axis=-1)
    pos = 0.9 * (m - 1)
    lo = int(math.floor(pos))
    hi = min(lo + 1, m - 1)
    return (dev[..., lo] + (pos - lo) * (dev[..., hi] - dev[..., lo])) / 1.645


def _ref_local_scale(d: np.ndarray, window: int) -> np.ndarray:
    """The local scale as first written: whole-length arrays, nan-functions, full sorts."""
    n = len(d)
    finite = d[np.isfinite(d)]
    nz = np.abs(finite[finite != 0])
    resolution = float(nz.min()) if nz.size else 0.0
    whole = float(_ref_robust_scale(finite)) if finite.size else math.nan
    nb = n // window
    if nb == 0:
        body, tail = d[:0], d
    elif nb * window == n:
        body, tail = d, d[:0]
    else:
        body, tail = d[: (nb - 1) * window], d[(nb - 1) * window:]
    blocks = body.reshape(-1, window) if body.size else np.empty((0, window))
    scale = np.empty(n)
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        if blocks.shape[0]:
            if np.isfinite(d).all():
                q = _ref_robust_scale(blocks)
            else:
                med = np.nanmedian(blocks, axis=1, keepdims=True)
                q = np.nanquantile(np.abs(blocks - med), 0.9, axis=1) / 1.645
                counts = np.isfinite(blocks).sum(axis=1)
                q = np.where(counts >= 16, q, whole)
            scale[: blocks.size] = np.repeat(q, window)
        if tail.size:
            ft = tail[np.isfinite(tail)]
            scale[blocks.size:] = float(_ref_robust_scale(ft)) if ft.size >= 16 else whole
    scale = np.nan_to_num(scale, nan=whole if math.isfinite(whole) else 0.0)
    return np.maximum(scale, resolution)


def _ref_find_spikes(y: np.ndarray, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """Every sample tested with the full formula (the documented definition)."""
    d = np.diff(y)
    scale = _ref_local_scale(d, max(64, int(round(quality.SPIKE_WINDOW / dx))))
    a, b = d[:-1], d[1:]
    with np.errstate(invalid="ignore"):
        excursion = np.minimum(np.abs(a), np.abs(b))
        sc = np.maximum(scale[:-1], scale[1:])
        hit = ((np.sign(a) * np.sign(b) < 0)
               & (np.abs(a + b) <= quality.SPIKE_RETURN * excursion)
               & (excursion > quality.SPIKE_K * sc) & (sc > 0))
    idx = np.flatnonzero(hit) + 1
    return idx, np.sign(a[idx - 1]) * excursion[idx - 1]


def _faulty(n: int, seed: int, quantum: float, nan_runs: int) -> np.ndarray:
    """A rough profile with spikes, steps, stuck stretches, a saw-tooth and dropouts. [m]"""
    rng = np.random.default_rng(seed)
    y = rough(n, 0.025, seed)
    for i in rng.integers(1, n - 1, max(1, n // 500)):
        y[i] += rng.choice([-1.0, 1.0]) * rng.uniform(2e-3, 3e-2)  # spikes
    for i in rng.integers(0, n, 3):
        y[i:] += rng.uniform(-5e-3, 5e-3)  # steps (faulted joints): not spikes
    for i in rng.integers(0, max(1, n - 200), 2):
        y[i:i + int(rng.integers(2, 200))] = y[i]  # stuck sensor
    i = int(rng.integers(0, max(1, n - 150)))
    y[i:i + 140] += 1e-3 * (-1.0) ** np.arange(len(y[i:i + 140]))  # saw-tooth
    if quantum:
        y = np.round(y / quantum) * quantum  # a profiler's resolution: many zero steps
    for i in rng.integers(0, n, nan_runs):
        y[i:i + int(rng.integers(1, 80))] = np.nan
    return y


@settings(max_examples=40, deadline=None)
@given(n=st.integers(2, 6000), seed=st.integers(0, 2**32 - 1),
       density=st.floats(0.0, 1.0))
def test_runs_equal_the_integer_difference_formula(n: int, seed: int, density: float) -> None:
    mask = np.random.default_rng(seed).random(n) < density
    for ours, ref in zip(quality._runs(mask), _ref_runs(mask), strict=True):
        np.testing.assert_array_equal(ours, ref)
        assert ours.dtype == ref.dtype
    empty = quality._runs(np.zeros(0, dtype=bool))
    assert [len(a) for a in empty] == [0, 0]


@settings(max_examples=40, deadline=None)
@given(rows=st.integers(1, 6), m=st.integers(1, 450), seed=st.integers(0, 2**32 - 1),
       quantum=st.sampled_from([0.0, 1e-5]))
def test_robust_scale_equals_the_sorted_order_statistics(rows, m, seed, quantum) -> None:
    """The partition shortcuts (one selection per statistic, the deviations written over
    the working copy) give the order statistics of full sorts exactly."""
    v = np.random.default_rng(seed).standard_t(2.0, size=(rows, m)) * 1e-3
    if quantum:
        v = np.round(v / quantum) * quantum  # ties
    np.testing.assert_array_equal(quality._robust_scale(v), _ref_robust_scale(v))
    assert quality._robust_scale(v[0]) == float(_ref_robust_scale(v[0]))
    # and numpy's median and default quantile, to their interpolation's rounding (1e-15)
    med = np.median(v, axis=-1, keepdims=True)
    np.testing.assert_allclose(quality._robust_scale(v),
                               np.quantile(np.abs(v - med), 0.9, axis=-1) / 1.645,
                               rtol=1e-15, atol=1e-300)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 30_000), seed=st.integers(0, 2**32 - 1),
       quantum=st.sampled_from([0.0, 1e-5]), nan_runs=st.sampled_from([0, 0, 3, 40]))
def test_spikes_and_local_scale_equal_the_plain_formulas(n, seed, quantum, nan_runs) -> None:
    y = _faulty(n, seed, quantum, nan_runs)
    dx = 0.025
    d = np.diff(y)
    window = max(64, int(round(quality.SPIKE_WINDOW / dx)))
    np.testing.assert_array_equal(quality._local_scale(d, window), _ref_local_scale(d, window))
    idx, height = quality.find_spikes(y, dx)
    ref_idx, ref_height = _ref_find_spikes(y, dx)
    np.testing.assert_array_equal(idx, ref_idx)
    np.testing.assert_array_equal(height, ref_height)
    with np.errstate(invalid="ignore"):
        sign_rule = (np.sign(d[:-1]) * np.sign(d[1:])) < 0
    np.testing.assert_array_equal(quality._opposite_signs(d), sign_rule)


def test_check_elevations_finds_each_fault_as_the_plain_formulas_do() -> None:
    """The warnings of a faulty channel are those the plain formulas give: the flat-line
    and saw-tooth runs of the integer-difference rule, the spikes of every-sample testing."""
    y = _faulty(200_000, 7, 1e-5, 5)
    dx = 0.025
    found = {w.code: w for w in quality.check_elevations(y, dx, channel="c", start=2.0)}
    assert set(found) == {"flatline", "sawtooth", "spike", "long_dropout"}
    idx, height = _ref_find_spikes(y, dx)
    assert found["spike"].count == idx.size > 0
    assert found["spike"].positions == [2.0 + dx * i for i in idx[:quality.MAX_POSITIONS]]
    assert found["spike"].details["heights_mm"] == [h * 1e3 for h in
                                                    height[:quality.MAX_POSITIONS]]
    d = np.diff(y)
    with np.errstate(invalid="ignore"):
        starts, lens = _ref_runs((np.sign(d[:-1]) * np.sign(d[1:])) < 0)
    assert found["sawtooth"].count == int((lens >= quality.SAWTOOTH_RUN).sum())
    starts, lens = _ref_runs(d == 0.0)
    need = max(quality.FLATLINE_MIN_SAMPLES, math.ceil(quality.FLATLINE_LENGTH / dx))
    assert found["flatline"].count == int((lens >= need).sum())
    # the magnitude and range use max |y| and max - min of the finite samples
    big = y * 1e7
    (mag, rng_) = [w for w in quality.check_elevations(big, dx)
                   if w.code in ("elevation_magnitude", "elevation_range")]
    assert mag.details["max_abs_elevation_m"] == float(np.nanmax(np.abs(big)))
    assert rng_.details["elevation_range_m"] == float(np.ptp(big[np.isfinite(big)]))
