"""The two-wheel-path layout simulator (:func:`synthetic_layout_profile`): ground truth checks.

Every expected value is computed independently of the simulator: the pattern and
the skew offset from their definitions, the end-to-end drop of rigid slabs as the
sum of the faults (closed form), IRI by :func:`jointride.standards.e1926.iri` on the
elevation itself.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.errors import InputError
from jointride.profiles.synthetic import (
    LAYOUT_EDGE,
    synthetic_layout_profile,
)
from jointride.standards.e1926 import iri

FT = 0.3048
PATTERN_12_13_19_18 = tuple(v * FT for v in (12, 13, 19, 18))
#: Joints only: rigid slabs, no roughness, curl, grooves (a groove of any width cuts the higher
#: slab end down to the lower) or noise.
BARE = dict(target_iri=0.0, curl=0.0, dip_depth=(0.0, 0.0), joint_width=(0.0, 0.0), noise=0.0)


def _cycles(gaps: np.ndarray, pattern: tuple[float, ...]) -> bool:
    """True when ``gaps`` is ``pattern`` repeated from some phase (to 1e-9 m)."""
    p = np.asarray(pattern)
    for phase in range(len(p)):
        want = p[(phase + np.arange(len(gaps))) % len(p)]
        if np.allclose(gaps, want, rtol=0, atol=1e-9):
            return True
    return False


def test_gaps_cycle_through_the_pattern():
    s = synthetic_layout_profile(400.0, 0.025, pattern=PATTERN_12_13_19_18, rng=3, **BARE)
    gaps = np.diff(s.nominal)
    assert len(gaps) > 80
    assert _cycles(gaps, PATTERN_12_13_19_18)
    # without jitter or skew the left wheel path's joints are the nominal stations
    assert np.allclose(s.joints[0], s.nominal, rtol=0, atol=1e-12)
    assert set(s.kinds[0]) == {"joint"}


@settings(max_examples=15, deadline=None)
@given(pattern=st.lists(st.floats(2.0, 8.0), min_size=1, max_size=5),
       seed=st.integers(0, 2**31))
def test_any_pattern_cycles_from_a_random_phase(pattern, seed):
    s = synthetic_layout_profile(150.0, 0.05, pattern=pattern, rng=seed, **BARE)
    assert _cycles(np.diff(s.nominal), tuple(pattern))
    # every joint within the profile and the edge margin
    for xj in s.joints:
        assert xj.min() >= LAYOUT_EDGE and xj.max() <= 150.0 - LAYOUT_EDGE
        assert np.all(np.diff(xj) > 0)


def test_phase_is_random():
    starts = {round(float(synthetic_layout_profile(60.0, 0.05, pattern=PATTERN_12_13_19_18,
                                                   rng=k, **BARE).nominal[0]), 3)
              for k in range(8)}
    assert len(starts) == 8


def test_jitter_is_bounded_and_used():
    jit = 0.3
    s = synthetic_layout_profile(1600.0, 0.025, pattern=(15 * FT,), jitter=jit, rng=5, **BARE)
    j = s.kinds[0] == "joint"
    dev = s.joints[0][j] - s.nominal[s.layout["nominal_index"][0][j]]
    assert np.all(np.abs(dev) <= jit)
    # uniform on (-0.3, 0.3): with ~350 cuts the extremes come within 0.02 m of the bounds
    assert dev.max() > jit - 0.02 and dev.min() < -jit + 0.02
    # no accumulation: the nominal stations stay exactly on the 15 ft grid
    assert np.allclose(np.diff(s.nominal), 15 * FT, rtol=0, atol=1e-9)


def test_skew_offset_between_wheel_paths_is_exact():
    s = synthetic_layout_profile(300.0, 0.01, pattern=PATTERN_12_13_19_18, jitter=0.2,
                                 skew=1 / 6, track_width=1.8, crack_rate=0.5, rng=7, **BARE)
    assert s.layout["skew_offset_m"] == pytest.approx(0.3, abs=1e-12)
    left, right = ({(int(i), str(k)): x for i, k, x in
                    zip(s.layout["nominal_index"][c], s.kinds[c], s.joints[c], strict=True)}
                   for c in (0, 1))
    common = sorted(set(left) & set(right))
    assert len(common) > 70
    assert any(k == "crack" for _, k in common)
    offs = np.array([right[key] - left[key] for key in common])
    assert np.allclose(offs, 0.3, rtol=0, atol=1e-9)


def test_negative_skew_puts_the_right_path_first():
    s = synthetic_layout_profile(100.0, 0.01, skew=-0.1, track_width=2.0, rng=2, **BARE)
    n = min(len(s.joints[0]), len(s.joints[1]))
    i0 = s.layout["nominal_index"][0]
    i1 = s.layout["nominal_index"][1]
    both = np.intersect1d(i0, i1)
    d = s.joints[1][np.isin(i1, both)] - s.joints[0][np.isin(i0, both)]
    assert n > 15 and np.allclose(d, -0.2, rtol=0, atol=1e-9)


@pytest.mark.parametrize("tw", [0.0, 0.1])
def test_sum_of_faults_is_the_drop_across_the_profile(tw):
    # rigid slabs, each lower by its fault: y(start) - y(end) = sum of faults (closed form);
    # a transition only spreads each step, within the 0.5 m edge margin
    s = synthetic_layout_profile(500.0, 0.025, pattern=PATTERN_12_13_19_18, jitter=0.3,
                                 skew=1 / 6, negative_fraction=0.3, crack_rate=0.6,
                                 transition_width=tw, rng=11, **BARE)
    for k in (0, 1):
        y = s.elevation[k]
        assert y[0] == 0.0
        assert y[0] - y[-1] == pytest.approx(float(np.sum(s.faults[k])), abs=1e-12)
        assert (s.kinds[k] == "crack").sum() > 20


def test_each_step_is_its_fault():
    # abrupt steps sampled at 10 mm: the samples either side of a joint differ by its fault
    s = synthetic_layout_profile(200.0, 0.01, pattern=(4.5, 5.5), jitter=0.2, crack_rate=0.5,
                                 rng=4, **BARE)
    y = s.elevation[0]
    i = np.searchsorted(np.arange(len(y)) * 0.01, s.joints[0])  # first sample at/after each
    assert np.allclose(y[i - 1] - y[i], s.faults[0], rtol=0, atol=1e-12)


def test_transition_is_the_moving_average_of_the_step():
    # independent form: y = -sum_j f_j clip((x - x_j) / w + 1/2, 0, 1)
    w = 0.1
    s = synthetic_layout_profile(60.0, 0.01, transition_width=w, crack_rate=0.5, rng=9, **BARE)
    x = np.arange(s.elevation.shape[1]) * 0.01
    for k in (0, 1):
        want = -(s.faults[k][:, None]
                 * np.clip((x[None, :] - s.joints[k][:, None]) / w + 0.5, 0, 1)).sum(axis=0)
        assert np.allclose(s.elevation[k], want, rtol=0, atol=1e-12)


def test_fault_model():
    s = synthetic_layout_profile(5000.0, 0.05, pattern=(4.5,), fault_mean=0.002, fault_sd=1e-4,
                                 negative_fraction=0.2, path_fault_sd=2e-4, rng=13, **BARE)
    i0, i1 = s.layout["nominal_index"]
    both = np.intersect1d(i0, i1)
    f0 = s.faults[0][np.isin(i0, both)]
    f1 = s.faults[1][np.isin(i1, both)]
    n = len(both)
    assert n > 1000
    # sign flipped with probability 0.2: binomial sd sqrt(0.2 * 0.8 / n) < 0.013, 3 sd
    assert np.mean((f0 + f1) / 2 < 0) == pytest.approx(0.2, abs=0.04)
    # |common| ~ N(2, 0.1) mm (the flip keeps it), per-path N(0, 0.2) mm on top:
    # mean of |average of the two paths| within 3 sd (0.16 mm / sqrt(n)) of 2 mm
    assert np.mean(np.abs((f0 + f1) / 2)) == pytest.approx(0.002, abs=2e-5)
    # the paths' difference has sd sqrt(2) * 0.2 mm; its sample sd within 10 % (n > 1000)
    assert np.std(f1 - f0) == pytest.approx(np.sqrt(2) * 2e-4, rel=0.1)


def test_cracks_mid_slab_and_faulted_in_range():
    s = synthetic_layout_profile(1000.0, 0.025, pattern=(12.19,), crack_rate=1.0,
                                 crack_fault=(0.0005, 0.003), path_fault_sd=0.0, jitter=0.1,
                                 rng=17, **BARE)
    xj, f, kind = s.joints[0], s.faults[0], s.kinds[0]
    cracks = np.nonzero(kind == "crack")[0]
    joints = np.nonzero(kind == "joint")[0]
    # crack_rate 1: one crack on every slab between two joints
    inner = cracks[(cracks > joints[0]) & (cracks < joints[-1])]
    assert len(inner) == len(joints) - 1
    for c in inner:
        a = xj[joints[joints < c][-1]]
        b = xj[joints[joints > c][0]]
        assert 0.2 <= (xj[c] - a) / (b - a) <= 0.8
    mag = np.abs(f[cracks])
    assert mag.min() >= 0.0005 and mag.max() <= 0.003
    assert (f[cracks] < 0).any() and (f[cracks] > 0).any()


def test_no_cracks_by_default():
    s = synthetic_layout_profile(300.0, 0.025, rng=1, **BARE)
    assert all(set(k) == {"joint"} for k in s.kinds)


def test_curl_is_zero_at_slab_ends_and_bounded():
    c = 0.001
    s = synthetic_layout_profile(300.0, 0.01, pattern=(4.5,), curl=c, fault_mean=0.0, fault_sd=0.0,
                                 path_fault_sd=0.0, target_iri=0.0, dip_depth=(0.0, 0.0),
                                 noise=0.0, rng=21)
    y = s.elevation[0]
    x = np.arange(len(y)) * 0.01
    assert np.abs(y).max() <= c
    # within one sample of a joint the parabola A((2u - 1)^2 - 1) is at most 4 A dx / L
    near = np.abs(x[:, None] - s.joints[0][None, :]).min(axis=1) <= 0.01
    assert np.abs(y[near]).max() <= 4 * c * 0.01 / 4.5 + 1e-15
    # the same slab curls alike in both wheel paths (no skew here)
    assert np.allclose(s.elevation[0], s.elevation[1], rtol=0, atol=1e-15)
    assert np.abs(y).max() > 0.8 * c


@pytest.mark.parametrize("kind", ["iso8608", "student_t"])
@pytest.mark.parametrize("target", [1.0, 2.5])
def test_each_wheel_path_roughness_has_the_target_iri(kind, target):
    s = synthetic_layout_profile(800.0, 0.025, fault_mean=0.0, fault_sd=0.0, path_fault_sd=0.0,
                                 dip_depth=(0.0, 0.0), noise=0.0, roughness=kind,
                                 target_iri=target, rng=23)
    for k in (0, 1):
        assert iri(s.elevation[k], 0.025) == pytest.approx(target, rel=1e-9)
        assert s.roughness_iri[k] == pytest.approx(target, rel=1e-9)
    # independent per wheel path: the elevations' correlation is small
    assert abs(np.corrcoef(np.diff(s.elevation[0]), np.diff(s.elevation[1]))[0, 1]) < 0.1


def test_sections_are_respected():
    approach = (6.0,)
    secs = [(100.0, (4.5,)), (150.0, PATTERN_12_13_19_18), (100.0, approach)]
    s = synthetic_layout_profile(350.0, 0.025, sections=secs, rng=29, **BARE)
    got = s.layout["sections"]
    assert [(a, b) for a, b, _ in got] == [(0.0, 100.0), (100.0, 250.0), (250.0, 350.0)]
    owner = s.layout["section_of_nominal"]
    assert set(owner) == {0, 1, 2}
    for k, (a, b, pat) in enumerate(got):
        inside = s.nominal[owner == k]
        # the stations of a section lie in it (the first section also starts the profile)
        assert inside.max() < b and (k == 0 or inside.min() >= a)
        # the slab starting at each of its stations follows its pattern
        idx = np.nonzero(owner == k)[0]
        idx = idx[idx < len(s.nominal) - 1]
        assert _cycles(s.nominal[idx + 1] - s.nominal[idx], pat)
        # a section starts at the first station past its start: less than one slab later
        if k > 0:
            assert inside.min() - a < max(got[k - 1][2])


def test_sections_longer_than_the_profile_are_cut():
    s = synthetic_layout_profile(150.0, 0.05, sections=[(100.0, (4.5,)), (100.0, (6.0,))],
                                 rng=1, **BARE)
    assert s.layout["sections"][-1][:2] == (100.0, 150.0)


def test_seeded_and_shaped():
    a = synthetic_layout_profile(200.0, 0.025, jitter=0.1, skew=0.1, crack_rate=0.3, curl=0.001,
                                 event_rates={"pothole": 5.0}, rng=31)
    b = synthetic_layout_profile(200.0, 0.025, jitter=0.1, skew=0.1, crack_rate=0.3, curl=0.001,
                                 event_rates={"pothole": 5.0}, rng=31)
    assert a.elevation.shape == (2, 8001)
    assert a.channels == ("left", "right")
    assert np.array_equal(a.elevation, b.elevation)
    for k in (0, 1):
        assert len(a.joints[k]) == len(a.faults[k]) == len(a.kinds[k])
    assert a.path("right")["joints_m"] is a.joints[1]
    with pytest.raises(InputError, match="channel"):
        a.path("centre")


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"length": 0.0}, "length"),
        ({"spacing": -0.01}, "spacing"),
        ({"pattern": ()}, "pattern"),
        ({"pattern": (4.5, -1.0)}, "pattern"),
        ({"pattern": "x"}, "pattern"),
        ({"sections": []}, "sections"),
        ({"sections": [(100.0, (4.5,)), (-5.0, (4.5,))]}, "sections[1] length"),
        ({"sections": [(200.0, ())]}, "sections[0] pattern"),
        ({"sections": [(10.0, (4.5,))]}, "sections"),
        ({"sections": [5.0]}, "sections[0]"),
        ({"jitter": -0.1}, "jitter"),
        ({"jitter": 2.5}, "jitter"),
        ({"skew": float("nan")}, "skew"),
        ({"track_width": 0.0}, "track_width"),
        ({"curl": -0.001}, "curl"),
        ({"fault_mean": float("inf")}, "fault_mean"),
        ({"fault_sd": -1.0}, "fault_sd"),
        ({"negative_fraction": 1.5}, "negative_fraction"),
        ({"path_fault_sd": "a"}, "path_fault_sd"),
        ({"crack_rate": 2.0}, "crack_rate"),
        ({"crack_fault": (0.003, 0.001)}, "crack_fault"),
        ({"crack_fault": 0.001}, "crack_fault"),
        ({"crack_dip_depth": (-1.0, 0.0)}, "crack_dip_depth"),
        ({"joint_width": (0.01,)}, "joint_width"),
        ({"dip_depth": (0.0, float("nan"))}, "dip_depth"),
        ({"transition_width": -0.05}, "transition_width"),
        ({"target_iri": -1.0}, "target_iri"),
        ({"roughness": "gaussian"}, "roughness"),
        ({"df": 0.0}, "df"),
        ({"noise": -1e-4}, "noise"),
    ],
)
def test_bad_inputs_name_the_field(kwargs, field):
    args = {"length": 100.0, "spacing": 0.025, "pattern": (4.5,)}
    args.update(kwargs)
    length, spacing = args.pop("length"), args.pop("spacing")
    with pytest.raises(InputError) as err:
        synthetic_layout_profile(length, spacing, rng=0, **args)
    assert str(err.value).startswith(field), str(err.value)


def test_grooves_below_the_lower_slab_end():
    # a 20 mm groove seen by 10 mm point samples: 1-2 samples at the lower slab end minus 3 mm
    s = synthetic_layout_profile(100.0, 0.01, target_iri=0.0, curl=0.0, noise=0.0,
                                 joint_width=(0.02, 0.02), dip_depth=(0.003, 0.003), rng=3)
    y = s.elevation[0]
    x = np.arange(len(y)) * 0.01
    level = -np.concatenate([[0.0], np.cumsum(s.faults[0])])
    for j, xj in enumerate(s.joints[0]):
        near = np.abs(x - xj) < 0.01
        assert near.sum() in (1, 2)
        assert np.allclose(y[near], min(level[j], level[j + 1]) - 0.003, rtol=0, atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(pattern=st.lists(st.floats(3.0, 13.0), min_size=1, max_size=4),
       jitter=st.floats(0.0, 1.0), skew=st.floats(-0.5, 0.5), crack_rate=st.floats(0.0, 1.0),
       tw=st.sampled_from([0.0, 0.05, 0.1]), seed=st.integers(0, 2**31))
def test_layout_invariants(pattern, jitter, skew, crack_rate, tw, seed):
    # any layout: the drop end to end is the sum of the faults (rigid slabs), the cuts stay
    # within the jitter of the nominal grid, the right path is offset by skew x track exactly
    s = synthetic_layout_profile(120.0, 0.05, pattern=pattern, jitter=jitter * min(pattern) / 2.01,
                                 skew=skew, crack_rate=crack_rate, transition_width=tw,
                                 rng=seed, **BARE)
    jit = s.layout["jitter_m"]
    for k in (0, 1):
        y = s.elevation[k]
        assert y[0] - y[-1] == pytest.approx(float(np.sum(s.faults[k])), abs=1e-12)
        j = s.kinds[k] == "joint"
        shift = s.layout["skew_offset_m"] if k == 1 else 0.0
        dev = s.joints[k][j] - shift - s.nominal[s.layout["nominal_index"][k][j]]
        assert np.all(np.abs(dev) <= jit + 1e-12)
    assert s.layout["skew_offset_m"] == pytest.approx(skew * 1.8, abs=1e-15)
