"""--vehicle custom --k1 --k2 --c --mu --ct: a quarter car of the user's own parameters."""

import json

import pytest

from jointride.cli import main
from jointride.errors import InputError
from jointride.model.joints import evaluate_joint
from jointride.model.vehicle import PRESETS, QuarterCar
from jointride.units import parse_quantity

#: The Golden Car of ASTM E1926 clause 7.1 (Sayers 1995), typed as a user would.
GOLDEN = ["--vehicle", "custom", "--k1", "653/s^2", "--k2", "63.3/s^2", "--c", "6/s",
          "--mu", "0.15"]


def run_json(capsys, *args):
    code = main([*args, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def run_error(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 2 and err.startswith("jointride: error: ") and err.count("\n") == 1, err
    return err.strip()


def same_but_vehicle(custom, preset):
    assert custom["vehicle"].startswith("custom (k1 653/s^2, k2 63.3/s^2, c 6/s, mu 0.15")
    return {k: v for k, v in custom.items() if k != "vehicle"} == {
        k: v for k, v in preset.items() if k != "vehicle"}


@pytest.mark.parametrize("case", [
    ["--fault", "3mm", "--no-time-domain"],
    ["--fault", "2mm", "--speed", "100km/h", "--base-road", "1.0m/km", "--units", "us"],
])
def test_golden_car_constants_give_the_golden_car_document(capsys, case):
    # the same constants make the same QuarterCar: every number equal, bit for bit
    preset = run_json(capsys, "joint", *case)
    custom = run_json(capsys, "joint", *case, *GOLDEN)
    assert same_but_vehicle(custom, preset)


def test_sweep_and_max_fault_take_the_custom_vehicle(capsys):
    preset = run_json(capsys, "sweep", "fault", "--values", "1mm,3mm")
    custom = run_json(capsys, "sweep", "fault", "--values", "1mm,3mm", *GOLDEN)
    assert custom == preset  # the sweep's rows name no vehicle
    preset = run_json(capsys, "max-fault", "--target", "psi_reduction", "--limit", "0.5")
    custom = run_json(capsys, "max-fault", "--target", "psi_reduction", "--limit", "0.5",
                      *GOLDEN)
    # the echoed inputs name the vehicle; everything else is the same
    assert preset.pop("vehicle") == "golden-car"
    assert custom.pop("vehicle") == "custom (k1 653/s^2, k2 63.3/s^2, c 6/s, mu 0.15, ct 0/s)"
    assert custom == preset


def test_a_custom_vehicle_is_the_library_quarter_car(capsys):
    """Other constants: the record is the library's evaluate_joint of that QuarterCar."""
    doc = run_json(capsys, "joint", "--fault", "3mm", "--no-time-domain", "--vehicle", "custom",
                   "--k1", "800/s^2", "--k2", "120 s^-2", "--c", "9s^-1", "--mu", "0.2",
                   "--ct", "0.1/s")
    car = QuarterCar(k1=800.0, k2=120.0, c=9.0, mu=0.2, ct=0.1)
    from jointride.model.geometry import JointGeometry
    from jointride.model.tire import contact_length

    geo = JointGeometry(slab_length=4.5, joint_width=0.01, fault=0.003,
                        contact_length=contact_length(220e3, 4e3, 0.16), pattern="staircase")
    res = evaluate_joint(geo, vehicle=car, speed=80 / 3.6, time_domain=False).to_dict()
    # 1e-12 relative: the CLI parses 80km/h as 80 * (1/3.6), this test as 80/3.6
    assert doc["sigma_j_m_per_s3"] == pytest.approx(res["sigma_j_m_per_s3"], rel=1e-12)
    assert doc["psi"] == pytest.approx(res["psi"], rel=1e-12)
    golden = run_json(capsys, "joint", "--fault", "3mm", "--no-time-domain")
    assert doc["sigma_j_m_per_s3"] != golden["sigma_j_m_per_s3"]  # the vehicle mattered
    assert doc["iri_exact_m_per_km"] == golden["iri_exact_m_per_km"]  # IRI: Golden Car


@pytest.mark.parametrize(("args", "needle"), [
    (["--vehicle", "custom", "--k1", "653/s^2"], "give --k2, --c, --mu too"),
    (["--k2", "63.3/s^2"], "--k2: custom vehicle parameters need --vehicle=custom"),
    (["--vehicle", "custom", "--k1", "653", "--k2", "63.3/s^2", "--c", "6/s", "--mu", "0.15"],
     "'653': no unit given; expected a stiffness"),
    (["--vehicle", "custom", "--k1", "6/s", "--k2", "63.3/s^2", "--c", "6/s", "--mu", "0.15"],
     "wrong kind of unit: '/s' is a damping unit"),
    (["--vehicle", "custom", "--k1", "653/s^2", "--k2", "1/s^2", "--c", "6/s", "--mu", "0.15"],
     "expected a suspension stiffness over sprung mass of 10-2000 /s^2"),
    (["--vehicle", "custom", "--k1", "653/s^2", "--k2", "63.3/s^2", "--c", "6/s", "--mu", "2"],
     "expected an unsprung over sprung mass of 0.01-1"),
])
def test_bad_custom_values_are_one_line_exit_2(capsys, args, needle):
    for command in (["joint"], ["sweep", "fault", "--values", "1mm"],
                    ["max-fault", "--target", "psi_total", "--limit", "2.5"]):
        assert needle in run_error(capsys, *command, *args)


def test_units_of_the_vehicle_parameters():
    # 1/s^2 and 1/s by definition: stiffness and damping per unit mass (N/m/kg, N s/m/kg)
    assert parse_quantity("653/s^2", "stiffness") == 653.0
    assert parse_quantity("63.3 s^-2", "stiffness") == 63.3
    assert parse_quantity("6 s^-1", "damping") == 6.0
    assert parse_quantity("61/s", "damping") == 61.0  # the number, then the unit "/s"
    with pytest.raises(InputError, match="cannot read it|unknown unit"):
        parse_quantity("6 1/s", "damping")  # no "1/s" unit: "61/s" would be ambiguous
    assert PRESETS["golden-car"] == QuarterCar(653.0, 63.3, 6.0, 0.15, 0.0, "golden-car")
