"""Plots of joint-model sweeps (the paper's Figures 3 and 4).

Axis labels and titles take their units from the column names
(:func:`jointride.units.split_key`), so a table converted by
:func:`jointride.units.to_us` is plotted in US customary units with the same code.
"""

from __future__ import annotations

from typing import Any

import pandas as pd

from ..units import UNITS, split_key

#: Axis names of sweep columns, by quantity (the key without its unit suffix).
NAMES: dict[str, str] = {
    "fault": "Fault depth h",
    "joint_width": "Joint width w0",
    "contact_length": "Tire contact length wc",
    "tire_pressure": "Tire pressure",
    "slab_length": "Slab length L",
    "speed": "Speed",
    "psi_reduction": "PSI reduction due to joints",
    "psi_total": "PSI",
    "psi": "PSI, joints alone",
    "iri_increase": "IRI increase due to joints",
    "iri_total": "IRI",
    "iri_exact_ma": "IRI, joints alone (exact, 250 mm MA)",
    "iri_gaussian": "IRI, joints alone (Eq. 12)",
    "iri_e1926": "IRI, joints alone (E1926 time domain)",
    "sigma_j": "Jerk intensity, joints alone",
    "sigma_j_total": "Jerk intensity",
}


def axis_label(key: str, unit: str | None = None) -> str:
    """Axis label of a sweep column with its unit, e.g. ``"Fault depth h [mm]"``.

    Parameters
    ----------
    key : str
        Column name ``<quantity>_<unit>`` (SI or US customary).
    unit : str, optional
        The unit the values are plotted in, when scaled from the key's
        (:func:`jointride.plotting.measured.display_scale`: ``"µm/km"``).

    Returns
    -------
    str
        Name and unit in brackets; the key itself when it is unknown. [-]

    Examples
    --------
    >>> axis_label("fault_in"), axis_label("psi_reduction")
    ('Fault depth h [in]', 'PSI reduction due to joints [PSI, 0-5 scale]')
    """
    quantity, own = split_key(key)
    unit = own if unit is None or not own else unit
    name = NAMES.get(quantity, quantity)
    return f"{name} [{unit}]" if unit else name


def plot_sweep(
    table: pd.DataFrame,
    x: str,
    y: str,
    *,
    ax: Any = None,
    group: str | None = "pattern",
    title: str | None = None,
    **style: Any,
) -> Any:
    """Plot column ``y`` against ``x`` of a :func:`jointride.model.sweeps.sweep` table.

    Parameters
    ----------
    table : DataFrame
        A sweep table, SI or converted by :func:`jointride.units.to_us`.
    x, y : str
        Column names; axes are labelled by :func:`axis_label`. Values are plotted in
        the columns' units, or scaled to one that needs no "1e-5" corner multiplier
        (:func:`jointride.plotting.measured.display_scale`: an IRI increase of 1e-5
        m/km is plotted as 10 µm/km, and the axis label says so). [units of the columns]
    ax : matplotlib Axes, optional
        Created if not given.
    group : str or None
        Column whose values get one line each (default the fault pattern).
    title : str, optional
        Axes title.
    **style
        Line properties passed to matplotlib's ``plot``.

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    from .measured import display_scale, plain_ticks

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    fx, ux = display_scale(table[x], split_key(x)[1] or "")
    fy, uy = display_scale(table[y], split_key(y)[1] or "")
    groups = table.groupby(group) if group and group in table else [("", table)]
    for name, part in groups:
        ax.plot(part[x] * fx, part[y] * fy, marker="o", ms=3,
                label=str(name) if name != "" else None, **style)
    ax.set_xlabel(axis_label(x, ux))
    ax.set_ylabel(axis_label(y, uy))
    plain_ticks(ax)
    if (table[y] >= 0).all():
        ax.set_ylim(bottom=0)  # from zero, so small effects look small
    if title:
        ax.set_title(title)
    if group and group in table:
        ax.legend(title=group)
    ax.grid(True, alpha=0.3)
    return ax


def sweep_title(parameter: str, geometry: Any, base_label: str, vehicle: str, speed: float,
                system: str = "si") -> str:
    """Title of a sweep figure: the quantities held fixed, in the chosen unit system.

    The swept parameter is left out (its values are on the x axis).

    Parameters
    ----------
    parameter : str
        The swept parameter (``"fault"``, ``"slab_length"``, ...).
    geometry : JointGeometry
        The fixed geometry. [m]
    base_label : str
        The base road as the user gave it.
    vehicle : str
        Vehicle for jerk and PSI.
    speed : float
        Its speed. [m/s]
    system : {"si", "us"}
        Units of the title.

    Returns
    -------
    str
        e.g. ``"staircase joints, slabs 4.5 m, contact 114 mm, ..."``. [-]
    """
    us = system == "us"
    length = UNITS["length"]
    parts = [f"{geometry.pattern} joints"]
    if parameter != "slab_length":
        parts.append(f"slabs {geometry.slab_length / length['ft']:.4g} ft" if us
                     else f"slabs {geometry.slab_length:.4g} m")
    if parameter not in ("contact_length", "tire_pressure"):
        parts.append(f"contact {geometry.contact_length / length['in']:.2f} in" if us
                     else f"contact {geometry.contact_length / length['mm']:.0f} mm")
    parts.append(f"base road {base_label}")
    if parameter != "speed":
        parts.append(f"{vehicle} at {speed / UNITS['speed']['mph']:.0f} mph" if us
                     else f"{vehicle} at {speed / UNITS['speed']['km/h']:.0f} km/h")
    return ", ".join(parts) + (" (IRI: 50 mph)" if us else " (IRI: 80 km/h)")


def sweep_figure(table: pd.DataFrame, parameter: str, geometry: Any, base_label: str,
                 vehicle: str, speed: float, system: str = "si") -> Any:
    """The sweep figure of ``jointride sweep --plot``: IRI increase and PSI reduction.

    Parameters
    ----------
    table : DataFrame
        :func:`jointride.model.sweeps.sweep` table, SI or converted to US units.
    parameter, geometry, base_label, vehicle, speed, system
        As :func:`sweep_title`. [m], [m/s]

    Returns
    -------
    matplotlib Figure
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    x = str(table.columns[0])
    iri = next(c for c in table.columns if str(c).startswith("iri_increase"))
    plot_sweep(table, x, iri, ax=axes[0])
    plot_sweep(table, x, "psi_reduction", ax=axes[1])
    fig.suptitle(sweep_title(parameter, geometry, base_label, vehicle, speed, system),
                 fontsize=9)
    fig.tight_layout()
    return fig


def save_figure(ax: Any, path: str) -> None:
    """Save the figure of ``ax`` as PNG atomically and close it.

    Parameters
    ----------
    ax : matplotlib Axes
        Any axes of the figure.
    path : str
        The PNG file.
    """
    import matplotlib.pyplot as plt

    from ..atomic import atomic_savefig

    fig = ax.figure
    fig.tight_layout()
    atomic_savefig(fig, path, dpi=120)
    plt.close(fig)
