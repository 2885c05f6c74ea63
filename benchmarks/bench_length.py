"""Benchmark: time and peak memory against profile length (1, 4, 16, 64 km).

For each length a two-channel jointed-concrete profile at 25 mm is built in
O(n) (4.5 m slabs with faults of 3 +/- 1 mm, ISO 8608 class A roughness,
0.05 mm noise); each measurement runs in a fresh subprocess so that its peak
RSS (``resource.getrusage(...).ru_maxrss``) is its own:

* ``faults``: per channel :func:`jointride.profiles.faults.fault_survey` (joint
  detection included, as ``jointride faults`` does by default) plus
  :func:`jointride.profiles.survey.explain_faults` (the model explanation);
* ``faults-given``: the same with the joints given (no detection), which
  isolates the measurement and the explanation;
* ``iri``: :func:`jointride.profiles.reports.roughness_report` of the profile (what
  ``jointride iri`` computes: IRI, MRI, 100 m segments, continuous IRI, PSI);
* ``cmd-faults``, ``cmd-iri``: the commands end to end, ``jointride faults FILE --json
  --workers 1`` and ``jointride iri FILE --json --workers 1`` on the profile written as an
  ERD file, each in a fresh process (after one warm-up command on a 300 m file, so the
  compiled kernels are in the disk cache): wall time and the process's peak RSS (not
  tracemalloc: it includes the interpreter, numpy, scipy and numba).

Each child first loads every compiled kernel (``warm_up``) and runs the same work on
300 m, so neither kernel compilation nor loading is measured (the first-run cost is
another benchmark's subject).

It prints, per length and kind: seconds (survey and explanation apart for the
fault kinds), the tracemalloc peak of the computation and the process's peak
RSS, each also as a multiple of the profile's data (2 channels x n x 8 bytes).
Then the random-faults Monte Carlo (:func:`jointride.model.random_faults.random_faults`,
one realisation) against the number of joints M.

Usage::

    .venv/bin/python benchmarks/bench_length.py [--max-km 64]
        [--kinds faults,faults-given,iri,cmd-faults,cmd-iri]
        [--joints 60,250,1000,4000] [--json]

Timings depend on the machine's load: re-run on a quiet machine before quoting.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)

LENGTHS_KM = (1, 4, 16, 64)
SPACING = 0.025  # [m]
KINDS = ("faults", "faults-given", "iri", "cmd-faults", "cmd-iri")
JOINTS = (60, 250, 1000, 4000)


def build_profile(length_m: float, seed: int = 1) -> tuple[np.ndarray, list[np.ndarray]]:
    """Two wheel paths (n, 2) [m] and their true joint positions [m], built in O(n)."""
    from jointride.model.roughness import ISO_CLASSES, random_profile
    from jointride.profiles.survey import remove_steps

    rng = np.random.default_rng(seed)
    n = int(round(length_m / SPACING)) + 1
    joints = np.arange(2.0, (n - 1) * SPACING - 2.0, 4.5) + rng.uniform(-0.02, 0.02)
    out = np.empty((n, 2))
    for ch in range(2):
        faults = np.clip(rng.normal(0.003, 0.001, len(joints)), 0.0, None)
        y = -remove_steps(np.zeros(n), SPACING, joints, faults)
        y += random_profile(n, SPACING, ISO_CLASSES["A"], band=(0.01, 0.5 / SPACING), rng=rng)
        y += rng.normal(0.0, 5e-5, n)
        out[:, ch] = y
    return out, [joints, joints]


def _peak_rss_bytes() -> int:
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return int(rss if sys.platform == "darwin" else rss * 1024)


def child(kind: str, length_km: float) -> dict[str, float]:
    """One measurement, in this process: returns seconds and bytes."""
    # warm-up: every compiled kernel loaded (long profiles use the parallel ones, which
    # the 300 m profile below does not reach) and the caches filled, so that neither
    # compilation nor loading is part of the measurement
    from jointride.batch import warm_up
    from jointride.profile import Profile
    from jointride.profiles.faults import fault_survey
    from jointride.profiles.reports import roughness_report
    from jointride.profiles.survey import explain_faults

    warm_up(quiet=True)
    w_elev, w_joints = build_profile(300.0, seed=2)
    roughness_report(Profile(w_elev, SPACING, ["left", "right"]))
    explain_faults(w_elev[:, 0].copy(), SPACING, fault_survey(w_elev[:, 0].copy(), SPACING))
    del w_elev, w_joints
    elev, joints = build_profile(length_km * 1000.0)
    data = elev.nbytes
    rss_before = _peak_rss_bytes()
    res: dict[str, float] = {"length_km": length_km, "n_samples": float(len(elev)),
                             "data_bytes": float(data)}
    if kind == "iri":
        prof = Profile(elev, SPACING, ["left", "right"])
        tracemalloc.start()
        t0 = time.perf_counter()
        roughness_report(prof)
        res["seconds"] = time.perf_counter() - t0
    else:
        tracemalloc.start()
        t_survey = t_explain = 0.0
        for ch in range(2):
            y = np.ascontiguousarray(elev[:, ch])
            t0 = time.perf_counter()
            if kind == "faults":
                sv = fault_survey(y, SPACING)
            else:
                sv = fault_survey(y, SPACING, joints=joints[ch], slab_length=4.5)
            t1 = time.perf_counter()
            explain_faults(y, SPACING, sv)
            t2 = time.perf_counter()
            t_survey += t1 - t0
            t_explain += t2 - t1
        res["survey_seconds"] = t_survey
        res["explain_seconds"] = t_explain
        res["seconds"] = t_survey + t_explain
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    res["tracemalloc_peak_bytes"] = float(peak)
    res["peak_rss_bytes"] = float(_peak_rss_bytes())
    res["rss_before_bytes"] = float(rss_before)
    return res


def random_faults_child(m: int) -> dict[str, float]:
    """One random-faults realisation of M joints (time domain off), time and peak memory."""
    from jointride.model.random_faults import random_faults

    random_faults(np.full(6, 0.003), time_domain=False)  # warm-up
    h = np.clip(np.random.default_rng(m).normal(0.003, 0.0015, m), 0.0, None)
    tracemalloc.start()
    t0 = time.perf_counter()
    random_faults(h, time_domain=False)
    sec = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"n_joints": m, "seconds": sec, "tracemalloc_peak_bytes": float(peak),
            "peak_rss_bytes": float(_peak_rss_bytes())}


def _write_erd(length_m: float, path: str, seed: int = 1) -> int:
    """The benchmark profile of ``length_m`` as a two-channel ERD file; returns samples."""
    from jointride.io import write_profile
    from jointride.profile import Profile

    elev, _ = build_profile(length_m, seed=seed)
    write_profile(Profile(elev, SPACING, ["left", "right"]), path)
    return len(elev)


def _command(kind: str, path: str) -> dict[str, float]:
    """One command end to end in a fresh process: seconds and peak RSS [bytes]."""
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    code = "import sys; from jointride.cli import main; sys.argv[0] = 'jointride'; main()"
    args = [sys.executable, "-c", code, kind.removeprefix("cmd-"), path, "--json",
            "--workers", "1"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(proc.pid, 0)
    sec = time.perf_counter() - t0
    err = proc.stderr.read().decode() if proc.stderr else ""
    if status != 0:
        return {"error": float("nan"), "stderr": err.strip().splitlines()[-1:]}  # type: ignore[dict-item]
    rss = usage.ru_maxrss if sys.platform == "darwin" else usage.ru_maxrss * 1024
    return {"seconds": sec, "peak_rss_bytes": float(rss)}


def _run_commands(kinds: list[str], km: float, tmp: str) -> list[dict[str, float]]:
    """The ``cmd-*`` kinds on one length: the ERD file is written once for them."""
    path = os.path.join(tmp, f"profile_{km:g}km.erd")
    n = _write_erd(km * 1000.0, path)
    out = []
    for kind in kinds:
        r = _command(kind, path)
        r.update({"length_km": km, "n_samples": float(n), "data_bytes": float(16 * n)})
        out.append(r)
    os.remove(path)
    return out


def _run(args: list[str]) -> dict[str, float]:
    env = dict(os.environ)
    src = str(Path(__file__).resolve().parents[1] / "src")
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True,
                         env=env, check=False)
    if out.returncode != 0:
        return {"error": float("nan"), "stderr": out.stderr.strip().splitlines()[-1:]}  # type: ignore[dict-item]
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--max-km", type=float, default=64.0, help="longest profile [km]")
    ap.add_argument("--kinds", default=",".join(KINDS), help="comma-separated: " + ", ".join(KINDS))
    ap.add_argument("--joints", default=",".join(map(str, JOINTS)),
                    help="random-faults joint counts (empty: skip)")
    ap.add_argument("--json", action="store_true", help="also print all records as JSON")
    ap.add_argument("--child", nargs=2, metavar=("KIND", "KM"), help=argparse.SUPPRESS)
    ap.add_argument("--child-joints", type=int, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child:
        print(json.dumps(child(a.child[0], float(a.child[1]))))
        return
    if a.child_joints:
        print(json.dumps(random_faults_child(a.child_joints)))
        return
    if not a.json:
        print(describe(), flush=True)
    kinds = [k for k in a.kinds.split(",") if k]
    records = []
    mb = 1e6
    print(f"{'km':>5} {'kind':>13} {'samples':>10} {'data MB':>8} {'survey s':>9} "
          f"{'explain s':>9} {'total s':>8} {'tracemalloc MB':>14} {'x data':>6} "
          f"{'RSS MB':>8} {'x data':>6}")
    cmd_kinds = [k for k in kinds if k.startswith("cmd-")]
    tmp = tempfile.mkdtemp(prefix="bench_length_")
    if cmd_kinds:  # warm-up: the compiled kernels in the disk cache
        warm = os.path.join(tmp, "warm.erd")
        _write_erd(300.0, warm, seed=2)
        for kind in cmd_kinds:
            _command(kind, warm)
    for km in [k for k in LENGTHS_KM if k <= a.max_km]:
        cmd = iter(_run_commands(cmd_kinds, km, tmp)) if cmd_kinds else iter(())
        for kind in kinds:
            r = next(cmd) if kind.startswith("cmd-") else _run(["--child", kind, str(km)])
            r["kind"] = kind  # type: ignore[assignment]
            records.append(r)
            if "error" in r:
                print(f"{km:>5} {kind:>13}  failed: {r.get('stderr')}")
                continue
            d = r["data_bytes"]
            tm = r.get("tracemalloc_peak_bytes", float("nan"))
            print(f"{km:>5} {kind:>13} {int(r['n_samples']):>10} {d / mb:>8.1f} "
                  f"{r.get('survey_seconds', float('nan')):>9.2f} "
                  f"{r.get('explain_seconds', float('nan')):>9.2f} {r['seconds']:>8.2f} "
                  f"{tm / mb:>14.1f} {tm / d:>6.1f} {r['peak_rss_bytes'] / mb:>8.1f} "
                  f"{r['peak_rss_bytes'] / d:>6.1f}", flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    joints = [int(j) for j in a.joints.split(",") if j]
    if joints:
        print(f"\n{'joints M':>8} {'seconds':>8} {'tracemalloc MB':>14} {'RSS MB':>8}")
    for m in joints:
        r = _run(["--child-joints", str(m)])
        records.append(r)
        if "error" in r:
            print(f"{m:>8}  failed: {r.get('stderr')}")
            continue
        print(f"{m:>8} {r['seconds']:>8.2f} {r['tracemalloc_peak_bytes'] / mb:>14.1f} "
              f"{r['peak_rss_bytes'] / mb:>8.1f}", flush=True)
    if a.json:
        print(json.dumps(records, indent=1))


if __name__ == "__main__":
    main()
