"""Tests of the GB/T 5599-2019 ride index."""

import numpy as np
import pytest

from treadopt.assess import ride_index
from treadopt.assess.ride import (
    ride_grade,
    ride_index_detail,
    ride_index_from_result,
    sperling_weighting,
)
from treadopt.errors import InputError

FS = 200.0


def _tone(amp, f, duration=30.0, phase=0.3):
    t = np.arange(int(duration * FS)) / FS
    return amp * np.sin(2 * np.pi * f * t + phase)


# computed from the GB/T 5599-2019 formula W = 3.57 (A^3 F(f)/f)^(1/10) for single
# sinusoids on an FFT bin (5 s window, 0.2 Hz bins), e.g. 3.57 * 0.325**0.1 = 3.1905
REFERENCE = [
    ("vertical", 1.0, 1.0, 3.1905),
    ("vertical", 0.5, 2.0, 2.7775),
    ("vertical", 1.0, 10.0, 3.2574),
    ("lateral", 1.0, 1.0, 3.4912),
    ("lateral", 0.5, 2.0, 3.0393),
    ("lateral", 1.0, 10.0, 3.4195),
]


@pytest.mark.parametrize(("direction", "amp", "f", "expected"), REFERENCE)
def test_single_sinusoid_reference(direction, amp, f, expected):
    assert ride_index(_tone(amp, f), FS, direction) == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize(("direction", "amp", "f", "expected"), REFERENCE)
def test_hann_window_leakage_factor(direction, amp, f, expected):
    # computed: Hann leaks A/2 into both neighbouring lines; W^10 ~ sum A^3 gives
    # (1 + 2/8)^(1/10) = 1.02257 for a tone on a bin (weights F/f nearly symmetric)
    w = ride_index(_tone(amp, f), FS, direction, window="hann")
    assert w / expected == pytest.approx(1.25**0.1, rel=2e-3)


def test_weighting_continuity_and_band():
    # jumps at the break points, computed from the GB/T 5599-2019 weighting F(f):
    # vertical 1.6 % at 5.9 Hz and 0 at 20 Hz; lateral 4.4 % at 5.4 Hz and 4.0 % at
    # 26 Hz (the lateral weighting is less continuous than the vertical one)
    jumps = {("vertical", 5.9): 0.0157, ("vertical", 20.0): 0.0,
             ("lateral", 5.4): -0.0445, ("lateral", 26.0): 0.04}  # fmt: skip
    for (direction, fb), jump in jumps.items():
        lo, hi = sperling_weighting(np.array([fb - 1e-9, fb + 1e-9]), direction)
        assert hi / lo - 1.0 == pytest.approx(jump, abs=1e-3)
    # outside 0.5-40 Hz the weighting is zero (band of GB/T 5599-2019)
    assert np.all(sperling_weighting(np.array([0.2, 45.0]), "lateral") == 0.0)
    # GB/T 5599-2019 F(f): vertical 0.325 f^2 at 2 Hz = 1.3; lateral 650/f^2 at 10 Hz = 6.5
    assert sperling_weighting(np.array([2.0]), "vertical")[0] == pytest.approx(1.3)
    assert sperling_weighting(np.array([10.0]), "lateral")[0] == pytest.approx(6.5)


def test_max_over_windows_catches_a_burst():
    a = _tone(0.2, 2.0, duration=60.0)
    a[6000:7000] += _tone(1.0, 2.0, duration=5.0)  # 5 s burst at 30-35 s
    det = ride_index_detail(a, FS, "lateral")
    # 5 s windows with 50 % overlap over 60 s -> 23 windows (computed)
    assert det.window_index.size == 23
    assert det.value == det.window_index.max()
    mean = ride_index(a, FS, "lateral", statistic="mean")
    assert det.value > mean
    # computed: the window exactly on the burst sees 1.2 m/s^2 at 2 Hz
    ref = 3.57 * (1.2**3 * 0.8 * 2.0**2 / 2.0) ** 0.1
    assert det.value == pytest.approx(ref, rel=0.01)


def test_errors():
    a = _tone(1.0, 1.0)
    with pytest.raises(InputError, match="direction"):
        ride_index(a, FS, "longitudinal")
    with pytest.raises(InputError, match="window"):
        ride_index(a[:500], FS, "lateral")
    with pytest.raises(InputError, match="sample_rate_hz"):
        ride_index(a, 50.0, "lateral")
    with pytest.raises(InputError, match="overlap"):
        ride_index(a, FS, "lateral", overlap=1.0)
    with pytest.raises(InputError, match="window"):
        ride_index(a, FS, "lateral", window="kaiser")


def test_grades():
    # GB/T 5599-2019 freight grades 3.5 / 4.0 / 4.25 (3.5 also in the paper, section 5.3)
    assert ride_grade(3.2) == "excellent"
    assert ride_grade(3.9) == "good"
    assert ride_grade(4.2) == "acceptable"
    assert ride_grade(4.3) == "fail"
    assert ride_grade(2.6, "passenger") == "good"


def test_from_result_worst_point(result_factory):
    r = result_factory(duration=20.0)
    t = r.time
    r.channels["carbody_lateral_acceleration"][:, 0] = 0.5 * np.sin(2 * np.pi * 2 * t)
    r.channels["carbody_lateral_acceleration"][:, 1] = 1.0 * np.sin(2 * np.pi * 10 * t)
    # computed: the worst point is the 1 m/s^2 at 10 Hz one, 3.57 * (650/1000)**0.1 = 3.4195
    assert ride_index_from_result(r, "lateral") == pytest.approx(3.4195, rel=0.01)
