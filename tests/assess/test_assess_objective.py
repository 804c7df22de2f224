"""Tests of the paper's objective and the full Assessment (synthetic results)."""

import json

import numpy as np
import pytest
from rich.console import Console

from treadopt.assess import PAPER_AXLE_LOAD, assess, paper_objective, weighted_objective
from treadopt.assess.assessment import Assessment
from treadopt.assess.objective import objective_terms
from treadopt.assess.wear_index import wear_index_from_result
from treadopt.errors import InputError, SimulationError

P_WHEEL = PAPER_AXLE_LOAD / 2


def _scenarios(result_factory):
    straight = result_factory(duration=30.0, wheel_load=P_WHEEL)
    t = straight.time
    straight.channels["wheelset_lateral_acceleration"][:, 1] = 3.0 * np.sin(2 * np.pi * 1.7 * t)
    straight.channels["carbody_lateral_acceleration"][:, 0] = 1.0 * np.sin(2 * np.pi * 1.0 * t)
    curve = result_factory(duration=30.0, wheel_load=P_WHEEL)
    n = curve.time.size
    q = np.zeros((n, 4, 2))
    q[:, 0, 1], q[:, 0, 0] = 18e3, -6e3  # leading wheelset: outer flange, inner creep
    curve.channels["wheel_lateral_force"] = q
    p = np.full((n, 4, 2), P_WHEEL)
    p[:, 0, 1], p[:, 0, 0] = 36e3, P_WHEEL * 0.7  # quasi-static load transfer
    curve.channels["wheel_vertical_force"] = p
    return straight, curve


def test_weighted_objective_hand_computed():
    # computed: 0.25*2.96/5 + 0.15*1.25/3.5 + 0.2*0.5 + 0.2*0.3/0.65 + 0.2*20e3/35e3
    # (f1 = 2.96 m/s^2 and f2 = 1.25 are the paper's LM values, sections 5.3)
    terms = np.array([2.96, 1.25, 0.5, 0.3, 20e3])
    expected = 0.25 * 2.96 / 5 + 0.15 * 1.25 / 3.5 + 0.2 * 0.5 + 0.2 * 0.3 / 0.65 + 0.2 * 20 / 35
    assert weighted_objective(terms) == pytest.approx(expected, rel=1e-12)
    # user weights: only the ride term
    assert weighted_objective(terms, weights=(0, 1, 0, 0, 0)) == pytest.approx(1.25 / 3.5)
    with pytest.raises(InputError, match="weights"):
        weighted_objective(terms, weights=(1, 1))
    with pytest.raises(InputError, match="normalisers"):
        weighted_objective(terms, normalisers=(5, 3.5, 0, 0.65, 35e3))


def test_paper_objective_from_synthetic_runs(result_factory):
    straight, curve = _scenarios(result_factory)
    obj = paper_objective(straight, curve)
    # computed: f1 = 3/sqrt(2); f2 = lateral W of 1 m/s^2 at 1 Hz (3.57 * 0.8**0.1 = 3.4912);
    # f3 = 18/36; f4 = 0.3 (inner wheel at 0.7 P0); f5 = |-6 - 18| = 24 kN
    assert obj.f1 == pytest.approx(3 / np.sqrt(2), rel=1e-6)
    assert obj.f2 == pytest.approx(3.4912, rel=0.01)
    assert obj.f3 == pytest.approx(0.5, rel=1e-9)
    assert obj.f4 == pytest.approx(0.3, rel=1e-9)
    assert obj.f5 == pytest.approx(24e3, rel=1e-9)
    assert obj.f == pytest.approx(weighted_objective(obj.terms), rel=1e-12)
    assert obj.contributions.sum() == pytest.approx(obj.f)
    custom = paper_objective(straight, curve, weights=(1, 0, 0, 0, 0))
    assert custom.f == pytest.approx(obj.f1 / 5)  # computed: f1 / 5 alone
    assert json.loads(json.dumps(obj.to_dict()))["terms"]["axle_lateral_force"] == obj.f5


def test_failed_run_gives_inf_or_raises(result_factory):
    straight, curve = _scenarios(result_factory)
    curve.status = "derailed"
    obj = paper_objective(straight, curve)
    assert obj.f == np.inf and "derailed" in obj.status
    # strict JSON: the infinite objective of a failed run is written as null
    assert json.loads(json.dumps(obj.to_dict(), allow_nan=False))["f"] is None
    with pytest.raises(SimulationError, match="derailed"):
        paper_objective(straight, curve, on_failure="raise")
    with pytest.raises(SimulationError):
        objective_terms(straight, curve)


def test_assessment_table_and_json(result_factory, tmp_path):
    straight, curve = _scenarios(result_factory)
    curve.channels["creep_force_x"][:, 0, 1] = -2e3
    curve.channels["creepage_x"][:, 0, 1] = 1e-3
    a = assess(straight, curve, title="synthetic")
    # limits: GB/T 5599-2019 (15 kN + P0/3 = 34.91 kN for P0 = 59.74 kN, computed;
    # Q/P 0.8 for R > 400 m; dP/P 0.65); UIC 518 5 m/s^2 as the paper quotes it
    assert a["curve.axle_lateral_force"].limit == pytest.approx(34.91e3, abs=5)
    assert a["curve.derailment_coefficient"].limit == 0.8
    assert a["curve.wheel_unloading_ratio"].limit == 0.65
    assert a["straight.wheelset_acceleration_rms"].limit == 5.0
    assert a["curve.axle_lateral_force"].verdict == "pass"  # 24 kN < 34.91 kN
    assert a["curve.wear_index_mean"].value == pytest.approx(2.0)  # computed: 2 kN x 1e-3
    assert a.objective.f == pytest.approx(paper_objective(straight, curve).f, rel=1e-12)
    assert a.passed
    path = a.save_json(tmp_path / "out" / "assessment.json")
    back = Assessment.load_json(path)
    assert back.indices == a.indices
    assert back.objective.f == a.objective.f
    console = Console(record=True, width=200)
    console.print(a.rich_table())
    text = console.export_text()
    assert "axle lateral force H" in text and "34.91" in text


def test_assessment_fails_over_limit(result_factory):
    straight, curve = _scenarios(result_factory)
    curve.channels["wheel_lateral_force"][:, 0, 1] = 40e3  # Q/P = 40/36 > 0.8
    a = assess(straight, curve)
    assert a["curve.derailment_coefficient"].verdict == "fail"
    assert a["curve.axle_lateral_force"].verdict == "fail"  # 46 kN > 34.91 kN
    assert not a.passed


def test_wear_summary(result_factory):
    r = result_factory(duration=5.0)
    r.channels["creep_force_y"][:, 2, 0] = -5e3
    r.channels["creepage_y"][:, 2, 0] = 2e-3
    w = wear_index_from_result(r)
    # computed: -(Fy xi_y) = 10 N on wheel (2, left)
    assert w.mean[2, 0] == pytest.approx(10.0) and w.max_all == pytest.approx(10.0)
