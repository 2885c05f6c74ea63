"""Random fault depths at M joints: Liu & Wang Eqs. 15-16 beside the exact answer.

:func:`fault_rule` is the paper's rule (per-joint mean squares add);
:func:`random_faults` compares it with the exact indices of the actual fault
sequence (:func:`jointride.model.joints.sequence_indices`).  Units: SI (m; IRI
m/km; jerk m/s^3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import InputError
from ..standards import e1926
from ..units import MM_PER_M
from .geometry import JointGeometry, fault_sequence_profile
from .joints import MAX_FREQUENCY, evaluate_joint, sequence_indices, steady_state_iri
from .tire import DEFAULT_CONTACT_LENGTH
from .vehicle import QuarterCar


@dataclass
class RandomFaultResult:
    """Eqs. 15-16 against the exact result for one sequence of fault depths.

    Attributes
    ----------
    faults : ndarray
        Fault at each of the M joints. [m]
    iri_rule, sigma_j_rule : float
        Eq. 15 [m/km] and Eq. 16 [m/s^3] with per-joint terms as defined in
        :func:`random_faults`.
    iri_exact_ma, iri_e1926 : float
        IRI of the actual sequence repeated periodically: exact periodic with
        moving average, and E1926 time domain. [m/km]
    sigma_j_exact : float
        Eq. 9 on the whole sequence's spectrum. [m/s^3]
    """

    faults: np.ndarray
    iri_rule: float
    iri_exact_ma: float
    iri_e1926: float | None
    sigma_j_rule: float
    sigma_j_exact: float

    @property
    def iri_error(self) -> float:
        """Relative error of Eq. 15 against the exact sequence IRI. [-]"""
        return self.iri_rule / self.iri_exact_ma - 1.0

    @property
    def sigma_j_error(self) -> float:
        """Relative error of Eq. 16 against the exact sequence sigma_J. [-]"""
        return self.sigma_j_rule / self.sigma_j_exact - 1.0

    def to_dict(self) -> dict[str, Any]:
        """The record of ``jointride random-faults`` (keys ``<quantity>_<unit>``, SI).

        Returns
        -------
        dict
        """
        return {
            "n_joints": int(len(self.faults)),
            "fault_mean_mm": MM_PER_M * float(np.mean(self.faults)),
            "fault_rms_mm": MM_PER_M * float(np.sqrt(np.mean(self.faults**2))),
            "iri_rule_m_per_km": self.iri_rule,
            "iri_exact_ma_m_per_km": self.iri_exact_ma,
            "iri_e1926_m_per_km": self.iri_e1926,
            "iri_error_fraction": self.iri_error,
            "sigma_j_rule_m_per_s3": self.sigma_j_rule,
            "sigma_j_exact_m_per_s3": self.sigma_j_exact,
            "sigma_j_error_fraction": self.sigma_j_error,
        }


def fault_rule(
    faults: np.ndarray,
    *,
    slab_length: float = 4.5,
    joint_width: float = 0.01,
    contact_length: float = DEFAULT_CONTACT_LENGTH,
    pattern: str = "staircase",
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
) -> tuple[float, float]:
    """Eqs. 15-16: IRI [m/km] and sigma_J [m/s^3] of M joints of fault depths ``|h_i|``.

    ``IRI = sqrt(sum_i IRI_Ji^2)`` with ``IRI_Ji^2 = IRI(h_i)^2 / M`` (and the
    same for sigma_J), ``IRI(h)`` the exact periodic IRI with moving average of
    the pavement with every joint faulted by ``h`` (see :func:`random_faults`).
    Both are linear in ``h``, so one unit-fault evaluation serves every joint.

    Parameters
    ----------
    faults : ndarray
        Fault depth at each joint (the sign is ignored). [m]
    slab_length, joint_width, contact_length : float
        The joint geometry. [m]
    pattern : {"staircase", "alternating"}
        How the faults step.
    vehicle, speed
        Vehicle for jerk, and its speed. [m/s]

    Returns
    -------
    (float, float)
        IRI by Eq. 15 [m/km] and sigma_J by Eq. 16 [m/s^3].
    """
    h = np.abs(np.asarray(faults, dtype=float))
    if h.ndim != 1 or len(h) < 1:
        raise InputError("faults: expected a 1-D array of at least one fault depth")
    unit = evaluate_joint(
        JointGeometry(slab_length, joint_width, 0.001, contact_length, pattern),
        vehicle=vehicle,
        speed=speed,
        time_domain=False,
    )
    scale = h / 0.001
    m = len(h)
    return (float(np.sqrt(np.sum((unit.iri_exact_ma * scale) ** 2 / m))),
            float(np.sqrt(np.sum((unit.sigma_j * scale) ** 2 / m))))


def random_faults(
    faults: np.ndarray,
    *,
    slab_length: float = 4.5,
    joint_width: float = 0.01,
    contact_length: float = DEFAULT_CONTACT_LENGTH,
    pattern: str = "staircase",
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    time_domain: bool = True,
    max_frequency: float = MAX_FREQUENCY,
) -> RandomFaultResult:
    """Eqs. 15-16 for M joints of random fault depth, beside the exact answer.

    Per-joint terms (the paper leaves them undefined; this is the reading under
    which Eqs. 15-16 are consistent for any M): ``IRI_Ji^2`` and
    ``sigma_Ji^2`` are joint i's share of the section's mean square,

    .. math:: IRI_{J_i}^2 = IRI(h_i)^2 / M,\\qquad \\sigma_{J_i}^2 = \\sigma_J(h_i)^2/M,

    where ``IRI(h)`` and ``sigma_J(h)`` are those of the periodic pavement with
    every joint faulted by ``h`` (exact periodic IRI with moving average, Eq. 9).
    Eq. 15 is then ``IRI = sqrt(mean_i IRI(h_i)^2)``.  The rule neglects the
    overlap of the responses to successive joints (and, for IRI, that the mean
    of ``|.|`` is not a quadratic quantity); the exact result is that of the
    actual sequence, repeated with period ``M (L + w0)``, by
    :func:`~jointride.model.joints.sequence_indices`: time and memory linear in M (up to a log).

    Parameters
    ----------
    faults : ndarray
        Fault depth at each of the M joints. [m]
    slab_length, joint_width, contact_length : float
        Slab length, joint width and tire contact length. [m]
    pattern : {"staircase", "alternating"}
        How the faults step.
    vehicle, speed
        Vehicle for jerk and PSI, and its speed. [m/s]
    time_domain : bool
        Also simulate E1926 in the time domain (``iri_e1926``).
    max_frequency : float
        Highest spatial frequency kept. [cycles/m]

    Returns
    -------
    RandomFaultResult
        Eq. 15 [m/km] and Eq. 16 [m/s^3] beside the exact sequence values.
    """
    h = np.asarray(faults, dtype=float)
    if time_domain:  # counted before the sequence is sampled: 10,000 joints are 2e8 samples
        from ..budget import MAX_SIMULATED_SAMPLES, check_count
        from .joints import steady_state_samples

        period = h.size * (slab_length + joint_width)
        n = steady_state_samples(period)
        per_joint = n / max(1, h.size)
        check_count("joints", f"{h.size}", n, MAX_SIMULATED_SAMPLES,
                    f"samples in the time-domain simulation of {period / 1000:.4g} km",
                    f"give at most {int(MAX_SIMULATED_SAMPLES // per_joint)} joints")
    seq = fault_sequence_profile(h, slab_length, joint_width, contact_length, pattern)
    # the exact side in O(M log M): sequence_indices (blocked spectrum, mean |rate| between
    # its zeros), the same numbers as evaluate_profile to ~1e-8 (tests/test_joints.py)
    iri_ma, sj_exact, _ = sequence_indices(seq, vehicle=vehicle, speed=speed,
                                           max_frequency=max_frequency)
    iri_rule, sj_rule = fault_rule(h, slab_length=slab_length, joint_width=joint_width,
                                   contact_length=contact_length, pattern=pattern,
                                   vehicle=vehicle, speed=speed)
    return RandomFaultResult(
        faults=h,
        iri_rule=iri_rule,
        iri_exact_ma=iri_ma,
        iri_e1926=steady_state_iri(seq) if time_domain else None,
        sigma_j_rule=sj_rule,
        sigma_j_exact=sj_exact,
    )


def random_fault_depths(n_joints: int, mean: float, sd: float, seed: int | None = 0) -> np.ndarray:
    """Fault depths of ``n_joints`` joints: normal, negative draws set to 0 (no fault).

    The faults of ``jointride random-faults``: ``max(0, X)``, ``X ~ N(mean, sd^2)``
    (a normal clipped at zero, not re-drawn: a joint can be unfaulted).

    Parameters
    ----------
    n_joints : int
        Number of joints (>= 1).
    mean, sd : float
        Mean and standard deviation of the normal. [m]
    seed : int or None
        Seed of :func:`numpy.random.default_rng` (same seed, same faults).

    Returns
    -------
    ndarray
        Fault depths >= 0. [m]

    Examples
    --------
    >>> h = random_fault_depths(4, 0.003, 0.001, seed=0)
    >>> len(h), bool((h >= 0).all())
    (4, True)
    """
    if isinstance(n_joints, bool) or not isinstance(n_joints, (int, np.integer)) or n_joints < 1:
        raise InputError(f"joints={n_joints!r}: expected a whole number >= 1")
    if not np.isfinite(sd) or sd < 0:
        raise InputError(f"sd={sd!r} m: expected a standard deviation >= 0")
    if not np.isfinite(mean):
        raise InputError(f"mean={mean!r} m: expected a finite fault depth")
    return np.clip(np.random.default_rng(seed).normal(mean, sd, int(n_joints)), 0.0, None)
