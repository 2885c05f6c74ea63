"""Load check of the browser app's API: concurrent joint cases and concurrent uploads.

Run on a quiet machine from the repository root:
``PYTHONPATH=src python benchmarks/bench_web.py [--rounds 5]``.

Starts ``jointride serve`` in a subprocess on a free port of 127.0.0.1 (all traffic
stays on this machine), then

* 20 concurrent ``GET /api/joint`` requests (faults 0-9.5 mm, E1926 time-domain run
  included, the page's default), ``--rounds`` times, each answer checked against the
  document computed in this process by the same library;
* 4 concurrent ``POST /api/profiles`` uploads of one 10 km two-channel ERD file
  (synthetic jointed concrete, 25 mm samples), each answer's ``iri`` document
  checked against ``jointride iri --json`` run on the same file;
* the same 4 uploads as background jobs (``POST /api/jobs``, then ``GET /api/jobs/{id}``
  every 0.2 s until done), with 20 concurrent joint cases sent while they run: what a
  what-if user waits while others upload (the two thread pools keep them apart);
* one ``POST /api/reports/xlsx`` (``report=faults``) of the 10 km file, the workbook
  opened with openpyxl and its ``joints`` sheet counted against the JSON's joints;

and prints the p50/p95/max latency of each.  The goal of issue 10: p95 under 300 ms
for a joint case.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_until_up(client, seconds: float = 60.0) -> None:
    """Wait for the server behind an httpx client to answer a joint case (else exit)."""
    import httpx

    for _ in range(int(seconds / 0.1)):
        try:
            client.get("/api/joint", params={"no_time_domain": "true"})
            return
        except httpx.TransportError:
            time.sleep(0.1)
    raise SystemExit("the server did not start")


def write_profile(directory: Path) -> Path:
    """A 10 km two-channel jointed-concrete ERD file (4.5 m slabs, ~1.5 m/km)."""
    from jointride.io import write_erd
    from jointride.profile import Profile
    from jointride.profiles.synthetic import synthetic_jointed_profile

    chans = [synthetic_jointed_profile(10_000.0, 0.025, target_iri=1.5, rng=seed)
             for seed in (1, 2)]
    n = min(len(c.elevation) for c in chans)
    elevation = np.column_stack([c.elevation[:n] for c in chans])
    path = directory / "synthetic_10km.erd"
    write_erd(Profile(elevation, 0.025, ["LWP", "RWP"]), path)
    return path


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q))


def report(name: str, seconds: list[float]) -> None:
    ms = [1e3 * s for s in seconds]
    print(f"| {name} | {len(ms)} | {percentile(ms, 50):.0f} | {percentile(ms, 95):.0f} | "
          f"{max(ms):.0f} |")


def main() -> None:
    import httpx

    from jointride.web.api import joint_document

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5, help="rounds of 20 joint requests")
    args = parser.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    rounds = max(1, min(args.rounds, 100))  # bounded
    port = free_port()
    base = f"http://127.0.0.1:{port}"
    with tempfile.TemporaryDirectory() as tmp:
        profile = write_profile(Path(tmp))
        server = subprocess.Popen([sys.executable, "-m", "jointride.cli", "serve", "--host",
                                   "127.0.0.1", "--port", str(port)], env=os.environ.copy())
        try:
            with httpx.Client(base_url=base, timeout=600) as c:
                wait_until_up(c)
                faults = [f"{0.5 * i:g}mm" for i in range(20)]
                expected = {f: joint_document([("fault", f)]) for f in faults}
                for f in faults:  # warm up (compilation, caches) before timing
                    c.get("/api/joint", params={"fault": f})

            def ask(f: str) -> float:
                with httpx.Client(base_url=base, timeout=600) as cl:
                    t0 = time.perf_counter()
                    r = cl.get("/api/joint", params={"fault": f})
                    dt = time.perf_counter() - t0
                if r.status_code != 200 or r.json() != expected[f]:
                    raise SystemExit(f"wrong answer for fault={f}: {r.status_code}")
                return dt

            serial = [ask(f) for f in faults]
            joint_times: list[float] = []
            with ThreadPoolExecutor(max_workers=20) as pool:
                for _ in range(rounds):
                    joint_times += list(pool.map(ask, faults))

            cli = subprocess.run([sys.executable, "-m", "jointride.cli", "iri", str(profile),
                                  "--json", "--workers", "1", "-q"], capture_output=True,
                                 text=True, check=True)
            iri = json.loads(cli.stdout.replace(str(profile), profile.name))
            data = profile.read_bytes()

            def upload(_: int) -> float:
                with httpx.Client(base_url=base, timeout=600) as cl:
                    t0 = time.perf_counter()
                    r = cl.post("/api/profiles", files=[("files", (profile.name, data))])
                    dt = time.perf_counter() - t0
                if r.status_code != 200 or r.json()["iri"] != iri:
                    raise SystemExit(f"wrong upload answer: {r.status_code} {r.text[:200]}")
                return dt

            with ThreadPoolExecutor(max_workers=4) as pool:
                upload_times = list(pool.map(upload, range(4)))

            def job(_: int) -> float:
                with httpx.Client(base_url=base, timeout=600) as cl:
                    t0 = time.perf_counter()
                    r = cl.post("/api/jobs", files=[("files", (profile.name, data))])
                    if r.status_code != 202:
                        raise SystemExit(f"job not accepted: {r.status_code} {r.text[:200]}")
                    url = r.json()["url"]
                    while True:
                        doc = cl.get(url).json()
                        if doc["state"] in ("done", "failed"):
                            break
                        time.sleep(0.2)
                    dt = time.perf_counter() - t0
                if doc["status"] != 200 or doc["result"]["iri"] != iri:
                    raise SystemExit(f"wrong job answer: {doc['status']}")
                return dt

            with ThreadPoolExecutor(max_workers=24) as pool:
                running = [pool.submit(job, i) for i in range(4)]
                time.sleep(0.5)  # the uploads are being processed
                during = list(pool.map(ask, faults))
                job_times = [f.result() for f in running]

            import io

            from openpyxl import load_workbook

            with httpx.Client(base_url=base, timeout=600) as cl:
                t0 = time.perf_counter()
                r = cl.post("/api/reports/xlsx", data={"report": "faults"},
                            files=[("files", (profile.name, data))])
                xlsx_time = [time.perf_counter() - t0]
                doc = cl.post("/api/profiles", files=[("files", (profile.name, data))]).json()
            if r.status_code != 200:
                raise SystemExit(f"workbook not made: {r.status_code} {r.text[:200]}")
            n_joints = sum(ch["n_joints"] for ch in doc["faults"]["files"][0]["channels"].values())
            rows = load_workbook(io.BytesIO(r.content), read_only=True)["joints"].max_row
            if rows != 1 + n_joints:
                raise SystemExit(f"workbook joints: {rows - 1} rows, the JSON has {n_joints}")
        finally:
            server.terminate()
            server.wait(timeout=30)
    print(f"10 km profile: {len(data) / 1e6:.1f} MB ERD; all answers checked")
    print("| requests | n | p50 [ms] | p95 [ms] | max [ms] |")
    print("|---|---|---|---|---|")
    report("GET /api/joint, one at a time", serial)
    report("GET /api/joint, 20 concurrent", joint_times)
    report("POST /api/profiles 10 km, 4 concurrent", upload_times)
    report("POST /api/jobs 10 km, 4 concurrent, until done", job_times)
    report("GET /api/joint, 20 concurrent, during the 4 jobs", during)
    report("POST /api/reports/xlsx 10 km (faults)", xlsx_time)


if __name__ == "__main__":
    main()
