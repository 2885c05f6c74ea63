"""What the commands print for a reader: no unexplained NaN, US units, fixed point, echoes."""

from __future__ import annotations

import json
import re
from importlib.resources import files as package_files

import pandas as pd
import pytest

from jointride.cli import COMMAND_GROUPS, cli, main
from jointride.model.geometry import JointGeometry
from jointride.model.joints import evaluate_joint

EXAMPLE = str(package_files("jointride") / "data" / "example_jcp.erd")
FT = 0.3048  # [m], exact by definition


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_sweep_without_time_domain_says_why_instead_of_nan(capsys, tmp_path):
    csv = tmp_path / "s.csv"
    code, out, err = run(capsys, "sweep", "fault", "--values", "0mm,2mm", "--csv", str(csv))
    assert code == 0, err
    assert "nan" not in out.lower()
    header = out.splitlines()[1]
    assert "iri_e1926" not in header and "iri_exact_ma_m_per_km" in header
    assert "iri_e1926: not computed" in out and "--time-domain" in out
    assert "iri_e1926_m_per_km" not in pd.read_csv(csv).columns


def test_sweep_with_time_domain_computes_the_column(capsys):
    code, out, err = run(capsys, "sweep", "fault", "--values", "2mm", "--time-domain", "--json")
    assert code == 0, err
    row = json.loads(out)["rows"][0]
    # the E1926 simulation against the exact steady state (tests/model/test_joints.py)
    assert row["iri_e1926_m_per_km"] == pytest.approx(row["iri_exact_ma_m_per_km"], rel=5e-3)


@pytest.mark.parametrize("psi", ["3", "1.5"])
def test_smooth_explains_an_undefined_eq18(capsys, psi):
    # the 3 mm joints alone rate 3.03; a measured road with them rates lower, so Eq. 18
    # as printed, sqrt(PSI_m^2 - PSI_o^2), is the root of a negative number
    code, out, err = run(capsys, "smooth", "--iri", "2m/km", "--psi", psi, "--fault", "3mm")
    assert code == 0, err
    assert "nan" not in out.lower()
    assert "note: psi_smoothed_printed_eq18: not defined" in out
    psi_o = evaluate_joint(JointGeometry(4.5, 0.01, 0.003), time_domain=False).psi
    assert f"PSI_o = {psi_o:.2f}" in out and f"PSI_m = {float(psi):.2f}" in out
    code, out, _ = run(capsys, "smooth", "--iri", "2m/km", "--psi", "3", "--fault", "3mm",
                       "--json")
    doc = json.loads(out)
    assert doc["psi_smoothed_printed_eq18"] is None
    assert "psi_smoothed_printed_eq18: not defined" in doc["notes"]


def test_iri_text_in_us_units_gives_jerk_in_ft_per_s3(capsys):
    code, si, err = run(capsys, "iri", EXAMPLE, "--json")
    assert code == 0, err
    psi = json.loads(si)["files"][0]["psi"]
    first = next(iter(psi.values()))
    code, us, err = run(capsys, "iri", EXAMPLE, "--units", "us")
    assert code == 0, err
    lines = [ln for ln in us.splitlines() if "sigma_J" in ln]
    assert lines and all("m/s^3" not in ln and "km/h" not in ln for ln in lines)
    value = float(re.search(r"sigma_J ([0-9.]+) ft/s\^3 at 50 mph", lines[0]).group(1))
    assert value == pytest.approx(first["sigma_j_m_per_s3"] / FT, rel=1e-3)  # 4 digits


def test_profilograph_index_in_fixed_point(capsys):
    code, out, err = run(capsys, "profilograph", EXAMPLE, "--json")
    assert code == 0, err
    doc = json.loads(out)["files"][0]["channels"]
    name, channel = next(iter(doc.items()))
    code, text, err = run(capsys, "profilograph", EXAMPLE)
    assert code == 0, err
    assert "e+" not in text
    shown = re.search(rf"{name}: Profile Index ([0-9]+) mm/km", text)
    assert shown and int(shown.group(1)) == round(channel["profile_index_mm_per_km"])
    code, text, err = run(capsys, "profilograph", EXAMPLE, "--units", "us")
    assert re.search(rf"{name}: Profile Index [0-9]+\.[0-9] in/mi", text), text


def test_max_fault_echoes_its_inputs(capsys):
    code, out, err = run(capsys, "max-fault", "--target", "psi_reduction", "--limit", "0.5",
                         "--slab-length", "6m", "--speed", "100km/h", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["slab_length_m"] == 6.0 and doc["pattern"] == "staircase"
    assert doc["speed_m_per_s"] == pytest.approx(100 / 3.6)
    assert doc["joint_width_mm"] == pytest.approx(10.0)
    assert doc["vehicle"] == "golden-car" and doc["base_road"] == "1.0m/km"
    code, text, _ = run(capsys, "max-fault", "--target", "psi_reduction", "--limit", "0.5")
    assert text.splitlines()[0].split()[:3] == ["slab_length_m", "4.5", "m"]


def test_help_lists_commands_in_groups_with_whole_summaries(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0
    titles = [t for t, _ in COMMAND_GROUPS]
    positions = [out.index(f"{t}:") for t in titles]
    assert positions == sorted(positions)
    joined = " ".join(out.split())  # summaries wrapped over lines read as one
    for _, names in COMMAND_GROUPS:
        for name in names:
            summary = cli.commands[name].get_short_help_str(limit=1000)
            assert f"{name} {summary}" in joined, name
    assert set(cli.commands) == {n for _, g in COMMAND_GROUPS for n in g}
    assert "Other commands" not in out
