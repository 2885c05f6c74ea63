"""Plots of repeat-run comparison and grinding results (matplotlib, every function takes ``ax=``).

Results come from :mod:`jointride.profiles.compare` and
:mod:`jointride.profiles.grinding`; without an ``ax`` a new Figure is made
(object-oriented API, no pyplot).  ``units="us"`` plots ft, in and in/mi.

Examples
--------
>>> from jointride.model.roughness import random_profile
>>> from jointride.profiles.compare import compare_runs
>>> from jointride.plotting.runs import plot_correlation
>>> y = random_profile(8001, 0.025, 16e-6, rng=1)  # 200 m, ISO 8608 class A/B
>>> ax = plot_correlation(compare_runs([y, y], 0.025))
>>> ax.get_xlabel()
'lag [m]'
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .measured import _scales, new_axes, plain_ticks


def _ax(ax: Any, figsize: tuple[float, float] = (9.0, 3.5)) -> Any:
    return new_axes(figsize) if ax is None else ax


def plot_correlation(result: Any, ax: Any = None, units: str = "si") -> Any:
    """Rating against lag for every compared pair (the peak is the alignment).

    Parameters
    ----------
    result : CompareResult
        From :func:`jointride.profiles.compare.compare_runs` (its filtered signals).
    ax : matplotlib Axes, optional
    units : {"si", "us"}

    Returns
    -------
    matplotlib Axes
    """
    from ..profiles.compare import align

    ax = _ax(ax)
    lf, lu, *_ = _scales(units)
    sig = result.signals
    pairs = [(p, sig[p.first], sig[p.second]) for p in result.pairs]
    if result.reference_signal is not None:
        pairs += [(p, result.reference_signal, sig[p.second]) for p in result.against_reference]
    for p, a, b in pairs:
        al = align(a, b, result.spacing, result.max_offset)
        first = result.reference_name if p.first < 0 else result.names[p.first]
        ax.plot(al.lags * lf, al.scores, lw=1.0,
                label=f"{first} / {result.names[p.second]}: {al.correlation:.3f} at "
                f"{al.lag * lf:.2f} {lu}")
    ax.set_xlabel(f"lag [{lu}]")
    ax.set_ylabel("cross-correlation rating [-]")
    ax.set_ylim(min(0.0, ax.get_ylim()[0]), 1.02)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(f"IRI-filtered cross-correlation {result.channel}".strip())
    plain_ticks(ax)
    return ax


def plot_filtered(result: Any, ax: Any = None, units: str = "si") -> Any:
    """The IRI-filtered signals of all runs, each shifted by its lag against the first.

    Parameters
    ----------
    result : CompareResult
    ax : matplotlib Axes, optional
    units : {"si", "us"}

    Returns
    -------
    matplotlib Axes
    """
    ax = _ax(ax)
    lf, lu, *_ = _scales(units)
    h = result.spacing
    base_lag = {p.second: p.lag for p in result.pairs if p.first == 0}
    if result.reference_signal is not None:
        base_lag = {p.second: p.lag for p in result.against_reference}
        x = np.arange(len(result.reference_signal)) * h
        ax.plot(x * lf, 1000.0 * result.reference_signal, color="k", lw=1.2,
                label=result.reference_name)
    for i, s in enumerate(result.signals):
        x = np.arange(len(s)) * h - base_lag.get(i, 0.0)
        ax.plot(x * lf, 1000.0 * s, lw=0.8, label=result.names[i])
    ax.set_xlabel(f"distance, aligned [{lu}]")
    ax.set_ylabel("suspension rate z1 - z3 [mm/m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    plain_ticks(ax)
    return ax


def plot_grinding(result: Any, ax: Any = None, units: str = "si") -> Any:
    """Profile before and after grinding, with the ground zones shaded.

    Parameters
    ----------
    result : GrindResult or FaultGrindResult
    ax : matplotlib Axes, optional
    units : {"si", "us"}

    Returns
    -------
    matplotlib Axes
    """
    ax = _ax(ax)
    lf, lu, ef, eu, *_ = _scales(units)
    start = getattr(result, "start", 0.0)
    x = (start + np.arange(len(result.elevation)) * result.spacing) * lf
    ax.plot(x, result.elevation * ef, lw=0.8, color="0.4", label="before")
    ax.plot(x, result.ground * ef, lw=0.8, color="C3", label="after grinding")
    zones = getattr(result, "zones", None)
    if zones is not None:
        for z in zones:
            ax.axvspan(z.start * lf, z.end * lf, color="C1", alpha=0.25, lw=0)
    else:
        for xj, d in zip(result.joints, result.depths, strict=True):
            if d > 0:
                ax.axvline(xj * lf, color="C1", alpha=0.5, lw=0.8)
    ax.set_xlabel(f"distance [{lu}]")
    ax.set_ylabel(f"elevation [{eu}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(f"grinding: IRI {result.iri_before:.2f} -> {result.iri_after:.2f} m/km "
                 f"{getattr(result, 'channel', '')}".strip())
    plain_ticks(ax)
    return ax


def plot_grind_iri(result: Any, ax: Any = None, units: str = "si") -> Any:
    """Segment or continuous IRI before and after grinding, with the target.

    Parameters
    ----------
    result : GrindResult
    ax : matplotlib Axes, optional
    units : {"si", "us"}

    Returns
    -------
    matplotlib Axes
    """
    ax = _ax(ax)
    lf, lu, _, _, iff, iu = _scales(units)
    x = result.index_distance * lf
    if result.mode == "segment":
        ax.step(x, result.index_before * iff, where="post", color="0.4", label="before")
        ax.step(x, result.index_after * iff, where="post", color="C3", label="after")
    else:
        ax.plot(x, result.index_before * iff, color="0.4", lw=0.8, label="before")
        ax.plot(x, result.index_after * iff, color="C3", lw=0.8, label="after")
    ax.axhline(result.target * iff, color="k", ls="--", lw=0.8, label="target")
    ax.set_xlabel(f"distance [{lu}]")
    ax.set_ylabel(f"IRI [{iu}]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    plain_ticks(ax)
    return ax


__all__ = ["plot_correlation", "plot_filtered", "plot_grind_iri", "plot_grinding"]
