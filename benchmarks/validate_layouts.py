"""Validate fault surveys on every jointed layout, two wheel paths at a time.

Run::

    python benchmarks/validate_layouts.py            # full grid, about 10 min on 2 cores
    python benchmarks/validate_layouts.py --quick    # a 1-2 minute version
    python benchmarks/validate_layouts.py --layout jrcp-40ft --seeds 3

Each cell pools ``--seeds`` seeded synthetic profiles (default 2; 1 with ``--quick``) of 1 mi
(ten full 0.1 mi sections), each of two wheel paths 1.8 m apart
(:func:`jointride.profiles.synthetic.synthetic_layout_profile`):
rigid slabs of the layout, faults N(2, 1) mm per joint plus N(0, 0.2) mm per wheel path
(unless the layout says otherwise), joint grooves 5-15 mm wide and 0-3 mm deep seen by
point sampling, 0.1 mm white measurement noise, and independent roughness per wheel path
scaled so its own IRI is the cell's (ISO 8608 Gaussian, or a random walk with Student-t
increments, df 3).  The survey is not told the layout.

Scoring, per wheel path, pooled over both:

* a listed entry (any flag) matches a true joint or crack within 0.10 m, one-to-one,
  nearest first (``match`` of ``validate_faults.py``); then an entry flagged ``predicted``
  (a joint of the layout whose step is too small to place it) matches a still unmatched true
  joint within 0.6 m (``PREDICTED_TOL``, the largest window about a predicted joint);
* recall: matched true joints with |fault| >= 1 mm over all such (cracks separately);
* false joints per km: unmatched listed entries per km of wheel path;
* fault error: |listed - true| over the matched entries with a finite fault, P50/P90;
* 0.1 mi section faulting: for each full section, |mean |fault| of the section as
  :func:`jointride.profiles.sections.section_faulting` pools it over both wheel paths
  minus the mean |true fault| over the true joints and cracks of both wheel paths in
  the section| (23 CFR 490.311(b)(4)(iii) averages every joint of the section; AASHTO
  R 36 measures faulting "across a transverse joint or crack"); max and P95 over
  sections; sections where the survey lists no fault are counted apart.

Joint-free profiles (:func:`jointride.profiles.synthetic.synthetic_unjointed_profile`
per wheel path: Student-t roughness with potholes, patches, cracks and spikes) give
the false joints per km of a pavement without joints.

Targets (issue 15, IRI <= 2.5 m/km, dx 10-50 mm, transitions up to 100 mm): recall >= 95 %,
at most 1 false joint per km, error P50 <= 0.4 mm and P90 <= 1.0 mm, section metric
within 0.25 mm in every full section; recall >= 90 % at IRI 3.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import jointride
from jointride.profiles import faults as _faults
from jointride.profiles.sections import section_faulting
from jointride.profiles.synthetic import synthetic_layout_profile, synthetic_unjointed_profile

sys.path.insert(0, str(Path(__file__).resolve().parent))
from machine import describe  # noqa: E402  (benchmarks/machine.py)
from validate_faults import match  # noqa: E402

FT = 0.3048
MILE = 1609.344
SECTION = 160.9344  # 0.1 mi, 23 CFR 490.309(b)(1)(i)(C)
#: Matching radius of an entry flagged predicted (the largest predicted window). [m]
PREDICTED_TOL = 0.6
MATCH_TOL = 0.10
BIG = 1e-3  # faults counted by the recall [m]


def _ft(*lengths: float) -> tuple[float, ...]:
    return tuple(v * FT for v in lengths)


#: Layouts of issue 15: keyword arguments of synthetic_layout_profile.
LAYOUTS: dict[str, tuple[str, dict[str, Any]]] = {
    "uniform-15ft": ("uniform 15 ft (4.572 m)", {"pattern": _ft(15)}),
    "12-13-19-18ft": ("repeating 12-13-19-18 ft", {"pattern": _ft(12, 13, 19, 18)}),
    "13-19-18-12ft": ("repeating 13-19-18-12 ft", {"pattern": _ft(13, 19, 18, 12)}),
    "12-15-13-14ft": ("repeating 12-15-13-14 ft", {"pattern": _ft(12, 15, 13, 14)}),
    "jitter-15ft": ("15 ft, saw cuts +-0.3 m", {"pattern": _ft(15), "jitter": 0.3}),
    "jrcp-40ft": ("40 ft (12.19 m) reinforced slabs, faulted mid-panel cracks on 70 % of slabs",
                  {"pattern": _ft(40), "crack_rate": 0.7}),
    "curl-skew": ("15 ft, curl 1 mm, skew 1:6 (0.3 m between wheel paths), 20 % negative "
                  "faults of 1.0 +- 0.25 mm",
                  {"pattern": _ft(15), "curl": 0.001, "skew": 1 / 6, "negative_fraction": 0.2,
                   "fault_mean": 0.001, "fault_sd": 0.00025}),
    "sections": ("changing layout: 4.5 m for 500 m, 12-13-19-18 ft for 600 m, 6 m approach "
                 "slabs for the rest",
                 {"sections": [(500.0, (4.5,)), (600.0, _ft(12, 13, 19, 18)),
                               (600.0, (6.0,))]}),
}


@dataclass(frozen=True)
class Condition:
    """Roughness, sample interval and transition of one cell."""

    roughness: str = "iso8608"
    iri: float = 1.0
    dx: float = 0.025
    transition: float = 0.0

    @property
    def label(self) -> str:
        kind = "ISO 8608" if self.roughness == "iso8608" else "Student-t"
        return (f"| {kind} | {self.iri:.1f} | {self.dx * 1e3:.0f} | "
                f"{self.transition * 1e3:.0f} |")


BASE = Condition()
FULL_CONDITIONS = (
    BASE,
    Condition(dx=0.010),
    Condition(dx=0.050),
    Condition(transition=0.050),
    Condition(transition=0.100),
    Condition(iri=2.0),
    Condition(iri=2.5),
    Condition(iri=3.0),
    Condition("student_t", 2.5),
    Condition("student_t", 3.0),
    Condition(iri=2.5, dx=0.050, transition=0.100),
)
QUICK_CONDITIONS = (BASE, Condition(iri=2.5, dx=0.050, transition=0.100),
                    Condition("student_t", 2.5), Condition(iri=3.0, dx=0.010))
JOINT_FREE_FULL = tuple((iri, dx) for iri in (1.0, 2.5, 3.0) for dx in (0.010, 0.025, 0.050))
JOINT_FREE_QUICK = ((2.5, 0.025), (3.0, 0.025))


def surveyor() -> tuple[str, Callable[[dict[str, np.ndarray], float], dict[str, Any]]]:
    """The detector's two-wheel-path survey, or one :func:`fault_survey` per path."""
    both = getattr(_faults, "survey_wheel_paths", None)
    if both is not None:
        return "survey_wheel_paths", lambda paths, dx: dict(both(paths, dx))
    one = _faults.fault_survey
    return "fault_survey per wheel path (fallback)", lambda paths, dx: {
        name: one(y, dx) for name, y in paths.items()}


