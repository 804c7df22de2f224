"""Lateral running-stability indices: wheelset acceleration RMS and bogie stability.

References
----------
.. [1] UIC 518 (2009) / the paper section 5.3: RMS of the wheelset lateral
   acceleration over the test section, limit 5 m/s^2.
.. [2] GB/T 5599-2019: bogie lateral stability of freight wagons, side-frame
   lateral acceleration band-passed 0.5-10 Hz, unstable when its peaks reach
   8 m/s^2 six or more consecutive times (8 m/s^2 as the paper applies it,
   section 5.3; the standard's freight value itself was not read).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from treadopt.assess._result import channel, sample_rate, section_slice
from treadopt.assess.signals import (
    butter_bandpass,
    check_sample_rate,
    check_signal,
    half_cycle_peaks,
    longest_run,
    rms,
)
from treadopt.errors import InputError

__all__ = [
    "WHEELSET_ACCELERATION_RMS_LIMIT",
    "BOGIE_ACCELERATION_LIMIT",
    "BOGIE_CONSECUTIVE_PEAKS",
    "BOGIE_BAND_HZ",
    "BOGIE_FILTER_ORDER",
    "BogieStability",
    "wheelset_acceleration_rms",
    "wheelset_acceleration_rms_from_result",
    "bogie_lateral_stability",
    "bogie_lateral_stability_from_result",
]

#: UIC 518 limit of the wheelset lateral acceleration RMS quoted by the paper, m/s^2.
WHEELSET_ACCELERATION_RMS_LIMIT = 5.0
#: GB/T 5599-2019 side-frame lateral acceleration limit for freight bogies, m/s^2.
BOGIE_ACCELERATION_LIMIT = 8.0
#: Number of consecutive peaks at or above the limit that means hunting.
BOGIE_CONSECUTIVE_PEAKS = 6
#: Pass band of the bogie criterion, Hz.
BOGIE_BAND_HZ = (0.5, 10.0)
#: Order of the Butterworth prototype (band-pass with 8 poles, applied forward-backward).
BOGIE_FILTER_ORDER = 4


def wheelset_acceleration_rms(acceleration: np.ndarray) -> np.ndarray:
    """RMS of the wheelset lateral acceleration over the section, per wheelset.

    ``a_rms = sqrt(sum(a_i^2) / n)``.  The paper prints
    ``(a_1^2 + ... + a_n^2)^0.5`` without the 1/n; that grows with the number
    of samples (a 600 m run at 200 Hz would give ~ 70 x the RMS) and cannot be
    compared with a 5 m/s^2 limit, so it is a typo for the RMS.

    Parameters
    ----------
    acceleration : array (n,) or (n, n_wheelsets), m/s^2.

    Returns
    -------
    array (n_wheelsets,) or float, m/s^2.  Limit 5 m/s^2
    (:data:`WHEELSET_ACCELERATION_RMS_LIMIT`).

    References
    ----------
    .. [1] UIC 518 (2009), as quoted by the paper section 5.3.
    """
    return rms(acceleration)


def wheelset_acceleration_rms_from_result(
    result: object, section: tuple[float, float] | None = None
) -> float:
    """Largest wheelset lateral acceleration RMS of a result, m/s^2 (paper f1).

    Uses channel ``wheelset_lateral_acceleration`` (n, n_wheelsets).

    References
    ----------
    .. [1] UIC 518 (2009); the paper Eq. 20, f1 = max over wheelsets.
    """
    sl = section_slice(result, section)
    acc = channel(result, "wheelset_lateral_acceleration", ndim=2)[sl]
    return float(np.max(wheelset_acceleration_rms(acc)))


@dataclass(frozen=True)
class BogieStability:
    """Result of the bogie lateral stability check.

    Attributes
    ----------
    max_peak : float, largest half-cycle peak of the filtered acceleration, m/s^2.
    longest_run : int, most consecutive half-cycle peaks >= the limit.
    limit : float, acceleration limit, m/s^2.
    n_consecutive : int, run length that means instability.
    stable : bool, ``longest_run < n_consecutive``.
    """

    max_peak: float
    longest_run: int
    limit: float
    n_consecutive: int
    stable: bool


def bogie_lateral_stability(
    acceleration: np.ndarray,
    sample_rate_hz: float,
    limit: float = BOGIE_ACCELERATION_LIMIT,
    n_consecutive: int = BOGIE_CONSECUTIVE_PEAKS,
    band_hz: tuple[float, float] = BOGIE_BAND_HZ,
    order: int = BOGIE_FILTER_ORDER,
) -> BogieStability:
    """Bogie lateral stability of a freight bogie (GB/T 5599-2019).

    The side-frame lateral acceleration is band-passed 0.5-10 Hz (zero-phase
    Butterworth, 4th-order prototype, i.e. 8 poles, forward-backward).  Its
    peaks are the peak magnitudes of each half-cycle between zero crossings,
    so a positive and the following negative peak are consecutive.  The
    bogie is unstable if ``n_consecutive`` (6) or more consecutive peaks
    reach or exceed ``limit`` (8 m/s^2).

    Parameters
    ----------
    acceleration : array (n,) or (n, k), m/s^2 (k measuring points are
        assessed separately; the worst is returned).
    sample_rate_hz : float, Hz.
    limit : float, m/s^2.
    n_consecutive : int.
    band_hz : (low, high), Hz.
    order : int, Butterworth prototype order.

    Returns
    -------
    BogieStability

    References
    ----------
    .. [1] GB/T 5599-2019, freight bogie lateral stability (the paper section
       5.3 applies it to the side frames).
    """
    fs = check_sample_rate(sample_rate_hz)
    a = check_signal(acceleration, "acceleration")
    if not limit > 0:
        raise InputError("limit", limit, "> 0 m/s^2")
    if int(n_consecutive) != n_consecutive or n_consecutive < 1:
        raise InputError("n_consecutive", n_consecutive, "integer >= 1")
    filtered = butter_bandpass(a, fs, band_hz[0], band_hz[1], order=order)
    flat = filtered.reshape(filtered.shape[0], -1)
    max_peak, run = 0.0, 0
    for j in range(flat.shape[1]):
        peaks = half_cycle_peaks(flat[:, j])
        if peaks.size:
            max_peak = max(max_peak, float(peaks.max()))
            run = max(run, longest_run(peaks >= limit))
    return BogieStability(max_peak, run, float(limit), int(n_consecutive), run < n_consecutive)


def bogie_lateral_stability_from_result(
    result: object, section: tuple[float, float] | None = None, **kwargs
) -> BogieStability:
    """Bogie lateral stability of all side frames of a result (worst side frame).

    Uses channel ``sideframe_lateral_acceleration`` (n, n_bogies, 2); keyword
    arguments go to :func:`bogie_lateral_stability`.

    References
    ----------
    .. [1] GB/T 5599-2019; the paper section 5.3 / 5.4 (Figs. 12, 17).
    """
    sl = section_slice(result, section)
    acc = channel(result, "sideframe_lateral_acceleration", ndim=3)[sl]
    return bogie_lateral_stability(acc, sample_rate(result), **kwargs)
