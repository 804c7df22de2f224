"""Synthetic SimulationResult-like objects for the assessment tests."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest


@dataclass
class FakeResult:
    """Same fields as treadopt.vehicle.SimulationResult (docs/conventions.md)."""

    time: np.ndarray
    distance: np.ndarray
    status: str
    message: str
    speed: float
    sample_rate: float
    channels: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    static_wheel_load: np.ndarray | None = None


def make_result(
    duration: float = 20.0,
    speed: float = 25.0,
    sample_rate: float = 200.0,
    n_wheelsets: int = 4,
    n_bogies: int = 2,
    wheel_load: float = 29.87e3,
    status: str = "ok",
) -> FakeResult:
    """A quiet run: all channels zero except vertical forces at the static load."""
    n = int(round(duration * sample_rate))
    t = np.arange(n) / sample_rate
    w = np.zeros((n, n_wheelsets, 2))
    ch = {
        "wheel_lateral_force": w.copy(),
        "wheel_vertical_force": np.full((n, n_wheelsets, 2), wheel_load),
        "creepage_x": w.copy(),
        "creepage_y": w.copy(),
        "spin": w.copy(),
        "creep_force_x": w.copy(),
        "creep_force_y": w.copy(),
        "contact_s_wheel": w.copy(),
        "wear_number": w.copy(),
        "wheelset_lateral_displacement": np.zeros((n, n_wheelsets)),
        "wheelset_yaw": np.zeros((n, n_wheelsets)),
        "wheelset_lateral_acceleration": np.zeros((n, n_wheelsets)),
        "sideframe_lateral_acceleration": np.zeros((n, n_bogies, 2)),
        "bolster_lateral_acceleration": np.zeros((n, n_bogies)),
        "carbody_lateral_acceleration": np.zeros((n, n_bogies)),
        "carbody_vertical_acceleration": np.zeros((n, n_bogies)),
    }
    return FakeResult(
        time=t,
        distance=speed * t,
        status=status,
        message="",
        speed=speed,
        sample_rate=sample_rate,
        channels=ch,
        static_wheel_load=np.full((n_wheelsets, 2), wheel_load),
    )


@pytest.fixture
def quiet_result():
    return make_result()


@pytest.fixture
def result_factory():
    """The :func:`make_result` factory."""
    return make_result
