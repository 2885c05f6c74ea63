"""The one table of plausible sample intervals (jointride.checks.SPACING_LEVELS).

Three levels, used in three places: a file's interval (io.limits.check_spacing, refused),
the --spacing/--resample options (checks.RANGES["spacing"], refused) and the quality
warning (profiles.quality.spacing_warnings).  The bounds are the documented ones
(docs/options.md); the behaviour at each bound is that of before the table.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from jointride.checks import RANGES, SPACING_LEVELS
from jointride.cli.profiles import iri_command
from jointride.errors import FormatError
from jointride.io import read_profile
from jointride.io.limits import SPACING_RANGE_M
from jointride.io.limits import check_spacing as file_check
from jointride.profiles import quality

DOCS = Path(__file__).resolve().parents[1] / "docs"

#: The documented bounds [m]: 1 um-1 km (file), 1 um-10 m (option), 1 mm-1 m (warning).
DOCUMENTED = {"file": (1e-6, 1e3), "option": (1e-6, 10.0), "warning": (1e-3, 1.0)}


def test_levels_are_the_documented_bounds_and_nested():
    for name, (lo, hi) in DOCUMENTED.items():
        level = SPACING_LEVELS[name]
        assert (level.low, level.high) == (lo, hi)
        assert level.why and level.outside
    f, o, w = (SPACING_LEVELS[n] for n in ("file", "option", "warning"))
    assert f.low <= o.low <= w.low and w.high <= o.high <= f.high
    assert not SPACING_LEVELS["warning"].contains(math.nan)


def test_the_three_places_use_the_table():
    assert SPACING_RANGE_M == DOCUMENTED["file"]
    assert (RANGES["spacing"].low, RANGES["spacing"].high) == DOCUMENTED["option"]
    assert RANGES["spacing"].why == SPACING_LEVELS["option"].why
    assert (quality.SPACING_MIN, quality.SPACING_MAX) == DOCUMENTED["warning"]
    reasons = {t.name: t.reason for t in quality.THRESHOLDS}
    assert reasons["SPACING_MIN"] == SPACING_LEVELS["warning"].why_low
    assert reasons["SPACING_MAX"] == SPACING_LEVELS["warning"].why_high
    # docs/measured.md lists the quality thresholds with the same reasons
    measured = (DOCS / "measured.md").read_text(encoding="utf-8")
    assert SPACING_LEVELS["warning"].why_low in measured
    assert SPACING_LEVELS["warning"].why_high in measured


@pytest.mark.parametrize("metres, ok", [(1e-6, True), (0.99e-6, False), (1e3, True),
                                        (1.01e3, False), (math.inf, False), (0.0, False)])
def test_file_level_refuses_outside(metres, ok):
    if ok:
        assert file_check("a.erd", 2, "STEP", metres, "m", 1.0) == metres
    else:
        with pytest.raises(FormatError, match=r"a\.erd, line 2: STEP=.* m: expected a sample "
                           r"interval from 1e-06 m to 1000 m"):
            file_check("a.erd", 2, "STEP", metres, "m", 1.0)


def _erd(path: Path, step: float) -> str:
    y = np.sin(np.arange(40) * 0.3) * 1e-3
    head = f"ERDFILEV2.00\n1,40,1,1,5,{step!r},0\nTITLE   t\nUNITSNAM m\nXUNITS  m\nEND\n"
    path.write_text(head + "".join(f"{v:.6f}\n" for v in y), encoding="utf-8")
    return str(path)


def test_a_file_between_the_levels_is_read_with_a_warning(tmp_path):
    # 2 m: a file may give it (<= 1 km), but it is outside what profilers use (> 1 m)
    prof = read_profile(_erd(tmp_path / "coarse.erd", 2.0))
    assert prof.spacing == 2.0
    warned = quality.spacing_warnings(prof.spacing)
    assert [w.code for w in warned] == ["spacing"] and "above 1 m" in warned[0].message
    with pytest.raises(FormatError, match="STEP"):
        read_profile(_erd(tmp_path / "wild.erd", 2000.0))


@pytest.mark.parametrize("spacing, warns", [(0.0009, True), (0.001, False), (0.025, False),
                                            (1.0, False), (1.1, True)])
def test_warning_level(spacing, warns):
    assert bool(quality.spacing_warnings(spacing)) is warns


@pytest.mark.parametrize("value, refused", [("20m", True), ("0.0005mm", True), ("10m", False),
                                            ("25mm", False)])
def test_option_level(tmp_path, value, refused):
    path = tmp_path / "p.csv"  # elevations only: --spacing gives the interval
    y = np.sin(np.arange(4000) * 0.01) * 1e-3
    path.write_text("left_m\n" + "".join(f"{v:.6f}\n" for v in y), encoding="utf-8")
    res = CliRunner().invoke(iri_command, [str(path), "--no-psi", "--spacing", value])
    if refused:
        assert res.exit_code == 2
        assert "expected a sample interval of 0.001-10000 mm" in res.output
        assert SPACING_LEVELS["option"].why in res.output
    else:
        assert res.exit_code == 0, res.output
