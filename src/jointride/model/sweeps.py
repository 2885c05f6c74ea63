"""Parameter sweeps and the QC/QA inverse of the joint model.

* :func:`sweep` varies one of fault, joint width, contact length, tire
  pressure, slab length or speed and tabulates every index (the paper's
  Figures 3 and 4 are fault sweeps on a base road);
* :func:`max_fault` inverts the model: the largest fault depth that keeps the
  IRI increase, the total IRI, the PSI or the PSI loss within a target.

Examples
--------
IRI increase of 3 mm staircase faults on a base road of IRI 1 m/km (Figure 4):

>>> from jointride.model.baseroad import base_road
>>> from jointride.model.geometry import JointGeometry
>>> from jointride.model.sweeps import sweep
>>> table = sweep("fault", [0.0, 0.003], JointGeometry(), base_road(1.0))
>>> table["iri_increase_m_per_km"].round(3).tolist()
[0.0, 0.857]
"""

from __future__ import annotations

import dataclasses
from typing import Any, Literal

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ..checks import check_range, real_number
from ..errors import InputError
from ..standards import e1926
from ..units import MM_PER_M, UNITS
from .baseroad import BaseRoad, joints_on_base_road
from .geometry import MAX_FAULT, JointGeometry
from .tire import DEFAULT_TIRE_WIDTH, DEFAULT_WHEEL_LOAD, contact_length
from .vehicle import QuarterCar

#: Sweepable parameters, their unit, and what they change.
PARAMETERS: dict[str, str] = {
    "fault": "m",
    "joint_width": "m",
    "contact_length": "m",
    "tire_pressure": "Pa",
    "slab_length": "m",
    "speed": "m/s",
}

#: Record key suffix and factor from SI of each swept parameter's column
#: (``fault`` -> ``fault_mm``; docs/nomenclature.md).
COLUMNS: dict[str, tuple[str, float]] = {
    "fault": ("_mm", MM_PER_M),
    "joint_width": ("_mm", MM_PER_M),
    "contact_length": ("_mm", MM_PER_M),
    "tire_pressure": ("_kpa", 1.0 / UNITS["pressure"]["kPa"]),
    "slab_length": ("_m", 1.0),
    "speed": ("_m_per_s", 1.0),
}

Target = Literal["iri_increase", "iri_total", "psi_total", "psi_reduction"]
TARGETS: tuple[str, ...] = ("iri_increase", "iri_total", "psi_total", "psi_reduction")


def _case(
    geometry: JointGeometry, parameter: str, value: float, speed: float,
    wheel_load: float, tire_width: float,
) -> tuple[JointGeometry, float]:
    if parameter == "speed":
        return geometry, value
    if parameter == "tire_pressure":
        wc = contact_length(value, wheel_load, tire_width)
        return dataclasses.replace(geometry, contact_length=wc), speed
    return dataclasses.replace(geometry, **{parameter: value}), speed  # type: ignore[arg-type]


