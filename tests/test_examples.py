"""The examples in the docstrings run and print what they show (doctest)."""

import doctest
import importlib
import pkgutil

import pytest

import jointride

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(jointride.__path__, "jointride.")
    if not m.name.endswith("__main__")
    and ".data." not in m.name
)


def examples(name):
    mod = importlib.import_module(name)
    return doctest.DocTestFinder(exclude_empty=True).find(mod, name)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    for test in examples(name):
        runner.run(test)
    assert runner.failures == 0, f"{name}: {runner.failures} failing example(s)"


def test_the_public_modules_that_have_examples():
    # grows with the docs; each listed module has at least one runnable example
    have = {name for name in MODULES if any(t.examples for t in examples(name))}
    assert {"jointride.units", "jointride.model.indices", "jointride.model.random_faults",
            "jointride.model.smoothing", "jointride.model.joints",
            "jointride.standards.e1926", "jointride.profiles.dropouts",
            "jointride.profiles.segments", "jointride.plotting.joints",
            "jointride.model.spectra", "jointride.checks", "jointride.atomic",
            "jointride.profile", "jointride.io", "jointride.io.limits", "jointride.io.blocks",
            "jointride.io.columns", "jointride.io.safety", "jointride.io.header",
            "jointride.io.units", "jointride.batch.backends", "jointride.batch.outputs",
            "jointride.batch.results", "jointride.batch.sinks", "jointride.demo",
            "jointride.profiles.jerk", "jointride.profiles.quality",
            "jointride.profiles.survey", "jointride.profiles.sections",
            "jointride.profiles.synthetic", "jointride.profiles.psd",
            "jointride.profiles.straightedge", "jointride.profiles.profilograph",
            "jointride.profiles.compare", "jointride.profiles.grinding",
            "jointride.plotting.measured", "jointride.plotting.analyses",
            "jointride.plotting.runs", "jointride.io.erd", "jointride.io.pro",
            "jointride.profiles.faults", "jointride.model.tire", "jointride.model.geometry",
            "jointride.model.roughness", "jointride.model.baseroad",
            "jointride.model.calibration", "jointride.model.sweeps",
            "jointride.export", "jointride.export.xlsx",
            "jointride.export.pdf", "jointride.plotting.reports"} <= have