@dataclass
class Score:
    """Counts pooled over the cells of a table row."""

    true_big: int = 0
    hit_big: int = 0
    crack_big: int = 0
    crack_hit: int = 0
    crack_flagged: int = 0
    listed: int = 0
    false: int = 0
    km: float = 0.0
    predicted: int = 0
    flagged_crack: int = 0
    errors: list[float] = field(default_factory=list)
    section_errors: list[float] = field(default_factory=list)
    sections: int = 0
    sections_without: int = 0
    seconds: float = 0.0


def score_cell(syn: Any, surveys: dict[str, Any], dx: float, sc: Score) -> None:
    """Add one profile's scores to ``sc``."""
    paths = {name: syn.elevation[k] for k, name in enumerate(syn.channels)}
    length = (syn.elevation.shape[1] - 1) * dx
    for k, name in enumerate(syn.channels):
        s = surveys[name]
        xt, ft, kind = syn.joints[k], syn.faults[k], syn.kinds[k]
        xf = np.asarray(s.joints, dtype=float)
        ff = np.asarray(s.faults, dtype=float)
        flags = list(s.flags)
        pairs = match(xt, xf, MATCH_TOL)
        # a predicted entry stands for a joint whose step is too small to place it: it matches
        # a true joint still unmatched within the layout's window (PREDICTED_TOL)
        used_t = {a for a, _ in pairs}
        used_f = {b for _, b in pairs}
        rest_f = [b for b in range(len(xf)) if b not in used_f and flags[b] == "predicted"]
        rest_t = [a for a in range(len(xt)) if a not in used_t]
        if rest_f and rest_t:
            extra = match(xt[rest_t], xf[rest_f], PREDICTED_TOL)
            pairs = pairs + [(rest_t[a], rest_f[b]) for a, b in extra]
        ti = np.array([p[0] for p in pairs], dtype=int)
        fi = np.array([p[1] for p in pairs], dtype=int)
        hit = np.zeros(len(xt), dtype=bool)
        hit[ti] = True
        big = np.abs(ft) >= BIG
        joint = kind == "joint"
        sc.true_big += int((big & joint).sum())
        sc.hit_big += int((big & joint & hit).sum())
        sc.crack_big += int((big & ~joint).sum())
        sc.crack_hit += int((big & ~joint & hit).sum())
        sc.crack_flagged += sum(1 for a, b in pairs if kind[a] == "crack" and flags[b] == "crack")
        sc.listed += len(xf)
        sc.false += len(xf) - len(pairs)
        sc.km += length / 1000.0
        sc.predicted += sum(1 for f in flags if f == "predicted")
        sc.flagged_crack += sum(1 for f in flags if f == "crack")
        if len(pairs):
            err = np.abs(ff[fi] - ft[ti]) * 1e3
            sc.errors.extend(err[np.isfinite(err)].tolist())
    sf = section_faulting(paths, dx, surveys, SECTION)
    xs = np.concatenate(syn.joints)
    fs = np.abs(np.concatenate(syn.faults))
    last = len(sf.start) - 1
    for j in range(len(sf.start)):
        if sf.partial[j]:
            continue
        a, b = float(sf.start[j]), float(sf.end[j])
        inside = (xs >= a) & ((xs < b) | ((j == last) & (xs <= b)))
        if not inside.any():
            continue
        sc.sections += 1
        est = float(sf.mean_abs_fault[j])
        if not np.isfinite(est):
            sc.sections_without += 1
            continue
        sc.section_errors.append(abs(est - float(fs[inside].mean())) * 1e3)


