"""Commands of the joint model (the paper): joint, sweep, max-fault, random-faults, smooth,
calibrate, demo.  Each parses its options, calls one library function and formats the result.
"""

from __future__ import annotations

import json
from typing import Any

import click
import numpy as np

from .. import params as schema
from ..checks import csv_frame
from ..model import indices
from ..model.records import (
    calibration_record,
    joint_record_of,
    max_fault_record_of,
    random_faults_record,
    smoothing_record,
    sweep_record_of,
)
from .options import (
    FAULT,
    IRI,
    IRI_MEASURED,
    JERK,
    JOINT_COUNT,
    PSI_MEASURED,
    SEED,
    SPEED_RANGE,
    VEHICLES,
    click_type,
    emit,
    geometry_options,
    output_options,
    schema_options,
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
@schema_options(tuple(o for o in schema.JOINT if o is not schema.UNITS_OPTION))
@click.option("--xlsx", type=click.Path(dir_okay=False), default=None, metavar="FILE",
              callback=_xlsx_path, help="Write the model as a live Excel workbook: input "
              "cells and formulas (Eqs. 3-4, 9, 10, 12, base road, fault sweep).")
@output_options
def joint_command(as_json: bool, system: str, base_road: str | None, no_time_domain: bool,
                  xlsx: str | None = None, **kw: Any) -> None:
    """One case: IRI (Eq. 12, exact, E1926), sigma_J (Eq. 9) and PSI (Eq. 10)."""
    record = joint_record_of({"base_road": base_road, "no_time_domain": no_time_domain, **kw})
    emit(record.to_dict(), as_json, system)
    if xlsx:
        from ..export.joint_workbook import joint_workbook_args, write_joint_workbook

        geo, wk = joint_workbook_args({"base_road": base_road, **kw})
        exit_on_output_errors(_write_reports(xlsx, lambda path: write_joint_workbook(
            path, geo, **wk), None, None))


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


@click.command("sweep", short_help="Sweep one parameter: table, CSV and PNG with units.")
@click.argument("parameter", type=click_type(schema.SWEEP_PARAMETER.type))
@schema_options(schema.SWEEP)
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
    rec = sweep_record_of({"parameter": parameter, "values_text": values_text,
                           "base_road": base_road, "time_domain": time_domain,
                           "vehicle": vehicle, "speed": speed, **kw})
    vehicle, geo = rec.vehicle, rec.geometry  # the figure's title
    shown = rec.to_frame(system)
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
        click.echo(json.dumps(rec.to_dict(system), indent=2))
    else:
        click.echo("Units in the column names (docs/nomenclature.md); PSI 0-5")
        click.echo(shown.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        if not time_domain:
            click.echo(NO_TIME_DOMAIN)
    exit_on_output_errors(report_errors)


@click.command("max-fault", short_help="QC/QA inverse: the largest fault that meets a target.")
@schema_options(tuple(o for o in schema.MAX_FAULT if o is not schema.UNITS_OPTION))
@output_options
def max_fault_command(target: str, limit_text: str, vehicle: str, speed: float, base_road: str,
                      as_json: bool, system: str, **kw: Any) -> None:
    """QC/QA inverse: the largest fault depth that keeps TARGET within LIMIT.

    The base road (--base-road) sets what the joints are added to; --fault is not used.
    """
    record = max_fault_record_of({"target": target, "limit_text": limit_text, "vehicle": vehicle,
                                  "speed": speed, "base_road": base_road, **kw})
    emit(record.to_dict(), as_json, system)  # its inputs first, then the answer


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
    record = random_faults_record(faults_text or None, n_joints=n_joints, mean=mean, sd=sd,
                                  seed=seed, vehicle=vehicle, speed=speed, **kw)
    emit(record.to_dict(), as_json, system)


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
    record = smoothing_record(iri_m, sigma_j=sigma_j_m, psi=psi_m, vehicle=vehicle, speed=speed,
                              sigma_j0=sigma_j0, **kw)
    out = record.to_dict()
    res = record.result
    s0 = indices.SIGMA_J0 if sigma_j0 is None else sigma_j0
    values = {"psi_measured": res.psi_m, "psi_joints": float(indices.psi(res.sigma_j_o, s0))}
    notes = [f"{key}: {why.format(**values)}" for key, why in SMOOTH_NAN_REASONS.items()
             if not np.isfinite(out[key])]
    if as_json:
        emit({**out, "notes": "; ".join(notes)} if notes else out, as_json, system)
        return
    emit({k: v for k, v in out.items() if np.isfinite(v)}, as_json, system)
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
    rec = calibration_record(vehicle, speed, iri_min, iri_max)
    emit(rec.to_dict(), as_json, system)
    if show_table and not as_json:
        click.echo(rec.result.table.to_string(index=False, float_format=lambda v: f"{v:.4g}"))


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
