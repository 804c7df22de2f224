"""The robustness panel (treadopt.study.robustness, docs/robustness.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from treadopt.assess.wear_index import largest_strip_share
from treadopt.errors import InputError
from treadopt.profiles import library
from treadopt.profiles.lm import conical_tread
from treadopt.report.html import render_html
from treadopt.report.robustness import robustness_section
from treadopt.study.robustness import (
    GeometryRobustness,
    RobustnessFigures,
    geometry_robustness,
    panel_lines,
    robustness_panel,
    robustness_rules,
    tolerance_setups,
)

MM = 1e-3


def test_tolerance_set_is_the_full_factorial_of_the_issue():
    # gauge 1435-1441, back-to-back 1350-1356, cant 1:20 and 1:40, CHN60 and 60N
    setups = tolerance_setups()
    assert len(setups) == 3 * 3 * 2 * 2
    labels = {s.label for s in setups}
    assert len(labels) == len(setups)
    assert "CN60N gauge 1441 b2b 1350 cant 1:20" in labels
    with pytest.raises(InputError, match="cants"):
        tolerance_setups(cants=(2.0,))
    with pytest.raises(InputError, match="gauges_mm"):
        tolerance_setups(gauges_mm=())


def test_strip_share_closed_forms():
    # uniform weights on 0-10 mm: any 5 mm strip holds half of them
    s = np.linspace(0.0, 10 * MM, 10001)
    share, start = largest_strip_share(s, np.ones_like(s))
    assert share == pytest.approx(0.5, abs=2e-4)
    # a point mass of 30 % far from a uniform rest: the strip catches it plus its neighbours
    s2 = np.concatenate([s, [50 * MM]])
    w2 = np.concatenate([np.full(s.size, 0.7 / s.size), [0.3]])
    share2, start2 = largest_strip_share(s2, w2)
    assert share2 == pytest.approx(0.35, abs=1e-3)  # 0.7 x 5/10: the uniform half wins
    w3 = np.concatenate([np.full(s.size, 0.5 / s.size), [0.5]])
    share3, start3 = largest_strip_share(s2, w3)
    assert share3 == pytest.approx(0.5) and start3 == pytest.approx(50 * MM)
    assert math.isnan(largest_strip_share(s, np.zeros_like(s))[0])
    with pytest.raises(InputError, match="w"):
        largest_strip_share(s, -np.ones_like(s))
    with pytest.raises(InputError, match="width"):
        largest_strip_share(s, np.ones_like(s), width=0.0)


def test_a_cone_is_set_up_independent_and_lm_is_not():
    # a cone's rolling-radius difference depends on the wheelset shift only
    # (Klingel 1883): its conicity is the same at
    # every set-up and flat in amplitude; LM on CN60 swings 0.10-0.24 at 3 mm over
    # back-to-back 1350-1356 mm (docs/geometry.md, the set-up sensitivity)
    setups = tolerance_setups(gauges_mm=(1435.0, 1441.0), back_to_backs_mm=(1350.0, 1356.0))
    cone = geometry_robustness(conical_tread(0.05), setups)
    lo, hi = cone.conicity_range
    assert not cone.failures
    assert (hi - lo) / lo < 0.02  # measured 0.7 % (the wheelset roll)
    assert abs(cone.shape_slope) * MM < 1e-4
    lm = geometry_robustness(library.get("LM"), tolerance_setups())
    lo, hi = lm.conicity_range
    assert hi - lo > 0.1
    assert lm.shape_slope > 0  # LM's conicity rises from 2 to 4 mm


def _geo(curve: tuple[float, ...], conicity=(0.1, 0.12), band=8 * MM) -> GeometryRobustness:
    amps = np.arange(1, 1 + len(curve)) * MM
    con = np.asarray(conicity, dtype=float)
    return GeometryRobustness(tuple(tolerance_setups()[: con.size]), con,
                              np.full(con.size, band), (), amps, np.asarray(curve),
                              float(np.interp(3 * MM, amps, curve)), band)


def _fig(name, curve=(0.1, 0.1, 0.11, 0.12), share=0.3, v=160.0, loaded_f=0.7,
         verdicts=None, band=8 * MM, conicity=(0.1, 0.12)):
    loaded = {"f": loaded_f, "f_seeds": [loaded_f - 0.01, loaded_f + 0.01], "status": "ok"}
    return RobustnessFigures(name, _geo(curve, conicity, band), share, 0.0, v, v + 20, loaded,
                             verdicts or {"f1": "pass", "f3": "pass"})


def test_rules_fail_where_the_figures_say_so():
    ref = _fig("LM")
    ok = {r.key: r.verdict for r in robustness_rules(_fig("Des1"), ref, (0.05, 0.15))}
    # no wear evolution in these figures: its two rules are n/a
    assert ok.pop("wear_life") == ok.pop("worn_conicity") == "n/a"
    assert set(ok.values()) == {"pass"}
    bad = _fig("Des1", curve=(0.12, 0.12, 0.10, 0.09), share=0.40, v=150.0, loaded_f=0.8,
               verdicts={"f1": "pass", "f3": "fail"}, band=20 * MM, conicity=(0.002, 0.1))
    got = {r.key: r.verdict for r in robustness_rules(bad, ref, (0.05, 0.15))}
    assert got == {"conicity_tolerance": "fail", "contact_band": "fail",
                   "conicity_shape": "fail", "wear_concentration": "fail",
                   "stability": "fail", "loaded_gbt5599": "fail", "loaded_objective": "fail",
                   # no wear evolution in these figures: n/a (tests/study/test_panel_wear_life.py)
                   "wear_life": "n/a", "worn_conicity": "n/a"}
    # at the edges: 5 km/h below LM is the search resolution, 5 points the wear margin
    edge = _fig("Des1", share=0.35 - 1e-9, v=155.0)
    got = {r.key: r.verdict for r in robustness_rules(edge, ref, (0.05, 0.15))}
    assert got["stability"] == "pass" and got["wear_concentration"] == "pass"
    # below 1.1 x 120 km/h fails even when LM is as low
    slow = robustness_rules(_fig("Des1", v=130.0), _fig("LM", v=130.0), (0.05, 0.15))
    assert {r.key: r.verdict for r in slow}["stability"] == "fail"
    # a figure not computed is n/a, not a pass
    none = RobustnessFigures("Des2", _geo((0.1, 0.1, 0.11, 0.12)))
    got = {r.key: r.verdict for r in robustness_rules(none, ref, (0.05, 0.15))}
    assert got["stability"] == got["wear_concentration"] == got["loaded_gbt5599"] == "n/a"
    with pytest.raises(InputError, match="band"):
        robustness_rules(ref, ref, (0.2, 0.1))


def test_panel_summary_terminal_and_report_name_the_failing_design():
    figs = {"LM": _fig("LM"),
            "Des1": _fig("Des1", curve=(0.12, 0.12, 0.10, 0.09))}
    panel = robustness_panel(figs, "LM", (0.05, 0.15), seeds=(1, 2))
    assert panel["profiles"]["LM"]["passed"]
    assert panel["profiles"]["Des1"]["failed_rules"] == ["conicity_shape"]
    lines = panel_lines(panel)
    assert lines[0] == "robustness LM: passes every rule"
    assert lines[1].startswith("robustness Des1: FAILS slope of the conicity function")
    html = render_html("t", [robustness_section(panel)])
    assert "FAILS a rule: Des1" in html and "FAIL" in html
    assert robustness_section(None) is None
    with pytest.raises(InputError, match="reference"):
        robustness_panel(figs, "Des9", (0.05, 0.15))


def test_robust_preset_design_and_required_speed():
    from treadopt.optimize.problem import ProfileDesignConfig, VehicleScenarios
    from treadopt.study.config import StudyConfig, load_wagon
    from treadopt.study.robustness import required_speed, robust_design

    paper, robust = StudyConfig(), StudyConfig.robust()
    assert (paper.preset, robust.preset) == ("paper", "robust")
    design = ProfileDesignConfig.from_best_conicity(1, runner=VehicleScenarios(
        options=(("seed", 1), ("wagon", load_wagon(None)))))
    assert robust_design(design, paper) == design  # the paper's study is untouched
    with pytest.raises(InputError, match="reference_share"):
        robust_design(design, robust)
    d = robust_design(design, robust, reference_share=0.32)
    (w, other), = d.extra_runners
    assert w == 0.5 and dict(other.options)["wagon"] == load_wagon("k2-loaded")
    assert dict(other.options)["seed"] == 1  # common seeds
    assert len(d.tolerance_setups) == 36
    assert d.wear_share_limit == pytest.approx(0.37)
    # 1.1 x 90 km/h for the paper; the robust rule asks LM's figure - 5 km/h and 132 km/h
    assert required_speed(paper, 160.0) == pytest.approx(99.0)
    assert required_speed(robust, 160.0) == pytest.approx(155.0)
    assert required_speed(robust, 120.0) == pytest.approx(132.0)
    assert required_speed(robust, None) == pytest.approx(132.0)
    with pytest.raises(InputError, match="stability_rule"):
        StudyConfig(stability_rule="none")
    with pytest.raises(InputError, match="preset"):
        StudyConfig(preset="fast")


def test_tolerance_seeds_are_feasible_at_every_set_up():
    from scipy.stats import qmc

    from treadopt.optimize.problem import (
        CASE_BOUNDS,
        ProfileDesignConfig,
        design_profile,
        outside_tolerance,
    )
    from treadopt.study.band import tolerance_seeds

    setups = tuple((s.rail, s.geometry) for s in tolerance_setups(
        gauges_mm=(1435.0, 1441.0), back_to_backs_mm=(1350.0, 1356.0), cants=(40.0,),
        rails=("CN60",)))
    design = ProfileDesignConfig.from_best_conicity(1, best_conicity=0.096, limits=(0.032, 0.16),
                                                    tolerance_setups=setups)
    lo, hi = CASE_BOUNDS[1]
    X = qmc.scale(qmc.Sobol(3, seed=1).random(32), lo, hi)
    got = tolerance_seeds(X, 3, design)
    assert 1 <= len(got) <= 3
    for x in got:
        assert not outside_tolerance(design_profile(x, design), design)
    # a band no tread meets at every set-up: nothing is offered
    narrow = ProfileDesignConfig.from_best_conicity(1, best_conicity=0.096,
                                                    limits=(0.0999, 0.1001),
                                                    tolerance_setups=setups)
    assert tolerance_seeds(X, 3, narrow).size == 0
    assert tolerance_seeds(np.zeros((0, 3)), 3, design).size == 0


def test_wear_work_positions_count_dissipation_only():
    from types import SimpleNamespace

    from treadopt.assess.wear_index import wear_work_positions

    n = 4
    ch = {"contact_s_wheel": np.full((n, 4, 2), 0.002),
          "creep_force_x": np.full((n, 4, 2), -1000.0), "creepage_x": np.full((n, 4, 2), 1e-3),
          "creep_force_y": np.zeros((n, 4, 2)), "creepage_y": np.zeros((n, 4, 2))}
    # one wheel whose lateral force (a spin share) works with its creepage: -(Fy xi_y) < 0
    ch["creep_force_y"][:, 0, 0] = 5000.0
    ch["creepage_y"][:, 0, 0] = 1e-3
    res = SimpleNamespace(channels=ch, distance=np.arange(n, dtype=float),
                          time=np.arange(n) / 200.0)
    s, w = wear_work_positions(res)
    assert s.size == w.size == n * 8
    # T-gamma = -(Fx xi_x + Fy xi_y): 1 N where only Fx works, max(0, 1 - 5) = 0 on the other
    assert np.all(w >= 0) and np.isclose(w.sum(), (n * 8 - n) * 1.0)


def test_selection_seeds_reach_every_load_state():
    # the robust study's selection re-evaluates on other seeds: the loaded state must
    # run the same ones (common seeds), or the per-seed weighted f cannot be formed
    from treadopt.optimize.problem import ProfileDesignConfig, VehicleScenarios
    from treadopt.study.config import StudyConfig, load_wagon
    from treadopt.study.robustness import robust_design, with_seeds

    design = ProfileDesignConfig.from_best_conicity(1, runner=VehicleScenarios(
        options=(("seeds", (1, 2)), ("wagon", load_wagon(None)))))
    d = with_seeds(robust_design(design, StudyConfig.robust(), reference_share=0.3), (5, 6, 7))
    assert dict(d.runner.options)["seeds"] == (5, 6, 7)
    assert dict(d.extra_runners[0][1].options)["seeds"] == (5, 6, 7)
