"""Long fuzz run of the profile readers over thousands of mutated files.

Every case is a valid seed file (ERD in two styles, CSV as written by ``write_csv``
and as exported by a spreadsheet, whitespace text; PRO when ``jointride.io.pro``
exists) changed by one mutation of ``tests/io/fuzz_mutations.py`` (bytes flipped,
cut at a random byte or at a line end, lines deleted / duplicated / swapped, a value
or header field replaced by a hostile token, a byte-order mark, a line of megabytes,
blank lines, other line ends, a DOS end-of-file mark (Ctrl-Z), decimal commas, a
comment line of 64 KiB or more first, the whole file gzip-compressed (read through
``read_profile``, whatever its name); or two or three of these stacked). Half the files
are read with ``STREAM_BYTES`` of 256 or 4096 bytes, so that the streaming
reader's chunk boundaries fall inside them. Each file is read in a worker
subprocess with a
timeout; the worker is killed and restarted after a hang. Counted:

* ``result`` -- a Profile passing the oracle (finite values, plausible spacing, a
  length consistent with the file);
* ``typed error`` -- a jointride FormatError / InputError naming the file (and a
  line inside it);
* ``undetectable cut`` -- a file cut exactly at a line end that declares no sample
  count (indistinguishable from a shorter complete file);
* ``hang`` -- no answer within ``--timeout`` seconds;
* ``untyped exception`` -- any other exception;
* ``memory blow-up`` -- peak RSS growth of the read above
  ``--memory-factor`` x file size + ``--memory-slack`` MiB (Linux: the peak is
  reset before each read through ``/proc/self/clear_refs``);
* ``silently accepted truncation`` -- a cut file accepted where the cut can be told;
* ``other oracle violation`` -- an error without the file name, a line outside the
  file, an infinite value, a sample count above the file's lines or unequal to NSAMP,
  or values that differ when read in one chunk or by the pandas reference path.

Usage::

    PYTHONPATH=src python benchmarks/fuzz_readers.py [--files 5000] [--timeout 20]
        [--seed 1] [--json out.json]

It prints a Markdown table (the one in ``docs/formats.md``) and the first cases of
every failing class, with their parameters, so each can be replayed.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import random
import select
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests" / "io"))

CLASSES = [
    ("result", "result (Profile passing the oracle)"),
    ("error", "typed error naming the file (and line)"),
    ("undetectable", "cut at a line end, no declared count (undetectable)"),
    ("hang", "hang (> timeout)"),
    ("untyped", "untyped exception"),
    ("memory", "memory blow-up"),
    ("truncation", "silently accepted truncation"),
    ("bad", "other oracle violation"),
]


def _rss_kib(field: str) -> int:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    import resource

    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def _reset_peak() -> bool:
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        return True
    except OSError:
        return False


def worker() -> None:
    """Read cases named on stdin (JSON lines), answer each on stdout (JSON lines)."""
    from fuzz_mutations import check, mutate, reader_for, seed_files

    from jointride.io import blocks as text_module

    # warm up: compile the parser and import the reference path before measuring
    warm = Path(tempfile.mkdtemp(prefix="jointride-fuzz-warm-"))
    for name, data in seed_files(warm).items():
        for variant in (data, mutate(data, "token", 0.9, 0.5, "1_0", 1)):
            (warm / "w").write_bytes(variant)
            check(warm / "w", variant, "none", data, reader_for(name))
    for raw in sys.stdin:
        case = json.loads(raw)
        text_module.STREAM_BYTES = case["stream_bytes"]
        path = Path(case["path"])
        data = path.read_bytes()
        seed_data = Path(case["seed_path"]).read_bytes()
        resettable = _reset_peak()
        before = _rss_kib("VmRSS")
        t0 = time.perf_counter()
        try:
            reader = reader_for(case["seed"])
            out = check(path, data, case["kind"], seed_data, reader)
            status, detail = out.status, out.detail
            if status == "result":
                detail = _same_as_reference(path, reader, case["stream_bytes"], text_module)
                status = "bad" if detail else status
        except BaseException as exc:  # noqa: BLE001 - counting them is the point
            status = "untyped"
            detail = f"{type(exc).__name__}: {str(exc)[:200]} | " + "".join(
                traceback.format_exception(exc)[-2:]).strip()[:300]
        elapsed = time.perf_counter() - t0
        peak = _rss_kib("VmHWM") if resettable else _rss_kib("VmRSS")
        del data
        print(json.dumps({"status": status, "detail": detail, "seconds": elapsed,
                          "peak_growth_kib": max(0, peak - before)}), flush=True)


def _same_as_reference(path: Path, reader, stream_bytes: int, text_module) -> str:
    """"" if the read equals the default-chunk read and the pandas reference path."""
    import gzip

    import numpy as np

    data = path.read_bytes()
    if data[:2] == b"\x1f\x8b":  # compared on the decompressed file
        plain = path.with_name("plain_" + path.name)
        plain.write_bytes(gzip.decompress(data))
        path = plain
    got = reader(path).elevation
    saved = text_module.STREAM_BYTES, text_module._FAST_SEPS
    try:
        text_module.STREAM_BYTES = 1 << 24
        whole = reader(path).elevation
        text_module._FAST_SEPS = ()
        try:
            ref = reader(path).elevation
        except Exception:  # noqa: BLE001 - the reference may refuse more
            ref = None
    finally:
        text_module.STREAM_BYTES, text_module._FAST_SEPS = saved
    if not np.array_equal(got, whole, equal_nan=True):
        return f"chunks of {stream_bytes} bytes give other values than one chunk"
    if ref is not None and not np.array_equal(got, ref, equal_nan=True):
        return "values differ from the pandas reference path"
    return ""


class Worker:
    """A worker subprocess, restarted after a hang."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None

    def start(self) -> None:
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
        self.proc = subprocess.Popen(
            [sys.executable, __file__, "--worker"], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, text=True, env=env, bufsize=1)

    def ask(self, case: dict, timeout: float) -> dict | None:
        if self.proc is None or self.proc.poll() is not None:
            self.start()
        assert self.proc is not None and self.proc.stdin and self.proc.stdout
        self.proc.stdin.write(json.dumps(case) + "\n")
        self.proc.stdin.flush()
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout)
        if not ready:
            self.stop()
            return None
        line = self.proc.stdout.readline()
        if not line:  # the worker died (e.g. killed by the kernel for memory)
            self.stop()
            return {"status": "untyped", "detail": "worker died", "seconds": 0.0,
                    "peak_growth_kib": 0}
        return json.loads(line)

    def stop(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None


def _pro_seeds(directory: Path) -> dict[str, bytes]:
    """Hook: PRO seed files, once ``jointride.io.pro`` (with ``write_pro``) exists."""
    if importlib.util.find_spec("jointride.io.pro") is None:
        return {}
    from jointride.io import pro  # type: ignore[attr-defined]

    writer = getattr(pro, "write_pro", None)
    if writer is None:
        return {}
    import numpy as np

    from jointride.profile import Profile

    prof = Profile(np.round(np.random.default_rng(3).normal(scale=2e-3, size=(240, 2)), 6),
                   0.25, ["LWP", "RWP"])
    writer(prof, directory / "seed.pro")
    return {"pro": (directory / "seed.pro").read_bytes()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--files", type=int, default=5000)
    ap.add_argument("--timeout", type=float, default=20.0, help="hang limit per file [s]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--long-line", type=int, default=6_000_000,
                    help="largest long-line mutation [byte]")
    ap.add_argument("--memory-factor", type=float, default=8.0)
    ap.add_argument("--memory-slack", type=float, default=64.0, help="[MiB]")
    ap.add_argument("--json", type=Path)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker()
        return
    from fuzz_mutations import HOSTILE_TOKENS, KINDS, mutate, seed_files
    from machine import describe

    print(describe(llvm=False), flush=True)
    tmp = Path(tempfile.mkdtemp(prefix="jointride-fuzz-run-"))
    seeds = seed_files(tmp / "seeds")
    seeds.update(_pro_seeds(tmp / "seeds"))
    seed_paths = {}
    for name, data in seeds.items():
        seed_paths[name] = tmp / "seeds" / f"{name}.seed"
        seed_paths[name].write_bytes(data)
    rng = random.Random(args.seed)
    counts = {key: 0 for key, _ in CLASSES}
    by_format: dict[str, dict[str, int]] = {}
    examples: dict[str, list[dict]] = {}
    slowest = 0.0
    w = Worker()
    t_start = time.perf_counter()
    try:
        for i in range(args.files):
            seed = rng.choice(sorted(seeds))
            kind = rng.choice(KINDS)
            a, b = rng.random(), rng.random()
            token = rng.choice(HOSTILE_TOKENS)
            size = (rng.randint(1_000_000, args.long_line) if rng.random() < 0.03
                    else rng.randint(1, 20_000))
            data = mutate(seeds[seed], kind, a, b, token, size)
            ext = "erd" if seed.startswith("erd") else ("pro" if seed == "pro" else "csv")
            path = tmp / f"case{i % 2}.{ext}"
            path.write_bytes(data)
            # half the reads stream in tiny chunks, so that chunk boundaries are crossed
            stream = rng.choice([256, 4096]) if rng.random() < 0.5 else 1 << 24
            case = {"path": str(path), "seed_path": str(seed_paths[seed]), "seed": seed,
                    "kind": kind, "stream_bytes": stream}
            answer = w.ask(case, args.timeout)
            if answer is None:
                status, detail = "hang", f"no answer in {args.timeout} s"
            else:
                status, detail = answer["status"], answer["detail"]
                slowest = max(slowest, answer["seconds"])
                limit = args.memory_factor * len(data) / 1024 + args.memory_slack * 1024
                if answer["peak_growth_kib"] > limit and status in ("result", "error",
                                                                    "undetectable"):
                    status = "memory"
                    detail = (f"peak RSS growth {answer['peak_growth_kib'] / 1024:.0f} MiB "
                              f"for {len(data) / 2**20:.1f} MiB")
                if status == "bad" and detail.startswith("truncated file accepted"):
                    status = "truncation"
            counts[status] += 1
            fmt = "erd" if seed.startswith("erd") else ("pro" if seed == "pro" else
                                                        "text" if seed == "text" else "csv")
            by_format.setdefault(fmt, {key: 0 for key, _ in CLASSES})[status] += 1
            if status not in ("result", "error", "undetectable"):
                examples.setdefault(status, [])
                if len(examples[status]) < 5:
                    examples[status].append(dict(i=i, seed=seed, kind=kind, a=a, b=b,
                                                 token=token, size=size, stream=stream,
                                                 detail=detail))
    finally:
        w.stop()
    total = time.perf_counter() - t_start
    fmts = sorted(by_format)
    print(f"{args.files} mutated files (seed {args.seed}), {total:.0f} s in all, slowest "
          f"read {slowest:.2f} s (measured under load)\n")
    print("| outcome | " + " | ".join(fmts) + " | all |")
    print("| --- | " + " | ".join("---:" for _ in fmts) + " | ---: |")
    for key, label in CLASSES:
        print(f"| {label} | " + " | ".join(str(by_format[f][key]) for f in fmts)
              + f" | {counts[key]} |")
    for status, cases in examples.items():
        print(f"\n{status}:")
        for c in cases:
            print("  ", json.dumps(c))
    if args.json:
        args.json.write_text(json.dumps({"counts": counts, "by_format": by_format,
                                         "examples": examples, "seconds": total}, indent=1))


if __name__ == "__main__":
    main()
