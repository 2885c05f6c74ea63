"""Validate joint detection and fault measurement on synthetic jointed profiles.

Run::

    .venv/bin/python benchmarks/validate_faults.py

Each cell of the grid is one seeded synthetic profile
(:func:`jointride.profiles.synthetic.synthetic_jointed_profile`) with ``N_JOINTS`` joints:
4.5 m slabs, faults from :func:`jointride.profiles.synthetic.default_fault_sampler`
(10 % zero, 20 % negative, 70 % positive), joint grooves 5-15 mm wide and
0-5 mm deep seen by point sampling, slab curl up to +-0.5 mm, 0.1 mm white
measurement noise, ISO 8608 roughness of the given class scaled to the target
IRI.  Joints are found without being told the slab length, then measured.

Scoring: a detection matches a true joint within 0.10 m (one-to-one, nearest
first).  Recall counts true joints with |fault| >= 1 mm; false alarms are the
unmatched detections as a percentage of the true joints; the fault error is
|measured - true| over all matched joints.

Further tables: joint-free profiles with heavy-tailed roughness (a random walk
with Student-t increments, df 3) and events (potholes, patches, transverse
cracks, spikes; :func:`jointride.profiles.synthetic.synthetic_unjointed_profile`):
false joints per km; jointed profiles on that roughness with events; and the
fault error when each step is spread over a transition width (anti-alias
filtered profilers, rounded or spalled slab ends).  Prints markdown tables.
"""

from __future__ import annotations

import time

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.model.roughness import ISO_CLASSES
from jointride.profiles.faults import fault_survey
from jointride.profiles.synthetic import (
    DEFAULT_EVENT_RATES,
    synthetic_jointed_profile,
    synthetic_unjointed_profile,
)

N_JOINTS = 300
MATCH_TOL = 0.10
IRIS = (0.8, 1.0, 1.5, 2.5)
CLASSES = ("A", "B", "C")
SPACINGS = (0.010, 0.025, 0.050)


def match(true: np.ndarray, found: np.ndarray, tol: float = MATCH_TOL) -> list[tuple[int, int]]:
    """One-to-one matching of found to true joints within ``tol``, nearest first."""
    if true.size == 0 or found.size == 0:
        return []
    d = np.abs(true[:, None] - found[None, :])
    ti, fi = np.nonzero(d <= tol)
    order = np.argsort(d[ti, fi])
    used_t: set[int] = set()
    used_f: set[int] = set()
    pairs = []
    for k in order:
        a, b = int(ti[k]), int(fi[k])
        if a in used_t or b in used_f:
            continue
        used_t.add(a)
        used_f.add(b)
        pairs.append((a, b))
    return pairs


def run_cell(
    iri: float,
    iso_class: str,
    dx: float,
    *,
    seed: int,
    slab_length: float = 4.5,
    jitter: float = 0.0,
    give_length: bool = False,
    transition_width: float = 0.0,
    transition: float | None = None,
    roughness: str = "iso8608",
    events: bool = False,
) -> dict[str, float]:
    syn = synthetic_jointed_profile(
        N_JOINTS * slab_length,
        dx,
        slab_length=slab_length,
        slab_jitter=jitter,
        gd0=ISO_CLASSES[iso_class],
        target_iri=iri,
        transition_width=transition_width,
        roughness=roughness,
        event_rates=DEFAULT_EVENT_RATES if events else None,
        rng=seed,
    )
    extra = {} if transition is None else {"transition": transition}
    survey = fault_survey(
        syn.elevation, dx, slab_length=slab_length if give_length else None, **extra
    )
    pairs = match(syn.joints, survey.joints)
    ti = np.array([p[0] for p in pairs], dtype=int)
    fi = np.array([p[1] for p in pairs], dtype=int)
    hit = np.zeros(len(syn.joints), dtype=bool)
    hit[ti] = True
    big = np.abs(syn.faults) >= 1e-3
    err = np.abs(survey.faults[fi] - syn.faults[ti]) * 1e3
    err = err[np.isfinite(err)]
    return {
        "joints": float(len(syn.joints)),
        "recall": float(hit[big].mean()),
        "recall_small": float(hit[~big].mean()) if (~big).any() else float("nan"),
        "false_alarm": 100.0 * (len(survey.joints) - len(pairs)) / len(syn.joints),
        "err_p50": float(np.median(err)) if err.size else float("nan"),
        "err_p90": float(np.percentile(err, 90)) if err.size else float("nan"),
        "slab_length": float("nan") if survey.slab_length is None else survey.slab_length,
        "jointed": float(survey.jointed),
    }


def _max_z(rs: list[dict[str, float]]) -> str:
    z = [r["z"] for r in rs if np.isfinite(r["z"])]
    return f"{max(z):.1f}" if z else "- (no slab length)"


def run_joint_free(iri: float, dx: float, seed: int, *, heavy: bool = True) -> dict[str, float]:
    """False joints on one joint-free profile of ``N_JOINTS * 4.5`` m."""
    length = N_JOINTS * 4.5
    if heavy:
        p = synthetic_unjointed_profile(length, dx, target_iri=iri, df=3.0, rng=seed)
        y = p.elevation
    else:
        y = synthetic_jointed_profile(length, dx, faults=[0.0], dip_depth=(0.0, 0.0), curl=0.0,
                                      gd0=ISO_CLASSES["B"], target_iri=iri, rng=seed).elevation
    s = fault_survey(y, dx)
    forced = fault_survey(y, dx, assume_jointed=True)
    ev = s.evidence
    assert ev is not None
    return {
        "per_km": 1000.0 * s.count / s.length,
        "forced_per_km": 1000.0 * forced.count / s.length,
        "jointed": float(s.jointed),
        "z": ev.periodicity_z,
        "cand_per_km": ev.candidates_per_km,
        "p999": ev.z_step_p999,
    }


