"""Grinding simulation (jointride.profiles.grinding): closed forms, targets, invariants."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.errors import InputError
from jointride.profiles import grinding as gr
from jointride.profiles import segments as ride
from jointride.profiles.faults import fault_survey
from jointride.profiles.synthetic import synthetic_jointed_profile, synthetic_unjointed_profile
from jointride.standards import e1926

DX = 0.025


@pytest.fixture(scope="module")
def bumpy():
    """400 m of moderate roughness with four short bumps (5-9 mm) that grinding can take off."""
    base = synthetic_unjointed_profile(400.0, DX, target_iri=1.0, rates={}, noise=0.0, rng=4)
    y = base.elevation.copy()
    x = np.arange(len(y)) * DX
    for c, h in ((60.0, 0.006), (150.0, 0.009), (250.0, 0.005), (330.0, 0.008)):
        y += h * np.exp(-(((x - c) / 0.5) ** 2))
    return y


def excess(y, target, seg=100.0):
    """Sum of segment IRI above target (recomputed from scratch). [m/km]"""
    s = ride.segment_iri(y, DX, seg)
    return float(np.sum(np.maximum(0.0, s.iri - target)))


# --------------------------------------------------------------------------- surface model


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), d1=st.floats(0, 0.01), extra=st.floats(0, 0.01),
       head=st.floats(0.2, 5.0))
def test_grinding_never_raises_and_deeper_removes_more(seed, d1, extra, head):
    y = np.cumsum(np.random.default_rng(seed).normal(0, 1e-3, 400))
    g1 = gr.ground_profile(y, DX, d1, head)
    g2 = gr.ground_profile(y, DX, d1 + extra, head)
    assert np.all(g1 <= y)
    assert np.all(g2 <= g1)
    assert np.all(y - g1 <= d1 + 1e-15)  # never deeper than the limit (round-off only)


def test_grade_is_not_ground():
    # on a constant grade the chord midpoint is the profile itself: nothing to remove
    y = 0.02 * np.arange(2000) * DX
    assert np.max(np.abs(gr.ground_profile(y, DX, 0.01, 3.0) - y)) < 1e-15


def test_short_bump_removed_dip_kept():
    # a bump narrower than half the head on a flat road: both supports on the flat,
    # so with enough depth the bump is cut to the flat exactly; a dip is never filled
    y = np.zeros(1000)
    y[400:410] = 0.004
    y[600:610] = -0.004
    g = gr.ground_profile(y, DX, 0.01, 2.0)
    assert np.all(g[400:410] == 0.0)
    assert np.array_equal(g[600:610], y[600:610])
    g_lim = gr.ground_profile(y, DX, 0.001, 2.0)  # depth limit 1 mm: 3 mm of bump left
    assert np.allclose(g_lim[400:410], 0.003, atol=1e-15)


# --------------------------------------------------------------------------- planning


def test_segment_target_met_when_recomputed(bumpy):
    target = 1.1
    assert excess(bumpy, target) > 0  # the test means something: the road fails first
    r = gr.grind(bumpy, DX, target_iri=target, segment_length=100.0)
    assert r.met
    seg = ride.segment_iri(r.ground, DX, 100.0)  # from scratch, not the planner's numbers
    assert np.all(seg.iri <= target)
    assert r.iri_after == pytest.approx(e1926.iri(r.ground, DX), rel=1e-12)
    assert r.iri_after < r.iri_before
    assert np.all(r.ground <= r.elevation)
    assert np.max(r.removal) <= r.max_depth + 1e-15
    # bookkeeping: zone areas add up to the integral of the removal
    assert sum(z.area for z in r.zones) == pytest.approx(r.removed_area, rel=1e-12)
    d = r.to_dict()
    assert d["area_m2_per_km"] == pytest.approx(r.removed_area / 0.4, rel=1e-12)
    assert d["units"]["max_depth_mm"] == "mm"


def test_localized_roughness_target_met_when_recomputed(bumpy):
    thr = 2.5
    before = ride.localized_roughness(ride.continuous_iri(bumpy, DX), thr)
    assert len(before) > 0
    r = gr.grind(bumpy, DX, threshold=thr)
    after = ride.localized_roughness(ride.continuous_iri(r.ground, DX), thr)
    assert r.met and len(after) == 0
    # only the rough spots are ground: much less than the whole length
    assert r.ground_length < 0.25 * r.length


def test_less_depth_never_better(bumpy):
    target = 0.8
    res = [gr.grind(bumpy, DX, target_iri=target, segment_length=100.0, max_depth=d)
           for d in (0.0005, 0.001, 0.002, 0.004, 0.00635)]
    ex = [excess(r.ground, target) for r in res]
    assert all(b <= a + 1e-12 for a, b in zip(ex, ex[1:], strict=False)), ex
    assert ex[0] > 0  # 0.5 mm cannot reach the target: the comparison is not trivial


def test_already_smooth_untouched(bumpy):
    r = gr.grind(bumpy, DX, target_iri=10.0, segment_length=100.0)
    assert r.met and r.zones == [] and np.array_equal(r.ground, r.elevation)
    assert r.iterations == 0


def test_unreachable_target_reported():
    y = synthetic_unjointed_profile(200.0, DX, target_iri=3.0, rates={}, noise=0.0,
                                    rng=2).elevation
    r = gr.grind(y, DX, target_iri=0.3, segment_length=100.0, max_depth=0.0005)
    assert not r.met and r.unmet
    assert all(u["iri_m_per_km"] > 0.3 for u in r.unmet)


def test_bad_input_named(bumpy):
    with pytest.raises(InputError, match="exactly one"):
        gr.grind(bumpy, DX)
    with pytest.raises(InputError, match="exactly one"):
        gr.grind(bumpy, DX, target_iri=1.0, threshold=2.0)
    with pytest.raises(InputError, match="max_depth"):
        gr.grind(bumpy, DX, target_iri=1.0, max_depth=-0.001)
    with pytest.raises(InputError, match="head_length"):
        gr.grind(bumpy, DX, target_iri=1.0, head_length=0)
    with pytest.raises(InputError, match="depth"):
        gr.ground_profile(bumpy, DX, -1.0)
    y = bumpy.copy()
    y[5] = np.nan
    with pytest.raises(InputError, match="elevation"):
        gr.grind(y, DX, target_iri=1.0)


# --------------------------------------------------------------------------- faulted joints


def test_fault_removal_closed_form():
    # one joint at 1.0 m, fault +2 mm (approach higher), taper 0.5 m: cut 1 mm at 0.75 m
    r = gr.fault_removal(81, 0.025, [1.0], [0.002], head_length=0.5, max_depth=0.01)
    x = np.arange(81) * 0.025
    assert r[np.argmin(abs(x - 1.0))] == pytest.approx(0.002, abs=1e-15)
    assert r[np.argmin(abs(x - 0.75))] == pytest.approx(0.001, rel=1e-9)
    assert np.all(r[x > 1.0 + 1e-9] == 0) and np.all(r[x <= 0.5] == 0)
    # fault -2 mm: the leave slab is higher, the cut is after the joint; limit 1.5 mm
    r = gr.fault_removal(81, 0.025, [1.0], [-0.002], head_length=0.5, max_depth=0.0015)
    assert r[np.argmin(abs(x - 1.0))] == pytest.approx(0.0015, abs=1e-15)
    assert np.all(r[x < 1.0 - 1e-9] == 0)


def test_grinding_faulted_joints_levels_them():
    # known faults, no roughness, no grooves, no curl: after grinding with enough depth the
    # slab ends meet (within the profile's 0.01 mm noise), and IRI falls, the more the
    # longer the taper (a 1 m ramp of a 3 mm fault is itself a slope change the IRI sees)
    s = synthetic_jointed_profile(90.0, DX, slab_length=4.5, dip_depth=(0.0, 0.0), curl=0.0,
                                  gd0=0.0, noise=1e-5, rng=3)
    sv = fault_survey(s.elevation, DX, joints=s.joints)
    r = gr.grind_faults(s.elevation, DX, survey=sv, head_length=1.0, max_depth=0.02)
    assert np.all(r.ground <= r.elevation)
    r4 = gr.grind_faults(s.elevation, DX, survey=sv, head_length=4.0, max_depth=0.02)
    assert r4.iri_after < r.iri_after < r.iri_before
    for xj in s.joints:
        i = int(np.floor(xj / DX))
        if 2 <= i < len(r.ground) - 3:
            assert abs(r.ground[i - 1] - r.ground[i + 2]) < 1e-3 * 0.3  # 0.3 mm: noise+ramp
    d = r.to_dict()
    assert d["n_ground"] == int(np.sum(np.isfinite(sv.faults) & (sv.faults != 0)))
    for key in ("iri_eq17_m_per_km", "iri_direct_m_per_km", "iri_after_m_per_km"):
        assert key in d
    # residual faults when the depth limit is below the fault
    r2 = gr.grind_faults(s.elevation, DX, survey=sv, head_length=1.0, max_depth=0.0005)
    ok = np.isfinite(sv.faults)
    assert np.allclose(np.abs(r2.residual[ok]), np.maximum(0, np.abs(sv.faults[ok]) - 0.0005))
    assert r2.iri_after >= r.iri_after


def test_local_update_equals_full_recomputation(bumpy):
    # the planner updates the filter output locally by linearity; it must equal a full
    # E1926 pass over the ground profile (1e-12 of the signal: the response is cut where
    # ||ST^T|| < 1e-14, and the blocked solver sums in another order)
    from jointride.profiles.compare import suspension_rate
    from jointride.profiles.grinding import _Evaluator

    ev = _Evaluator(bumpy, DX)
    a, b = 5000, 6000
    depth = np.zeros(len(bumpy))
    depth[a:b] = 0.003
    g_new = gr.ground_profile(bumpy, DX, depth, 3.0)
    got = ev.trial(bumpy, g_new, a, b)
    ref = suspension_rate(g_new, DX)
    assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), target=st.floats(0.5, 3.0),
       depth=st.floats(0.0005, 0.01), head=st.floats(0.5, 6.0))
def test_any_plan_never_raises_and_met_means_met(seed, target, depth, head):
    y = synthetic_unjointed_profile(80.0, DX, target_iri=2.0, rates={}, noise=0.0,
                                    rng=seed).elevation
    r = gr.grind(y, DX, threshold=target, head_length=head, max_depth=depth)
    assert np.all(r.ground <= y)
    assert np.max(y - r.ground) <= depth + 1e-15
    spots = ride.localized_roughness(ride.continuous_iri(r.ground, DX), target)
    assert r.met == (len(spots) == 0)


@pytest.mark.parametrize("mode, base", [("segment", 100.0), ("continuous", 7.62)])
def test_planner_index_equals_ride_from_scratch(bumpy, mode, base):
    # the planner's locally updated segment / continuous IRI after a trial equals
    # jointride.profiles.segments on the changed profile (1e-9 m/km: local update and
    # cumulative sums in another order; IRI values are ~1 m/km)
    from jointride.profiles.grinding import _Planner

    plan = _Planner(bumpy, DX, mode, 1.0, base)
    a, b = 6000, 6800
    g_new = gr.ground_profile(bumpy[a:b], DX, 0.004, 3.0)  # any change of the slice
    change, index = plan.trial(bumpy, g_new, a)
    g = bumpy.copy()
    g[a:b] = g_new
    ref = (ride.segment_iri(g, DX, base).iri if mode == "segment"
           else ride.continuous_iri(g, DX, base).iri)
    assert index.shape == ref.shape
    assert np.max(np.abs(index - ref)) < 1e-9


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), d1=st.floats(0.0002, 0.004),
       more=st.floats(0.0, 0.006), segment=st.booleans())
def test_less_depth_never_better_property(seed, d1, more, segment):
    # guaranteed by construction (module notes): the larger limit's search runs through
    # every state of the smaller one's and returns its best; excess recomputed by ride,
    # 1e-9: the planner's local index against ride's from scratch
    y = synthetic_unjointed_profile(200.0, DX, target_iri=1.8, noise=0.0, rng=seed).elevation
    if segment:
        kw = {"target_iri": 1.4, "segment_length": 50.0}

        def left(g):
            return excess(g, 1.4, 50.0)
    else:
        kw = {"threshold": 2.4}

        def left(g):
            c = ride.continuous_iri(g, DX)
            return float(np.sum(np.maximum(0.0, c.iri - 2.4))) * DX
    r1 = gr.grind(y, DX, max_depth=d1, **kw)
    r2 = gr.grind(y, DX, max_depth=d1 + more, **kw)
    assert left(r2.ground) <= left(r1.ground) + 1e-9
