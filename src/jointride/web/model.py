"""The joint model's documents of the web API: parse the query, call the library, serialise.

``GET /api/joint``, ``/api/max-fault``, ``/api/sweep``, ``/api/joint/shape``,
``/api/joint/response`` and ``/api/joint/workbook``: the query's options are read with
the commands' schema (:mod:`jointride.web.params`), the library's record functions make
the documents of ``jointride joint|max-fault|sweep --json``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import params as schema
from ..errors import InputError
from .params import OptionError, parse
from .params import run as _run

#: Frequency range of the plotted vehicle response. [Hz]
RESPONSE_HZ = (0.1, 100.0)


def _without(params: dict[str, Any], *names: str) -> dict[str, Any]:
    return {k: v for k, v in params.items() if k not in names}


def joint_document(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride joint --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` by name with units (``[("fault", "3mm")]``).

    Returns
    -------
    dict
        The document: SI (or ``units=us``) record and its ``units`` map.

    Examples
    --------
    >>> doc = joint_document([("fault", "3mm"), ("no_time_domain", "true")])
    >>> doc["fault_mm"], doc["units"]["iri_exact_m_per_km"]
    (3.0, 'm/km')
    """
    from ..model.records import joint_record_of

    p = parse(schema.JOINT, items)
    record = _run(joint_record_of, _without(p, "system"))
    return record.document(p["system"])


#: Media type of the joint calculator's workbook (``GET /api/joint/workbook``).
XLSX_MEDIA = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"


def joint_workbook_bytes(items: list[tuple[str, str]]) -> bytes:
    """The live workbook of ``jointride joint ... --xlsx FILE`` for the query items.

    The options are parsed and checked as ``jointride joint`` does (its click types and
    ranges, then the case's own record, :func:`jointride.model.records.joint_record_of`,
    without the time-domain run), and the workbook is the CLI's:
    :func:`jointride.export.joint_workbook.joint_workbook_args` and
    :func:`jointride.export.joint_workbook.joint_workbook` (inputs in cells, every
    result a formula: Eqs. 3-4, 9, 10, 12, base road, fault sweep).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` by name with units (``[("fault", "3mm")]``);
        ``no_time_domain`` and ``units`` are accepted and change nothing in the book.

    Returns
    -------
    bytes
        The ``.xlsx`` file.

    Raises
    ------
    OptionError
        422 with the command line's one-line message for a bad value.

    Examples
    --------
    >>> joint_workbook_bytes([("fault", "3")])  # checked before the seconds of writing
    Traceback (most recent call last):
    ...
    jointride.web.params.OptionError: Invalid value for '--fault': '3': no unit ...
    """
    import io

    from ..export.joint_workbook import joint_workbook, joint_workbook_args
    from ..model.records import joint_record_of

    p = _without(parse(schema.JOINT, items), "system")
    _run(joint_record_of, {**p, "no_time_domain": True})  # the CLI's checks of the case
    geo, kwargs = _run(joint_workbook_args, p)
    buffer = io.BytesIO()
    _run(joint_workbook, geo, **kwargs).save(buffer)
    return buffer.getvalue()


