"""Step convergence of the RK4 integration on the paper's straight scenario."""

from __future__ import annotations

import numpy as np

from treadopt.vehicle import run_scenario


def _maxima(result):
    ch = result.channels
    return np.array([
        np.abs(ch["wheel_lateral_force"]).max(),
        ch["wheel_vertical_force"].max(),
        np.abs(ch["wheelset_lateral_acceleration"]).max(),
    ])


def test_halving_the_step_changes_maxima_below_one_percent(lm_cn60):
    # acceptance criterion of the model (docs/vehicle-model.md): < 1 % change of
    # the maxima of Q, P and wheelset lateral acceleration when the step halves;
    # short version (the first 25 m, lead-in settled) of paper-straight; the
    # full run is in benchmarks/bench_vehicle.py
    coarse = run_scenario("paper-straight", contact=lm_cn60, distance=25.0)  # default step
    h = coarse.info["step_s"]
    assert h == 1e-3  # automatic step at 90 km/h (simulate.automatic_step)
    fine = run_scenario("paper-straight", contact=lm_cn60, distance=25.0, step=h / 2)
    assert coarse.status == fine.status == "ok"
    rel = np.abs(_maxima(coarse) / _maxima(fine) - 1.0)
    assert rel.max() < 0.01, rel
