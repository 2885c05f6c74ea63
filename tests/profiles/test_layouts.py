"""Joint layouts of the fault survey: patterns, predicted joints, cracks, skew, sections.

Every profile is seeded and synthetic, with its ground truth
(:func:`jointride.profiles.synthetic.synthetic_layout_profile`); the long validation over every
layout is ``benchmarks/validate_layouts.py`` (tables in docs/faults.md).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from jointride.errors import InputError
from jointride.profiles.faults import (
    Pattern,
    fault_survey,
    pair_joints,
    survey_wheel_paths,
)
from jointride.profiles.faults.pattern import (
    assign_phases,
    fill_layout,
    pattern_from_anchors,
    pattern_periodicity,
)
from jointride.profiles.sections import section_faulting
from jointride.profiles.synthetic import synthetic_layout_profile

FT = 0.3048
MILE = 1609.344
PATTERN_12_13_19_18 = tuple(v * FT for v in (12, 13, 19, 18))


def _matched(true: np.ndarray, found: np.ndarray, tol: float) -> np.ndarray:
    """Whether each true joint has a found joint within ``tol`` (nearest, not one-to-one)."""
    if found.size == 0:
        return np.zeros(true.size, dtype=bool)
    return np.min(np.abs(true[:, None] - found[None, :]), axis=1) <= tol


def _paths(syn):
    return {name: syn.elevation[k] for k, name in enumerate(syn.channels)}


# --- the pattern arithmetic: closed forms ---------------------------------------------------

def test_pattern_hops_and_description():
    p = Pattern(PATTERN_12_13_19_18)
    assert p.period == pytest.approx(62 * FT)
    assert p.hop(0, 1) == pytest.approx(12 * FT)
    assert p.hop(2, 2) == pytest.approx((19 + 18) * FT)
    assert p.hop(3, 2) == pytest.approx((18 + 12) * FT)  # wraps round the pattern
    assert p.hop(1, 9) == pytest.approx(2 * 62 * FT + 13 * FT)
    assert p.describe() == "repeating pattern 3.66-3.96-5.79-5.49 m (12-13-19-18 ft)"
    assert p.rotated(1).spacings == pytest.approx(tuple(v * FT for v in (13, 19, 18, 12)))
    assert Pattern((4.5,)).uniform and not p.uniform
    with pytest.raises(InputError, match="pattern"):
        Pattern((4.5, -1.0))


def test_pattern_from_anchors_recovers_the_rotation_met_first():
    # joints of 13-19-18-12 ft, 20 % of them missed at random: the pattern read off the
    # windows of one period that hold all four joints
    p = Pattern(tuple(v * FT for v in (13, 19, 18, 12)))
    x = np.cumsum([0.0] + [p.spacings[k % 4] for k in range(200)])
    keep = np.random.default_rng(3).uniform(size=x.size) > 0.2
    got = pattern_from_anchors(x[keep], p.period, 0.15)
    assert got is not None and got.m == 4
    # the same cycle (up to where it starts)
    rot = [got.rotated(k).spacings for k in range(4)]
    assert any(np.allclose(r, p.spacings, atol=0.02) for r in rot)


def test_assign_phases_and_fill_predict_the_missing_joints_exactly():
    p = Pattern(PATTERN_12_13_19_18)
    x = np.cumsum([10.0] + [p.spacings[k % 4] for k in range(60)])
    keep = np.ones(x.size, dtype=bool)
    keep[[3, 4, 5, 17, 30, 31]] = False  # three in a row missed, and others
    ph, slabs, resid = assign_phases(x[keep], p, 0.03)
    assert np.all(np.abs(resid) < 1e-9)
    assert slabs.sum() == x.size - 1
    pred, _ = fill_layout(x[keep], ph, slabs, np.ones(slabs.size, bool), p, 0.0, x[-1])
    # the missed joints are predicted where they are (plus the joints before the first)
    assert np.all(_matched(x[~keep], pred, 1e-9))
    before = pred[pred < x[0] - 1e-9]
    assert before.size == 1 and before[-1] == pytest.approx(x[0] - p.spacings[3])


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(2.0, 7.0), min_size=1, max_size=5), st.floats(0.0, 30.0))
def test_pattern_periodicity_null_fraction_is_a_probability(spacings, offset):
    p = Pattern(tuple(spacings))
    x = offset + np.cumsum([0.0] + [p.spacings[k % p.m] for k in range(50)])
    f, f0, z = pattern_periodicity(x, p, 0.15, float(x[-1] + 10))
    assert 0.0 < f0 < 1.0
    assert f == pytest.approx(1.0)  # every gap fits its own pattern
    assert z > 0


def test_pair_joints_one_to_one_nearest_first():
    a = np.array([1.0, 5.0, 9.0])
    b = np.array([1.31, 5.29, 5.5, 20.0])
    ia, ib = pair_joints(a, b, 0.3, 0.15)
    assert list(ia) == [0, 1] and list(ib) == [0, 1]


# --- layouts found from the data ------------------------------------------------------------

def test_repeating_pattern_found_and_every_joint_listed():
    # issue 15: 12-13-19-18 ft gave "no joints found" before
    syn = synthetic_layout_profile(MILE / 2, 0.025, pattern=PATTERN_12_13_19_18, target_iri=1.0,
                                   rng=11)
    s = fault_survey(syn.elevation[0], syn.spacing)
    assert s.jointed
    lay = s.layout
    assert lay["n_slabs"] == 4 and not lay["uniform"]
    got = Pattern(tuple(lay["spacings_m"]))
    assert any(np.allclose(got.rotated(k).spacings, PATTERN_12_13_19_18, atol=0.05)
               for k in range(4))
    assert "12-13-19-18 ft" in lay["description"] or "13-19-18-12 ft" in lay["description"] \
        or "19-18-12-13 ft" in lay["description"] or "18-12-13-19 ft" in lay["description"]
    hit = _matched(syn.joints[0], s.joints, 0.10)
    big = np.abs(syn.faults[0]) >= 1e-3
    assert hit[big].mean() >= 0.97
    assert s.count <= syn.joints[0].size + 2  # no more joints than the layout holds


def test_given_pattern_constrains_the_layout():
    syn = synthetic_layout_profile(400.0, 0.025, pattern=PATTERN_12_13_19_18, target_iri=1.0,
                                   rng=12)
    s = fault_survey(syn.elevation[0], syn.spacing, pattern=PATTERN_12_13_19_18)
    assert s.jointed and s.parameters["pattern_given_m"] == pytest.approx(PATTERN_12_13_19_18)
    wrong = fault_survey(syn.elevation[0], syn.spacing, pattern=(6.0, 7.0))
    assert not wrong.jointed and "given pattern" in wrong.evidence.reason


def test_small_faults_are_measured_at_predicted_joints_and_the_section_mean_is_unbiased():
    # uniform 4.5 m slabs, 400 m: eight large faults among faults of about 0.5 mm (issue 15:
    # the large faults at 265.5 m and 342.0 m were never listed, nor the small ones)
    rng = np.random.default_rng(5)
    n = 89
    f = rng.normal(0.5e-3, 0.1e-3, n)
    big = rng.choice(n, 8, replace=False)
    f[big] = rng.uniform(3.3e-3, 5.9e-3, 8)
    syn = synthetic_layout_profile(400.0, 0.025, pattern=(4.5,), target_iri=1.0,
                                   fault_mean=0.0, fault_sd=0.0, path_fault_sd=0.0, rng=6)
    # the simulator's faults are 0 here: add our own steps at its joints
    x = np.arange(syn.elevation.shape[1]) * syn.spacing
    y = syn.elevation[0].copy()
    xj = syn.joints[0]
    fj = np.resize(f, xj.size)
    for xi, fi in zip(xj, fj, strict=True):
        y -= fi * (x > xi)
    s = fault_survey(y, syn.spacing)
    assert s.jointed
    assert np.all(_matched(xj[np.abs(fj) > 3e-3], s.joints, 0.05))  # every large fault
    hit = _matched(xj, s.joints, 0.15)
    assert hit.mean() >= 0.97  # and the small ones, mostly as predicted joints
    assert s.counts["n_predicted"] > 0
    # the mean |fault| over the layout's joints against the truth over all joints
    inner = (xj > 1.0) & (xj < x[-1] - 1.0)
    assert abs(np.nanmean(np.abs(s.faults)) - np.abs(fj[inner]).mean()) < 0.25e-3


def test_long_reinforced_slabs_with_faulted_cracks():
    # 40 ft slabs, a faulted crack in 70 % of them (issue 15: slab length "4.07 m" before)
    syn = synthetic_layout_profile(MILE / 2, 0.025, pattern=(40 * FT,), crack_rate=0.7,
                                   crack_fault=(0.0015, 0.003), target_iri=1.0, rng=13)
    out = survey_wheel_paths(_paths(syn), syn.spacing)
    for k, name in enumerate(syn.channels):
        s = out[name]
        assert s.jointed
        assert s.slab_length == pytest.approx(40 * FT, abs=0.05)
        org = np.array(s.origins)
        kinds = syn.kinds[k]
        joints_true = syn.joints[k][kinds == "joint"]
        cracks_true = syn.joints[k][kinds == "crack"]
        crack_x = s.joints[org == "crack"]
        joint_x = s.joints[org != "crack"]
        assert _matched(joints_true, joint_x, 0.10).mean() >= 0.97
        assert _matched(cracks_true, crack_x, 0.10).mean() >= 0.8
        # a listed crack is a true crack
        assert _matched(crack_x, cracks_true, 0.10).mean() >= 0.9
    # joints only or joints and cracks in the section metric
    sf_all = section_faulting(_paths(syn), syn.spacing, out, 160.9344)
    sf_j = section_faulting(_paths(syn), syn.spacing, out, 160.9344, include_cracks=False)
    assert np.all(sf_all.n_faults >= sf_j.n_faults) and sf_all.n_faults.sum() > sf_j.n_faults.sum()
    assert "cracks left out" in sf_j.to_dict()["faulting_averages"]


def test_skew_is_measured_and_jitter_shared_by_the_wheel_paths():
    # skew 1:6 over a 1.8 m track: the right wheel path meets each joint 0.30 m later;
    # saw cuts jittered by +-0.3 m about their stations, the same in both wheel paths
    syn = synthetic_layout_profile(MILE / 2, 0.025, pattern=(15 * FT,), skew=1 / 6, jitter=0.3,
                                   target_iri=1.0, rng=14)
    out = survey_wheel_paths(_paths(syn), syn.spacing)
    left, right = out["left"], out["right"]
    assert left.pairing["skew_offset_m"] == pytest.approx(0.30, abs=0.02)
    assert right.pairing["skew_offset_m"] == pytest.approx(-0.30, abs=0.02)
    po = left.pair_offsets[np.isfinite(left.pair_offsets)]
    assert po.size >= 0.9 * left.count and np.median(po) == pytest.approx(0.30, abs=0.02)
    for k, s in enumerate((left, right)):
        hit = _matched(syn.joints[k], s.joints[np.array(s.origins) != "predicted"], 0.10)
        big = np.abs(syn.faults[k]) >= 1e-3
        assert hit[big].mean() >= 0.97


def test_layout_that_changes_along_the_profile():
    sections = [(300.0, (4.5,)), (400.0, PATTERN_12_13_19_18), (300.0, (6.0,))]
    syn = synthetic_layout_profile(1000.0, 0.025, sections=sections, target_iri=1.0, rng=15)
    s = fault_survey(syn.elevation[0], syn.spacing)
    parts = s.layout["sections"]
    assert len(parts) == 3
    assert parts[0]["spacings_m"] == pytest.approx([4.5], abs=0.02)
    assert len(parts[1]["spacings_m"]) == 4
    assert parts[2]["spacings_m"] == pytest.approx([6.0], abs=0.02)
    # the seams within a few slabs of the true ones
    assert parts[1]["start_m"] == pytest.approx(300.0, abs=25.0)
    assert parts[2]["start_m"] == pytest.approx(700.0, abs=25.0)
    hit = _matched(syn.joints[0], s.joints, 0.10)
    big = np.abs(syn.faults[0]) >= 1e-3
    assert hit[big].mean() >= 0.95


def test_joint_free_profile_stays_joint_free_in_both_wheel_paths():
    from jointride.profiles.synthetic import DEFAULT_EVENT_RATES, synthetic_unjointed_profile

    a = synthetic_unjointed_profile(1000.0, 0.025, target_iri=3.0, rates=DEFAULT_EVENT_RATES,
                                    rng=21)
    b = synthetic_unjointed_profile(1000.0, 0.025, target_iri=3.0, rates=DEFAULT_EVENT_RATES,
                                    rng=22)
    out = survey_wheel_paths({"left": a.elevation, "right": b.elevation}, 0.025)
    assert all(not s.jointed and s.count == 0 for s in out.values())


def test_section_metric_within_its_reporting_precision_on_a_rough_pavement():
    # issue 15: at IRI 2.6 m/km the section metric was off by up to 0.60 mm, because the
    # missed joints were the small faults; now every joint of the layout is averaged
    syn = synthetic_layout_profile(MILE, 0.025, pattern=(15 * FT,), target_iri=2.5, rng=16)
    out = survey_wheel_paths(_paths(syn), syn.spacing)
    sf = section_faulting(_paths(syn), syn.spacing, out, 160.9344)
    xs = np.concatenate(syn.joints)
    fs = np.abs(np.concatenate(syn.faults))
    errs = []
    for a, b, part, m in zip(sf.start, sf.end, sf.partial, sf.mean_abs_fault, strict=True):
        if part:
            continue
        inside = (xs >= a) & (xs < b)
        errs.append(abs(m - fs[inside].mean()))
    assert max(errs) <= 0.25e-3  # 0.01 in, the metric's reporting precision


def test_cli_pattern_option_and_record(tmp_path):
    from jointride.cli.profiles import faults_command
    from jointride.io import write_profile
    from jointride.profile import Profile

    syn = synthetic_layout_profile(400.0, 0.025, pattern=PATTERN_12_13_19_18, target_iri=1.0,
                                   rng=17)
    path = tmp_path / "pattern.erd"
    write_profile(Profile(syn.elevation.T, syn.spacing, channels=["LWP", "RWP"]), path)
    r = CliRunner().invoke(faults_command, [str(path), "--json", "--no-model",
                                  "--pattern", "12ft,13ft,19ft,18ft"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)["files"][0]
    ch = doc["channels"]["LWP"]
    assert ch["jointed"] and ch["layout"]["n_slabs"] == 4
    assert {j["origin"] for j in ch["joints"]} <= {"detected", "predicted", "paired", "crack"}
    assert ch["n_detected"] + ch["n_predicted"] + ch["n_paired"] + ch["n_crack"] == ch["n_joints"]
    assert "skew_offset_m" in ch["joints"][0]
    bad = CliRunner().invoke(faults_command, [str(path), "--pattern", "12ft,,13ft"])
    assert bad.exit_code == 2 and "--pattern" in bad.output
    bare = CliRunner().invoke(faults_command, [str(path), "--pattern", "12,13"])
    assert bare.exit_code == 2


def test_workbook_and_pdf_say_the_layout_and_the_origins():
    from jointride.export.pdf import faults_summary
    from jointride.export.xlsx import faults_tables

    ch = {"channel": "L", "n_joints": 3, "n_measured": 3, "n_detected": 1, "n_predicted": 1,
          "n_paired": 0, "n_crack": 1,
          "layout": {"description": "uniform 4.50 m (14.8 ft)", "spacings_m": [4.5],
                     "sections": [{"start_m": 0.0, "end_m": 20.0, "spacings_m": [4.5],
                                   "description": "uniform 4.50 m (14.8 ft)"}]},
          "joints": [{"position_m": 4.5, "fault_mm": 2.0, "flag": "ok", "origin": "detected"},
                     {"position_m": 9.0, "fault_mm": 0.3, "flag": "predicted",
                      "origin": "predicted"},
                     {"position_m": 11.2, "fault_mm": 1.1, "flag": "crack", "origin": "crack"}]}
    t = faults_tables([{"source": "a.erd", "channels": {"L": ch}}])
    assert [r["origin"] for r in t["joints"].rows] == ["detected", "predicted", "crack"]
    lay = t["joint layouts"].rows
    assert lay[0]["description"] == "uniform 4.50 m (14.8 ft)" and lay[0]["spacings_m"] == "4.500"
    rows = dict(faults_summary({"source": "a.erd", "channels": {"L": ch}}, units="si"))
    assert rows["L: detected / from the other wheel path / predicted / cracks"] == "1 / 0 / 1 / 1"
    assert rows["L: joint layout"] == "uniform 4.50 m (14.8 ft)"
