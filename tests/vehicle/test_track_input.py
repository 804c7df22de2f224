"""Kept inputs: sampled tracks and scenario inputs are served again only for equal inputs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from treadopt.vehicle.scenarios import scenario_inputs
from treadopt.vehicle.track_input import sample_track, station_offsets

OFFSETS = station_offsets(5.85, 0.875)


def test_scenario_inputs_kept_for_integer_seeds_read_only():
    a = scenario_inputs("paper-straight", seed=7, length_scale=0.1)
    b = scenario_inputs("paper-straight", seed=np.int64(7), length_scale=0.1)
    assert a[2] is b[2] and a[1] is b[1]
    with pytest.raises(ValueError):
        a[2].lateral_left[0] = 1.0  # shared: read-only
    other = scenario_inputs("paper-straight", seed=8, length_scale=0.1)
    assert not np.array_equal(other[2].lateral_left, a[2].lateral_left)
    # a Generator is consumed by the draw, so nothing is kept
    g1 = scenario_inputs("paper-straight", seed=np.random.default_rng(7), length_scale=0.1)
    g2 = scenario_inputs("paper-straight", seed=np.random.default_rng(7), length_scale=0.1)
    assert g1[2] is not g2[2]
    np.testing.assert_array_equal(g1[2].lateral_left, g2[2].lateral_left)


def test_sample_track_served_again_only_for_equal_content():
    _, line, irr = scenario_inputs("paper-straight", seed=3, length_scale=0.1)
    first = sample_track(line, irr, OFFSETS, -5.0, 40.0)
    assert not first.flags.writeable
    again = sample_track(line, dataclasses.replace(irr), OFFSETS, -5.0, 40.0)
    assert again is first  # equal content, new object: kept array
    changed = dataclasses.replace(irr, lateral_left=irr.lateral_left + 1e-3)
    shifted = sample_track(line, changed, OFFSETS, -5.0, 40.0)
    assert shifted is not first
    # the kept array equals a fresh computation (a changed grid is sampled anew)
    fresh = sample_track(line, irr, OFFSETS, -5.0, 40.0 + 1e-9)
    np.testing.assert_array_equal(fresh[: first.shape[0]], first)
