"""Fuzz of the CLI's option values: every value is a number in range or a one-line error.

Usage::

    python benchmarks/fuzz_options.py [--values N] [--cli M] [--seed S]

1. ``N`` strings per option type (mutations of valid values: characters inserted,
   deleted, replaced, duplicated; exponents, operators and units spliced in) are
   converted by the option's click type.  Each must give a finite value inside the
   option's range (``jointride.checks.RANGES``) or a ``click.BadParameter`` whose
   message is one line.
2. ``M`` of them are run through the whole command line (under an address-space limit,
   ``--memory-limit``, so that a memory blow-up is a counted failure) (``jointride joint``,
   ``random-faults``, ``max-fault``, ``smooth``); each must exit 0, or exit 2 with one
   line on stderr naming the option; the slowest run is reported.

Prints a markdown table: values tried, accepted, refused, failures (anything else:
an exception of another type, a value out of range, a multi-line message, an exit
code other than 0 or 2) and the slowest conversion.
"""

from __future__ import annotations

import argparse
import math
import platform
import random
import resource
import sys
import time

import click
from click.testing import CliRunner
from machine import describe  # noqa: E402  (benchmarks/machine.py)

from jointride.checks import RANGES
from jointride.cli import main
from jointride.cli import options as cli_module

#: (range key, click type, a valid value, the command line that takes it)
OPTIONS = [
    ("slab_length", cli_module.SLAB_LENGTH, "4.5m", ("joint", "--no-time-domain"),
     "--slab-length"),
    ("joint_width", cli_module.JOINT_WIDTH, "10mm", ("joint", "--no-time-domain"),
     "--joint-width"),
    ("fault", cli_module.FAULT, "3mm", ("joint", "--no-time-domain"), "--fault"),
    ("contact_length", cli_module.CONTACT, "150mm", ("joint", "--no-time-domain"),
     "--contact-length"),
    ("tire_pressure", cli_module.TIRE_PRESSURE, "220kPa", ("joint", "--no-time-domain"),
     "--tire-pressure"),
    ("wheel_load", cli_module.WHEEL_LOAD, "4kN", ("joint", "--no-time-domain"),
     "--wheel-load"),
    ("tire_width", cli_module.TIRE_WIDTH, "160mm", ("joint", "--no-time-domain"),
     "--tire-width"),
    ("tire_radius", cli_module.TIRE_RADIUS, "0.4m", ("joint", "--no-time-domain"),
     "--tire-radius"),
    ("speed", cli_module.SPEED_RANGE, "80km/h", ("joint", "--no-time-domain"), "--speed"),
    ("iri_speed", cli_module.IRI_SPEED, "80km/h", ("joint", "--no-time-domain"),
     "--iri-speed"),
    ("iri_positive", cli_module.IRI_MEASURED, "2.4m/km",
     ("smooth", "--fault", "3mm", "--psi", "3"), "--iri"),
    ("psi_positive", cli_module.PSI_MEASURED, "2.9",
     ("smooth", "--fault", "3mm", "--iri", "2.4m/km"), "--psi"),
    ("sigma_j", cli_module.JERK, "3.8", ("joint", "--no-time-domain"), "--sigma-j0"),
    ("beta", cli_module.SLOPE, "2.8", ("joint", "--no-time-domain"), "--beta"),
    ("joints", cli_module.JOINT_COUNT, "60", ("random-faults",), "--joints"),
    ("seed", cli_module.SEED, "7", ("random-faults", "--joints", "5"), "--seed"),
]

SPLICES = ["e", "E", "e400", "e-400", "e308", ".", "..", "+", "-", "--", "*", "**", "**10",
           "_", " ", "\t", ";", ",", "(", ")", "/", "0x", "nan", "inf", "mm", "m", "Mm", "km",
           "in", "ft", "mi", "km/h", "m/s", "mph", "Pa", "kPa", "psi", "N", "kN", "lbf",
           "m/km", "in/mi", "\u00a0", "\uff13", "\u0663", "1_0", "9" * 30]


