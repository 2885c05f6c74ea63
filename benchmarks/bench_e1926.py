"""Benchmark of the ASTM E1926 IRI kernels on one long profile.

Usage::

    python benchmarks/bench_e1926.py [--samples N] [--repeat R] [--spacing DX]

Times (median of R runs after one warm-up run) of

* the straightforward Python/NumPy loop (``suspension_rate_reference``), on a slice,
  scaled per sample;
* ``scipy.signal.lfilter`` on the equivalent transfer function (slope -> suspension
  rate), slope + lfilter + abs + sum, checked against the reference first;
* the exact blocked numpy path (``engine="numpy"``, what small work uses);
* the sequential numba kernel (``abs_rate_sum(..., fast=False)``);
* the chunked kernel on one core and on all cores (``threads=1`` / default), side
  by side with the sequential kernel in the same run (the "x sequential" column);
  block sums with 10 m blocks; a strided view;
* the jerk (PSI) kernels, sequential and chunked;
* with ``--lane-table 4,8,16`` (only): ``jointride.iri`` and the chunked kernel against
  the plain compiled sequential recursion, interleaved in one process per lane count
  (``JOINTRIDE_E1926_LANES``), on one core and on all cores, with the load average
  beside each row (re-measured above ``--max-load``), the CPU model, its vector
  features and the library versions;
* with ``--kernel-table`` (only): the sequential kernel, the LLVM-IR lane kernel and its
  SIMD fallback in plain numba (``_chunked_fb``, what runs when the IR does not compile),
  totals and 10 m block sums, interleaved in one process, on one core and on all cores,
  with the load average before and after each row;
* with ``--lanes 16,32``: the chunked kernel rebuilt (uncached) with other numbers of
  interleaved lanes (multiples of 4), to choose ``LANES`` on a quiet machine;
* with ``--against REV``: the chunked kernel of git revision ``REV`` (its
  ``_kernel_jit.py`` rebuilt, uncached) and today's, interleaved run by run on one
  core and on all cores (medians of wall-clock and, on one core, of CPU time), with
  the ratio new / old: how a kernel change is judged on a busy machine;

and prints a markdown table of M samples/s and the ratios to the lfilter baseline
and to the sequential kernel, peak memory for a 10 M-sample profile, and the machine.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
import types

import numba
import numpy as np
import scipy
import scipy.signal
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.model.roughness import random_profile
from jointride.profiles import jerk
from jointride.standards import _kernel as K
from jointride.standards import _kernel_jit
from jointride.standards.e1926 import (
    base_samples,
    initial_state,
    profile_slope,
    suspension_rate_reference,
    transition_matrices,
)


def machine() -> str:
    """:func:`machine.describe` (CPU, vector features, lanes, versions) and numba's threads."""
    return (f"{describe()}; numba threads {numba.get_num_threads()} "
            f"({numba.threading_layer() if _ran_parallel else '-'})")


_ran_parallel = False


def median_time(fn, repeat: int) -> float:
    fn()  # warm-up (compilation, page faults)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def long_profile(n: int, dx: float, seed: int = 0) -> np.ndarray:
    """ISO 8608-like (w = 2) profile: a random walk [m]; cheap for 10^8 samples."""
    rng = np.random.default_rng(seed)
    y = rng.standard_normal(n)
    y *= np.sqrt(64e-6 * dx) * 2.0  # ~ class B
    np.cumsum(y, out=y)
    return y


def kernel_variant(lanes: int, src: str | None = None, name: str = "") -> types.ModuleType:
    """The compiled kernels rebuilt from their source with ``LANES = lanes`` (no cache).

    ``src``: the source of another version of ``_kernel_jit.py`` (default: today's).
    """
    if src is None:
        src = open(_kernel_jit.__file__).read()
    src = src.replace("cache=True", "cache=False").replace("LANES = 16", f"LANES = {lanes}")
    src = src.replace("LANES, _CACHE = _lanes_choice()", f"LANES, _CACHE = {lanes}, False")
    src = src.replace("if (_kernel.LANES", "if False and (_kernel.LANES")
    src = src.replace("if (_kernel.TILE", "if False and (_kernel.TILE")
    src = src.replace("from . import _kernel\n", "")
    src = src.replace("from ..errors import", "from jointride.errors import")
    mod = types.ModuleType(name or f"kernel_lanes_{lanes}")
    exec(compile(src, mod.__name__, "exec"), mod.__dict__)
    return mod


