"""Benchmark: repeat-run comparison and grinding simulation against section length.

For each length (default 0.5, 1.6, 8 km) a 25 mm profile of moderate roughness
(IRI about 1.5 m/km, :func:`jointride.profiles.synthetic.synthetic_unjointed_profile`) is
built; then

* ``compare``: :func:`jointride.profiles.compare.compare_runs` of three runs
  (0.05 mm noise each, one shifted 0.3 m) against a reference, 5 m max offset;
* ``grind``: :func:`jointride.profiles.grinding.grind` to 1.2 m/km per 0.1 mi
  segment and to a 2.5 m/km localized-roughness threshold.

Each is timed once after a 300 m warm-up run (kernel compilation not measured).
Timings depend on the machine's load: re-run on a quiet machine before quoting.

Usage::

    .venv/bin/python benchmarks/bench_compare_grinding.py [--km 0.5,1.6,8]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.profiles.compare import compare_runs
from jointride.profiles.grinding import grind
from jointride.profiles.synthetic import synthetic_unjointed_profile

DX = 0.025


def _road(km: float, seed: int = 1) -> np.ndarray:
    return synthetic_unjointed_profile(1000.0 * km + 10.0, DX, target_iri=1.5, rng=seed,
                                       noise=0.0).elevation


def _runs(road: np.ndarray, n: int) -> list[np.ndarray]:
    rng = np.random.default_rng(2)
    return [road[k:k + n] + rng.normal(0, 5e-5, n) for k in (0, 0, 12)]


def one(km: float) -> dict[str, float]:
    """Seconds of each kind for one length [s]."""
    road = _road(km)
    n = int(1000.0 * km / DX)
    out = {}
    t = time.perf_counter()
    compare_runs(_runs(road, n), DX, reference=road[:n])
    out["compare_s"] = time.perf_counter() - t
    t = time.perf_counter()
    grind(road[:n], DX, target_iri=1.2)
    out["grind_segment_s"] = time.perf_counter() - t
    t = time.perf_counter()
    grind(road[:n], DX, threshold=2.5)
    out["grind_continuous_s"] = time.perf_counter() - t
    return out


def main() -> None:
    """Print the timings per length."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--km", default="0.5,1.6,8")
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    one(0.3)  # warm-up
    for km in (float(v) for v in args.km.split(",")):
        res = one(km)
        print(f"{km:6.2f} km: " + ", ".join(f"{k} {v:.2f}" for k, v in res.items()))


if __name__ == "__main__":
    main()
