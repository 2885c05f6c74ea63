"""Tests of jointride.profiles.faults: joint detection and fault measurement."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.errors import InputError
from jointride.profiles.faults import (
    FaultSurvey,
    detect_joints,
    estimate_slab_length,
    fault_survey,
    measure_faults,
    noise_model,
)
from jointride.profiles.synthetic import synthetic_jointed_profile


def _match(true, found, tol=0.10):
    """One-to-one nearest matching, as in benchmarks/validate_faults.py."""
    d = np.abs(np.asarray(true)[:, None] - np.asarray(found)[None, :])
    ti, fi = np.nonzero(d <= tol)
    pairs, ut, uf = [], set(), set()
    for k in np.argsort(d[ti, fi]):
        a, b = int(ti[k]), int(fi[k])
        if a not in ut and b not in uf:
            ut.add(a)
            uf.add(b)
            pairs.append((a, b))
    return pairs


def _step_profile(dx=0.025, length=45.0, slab=4.5, fault=2e-3, first=2.0):
    """Roughness-free profile: flat slabs, each leave slab lower by ``fault``."""
    x = np.arange(int(round(length / dx)) + 1) * dx
    joints = np.arange(first, x[-1] - 1.0, slab) + dx / 2  # midway between samples
    y = -fault * np.searchsorted(joints, x, side="right").astype(float)
    return x, y, joints


# ---------------------------------------------------------------- exact cases


def test_exact_recovery_without_roughness():
    dx = 0.025
    x, y, joints = _step_profile(dx=dx, fault=2e-3)
    y = y + 0.01 * x  # a grade does not change the fault
    found = detect_joints(y, dx)
    assert len(found) == len(joints)
    np.testing.assert_allclose(found, joints, atol=dx / 2 + 1e-9)
    f = measure_faults(y, dx, joints)
    np.testing.assert_allclose(f, 2e-3, atol=1e-12)


def test_exact_recovery_synthetic_no_roughness():
    syn = synthetic_jointed_profile(
        30 * 4.5,
        0.01,
        curl=0.0,
        noise=0.0,
        dip_depth=(0.002, 0.004),
        joint_width=(0.0105, 0.015),
        rng=3,
    )  # grooves wider than the sample interval: every joint shows one
    found = detect_joints(syn.elevation, 0.01)
    pairs = _match(syn.joints, found, tol=0.02)
    big = np.abs(syn.faults) > 0
    # every joint has a groove here, so every joint is found, zero faults too
    assert len(pairs) == len(syn.joints) == len(found)
    ti = [p[0] for p in pairs]
    f = measure_faults(syn.elevation, 0.01, syn.joints)
    np.testing.assert_allclose(f, syn.faults, atol=1e-9)
    assert big.sum() > 0 and len(ti) == len(syn.joints)


def test_sign_convention_step_down_is_positive():
    dx = 0.01
    x = np.arange(1001) * dx
    y = np.where(x < 5.005, 0.0, -3e-3)  # leave slab lower: step down in travel direction
    assert measure_faults(y, dx, [5.005])[0] == pytest.approx(3e-3, abs=1e-12)
    assert measure_faults(-y, dx, [5.005])[0] == pytest.approx(-3e-3, abs=1e-12)


def test_line_fit_removes_slope_bias():
    # slabs tilted in opposite senses (curl-like kink): a plain average would be biased
    dx = 0.01
    x = np.arange(1001) * dx
    xj = 5.005
    y = np.where(x < xj, 0.002 * (x - xj), -1e-3 - 0.002 * (x - xj))
    f = measure_faults(y, dx, [xj], exclusion=0.02, window=0.3)
    assert f[0] == pytest.approx(1e-3, abs=1e-12)


# ---------------------------------------------------------------- targets


@pytest.mark.parametrize("seed", [11, 12])
def test_targets_at_iri_1_and_25mm(seed):
    # 150 joints at IRI 1 m/km, dx 25 mm, slab length not given.  Targets: recall >= 95 %
    # for |f| >= 1 mm, false alarms <= 5 % of joints, |error| <= 0.4 mm median and
    # <= 1.0 mm P90.  Margins used: recall >= 93 %, false alarms <= 5 %, median <= 0.35 mm,
    # P90 <= 0.9 mm (the benchmark over 300 joints gives ~98 %, <1 %, 0.22 mm, 0.55 mm).
    dx = 0.025
    syn = synthetic_jointed_profile(150 * 4.5, dx, target_iri=1.0, rng=seed)
    s = fault_survey(syn.elevation, dx)
    pairs = _match(syn.joints, s.joints)
    ti = np.array([p[0] for p in pairs])
    fi = np.array([p[1] for p in pairs])
    hit = np.zeros(len(syn.joints), bool)
    hit[ti] = True
    big = np.abs(syn.faults) >= 1e-3
    assert hit[big].mean() >= 0.93
    assert (len(s.joints) - len(pairs)) / len(syn.joints) <= 0.05
    err = np.abs(s.faults[fi] - syn.faults[ti]) * 1e3
    err = err[np.isfinite(err)]
    assert np.median(err) <= 0.35
    assert np.percentile(err, 90) <= 0.9


# ---------------------------------------------------------------- slab length


def test_slab_length_estimated_without_given_length():
    dx = 0.025
    syn = synthetic_jointed_profile(80 * 5.2, dx, slab_length=5.2, target_iri=1.0, rng=5)
    found, length = detect_joints(syn.elevation, dx, return_slab_length=True)
    assert length == pytest.approx(5.2, abs=0.05)
    hit = np.zeros(len(syn.joints), bool)
    hit[[p[0] for p in _match(syn.joints, found)]] = True
    assert hit[np.abs(syn.faults) >= 1e-3].mean() >= 0.9


def test_estimate_slab_length_with_missing_joints():
    rng = np.random.default_rng(0)
    pos = np.arange(100) * 4.0 + rng.normal(0, 0.02, 100)
    keep = rng.uniform(size=100) < 0.4  # 60 % missed: many 8 m and 12 m gaps
    assert estimate_slab_length(pos[keep]) == pytest.approx(4.0, abs=0.05)


def test_estimate_slab_length_none_for_random_positions():
    rng = np.random.default_rng(1)
    pos = np.sort(rng.uniform(0, 500, 60))
    assert estimate_slab_length(pos) is None
    assert estimate_slab_length([1.0, 5.0]) is None


# ---------------------------------------------------------------- NaN handling


def test_nan_in_window_is_flagged_not_computed():
    dx = 0.025
    x, y, joints = _step_profile(dx=dx)
    y = y.copy()
    i_nan = int(round((joints[3] + 0.1) / dx))  # inside the leave window of joint 3
    y[i_nan] = np.nan
    f, flags = measure_faults(y, dx, joints, return_flags=True)
    assert np.isnan(f[3]) and flags[3] == "nan_in_window"
    others = np.delete(np.arange(len(joints)), 3)
    np.testing.assert_allclose(f[others], 2e-3, atol=1e-12)
    assert all(flags[i] == "ok" for i in others)
    s = fault_survey(y, dx, joints=joints)
    assert s.flags[3] == "nan_in_window" and np.isnan(s.faults[3])
    assert s.n_measured == len(joints) - 1


def test_nan_in_exclusion_zone_is_harmless_and_detection_survives_dropouts():
    dx = 0.025
    x, y, joints = _step_profile(dx=dx)
    y = y.copy()
    y[int(joints[2] / dx)] = np.nan  # the sample next to the joint, inside the exclusion
    f = measure_faults(y, dx, joints)
    assert f[2] == pytest.approx(2e-3, abs=1e-12)
    y[400:420] = np.nan  # a 0.5 m dropout away from joints
    found = detect_joints(y, dx)
    assert len(_match(joints, found)) >= len(joints) - 1


def test_window_off_profile_is_flagged():
    dx = 0.025
    x, y, joints = _step_profile(dx=dx)
    f, flags = measure_faults(y, dx, [0.1, joints[0]], return_flags=True)
    assert np.isnan(f[0]) and flags[0] == "window_off_profile"
    assert flags[1] == "ok"


# ---------------------------------------------------------------- survey object


def test_survey_stats_and_exports():
    dx = 0.025
    x, y, joints = _step_profile(dx=dx, fault=2e-3)
    s = fault_survey(y, dx)
    assert isinstance(s, FaultSurvey)
    st = s.stats
    assert st["count"] == len(joints)
    assert st["mean"] == pytest.approx(2e-3, abs=1e-9)
    assert st["rms"] == pytest.approx(2e-3, abs=1e-9)
    assert st["p50_abs"] == pytest.approx(2e-3, abs=1e-9)
    assert st["joints_per_km"] == pytest.approx(len(joints) / (s.length / 1000))
    assert st["joints_per_mile"] == pytest.approx(st["joints_per_km"] * 1.609344)
    d = s.to_dict()
    assert d["parameters"]["exclusion_m"] == 0.02 and d["parameters"]["window_m"] == 0.30
    assert len(d["faults_m"]) == len(joints)
    fr = s.to_frame()
    assert list(fr.columns) == ["position_m", "fault_m", "fault_mm", "flag", "origin",
                                "skew_offset_m"]
    np.testing.assert_allclose(fr["fault_mm"], 2.0, atol=1e-6)


def test_survey_with_no_joints():
    y = np.zeros(2000)
    s = fault_survey(y, 0.025)
    assert s.count == 0
    assert np.isnan(s.stats["mean"])
    assert s.to_dict()["stats"]["mean"] is None


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(spacing=0.0), "spacing"),
        (dict(spacing="a"), "spacing"),
        (dict(window=0.01), "window"),
        (dict(exclusion=-1.0), "exclusion"),
        (dict(window=0.05, exclusion=0.02), "fewer than 3 samples"),
        (dict(joints=[[1.0, 2.0]]), "joints"),
        (dict(joints=[np.nan]), r"joints\[0\]"),
    ],
)
def test_measure_errors(kwargs, match):
    args = dict(elevation=np.zeros(1000), spacing=0.025, joints=[10.0])
    args.update(kwargs)
    with pytest.raises(InputError, match=match):
        measure_faults(args.pop("elevation"), args.pop("spacing"), args.pop("joints"), **args)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(slab_length=-4.5), "slab_length"),
        (dict(slab_length=0.5), "slab_length"),
        (dict(threshold=0), "threshold"),
        (dict(assist_threshold=6.0), "assist_threshold"),
        (dict(min_spacing=0), "min_spacing"),
        (dict(slab_tolerance=0.7), "slab_tolerance"),
    ],
)
def test_detect_errors(kwargs, match):
    with pytest.raises(InputError, match=match):
        detect_joints(np.zeros(1000), 0.025, **kwargs)


def test_elevation_errors():
    with pytest.raises(InputError, match="1-D"):
        detect_joints(np.zeros((10, 2)), 0.025)
    with pytest.raises(InputError, match=r"elevation\[3\]"):
        measure_faults([0, 0, 0, np.inf, 0], 0.025, [0.05])
    with pytest.raises(InputError, match="every sample is NaN"):
        detect_joints(np.full(100, np.nan), 0.025)


# ---------------------------------------------------------------- GLS estimator


def test_noise_model_recovers_random_walk_and_noise():
    rng = np.random.default_rng(4)
    dx, q, sn = 0.01, 4e-6, 1e-4
    y = np.cumsum(rng.normal(0.0, np.sqrt(q * dx), 200_000)) + rng.normal(0.0, sn, 200_000)
    q_hat, sn2_hat = noise_model(y, dx)
    assert q_hat == pytest.approx(q, rel=0.1)
    assert np.sqrt(sn2_hat) == pytest.approx(sn, rel=0.15)


def test_gls_exact_for_lines_plus_step_off_grid():
    # slabs tilted in opposite senses, joint off the sample grid, plus a rough profile's
    # noise model: the GLS two-line fit is still exact for two lines plus a step
    dx = 0.01
    x = np.arange(1001) * dx
    xj = 5.0037
    y = np.where(x < xj, 0.002 * (x - xj), -1e-3 - 0.003 * (x - xj))
    rough = synthetic_jointed_profile(10.0, dx, faults=[0.0], target_iri=2.0, rng=2).elevation
    assert noise_model(rough, dx)[0] > 0
    from jointride.profiles.faults.measure import _gls_fault_weights

    s = x - xj
    use = (np.abs(s) >= 0.02) & (np.abs(s) <= 0.3)
    q, sn2 = noise_model(rough, dx)
    w = _gls_fault_weights(s[use], s[use] > 0, q, sn2)
    assert float(w @ y[use]) == pytest.approx(1e-3, abs=1e-10)
    gls = measure_faults(y, dx, [xj], estimator="gls")[0]
    lines = measure_faults(y, dx, [xj], estimator="lines")[0]
    assert gls == pytest.approx(1e-3, abs=1e-10) and lines == pytest.approx(1e-3, abs=1e-10)


@pytest.mark.parametrize("dx", [0.01, 0.025, 0.05])
def test_gls_lowers_fault_error_on_rough_profile(dx):
    syn = synthetic_jointed_profile(150 * 4.5, dx, target_iri=2.5, rng=21)
    e_gls = measure_faults(syn.elevation, dx, syn.joints, estimator="gls") - syn.faults
    e_ols = measure_faults(syn.elevation, dx, syn.joints, estimator="lines") - syn.faults
    assert np.nanstd(e_gls) < 0.95 * np.nanstd(e_ols)


def test_estimator_errors():
    y = np.zeros(200)
    with pytest.raises(InputError, match="estimator"):
        measure_faults(y, 0.025, [2.0], estimator="median")
    with pytest.raises(InputError, match="estimator"):
        detect_joints(y, 0.025, estimator="median")
    with pytest.raises(InputError, match="estimator"):
        fault_survey(y, 0.025, joints=[2.0], estimator="median")


@pytest.mark.parametrize("seed", [31, 32])
def test_coarse_spacing_rough_profile_recall(seed):
    # IRI 1.5 m/km at 50 mm: the GLS detector, on-sample and half-sample, finds >= 93 % of the
    # faults >= 1 mm (the benchmark over 300 joints gives 96-97 %; the line fits gave 87-91 %)
    dx = 0.05
    syn = synthetic_jointed_profile(150 * 4.5, dx, target_iri=1.5, rng=seed)
    s = fault_survey(syn.elevation, dx)
    pairs = _match(syn.joints, s.joints)
    hit = np.zeros(len(syn.joints), bool)
    hit[[p[0] for p in pairs]] = True
    assert hit[np.abs(syn.faults) >= 1e-3].mean() >= 0.93
    assert (len(s.joints) - len(pairs)) / len(syn.joints) <= 0.05


# ---------------------------------------------------------------- one side-mask definition


def test_side_masks_disjoint_and_on_joint_sample_on_leave_slab():
    from jointride.profiles.faults import side_masks

    s = np.arange(-12, 13) * 0.025
    for e in (0.0, 0.02, 0.05):
        app, lea = side_masks(s, e, 0.3)
        assert not (app & lea).any()
        # every sample within the windows is on exactly one slab
        inside = (np.abs(s) >= e - 1e-12) & (np.abs(s) <= 0.3 + 1e-12)
        np.testing.assert_array_equal(app | lea, inside)
    app, lea = side_masks(s, 0.0, 0.3)
    assert lea[12] and not app[12]  # s = 0: the leave slab, as searchsorted(side="right")
    app, lea = side_masks(np.array([-1e-17, 1e-17]), 0.0, 0.3)  # round-off about the joint
    assert lea.all() and not app.any()


@pytest.mark.parametrize("estimator", ["gls", "lines"])
def test_exclusion_zero_detector_and_measurement_agree(estimator):
    # With exclusion = 0 the sample at the joint must be on the same slab in the detector's
    # filter and in measure_faults: the detector output at sample i equals the measured fault
    # for a joint at i * dx (independent code paths: an FIR correlation and a per-joint fit).
    from jointride.profiles.faults.measure import _filter, _grid_filters, _step_filter

    dx = 0.025
    rough = synthetic_jointed_profile(60.0, dx, faults=[2e-3], target_iri=2.0, rng=8).elevation
    q, sn2 = noise_model(rough, dx)
    m = int(np.floor((0.3 + 1e-9) / dx))
    if estimator == "gls":
        det = _filter(rough, _step_filter(dx, 0.0, 0.3, q, sn2, m), m)
    else:
        wa, wl, m = _grid_filters(dx, 0.0, 0.3)
        det = _filter(rough, wa - wl, m)
    idx = np.arange(40, len(rough) - 40, 97)
    meas = measure_faults(rough, dx, idx * dx, exclusion=0.0, transition=0.0,
                          estimator=estimator)
    # both are the same linear combination of the same samples: agreement to round-off
    np.testing.assert_allclose(meas, det[idx], rtol=0, atol=1e-12)
    # and a spike on the joint sample counts on the leave slab: approach minus leave < 0
    y = np.zeros(400)
    y[200] = 1e-3
    assert measure_faults(y, dx, [200 * dx], exclusion=0.0, transition=0.0,
                          estimator=estimator)[0] < 0


# ---------------------------------------------------------------- O(n) GLS weights


@pytest.mark.parametrize("q, sn2", [(4e-6, 1e-8), (1e-3, 1e-10), (0.0, 1e-8), (1e-6, 1e-6)])
def test_banded_gls_weights_equal_dense_gls(q, sn2):
    # independent computation: the dense GLS of two lines under the covariance
    # q min(|s_i|, |s_j|) (same side) + sn2 I, solved with numpy on a small window
    from jointride.profiles.faults.measure import _gls_fault_weights

    rng = np.random.default_rng(3)
    s = np.sort(np.concatenate([-rng.uniform(0.02, 0.3, 9), rng.uniform(0.02, 0.3, 11)]))
    lea = s > 0
    a = np.abs(s)
    same = lea[:, None] == lea[None, :]
    c = q * np.where(same, np.minimum(a[:, None], a[None, :]), 0.0) + sn2 * np.eye(len(s))
    h = lea.astype(float)
    x = np.column_stack([1.0 - h, s * (1.0 - h), h, s * h])
    cix = np.linalg.solve(c, x)
    w = np.linalg.solve(x.T @ cix, cix.T)
    dense = w[0] - w[2]
    # relative to the weights' size (about 0.1-1): double round-off on a 20 x 20 system
    np.testing.assert_allclose(_gls_fault_weights(s, lea, q, sn2), dense, atol=1e-9)


# ---------------------------------------------------------------- degenerate numerics

_DEGENERATE = r"""
import numpy as np
from jointride.errors import InputError
from jointride.profiles.faults.measure import _gls_fault_weights
from jointride.profiles.faults import fault_survey, measure_faults, noise_model
from jointride.profiles.synthetic import synthetic_jointed_profile

