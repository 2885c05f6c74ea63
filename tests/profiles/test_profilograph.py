"""California-type profilograph: flat, sinusoids in closed form, a bump, units."""

import numpy as np
import pytest

from jointride.errors import InputError
from jointride.profiles.profilograph import (
    BLANKING_BAND,
    FRAME_LENGTH,
    profilograph,
    profilograph_trace,
)
from jointride.units import to_us, us_key

DX = FRAME_LENGTH / 300  # 1 in: 300 samples per frame


def _sinusoid(amp, wavelength, cycles, offsets=(-FRAME_LENGTH / 2, FRAME_LENGTH / 2)):
    """A sinusoid whose trace starts at a zero crossing and covers whole cycles."""
    lead = int(round(-min(offsets) / DX))
    tail = int(round(max(offsets) / DX))
    n = int(round(cycles * wavelength / DX))
    x = (np.arange(n + 1 + lead + tail) - lead) * DX
    return amp * np.sin(2 * np.pi * x / wavelength)


def test_flat_gives_zero():
    res = profilograph(np.full(3000, 0.5), DX, blanking_band=0.0)
    assert res.profile_index == 0.0
    assert res.bumps == []
    assert np.all(res.trace == 0.0)


def test_grade_gives_zero():
    """A straight grade: the recording wheel is on the chord of its supports."""
    x = np.arange(3000) * DX
    res = profilograph(0.03 * x, DX, blanking_band=0.0)
    assert np.max(np.abs(res.trace)) < 1e-12


@pytest.mark.parametrize("ratio", [2 / 3, 0.4, 1.7])
def test_sinusoid_trace_closed_form(ratio):
    wavelength = ratio * FRAME_LENGTH
    amp = 0.002
    y = _sinusoid(amp, wavelength, 12)
    _, t = profilograph_trace(y, DX)
    expected = amp * abs(1 - np.cos(np.pi * FRAME_LENGTH / wavelength))
    # samples every 1/300 frame: the sampled peak is within cos(pi DX / lambda) of the peak
    assert np.max(np.abs(t)) == pytest.approx(expected, rel=1e-3)


def test_multi_wheel_layout_closed_form():
    offs = (-3.9, -3.6, 3.6, 3.9)  # a symmetric 4-wheel layout, a parameter
    wavelength, amp = 5.0, 0.002
    y = _sinusoid(amp, wavelength, 12, offs)
    _, t = profilograph_trace(y, DX, offs)
    k = np.array(offs)  # exact: the supports between samples are interpolated
    expected = amp * abs(1 - np.mean(np.cos(2 * np.pi * k / wavelength)))
    assert np.max(np.abs(t)) == pytest.approx(expected, rel=1e-3)


@pytest.mark.parametrize("band", [0.0, BLANKING_BAND])
def test_sinusoid_profile_index_closed_form(band):
    """Every half-cycle is one scallop of height B - band/2: PI = 2 (B - band/2) / lambda."""
    wavelength = 2 / 3 * FRAME_LENGTH  # 100 samples: peaks on samples, cos(pi L/lambda) = 0
    amp = 0.005
    y = _sinusoid(amp, wavelength, 30)
    # a 1 nm minimum keeps out the rounding-level excursions at the zero crossings of a
    # 0-width band (they add < 1e-18 m each to the sum)
    res = profilograph(y, DX, blanking_band=band, min_scallop_height=1e-9)
    b = amp  # 1 - cos(1.5 pi) = 1
    expected = 2 * (b - band / 2) / wavelength  # [m/m]
    assert res.segments[0]["n_scallops"] == 60
    assert res.profile_index == pytest.approx(expected, rel=1e-9)
    assert res.summary()["profile_index_mm_per_km"] == pytest.approx(expected * 1e6, rel=1e-9)


def test_units_round_trip():
    # 1 in/mi = 25.4 mm / 1.609344 km = 15.783 mm/km
    factor = us_key("profile_index_mm_per_km")[1]  # the one converter's factor
    assert 1 / factor == pytest.approx(25.4 / 1.609344, rel=1e-15)
    wavelength = 2 / 3 * FRAME_LENGTH
    res = profilograph(_sinusoid(0.005, wavelength, 30), DX)
    s = res.summary()
    assert to_us(s)["profile_index_in_per_mi"] / factor == pytest.approx(
        s["profile_index_mm_per_km"])
    # the same profile in inches and feet, converted back to m: the same PI
    y = _sinusoid(0.005, wavelength, 30)
    y_in = np.round(y / 0.0254, 12)
    res_in = profilograph(y_in * 0.0254, DX)
    assert res_in.profile_index == pytest.approx(res.profile_index, rel=1e-9)


