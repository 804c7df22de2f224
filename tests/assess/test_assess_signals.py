"""Tests of treadopt.assess.signals."""

import numpy as np
import pytest
from scipy import signal as sig

from treadopt.assess import signals as s
from treadopt.errors import InputError

FS = 200.0


def _tone(f, duration=20.0, amp=1.0):
    t = np.arange(int(duration * FS)) / FS
    return amp * np.sin(2 * np.pi * f * t)


def _designed_gain(f, low, high, order=4):
    # computed: forward-backward filtering squares |H| of the scipy design
    sos = sig.butter(order, [low, high], btype="bandpass", fs=FS, output="sos")
    _, h = sig.sosfreqz(sos, worN=[f], fs=FS)
    return abs(h[0]) ** 2


@pytest.mark.parametrize("f", [3.0, 0.1, 30.0])
def test_bandpass_gain_as_designed(f):
    x = _tone(f, duration=60.0)
    y = s.butter_bandpass(x, FS, 0.5, 10.0)
    mid = slice(len(x) // 4, 3 * len(x) // 4)  # away from the edge transients
    gain = np.max(np.abs(y[mid]))
    assert gain == pytest.approx(_designed_gain(f, 0.5, 10.0), abs=2e-3)


def test_bandpass_passes_3hz_rejects_0p1_and_30hz():
    # GB/T 5599-2019 bogie-stability band 0.5-10 Hz; computed gains of the 4th-order design
    assert _designed_gain(3.0, 0.5, 10.0) > 0.99
    assert _designed_gain(0.1, 0.5, 10.0) < 1e-4
    assert _designed_gain(30.0, 0.5, 10.0) < 1e-3
    mid = slice(2000, 10000)
    assert np.max(np.abs(s.butter_bandpass(_tone(3.0, 60), FS, 0.5, 10)[mid])) > 0.99
    assert np.max(np.abs(s.butter_bandpass(_tone(0.1, 60), FS, 0.5, 10)[mid])) < 1e-3
    assert np.max(np.abs(s.butter_bandpass(_tone(30.0, 60), FS, 0.5, 10)[mid])) < 1e-3


def test_lowpass_20hz():
    # computed: |H(f)|^2 of the digital 4th-order design (bilinear, so below the
    # analog 1/(1+(f/fc)^8) near Nyquist); -6 dB at the 20 Hz cut-off
    sos = sig.butter(4, 20.0, fs=FS, output="sos")
    _, h = sig.sosfreqz(sos, worN=[5.0, 20.0, 60.0], fs=FS)
    assert abs(h[1]) ** 2 == pytest.approx(0.5, rel=1e-6)
    mid = slice(1000, 3000)
    for f, gain in zip((5.0, 60.0), np.abs(h[[0, 2]]) ** 2, strict=True):
        y = s.butter_lowpass(_tone(f), FS, 20.0)
        assert np.max(np.abs(y[mid])) == pytest.approx(gain, rel=0.02, abs=1e-6)
    assert np.abs(h[2]) ** 2 < 1e-4


def test_filter_errors():
    with pytest.raises(InputError, match="cutoff_hz"):
        s.butter_lowpass(_tone(1.0), FS, 150.0)
    with pytest.raises(InputError, match="low_hz"):
        s.butter_bandpass(_tone(1.0), FS, 10.0, 0.5)
    with pytest.raises(InputError, match="samples"):
        s.butter_bandpass(np.ones(10), FS, 0.5, 10.0)
    with pytest.raises(InputError, match="sample_rate_hz"):
        s.butter_lowpass(_tone(1.0), -1.0, 20.0)
    with pytest.raises(InputError, match="NaN"):
        s.rms(np.array([1.0, np.nan]))


def test_rms_of_sine():
    # computed: RMS of A sin = A / sqrt(2)
    assert s.rms(_tone(2.0, amp=3.0)) == pytest.approx(3.0 / np.sqrt(2), rel=1e-9)


def test_sliding_mean_distance():
    d = np.linspace(0.0, 100.0, 2001)  # 0.05 m steps
    ramp = 2.0 * d + 1.0
    out = s.sliding_mean_distance(ramp, d, 2.0)
    inner = (d > 1.0) & (d < 99.0)
    # computed: the centred mean of a linear function is the function itself
    np.testing.assert_allclose(out[inner], ramp[inner], rtol=1e-12)
    wave = np.sin(2 * np.pi * d / 2.0)
    # computed: a 2 m mean cancels a 2 m wavelength exactly (trapezoid error only)
    assert np.max(np.abs(s.sliding_mean_distance(wave, d, 2.0)[inner])) < 1e-3
    with pytest.raises(InputError, match="distance"):
        s.sliding_mean_distance(ramp, d[::-1], 2.0)


def test_block_mean_distance():
    d = np.linspace(0.0, 10.0, 1001)
    x = np.where(d < 4.0, 1.0, 3.0)
    out = s.block_mean_distance(x, d, 2.0)
    # computed: blocks [0,2),[2,4) -> 1, [4,6)... -> 3 (exact up to the trapezoid at the step)
    np.testing.assert_allclose(out, [1, 1, 3, 3, 3], atol=0.02)
    with pytest.raises(InputError, match="step_m"):
        s.block_mean_distance(x, d, 20.0)


def test_processing_statistic_percentile():
    d = np.linspace(0.0, 1000.0, 100001)
    x = np.linspace(-1.0, 1.0, d.size)
    raw = s.RAW.statistic(x, 100.0, d)
    assert raw == pytest.approx(1.0)
    # computed: 99.85 % percentile of a uniform ramp on [-1, 1] is 0.997
    p = s.SignalProcessing("p", percentile=99.85).statistic(x, 100.0, d, signed=False)
    assert p == pytest.approx(0.997, abs=1e-6)
    with pytest.raises(InputError, match="processing"):
        s.processing_preset("nonsense")
    assert s.processing_preset("EN14363").lowpass_hz == 20.0


def test_half_cycle_peaks_and_runs():
    t = np.arange(0, 2.0, 0.001)
    x = np.sin(2 * np.pi * 2 * t + 0.1) * np.where(t < 1.0, 1.0, 2.0)
    peaks = s.half_cycle_peaks(x)
    # computed: 2 Hz over 2 s -> 8 half cycles (+1 partial), amplitudes 1 then 2
    assert peaks.size == 9
    assert peaks[1] == pytest.approx(1.0, abs=1e-4)
    assert peaks[-2] == pytest.approx(2.0, abs=1e-4)
    assert s.longest_run(np.array([1, 1, 0, 1, 1, 1, 0], bool)) == 3
    assert s.longest_run(np.zeros(4, bool)) == 0
