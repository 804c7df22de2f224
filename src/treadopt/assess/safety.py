"""Running-safety indices and limits: Q/P, wheel unloading, axle lateral force.

Sign convention (docs/conventions.md): ``wheel_lateral_force`` Q is the force
of the wheel on its rail, positive toward the field side of that rail.  The
left rail's field side is +y (track frame, positive to the left) and the
right rail's is -y, so the lateral force of wheelset i on the track is

    H_y = Q_left - Q_right    (track frame, positive to the left),

and the axle (wheelset) lateral force is ``H = |Q_left - Q_right|``, the
paper's ``|Q_r - Q_l|`` (Eq. 20, f5).  In a curve both wheels of a leading
wheelset push the track outward (flange force on the outer rail toward its
field side, creep force of the inner wheel toward its gauge side), so the two
contributions add.

References
----------
.. [1] GB/T 5599-2019, Specification for dynamic performance assessment and
   testing verification of rolling stock (limits; the standard's text was
   not available: values as the paper states them or as read by a public
   GB/T 5599-2019 post-processor, ``analyze_gbt5599.py``, repository not
   identified).
.. [2] EN 14363:2016 / UIC 518 (2009): processing of Y/Q and sum Y (as
   quoted by the GENSYS course "Acceptance test according to UIC 518 and
   EN 14363").
"""

from __future__ import annotations

import numpy as np

from treadopt.assess._result import (
    channel,
    distance,
    sample_rate,
    section_slice,
    static_wheel_load,
)
from treadopt.assess.signals import SignalProcessing, check_signal, processing_preset
from treadopt.errors import InputError

__all__ = [
    "GRAVITY",
    "static_axle_load",
    "derailment_coefficient",
    "wheel_unloading_ratio",
    "axle_lateral_force",
    "derailment_coefficient_limit",
    "wheel_unloading_limit",
    "axle_lateral_force_limit",
    "prudhomme_limit",
    "nadal_limit",
    "derailment_coefficient_from_result",
    "wheel_unloading_ratio_from_result",
    "axle_lateral_force_from_result",
]

#: Gravity used for static loads, m/s^2 (rounded; our choice, which gives the
#: paper's wagon P0 = 59.74 kN).
GRAVITY = 9.81


def static_axle_load(total_mass: float, n_axles: int = 4, gravity: float = GRAVITY) -> float:
    """Static axle load P0 = m g / n_axles, N.

    Parameters
    ----------
    total_mass : float, vehicle mass, kg (> 0).
    n_axles : int, number of axles (> 0).
    gravity : float, m/s^2.

    References
    ----------
    .. [1] Computed: the paper's wagon, 24 357 kg (its Table 2), gives
       P0 = 59.74 kN per axle.
    """
    if not total_mass > 0:
        raise InputError("total_mass", total_mass, "> 0 kg")
    if int(n_axles) != n_axles or n_axles < 1:
        raise InputError("n_axles", n_axles, "integer >= 1")
    return float(total_mass) * gravity / n_axles


def derailment_coefficient(lateral_force: np.ndarray, vertical_force: np.ndarray) -> np.ndarray:
    """Derailment coefficient Q/P of every wheel and sample (signed).

    Parameters
    ----------
    lateral_force : array (n, ...), Q, N, positive toward the field side.
    vertical_force : array (n, ...), P, N (>= 0).

    Returns
    -------
    array like the inputs.  A wheel with no vertical load (P <= 0, lift-off)
    and no lateral force gets 0; one with P <= 0 but Q != 0 gets +-inf, so
    any limit check fails instead of hiding a NaN.

    References
    ----------
    .. [1] GB/T 5599-2019, derailment coefficient Q/P (the paper, Eq. 20 f3,
       uses max(|Q_l/P_l|, |Q_r/P_r|)).
    """
    q = check_signal(lateral_force, "lateral_force", min_samples=1)
    p = check_signal(vertical_force, "vertical_force", min_samples=1)
    if q.shape != p.shape:
        raise InputError(
            "vertical_force", f"shape {p.shape}", f"shape {q.shape} like lateral_force"
        )
    loaded = p > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(loaded, q / np.where(loaded, p, 1.0), np.sign(q) * np.inf)
    return np.where(~loaded & (q == 0.0), 0.0, ratio)


