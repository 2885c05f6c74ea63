"""The live joint-model workbook, recalculated by LibreOffice: equal to the CLI to 1e-9.

The workbook is written by openpyxl, which stores formulas without cached values; the
numbers read back from LibreOffice's converted copy are therefore LibreOffice's own
(``test_written_file_holds_no_values`` checks the absence).  The reference values are
the CLI's ``jointride joint --json`` record (numpy sums over the same harmonics) and, for
changed inputs, :func:`jointride.model.joints.evaluate_joint` and
:func:`jointride.model.baseroad.joints_on_base_road`.

Without LibreOffice (``soffice``) the recalculation tests are skipped, except under
``CI=true``, where a missing LibreOffice is a failure (``.ci/run`` installs
``libreoffice-calc-nogui``).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import openpyxl
import pytest

from jointride.cli import main
from jointride.errors import InputError
from jointride.export.joint_workbook import (
    DERIVED,
    INPUTS,
    RESULTS,
    joint_workbook,
    write_joint_workbook,
)
from jointride.model.baseroad import base_road, joints_on_base_road
from jointride.model.geometry import JointGeometry
from jointride.model.joints import evaluate_joint, n_harmonics
from jointride.model.spectra import piecewise_linear_coefficients
from jointride.model.vehicle import get_vehicle

#: Eq. 9, 10 and 12 and the base-road combination: the same sums as the CLI, in another
#: order and in real arithmetic, so rounding error only (measured about 1e-12 at most).
REL = 1e-9
#: The joints-alone exact IRI with the moving average: a 512-point rectangle rule on a
#: waveform with kinks (measured 3.5e-6 to 4.6e-5, the latter for a 12 m period).
REL_EXACT_MA = 1e-4

#: The record keys the workbook reproduces to REL.
KEYS = ("sigma_j_m_per_s3", "psi", "iri_gaussian_m_per_km")
BASE_KEYS = ("iri_base_m_per_km", "iri_total_m_per_km", "iri_increase_m_per_km",
             "sigma_j_base_m_per_s3", "sigma_j_total_m_per_s3", "psi_base", "psi_total",
             "psi_reduction")

#: CLI cases: (id, options).  The three patterns, tire or contact length, the Liu & Wang
#: vehicle for jerk and (non-standard) for IRI at another speed, base roads as an ISO
#: class and as an IRI (the changed copy below: a third).
CASES = [
    ("staircase-default", ["--fault=3mm"]),
    ("alternating-c", ["--pattern=alternating", "--slab-length=6m", "--fault=5mm",
                       "--contact-length=150mm", "--speed=100km/h", "--base-road=C"]),
    ("aligned-iri", ["--pattern=aligned", "--joint-width=20mm", "--base-road=1.5m/km"]),
    ("staircase-custom", ["--fault=2mm", "--slab-length=3.7m", "--vehicle=liu-wang",
                          "--sigma-j0=5", "--beta=3", "--tire-pressure=300kPa",
                          "--wheel-load=5kN", "--iri-vehicle=liu-wang", "--iri-speed=60km/h",
                          "--speed=60km/h"]),
]


def _soffice() -> str | None:
    exe = shutil.which("soffice") or shutil.which("libreoffice")
    if exe is None:
        if os.environ.get("CI") == "true":
            pytest.fail("LibreOffice is not installed; .ci/run installs Debian's "
                        "libreoffice-calc-nogui")
        pytest.skip("LibreOffice is not installed (apt-get install libreoffice-calc-nogui)")
    return exe


#: LibreOffice's setting "recalculation on file load" for Excel 2007+ files: 0 = always.
_RECALC_ALWAYS = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
 xmlns:xs="http://www.w3.org/2001/XMLSchema" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode"
 oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""


def recalculate(paths: list[Path], workdir: Path) -> dict[Path, openpyxl.Workbook]:
    """Open each workbook in LibreOffice headless, recalculate, save a copy; read the values.

    One LibreOffice run for all files; its own user profile (no lock with another run),
    set to recalculate every formula on load.
    """
    exe = _soffice()
    profile = workdir / "lo-profile"
    (profile / "user").mkdir(parents=True, exist_ok=True)
    (profile / "user" / "registrymodifications.xcu").write_text(_RECALC_ALWAYS)
    out = workdir / "recalculated"
    out.mkdir(exist_ok=True)
    subprocess.run([exe, "--headless", "--norestore", f"-env:UserInstallation={profile.as_uri()}",
                    "--convert-to", "xlsx:Calc MS Excel 2007 XML", "--outdir", str(out),
                    *map(str, paths)], check=True, capture_output=True, timeout=900)
    return {p: openpyxl.load_workbook(out / p.name, data_only=True, read_only=True)
            for p in paths}


def value(wb: openpyxl.Workbook, ref: str):
    sheet, cell = ref.split("!")
    return wb[sheet.strip("'")][cell.replace("$", "")].value


def cli_record(args: list[str], capsys) -> dict:
    code = main(["joint", "--no-time-domain", "--json", *args])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


@pytest.fixture(scope="module")
def recalculated(tmp_path_factory):
    """The CLI's workbooks of CASES, a changed-input copy and a truncated one, recalculated."""
    _soffice()
    work = tmp_path_factory.mktemp("joint_workbook")
    files: dict[str, Path] = {}
    for name, args in CASES:
        files[name] = work / f"{name}.xlsx"
        assert main(["joint", "--no-time-domain", *args, "--xlsx", str(files[name])]) == 0
    # inputs changed in the file, as a user would in Excel (openpyxl keeps the formulas)
    changed = openpyxl.load_workbook(files["staircase-default"])
    for key, val in CHANGES.items():
        sheet, cell = INPUTS[key].split("!")
        changed[sheet.strip("'")][cell.replace("$", "")] = val
    files["changed"] = work / "changed.xlsx"
    changed.save(files["changed"])
    files["truncated"] = work / "truncated.xlsx"
    write_joint_workbook(files["truncated"], JointGeometry(4.5, 0.01, 0.003), n_rows=500)
    books = recalculate(list(files.values()), work)
    yield {name: books[path] for name, path in files.items()}, files
    for book in books.values():
        book.close()  # read-only workbooks hold their file open


