"""Power spectral density of a measured profile, ISO 8608 class and IRI-band content.

The elevation PSD is estimated by Welch's method of averaged modified
periodograms (Welch 1967; :func:`scipy.signal.welch`):

* the profile is cut into segments of ``segment_length`` (default: the
  shorter of 200 m and half the profile) overlapping by ``overlap``
  (default 50 %);
* each segment is detrended (default: its least-squares line removed, so
  grade and a constant offset do not leak into the low wavenumbers) and
  multiplied by a Hann window;
* the periodograms are averaged (arithmetic mean) and scaled as a one-sided
  density: :math:`\\int_0^{n_N} G_d(n)\\,dn` equals the variance of a
  detrended signal whose power is even over each segment (a whole-cycle
  sinusoid); for a random profile it is the mean Hann-weighted variance of the
  detrended segments, which differs from the plain variance by the profile's
  non-stationarity (docs/analyses/psd.md). [m^2]

Wavenumber (spatial frequency) ``n`` is in cycles/m, so the elevation PSD
``G_d`` is in m^2/(cycles/m) = m^3 and the slope PSD ``G_s`` (slope being
dimensionless) in 1/(cycles/m) = m.  The slope PSD is the Welch estimate of
the point-to-point slope ``(z[i+1] - z[i]) / dx`` with the same settings; for
wavelengths long beside ``dx`` it equals :math:`(2\\pi n)^2 G_d(n)`.

ISO 8608 fit: :math:`G_d(n) = G_d(n_0)(n/n_0)^{-w}`, ``n0 = 0.1 cycles/m``
(ISO 8608 clause 5.3, :data:`jointride.model.roughness.N0`), fitted by least squares
of ``ln G_d`` on ``ln(n/n0)`` over one-third-octave band averages of the Welch
estimate inside the fit band (default 0.011-2.83 cycles/m, wavelengths 91 m to
0.35 m), each band weighted equally so the many narrow high-wavenumber bins
do not outweigh the few long-wave ones.  The class is the ISO 8608 class
whose range holds the fitted ``G_d(n0)``: the class limits are the geometric
midpoints between the classes' geometric means (a factor of 2 either side,
ISO 8608 Table 3; below class A's range is reported as A, above H as H).

IRI band: the content in the wavelengths the IRI's quarter car responds to
most, reported two ways:

* the RMS elevation and RMS slope in a wavelength band, default 1.3 m to
  30 m (a band often quoted for the IRI's sensitivity; its published source
  was not confirmed here, so it is a parameter), by integrating the PSDs over
  ``1/30 <= n <= 1/1.3`` cycles/m;
* the slope PSD weighted by the Golden Car's own gain (ASTM E1926 quarter car
  at 80 km/h, :func:`golden_car_slope_gain`): the RMS of the suspension rate
  divided by the speed, :math:`\\sigma = \\sqrt{\\int |H(n)|^2 G_s(n)\\,dn}`
  [m/m], and from it the IRI a Gaussian profile with this spectrum has,
  :math:`IRI \\approx \\sqrt{2/\\pi}\\,\\sigma` (the mean of the absolute value of a
  zero-mean Gaussian variable is :math:`\\sqrt{2/\\pi}` times its RMS; the IRI is
  the mean absolute suspension rate over the speed, ASTM E1926 clause 3).
  The gain has its maxima at wavelengths of 2.30 m (wheel hop) and 15.8 m
  (body bounce) and is at least half its peak from 1.55 m to 23.8 m
  (computed with :func:`golden_car_slope_gain`; see docs/analyses/psd.md).

References
----------
Welch, P. D. (1967). The use of the fast Fourier transform for the estimation
of power spectra. IEEE Trans. Audio Electroacoustics 15(2), 70-73.
ISO 8608:2016, Mechanical vibration -- Road surface profiles -- Reporting of
measured data, clause 5.3 and Table 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError
from ..model.roughness import ISO_CLASSES, N0
from ..units import units_map

#: Default ISO 8608 fit band. [cycles/m]
FIT_BAND = (0.011, 2.83)

#: Default IRI-sensitive wavelength band (Sayers and Karamihas 1998). [m]
IRI_WAVELENGTHS = (1.3, 30.0)

#: Longest default Welch segment. [m]
DEFAULT_SEGMENT_LENGTH = 200.0

#: Fewest samples a Welch segment may have.
MIN_SEGMENT_SAMPLES = 16


@dataclass(frozen=True)
class SpectrumResult:
    """Welch PSD of one profile channel, its ISO 8608 fit and IRI-band content.

    Parameters
    ----------
    wavenumber : ndarray
        Spatial frequencies of the estimate, from 0 to the Nyquist wavenumber.
        [cycles/m]
    psd_elevation : ndarray
        One-sided elevation PSD. [m^3]
    psd_slope : ndarray
        One-sided slope PSD. [m]
    gd0 : float
        Fitted Gd(n0) at n0 = 0.1 cycles/m. [m^3]
    waviness : float
        Fitted waviness w. [-]
    iso_class : str
        ISO 8608 class letter of ``gd0``.
    fit_band : tuple of float
        Wavenumbers actually fitted (lowest and highest band centre). [cycles/m]
    n_fit_bands : int
        Number of one-third-octave band averages in the fit.
    rms_elevation_iri_band : float
        RMS elevation in the IRI wavelength band. [m]
    rms_slope_iri_band : float
        RMS slope in the IRI wavelength band. [m/m]
    iri_weighted_slope_rms : float
        RMS of the slope weighted by the Golden Car gain (suspension rate over
        speed). [m/m]
    iri_spectral : float
        IRI of a Gaussian profile with this spectrum, sqrt(2/pi) times
        ``iri_weighted_slope_rms``. [m/km]
    iri_wavelengths : tuple of float
        That band, shortest and longest wavelength. [m]
    spacing : float
        Sample interval. [m]
    segment_length : float
        Welch segment length. [m]
    n_segments : int
        Number of averaged segments.
    overlap : float
        Segment overlap as a fraction of the segment. [-]
    window, detrend : str
        Window and per-segment detrending used.
    n_samples_used : int
        Samples analysed (the longest stretch without dropouts).
    channel : str
    notes : list of str
    """

    wavenumber: NDArray
    psd_elevation: NDArray
    psd_slope: NDArray
    gd0: float
    waviness: float
    iso_class: str
    fit_band: tuple[float, float]
    n_fit_bands: int
    rms_elevation_iri_band: float
    rms_slope_iri_band: float
    iri_weighted_slope_rms: float
    iri_spectral: float
    iri_wavelengths: tuple[float, float]
    spacing: float
    segment_length: float
    n_segments: int
    overlap: float
    window: str
    detrend: str
    n_samples_used: int
    channel: str = ""
    notes: list[str] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """The scalar results, keys ``<quantity>_<unit>``, with a ``units`` map.

        Returns
        -------
        dict
            Scalar results; every number's unit is in its key.
        """
        return {
            "channel": self.channel,
            "iso_class": self.iso_class,
            "gd0_m3": self.gd0,
            "waviness": self.waviness,
            "n0_cycles_per_m": N0,
            "fit_band_low_cycles_per_m": self.fit_band[0],
            "fit_band_high_cycles_per_m": self.fit_band[1],
            "n_fit_bands": self.n_fit_bands,
            "rms_elevation_iri_band_mm": self.rms_elevation_iri_band * 1000.0,
            "rms_slope_iri_band_m_per_km": self.rms_slope_iri_band * 1000.0,
            "iri_weighted_slope_rms_m_per_km": self.iri_weighted_slope_rms * 1000.0,
            "iri_spectral_m_per_km": self.iri_spectral,
            "iri_band_shortest_wavelength_m": self.iri_wavelengths[0],
            "iri_band_longest_wavelength_m": self.iri_wavelengths[1],
            "spacing_m": self.spacing,
            "segment_length_m": self.segment_length,
            "n_segments": self.n_segments,
            "overlap_fraction": self.overlap,
            "window": self.window,
            "detrend": self.detrend,
            "averaging": "mean",
            "sides": "one-sided",
            "n_samples_used": self.n_samples_used,
            "notes": list(self.notes),
        }

    def to_dict(self) -> dict[str, Any]:
        """Summary plus the spectrum arrays, every key with its unit.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        out = self.summary()
        out["wavenumber_cycles_per_m"] = self.wavenumber.tolist()
        out["psd_elevation_m3"] = self.psd_elevation.tolist()
        out["psd_slope_m"] = self.psd_slope.tolist()
        out["units"] = SPECTRUM_UNITS
        return out

    def to_frame(self) -> Any:
        """The spectrum as a DataFrame: wavenumber, wavelength and both PSDs.

        Returns
        -------
        pandas.DataFrame
            Columns named ``<quantity>_<unit>``.
        """
        import pandas as pd

        with np.errstate(divide="ignore"):
            wavelength = np.where(self.wavenumber > 0, 1.0 / np.maximum(self.wavenumber, 1e-300),
                                  np.inf)
        return pd.DataFrame({
            "channel": self.channel,
            "wavenumber_cycles_per_m": self.wavenumber,
            "wavelength_m": wavelength,
            "psd_elevation_m3": self.psd_elevation,
            "psd_slope_m": self.psd_slope,
        })