def check(label, fn):
    try:
        out = fn()
    except InputError as exc:
        print(label, "InputError", str(exc)[:60])
        return
    arr = np.atleast_1d(np.asarray(out, dtype=float))
    assert arr.size == 0 or np.isfinite(arr).all() or label.startswith("edge"), (label, arr)
    print(label, "ok", arr.size)

syn = synthetic_jointed_profile(1600.0, 0.063, target_iri=2.0, rng=1)
# a real file's elevations (0.001 ft steps would be coarser; 1e-6 ft here), declared in mm
yq = np.round(syn.elevation[:25544] / 3.048e-7) * 3.048e-7
for dx in (1e-6, 2.5e-5, 1e-3, 0.063):
    check(f"survey dx={dx}", lambda dx=dx: fault_survey(yq, dx).faults)
check("spacing 1 m", lambda: fault_survey(yq[:3000], 1.0).faults)
check("spacing 1 m, 5 m windows", lambda: measure_faults(
    yq[:3000], 1.0, [100.5, 1000.5], exclusion=0.5, window=5.0))
flat = np.zeros(5000)
check("constant", lambda: fault_survey(flat, 0.025).faults)
check("constant 312 m", lambda: measure_faults(flat + 312.0, 0.025, [10.0, 20.0]))
rw = np.cumsum(np.random.default_rng(0).normal(0.0, 1e-4, 5000))
check("random walk, no noise", lambda: measure_faults(rw, 0.025, [10.0, 20.0]))
check("quantised 1 mm", lambda: measure_faults(np.round(syn.elevation[:5000], 3), 0.063,
                                                 [50.0, 100.0]))
