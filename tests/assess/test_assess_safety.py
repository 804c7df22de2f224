"""Tests of the running-safety indices and GB/T 5599-2019 limits."""

import numpy as np
import pytest

from treadopt.assess import safety
from treadopt.assess.assessment import PAPER_AXLE_LOAD, PAPER_WAGON_MASS
from treadopt.errors import InputError


def test_paper_wagon_limits():
    # computed: the paper's Table 2 masses; GB/T 5599-2019 H = 15 kN + P0/3 and
    # Prud'homme 0.85 (10 kN + P0/3) with g = 9.81 m/s^2
    assert PAPER_WAGON_MASS == pytest.approx(24357.0)
    assert PAPER_AXLE_LOAD / 1e3 == pytest.approx(59.74, abs=0.005)
    assert safety.axle_lateral_force_limit(PAPER_AXLE_LOAD) / 1e3 == pytest.approx(34.91, abs=0.005)
    assert safety.prudhomme_limit(PAPER_AXLE_LOAD) / 1e3 == pytest.approx(25.43, abs=0.005)
    # loaded wagons (computed, same formulas): 206 kN -> 83.7 / 66.9 kN; 245 kN -> 96.7 / 77.9 kN
    assert safety.axle_lateral_force_limit(206e3) / 1e3 == pytest.approx(83.7, abs=0.05)
    assert safety.prudhomme_limit(206e3) / 1e3 == pytest.approx(66.9, abs=0.05)
    assert safety.axle_lateral_force_limit(245e3) / 1e3 == pytest.approx(96.7, abs=0.05)
    assert safety.prudhomme_limit(245e3) / 1e3 == pytest.approx(77.9, abs=0.05)


def test_qp_and_unloading_limits():
    # GB/T 5599-2019 (as read by a public post-processor): 0.8 for R > 400 m and
    # straight; 0.9 for 250-400 m
    assert safety.derailment_coefficient_limit(800.0) == 0.8
    assert safety.derailment_coefficient_limit() == 0.8
    assert safety.derailment_coefficient_limit(300.0) == 0.9
    with pytest.raises(InputError, match="curve_radius"):
        safety.derailment_coefficient_limit(200.0)
    assert safety.wheel_unloading_limit(25.0) == 0.65
    with pytest.raises(InputError, match="speed"):
        safety.wheel_unloading_limit(60.0)
    with pytest.raises(InputError, match="axle_load"):
        safety.axle_lateral_force_limit(-1.0)


def test_derailment_coefficient_liftoff():
    q = np.array([10e3, 0.0, 5e3])
    p = np.array([20e3, 0.0, 0.0])
    # computed: 0.5; lifted wheel without force -> 0; force on a lifted wheel -> inf
    np.testing.assert_array_equal(safety.derailment_coefficient(q, p), [0.5, 0.0, np.inf])


def test_unloading_uses_axle_mean_static_load():
    p0 = np.array([[30e3, 20e3]])  # axle mean 25 kN
    p = np.array([[[10e3, 25e3]]])
    # computed: (25 - 10)/25 = 0.6, (25 - 25)/25 = 0
    np.testing.assert_allclose(safety.wheel_unloading_ratio(p, p0), [[[0.6, 0.0]]])


def test_axle_lateral_force_sign_convention():
    # Leading wheelset in a left-hand curve: outer (right) wheel flange pushes its rail
    # toward its field side (Q_r = +30 kN); inner (left) wheel creep force pushes its rail
    # toward the gauge side, i.e. also outward of the curve (Q_l = -8 kN).
    q = np.array([[[-8e3, 30e3]]])
    h = safety.axle_lateral_force(q)
    # computed: track frame Q_l - Q_r = -38 kN (toward the right = outside of the curve)
    assert h[0, 0] == pytest.approx(-38e3)
    # a wheelset squeezing both rails outward exerts no net track force (computed)
    assert safety.axle_lateral_force(np.array([[[5e3, 5e3]]]))[0, 0] == 0.0


def test_from_result_processing(result_factory):
    r = result_factory(duration=20.0, speed=25.0)
    n = r.time.size
    q = np.zeros((n, 4, 2))
    q[:, 0, 1] = 15e3  # leading outer wheel
    q[:, 0, 0] = -5e3
    q[n // 2 + 3, 0, 1] = 60e3  # one-sample spike at 250.375 m, inside a 2 m block
    r.channels["wheel_lateral_force"] = q
    p = r.channels["wheel_vertical_force"]
    p[:, 0, 0] = 20e3
    # raw: the spike counts; computed 60/29.87 and |-5 - 60| = 65 kN
    assert safety.derailment_coefficient_from_result(r, "raw") == pytest.approx(60 / 29.87)
    assert safety.axle_lateral_force_from_result(r, "raw") == pytest.approx(65e3)
    # gbt5599, computed: samples 0.125 m apart, the spike adds 45 kN x 0.125 m / 2 m to
    # one of 249 blocks; the 99.85 % percentile sits 0.628 of the way to that block
    qp = safety.derailment_coefficient_from_result(r, "gbt5599")
    bump = 45.0 * 0.125 / 2.0
    assert qp == pytest.approx((15.0 + (0.9985 * 248 - 247) * bump) / 29.87, rel=1e-6)
    # computed: (29.87 - 20) / 29.87 on the unloaded wheel of axle 0 (static 29.87 kN both)
    dp = safety.wheel_unloading_ratio_from_result(r, "gbt5599")
    assert dp == pytest.approx((29.87 - 20.0) / 29.87, rel=1e-6)
    # en14363, computed: |-5 - 15| = 20 kN; the spike is cut by the 20 Hz low-pass and
    # the 2 m mean (sliding mean of the spike alone: 45 x 0.125 / 2 = 2.8 kN at most)
    en = safety.axle_lateral_force_from_result(r, "en14363")
    assert 20e3 < en < 20e3 + 2.9e3
    part = safety.derailment_coefficient_from_result(r, "raw", section=(0.0, 100.0))
    assert part == pytest.approx(15 / 29.87)  # computed: the spike at 250 m is outside
