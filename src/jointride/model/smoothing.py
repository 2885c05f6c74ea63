"""Smoothing the joints of a real road: Liu & Wang Eqs. 17-18.

Subscripts as in the paper: m measured with the joints, o the joints alone (on
a flat road), s after smoothing.  :func:`smoothing` is Eq. 17 and the
consistent form of Eq. 18 (through jerk); :func:`eq18_printed` is Eq. 18 as
printed; :func:`base_iri_under_joints` is the exact inverse of the folded-normal
combination of a Gaussian base road with the joints (see
:mod:`jointride.model.baseroad`), the exact counterpart of Eq. 17;
:func:`smoothing_what_if` applies them to a joint geometry from the model.
Units: SI (IRI m/km; jerk m/s^3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..standards import e1926
from . import indices
from .baseroad import folded_normal_mean
from .geometry import JointGeometry
from .joints import evaluate_joint, n_harmonics
from .spectra import piecewise_linear_coefficients
from .vehicle import QuarterCar

#: Values per block in element-wise passes over long waveforms (bounds temporaries). [-]
_CHUNK = 1 << 16

@dataclass
class SmoothingResult:
    """What smoothing (grinding, sealing) the joints of a road would give.

    Subscripts as in the paper: m measured with the joints, o the joints alone
    (on a flat road), s after smoothing.
    """

    iri_m: float
    iri_o: float
    iri_s: float
    sigma_j_m: float
    sigma_j_o: float
    sigma_j_s: float
    psi_m: float
    psi_s: float
    psi_s_printed: float
    sigma_j0: float
    #: IRI after smoothing by the exact (folded-normal) inverse, when the joints' waveform
    #: is known (:func:`jointride.model.smoothing.smoothing_what_if`); NaN otherwise. [m/km]
    iri_s_folded: float = float("nan")

    def to_dict(self) -> dict[str, float]:
        """Descriptive keys (the paper's subscripts m, o, s spelled out). IRI m/km, jerk m/s^3."""
        return {
            "iri_measured_m_per_km": self.iri_m,
            "iri_joints_alone_m_per_km": self.iri_o,
            "iri_smoothed_m_per_km": self.iri_s,
            "iri_smoothed_folded_m_per_km": self.iri_s_folded,
            "iri_reduction_m_per_km": self.iri_m - self.iri_s,
            "sigma_j_measured_m_per_s3": self.sigma_j_m,
            "sigma_j_joints_alone_m_per_s3": self.sigma_j_o,
            "sigma_j_smoothed_m_per_s3": self.sigma_j_s,
            "sigma_j0_m_per_s3": self.sigma_j0,
            "psi_measured": self.psi_m,
            "psi_smoothed": self.psi_s,
            "psi_smoothed_printed_eq18": self.psi_s_printed,
            "psi_gain": self.psi_s - self.psi_m,
        }


def eq18_printed(psi_m: float, psi_o: float) -> float:
    """Liu & Wang Eq. 18 as printed, ``PSI_s = sqrt(PSI_m^2 - PSI_o^2)``. [-]

    Kept for comparison only: whenever it is defined (``psi_o <= psi_m``) it
    gives ``PSI_s <= PSI_m``, i.e. smoothing the joints would *lower* the
    serviceability, contradicting the paper's own text; and PSI is logarithmic
    in sigma_J, so PSI values do not add in quadrature.  Returns NaN where the
    root is of a negative number.

    Parameters
    ----------
    psi_m, psi_o : float
        PSI measured with the joints, and of the joints alone. [-]

    Returns
    -------
    float
        PSI_s as printed, or NaN. [-]
    """
    d = psi_m**2 - psi_o**2
    return float(np.sqrt(d)) if d >= 0 else float("nan")


def smoothing(
    iri_m: float,
    iri_o: float,
    sigma_j_m: float,
    sigma_j_o: float,
    *,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
) -> SmoothingResult:
    """IRI and PSI after smoothing the joints: Eq. 17 and the consistent form of Eq. 18.

    Parameters
    ----------
    iri_m, iri_o : float
        IRI measured with the joints, and of the joints alone. [m/km]
    sigma_j_m, sigma_j_o : float
        Jerk intensity measured with the joints, and of the joints alone. [m/s^3]
    sigma_j0 : float, optional
        Eq. 10 threshold (default :data:`jointride.model.indices.SIGMA_J0`). [m/s^3]
    beta : float
        Eq. 10 slope. [-]

    Returns
    -------
    SmoothingResult
        ``iri_s = sqrt(iri_m^2 - iri_o^2)`` (Eq. 17);
        ``sigma_j_s = sqrt(sigma_j_m^2 - sigma_j_o^2)`` and ``psi_s = PSI(sigma_j_s)``
        (Eq. 18 through jerk: mean squares of independent contributions add);
        ``psi_s_printed``: Eq. 18 as printed, see :func:`eq18_printed`; with
        ``psi_o`` from Eq. 10 it is NaN (``psi_o >= psi_m`` always, since the
        joints alone jerk less than the road with them), or 0 when both PSI
        values are clamped at 5.

    Examples
    --------
    Eq. 17 with IRI_m = 2.5 m/km and IRI_o = 1.5 m/km: sqrt(6.25 - 2.25) = 2.0 m/km.

    >>> smoothing(2.5, 1.5, 20.0, 12.0).iri_s
    2.0
    """
    for name, value in (("iri_m", iri_m), ("iri_o", iri_o),
                        ("sigma_j_m", sigma_j_m), ("sigma_j_o", sigma_j_o)):
        if not np.isfinite(value) or value < 0:
            raise InputError(f"{name}={value!r}: expected a finite value >= 0")
    if iri_o > iri_m:
        raise InputError(
            f"the joints alone (IRI {iri_o:.4g} m/km, iri_o) are rougher than the measured road "
            f"(IRI {iri_m:.4g} m/km, iri_m): check the measured IRI or the joint geometry"
        )
    if sigma_j_o > sigma_j_m:
        raise InputError(
            f"the joints alone (sigma_J {sigma_j_o:.4g} m/s^3, sigma_j_o) jerk more than the "
            f"measured road (sigma_J {sigma_j_m:.4g} m/s^3, sigma_j_m): check the measured "
            "jerk or PSI, or the joint geometry"
        )
    s0 = indices.SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    sj_s = float(np.sqrt(sigma_j_m**2 - sigma_j_o**2))
    psi_m = float(indices.psi(sigma_j_m, s0, beta))
    psi_o = float(indices.psi(sigma_j_o, s0, beta))
    printed = eq18_printed(psi_m, psi_o)
    return SmoothingResult(
        iri_m=iri_m,
        iri_o=iri_o,
        iri_s=float(np.sqrt(iri_m**2 - iri_o**2)),
        sigma_j_m=sigma_j_m,
        sigma_j_o=sigma_j_o,
        sigma_j_s=sj_s,
        psi_m=psi_m,
        psi_s=float(indices.psi(sj_s, s0, beta)),
        psi_s_printed=printed,
        sigma_j0=s0,
    )


def base_iri_under_joints(iri_total: float, wave: np.ndarray) -> float:
    """IRI of the Gaussian base road that, with the joints' waveform, gives ``iri_total``. [m/km]

    The inverse of the folded-normal combination (module notes): solves
    ``1000 mean(E|wave + X|) = iri_total`` for ``sigma_r`` (Newton's method from
    above, the mean being increasing and convex in ``sigma_r``: about five passes
    over ``wave``; a bracketing solver if it does not settle) and returns
    ``1000 sqrt(2/pi) sigma_r``. The exact counterpart of Liu & Wang Eq. 17
    (``sqrt(IRI_m^2 - IRI_o^2)``), which assumes IRI adds in quadrature. NaN
    when the joints alone already exceed ``iri_total``.

    Parameters
    ----------
    iri_total : float
        Measured IRI of the road with its joints. [m/km]
    wave : ndarray
        Steady-state suspension rate of the joints alone over one period, with
        the 250 mm moving average (:func:`jointride.model.indices.suspension_rate_waveform`). [m/m]

    Returns
    -------
    float
        IRI of the base road alone, or NaN. [m/km]
    """
    from scipy.optimize import brentq
    from scipy.special import ndtr

    target = float(iri_total) / 1000.0
    joints_only = float(np.mean(np.abs(wave)))
    if not np.isfinite(target) or target < joints_only:
        return float("nan")
    if target == joints_only:
        return 0.0

    def excess(sigma: float) -> float:
        # summed in blocks, so no temporaries of the wave's full length are made
        acc = 0.0
        for lo in range(0, len(wave), _CHUNK):
            acc += float(np.sum(folded_normal_mean(wave[lo : lo + _CHUNK], sigma)))
        return acc / len(wave) - target

    def excess_and_slope(sigma: float) -> tuple[float, float]:
        # the excess and its derivative in one pass: with r = mu / sigma,
        # E|mu + X| = sigma sqrt(2/pi) exp(-r^2/2) + mu (1 - 2 Phi(-r)) (as
        # jointride.model.baseroad.folded_normal_mean) and d/dsigma E|mu + X| =
        # sqrt(2/pi) exp(-r^2/2) (the Phi terms cancel on differentiating)
        acc = acc_d = 0.0
        for lo in range(0, len(wave), _CHUNK):
            mu = wave[lo : lo + _CHUNK]
            r = mu / sigma
            e = np.exp(-0.5 * (r * r))
            se = float(np.sum(e))
            acc_d += se
            acc += sigma * np.sqrt(2.0 / np.pi) * se + float(np.sum(mu * (1.0 - 2.0 * ndtr(-r))))
        return acc / len(wave) - target, np.sqrt(2.0 / np.pi) * acc_d / len(wave)

    # E|mu + X| <= |mu| + sigma sqrt(2/pi): sigma = target / sqrt(2/pi) brackets the root
    hi = target / np.sqrt(2.0 / np.pi) + 1e-12
    # Newton from hi: the excess is increasing and convex in sigma (its slope above
    # grows with sigma), so from the right of the root every step stays right of it
    # and the iterates fall monotonically to it, quadratically near it; brentq (the
    # bracket) only if that fails to settle
    sigma = hi
    for _ in range(_NEWTON_STEPS):
        f, d = excess_and_slope(sigma)
        if not (np.isfinite(f) and d > 0.0):
            break
        new = max(sigma - f / d, 0.0)
        if sigma - new <= 1e-15 + 1e-13 * sigma:  # brentq's xtol, a tenth of its rtol
            return float(1000.0 * np.sqrt(2.0 / np.pi) * new)
        sigma = new
    sigma = brentq(excess, 0.0, hi, xtol=1e-15, rtol=1e-12)
    return float(1000.0 * np.sqrt(2.0 / np.pi) * sigma)


#: Newton steps tried by :func:`base_iri_under_joints` before the bracketing solver. [-]
_NEWTON_STEPS = 40


def smoothing_what_if(
    geometry: JointGeometry,
    iri_m: float,
    sigma_j_m: float,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
) -> SmoothingResult:
    """What smoothing the joints of ``geometry`` would give a road measured at ``iri_m``.

    Eq. 17 and the consistent Eq. 18 (:func:`jointride.model.smoothing.smoothing`) with the
    joints' share from the model, plus ``iri_s_folded``: the exact inverse of the
    folded-normal combination (:func:`base_iri_under_joints`), which Eq. 17
    approximates by adding IRI in quadrature.

    Parameters
    ----------
    geometry : JointGeometry
        The joints as they are [m].
    iri_m : float
        Measured IRI with the joints. [m/km]
    sigma_j_m : float
        Measured jerk intensity with the joints. [m/s^3]
    vehicle, speed
        Vehicle for jerk and PSI, and its speed. [m/s]
    sigma_j0, beta
        Eq. 10 threshold [m/s^3] and slope [-].

    Returns
    -------
    SmoothingResult
        Eqs. 17-18, with ``iri_s_folded`` the exact inverse. [m/km], [m/s^3]
    """
    joints = evaluate_joint(geometry, vehicle=vehicle, speed=speed, sigma_j0=sigma_j0,
                            beta=beta, time_domain=False)
    res = smoothing(iri_m, joints.iri_exact_ma, sigma_j_m, joints.sigma_j,
                    sigma_j0=joints.sigma_j0, beta=beta)
    profile = geometry.profile()
    c = piecewise_linear_coefficients(profile, n_harmonics(profile.period))
    wave = indices.suspension_rate_waveform(c, profile.period, moving_average=True)
    res.iri_s_folded = base_iri_under_joints(iri_m, wave)
    return res
