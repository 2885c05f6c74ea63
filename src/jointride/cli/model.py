"""Commands of the joint model (the paper): joint, sweep, max-fault, random-faults, smooth,
calibrate, demo.  Each parses its options, calls one library function and formats the result.
"""

from __future__ import annotations

import json
from typing import Any

import click
import numpy as np

from ..batch import json_ready
from ..checks import RANGES, check_range, csv_frame
from ..errors import InputError
from ..model import indices
from ..model.tire import (
    DEFAULT_TIRE_WIDTH,
    DEFAULT_WHEEL_LOAD,
)
from ..units import UNITS
from .options import (
    CUSTOM_VEHICLES,
    FAULT,
    IRI,
    IRI_MEASURED,
    JERK,
    JOINT_COUNT,
    PSI_MEASURED,
    SEED,
    SPEED_RANGE,
    VEHICLES,
    build_geometry,
    custom_vehicle_options,
    emit,
    geometry_options,
    output_options,
    resolve_vehicle,
    to_us,
    units_map,
    vehicle_kwargs,
    vehicle_options,
)
from .reports import (
    _write_reports,
    _xlsx_path,
    exit_on_output_errors,
    pdf_single_file,
    report_options,
    write_sweep_reports,
)


@click.command("joint", short_help="One case: IRI three ways, jerk intensity and PSI.")
@geometry_options
@vehicle_options
@click.option("--base-road", default=None,
              help="Add the joints to a base road: an ISO 8608 class (A-H) or an IRI "
              "(e.g. 1.0m/km); reports the IRI increase and PSI reduction.")
@click.option("--no-time-domain", is_flag=True, help="Skip the E1926 time-domain simulation.")
@click.option("--xlsx", type=click.Path(dir_okay=False), default=None, metavar="FILE",
              callback=_xlsx_path, help="Write the model as a live Excel workbook: input "
              "cells and formulas (Eqs. 3-4, 9, 10, 12, base road, fault sweep).")
@output_options
def joint_command(as_json: bool, system: str, base_road: str | None, no_time_domain: bool,
                  xlsx: str | None = None, **kw: Any) -> None:
    """One case: IRI (Eq. 12, exact, E1926), sigma_J (Eq. 9) and PSI (Eq. 10)."""
    emit(joint_record(base_road, no_time_domain, **kw), as_json, system)
    if xlsx:
        from ..export.joint_workbook import write_joint_workbook

        opts = dict(kw)
        geo, tire = build_geometry(opts)
        base = None if base_road is None else _base_road(base_road)
        exit_on_output_errors(_write_reports(xlsx, lambda path: write_joint_workbook(
            path, geo, base=base, tire=tire, **vehicle_kwargs(opts)), None, None))


def joint_record(base_road: str | None, no_time_domain: bool, **kw: Any) -> dict[str, Any]:
    """The SI record of ``jointride joint`` from its parsed options (also the web API's).

    Parameters
    ----------
    base_road : str or None
        ``--base-road``: an ISO 8608 class A-H or an IRI with units.
    no_time_domain : bool
        ``--no-time-domain``: skip the E1926 simulation.
    **kw
        The geometry and vehicle options as click parsed them (SI: m, Pa, N, m/s).

    Returns
    -------
    dict
        Keys ``<quantity>_<unit>`` in SI: IRI three ways [m/km] (Eq. 12, exact, E1926),
        ``sigma_j_m_per_s3`` (Eq. 9), ``psi`` (Eq. 10), and the base-road keys.

    Examples
    --------
    >>> ctx = joint_command.make_context("joint", ["--fault=3mm", "--no-time-domain"])
    >>> p = {k: v for k, v in ctx.params.items() if k not in ("as_json", "system")}
    >>> round(joint_record(**p)["fault_mm"], 6)
    3.0
    """
    from ..model.joints import evaluate_joint

    geo, tire = build_geometry(kw)
    vk = vehicle_kwargs(kw)
    res = evaluate_joint(geo, time_domain=not no_time_domain, **vk)
    record = res.to_dict()
    if tire:
        record.update(tire_pressure_kpa=tire["tire_pressure"] / UNITS["pressure"]["kPa"],
                      wheel_load_n=tire["wheel_load"],
                      tire_width_mm=tire["tire_width"] / UNITS["length"]["mm"])
    if base_road is not None:
        from ..model.baseroad import joints_on_base_road

        base = _base_road(base_road)
        br = joints_on_base_road(geo, base, vehicle=vk["vehicle"], speed=vk["speed"],
                                 sigma_j0=vk["sigma_j0"], beta=vk["beta"])
        record.update({k if k.startswith(("iri", "psi", "sigma", "base_")) else f"base_{k}": v
                       for k, v in br.to_dict().items() if not k.startswith("joints_")})
    return record


