"""Transverse joints and joint faulting from a longitudinal profile.

Faulting is "the difference in elevation across a transverse joint or crack"
(AASHTO R 36-13, clause 1.2; its Figure 1 shows the fault positive when the
approach slab -- the slab before the joint in the direction of travel -- is
higher than the leave slab).
This module follows that convention throughout::

    fault = elevation of the approach slab end - elevation of the leave slab end   [m]

so a step *down* in the direction of travel (increasing distance) is positive.

Method (see ``docs/faults.md`` for the sources and the validation):

Measurement (:func:`measure_faults`)
    At a joint position ``x_j`` a straight line is fitted by least squares to
    the approach-slab samples with ``exclusion <= x_j - x <= window`` and
    another to the leave-slab samples with ``exclusion <= x - x_j <= window``;
    the fault is the difference of the two lines extrapolated to ``x_j``.
    By default (``estimator="gls"``) the two lines are fitted by generalised
    least squares: the roughness is modelled as a random walk (ISO 8608 with
    waviness 2 has a white slope spectrum) plus white measurement noise, both
    levels estimated robustly from the profile's own increments
    (:func:`noise_model`), so samples near the joint, which say most about the
    slab ends, weigh more.  With no roughness this is the ordinary fit
    (``estimator="lines"``); both are exact for two lines plus a step.
    Defaults: exclusion 0.02 m, window 0.30 m (so each slab end is represented
    by the 0.28 m of profile next to the joint, outside a 40 mm wide exclusion
    zone that holds the joint groove, its sealant and the position uncertainty
    of one half sample).  Averaging plain elevations over each window, as the
    manual/automated R 36 procedures describe, is biased by the local slope
    of the slabs; extrapolating line fits to the joint removes that bias, and
    with symmetric windows it is identical to fitting one line plus a step
    (so random slope and symmetric curl/warp cancel).  A joint whose windows
    touch a NaN or run off the profile gets a NaN fault and a flag.

Measurement with a transition zone
    A step spread over several samples (anti-alias filtered profilers,
    rounded or spalled slab ends) puts samples between the two slab levels
    and pulls the estimate towards 0; the fault is therefore also estimated
    with exclusions widened by up to ``transition`` (0.06 m) and the
    narrowest exclusion that no wider one beats (one-sided, by
    ``TRANSITION_Z`` standard deviations of the difference under the
    roughness model) is used.

Numerics
    The roughness covariance of one slab (random walk anchored at the joint
    plus white noise) has a tridiagonal precision after differencing, so the
    GLS weights are one banded Cholesky solve, O(n) (no dense solver); the
    white-noise level is floored at the quantisation noise of the data's own
    resolution and at ``SIGMA_FLOOR``; the filters are FFT correlations when
    long (fine spacings).  Any fitted levels and any spacing give finite
    weights or a clear :class:`~jointride.errors.InputError`.

Detection (:func:`find_joints`, :func:`detect_joints`)
    1. *Step detector*: the same two-line (GLS) estimator evaluated at every
       sample (a matched filter for a step, pre-whitened for the roughness; a
       linear FIR filter), normalised by its robust (MAD) standard deviation
       in 25 m blocks (local statistics).  With GLS it is also evaluated for a
       joint midway between each two samples, and the better-scoring position
       is kept.
    2. *Dip detector*: how far each sample lies below the lower of the two
       one-sided line extrapolations (a laser with a small footprint that
       lands in the joint groove sees a narrow dip), also normalised.  This
       is the "high-pass filter, normalise by the standard deviation, look for
       negative spikes" idea of the LTPP slab-by-slab joint finding
       (FHWA-HRT-12-068), made insensitive to the step itself.
    3. The score ``S = z_step**2 + z_dip**2``; local maxima at least
       ``min_spacing`` apart are candidates, strong above a level chosen
       from the profile's own tails (the threshold times 1-3, whichever
       makes the strong candidates most periodic).
    4. *Jointed or not*: the strong candidates must fit a slab length (given,
       or estimated from their autocorrelation) far better than candidates at
       random positions would (:func:`periodicity`); otherwise no joints are
       listed and :class:`JointEvidence` says why.  On a jointed profile,
       only strong candidates on the slab grid are joints (isolated events:
       potholes, patches, cracks, spikes are not), and inside each window
       the slab length predicts, the best local maximum above the assist
       threshold (raised until the profile's own off-grid maxima would give
       fewer than ``ASSIST_FALSE_RATE`` false joints per window) is added.
    5. Each joint is placed on the dip sample if one is seen (``z_dip >= 3.5``),
       otherwise at the centre of its step (midway across the largest
       de-trended difference, or the centre of a run of differences of at
       least half of it).

The detectors' standard deviations are floored at ``SIGMA_FLOOR`` (0.01 mm,
a profiler's resolution) so that a noise-free profile gives no spurious joints.

All distances are from the first sample of the array (sample ``i`` at
``i * spacing``). [m]

Examples
--------
Faults at known joints of a synthetic jointed profile (50 slabs, IRI about 1 m/km):

>>> import numpy as np
>>> from jointride.profiles.faults import measure_faults
>>> from jointride.profiles.synthetic import synthetic_jointed_profile
>>> s = synthetic_jointed_profile(50, 0.025, target_iri=1.0, rng=1)
>>> est = measure_faults(s.elevation, s.spacing, s.joints)  # [m]
>>> bool(np.abs(est - s.faults).max() < 1e-3)  # within 1 mm at every joint
True

Modules
-------
``measure``  the estimator and :func:`measure_faults`;
``signals``  the step and dip detectors;
``layout``   slab length, periodicity, joint layouts;
``detect``   :func:`find_joints`, :func:`detect_joints`;
``pattern``  joint layouts: repeating patterns, phases, predicted joints;
``survey``   :class:`FaultSurvey`, :func:`fault_survey`;
``paths``    two wheel paths: pairing, skew, :func:`survey_wheel_paths`.
"""

from __future__ import annotations

from ._common import FLAG_EDGE, FLAG_FEW, FLAG_NAN, FLAG_OK
from .detect import JointDetection, detect_joints, find_joints
from .layout import JointEvidence, estimate_slab_length, periodicity
from .measure import measure_faults, noise_model, resolution, side_masks
from .paths import pair_joints, skew_offset, survey_wheel_paths
from .pattern import Pattern, as_pattern
from .signals import DetectionSignals, detection_signals
from .survey import FAULT_THRESHOLDS_MM, FaultSurvey, fault_survey

__all__ = [
    "FAULT_THRESHOLDS_MM",
    "FLAG_EDGE",
    "FLAG_FEW",
    "FLAG_NAN",
    "FLAG_OK",
    "DetectionSignals",
    "Pattern",
    "as_pattern",
    "pair_joints",
    "skew_offset",
    "survey_wheel_paths",
    "FaultSurvey",
    "JointDetection",
    "JointEvidence",
    "find_joints",
    "periodicity",
    "detect_joints",
    "detection_signals",
    "estimate_slab_length",
    "fault_survey",
    "measure_faults",
    "noise_model",
    "resolution",
    "side_masks",
]