def max_fault_document(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride max-fault --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride max-fault`` (``target``, ``limit``, geometry, ...).

    Returns
    -------
    dict
        ``max_fault_mm`` [mm] (``max_fault_in`` with ``units=us``), the indices
        at that fault and ``units``.

    Examples
    --------
    >>> doc = max_fault_document([("target", "psi_reduction"), ("limit", "0.5")])
    >>> doc["status"], doc["units"]["max_fault_mm"]
    ('ok', 'mm')
    """
    from ..model.records import max_fault_record_of

    p = parse(schema.MAX_FAULT, items)
    record = _run(max_fault_record_of, _without(p, "system"))
    return record.document(p["system"])


def sweep_document_of(items: list[tuple[str, str]]) -> dict[str, Any]:
    """The ``jointride sweep --json`` document of the query items.

    Parameters
    ----------
    items : list of (str, str)
        ``parameter`` (``fault``, ``slab-length``, ...), ``values`` with units and
        the other options of ``jointride sweep``.

    Returns
    -------
    dict
        ``rows`` (one per value) and ``units``.

    Examples
    --------
    >>> doc = sweep_document_of([("parameter", "fault"), ("values", "0mm,2mm")])
    >>> [r["fault_mm"] for r in doc["rows"]]
    [0.0, 2.0]
    """
    from ..model.records import sweep_record_of

    rest = [(k, v) for k, v in items if k != "parameter"]
    parameter = [v for k, v in items if k == "parameter"]
    if len(parameter) != 1:
        raise OptionError("parameter: give one swept parameter, e.g. parameter=fault",
                          "parameter")
    p = parse((*schema.SWEEP, schema.UNITS_OPTION), rest)
    # a value such as "--help" or "--time-domain" is the parameter's (refused by its
    # choices), never an option
    p["parameter"] = _sweep_parameter(parameter[0])
    from .security import check_sweep_budget

    _run(check_sweep_budget, p["parameter"], p)  # the CPU budget, before anything runs
    rec = _run(sweep_record_of, _without(p, "system"))
    return rec.to_dict(p["system"])


def _sweep_parameter(value: str) -> str:
    """The swept parameter (``fault``), with the command line's message for another word."""
    opt = schema.SWEEP_PARAMETER
    try:
        return str(opt.convert(value))
    except InputError as exc:
        raise OptionError(schema.invalid(opt, str(exc)), "parameter") from None


def _joint_inputs(items: list[tuple[str, str]]) -> tuple[Any, dict[str, Any]]:
    """JointGeometry and vehicle keywords from ``jointride joint``'s options."""
    from ..model.records import joint_inputs_of

    p = parse(schema.JOINT, items)
    return _run(joint_inputs_of, _without(p, "system", "base_road", "no_time_domain"))


def joint_shape(items: list[tuple[str, str]], periods: int = 2) -> dict[str, Any]:
    """The profile the tire follows over ``periods`` periods, as a polyline.

    The joint profile of :func:`jointride.model.geometry.joint_profile` (the paper's
    Figure 2: slabs, joint opening bridged by the tire contact, fault steps).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` (geometry and tire).
    periods : int
        Periods drawn.

    Returns
    -------
    dict
        ``distance_m`` [m] and ``elevation_mm`` [mm] of the polyline's vertices
        (two per breakpoint where the profile steps), ``period_m`` [m], ``units``.

    Examples
    --------
    >>> shape = joint_shape([("fault", "3mm"), ("pattern", "aligned")], periods=1)
    >>> shape["distance_m"][0], shape["distance_m"][-1]
    (0.0, 4.51)
    """
    geo, _ = _joint_inputs(items)
    prof = geo.profile()
    x, zl, zr = (np.asarray(a, dtype=float) for a in (prof.x, prof.z_left, prof.z_right))
    period = float(x[-1])
    xs: list[float] = []
    zs: list[float] = []
    for k in range(max(1, int(periods))):
        for i in range(len(zl)):
            xs += [k * period + float(x[i]), k * period + float(x[i + 1])]
            zs += [1e3 * float(zl[i]), 1e3 * float(zr[i])]
    return {"distance_m": xs, "elevation_mm": zs, "period_m": period, "pattern": geo.pattern,
            "units": {"distance_m": "m", "elevation_mm": "mm", "period_m": "m"}}


def joint_response(items: list[tuple[str, str]], n_points: int = 300) -> dict[str, Any]:
    """The vehicle's frequency response and the joint profile's harmonics at the speed.

    :func:`jointride.model.response.harmonic_response` of the request's joint.  The
    sprung-mass response ``|Hs|`` (Liu & Wang Eq. 6, physical sign of the tire
    damping) and its jerk gain ``omega^3 |Hs|``; the profile's harmonic amplitudes
    ``A_n = |c_n|`` (Eqs. 3-4, :func:`jointride.model.spectra.piecewise_linear_coefficients`)
    at the temporal frequencies ``f_n = n v / P``, and each harmonic's jerk amplitude
    ``omega_n^3 |Hs(omega_n)| A_n``, whose root-sum-square over sqrt 2 is sigma_J (Eq. 9).

    Parameters
    ----------
    items : list of (str, str)
        Options of ``jointride joint`` (geometry, tire, vehicle, speed).
    n_points : int
        Points of the response curve, log-spaced from :data:`RESPONSE_HZ` ``[0]`` to
        the higher of its ``[1]`` and the last harmonic's frequency.

    Returns
    -------
    dict
        ``frequency_hz`` [Hz], ``hs`` [-], ``jerk_gain_per_s3`` [1/s^3] of the curve;
        ``harmonic_frequency_hz`` [Hz], ``harmonic_amplitude_mm`` [mm],
        ``harmonic_jerk_m_per_s3`` [m/s^3] of the harmonics up to 200 cycles/m
        (:data:`jointride.model.joints.MAX_FREQUENCY`); ``sigma_j_m_per_s3`` (Eq. 9);
        ``vehicle``, ``speed_m_per_s`` [m/s], ``units``.

    Examples
    --------
    >>> r = joint_response([("fault", "3mm"), ("speed", "80km/h")], n_points=5)
    >>> len(r["frequency_hz"]), round(r["harmonic_frequency_hz"][0], 4)  # v / P [Hz]
    (5, 4.9273)
    """
    from ..model.response import harmonic_response

    geo, vk = _joint_inputs(items)
    return harmonic_response(geo, vk["vehicle"], vk["speed"], n_points, RESPONSE_HZ)



__all__ = ["RESPONSE_HZ", "XLSX_MEDIA", "joint_document", "joint_response", "joint_shape",
           "joint_workbook_bytes", "max_fault_document", "sweep_document_of"]