def _base_road(text: str) -> Any:
    from ..model.baseroad import base_road
    from ..units import parse_quantity

    t = text.strip()
    if len(t) == 1 and t.upper() in "ABCDEFGH":
        return base_road(t.upper())
    if len(t) == 1 and t.isalpha():
        raise InputError(f"--base-road={text!r}: expected an ISO 8608 class A-H or an IRI")
    value = parse_quantity(t, "roughness", "--base-road")
    return base_road(check_range(value, "iri", "--base-road", text))


def _values(text: str, kind: str, option: str, limits: str | None = None,
            count: str = "sweep_values") -> list[float]:
    """A comma-separated list of values with units, each within ``RANGES[limits]``."""
    from ..units import parse_quantity

    parts = [p for p in text.replace(";", ",").split(",") if p.strip()]
    if not parts:
        raise InputError(f"{option}={text!r}: expected a comma-separated list, e.g. 1mm,2mm,3mm")
    if len(parts) > RANGES[count].high:
        raise InputError(f"{option}: {len(parts)} values; expected a {RANGES[count].what} of "
                         f"{RANGES[count].text()} ({RANGES[count].why})")
    values = [parse_quantity(p.strip(), kind, option) for p in parts]
    if limits is not None:
        for p, v in zip(parts, values, strict=True):
            check_range(v, limits, option, p.strip())
    return values


def _output_path(suffix: str) -> Any:
    """click callback: an output file in an existing directory, with the given suffix."""

    def check(ctx: Any, param: Any, value: str | None) -> str | None:
        if value is None:
            return None
        import os

        directory = os.path.dirname(os.path.abspath(value))
        if not os.path.isdir(directory):
            raise click.BadParameter(f"{value!r}: directory {directory!r} does not exist")
        if not value.lower().endswith(suffix):
            raise click.BadParameter(f"{value!r}: expected a {suffix} file")
        return value

    return check


#: Why a sweep without ``--time-domain`` has no ``iri_e1926`` column (text; CSV and
#: reports drop it too; ``--json`` keeps it as null for the web API's table).
NO_TIME_DOMAIN = ("iri_e1926: not computed (the ASTM E1926 time-domain simulation per row "
                  "takes --time-domain); iri_exact_ma is the same IRI in steady state")

SWEEP_KINDS = {"fault": "length", "joint-width": "length", "contact-length": "length",
               "tire-pressure": "pressure", "slab-length": "length", "speed": "speed"}
#: Plausible range (jointride.checks.RANGES) of each swept parameter's values.
SWEEP_RANGES = {"fault": "fault", "joint-width": "joint_width",
                "contact-length": "contact_length", "tire-pressure": "tire_pressure",
                "slab-length": "slab_length", "speed": "speed"}


@click.command("sweep", short_help="Sweep one parameter: table, CSV and PNG with units.")
@click.argument("parameter", type=click.Choice(sorted(SWEEP_KINDS)))
@click.option("--values", "values_text", required=True,
              help="Comma-separated values with units, e.g. 0mm,1mm,2mm or 180kPa,240kPa.")
@geometry_options
@click.option("--vehicle", type=CUSTOM_VEHICLES, default="golden-car", show_default=True,
              help="Vehicle for jerk and PSI (IRI: Golden Car; custom: --k1 ...).")
@custom_vehicle_options
@click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
              help="Speed for jerk and PSI (IRI: 80 km/h).")
@click.option("--base-road", default="1.0m/km", show_default=True, metavar="CLASS|IRI",
              help="ISO 8608 class (A-H) or IRI of the road the joints are added to.")
@click.option("--time-domain", is_flag=True,
              help="Also run the E1926 simulation per row (column iri_e1926).")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False), default=None,
              callback=_output_path(".csv"),
              help="Write the table as CSV (SI units in column names).")
