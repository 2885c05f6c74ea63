"""Closing the loop on a measured profile: what its faults explain, what smoothing them buys.

For one wheel-path profile and its :class:`~jointride.profiles.faults.FaultSurvey`:

1. measured: IRI (ASTM E1926) and sigma_J / PSI from the jerk through the
   tire (:func:`jointride.profiles.jerk.jerk_psi`);
2. explained by the faults (the joints alone on a flat road):
   * exact: the measured sequence of faults at the measured positions as a
     staircase profile enveloped over the contact length (Eq. 14), period the
     surveyed joint span; exact periodic IRI with the 250 mm moving average and
     sigma_J (Eq. 9);
   * rule: Eqs. 15-16 with the per-joint terms of
     :func:`jointride.model.random_faults.random_faults`;
3. after smoothing the joints (grinding or sealing them level):
   * Eq. 17 and Eq. 18 through sigma_J (:func:`jointride.model.smoothing.smoothing`),
     with the exact "explained" values as the joints' share;
   * the exact counterpart of Eq. 17 for a Gaussian rest of the road: the base
     IRI that, combined with the joints' waveform (folded normal,
     :func:`jointride.model.smoothing.base_iri_under_joints`), gives the measured IRI;
   * direct: the measured steps taken out of the profile itself (each leave
     slab raised by its fault) and IRI and jerk recomputed -- an independent
     estimate to set beside Eqs. 17-18.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..checks import as_elevation, check_spacing
from ..errors import InputError
from ..model import indices
from ..model.geometry import MAX_FAULT, fault_sequence_profile
from ..model.joints import sequence_indices
from ..model.random_faults import fault_rule
from ..model.smoothing import base_iri_under_joints, smoothing
from ..model.spectra import PiecewiseLinear
from ..model.tire import DEFAULT_CONTACT_LENGTH
from ..model.vehicle import QuarterCar
from ..standards import e1926
from .faults import FaultSurvey

#: Highest spatial frequency in the spectrum of a measured joint sequence. [cycles/m]
SEQUENCE_MAX_FREQUENCY = 50.0
#: Values per block in element-wise passes over long arrays (bounds temporaries). [-]
_CHUNK = 1 << 16


@dataclass
class FaultExplanation:
    """Measured, explained and after-smoothing indices of one profile channel.

    IRI in m/km, sigma_J in m/s^3, faults in m, PSI on the 0-5 scale.

    Parameters
    ----------
    channel : str
        Channel name.
    n_joints : int
        Joints with a measured fault. [-]
    mean_abs_fault, rms_fault : float
        Mean absolute and RMS measured fault (clipped to the model's maximum). [m]
    iri_measured, sigma_j_measured, psi_measured : float
        IRI [m/km] (ASTM E1926), RMS jerk [m/s^3] and PSI [0-5] of the profile as measured.
    iri_joints, sigma_j_joints : float
        IRI [m/km] and RMS jerk [m/s^3] of the measured joints alone (joint model,
        :func:`joints_alone`).
    iri_joints_rule, sigma_j_joints_rule : float
        The same from the random-fault rule
        (:func:`jointride.model.random_faults.fault_rule`). [m/km], [m/s^3]
    iri_smoothed, sigma_j_smoothed, psi_smoothed : float
        Estimates after the faults are smoothed (Liu & Wang Eqs. 17-18,
        :func:`jointride.model.smoothing.smoothing`); NaN where undefined. [m/km], [m/s^3], [0-5]
    iri_smoothed_folded : float
        Base IRI under the joints by folding the joints' rate waveform
        (:func:`jointride.model.smoothing.base_iri_under_joints`). [m/km]
    iri_smoothed_direct, sigma_j_smoothed_direct, psi_smoothed_direct : float
        Indices of the profile with the measured steps taken out
        (:func:`remove_steps`). [m/km], [m/s^3], [0-5]
    contact_length : float
        Tire contact length used. [m]
    note : str
        Why estimates are NaN, if they are.
    """

    channel: str
    n_joints: int
    mean_abs_fault: float
    rms_fault: float
    iri_measured: float
    sigma_j_measured: float
    psi_measured: float
    iri_joints: float
    sigma_j_joints: float
    iri_joints_rule: float
    sigma_j_joints_rule: float
    iri_smoothed: float
    iri_smoothed_folded: float
    sigma_j_smoothed: float
    psi_smoothed: float
    iri_smoothed_direct: float
    sigma_j_smoothed_direct: float
    psi_smoothed_direct: float
    contact_length: float
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary; every number's unit is in its key (NaN as None); faults in mm.

        Returns
        -------
        dict
            JSON-ready dictionary; every number's unit is in its key.
        """
        out: dict[str, Any] = {}
        for key, value in asdict(self).items():
            if key.startswith("iri"):
                key += "_m_per_km"
            elif key.startswith("sigma_j"):
                key += "_m_per_s3"
            elif key in ("mean_abs_fault", "rms_fault", "contact_length"):
                key += "_mm"  # small lengths in mm (in with --units us)
                value = 1000.0 * value
            if isinstance(value, float) and not np.isfinite(value):
                value = None
            out[key] = value
        return out


def remove_steps(elevation: ArrayLike, spacing: float, joints: ArrayLike,
                 faults: ArrayLike) -> np.ndarray:
    """The profile with each measured step taken out: after joint i add its fault. [m]

    ``faults`` are approach minus leave (AASHTO R 36), so adding ``f_i`` to
    every sample past joint ``i`` (``x > x_i``) levels the leave slab with the
    approach slab; NaN faults are left alone.  One cumulative sum: O(n + M).

    Parameters
    ----------
    elevation : array_like, 1-D
        Profile. [m]
    spacing : float
        Sample interval; sample ``i`` is at ``x = i dx``. [m]
    joints : array_like
        Joint positions. [m]
    faults : array_like
        Fault of each joint, approach minus leave; NaN = not measured. [m]

    Returns
    -------
    ndarray
        A new profile with the steps removed. [m]

    Examples
    --------
    >>> import numpy as np
    >>> remove_steps(np.zeros(6), 1.0, [2.5], [0.003]).tolist()
    [0.0, 0.0, 0.0, 0.003, 0.003, 0.003]
    """
    y = np.array(elevation, dtype=float)
    xj = np.asarray(joints, float)
    f = np.asarray(faults, float)
    if xj.shape != f.shape:
        raise InputError(f"faults: expected {len(xj)} values, one per joint")
    f = np.where(np.isfinite(f), f, 0.0)
    dx = float(spacing)
    # first sample strictly past each joint, i * dx > x_j (the same float products as
    # np.arange(n) * dx > x_j, without that array)
    first = np.floor(xj / dx) + 1.0
    first = np.where((first - 1.0) * dx > xj, first - 1.0, first)
    first = np.where(first * dx <= xj, first + 1.0, first)
    index = np.clip(first, 0, len(y)).astype(np.int64)
    step = np.zeros(len(y) + 1)
    np.add.at(step, index, f)
    np.cumsum(step, out=step)
    y += step[:-1]
    return y


def joints_alone(
    sequence: PiecewiseLinear,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    max_frequency: float = SEQUENCE_MAX_FREQUENCY,
) -> tuple[float, float, np.ndarray]:
    """Exact periodic IRI [m/km], sigma_J [m/s^3] and rate waveform [m/m] of a joint sequence.

    :func:`jointride.model.joints.sequence_indices` with the harmonics up to
    :data:`SEQUENCE_MAX_FREQUENCY`: O(N log N) time, O(N) memory.

    Parameters
    ----------
    sequence : PiecewiseLinear
        One period of the joint profile. [m]
    vehicle : str or QuarterCar
        Vehicle; default the Golden Car.
    speed : float
        Travel speed; default 80 km/h. [m/s]
    max_frequency : float
        Highest spatial frequency kept. [cycles/m]

    Returns
    -------
    iri : float
        Periodic IRI. [m/km]
    sigma_j : float
        RMS sprung-mass jerk. [m/s^3]
    rate : ndarray
        Suspension-rate waveform over the period. [m/m]
    """
    return sequence_indices(sequence, vehicle=vehicle, speed=speed, max_frequency=max_frequency)


def explain_faults(
    elevation: ArrayLike,
    spacing: float,
    survey: FaultSurvey,
    *,
    channel: str = "",
    contact_length: float = DEFAULT_CONTACT_LENGTH,
    joint_width: float = 0.01,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    iri_measured: float | None = None,
) -> FaultExplanation:
    """IRI and PSI that a profile's measured faults explain, and after smoothing them.

    Parameters
    ----------
    elevation : array_like
        One wheel path, finite values (fill dropouts first). [m]
    spacing : float
        Sample interval. [m]
    survey : FaultSurvey
        From :func:`jointride.profiles.faults.fault_survey` on the same elevations.
    channel : str
        Channel name carried into the result.
    contact_length : float
        Tire contact length for the joint model and the jerk. [m]
    joint_width : float
        Joint opening used by the model (it hardly matters, Eq. 14). [m]
    vehicle, speed
        For jerk and PSI; IRI is the Golden Car at 80 km/h.
    sigma_j0 : float, optional
        Eq. 10 threshold. [m/s^3]
    iri_measured : float, optional
        The profile's E1926 IRI when the caller has it already
        (:func:`jointride.standards.e1926.iri` of ``elevation``, or
        :func:`jointride.profiles.segments.channel_iri`, the same for a profile
        without dropouts); computed here otherwise. [m/km]

    Returns
    -------
    FaultExplanation

    Notes
    -----
    Time O(n log n) and memory a few copies of ``elevation`` whatever its
    length: the joints-alone spectrum over the surveyed span is computed by
    :func:`jointride.model.joints.sequence_indices` (blocked non-uniform FFT, no
    harmonic-by-joint array), the other steps are single passes.
    """
    from .jerk import jerk_psi

    y = as_elevation(elevation)  # 1-D real; a mask's samples become NaN and are refused here
    if not np.all(np.isfinite(y)):
        raise InputError("elevation: has dropouts (NaN); fill them before explaining faults")
    dx = check_spacing(spacing)
    s0 = indices.SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    iri_m = e1926.iri(y, dx) if iri_measured is None else float(iri_measured)
    jm = jerk_psi(y, dx, speed=speed, vehicle=vehicle, sigma_j0=s0,
                  contact_length=contact_length)
    ok = np.isfinite(survey.faults)
    f = np.clip(survey.faults[ok], -MAX_FAULT, MAX_FAULT)
    xj = survey.joints[ok]
    nan = float("nan")
    note = ""
    if len(f) >= 2:
        gaps = np.diff(xj)
        seq = fault_sequence_profile(f, float(np.mean(gaps)) - joint_width, joint_width,
                                     contact_length, positions=xj)
        # 50 cycles/m resolves these spectra to 1e-5 (the ramps span the contact length)
        iri_o, sj_o, wave = joints_alone(seq, vehicle=vehicle, speed=speed,
                                         max_frequency=SEQUENCE_MAX_FREQUENCY)
        iri_folded = base_iri_under_joints(iri_m, wave)
        iri_rule, sj_rule = fault_rule(f, slab_length=float(np.mean(gaps)) - joint_width,
                                       joint_width=joint_width, contact_length=contact_length,
                                       vehicle=vehicle, speed=speed)
    else:
        iri_o = sj_o = iri_rule = sj_rule = iri_folded = nan
        note = "fewer than two measured joints: nothing to explain"
    if np.isfinite(iri_o) and iri_o <= iri_m and sj_o <= jm.sigma_j:
        sm = smoothing(iri_m, iri_o, jm.sigma_j, sj_o, sigma_j0=s0)
        iri_s, sj_s, psi_s = sm.iri_s, sm.sigma_j_s, sm.psi_s
    else:
        iri_s = sj_s = psi_s = nan
        if np.isfinite(iri_o):
            note = ("the modelled joints alone exceed the measured road (Eqs. 17-18 undefined); "
                    "the profile's roughness is not independent of its joints")
    ground = remove_steps(y, dx, survey.joints, survey.faults)
    jd = jerk_psi(ground, dx, speed=speed, vehicle=vehicle, sigma_j0=s0,
                  contact_length=contact_length)
    return FaultExplanation(
        channel=channel,
        n_joints=int(len(f)),
        mean_abs_fault=float(np.mean(np.abs(f))) if len(f) else nan,
        rms_fault=float(np.sqrt(np.mean(f**2))) if len(f) else nan,
        iri_measured=iri_m,
        sigma_j_measured=jm.sigma_j,
        psi_measured=jm.psi,
        iri_joints=iri_o,
        sigma_j_joints=sj_o,
        iri_joints_rule=iri_rule,
        sigma_j_joints_rule=sj_rule,
        iri_smoothed=iri_s,
        iri_smoothed_folded=iri_folded,
        sigma_j_smoothed=sj_s,
        psi_smoothed=psi_s,
        iri_smoothed_direct=e1926.iri(ground, dx),
        sigma_j_smoothed_direct=jd.sigma_j,
        psi_smoothed_direct=jd.psi,
        contact_length=float(contact_length),
        note=note,
    )
