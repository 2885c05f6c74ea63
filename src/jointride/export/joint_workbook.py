"""The joint model as a live Excel workbook: every result a formula of the input cells.

The paper evaluated its equations in Excel worksheets; :func:`joint_workbook` writes
the same model so that a pavement engineer can change an input cell (slab length,
fault, pattern, tire, vehicle, speed, base road) in Excel or LibreOffice Calc and see
every result recomputed.  Nothing in it is a stored value except the inputs.

Sheets
------
``Model``
    The inputs (with units and data validation), derived quantities, the four
    straight pieces of one period of the profile (Eqs. 13-14) and the results:
    sigma_J (Eq. 9), PSI (Eq. 10), IRI (Eq. 12), the exact periodic IRI with the
    250 mm moving average (approximate, see below) and the base-road combination.
``Harmonics``
    One row per harmonic n = 1..N: the wavenumber, the Fourier coefficient
    ``c_n = A_n exp(-i phi_n)`` of Eqs. 3-4 in real and imaginary parts (closed form
    over the straight pieces), A_n, phi_n, the quarter car's Theta (Eq. 7) at the
    jerk speed and at the IRI speed, the terms of Eq. 9 and Eq. 12 and the
    suspension-rate coefficients with the E1926 moving average.
``Waveform``
    The joints' suspension rate over one period on 512 points (the harmonics up to
    25 cycles/m) and its folded-normal mean on the base road.
``Base road``
    The ISO 8608 spectrum on the 4001-point log grid of
    :mod:`jointride.model.baseroad` and the trapezoid integrals of the base road's
    suspension-rate and jerk variances.
``Fault sweep``
    sigma_J, PSI and IRI for faults 0, step, 2 step, ... with two charts.

Agreement with the CLI (``jointride joint``): the harmonics are those of
:func:`jointride.model.joints.evaluate_profile` (n = 1..ceil(P f_max), f_max = 200
cycles/m), so sigma_J, PSI and IRI (Eq. 12) agree to rounding error (about 1e-13
relative) while the sheet holds enough rows (``n_rows``; a status cell says when
it does not).  The base-road IRI agrees to about 1e-13 (its folded-normal mean is
smooth, so 512 points suffice); the joints-alone exact IRI with the moving average
(``iri_exact_ma``) is a rectangle rule on 512 points of a waveform with kinks and
agrees to 4e-6 to 5e-5 relative only (periods of 4.5 to 12 m).
``tests/export/test_joint_workbook.py`` recalculates the workbook in LibreOffice and
checks these figures.

Examples
--------
>>> from jointride.model.geometry import JointGeometry
>>> wb = joint_workbook(JointGeometry(4.5, 0.010, 0.003), n_rows=1000)
>>> wb.sheetnames
['Model', 'Harmonics', 'Waveform', 'Base road', 'Fault sweep']
>>> wb["Model"][RESULTS["psi"].split("!")[1].replace("$", "")].value
'=IF(SigmaJ_joints<=0,5,MAX(0,MIN(5,5-Beta*LOG10(SigmaJ_joints/SigmaJ0))))'
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from ..model import indices
from ..model.baseroad import BaseRoad, base_iri
from ..model.geometry import MAX_CONTACT_LENGTH, MAX_FAULT, JointGeometry
from ..model.joints import MAX_FREQUENCY, RATE_MAX_FREQUENCY
from ..model.roughness import DEFAULT_BAND, ISO_CLASSES, N0
from ..model.tire import DEFAULT_TIRE_PRESSURE, DEFAULT_TIRE_WIDTH, DEFAULT_WHEEL_LOAD
from ..model.vehicle import QuarterCar, get_vehicle
from ..standards import e1926

#: Harmonic rows the sheet holds by default: P f_max for periods up to 20 m (4.5 m
#: slabs alternating need 1804, 10 m slabs alternating 4004). [count]
DEFAULT_ROWS = 4000
#: Points of the suspension-rate waveform over one period (Waveform sheet). [count]
WAVE_POINTS = 512
#: Points of the base road's log-spaced quadrature grid (jointride.model.baseroad). [count]
BASE_GRID = 4001
#: Fault values of the sweep table (0, step, ..., 20 step). [count]
SWEEP_ROWS = 21

_MODEL = "Model"
_HARM = "Harmonics"
_WAVE = "Waveform"
_BASE = "Base road"
_SWEEP = "Fault sweep"

_INPUT_FILL = "FFF2CC"
_HEAD_FILL = "D9E1F2"
_KIND_NONE, _KIND_CLASS, _KIND_IRI = "none", "ISO 8608 class", "IRI"
_FROM_TIRE, _FROM_LENGTH = "tire pressure and load", "contact length"


@dataclass(frozen=True)
class _Input:
    """One input row: defined name, label, unit, validation (kind, low, high), note."""

    name: str
    label: str
    unit: str
    kind: str  # "decimal", "list", "text"
    low: Any = None
    high: Any = None
    note: str = ""


_RANGE_NOTE = "Allowed: {lo} to {hi} {unit}."

#: The input rows of the Model sheet, in order (row = index + first input row).
_INPUTS: tuple[_Input, ...] = (
    _Input("SlabLength", "Slab length L", "m", "decimal", 0.5, 31.0,
           "Joint spacing is L + w0."),
    _Input("JointWidthMM", "Joint width w0", "mm", "decimal", 0.1, 50.0,
           "Must be less than the contact length (Eq. 13 assumes w0 << wc)."),
    _Input("FaultMM", "Fault h", "mm", "decimal", 0.0, 1000.0 * MAX_FAULT,
           "Step at each joint (Eq. 14); not used by the aligned pattern."),
    _Input("Pattern", "Joint pattern", "", "list", "aligned,alternating,staircase",
           None, "aligned (Eq. 13), alternating (Eq. 14), staircase (every joint steps down)."),
    _Input("TireRadius", "Tire radius R", "m", "decimal", 0.1, 1.5,
           "Eq. 13 (aligned joints); the paper's tire is 0.406 m."),
    _Input("ContactFrom", "Contact length from", "", "list",
           f"{_FROM_TIRE},{_FROM_LENGTH}", None,
           "Either the contact length below or W / (p b) from the tire."),
    _Input("ContactMM", "Contact length wc", "mm", "decimal", 20.0,
           1000.0 * MAX_CONTACT_LENGTH, "Used when 'contact length' is chosen above."),
    _Input("TirePressureKPA", "Tire pressure p", "kPa", "decimal", 50.0, 1500.0,
           "wc = W / (p b) (Huang, Pavement Analysis and Design, 3.1.4)."),
    _Input("WheelLoad", "Wheel load W", "N", "decimal", 100.0, 100e3, ""),
    _Input("TireWidthMM", "Tread contact width b", "mm", "decimal", 20.0, 1000.0, ""),
    _Input("Jerk_k1", "Jerk vehicle k1 = kt/ms", "1/s^2", "decimal", 50.0, 10000.0,
           "Quarter car for sigma_J and PSI (Eqs. 6-9), per unit sprung mass."),
    _Input("Jerk_k2", "Jerk vehicle k2 = ks/ms", "1/s^2", "decimal", 10.0, 2000.0, ""),
    _Input("Jerk_c", "Jerk vehicle c = cs/ms", "1/s", "decimal", 0.0, 100.0, ""),
    _Input("Jerk_mu", "Jerk vehicle mu = mu/ms", "-", "decimal", 0.01, 1.0, ""),
    _Input("Jerk_ct", "Jerk vehicle ct/ms", "1/s", "decimal", 0.0, 50.0,
           "Tire damping, physical sign (docs/model.md, deviation 1)."),
    _Input("SpeedKMH", "Speed v (jerk, PSI)", "km/h", "decimal", 1.0, 200.0, ""),
    _Input("IRI_k1", "IRI vehicle k1", "1/s^2", "decimal", 50.0, 10000.0,
           "ASTM E1926 Golden Car: 653, 63.3, 6, 0.15, 0 at 80 km/h."),
    _Input("IRI_k2", "IRI vehicle k2", "1/s^2", "decimal", 10.0, 2000.0, ""),
    _Input("IRI_c", "IRI vehicle c", "1/s", "decimal", 0.0, 100.0, ""),
    _Input("IRI_mu", "IRI vehicle mu", "-", "decimal", 0.01, 1.0, ""),
    _Input("IRI_ct", "IRI vehicle ct", "1/s", "decimal", 0.0, 50.0, ""),
    _Input("IRISpeedKMH", "IRI speed V", "km/h", "decimal", 1.0, 200.0,
           "IRI is defined at 80 km/h (ASTM E1926 clause 3.1.4)."),
    _Input("Beta", "beta (Eq. 10 slope)", "-", "decimal", 0.001, 20.0,
           "The paper's value is 2.80."),
    _Input("SigmaJ0", "sigma_J0 (Eq. 10 threshold)", "m/s^3", "decimal", 0.001, 1000.0,
           "Calibrated to PSR = 5 exp(-0.26 IRI): 3.791 for the Golden Car at 80 km/h."),
    _Input("BaseKind", "Base road given as", "", "list",
           f"{_KIND_NONE},{_KIND_CLASS},{_KIND_IRI}", None,
           "The random road the joints are added to (ISO 8608 spectrum, w = 2)."),
    _Input("BaseClass", "Base road ISO 8608 class", "", "list", "A,B,C,D,E,F,G,H", None,
           "Used when 'ISO 8608 class' is chosen above."),
    _Input("BaseIRI", "Base road IRI", "m/km", "decimal", 0.0, 20.0,
           "Used when 'IRI' is chosen above; the spectrum is scaled to it."),
    _Input("FMax", "Highest harmonic frequency f_max", "cycles/m", "decimal", 1.0, 1000.0,
           "The CLI sums harmonics up to 200 cycles/m (5 mm wavelength)."),
    _Input("SweepStepMM", "Fault sweep step", "mm", "decimal", 0.01, 1.2,
           "The sweep sheet runs the fault from 0 in 20 such steps."),
)

#: The results block sits on top (rows 5-17), the inputs below it.
_FIRST_RESULT = 5
_N_RESULTS = 13
_FIRST_INPUT = _FIRST_RESULT + _N_RESULTS + 2
#: Cell of each input (defined name -> ``'Model'!$B$row``).
INPUTS: dict[str, str] = {
    i.name: f"'{_MODEL}'!$B${_FIRST_INPUT + k}" for k, i in enumerate(_INPUTS)}


def _derived_rows() -> list[tuple[str, str, str | None, str, str]]:
    """(name, label, formula, unit, note) of the derived block (SI values used below)."""
    return [
        ("JointWidth", "Joint width w0", "=JointWidthMM/1000", "m", ""),
        ("Fault", "Fault h", "=FaultMM/1000", "m", ""),
        ("Contact_wc", "Contact length wc used",
         f'=IF(ContactFrom="{_FROM_LENGTH}",ContactMM/1000,'
         "WheelLoad/(TirePressureKPA*1000*TireWidthMM/1000))", "m",
         "W / (p b), or the contact length given."),
        ("Spacing", "Joint spacing L + w0", "=SlabLength+JointWidth", "m", ""),
        ("Period", "Period P", '=IF(Pattern="alternating",2,1)*Spacing', "m",
         "Alternating: two slabs (Eq. 14)."),
        ("Dip_depth", "Aligned-joint dip w0^3/(24 R wc)",
         "=JointWidth^3/(24*TireRadius*Contact_wc)", "m",
         "Eq. 13."),
        ("Scale", "Profile scale s", '=IF(Pattern="aligned",Dip_depth,Fault)', "m",
         "c_n = s * (coefficient of the unit profile); the sweep scales it."),
        ("NHarm", "Harmonics summed N", "=MAX(1,ROUNDUP(Period*FMax,0))", "count",
         "ceil(P f_max), as the CLI."),
        ("NRows", "Harmonic rows in this workbook", None, "count", ""),  # set by the writer
        ("NRate", "Rate harmonics in the waveform", "=MIN(NRateRows,NHarm,"
         f"MAX(1,ROUNDUP(Period*MIN(FMax,{RATE_MAX_FREQUENCY:g}),0)))", "count",
         f"Up to {RATE_MAX_FREQUENCY:g} cycles/m (jointride.model.joints)."),
        ("NRateRows", "Rate rows in this workbook", None, "count", ""),  # set by the writer
        ("Speed_v", "Speed v", "=SpeedKMH/3.6", "m/s", ""),
        ("Speed_IRI", "IRI speed V", "=IRISpeedKMH/3.6", "m/s", ""),
        ("BaseLen", "E1926 slope base b", f"={e1926.BASE_LENGTH:g}", "m",
         "ASTM E1926 clause 8.2 (250 mm moving average)."),
        ("Waviness", "ISO 8608 waviness w", "=2", "-", "ISO 8608 clause 5.3."),
        ("Base_Gd0", "Base road Gd(n0), n0 = 0.1 cycles/m",
         f'=IF(BaseKind="{_KIND_CLASS}",INDEX(ClassGd0,MATCH(BaseClass,ClassLetters,0)),'
         f'IF(BaseKind="{_KIND_IRI}",(BaseIRI/1000)^2*PI()/2/RateInt1,0))', "m^3",
         "ISO 8608 Table 3, or scaled so that the base road's IRI is the one given."),
        ("Status", "Check of the inputs", None, "", ""),  # formula set by the writer
    ]


_FIRST_DERIVED = _FIRST_INPUT + len(_INPUTS) + 2
#: Cell of each derived quantity.
DERIVED: dict[str, str] = {
    row[0]: f"'{_MODEL}'!$B${_FIRST_DERIVED + k}" for k, row in enumerate(_derived_rows())}

_FIRST_PIECE = _FIRST_DERIVED + len(_derived_rows()) + 2  # below a header row


def _piece_rows() -> list[tuple[str, str, str, str, str]]:
    """(label, width, mid, mean, rise) formulas of the four straight pieces of one period.

    Lengths in m; the mean elevation and the rise per unit scale s (Eqs. 13-14 as
    in :func:`jointride.model.geometry.joint_profile`).
    """
    al, alt = 'Pattern="aligned"', 'Pattern="alternating"'
    bottom = "-(1-Contact_wc/Spacing)"  # the staircase's low point per unit fault, grade removed
    return [
        ("1 [0, wc]", "=Contact_wc", "=Contact_wc/2",
         f"=IF({al},-1,IF({alt},0,{bottom}/2))", f"=IF({al},0,IF({alt},-1,{bottom}))"),
        ("2 [wc, L + w0 or P]", f"=IF({alt},Spacing,Period)-Contact_wc",
         f"=(Contact_wc+IF({alt},Spacing,Period))/2",
         f"=IF({al},0,IF({alt},-1/2,{bottom}/2))", f"=IF({al},0,IF({alt},0,-({bottom})))"),
        ("3 [L + w0, L + w0 + wc]", f"=IF({alt},Contact_wc,0)",
         f"=IF({alt},Spacing+Contact_wc/2,0)",
         "=0", f"=IF({alt},1,0)"),
        ("4 [L + w0 + wc, P]", f"=IF({alt},Period-Spacing-Contact_wc,0)",
         f"=IF({alt},(Spacing+Contact_wc+Period)/2,0)", f"=IF({alt},1/2,0)", "=0"),
    ]


def _result_rows() -> list[tuple[str, str, str, str, str]]:
    """(name, label, formula, unit, source) of the results block."""
    fn = f"'{_WAVE}'"
    return [
        ("SigmaJ_joints", "Jerk intensity sigma_J (joints)", "=Scale*SQRT(0.5*SUM(JerkSum1))",
         "m/s^3",
         "Eq. 9: sqrt(sum A_n^2 w^6 |Hs|^2 / 2)."),
        ("PSI_joints", "PSI (joints)",
         "=IF(SigmaJ_joints<=0,5,MAX(0,MIN(5,5-Beta*LOG10(SigmaJ_joints/SigmaJ0))))", "0-5",
         "Eq. 10, clamped to 0-5."),
        ("IRI_Eq12", "IRI, Eq. 12 (Gaussian rule, joints)",
         "=1000*Scale/Speed_IRI*SQRT(SUM(IRISum1)/PI())", "m/km",
         "Eq. 12 as printed: (1/v) sqrt(sum Ms^2 w^6 A^2 (kt^2+w^2ct^2)/ThetaTheta* / pi)."),
        ("IRI_exact_MA", "IRI, exact periodic with 250 mm average (joints)",
         f"=1000*ABS(Scale)*AVERAGE({fn}!$D$2:$D${WAVE_POINTS + 1})", "m/km",
         "Eq. 11 on the Waveform sheet; a 512-point rule, within about 5e-5 of the CLI."),
        ("IRI_base", "IRI of the base road", "=1000*SQRT(2/PI())*Sigma_rate", "m/km",
         "sqrt(2/pi) x RMS suspension rate (Gaussian road, the reasoning of Eq. 12)."),
        ("Sigma_rate", "RMS suspension rate of the base road", "=SQRT(Base_Gd0*RateInt1)", "m/m",
         "Integral of Gd(n) |k Hr M|^2 dn (Base road sheet)."),
        ("IRI_total", "IRI of joints on the base road",
         f"=IF(BaseKind=\"{_KIND_NONE}\",IRI_exact_MA,"
         f"1000*AVERAGE({fn}!$E$2:$E${WAVE_POINTS + 1}))",
         "m/km", "Mean over a period of E|mu + X| (folded normal), X the base road's rate."),
        ("IRI_increase", "IRI increase due to the joints", "=IRI_total-IRI_base", "m/km",
         "Figure 4's quantity."),
        ("SigmaJ_base", "sigma_J of the base road", "=SQRT(Base_Gd0*JerkInt1)", "m/s^3",
         "Eq. 9 with the continuous spectrum, seen through the contact length."),
        ("SigmaJ_total", "sigma_J of joints on the base road",
         "=SQRT(SigmaJ_base^2+SigmaJ_joints^2)",
         "m/s^3", "Independent: variances add."),
        ("PSI_base", "PSI of the base road",
         "=IF(SigmaJ_base<=0,5,MAX(0,MIN(5,5-Beta*LOG10(SigmaJ_base/SigmaJ0))))", "0-5",
         "Eq. 10."),
        ("PSI_total", "PSI of joints on the base road",
         "=IF(SigmaJ_total<=0,5,MAX(0,MIN(5,5-Beta*LOG10(SigmaJ_total/SigmaJ0))))", "0-5",
         "Eq. 10."),
        ("PSI_reduction", "PSI reduction due to the joints", "=PSI_base-PSI_total", "0-5",
         "Figure 3's quantity."),
    ]


#: Cell of each result, by the key of the CLI's record (``jointride joint --json``).
RESULTS: dict[str, str] = {}
_RESULT_KEYS = {"SigmaJ_joints": "sigma_j_m_per_s3", "PSI_joints": "psi",
                "IRI_Eq12": "iri_gaussian_m_per_km",
                "IRI_exact_MA": "iri_exact_ma_m_per_km", "IRI_base": "iri_base_m_per_km",
                "Sigma_rate": "sigma_r_m_per_m", "IRI_total": "iri_total_m_per_km",
                "IRI_increase": "iri_increase_m_per_km",
                "SigmaJ_base": "sigma_j_base_m_per_s3", "SigmaJ_total": "sigma_j_total_m_per_s3",
                "PSI_base": "psi_base", "PSI_total": "psi_total", "PSI_reduction": "psi_reduction"}
for _k, _row in enumerate(_result_rows()):
    RESULTS[_RESULT_KEYS[_row[0]]] = f"'{_MODEL}'!$B${_FIRST_RESULT + _k}"


def _kmh(speed: float) -> float:
    return speed * 3.6


def _base_inputs(base: BaseRoad | str | float | None) -> tuple[str, str, float]:
    """(kind, class letter, IRI [m/km]) of the base road for the input cells."""
    if base is None:
        return _KIND_NONE, "C", 1.0
    if isinstance(base, str):
        letter = base.strip().upper()
        if letter not in ISO_CLASSES:
            raise InputError(f"base={base!r}: expected an ISO 8608 class A-H or an IRI in m/km")
        return _KIND_CLASS, letter, 1.0
    if isinstance(base, BaseRoad):
        if base.waviness != 2.0 or tuple(base.band) != tuple(DEFAULT_BAND):
            raise InputError(f"base: waviness {base.waviness} and band {base.band} cycles/m; "
                             f"the workbook holds ISO 8608 roads of waviness 2 over "
                             f"{DEFAULT_BAND} cycles/m only")
        for letter, gd0 in ISO_CLASSES.items():
            if base.label == f"ISO 8608 class {letter}" and base.gd0 == gd0:
                return _KIND_CLASS, letter, 1.0
        return _KIND_IRI, "C", float(base_iri(base))
    value = float(base)
    if not math.isfinite(value) or not 0.0 <= value <= 20.0:
        raise InputError(f"base={base!r}: expected an IRI of 0-20 m/km")
    return _KIND_IRI, "C", value


def _input_values(geometry: JointGeometry, tire: dict[str, float] | None, vehicle: QuarterCar,
                  speed: float, iri_vehicle: QuarterCar, iri_speed: float,
                  sigma_j0: float, beta: float,
                  base: BaseRoad | str | float | None) -> dict[str, Any]:
    kind, letter, iri = _base_inputs(base)
    tire = tire or {}
    return {
        "SlabLength": geometry.slab_length,
        "JointWidthMM": 1000.0 * geometry.joint_width,
        "FaultMM": 1000.0 * geometry.fault,
        "Pattern": geometry.pattern,
        "TireRadius": geometry.tire_radius,
        "ContactFrom": _FROM_TIRE if tire else _FROM_LENGTH,
        "ContactMM": 1000.0 * geometry.contact_length,
        "TirePressureKPA": tire.get("tire_pressure", DEFAULT_TIRE_PRESSURE) / 1000.0,
        "WheelLoad": tire.get("wheel_load", DEFAULT_WHEEL_LOAD),
        "TireWidthMM": 1000.0 * tire.get("tire_width", DEFAULT_TIRE_WIDTH),
        "Jerk_k1": vehicle.k1, "Jerk_k2": vehicle.k2, "Jerk_c": vehicle.c, "Jerk_mu": vehicle.mu,
        "Jerk_ct": vehicle.ct, "SpeedKMH": _kmh(speed),
        "IRI_k1": iri_vehicle.k1, "IRI_k2": iri_vehicle.k2, "IRI_c": iri_vehicle.c,
        "IRI_mu": iri_vehicle.mu, "IRI_ct": iri_vehicle.ct, "IRISpeedKMH": _kmh(iri_speed),
        "Beta": beta, "SigmaJ0": sigma_j0,
        "BaseKind": kind, "BaseClass": letter, "BaseIRI": iri,
        "FMax": MAX_FREQUENCY,
        "SweepStepMM": 0.5 if geometry.fault <= 0.005 else 1.0,
    }


def _theta(omega: str, k1: str, k2: str, c: str, mu: str, ct: str) -> tuple[str, str]:
    """Re and Im of Theta (Eq. 7, physical sign of ct) as formulas of a cell ``omega``.

    ``Theta = (k1 + i w ct - mu w^2)(k2 - w^2 + i w c) - w^2 (k2 + i w c)``.
    """
    w = omega
    a, b = f"({k1}-{mu}*{w}^2)", f"({w}*{ct})"
    p, q = f"({k2}-{w}^2)", f"({w}*{c})"
    re = f"={a}*{p}-{b}*{q}-{w}^2*{k2}"
    im = f"={a}*{q}+{b}*{p}-{w}^3*{c}"
    return re, im


def joint_workbook(
    geometry: JointGeometry,
    *,
    vehicle: str | QuarterCar = "golden-car",
    speed: float = e1926.IRI_SPEED,
    iri_vehicle: str | QuarterCar = "golden-car",
    iri_speed: float = e1926.IRI_SPEED,
    sigma_j0: float | None = None,
    beta: float = indices.BETA,
    base: BaseRoad | str | float | None = None,
    tire: dict[str, float] | None = None,
    n_rows: int | None = None,
) -> Any:
    """The joint model of one case as a live openpyxl workbook (formulas, not values).

    Parameters
    ----------
    geometry : JointGeometry
        Slab length, joint width, fault, contact length, tire radius [m] and pattern.
    vehicle : str or QuarterCar
        Vehicle for sigma_J and PSI (Eqs. 6-10).
    speed : float
        Speed for sigma_J and PSI. [m/s]
    iri_vehicle : str or QuarterCar
        Vehicle for IRI (the Golden Car for ASTM E1926).
    iri_speed : float
        Speed for IRI (80 km/h for ASTM E1926). [m/s]
    sigma_j0 : float, optional
        Threshold of Eq. 10; default :data:`jointride.model.indices.SIGMA_J0`. [m/s^3]
    beta : float
        Slope of Eq. 10. [-]
    base : BaseRoad, str, float or None
        Base road: a :class:`~jointride.model.baseroad.BaseRoad` (ISO 8608, w = 2,
        default band), an ISO 8608 class letter, an IRI [m/km], or None.
    tire : dict, optional
        ``tire_pressure`` [Pa], ``wheel_load`` [N], ``tire_width`` [m] when the
        contact length came from the tire (``jointride.cli.options.build_geometry``);
        the sheet then computes wc = W / (p b) itself.
    n_rows : int, optional
        Harmonic rows; default the larger of :data:`DEFAULT_ROWS` and the case's
        ceil(P f_max).

    Returns
    -------
    openpyxl.Workbook
        Sheets ``Model``, ``Harmonics``, ``Waveform``, ``Base road``, ``Fault sweep``;
        the input cells are :data:`INPUTS`, the results :data:`RESULTS`.

    Raises
    ------
    InputError
        For a base road the sheet cannot hold, or ``n_rows`` < 1.
    """
    from openpyxl import Workbook

    veh = get_vehicle(vehicle)
    iveh = get_vehicle(iri_vehicle)
    for name, value in (("speed", speed), ("iri_speed", iri_speed)):
        if not math.isfinite(value) or value <= 0:
            raise InputError(f"{name}={value!r}: expected a speed > 0 m/s")
    s0 = indices.SIGMA_J0 if sigma_j0 is None else float(sigma_j0)
    needed = max(1, math.ceil(geometry.period * MAX_FREQUENCY))
    rows = max(DEFAULT_ROWS, needed) if n_rows is None else int(n_rows)
    if rows < 1:
        raise InputError(f"n_rows={n_rows!r}: expected at least 1 harmonic row")
    rate_rows = max(1, min(rows, math.ceil(rows / MAX_FREQUENCY * RATE_MAX_FREQUENCY)))
    values = _input_values(geometry, tire, veh, speed, iveh, iri_speed, s0, beta, base)

    wb = Workbook()
    model = wb.active
    model.title = _MODEL
    harm = wb.create_sheet(_HARM)
    wave = wb.create_sheet(_WAVE)
    basews = wb.create_sheet(_BASE)
    sweep = wb.create_sheet(_SWEEP)
    _write_model(wb, model, values, rows, rate_rows)
    _write_harmonics(wb, harm, rows, rate_rows)
    _write_waveform(wave, rate_rows)
    _write_base(wb, basews)
    _write_sweep(sweep)
    wb.calculation.fullCalcOnLoad = True  # Excel computes every formula on open
    return wb


def _landscape(ws: Any, area: str, tall: int = 0) -> None:
    """Print ``area`` of ``ws`` landscape, one page wide (``tall`` pages high, 0: any)."""
    ws.page_setup.orientation = "landscape"
    ws.page_setup.fitToWidth, ws.page_setup.fitToHeight = 1, tall
    ws.sheet_properties.pageSetUpPr.fitToPage = True
    ws.print_area = area


def _name(wb: Any, name: str, ref: str) -> None:
    from openpyxl.workbook.defined_name import DefinedName

    wb.defined_names[name] = DefinedName(name, attr_text=ref)


def _head(ws: Any, row: int, labels: list[str], widths: Sequence[float] | None = None,
          wrap: bool = False) -> None:
    from openpyxl.styles import Alignment, Font, PatternFill

    for col, text in enumerate(labels, start=1):
        cell = ws.cell(row=row, column=col, value=text)
        cell.font = Font(bold=True)
        cell.fill = PatternFill("solid", fgColor=_HEAD_FILL)
        if wrap:
            cell.alignment = Alignment(wrap_text=True, vertical="top")
    if widths:
        from openpyxl.utils import get_column_letter

        for col, width in enumerate(widths, start=1):
            ws.column_dimensions[get_column_letter(col)].width = width


def _write_model(wb: Any, ws: Any, values: dict[str, Any], rows: int, rate_rows: int) -> None:
    from openpyxl.styles import Font, PatternFill
    from openpyxl.worksheet.datavalidation import DataValidation

    ws["A1"] = "Liu & Wang joint model: IRI, jerk intensity and PSI of a jointed pavement"
    ws["A1"].font = Font(bold=True, size=14)
    ws["A2"] = ("Change the yellow input cells; every other number is a formula and "
                "recomputes (Excel, LibreOffice Calc). Written by jointride "
                "(jointride joint --xlsx); docs/reports.md describes the sheets.")
    ws["A3"] = "Check of the inputs"
    ws["B3"] = "=Status"
    ws["A3"].font = ws["B3"].font = Font(bold=True)
    _head(ws, _FIRST_INPUT - 1, ["Input", "Value", "Unit", "Allowed / note"],
          [46, 18, 10, 88, 2, 16, 14])
    fill = PatternFill("solid", fgColor=_INPUT_FILL)
    for k, spec in enumerate(_INPUTS):
        row = _FIRST_INPUT + k
        ws.cell(row=row, column=1, value=spec.label)
        cell = ws.cell(row=row, column=2, value=values[spec.name])
        cell.fill = fill
        ws.cell(row=row, column=3, value=spec.unit)
        if spec.kind == "decimal":
            allowed = _RANGE_NOTE.format(lo=f"{spec.low:g}", hi=f"{spec.high:g}", unit=spec.unit)
            dv = DataValidation(type="decimal", operator="between", formula1=f"{spec.low!r}",
                                formula2=f"{spec.high!r}", allow_blank=False)
            dv.error = f"{spec.label}: expected {spec.low:g} to {spec.high:g} {spec.unit}"
        else:
            allowed = f"One of: {spec.low.replace(',', ', ')}."
            dv = DataValidation(type="list", formula1=f'"{spec.low}"', allow_blank=False)
            dv.error = f"{spec.label}: expected one of {spec.low.replace(',', ', ')}"
        dv.errorTitle = "jointride: input out of range"
        dv.showErrorMessage = True
        ws.add_data_validation(dv)
        dv.add(cell.coordinate)
        ws.cell(row=row, column=4, value=f"{allowed} {spec.note}".strip())
        _name(wb, spec.name, INPUTS[spec.name])

    # constant tables used by the formulas: the ISO 8608 classes
    top = _FIRST_INPUT - 1
    ws.cell(row=top, column=6, value="ISO 8608 class").font = Font(bold=True)
    ws.cell(row=top, column=7, value="Gd(n0) [m^3]").font = Font(bold=True)
    for k, (letter, gd0) in enumerate(ISO_CLASSES.items()):
        ws.cell(row=top + 1 + k, column=6, value=letter)
        ws.cell(row=top + 1 + k, column=7, value=gd0).number_format = "0.000E+00"
    last = top + len(ISO_CLASSES)
    _name(wb, "ClassLetters", f"'{_MODEL}'!$F${top + 1}:$F${last}")
    _name(wb, "ClassGd0", f"'{_MODEL}'!$G${top + 1}:$G${last}")
    ws.cell(row=last + 1, column=6, value="ISO 8608 Table 3")

    _head(ws, _FIRST_DERIVED - 1, ["Derived (formulas)", "Value", "Unit", "Note"])
    for k, (name, label, formula, unit, note) in enumerate(_derived_rows()):
        row = _FIRST_DERIVED + k
        fixed = {"NRows": rows, "NRateRows": rate_rows, "Status": _status_formula()}
        ws.cell(row=row, column=1, value=label)
        ws.cell(row=row, column=2, value=fixed.get(name, formula))
        ws.cell(row=row, column=3, value=unit)
        ws.cell(row=row, column=4, value=note)
        _name(wb, name, DERIVED[name])

    _head(ws, _FIRST_PIECE - 1, ["One period of the profile (Eqs. 13-14): straight pieces",
                                 "Value", "Unit", "Note"])
    row = _FIRST_PIECE
    for k, (label, width, mid, mean, rise) in enumerate(_piece_rows()):
        for tag, what, formula, unit in (("W", "width", width, "m"),
                                         ("M", "midpoint", mid, "m"),
                                         ("Z", "mean elevation / s", mean, "-"),
                                         ("R", "rise / s", rise, "-")):
            ws.cell(row=row, column=1, value=f"Piece {label} {what}")
            ws.cell(row=row, column=2, value=formula)
            ws.cell(row=row, column=3, value=unit)
            if tag == "W":
                ws.cell(row=row, column=4, value="Elevations per unit scale s; "
                        "a width of 0 m: the pattern has no such piece.")
            _name(wb, f"Piece{k + 1}_{tag}", f"'{_MODEL}'!$B${row}")
            row += 1

    _head(ws, _FIRST_RESULT - 1, ["Result (formulas)", "Value", "Unit", "Source"])
    for k, (name, label, formula, unit, note) in enumerate(_result_rows()):
        row = _FIRST_RESULT + k
        ws.cell(row=row, column=1, value=label).font = Font(bold=True)
        cell = ws.cell(row=row, column=2, value=formula)
        cell.number_format = "0.000" if unit != "m/m" else "0.000E+00"
        cell.font = Font(bold=True)
        ws.cell(row=row, column=3, value=unit)
        ws.cell(row=row, column=4, value=note)
        _name(wb, name, f"'{_MODEL}'!$B${row}")
    assert len(_result_rows()) == _N_RESULTS
    _landscape(ws, f"A1:G{_FIRST_PIECE + 15}")  # printed one page wide


def _status_formula() -> str:
    """First violated condition of :func:`jointride.model.geometry.check_geometry`, else OK."""
    checks = [
        ("JointWidth>=Contact_wc", "joint width must be less than the contact length (Eq. 13)"),
        ("Contact_wc>=SlabLength", "contact length must be less than the slab length"),
        (f"Contact_wc>{MAX_CONTACT_LENGTH!r}", f"contact length above {MAX_CONTACT_LENGTH:g} m"),
        ("NHarm>NRows", "more harmonics needed than the Harmonics sheet holds: results "
         "truncated at its last row"),
    ]
    formula = '"OK"'
    for cond, text in reversed(checks):
        formula = f'IF({cond},"{text}",{formula})'
    return "=" + formula


def _write_harmonics(wb: Any, ws: Any, rows: int, rate_rows: int) -> None:
    """n, flag, k, unit-profile coefficients (Eqs. 3-4), Theta (Eq. 7), Eq. 9 and 12 terms."""
    header = [
        "n", "summed (n <= N)", "k_n [rad/m]",
        "a1", "b1", "a2", "b2", "a3", "b3", "a4", "b4",
        "Re c_n / s [-]", "Im c_n / s [-]", "A_n [mm]", "phi_n [rad]",
        "omega (jerk) [rad/s]", "Re Theta (jerk) [1/s^4]", "Im Theta (jerk) [1/s^4]",
        "|Hs|^2 [-]", "Eq. 9 term / s^2 [1/s^6]",
        "omega (IRI) [rad/s]", "Re Theta (IRI) [1/s^4]", "Im Theta (IRI) [1/s^4]",
        "Eq. 12 term / s^2 [1/s^6]",
        "Re t/Theta [s^4]", "Im t/Theta [s^4]", "Re rate / s [1/m]", "Im rate / s [1/m]",
    ]
    ws["A1"] = ("Harmonics of one period (Liu & Wang Eqs. 3-4 in closed form over the "
                "straight pieces; a_j, b_j: the pieces' terms zbar sin(t)/t and "
                "-(rise/2)(sin t - t cos t)/t^2, t = k width/2). Rows below N are summed.")
    _head(ws, 2, header, [6, 8, 12] + [11] * 8 + [14] * 17)
    first, last = 3, 2 + rows
    for i in range(rows):
        r = first + i
        ws.cell(row=r, column=1, value=i + 1)
        ws.cell(row=r, column=2, value=f"=IF(A{r}<=NHarm,1,0)")
        ws.cell(row=r, column=3, value=f"=2*PI()*A{r}/Period")
        for j in range(4):
            t = f"(C{r}*Piece{j + 1}_W/2)"
            w, z, rise = f"Piece{j + 1}_W", f"Piece{j + 1}_Z", f"Piece{j + 1}_R"
            ws.cell(row=r, column=4 + 2 * j, value=f"=IF({w}=0,0,{z}*SIN({t})/{t})")
            ws.cell(row=r, column=5 + 2 * j,
                    value=f"=IF({w}=0,0,-{rise}/2*IF(ABS({t})<0.001,{t}/3-{t}^3/30,"
                    f"(SIN({t})-{t}*COS({t}))/{t}^2))")
        re_terms, im_terms = [], []
        for j, (a, b) in enumerate((("D", "E"), ("F", "G"), ("H", "I"), ("J", "K"))):
            km = f"C{r}*Piece{j + 1}_M"
            re_terms.append(f"Piece{j + 1}_W*(COS({km})*{a}{r}+SIN({km})*{b}{r})")
            im_terms.append(f"Piece{j + 1}_W*(COS({km})*{b}{r}-SIN({km})*{a}{r})")
        ws.cell(row=r, column=12, value="=2/Period*(" + "+".join(re_terms) + ")")
        ws.cell(row=r, column=13, value="=2/Period*(" + "+".join(im_terms) + ")")
        ws.cell(row=r, column=14, value=f"=1000*ABS(Scale)*SQRT(L{r}^2+M{r}^2)")
        ws.cell(row=r, column=15, value=f"=IF(L{r}^2+M{r}^2=0,0,-ATAN2(L{r},M{r}))")
        # jerk vehicle at speed v
        ws.cell(row=r, column=16, value=f"=C{r}*Speed_v")
        re, im = _theta(f"P{r}", "Jerk_k1", "Jerk_k2", "Jerk_c", "Jerk_mu", "Jerk_ct")
        ws.cell(row=r, column=17, value=re)
        ws.cell(row=r, column=18, value=im)
        ws.cell(row=r, column=19, value=f"=(Jerk_k2^2+P{r}^2*Jerk_c^2)*(Jerk_k1^2+P{r}^2*Jerk_ct^2)"
                f"/(Q{r}^2+R{r}^2)")
        ws.cell(row=r, column=20, value=f"=B{r}*(L{r}^2+M{r}^2)*P{r}^6*S{r}")
        # IRI vehicle at speed V
        ws.cell(row=r, column=21, value=f"=C{r}*Speed_IRI")
        re, im = _theta(f"U{r}", "IRI_k1", "IRI_k2", "IRI_c", "IRI_mu", "IRI_ct")
        ws.cell(row=r, column=22, value=re)
        ws.cell(row=r, column=23, value=im)
        ws.cell(row=r, column=24, value=f"=B{r}*(L{r}^2+M{r}^2)*U{r}^6*(IRI_k1^2+U{r}^2*IRI_ct^2)"
                f"/(V{r}^2+W{r}^2)")
        if i < rate_rows:
            # suspension rate with the moving average: r = i k w^2 (t/Theta) M(k) c,
            # M(k) = exp(i k b/2) sin(k b/2)/(k b/2) (ASTM E1926 clause 8.2)
            den = f"(V{r}^2+W{r}^2)"
            ws.cell(row=r, column=25, value=f"=(IRI_k1*V{r}+U{r}*IRI_ct*W{r})/{den}")
            ws.cell(row=r, column=26, value=f"=(U{r}*IRI_ct*V{r}-IRI_k1*W{r})/{den}")
            ph = f"(C{r}*BaseLen/2)"
            gain = f"IF(A{r}<=NRate,C{r}*U{r}^2*SIN({ph})/{ph},0)"
            vr = f"(Y{r}*COS({ph})-Z{r}*SIN({ph}))"
            vi = f"(Y{r}*SIN({ph})+Z{r}*COS({ph}))"
            # g = v c; rate = i gain g -> (-gain Im g, gain Re g)
            ws.cell(row=r, column=27, value=f"=-{gain}*({vr}*M{r}+{vi}*L{r})")
            ws.cell(row=r, column=28, value=f"={gain}*({vr}*L{r}-{vi}*M{r})")
    _name(wb, "JerkSum1", f"'{_HARM}'!$T${first}:$T${last}")
    _name(wb, "IRISum1", f"'{_HARM}'!$X${first}:$X${last}")
    _name(wb, "RateK", f"'{_HARM}'!$C${first}:$C${first + rate_rows - 1}")
    _name(wb, "RateRe", f"'{_HARM}'!$AA${first}:$AA${first + rate_rows - 1}")
    _name(wb, "RateIm", f"'{_HARM}'!$AB${first}:$AB${first + rate_rows - 1}")
    ws.freeze_panes = "B3"
    _landscape(ws, "A1:AB42")  # printing 4000 rows is 700 pages: the first 40 harmonics


def _write_waveform(ws: Any, rate_rows: int) -> None:
    """The joints' suspension rate per unit scale on WAVE_POINTS points, |mu|, E|mu + X|."""
    ws["G1"] = ("Suspension rate of the joints over one period (Golden Car at the IRI "
                "speed, 250 mm moving average), from the harmonics up to 25 cycles/m; "
                "E|mu + X|: folded-normal mean on the base road (jointride.model.baseroad).")
    _head(ws, 1, ["j", "x [m]", "rate / s [1/m]", "|rate| [m/m]", "E|rate + X| [m/m]"],
          [6, 12, 18, 16, 18])
    for j in range(WAVE_POINTS):
        r = 2 + j
        ws.cell(row=r, column=1, value=j)
        ws.cell(row=r, column=2, value=f"=A{r}*Period/{WAVE_POINTS}")
        ws.cell(row=r, column=3,
                value=f"=SUMPRODUCT(RateRe,COS(RateK*B{r}))-SUMPRODUCT(RateIm,SIN(RateK*B{r}))")
        ws.cell(row=r, column=4, value=f"=ABS(C{r})")
        mu = f"(Scale*C{r})"
        ws.cell(row=r, column=5,
                value=f"=IF(Sigma_rate>0,Sigma_rate*SQRT(2/PI())*EXP(-({mu}^2)/(2*Sigma_rate^2))"
                f"+{mu}*(2*NORMSDIST({mu}/Sigma_rate)-1),ABS({mu}))")
    _landscape(ws, "A1:E42")  # the first 40 of the 512 points


