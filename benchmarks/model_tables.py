"""Print the tables of docs/model.md and docs/validation.md from the library (markdown).

    python benchmarks/model_tables.py [--seeds 20]

Every number in those pages comes from this script; rerun it after a model change.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pandas as pd
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.demo import markdown_table as md
from jointride.model.baseroad import base_road, joints_on_base_road
from jointride.model.calibration import calibrate_sigma_j0
from jointride.model.geometry import JointGeometry
from jointride.model.joints import evaluate_joint
from jointride.model.random_faults import random_faults
from jointride.model.sweeps import max_fault
from jointride.model.tire import DEFAULT_CONTACT_LENGTH

MEPDG_C3 = 1.4929  # in/mi of IRI per in/mi of TFAULT (AASHTO MEPDG MoP 2008, JPCP smoothness)
IN_PER_MI = 63.36  # per m/km


def summary() -> pd.DataFrame:
    rows = []
    for pattern in ("staircase", "alternating"):
        for h in (0.001, 0.003, 0.006):
            r = evaluate_joint(JointGeometry(4.5, 0.01, h, pattern=pattern))
            rows.append({"pattern": pattern, "fault [mm]": 1000 * h,
                         "IRI Eq.12 [m/km]": r.iri_gaussian, "IRI exact [m/km]": r.iri_exact,
                         "IRI exact+MA [m/km]": r.iri_exact_ma, "IRI E1926 [m/km]": r.iri_e1926,
                         "Eq.12 bias [%]": 100 * r.gaussian_bias,
                         "E1926/exact+MA - 1 [%]": 100 * (r.iri_e1926 / r.iri_exact_ma - 1),
                         "sigma_J [m/s^3]": r.sigma_j, "PSI": r.psi})
    return pd.DataFrame(rows)


def on_base(base_iri: float) -> pd.DataFrame:
    rows = []
    b = base_road(base_iri)
    for pattern in ("staircase", "alternating"):
        for h in (0.001, 0.003, 0.006):
            r = joints_on_base_road(JointGeometry(4.5, 0.01, h, pattern=pattern), b)
            rows.append({"pattern": pattern, "fault [mm]": 1000 * h,
                         "IRI base [m/km]": r.iri_base, "IRI total [m/km]": r.iri_total,
                         "IRI increase [m/km]": r.iri_increase, "PSI base": r.psi_base,
                         "PSI total": r.psi_total, "PSI reduction": r.psi_reduction})
    return pd.DataFrame(rows)


def bias_range() -> pd.DataFrame:
    rows = []
    for pattern in ("staircase", "alternating"):
        for wc in (0.05, DEFAULT_CONTACT_LENGTH, 0.2):
            for slab in (3.7, 4.5, 6.0):
                r = evaluate_joint(JointGeometry(slab, 0.01, 0.003, wc, pattern),
                                   time_domain=False)
                rows.append({"pattern": pattern, "contact [mm]": 1000 * wc, "slab [m]": slab,
                             "Eq.12 / exact - 1 [%]": 100 * r.gaussian_bias,
                             "Eq.12 / exact+MA - 1 [%]": 100 * (r.iri_gaussian / r.iri_exact_ma
                                                                - 1)})
    return pd.DataFrame(rows)


FAULT_LAWS = {
    "normal, mean 3 mm, sd 0.5 mm": lambda r: np.clip(r.normal(0.003, 0.0005, 50), 0, None),
    "normal, mean 3 mm, sd 1 mm": lambda r: np.clip(r.normal(0.003, 0.001, 50), 0, None),
    "normal, mean 3 mm, sd 2 mm (clipped at 0)": lambda r: np.clip(r.normal(0.003, 0.002, 50),
                                                                   0, None),
    "uniform 0-5 mm": lambda r: r.uniform(0.0, 0.005, 50),
    "lognormal, median 2 mm, sigma 0.8": lambda r: np.clip(r.lognormal(np.log(0.002), 0.8, 50),
                                                           0, 0.025),
}


def random_fault_errors(seeds: int) -> pd.DataFrame:
    rows = []
    for law, draw in FAULT_LAWS.items():
        e_iri, e_sj, e_td = [], [], []
        for seed in range(seeds):
            h = draw(np.random.default_rng(seed))
            r = random_faults(h, time_domain=seed < 3)
            e_iri.append(r.iri_error)
            e_sj.append(r.sigma_j_error)
            if r.iri_e1926 is not None:
                e_td.append(r.iri_e1926 / r.iri_exact_ma - 1)
        rows.append({"faults (50 joints)": law,
                     "Eq.15 IRI error mean [%]": 100 * np.mean(e_iri),
                     "Eq.15 IRI error max [%]": 100 * np.max(np.abs(e_iri)),
                     "Eq.16 sigma_J error mean [%]": 100 * np.mean(e_sj),
                     "Eq.16 sigma_J error max [%]": 100 * np.max(np.abs(e_sj)),
                     "exact vs E1926 max [%]": 100 * np.max(np.abs(e_td))})
    return pd.DataFrame(rows)


def mepdg() -> pd.DataFrame:
    rows = []
    for slab in (3.7, 4.5, 6.0):
        for h in (0.001, 0.003, 0.006):
            tfault = 1000 * h / (slab + 0.01)  # m/km (mean fault [mm] / joint spacing [m])
            mep = MEPDG_C3 * tfault
            alone = evaluate_joint(JointGeometry(slab, 0.01, h), time_domain=False)
            inc1 = joints_on_base_road(JointGeometry(slab, 0.01, h), base_road(1.0)).iri_increase
            inc2 = joints_on_base_road(JointGeometry(slab, 0.01, h), base_road(2.0)).iri_increase
            rows.append({"slab [m]": slab, "mean fault [mm]": 1000 * h,
                         "MEPDG dIRI [m/km]": mep, "joints alone [m/km]": alone.iri_exact_ma,
                         "ratio alone": alone.iri_exact_ma / mep,
                         "increase on 1.0 m/km": inc1, "ratio": inc1 / mep,
                         "increase on 2.0 m/km": inc2, "ratio ": inc2 / mep})
    return pd.DataFrame(rows)


def grinding() -> pd.DataFrame:
    rows = []
    guidance = {0.8: "no roughness", 1.6: "minor faulting", 2.4: "grinding project",
                3.2: "expedite project", 4.8: "discomfort begins", 6.4: "grind immediately"}
    b = base_road(1.0)
    for mm, text in guidance.items():
        r = joints_on_base_road(JointGeometry(4.5, 0.01, mm / 1000), b)
        rows.append({"mean fault [mm]": mm, "guidance": text,
                     "IRI total [m/km]": r.iri_total, "IRI total [in/mi]": r.iri_total * IN_PER_MI,
                     "IRI increase [m/km]": r.iri_increase, "PSI": r.psi_total,
                     "PSI reduction": r.psi_reduction})
    return pd.DataFrame(rows)


def cfr490() -> pd.DataFrame:
    rows = []
    for base in (0.8, 1.0, 1.5):
        b = base_road(base)
        for slab in (4.5, 6.0):
            g = JointGeometry(slab, 0.01, 0.0)
            good = max_fault("iri_total", 95 / IN_PER_MI, g, b)["max_fault_mm"] / 1000.0
            fair = max_fault("iri_total", 170 / IN_PER_MI, g, b)["max_fault_mm"] / 1000.0
            rows.append({"base IRI [m/km]": base, "slab [m]": slab,
                         "max fault for IRI < 95 in/mi [mm]": 1000 * good,
                         "max fault for IRI <= 170 in/mi [mm]": 1000 * fair})
    return pd.DataFrame(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    t0 = time.time()
    print("## Summary: joints alone, Golden Car 80 km/h, 4.5 m slabs, 10 mm joints, "
          f"{1000 * DEFAULT_CONTACT_LENGTH:.0f} mm contact\n")
    print(md(summary()))
    for base in (1.0, 2.0):
        print(f"\n## On a base road of IRI {base} m/km\n")
        print(md(on_base(base)))
    print("\n## Gaussian bias of Eq. 12 (3 mm fault)\n")
    print(md(bias_range(), ".3g"))
    print(f"\n## Random faults: Eqs. 15-16 against the exact sequence ({args.seeds} seeds)\n")
    print(md(random_fault_errors(args.seeds), ".3g"))
    c = calibrate_sigma_j0()
    print(f"\n## sigma_J0\n\nsigma_J0 = {c.sigma_j0:.4g} m/s^3; RMS residual {c.rms_residual:.3f}, "
          f"max {c.max_residual:.3f} PSI; sigma_J/IRI = {c.jerk_per_iri:.4g} (m/s^3)/(m/km)")
    print("\n## MEPDG faulting term (C3 = 1.4929)\n")
    print(md(mepdg(), ".3g"))
    print("\n## Diamond-grinding guidance (4.5 m slabs, base road 1.0 m/km)\n")
    print(md(grinding(), ".3g"))
    print("\n## 23 CFR 490.313 IRI bands: largest fault (staircase)\n")
    print(md(cfr490(), ".3g"))
    print(f"\n(computed in {time.time() - t0:.0f} s)")


if __name__ == "__main__":
    main()
