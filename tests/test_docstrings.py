"""Meta-test: every public function and class of the library is documented, with units."""

import importlib
import inspect

import pytest

MODULES = ["model.vehicle", "model.geometry", "model.tire", "model.spectra", "model.indices",
           "standards.e1926", "model.joints", "model.random_faults", "model.smoothing",
           "model.roughness", "model.baseroad", "model.calibration", "model.sweeps",
           "profiles.dropouts", "profiles.segments", "profiles.jerk", "profiles.reports",
           "profiles.faults", "profiles.survey", "profiles.quality", "profiles.sections",
           "units", "atomic", "io.erd", "io.text", "profile", "checks", "profiles.synthetic",
           "profiles.psd", "profiles.straightedge", "profiles.profilograph",
           "profiles.compare", "profiles.grinding", "io.header", "io.units", "io.pro", "batch",
           "demo", "plotting.measured", "plotting.analyses", "plotting.runs", "plotting.joints",
           "export.xlsx", "export.pdf", "export.joint_workbook", "plotting.reports", "web.api"]


def public_members(name):
    mod = importlib.import_module(f"jointride.{name}")
    for attr, obj in vars(mod).items():
        if attr.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield f"{name}.{attr}", obj


ALL = [m for name in MODULES for m in public_members(name)]


@pytest.mark.parametrize("qualname, obj", ALL, ids=[q for q, _ in ALL])
def test_documented(qualname, obj):
    doc = inspect.getdoc(obj)
    assert doc and len(doc) > 20, f"{qualname} has no docstring"


NUMERIC_MODULES = {"model.vehicle", "model.geometry", "model.tire", "model.spectra",
                   "model.indices", "standards.e1926", "model.roughness", "model.baseroad",
                   "model.random_faults", "model.smoothing"}


@pytest.mark.parametrize(
    "qualname, obj",
    [(q, o) for q, o in ALL if q.rsplit(".", 1)[0] in NUMERIC_MODULES and inspect.isfunction(o)
     and not q.split(".")[-1].startswith(("check_", "get_"))],
)
def test_numeric_functions_state_units(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    assert "[" in doc and "]" in doc, f"{qualname}: no unit in [brackets]"


#: Modules whose public functions all have numpydoc Parameters and Returns sections.
NUMPYDOC_MODULES = {"model.vehicle", "model.tire", "model.geometry", "model.baseroad",
                    "model.calibration", "model.joints", "model.random_faults",
                    "model.roughness", "model.smoothing", "model.sweeps", "model.spectra",
                    "model.indices", "standards.e1926", "units", "checks", "atomic", "profile",
                    "io.text", "io.header", "io.units", "io.erd", "io.pro", "batch", "demo",
                    "plotting.measured", "plotting.analyses", "plotting.runs",
                    "plotting.joints", "cli.options",
                    "profiles.faults",
                    "profiles.dropouts", "profiles.segments", "profiles.jerk", "profiles.reports",
                    "profiles.quality", "profiles.survey", "profiles.sections",
                    "profiles.synthetic", "profiles.psd", "profiles.straightedge",
                    "profiles.profilograph", "profiles.compare", "profiles.grinding", "web.api",
                    "export.joint_workbook"}


@pytest.mark.parametrize(
    "qualname, obj",
    [(q, o) for q, o in ALL if q.rsplit(".", 1)[0] in NUMPYDOC_MODULES and inspect.isfunction(o)],
)
def test_numpydoc_sections(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    sig = inspect.signature(obj)
    if sig.parameters:
        assert "Parameters\n----------" in doc, f"{qualname}: no Parameters section"
    if sig.return_annotation not in (None, "None", inspect.Signature.empty):
        assert "Returns\n-------" in doc or "Yields\n------" in doc, (
            f"{qualname}: no Returns section")