def _write_base(wb: Any, ws: Any) -> None:
    """ISO 8608 spectrum on the log grid and the trapezoid integrals per unit Gd(n0)."""
    lo, hi = DEFAULT_BAND
    ws["K1"] = (f"Base road: Gd(n) = Gd(n0) (n/{N0:g})^-w over {lo:g}-{hi:g} cycles/m on "
                f"{BASE_GRID} log-spaced points; variances per unit Gd(n0) by the trapezoid "
                "rule (jointride.model.baseroad).")
    _head(ws, 1, ["n [cycles/m]", "k [rad/m]", "(n/n0)^-w [-]",
                  "omega IRI [rad/s]", "Re Theta IRI", "Im Theta IRI",
                  "rate integrand [m^-1]", "omega jerk [rad/s]", "Re Theta jerk",
                  "Im Theta jerk", "jerk integrand [m^-2 s^-6]", "rate segment",
                  "jerk segment"], [14, 12, 14] + [14] * 10)
    last = 1 + BASE_GRID
    for i in range(BASE_GRID):
        r = 2 + i
        ws.cell(row=r, column=1, value=f"={lo!r}*({hi!r}/{lo!r})^({i}/{BASE_GRID - 1})")
        ws.cell(row=r, column=2, value=f"=2*PI()*A{r}")
        ws.cell(row=r, column=3, value=f"=(A{r}/{N0!r})^(-Waviness)")
        ws.cell(row=r, column=4, value=f"=B{r}*Speed_IRI")
        re, im = _theta(f"D{r}", "IRI_k1", "IRI_k2", "IRI_c", "IRI_mu", "IRI_ct")
        ws.cell(row=r, column=5, value=re)
        ws.cell(row=r, column=6, value=im)
        half = f"(B{r}*BaseLen/2)"
        ws.cell(row=r, column=7, value=f"=C{r}*B{r}^2*D{r}^4*(IRI_k1^2+D{r}^2*IRI_ct^2)"
                f"/(E{r}^2+F{r}^2)*(SIN({half})/{half})^2")
        ws.cell(row=r, column=8, value=f"=B{r}*Speed_v")
        re, im = _theta(f"H{r}", "Jerk_k1", "Jerk_k2", "Jerk_c", "Jerk_mu", "Jerk_ct")
        ws.cell(row=r, column=9, value=re)
        ws.cell(row=r, column=10, value=im)
        env = f"(B{r}*Contact_wc/2)"
        ws.cell(row=r, column=11, value=f"=C{r}*H{r}^6*(Jerk_k2^2+H{r}^2*Jerk_c^2)"
                f"*(Jerk_k1^2+H{r}^2*Jerk_ct^2)"
                f"/(I{r}^2+J{r}^2)*(SIN({env})/{env})^2")
        if i < BASE_GRID - 1:
            ws.cell(row=r, column=12, value=f"=(G{r}+G{r + 1})/2*(A{r + 1}-A{r})")
            ws.cell(row=r, column=13, value=f"=(K{r}+K{r + 1})/2*(A{r + 1}-A{r})")
    ws["N1"] = "Integrals per unit Gd(n0)"
    ws["N2"], ws["O2"] = "rate [m^-1 per m^3]", f"=SUM(L2:L{last - 1})"
    ws["N3"], ws["O3"] = "jerk [m^-2 s^-6 per m^3]", f"=SUM(M2:M{last - 1})"
    _name(wb, "RateInt1", f"'{_BASE}'!$O$2")
    _name(wb, "JerkInt1", f"'{_BASE}'!$O$3")
    ws.freeze_panes = "A2"
    _landscape(ws, "A1:O42")  # the first 40 of the 4001 grid points


