"""The tire: contact length and the envelope applied to measured profiles."""

import numpy as np
import pytest

from jointride.errors import InputError
from jointride.model.tire import DEFAULT_TIRE_RADIUS, envelope_gain, tire_envelope


def test_step_becomes_a_ramp_about_the_contact_length():
    dx, wc, h = 0.002, 0.12, 0.003
    x = np.arange(0, 3, dx)
    y = np.where(x > 1.5, -h, 0.0)
    e = tire_envelope(y, dx, wc)
    inside = x[(e < -1e-6) & (e > -h + 1e-6)]
    # averaging over wc plus the wheel rolling off the edge, sqrt(2 R h) = 49 mm
    width = inside[-1] - inside[0]
    assert wc < width < wc + np.sqrt(2 * DEFAULT_TIRE_RADIUS * h) + 2 * dx
    assert e[0] == 0.0 and e[-1] == pytest.approx(-h)


def test_narrow_groove_is_bridged():
    dx, w0, depth = 0.001, 0.01, 0.005
    x = np.arange(0, 2, dx)
    y = np.where(np.abs(x - 1) < w0 / 2, -depth, 0.0)
    e = tire_envelope(y, dx, 0.12)
    sag = w0**2 / (8 * DEFAULT_TIRE_RADIUS)  # 31 um: the wheel dips into the gap this much
    assert -sag - 1e-9 <= e.min() < 0
    assert abs(e.min()) < 1e-3 * depth * 10  # vs 0.5 mm if the groove were merely averaged


def test_linear_gain_on_small_sinusoids():
    dx, wc = 0.005, 0.12
    for lam in (0.3, 0.6, 2.0):
        x = np.arange(0, 40, dx)
        y = 1e-4 * np.sin(2 * np.pi * x / lam)
        e = tire_envelope(y, dx, wc)
        mid = slice(len(x) // 4, 3 * len(x) // 4)
        gain = np.std(e[mid]) / np.std(y[mid])
        n = round(wc / dx)
        discrete = abs(np.sin(np.pi * n * dx / lam) / (n * np.sin(np.pi * dx / lam)))
        assert gain == pytest.approx(discrete, rel=2e-3)
        assert gain == pytest.approx(abs(envelope_gain(2 * np.pi / lam, wc)), rel=2e-2)


def test_zero_contact_is_identity_and_errors():
    y = np.linspace(0, 1, 50)
    np.testing.assert_array_equal(tire_envelope(y, 0.01, 0.0), y)
    with pytest.raises(InputError, match="contact"):
        tire_envelope(y, 0.01, -1.0)
    with pytest.raises(InputError, match="spacing"):
        tire_envelope(y, 0.0)


# --- the numpy envelope against scipy.ndimage (an independent implementation) ------------
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from jointride.model.tire import moving_average, rolling_wheel  # noqa: E402


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 3000), half=st.integers(0, 12), size=st.integers(1, 40),
       seed=st.integers(0, 2**32 - 1))
def test_envelope_steps_equal_scipy_ndimage(n, half, size, seed):
    import scipy.ndimage as nd

    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.normal(size=n)) * 1e-3 + rng.normal() * 10.0  # a profile off the datum
    drop = rng.random(2 * half + 1) * 1e-3
    drop = (drop + drop[::-1]) / 2  # a wheel rim is symmetric
    # a dilation is additions and comparisons only: the same bits
    np.testing.assert_array_equal(rolling_wheel(y, drop),
                                  nd.grey_dilation(y, structure=-drop, mode="nearest"))
    # the running sum has scipy 1.17's operation order (equal bits there); another order
    # would differ by the running sum's rounding, at most ~n eps max|y| (moving_average)
    ours = moving_average(y, size)
    ref = nd.uniform_filter1d(y, size=size, mode="nearest")
    bound = 4 * n * np.finfo(float).eps * np.abs(y).max()
    np.testing.assert_allclose(ours, ref, rtol=0, atol=bound)


