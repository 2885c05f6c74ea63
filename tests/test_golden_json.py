"""Golden ``--json`` output of every command: a refactor must keep it byte-identical.

Each case runs one command (the shipped example profile, and the model commands with
the arguments the README shows) and compares its stdout with the file recorded under
``tests/data/golden/`` before the library layer was moved out of the command line.
Only what truly varies between machines and runs is normalised: the absolute paths of
the input files and the package version.

Regenerate after an intended change of output with::

    JOINTRIDE_REGEN_GOLDEN=1 python -m pytest tests/test_golden_json.py

(``FAULT_DETECTOR_CASES`` below lists the cases that run the fault detector, whose
output changes on purpose; with ``JOINTRIDE_REGEN_GOLDEN=faults`` only those are
rewritten.  ``JOINTRIDE_REGEN_GOLDEN=rounding`` rewrites a case only when its output has
the same structure, keys and strings and every number that changed moved by at most
:data:`ROUNDING` relative: a change of summation order, never of results.)
"""

from __future__ import annotations

import contextlib
import io
import os
from importlib.resources import files
from pathlib import Path

import pytest

import jointride
from jointride.cli import main

EXAMPLE = str(files("jointride") / "data" / "example_jcp.erd")
GOLDEN = Path(__file__).parent / "data" / "golden"
CORPUS = Path(__file__).parent / "io" / "data"

#: name -> command line (``--json`` is appended)
CASES: dict[str, list[str]] = {
    # the model commands, as in the README's examples
    "joint-readme": ["joint", "--slab-length", "4.5m", "--joint-width", "10mm", "--fault", "3mm",
                     "--pattern", "alternating", "--contact-length", "150mm", "--speed", "80km/h",
                     "--vehicle", "golden-car"],
    "joint-readme-us": ["joint", "--slab-length", "4.5m", "--joint-width", "10mm", "--fault",
                        "3mm", "--pattern", "alternating", "--contact-length", "150mm",
                        "--speed", "80km/h", "--vehicle", "golden-car", "--units", "us"],
    "joint-tire-base-road": ["joint", "--fault", "3mm", "--tire-pressure", "32psi",
                             "--wheel-load", "4kN", "--base-road", "1.0m/km"],
    "joint-custom-vehicle": ["joint", "--fault", "3mm", "--no-time-domain", "--vehicle",
                             "custom", "--k1", "700/s^2", "--k2", "80/s^2", "--c", "7/s",
                             "--mu", "0.2", "--ct", "0.1/s"],
    "sweep-fault": ["sweep", "fault", "--values", "0mm,1mm,2mm,3mm,4mm,6mm", "--pattern",
                    "staircase"],
    "sweep-pressure": ["sweep", "tire-pressure", "--values", "180kPa,250kPa"],
    "max-fault-iri": ["max-fault", "--target", "iri_increase", "--limit", "0.5m/km",
                      "--slab-length", "15ft"],
    "max-fault-psi": ["max-fault", "--target", "psi_total", "--limit", "2.5"],
    "random-faults": ["random-faults", "--joints", "60", "--mean", "3mm", "--sd", "1.5mm"],
    "smooth": ["smooth", "--iri", "2.4m/km", "--psi", "2.9", "--fault", "3mm"],
    "calibrate": ["calibrate", "--table"],
    # the profile commands on the shipped example
    "iri": ["iri", EXAMPLE],
    "iri-segments-us": ["iri", EXAMPLE, "--segment-length", "0.1mi", "--units", "us"],
    "faults": ["faults", EXAMPLE],
    "faults-sections": ["faults", EXAMPLE, "--section-length", "0.1mi"],
    "faults-no-model-us": ["faults", EXAMPLE, "--no-model", "--units", "us"],
    "psd": ["psd", EXAMPLE],
    "straightedge-us": ["straightedge", EXAMPLE, "--length", "10ft", "--threshold", "0.125in",
                        "--units", "us"],
    "profilograph": ["profilograph", EXAMPLE, "--blanking-band", "0mm"],
    "compare": ["compare", EXAMPLE, EXAMPLE],
    "grind": ["grind", EXAMPLE, "--target", "1.3m/km"],
    "grind-faults": ["grind", EXAMPLE, "--faults"],
    # the readers' test corpus
    "iri-corpus-pro": ["iri", str(CORPUS / "txdot_style.pro")],
    "iri-corpus-text": ["iri", str(CORPUS / "sorel_profile_1.txt"), "--segment-length", "50m"],
}

