"""Speed profiles: the profile arithmetic and the wagon decelerating along the line."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from treadopt.errors import InputError
from treadopt.track import Line, Straight, ideal
from treadopt.vehicle import SpeedProfile, WagonParameters, simulate


def test_time_between_is_the_integral_of_one_over_speed():
    # computed: t = integral dx / V(x), checked by adaptive quadrature
    p = SpeedProfile(np.array([100.0, 400.0, 900.0]), np.array([40.0, 25.0, 30.0]))
    for a, b in ((0.0, 1200.0), (150.0, 700.0), (420.0, 430.0)):
        ref, _ = quad(lambda x: 1.0 / p.at(x), a, b, points=[100, 400, 900], limit=200)
        assert p.time_between(a, b) == pytest.approx(ref, rel=1e-9)


def test_position_after_inverts_time_between_forwards_and_backwards():
    p = SpeedProfile.ramp(40.0, 20.0, start=200.0, length=2000.0)
    for x0, x1 in ((0.0, 1500.0), (300.0, 2600.0), (100.0, 150.0)):
        t = p.time_between(x0, x1)
        assert p.position_after(x0, t) == pytest.approx(x1, abs=1e-9)
        assert p.position_after(x1, -t) == pytest.approx(x0, abs=1e-9)
    times = np.linspace(0.0, 90.0, 37)
    vec = p.positions(50.0, times)
    assert vec == pytest.approx([p.position_after(50.0, t) for t in times], abs=1e-9)


def test_deceleration_constructor_gives_the_mean_rate():
    # computed: a linear V(x) ramp takes (v0 - v1) / a_mean seconds
    p = SpeedProfile.deceleration(40.0, 20.0, start=0.0, rate=0.25)
    assert p.time_between(0.0, p.distance[-1]) == pytest.approx(
        (40.0 - 20.0) / 0.25 * math.log(2.0) * (40.0 + 20.0) / (2.0 * (40.0 - 20.0)), rel=1e-12)


@pytest.mark.parametrize("distance, speed", [
    ([0.0, 0.0], [10.0, 20.0]),   # not increasing
    ([0.0, 10.0], [10.0, -1.0]),  # negative speed
    ([0.0], [200.0]),             # above 500 km/h
    (list(range(40)), [10.0] * 40),  # too many break points
])
def test_bad_profiles_are_refused(distance, speed):
    with pytest.raises(InputError):
        SpeedProfile(np.array(distance, dtype=float), np.array(speed, dtype=float))


def test_decelerating_wagon_follows_the_profile_and_its_wheelsets_brake_their_spin(lm_cn60):
    # A prescribed deceleration a needs a creep torque that slows the wheelset
    # spin: in steady state sum(Fx) r0 = I_y a / r0 per wheelset (computed,
    # Newton's law for the spin coordinate; the frame's d'Alembert term).
    wagon = WagonParameters()
    v0, v1, length = 30.0, 20.0, 250.0
    profile = SpeedProfile.ramp(v0, v1, start=60.0, length=length)
    a_mean = (v1**2 - v0**2) / (2.0 * length)  # -1 m/s^2
    line = Line((Straight(600.0),), name="ramp")
    res = simulate(wagon, None, None, line, ideal(600.0), profile, contact=lm_cn60,
                   distance=400.0, output_rate=100.0)
    assert res.status == "ok"
    speed = res.channels["speed"]
    # the channel is a boxcar mean over the 10 ms output window: at a kink of
    # the profile it lags by up to |dV/dt| x 10 ms / 4 = 2.5e-3 m/s
    assert speed == pytest.approx(profile.at(res.distance), abs=2.5e-3)
    # distance is the integral of the recorded speed
    assert np.diff(res.distance) == pytest.approx(
        0.5 * (speed[1:] + speed[:-1]) / res.sample_rate, rel=1e-4)
    ramp = (res.distance > 120.0) & (res.distance < 280.0)
    acc = speed[ramp] * profile.slope(200.0)
    fx = res.channels["creep_force_x"][ramp].sum(axis=2)  # (n, 4) per wheelset
    expected = -wagon.wheelset_spin_inertia * acc[:, None] / wagon.wheel_radius**2
    assert fx.mean() == pytest.approx(expected.mean(), rel=0.05)
    assert abs(a_mean) > 0.5  # the check is not trivially satisfied by zero
    # ideal straight track: every wheel stays on its rail, the body hardly yaws
    assert res.channels["wheel_lift"].shape == (res.time.size, 4, 2)
    assert 0.0 <= res.channels["wheel_lift"].min() and res.channels["wheel_lift"].max() < 1e-4
    assert np.abs(res.channels["carbody_yaw"]).max() < 1e-4
    # before the ramp: constant speed, no braking torque
    before = res.distance < 50.0
    assert np.abs(res.channels["creep_force_x"][before].sum(axis=2)).mean() < 0.1 * abs(
        expected.mean())
