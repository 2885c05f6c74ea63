"""Timing of the spectra, straightedge and profilograph analyses on long synthetic profiles.

Run on a quiet machine: ``PYTHONPATH=src python benchmarks/bench_analyses.py``.
Prints seconds per call (best of 3) for a 10 km profile at 25 mm (400,001 samples).
"""

from __future__ import annotations

import time

from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.model.roughness import class_gd0, random_profile
from jointride.profiles.profilograph import profilograph
from jointride.profiles.psd import profile_psd
from jointride.profiles.straightedge import rolling_straightedge


def best_of(func, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    print(describe(), flush=True)
    dx = 0.025
    y = random_profile(400_001, dx, class_gd0("B"), rng=1)
    cases = {
        "psd (Welch, 200 m segments)": lambda: profile_psd(y, dx),
        "straightedge 3 m, every sample": lambda: rolling_straightedge(y, dx, 3.0),
        "straightedge 10 ft, every sample": lambda: rolling_straightedge(y, dx, 3.048),
        "profilograph 25 ft, 0.1 mi segments": lambda: profilograph(y, dx,
                                                                     segment_length=160.9344),
    }
    for name, func in cases.items():
        print(f"{name:40s} {best_of(func):8.3f} s")


if __name__ == "__main__":
    main()
