"""Cold single-file runs: ``jointride iri FILE --json`` in fresh processes, against Sayers' Fortran.

Usage::

    PYTHONPATH=src python benchmarks/bench_cold.py [--km 25] [--repeat 5]
        [--fortran PATH] [--against REV] [--engines] [--lengths 10,25,50,100]

For each length (two wheel paths at 25 mm, elevations in mm, ISO 8608 class B-like, an
ERD file as a profiler exports it) the cases below run interleaved, one fresh process
each, ``--repeat`` rounds, the order rotating from round to round (on a virtual machine
the first process after another program's ran up to 0.3 s slower, whichever it was); the
table gives medians of wall and CPU time (the process and its children) and the ratio to
the reference program measured in the same rounds:

* ``auto``: this tree's command as a user runs it;
* ``compiled`` (``--engines``): the same with ``JOINTRIDE_JIT=1`` (numba's kernels and
  the compiled parser for every length), and ``numpy`` with ``JOINTRIDE_JIT=0``: where
  the automatic choice should switch (:data:`jointride.standards._kernel.JIT_MIN_INTERVALS`,
  :data:`jointride.jit.PARSE_CACHED_MIN_BYTES`);
* ``REV`` (``--against``): the command of another revision, checked out with
  ``git worktree`` into a temporary directory;
* ``fortran``: Sayers' ``IRIMain.f`` (freevryheid/iri on GitHub) built in double precision
  (see ``bench_startup.py`` for the build), ``--fortran`` or ``JOINTRIDE_FORTRAN_IRI``.

Python modules are run from their bytecode, as a pip install leaves them: the timed
processes run without ``PYTHONDONTWRITEBYTECODE`` and one untimed run per case writes the
``.pyc`` files and numba's cache first.  Each ``auto`` process also reports which of
numba, pandas and scipy it imported.  Run on a quiet machine; the load is printed.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_startup import write_erd  # noqa: E402  (benchmarks/bench_startup.py)
from machine import describe  # noqa: E402  (benchmarks/machine.py)

#: Runs the command line in-process and reports the heavy libraries it imported.
_WRAP = ("import sys\n"
         "from jointride.cli import main\n"
         "try:\n"
         "    code = main(sys.argv[1:])\n"
         "except SystemExit as exc:\n"
         "    code = exc.code\n"
         "print('loaded:', ','.join(m for m in ('numba', 'pandas', 'scipy') if m in sys.modules)"
         " or '-', file=sys.stderr)\n"
         "sys.exit(code or 0)\n")


def timed(cmd: list[str], env: dict[str, str], stdin: str | None = None) -> tuple[float, float,
                                                                                  str]:
    """Wall and CPU time [s] of one process (with its children), and its stderr."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, env=env, input=stdin, capture_output=True, text=True,
                          check=False)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"{cmd[:4]} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return wall, cpu, proc.stderr


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lengths", default="25", help="profile lengths [km], comma-separated")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--fortran", default=os.environ.get("JOINTRIDE_FORTRAN_IRI"))
    ap.add_argument("--against", default=None, help="another git revision to time alongside")
    ap.add_argument("--engines", action="store_true",
                    help="also JOINTRIDE_JIT=1 (compiled) and JOINTRIDE_JIT=0 (numpy)")
    args = ap.parse_args()
    print(describe(), flush=True)
    py = sys.executable
    src = str(Path(__file__).resolve().parents[1] / "src")
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONDONTWRITEBYTECODE", "JOINTRIDE_JIT")}
    with tempfile.TemporaryDirectory() as tmp_s:
        tmp = Path(tmp_s)
        trees = {"auto": src}
        if args.against:
            old = tmp / "old"
            subprocess.run(["git", "worktree", "add", "-q", "--detach", str(old), args.against],
                           check=True)
            trees[args.against] = str(old / "src")
        try:
            for km in (float(v) for v in args.lengths.split(",")):
                n = int(round(km * 1000 / 0.025)) + 1
                path = tmp / f"p{km:g}km.erd"
                write_erd(path, n, 3)
                cases: dict[str, tuple[list[str], dict[str, str], str | None]] = {}
                for name, tree in trees.items():
                    cases[name] = ([py, "-c", _WRAP, "iri", str(path), "--json"],
                                   {**env, "PYTHONPATH": tree}, None)
                if args.engines:
                    for name, flag in (("compiled", "1"), ("numpy", "0")):
                        cases[name] = ([py, "-c", _WRAP, "iri", str(path), "--json"],
                                       {**env, "PYTHONPATH": src, "JOINTRIDE_JIT": flag}, None)
                if args.fortran:
                    cases["fortran"] = ([args.fortran], env, f"'{path}'\n")
                loaded = {}
                for name, case in cases.items():  # bytecode, numba's cache
                    loaded[name] = timed(*case)[2].rsplit("loaded:", 1)[-1].strip()
                res: dict[str, list[tuple[float, float]]] = {k: [] for k in cases}
                load0 = os.getloadavg()[0]
                order = list(cases)
                for i in range(args.repeat):  # the order rotates: a run after another one
                    for name in order[i % len(order):] + order[: i % len(order)]:  # differs
                        wall, cpu, _err = timed(*cases[name])
                        res[name].append((wall, cpu))
                load1 = os.getloadavg()[0]
                size = path.stat().st_size / 1e6
                print(f"\n{km:g} km, {n:,} samples x 2 channels, {size:.1f} MB;"
                      f" medians of {args.repeat}; load {load0:.1f} / {load1:.1f}")
                ref = statistics.median(w for w, _ in res["fortran"]) if "fortran" in res else None
                print("\n| case | wall [s] | CPU [s] | x Fortran (wall) | imported |")
                print("|---|---:|---:|---:|---|")
                for name, vals in res.items():
                    wall = statistics.median(w for w, _ in vals)
                    cpu = statistics.median(c for _, c in vals)
                    ratio = f"{wall / ref:.2f}" if ref else "-"
                    imp = "" if name == "fortran" else loaded[name]
                    print(f"| {name} | {wall:.2f} | {cpu:.2f} | {ratio} | {imp} |", flush=True)
        finally:
            if args.against:
                subprocess.run(["git", "worktree", "remove", "--force", str(tmp / "old")],
                               check=False)


if __name__ == "__main__":
    main()
