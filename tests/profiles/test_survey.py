"""Closing the loop on measured profiles: what the faults explain, what smoothing buys."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.profiles.faults import fault_survey
from jointride.profiles.survey import explain_faults, remove_steps
from jointride.profiles.synthetic import synthetic_jointed_profile
from jointride.standards import e1926


def test_remove_steps_levels_a_staircase():
    dx = 0.01
    x = np.arange(0, 20, dx)
    joints = np.array([4.5, 9.0, 13.5])
    faults = np.array([0.002, -0.001, 0.003])
    y = -sum(f * (x > j) for j, f in zip(joints, faults, strict=True))
    np.testing.assert_allclose(remove_steps(y, dx, joints, faults), 0.0, atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), dx=st.sampled_from([0.01, 0.025, 0.0254, 0.03]))
def test_remove_steps_equals_the_loop_over_joints(seed, dx):
    """The cumulative-sum form against the definition (add f_i to every sample with
    x > x_i), with joints on and off the sample grid."""
    rng = np.random.default_rng(seed)
    n = 500
    xj = rng.uniform(-1.0, n * dx + 1.0, 12)
    xj[:4] = rng.integers(0, n, 4) * dx  # exactly on samples
    f = rng.normal(0.0, 0.003, 12)
    f[5] = np.nan
    y = rng.normal(0.0, 0.001, n)
    expected = y.copy()
    x = np.arange(n) * dx
    for xi, fi in zip(xj, f, strict=True):
        if np.isfinite(fi):
            expected[x > xi] += fi
    # the sums differ only in order: rounding of a dozen 3 mm values, ~1e-18 m
    np.testing.assert_allclose(remove_steps(y, dx, xj, f), expected, rtol=0, atol=1e-15)


@pytest.fixture(scope="module")
def measured():
    rng = np.random.default_rng(5)
    faults = np.clip(rng.normal(0.003, 0.001, 111), 0, None)
    s = synthetic_jointed_profile(500.0, 0.025, faults=faults, target_iri=1.0, curl=0.0, rng=5)
    sv = fault_survey(s.elevation, s.spacing)
    return s, sv, explain_faults(s.elevation, s.spacing, sv)


def test_explained_and_smoothed_values_are_consistent(measured):
    s, sv, ex = measured
    assert ex.n_joints == sv.n_measured
    assert ex.iri_measured == pytest.approx(e1926.iri(s.elevation, s.spacing))
    # the joints explain part, not all, of the measured IRI
    assert 0 < ex.iri_joints < ex.iri_measured
    # Eq. 15 (rule) is within a few % of the exact sequence (see docs/model.md)
    assert ex.iri_joints_rule == pytest.approx(ex.iri_joints, rel=0.1)
    # smoothing lowers IRI and jerk, raises PSI
    assert ex.iri_smoothed < ex.iri_measured and ex.psi_smoothed > ex.psi_measured
    assert ex.iri_smoothed_direct < ex.iri_measured


def test_smoothing_estimates_against_ground_truth(measured):
    """Truth: the synthetic profile with its true steps removed. Over 6 seeds of 500 m
    (docs/model.md, section 7) the direct estimate is +1.1 % +/- 0.5 %, the folded-normal
    inverse +0.7 % +/- 4 %, Eq. 17 +18 % +/- 5 %: the bounds below hold for this seed."""
    s, _, ex = measured
    truth = e1926.iri(remove_steps(s.elevation, s.spacing, s.joints, s.faults), s.spacing)
    assert ex.iri_smoothed_direct == pytest.approx(truth, rel=0.03)
    assert ex.iri_smoothed_folded == pytest.approx(truth, rel=0.12)
    assert ex.iri_smoothed > truth  # Eq. 17: IRI does not add in quadrature


# --------------------------------------------------------------------------- linear cost


def _old_joints_alone(seq):
    """The explanation's joints-alone numbers as computed before the fast path: dense
    coefficients, Eq. 9 in one sum, the rate synthesized on >= 16 points per harmonic."""
    from jointride.model import indices
    from jointride.model.joints import n_harmonics
    from jointride.model.spectra import piecewise_linear_coefficients
    from jointride.profiles.survey import SEQUENCE_MAX_FREQUENCY

    c = piecewise_linear_coefficients(seq, n_harmonics(seq.period, SEQUENCE_MAX_FREQUENCY),
                                      method="dense")
    return (indices.iri_exact(c, seq.period, moving_average=True),
            indices.jerk_intensity(c, seq.period, e1926.IRI_SPEED),
            indices.suspension_rate_waveform(c, seq.period, moving_average=True))


def _sequence_of(sv, contact_length):
    from jointride.model.geometry import fault_sequence_profile

    ok = np.isfinite(sv.faults)
    xj, f = sv.joints[ok], sv.faults[ok]
    return fault_sequence_profile(f, float(np.mean(np.diff(xj))) - 0.01, 0.01, contact_length,
                                  positions=xj)


def test_joints_alone_equals_the_dense_path(measured):
    """Old (dense) and new (blocked non-uniform FFT) paths on the 500 m fixture.

    sigma_J: the same harmonics and Eq. 9; the coefficients differ by rounding
    (test_spectra: 1e-12 of the largest), so 1e-10 relative.  IRI: the old mean of
    |rate| is a rectangle rule on >= 16 points per harmonic, whose kinks at the zeros
    of the rate leave ~1e-8 relative (against a 128-point rule); the new one
    integrates between zeros (O(h^4)) and drops harmonics past 25 cycles/m, which
    hold < 1e-10 of the rate's energy (checked below): 1e-7 relative covers both.
    The folded-normal inverse: its integrand is smooth when the base road is not
    negligible, so both rules converge spectrally: 1e-8 relative.
    """
    from jointride.model.smoothing import base_iri_under_joints
    from jointride.model.smoothing import base_iri_under_joints as _base_iri_under_joints
    from jointride.model.tire import DEFAULT_CONTACT_LENGTH
    from jointride.profiles.survey import joints_alone

    _, sv, ex = measured
    seq = _sequence_of(sv, DEFAULT_CONTACT_LENGTH)
    iri_old, sj_old, wave_old = _old_joints_alone(seq)
    iri_new, sj_new, wave_new = joints_alone(seq)
    assert sj_new == pytest.approx(sj_old, rel=1e-10)
    assert iri_new == pytest.approx(iri_old, rel=1e-7)
    assert (ex.iri_joints, ex.sigma_j_joints) == (iri_new, sj_new)
    old_folded = base_iri_under_joints(ex.iri_measured, wave_old)
    assert ex.iri_smoothed_folded == pytest.approx(old_folded, rel=1e-8)
    assert _base_iri_under_joints(ex.iri_measured, wave_new) == ex.iri_smoothed_folded


def test_rate_energy_past_the_kept_band_is_negligible(measured):
    from jointride.model import indices
    from jointride.model.joints import RATE_MAX_FREQUENCY, n_harmonics
    from jointride.model.spectra import piecewise_linear_coefficients
    from jointride.model.tire import DEFAULT_CONTACT_LENGTH

    seq = _sequence_of(measured[1], DEFAULT_CONTACT_LENGTH)
    c = piecewise_linear_coefficients(seq, n_harmonics(seq.period, 50.0))
    e = np.abs(indices.relative_slope_coefficients(c, seq.period, moving_average=True)) ** 2
    assert e[int(RATE_MAX_FREQUENCY * seq.period):].sum() < 1e-10 * e.sum()


def test_mean_abs_periodic_against_quadrature():
    """Two harmonics, six zeros per period; reference: scipy quad split at the zeros
    (found by brentq), to 1e-13. The error is O(h^4): measured 1.3e-4, 9.3e-6, 5.3e-7 at
    32, 64, 128 samples per period (10.7, 21, 43 per wavelength of the 3rd harmonic)."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    from jointride.model.joints import mean_abs_periodic

    period = 3.0

    def w(u):
        t = 2 * np.pi * u / period
        return 0.2 * np.cos(t + 0.4) + np.sin(3 * t + 1.1)

    grid = np.linspace(0, period, 2001)
    vals = w(grid)
    zeros = [brentq(w, a, b) for a, b, va, vb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:],
                                                      strict=True) if va * vb < 0]
    pts = [0.0, *zeros, period]
    ref = sum(abs(quad(w, a, b, epsabs=1e-15)[0]) for a, b in zip(pts[:-1], pts[1:],
                                                                   strict=True)) / period
    errors = []
    for n_points in (32, 64, 128):
        spec = np.fft.rfft(w(np.arange(n_points) * period / n_points))
        got, wave = mean_abs_periodic(spec, period, n_points)
        errors.append(abs(got / ref - 1))
        assert len(wave) == n_points
    assert errors[-1] < 1e-6
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12  # 16 for O(h^4)
    assert mean_abs_periodic(np.zeros(9, dtype=complex), period, 16)[0] == 0.0


