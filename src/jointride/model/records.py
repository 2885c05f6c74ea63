"""The records of the joint model's commands, as library functions (SI in, records out).

One function per record that ``jointride joint``, ``sweep``, ``max-fault``,
``random-faults``, ``smooth`` and ``calibrate`` print and the web app serves:
:func:`joint_record`, :func:`sweep_record`, :func:`max_fault_record`,
:func:`random_faults_record`, :func:`smoothing_record`, :func:`calibration_record`.
They take quantities in SI (m, Pa, N, m/s; IRI in m/km) or, where a user would type
them, text with units (``"1.0m/km"``, ``"0mm,1mm,2mm"``); errors name the parameter
(``fault=...``), never a command-line option.  Each returns a :class:`Record` (or a
:class:`SweepRecord`) with ``to_dict(units=...)`` and ``to_frame(units=...)``.

Examples
--------
The paper's case (4.5 m slabs, 10 mm joints, 3 mm staircase faults) with the contact
length from a 220 kPa tire:

>>> from jointride.model.records import joint_record
>>> rec = joint_record(fault=0.003, tire_pressure=220e3, time_domain=False)
>>> d = rec.to_dict()
>>> round(d["contact_length_mm"], 1), round(d["iri_exact_ma_m_per_km"], 3), round(d["psi"], 2)
(113.6, 1.453, 3.03)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..checks import RANGES, check_range
from ..errors import InputError
from ..units import document, parse_number, parse_quantity, to_us
from .geometry import JointGeometry
from .indices import BETA, SIGMA_J0, sigma_j_from_psi
from .tire import (
    DEFAULT_TIRE_RADIUS,
    DEFAULT_TIRE_WIDTH,
    DEFAULT_WHEEL_LOAD,
    TireInputs,
    tire_inputs,
)
from .vehicle import QuarterCar

if TYPE_CHECKING:  # scipy.special loads with the base road; only a call needs it
    from .baseroad import BaseRoad

#: Speed of jerk and PSI and of IRI (ASTM E1926 clause 3.1.4: 80 km/h). [m/s]
DEFAULT_SPEED = 80.0 / 3.6


@dataclass
class Record:
    """One SI record (keys ``<quantity>_<unit>``) and the result object it came from.

    Attributes
    ----------
    record : dict
        The SI record.
    result : object
        The library result behind it (e.g. :class:`jointride.model.joints.JointResult`).
    """

    record: dict[str, Any]
    result: Any = None

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """The record in SI or US customary units (:func:`jointride.units.to_us`).

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values.

        Returns
        -------
        dict
            A copy of the record.
        """
        return to_us(self.record) if units == "us" else dict(self.record)

    def document(self, units: str = "si") -> dict[str, Any]:
        """The ``--json`` document: the record and its ``units`` map (JSON-ready).

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values.

        Returns
        -------
        dict
        """
        return document(self.record, units)

    def to_frame(self, units: str = "si") -> Any:
        """The record as a one-row :class:`pandas.DataFrame`.

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values.

        Returns
        -------
        pandas.DataFrame
        """
        import pandas as pd

        return pd.DataFrame([self.to_dict(units)])


def joint_geometry(slab_length: float = 4.5, joint_width: float = 0.010, fault: float = 0.0,
                   pattern: str = "staircase", *, contact_length: float | None = None,
                   tire_pressure: float | None = None, wheel_load: float | None = None,
                   tire_width: float | None = None, tire_radius: float | None = None,
                   ) -> tuple[JointGeometry, TireInputs | None]:
    """The joint geometry, its contact length given or from the tire (Huang sec. 3.1.4).

    Parameters
    ----------
    slab_length : float
        Slab length L between joints. [m]
    joint_width : float
        Joint opening w0. [m]
    fault : float
        Fault depth h (>= 0). [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern (Eqs. 13-14; staircase: real faulting).
    contact_length : float, optional
        Tire contact length wc. [m]  Else ``wc = W / (p b)`` from the tire inputs
        (defaults 220 kPa, 4 kN, 0.16 m; :func:`jointride.model.tire.contact_length`).
    tire_pressure : float, optional
        Inflation pressure p. [Pa]
    wheel_load : float, optional
        Wheel load W. [N]
    tire_width : float, optional
        Tread contact width b. [m]
    tire_radius : float, optional
        Tire radius R (Eq. 13). [m]

    Returns
    -------
    geometry : JointGeometry
    tire : TireInputs or None
        The tire inputs used; None when the contact length was given.

    Raises
    ------
    InputError
        A contact length together with tire inputs; a value <= 0 (fault < 0).

    Examples
    --------
    >>> geo, tire = joint_geometry(fault=0.003, tire_pressure=220e3)
    >>> round(geo.contact_length, 4), tire.wheel_load
    (0.1136, 4000.0)
    """
    tire: TireInputs | None = None
    wc = contact_length
    if wc is not None and any(v is not None for v in (tire_pressure, wheel_load, tire_width)):
        raise InputError("contact_length: give either a contact length or "
                         "tire_pressure/wheel_load/tire_width, not both")
    if wc is None:
        tire = tire_inputs(tire_pressure, wheel_load, tire_width)
        wc = tire.contact_length
    for name, value in (("slab_length", slab_length), ("joint_width", joint_width),
                        ("contact_length", wc)):
        if value <= 0:
            raise InputError(f"{name}={value!r} m: expected a length > 0")
    if fault < 0:
        raise InputError(f"fault={fault!r} m: expected a fault depth >= 0")
    geo = JointGeometry(slab_length=slab_length, joint_width=joint_width, fault=fault,
                        contact_length=wc, pattern=pattern,
                        tire_radius=DEFAULT_TIRE_RADIUS if tire_radius is None else tire_radius)
    return geo, tire


#: The custom quarter car's parameters (per unit sprung mass, Liu & Wang Eq. 6).
CUSTOM_PARAMETERS = ("k1", "k2", "c", "mu", "ct")


def _per_s(value: float, power: str) -> str:
    return f"{value:.6g}/s{power}"


def resolve_vehicle(vehicle: str | QuarterCar = "golden-car", *, k1: float | None = None,
                    k2: float | None = None, c: float | None = None, mu: float | None = None,
                    ct: float | None = None) -> str | QuarterCar:
    """A preset name, or the custom quarter car of ``k1`` ... ``ct``.

    A custom vehicle is :class:`jointride.model.vehicle.QuarterCar` (Liu & Wang Eq. 6,
    parameters per unit sprung mass) named by its parameters, so that the record says
    what was run.

    Parameters
    ----------
    vehicle : str or QuarterCar
        A preset (``golden-car``, ``liu-wang``), ``custom``, or a QuarterCar.
    k1 : float, optional
        Tire stiffness over sprung mass. [1/s^2]
    k2 : float, optional
        Suspension stiffness over sprung mass. [1/s^2]
    c : float, optional
        Suspension damping over sprung mass. [1/s]
    mu : float, optional
        Unsprung over sprung mass. [-]
    ct : float, optional
        Tire damping over sprung mass (default 0). [1/s]

    Returns
    -------
    str or QuarterCar
        The preset name (or the vehicle given), or the custom vehicle.

    Raises
    ------
    InputError
        ``custom`` without one of k1, k2, c, mu; a parameter given with a preset.

    Examples
    --------
    >>> resolve_vehicle("golden-car")
    'golden-car'
    >>> resolve_vehicle("custom", k1=653.0, k2=63.3, c=6.0, mu=0.15).name
    'custom (k1 653/s^2, k2 63.3/s^2, c 6/s, mu 0.15, ct 0/s)'
    """
    given = {"k1": k1, "k2": k2, "c": c, "mu": mu, "ct": ct}
    if vehicle != "custom":
        extra = [n for n, v in given.items() if v is not None]
        if extra:
            raise InputError(f"{extra[0]}: custom vehicle parameters need vehicle=custom "
                             f"(got vehicle={vehicle})")
        return vehicle
    missing = [n for n in ("k1", "k2", "c", "mu") if given[n] is None]
    if missing:
        raise InputError(f"vehicle=custom: give {', '.join(missing)} too (a custom quarter "
                         "car needs k1, k2, c and mu; ct defaults to 0/s)")
    k1, k2, c, mu = (float(given[n]) for n in ("k1", "k2", "c", "mu"))  # type: ignore[arg-type]
    ct = 0.0 if ct is None else ct
    name = (f"custom (k1 {_per_s(k1, '^2')}, k2 {_per_s(k2, '^2')}, "
            f"c {_per_s(c, '')}, mu {mu:.6g}, ct {_per_s(ct, '')})")
    return QuarterCar(k1=k1, k2=k2, c=c, mu=mu, ct=ct, name=name)


def base_road_of(spec: str | float | BaseRoad, field: str = "base_road") -> BaseRoad:
    """A base road from an ISO 8608 class (A-H), an IRI [m/km] or an IRI with units.

    Parameters
    ----------
    spec : str, float or BaseRoad
        ``"C"``, ``1.0`` [m/km], ``"1.0m/km"``, ``"63in/mi"``, or a BaseRoad (returned).
    field : str
        Parameter name for the error message.

    Returns
    -------
    BaseRoad
        :func:`jointride.model.baseroad.base_road` of it.

    Raises
    ------
    InputError
        Not a class letter or an IRI; an IRI outside 0-20 m/km.

    Examples
    --------
    >>> base_road_of("1.0m/km").label
    'IRI 1 m/km'
    """
    from .baseroad import BaseRoad, base_road

    if isinstance(spec, BaseRoad):
        return spec
    if not isinstance(spec, str):
        return base_road(check_range(float(spec), "iri", field, spec))
    t = spec.strip()
    if len(t) == 1 and t.upper() in "ABCDEFGH":
        return base_road(t.upper())
    if len(t) == 1 and t.isalpha():
        raise InputError(f"{field}={spec!r}: expected an ISO 8608 class A-H or an IRI")
    value = parse_quantity(t, "roughness", field)
    return base_road(check_range(value, "iri", field, spec))


def joint_record(slab_length: float = 4.5, joint_width: float = 0.010, fault: float = 0.0,
                 pattern: str = "staircase", *, contact_length: float | None = None,
                 tire_pressure: float | None = None, wheel_load: float | None = None,
                 tire_width: float | None = None, tire_radius: float | None = None,
                 vehicle: str | QuarterCar = "golden-car", speed: float = DEFAULT_SPEED,
                 iri_vehicle: str | QuarterCar = "golden-car", iri_speed: float | None = None,
                 sigma_j0: float | None = None, beta: float = BETA,
                 base_road: str | float | BaseRoad | None = None,
                 time_domain: bool = True) -> Record:
    """One joint case: IRI three ways (Eq. 12, exact, E1926), sigma_J (Eq. 9), PSI (Eq. 10).

    The record of ``jointride joint``.

    Parameters
    ----------
    slab_length : float
        Slab length L. [m]
    joint_width : float
        Joint opening w0. [m]
    fault : float
        Fault depth h. [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern.
    contact_length : float, optional
        Tire contact length [m]; else from the tire inputs (:func:`joint_geometry`).
    tire_pressure : float, optional
        Inflation pressure. [Pa]
    wheel_load : float, optional
        Wheel load. [N]
    tire_width : float, optional
        Tread contact width. [m]
    tire_radius : float, optional
        Tire radius R (Eq. 13). [m]
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI (:func:`resolve_vehicle` for a custom one).
    speed : float
        Speed for jerk and PSI. [m/s]
    iri_vehicle : str or QuarterCar
        Vehicle of the IRI (the standard: Golden Car).
    iri_speed : float, optional
        Speed of the IRI (default 80 km/h, ASTM E1926 clause 3.1.4). [m/s]
    sigma_j0 : float, optional
        Jerk threshold of Eq. 10 (default :data:`jointride.model.indices.SIGMA_J0`). [m/s^3]
    beta : float
        Slope of Eq. 10. [-]
    base_road : str, float or BaseRoad, optional
        Add the joints to a base road (:func:`base_road_of`): the record then has the
        IRI increase and PSI reduction (:func:`jointride.model.baseroad.joints_on_base_road`).
    time_domain : bool
        Also run the E1926 time-domain simulation (``iri_e1926_m_per_km``).

    Returns
    -------
    Record
        Keys ``<quantity>_<unit>`` in SI; ``result`` is the
        :class:`jointride.model.joints.JointResult`.

    Examples
    --------
    >>> r = joint_record(fault=0.003, contact_length=0.15, time_domain=False)
    >>> r.to_dict()["fault_mm"], r.to_dict("us")["fault_in"] > 0
    (3.0, True)
    """
    from ..standards.e1926 import IRI_SPEED
    from .joints import evaluate_joint

    geo, tire = joint_geometry(slab_length, joint_width, fault, pattern,
                               contact_length=contact_length, tire_pressure=tire_pressure,
                               wheel_load=wheel_load, tire_width=tire_width,
                               tire_radius=tire_radius)
    iri_speed = IRI_SPEED if iri_speed is None else iri_speed
    res = evaluate_joint(geo, time_domain=time_domain, vehicle=vehicle, speed=speed,
                         iri_vehicle=iri_vehicle, iri_speed=iri_speed, sigma_j0=sigma_j0,
                         beta=beta)
    record = res.to_dict()
    if tire is not None:
        record.update(tire.to_dict())
    if base_road is not None:
        from .baseroad import joints_on_base_road

        br = joints_on_base_road(geo, base_road_of(base_road), vehicle=vehicle, speed=speed,
                                 sigma_j0=sigma_j0, beta=beta)
        record.update({k if k.startswith(("iri", "psi", "sigma", "base_")) else f"base_{k}": v
                       for k, v in br.to_dict().items() if not k.startswith("joints_")})
    return Record(record, res)


#: The parameters a sweep can vary: name -> kind of quantity (jointride.units.UNITS).
SWEEP_KINDS = {"fault": "length", "joint_width": "length", "contact_length": "length",
               "tire_pressure": "pressure", "slab_length": "length", "speed": "speed"}
#: Plausible range (jointride.checks.RANGES) of each swept parameter's values.
SWEEP_RANGES = {"fault": "fault", "joint_width": "joint_width",
                "contact_length": "contact_length", "tire_pressure": "tire_pressure",
                "slab_length": "slab_length", "speed": "speed"}


def parse_values(text: str, kind: str, field: str, limits: str | None = None,
                 count: str = "sweep_values") -> list[float]:
    """A comma-separated list of values with units, each within ``RANGES[limits]``. [SI]

    Parameters
    ----------
    text : str
        E.g. ``"0mm,1mm,2mm"`` (``;`` also separates).
    kind : str
        Kind of quantity (:data:`jointride.units.UNITS`).
    field : str
        Parameter name for the messages.
    limits : str, optional
        Key of :data:`jointride.checks.RANGES` each value must lie in.
    count : str
        Key of :data:`jointride.checks.RANGES` bounding the number of values.

    Returns
    -------
    list of float
        The values in SI.

    Examples
    --------
    >>> parse_values("1mm, 2mm", "length", "values")
    [0.001, 0.002]
    """
    parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
    if not parts:
        raise InputError(f"{field}={text!r}: expected a comma-separated list, e.g. 1mm,2mm,3mm")
    if len(parts) > RANGES[count].high:
        raise InputError(f"{field}: {len(parts)} values; expected a {RANGES[count].what} of "
                         f"{RANGES[count].text()} ({RANGES[count].why})")
    values = [parse_quantity(p.strip(), kind, field) for p in parts]
    if limits is not None:
        for p, v in zip(parts, values, strict=True):
            check_range(v, limits, field, p.strip())
    return values


@dataclass
class SweepRecord:
    """A parameter sweep: one row per value (SI units in the column names).

    Attributes
    ----------
    table : pandas.DataFrame
        :func:`jointride.model.sweeps.sweep`'s table.
    geometry : JointGeometry
        The geometry of the other parameters.
    parameter : str
        The swept parameter (``fault``, ``slab_length``, ...).
    vehicle : str
        The name of the vehicle of jerk and PSI.
    """

    table: Any
    geometry: JointGeometry
    parameter: str = ""
    vehicle: str = "golden-car"

    def to_frame(self, units: str = "si") -> Any:
        """The table in SI or US customary units.

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values and column names.

        Returns
        -------
        pandas.DataFrame
        """
        return to_us(self.table) if units == "us" else self.table

    def to_dict(self, units: str = "si") -> dict[str, Any]:
        """The ``jointride sweep --json`` document: ``rows`` and ``units`` (JSON-ready).

        Parameters
        ----------
        units : {"si", "us"}
            Unit system of the values.

        Returns
        -------
        dict
        """
        return sweep_document(self.table, units)


def sweep_document(table: Any, system: str = "si") -> dict[str, Any]:
    """The ``jointride sweep --json`` document of a sweep table: ``rows`` and ``units``.

    Parameters
    ----------
    table : pandas.DataFrame
        SI table of :func:`sweep_record`.
    system : {"si", "us"}
        Output units.

    Returns
    -------
    dict
        JSON-ready: ``rows`` (one dict per value) and ``units`` (per column).

    Examples
    --------
    >>> import pandas as pd
    >>> sweep_document(pd.DataFrame({"fault_mm": [1.0]}), "si")
    {'rows': [{'fault_mm': 1.0}], 'units': {'fault_mm': 'mm'}}
    """
    from ..units import json_ready, units_map

    shown = to_us(table) if system == "us" else table
    units = units_map(dict.fromkeys(shown.columns, 0.0), system)
    return json_ready({"rows": shown.to_dict(orient="records"), "units": units})


def sweep_record(parameter: str, values: str | Sequence[float], *,
                 base_road: str | float | BaseRoad = "1.0m/km", time_domain: bool = False,
                 vehicle: str | QuarterCar = "golden-car", speed: float = DEFAULT_SPEED,
                 slab_length: float = 4.5, joint_width: float = 0.010, fault: float = 0.0,
                 pattern: str = "staircase", contact_length: float | None = None,
                 tire_pressure: float | None = None, wheel_load: float | None = None,
                 tire_width: float | None = None, tire_radius: float | None = None,
                 ) -> SweepRecord:
    """Sweep one parameter on a base road: IRI increase and PSI reduction per value.

    The table of ``jointride sweep`` (:func:`jointride.model.sweeps.sweep`).

    Parameters
    ----------
    parameter : str
        One of :data:`SWEEP_KINDS` (``fault``, ``slab_length``, ...; ``-`` or ``_``).
    values : str or sequence of float
        The values: SI numbers, or text with units (``"0mm,1mm,2mm"``).
    base_road : str, float or BaseRoad
        The road the joints are added to (:func:`base_road_of`).
    time_domain : bool
        Also run the E1926 simulation per row.
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI.
    speed : float
        Speed for jerk and PSI. [m/s]
    slab_length : float
        Slab length (the first value when swept). [m]
    joint_width : float
        Joint opening. [m]
    fault : float
        Fault depth. [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern.
    contact_length : float, optional
        Tire contact length [m]; else from the tire inputs.
    tire_pressure : float, optional
        Inflation pressure. [Pa]
    wheel_load : float, optional
        Wheel load. [N]
    tire_width : float, optional
        Tread contact width. [m]
    tire_radius : float, optional
        Tire radius. [m]

    Returns
    -------
    SweepRecord

    Examples
    --------
    >>> sweep_record("fault", "0mm,2mm").table["fault_mm"].tolist()
    [0.0, 2.0]
    """
    from .sweeps import sweep

    name = parameter.replace("-", "_")
    if name not in SWEEP_KINDS:
        raise InputError(f"parameter={parameter!r}: expected one of {', '.join(SWEEP_KINDS)}")
    if isinstance(values, str):
        vals = parse_values(values, SWEEP_KINDS[name], "values", SWEEP_RANGES[name])
    else:
        vals = [check_range(float(v), SWEEP_RANGES[name], "values", v) for v in values]
        if not vals:
            raise InputError("values=[]: expected at least one value")
    if name == "tire_pressure" and contact_length is not None:
        raise InputError("contact_length: a tire-pressure sweep sets the contact length from "
                         "the pressure; give wheel_load/tire_width instead")
    geo_kw: dict[str, Any] = {"slab_length": slab_length, "joint_width": joint_width,
                              "fault": fault, "contact_length": contact_length}
    if name in geo_kw:
        geo_kw[name] = vals[0]
    geo, tire = joint_geometry(geo_kw["slab_length"], geo_kw["joint_width"], geo_kw["fault"],
                               pattern, contact_length=geo_kw["contact_length"],
                               tire_pressure=tire_pressure, wheel_load=wheel_load,
                               tire_width=tire_width, tire_radius=tire_radius)
    table = sweep(name, vals, geo, base_road_of(base_road), vehicle=vehicle, speed=speed,
                  wheel_load=DEFAULT_WHEEL_LOAD if tire is None else tire.wheel_load,
                  tire_width=DEFAULT_TIRE_WIDTH if tire is None else tire.tire_width,
                  time_domain=time_domain)
    return SweepRecord(table, geo, name, str(getattr(vehicle, "name", vehicle)))


#: The targets of :func:`max_fault_record`.
MAX_FAULT_TARGETS = ("iri_increase", "iri_total", "psi_total", "psi_reduction")


def max_fault_record(target: str, limit: float | str, *,
                     base_road: str | float | BaseRoad = "1.0m/km",
                     vehicle: str | QuarterCar = "golden-car", speed: float = DEFAULT_SPEED,
                     slab_length: float = 4.5, joint_width: float = 0.010,
                     pattern: str = "staircase", contact_length: float | None = None,
                     tire_pressure: float | None = None, wheel_load: float | None = None,
                     tire_width: float | None = None, tire_radius: float | None = None,
                     fault: float = 0.0) -> Record:
    """QC/QA inverse: the largest fault that keeps ``target`` within ``limit``.

    The record of ``jointride max-fault`` (:func:`jointride.model.sweeps.max_fault`).

    Parameters
    ----------
    target : {"iri_increase", "iri_total", "psi_total", "psi_reduction"}
        Index kept within the limit.
    limit : float or str
        An IRI [m/km] (or with units, ``"0.5m/km"``) for ``iri_*``; a PSI [-] otherwise.
    base_road : str, float or BaseRoad
        The road the joints are on (:func:`base_road_of`).
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI.
    speed : float
        Speed for jerk and PSI. [m/s]
    slab_length : float
        Slab length. [m]
    joint_width : float
        Joint opening. [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern.
    contact_length : float, optional
        Tire contact length [m]; else from the tire inputs.
    tire_pressure : float, optional
        Inflation pressure. [Pa]
    wheel_load : float, optional
        Wheel load. [N]
    tire_width : float, optional
        Tread contact width. [m]
    tire_radius : float, optional
        Tire radius. [m]
    fault : float
        Not used (the answer is a fault); checked as a geometry input. [m]

    Returns
    -------
    Record
        ``max_fault_mm`` [mm] and the indices at that fault.

    Examples
    --------
    >>> 0 < max_fault_record("psi_reduction", 0.5).to_dict()["max_fault_mm"] < 25.4
    True
    """
    from .sweeps import max_fault

    if target not in MAX_FAULT_TARGETS:
        raise InputError(f"target={target!r}: expected one of {', '.join(MAX_FAULT_TARGETS)}")
    if target.startswith("iri"):
        value = (parse_quantity(limit, "roughness", "limit") if isinstance(limit, str)
                 else float(limit))
        lim = check_range(value, "iri", "limit", limit)
    else:
        if isinstance(limit, str):
            try:
                lim = parse_number(limit, "limit")
            except InputError:
                raise InputError(f"limit={limit!r}: expected a PSI value {RANGES['psi'].text()}"
                                 " (a plain number: PSI is an index, not a pressure)") from None
        else:
            lim = float(limit)
        check_range(lim, "psi", "limit", limit)
    geo, _ = joint_geometry(slab_length, joint_width, fault, pattern,
                            contact_length=contact_length, tire_pressure=tire_pressure,
                            wheel_load=wheel_load, tire_width=tire_width,
                            tire_radius=tire_radius)
    rec = max_fault(target, lim, geo, base_road_of(base_road), vehicle=vehicle, speed=speed)
    # the inputs first, as ``joint`` prints them: what the answer holds for
    inputs = {"slab_length_m": geo.slab_length, "joint_width_mm": 1000.0 * geo.joint_width,
              "pattern": geo.pattern, "contact_length_mm": 1000.0 * geo.contact_length,
              "vehicle": str(getattr(vehicle, "name", vehicle)), "speed_m_per_s": float(speed),
              "base_road": str(base_road)}
    return Record({**inputs, **rec}, rec)


def random_faults_record(faults: str | Sequence[float] | None = None, *, n_joints: int = 50,
                         mean: float = 0.003, sd: float = 0.001, seed: int = 0,
                         slab_length: float = 4.5, joint_width: float = 0.010,
                         pattern: str = "staircase", contact_length: float | None = None,
                         tire_pressure: float | None = None, wheel_load: float | None = None,
                         tire_width: float | None = None, tire_radius: float | None = None,
                         vehicle: str | QuarterCar = "golden-car",
                         speed: float = DEFAULT_SPEED, fault: float = 0.0) -> Record:
    """Joints of random fault depth: the RMS rule (Eqs. 15-16) beside the exact answer.

    The record of ``jointride random-faults``
    (:func:`jointride.model.random_faults.random_faults`).

    Parameters
    ----------
    faults : str or sequence of float, optional
        Explicit faults (SI, or text with units ``"1mm,3mm"``); else random ones.
    n_joints : int
        Number M of random joints.
    mean : float
        Mean fault depth. [m]
    sd : float
        Standard deviation of the faults (normal, truncated at 0). [m]
    seed : int
        Seed of the random faults.
    slab_length : float
        Slab length. [m]
    joint_width : float
        Joint opening. [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern (alternating, or staircase otherwise).
    contact_length : float, optional
        Tire contact length [m]; else from the tire inputs.
    tire_pressure : float, optional
        Inflation pressure. [Pa]
    wheel_load : float, optional
        Wheel load. [N]
    tire_width : float, optional
        Tread contact width. [m]
    tire_radius : float, optional
        Tire radius. [m]
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI.
    speed : float
        Speed for jerk and PSI. [m/s]
    fault : float
        Not used (the faults are ``faults`` or random); checked as a geometry input. [m]

    Returns
    -------
    Record

    Examples
    --------
    >>> r = random_faults_record("1mm,3mm").to_dict()
    >>> r["n_joints"]
    2
    """
    from .random_faults import random_fault_depths, random_faults

    if isinstance(faults, str):
        depths = np.array(parse_values(faults, "length", "faults", "fault", "joints"))
    elif faults is not None:
        depths = np.array([check_range(float(f), "fault", "faults", f) for f in faults])
    else:
        depths = random_fault_depths(n_joints, mean, sd, seed)
    if not np.any(depths > 0):  # the rule's error (Eqs. 15-16) would be 0 / 0
        given = (f"faults={faults!r}" if faults is not None else
                 f"mean={1e3 * mean:g} mm, sd={1e3 * sd:g} mm, n_joints={n_joints}")
        raise InputError(f"{given}: every fault is 0; expected at least one fault > 0 (the "
                         "rule of Eqs. 15-16 is compared with the exact answer, 0 here)")
    geo, _ = joint_geometry(slab_length, joint_width, fault, pattern,
                            contact_length=contact_length, tire_pressure=tire_pressure,
                            wheel_load=wheel_load, tire_width=tire_width,
                            tire_radius=tire_radius)
    res = random_faults(depths, slab_length=geo.slab_length, joint_width=geo.joint_width,
                        contact_length=geo.contact_length,
                        pattern="alternating" if geo.pattern == "alternating" else "staircase",
                        vehicle=vehicle, speed=speed)
    return Record(res.to_dict(), res)


def smoothing_record(iri: float, *, sigma_j: float | None = None, psi: float | None = None,
                     fault: float = 0.0, slab_length: float = 4.5, joint_width: float = 0.010,
                     pattern: str = "staircase", contact_length: float | None = None,
                     tire_pressure: float | None = None, wheel_load: float | None = None,
                     tire_width: float | None = None, tire_radius: float | None = None,
                     vehicle: str | QuarterCar = "golden-car", speed: float = DEFAULT_SPEED,
                     sigma_j0: float | None = None) -> Record:
    """What smoothing the joints would give (Eq. 17; Eq. 18 through sigma_J).

    The record of ``jointride smooth``
    (:func:`jointride.model.smoothing.smoothing_what_if`).

    Parameters
    ----------
    iri : float
        Measured IRI of the road with its joints. [m/km]
    sigma_j : float, optional
        Measured jerk intensity. [m/s^3]
    psi : float, optional
        Measured PSI (converted to sigma_J with Eq. 10), instead of ``sigma_j``. [-]
    fault : float
        Fault depth of the joints to be smoothed. [m]
    slab_length : float
        Slab length. [m]
    joint_width : float
        Joint opening. [m]
    pattern : {"aligned", "alternating", "staircase"}
        Fault pattern.
    contact_length : float, optional
        Tire contact length [m]; else from the tire inputs.
    tire_pressure : float, optional
        Inflation pressure. [Pa]
    wheel_load : float, optional
        Wheel load. [N]
    tire_width : float, optional
        Tread contact width. [m]
    tire_radius : float, optional
        Tire radius. [m]
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI.
    speed : float
        Speed for jerk and PSI. [m/s]
    sigma_j0 : float, optional
        Jerk threshold of Eq. 10. [m/s^3]

    Returns
    -------
    Record

    Examples
    --------
    >>> r = smoothing_record(2.4, psi=2.9, fault=0.003).to_dict()
    >>> r["iri_smoothed_m_per_km"] < 2.4
    True
    """
    from .smoothing import smoothing_what_if

    geo, _ = joint_geometry(slab_length, joint_width, fault, pattern,
                            contact_length=contact_length, tire_pressure=tire_pressure,
                            wheel_load=wheel_load, tire_width=tire_width,
                            tire_radius=tire_radius)
    if geo.fault == 0 and geo.pattern != "aligned":
        raise InputError("fault=0: give the fault depth of the joints to be smoothed")
    if sigma_j is not None and psi is not None:
        raise InputError("psi: give either sigma_j or psi, not both")
    s0 = SIGMA_J0 if sigma_j0 is None else sigma_j0
    if sigma_j is None:
        if psi is None:
            raise InputError("sigma_j: give the measured jerk intensity or psi")
        sigma_j = sigma_j_from_psi(psi, s0)
    res = smoothing_what_if(geo, iri, sigma_j, vehicle=vehicle, speed=speed, sigma_j0=s0)
    return Record(res.to_dict(), res)


def calibration_record(vehicle: str | QuarterCar = "golden-car", speed: float = DEFAULT_SPEED,
                       iri_min: float = 1.0, iri_max: float = 4.0) -> Record:
    """Fit sigma_J0 of Eq. 10 to Al-Omari & Darter's PSR = 5 exp(-0.26 IRI).

    The record of ``jointride calibrate``
    (:func:`jointride.model.calibration.calibrate_sigma_j0`); ``result.table`` is the
    fitted table.

    Parameters
    ----------
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI.
    speed : float
        Speed for jerk and PSI. [m/s]
    iri_min : float
        Lowest IRI of the calibration profiles. [m/km]
    iri_max : float
        Highest IRI of the calibration profiles. [m/km]

    Returns
    -------
    Record
    """
    from .calibration import calibrate_sigma_j0

    if not iri_max > iri_min:
        raise InputError(f"iri_max={iri_max!r} m/km: expected more than iri_min={iri_min!r}")
    res = calibrate_sigma_j0(vehicle, speed, (iri_min, iri_max))
    return Record(res.to_dict(), res)


# --------------------------------------------------------------------------- by option names
# The command line and the web app parse the same options (names as the commands'
# parameters: ``no_time_domain``, ``values_text``, ``limit_text``, ``k1`` ... ``ct``);
# these turn such a mapping (SI values) into the calls above, so that both run one function.


def _vehicle_of(p: dict[str, Any]) -> str | QuarterCar:
    return resolve_vehicle(p.pop("vehicle", "golden-car"),
                           **{n: p.pop(n, None) for n in CUSTOM_PARAMETERS})


def joint_inputs_of(params: dict[str, Any]) -> tuple[JointGeometry, dict[str, Any]]:
    """The geometry and the vehicle keywords of the ``jointride joint`` options.

    Parameters
    ----------
    params : dict
        The options by parameter name (SI values; output options already removed).

    Returns
    -------
    geometry : JointGeometry
    vehicle : dict
        ``vehicle``, ``speed`` [m/s], ``iri_vehicle``, ``iri_speed`` [m/s], ``sigma_j0``
        [m/s^3] and ``beta`` (Eq. 10), as :func:`jointride.model.joints.evaluate_joint`
        takes them.
    """
    from ..standards.e1926 import IRI_SPEED

    p = dict(params)
    vehicle = _vehicle_of(p)
    geo, _ = joint_geometry(*(p.pop(k, d) for k, d in (("slab_length", 4.5),
                                                        ("joint_width", 0.010),
                                                        ("fault", 0.0),
                                                        ("pattern", "staircase"))),
                            **{k: p.pop(k, None) for k in ("contact_length", "tire_pressure",
                                                           "wheel_load", "tire_width",
                                                           "tire_radius")})
    iri_speed = p.pop("iri_speed", None)
    return geo, {"vehicle": vehicle, "speed": p.pop("speed", DEFAULT_SPEED),
                 "iri_vehicle": p.pop("iri_vehicle", "golden-car"),
                 "iri_speed": IRI_SPEED if iri_speed is None else iri_speed,
                 "sigma_j0": p.pop("sigma_j0", None), "beta": p.pop("beta", BETA)}


def joint_record_of(params: dict[str, Any]) -> Record:
    """:func:`joint_record` of the ``jointride joint`` options (SI values; ``no_time_domain``).

    Parameters
    ----------
    params : dict
        The options by parameter name (output options already removed).

    Returns
    -------
    Record
    """
    p = dict(params)
    time_domain = not p.pop("no_time_domain", False)
    return joint_record(vehicle=_vehicle_of(p), time_domain=time_domain, **p)


def sweep_record_of(params: dict[str, Any]) -> SweepRecord:
    """:func:`sweep_record` of the ``jointride sweep`` options (``values_text``).

    Parameters
    ----------
    params : dict
        The options by parameter name (output and report options already removed).

    Returns
    -------
    SweepRecord
    """
    p = dict(params)
    return sweep_record(p.pop("parameter"), p.pop("values_text"), vehicle=_vehicle_of(p), **p)


def max_fault_record_of(params: dict[str, Any]) -> Record:
    """:func:`max_fault_record` of the ``jointride max-fault`` options (``limit_text``).

    Parameters
    ----------
    params : dict
        The options by parameter name (output options already removed).

    Returns
    -------
    Record
    """
    p = dict(params)
    return max_fault_record(p.pop("target"), p.pop("limit_text"), vehicle=_vehicle_of(p), **p)


__all__ = ["CUSTOM_PARAMETERS", "DEFAULT_SPEED", "MAX_FAULT_TARGETS", "SWEEP_KINDS",
           "SWEEP_RANGES", "Record", "SweepRecord", "TireInputs", "base_road_of",
           "calibration_record", "joint_geometry", "joint_inputs_of", "joint_record",
           "joint_record_of",
           "max_fault_record", "max_fault_record_of", "sweep_record_of",
           "parse_values", "random_faults_record", "resolve_vehicle", "smoothing_record",
           "sweep_document", "sweep_record"]

