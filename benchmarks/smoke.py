"""CI-sized smoke benchmark: guards speed *ratios* of the E1926 path against regressions.

Absolute times depend on the machine and its load; ratios measured side by side in one
process, on one thread, by CPU time (``time.process_time``, which other processes' load
disturbs far less than wall time) travel between machines.  On a 4 M-sample profile
(100 km at 25 mm, ~40 ms per pass) it measures, interleaved, medians of ``--repeat``:

* the plain compiled sequential recursion (``abs_rate_sum(..., fast=False)``);
* the chunked lane kernel on one thread (``abs_rate_sum(..., threads=1)``);
* ``jointride.iri`` (input checks included) on one numba thread;

and prints the ratios with the machine.  With ``--check`` it exits 1 when

* the lane kernel is less than ``--min-lanes`` (default 1.3) times the sequential
  recursion (a kernel that fell back to the sequential recursion shows 1.0; measured on
  an AMD EPYC with AVX2 and 4 lanes: 1.9x with the machine's other core and SMT
  siblings busy, load 8.6, see docs/performance.md for a quiet run);
* ``iri`` takes more than ``--max-call`` (default 1.6) times the lane kernel (the input
  checks run inside the kernel's pass; separate numpy passes over the input showed 2.2x);
* the two kernels' IRI differ by more than 1e-12 relative.

The bounds only catch gross regressions: they must hold on a loaded CI machine too.

Run after the tests (the compiled kernels are then in the disk cache)::

    PYTHONPATH=src python benchmarks/smoke.py --check
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from machine import describe


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=4_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--min-lanes", type=float, default=1.3)
    ap.add_argument("--max-call", type=float, default=1.6)
    ap.add_argument("--check", action="store_true", help="exit 1 when a ratio regresses")
    args = ap.parse_args(argv)

    import numba

    import jointride
    from jointride.standards import _kernel as K
    from jointride.standards.e1926 import base_samples, initial_state, transition_matrices

    numba.set_num_threads(1)
    dx = 0.025
    rng = np.random.default_rng(1)
    y = np.cumsum(rng.normal(scale=1e-4, size=args.samples))  # a random-walk profile [m]
    st, pr = transition_matrices(dx)
    z0 = initial_state(y, dx)

    def seq() -> float:
        return K.abs_rate_sum(y, dx, st, pr, z0, fast=False, engine="jit")[0]

    def lanes() -> float:
        return K.abs_rate_sum(y, dx, st, pr, z0, threads=1, engine="jit")[0]

    def call() -> float:
        return jointride.iri(y, dx)

    cases = {"sequential": seq, "lanes": lanes, "iri": call}
    values = {k: f() for k, f in cases.items()}  # compiled or loaded once, out of the timings
    n = args.samples - base_samples(dx)
    iri_seq = 1000 * values["sequential"] / n
    iri_lanes = 1000 * values["lanes"] / n
    rel = abs(iri_lanes - iri_seq) / iri_seq
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(args.repeat):
        for k, f in cases.items():
            t0 = time.process_time()
            f()
            times[k].append(time.process_time() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}
    lanes_x = med["sequential"] / med["lanes"]
    call_x = med["iri"] / med["lanes"]
    print(describe())
    print(f"E1926 on {args.samples:,} samples, one thread, CPU time, median of {args.repeat}:")
    print("| path | CPU time [ms] | M samples/s |")
    print("|---|---:|---:|")
    for k in cases:
        print(f"| {k} | {1e3 * med[k]:.1f} | {args.samples / med[k] / 1e6:.0f} |")
    print(f"lanes / sequential: {lanes_x:.2f}x (guard >= {args.min_lanes}); "
          f"iri / lanes: {call_x:.2f}x (guard <= {args.max_call}); "
          f"IRI lanes vs sequential: {rel:.1e} relative")
    failed = []
    if rel > 1e-12:
        failed.append(f"lanes and sequential IRI differ by {rel:.1e} relative (> 1e-12)")
    if lanes_x < args.min_lanes:
        failed.append(f"lane kernel only {lanes_x:.2f}x the sequential recursion")
    if call_x > args.max_call:
        failed.append(f"iri takes {call_x:.2f}x the lane kernel")
    for msg in failed:
        print(f"smoke benchmark: {msg}", file=sys.stderr)
    return 1 if failed and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
