"""Benchmark: reading and writing a TxDOT PRO file, against pandas on the same rows.

Writes a two-path PRO file (integer mil elevations, 3 in interval, GPS on the
first row, CRLF) of ``--km`` kilometres into a temporary directory, then prints
the median over ``--repeat`` runs of:

* ``pandas.read_csv`` of the data rows alone (``skiprows=5``, 8 named columns): the baseline;
* ``read_pro`` (streamed in ``CHUNK_BYTES`` chunks: row-width check of every line + the
  same pandas parse + header fields), and its peak traced memory (tracemalloc) beside
  the elevations it returns;
* ``write_pro`` of the profile read.

Timings depend on the machine's load: re-run on a quiet machine before quoting them.

Usage::

    .venv/bin/python benchmarks/bench_pro.py [--km 12] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.io.pro import read_pro, write_pro

HEADER = ("HEAD3,12182015,14,227,SH0130 ,0000 +00.000,K1\r\n"
          "CMET3,Bench,,,,200.0,000000000,01012024\r\n"
          "Bench,mil,LR,3,i\r\n30.4,-97.5,600,0,45\r\nbenchmark\r\n")


def make_file(path: Path, km: float, seed: int = 0) -> int:
    """Write ``km`` kilometres of a random-walk PRO file; return the number of rows."""
    n = int(km * 1000 / (3 * 0.0254))
    rng = np.random.default_rng(seed)
    mils = np.cumsum(rng.integers(-30, 31, size=(n, 2)), axis=0)
    rows = [f"{a},{b},0" for a, b in mils]
    rows[0] += ",30.4,-97.5,600,0,45"
    path.write_bytes((HEADER + "\r\n".join(rows) + "\r\n").encode("latin-1"))
    return n


def median_time(func, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--km", type=float, default=12.0, help="profile length [km]")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "bench.PRO"
        n = make_file(src, args.km)
        size = src.stat().st_size / 1e6
        baseline = median_time(lambda: pd.read_csv(src, skiprows=5, header=None,
                                                   names=range(8)), args.repeat)
        read = median_time(lambda: read_pro(src), args.repeat)
        tracemalloc.start()
        profile = read_pro(src)
        peak = tracemalloc.get_traced_memory()[1] / 1e6
        tracemalloc.stop()
        write = median_time(lambda: write_pro(profile, Path(tmp) / "out.PRO"), args.repeat)
    print(f"PRO file: {args.km:g} km, {n} rows, {size:.1f} MB; median of {args.repeat}")
    print("| step | time [s] |\n| --- | --- |")
    print(f"| pandas.read_csv, data rows only (baseline) | {baseline:.3f} |")
    print(f"| read_pro | {read:.3f} |")
    print(f"read_pro peak traced memory {peak:.0f} MB; the elevations returned "
          f"{profile.elevation.nbytes / 1e6:.0f} MB; the file {size:.1f} MB")
    print(f"| write_pro | {write:.3f} |")


if __name__ == "__main__":
    main()
