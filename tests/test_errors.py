"""treadopt's exceptions survive pickling (they cross process-pool and Dask boundaries)."""

from __future__ import annotations

import pickle

import pytest

from treadopt.errors import (
    ConfigError,
    InfeasibleProfileError,
    InputError,
    OutputError,
    ProfileFormatError,
)


@pytest.mark.parametrize("error", [
    InputError("speed", -5.0, "(0, 400]", "detail", unit="km/h"),
    OutputError("--out", "/x", "a writable folder"),
    ProfileFormatError("wheel.csv", 3, "two columns expected"),
    InfeasibleProfileError("g2", "R3 = 1 mm outside [400, 700] mm"),
    ConfigError("[mpga] must be a table"),
])
def test_errors_round_trip_through_pickle(error):
    # a worker's exception is pickled to the parent; an exception whose __init__ takes
    # other arguments than Exception.args broke the pool (BrokenProcessPool) before
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error) and str(back) == str(error)
    assert vars(back) == vars(error)
