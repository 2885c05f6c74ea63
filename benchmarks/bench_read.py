"""Benchmark: reading an ERD text file, and reading it plus its segment report.

Writes a realistic two-channel ERD file (elevations in mm with 3 decimals, as in
``src/jointride/data/example_jcp.erd``) into a temporary directory, then measures,
each in a fresh subprocess (so that peak RSS is per measurement), medians of:

* ``pandas.read_csv`` (C engine, ``sep=r"\\s+"``) on the data block alone: the baseline;
* ``pyarrow.csv.read_csv`` on the data block, if pyarrow is importable;
* ``read_erd`` through the reference pandas path (the reader before the fast parser);
* ``read_erd`` (compiled parallel parser);
* ``read_erd`` + ``roughness_report(profile, segment_length=100.0, psi=False,
  continuous_window=None)`` (segment report; PSI and continuous IRI are off).

Usage::

    .venv/bin/python benchmarks/bench_read.py [--samples N] [--repeat R]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)

KINDS = ["pandas", "pyarrow", "erd_pandas_path", "erd_fast", "erd_fast_report"]
LABELS = {
    "pandas": "pandas.read_csv, data block only (baseline)",
    "pyarrow": "pyarrow.csv.read_csv, data block only",
    "erd_pandas_path": "read_erd, reference pandas path (before)",
    "erd_fast": "**read_erd (compiled parser)**",
    "erd_fast_report": "**read_erd + segment report (100 m)**",
}


def _header_lines(path: str) -> int:
    with open(path, "rb") as fh:
        for i, line in enumerate(fh):
            if line.strip() == b"END":
                return i + 1
    raise SystemExit("no END line")


def _run(kind: str, path: str, small: str) -> None:
    """Child: warm up on a small file, then time ``kind`` once on ``path``; print JSON."""
    import pandas as pd

    from jointride.io import blocks as text
    from jointride.io import read_erd
    from jointride.profiles.reports import roughness_report

    def pandas_block(p: str) -> np.ndarray:
        return pd.read_csv(
            p, skiprows=_header_lines(p), header=None, sep=r"\s+", dtype=np.float64,
            engine="c", keep_default_na=False, na_values=text.NA_TOKENS,
            skip_blank_lines=False,
        ).to_numpy()

    def pyarrow_block(p: str) -> np.ndarray:
        from pyarrow import csv

        table = csv.read_csv(
            p,
            read_options=csv.ReadOptions(
                skip_rows=_header_lines(p), autogenerate_column_names=True
            ),
            parse_options=csv.ParseOptions(delimiter=" "),
        )
        return np.column_stack([c.to_numpy() for c in table.columns])

    def erd_pandas(p: str) -> object:
        text._FAST_SEPS = ()  # type: ignore[assignment]
        return read_erd(p)

    def report(p: str) -> object:
        prof = read_erd(p)
        return roughness_report(prof, segment_length=100.0, psi=False, continuous_window=None)

    fn = {
        "pandas": pandas_block, "pyarrow": pyarrow_block, "erd_pandas_path": erd_pandas,
        "erd_fast": read_erd, "erd_fast_report": report,
    }[kind]
    fn(small)  # imports, numba cache load, first-call costs
    base = _rss_reset()
    t0 = time.perf_counter()
    fn(path)
    dt = time.perf_counter() - t0
    print(json.dumps({"time": dt, "rss_growth_mb": (_rss_peak() - base) / 1024.0}))


def _status_kb(field: str) -> int | None:
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def _rss_reset() -> float:
    """Current RSS [KiB]; resets the kernel's peak-RSS mark (VmHWM) to it if possible.

    ``ru_maxrss`` is not used: Linux keeps it across ``exec``, so a child would start
    with the parent's peak (the parent holds the generated profile).
    """
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        pass
    rss = _status_kb("VmRSS")
    return float(rss) if rss is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def _rss_peak() -> float:
    """Peak RSS since :func:`_rss_reset` [KiB]."""
    hwm = _status_kb("VmHWM")
    return float(hwm) if hwm is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def _write_file(directory: str, n: int) -> tuple[str, str, float]:
    from jointride.io import write_erd
    from jointride.profile import Profile

    rng = np.random.default_rng(7)
    # random-walk profile [m], rounded to 0.001 mm as in the example file
    y = np.cumsum(rng.normal(scale=2e-5, size=(n, 2)), axis=0)
    y -= y.mean(axis=0)
    y = np.round(y * 1e3, 3) / 1e3
    path = os.path.join(directory, "bench.erd")
    t0 = time.perf_counter()
    write_erd(Profile(y, 0.025, ["LWP", "RWP"]), path)
    t_write = time.perf_counter() - t0
    small = os.path.join(directory, "small.erd")
    write_erd(Profile(y[:2000], 0.025, ["LWP", "RWP"]), small)
    return path, small, t_write


def _machine() -> str:
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import numba
    import pandas

    return (
        f"{cpu}, {os.cpu_count()} cores, numba threads {numba.get_num_threads()}; Python "
        f"{platform.python_version()}, numpy {np.__version__}, pandas {pandas.__version__}, "
        f"numba {numba.__version__}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--file", help=argparse.SUPPRESS)
    ap.add_argument("--small", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if not args.child:
        print(describe(), flush=True)
    if args.child:
        _run(args.child, args.file, args.small)
        return
    try:
        import pyarrow  # noqa: F401

        kinds = KINDS
    except ImportError:
        kinds = [k for k in KINDS if k != "pyarrow"]
        print("pyarrow is not installed: its row is skipped", file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        path, small, t_write = _write_file(tmp, args.samples)
        size_mb = os.path.getsize(path) / 1e6
        data_mb = args.samples * 2 * 8 / 2**20
        results: dict[str, list[dict[str, float]]] = {k: [] for k in kinds}
        for _ in range(args.repeat):  # interleaved, so that load changes hit every kind
            for kind in kinds:
                out = subprocess.run(
                    [sys.executable, __file__, "--child", kind, "--file", path, "--small", small],
                    check=True, capture_output=True, text=True,
                )
                results[kind].append(json.loads(out.stdout.strip().splitlines()[-1]))
    base = statistics.median(r["time"] for r in results["pandas"])
    print(f"\nFile: {args.samples:,} samples x 2 channels, {size_mb:.1f} MB of text; data "
          f"n x nchan x 8 B = {data_mb:.1f} MiB; write_erd took {t_write:.2f} s.")
    print(f"Median of {args.repeat} runs, each in a fresh process after a warm-up on a "
          "2000-sample file.\n")
    best_base = min(r["time"] for r in results["pandas"])
    print("| method | median [s] | MB/s (text) | M samples/s | x pandas | best [s] | best "
          "x pandas | peak RSS growth [MiB] | / data size |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for kind in kinds:
        t = statistics.median(r["time"] for r in results[kind])
        tb = min(r["time"] for r in results[kind])
        rss = statistics.median(r["rss_growth_mb"] for r in results[kind])
        print(f"| {LABELS[kind]} | {t:.3f} | {size_mb / t:.0f} | {args.samples / t / 1e6:.1f} | "
              f"{base / t:.2f} | {tb:.3f} | {best_base / tb:.2f} | {rss:.0f} | "
              f"{rss / data_mb:.2f} |")
    print(f"\nMachine: {_machine()}")
    print("times [s] per run: " + "; ".join(
        f"{k}: " + ", ".join(f"{r['time']:.2f}" for r in results[k]) for k in kinds
    ))


if __name__ == "__main__":
    main()
