"""The figures read as they are: no corner multiplier, windows stated, legends off the
data, spectra bounded to what the samples resolve (one test per figure)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from jointride.demo import example_profile_path, run_demo

N0 = 0.1  # ISO 8608 reference spatial frequency [cycles/m]


def drawn(ax):
    """Draw the figure of ``ax`` on an Agg canvas (the tick labels and offsets are set)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(ax.figure).draw()
    return ax


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = run_demo(str(tmp_path_factory.mktemp("demo")))
    for ax in out.figures.values():
        drawn(ax)
    return out


def test_no_figure_has_an_offset_or_multiplier_text(demo) -> None:
    assert set(demo.figures) == {"figure3_psi_reduction.png", "figure4_iri_increase.png",
                                 "joint_width_iri_increase.png", "example_segments.png",
                                 "example_profile_joints.png"}
    for name, ax in demo.figures.items():
        assert ax.yaxis.get_offset_text().get_text() == "", name
        assert ax.xaxis.get_offset_text().get_text() == "", name


def test_joint_width_increase_is_plotted_in_micrometres_per_km(demo) -> None:
    ax = demo.figures["joint_width_iri_increase.png"]
    assert ax.get_ylabel().endswith("[µm/km]")
    table = pd.read_csv(f"{demo.folder}/joint_width_sweep.csv")  # written at %.6g
    (line,) = ax.get_lines()
    assert np.asarray(line.get_ydata()) * 1e-6 == pytest.approx(
        table["iri_increase_m_per_km"].to_numpy(), rel=1e-5)
    # values of some 1e-5 m/km read as some 10 µm/km on the ticks, not 0 to 1
    assert table["iri_increase_m_per_km"].max() < 1e-4
    top = max(float(t.get_text().replace("−", "-")) for t in ax.get_yticklabels()
              if t.get_text())
    assert top >= 5.0


def test_profile_figure_states_its_window(demo) -> None:
    ax = demo.figures["example_profile_joints.png"]
    with open(example_profile_path()) as fh:  # the file's own header: samples, interval
        fh.readline()
        line2 = [t.strip() for t in fh.readline().split(",")]
    total = (int(line2[1]) - 1) * float(line2[5])
    assert total == pytest.approx(500.0)
    assert ax.get_title().endswith(f"the first 30 m of {total:.0f} m")
    x = np.concatenate([np.asarray(ln.get_xdata(), dtype=float) for ln in ax.get_lines()
                        if ln.get_label() in ("LWP", "RWP")])
    assert x.max() <= 30.0


def test_segments_legend_covers_no_bar(demo) -> None:
    ax = demo.figures["example_segments.png"]
    renderer = ax.figure.canvas.get_renderer()
    legend = ax.get_legend().get_window_extent(renderer)
    bars = [p.get_window_extent(renderer) for p in ax.patches if p.get_height() > 0]
    assert len(bars) == 20  # 5 segments x (LWP, RWP, MRI, HRI)
    assert not any(legend.overlaps(b) for b in bars)


def test_psd_plot_is_bounded_and_band_averaged(tmp_path) -> None:
    from jointride.io import read_profile
    from jointride.plotting.analyses import plot_psd
    from jointride.profiles.psd import profile_psd

    prof = read_profile(example_profile_path())
    res = profile_psd(prof.channel("LWP"), prof.spacing, channel="LWP")
    ax = drawn(plot_psd(res))
    line = next(ln for ln in ax.get_lines() if ln.get_label() == "LWP")
    n, g = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    nyquist = 0.5 / prof.spacing
    assert n.max() <= nyquist * 2 ** (1 / 24)
    # the raw estimates alternate between the joint harmonics and an empty floor over six
    # decades above 10 cycles/m; the band means drawn step by less than one decade there
    raw = np.asarray(res.psd_elevation)[np.asarray(res.wavenumber) > 10.0]
    assert raw.max() / raw.min() > 1e4
    high = g[n > 10.0]
    assert high.size >= 8 and np.max(np.abs(np.diff(np.log10(high)))) < 1.0
    # each point is the mean of the estimates in its 1/12-octave band (computed here)
    k = 12 * np.log2(n / N0)
    assert k == pytest.approx(np.round(k), abs=1e-9)
    wn, psd = np.asarray(res.wavenumber), np.asarray(res.psd_elevation)
    for c, v in zip(n[::15], g[::15], strict=True):
        sel = (wn >= c * 2 ** (-1 / 24)) & (wn < c * 2 ** (1 / 24))
        assert v == pytest.approx(psd[sel].mean(), rel=1e-12)
