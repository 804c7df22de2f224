"""SimulationResult files (npz round trip, CSV) and the curved paper scenario."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.vehicle import SimulationResult, run_scenario
from treadopt.vehicle.layout import CHANNELS


@pytest.fixture(scope="module")
def short_curve(lm_cn60):
    return run_scenario("paper-curve", contact=lm_cn60, length_scale=0.3)


def test_channels_and_shapes_follow_conventions(short_curve):
    r = short_curve
    assert r.status == "ok", r.message
    n = r.time.size
    assert r.sample_rate == 200.0  # paper Table 1: 200 Hz
    assert r.speed == pytest.approx(25.0)  # paper: 90 km/h
    np.testing.assert_allclose(np.diff(r.time), 1 / 200.0)
    shapes = {"wheel_lateral_force": (n, 4, 2), "wheelset_lateral_acceleration": (n, 4),
              "sideframe_lateral_acceleration": (n, 2, 2), "bolster_lateral_acceleration": (n, 2),
              "carbody_lateral_acceleration": (n, 2), "carbody_vertical_acceleration": (n, 2)}
    for name, shape in shapes.items():
        assert r.channels[name].shape == shape
    assert set(r.units) == {name for name, _s, _u in CHANNELS}
    assert r.static_wheel_load.shape == (4, 2)


def test_npz_round_trip(short_curve, tmp_path):
    path = short_curve.save_npz(tmp_path / "r.npz")
    back = SimulationResult.load_npz(path)
    assert back.status == short_curve.status
    for name, arr in short_curve.channels.items():
        np.testing.assert_array_equal(back.channels[name], arr)
    np.testing.assert_array_equal(back.distance, short_curve.distance)


def test_csv_has_time_distance_and_wheel_columns(short_curve, tmp_path):
    files = short_curve.save_csv(tmp_path / "csv")
    head = files[0].read_text().splitlines()[0].split(",")
    assert head[:2] == ["time_s", "distance_m"]
    assert "wheel_lateral_force_w0_L [N]" in head
    data = np.loadtxt(files[0], delimiter=",", skiprows=1)
    assert data.shape[0] == short_curve.time.size