def _long_profile(length, dx, rng):
    """A jointed profile built in O(n): steps at known joints, ISO 8608 roughness, noise."""
    from jointride.model.roughness import ISO_CLASSES, random_profile

    n = int(round(length / dx)) + 1
    joints = np.arange(2.0, (n - 1) * dx - 2.0, 4.5) + rng.uniform(-0.02, 0.02)
    faults = np.clip(rng.normal(0.003, 0.001, len(joints)), 0.0, None)
    y = -remove_steps(np.zeros(n), dx, joints, faults)  # the leave slab lower by its fault
    y += random_profile(n, dx, ISO_CLASSES["A"], band=(0.01, 0.5 / dx), rng=rng)
    y += rng.normal(0.0, 5e-5, n)
    return y, joints, faults


def test_long_profile_survey_and_explanation_are_linear():
    """10 km at 25 mm (the dense path's harmonic-by-piece array alone would be 500,000 x
    4,444 complex values, 35 GB): values against independent computations, peak memory
    (tracemalloc) against the data."""
    import tracemalloc

    from jointride.batch import warm_up
    from jointride.model.joints import steady_state_iri
    from jointride.model.tire import DEFAULT_CONTACT_LENGTH
    from jointride.profiles.jerk import jerk_psi

    dx = 0.025
    # warm-up: compiled kernels and caches are not the profile's memory (both profiles take
    # the numpy path below 2^21 intervals; the fault detector's kernels are compiled)
    warm_up(quiet=True)
    w, wj, _ = _long_profile(300.0, dx, np.random.default_rng(1))
    explain_faults(w, dx, fault_survey(w, dx, joints=wj, slab_length=4.5))
    y, joints, faults = _long_profile(10_000.0, dx, np.random.default_rng(2))
    tracemalloc.start()
    sv = fault_survey(y, dx, joints=joints, slab_length=4.5)
    _, peak_survey = tracemalloc.get_traced_memory()
    tracemalloc.reset_peak()
    ex = explain_faults(y, dx, sv)
    _, peak_explain = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    # memory: a few copies of the 3.2 MB channel (measured 5.0x and 8.2x, the explanation's
    # PSI on the numpy path: the rates, the jerk outputs and the GEMM's input live at once;
    # 4.4x on the compiled kernels)
    assert peak_survey < 8 * y.nbytes
    assert peak_explain < 10 * y.nbytes
    # the survey finds the steps it was given (noise 0.05 mm, roughness class A: the
    # median error measured 0.35 mm)
    ok = np.isfinite(sv.faults)
    assert ok.mean() > 0.95
    assert np.median(np.abs(sv.faults[ok] - faults[ok])) < 5e-4
    # joints alone against the time domain on the same sequence sampled at 5 mm (ramp
    # corners between samples): IRI by ASTM E1926 in steady state, sigma_J by the jerk of
    # the sampled profile. Measured 6e-7 and 1.5e-5 relative (the 5 mm discretisation);
    # the bounds are about 20x those.
    seq = _sequence_of(sv, DEFAULT_CONTACT_LENGTH)
    assert ex.iri_joints == pytest.approx(steady_state_iri(seq, average_length=1.0), rel=1e-5)
    n = int(round(seq.period / 0.005))
    u = np.arange(2 * n) * (seq.period / n)
    jd = jerk_psi(seq(u), seq.period / n, contact_length=0.0,
                  skip_time=seq.period / e1926.IRI_SPEED)
    assert ex.sigma_j_joints == pytest.approx(jd.sigma_j, rel=3e-4)
    # measured side and the direct estimate: independent of the model
    assert ex.iri_measured == pytest.approx(e1926.iri(y, dx), rel=1e-12)
    truth = e1926.iri(remove_steps(y, dx, joints, faults), dx)
    assert ex.iri_smoothed_direct == pytest.approx(truth, rel=0.03)
    assert ex.iri_joints_rule == pytest.approx(ex.iri_joints, rel=0.15)