#: The input cells changed in the file: every block of the inputs moves.
CHANGES = {"Pattern": "alternating", "SlabLength": 5.2, "JointWidthMM": 6.0, "FaultMM": 4.5,
           "ContactFrom": "contact length", "ContactMM": 140.0, "SpeedKMH": 90.0,
           "Jerk_k2": 70.0, "Jerk_c": 5.0, "Jerk_ct": 0.2, "Beta": 2.5, "SigmaJ0": 4.0,
           "BaseKind": "IRI", "BaseIRI": 2.0}


@pytest.mark.parametrize("name,args", CASES, ids=[c[0] for c in CASES])
def test_recalculated_results_equal_the_cli(recalculated, name, args, capsys):
    books, _ = recalculated
    record = cli_record(args, capsys)
    wb = books[name]
    assert value(wb, DERIVED["Status"]) == "OK"
    for key in KEYS:
        assert value(wb, RESULTS[key]) == pytest.approx(record[key], rel=REL, abs=1e-300), key
    assert value(wb, RESULTS["iri_exact_ma_m_per_km"]) == pytest.approx(
        record["iri_exact_ma_m_per_km"], rel=REL_EXACT_MA)
    if "base_label" in record:
        for key in BASE_KEYS:
            assert value(wb, RESULTS[key]) == pytest.approx(record[key], rel=REL,
                                                            abs=1e-12), key


def test_changed_inputs_recompute(recalculated):
    """The Model sheet's inputs changed with openpyxl; LibreOffice recomputes all of it."""
    books, _ = recalculated
    wb = books["changed"]
    geo = JointGeometry(5.2, 0.006, 0.0045, contact_length=0.14, pattern="alternating")
    car = get_vehicle("golden-car").replace(k2=70.0, c=5.0, ct=0.2)
    kw = {"vehicle": car, "speed": 90 / 3.6, "sigma_j0": 4.0, "beta": 2.5}
    res = joints_on_base_road(geo, base_road(2.0), **kw)
    joints = evaluate_joint(geo, time_domain=False, **kw)
    assert value(wb, DERIVED["NHarm"]) == n_harmonics(geo.period)
    assert value(wb, RESULTS["sigma_j_m_per_s3"]) == pytest.approx(joints.sigma_j, rel=REL)
    assert value(wb, RESULTS["psi"]) == pytest.approx(joints.psi, rel=REL)
    assert value(wb, RESULTS["iri_gaussian_m_per_km"]) == pytest.approx(joints.iri_gaussian,
                                                                        rel=REL)
    assert value(wb, RESULTS["iri_base_m_per_km"]) == pytest.approx(2.0, rel=REL)
    for key in BASE_KEYS:
        assert value(wb, RESULTS[key]) == pytest.approx(res.to_dict()[key], rel=REL), key