@click.option("--plot", "plot_path", type=click.Path(dir_okay=False), default=None,
              callback=_output_path(".png"),
              help="Write a PNG of IRI increase and PSI reduction.")
@output_options
@report_options(one_pdf=True)
def sweep_command(parameter: str, values_text: str, base_road: str, time_domain: bool,
                  csv_path: str | None, plot_path: str | None, as_json: bool, system: str,
                  vehicle: str, speed: float, xlsx: str | None = None, pdf: str | None = None,
                  **kw: Any) -> None:
    """Sweep one PARAMETER; print/write a table with units, optionally a plot."""
    pdf_single_file(pdf)

    name = parameter.replace("-", "_")
    car = resolve_vehicle(vehicle, kw)
    vehicle = str(getattr(car, "name", car))  # the figure's title
    table, geo = sweep_table(parameter, values_text, base_road, time_domain, car, speed, **kw)
    shown = table
    if system == "us":
        shown = to_us(table)
    if not time_domain:  # not simulated: said once under the table, not a column of NaN
        shown = shown.drop(columns=[c for c in shown.columns if c.startswith("iri_e1926")])
    if csv_path:
        from ..atomic import atomic_write

        with atomic_write(csv_path, "w", newline="") as fh:
            csv_frame(shown).to_csv(fh, index=False, float_format="%.6g")
    report_errors: list[str] = []
    if plot_path or xlsx or pdf:  # one figure for the PNG and the reports
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..atomic import atomic_savefig
        from ..plotting.joints import sweep_figure

        fig = sweep_figure(shown, name, geo, base_road, vehicle, speed, system)
        try:
            if plot_path:
                atomic_savefig(fig, plot_path, dpi=120)
            if xlsx or pdf:
                report_errors = write_sweep_reports(shown, fig, system, xlsx, pdf)
        finally:
            plt.close(fig)
    if as_json:
        click.echo(json.dumps(sweep_document(table, system), indent=2))
    else:
        click.echo("Units in the column names (docs/nomenclature.md); PSI 0-5")
        click.echo(shown.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        if not time_domain:
            click.echo(NO_TIME_DOMAIN)
    exit_on_output_errors(report_errors)


def sweep_table(parameter: str, values_text: str, base_road: str, time_domain: bool,
                vehicle: str, speed: float, **kw: Any) -> tuple[Any, Any]:
    """The SI table of ``jointride sweep`` from its parsed options (also the web API's).

    Parameters
    ----------
    parameter : str
        One of :data:`SWEEP_KINDS` (``fault``, ``slab-length``, ...).
    values_text : str
        ``--values``: comma-separated values with units, e.g. ``0mm,1mm,2mm``.
    base_road : str
        ``--base-road``: an ISO 8608 class A-H or an IRI with units.
    time_domain : bool
        Also run the E1926 simulation per row.
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI: a preset, or ``custom`` with ``k1`` ... in ``kw``
        (:func:`jointride.cli.options.resolve_vehicle`), or a QuarterCar.
    speed : float
        Speed for jerk and PSI. [m/s]
    **kw
        The geometry options as click parsed them (SI: m, Pa, N).

    Returns
    -------
    table : pandas.DataFrame
        One row per value, SI units in the column names.
    geometry : JointGeometry
        The geometry of the other parameters.

    Examples
    --------
    >>> ctx = sweep_command.make_context("sweep", ["fault", "--values=0mm,2mm"])
    >>> p = {k: v for k, v in ctx.params.items()
    ...      if k not in ("as_json", "system", "csv_path", "plot_path")}
    >>> table, _ = sweep_table(**p)
    >>> table["fault_mm"].tolist()
    [0.0, 2.0]
    """
    from ..model.sweeps import sweep

    if isinstance(vehicle, str):  # a preset or "custom" with kw's --k1 ...
        vehicle = resolve_vehicle(vehicle, kw)
    values = _values(values_text, SWEEP_KINDS[parameter], "--values", SWEEP_RANGES[parameter])
    name = parameter.replace("-", "_")
    if name == "tire_pressure" and kw.get("contact_length") is not None:
        raise InputError("--contact-length: a tire-pressure sweep sets the contact length from "
                         "the pressure; give --wheel-load/--tire-width instead")
    if name in ("fault", "joint_width", "slab_length"):
        kw[name] = values[0]
    if name == "contact_length":
        kw["contact_length"] = values[0]
    geo, tire = build_geometry(kw)
    table = sweep(name, values, geo, _base_road(base_road), vehicle=vehicle, speed=speed,
                  wheel_load=tire.get("wheel_load", DEFAULT_WHEEL_LOAD),
                  tire_width=tire.get("tire_width", DEFAULT_TIRE_WIDTH),
                  time_domain=time_domain)
    return table, geo


def sweep_document(table: Any, system: str) -> dict[str, Any]:
    """The ``jointride sweep --json`` document of a sweep table: ``rows`` and ``units``.

    Parameters
    ----------
    table : pandas.DataFrame
        SI table of :func:`sweep_table`.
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
    shown = to_us(table) if system == "us" else table
    units = units_map(dict.fromkeys(shown.columns, 0.0), system)
    return json_ready({"rows": shown.to_dict(orient="records"), "units": units})


@click.command("max-fault", short_help="QC/QA inverse: the largest fault that meets a target.")
@click.option("--target", type=click.Choice(["iri_increase", "iri_total", "psi_total",
                                              "psi_reduction"]), required=True,
              help="Index to keep within the limit.")
@click.option("--limit", "limit_text", required=True, metavar="IRI|PSI",
              help="Limit: an IRI with units (e.g. 0.5m/km, 30in/mi) or a PSI value.")
@geometry_options
@click.option("--vehicle", type=CUSTOM_VEHICLES, default="golden-car", show_default=True,
              help="Vehicle for jerk and PSI (IRI: Golden Car; custom: --k1 ...).")
@custom_vehicle_options
@click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
              help="Speed for jerk and PSI (IRI: 80 km/h).")
@click.option("--base-road", default="1.0m/km", show_default=True, metavar="CLASS|IRI",
              help="ISO 8608 class (A-H) or IRI of the road the joints are on.")
@output_options
def max_fault_command(target: str, limit_text: str, vehicle: str, speed: float, base_road: str,
                      as_json: bool, system: str, **kw: Any) -> None:
    """QC/QA inverse: the largest fault depth that keeps TARGET within LIMIT.

    The base road (--base-road) sets what the joints are added to; --fault is not used.
    """
    emit(max_fault_record(target, limit_text, vehicle, speed, base_road, **kw), as_json, system)


def max_fault_record(target: str, limit_text: str, vehicle: str, speed: float, base_road: str,
                     **kw: Any) -> dict[str, Any]:
    """The SI record of ``jointride max-fault`` from its parsed options (also the web API's).

    Parameters
    ----------
    target : {"iri_increase", "iri_total", "psi_total", "psi_reduction"}
        Index kept within the limit.
    limit_text : str
        ``--limit``: an IRI with units (e.g. ``0.5m/km``) or a PSI value.
    vehicle : str
        Vehicle preset for jerk and PSI, or ``custom`` with ``k1`` ... in ``kw``.
    speed : float
        Speed for jerk and PSI. [m/s]
    base_road : str
        ``--base-road``: an ISO 8608 class A-H or an IRI with units.
    **kw
        The geometry options as click parsed them (SI: m, Pa, N).

    Returns
    -------
    dict
        The inputs (slab length [m], joint width [mm], pattern, contact length [mm],
        vehicle, speed [m/s], base road), then ``max_fault_mm`` [mm] and the indices at
        that fault (:func:`jointride.model.sweeps.max_fault`).

    Examples
    --------
    >>> ctx = max_fault_command.make_context(
    ...     "max-fault", ["--target=psi_reduction", "--limit=0.5"])
    >>> p = {k: v for k, v in ctx.params.items() if k not in ("as_json", "system")}
    >>> 0 < max_fault_record(**p)["max_fault_mm"] < 25.4
    True
    """
    from ..model.sweeps import max_fault
    from ..units import parse_number, parse_quantity

    if target.startswith("iri"):
        limit = check_range(parse_quantity(limit_text, "roughness", "--limit"), "iri", "--limit",
                            limit_text)
    else:
        try:
            limit = parse_number(limit_text, "--limit")
        except InputError:
            raise InputError(f"--limit={limit_text!r}: expected a PSI value {RANGES['psi'].text()}"
                             " (a plain number: PSI is an index, not a pressure)") from None
        check_range(limit, "psi", "--limit", limit_text)
    car = resolve_vehicle(vehicle, kw)
    geo, _ = build_geometry(kw)
    inputs = {"slab_length_m": geo.slab_length, "joint_width_mm": 1000.0 * geo.joint_width,
              "pattern": geo.pattern, "contact_length_mm": 1000.0 * geo.contact_length,
              "vehicle": str(getattr(car, "name", car)), "speed_m_per_s": float(speed),
              "base_road": base_road}  # echoed first, as ``joint`` prints its inputs
    return {**inputs, **max_fault(target, limit, geo, _base_road(base_road), vehicle=car,
                                  speed=speed)}


@click.command("random-faults", short_help="Random faults: the RMS rule beside the exact answer.")
@click.option("--joints", "n_joints", type=JOINT_COUNT, default=50, show_default=True,
              help="Number M of joints.")
@click.option("--mean", "mean", type=FAULT, default="3mm", show_default=True,
              help="Mean fault depth.")
@click.option("--sd", "sd", type=FAULT, default="1mm", show_default=True,
              help="Standard deviation of the faults (normal, truncated at 0).")
@click.option("--seed", type=SEED, default=0, show_default=True,
              help="Seed of the random faults (same seed, same faults).")
@click.option("--faults", "faults_text", default=None,
              help="Explicit comma-separated faults with units instead of random ones.")
@geometry_options
@click.option("--vehicle", type=VEHICLES, default="golden-car", show_default=True,
              help="Vehicle for jerk and PSI (IRI: Golden Car).")
@click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
              help="Speed for jerk and PSI (IRI: 80 km/h).")
@output_options
def random_faults_command(n_joints: int, mean: float, sd: float, seed: int,
                          faults_text: str | None, vehicle: str, speed: float, as_json: bool,
                          system: str, **kw: Any) -> None:
    """Eqs. 15-16 for joints of random fault depth, beside the exact answer."""
    from ..model.random_faults import random_fault_depths, random_faults

    if faults_text:
        faults = np.array(_values(faults_text, "length", "--faults", "fault", "joints"))
    else:
        faults = random_fault_depths(n_joints, mean, sd, seed)
    if not np.any(faults > 0):  # the rule's error (Eqs. 15-16) would be 0 / 0
        given = (f"--faults={faults_text!r}" if faults_text else
                 f"--mean={1e3 * mean:g} mm, --sd={1e3 * sd:g} mm, --joints={n_joints}")
        raise InputError(f"{given}: every fault is 0; expected at least one fault > 0 (the "
                         "rule of Eqs. 15-16 is compared with the exact answer, 0 here)")
    geo, _ = build_geometry(kw)
    res = random_faults(faults, slab_length=geo.slab_length, joint_width=geo.joint_width,
                        contact_length=geo.contact_length,
                        pattern="alternating" if geo.pattern == "alternating" else "staircase",
                        vehicle=vehicle, speed=speed)
    emit(res.to_dict(), as_json, system)


#: Why a ``smooth`` result is not defined (NaN), by record key.
SMOOTH_NAN_REASONS = {
    "psi_smoothed_printed_eq18": "not defined: Eq. 18 as printed, sqrt(PSI_m^2 - PSI_o^2), "
    "needs PSI_m >= PSI_o, and a road with its joints rates below the joints alone "
    "(PSI_m = {psi_measured:.2f}, PSI_o = {psi_joints:.2f}); psi_smoothed is the consistent "
    "form (docs/model.md)",
    "iri_smoothed_folded_m_per_km": "not defined: the measured IRI is below the joints' exact "
    "IRI, so no base road gives it (the folded-normal inverse has no solution)",
}


@click.command("smooth", short_help="What grinding or sealing the joints would give.")
@click.option("--iri", "iri_m", type=IRI_MEASURED, required=True,
              help="Measured IRI of the road with its joints (e.g. 2.4m/km, 150in/mi).")
@click.option("--sigma-j", "sigma_j_m", type=JERK, default=None,
              help="Measured jerk intensity in m/s^3 (else given by --psi).")
@click.option("--psi", "psi_m", type=PSI_MEASURED, default=None,
              help="Measured PSI (converted to sigma_J with Eq. 10).")
@geometry_options
@click.option("--vehicle", type=VEHICLES, default="golden-car", show_default=True,
              help="Vehicle for jerk and PSI (IRI: Golden Car).")
@click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
              help="Speed for jerk and PSI (IRI: 80 km/h).")
@click.option("--sigma-j0", type=JERK, default=None,
              help=f"Jerk threshold of Eq. 10 in m/s^3 [default {indices.SIGMA_J0}].")
@output_options
def smooth_command(iri_m: float, sigma_j_m: float | None, psi_m: float | None, vehicle: str,
                   speed: float, sigma_j0: float | None, as_json: bool, system: str,
                   **kw: Any) -> None:
    """What smoothing the joints would give (Eq. 17; Eq. 18 through sigma_J)."""
    from ..model.smoothing import smoothing_what_if

    geo, _ = build_geometry(kw)
    if geo.fault == 0 and geo.pattern != "aligned":
        raise InputError("--fault=0: give the fault depth of the joints to be smoothed")
    if sigma_j_m is not None and psi_m is not None:
        raise InputError("--psi: give either --sigma-j or --psi, not both")
    s0 = indices.SIGMA_J0 if sigma_j0 is None else sigma_j0
    if sigma_j_m is None:
        if psi_m is None:
            raise InputError("--sigma-j: give the measured jerk intensity or --psi")
        sigma_j_m = indices.sigma_j_from_psi(psi_m, s0)
    res = smoothing_what_if(geo, iri_m, sigma_j_m, vehicle=vehicle, speed=speed, sigma_j0=s0)
    record = res.to_dict()
    values = {"psi_measured": res.psi_m,
              "psi_joints": float(indices.psi(res.sigma_j_o, s0))}
    notes = [f"{key}: {why.format(**values)}" for key, why in SMOOTH_NAN_REASONS.items()
             if not np.isfinite(record[key])]
    if as_json:
        emit({**record, "notes": "; ".join(notes)} if notes else record, as_json, system)
        return
    emit({k: v for k, v in record.items() if np.isfinite(v)}, as_json, system)
    for line in notes:
        click.echo(f"note: {line}")


@click.command("calibrate", short_help="Fit the jerk threshold sigma_J0 to PSR = 5 exp(-0.26 IRI).")
@click.option("--vehicle", type=VEHICLES, default="golden-car", show_default=True,
              help="Vehicle for jerk and PSI (IRI: Golden Car).")
@click.option("--speed", type=SPEED_RANGE, default="80km/h", show_default=True,
              help="Speed for jerk and PSI (IRI: 80 km/h).")
@click.option("--iri-min", type=IRI, default="1m/km", show_default=True,
              help="Lowest IRI of the calibration profiles.")
@click.option("--iri-max", type=IRI, default="4m/km", show_default=True,
              help="Highest IRI of the calibration profiles.")
@click.option("--table", "show_table", is_flag=True, help="Also print the fitted table.")
@output_options
def calibrate_command(vehicle: str, speed: float, iri_min: float, iri_max: float,
                      show_table: bool, as_json: bool, system: str) -> None:
    """Fit sigma_J0 of Eq. 10 to Al-Omari & Darter's PSR = 5 exp(-0.26 IRI)."""
    from ..model.calibration import calibrate_sigma_j0

    if not iri_max > iri_min:
        raise InputError(f"--iri-max={iri_max!r} m/km: expected more than --iri-min={iri_min!r}")
    res = calibrate_sigma_j0(vehicle, speed, (iri_min, iri_max))
    record = res.to_dict()
    emit(record, as_json, system)
    if show_table and not as_json:
        click.echo(res.table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))


@click.command("demo", short_help="Reproduce the paper's Figures 3-4 and a summary table.")
@click.option("--out", "folder", default="jointride-demo", show_default=True,
              type=click.Path(file_okay=False), help="Folder for the figures and tables.")
def demo_command(folder: str) -> None:
    """Reproduce the paper's analysis (Figures 3-4, a summary table) on built-in defaults."""
    import matplotlib

    matplotlib.use("Agg")
    from ..demo import run_demo

    out = run_demo(folder)
    click.echo(f"jointride demo: wrote {len(out.files)} files to {out.folder}")
    for f in out.files:
        click.echo(f"  {f}")
    if out.summary is not None:
        click.echo("\nJoints alone, Golden Car at 80 km/h (IRI m/km, sigma_j m/s^3):")
        click.echo(out.summary.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