def main() -> None:
    print(describe(), flush=True)
    t0 = time.perf_counter()
    print("### Grid: 4.5 m slabs, slab length not given\n")
    print(
        "| IRI [m/km] | ISO class | dx [mm] | joints | recall (abs f >= 1 mm) | "
        "recall (abs f < 1 mm) | false alarms [% joints] | median abs err [mm] | P90 abs err [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    seed = 1000
    for iri in IRIS:
        for cls in CLASSES:
            for dx in SPACINGS:
                seed += 1
                r = run_cell(iri, cls, dx, seed=seed)
                print(
                    f"| {iri:.1f} | {cls} | {dx * 1e3:.0f} | {r['joints']:.0f} | "
                    f"{100 * r['recall']:.1f}% | {100 * r['recall_small']:.1f}% | "
                    f"{r['false_alarm']:.1f} | {r['err_p50']:.2f} | {r['err_p90']:.2f} |"
                )
    print("\n### Slab lengths (IRI 1.0 and 2.5 m/km, ISO class B, dx 25 mm)\n")
    print(
        "| slabs | IRI [m/km] | L given | L used [m] | recall (abs f >= 1 mm) | "
        "false alarms [% joints] | median abs err [mm] | P90 abs err [mm] |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for label, length, jit in (
        ("3.7 m", 3.7, 0.0),
        ("4.5 m", 4.5, 0.0),
        ("6.0 m", 6.0, 0.0),
        ("4.5 m +-10 %", 4.5, 0.10),
    ):
        for iri in (1.0, 2.5):
            for give in (False, True):
                seed += 1
                r = run_cell(
                    iri, "B", 0.025, seed=seed, slab_length=length, jitter=jit, give_length=give
                )
                print(
                    f"| {label} | {iri:.1f} | {'yes' if give else 'no'} | "
                    f"{r['slab_length']:.2f} | {100 * r['recall']:.1f}% | "
                    f"{r['false_alarm']:.1f} | {r['err_p50']:.2f} | {r['err_p90']:.2f} |"
                )
    print("\n### Joint-free profiles: false joints per km\n")
    print(
        "| roughness | IRI [m/km] | dx [mm] | profiles | km | verdict jointed | "
        "false joints [1/km] (max per profile) | with assume_jointed [1/km] | "
        "largest periodicity z | strong candidates [1/km] | z_step P99.9 [sigma] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    seeds = 3
    cases = [("Student-t df 3 + events", True, iri) for iri in (2.8, 3.4, 4.0)]
    cases += [("ISO 8608 (Gaussian)", False, iri) for iri in (1.0, 2.5)]
    for label, heavy, iri in cases:
        for dx in SPACINGS:
            rs = []
            for _ in range(seeds):
                seed += 1
                rs.append(run_joint_free(iri, dx, seed, heavy=heavy))
            km = seeds * N_JOINTS * 4.5 / 1000.0
            print(
                f"| {label} | {iri:.1f} | {dx * 1e3:.0f} | {seeds} | {km:.2f} | "
                f"{sum(r['jointed'] for r in rs):.0f} of {seeds} | "
                f"{np.mean([r['per_km'] for r in rs]):.2f} "
                f"({max(r['per_km'] for r in rs):.2f}) | "
                f"{np.mean([r['forced_per_km'] for r in rs]):.1f} | "
                f"{_max_z(rs)} | "
                f"{np.mean([r['cand_per_km'] for r in rs]):.0f} | "
                f"{np.mean([r['p999'] for r in rs]):.1f} |"
            )
    print("\n### Jointed profiles on heavy-tailed roughness with events (4.5 m slabs)\n")
    print(
        "| IRI [m/km] | dx [mm] | verdict | recall (abs f >= 1 mm) | "
        "false alarms [% joints] | median abs err [mm] | P90 abs err [mm] |"
    )
    print("|---|---|---|---|---|---|---|")
    for iri in (1.0, 1.5, 2.0, 3.0):
        for dx in SPACINGS:
            seed += 1
            r = run_cell(iri, "B", dx, seed=seed, roughness="student_t", events=True)
            print(
                f"| {iri:.1f} | {dx * 1e3:.0f} | {'jointed' if r['jointed'] else 'none'} | "
                f"{100 * r['recall']:.1f}% | {r['false_alarm']:.1f} | "
                f"{r['err_p50']:.2f} | {r['err_p90']:.2f} |"
            )
    print("\n### Transition widths (IRI 1.0 m/km, ISO class B, 4.5 m slabs)\n")
    print(
        "| transition [mm] | dx [mm] | recall (abs f >= 1 mm) | false alarms [% joints] | "
        "median abs err [mm] | P90 abs err [mm] | without transition search: median / P90 [mm] |"
    )
    print("|---|---|---|---|---|---|---|")
    for tw in (0.0, 0.025, 0.05, 0.075, 0.10, 0.15):
        for dx in SPACINGS:
            seed += 1
            r = run_cell(1.0, "B", dx, seed=seed, transition_width=tw)
            r0 = run_cell(1.0, "B", dx, seed=seed, transition_width=tw, transition=0.0)
            print(
                f"| {tw * 1e3:.0f} | {dx * 1e3:.0f} | {100 * r['recall']:.1f}% | "
                f"{r['false_alarm']:.1f} | {r['err_p50']:.2f} | {r['err_p90']:.2f} | "
                f"{r0['err_p50']:.2f} / {r0['err_p90']:.2f} |"
            )
    print(f"\nruntime {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
