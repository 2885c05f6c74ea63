"""The per-file report's own costs on a 25 km two-channel profile, in a warm process.

Usage::

    PYTHONPATH=src python benchmarks/bench_report_costs.py [--samples N] [--repeat R]
        [--against SRC] [--rounds K]

Times (wall and CPU, medians of ``R`` calls after one untimed call) of
:func:`jointride.profiles.reports.roughness_report` and of its parts that are not the
ASTM E1926 kernels: the data-quality checks of one channel (``check_elevations``,
``find_spikes``, ``_local_scale``, ``_runs``), the PSI from jerk (``jerk_psi``, the tire
envelope ``tire_envelope``, ``rolling_wheel``, ``moving_average``) and the continuous IRI
(``continuous_iri``, ``_continuous_from_rates``).  The profile is the end-to-end file of
``bench_startup.py`` (10^6 samples per channel at 25 mm, ISO 8608 class B-like), read
back through :func:`jointride.io.read_profile`.

``--against SRC`` times another source tree (e.g. a ``git worktree`` of main) too: each of
``K`` rounds runs this script once per tree in a fresh process, alternating, and the table
gives the medians over the rounds of each tree.  Run on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np


def measure(path: Path, repeat: int) -> dict[str, tuple[float, float]]:
    """``{name: (wall, cpu)}`` medians of ``repeat`` calls [s]."""
    from jointride.io import read_profile
    from jointride.model import tire
    from jointride.profiles import jerk, quality, segments
    from jointride.profiles.reports import roughness_report

    p = read_profile(path)
    roughness_report(p)  # loads and compiles what the report needs
    y = np.ascontiguousarray(p.channel(p.channels[0]), dtype=float)
    dx = float(p.spacing)
    d = np.diff(y)
    window = max(64, int(round(quality.SPIKE_WINDOW / dx)))
    n_contact = int(round(tire.DEFAULT_CONTACT_LENGTH / dx))
    s = np.arange(-n_contact, n_contact + 1) * dx
    s = s[np.abs(s) < tire.DEFAULT_TIRE_RADIUS]
    drop = tire.DEFAULT_TIRE_RADIUS - np.sqrt(tire.DEFAULT_TIRE_RADIUS**2 - s**2)
    wheel = tire.rolling_wheel(y, drop)
    rates = segments.abs_rates(y, dx)
    cases: dict[str, Callable[[], object]] = {
        "roughness_report (2 channels)": lambda: roughness_report(p),
        "quality.check_elevations": lambda: quality.check_elevations(y, dx),
        "quality.find_spikes": lambda: quality.find_spikes(y, dx),
        "quality._local_scale": lambda: quality._local_scale(d, window),
        "quality._runs (d == 0)": lambda: quality._runs(d == 0.0),
        "jerk.jerk_psi": lambda: jerk.jerk_psi(y, dx),
        "tire.tire_envelope": lambda: tire.tire_envelope(y, dx),
        "tire.rolling_wheel": lambda: tire.rolling_wheel(y, drop),
        "tire.moving_average": lambda: tire.moving_average(wheel, n_contact),
        "segments.continuous_iri": lambda: segments.continuous_iri(y, dx),
        "segments._continuous_from_rates": lambda: segments._continuous_from_rates(
            rates, dx, segments.CONTINUOUS_WINDOW, 0.0, "x"),
    }
    out = {}
    for name, fn in cases.items():
        walls, cpus = [], []
        for _ in range(repeat):
            c0, t0 = time.process_time(), time.perf_counter()
            fn()
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
        out[name] = (statistics.median(walls), statistics.median(cpus))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--samples", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--against", default=None, help="another source tree to time alike")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--file", default=None, help=argparse.SUPPRESS)  # a child's profile
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.file:
        print(json.dumps(measure(Path(args.file), args.repeat)))
        return
    sys.path.insert(0, str(Path(__file__).parent))
    from bench_startup import write_erd
    from machine import describe

    print(describe(), flush=True)
    here = str(Path(__file__).parents[1] / "src")
    trees = {"this tree": here} if args.against is None else {
        "against": str(Path(args.against).resolve()), "this tree": here}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "report.erd"
        write_erd(path, args.samples, 3)
        got: dict[str, dict[str, list[tuple[float, float]]]] = {t: {} for t in trees}
        for _ in range(args.rounds):
            for label, src in trees.items():
                env = {**os.environ, "PYTHONPATH": src}
                proc = subprocess.run(
                    [sys.executable, __file__, "--file", str(path), "--repeat", str(args.repeat)],
                    env=env, capture_output=True, text=True, check=True)
                for name, value in json.loads(proc.stdout.splitlines()[-1]).items():
                    got[label].setdefault(name, []).append(tuple(value))
    print(f"load average {os.getloadavg()[0]:.1f}; medians of {args.repeat} calls, "
          f"{args.rounds} rounds [ms]\n")
    heads = [f"{t} wall | {t} CPU" for t in trees]
    print("| function | " + " | ".join(heads) + " |")
    print("|---|" + "---:|---:|" * len(trees))
    for name in got["this tree"]:
        cells = []
        for label in trees:
            values = got[label][name]
            cells.append(f"{1e3 * statistics.median(v[0] for v in values):.1f}")
            cells.append(f"{1e3 * statistics.median(v[1] for v in values):.1f}")
        print(f"| `{name}` | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
