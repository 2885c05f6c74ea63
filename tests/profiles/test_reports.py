"""Roughness of measured profiles: segments, MRI/HRI, dropouts, continuous IRI, jerk PSI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from jointride import units
from jointride.errors import InputError
from jointride.model.vehicle import get_vehicle
from jointride.profile import Profile
from jointride.profiles import dropouts, jerk, reports, segments
from jointride.standards import e1926


def rough_profile(n: int, dx: float, seed: int = 0, scale: float = 1.0) -> np.ndarray:
    """Random-walk-plus-noise profile with IRI of the order of 1-3 m/km. [m]"""
    rng = np.random.default_rng(seed)
    walk = np.cumsum(rng.normal(0.0, 1.0, n)) * 2e-4 * math.sqrt(dx / 0.05)
    return scale * (walk + 5e-4 * rng.normal(size=n))


def ref_rates(y: np.ndarray, dx: float) -> np.ndarray:
    return np.abs(e1926.suspension_rate_reference(y, dx))


# --------------------------------------------------------------------------- segments


@pytest.mark.parametrize(
    ("dx", "seg_len"),
    [
        (0.05, 10.0),  # whole blocks: kernel block sums
        (0.05, 7.3),  # 146 intervals
        (0.0254, 5.0),  # 196.85 intervals: boundaries rounded to samples
        (0.25, 12.5),  # k = 1
        (0.3048 / 2, 0.1 * 1609.344 / 20),  # 0.1 mi / 20 at 6 in
    ],
)
def test_segment_sums_equal_reference_recursion(dx: float, seg_len: float) -> None:
    n = int(round(61.0 / dx)) + 1
    y = rough_profile(n, dx, seed=3)
    seg = segments.segment_iri(y, dx, seg_len)
    rates = ref_rates(y, dx)
    nr = len(rates)
    bounds = np.floor(np.arange(len(seg) + 1) * seg_len / dx + 0.5).astype(int)
    bounds[-1] = n - 1
    for j in range(len(seg)):
        a, e = bounds[j], min(bounds[j + 1], nr)
        assert seg.n_intervals[j] == e - a
        np.testing.assert_allclose(seg.iri[j], 1000.0 * rates[a:e].mean(), rtol=1e-11)
        assert seg.start[j] == pytest.approx(bounds[j] * dx)
        assert seg.end[j] == pytest.approx(bounds[j + 1] * dx)
    assert np.all(seg.valid)
    # sum over segments is the E1926 IRI of the whole profile
    total = np.sum(seg.iri * seg.n_intervals) / np.sum(seg.n_intervals)
    assert total == pytest.approx(e1926.iri(y, dx), rel=1e-12)


def test_single_segment_is_e1926_iri() -> None:
    dx = 0.05
    y = rough_profile(2001, dx, seed=1)
    seg = segments.segment_iri(y, dx, 1000.0)
    assert len(seg) == 1
    assert seg.iri[0] == pytest.approx(e1926.iri(y, dx), rel=1e-12)
    assert seg.partial[0]  # 100 m profile in a 1000 m segment
    assert seg.length[0] == pytest.approx(100.0)


def test_filter_not_restarted_at_segment_boundaries() -> None:
    """Fixed-interval segments differ from the IRI of the cut-out pieces (filter continuity)."""
    dx = 0.05
    y = rough_profile(4001, dx, seed=2)
    seg = segments.segment_iri(y, dx, 50.0)
    piece = e1926.iri(y[1000:2001], dx)  # second segment computed on its own
    assert seg.iri[1] != pytest.approx(piece, rel=1e-6)
    rates = ref_rates(y, dx)
    assert seg.iri[1] == pytest.approx(1000.0 * rates[1000:2000].mean(), rel=1e-12)


def test_partial_last_segment() -> None:
    dx = 0.1
    y = rough_profile(2501, dx, seed=4)  # 250 m
    seg = segments.segment_iri(y, dx, 100.0, start=1000.0)
    assert len(seg) == 3
    assert list(seg.partial) == [False, False, True]
    np.testing.assert_allclose(seg.length, [100.0, 100.0, 50.0])
    np.testing.assert_allclose(seg.start, [1000.0, 1100.0, 1200.0])
    assert seg.end[-1] == pytest.approx(1250.0)
    k = e1926.base_samples(dx)
    assert seg.n_intervals[-1] == 500 - (k - 1)  # last k-1 intervals lack a full 250 mm base
    frame = seg.to_frame()
    assert list(frame["partial"]) == [False, False, True]
    # an exact multiple has no partial segment
    seg2 = segments.segment_iri(y[:2001], dx, 100.0)
    assert len(seg2) == 2 and not seg2.partial.any()


def test_tiny_last_segment_without_a_base_is_invalid() -> None:
    dx = 0.025  # k = 10
    y = rough_profile(4005, dx, seed=5)  # 100.1 m: 0.1 m left over, shorter than 250 mm
    seg = segments.segment_iri(y, dx, 100.0)
    assert len(seg) == 2
    assert seg.partial[-1] and not seg.valid[-1] and math.isnan(seg.iri[-1])
    assert "250 mm" in seg.reason[-1]


# --------------------------------------------------------------------------- MRI / HRI


def test_mri_hri_definitions() -> None:
    dx = 0.05
    left = rough_profile(3001, dx, seed=10)
    right = rough_profile(3001, dx, seed=11)
    prof = Profile(np.c_[left, right], dx, ["LWP", "RWP"])
    rep = reports.roughness_report(prof, segment_length=50.0, psi=False)
    il, ir = e1926.iri(left, dx), e1926.iri(right, dx)
    assert rep.wheel_paths == {"left": "LWP", "right": "RWP", "rule": "name"}
    assert rep.channels["LWP"].iri == pytest.approx(il, rel=1e-12)
    assert rep.mri == pytest.approx(0.5 * (il + ir), rel=1e-12)
    assert rep.hri == pytest.approx(e1926.iri(0.5 * (left + right), dx), rel=1e-12)
    assert rep.hri < rep.mri  # averaging the two paths cancels roll
    np.testing.assert_allclose(
        rep.segments["MRI"].iri, 0.5 * (rep.segments["LWP"].iri + rep.segments["RWP"].iri)
    )
    hseg = segments.segment_iri(0.5 * (left + right), dx, 50.0)
    np.testing.assert_allclose(rep.segments["HRI"].iri, hseg.iri, rtol=1e-12)
    # JSON-ready, strict
    json.dumps(rep.to_dict(), allow_nan=False)


@pytest.mark.parametrize(
    ("names", "expected"),
    [
        (["LElev", "RElev"], ("LElev", "RElev", "name")),
        (["right", "left"], ("left", "right", "name")),
        (["R", "center", "L"], ("L", "R", "name")),
        (["left_wheel", "right_wheel"], ("left_wheel", "right_wheel", "name")),
        (["ch1", "ch2", "ch3"], ("ch1", "ch2", "first-two")),
        (["lane"], None),
    ],
)
def test_wheel_path_rule(names: list[str], expected: tuple[str, str, str] | None) -> None:
    assert reports.wheel_paths(names) == expected


def test_wheel_paths_explicit_and_errors() -> None:
    assert reports.wheel_paths(["a", "b", "c"], left="c", right="a") == ("c", "a", "explicit")
    with pytest.raises(InputError, match="left='x'"):
        reports.wheel_paths(["a", "b"], left="x", right="a")
    with pytest.raises(InputError, match="both"):
        reports.wheel_paths(["a", "b"], left="a")


def test_single_channel_report_has_no_mri() -> None:
    dx = 0.05
    prof = Profile(rough_profile(2001, dx), dx, ["elev"])
    rep = reports.roughness_report(prof, segment_length=25.0, psi=False)
    assert rep.wheel_paths is None and math.isnan(rep.mri) and "MRI" not in rep.segments
    d = rep.to_dict()
    assert d["mri_m_per_km"] is None


# --------------------------------------------------------------------------- dropouts


def test_nan_segment_invalid_and_filter_restarts() -> None:
    dx = 0.05
    y = rough_profile(6001, dx, seed=7)  # 300 m
    y[2500:2510] = np.nan  # inside segment 1 (100-200 m)
    seg = segments.segment_iri(y, dx, 100.0)
    assert list(seg.valid) == [True, False, True]
    assert math.isnan(seg.iri[1]) and "NaN" in seg.reason[1]
    # segment 0: the filter before the dropout is the reference filter from the start
    rates = ref_rates(y[:2500], dx)
    assert seg.iri[0] == pytest.approx(1000.0 * rates[:2000].mean(), rel=1e-12)
    # segment 2: filter restarted per E1926 (11 m slope) on the run after the dropout
    run = y[2510:]
    rates2 = ref_rates(run, dx)
    assert seg.iri[2] == pytest.approx(1000.0 * rates2[4000 - 2510 : 6000 - 2510].mean(), rel=1e-12)
    ch = segments.channel_iri(y, dx)
    assert ch.n_dropout == 10


def test_channel_iri_over_the_valid_length_with_coverage() -> None:
    """A few NaN: the whole-path IRI is the mean over the computable intervals, not n/a."""
    dx = 0.05  # k = 5
    y = rough_profile(6001, dx, seed=7)
    y[2500:2510] = np.nan
    ch = segments.channel_iri(y, dx, channel="L")
    # independently: the reference recursion on each finite run, restarted per E1926
    r1, r2 = ref_rates(y[:2500], dx), ref_rates(y[2510:], dx)
    assert len(r1) == 2495 and len(r2) == 3486
    want = 1000.0 * (r1.sum() + r2.sum()) / (len(r1) + len(r2))
    assert ch.valid and ch.iri == pytest.approx(want, rel=1e-12)
    assert ch.coverage == pytest.approx((2495 + 3486) / (6001 - 5), rel=1e-15)
    assert ch.policy == segments.POLICY_VALID_LENGTH
    d = ch.to_dict()
    assert d["coverage_fraction"] == ch.coverage and d["iri_m_per_km"] == ch.iri
    assert d["valid_length_m"] == pytest.approx((2495 + 3486) * dx)
    # without dropouts: coverage 1 and the plain E1926 value
    clean = segments.channel_iri(rough_profile(6001, dx, seed=7), dx)
    assert clean.coverage == 1.0 and clean.policy == segments.POLICY_WHOLE_LENGTH
    # the report: the channel value is the valid-length one, segments stay flagged
    prof = Profile(np.c_[y, rough_profile(6001, dx, seed=8)], dx, ["left", "right"])
    rep = reports.roughness_report(prof, segment_length=100.0, psi=False)
    assert rep.channels["left"].iri == pytest.approx(want, rel=1e-12)
    assert list(rep.segments["left"].valid) == [True, False, True]
    assert math.isfinite(rep.mri)
    # nothing computable: NaN with the reason
    sparse = np.zeros(40)
    sparse[::3] = np.nan  # no run reaches the 5-interval base plus one
    none = segments.channel_iri(sparse, dx)
    assert not none.valid and math.isnan(none.iri) and none.coverage == 0.0


def test_nan_in_lookahead_base_invalidates_segment() -> None:
    dx = 0.05  # k = 5
    y = rough_profile(4001, dx, seed=8)
    y[2002] = np.nan  # segment 1 starts at sample 2000; rates 1997..1999 of segment 0 need it
    seg = segments.segment_iri(y, dx, 100.0)
    assert not seg.valid[0] and not seg.valid[1]
    assert "250 mm" in seg.reason[0]


def test_linear_fill() -> None:
    dx = 0.05
    y = rough_profile(4001, dx, seed=9)
    y_nan = y.copy()
    y_nan[1500:1520] = np.nan
    filled, mask = dropouts.fill_dropouts(y_nan, "linear")
    assert mask.sum() == 20
    np.testing.assert_allclose(
        filled[1500:1520], np.interp(np.arange(1500, 1520), [1499, 1520], [y[1499], y[1520]])
    )
    seg = segments.segment_iri(y_nan, dx, 100.0, fill="linear")
    assert seg.valid.all()
    assert list(seg.n_filled) == [20, 0]
    np.testing.assert_allclose(seg.iri, segments.segment_iri(filled, dx, 100.0).iri, rtol=1e-12)
    ch = segments.channel_iri(y_nan, dx, fill="linear")
    assert ch.valid and ch.iri == pytest.approx(e1926.iri(filled, dx), rel=1e-12)
    assert ch.n_filled == 20 and ch.n_dropout == 20


def test_leading_nan_is_not_filled() -> None:
    dx = 0.05
    y = rough_profile(4001, dx, seed=12)
    y[:3] = np.nan
    seg = segments.segment_iri(y, dx, 100.0, fill="linear")
    assert not seg.valid[0] and seg.valid[1]


def test_bad_arguments() -> None:
    y = rough_profile(1001, 0.05)
    with pytest.raises(InputError, match="fill='spline'"):
        segments.segment_iri(y, 0.05, 10.0, fill="spline")
    with pytest.raises(InputError, match="segment_length=0"):
        segments.segment_iri(y, 0.05, 0.0)
    with pytest.raises(InputError, match="spacing"):
        segments.segment_iri(y, -1.0, 10.0)
    cont = segments.continuous_iri(y, 0.05)
    with pytest.raises(InputError, match="threshold"):
        segments.localized_roughness(cont, -1.0)


# --------------------------------------------------------------------------- continuous IRI


@pytest.mark.parametrize("dx", [0.05, 0.0254, 0.25])
def test_continuous_iri_matches_brute_force_window(dx: float) -> None:
    n = int(round(80.0 / dx)) + 1
    y = rough_profile(n, dx, seed=13)
    cont = segments.continuous_iri(y, dx, 7.62)
    rates = ref_rates(y, dx)
    m = int(round(7.62 / dx))
    assert cont.window == pytest.approx(m * dx)
    brute = np.array([rates[i : i + m].mean() for i in range(len(rates) - m + 1)]) * 1000.0
    np.testing.assert_allclose(cont.iri, brute, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(cont.distance, (np.arange(len(brute)) + 0.5 * m) * dx)


def test_continuous_iri_nan_windows() -> None:
    dx = 0.05
    y = rough_profile(2001, dx, seed=14)
    y[1000] = np.nan
    cont = segments.continuous_iri(y, dx, 5.0)
    m, k = 100, 5
    bad = np.isnan(cont.iri)
    # windows needing any rate 995..1000 (base touching sample 1000) are NaN
    assert bad[1000 - k - m + 1 : 1001].all()
    assert not bad[: 1000 - k - m + 1].any()


def test_localized_roughness_spots() -> None:
    dx = 0.1
    iri = np.array([1, 1, 3, 4, 5, 2, 1, 6, 6, np.nan, 7, 1], dtype=float)
    cont = segments.ContinuousIRI("x", 7.6, dx, 10.0 + dx * np.arange(len(iri)), iri)
    spots = segments.localized_roughness(cont, 2.5)
    assert len(spots) == 3
    np.testing.assert_allclose(spots.start, [10.15, 10.65, 10.95])
    np.testing.assert_allclose(spots.end, [10.45, 10.85, 11.05])
    np.testing.assert_allclose(spots.length, [0.3, 0.2, 0.1])
    np.testing.assert_allclose(spots.peak, [5, 6, 7])
    np.testing.assert_allclose(spots.peak_at, [10.4, 10.7, 11.0])
    assert spots.total_length == pytest.approx(0.6)
    assert list(spots.to_frame().columns) == [
        "channel",
        "start_m",
        "end_m",
        "length_m",
        "peak_iri_m_per_km",
        "peak_at_m",
    ]


def test_bump_found_as_localized_roughness() -> None:
    dx = 0.05
    x = np.arange(4001) * dx
    y = 1e-5 * np.sin(2 * np.pi * x / 30.0)
    y += np.where(np.abs(x - 120.0) < 0.5, 0.02 * np.cos(np.pi * (x - 120.0)) ** 2, 0.0)
    cont = segments.continuous_iri(y, dx)
    spots = segments.localized_roughness(cont, 2.0)
    assert len(spots) == 1
    assert spots.start[0] < 120.0 < spots.end[0]
    assert 100.0 < spots.peak_at[0] < 130.0


# --------------------------------------------------------------------------- jerk / PSI


def test_jerk_output_feedthrough() -> None:
    _, _, e_golden = jerk.jerk_output("golden-car")
    _, _, e_lw = jerk.jerk_output("liu-wang")
    assert e_golden == 0.0
    v = get_vehicle("liu-wang")
    assert e_lw == pytest.approx(v.c * v.ct / v.mu)


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
def test_jerk_time_domain_equals_frequency_domain(vehicle: str) -> None:
    """sigma_J of a periodic profile: time simulation vs sum |(iw)^3 Hs|^2 |Z|^2 / 2."""
    period, dx, speed = 20.0, 0.02, 80 / 3.6
    npp = int(round(period / dx))
    rng = np.random.default_rng(5)
    harmonics = np.arange(1, 9)
    amp = 2e-3 / harmonics
    phase = rng.uniform(0, 2 * np.pi, len(harmonics))
    x = np.arange(10 * npp + 1) * dx
    y = np.sum(
        amp[:, None] * np.sin(2 * np.pi * harmonics[:, None] * x / period + phase[:, None]), axis=0
    )
    hist = jerk.jerk_history(y, dx, speed=speed, vehicle=vehicle)
    sigma_t = hist.rms(skip_time=5 * period / speed)  # whole periods after the start transient
    omega = 2 * np.pi * harmonics * speed / period
    sigma_f = jerk.jerk_rms_frequency(vehicle, omega, amp)
    assert sigma_t == pytest.approx(sigma_f, rel=2e-3)


def test_jerk_single_sinusoid_amplitude() -> None:
    dx, speed, lam, a = 0.01, 15.0, 3.0, 1e-3
    x = np.arange(int(60 / dx) + 1) * dx
    y = a * np.sin(2 * np.pi * x / lam)
    hist = jerk.jerk_history(y, dx, speed=speed, vehicle="golden-car")
    w = 2 * np.pi * speed / lam
    expected = jerk.jerk_rms_frequency("golden-car", [w], [a])
    assert hist.rms(skip_time=5 * lam / speed) == pytest.approx(expected, rel=2e-3)
    assert hist.jerk.shape == y.shape and hist.time[-1] == pytest.approx(60 / speed)


def test_jerk_psi_uses_indices() -> None:
    indices = pytest.importorskip("jointride.model.indices")
    dx = 0.05
    y = rough_profile(2001, dx, seed=20)
    res = jerk.jerk_psi(y, dx, channel="L")
    from jointride.model.tire import tire_envelope

    sigma = jerk.jerk_history(tire_envelope(y, dx), dx).rms()
    assert res.valid and res.sigma_j == pytest.approx(sigma)
    raw = jerk.jerk_psi(y, dx, contact_length=0.0)
    assert raw.sigma_j == pytest.approx(jerk.jerk_history(y, dx).rms())
    assert res.psi == pytest.approx(float(indices.psi(sigma)))
    assert res.sigma_j0 == indices.SIGMA_J0 and res.vehicle == "golden-car"
    y[100] = np.nan
    bad = jerk.jerk_psi(y, dx)
    assert not bad.valid and math.isnan(bad.psi)
    assert jerk.jerk_psi(y, dx, fill="linear").valid


# --------------------------------------------------------------------------- units


def test_unit_conversion() -> None:
    assert units.m_per_km_to_in_per_mi(1.0) == pytest.approx(63.36)
    assert units.in_per_mi_to_m_per_km(63.36) == pytest.approx(1.0)
    d = units.to_us(
        {
            "iri_m_per_km": 2.0,
            "start_m": 0.3048,
            "joints_per_km": 1.0,
            "fault_mm": 25.4,
            "x": {"length_m": None},
            "units": "m/km",
        }
    )
    assert d["iri_in_per_mi"] == pytest.approx(126.72)
    assert d["start_ft"] == pytest.approx(1.0)
    assert d["joints_per_mi"] == pytest.approx(1.609344)
    assert d["fault_in"] == pytest.approx(1.0)
    assert d["x"] == {"length_ft": None}
    assert d["units"] == "in/mi"


def test_report_us_units_and_frame() -> None:
    dx = 0.05
    prof = Profile(
        np.c_[rough_profile(2001, dx, 1), rough_profile(2001, dx, 2)],
        dx,
        ["left", "right"],
        source="x.erd",
    )
    rep = reports.roughness_report(prof, segment_length=30.0, threshold=1.0, psi=False)
    si, us = rep.to_dict(), rep.to_dict(units="us")
    assert us["mri_in_per_mi"] == pytest.approx(si["mri_m_per_km"] * 63.36)
    assert us["segments"][0]["end_ft"] == pytest.approx(30.0 / 0.3048)
    frame = rep.to_frame()
    assert {"source", "channel", "iri_m_per_km", "partial", "valid"} <= set(frame.columns)
    assert set(frame["channel"]) == {"left", "right", "MRI", "HRI"}
    assert set(rep.spots) == {"left", "right", "MRI"}


def test_report_channel_iri_equals_e1926_without_dropouts() -> None:
    """The report derives channel IRI from its segment sums; it must equal e1926.iri."""
    from jointride.profile import Profile
    from jointride.standards import e1926

    dx = 0.025
    y = np.column_stack([rough_profile(40001, dx, seed=1), rough_profile(40001, dx, seed=2)])
    rep = reports.roughness_report(Profile(y, dx, ["left", "right"]), segment_length=100.0,
                                psi=False)
    for i, name in enumerate(["left", "right"]):
        assert rep.channels[name].iri == pytest.approx(e1926.iri(y[:, i], dx), rel=1e-12)


@pytest.mark.parametrize("vehicle", ["golden-car", "liu-wang"])
def test_jerk_psi_fast_path_equals_history(monkeypatch, vehicle: str) -> None:
    """jerk_psi's mean square (chunked kernel, no history) equals the history's."""
    from jointride.model.tire import tire_envelope
    from jointride.standards import _kernel

    monkeypatch.setattr(_kernel, "MIN_CHUNK_WARMUPS", 1)  # chunked on a short profile
    dx = 0.1
    lanes = _kernel._jit().JERK_LANES  # the jerk kernel's own lane count (not the host's IRI one)
    y = rough_profile(2 * lanes * 3600, dx, seed=9)
    y_env = tire_envelope(y, dx)
    hist = jerk.jerk_history(y_env, dx, vehicle=vehicle)
    phi = jerk._jerk_setup(y_env, dx, jerk.PSI_SPEED, vehicle)[2]
    assert _kernel.plan_tasks(len(y) - 1, phi, 2, lanes)[0] == 2
    for skip in (0.0, 2.0, 300.0):
        want = hist.mean_square(skip)
        got = jerk._jerk_mean_square(y_env, dx, vehicle=vehicle, skip_time=skip, threads=2)
        seq = jerk._jerk_mean_square(y_env, dx, vehicle=vehicle, skip_time=skip, fast=False)
        assert got == pytest.approx(want, rel=1e-9)
        assert seq == pytest.approx(want, rel=1e-9)
        res = jerk.jerk_psi(y, dx, vehicle=vehicle, skip_time=skip)
        assert res.sigma_j == pytest.approx(hist.rms(skip), rel=1e-9)
    with pytest.raises(InputError, match="skip_time"):
        jerk._jerk_mean_square(y_env, dx, skip_time=len(y) * dx / jerk.PSI_SPEED)
    with pytest.raises(InputError, match="skip_time"):
        jerk.jerk_psi(y, dx, skip_time=1e6)
    with pytest.raises(InputError, match="skip_time"):  # no counting back from the end
        jerk.jerk_psi(y, dx, skip_time=-1.0)


def _ref_continuous(rates: np.ndarray, dx: float, m: int, start: float):
    """Window means of the rates by the cumulative sum, as first written (whole-array
    temporaries, the round-off guard only on finite windows)."""
    nr = len(rates)
    bad = ~np.isfinite(rates)
    csum = np.concatenate(([0.0], np.cumsum(np.where(bad, 0.0, rates))))
    iri = (csum[m:] - csum[:-m]) * (1000.0 / m)
    cbad = np.concatenate(([0], np.cumsum(bad)))
    iri[(cbad[m:] - cbad[:-m]) > 0] = np.nan
    np.maximum(iri, 0.0, out=iri, where=np.isfinite(iri))
    return start + (np.arange(nr - m + 1) + 0.5 * m) * dx, iri


@pytest.mark.parametrize("seed", range(6))
def test_continuous_from_rates_equals_the_whole_array_formula(seed: int) -> None:
    """The in-place window centres and round-off guard: the same bits as the formula."""
    rng = np.random.default_rng(seed)
    dx = [0.025, 0.05, 0.0762][seed % 3]
    rates = np.abs(rng.normal(size=int(rng.integers(400, 20_000)))) * 1e-3
    if seed % 2:
        rates[rng.integers(0, len(rates), 5)] = np.nan
    window = 7.62
    m = int(math.floor(window / dx + 0.5))
    cont = segments._continuous_from_rates(rates, dx, window, 12.5, "x")
    distance, iri = _ref_continuous(rates, dx, m, 12.5)
    np.testing.assert_array_equal(cont.distance, distance)
    np.testing.assert_array_equal(cont.iri, iri)
    assert (np.isnan(cont.iri).any()) == bool(seed % 2)