def test_envelope_marks_only_the_windows_that_reach_a_dropout():
    dx, wc = 0.025, 0.15
    y = np.sin(np.arange(400) * 0.05) * 1e-3
    y[100] = np.nan
    e = tire_envelope(y, dx, wc)
    bad = np.flatnonzero(np.isnan(e))
    # wheel span +-6 samples (150 mm / 25 mm), then a 6-sample average (3 back, 2 ahead)
    assert bad[0] >= 100 - 6 - 2 and bad[-1] <= 100 + 6 + 3
    assert np.isfinite(e[:90]).all() and np.isfinite(e[112:]).all()
    # away from the dropout, the profile's own envelope
    ref = tire_envelope(np.where(np.isnan(y), 0.0, y), dx, wc)
    np.testing.assert_array_equal(e[:90], ref[:90])


# --- the blocked envelope against the plain whole-array formulas --------------------------
# rolling_wheel and moving_average run block by block (tire._BLOCK samples), share one
# subtraction per symmetric pair of rim offsets and read the padded ends only where a
# window passes them; these are the formulas they replaced, compared bit for bit with
# blocks as small as a few samples so that every block edge and profile end is crossed.


def _ref_rolling_wheel(y, drop):
    """max_j (y[i + j - h] - drop[j]) over the edge-padded profile, one offset at a time."""
    h = len(drop) // 2
    yp = np.pad(y, h, mode="edge")
    out = yp[: len(y)] - drop[0]
    for j in range(1, len(drop)):
        out = np.fmax(out, yp[j:j + len(y)] - drop[j])
    out[np.convolve(np.pad(~np.isfinite(y), h, mode="edge"), np.ones(2 * h + 1),
                    mode="valid") > 0] = np.nan
    return out


def _ref_moving_average(y, size):
    """The running sum over the edge-padded signal, as scipy 1.17's uniform_filter1d."""
    n, before = len(y), size // 2
    after = size - before - 1
    bad = ~np.isfinite(y)
    yp = np.pad(np.where(bad, 0.0, y), (before, after), mode="edge")
    steps = np.concatenate(([np.cumsum(yp[:size])[-1]], yp[size:] - yp[:n - 1]))
    out = np.cumsum(steps) / size
    out[np.convolve(np.pad(bad, (before, after), mode="edge"), np.ones(size),
                    mode="valid") > 0] = np.nan
    return out


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 400), half=st.integers(0, 8), size=st.integers(1, 30),
       block=st.integers(1, 50), symmetric=st.booleans(), nan=st.booleans(),
       seed=st.integers(0, 2**32 - 1))
def test_blocked_envelope_equals_the_whole_array_formulas(n, half, size, block, symmetric,
                                                         nan, seed):
    import jointride.model.tire as tire

    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.normal(size=n)) * 1e-3 + rng.normal() * 10.0
    if nan and n > 2:
        y[rng.integers(0, n, 2)] = np.nan
    drop = rng.random(2 * half + 1) * 1e-3
    if symmetric:
        drop = (drop + drop[::-1]) / 2
    saved = tire._BLOCK
    tire._BLOCK = block
    try:
        wheel, mean = rolling_wheel(y, drop), moving_average(y, size)
    finally:
        tire._BLOCK = saved
    np.testing.assert_array_equal(wheel, _ref_rolling_wheel(y, drop))
    np.testing.assert_array_equal(mean, _ref_moving_average(y, size))


def test_envelope_of_a_long_profile_equals_the_whole_array_formulas():
    """A 100,000-sample profile: three default blocks, bit for bit."""
    rng = np.random.default_rng(5)
    y = np.cumsum(rng.normal(size=100_000)) * 1e-4
    s = np.arange(-4, 5) * 0.025
    drop = 0.406 - np.sqrt(0.406**2 - s**2)
    wheel = rolling_wheel(y, drop)
    np.testing.assert_array_equal(wheel, _ref_rolling_wheel(y, drop))
    np.testing.assert_array_equal(moving_average(wheel, 5), _ref_moving_average(wheel, 5))