def _write_sweep(ws: Any) -> None:
    """sigma_J, PSI and IRI against the fault (all scale with the fault but for aligned)."""
    from openpyxl.chart import Reference, ScatterChart, Series

    ws["A1"] = ("Fault sweep: the case of the Model sheet with the fault 0, step, ..., "
                "20 steps (the aligned pattern has no fault: its rows are equal).")
    _head(ws, 2, ["Fault [mm]", "sigma_J joints [m/s^3]", "PSI joints [0-5]",
                  "IRI Eq. 12 joints [m/km]", "sigma_J on base road [m/s^3]",
                  "PSI on base road [0-5]", "PSI reduction [0-5]",
                  "IRI on base road [m/km]", "IRI increase [m/km]"], [12] + [16] * 8, wrap=True)
    ws.row_dimensions[2].height = 30
    n = WAVE_POINTS
    rate = f"'{_WAVE}'!$C$2:$C${n + 1}"
    for i in range(SWEEP_ROWS):
        r = 3 + i
        amp = f'IF(Pattern="aligned",Scale,A{r}/1000)'
        mu = f"({amp}*{rate})"
        ws.cell(row=r, column=1, value=f"={i}*SweepStepMM")
        ws.cell(row=r, column=2, value=f"={amp}*SQRT(0.5*SUM(JerkSum1))")
        ws.cell(row=r, column=3, value=f"=IF(B{r}<=0,5,MAX(0,MIN(5,5-Beta*LOG10(B{r}/SigmaJ0))))")
        ws.cell(row=r, column=4, value=f"=1000*{amp}/Speed_IRI*SQRT(SUM(IRISum1)/PI())")
        ws.cell(row=r, column=5, value=f"=SQRT(SigmaJ_base^2+B{r}^2)")
        ws.cell(row=r, column=6, value=f"=IF(E{r}<=0,5,MAX(0,MIN(5,5-Beta*LOG10(E{r}/SigmaJ0))))")
        ws.cell(row=r, column=7, value=f"=PSI_base-F{r}")
        ws.cell(row=r, column=8,
                value=f"=1000/{n}*IF(Sigma_rate>0,SUMPRODUCT(Sigma_rate*SQRT(2/PI())*EXP(-({mu}^2)"
                f"/(2*Sigma_rate^2))+{mu}*(2*NORMSDIST({mu}/Sigma_rate)-1)),SUMPRODUCT(ABS({mu})))")
        ws.cell(row=r, column=9, value=f"=H{r}-IRI_base")
        for col in range(2, 10):
            ws.cell(row=r, column=col).number_format = "0.000"
    last = 2 + SWEEP_ROWS
    x = Reference(ws, min_col=1, min_row=3, max_row=last)
    for title, cols, ylabel, anchor in (
            ("IRI against fault", (4, 8), "IRI [m/km]", "A26"),
            ("PSI against fault", (3, 6), "PSI [0-5]", "E26")):
        chart = ScatterChart()
        chart.title = title
        chart.style = 13
        chart.x_axis.title = "Fault [mm]"
        chart.y_axis.title = ylabel
        chart.height, chart.width = 8.5, 15
        chart.y_axis.number_format = "0.0"
        chart.x_axis.number_format = "0"
        for col in cols:
            ref = Reference(ws, min_col=col, min_row=2, max_row=last)
            series = Series(ref, x, title_from_data=True)
            series.marker.symbol = "circle"
            chart.series.append(series)
        ws.add_chart(chart, anchor)
    _landscape(ws, "A1:I52", tall=1)  # the table and both charts on one page


