"""Worn-profile measures and limits."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.profiles import library
from treadopt.profiles.core import Profile
from treadopt.wear.evolution import profile_grid
from treadopt.wear.measures import (
    LIMITS,
    first_limit,
    first_limits,
    hollow_depth,
    profile_measures,
    reprofiling,
)


def _grooved(depth, centre=0.010, sigma=0.006):
    lm = library.get("LM")
    g = profile_grid(lm, 0.25e-3)
    wear = depth * np.exp(-0.5 * ((g - centre) / sigma) ** 2)
    return lm, g, Profile.from_points(g, lm.height(g) - wear, "wheel", "grooved")


def test_new_lm_has_no_hollow_and_its_gauge_values():
    lm = library.get("LM")
    g = profile_grid(lm, 0.25e-3)
    m = profile_measures(lm, lm, g)
    assert m["hollow_mm"] == 0.0 and m["worn_area_mm2"] == 0.0
    # LM: flange height 27 mm (docs/geometry.md §4.1), Sd measured at 10 mm from the back face
    assert m["Sh_mm"] == pytest.approx(27.0, abs=0.01)


def test_hollow_depth_of_a_groove():
    # a Gaussian groove of depth h on the LM tread (falling 1:20 toward the field side):
    # the straightedge depth is h less the fall of the tread between the groove bottom and
    # the field-side crest, so 0 < hollow < h and it grows with h
    lm, g, p1 = _grooved(1.0e-3)
    _, _, p2 = _grooved(2.0e-3)
    h1, h2 = hollow_depth(p1), hollow_depth(p2)
    assert 0.0 < h1 < 1.0e-3 and h1 < h2 < 2.0e-3
    m = profile_measures(p2, lm, g)
    assert m["tread_wear_mm"] == pytest.approx(2.0, rel=1e-3)
    # worn area of a Gaussian: h sigma sqrt(2 pi)
    assert m["worn_area_mm2"] == pytest.approx(2.0 * 6.0 * np.sqrt(2 * np.pi), rel=1e-3)


def test_reprofiling_of_a_uniformly_worn_wheel_removes_nothing_more():
    lm = library.get("LM")
    g = profile_grid(lm, 0.25e-3)
    worn = Profile.from_points(g, lm.height(g) - 1e-3, "wheel", "uniform")
    r = reprofiling(worn, lm, g)
    assert r["radius_loss_mm"] == pytest.approx(1.0, abs=1e-6)
    assert r["removed_area_mm2"] == pytest.approx(0.0, abs=1e-6)


def test_first_limit_interpolates_between_steps():
    sd = [lim for lim in LIMITS if lim.key == "Sd_mm"][0]
    hist = [{"mileage_km": 0.0, "Sd_mm": 32.0}, {"mileage_km": 100.0, "Sd_mm": 29.5},
            {"mileage_km": 200.0, "Sd_mm": 27.0}]
    km, lim, _ = first_limit(hist, [sd])
    # 27.5 mm is reached 4/5 of the way from 29.5 to 27.0
    assert lim is sd and km == pytest.approx(180.0)
    assert first_limit(hist[:2], [sd]) is None


def test_first_limits_reads_each_wheel_of_a_history():
    # the same interpolation per wheel: the left flange reaches 27.5 mm at 180 km (4/5 of
    # the way from 29.5 to 27.0), the right one never does
    sd = [lim for lim in LIMITS if lim.key == "Sd_mm"][0]
    records = [{"mileage_km": km, "left": {"Sd_mm": left}, "right": {"Sd_mm": 32.0}}
               for km, left in ((0.0, 32.0), (100.0, 29.5), (200.0, 27.0))]
    hits = first_limits(records, [sd])
    assert list(hits) == ["left", "right"] and hits["right"] is None
    assert hits["left"][1] is sd and hits["left"][0] == pytest.approx(180.0)