#: The cases whose output changes on purpose when the fault detector changes
#: (regenerate them with ``JOINTRIDE_REGEN_GOLDEN=faults``).
FAULT_DETECTOR_CASES = ["faults", "faults-sections", "faults-no-model-us", "grind-faults"]
#: Largest relative change of a number that ``JOINTRIDE_REGEN_GOLDEN=rounding`` accepts
#: (a few hundred roundings of float64). [-]
ROUNDING = 1e-12


def rounding_only(old: object, new: object, where: str = "") -> list[str]:
    """Where ``new`` differs from ``old`` by more than rounding (empty: rounding only)."""
    if isinstance(old, dict) and isinstance(new, dict):
        if list(old) != list(new):
            return [f"{where}: keys {list(old)} -> {list(new)}"]
        return [p for k in old for p in rounding_only(old[k], new[k], f"{where}.{k}")]
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{where}: {len(old)} -> {len(new)} items"]
        return [p for i, (a, b) in enumerate(zip(old, new, strict=True))
                for p in rounding_only(a, b, f"{where}[{i}]")]
    if (isinstance(old, float) and isinstance(new, float) and old != new
            and abs(new - old) <= ROUNDING * max(abs(old), abs(new))):
        return []
    return [] if old == new and type(old) is type(new) else [f"{where}: {old!r} -> {new!r}"]


def normalise(text: str) -> str:
    """The output with the input files' absolute paths and the package version replaced."""
    text = text.replace(EXAMPLE, "<EXAMPLE>").replace(str(Path(EXAMPLE).parent), "<DATA>")
    text = text.replace(str(CORPUS), "<CORPUS>")
    return text.replace(f'"{jointride.__version__}"', '"<VERSION>"')


def run(argv: list[str]) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main([*argv, "--json"])
    assert status == 0, f"jointride {' '.join(argv)} exited with {status}"
    return normalise(out.getvalue())


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_json(name: str) -> None:
    path = GOLDEN / f"{name}.json"
    text = run(CASES[name])
    regen = os.environ.get("JOINTRIDE_REGEN_GOLDEN", "")
    if regen == "rounding" and path.exists():
        import json

        moved = rounding_only(json.loads(path.read_text(encoding="utf-8")), json.loads(text))
        assert not moved, f"more than rounding changed: {moved[:5]}"
    if (regen in ("1", "rounding") or (regen == "faults" and name in FAULT_DETECTOR_CASES)
            or not path.exists()):
        if not regen:
            pytest.fail(f"no golden output {path.name}: record it with JOINTRIDE_REGEN_GOLDEN=1")
        path.write_text(text, encoding="utf-8")
    assert text == path.read_text(encoding="utf-8"), f"jointride {' '.join(CASES[name])} --json"


def test_rounding_only_tells_rounding_from_results() -> None:
    old = {"iri_m_per_km": 1.25, "n": 3, "code": "ok", "xs": [0.1, 2.0]}
    assert rounding_only(old, {**old, "iri_m_per_km": 1.25 * (1 + 3e-16)}) == []
    assert rounding_only(old, {**old, "xs": [0.1 + 2e-17, 2.0]}) == []
    assert rounding_only(old, {**old, "iri_m_per_km": 1.25 * (1 + 1e-9)})  # a result moved
    assert rounding_only(old, {**old, "n": 4})  # integers are exact
    assert rounding_only(old, {**old, "code": "ko"})
    assert rounding_only(old, {**old, "xs": [0.1]})
    assert rounding_only(old, {"n": 3, "iri_m_per_km": 1.25, "code": "ok", "xs": [0.1, 2.0]})


def test_regenerate_names_cases() -> None:
    assert set(FAULT_DETECTOR_CASES) <= set(CASES)