def interleaved(fns: dict, repeat: int, clock=time.perf_counter) -> dict[str, float]:
    """Median time of each function, timed in turn within each repetition (load drifts
    affect all of them alike); one warm-up call each first."""
    for fn in fns.values():
        fn()
    times: dict[str, list[float]] = {key: [] for key in fns}
    for _ in range(repeat):
        for key, fn in fns.items():
            t0 = clock()
            fn()
            times[key].append(clock() - t0)
    return {key: statistics.median(v) for key, v in times.items()}


def against_revision(rev: str) -> types.ModuleType:
    """The compiled kernels of git revision ``rev`` (``_kernel_jit.py`` from ``git show``)."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    src = subprocess.run(
        ["git", "show", f"{rev}:src/jointride/standards/_kernel_jit.py"],
        cwd=root, capture_output=True, text=True, check=True,
    ).stdout
    return kernel_variant(16, src, name=f"kernel_{rev}")


def lfilter_model(dx: float):
    """(b, a) of slope -> rate, r[i] = C (ST z + PR s[i]): ss2tf(ST, PR, C ST, C PR)."""
    st, pr = transition_matrices(dx)
    c = np.array([[1.0, 0.0, -1.0, 0.0]])
    b, a = scipy.signal.ss2tf(st, pr[:, None], c @ st, c @ pr[:, None])
    return b[0], a


def lfilter_abs_sum(y, dx, b, a, zi_unit):
    s = profile_slope(y, dx)
    s0 = initial_state(y, dx)[0]
    # z0 = [s0, 0, s0, 0] is the model's steady state on a constant slope s0
    r, _ = scipy.signal.lfilter(b, a, s, zi=zi_unit * s0)
    return np.abs(r).sum()


def peak_memory_mb(n: int, dx: float) -> dict[str, float]:
    """Peak RSS growth [MB] of each method on an n-sample profile (fresh maxima)."""
    out = {}
    st, pr = transition_matrices(dx)
    warm = long_profile(4_000_000, dx, seed=4)  # load the compiled kernels and thread pool
    K.abs_rate_sum(warm, dx, st, pr, initial_state(warm, dx), engine="jit")
    K.abs_rate_block_sums(warm, dx, st, pr, initial_state(warm, dx), 400, engine="jit")
    del warm
    y = long_profile(n, dx, seed=3)
    z0 = initial_state(y, dx)
    b, a = lfilter_model(dx)
    zi = scipy.signal.lfilter_zi(b, a)
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    K.abs_rate_sum(y, dx, st, pr, z0, engine="jit")
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out["fast kernel (total)"] = after - base
    K.abs_rate_block_sums(y, dx, st, pr, z0, 400, engine="jit")
    after2 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out["fast kernel (10 m blocks)"] = after2 - base
    lfilter_abs_sum(y, dx, b, a, zi)
    after3 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out["lfilter (slope, rate, abs temporaries)"] = after3 - base
    out["profile itself"] = y.nbytes / 2**20
    return out


def load() -> float:
    """One-minute load average of the machine (``uptime``). [-]"""
    return os.getloadavg()[0]


def lane_row(n: int, dx: float, rep: int, threads: int) -> str:
    """One row of the lane table, for the lanes of this process (``JOINTRIDE_E1926_LANES``).

    Interleaved medians (wall clock) of the plain compiled sequential recursion
    (``_abs_rate_sum_seq``), the chunked kernel alone (``abs_rate_sum``) and
    ``jointride.iri`` (checks, initial state and kernel) on one ``n``-sample profile.
    """
    import jointride

    numba.set_num_threads(threads)  # jointride.iri uses them all
    y = long_profile(n, dx)
    st, pr = transition_matrices(dx)
    z0 = initial_state(y, dx)
    prep = K._prepare(y, dx, st, pr, z0)
    nint = n - prep[1]
    ntask, w = K.plan_tasks(nint, st, threads)
    seq = _kernel_jit._abs_rate_sum_seq
    fns = {
        "seq": lambda: seq(*prep),
        "kernel": lambda: K.abs_rate_sum(y, dx, st, pr, z0, threads=threads, engine="jit"),
        "iri": lambda: jointride.iri(y, dx),
    }
    want = seq(*prep)[0]
    got = K.abs_rate_sum(y, dx, st, pr, z0, threads=threads, engine="jit")[0]
    before = load()
    med = interleaved(fns, rep)
    after = load()
    return (f"| {_kernel_jit.LANES} | {ntask} x {_kernel_jit.LANES} | "
            f"{med['seq'] / med['iri']:.2f} | {med['seq'] / med['kernel']:.2f} | "
            f"{med['iri'] / med['kernel']:.2f} | {nint / med['seq'] / 1e6:.0f} | "
            f"{nint / med['iri'] / 1e6:.0f} | {abs(got / want - 1):.1e} | "
            f"{before:.1f} / {after:.1f} |")


def lane_table(lanes: list[int], n: int, dx: float, rep: int, max_load: float,
               tries: int) -> None:
    """The lane table: one fresh process per lane count (``JOINTRIDE_E1926_LANES``), each
    timing the sequential recursion, the kernel and ``jointride.iri`` side by side; a row
    measured above ``max_load`` is measured again (up to ``tries`` times, the lowest-load
    one kept)."""
    print(f"# E1926 lanes on this CPU: {n:,} samples at {dx} m, medians of {rep} "
          f"interleaved runs\n")
    print(describe() + "\n")
    print("| lanes | threads x lanes | iri x sequential | kernel x sequential | "
          "iri / kernel | sequential M/s | iri M/s | rel. diff. | load before / after |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|---|")
    for threads in sorted({1, numba.get_num_threads()}):
        for lanes_n in lanes:
            best = None
            for _ in range(max(tries, 1)):
                env = dict(os.environ, JOINTRIDE_E1926_LANES=str(lanes_n))
                out = subprocess.run(
                    [sys.executable, __file__, "--lane-row", "--samples", str(n),
                     "--spacing", str(dx), "--repeat", str(rep), "--threads", str(threads)],
                    capture_output=True, text=True, env=env, check=True,
                ).stdout.strip().splitlines()[-1]
                ld = float(out.rsplit("|", 2)[1].split("/")[1])
                if best is None or ld < best[0]:
                    best = (ld, out)
                if ld <= max_load:
                    break
                time.sleep(20)
            assert best is not None
            print(best[1], flush=True)
    print("\nRatios are wall-clock medians measured in the same process; "
          "load = one-minute load average (uptime) before / after the row.")


def kernel_table(n: int, dx: float, rep: int, blocks: tuple[int, ...] = (1, 400)) -> None:
    """The chunked E1926 kernels against the sequential one, in this process.

    For 1 thread and for all threads: wall-clock medians of ``rep`` runs of the
    sequential kernel (``_abs_rate_sum_seq``, ``_abs_rate_block_seq``), the LLVM-IR lane
    kernel (``_chunked_one`` / ``_chunked``) and the SIMD fallback (``_chunked_fb_one`` /
    ``_chunked_fb``), each on the total and on blocks of each of ``blocks`` intervals,
    timed in turn within each run; ratios to the sequential kernel of the same run (the
    total to its total, block sums to its block sums), the largest relative difference
    to it (totals; blocks of the last size) and the one-minute load average before / after.
    """
    global _ran_parallel
    y = long_profile(n, dx)
    st, pr = transition_matrices(dx)
    base = K._prepare(y, dx, st, pr, initial_state(y, dx))
    nint = n - base[1]
    jit = _kernel_jit
    kinds = (0, *blocks)
    print(f"# E1926 chunked kernels: {n:,} samples at {dx} m ({n * dx / 1000:.0f} km), "
          f"medians of {rep} interleaved runs\n")
    print("| threads | kernel | threads x lanes | total x sequential | "
          + " | ".join(f"blocks of {b} x sequential" for b in blocks)
          + " | total M/s | rel. diff. (total, blocks) | load before / after |")
    print("|---:|---|---|" + "---:|" * (len(kinds) + 2) + "---|")
    for threads in sorted({1, numba.get_num_threads()}):
        outs = {(key, b): np.zeros(-(-nint // b)) for key in ("seq", "ir", "fb") for b in blocks}

        def seq_run(blk, outs=outs):
            if blk == 0:
                return jit._abs_rate_sum_seq(*base)[0]
            outs[("seq", blk)][:] = 0.0
            return jit._abs_rate_block_seq(*base, blk, outs[("seq", blk)])

        fns = {("seq", blk): (lambda blk=blk: seq_run(blk)) for blk in kinds}
        lanes = {"seq": "1 x 1"}
        for key, lanes_n, pool, one in (("ir", jit.LANES, jit._chunked, jit._chunked_one),
                                         ("fb", jit.FALLBACK_LANES, jit._chunked_fb,
                                          jit._chunked_fb_one)):
            ntask, w = K.plan_tasks(nint, st, threads, lanes_n)
            lanes[key] = f"{ntask} x {lanes_n}"
            for blk in kinds:
                def run(key=key, ntask=ntask, w=w, blk=blk, pool=pool, one=one, outs=outs):
                    out = outs[(key, blk)] if blk else np.zeros(1)
                    out[:] = 0.0
                    if ntask > 1:
                        return pool(*base, ntask, w, blk, out)
                    return one(*base, w, blk, out)
                fns[(key, blk)] = run
            _ran_parallel = _ran_parallel or ntask > 1
        want = fns[("seq", 0)]()
        for blk in blocks:
            fns[("seq", blk)]()
        diffs = {}
        for key in ("ir", "fb"):
            tot = fns[(key, 0)]()
            for blk in blocks:
                fns[(key, blk)]()
            last = blocks[-1]
            diffs[key] = (abs(tot / want - 1), float(np.max(
                np.abs(outs[(key, last)] - outs[("seq", last)]) / outs[("seq", last)])))
        before = load()
        med = interleaved(fns, rep)
        after = load()
        names = {"seq": "sequential", "ir": "LLVM-IR lanes (`_chunked`)",
                 "fb": "SIMD fallback (`_chunked_fb`)"}
        for key in ("seq", "ir", "fb"):
            ratios = " | ".join(f"{med[('seq', blk)] / med[(key, blk)]:.2f}" for blk in kinds)
            rel = "-" if key == "seq" else f"{diffs[key][0]:.1e}, {diffs[key][1]:.1e}"
            print(f"| {threads} | {names[key]} | {lanes[key]} | {ratios} | "
                  f"{nint / med[(key, 0)] / 1e6:.0f} | {rel} | {before:.1f} / {after:.1f} |",
                  flush=True)
    print(f"\n{machine()}")
    print("\nRatios are wall-clock medians measured in the same process; load = one-minute "
          "load average (os.getloadavg) before / after the row.")


def main(argv=None) -> int:
    global _ran_parallel
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=50_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--spacing", type=float, default=0.025)
    ap.add_argument("--loop-samples", type=int, default=200_000)
    ap.add_argument("--lanes", default="", help="e.g. 16,32: also time these LANES values")
    ap.add_argument("--against", default="", metavar="REV",
                    help="also time the chunked kernel of this git revision, interleaved")
    ap.add_argument("--memory-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--lane-table", default="", metavar="LANES",
                    help="e.g. 4,8,16: only the lane table (jointride.iri and the kernel "
                         "against the sequential recursion, one process per lane count)")
    ap.add_argument("--max-load", type=float, default=2.5,
                    help="re-measure a lane-table row above this load average")
    ap.add_argument("--tries", type=int, default=3, help="measurements per lane-table row")
    ap.add_argument("--kernel-table", action="store_true",
                    help="only the table of the sequential, LLVM-IR and SIMD fallback kernels")
    ap.add_argument("--lane-row", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--threads", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.lane_row:
        print(lane_row(args.samples, args.spacing, args.repeat,
                       args.threads or numba.get_num_threads()))
        return 0
    if args.kernel_table:
        kernel_table(args.samples, args.spacing, args.repeat)
        return 0
    if args.lane_table:
        lane_table([int(v) for v in args.lane_table.split(",") if v.strip()], args.samples,
                   args.spacing, args.repeat, args.max_load, args.tries)
        return 0
    if args.memory_only:  # run in a fresh process so ru_maxrss is not already at its peak
        for name, mb in peak_memory_mb(10_000_000, args.spacing).items():
            print(f"| {name} | {mb:.1f} |")
        return 0
    n, dx, rep = args.samples, args.spacing, args.repeat
    k = base_samples(dx)
    nint = n - k

    print(f"# E1926 kernel benchmark: {n:,} samples at {dx} m ({n * dx / 1000:.0f} km)\n")
    y = long_profile(n, dx)
    st, pr = transition_matrices(dx)
    z0 = initial_state(y, dx)
    rows = []

    # 1. straightforward Python loop, on a slice (ISO profile)
    m = min(args.loop_samples, n)
    ys = random_profile(m, dx, 64e-6, rng=1)
    t = median_time(lambda: np.abs(suspension_rate_reference(ys, dx)).sum(), max(1, rep // 2))
    rows.append(("Python/NumPy loop (reference)", (m - k) / t, f"{m:,}-sample slice"))

    # 2. lfilter, verified against the reference first
    b, a = lfilter_model(dx)
    zi = scipy.signal.lfilter_zi(b, a)
    ref_small = np.abs(suspension_rate_reference(ys, dx)).sum()
    lf_small = lfilter_abs_sum(ys, dx, b, a, zi)
    lf_err = abs(lf_small / ref_small - 1)
    t_lf = median_time(lambda: lfilter_abs_sum(y, dx, b, a, zi), rep)
    base_rate = nint / t_lf
    rows.append(("scipy.signal.lfilter (slope+filter+abs+sum)", base_rate,
                 f"rel. diff. to reference {lf_err:.1e}"))

    # 3. exact numpy path (small work), on a slice
    mnp = min(4_000_000, n)
    t = median_time(lambda: K.abs_rate_sum(y[:mnp], dx, st, pr, z0, engine="numpy"), rep)
    rows.append(("numpy blocked path (exact)", (mnp - k) / t, f"{mnp:,}-sample slice"))

    # 4. sequential numba
    jit = {"engine": "jit"}
    t_seq = median_time(lambda: K.abs_rate_sum(y, dx, st, pr, z0, fast=False, **jit), rep)
    seq_rate = nint / t_seq
    seq_total = K.abs_rate_sum(y, dx, st, pr, z0, fast=False, **jit)[0]
    rows.append(("numba sequential", seq_rate, "straightforward recursion"))

    # 5. fast kernel, one core and all cores
    ntask, w = K.plan_tasks(nint, st)
    t_first = time.perf_counter()
    fast_total = K.abs_rate_sum(y, dx, st, pr, z0, **jit)[0]
    t_first = time.perf_counter() - t_first
    _ran_parallel = ntask > 0
    t = median_time(lambda: K.abs_rate_sum(y, dx, st, pr, z0, threads=1, **jit), rep)
    rows.append(("numba chunked, one core", nint / t, f"1 thread x {K.LANES} lanes"))
    t = median_time(lambda: K.abs_rate_sum(y, dx, st, pr, z0, **jit), rep)
    rows.append(("**numba chunked (total), all cores**", nint / t,
                 f"{ntask} threads x {K.LANES} lanes, warm-up {w} ({w * dx:.0f} m); "
                 f"rel. diff. to sequential {abs(fast_total / seq_total - 1):.1e}"))
    t = median_time(lambda: K.abs_rate_block_sums(y, dx, st, pr, z0, 400, **jit), rep)
    rows.append(("numba chunked, 10 m block sums", nint / t, "block = 400"))
    t = median_time(lambda: K.abs_rate_block_sums(y, dx, st, pr, z0, 1, **jit), rep)
    rows.append(("numba chunked, block = 1 (rate per interval)", nint / t, "writes 8 B/sample"))
    two = np.empty((n, 2))
    two[:, 0] = y
    col = two[:, 0]
    t = median_time(lambda: K.abs_rate_sum(col, dx, st, pr, z0, **jit), rep)
    rows.append(("numba chunked, strided column view", nint / t, "no copy"))
    del two

    # 6. other numbers of lanes (uncached rebuilds of the same source)
    for lanes in [int(v) for v in args.lanes.split(",") if v.strip()]:
        mod = kernel_variant(lanes)
        prep = K._prepare(y, dx, st, pr, z0)
        for threads in (1, numba.get_num_threads()):
            g = threads * lanes
            if nint < g * K.MIN_CHUNK_WARMUPS * w:
                continue
            t = median_time(
                lambda m=mod, a=prep, nt=threads: m._chunked(*a, nt, w, 0, np.zeros(1)), rep
            )
            rows.append((f"numba chunked, LANES={lanes}, {threads} thread(s)", nint / t,
                         "rebuilt, not cached"))

    # 6b. today's chunked kernel against the one of another revision, interleaved
    if args.against:
        old = against_revision(args.against)
        prep = K._prepare(y, dx, st, pr, z0)
        for threads in sorted({1, numba.get_num_threads()}):
            if nint < threads * K.LANES * K.MIN_CHUNK_WARMUPS * w:
                continue
            for block, what in ((0, "total"), (400, "10 m block sums")):
                nb = -(-nint // block) if block else 1
                fns = {
                    "seq": lambda: K.abs_rate_sum(y, dx, st, pr, z0, fast=False, **jit),
                    "old": lambda m=old, nt=threads, b=block, nb=nb: m._chunked(
                        *prep, nt, w, b, np.zeros(nb)),
                    "new": lambda nt=threads, b=block, nb=nb: _kernel_jit._chunked(
                        *prep, nt, w, b, np.zeros(nb)),
                }
                old_v = fns["old"]()
                new_v = fns["new"]()
                if block == 0:
                    diff = abs(old_v / seq_total - 1), abs(new_v / seq_total - 1)
                    note = f"rel. diff. to sequential: old {diff[0]:.1e}, new {diff[1]:.1e}"
                else:
                    note = "block sums"
                clocks = [("wall", time.perf_counter)]
                if threads == 1:
                    clocks.append(("CPU", time.process_time))
                for cname, clock in clocks:
                    med = interleaved(fns, rep, clock)
                    rows.append((f"{args.against} chunked ({what}), {threads} thread(s), {cname}",
                                 nint / med["old"],
                                 f"x{med['seq'] / med['old']:.2f} of the sequential kernel "
                                 f"timed in the same loop; {note}"))
                    rows.append((f"**today's chunked ({what}), {threads} thread(s), {cname}**",
                                 nint / med["new"],
                                 f"x{med['old'] / med['new']:.2f} of {args.against}; "
                                 f"x{med['seq'] / med['new']:.2f} of the sequential kernel "
                                 f"timed in the same loop"))

    # 7. jerk (PSI) kernels
    model = jerk._jerk_setup(y, dx, jerk.PSI_SPEED, jerk.PSI_VEHICLE)
    t_js = median_time(lambda: K.jerk_square_sum(*model, fast=False, **jit), rep)
    t_jc = median_time(lambda: K.jerk_square_sum(*model, **jit), rep)
    rows.append(("jerk (PSI) sequential", (n - 1) / t_js, f"vehicle {jerk.PSI_VEHICLE}"))
    rows.append(("jerk (PSI) chunked, all cores", (n - 1) / t_jc,
                 f"x{t_js / t_jc:.2f} of the sequential jerk kernel"))

    print("| method | M samples/s | x lfilter | x sequential | note |")
    print("|---|---:|---:|---:|---|")
    for name, rate, note in rows:
        print(f"| {name} | {rate / 1e6:,.1f} | {rate / base_rate:.2f} | "
              f"{rate / seq_rate:.2f} | {note} |")
    print(f"\nMedian of {rep} runs after a warm-up; lfilter baseline {base_rate / 1e6:.1f} M/s.")
    print(f"First fast call in this process (compiled or loaded from cache): {t_first:.2f} s")

    print("\nPeak RSS growth on a 10 M-sample profile, fresh process [MB]:\n")
    print("| method | MB |")
    print("|---|---:|")
    mem = subprocess.run(
        [sys.executable, __file__, "--memory-only", "--spacing", str(dx)],
        capture_output=True, text=True, check=True,
    )
    print(mem.stdout.rstrip())
    print(f"\n{machine()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