def wheel_unloading_ratio(vertical_force: np.ndarray, static_load: np.ndarray) -> np.ndarray:
    """Wheel unloading ratio dP/P = (P0 - P) / P0 of every wheel and sample.

    Parameters
    ----------
    vertical_force : array (n, n_wheelsets, 2), P, N.
    static_load : array (n_wheelsets, 2) static wheel loads, N; P0 is their
        mean per axle (the mean static wheel load of the axle).

    Returns
    -------
    array (n, n_wheelsets, 2); positive = unloaded, 1 = lifted off.

    References
    ----------
    .. [1] GB/T 5599-2019, 轮重减载率 dP/P with P the mean static wheel load of
       the axle (the paper section 5.4).
    """
    p = check_signal(vertical_force, "vertical_force", min_samples=1)
    p0 = np.asarray(static_load, dtype=float)
    if p.ndim != 3 or p.shape[2] != 2 or p0.shape != p.shape[1:]:
        raise InputError(
            "vertical_force, static_load",
            (p.shape, p0.shape),
            "(n, n_wheelsets, 2) and (n_wheelsets, 2)",
        )
    if np.any(p0 <= 0) or not np.all(np.isfinite(p0)):
        raise InputError("static_load", p0, "finite loads > 0 N")
    p0_axle = p0.mean(axis=1)[None, :, None]
    return (p0_axle - p) / p0_axle


def axle_lateral_force(lateral_force: np.ndarray) -> np.ndarray:
    """Signed lateral force of each wheelset on the track, Q_left - Q_right, N.

    Parameters
    ----------
    lateral_force : array (n, n_wheelsets, 2), Q, N, positive toward the
        field side of each rail (index 0 left, 1 right).

    Returns
    -------
    array (n, n_wheelsets), track frame, positive to the left.  The axle
    lateral force of GB/T 5599 (the paper's f5) is its magnitude.

    References
    ----------
    .. [1] GB/T 5599-2019, 轮轴横向力 H (the paper, Eq. 20 f5 = max|Q_r - Q_l|).
    """
    q = check_signal(lateral_force, "lateral_force", min_samples=1)
    if q.ndim != 3 or q.shape[2] != 2:
        raise InputError("lateral_force", f"shape {q.shape}", "(n, n_wheelsets, 2)")
    return q[:, :, 0] - q[:, :, 1]


def derailment_coefficient_limit(curve_radius: float = np.inf) -> float:
    """GB/T 5599-2019 limit of Q/P for a curve radius, m (inf = straight).

    0.8 on straight track and for R > 400 m; 0.9 for 250 m <= R <= 400 m.

    References
    ----------
    .. [1] GB/T 5599-2019, derailment coefficient limits (single source: the
       public post-processor named in the module references).
    """
    r = abs(float(curve_radius))
    if r > 400.0:
        return 0.8
    if r >= 250.0:
        return 0.9
    raise InputError("curve_radius", curve_radius, ">= 250 m (limits tabulated for R >= 250 m)")


#: Highest speed [m/s] for which GB/T 5599-2019 tabulates the dP/P limit 0.65 (160 km/h).
WHEEL_UNLOADING_LIMIT_MAX_SPEED = 160.0 / 3.6


def wheel_unloading_limit(speed: float | None = None) -> float:
    """GB/T 5599-2019 limit of dP/P: 0.65 for speeds up to 160 km/h.

    Parameters
    ----------
    speed : float or None, m/s; the limit is tabulated for v <= 160 km/h.

    References
    ----------
    .. [1] GB/T 5599-2019; the paper section 5.4 (dP/P <= 0.65).
    """
    if speed is not None and not 0.0 <= speed <= WHEEL_UNLOADING_LIMIT_MAX_SPEED + 1e-9:
        raise InputError("speed", speed, "0..44.44 m/s (limit 0.65 tabulated for <= 160 km/h)")
    return 0.65


def axle_lateral_force_limit(axle_load: float) -> float:
    """GB/T 5599-2019 axle lateral force limit H = 15 kN + P0/3, N.

    Parameters
    ----------
    axle_load : float, static axle load P0, N (> 0).

    References
    ----------
    .. [1] GB/T 5599-2019, axle lateral force limit (single source: the
       public post-processor named in the module references); the paper's
       wagon, P0 = 59.74 kN, gives 34.91 kN (the paper's normaliser 35 kN).
    """
    if not axle_load > 0 or not np.isfinite(axle_load):
        raise InputError("axle_load", axle_load, "finite and > 0 N")
    return 15.0e3 + float(axle_load) / 3.0


def prudhomme_limit(axle_load: float, alpha: float = 0.85) -> float:
    """Prud'homme track-shift limit (sum Y)_lim = alpha (10 kN + P0/3), N.

    Parameters
    ----------
    axle_load : float, static axle load P0, N (> 0).
    alpha : float, 0.85 for freight wagons, 1.0 for locomotives/coaches.

    References
    ----------
    .. [1] UIC 518 / EN 14363, track-shift force limit after Prud'homme
       (form and alpha not checked against the standards' text): the
       paper's wagon gives 0.85 (10 + 59.74/3) = 25.43 kN.
    """
    if not axle_load > 0 or not np.isfinite(axle_load):
        raise InputError("axle_load", axle_load, "finite and > 0 N")
    if not 0 < alpha <= 1:
        raise InputError("alpha", alpha, "0 < alpha <= 1")
    return alpha * (10.0e3 + float(axle_load) / 3.0)