#: Units of the keys of :meth:`SpectrumResult.to_dict`.
SPECTRUM_UNITS = {**units_map(dict.fromkeys((
    "wavenumber_cycles_per_m", "psd_elevation_m3", "psd_slope_m", "gd0_m3", "waviness",
    "rms_elevation_iri_band_mm", "rms_slope_iri_band_m_per_km",
    "iri_weighted_slope_rms_m_per_km", "iri_spectral_m_per_km", "segment_length_m",
    "spacing_m",
), 0.0)), "psd_elevation_m3": "m^3 (m^2 per cycle/m)", "psd_slope_m": "m (1 per cycle/m)"}


def iso_class_of(gd0: float) -> str:
    """ISO 8608 class letter whose range holds Gd(n0) = ``gd0`` [m^3].

    The limits are the geometric midpoints between the classes' geometric
    means (ISO 8608 Table 3: class A up to 32e-6 m^3, B 32e-6 to 128e-6, ...,
    H above 131072e-6); a value below A's lower limit is A, above H's upper is H.

    Parameters
    ----------
    gd0 : float
        Gd(n0) at n0 = 0.1 cycles/m, >= 0. [m^3]

    Returns
    -------
    str
        One of ``"A"`` ... ``"H"``.

    Examples
    --------
    >>> iso_class_of(16e-6), iso_class_of(100e-6)
    ('A', 'B')
    """
    if not (np.isfinite(gd0) and gd0 >= 0):
        raise InputError(f"gd0={gd0!r}: expected a PSD level >= 0 m^3")
    for letter, mean in ISO_CLASSES.items():
        if gd0 < 2.0 * mean:
            return letter
    return "H"


