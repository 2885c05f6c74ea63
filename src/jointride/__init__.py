"""jointride: ride quality and roughness of jointed concrete pavements.

Top-level API (SI units: m, s, Pa, N; IRI in m/km):

- :func:`joint_record`, :func:`evaluate_joint`, :class:`JointGeometry` -- the Liu & Wang
  joint model: IRI three ways, sigma_J and PSI of one joint geometry (with a tire
  pressure, a base road, a custom vehicle).
- :func:`read_profile` -- read an ERD, PRO or CSV/text profile file.
- :func:`iri` -- ASTM E1926 IRI of one profile.
- :func:`roughness_report` -- segment and continuous IRI, MRI, PSI from jerk.
- :func:`fault_survey`, :func:`faults_record` -- joints and faults of a measured profile.
- :class:`QuarterCar`, :func:`get_vehicle` -- vehicle presets ``golden-car``, ``liu-wang``.

The subpackages (:mod:`jointride.model`, :mod:`jointride.profiles`,
:mod:`jointride.standards`, :mod:`jointride.io`, :mod:`jointride.export`,
:mod:`jointride.plotting`, ...) are attributes too.  Everything is imported on first
use (PEP 562), so that ``import jointride`` and the command line load numpy, scipy,
pandas and numba only when a call needs them.

Examples
--------
>>> import jointride
>>> rec = jointride.joint_record(fault=0.003, tire_pressure=220e3, time_domain=False)
>>> round(rec.to_dict()["psi"], 2)
3.03
"""

from typing import Any

from .errors import FormatError, InputError

#: Top-level name -> module (relative to the package) that defines it.
_LAZY = {
    "iri": "standards.e1926",
    "read_profile": "io",
    "write_profile": "io",
    "Profile": "profile",
    "PRESETS": "model.vehicle",
    "QuarterCar": "model.vehicle",
    "get_vehicle": "model.vehicle",
    "JointGeometry": "model.geometry",
    "evaluate_joint": "model.joints",
    "joint_record": "model.records",
    "sweep_record": "model.records",
    "max_fault_record": "model.records",
    "roughness_report": "profiles.reports",
    "fault_survey": "profiles.faults",
    "faults_record": "profiles.records",
}

#: Subpackages and modules reachable as attributes (``jointride.model.joints``).
_SUBMODULES = ("atomic", "batch", "checks", "cli", "demo", "errors", "export", "io", "jit",
               "jobs", "model", "plotting", "profile", "profiles", "standards", "units", "web")


def __getattr__(name: str) -> Any:
    import importlib

    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY) | set(_SUBMODULES))


__all__ = [
    "FormatError",
    "InputError",
    "JointGeometry",
    "PRESETS",
    "Profile",
    "QuarterCar",
    "evaluate_joint",
    "fault_survey",
    "faults_record",
    "get_vehicle",
    "iri",
    "joint_record",
    "max_fault_record",
    "read_profile",
    "roughness_report",
    "sweep_record",
    "write_profile",
]
__version__ = "0.1.0"
