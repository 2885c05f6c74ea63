"""Plots of the spectra, straightedge and profilograph analyses.

As in :mod:`jointride.plotting.measured`: results in, an optional ``ax`` (a
new :class:`matplotlib.figure.Figure` without pyplot otherwise), axes labelled
with units, ``units="us"`` for ft and in (spectra stay in SI: ISO 8608 is SI).

Examples
--------
>>> import numpy as np
>>> from jointride.profiles.straightedge import rolling_straightedge
>>> from jointride.plotting.analyses import plot_straightedge
>>> y = np.zeros(401)
>>> y[200] = -0.004  # a 4 mm dip [m]
>>> res = rolling_straightedge(y, 0.025, length=3.0, threshold=0.003)
>>> plot_straightedge(res).get_ylabel()
'Deviation [mm]'
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from ..model.roughness import ISO_CLASSES, N0
from ..units import us_key
from .measured import _scales, new_axes, plain_ticks

#: Bands per octave of the plotted spectra (:func:`plot_psd`).
PSD_BANDS_PER_OCTAVE = 12


def plot_psd(
    results: Any,
    *,
    ax: Any = None,
    quantity: str = "elevation",
    classes: bool = True,
) -> Any:
    """Log-log PSD of one or several :class:`~jointride.profiles.psd.SpectrumResult`.

    The spectrum is drawn as its means over 1/12-octave bands
    (:data:`PSD_BANDS_PER_OCTAVE`, :func:`jointride.profiles.psd.octave_band_means`)
    from the lowest estimate to the Nyquist wavenumber 1/(2 dx): at long wavelengths a
    band holds one Welch estimate (the spectrum as estimated), at short ones several,
    so the joints' harmonics (one estimate wide, every 1/L cycles/m) and the floor
    between them are shown as their mean, the power per band, instead of a solid
    block between 1e-13 and 1e-7 m^3.

    Parameters
    ----------
    results : SpectrumResult or iterable of them
        Welch spectra (:func:`jointride.profiles.psd.profile_psd`).
    ax : matplotlib Axes, optional
        A new Figure's Axes without one.
    quantity : {"elevation", "slope"}
        Elevation PSD [m^3] with the ISO 8608 class bands (the limits between
        classes, Gd(n0) x 2^(2k+1) (n/n0)^-2) and the fitted line, or slope PSD [m].
    classes : bool
        Draw the ISO 8608 class limits and letters (elevation only).

    Returns
    -------
    Axes
    """
    from ..errors import InputError
    from ..profiles.psd import octave_band_means

    if quantity not in ("elevation", "slope"):
        raise InputError(f"quantity={quantity!r}: expected 'elevation' or 'slope'")
    ax = new_axes((7.0, 5.0)) if ax is None else ax
    items = [results] if not isinstance(results, Iterable) else list(results)
    n_all = []
    for res in items:
        n = np.asarray(res.wavenumber)
        g = np.asarray(res.psd_elevation if quantity == "elevation" else res.psd_slope)
        sel = n > 0
        n_all.append(n[sel])
        nb, gb = octave_band_means(n[sel], g[sel], (float(n[sel].min()),
                                                    0.5 / float(res.spacing)),
                                   PSD_BANDS_PER_OCTAVE)
        line = ax.loglog(nb, gb, lw=0.9, label=res.channel or None)[0]
        if quantity == "elevation":
            lo, hi = res.fit_band
            nf = np.geomspace(lo, hi, 50)
            ax.loglog(nf, res.gd0 * (nf / N0) ** (-res.waviness), color=line.get_color(),
                      lw=1.6, ls="--",
                      label=f"fit {res.channel}: class {res.iso_class}, Gd(n0) = "
                      f"{res.gd0 * 1e6:.3g}e-6 m^3, w = {res.waviness:.2f}")
    if quantity == "elevation" and classes and n_all:
        nn = np.geomspace(max(min(a.min() for a in n_all), 1e-3), max(a.max() for a in n_all), 50)
        for i, (letter, mean) in enumerate(ISO_CLASSES.items()):
            ax.loglog(nn, 2.0 * mean * (nn / N0) ** -2.0, color="0.7", lw=0.6, zorder=0)
            ax.annotate(letter, (N0, mean), fontsize="small", color="0.4", ha="center",
                        va="center")
            if i == 0:
                ax.loglog(nn, 0.5 * mean * (nn / N0) ** -2.0, color="0.7", lw=0.6, zorder=0,
                          label="ISO 8608 class limits")
    ax.set_xlabel("Spatial frequency n [cycles/m]")
    if quantity == "elevation":
        ax.set_ylabel("Elevation PSD Gd(n) [m^3]")
        ax.set_title("Elevation PSD (Welch, one-sided, 1/12-octave band means) and "
                     "ISO 8608 classes", fontsize="medium")
    else:
        ax.set_ylabel("Slope PSD Gs(n) [m]")
        ax.set_title("Slope PSD (Welch, one-sided, 1/12-octave band means)",
                     fontsize="medium")
    ax.legend(loc="lower left", fontsize="x-small")
    return ax


def plot_straightedge(result: Any, *, ax: Any = None, units: str = "si") -> Any:
    """Deviation under the rolling straightedge against position, threshold and exceedances.

    Parameters
    ----------
    result : StraightedgeResult
    ax : matplotlib Axes, optional
    units : {"si", "us"}
        m and mm, or ft and in.

    Returns
    -------
    Axes
    """
    fd, du, fe, eu, _, _ = _scales(units)
    ax = new_axes() if ax is None else ax
    ax.plot(np.asarray(result.position) * fd, np.asarray(result.deviation) * fe, lw=0.8,
            label=result.channel or None)
    if result.threshold is not None:
        ax.axhline(result.threshold * fe, color="r", lw=1.0, ls="--", label="threshold")
    for i, ex in enumerate(result.exceedances):
        ax.axvspan(ex["start_m"] * fd, ex["end_m"] * fd, color="r", alpha=0.15, lw=0,
                   label="over threshold" if i == 0 else None)
    ax.set_xlabel(f"Straightedge centre [{du}]")
    ax.set_ylabel(f"Deviation [{eu}]")
    ax.set_title(f"Rolling straightedge, {result.length * fd:.4g} {du}")
    ax.legend(loc="best", fontsize="small")
    plain_ticks(ax)
    return ax


def plot_profilograph(result: Any, *, ax: Any = None, units: str = "si") -> Any:
    """Profilograph trace with the blanking band of each segment and the bumps marked.

    Parameters
    ----------
    result : ProfilographResult
    ax : matplotlib Axes, optional
    units : {"si", "us"}
        m and mm, or ft and in.

    Returns
    -------
    Axes
    """
    fd, du, fe, eu, _, _ = _scales(units)
    ax = new_axes() if ax is None else ax
    ax.plot(np.asarray(result.position) * fd, np.asarray(result.trace) * fe, lw=0.7,
            label=result.channel or "trace")
    half = result.blanking_band / 2.0
    for i, seg in enumerate(result.segments):
        c = seg["band_centre_mm"] / 1000.0
        ax.fill_between([seg["start_m"] * fd, seg["end_m"] * fd], (c - half) * fe,
                        (c + half) * fe, color="0.6", alpha=0.4, lw=0,
                        label=f"blanking band {result.blanking_band * fe:.3g} {eu}"
                        if i == 0 else None)
    for i, b in enumerate(result.bumps):
        ax.axvline(b["position_m"] * fd, color="r", lw=0.8, ls="--",
                   label="bump over template" if i == 0 else None)
    pi = result.profile_index * 1e6
    unit = "mm/km" if units == "si" else "in/mi"
    value = pi if units == "si" else pi * us_key("profile_index_mm_per_km")[1]
    ax.set_xlabel(f"Distance [{du}]")
    ax.set_ylabel(f"Trace [{eu}]")
    ax.set_title(f"Profilograph trace, Profile Index {value:.3g} {unit}")
    ax.legend(loc="best", fontsize="small")
    plain_ticks(ax)
    return ax


__all__ = ["PSD_BANDS_PER_OCTAVE", "plot_profilograph", "plot_psd", "plot_straightedge"]