def test_segments_partition_the_trace():
    """Issue 18: a bump on a segment boundary counts once; the whole-run PI is one band's."""
    dx = 0.025
    x = np.arange(12305) * dx
    z = np.zeros_like(x)
    z[(x >= 103.8 - 1e-9) & (x < 104.1 - 1e-9)] = 0.010  # 10 mm over 0.3 m
    runs = {L: profilograph(z, dx, segment_length=L) for L in (10.0, 100.0, 1000.0, None)}
    one = runs[None]
    for res in runs.values():
        assert res.profile_index == pytest.approx(one.profile_index, rel=1e-12)
        # each scallop once (before: the bump counted in both segments, PI +60 %); the
        # sums differ from the whole run's only by each segment's own band centre
        assert sum(s["n_scallops"] for s in res.segments) == 3
        assert sum(s["scallop_sum_mm"] for s in res.segments) == pytest.approx(
            one.segments[0]["scallop_sum_mm"], rel=0.02)
        assert sum(s["length_m"] for s in res.segments) == pytest.approx(
            res.position[-1] - res.position[0])
    # the bump (+10 mm) and its two support dips (-5 mm each), band 5.08 mm: 3 scallops
    # of 10 - 2.54 and 5 - 2.54 mm over the trace length
    length = one.position[-1] - one.position[0]
    expected = (10 - 2.54 + 2 * (5 - 2.54)) / 1000 / length
    assert one.profile_index == pytest.approx(expected, rel=1e-9)


def test_whole_run_pi_does_not_depend_on_the_segment_length():
    rng = np.random.default_rng(7)
    y = np.cumsum(rng.normal(scale=2e-4, size=20001))  # a random-walk profile, 25 mm
    values = {L: profilograph(y, 0.025, segment_length=L).profile_index
              for L in (10.0, 100.0, None)}
    assert values[10.0] == values[100.0] == values[None]


def test_frame_exact_at_any_spacing():
    """Issue 18: the 25 ft frame on 0.25 m samples (it was 7.50 m, PI +8.6 %)."""
    pis = {}
    for dx in (0.25, 0.025, 0.001):
        x = np.arange(int(round(300 / dx)) + 1) * dx
        pis[dx] = profilograph(0.005 * np.sin(2 * np.pi * x / 5.0), dx).profile_index
    # linear interpolation between samples 0.25 m apart on a 5 m wave: within 0.5 %
    assert pis[0.25] == pytest.approx(pis[0.001], rel=5e-3)
    assert pis[0.025] == pytest.approx(pis[0.001], rel=1e-4)
    res = profilograph(np.zeros(400), 0.25)
    assert res.support_offsets == (-FRAME_LENGTH / 2, FRAME_LENGTH / 2)


def test_short_last_segment_flagged():
    res = profilograph(np.zeros(4327), 0.025, segment_length=10.0)  # 100.5 m of trace
    last = res.segments[-1]
    assert last["partial"] and last["length_m"] < 1.0
    assert not any(s["partial"] for s in res.segments[:-1])
    assert any("less than a tenth" in n for n in res.notes)


def test_single_bump_found_by_template():
    y = np.zeros(3000)
    y[1500:1510] = 0.015  # 15 mm high, 10 in long bump
    res = profilograph(y, DX, blanking_band=0.0)
    # the trace is +15 mm with the recording wheel on the bump and -7.5 mm with one
    # support wheel on it, 12.5 ft either side: the template spanning those two dips
    # (25 ft apart) sees 15 + 7.5 = 22.5 mm
    assert len(res.bumps) == 1
    assert res.bumps[0]["bump_mm"] == pytest.approx(22.5)
    assert 1500 * DX <= res.bumps[0]["position_m"] <= 1510 * DX
    low = profilograph(y * 0.3, DX)  # 4.5 + 2.25 = 6.75 mm < 0.4 in = 10.16 mm
    assert low.bumps == []


def test_scallop_minima():
    wavelength = 2 / 3 * FRAME_LENGTH
    y = _sinusoid(0.005, wavelength, 30)
    assert profilograph(y, DX, min_scallop_height=0.01).profile_index == 0.0
    assert profilograph(y, DX, min_scallop_length=wavelength).profile_index == 0.0


@pytest.mark.parametrize(
    "kwargs, match",
    [({"blanking_band": -1.0}, "blanking_band"), ({"support_offsets": (1.0, 2.0)}, "behind"),
     ({"support_offsets": (1.0,)}, "at least two"), ({"segment_length": 0.0}, "segment_length"),
     ({"bump_span": 0.0}, "bump_span")],
)
def test_bad_arguments(kwargs, match):
    with pytest.raises(InputError, match=match):
        profilograph(np.zeros(3000), DX, **kwargs)


def test_too_short():
    with pytest.raises(InputError, match="shorter than the profilograph"):
        profilograph(np.zeros(100), DX)


def test_dropouts_count_no_scallop():
    wavelength = 2 / 3 * FRAME_LENGTH
    y = _sinusoid(0.005, wavelength, 30)
    y[1000:1100] = np.nan
    res = profilograph(y, DX, blanking_band=0.0)
    assert np.isnan(res.trace).any()
    assert any("dropouts" in n for n in res.notes)
    full = profilograph(_sinusoid(0.005, wavelength, 30), DX, blanking_band=0.0)
    # the dropout (and the wheels that cross it) removes some scallops, never adds any
    assert res.segments[0]["scallop_sum_mm"] < full.segments[0]["scallop_sum_mm"]