def test_harmonics_sheet_holds_the_coefficients_of_eqs_3_4(recalculated):
    """A_n and phi_n of the Harmonics sheet against the closed form of jointride.model.spectra."""
    books, _ = recalculated
    ws = books["alternating-c"]["Harmonics"]
    geo = JointGeometry(6.0, 0.01, 0.005, contact_length=0.15, pattern="alternating")
    c = piecewise_linear_coefficients(geo.profile(), 50)
    rows = list(ws.iter_rows(min_row=3, max_row=52, values_only=True))
    a_mm = np.array([r[13] for r in rows])
    phi = np.array([r[14] for r in rows])
    keep = np.abs(c) > 1e-12 * np.abs(c).max()  # even harmonics of the alternating pattern are 0
    np.testing.assert_allclose(a_mm, 1000 * np.abs(c), rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(np.exp(1j * phi[keep]), np.exp(-1j * np.angle(c[keep])),
                               atol=1e-9)


def test_fault_sweep_rows_equal_the_model(recalculated):
    """The sweep row at fault 2 step equals the model run at that fault."""
    books, _ = recalculated
    ws = books["staircase-default"]["Fault sweep"]
    row = next(ws.iter_rows(min_row=5, max_row=5, values_only=True))
    fault_mm = row[0]
    assert fault_mm == pytest.approx(1.0)  # 2 x 0.5 mm, the step written for a 3 mm fault
    res = evaluate_joint(JointGeometry(4.5, 0.01, fault_mm / 1000), time_domain=False)
    assert row[1] == pytest.approx(res.sigma_j, rel=REL)
    assert row[2] == pytest.approx(res.psi, rel=REL)
    assert row[3] == pytest.approx(res.iri_gaussian, rel=REL)


def test_fault_sweep_on_a_base_road_equals_the_model(recalculated):
    """Alternating 6 m slabs on ISO class C at 100 km/h: the row at fault 1 mm (2 x 0.5 mm)."""
    books, _ = recalculated
    ws = books["alternating-c"]["Fault sweep"]
    row = next(ws.iter_rows(min_row=5, max_row=5, values_only=True))
    assert row[0] == pytest.approx(1.0)
    geo = JointGeometry(6.0, 0.01, 0.001, contact_length=0.15, pattern="alternating")
    res = joints_on_base_road(geo, base_road("C"), speed=100 / 3.6)
    assert row[4] == pytest.approx(res.sigma_j_total, rel=REL)
    assert row[5] == pytest.approx(res.psi_total, rel=REL)
    assert row[6] == pytest.approx(res.psi_reduction, rel=REL)
    assert row[7] == pytest.approx(res.iri_total, rel=REL)
    assert row[8] == pytest.approx(res.iri_increase, rel=REL, abs=1e-12)


def test_truncated_sheet_says_so(recalculated):
    books, _ = recalculated
    wb = books["truncated"]
    assert value(wb, DERIVED["NHarm"]) == 902
    assert "truncated" in value(wb, DERIVED["Status"])


def test_written_file_holds_no_values(recalculated):
    """openpyxl stores no cached results, so every number above is LibreOffice's."""
    _, files = recalculated
    raw = openpyxl.load_workbook(files["staircase-default"], data_only=True, read_only=True)
    assert all(value(raw, ref) is None for ref in RESULTS.values())
    formulas = openpyxl.load_workbook(files["staircase-default"], read_only=True)
    assert all(str(value(formulas, ref)).startswith("=") for ref in RESULTS.values())
    raw.close()
    formulas.close()


def test_inputs_have_units_and_validation():
    wb = joint_workbook(JointGeometry(4.5, 0.01, 0.003), n_rows=10)
    ws = wb["Model"]
    validated = {str(rng) for dv in ws.data_validations.dataValidation for rng in dv.sqref.ranges}
    for name, ref in INPUTS.items():
        cell = ref.split("!")[1].replace("$", "")
        assert cell in validated, name
        assert ws[cell].value is not None, name
    pattern = next(dv for dv in ws.data_validations.dataValidation
                   if INPUTS["Pattern"].split("!")[1].replace("$", "") in str(dv.sqref))
    assert pattern.type == "list" and "alternating" in pattern.formula1
    assert wb.calculation.fullCalcOnLoad


def test_base_road_the_sheet_cannot_hold_is_refused():
    road = base_road("C", waviness=3.0)
    with pytest.raises(InputError, match="waviness"):
        joint_workbook(JointGeometry(4.5, 0.01, 0.003), base=road, n_rows=10)
    with pytest.raises(InputError, match="ISO 8608 class"):
        joint_workbook(JointGeometry(4.5, 0.01, 0.003), base="Z", n_rows=10)


def test_cli_refuses_a_non_xlsx_path(tmp_path, capsys):
    code = main(["joint", "--fault=3mm", "--no-time-domain", "--xlsx", str(tmp_path / "a.csv")])
    assert code == 2
    assert "--xlsx" in capsys.readouterr().err