def nadal_limit(flange_angle: float, friction: float = 0.3) -> float:
    """Nadal's flange-climb limit of the wheel force ratio Y/Q.

    ``(tan(gamma) - mu) / (1 + mu tan(gamma))``: above it the friction at
    the flange contact can no longer hold the wheel from climbing the rail
    (planar equilibrium at the flange contact, zero angle of attack; at
    small angles of attack the limit is conservative).

    Parameters
    ----------
    flange_angle : float, largest contact angle of the flange, rad
        (0 < gamma < pi/2; S1002, LMA and LM: 70 degrees).
    friction : float, flange friction coefficient mu (>= 0; default 0.3,
        dry rail; the limit falls as mu rises).

    Returns
    -------
    float, dimensionless (70 degrees, mu 0.3: 1.342).

    References
    ----------
    .. [1] M. J. Nadal, Locomotives a vapeur, Collection Encyclopedie
       Scientifique, Bibliotheque de Mecanique Appliquee et Genie, vol. 186,
       O. Doin, Paris, 1908.
    .. [2] B. Marquis, R. Greif, "Application of Nadal limit in the
       prediction of wheel climb derailment", Proc. ASME/ASCE/IEEE Joint
       Rail Conference, JRC2011-56064, 2011 (accuracy against angle of attack).
    """
    g = float(flange_angle)
    if not (np.isfinite(g) and 0.0 < g < np.pi / 2):
        raise InputError("flange_angle", flange_angle, "0 < angle < pi/2 rad")
    mu = float(friction)
    if not (np.isfinite(mu) and mu >= 0.0):
        raise InputError("friction", friction, ">= 0")
    t = np.tan(g)
    return float((t - mu) / (1.0 + mu * t))


def _assessed(
    x: np.ndarray, result: object, sl: slice, processing: SignalProcessing, signed: bool
) -> np.ndarray:
    d = distance(result)[sl]
    return processing.statistic(x, sample_rate(result), d, signed=signed)


def derailment_coefficient_from_result(
    result: object,
    processing: str | SignalProcessing = "gbt5599",
    section: tuple[float, float] | None = None,
) -> float:
    """Largest assessed |Q/P| over all wheels of a simulation result.

    Parameters
    ----------
    result : SimulationResult (channels ``wheel_lateral_force``,
        ``wheel_vertical_force``, shape (n, n_wheelsets, 2)).
    processing : "raw" (max of instantaneous values), "en14363" (20 Hz,
        2 m sliding mean, 99.85 %) or "gbt5599" (2 m blocks, 99.85 %).
    section : (x_start, x_end) distance range, m, or None for the whole run.

    References
    ----------
    .. [1] GB/T 5599-2019; EN 14363:2016 (processing).
    """
    proc = processing_preset(processing)
    sl = section_slice(result, section)
    q = channel(result, "wheel_lateral_force", ndim=3)[sl]
    p = channel(result, "wheel_vertical_force", ndim=3)[sl]
    ratio = derailment_coefficient(q, p)
    if not np.all(np.isfinite(ratio)):  # lateral force on a lifted wheel
        return float("inf")
    return float(np.max(_assessed(ratio, result, sl, proc, signed=True)))


def wheel_unloading_ratio_from_result(
    result: object,
    processing: str | SignalProcessing = "gbt5599",
    section: tuple[float, float] | None = None,
) -> float:
    """Largest assessed wheel unloading ratio dP/P over all wheels.

    Parameters as :func:`derailment_coefficient_from_result`; the upper tail
    of (P0 - P)/P0 is assessed.

    References
    ----------
    .. [1] GB/T 5599-2019, limit 0.65.
    """
    proc = processing_preset(processing)
    sl = section_slice(result, section)
    p = channel(result, "wheel_vertical_force", ndim=3)[sl]
    ratio = wheel_unloading_ratio(p, static_wheel_load(result))
    return float(np.max(_assessed(ratio, result, sl, proc, signed=False)))


def axle_lateral_force_from_result(
    result: object,
    processing: str | SignalProcessing = "gbt5599",
    section: tuple[float, float] | None = None,
) -> float:
    """Largest assessed axle lateral force H = |Q_left - Q_right| over the wheelsets, N.

    Parameters as :func:`derailment_coefficient_from_result`; the signed
    track-frame force is processed, then its magnitude assessed.

    References
    ----------
    .. [1] GB/T 5599-2019, limit 15 + P0/3 kN; EN 14363 (sum Y)2m.
    """
    proc = processing_preset(processing)
    sl = section_slice(result, section)
    h = axle_lateral_force(channel(result, "wheel_lateral_force", ndim=3)[sl])
    return float(np.max(_assessed(h, result, sl, proc, signed=True)))