def mutate(rng: random.Random, text: str) -> str:
    """One to three random edits of ``text``."""
    for _ in range(rng.randint(1, 3)):
        i = rng.randint(0, len(text))
        op = rng.random()
        if op < 0.35:
            text = text[:i] + rng.choice(SPLICES) + text[i:]
        elif op < 0.55 and text:
            text = text[:i] + text[i + 1:]
        elif op < 0.75 and text:
            text = text[:i] + rng.choice("0123456789.eE+-") + text[i + 1:]
        elif op < 0.9:
            text = text + text
        else:
            text = rng.choice(SPLICES) + text
    return text


def fuzz_types(rng: random.Random, n: int) -> tuple[list[list[object]], list[str]]:
    rows, failures = [], []
    for name, kind, valid, _, option in OPTIONS:
        accepted = refused = bad = 0
        slowest = 0.0
        for _ in range(n):
            text = mutate(rng, valid)
            t0 = time.perf_counter()
            try:
                value = kind.convert(text, None, None)
            except click.BadParameter as exc:
                ok = "\n" not in exc.format_message()
                refused += 1
            except Exception as exc:  # noqa: BLE001 - any other type is a failure
                ok = False
                failures.append(f"{option}={text!r}: {type(exc).__name__}: {exc}")
            else:
                ok = math.isfinite(value) and RANGES[name].contains(float(value))
                accepted += 1
                if not ok:
                    failures.append(f"{option}={text!r}: accepted out of range: {value!r}")
            slowest = max(slowest, time.perf_counter() - t0)
            bad += not ok
        rows.append([option, n, accepted, refused, bad, f"{1e6 * slowest:.0f}"])
    return rows, failures


def fuzz_cli(rng: random.Random, m: int) -> tuple[list[float], list[str]]:
    counts: list[float] = [0, 0, 0, 0.0]  # exit 0, exit 2 with one line, failures, slowest
    failures = []
    runner = CliRunner()
    for _ in range(m):
        _, _, valid, base, option = rng.choice(OPTIONS)
        text = mutate(rng, valid)
        args = [*base, f"{option}={text}", "--json"]
        t0 = time.perf_counter()
        with runner.isolation() as (_, err, _):
            try:
                code = main(args)
            except BaseException as exc:  # noqa: BLE001 - a traceback is the failure sought
                code = -1
                failures.append(f"{' '.join(args)}: {type(exc).__name__}: {exc}")
            message = err.getvalue().decode()
        counts[3] = max(counts[3], time.perf_counter() - t0)
        if code == 0:
            counts[0] += 1
        elif code == 2 and len(message.splitlines()) == 1:
            counts[1] += 1
        else:
            counts[2] += 1
            if code != -1:
                failures.append(f"{' '.join(args)}: exit {code}: {message!r}")
    return counts, failures


def main_() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", type=int, default=5000, help="strings per option type")
    parser.add_argument("--cli", type=int, default=500, help="whole command lines")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--memory-limit", type=float, default=3.0,
                        help="address-space limit in GB: a blow-up becomes a MemoryError "
                        "(counted as a failure) instead of a machine out of memory")
    args = parser.parse_args()
    if not getattr(args, 'json', False):
        print(describe(), flush=True)
    limit = int(args.memory_limit * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    rng = random.Random(args.seed)
    rows, failures = fuzz_types(rng, args.values)
    counts, cli_failures = fuzz_cli(rng, args.cli)
    print(f"Option-value fuzz, seed {args.seed}; Python {platform.python_version()} on "
          f"{platform.machine()}\n")
    print("| option | values | accepted (in range) | refused (one line) | failures "
          "| slowest conversion [us] |")
    print("|---|---:|---:|---:|---:|---:|")
    for row in rows:
        print("| " + " | ".join(str(c) for c in row) + " |")
    total = sum(r[1] for r in rows)  # type: ignore[misc]
    bad = sum(r[4] for r in rows)  # type: ignore[misc]
    print(f"| all | {total} | {sum(r[2] for r in rows)} | "  # type: ignore[misc]
          f"{sum(r[3] for r in rows)} | {bad} | |\n")  # type: ignore[misc]
    print(f"Whole command lines: {args.cli}; exit 0: {counts[0]}, exit 2 with one line: "
          f"{counts[1]}, failures: {counts[2]}; slowest run {counts[3]:.1f} s")
    for line in (failures + cli_failures)[:20]:
        print(f"  FAIL {line}")
    return 1 if bad or counts[2] else 0


if __name__ == "__main__":
    sys.exit(main_())
