"""Latency of a joint case while the heaviest allowed work runs (issue 18).

Run from the repository root: ``PYTHONPATH=src python benchmarks/bench_web_hostile.py``.

Starts ``jointride serve`` on a free port of 127.0.0.1 (all traffic stays on this
machine), then, for a bounded number of joint cases:

* two clients each sending, one after the other, the largest time-domain sweep the
  per-request budget allows (``jointride.budget.WEB_MAX_SIMULATED_SAMPLES``), and two
  clients each uploading the example profile (``POST /api/profiles``) in a loop;
* one client sending ``--requests`` joint cases (``GET /api/joint``, the E1926
  time-domain run included, as the page asks), one after the other;

and prints the p50/p95/max latency of the joint cases [ms], and the time the refusal
of a 1,000-value time-domain sweep and of ``resample=0.001mm`` takes [ms].
"""

from __future__ import annotations

import argparse
import os
import socket
import subprocess
import sys
import threading
import time
import urllib.parse
import urllib.request
from importlib.resources import files

import numpy as np
from machine import describe  # noqa: E402  (benchmarks/machine.py)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _timed(req: str | urllib.request.Request, timeout: float) -> tuple[int, float]:
    """Status and milliseconds of one request, its body read (an HTTP error is a status)."""
    t0 = time.perf_counter()
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            r.read()
            status = r.status
    except urllib.error.HTTPError as exc:
        exc.read()
        status = exc.code
    return status, 1000.0 * (time.perf_counter() - t0)


def get(url: str) -> tuple[int, float]:
    return _timed(url, 120)


def post_file(url: str, name: str, data: bytes, fields: dict[str, str]) -> tuple[int, float]:
    boundary = "jointridebench"
    parts = [f"--{boundary}\r\nContent-Disposition: form-data; name=\"{k}\"\r\n\r\n{v}\r\n"
             .encode() for k, v in fields.items()]
    parts.append(f"--{boundary}\r\nContent-Disposition: form-data; name=\"files\"; "
                 f"filename=\"{name}\"\r\nContent-Type: text/plain\r\n\r\n".encode() + data
                 + b"\r\n")
    body = b"".join(parts) + f"--{boundary}--\r\n".encode()
    req = urllib.request.Request(url, data=body, method="POST", headers={
        "content-type": f"multipart/form-data; boundary={boundary}"})
    return _timed(req, 300)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--requests", type=int, default=40, help="joint cases timed")
    ap.add_argument("--no-background", action="store_true",
                    help="time the joint cases alone (the baseline)")
    args = ap.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    from jointride.budget import WEB_MAX_SIMULATED_SAMPLES, steady_state_samples

    port = free_port()
    base = f"http://127.0.0.1:{port}"
    server = subprocess.Popen([sys.executable, "-m", "jointride.cli", "serve", "--port",
                               str(port)], env=dict(os.environ), stderr=subprocess.DEVNULL)
    try:
        for _ in range(600):
            try:
                get(base + "/api/joint?fault=3mm&no_time_domain=true")
                break
            except OSError:
                time.sleep(0.1)
        n_values = int(WEB_MAX_SIMULATED_SAMPLES // steady_state_samples(4.51))
        sweep = base + "/api/sweep?" + urllib.parse.urlencode({
            "parameter": "fault", "time_domain": "true",
            "values": ",".join(f"{0.2 * i:g}mm" for i in range(n_values))})
        example = (files("jointride") / "data" / "example_jcp.erd").read_bytes()
        status, t_refuse_sweep = get(base + "/api/sweep?" + urllib.parse.urlencode({
            "parameter": "fault", "time_domain": "true",
            "values": ",".join(f"{0.005 * i:g}mm" for i in range(1000))}))
        assert status == 422, status
        import tempfile

        from jointride import read_profile, write_profile

        with tempfile.TemporaryDirectory() as tmp:
            csv = os.path.join(tmp, "example.csv")
            write_profile(read_profile(files("jointride") / "data" / "example_jcp.erd"), csv,
                          sidecar=False)
            csv_bytes = open(csv, "rb").read()
        status, t_refuse_resample = post_file(base + "/api/profiles", "example.csv",
                                              csv_bytes, {"resample": "0.001mm"})
        assert status == 422, status
        stop = threading.Event()
        background: list[tuple[str, int, float]] = []

        def sweeper() -> None:
            while not stop.is_set():
                background.append(("sweep", *get(sweep)))

        def uploader() -> None:
            while not stop.is_set():
                background.append(("upload", *post_file(base + "/api/profiles",
                                                        "example.erd", example, {})))

        threads = [] if args.no_background else [
            threading.Thread(target=f, daemon=True)
            for f in (sweeper, sweeper, uploader, uploader)]
        for t in threads:
            t.start()
        time.sleep(1.0)  # the background work under way
        lat = []
        for i in range(args.requests):
            status, ms = get(base + f"/api/joint?fault={0.25 * (i % 20):g}mm")
            assert status == 200, status
            lat.append(ms)
        stop.set()
        for t in threads:
            t.join(timeout=300)
        a = np.array(lat)
        print("nothing in the background" if args.no_background else
              f"sweep of {n_values} time-domain values (the budget's largest) x2 and "
              "example upload x2 in the background")
        print(f"/api/joint: n={a.size} p50={np.percentile(a, 50):.0f} ms "
              f"p95={np.percentile(a, 95):.0f} ms max={a.max():.0f} ms")
        for kind in ("sweep", "upload"):
            b = np.array([ms for k, _, ms in background if k == kind])
            if b.size:
                print(f"background {kind}: n={b.size} p50={np.percentile(b, 50):.0f} ms")
        print(f"refusal of a 1000-value time-domain sweep: {t_refuse_sweep:.0f} ms (422)")
        print(f"refusal of resample=0.001mm on the example CSV: {t_refuse_resample:.0f} ms "
              "(422)")
    finally:
        server.terminate()
        server.wait(timeout=30)


if __name__ == "__main__":
    main()
