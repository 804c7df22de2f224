"""Tests of treadopt.track.alignment and presets."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from treadopt.errors import InputError
from treadopt.track import (
    Circular,
    Line,
    Straight,
    Transition,
    balance_speed,
    cant_deficiency,
    presets,
    unbalanced_lateral_acceleration,
)


def test_paper_r800_layout():
    # Paper Table 1 (read as 600 m lead straight + 100 m transition + 500 m R800 + 100 m
    # transition out = 1300 m); left-hand curve, 100 mm cant.
    line = presets.get("paper-r800")
    assert line.length == pytest.approx(1300.0)
    np.testing.assert_allclose(line.section_starts, [0.0, 600.0, 700.0, 1200.0])
    assert line.curvature(950.0) == pytest.approx(1.0 / 800.0)
    assert line.superelevation(950.0) == pytest.approx(0.100)
    assert line.curvature(300.0) == 0.0
    assert line.superelevation(1300.0) == pytest.approx(0.0, abs=1e-15)
    # computed: asin(0.1 / 1.5) with the GB 50090 rail spacing 1.5 m
    assert line.cant_angle(950.0) == pytest.approx(np.arcsin(0.1 / 1.5))
    assert presets.get("paper-straight").length == pytest.approx(600.0)


def test_continuity_through_transitions():
    # computed: the clothoid and its linear cant ramp join the neighbouring sections
    # without a step, so the jump across every section boundary is O(eps * gradient).
    line = presets.curve_line(300.0, 0.120, 80.0, 60.0, lead_length=50.0, exit_length=40.0)
    eps = 1e-7
    for xb in line.section_starts[1:]:
        for f in (line.curvature, line.superelevation, line.cant_angle, line.heading):
            assert abs(f(xb + eps) - f(xb - eps)) < 1e-9
    # linear ramp: halfway along the first transition, half of the full values
    assert line.curvature(80.0) == pytest.approx(0.5 / 300.0)
    assert line.superelevation(80.0) == pytest.approx(0.060)


def test_heading_integrates_curvature():
    # computed: heading vs cumulative trapezoidal integral of curvature on a 0.05 m grid
    line = presets.curve_line(
        300.0, 0.1, 120.0, 70.0, lead_length=30.0, exit_length=20.0, direction="right"
    )
    x = np.linspace(0.0, line.length, 20001)
    numeric = cumulative_trapezoid(line.curvature(x), x, initial=0.0)
    np.testing.assert_allclose(line.heading(x), numeric, atol=1e-8)
    # computed: total heading change = -(L_circle + L_transition) / R for a right curve
    assert line.heading(line.length) == pytest.approx(-(120.0 + 70.0) / 300.0)


def test_rates_are_derivatives():
    # computed: central differences of curvature and cant angle
    line = presets.paper_r800()
    x = np.array([620.0, 690.0, 1210.0, 1290.0, 950.0, 100.0])
    h = 1e-4
    np.testing.assert_allclose(
        line.curvature_rate(x),
        (line.curvature(x + h) - line.curvature(x - h)) / (2 * h),
        rtol=1e-6,
        atol=1e-14,
    )
    np.testing.assert_allclose(
        line.cant_angle_rate(x),
        (line.cant_angle(x + h) - line.cant_angle(x - h)) / (2 * h),
        rtol=1e-6,
        atol=1e-12,
    )


def test_signs_left_and_right_curves():
    # docs/conventions.md: curvature > 0 for a left-hand curve; cant angle positive when
    # the right (outer) rail of a left-hand curve is higher; superelevation is the outer
    # rail's cant height (>= 0) for both hands.
    left = presets.curve_line(800.0, 0.1, 100.0, 50.0)
    right = presets.curve_line(800.0, 0.1, 100.0, 50.0, direction="right")
    assert left.curvature(100.0) > 0 > right.curvature(100.0)
    assert left.cant_angle(100.0) > 0 > right.cant_angle(100.0)
    assert left.superelevation(100.0) == right.superelevation(100.0) == pytest.approx(0.1)


def test_coordinates_of_a_quarter_circle():
    # computed: a quarter circle of radius R from (0,0) heading east ends at (R, R)
    r = 500.0
    line = Line((Circular(np.pi * r / 2, r, 0.0, "left"),))
    e, n = line.coordinates(np.array([line.length]))
    assert e[0] == pytest.approx(r, abs=1e-3)
    assert n[0] == pytest.approx(r, abs=1e-3)


def test_sample_grid_arrays():
    line = presets.paper_r800()
    s = line.sample(0.5)
    assert s.x[0] == 0.0 and s.x[-1] == pytest.approx(1300.0)
    assert s.x.shape == s.curvature.shape == s.cant_angle_rate.shape == (2601,)
    np.testing.assert_allclose(s.heading, line.heading(s.x))
    assert s.curvature.dtype == np.float64 and s.curvature.flags.c_contiguous


def test_balance_speed_paper_r800():
    # computed: sqrt(g R h / s) = sqrt(9.81 * 800 * 0.1 / 1.5) = 22.87 m/s = 82.3 km/h
    v = balance_speed(800.0, 0.100)
    assert v == pytest.approx(22.87, abs=0.005)
    assert v * 3.6 == pytest.approx(82.3, abs=0.05)
    # computed: at 90 km/h, I = 1.5 * 25^2 / (9.81 * 800) - 0.1 = 19.46 mm and
    # a_q = 25^2/800 - 9.81*0.1/1.5 = 0.1273 m/s^2 = g I / s
    assert cant_deficiency(25.0, 800.0, 0.1) == pytest.approx(0.019457, abs=1e-6)
    a = unbalanced_lateral_acceleration(25.0, 800.0, 0.1)
    assert a == pytest.approx(0.12725, abs=1e-5)
    assert a == pytest.approx(9.81 * cant_deficiency(25.0, 800.0, 0.1) / 1.5)
    # GB 50090: h = 11.8 V^2 / R [mm, km/h, m] is the balance cant with s = 1.5 m
    assert balance_speed(800.0, 11.8 * 82.3**2 / 800.0 * 1e-3) * 3.6 == pytest.approx(
        82.3, rel=2e-3
    )


@pytest.mark.parametrize(
    "build",
    [
        lambda: Straight(0.0),
        lambda: Transition(-5.0),
        lambda: Circular(100.0, 0.0),
        lambda: Circular(100.0, -300.0),
        lambda: Circular(100.0, 300.0, -0.01),
        lambda: Circular(100.0, 300.0, 0.1, direction="up"),
        lambda: Line(()),
        lambda: Line((Transition(10.0), Transition(10.0))),
        lambda: Line((Circular(10.0, 300.0, 1.6),)),
        lambda: Line((Straight(10.0),), gauge=-1.0),
        lambda: balance_speed(-800.0, 0.1),
        lambda: cant_deficiency(-1.0, 800.0, 0.1),
        lambda: presets.get("nonexistent"),
    ],
)
def test_bad_input_raises(build):
    with pytest.raises(InputError):
        build()


def test_distance_outside_line_raises():
    line = presets.paper_straight()
    with pytest.raises(InputError, match="x"):
        line.curvature(np.array([0.0, 601.0]))
    with pytest.raises(InputError):
        line.heading(-1.0)


def test_clothoid_coordinates_match_fresnel_integrals():
    # Reference: the clothoid κ = s / (R L) has x = a C(s/a), y = a S(s/a) with
    # a = sqrt(π R L) and C, S the Fresnel integrals (scipy.special.fresnel).
    from scipy.special import fresnel

    r, lt = 300.0, 120.0
    line = Line((Transition(lt), Circular(50.0, r, 0.0)))
    s = np.linspace(0.0, lt, 7)
    a = np.sqrt(np.pi * r * lt)
    fs, fc = fresnel(s / a)
    e, n = line.coordinates(s, step=0.05)
    np.testing.assert_allclose(e, a * fc, atol=1e-4)
    np.testing.assert_allclose(n, a * fs, atol=1e-4)