s = np.r_[-0.3:0.0:0.01, 0.0:0.3:0.01]
for q, sn2 in ((1.0, 0.0), (0.0, 0.0), (1e30, 1e-300), (1e-300, 1e30)):
    check(f"weights q={q} sn2={sn2}", lambda q=q, sn2=sn2: _gls_fault_weights(s, s >= 0, q, sn2))
q, sn2 = noise_model(flat, 0.025)
assert q == 0.0 and sn2 > 0
q, sn2 = noise_model(np.round(syn.elevation[:5000], 3), 0.063)
assert sn2 >= 1e-6 / 12 * (1 - 1e-9), sn2  # quantisation noise of a 1 mm step
print("done")
"""


def test_degenerate_inputs_give_a_result_or_input_error_never_a_hang():
    # In a subprocess with a timeout: a hang or a segfault in a linear-algebra library cannot be
    # caught in-process.  60 s is about 20 times what the script takes on a loaded 2-core machine.
    import os
    import subprocess
    import sys

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [os.path.join(os.path.dirname(__file__), "..", "..", "src"), env.get("PYTHONPATH", "")]
    )
    res = subprocess.run([sys.executable, "-c", _DEGENERATE], capture_output=True, text=True,
                         timeout=60, env=env)
    assert res.returncode == 0, res.stderr[-2000:]
    lines = res.stdout.splitlines()
    assert lines[-1] == "done"
    # the windows of 0.3 m hold no 3 samples per side at 1 m: a clear error naming the window
    assert "spacing 1 m InputError window=0.3" in lines[4], lines
    assert any(ln.startswith("spacing 1 m, 5 m windows ok") for ln in lines)
    for dx in (1e-06, 2.5e-05, 0.001, 0.063):
        assert any(ln.startswith(f"survey dx={dx} ok") for ln in lines), lines
    for q, sn2 in ((1.0, 0.0), (0.0, 0.0), (1e30, 1e-300), (1e-300, 1e30)):
        assert any(ln.startswith(f"weights q={q} sn2={sn2} ok") for ln in lines), lines


def test_resolution_and_noise_floor_of_quantised_data():
    from jointride.profiles.faults import resolution

    y = np.array([0.0, 0.001, 0.001, 0.003, np.nan, 0.002])
    assert resolution(y) == pytest.approx(0.001)
    assert resolution(np.zeros(10)) == 0.0
    # a noise-free random walk on a 0.1 mm grid: the white-noise level is at least the
    # quantisation noise step^2 / 12 (uniform rounding error)
    rng = np.random.default_rng(6)
    y = np.round(np.cumsum(rng.normal(0.0, 3e-4, 20_000)) / 1e-4) * 1e-4
    assert noise_model(y, 0.025)[1] >= (1e-4) ** 2 / 12 * (1 - 1e-9)


# ---------------------------------------------------------------- jointed or not


@pytest.mark.parametrize("iri, seed", [(2.8, 41), (3.4, 42), (4.0, 43)])
def test_no_joints_on_heavy_tailed_joint_free_profiles(iri, seed):
    # Target: at most 1 false joint per km on heavy-tailed roughness (random walk with
    # Student-t increments, df 3) with potholes, patches, cracks and spikes, up to IRI 4 m/km.
    # Before the jointed-or-not verdict these gave 41-95 "joints" per 1.35 km.
    from jointride.profiles.synthetic import synthetic_unjointed_profile

    dx = 0.025
    p = synthetic_unjointed_profile(1000.0, dx, target_iri=iri, rng=seed)
    s = fault_survey(p.elevation, dx)
    assert s.count <= 1  # per km
    assert not s.jointed and s.evidence is not None
    assert s.evidence.reason.startswith("no joints found")
    d = s.to_dict()
    assert d["jointed"] is False and d["evidence"]["n_candidates"] == s.evidence.n_candidates
    # heavy tails: the detector's 99.9th percentile is far above a Gaussian's 3.29
    assert d["evidence"]["z_step_p999_sigma"] > 5.0


def test_no_joints_with_given_slab_length_on_joint_free_profile():
    from jointride.profiles.synthetic import synthetic_unjointed_profile

    p = synthetic_unjointed_profile(1000.0, 0.025, target_iri=3.0, rng=44)
    s = fault_survey(p.elevation, 0.025, slab_length=4.5)
    assert s.count <= 1 and not s.jointed
    assert s.evidence.slab_length_given and s.evidence.slab_length == 4.5


def test_jointed_verdict_and_recall_on_heavy_tailed_roughness_with_events():
    # IRI 1 m/km of Student-t roughness with events on top: jointed, recall >= 90 % of faults
    # >= 1 mm (one seeded 300-joint run gives ~96 %), isolated events rejected off the grid.
    from jointride.profiles.synthetic import DEFAULT_EVENT_RATES

    dx = 0.025
    syn = synthetic_jointed_profile(200 * 4.5, dx, target_iri=1.0, roughness="student_t",
                                    event_rates=DEFAULT_EVENT_RATES, rng=45)
    s = fault_survey(syn.elevation, dx)
    assert s.jointed and s.slab_length == pytest.approx(4.5, abs=0.05)
    pairs = _match(syn.joints, s.joints)
    hit = np.zeros(len(syn.joints), bool)
    hit[[p[0] for p in pairs]] = True
    assert hit[np.abs(syn.faults) >= 1e-3].mean() >= 0.90
    assert (s.count - len(pairs)) / len(syn.joints) <= 0.10
    assert s.evidence.periodicity_z >= 8.0


def test_slab_length_given_constrains_to_its_grid():
    # a jointed profile surveyed with the wrong slab length (7 m for 4.5 m slabs) finds few
    # or no joints: the grid of the given length is the only one tried
    dx = 0.025
    syn = synthetic_jointed_profile(100 * 4.5, dx, target_iri=1.0, rng=46)
    right = fault_survey(syn.elevation, dx, slab_length=4.5)
    wrong = fault_survey(syn.elevation, dx, slab_length=7.0)
    assert right.jointed and right.count >= 0.9 * len(syn.joints)
    assert not wrong.jointed and wrong.count == 0


def test_periodicity_statistic():
    from jointride.profiles.faults import periodicity

    pos = np.arange(50) * 4.5
    f, f0, z = periodicity(pos, 4.5, 0.2, 225.0)
    assert f == 1.0
    # Poisson gaps of rate 50/225 per m in 4.3-4.7, 8.22-8.78 and 13.15-13.85 m
    lam = 50 / 225.0
    ref = sum(np.exp(-lam * (k * 4.5 - 0.2 * np.sqrt(k))) - np.exp(-lam * (k * 4.5 + 0.2
              * np.sqrt(k))) for k in (1, 2, 3))
    assert f0 == pytest.approx(ref, rel=1e-12)
    assert z == pytest.approx((1 - ref) / np.sqrt(ref * (1 - ref) / 49), rel=1e-12)


# ---------------------------------------------------------------- transition width


def test_fault_error_with_100mm_transitions():
    # Steps spread linearly over 100 mm (anti-alias filtered profiler, rounded slab ends), IRI
    # 1 m/km, dx 25 mm, end to end (detected positions).  Targets: median <= 0.4 mm, P90 <= 1.0
    # mm; one seeded 200-joint run gives 0.31 / 0.66 mm (0.37 / 1.05 mm without the
    # transition search: it was 1-1.9 mm before it), so the margins are about 25 %.
    dx = 0.025
    syn = synthetic_jointed_profile(200 * 4.5, dx, target_iri=1.0, transition_width=0.1,
                                    rng=7)
    s = fault_survey(syn.elevation, dx)
    pairs = _match(syn.joints, s.joints)
    ti = np.array([p[0] for p in pairs])
    fi = np.array([p[1] for p in pairs])
    err = np.abs(s.faults[fi] - syn.faults[ti]) * 1e3
    err = err[np.isfinite(err)]
    assert np.median(err) <= 0.4
    assert np.percentile(err, 90) <= 1.0
    # and on a noise-free ramp the search widens the exclusion until the remaining bias is
    # below what the noise floor (SIGMA_FLOOR, 0.01 mm) lets it see: within 0.03 mm of 2 mm
    x = np.arange(2001) * 0.01
    y = -2e-3 * np.clip((x - 10.003) / 0.1 + 0.5, 0, 1)
    assert measure_faults(y, 0.01, [10.003])[0] == pytest.approx(2e-3, abs=3e-5)
    assert measure_faults(y, 0.01, [10.003], transition=0.0)[0] < 1.9e-3  # biased without


# ---------------------------------------------------------------- invariants (hypothesis)

@settings(max_examples=60, deadline=None)
@given(
    n_app=st.integers(3, 40),
    n_lea=st.integers(3, 40),
    dx=st.sampled_from([1e-6, 2.5e-5, 1e-3, 0.025, 0.3]),
    log_q=st.floats(-12, 2),
    log_sn2=st.floats(-30, -2),
    zero_q=st.booleans(),
)
def test_gls_weights_are_exact_for_two_lines(n_app, n_lea, dx, log_q, log_sn2, zero_q):
    # Whatever the noise levels and the spacing, the weights are finite and reproduce two lines
    # plus a step exactly: on each side they sum to +-1 and are orthogonal to the offsets (the
    # unbiasedness constraints X^T w = e_approach - e_leave of any linear intercept estimator).
    from jointride.profiles.faults.measure import _gls_fault_weights

    s = np.concatenate([-np.arange(1, n_app + 1)[::-1], np.arange(0, n_lea)]) * dx
    lea = s >= 0
    q = 0.0 if zero_q else 10.0**log_q
    w = _gls_fault_weights(s, lea, q, 10.0**log_sn2)
    assert np.isfinite(w).all()
    scale = np.abs(w).sum()  # round-off relative to the weights' size
    assert abs(w[~lea].sum() - 1.0) <= 1e-8 * scale
    assert abs(w[lea].sum() + 1.0) <= 1e-8 * scale
    assert abs(w[~lea] @ s[~lea]) <= 1e-8 * scale * np.abs(s).max()
    assert abs(w[lea] @ s[lea]) <= 1e-8 * scale * np.abs(s).max()


# ---------------------------------------------------------------- CLI


def test_cli_reports_the_verdict_and_assume_jointed(tmp_path):
    # a joint-free heavy-tailed profile written as CSV: the CLI says "no joints found" with the
    # evidence; --assume-jointed lists the strong candidates as before the verdict
    import json

    import pandas as pd
    from click.testing import CliRunner

    from jointride.cli.profiles import faults_command
    from jointride.profiles.synthetic import synthetic_unjointed_profile

    p = synthetic_unjointed_profile(500.0, 0.025, target_iri=3.4, rng=47)
    path = tmp_path / "asphalt.csv"
    pd.DataFrame({"distance_m": np.arange(len(p.elevation)) * 0.025,
                  "right_m": p.elevation}).to_csv(path, index=False)
    res = CliRunner().invoke(faults_command, [str(path), "--json", "--no-model"])
    assert res.exit_code == 0, res.output
    (ch,) = json.loads(res.output)["files"][0]["channels"].values()
    assert ch["n_joints"] == 0 and ch["jointed"] is False
    assert ch["joint_evidence"]["reason"].startswith("no joints found")
    text = CliRunner().invoke(faults_command, [str(path), "--no-model"]).output
    assert "no joints found" in text
    forced = CliRunner().invoke(faults_command, [str(path), "--json", "--no-model",
                                                 "--assume-jointed"])
    (ch2,) = json.loads(forced.output)["files"][0]["channels"].values()
    assert ch2["jointed"] is True and ch2["n_joints"] > 10


def test_mid_slab_cracks_in_every_slab_stay_off_the_joint_grid():
    # Mid-slab cracks at the same place in the slabs they break form a second grid with the
    # slab length, shifted by half a slab, so pairs of them are 1-3 slab lengths apart. The
    # majority rule keeps them off the joints' grid: the joints are listed, the cracks (faulted
    # 1.5 mm with a groove, in a random 30 % of the slabs) are not.
    dx = 0.025
    syn = synthetic_jointed_profile(120 * 4.5, dx, target_iri=1.0, saw_cut_jitter=0.0, rng=48)
    x = np.arange(len(syn.elevation)) * dx
    y = syn.elevation.copy()
    broken = np.random.default_rng(49).uniform(size=len(syn.joints) - 1) < 0.3
    cracks = (syn.joints[:-1] + 2.25)[broken]
    for c in cracks:
        y -= 1.5e-3 * (x > c)
        y[np.abs(x - c) < 0.004] -= 3e-3
    s = fault_survey(y, dx)
    assert s.jointed
    is_crack = np.array([o == "crack" for o in s.origins])
    joints = s.joints[~is_crack]
    near_crack = np.min(np.abs(joints[:, None] - cracks[None, :]), axis=1) < 0.5
    assert near_crack.sum() <= 2  # chance: a weak joint window next to nothing else
    # the cracks themselves are measured and flagged (AASHTO R 36: "a transverse joint or
    # crack"): nearly every 1.5 mm crack, with its fault
    listed = _match(cracks, s.joints[is_crack])
    assert len(listed) >= 0.9 * len(cracks)
    fc = s.faults[is_crack][[b for _, b in listed]]
    assert np.median(np.abs(fc - 1.5e-3)) < 0.3e-3
    assert all(s.flags[i] == "crack" for i in np.flatnonzero(is_crack)
               if np.isfinite(s.faults[i]))
    pairs = _match(syn.joints, joints)
    hit = np.zeros(len(syn.joints), bool)
    hit[[p[0] for p in pairs]] = True
    assert hit[np.abs(syn.faults) >= 1e-3].mean() >= 0.93


def test_survey_summary_carries_units_start_offset_and_cfr_bands():
    """FaultSurvey.summary: positions along the profile, faults in mm, 23 CFR 490 counts."""
    from jointride.profiles.faults import FAULT_THRESHOLDS_MM

    dx = 0.025
    _, y, joints = _step_profile(dx=dx, fault=3e-3)  # every joint faulted 3.0 mm
    survey = fault_survey(y, dx)
    rec = survey.summary(start=100.0, channel="LWP")
    assert rec["channel"] == "LWP" and rec["n_joints"] == len(joints)
    # start offset added exactly; faults 3 mm to the measurement's 1e-9 m (exact steps)
    np.testing.assert_allclose([j["position_m"] for j in rec["joints"]],
                               np.asarray(survey.joints) + 100.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose([j["fault_mm"] for j in rec["joints"]], 3.0, atol=1e-6)
    # bands 2.54, 3.81, 6.35 mm (0.10 in, 0.15 in, 1/4 in): every 3 mm fault is over the
    # first band only, counted independently here
    assert FAULT_THRESHOLDS_MM == (2.54, 3.81, 6.35)
    assert rec["n_faults_over_2.54mm"] == len(joints)
    assert rec["n_faults_over_3.81mm"] == rec["n_faults_over_6.35mm"] == 0
    assert rec["mean_abs_fault_mm"] == pytest.approx(3.0, abs=1e-6)


def _jointed_channel(n, dx, joints, rng):
    """One wheel path in O(n): the leave slab lower by its fault (3 +- 1 mm) at each joint,
    ISO 8608 class A roughness, 0.05 mm white noise."""
    from jointride.model.roughness import ISO_CLASSES, random_profile
    from jointride.profiles.survey import remove_steps

    faults = np.clip(rng.normal(0.003, 0.001, len(joints)), 0.0, None)
    y = -remove_steps(np.zeros(n), dx, joints, faults)
    y += random_profile(n, dx, ISO_CLASSES["A"], band=(0.01, 0.5 / dx), rng=rng)
    y += rng.normal(0.0, 5e-5, n)
    return y, faults


def test_long_profile_detection_memory_within_five_times_the_data():
    """16 km of two wheel paths at 25 mm, joints detected (slab length not given): the
    detector and the measurement stay within 5x the two-channel data (issue 6's bound;
    the detector used to peak at 7.5x) and find the joints."""
    import tracemalloc

    dx, length = 0.025, 16_000.0
    n = int(round(length / dx)) + 1
    rng = np.random.default_rng(16)
    joints = np.arange(2.0, (n - 1) * dx - 2.0, 4.5) + rng.uniform(-0.02, 0.02)
    chans = [_jointed_channel(n, dx, joints, rng) for _ in range(2)]
    data = 2 * n * 8  # a float64 two-channel profile [bytes]
    fault_survey(chans[0][0][:4000].copy(), dx)  # imports and caches are not the profile's
    tracemalloc.start()
    surveys = [fault_survey(y, dx) for y, _ in chans]
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 5 * data  # measured 3.3x (15.5x before the detector was made linear)
    for sv, (_, faults) in zip(surveys, chans, strict=True):
        assert sv.jointed and sv.slab_length == pytest.approx(4.5, abs=0.01)
        # nearest found joint to each true one and nearest true joint to each found one
        i = np.clip(np.searchsorted(sv.joints, joints), 1, len(sv.joints) - 1)
        near = np.where(np.abs(sv.joints[i] - joints) < np.abs(sv.joints[i - 1] - joints),
                        i, i - 1)
        hit = np.abs(sv.joints[near] - joints) <= 0.10  # validate_faults.py's match
        k = np.clip(np.searchsorted(joints, sv.joints), 1, len(joints) - 1)
        false = np.minimum(np.abs(joints[k] - sv.joints), np.abs(joints[k - 1] - sv.joints))
        # the step detector's robust SD on this roughness is 0.40 mm (sigma_step), so a 2 mm
        # step stands 5 SDs out, at the strong threshold: every one is found (weaker ones
        # partly, measured 97 % at 1.5-2 mm); false joints measured 1 and 6 of 3,555
        assert hit[faults >= 2e-3].all()
        assert hit.mean() > 0.95
        assert np.count_nonzero(false > 0.10) <= 0.005 * len(joints)
        # faults: the GLS fit's error on 0.05 mm noise and class A roughness (the joints-given
        # test in tests/profiles/test_survey.py measures a median of 0.35 mm on 10 km, here
        # 0.32 mm); 0.5 mm bounds it
        err = np.abs(sv.faults[near[hit]] - faults[hit])
        assert np.median(err[np.isfinite(err)]) < 5e-4


# ---------------------------------------------------------------- linear-cost paths


@pytest.mark.parametrize("seed", range(6))
def test_pulse_autocorrelation_equals_the_dense_train(seed):
    """The slab-length autocorrelation summed from pulse pairs equals the dense definition:
    the weighted pulse train on its 10 mm grid, ``gaussian_filter1d`` (mode reflect), then
    ``sum_t T[t] T[t + lag]`` directly; pulses near both ends exercise the reflections."""
    from scipy.ndimage import gaussian_filter1d

    from jointride.profiles.faults.layout import _pulse_autocorrelation

    rng = np.random.default_rng(seed)
    n = int(rng.integers(800, 4000))
    idx = np.concatenate([rng.integers(0, n, int(rng.integers(5, 60))), [0, 3, n - 1, n - 20]])
    if seed % 2:
        idx = np.concatenate([idx, idx[:4]])  # coincident pulses add on the grid
    wts = rng.uniform(0.2, 3.0, idx.size)
    sd = 15.0
    train = np.zeros(n)
    np.add.at(train, idx, wts)
    t = gaussian_filter1d(train, sd)
    lag_lo, lag_hi = 200, min(3600, n - 1)
    dense = np.array([t[lag:] @ t[: n - lag] for lag in range(lag_lo, lag_hi + 1)])
    got = _pulse_autocorrelation(idx, wts, n, sd, lag_lo, lag_hi)
    # sums of at most n products of non-negative terms, in two orders: round-off ~n eps of
    # the largest value
    np.testing.assert_allclose(got, dense, rtol=0, atol=n * 1e-15 * dense.max())


def test_measure_vectorised_equals_each_joints_own_fit():
    """Faults of many joints measured together (on samples, midway, and at arbitrary
    positions; near NaNs and the ends) equal the per-joint definition: the GLS weights of
    each joint's own offsets (side_masks, _gls_fault_weights, a banded Cholesky solve)
    applied to its samples, without the transition search."""
    from jointride.profiles.faults import side_masks
    from jointride.profiles.faults.measure import _gls_fault_weights

    dx = 0.025
    rng = np.random.default_rng(5)
    syn = synthetic_jointed_profile(120.0, dx, target_iri=1.5, rng=5)
    y = syn.elevation.copy()
    y[1500:1503] = np.nan
    xj = np.concatenate([np.round(syn.joints / dx) * dx, (np.round(syn.joints / dx) + 0.5) * dx,
                         rng.uniform(0.0, len(y) * dx, 40), [0.1, 1500.5 * dx]])
    got, flags = measure_faults(y, dx, xj, transition=0.0, return_flags=True)
    q, sn2 = noise_model(y, dx)
    x = np.arange(len(y)) * dx
    assert flags[-2:] == ["window_off_profile", "nan_in_window"]
    assert flags.count("ok") >= len(xj) - 6
    for j, p in enumerate(xj):
        if flags[j] != "ok":
            assert np.isnan(got[j])
            continue
        app, lea = side_masks(x - p, 0.02, 0.30)
        use = app | lea
        w = _gls_fault_weights(x[use] - p, lea[use], q, sn2)
        # the same weights from a row-wise tridiagonal solve instead of the banded Cholesky:
        # the faults are a few mm, the weights O(1) and the systems' condition numbers below
        # 1e4, so round-off stays far below 1e-12 m
        assert got[j] == pytest.approx(float(w @ y[use]), abs=1e-12)


def test_local_maxima_and_percentiles_paths_keep_find_joints_results():
    """find_joints on a profile with dropouts gives the joints and the evidence whose
    percentiles are those of |z_step| from detection_signals computed separately."""
    from jointride.profiles.faults import detection_signals, find_joints

    syn = synthetic_jointed_profile(200.0, 0.025, target_iri=1.2, rng=11)
    y = syn.elevation.copy()
    y[2000:2040] = np.nan
    sig = detection_signals(y, 0.025)
    az = np.abs(sig.z_step[np.isfinite(sig.z_step)])
    det = find_joints(y, 0.025)
    assert det.evidence.z_step_p99 == np.percentile(az, 99)
    assert det.evidence.z_step_p999 == np.percentile(az, 99.9)
    assert det.noise == sig.noise == noise_model(y, 0.025)


def test_row_wise_side_weights_and_variance_equal_the_dense_gls():
    """The row-wise tridiagonal weights and variances of the measurement against the dense
    definitions: C = q min(t_i, t_j) + sn2 I, the GLS intercept e0 (X' C^-1 X)^-1 X' C^-1
    with X = [1, t], and w' C w."""
    from jointride.profiles.faults.measure import _side_variance_rows, _side_weights_rows

    rng = np.random.default_rng(9)
    for q, sn2 in ((0.0, 1.0), (2e-7, 1e-9), (1e-5, 1e-10)):
        t = np.sort(rng.uniform(0.02, 0.30, (6, 12)), axis=1)
        got = _side_weights_rows(t, q, sn2)
        w_rand = rng.normal(size=t.shape)
        perm = rng.permutation(t.shape[1])  # the variance sorts each row itself
        var = _side_variance_rows(t[:, perm], w_rand[:, perm], q, sn2)
        for r in range(t.shape[0]):
            c = q * np.minimum.outer(t[r], t[r]) + sn2 * np.eye(t.shape[1])
            x = np.column_stack([np.ones(t.shape[1]), t[r]])
            ci_x = np.linalg.solve(c, x)
            want = np.linalg.solve(x.T @ ci_x, ci_x.T)[0]
            # the dense solves lose cond(C) * eps, up to 1e-16 * 1e5 here; 1e-9 of the
            # weights' scale leaves room for that and fails for any wrong coefficient
            np.testing.assert_allclose(got[r], want, rtol=0, atol=1e-9 * np.abs(want).max())
            assert var[r] == pytest.approx(w_rand[r] @ c @ w_rand[r], rel=1e-10)
