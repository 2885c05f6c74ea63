"""Meta-test walking the whole package: every public function documents every parameter.

The idea of python-control's ``docstrings_test.py``: import every module of
``jointride`` (``pkgutil.walk_packages``), take each public function and each public
method of a public class defined there, and check its numpydoc ``Parameters`` section
names each of its parameters (``name : type``; ``a, b : type``; ``*args``,
``**kwargs``).  Functions that compute numbers name their units in brackets.
No module list to keep: a new module is checked when it is added.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import pytest

import jointride

#: Modules left out: entry points and the compiled kernels (numba dispatchers); the parser
#: kernels of io/_fastparse.py, reworked with the text reader, document theirs there.
SKIP_MODULES = ("jointride.cli.__main__", "jointride.data.", "jointride.standards._kernel_jit",
                "jointride.io._fastparse")

MODULES = sorted(m.name for m in pkgutil.walk_packages(jointride.__path__, "jointride.")
                 if not m.name.startswith(SKIP_MODULES))


def _members():
    for name in MODULES:
        mod = importlib.import_module(name)
        for attr, obj in vars(mod).items():
            if attr.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj):
                yield f"{name}.{attr}", obj, None
            elif inspect.isclass(obj):
                yield f"{name}.{attr}", obj, None
                for meth_name, meth in vars(obj).items():
                    if meth_name.startswith("_"):
                        continue
                    if isinstance(meth, (staticmethod, classmethod)):
                        meth = meth.__func__
                    if inspect.isfunction(meth):
                        yield f"{name}.{attr}.{meth_name}", meth, obj


MEMBERS = list(_members())
ALL = [(q, o) for q, o, _ in MEMBERS]
FUNCTIONS = [(q, o) for q, o in ALL if inspect.isfunction(o)]
#: Method -> its class (an override may rely on the parameters its base documents).
OWNER = {q: c for q, _, c in MEMBERS if c is not None}


@pytest.mark.parametrize("qualname, obj", ALL, ids=[q for q, _ in ALL])
def test_documented(qualname, obj):
    doc = inspect.getdoc(obj)
    assert doc and len(doc) > 20, f"{qualname} has no docstring"


_SECTION = re.compile(r"^(Parameters|Other Parameters|Attributes)\n-+\n(.*?)(?=^\S[^\n]*\n-+\n|\Z)",
                      re.M | re.S)


def documented_names(doc: str) -> set[str]:
    """The parameter names a numpydoc docstring's Parameters sections list.

    Parameters
    ----------
    doc : str
        The cleaned docstring (:func:`inspect.getdoc`).

    Returns
    -------
    set of str
    """
    names: set[str] = set()
    for m in _SECTION.finditer(doc):
        for line in m.group(2).splitlines():
            if not line or line[0].isspace():
                continue
            head = line.split(" : ", 1)[0].strip()
            for part in head.split(","):
                part = part.strip().lstrip("*").strip()
                if part:
                    names.add(part)
    return names


def test_documented_names_reads_numpydoc():
    doc = "Sum.\n\nParameters\n----------\na, b : float\n    Terms. [m]\n**kw\n    More.\n"
    assert documented_names(doc) == {"a", "b", "kw"}
    assert documented_names("Sum.\n\nReturns\n-------\nx : float\n") == set()


def _parameters(obj) -> list[str]:
    sig = inspect.signature(obj)
    return [p.name for p in sig.parameters.values() if p.name not in ("self", "cls")]


@pytest.mark.parametrize(
    "qualname, obj", [(q, o) for q, o in FUNCTIONS if _parameters(o)],
    ids=[q for q, o in FUNCTIONS if _parameters(o)])
def test_every_parameter_documented(qualname, obj):
    names = documented_names(inspect.getdoc(obj) or "")
    for base in getattr(OWNER.get(qualname), "__mro__", ())[1:]:  # an override: the base's
        if obj.__name__ in vars(base):
            names |= documented_names(inspect.getdoc(getattr(base, obj.__name__)) or "")
    missing = [p for p in _parameters(obj) if p not in names]
    assert not missing, f"{qualname}: parameters not in its Parameters section: {missing}"


MODULE_FUNCTIONS = [(q, o) for q, o in FUNCTIONS if q not in OWNER]


@pytest.mark.parametrize("qualname, obj", MODULE_FUNCTIONS, ids=[q for q, _ in MODULE_FUNCTIONS])
def test_returns_section(qualname, obj):
    if inspect.signature(obj).return_annotation in (None, "None", inspect.Signature.empty):
        return
    doc = inspect.getdoc(obj) or ""
    assert "Returns\n-------" in doc or "Yields\n------" in doc, f"{qualname}: no Returns section"


#: Modules whose public functions compute numbers: their docstrings name units in brackets.
NUMERIC = ("jointride.model.vehicle", "jointride.model.geometry", "jointride.model.tire",
           "jointride.model.spectra", "jointride.model.indices", "jointride.model.roughness",
           "jointride.model.baseroad", "jointride.model.random_faults",
           "jointride.model.smoothing", "jointride.model.response", "jointride.standards.e1926",
           "jointride.profiles.psd", "jointride.profiles.straightedge",
           "jointride.profiles.profilograph", "jointride.profiles.compare",
           "jointride.profiles.grinding")


def test_numeric_modules_exist():
    assert set(NUMERIC) <= set(MODULES)  # a renamed module must not silently drop out


@pytest.mark.parametrize(
    "qualname, obj",
    [(q, o) for q, o in FUNCTIONS if q.rsplit(".", 1)[0] in NUMERIC
     and not q.rsplit(".", 1)[1].startswith(("check_", "get_"))],
)
def test_numeric_functions_state_units(qualname, obj):
    doc = inspect.getdoc(obj) or ""
    assert "[" in doc and "]" in doc, f"{qualname}: no unit in [brackets]"
