"""Tests of the bogie lateral stability rule and the wheelset acceleration RMS."""

import numpy as np
import pytest
from scipy import signal as sig

from treadopt.assess.stability import (
    bogie_lateral_stability,
    bogie_lateral_stability_from_result,
    wheelset_acceleration_rms,
    wheelset_acceleration_rms_from_result,
)
from treadopt.errors import InputError

FS = 200.0
F = 3.0  # Hz, inside the 0.5-10 Hz band


def _burst(n_high_half_cycles, high=11.0, base=4.0, duration=20.0):
    """3 Hz oscillation of amplitude ``base`` with n half-cycles at ``high``.

    The amplitude changes at zero crossings so each half-cycle has one level.
    """
    t = np.arange(int(duration * FS)) / FS
    half = np.floor(2 * F * t).astype(int)
    first = int(2 * F * 8.0)  # burst starts at 8 s
    amp = np.where((half >= first) & (half < first + n_high_half_cycles), high, base)
    return amp * np.sin(2 * np.pi * F * t)


@pytest.mark.parametrize(("n", "stable"), [(5, True), (6, False), (9, False), (0, True)])
def test_six_consecutive_peaks_rule(n, stable):
    # GB/T 5599-2019 (8 m/s^2 as the paper, section 5.3): unstable if peaks >= 8 m/s^2
    # six or more times in a row
    res = bogie_lateral_stability(_burst(n), FS)
    assert res.stable is stable
    assert res.longest_run == n  # computed: the filter keeps 11 above and 4 below 8 m/s^2
    assert res.limit == 8.0


def test_out_of_band_content_is_removed():
    # 30 Hz rattle of 20 m/s^2 is rejected by the 10 Hz edge (gain < 1e-3, computed);
    # tapered in and out like a run that starts and ends at rest
    t = np.arange(int(20 * FS)) / FS
    x = 20.0 * np.sin(2 * np.pi * 30 * t) * sig.windows.tukey(t.size, 0.2)
    res = bogie_lateral_stability(x, FS)
    assert res.stable and res.max_peak < 0.05


def test_rms_and_from_result(result_factory):
    r = result_factory()
    t = r.time
    r.channels["wheelset_lateral_acceleration"][:, 2] = 4.0 * np.sin(2 * np.pi * 2 * t)
    # computed: max over wheelsets of A/sqrt(2)
    assert wheelset_acceleration_rms_from_result(r) == pytest.approx(4 / np.sqrt(2), rel=1e-6)
    np.testing.assert_allclose(wheelset_acceleration_rms(np.full((10, 2), 3.0)), [3.0, 3.0])
    r.channels["sideframe_lateral_acceleration"][:, 1, 0] = _burst(7)
    res = bogie_lateral_stability_from_result(r)
    assert not res.stable and res.longest_run == 7


def test_errors():
    with pytest.raises(InputError, match="limit"):
        bogie_lateral_stability(_burst(1), FS, limit=0.0)
    with pytest.raises(InputError, match="n_consecutive"):
        bogie_lateral_stability(_burst(1), FS, n_consecutive=0)
