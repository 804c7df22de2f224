"""Step convergence of the RK4 integration on the paper's straight scenario.

Acceptance (issue 4, docs/vehicle-model.md §5): halving the step changes the
assessed quantities by < 1 %.  Over the full 600 m the trajectories are
chaotic (flange impacts on rigid rails: a 1e-9 relative change of the
alignment changes the processed maxima by up to 15 %, at any step;
benchmarks/bench_vehicle_convergence.py), so the test uses the first 150 m,
where that perturbation changes nothing, with the assessment's processing.
"""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.vehicle import run_scenario
from treadopt.vehicle.simulate import MAX_STEP


def _raw_maxima(result):
    ch = result.channels
    return np.array([
        np.abs(ch["wheel_lateral_force"]).max(),
        ch["wheel_vertical_force"].max(),
        np.abs(ch["wheelset_lateral_acceleration"]).max(),
    ])


def _gbt5599(x, distance, signed):
    """99.85 % percentile of 2 m block means (the GB/T 5599-2019 processing of
    treadopt.assess.signals), both tails for a signed quantity; max over channels."""
    flat = x.reshape(x.shape[0], -1)
    block = np.floor((distance - distance[0]) / 2.0).astype(int)
    counts = np.bincount(block)
    means = np.stack([np.bincount(block, weights=flat[:, j]) / counts
                      for j in range(flat.shape[1])], axis=1)[counts > 0]
    upper = np.percentile(means, 99.85, axis=0)
    if not signed:
        return upper.max()
    return np.maximum(np.abs(upper), np.abs(np.percentile(means, 0.15, axis=0))).max()


def _assessed(result):
    """Processed maxima of Q, P, Q/P, dP/P, H and RMS of Q, P, wheelset lateral
    acceleration, H: what treadopt.assess evaluates (the wheelset acceleration
    enters f1 as an RMS; its 2 m block maximum is dominated by > 20 Hz flange
    impact content, see the docs)."""
    ch = result.channels
    d = result.distance
    q, p = ch["wheel_lateral_force"], ch["wheel_vertical_force"]
    p0 = result.static_wheel_load[None]
    acc = ch["wheelset_lateral_acceleration"]
    h = q[:, :, 0] - q[:, :, 1]
    processed = [
        _gbt5599(q, d, True), _gbt5599(p, d, False),
        _gbt5599(q / np.maximum(p, 1.0), d, True), _gbt5599((p0 - p) / p0, d, False), _gbt5599(h, d, True),
    ]
    rms = [np.sqrt((x.reshape(x.shape[0], -1) ** 2).mean(axis=0)).max()
           for x in (q - q.mean(axis=0), p - p.mean(axis=0), acc, h)]
    return np.array(processed + rms)


def test_halving_the_step_changes_assessed_quantities_below_one_percent(lm_cn60):
    # acceptance criterion (docs/vehicle-model.md §5): < 1 % change of the
    # GB/T 5599 processed maxima and RMS when the step halves, first 150 m of
    # paper-straight (computed: 0.833 -> 0.417 ms changes them by 0.28 %)
    coarse = run_scenario("paper-straight", contact=lm_cn60, distance=150.0)  # default step
    h = coarse.info["step_s"]
    # automatic step at 90 km/h: the creep limit (simulate.automatic_step, 0.96 ms
    # for LM/CN60) below MAX_STEP, rounded down to divide the 5 ms output period
    assert h < MAX_STEP
    assert h == pytest.approx(1.0 / 1200.0, rel=1e-12)
    fine = run_scenario("paper-straight", contact=lm_cn60, distance=150.0, step=h / 2)
    assert coarse.status == fine.status == "ok"
    rel = np.abs(_assessed(coarse) / _assessed(fine) - 1.0)
    assert rel.max() < 0.01, rel


def test_halving_the_step_changes_raw_maxima_below_one_percent_before_impacts(lm_cn60):
    # raw single-sample maxima converge too while no flange impact occurs (the
    # first 25 m, one flange-root contact; computed: < 1 % at 1 ms already)
    coarse = run_scenario("paper-straight", contact=lm_cn60, distance=25.0)
    fine = run_scenario("paper-straight", contact=lm_cn60, distance=25.0,
                        step=coarse.info["step_s"] / 2)
    assert coarse.status == fine.status == "ok"
    rel = np.abs(_raw_maxima(coarse) / _raw_maxima(fine) - 1.0)
    assert rel.max() < 0.01, rel
