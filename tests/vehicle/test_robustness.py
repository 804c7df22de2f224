"""Absurd inputs end with a clear status or error, never NaN channels or traces."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.errors import InputError
from treadopt.track import Line, Straight, ideal, lateral_kink
from treadopt.vehicle import run_scenario, simulate


def _finite(result):
    return all(np.all(np.isfinite(v)) for v in result.channels.values())


def test_lateral_kink_derails_with_position_in_message(lm_cn60):
    line = Line((Straight(200.0),))
    # 50 mm alignment kink over 3 m at 90 km/h: the leading wheelset climbs
    # (a 40 mm kink over 6 m is followed in flange contact without derailing)
    kink = lateral_kink(200.0, 60.0, 0.050, 3.0)
    r = simulate(None, None, None, line, kink, 25.0, contact=lm_cn60)
    # flange climb shows as lateral excursion past the climb limit or as wheel lift
    assert r.status in {"derailed", "lift_off"}
    assert "x =" in r.message and "t =" in r.message and "wheelset" in r.message
    assert _finite(r)
    assert r.time.size == r.channels["wheel_vertical_force"].shape[0]


def test_400_kmh_ends_with_a_status(lm_cn60):
    r = run_scenario("paper-straight", contact=lm_cn60, speed=400.0 / 3.6, distance=300.0)  # top of treadopt.limits
    assert r.status in {"ok", "derailed", "lift_off", "blew_up"}
    assert _finite(r)
    assert r.message


@pytest.mark.parametrize("speed", [0.0, -3.0, float("nan"), 200.0])
def test_bad_speed_is_an_input_error(lm_cn60, speed):
    line = Line((Straight(50.0),))
    with pytest.raises(InputError, match="speed"):
        simulate(None, None, None, line, ideal(50.0), speed, contact=lm_cn60)


@pytest.mark.parametrize("step", [0.0, 5e-7, 3e-3, float("nan")])
def test_step_outside_the_rk4_range_is_an_input_error(lm_cn60, step):
    # steps above 2 ms leave RK4's stability region for the stiffest modes
    # (integrator module); the same range for the fixed step and the automatic bound
    from treadopt.vehicle.parameters import WagonParameters
    from treadopt.vehicle.simulate import automatic_step

    line = Line((Straight(50.0),))
    with pytest.raises(InputError, match=r"step.*\[1e-6, 2e-3\] s"):
        simulate(None, None, None, line, ideal(50.0), 20.0, contact=lm_cn60, step=step)
    with pytest.raises(InputError, match=r"max_step.*\[1e-6, 2e-3\] s"):
        automatic_step(WagonParameters(), lm_cn60[0], 20.0, max_step=step)


def test_unknown_creep_law_and_scenario(lm_cn60):
    line = Line((Straight(50.0),))
    with pytest.raises(InputError, match="creep_law"):
        simulate(None, None, None, line, ideal(50.0), 20.0, contact=lm_cn60, creep_law="x")
    with pytest.raises(InputError, match="scenario"):
        run_scenario("paper-loop", contact=lm_cn60)


def test_reversed_cone_profile_derails_with_a_status():
    from treadopt.profiles import library
    from treadopt.profiles.core import Profile
    from treadopt.vehicle import wagon_contact

    # a wheel whose radius grows toward the field side (negative conicity,
    # no flange) has no centring: the wheelset runs off (computed)
    s = np.linspace(-0.07, 0.065, 300)
    wheel = Profile.from_points(s, 0.05 * s, "wheel", "reversed cone")
    contact = wagon_contact(wheel, library.get("CN60"))
    r = run_scenario("paper-straight", contact=contact, distance=200.0)
    assert r.status == "derailed"
    assert "wheelset" in r.message
    assert _finite(r)


def test_polach_and_she_agree_at_small_creepage(lm_cn60):
    # computed: both laws reduce to Kalker's linear theory at small creepage,
    # so the wheelset acceleration statistics on the same track are close
    rms = {}
    for law in ("she", "polach"):
        r = run_scenario("paper-straight", contact=lm_cn60, distance=60.0, creep_law=law)
        assert r.status == "ok"
        a = r.channels["wheelset_lateral_acceleration"]
        rms[law] = np.sqrt((a**2).mean(axis=0))
    np.testing.assert_allclose(rms["polach"], rms["she"], rtol=0.15)
