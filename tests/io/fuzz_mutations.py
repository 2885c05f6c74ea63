"""Mutations of valid profile files, and the oracle every reader result must satisfy.

Shared by the bounded fuzz test (``tests/io/test_fuzz_readers.py``, hypothesis) and
the long run (``benchmarks/fuzz_readers.py``). A mutation is a deterministic function
of the seed file and a few drawn parameters, so a failing case can be replayed.
"""

from __future__ import annotations

import gzip
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from jointride.errors import FormatError, InputError
from jointride.io import read_erd, read_profile, read_text, write_csv, write_erd
from jointride.io.limits import SPACING_RANGE_M
from jointride.profile import Profile

#: Formats fuzzed. ``"pro"`` is added by the PRO reader when it exists (see
#: :func:`seed_files` and :func:`reader_for`).
FORMATS = ("erd", "csv", "text")

#: Hostile tokens put in place of a value or header field.
HOSTILE_TOKENS = [
    "nan", "nAn", "NaN", "inf", "-inf", "Infinity", "1e400", "-1e400", "1e-400", "5e-324",
    "1_0", "0x10", "1e", "-", "+", ".", "", "  ", "9" * 400, "1" * 30, "\x00", "1,2", "1 2",
    "\r", "\t", "0.0.0", "1e5.0", "+nan", "-0", "\xef\xbb\xbf", "1e308", "-1e308", "=1+1",
    "\xff\xfe", "30000000", "1000000", "0", "-1", "99999999999999999999999",
]

#: Kinds of mutation.
KINDS = (
    "flip", "cut", "cut_line_end", "delete_line", "duplicate_line", "swap_lines",
    "token", "header_field", "bom", "long_line", "blank_lines", "crlf", "stack",
    "ctrl_z", "decimal_comma", "long_first_line", "gzip",
)
#: Mutations that keep the data (the reader must give the seed's values or a named error;
#: gzip and a DOS end-of-file mark must give the seed's values).
SAME_VALUES = ("gzip", "ctrl_z")
#: Mutations that shorten the file (the reader must not accept them silently).
TRUNCATING = ("cut", "cut_line_end")


def seed_files(directory: Path) -> dict[str, bytes]:
    """Valid seed files by name: ERD (two styles), CSV (two styles), whitespace text."""
    rng = np.random.default_rng(7)
    y = np.round(rng.normal(scale=2e-3, size=(240, 2)), 6)
    y[17, 1] = np.nan
    prof = Profile(y, 0.25, ["LWP", "RWP"], start=12.5, metadata={"TITLE": "fuzz seed"})
    directory.mkdir(parents=True, exist_ok=True)
    write_erd(prof, directory / "seed.erd", digits=6)
    write_csv(prof, directory / "seed.csv")
    seeds = {
        "erd": (directory / "seed.erd").read_bytes(),
        "csv": (directory / "seed.csv").read_bytes(),
    }
    mm = np.round(y * 1000, 3)
    ltpp = (
        "ERDFILEV2.00\n"
        f"      2,{len(mm):7d},     -1,      1,      5,       0.2500,     -1,\n"
        "TITLE   fixed decimals\nSHORTNAMLeft    Right\nUNITSNAMmm      mm\nXUNITS  m\n"
        "JRSTART 12.5\n\nEND\n"
        + "".join(f"{a:.3f} {b:.3f}\n".replace("nan", "NaN") for a, b in mm)
    )
    seeds["erd_fixed"] = ltpp.encode()
    excel = "distance_m,LWP_mm,RWP_mm\r\n" + "".join(
        f"{12.5 + 0.25 * i:.2f},{a:.3f},{b:.3f}\r\n".replace("nan", "") for i, (a, b)
        in enumerate(mm))
    seeds["csv_excel"] = excel.encode()
    text = "distance left right\n" + "".join(
        f"{12.5 + 0.25 * i:.2f} {a:.4f} {b:.4f}\n".replace("nan", "NaN") for i, (a, b)
        in enumerate(mm))
    seeds["text"] = text.encode()
    return seeds


def reader_for(name: str):
    """The reader of a seed: ERD for ``erd*``, else text (``pro*``: the PRO reader)."""
    if name.startswith("erd"):
        return read_erd
    if name.startswith("pro"):  # hook: the PRO reader, when jointride.io.pro exists
        from jointride.io import pro  # type: ignore[attr-defined]

        return pro.read_pro
    return read_text


def _lines(data: bytes) -> list[bytes]:
    return data.splitlines(keepends=True)