def _pct(a: int, b: int) -> str:
    return f"{100.0 * a / b:.1f}%" if b else "-"


def _q(v: list[float], q: float, fmt: str = "{:.2f}") -> str:
    return fmt.format(float(np.percentile(v, q))) if v else "-"


HEADER = ("| roughness | IRI [m/km] | dx [mm] | transition [mm] | true joints (abs f >= 1 mm) | "
          "recall (abs f >= 1 mm) | crack recall (abs f >= 1 mm) / flagged crack | "
          "false joints [1/km] | fault error P50 / P90 [mm] | listed | predicted | crack | "
          "full sections | section error max / P95 [mm] | sections without metric | "
          "survey time [s] |")
RULE = "|" + "---|" * (HEADER.count("|") - 1)


def row(cond: Condition, sc: Score) -> str:
    cracks = (f"{_pct(sc.crack_hit, sc.crack_big)} / {sc.crack_flagged}" if sc.crack_big
              else "-")
    return (f"{cond.label} {sc.true_big} | {_pct(sc.hit_big, sc.true_big)} | {cracks} | "
            f"{sc.false / sc.km:.2f} | {_q(sc.errors, 50)} / {_q(sc.errors, 90)} | "
            f"{sc.listed} | {sc.predicted} | {sc.flagged_crack} | {sc.sections} | "
            f"{_q(sc.section_errors, 100)} / {_q(sc.section_errors, 95)} | "
            f"{sc.sections_without} | {sc.seconds:.1f} |")


@dataclass
class Oracle:
    """The ground truth dressed as a survey (``--oracle``: checks the scoring itself)."""

    joints: np.ndarray
    faults: np.ndarray
    flags: list[str]


def oracle(syn: Any) -> dict[str, Any]:
    """One :class:`Oracle` per wheel path of a synthetic layout."""
    return {name: Oracle(syn.joints[k], syn.faults[k],
                         ["crack" if c == "crack" else "ok" for c in syn.kinds[k]])
            for k, name in enumerate(syn.channels)}


