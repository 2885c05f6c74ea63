"""The paper's analysis on built-in defaults: Figures 3 and 4, a joint-width check, a summary.

Run by ``jointride demo``; everything here is a call of the library.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from .atomic import atomic_write
from .checks import csv_frame
from .model.baseroad import base_road
from .model.calibration import calibrate_sigma_j0
from .model.geometry import JointGeometry
from .model.joints import evaluate_joint
from .model.random_faults import random_faults
from .model.sweeps import sweep

#: Defaults of the demo: the default passenger car (Golden Car) at 80 km/h on 4.5 m slabs.
DEMO_SLAB_LENGTH = 4.5  # [m]
DEMO_JOINT_WIDTH = 0.01  # [m]
DEMO_BASE_IRI = 1.0  # [m/km], a smooth new concrete pavement
DEMO_WINDOW = 30.0  # [m], the stretch of the example profile plotted (its joints visible)
DEMO_FAULTS = np.round(np.arange(0.0, 8.01e-3, 0.5e-3), 6)  # [m]
SUMMARY_FAULTS = (0.001, 0.003, 0.006)  # [m]


@dataclass
class DemoOutput:
    """Files written by :func:`run_demo` (paths) and the summary table.

    Parameters
    ----------
    folder : str
        Absolute path of the folder written into.
    files : list of str
        Paths of the files written, in order.
    summary : pandas.DataFrame or None
        The table of :func:`summary_table`, once computed.
    figures : dict of str to matplotlib Axes
        The axes of each PNG written, by file name (to check what they show).
    """

    folder: str
    files: list[str] = field(default_factory=list)
    summary: pd.DataFrame | None = None
    figures: dict[str, Any] = field(default_factory=dict)


def summary_table(
    faults: tuple[float, ...] = SUMMARY_FAULTS,
    slab_length: float = DEMO_SLAB_LENGTH,
    joint_width: float = DEMO_JOINT_WIDTH,
) -> pd.DataFrame:
    """IRI three ways, sigma_J and PSI for each fault and both fault patterns.

    Joints alone on an otherwise flat road; Golden Car at 80 km/h; units in
    column names (IRI m/km, sigma_j m/s^3, fault mm).

    Parameters
    ----------
    faults : tuple of float
        Joint faults (step heights) to evaluate. [m]
    slab_length : float
        Slab length (joint spacing). [m]
    joint_width : float
        Joint width. [m]

    Returns
    -------
    pandas.DataFrame
        One row per pattern (``"staircase"``, ``"alternating"``) and fault:
        ``fault_mm`` [mm], ``iri_gaussian_m_per_km``, ``iri_exact_m_per_km``,
        ``iri_exact_ma_m_per_km``, ``iri_e1926_m_per_km`` [m/km], ``gaussian_bias_pct``
        [%], ``sigma_j_m_per_s3`` [m/s^3] and ``psi`` [-].

    Examples
    --------
    >>> t = summary_table(faults=(0.003,))
    >>> t[["pattern", "fault_mm"]].values.tolist()
    [['staircase', 3.0], ['alternating', 3.0]]
    >>> bool((t["iri_exact_m_per_km"] > 0).all() and (t["psi"] < 5).all())
    True
    """
    rows = []
    for pattern in ("staircase", "alternating"):
        for h in faults:
            g = JointGeometry(slab_length, joint_width, h, pattern=pattern)
            r = evaluate_joint(g)
            rows.append({
                "pattern": pattern,
                "fault_mm": 1000 * h,
                "iri_gaussian_m_per_km": r.iri_gaussian,
                "iri_exact_m_per_km": r.iri_exact,
                "iri_exact_ma_m_per_km": r.iri_exact_ma,
                "iri_e1926_m_per_km": r.iri_e1926,
                "gaussian_bias_pct": 100 * r.gaussian_bias,
                "sigma_j_m_per_s3": r.sigma_j,
                "psi": r.psi,
            })
    return pd.DataFrame(rows)


def _write_csv(table: pd.DataFrame, path: str) -> None:
    with atomic_write(path, "w", newline="") as fh:
        csv_frame(table).to_csv(fh, index=False, float_format="%.6g")


def run_demo(folder: str = "jointride-demo", seed: int = 1926) -> DemoOutput:
    """Reproduce the paper's analysis into ``folder``; returns the files written.

    Writes ``fault_sweep.csv`` and Figures 3 and 4 (PSI reduction and IRI increase
    against fault, on a base road of IRI 1 m/km), the aligned-joint width sweep, the
    summary table of :func:`summary_table`, the measured-profile example and
    ``summary.md``. Takes a few seconds (plots and sweeps).

    Parameters
    ----------
    folder : str
        Output folder; created if missing, existing files of the same names replaced.
    seed : int
        Seed of the random fault sample (40 joints, mean 3 mm, sd 1 mm).

    Returns
    -------
    DemoOutput
        The folder, the files written and the summary table.
    """
    from .plotting.joints import plot_sweep, save_figure

    os.makedirs(folder, exist_ok=True)
    out = DemoOutput(folder=os.path.abspath(folder))
    base = base_road(DEMO_BASE_IRI)
    frames = []
    for pattern in ("staircase", "alternating"):
        g = JointGeometry(DEMO_SLAB_LENGTH, DEMO_JOINT_WIDTH, 0.0, pattern=pattern)
        frames.append(sweep("fault", DEMO_FAULTS, g, base))
    faults = pd.concat(frames, ignore_index=True)
    path = os.path.join(folder, "fault_sweep.csv")
    _write_csv(faults, path)
    out.files.append(path)

    title = f"{DEMO_SLAB_LENGTH} m slabs on a base road of IRI {DEMO_BASE_IRI} m/km, 80 km/h"
    for name, y in (("figure3_psi_reduction.png", "psi_reduction"),
                    ("figure4_iri_increase.png", "iri_increase_m_per_km")):
        ax = plot_sweep(faults, "fault_mm", y, title=title)
        path = os.path.join(folder, name)
        save_figure(ax, path)
        out.files.append(path)
        out.figures[name] = ax

    aligned = sweep("joint_width", np.linspace(0.002, 0.0305, 12),
                    JointGeometry(DEMO_SLAB_LENGTH, 0.01, 0.0, pattern="aligned"), base)
    path = os.path.join(folder, "joint_width_sweep.csv")
    _write_csv(aligned, path)
    out.files.append(path)
    ax = plot_sweep(aligned, "joint_width_mm", "iri_increase_m_per_km",
                    title="Aligned joints (no fault), Eq. 13")
    path = os.path.join(folder, "joint_width_iri_increase.png")
    save_figure(ax, path)
    out.files.append(path)
    out.figures["joint_width_iri_increase.png"] = ax

    summary = summary_table()
    path = os.path.join(folder, "summary.csv")
    _write_csv(summary, path)
    out.files.append(path)
    out.summary = summary

    measured_lines = _measured_example(folder, out)

    rng = np.random.default_rng(seed)
    rand = random_faults(np.clip(rng.normal(0.003, 0.001, 40), 0, None))
    calib = calibrate_sigma_j0()
    lines = [
        "# jointride demo",
        "",
        "Golden Car (ASTM E1926) at 80 km/h; slabs "
        f"{DEMO_SLAB_LENGTH} m, joints {1000 * DEMO_JOINT_WIDTH:g} mm wide, "
        f"tire contact {1000 * JointGeometry().contact_length:.0f} mm.",
        "",
        "## Joints alone (flat road between joints)",
        "",
        markdown_table(summary),
        "",
        f"## On a base road of IRI {DEMO_BASE_IRI} m/km (Figures 3 and 4)",
        "",
        "See fault_sweep.csv, figure3_psi_reduction.png, figure4_iri_increase.png.",
        "",
        "## Random faults (Eqs. 15-16), 40 joints, mean 3 mm, sd 1 mm",
        "",
        f"- IRI: rule {rand.iri_rule:.4f} m/km, exact {rand.iri_exact_ma:.4f} m/km "
        f"(E1926 {rand.iri_e1926:.4f} m/km), error {100 * rand.iri_error:+.2f} %",
        f"- sigma_J: rule {rand.sigma_j_rule:.4f} m/s^3, exact {rand.sigma_j_exact:.4f} m/s^3, "
        f"error {100 * rand.sigma_j_error:+.2f} %",
        "",
        *measured_lines,
        "## sigma_J0 calibration (Al-Omari & Darter 1994)",
        "",
        f"- sigma_J0 = {calib.sigma_j0:.4g} m/s^3, RMS residual {calib.rms_residual:.3f} PSI, "
        f"max {calib.max_residual:.3f} PSI",
        "",
    ]
    path = os.path.join(folder, "summary.md")
    with atomic_write(path, "w") as fh:
        fh.write("\n".join(lines))
    out.files.append(path)
    return out


def example_profile_path() -> str:
    """The built-in two-channel ERD file of a jointed concrete pavement (500 m, 4.5 m slabs).

    Returns
    -------
    str
        Path of ``example_jcp.erd`` inside the installed package.

    Examples
    --------
    >>> example_profile_path().endswith("example_jcp.erd")
    True
    """
    from importlib.resources import files

    return str(files("jointride") / "data" / "example_jcp.erd")


def _measured_example(folder: str, out: DemoOutput) -> list[str]:
    """Roughness report and fault survey of the built-in example profile; summary lines."""
    from .io import read_profile
    from .plotting.measured import plot_profile, plot_segments, save_png
    from .profiles.faults import fault_survey
    from .profiles.reports import roughness_report
    from .profiles.survey import explain_faults

    path = example_profile_path()
    profile = read_profile(path)
    rep = roughness_report(profile, segment_length=100.0)
    seg_path = os.path.join(folder, "example_segments.csv")
    _write_csv(rep.segments_frame(), seg_path)
    png = os.path.join(folder, "example_segments.png")
    ax = plot_segments(list(rep.segments.values()))
    save_png(ax.figure, png)
    out.files += [seg_path, png]
    out.figures["example_segments.png"] = ax
    lines = ["## Built-in measured profile (example_jcp.erd, 500 m, 4.5 m slabs)", ""]
    for name, ch in rep.channels.items():
        lines.append(f"- {name}: IRI {ch.iri:.3f} m/km, PSI {rep.psi[name].psi:.2f}")
    lines.append(f"- MRI {rep.mri:.3f} m/km, HRI {rep.hri:.3f} m/km")
    joints = None
    for name in profile.channels:
        y = profile.channel(name)
        survey = fault_survey(y, profile.spacing)
        ex = explain_faults(y, profile.spacing, survey, channel=name)
        joints = survey.joints + profile.start if joints is None else joints
        lines.append(
            f"- {name}: {survey.count} joints, mean |fault| {1000 * ex.mean_abs_fault:.2f} mm; "
            f"IRI explained by the faults {ex.iri_joints:.3f} m/km; after smoothing the joints "
            f"{ex.iri_smoothed_direct:.3f} m/km (steps removed), {ex.iri_smoothed:.3f} m/km "
            f"(Eq. 17); PSI {ex.psi_measured:.2f} -> {ex.psi_smoothed_direct:.2f}")
    png = os.path.join(folder, "example_profile_joints.png")
    first = slice(0, int(round(DEMO_WINDOW / profile.spacing)))  # joints visible
    sel = None if joints is None else joints[joints <= profile.start + DEMO_WINDOW]
    ax = plot_profile(profile.distance[first], profile.elevation[first],
                      labels=profile.channels, joints=sel)
    total = profile.distance[-1] - profile.distance[0]
    ax.set_title(f"Profile and joints: the first {DEMO_WINDOW:g} m of {total:.0f} m")
    save_png(ax.figure, png)
    out.files.append(png)
    out.figures["example_profile_joints.png"] = ax
    lines.append("")
    return lines


def markdown_table(table: pd.DataFrame, fmt: str = ".4g") -> str:
    """A DataFrame as a Markdown table (numbers with ``fmt``), without the index.

    Parameters
    ----------
    table : pandas.DataFrame
        The table; column names become the header row.
    fmt : str
        Format specification of float cells (default ``".4g"``).

    Returns
    -------
    str
        The Markdown table, one line per row.

    Examples
    --------
    >>> import pandas as pd
    >>> print(markdown_table(pd.DataFrame({"fault_mm": [1.0, 3.0], "psi": [4.123456, 3.9]})))
    | fault_mm | psi |
    |---|---|
    | 1 | 4.123 |
    | 3 | 3.9 |
    """
    cols = [str(c) for c in table.columns]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for row in table.itertuples(index=False):
        cells = [f"{v:{fmt}}" if isinstance(v, float) else str(v) for v in row]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
