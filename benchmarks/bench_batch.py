"""Benchmark: a network batch, ``jointride iri --parquet`` over many 1 km ERD files.

Writes ``--files`` ERD files (default 1,000) of ``--length`` metres (default 1 km), two
wheel paths at 25 mm, elevations in mm with 3 decimals (as LTPP/ProVAL exports), into a
temporary directory, then times, each as a fresh ``python -m jointride.cli`` (or parse)
process from start to exit, medians over ``--repeat`` runs:

* ``iri --workers 1 --parquet``: one process, the serial baseline;
* ``iri --workers 2 --parquet``: two worker processes (goal: >= 1.8x the serial rate);
* ``parse --workers 2``: only reading the same files with the project's fastest reader
  (``read_erd``, the compiled parser) in two worker processes through the same driver;
  the floor a batch cannot beat (goal: ``iri --workers 2`` within 1.5x of it);
* ``iri --scheduler``: the same on a local Dask cluster of 2 worker processes with one
  thread each (started before the timing, so warm); ``--no-dask`` skips it.

Every ``iri`` run uses the default report (segments, continuous IRI, PSI from jerk); a
warm-up run on a few files first fills the compiled-kernel cache.  Prints files/s, MB/s
of ERD text, the ratios against the goals, and the machine (CPU, cores, numpy and the
BLAS threadpools from threadpoolctl).

``--baseline-src DIR`` times every configuration also with the package sources in
``DIR`` (e.g. the ``src`` of a ``git worktree`` of another commit), the two trees run
alternately, so a change in the machine's load falls on both; the table then has a
column per tree and the ratios are given for each.  The load average (1 minute) is
printed before and after each configuration.

``--command`` times another many-file command on the same files instead of ``iri``
(e.g. ``--command psd``, ``--command profilograph``, ``--command "straightedge
--threshold 3mm"``, ``--command "grind --threshold 2.5m/km"``): the same driver, so the
same 1 -> 2 worker speed-up is expected where the analysis, not start-up, dominates.

Usage::

    PYTHONPATH=src .venv/bin/python benchmarks/bench_batch.py [--files N] [--repeat R]
        [--length M] [--no-dask] [--command "psd"] [--baseline-src OTHER/src]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def write_files(directory: Path, n: int, length: float, spacing: float = 0.025) -> list[str]:
    """``n`` two-channel ERD files: a random-walk road plus 4.5 m slabs with faults."""
    from jointride.io import write_erd
    from jointride.profile import Profile

    rng = np.random.default_rng(20261215)
    m = int(round(length / spacing)) + 1
    x = np.arange(m) * spacing
    slab = np.floor(x / 4.5)
    paths = []
    for i in range(n):
        walk = np.cumsum(rng.normal(0.0, 2e-4, (m, 2)), axis=0)  # [m]
        faults = rng.normal(0.0, 1.5e-3, (int(slab[-1]) + 1, 2))[slab.astype(int)]  # [m]
        elevation = walk - walk.mean(axis=0) + faults
        path = directory / f"run{i:05d}.erd"
        write_erd(Profile(elevation, spacing, ["left", "right"]), path)
        paths.append(str(path))
    return paths


class ReadOnly:
    """The parse-only job: read the file with the compiled reader, return its size."""

    def __call__(self, path: str) -> int:
        from jointride.io import read_erd

        return int(read_erd(path).elevation.size)


def _parse_child(list_file: str, workers: int) -> None:
    from jointride.batch import process_files

    paths = Path(list_file).read_text().split("\n")
    res = process_files(paths, ReadOnly(), workers=workers, keep=False)
    if res.failures:
        raise SystemExit(f"parse failures: {res.failures[:3]}")


def _timed(cmd: list[str], env: dict[str, str]) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                          text=True, check=False)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd[:6])} ... exited {proc.returncode}:\n{proc.stderr}")
    return dt


#: Files of the warm-up run: a batch of this many runs on the compiled kernels
#: (jointride.batch.COMPILED_MIN_FILES), so their cache is filled before the timing.
COMPILED_MIN = 8


def _load() -> str:
    """The 1-minute load average, or "?" where the OS has none."""
    try:
        return f"{os.getloadavg()[0]:.2f}"
    except OSError:
        return "?"


def machine() -> list[str]:
    """CPU model, cores, Python, numpy, and the BLAS/OpenMP threadpools."""
    lines = [describe()]
    with contextlib.suppress(Exception):
        import scipy.linalg  # noqa: F401  (loads scipy's BLAS too)
        from threadpoolctl import threadpool_info

        for info in threadpool_info():
            lines.append(f"  threadpool: {info.get('internal_api')} {info.get('version')} "
                         f"({info.get('user_api')}, {info.get('num_threads')} threads, "
                         f"{os.path.basename(info.get('filepath', ''))})")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--files", type=int, default=1000, help="ERD files [default 1000]")
    ap.add_argument("--length", type=float, default=1000.0, help="file length [m]")
    ap.add_argument("--repeat", type=int, default=3, help="runs per configuration")
    ap.add_argument("--no-dask", action="store_true", help="skip the Dask cluster run")
    ap.add_argument("--command", default="iri",
                    help="the command and its options [default: iri]")
    ap.add_argument("--baseline-src", default=None, metavar="DIR",
                    help="also time the package sources in DIR, alternately")
    ap.add_argument("--parse-child", nargs=2, metavar=("LIST", "WORKERS"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.parse_child:
        _parse_child(args.parse_child[0], int(args.parse_child[1]))
        return

    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = os.pathsep.join([src, *filter(None, [env.get("PYTHONPATH")])])
    sys.path.insert(0, src)
    tmp = Path(tempfile.mkdtemp(prefix="jointride-bench-batch-"))
    cluster = None
    try:
        t0 = time.perf_counter()
        (tmp / "runs").mkdir()
        paths = write_files(tmp / "runs", args.files, args.length)
        mb = sum(os.path.getsize(p) for p in paths) / 1e6
        n_samples = int(round(args.length / 0.025)) + 1
        print(f"{args.files} ERD files x {args.length:g} m, 2 channels, 25 mm "
              f"({n_samples} rows each), {mb:.1f} MB in all; written in "
              f"{time.perf_counter() - t0:.1f} s")
        list_file = tmp / "files.txt"
        list_file.write_text("\n".join(paths))
        py = sys.executable
        cli = [py, "-m", "jointride.cli", *args.command.split()]
        name = args.command.split()[0]
        out = tmp / "pq"

        def iri(*extra: str) -> list[str]:
            return [*cli, *paths, "--parquet", str(out), "--quiet", *extra]

        trees = {"this tree": env}
        if args.baseline_src:
            base_env = dict(env)
            base_env["PYTHONPATH"] = os.pathsep.join(
                [str(Path(args.baseline_src).resolve()),
                 *filter(None, [os.environ.get("PYTHONPATH")])])
            trees = {"baseline": base_env, "this tree": env}
        for tree_env in trees.values():  # compile/cache the kernels of each tree
            _timed([*cli, *paths[:COMPILED_MIN], "--workers", "1", "--quiet"], tree_env)
        configs: dict[str, list[str]] = {
            f"{name} --workers 1 --parquet": iri("--workers", "1"),
            f"{name} --workers 2 --parquet": iri("--workers", "2"),
            f"{name} (default workers) --parquet": iri(),
            "parse only, 2 workers (read_erd)": [py, __file__, "--parse-child",
                                                 str(list_file), "2"],
        }
        if not args.no_dask:
            try:
                from distributed import LocalCluster
            except ImportError:
                print("dask.distributed not installed: no cluster run")
            else:
                cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=":0",
                                       silence_logs=50, env={"PYTHONPATH": env["PYTHONPATH"]})
                configs[f"{name} --scheduler (local Dask, 2 workers)"] = iri(
                    "--scheduler", cluster.scheduler_address)
        times: dict[str, dict[str, float]] = {t: {} for t in trees}
        loads: dict[str, str] = {}
        for label, cmd in configs.items():
            runs: dict[str, list[float]] = {t: [] for t in trees}
            before = _load()
            for _ in range(args.repeat):
                for tree, tree_env in trees.items():
                    if tree == "baseline" and "--scheduler" in cmd:
                        continue  # the cluster's workers import this tree
                    shutil.rmtree(out, ignore_errors=True)
                    runs[tree].append(_timed(cmd, tree_env))
            loads[label] = f"{before} -> {_load()}"
            for tree in trees:
                if runs[tree]:
                    times[tree][label] = statistics.median(runs[tree])
        print()
        names = list(trees)
        print(f"| run | {' | '.join(f'{t}: median [s]' for t in names)} | files/s | MB/s "
              f"| load avg (1 min) | (runs: {args.repeat}) |")
        print("|---|" + "---:|" * (len(names) + 2) + "---|---|")
        mine = times["this tree"]
        for label in configs:
            cells = " | ".join(f"{times[t][label]:.2f}" if label in times[t] else "-"
                               for t in names)
            t = mine[label]
            print(f"| {label} | {cells} | {args.files / t:.1f} | {mb / t:.1f} "
                  f"| {loads[label]} | |")
        for tree in names:
            w1 = times[tree][f"{name} --workers 1 --parquet"]
            w2 = times[tree][f"{name} --workers 2 --parquet"]
            auto = times[tree][f"{name} (default workers) --parquet"]
            parse = times[tree]["parse only, 2 workers (read_erd)"]
            print()
            print(f"[{tree}] speed-up, 2 workers over 1: {w1 / w2:.2f}x (goal >= 1.8x); "
                  f"default workers / --workers 1: {auto / w1:.2f}x (goal <= 1.0x)")
            print(f"[{tree}] {name} --workers 2 / parse only on 2 workers: "
                  f"{w2 / parse:.2f}x (goal for iri <= 1.5x)")
        dask = mine.get(f"{name} --scheduler (local Dask, 2 workers)")
        if dask is not None:
            w2 = mine[f"{name} --workers 2 --parquet"]
            print(f"Dask / --workers 2: {dask / w2:.2f}x; overhead "
                  f"{(dask - w2) / args.files * 1e3:+.1f} ms per file")
        print()
        print("\n".join(machine()))
        print("(times include process start-up and the worker pool's; a busy machine "
              "inflates them)")
    finally:
        if cluster is not None:
            cluster.close()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