def joint_workbook_args(params: dict[str, Any]) -> tuple[JointGeometry, dict[str, Any]]:
    """The geometry and the :func:`joint_workbook` keywords of the ``jointride joint`` options.

    What ``jointride joint --xlsx`` and the web calculator's workbook download
    (``GET /api/joint/workbook``) both write: the case's geometry, its vehicles, speeds
    and Eq. 10 constants (:func:`jointride.model.records.joint_inputs_of`), the tire
    inputs when the contact length comes from the tire (the sheet then computes
    ``wc = W / (p b)`` itself) and the base road.

    Parameters
    ----------
    params : dict
        The options of ``jointride joint`` by parameter name, SI values (``slab_length``
        [m], ``fault`` [m], ``speed`` [m/s], ``tire_pressure`` [Pa], ...), ``base_road``
        as given (ISO 8608 class or IRI with units, or None); output options removed.

    Returns
    -------
    geometry : JointGeometry
        The case [m].
    kwargs : dict
        ``vehicle``, ``speed`` [m/s], ``iri_vehicle``, ``iri_speed`` [m/s],
        ``sigma_j0`` [m/s^3], ``beta``, ``base`` (BaseRoad or None) and ``tire``
        (``tire_pressure`` [Pa], ``wheel_load`` [N], ``tire_width`` [m], or None).

    Raises
    ------
    InputError
        A geometry, vehicle or base road the model refuses.

    Examples
    --------
    >>> geo, kw = joint_workbook_args({"fault": 0.003, "contact_length": 0.15,
    ...                                "pattern": "alternating", "base_road": None})
    >>> geo.fault, geo.contact_length, kw["tire"], kw["base"]
    (0.003, 0.15, None, None)
    """
    from ..model.records import base_road_of, joint_geometry, joint_inputs_of

    p = {k: v for k, v in params.items() if k not in ("base_road", "no_time_domain")}
    geo, vk = joint_inputs_of(dict(p))
    _, tire = joint_geometry(p.get("slab_length", 4.5), p.get("joint_width", 0.010),
                             p.get("fault", 0.0), p.get("pattern", "staircase"),
                             contact_length=p.get("contact_length"),
                             tire_pressure=p.get("tire_pressure"),
                             wheel_load=p.get("wheel_load"), tire_width=p.get("tire_width"),
                             tire_radius=p.get("tire_radius"))
    tire_d = None if tire is None else {"tire_pressure": tire.tire_pressure,
                                        "wheel_load": tire.wheel_load,
                                        "tire_width": tire.tire_width}
    spec = params.get("base_road")
    base = None if spec is None else base_road_of(spec, "--base-road")
    return geo, {**vk, "base": base, "tire": tire_d}


def write_joint_workbook(path: str | os.PathLike[str], geometry: JointGeometry,
                         **kwargs: Any) -> None:
    """Write :func:`joint_workbook` to ``path`` atomically (``jointride joint --xlsx``).

    Parameters
    ----------
    path : path-like
        The ``.xlsx`` file; its directory must exist.
    geometry : JointGeometry
        The case [m].
    **kwargs
        As :func:`joint_workbook` (vehicle, speeds [m/s], sigma_j0 [m/s^3], beta,
        base, tire, n_rows).

    Returns
    -------
    None
    """
    import io

    from ..atomic import atomic_write_bytes

    buffer = io.BytesIO()
    joint_workbook(geometry, **kwargs).save(buffer)
    atomic_write_bytes(path, buffer.getvalue())
