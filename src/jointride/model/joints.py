"""The joint model end to end: IRI three ways, jerk and PSI of a jointed pavement.

:func:`evaluate_joint` takes a :class:`~jointride.model.geometry.JointGeometry` and
returns a :class:`JointResult` with

``iri_gaussian``
    Liu & Wang Eq. 12 as printed (Gaussian assumption, no moving average);
``iri_exact``
    the exact periodic steady state of the same model (Eq. 11 evaluated on the
    synthesized waveform), no moving average;
``iri_exact_ma``
    the same with the 250 mm moving average of ASTM E1926;
``iri_e1926``
    ASTM E1926 simulated in the time domain on the sampled profile, averaged in
    steady state (after a lead-in) over whole periods;
``sigma_j`` and ``psi``
    Eq. 9 and Eq. 10.

IRI uses the Golden Car at 80 km/h (ASTM E1926) unless another IRI vehicle or
speed is asked for; jerk and PSI use ``vehicle`` at ``speed``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..standards import e1926
from ..units import MM_PER_M
from . import indices
from .geometry import JointGeometry, sample_profile
from .spectra import (
    DENSE_LIMIT,
    PiecewiseLinear,
    coefficient_blocks,
    piecewise_linear_coefficients,
)
from .vehicle import QuarterCar, get_vehicle, relative_response, sprung_response

#: Inputs in m that a record gives in mm (``fault_m`` -> ``fault_mm``).
_MM_INPUTS = ("joint_width_m", "fault_m", "contact_length_m", "tire_radius_m")

#: Highest spatial frequency kept in the harmonic sums (5 mm wavelength). [cycles/m]
MAX_FREQUENCY = 200.0
#: Target sample interval of the time-domain check: continuous profiles / with jumps. [m]
TIME_DOMAIN_SPACING = 0.005
TIME_DOMAIN_SPACING_JUMPS = 0.0005
#: Lead-in simulated before averaging, so the E1926 start-up transient has died out. [m]
LEAD_IN = 300.0
#: Minimum averaging length in steady state (rounded up to whole periods). [m]
AVERAGE_LENGTH = 100.0


def n_harmonics(period: float, max_frequency: float = MAX_FREQUENCY) -> int:
    """Harmonics needed to reach ``max_frequency``: ceil(P f_max). [-]

    Parameters
    ----------
    period : float
        Period of the profile. [m]
    max_frequency : float
        Highest spatial frequency kept. [cycles/m]

    Returns
    -------
    int
        Number of harmonics (>= 1). [-]
    """
    if not np.isfinite(max_frequency) or max_frequency <= 0:
        raise InputError(f"max_frequency={max_frequency!r}: expected a value > 0 cycles/m")
    return max(1, int(np.ceil(period * max_frequency)))


def _samples_per_period(period: float, spacing: float) -> int:
    """Samples per period near ``period / spacing`` whose base ``k dx`` is closest to 250 mm.

    E1926 smooths over ``k = round(0.25 / dx)`` samples, so with ``dx = P / n`` the
    base is ``k P / n``; among ``n`` within 20 % of ``P / spacing`` the one making it
    closest to 0.25 m is taken (ties: the finer), so the simulation smooths as the
    standard's nominal 250 mm does.
    """
    centre = max(1, int(round(period / spacing)))
    candidates = np.arange(max(1, int(centre * 0.8)), int(centre * 1.2) + 2)
    base = np.array([e1926.base_samples(period / n) * period / n for n in candidates])
    err = np.abs(base - e1926.BASE_LENGTH)
    best = candidates[err <= err.min() * (1 + 1e-9)]
    return int(best.max())


def steady_state_iri(
    profile: PiecewiseLinear,
    spacing: float | None = None,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    lead_in: float = LEAD_IN,
    average_length: float = AVERAGE_LENGTH,
) -> float:
    """ASTM E1926 IRI of a periodic profile in steady state, by time-domain simulation. [m/km]

    The profile is sampled at ``P / round(P / spacing)`` (so a period holds a
    whole number of samples; by default ``spacing`` is 5 mm, or 1 mm for a
    profile with jumps such as Eq. 13, which sampling can only approximate),
    simulated over ``lead_in`` plus whole periods
    covering ``average_length`` and IRI is the mean ``|z1 - z3|`` over those
    whole periods only (ASTM E1926 clauses 8.2-8.5; the start-up transient
    of clause 8.4 is excluded).

    Parameters
    ----------
    profile : PiecewiseLinear
        One period of the profile. [m]
    spacing : float, optional
        Sample interval (default 5 mm, 1 mm with jumps). [m]
    vehicle : str or QuarterCar
        IRI vehicle (the Golden Car for the standard).
    speed : float
        Speed (80 km/h for the standard). [m/s]
    lead_in : float
        Distance simulated before averaging. [m]
    average_length : float
        At least this distance of whole periods is averaged. [m]

    Returns
    -------
    float
        IRI. [m/km]
    """
    from ..standards.e1926 import abs_rate_block_sums

    per = profile.period
    if spacing is None:
        jumps = np.any(profile.z_right[:-1] != profile.z_left[1:]) or (
            profile.z_right[-1] != profile.z_left[0])
        spacing = TIME_DOMAIN_SPACING_JUMPS if jumps else TIME_DOMAIN_SPACING
    n_per = _samples_per_period(per, spacing)
    dx = per / n_per
    n_lead = int(np.ceil(lead_in / per))
    n_avg = int(np.ceil(average_length / per))
    k = e1926.base_samples(dx)
    # k samples past the last whole period, so its last 250 mm slopes are formed too
    y = sample_profile(profile, dx, n_lead + n_avg + 1)[: (n_lead + n_avg) * n_per + k]
    st, pr = e1926.transition_matrices(dx, vehicle, speed)
    z0 = e1926.initial_state(y, dx, vehicle)
    # One pass, summed per period; the averaged periods are the last n_avg of them.
    per_period = abs_rate_block_sums(y, dx, st, pr, z0, n_per)
    return float(1000.0 * per_period[n_lead:].sum() / (n_avg * n_per))


#: Highest harmonic kept in the suspension-rate waveform of long sequences: past
#: 25 cycles/m the rate of a joint sequence (ramps over the contact length, then the
#: vehicle and the 250 mm average) holds about 2e-12 of its energy
#: (``tests/profiles/test_survey.py``). [cycles/m]
RATE_MAX_FREQUENCY = 25.0
#: Values per block in element-wise passes over long arrays (bounds temporaries). [-]
_CHUNK = 1 << 16


def _jerk_sum(c: np.ndarray, n0: int, period: float, speed: float,
              vehicle: QuarterCar) -> float:
    """Eq. 9 summed over harmonics n0 + 1 .. n0 + len(c), without the 1/2. [m^2/s^6]

    The terms of :func:`jointride.model.indices.jerk_intensity`.
    """
    omega = (2.0 * np.pi * speed / period) * np.arange(n0 + 1, n0 + len(c) + 1)  # [rad/s]
    hs = sprung_response(vehicle, omega)
    return float(np.sum(np.abs(c) ** 2 * omega**6 * np.abs(hs) ** 2))


def _rate_block(c: np.ndarray, n0: int, period: float, speed: float,
                vehicle: QuarterCar) -> np.ndarray:
    """E1926 suspension-rate coefficients with the 250 mm average, harmonics n0 + 1 ... [m/m]

    ``r_n = i k_n (H_s - H_u)(k_n v) M(k_n) c_n`` as
    :func:`jointride.model.indices.relative_slope_coefficients` (Eqs. 5-6, ASTM E1926
    clause 8.2).
    """
    k = (2.0 * np.pi / period) * np.arange(n0 + 1, n0 + len(c) + 1)  # [rad/m]
    return 1j * k * relative_response(vehicle, k * speed) * indices.moving_average_gain(k) * c


def mean_abs_periodic(spectrum: np.ndarray, period: float,
                      n_points: int) -> tuple[float, np.ndarray]:
    """Mean of |w| over one period of a band-limited periodic w, from its real-FFT spectrum.

    Parameters
    ----------
    spectrum : ndarray of complex, shape (n_points // 2 + 1,)
        ``numpy.fft.rfft`` of ``w`` on ``n_points`` equal steps; no mean term
        (``spectrum[0] == 0``) and nothing at the Nyquist term.  Overwritten
        (by the antiderivative's spectrum), to save a copy.
    period : float
        Period P. [m]
    n_points : int
        Samples per period. [-]

    Returns
    -------
    mean_abs : float
        ``(1/P) integral_0^P |w| du``. [unit of w]
    wave : ndarray
        ``w`` at ``u = j P / n_points``. [unit of w]

    Notes
    -----
    Between successive zeros ``z_k`` of ``w`` the integral of ``|w|`` is
    ``|W(z_(k+1)) - W(z_k)|`` with ``W`` the antiderivative, itself band-limited
    (coefficients ``r_n / (i k_n)``).  Each zero is located in its sample
    interval by the cubic Hermite interpolant of ``W`` (values ``W``, slopes
    ``w`` at both ends) and ``W`` is taken there; because ``W' = w = 0`` at a
    zero, an error ``d`` in its position costs only ``O(d^2)``, and the
    interpolant's error is ``O(h^4)`` in the step ``h``, against ``O(h^2)`` for
    a rectangle rule on the kinks of ``|w|`` (``tests/profiles/test_survey.py``: 5e-7 at
    43 samples per wavelength).  A joint sequence's rate has most of its energy
    below 2 cycles/m, so 50 samples per metre give ~1e-9 relative.
    """
    from scipy import fft as sfft

    from .spectra import _fft_workers

    workers = _fft_workers()
    wave = sfft.irfft(spectrum, n=n_points, workers=workers)
    # W: the antiderivative's coefficients, in place (the spectrum is not used again)
    for lo in range(1, len(spectrum), _CHUNK):
        hi = min(len(spectrum), lo + _CHUNK)
        spectrum[lo:hi] /= (2j * np.pi / period) * np.arange(lo, hi)
    big_w = sfft.irfft(spectrum, n=n_points, workers=workers)
    h = period / n_points
    nxt = np.roll(np.signbit(wave), -1)
    i = np.flatnonzero(np.signbit(wave) != nxt)
    if len(i) == 0:
        return float(abs(np.mean(wave))), wave
    j = (i + 1) % n_points
    w0, w1, a0, a1 = wave[i], wave[j], big_w[i], big_w[j]
    del big_w
    # Hermite cubic W(t), t in [0, 1]; its derivative, the quadratic A t^2 + B t + C, is w
    qa = 6.0 * (a0 - a1) / h + 3.0 * w0 + 3.0 * w1
    qb = 6.0 * (a1 - a0) / h - 4.0 * w0 - 2.0 * w1
    qc = w0
    disc = np.sqrt(np.maximum(qb * qb - 4.0 * qa * qc, 0.0))
    q = -0.5 * (qb + np.copysign(disc, qb))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where((qc / q >= 0.0) & (qc / q <= 1.0), qc / q, q / qa)
    lin = w0 / (w0 - w1)  # the chord's zero, where the quadratic gives none in [0, 1]
    t = np.where(np.isfinite(t) & (t >= 0.0) & (t <= 1.0), t, lin)
    t2, t3 = t * t, t * t * t
    wz = ((2 * t3 - 3 * t2 + 1) * a0 + (t3 - 2 * t2 + t) * h * w0
          + (3 * t2 - 2 * t3) * a1 + (t3 - t2) * h * w1)
    total = float(np.sum(np.abs(np.diff(wz))) + abs(wz[0] - wz[-1]))
    return total / period, wave


def sequence_indices(
    sequence: PiecewiseLinear,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    max_frequency: float = MAX_FREQUENCY,
    rate_max_frequency: float = RATE_MAX_FREQUENCY,
) -> tuple[float, float, np.ndarray]:
    """Exact periodic IRI and sigma_J of a long periodic profile, O(N log N) time, O(N) memory.

    Parameters
    ----------
    sequence : PiecewiseLinear
        One period, e.g. the joints alone
        (:func:`jointride.model.geometry.fault_sequence_profile`). [m]
    vehicle, speed
        For the jerk [m/s]; IRI is the Golden Car at 80 km/h (ASTM E1926).
    max_frequency : float
        Highest harmonic kept for the jerk. [cycles/m]
    rate_max_frequency : float
        Highest harmonic kept in the suspension rate (IRI). [cycles/m]

    Returns
    -------
    iri : float
        Exact periodic IRI with the 250 mm moving average (``iri_exact_ma`` of
        :func:`jointride.model.joints.evaluate_profile`). [m/km]
    sigma_j : float
        Eq. 9. [m/s^3]
    wave : ndarray
        The suspension rate with the moving average over one period, from
        the harmonics up to ``rate_max_frequency``, on
        ``next_fast_len(2 N_rate + 2)`` equal steps. [m/m]

    Notes
    -----
    The same harmonics as :func:`jointride.model.joints.evaluate_profile`
    (Liu & Wang Eqs. 3-4, exact; for long sequences by blocks of
    :func:`jointride.model.spectra.coefficient_blocks`, so the whole spectrum is never
    held); Eq. 9 summed block by block; the mean of |rate| (Eq. 11) by
    :func:`mean_abs_periodic` on two samples per shortest wavelength kept
    instead of a rectangle rule on sixteen per harmonic kept.  Memory: the rate
    spectrum and two waveforms of ``2 N_rate`` values (50 per metre).
    """
    from scipy import fft as sfft

    veh = get_vehicle(vehicle)
    if not np.isfinite(speed) or speed <= 0:
        raise InputError(f"speed={speed!r}: expected a speed > 0 m/s")
    per = sequence.period
    n_h = n_harmonics(per, max_frequency)
    n_rate = min(n_h, n_harmonics(per, min(max_frequency, rate_max_frequency)))
    n_points = sfft.next_fast_len(2 * n_rate + 2, real=True)
    spec = np.zeros(n_points // 2 + 1, dtype=complex)
    total = 0.0
    if len(sequence.z_left) * n_h <= DENSE_LIMIT:  # today's dense path, for short sequences
        blocks: Any = [(0, piecewise_linear_coefficients(sequence, n_h, method="dense"))]
    else:
        blocks = coefficient_blocks(sequence, n_h)
    for n0, c in blocks:
        total += _jerk_sum(c, n0, per, float(speed), veh)
        if n0 < n_rate:
            c = c[: n_rate - n0]
            spec[n0 + 1 : n0 + 1 + len(c)] = (
                _rate_block(c, n0, per, e1926.IRI_SPEED, e1926.GOLDEN_CAR) * (n_points / 2.0))
    mean_abs, wave = mean_abs_periodic(spec, per, n_points)
    return 1000.0 * mean_abs, float(np.sqrt(0.5 * total)), wave


@dataclass
class JointResult:
    """IRI, jerk and PSI of one jointed-pavement case. Units in field names' docs.

    Attributes
    ----------
    iri_gaussian, iri_exact, iri_exact_ma, iri_e1926 : float
        See module docstring. [m/km]
    sigma_j : float
        Jerk intensity (Eq. 9). [m/s^3]
    sigma_j0 : float
        Threshold used in Eq. 10. [m/s^3]
    psi : float
        Eq. 10, clamped to [0, 5]. [-]
    inputs : dict
        Geometry [m], speeds [m/s] and vehicle names.
    """

    iri_gaussian: float
    iri_exact: float
    iri_exact_ma: float
    iri_e1926: float | None
    sigma_j: float
    sigma_j0: float
    psi: float
    inputs: dict[str, Any] = field(default_factory=dict)

    @property
    def gaussian_bias(self) -> float:
        """Relative bias of Eq. 12 against the exact periodic IRI, iri_gaussian/iri_exact - 1."""
        return self.iri_gaussian / self.iri_exact - 1.0 if self.iri_exact > 0 else float("nan")

    def to_dict(self) -> dict[str, Any]:
        """The record, keys ``<quantity>_<unit>`` (docs/nomenclature.md): SI, mm for the
        joint's small lengths (fault, joint width, contact length, tire radius)."""
        out: dict[str, Any] = {}
        for key, value in self.inputs.items():
            if key in _MM_INPUTS:
                out[key[:-2] + "_mm"] = MM_PER_M * value
            else:
                out[key] = value
        out.update(
            iri_gaussian_m_per_km=self.iri_gaussian,
            iri_exact_m_per_km=self.iri_exact,
            iri_exact_ma_m_per_km=self.iri_exact_ma,
            iri_e1926_m_per_km=self.iri_e1926,
            sigma_j_m_per_s3=self.sigma_j,
            sigma_j0_m_per_s3=self.sigma_j0,
            psi=self.psi,
            gaussian_bias_fraction=self.gaussian_bias,
        )
        return out


def evaluate_profile(
    profile: PiecewiseLinear,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    iri_vehicle: str | QuarterCar = "golden-car",
    iri_speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
    time_domain: bool = True,
    max_frequency: float = MAX_FREQUENCY,
) -> JointResult:
    """All indices of one periodic profile (see :func:`evaluate_joint`).

    Parameters
    ----------
    profile : PiecewiseLinear
        One period of the profile. [m]
    vehicle, speed
        Vehicle for jerk and PSI, and its speed. [m/s]
    iri_vehicle, iri_speed
        IRI vehicle and speed (default the standard: Golden Car, 80 km/h). [m/s]
    sigma_j0 : float, optional
        Threshold of Eq. 10. [m/s^3]
    beta : float
        Slope of Eq. 10. [-]
    time_domain : bool
        Also simulate E1926 in the time domain (``iri_e1926``).
    max_frequency : float
        Highest spatial frequency kept. [cycles/m]

    Returns
    -------
    JointResult
        IRI three ways [m/km], sigma_J [m/s^3], PSI [-].
    """
    veh = get_vehicle(vehicle)
    iveh = get_vehicle(iri_vehicle)
    for name, value in (("speed", speed), ("iri_speed", iri_speed)):
        if not np.isfinite(value) or value <= 0:
            raise InputError(f"{name}={value!r}: expected a speed > 0 m/s")
    per = profile.period
    c = piecewise_linear_coefficients(profile, n_harmonics(per, max_frequency))
    s0 = indices.SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    sj = indices.jerk_intensity(c, per, speed, veh)
    return JointResult(
        iri_gaussian=indices.iri_gaussian(c, per, iri_speed, iveh),
        iri_exact=indices.iri_exact(c, per, iri_speed, iveh),
        iri_exact_ma=indices.iri_exact(c, per, iri_speed, iveh, moving_average=True),
        iri_e1926=steady_state_iri(profile, vehicle=iveh, speed=iri_speed) if time_domain else None,
        sigma_j=sj,
        sigma_j0=s0,
        psi=float(indices.psi(sj, s0, beta)),
        inputs={
            "period_m": per,
            "vehicle": veh.name,
            "speed_m_per_s": float(speed),
            "iri_vehicle": iveh.name,
            "iri_speed_m_per_s": float(iri_speed),
            "iri_standard": iveh == e1926.GOLDEN_CAR and abs(iri_speed - e1926.IRI_SPEED) < 1e-9,
            "beta": beta,
        },
    )


def evaluate_joint(
    geometry: JointGeometry,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    iri_vehicle: str | QuarterCar = "golden-car",
    iri_speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
    time_domain: bool = True,
    max_frequency: float = MAX_FREQUENCY,
    tire_pressure: float | None = None,
    wheel_load: float | None = None,
    tire_width: float | None = None,
) -> JointResult:
    """IRI (three ways), sigma_J and PSI of a periodically jointed pavement.

    Parameters
    ----------
    geometry : JointGeometry
        Slab length, joint width, fault [m], contact length [m], pattern.
    vehicle : str or QuarterCar
        Vehicle for jerk and PSI (default Golden Car).
    speed : float
        Speed for jerk and PSI. [m/s]
    iri_vehicle, iri_speed
        IRI vehicle and speed; the defaults are the standard (Golden Car,
        80 km/h, ASTM E1926 clause 3.1.4).
    sigma_j0 : float, optional
        Threshold jerk [m/s^3]; default :data:`jointride.model.indices.SIGMA_J0`.
    beta : float
        Eq. 10 slope.
    time_domain : bool
        Also run the E1926 time-domain simulation (``iri_e1926``).
    max_frequency : float
        Highest spatial frequency of the Fourier series. [cycles/m]
    tire_pressure : float, optional
        Inflation pressure [Pa]: when any of the tire inputs is given, the contact
        length is ``W / (p b)`` (:func:`jointride.model.tire.contact_length`, defaults
        4 kN and 0.16 m) instead of ``geometry.contact_length``.
    wheel_load : float, optional
        Wheel load W. [N]
    tire_width : float, optional
        Tread contact width b. [m]

    Returns
    -------
    JointResult
        IRI three ways [m/km], sigma_J [m/s^3], PSI [-] and the inputs.

    Examples
    --------
    The worked example of docs/model.md (4.5 m slabs, 10 mm joints, 3 mm staircase):

    >>> from jointride.model.geometry import JointGeometry
    >>> r = evaluate_joint(JointGeometry(4.5, 0.010, 0.003), time_domain=False)
    >>> round(r.iri_exact_ma, 3), round(r.sigma_j, 2), round(r.psi, 2)
    (1.453, 19.17, 3.03)

    With the contact length of a 220 kPa tire (4 kN, 0.16 m: 114 mm):

    >>> r = evaluate_joint(JointGeometry(4.5, 0.010, 0.003), tire_pressure=220e3,
    ...                    time_domain=False)
    >>> round(r.inputs["contact_length_m"], 4)
    0.1136
    """
    if any(v is not None for v in (tire_pressure, wheel_load, tire_width)):
        import dataclasses

        from .tire import tire_inputs

        wc = tire_inputs(tire_pressure, wheel_load, tire_width).contact_length
        geometry = dataclasses.replace(geometry, contact_length=wc)
    result = evaluate_profile(geometry.profile(), vehicle=vehicle, speed=speed,
                              iri_vehicle=iri_vehicle, iri_speed=iri_speed, sigma_j0=sigma_j0,
                              beta=beta, time_domain=time_domain, max_frequency=max_frequency)
    geo = {f"{k}_m" if k != "pattern" else k: v for k, v in geometry.to_dict().items()}
    result.inputs = {**geo, **result.inputs}
    return result
def steady_state_samples(period: float, spacing: float | None = None) -> int:
    """Samples the time-domain E1926 simulation of a periodic profile allocates. [-]

    As :func:`jointride.model.joints.steady_state_iri` samples it: whole periods
    covering the lead-in and the averaging length, at ``period / round(period /
    spacing)``, plus one 250 mm base; by default at the finer interval used for
    profiles with jumps, and the most samples per period it may take (an upper bound).

    Parameters
    ----------
    period : float
        Period of the profile (slab length plus joint width; for a sequence of M
        joints M times that). [m]
    spacing : float, optional
        Sample interval [default: ``TIME_DOMAIN_SPACING_JUMPS``, 0.5 mm]. [m]

    Returns
    -------
    int
        The count. [-]

    Examples
    --------
    >>> steady_state_samples(4.51)  # 89 periods of at most 10,826 samples, a 250 mm base
    974940
    """
    h = TIME_DOMAIN_SPACING_JUMPS if spacing is None else spacing
    # the simulation takes n within 20 % of period / h (joints._samples_per_period, so that
    # its 250 mm base is whole): the top of that range bounds it without the search
    n_per = int(max(1, round(period / h)) * 1.2) + 2
    n_periods = math.ceil(LEAD_IN / period) + math.ceil(AVERAGE_LENGTH / period)
    return n_periods * n_per + max(1, round(0.25 / (period / n_per)))