def longest_valid_run(y: NDArray) -> tuple[int, int]:
    """Start and stop index of the longest stretch of finite samples (stop exclusive).

    Parameters
    ----------
    y : ndarray
        Elevations, NaN for dropouts. [m]

    Returns
    -------
    (int, int)
        ``y[start:stop]`` is the longest run without NaN; ``(0, 0)`` if none.
    """
    ok = np.isfinite(y)
    if not ok.any():
        return 0, 0
    padded = np.concatenate([[False], ok, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    starts, stops = edges[0::2], edges[1::2]
    k = int(np.argmax(stops - starts))
    return int(starts[k]), int(stops[k])


def octave_band_means(n: ArrayLike, g: ArrayLike, band: tuple[float, float],
                      per_octave: int = 3) -> tuple[NDArray, NDArray]:
    """Mean of a spectrum in fractional-octave bands centred on n0 2^(k/per_octave).

    One-third octaves are the bands :func:`fit_iso8608` fits; finer bands
    (``per_octave=12``) make a plotted spectrum of joint harmonics readable.

    Parameters
    ----------
    n : array_like
        Spatial frequencies of the estimate. [cycles/m]
    g : array_like
        The spectrum at ``n``. [any unit]
    band : (float, float)
        Lowest and highest band centre considered. [cycles/m]
    per_octave : int
        Bands per octave (3: one-third octaves).

    Returns
    -------
    (ndarray, ndarray)
        Centres of the bands holding at least one estimate [cycles/m] and the mean of
        ``g`` over each [unit of ``g``].

    Examples
    --------
    >>> c, m = octave_band_means(np.array([0.09, 0.1, 0.11]), np.array([1.0, 2.0, 3.0]),
    ...                          (0.1, 0.1))
    >>> c.tolist(), m.tolist()
    ([0.1], [2.0])
    """
    na, ga = np.asarray(n, dtype=float), np.asarray(g, dtype=float)
    k_lo = int(np.ceil(per_octave * np.log2(band[0] / N0)))
    k_hi = int(np.floor(per_octave * np.log2(band[1] / N0)))
    half = 2.0 ** (1.0 / (2 * per_octave))
    centres, means = [], []
    for k in range(k_lo, k_hi + 1):
        c = N0 * 2.0 ** (k / per_octave)
        sel = (na >= c * 2.0 ** (-1.0 / (2 * per_octave))) & (na < c * half)
        if sel.any():
            centres.append(c)
            means.append(float(np.mean(ga[sel])))
    return np.asarray(centres), np.asarray(means)


def fit_iso8608(
    wavenumber: ArrayLike, psd: ArrayLike, band: tuple[float, float] = FIT_BAND
) -> tuple[float, float, int, tuple[float, float]]:
    """Fit Gd(n) = Gd(n0) (n/n0)^-w to a PSD estimate in log-log (ISO 8608 clause 5.3).

    Parameters
    ----------
    wavenumber : array_like
        Spatial frequencies, equally spaced. [cycles/m]
    psd : array_like
        One-sided elevation PSD at those frequencies. [m^3]
    band : (float, float)
        Fit band, lowest and highest wavenumber. [cycles/m]

    Returns
    -------
    gd0 : float
        Fitted Gd(n0), n0 = 0.1 cycles/m. [m^3]
    waviness : float
        Fitted w. [-]
    n_bands : int
        One-third-octave band averages used.
    fitted : (float, float)
        Lowest and highest band centre used. [cycles/m]

    Notes
    -----
    Least squares of ``ln G`` on ``ln(n/n0)`` over one-third-octave band means
    (centres ``n0 2^(k/3)``, edges a factor ``2^(1/6)`` either side), each band
    weighted equally; bands with no positive mean are left out.
    """
    n = np.asarray(wavenumber, dtype=float)
    g = np.asarray(psd, dtype=float)
    lo, hi = float(band[0]), float(band[1])
    if not (0 < lo < hi and np.isfinite(hi)):
        raise InputError(f"fit band={band!r}: expected 0 < low < high cycles/m")
    centres, means = octave_band_means(n, g, (lo, hi), 3)
    keep = means > 0
    centres, means = centres[keep], means[keep]
    if len(centres) < 3:
        raise InputError(
            f"fit band {lo:g}-{hi:g} cycles/m: only {len(centres)} one-third-octave band(s) "
            "with data; expected at least 3 (a longer profile or segment, or a wider band)"
        )
    slope, intercept = np.polyfit(np.log(centres / N0), np.log(means), 1)
    return float(np.exp(intercept)), float(-slope), len(centres), (float(centres[0]),
                                                                   float(centres[-1]))


def golden_car_slope_gain(wavenumber: ArrayLike) -> NDArray:
    """Gain of the IRI's quarter car from profile slope to suspension rate over speed. [-]

    Parameters
    ----------
    wavenumber : array_like
        Spatial frequency n >= 0. [cycles/m]

    Returns
    -------
    ndarray
        :math:`|H(n)| = |Z_s - Z_u| / |Z|` of the Golden Car (ASTM E1926,
        :data:`jointride.model.vehicle.PRESETS` ``"golden-car"``) at 80 km/h and
        :math:`\\omega = 2\\pi n v`: the suspension rate :math:`i\\omega(Z_s - Z_u)`
        over the speed ``v``, per unit profile slope :math:`i\\omega Z / v` (0 at n = 0).
        [-]

    Notes
    -----
    :func:`jointride.model.vehicle.relative_response` (Liu & Wang Eqs. 5-6) gives
    :math:`(Z_s - Z_u)/Z`; the factors :math:`i\\omega` and :math:`v` cancel.
    """
    from ..model.vehicle import PRESETS, relative_response
    from ..standards.e1926 import IRI_SPEED

    n = np.asarray(wavenumber, dtype=float)
    out = np.zeros_like(n)
    pos = n > 0
    out[pos] = np.abs(relative_response(PRESETS["golden-car"], 2 * np.pi * n[pos] * IRI_SPEED))
    return out


def band_rms(wavenumber: ArrayLike, psd: ArrayLike, n_lo: float, n_hi: float) -> float:
    """RMS value of the content of a PSD between two wavenumbers.

    Parameters
    ----------
    wavenumber : array_like
        Equally spaced spatial frequencies. [cycles/m]
    psd : array_like
        One-sided PSD (elevation [m^3] or slope [m]).
    n_lo, n_hi : float
        Band limits. [cycles/m]

    Returns
    -------
    float
        ``sqrt(sum G(n_k) dn)`` over the bins inside the band (rectangle rule,
        the same rule under which the whole PSD integrates to the variance):
        [m] for an elevation PSD, [m/m] for a slope PSD.
    """
    n = np.asarray(wavenumber, dtype=float)
    g = np.asarray(psd, dtype=float)
    if len(n) < 2:
        raise InputError("wavenumber: expected at least 2 frequencies")
    dn = float(n[1] - n[0])
    sel = (n >= n_lo) & (n <= n_hi)
    return float(np.sqrt(np.sum(g[sel]) * dn))


def profile_psd(
    elevation: ArrayLike,
    spacing: float,
    *,
    segment_length: float | None = None,
    overlap: float = 0.5,
    detrend: str = "linear",
    fit_band: tuple[float, float] = FIT_BAND,
    iri_wavelengths: tuple[float, float] = IRI_WAVELENGTHS,
    channel: str = "",
) -> SpectrumResult:
    """Welch PSD of elevation and slope of one profile channel, ISO 8608 fit, IRI band.

    Parameters
    ----------
    elevation : array_like
        Elevations at constant spacing; NaN marks a dropout (the longest stretch
        without dropouts is analysed and a note says so). [m]
    spacing : float
        Sample interval. [m]
    segment_length : float, optional
        Welch segment length [m]; default the shorter of 200 m and half the
        analysed length.  Rounded to a whole number of samples.
    overlap : float
        Segment overlap as a fraction of a segment, 0 <= overlap < 1. [-]
    detrend : {"linear", "constant"}
        What is removed from each segment before windowing.
    fit_band : (float, float)
        ISO 8608 fit band. [cycles/m]  Bins below ``3 / segment_length`` are
        left out of the fit (the Hann window's main lobe is 2 bins wide each side
        and the detrending removes most of the first bins' content).
    iri_wavelengths : (float, float)
        Shortest and longest wavelength of the IRI band. [m]
    channel : str
        Name carried into the result.

    Returns
    -------
    SpectrumResult
        See the module docstring for the method and its sources.
    """
    from scipy.signal import welch

    y = np.asarray(elevation, dtype=float)
    if y.ndim != 1:
        raise InputError(f"elevation: expected a 1-D channel, got shape {y.shape}")
    dx = float(spacing)
    if not (np.isfinite(dx) and dx > 0):
        raise InputError(f"spacing={spacing!r}: expected a sample interval > 0 m")
    if not (0.0 <= overlap < 1.0):
        raise InputError(f"overlap={overlap!r}: expected a fraction 0 <= overlap < 1")
    if detrend not in ("linear", "constant"):
        raise InputError(f"detrend={detrend!r}: expected 'linear' or 'constant'")
    lo_wl, hi_wl = (float(v) for v in iri_wavelengths)
    if not (0 < lo_wl < hi_wl):
        raise InputError(f"iri_wavelengths={iri_wavelengths!r}: expected 0 < shortest < "
                         "longest [m]")
    notes: list[str] = []
    start, stop = longest_valid_run(y)
    if stop - start < len(y):
        notes.append(f"dropouts: analysed the longest stretch without dropouts, samples "
                     f"{start}-{stop - 1} ({(stop - start - 1) * dx:.1f} m of "
                     f"{max(len(y) - 1, 0) * dx:.1f} m)")
    y = y[start:stop]
    n_used = len(y)
    if n_used < 2 * MIN_SEGMENT_SAMPLES:
        raise InputError(f"elevation{' ' + channel if channel else ''}: {n_used} valid "
                         f"consecutive samples; expected at least {2 * MIN_SEGMENT_SAMPLES}")
    if segment_length is None:
        nper = min(int(round(DEFAULT_SEGMENT_LENGTH / dx)), n_used // 2)
    else:
        if not (np.isfinite(segment_length) and segment_length > 0):
            raise InputError(f"segment_length={segment_length!r}: expected a length > 0 m")
        nper = int(round(segment_length / dx))
        if nper > n_used - 1:
            raise InputError(f"segment_length={segment_length!r} m: longer than the analysed "
                             f"profile ({(n_used - 1) * dx:.3g} m)")
    if nper < MIN_SEGMENT_SAMPLES:
        raise InputError(f"segment_length: {nper} samples; expected at least "
                         f"{MIN_SEGMENT_SAMPLES}")
    noverlap = int(round(overlap * nper))
    if noverlap >= nper:
        noverlap = nper - 1
    opts = dict(fs=1.0 / dx, window="hann", nperseg=nper, noverlap=noverlap,
                detrend=detrend, return_onesided=True, scaling="density", average="mean")
    n, gd = welch(y, **opts)  # type: ignore[arg-type]
    slope = np.diff(y) / dx
    ns, gs = welch(slope, **opts)  # type: ignore[arg-type]
    n_segments = 1 + (n_used - nper) // (nper - noverlap)
    seg_m = nper * dx
    lo = max(float(fit_band[0]), 3.0 / seg_m)
    hi = min(float(fit_band[1]), 0.5 / dx)
    if lo > fit_band[0]:
        notes.append(f"fit from {lo:.3g} cycles/m (3 bins of a {seg_m:.4g} m segment), not "
                     f"{fit_band[0]:g}")
    if hi < fit_band[1]:
        notes.append(f"fit up to the Nyquist wavenumber {hi:.3g} cycles/m, not {fit_band[1]:g}")
    gd0, w, n_bands, fitted = fit_iso8608(n, gd, (lo, hi))
    rms_e = band_rms(n, gd, 1.0 / hi_wl, 1.0 / lo_wl)
    rms_s = band_rms(ns, gs, 1.0 / hi_wl, 1.0 / lo_wl)
    # the IRI filter sees the slope over the E1926 250 mm base (k samples), whose gain
    # relative to the point-to-point slope analysed here is sinc(n k dx) / sinc(n dx)
    from ..standards.e1926 import base_samples

    k = base_samples(dx)
    base = np.sinc(ns * k * dx) / np.sinc(ns * dx)
    w_iri = golden_car_slope_gain(ns) * base
    sigma_iri = float(np.sqrt(np.sum(w_iri**2 * gs) * (ns[1] - ns[0])))
    if 1.0 / lo_wl > 0.5 / dx:
        notes.append(f"IRI band: the sample interval {dx:g} m resolves wavelengths down to "
                     f"{2 * dx:g} m only")
    return SpectrumResult(
        wavenumber=n, psd_elevation=gd, psd_slope=gs, gd0=gd0, waviness=w,
        iso_class=iso_class_of(gd0), fit_band=fitted, n_fit_bands=n_bands,
        rms_elevation_iri_band=rms_e, rms_slope_iri_band=rms_s,
        iri_weighted_slope_rms=sigma_iri, iri_spectral=1000.0 * np.sqrt(2.0 / np.pi) * sigma_iri,
        iri_wavelengths=(lo_wl, hi_wl), spacing=dx, segment_length=seg_m,
        n_segments=n_segments, overlap=noverlap / nper, window="hann", detrend=detrend,
        n_samples_used=n_used, channel=channel, notes=notes,
    )


__all__ = ["FIT_BAND", "IRI_WAVELENGTHS", "SPECTRUM_UNITS", "SpectrumResult", "band_rms",
           "fit_iso8608", "golden_car_slope_gain", "iso_class_of", "longest_valid_run",
           "octave_band_means", "profile_psd"]
