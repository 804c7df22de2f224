"""Signal processing used by the assessment indices.

Zero-phase Butterworth filters, RMS, distance-based sliding means and block
means, percentile statistics and half-cycle peak detection.  Every function
takes plain numpy arrays with time along axis 0 and a sample rate in Hz.

References
----------
.. [1] EN 14363:2016, Railway applications - Testing and simulation for the
   acceptance of running characteristics of railway vehicles (signal
   processing: 20 Hz low-pass, 2 m sliding mean, 0.15 / 99.85 % percentiles).
.. [2] UIC 518 (2009), Testing and approval of railway vehicles from the point
   of view of their dynamic behaviour.
.. [3] GB/T 5599-2019, Specification for dynamic performance assessment and
   testing verification of rolling stock.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal as _sig

from treadopt.errors import InputError

__all__ = [
    "SignalProcessing",
    "RAW",
    "EN14363",
    "GBT5599",
    "processing_preset",
    "check_signal",
    "check_sample_rate",
    "butter_lowpass",
    "butter_bandpass",
    "rms",
    "sliding_mean_distance",
    "block_mean_distance",
    "half_cycle_peaks",
    "longest_run",
]


def check_sample_rate(sample_rate_hz: float) -> float:
    """Return ``sample_rate_hz`` as float, or raise InputError if not > 0 and finite."""
    fs = float(sample_rate_hz)
    if not np.isfinite(fs) or fs <= 0.0:
        raise InputError("sample_rate_hz", sample_rate_hz, "finite and > 0 Hz")
    return fs


def check_signal(x: object, name: str, min_samples: int = 2) -> np.ndarray:
    """Return ``x`` as a float array with time along axis 0.

    Raises InputError if it is empty, too short or holds NaN/inf values.
    """
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        raise InputError(name, x, "an array with time along axis 0")
    if arr.shape[0] < min_samples:
        raise InputError(name, f"array of {arr.shape[0]} samples", f">= {min_samples} samples")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, "array with NaN/inf", "finite values only")
    return arr


def _filtfilt(
    sos: np.ndarray, x: np.ndarray, name: str, padtype: str = "odd", padlen: int | None = None
) -> np.ndarray:
    minimum = 3 * (2 * len(sos) + 1)
    if x.shape[0] <= minimum:
        raise InputError(
            name,
            f"array of {x.shape[0]} samples",
            f"> {minimum} samples for this zero-phase filter",
        )
    padlen = minimum if padlen is None else min(max(padlen, minimum), x.shape[0] - 1)
    return _sig.sosfiltfilt(sos, x, axis=0, padtype=padtype, padlen=padlen)


def butter_lowpass(
    x: np.ndarray, sample_rate_hz: float, cutoff_hz: float, order: int = 4
) -> np.ndarray:
    """Zero-phase Butterworth low-pass filter along axis 0.

    Parameters
    ----------
    x : array, time along axis 0, any unit.
    sample_rate_hz : float, Hz.
    cutoff_hz : float, -3 dB frequency of the single pass, Hz (< Nyquist).
    order : int, order of the single-pass design; the forward-backward pass
        squares the magnitude response (effective order ``2*order``, -6 dB at
        ``cutoff_hz``) and cancels the phase.

    References
    ----------
    .. [1] EN 14363:2016, 20 Hz low-pass of wheel-rail forces.
    """
    fs = check_sample_rate(sample_rate_hz)
    if not 0.0 < cutoff_hz < fs / 2:
        raise InputError("cutoff_hz", cutoff_hz, f"0 < cutoff < Nyquist = {fs / 2:g} Hz")
    sos = _sig.butter(order, cutoff_hz, btype="lowpass", fs=fs, output="sos")
    return _filtfilt(sos, check_signal(x, "x"), "x")


def butter_bandpass(
    x: np.ndarray, sample_rate_hz: float, low_hz: float, high_hz: float, order: int = 4
) -> np.ndarray:
    """Zero-phase Butterworth band-pass filter along axis 0.

    Parameters
    ----------
    x : array, time along axis 0, any unit.
    sample_rate_hz : float, Hz.
    low_hz, high_hz : float, band edges (-3 dB of the single pass), Hz.
    order : int, order of the single-pass low-pass prototype (the band-pass
        has ``2*order`` poles; forward-backward filtering squares the
        magnitude, so the edges are at -6 dB and the phase is zero).  The
        signal is extended at both ends by even reflection over
        ``3 / low_hz`` seconds (or the whole signal if shorter).

    References
    ----------
    .. [1] GB/T 5599-2019, bogie lateral stability: side-frame lateral
       acceleration band-passed 0.5-10 Hz.
    """
    fs = check_sample_rate(sample_rate_hz)
    if not 0.0 < low_hz < high_hz < fs / 2:
        raise InputError(
            "low_hz, high_hz", (low_hz, high_hz), f"0 < low < high < Nyquist = {fs / 2:g} Hz"
        )
    sos = _sig.butter(order, [low_hz, high_hz], btype="bandpass", fs=fs, output="sos")
    # Oscillatory signals: an even extension over ~3 periods of the low edge keeps
    # the mean (an odd one adds a step of 2 x[end]) and lets the slow poles settle.
    padlen = int(round(3.0 * fs / low_hz))
    return _filtfilt(sos, check_signal(x, "x"), "x", padtype="even", padlen=padlen)


def rms(x: np.ndarray) -> np.ndarray:
    """Root mean square along axis 0: ``sqrt(sum(x_i**2) / n)``.

    References
    ----------
    .. [1] UIC 518 (2009); the paper's Eq. for the wheelset lateral
       acceleration RMS (printed without the 1/n, see
       :func:`treadopt.assess.stability.wheelset_acceleration_rms`).
    """
    arr = check_signal(x, "x", min_samples=1)
    return np.sqrt(np.mean(arr**2, axis=0))


def _check_distance(distance: np.ndarray, n: int) -> np.ndarray:
    d = check_signal(distance, "distance")
    if d.ndim != 1 or d.shape[0] != n:
        raise InputError("distance", f"shape {d.shape}", f"1-D with {n} samples like the signal")
    if np.any(np.diff(d) <= 0.0):
        raise InputError("distance", "non-increasing array", "strictly increasing (speed > 0)")
    return d


def sliding_mean_distance(x: np.ndarray, distance: np.ndarray, window_m: float) -> np.ndarray:
    """Centred sliding mean over a distance window (EN 14363 "2 m mean").

    The mean of ``x`` over ``[d - window/2, d + window/2]`` is evaluated at
    every sample from the trapezoidal running integral over distance, so it
    works for non-uniform speed.  Near both ends the window is truncated to
    the available data.

    Parameters
    ----------
    x : array (n, ...), any unit.
    distance : array (n,), m, strictly increasing.
    window_m : float, window length, m (> 0).

    References
    ----------
    .. [1] EN 14363:2016, sliding mean over 2 m of track for forces and Y/Q.
    """
    arr = check_signal(x, "x")
    d = _check_distance(distance, arr.shape[0])
    if not window_m > 0.0:
        raise InputError("window_m", window_m, "> 0 m")
    flat = arr.reshape(arr.shape[0], -1)
    seg = 0.5 * (flat[1:] + flat[:-1]) * np.diff(d)[:, None]
    integral = np.vstack([np.zeros((1, flat.shape[1])), np.cumsum(seg, axis=0)])
    lo = np.clip(d - window_m / 2, d[0], d[-1])
    hi = np.clip(d + window_m / 2, d[0], d[-1])
    out = np.empty_like(flat)
    for j in range(flat.shape[1]):
        out[:, j] = (np.interp(hi, d, integral[:, j]) - np.interp(lo, d, integral[:, j])) / (
            hi - lo
        )
    return out.reshape(arr.shape)


def block_mean_distance(x: np.ndarray, distance: np.ndarray, step_m: float) -> np.ndarray:
    """Means of ``x`` over consecutive, non-overlapping distance blocks.

    This is our reading of the "2 m spatial grid" of the GB/T 5599-2019
    post-processing: the signal is averaged over
    each ``step_m`` of track; a trailing partial block is dropped.

    Parameters
    ----------
    x : array (n, ...), any unit.
    distance : array (n,), m, strictly increasing.
    step_m : float, block length, m (> 0, shorter than the signal).

    Returns
    -------
    array (n_blocks, ...)

    References
    ----------
    .. [1] GB/T 5599-2019 (post-processing as done by a public post-processor,
       ``analyze_gbt5599.py``, repository not identified; the standard text
       itself was not available).
    """
    arr = check_signal(x, "x")
    d = _check_distance(distance, arr.shape[0])
    length = d[-1] - d[0]
    if not 0.0 < step_m <= length:
        raise InputError("step_m", step_m, f"0 < step <= signal length {length:g} m")
    n_blocks = int(np.floor(length / step_m + 1e-9))
    edges = d[0] + step_m * np.arange(n_blocks + 1)
    flat = arr.reshape(arr.shape[0], -1)
    seg = 0.5 * (flat[1:] + flat[:-1]) * np.diff(d)[:, None]
    integral = np.vstack([np.zeros((1, flat.shape[1])), np.cumsum(seg, axis=0)])
    out = np.empty((n_blocks, flat.shape[1]))
    for j in range(flat.shape[1]):
        out[:, j] = np.diff(np.interp(edges, d, integral[:, j])) / step_m
    return out.reshape((n_blocks,) + arr.shape[1:])


@dataclass(frozen=True)
class SignalProcessing:
    """How a force/ratio signal is reduced to one assessed value.

    Attributes
    ----------
    name : str, label.
    lowpass_hz : float or None, zero-phase 4th-order Butterworth low-pass, Hz.
    window_m : float or None, distance window, m.
    window_mode : "sliding" (centred sliding mean, EN 14363) or "block"
        (consecutive block means, GB/T 5599 2 m grid).
    percentile : float or None, percentile in % (e.g. 99.85); None = maximum.

    Notes
    -----
    For a signed quantity the statistic is ``max(|P(100-p)|, |P(p)|)`` (both
    tails, as EN 14363 evaluates 0.15 % and 99.85 %); for a one-sided
    quantity (wheel unloading) it is ``P(p)``.  With ``percentile=None`` it is
    the maximum of ``|x|`` (or of ``x``).
    """

    name: str
    lowpass_hz: float | None = None
    window_m: float | None = None
    window_mode: str = "sliding"
    percentile: float | None = None

    def __post_init__(self) -> None:
        if self.window_mode not in ("sliding", "block"):
            raise InputError("window_mode", self.window_mode, '"sliding" or "block"')
        if self.percentile is not None and not 50.0 < self.percentile <= 100.0:
            raise InputError("percentile", self.percentile, "50 < p <= 100 %")
        if self.window_m is not None and not self.window_m > 0.0:
            raise InputError("window_m", self.window_m, "> 0 m")
        if self.lowpass_hz is not None and not self.lowpass_hz > 0.0:
            raise InputError("lowpass_hz", self.lowpass_hz, "> 0 Hz")

    def describe(self) -> str:
        """The statistic in words, for tables and captions.

        E.g. ``"99.85 % quantile of 2 m block means"`` (GB/T 5599) or
        ``"maximum of the raw samples"`` (no processing).
        """
        what = ("the raw samples" if self.lowpass_hz is None
                else f"the {self.lowpass_hz:g} Hz low-pass filtered signal")
        if self.window_m is not None:
            kind = "block" if self.window_mode == "block" else "sliding"
            what = f"{self.window_m:g} m {kind} means" + (
                "" if self.lowpass_hz is None else " of " + what)
        if self.percentile is None:
            return f"maximum of {what}"
        return f"{self.percentile:g} % quantile of {what}"

    def condition(
        self, x: np.ndarray, sample_rate_hz: float, distance: np.ndarray | None
    ) -> np.ndarray:
        """Apply the low-pass and distance window; returns the processed signal."""
        arr = check_signal(x, "x")
        if self.lowpass_hz is not None:
            fs = check_sample_rate(sample_rate_hz)
            if self.lowpass_hz < fs / 2:  # else nothing above the cut-off is sampled
                arr = butter_lowpass(arr, fs, self.lowpass_hz)
        if self.window_m is not None:
            if distance is None:
                raise InputError("distance", None, f"a distance array for {self.name} processing")
            if self.window_mode == "sliding":
                arr = sliding_mean_distance(arr, distance, self.window_m)
            else:
                arr = block_mean_distance(arr, distance, self.window_m)
        return arr

    def statistic(
        self,
        x: np.ndarray,
        sample_rate_hz: float,
        distance: np.ndarray | None = None,
        signed: bool = True,
    ) -> np.ndarray:
        """Assessed value along axis 0 (one per remaining channel).

        ``signed=True``: both tails of a signed quantity, returned as a
        magnitude; ``signed=False``: upper tail of a one-sided quantity.
        """
        arr = self.condition(x, sample_rate_hz, distance)
        if self.percentile is None:
            return np.max(np.abs(arr), axis=0) if signed else np.max(arr, axis=0)
        upper = np.percentile(arr, self.percentile, axis=0)
        if not signed:
            return upper
        lower = np.percentile(arr, 100.0 - self.percentile, axis=0)
        return np.maximum(np.abs(upper), np.abs(lower))


#: No processing: maximum of the instantaneous values (the paper's "max").
RAW = SignalProcessing("raw")
#: EN 14363 / UIC 518: 20 Hz low-pass, 2 m sliding mean, 99.85 % percentile.
EN14363 = SignalProcessing("en14363", lowpass_hz=20.0, window_m=2.0, percentile=99.85)
#: GB/T 5599-2019 as a public post-processor applies it: 2 m grid, 99.85 %.
GBT5599 = SignalProcessing("gbt5599", window_m=2.0, window_mode="block", percentile=99.85)

_PRESETS = {p.name: p for p in (RAW, EN14363, GBT5599)}


def processing_preset(processing: str | SignalProcessing) -> SignalProcessing:
    """Return a :class:`SignalProcessing` from a preset name or an instance."""
    if isinstance(processing, SignalProcessing):
        return processing
    try:
        return _PRESETS[str(processing).lower()]
    except KeyError:
        raise InputError("processing", processing, f"one of {sorted(_PRESETS)}") from None


def half_cycle_peaks(x: np.ndarray) -> np.ndarray:
    """Peak magnitude of every half-cycle of a zero-mean oscillation.

    A half-cycle is a run of samples of one sign between zero crossings; its
    peak is the largest ``|x|`` in the run.  Exact zeros join the preceding
    run.

    Parameters
    ----------
    x : array (n,), any unit.

    Returns
    -------
    array (n_half_cycles,), same unit, non-negative.
    """
    arr = check_signal(x, "x", min_samples=1)
    if arr.ndim != 1:
        raise InputError("x", f"shape {arr.shape}", "1-D")
    sign = np.sign(arr)
    # carry the previous sign through exact zeros
    nz = np.flatnonzero(sign)
    if nz.size == 0:
        return np.zeros(0)
    idx = np.maximum.accumulate(np.where(sign != 0, np.arange(arr.size), 0))
    sign = sign[idx]
    sign[: nz[0]] = sign[nz[0]]
    starts = np.concatenate([[0], np.flatnonzero(np.diff(sign) != 0) + 1])
    return np.maximum.reduceat(np.abs(arr), starts)


def longest_run(mask: np.ndarray) -> int:
    """Length of the longest run of consecutive True values in a 1-D mask."""
    m = np.asarray(mask, dtype=bool)
    if m.size == 0 or not m.any():
        return 0
    padded = np.concatenate([[False], m, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return int(np.max(edges[1::2] - edges[::2]))