def mutate(data: bytes, kind: str, a: float, b: float, token: str, size: int) -> bytes:
    """Apply mutation ``kind`` with parameters ``a``, ``b`` in [0, 1), ``token``, ``size``.

    ``size`` scales the long-line mutation [byte] and the number of flipped bytes.
    """
    if kind == "stack":  # two or three other (non-cutting) mutations in a row
        rng = np.random.default_rng(int(a * 2**40))
        others = [k for k in KINDS if k not in TRUNCATING and k not in ("stack", "gzip")]
        for _ in range(2 + int(b * 2)):
            data = mutate(data, str(rng.choice(others)), float(rng.random()),
                          float(rng.random()), str(rng.choice(HOSTILE_TOKENS)),
                          int(rng.integers(1, 20_000)))
        return data
    if not data:
        return data
    n = len(data)
    lines = _lines(data)
    li = min(int(a * len(lines)), len(lines) - 1)
    lj = min(int(b * len(lines)), len(lines) - 1)
    if kind == "flip":
        out = bytearray(data)
        rng = np.random.default_rng(int(a * 2**32) ^ int(b * 2**16))
        for pos in rng.integers(0, n, size=1 + size % 8):
            out[pos] ^= 1 << int(rng.integers(0, 8))
        return bytes(out)
    if kind == "cut":
        return data[: min(int(a * n), n - 1)]
    if kind == "cut_line_end":
        return b"".join(lines[: max(li, 1)])
    if kind == "delete_line":
        return b"".join(lines[:li] + lines[li + 1 :])
    if kind == "duplicate_line":
        return b"".join(lines[: li + 1] + lines[li:])
    if kind == "swap_lines":
        lines[li], lines[lj] = lines[lj], lines[li]
        return b"".join(lines)
    if kind == "token":
        line = lines[li].decode("latin-1")
        spans = [m.span() for m in re.finditer(r"[^\s,;]+", line)]
        if spans:
            s, e = spans[min(int(b * len(spans)), len(spans) - 1)]
            line = line[:s] + token + line[e:]
        lines[li] = line.encode("latin-1")
        return b"".join(lines)
    if kind == "header_field":
        return _header_field(lines, a, b, token)
    if kind == "bom":
        return (b"\xef\xbb\xbf", b"\xff\xfe", b"\xfe\xff")[int(a * 3)] + data
    if kind == "long_line":
        unit = (b"0", b"0 ", b"0,", b"\x00", b"9")[int(b * 5)]
        return b"".join(lines[:li]) + unit * (size // len(unit)) + b"\n" + b"".join(lines[li:])
    if kind == "blank_lines":
        return b"".join(lines[:li]) + b"\n" * (1 + size % 1000) + b"".join(lines[li:])
    if kind == "crlf":
        return data.replace(b"\n", b"\r\n") if a < 0.5 else data.replace(b"\n", b"\r")
    if kind == "ctrl_z":  # a DOS editor's end-of-file mark after the last line
        return data + b"\x1a"
    if kind == "decimal_comma":  # a European export: 1,5;2,25 (or commas in a comma file)
        fields = data.replace(b",", b";") if a < 0.5 else data
        return re.sub(rb"(?<=\d)\.(?=\d)", b",", fields)
    if kind == "long_first_line":  # a comment line of 64 KiB or more before the file
        return b"# " + b"x" * (65_536 + size) + b"\n" + data
    if kind == "gzip":
        return gzip.compress(data, mtime=0)
    raise ValueError(kind)


def _header_field(lines: list[bytes], a: float, b: float, token: str) -> bytes:
    first = lines[0]
    if first.startswith(b"ERDFILEV"):
        if a < 0.6 and len(lines) > 1:  # a field of line 2
            fields = lines[1].decode("latin-1").rstrip("\r\n").split(",")
            k = min(int(b * 7), len(fields) - 1)
            fields[k] = token
            lines[1] = (",".join(fields) + "\n").encode("latin-1")
        else:  # a JRSTART line
            lines.insert(2, f"JRSTART {token}\n".encode("latin-1"))
        return b"".join(lines)
    for i, line in enumerate(lines):
        if line.startswith(b"# jointride:"):
            own = json.loads(line[len(b"# jointride:"):])
            key = sorted(own)[min(int(b * len(own)), len(own) - 1)]
            if key == "channels" and a < 0.5:
                own[key] = [own[key][0]] * len(own[key])  # duplicate names
            else:
                own[key] = _json_value(token)
            lines[i] = b"# jointride: " + json.dumps(own).encode() + b"\n"
            return b"".join(lines)
    # a header row: duplicate a name or mutate one
    for i, line in enumerate(lines):
        if not line.startswith(b"#"):
            sep = b"," if b"," in line else None
            cells = line.rstrip(b"\r\n").split(sep)
            k = min(int(b * len(cells)), len(cells) - 1)
            cells[k] = cells[0] if a < 0.5 else token.encode("latin-1")
            lines[i] = (sep or b" ").join(cells) + line[len(line.rstrip(b"\r\n")):]
            return b"".join(lines)
    return b"".join(lines)


def _json_value(token: str):
    try:
        return json.loads(token)
    except ValueError:
        return token


@dataclass
class Outcome:
    """What one read gave: ``"result"``, ``"error"`` (typed) or ``"bad"`` (oracle broken)."""

    status: str
    detail: str = ""


def _declared_erd_samples(data: bytes) -> int | None:
    lines = data.split(b"\n", 2)
    if len(lines) < 2:
        return None
    field = lines[1].split(b",")
    try:
        return int(field[1])
    except (IndexError, ValueError):
        return None


def check(path: Path, data: bytes, kind: str, seed_data: bytes, reader) -> Outcome:
    """Read ``path`` (holding ``data``) and check the oracle.

    A result must have finite (or NaN) elevations, a plausible spacing, a finite
    start, at most as many samples as the file has lines (as many as NSAMP for
    ERD), and, for a truncating mutation, the truncation must have been refused
    unless it cannot be told (a cut at a line end of a file that declares no count:
    then ``"undetectable"``). An error must be a jointride error naming the file and
    a line within the file, or the line just after its last (a missing line).
    """
    src = str(path)
    # compressed data is read through read_profile, which finds gzip by its magic bytes
    # whatever the file's name (the format readers take the decompressed file)
    reads = reader
    if data[:2] == b"\x1f\x8b":  # the oracle counts the lines of what the reader reads
        reads, data = read_profile, gzip.decompress(data)
    try:
        prof = reads(path)
    except (FormatError, InputError) as exc:
        msg = str(exc)
        if src not in msg:
            return Outcome("bad", f"error without the file name: {msg[:200]}")
        line = getattr(exc, "line", None)
        if line is not None and not 1 <= line <= len(data.splitlines()) + 1:
            return Outcome("bad", f"line {line} outside the file: {msg[:200]}")
        return Outcome("error", type(exc).__name__)
    y = prof.elevation
    if kind in SAME_VALUES or kind == "decimal_comma":
        seed_path = path.with_name("seed_" + path.name)
        seed_path.write_bytes(seed_data)
        ref = reader(seed_path)
        if ref.elevation.shape != y.shape or not np.allclose(
                ref.elevation, y, rtol=1e-12, atol=0, equal_nan=True):
            return Outcome("bad", f"{kind}: values differ from the unmutated file's "
                           f"({y.shape} against {ref.elevation.shape})")
    if np.isinf(y).any():
        return Outcome("bad", "infinite elevation accepted")
    lo, hi = SPACING_RANGE_M
    if not (lo <= prof.spacing <= hi) or not math.isfinite(prof.start):
        return Outcome("bad", f"spacing {prof.spacing!r} / start {prof.start!r} accepted")
    nlines = data.count(b"\n") + 1
    if prof.n_samples > nlines:
        return Outcome("bad", f"{prof.n_samples} samples from {nlines} lines")
    if data.startswith(b"ERDFILEV") or data[3:].startswith(b"ERDFILEV"):
        declared = _declared_erd_samples(data[3:] if data[:3] == b"\xef\xbb\xbf" else data)
        if declared is not None and declared != prof.n_samples:
            return Outcome("bad", f"{prof.n_samples} samples, NSAMP={declared}")
    if kind in TRUNCATING and len(data) < len(seed_data):
        if kind == "cut_line_end" and b"n_samples" not in data and not data.startswith(
                b"ERDFILEV"):
            return Outcome("undetectable", "cut at a line end, no declared sample count")
        if data.endswith(b"\n") and seed_data.startswith(data) and data.rstrip() == \
                seed_data[: len(data)].rstrip() and b"n_samples" not in data and not \
                data.startswith(b"ERDFILEV"):
            return Outcome("undetectable", "cut at a line end, no declared sample count")
        return Outcome("bad", f"truncated file accepted ({len(data)} of {len(seed_data)} "
                       f"bytes, {prof.n_samples} samples)")
    return Outcome("result")
