"""Latency of the joint calculator's model requests while long work runs (issue 18).

Run from the repository root: ``PYTHONPATH=src python benchmarks/web_latency.py``
[``--seconds 30``] [``--serve-arg=--long-workers=0``: the server's own options].

Starts ``jointride serve`` in a subprocess on a free port of 127.0.0.1 (all traffic stays
on this machine), warms it up, then for ``--seconds``:

* two clients send the largest ``GET /api/sweep`` the server accepts, one after the
  other: ``parameter=fault``, ``time_domain=true`` and as many values as the per-request
  CPU budget allows (asked of the server: 1,000 values are refused with the number that
  fits, :data:`jointride.budget.WEB_MAX_SIMULATED_SAMPLES`);
* two clients upload a 10 km two-channel ERD file to ``POST /api/profiles``, one
  after the other;
* one client sends ``GET /api/joint`` (the page's case: the E1926 time-domain run
  included, faults 0-9.5 mm in turn), one after the other, each answer checked against
  the document computed in this process;

and prints the median, p95 and max of the joint requests, how many sweeps and uploads
finished meanwhile, and the machine.  The goal of issue 18: p95 <= 300 ms.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_web import free_port, wait_until_up, write_profile  # noqa: E402
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def main() -> None:
    import httpx

    from jointride.web.api import joint_document

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0,
                        help="seconds of load [s] (bounded to 5-600)")
    parser.add_argument("--serve-arg", action="append", default=[],
                        help="an option passed to jointride serve (repeatable)")
    args = parser.parse_args()
    seconds = min(max(args.seconds, 5.0), 600.0)
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    with tempfile.TemporaryDirectory() as tmp:
        profile = write_profile(Path(tmp))
        data = profile.read_bytes()
        server = subprocess.Popen([sys.executable, "-m", "jointride.cli", "serve", "--host",
                                   "127.0.0.1", "--port", str(port), *args.serve_arg],
                                  env=os.environ.copy())
        try:
            with httpx.Client(base_url=base, timeout=600) as c:
                wait_until_up(c)
                many = ",".join(f"{0.01 * i:.2f}mm" for i in range(1000))
                r = c.get("/api/sweep", params={"parameter": "fault", "values": many,
                                                "time_domain": "true"})
                m = re.search(r"give at most ([0-9]+) values", r.text)
                n_values = 1000 if r.status_code == 200 else int(m.group(1)) if m else 0
                if not n_values:
                    raise SystemExit(f"no sweep size found: {r.status_code} {r.text[:200]}")
                sweep = {"parameter": "fault", "time_domain": "true",
                         "values": ",".join(f"{10 * i / n_values:.3f}mm"
                                            for i in range(n_values))}
                t0 = time.perf_counter()
                if c.get("/api/sweep", params=sweep).status_code != 200:
                    raise SystemExit("the largest sweep was refused")
                sweep_alone = time.perf_counter() - t0
                t0 = time.perf_counter()
                if c.post("/api/profiles", files=[("files", (profile.name, data))]
                          ).status_code != 200:
                    raise SystemExit("the upload failed")
                upload_alone = time.perf_counter() - t0
                faults = [f"{0.5 * i:g}mm" for i in range(20)]
                expected = {f: joint_document([("fault", f)]) for f in faults}
                quiet = []
                for f in faults:  # warm-up, then the latency without load
                    c.get("/api/joint", params={"fault": f})
                for f in faults:
                    t0 = time.perf_counter()
                    c.get("/api/joint", params={"fault": f})
                    quiet.append(time.perf_counter() - t0)

            stop = threading.Event()
            done = {"sweep": 0, "upload": 0}
            errors: list[str] = []

            def load(kind: str) -> None:
                with httpx.Client(base_url=base, timeout=600) as cl:
                    while not stop.is_set():
                        r = (cl.get("/api/sweep", params=sweep) if kind == "sweep" else
                             cl.post("/api/profiles", files=[("files", (profile.name, data))]))
                        if r.status_code != 200:
                            errors.append(f"{kind}: {r.status_code} {r.text[:200]}")
                            return
                        done[kind] += 1

            workers = [threading.Thread(target=load, args=(k,), daemon=True)
                       for k in ("sweep", "sweep", "upload", "upload")]
            for w in workers:
                w.start()
            time.sleep(1.0)  # the long work has started
            times: list[float] = []
            end = time.monotonic() + seconds
            with httpx.Client(base_url=base, timeout=600) as cl:
                i = 0
                while time.monotonic() < end:
                    f = faults[i % len(faults)]
                    t0 = time.perf_counter()
                    r = cl.get("/api/joint", params={"fault": f})
                    times.append(time.perf_counter() - t0)
                    if r.status_code != 200 or r.json() != expected[f]:
                        raise SystemExit(f"wrong answer for fault={f}: {r.status_code}")
                    i += 1
            stop.set()
            for w in workers:
                w.join(timeout=600)
            if errors:
                raise SystemExit("; ".join(errors))
        finally:
            server.terminate()
            server.wait(timeout=30)
    ms = 1e3 * np.asarray(times)
    print(describe())
    print(f"load average at the end: {', '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"server options: {' '.join(args.serve_arg) or '(defaults)'}")
    print(f"largest sweep: {n_values} values with time_domain ({sweep_alone:.2f} s alone); "
          f"10 km upload ({len(data) / 1e6:.1f} MB ERD) {upload_alone:.2f} s alone")
    print(f"GET /api/joint alone: median {1e3 * np.median(quiet):.0f} ms, "
          f"p95 {1e3 * np.percentile(quiet, 95):.0f} ms")
    print(f"under load ({seconds:g} s: {done['sweep']} sweeps and {done['upload']} uploads "
          f"finished): GET /api/joint n={len(ms)}, median {np.median(ms):.0f} ms, "
          f"p95 {np.percentile(ms, 95):.0f} ms, max {ms.max():.0f} ms (goal p95 <= 300 ms)")


if __name__ == "__main__":
    main()
