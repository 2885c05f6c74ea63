"""``import jointride``: the subpackages and the main entry points, loaded on first use."""

import subprocess
import sys

import pytest

import jointride


def test_import_is_light():
    code = "import sys, jointride; print('numpy' in sys.modules, 'click' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["False", "False"]


@pytest.mark.parametrize("name", ["model", "profiles", "standards", "io", "export", "plotting",
                                  "units", "jit", "jobs"])
def test_subpackages_are_attributes(name):
    import importlib

    assert getattr(jointride, name) is importlib.import_module(f"jointride.{name}")


def test_every_top_level_name_resolves():
    for name in jointride.__all__:
        assert getattr(jointride, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        jointride.nope  # noqa: B018


def test_paper_case_with_a_tire_pressure_in_three_lines():
    """The README's case: wc = W / (p b) = 4000 N / (220 kPa x 0.16 m) (Huang sec. 3.1.4)."""
    rec = jointride.joint_record(slab_length=4.5, joint_width=0.010, fault=0.003,
                                 tire_pressure=220e3, time_domain=False).to_dict()
    assert rec["contact_length_mm"] == pytest.approx(1e3 * 4000.0 / (220e3 * 0.16), rel=1e-12)
    assert rec["tire_pressure_kpa"] == 220.0
    # the same case through evaluate_joint with the tire pressure, and with the contact length
    geo = jointride.JointGeometry(4.5, 0.010, 0.003, contact_length=4000.0 / (220e3 * 0.16))
    by_length = jointride.evaluate_joint(geo, time_domain=False)
    by_tire = jointride.evaluate_joint(jointride.JointGeometry(4.5, 0.010, 0.003),
                                       tire_pressure=220e3, time_domain=False)
    assert by_tire.psi == pytest.approx(by_length.psi, rel=1e-12)
    assert rec["psi"] == pytest.approx(by_length.psi, rel=1e-12)


def test_record_errors_name_the_parameter():
    from jointride.errors import InputError

    with pytest.raises(InputError, match=r"^tire_pressure=-1.0: expected a value > 0"):
        jointride.joint_record(fault=0.003, tire_pressure=-1.0)
    with pytest.raises(InputError, match=r"^contact_length: give either"):
        jointride.joint_record(contact_length=0.15, tire_pressure=220e3)