def run_layout(key: str, conditions: tuple[Condition, ...], seeds: int,
               survey: Callable[[dict[str, np.ndarray], float], dict[str, Any]],
               layout_no: int, *, truth: bool = False) -> None:
    title, kwargs = LAYOUTS[key]
    print(f"\n### {title} (`{key}`)\n")
    print(HEADER)
    print(RULE)
    for ci, cond in enumerate(conditions):
        sc = Score()
        for rep in range(seeds):
            seed = 100_000 * (layout_no + 1) + 100 * ci + rep
            syn = synthetic_layout_profile(MILE + cond.dx / 2, cond.dx, roughness=cond.roughness,
                                           target_iri=cond.iri,
                                           transition_width=cond.transition, rng=seed, **kwargs)
            paths = {name: syn.elevation[k] for k, name in enumerate(syn.channels)}
            t0 = time.perf_counter()
            surveys = oracle(syn) if truth else survey(paths, cond.dx)
            sc.seconds += time.perf_counter() - t0
            score_cell(syn, surveys, cond.dx, sc)
        print(row(cond, sc), flush=True)


def run_joint_free(cases: tuple[tuple[float, float], ...], seeds: int,
                   survey: Callable[[dict[str, np.ndarray], float], dict[str, Any]]) -> None:
    print("\n### Joint-free profiles (Student-t df 3 roughness with potholes, patches, cracks "
          "and spikes, per wheel path)\n")
    print("| IRI [m/km] | dx [mm] | profiles x wheel paths | km of wheel path | "
          "false joints [1/km] | worst wheel path [1/km] | predicted | crack |")
    print("|---|---|---|---|---|---|---|---|")
    for ci, (iri, dx) in enumerate(cases):
        false = 0
        km = 0.0
        worst = 0.0
        pred = crack = 0
        for rep in range(seeds):
            seed = 900_000 + 100 * ci + rep
            rng = np.random.default_rng(seed)
            paths = {name: synthetic_unjointed_profile(MILE + dx / 2, dx, target_iri=iri,
                                                       rng=rng).elevation
                     for name in ("left", "right")}
            for s in survey(paths, dx).values():
                k = MILE / 1000.0
                false += len(s.joints)
                km += k
                worst = max(worst, len(s.joints) / k)
                pred += sum(1 for f in s.flags if f == "predicted")
                crack += sum(1 for f in s.flags if f == "crack")
        print(f"| {iri:.1f} | {dx * 1e3:.0f} | {seeds} x 2 | {km:.1f} | {false / km:.2f} | "
              f"{worst:.2f} | {pred} | {crack} |", flush=True)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="4 conditions per layout, 2 joint-free cases (1-2 min)")
    ap.add_argument("--seeds", type=int, default=None,
                    help="profiles of 1 mi per cell (default 2, with --quick 1)")
    ap.add_argument("--oracle", action="store_true",
                    help="score the ground truth itself (expect 100 %%, 0 false, errors 0)")
    ap.add_argument("--layout", action="append", choices=sorted(LAYOUTS),
                    help="run only this layout (repeatable)")
    args = ap.parse_args(argv)
    if args.seeds is None:
        args.seeds = 1 if args.quick else 2
    if args.seeds < 1:
        ap.error("--seeds: expected at least 1")

    name, survey = surveyor()
    detector = "ground truth (--oracle)" if args.oracle else name
    t0 = time.perf_counter()
    warm = synthetic_layout_profile(200.0, 0.025, rng=0)  # first-call costs out of the timings
    survey({n: warm.elevation[k] for k, n in enumerate(warm.channels)}, 0.025)
    print(f"{describe()}; jointride {jointride.__version__}; detector: {detector}; "
          f"grid: {'quick' if args.quick else 'full'}, {args.seeds} profile(s) of 1 mi per cell")
    conditions = QUICK_CONDITIONS if args.quick else FULL_CONDITIONS
    for no, key in enumerate(LAYOUTS):
        if args.layout and key not in args.layout:
            continue
        run_layout(key, conditions, args.seeds, survey, no, truth=args.oracle)
    if not args.layout and not args.oracle:
        run_joint_free(JOINT_FREE_QUICK if args.quick else JOINT_FREE_FULL, args.seeds, survey)
    print(f"\nrun time {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