def sweep(
    parameter: str,
    values: np.ndarray | list[float],
    geometry: JointGeometry,
    base: BaseRoad,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    wheel_load: float = DEFAULT_WHEEL_LOAD,
    tire_width: float = DEFAULT_TIRE_WIDTH,
    time_domain: bool = False,
    sigma_j0: float | None = None,
) -> pd.DataFrame:
    """Tabulate all indices while one parameter varies.

    Parameters
    ----------
    parameter : str
        One of :data:`PARAMETERS` (SI values: m, Pa, m/s).
    values : array_like
        Values of the parameter, in its SI unit.
    geometry : JointGeometry
        The other parameters.
    base : BaseRoad
        Base road the joints are added to.
    vehicle, speed
        Vehicle and speed for jerk and PSI (IRI is the Golden Car at 80 km/h).
    wheel_load, tire_width
        For ``tire_pressure`` sweeps (contact length W / (p b)). [N], [m]
    time_domain : bool
        Also run the E1926 time-domain simulation for each row (slower).
    sigma_j0 : float, optional
        Eq. 10 threshold (default :data:`jointride.model.indices.SIGMA_J0`). [m/s^3]

    Returns
    -------
    DataFrame
        One row per value: the parameter, contact length [m], the joints-only
        indices (``iri_gaussian``, ``iri_exact``, ``iri_exact_ma``, ``iri_e1926``
        [m/km], ``sigma_j`` [m/s^3], ``psi``) and the base-road combination
        (``iri_base``, ``iri_total``, ``iri_increase`` [m/km], ``psi_base``,
        ``psi_total``, ``psi_reduction``).
    """
    if parameter not in PARAMETERS:
        raise InputError(f"parameter={parameter!r}: expected one of {', '.join(PARAMETERS)}")
    rows = []
    for value in np.asarray(values, dtype=float):
        geo, spd = _case(geometry, parameter, float(value), speed, wheel_load, tire_width)
        res = joints_on_base_road(geo, base, vehicle=vehicle, speed=spd, sigma_j0=sigma_j0,
                                  time_domain=time_domain)
        j = res.joints
        rows.append({
            parameter + COLUMNS[parameter][0]: float(value) * COLUMNS[parameter][1],
            "pattern": geo.pattern,
            "contact_length_mm": MM_PER_M * geo.contact_length,
            "iri_gaussian_m_per_km": j.iri_gaussian,
            "iri_exact_m_per_km": j.iri_exact,
            "iri_exact_ma_m_per_km": j.iri_exact_ma,
            "iri_e1926_m_per_km": j.iri_e1926 if j.iri_e1926 is not None else np.nan,
            "sigma_j_m_per_s3": j.sigma_j,
            "psi": j.psi,
            "iri_base_m_per_km": res.iri_base,
            "iri_total_m_per_km": res.iri_total,
            "iri_increase_m_per_km": res.iri_increase,
            "sigma_j_base_m_per_s3": res.sigma_j_base,
            "sigma_j_total_m_per_s3": res.sigma_j_total,
            "psi_base": res.psi_base,
            "psi_total": res.psi_total,
            "psi_reduction": res.psi_reduction,
        })
    return pd.DataFrame(rows)


def max_fault(
    target: str,
    limit: float,
    geometry: JointGeometry,
    base: BaseRoad,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
) -> dict[str, Any]:
    """Largest fault depth that keeps a target index within a limit (QC/QA inverse).

    Parameters
    ----------
    target : {"iri_increase", "iri_total", "psi_total", "psi_reduction"}
        ``iri_*`` limits are upper bounds [m/km]; ``psi_total`` is a lower
        bound, ``psi_reduction`` an upper bound [-].
    limit : float
        The limit: an IRI 0-20 [m/km] or a PSI 0-5 [-].
    geometry, base, vehicle, speed, sigma_j0
        As in :func:`sweep`; ``geometry.fault`` is ignored.

    Returns
    -------
    dict
        ``max_fault_m`` (NaN when even a fault-free joint misses the target;
        :data:`jointride.model.geometry.MAX_FAULT` when no fault up to it does) and
        the indices at that fault.

    Notes
    -----
    Every target is monotonic in the fault depth (IRI and sigma_J grow with it
    on a fixed base road), so the root is bracketed on ``[0, MAX_FAULT]`` and
    found by Brent's method to 1 um.
    """
    if target not in TARGETS:
        raise InputError(f"target={target!r}: expected one of {', '.join(TARGETS)}")
    limit = check_range(real_number(limit, "limit"), "psi" if target.startswith("psi") else "iri",
                        "limit")  # PSI 0-5, IRI 0-20 m/km (jointride.checks.RANGES)

    def missed(h: float) -> float:
        """> 0 where fault h misses the target."""
        res = joints_on_base_road(dataclasses.replace(geometry, fault=h), base,
                                  vehicle=vehicle, speed=speed, sigma_j0=sigma_j0)
        value = getattr(res, target)
        return limit - value if target == "psi_total" else value - limit

    lo, hi = 0.0, MAX_FAULT
    if missed(lo) > 0:
        h = float("nan")
        status = "not met even without faults: the base road alone misses the limit"
    elif missed(hi) <= 0:
        h = hi
        status = (f"met at every fault up to {1000 * MAX_FAULT:g} mm, the model's largest "
                  "(the value is that bound, not a limit)")
    else:
        h = float(brentq(missed, lo, hi, xtol=1e-6))
        status = "ok"
    limit_key = "limit_m_per_km" if target.startswith("iri") else "psi_limit"
    out: dict[str, Any] = {"target": target, limit_key: float(limit), "max_fault_mm": MM_PER_M * h,
                           "status": status}
    if np.isfinite(h):
        res = joints_on_base_road(dataclasses.replace(geometry, fault=h), base,
                                  vehicle=vehicle, speed=speed, sigma_j0=sigma_j0)
        out.update({k: v for k, v in res.to_dict().items() if not k.startswith("joints_")})
    return out
