"""Start-up and end-to-end timings of the ``jointride`` command, in fresh processes.

Usage::

    PYTHONPATH=src python benchmarks/bench_startup.py [--repeat R] [--samples N]
        [--fortran PATH] [--cli "jointride"]

Every number is the median of ``R`` runs of a new process (wall time, as a user
waits for it):

* baselines: ``python -c pass`` and ``python -c "import numpy, scipy, pandas"``;
* ``jointride joint --json`` (the default joint case; warm: after one untimed run);
* ``jointride iri FILE`` on a 1 km two-channel ERD file (25 mm), **first run of a
  fresh install**: every repetition gets a new, empty ``NUMBA_CACHE_DIR`` (numba
  then ignores any cache next to the package), so nothing compiled is on disk; then
  the second run on that same cache;
* the one-time compilation of all kernels (``jointride.batch.warm_up``) and the
  same 1 km ``iri`` once the kernels are cached;
* end to end on a 10^6-sample two-channel ERD file (25 km at 25 mm): ``jointride
  iri FILE`` (kernels cached) and, with ``--fortran PATH`` or the environment
  variable ``JOINTRIDE_FORTRAN_IRI``, Sayers' reference program ``IRIMain.f`` (the
  copy in the GitHub repository freevryheid/iri) compiled in double precision with
  its array limit raised, on the same file, interleaved run by run.  The IRIs both
  print are compared.

To build the reference program (not part of this project; patch a copy): replace
``REAL*4`` by ``REAL*8``, raise ``MAXPNT = 60000`` to at least ``2 * N`` and
lengthen ``CHARACTER*32 FNAME``, then
``gfortran -O2 -std=legacy -fdefault-real-8 -fdefault-double-8 -o iri_dp IRIMain.f``.
It asks for the file name on standard input (given quoted: list-directed input
ends a value at ``/``).

The output is a markdown table for docs/performance.md.  Run on a quiet machine.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def run(cmd: list[str], env: dict[str, str] | None = None, stdin: str | None = None) -> float:
    """Wall time of one process [s]; raises if it fails."""
    t0 = time.perf_counter()
    proc = subprocess.run(
        cmd, env=env, input=stdin, capture_output=True, text=True, check=False
    )
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{shlex.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    return dt


def output(cmd: list[str], env: dict[str, str] | None = None, stdin: str | None = None) -> str:
    proc = subprocess.run(
        cmd, env=env, input=stdin, capture_output=True, text=True, check=True
    )
    return proc.stdout + proc.stderr


def median(fn: Callable[[], float], repeat: int) -> tuple[float, float, float]:
    """Median, min and max of ``repeat`` calls [s]."""
    times = [fn() for _ in range(repeat)]
    return statistics.median(times), min(times), max(times)


def write_erd(path: Path, n: int, seed: int) -> None:
    """Two-channel ERD file, 25 mm, elevations in mm (ISO 8608 class B-like)."""
    from jointride import Profile, write_profile
    from jointride.model.roughness import random_profile

    y = np.stack(
        [random_profile(n, 0.025, 64e-6, rng=seed), random_profile(n, 0.025, 64e-6, rng=seed + 1)],
        axis=1,
    )
    write_profile(Profile(y, 0.025, ["left", "right"]), path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--samples", type=int, default=1_000_000, help="end-to-end file length")
    ap.add_argument("--fortran", default=os.environ.get("JOINTRIDE_FORTRAN_IRI"),
                    help="compiled reference program (else $JOINTRIDE_FORTRAN_IRI)")
    ap.add_argument("--cli", default=None,
                    help='command to run jointride (default: "python -m jointride.cli")')
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    py = sys.executable
    cli = shlex.split(args.cli) if args.cli else [py, "-m", "jointride.cli"]
    rep = args.repeat
    rows: list[tuple[str, tuple[float, float, float]]] = []

    def row(name: str, fn: Callable[[], float], r: int = rep) -> None:
        res = median(fn, r)
        rows.append((name, res))
        print(f"{name}: {res[0]:.3f} s (min {res[1]:.3f}, max {res[2]:.3f})", file=sys.stderr)

    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        small = tmp / "one_km.erd"
        big = tmp / "e2e.erd"
        write_erd(small, 40_001, 1)
        write_erd(big, args.samples, 3)
        cache = tmp / "cache"  # the kernels' cache once compiled
        base_env = dict(os.environ)
        base_env.pop("JOINTRIDE_JIT", None)
        warm_env = {**base_env, "NUMBA_CACHE_DIR": str(cache)}

        row("python -c pass", lambda: run([py, "-c", "pass"]))
        row('python -c "import numpy, scipy, pandas"',
            lambda: run([py, "-c", "import numpy, scipy, pandas"]))
        run([*cli, "joint", "--json"], env=warm_env)
        row("jointride joint --json (warm)", lambda: run([*cli, "joint", "--json"], env=warm_env))

        firsts: list[float] = []
        seconds: list[float] = []
        for i in range(rep):
            fresh = {**base_env, "NUMBA_CACHE_DIR": str(tmp / f"fresh{i}")}
            firsts.append(run([*cli, "iri", str(small)], env=fresh))
            seconds.append(run([*cli, "iri", str(small)], env=fresh))
        it_first, it_second = iter(firsts), iter(seconds)
        row("jointride iri 1 km, first run (no compiled kernels)", lambda: next(it_first))
        row("jointride iri 1 km, second run", lambda: next(it_second))

        warm_code = "from jointride.batch import warm_up; warm_up(quiet=True)"
        t_compile = run([py, "-c", warm_code], env=warm_env)
        rows.append(("one-time compilation of all kernels (warm_up)", (t_compile,) * 3))
        print(f"compilation: {t_compile:.1f} s", file=sys.stderr)
        row("jointride iri 1 km, kernels cached", lambda: run([*cli, "iri", str(small)],
                                                             env=warm_env))

        label = f"jointride iri, {args.samples:,} samples x 2 channels (kernels cached)"
        fortran = args.fortran
        if fortran and not Path(fortran).is_file():
            print(f"--fortran {fortran}: no such file; skipping the reference program",
                  file=sys.stderr)
            fortran = None
        if fortran:
            stdin = f"'{big}'\n"
            ours, theirs = [], []
            for _ in range(rep):  # interleaved: same conditions for both
                ours.append(run([*cli, "iri", str(big)], env=warm_env))
                theirs.append(run([fortran], stdin=stdin))
            it_o, it_t = iter(ours), iter(theirs)
            row(label, lambda: next(it_o))
            row("reference Fortran program (IRIMain.f, -O2, REAL*8), same file",
                lambda: next(it_t))
            ref = re.findall(r"IRI of \S+\s*=\s*([\d.]+)", output([fortran], stdin=stdin))
            mine = re.findall(r"IRI \w+: ([\d.]+) m/km", output([*cli, "iri", str(big)],
                                                               env=warm_env))
            print(f"IRI [m/km] reference {ref}, jointride {mine}", file=sys.stderr)
        else:
            row(label, lambda: run([*cli, "iri", str(big)], env=warm_env))
            print("no --fortran / JOINTRIDE_FORTRAN_IRI: reference program skipped",
                  file=sys.stderr)

    print("\n| process | median [s] | min [s] | max [s] |")
    print("|---|---:|---:|---:|")
    for name, (med, lo, hi) in rows:
        print(f"| {name} | {med:.3f} | {lo:.3f} | {hi:.3f} |")
    print(f"\n{rep} runs each; Python {sys.version.split()[0]}, {os.cpu_count()} logical cores.")


if __name__ == "__main__":
    main()
