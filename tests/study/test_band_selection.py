"""The g3 band rule (edge optimum, unreachable band) and the Des selection (synthetic studies)."""

from __future__ import annotations

import numpy as np
import pytest

from treadopt.optimize.problem import ProfileDesignConfig, design_profile
from treadopt.profiles import library
from treadopt.stability.conicity_study import ConicityStudyResult, contact_points_3mm, design_cones
from treadopt.stability.hunting_seeds import SeedCriticalSpeed, SeedRun, SpeedLevel
from treadopt.study import band as band_module
from treadopt.study.band import NO_BAND, case_band, reachable_conicities
from treadopt.study.selection import select_design

KMH = 1 / 3.6
CONES = np.linspace(0.032, 0.16, 7)


@pytest.fixture(autouse=True)
def smaller_sample(monkeypatch):
    # 128 Sobol points instead of 512 keep these tests short; the found ranges quoted in
    # the comments hold for both
    monkeypatch.setattr(band_module, "SAMPLE_POINTS", 128)


@pytest.fixture(scope="module")
def cones():
    slopes, actual = design_cones(CONES)
    return slopes, actual


def study_with(cones, speeds_kmh):
    """A ConicityStudyResult of the 7 cones 0.032-0.16 with given (conservative) speeds."""
    slopes, actual = cones
    v = np.asarray(speeds_kmh, dtype=float) * KMH
    best = int(np.argmax(v))
    z1, z2 = contact_points_3mm(library.conical_tread(slopes[best]))
    return ConicityStudyResult(slopes, actual, v, ("bracketed",) * 7, best, z1, z2,
                               statistic="conservative", conservative_speeds=v,
                               median_speeds=v + 5 * KMH)


def design_for(study, case):
    return ProfileDesignConfig.from_conicity_study(study, case)


def test_interior_reachable_optimum_keeps_the_papers_band(cones):
    # best cone 0.096 (index 3 of 0.032..0.16 in steps of 0.0213): case-1 treads on its
    # points reach 0.108-0.136 (found), inside best +- 0.03 (the example study's band):
    # the paper's situation, so g3 = best +- band
    study = study_with(cones, [100, 110, 120, 140, 130, 125, 105])
    cfg, band = case_band(design_for(study, 1), study, 99 * KMH, 0.03)
    assert band.rule == "paper" and cfg.limits is None
    assert band.limits == pytest.approx((study.best_conicity - 0.03, study.best_conicity + 0.03))
    # with +- 0.01 the same case cannot reach the band (0.086-0.106): the admissible rule
    _, narrow = case_band(design_for(study, 1), study, 99 * KMH, 0.01)
    assert narrow.rule == "admissible" and "reaches best +- band" in narrow.note


def test_edge_optimum_gives_the_admissible_band(cones):
    # the current wagon model's situation: the critical speed falls with the conicity and
    # peaks at the edge 0.032; cones 0.032-0.117 are stable to 99 km/h, 0.139 and 0.16 not
    study = study_with(cones, [150, 145, 140, 120, 105, 95, 90])
    cfg, band = case_band(design_for(study, 1), study, 99 * KMH, 0.01)
    assert band.rule == "admissible"
    assert band.admissible == pytest.approx((study.conicities[0], study.conicities[4]))
    reach = reachable_conicities(design_for(study, 1))
    # the band is the admissible span (the case reaches part of it: found 0.056 upwards)
    assert band.limits == pytest.approx(band.admissible)
    assert reach.min() < band.limits[1] and reach.max() > band.limits[0]
    assert cfg.conicity_limits == band.limits and "edge" in band.note


def test_band_carries_the_sample_treads_inside_it(cones):
    # the GA seeds (band.py rule 5) are sample treads that hold g1-g3: each builds, and its
    # conicity lies inside the band; seed_designs spreads k of them over the sample
    from treadopt.optimize.problem import design_conicity

    study = study_with(cones, [150, 145, 140, 120, 105, 95, 90])
    cfg, band = case_band(design_for(study, 1), study, 99 * KMH, 0.01)
    assert band.rule == "admissible" and len(band.seeds) > 5
    lo, hi = band.limits
    for x in band.seeds[:5]:
        assert lo < design_conicity(design_profile(np.array(x), cfg), cfg) < hi
    picked = band_module.seed_designs(band, 5)
    assert picked.shape == (5, 3)
    assert tuple(picked[0]) == band.seeds[0] and tuple(picked[-1]) == band.seeds[-1]
    assert band.to_json()["sample_treads_in_band"] == len(band.seeds)
    # too few in the band's sample: the Sobol sequence is continued (its prefix is the
    # same sample, so the first seed stays)
    few = band_module.replace(band, seeds=band.seeds[:1])
    more = band_module.seed_designs(few, 4, cfg, max_points=256)
    assert len(more) == 4 and tuple(more[0]) == band.seeds[0]


def test_unreachable_band_falls_back_to_the_stability_check(cones):
    # only the 0.032 cone is admissible: its span (+- band) is below every case-1 tread
    # built on its points (they reach >= 0.056, computed from the sample), so no band
    study = study_with(cones, [150, 95, 90, 85, 80, 75, 70])
    cfg, band = case_band(design_for(study, 1), study, 99 * KMH, 0.01)
    assert band.rule == "stability-check" and band.limits == NO_BAND
    assert cfg.conicity_limits == NO_BAND and "direct stability check" in band.note
    # band_rule = paper keeps the paper's band whatever happens
    _, paper = case_band(design_for(study, 1), study, 99 * KMH, 0.01, band_rule="paper")
    assert paper.rule == "paper"


def test_case_without_a_tread_takes_the_points_of_another_cone(cones, monkeypatch):
    # the default 512-point sample: case 2's constructible region is ~0.5 % of its box
    monkeypatch.setattr(band_module, "SAMPLE_POINTS", 512)
    # case 2 cannot construct a tread with the 0.032 cone's points (g1/g2 everywhere in
    # the sample, found); the rule takes the points of the next cone by critical speed
    # that gives constructible treads
    study = study_with(cones, [150, 145, 140, 120, 105, 95, 90])
    assert reachable_conicities(design_for(study, 2)).size == 0
    cfg, band = case_band(design_for(study, 2), study, 99 * KMH, 0.01)
    assert band.rule in ("admissible", "stability-check")
    assert band.cone_conicity != pytest.approx(study.best_conicity)
    assert band.reachable is not None and reachable_conicities(cfg).size > 0


def _widest_flangeway():
    # gauge 1441 mm, back-to-back 1350 mm, rails at 1:20: the set-up of the robustness
    # panel's tolerance set at which flat-centred treads lose their conicity
    from treadopt.study.robustness import tolerance_setups

    return tuple((s.rail, s.geometry) for s in tolerance_setups(
        gauges_mm=(1441.0,), back_to_backs_mm=(1350.0,), cants=(20.0,), rails=("CN60",)))


def test_tolerance_set_takes_the_points_of_a_cone_that_holds_the_band(cones):
    # band.py rule 6.  The edge optimum's 0.032 cone gives case-1 treads in the admissible
    # band at the nominal set-up, but none of them stays in it at the widest flangeway
    # (found: their conicity falls below 0.032 there); the rule moves on, by critical
    # speed, to the first cone whose points give a tread that does (found: 0.075)
    from dataclasses import replace

    from treadopt.optimize.problem import design_conicity
    from treadopt.study.band import tolerance_seeds

    setups = _widest_flangeway()
    study = study_with(cones, [150, 145, 140, 120, 105, 95, 90])
    plain_cfg, plain = case_band(design_for(study, 1), study, 99 * KMH, 0.01)
    assert plain.cone_conicity == pytest.approx(study.best_conicity) and plain.seeds
    assert plain.tolerance_seeds == ()
    held = tolerance_seeds(np.asarray(plain.seeds), 1, replace(plain_cfg,
                                                                tolerance_setups=setups))
    assert held.size == 0  # the best cone's treads all leave the band there
    cfg, band = case_band(replace(design_for(study, 1), tolerance_setups=setups), study,
                          99 * KMH, 0.01)
    assert band.rule == "admissible" and band.limits == pytest.approx(plain.limits)
    assert band.cone_conicity > study.best_conicity + 1e-3
    assert "every set-up of the tolerance set" in band.note
    assert 1 <= len(band.tolerance_seeds) <= band_module.TOLERANCE_SEEDS
    lo, hi = band.limits
    for x in band.tolerance_seeds:
        wheel = design_profile(np.array(x), cfg)
        assert lo < design_conicity(wheel, cfg) < hi
        for rail, geometry in setups:
            assert lo < design_conicity(wheel, cfg, rail, geometry) < hi
    assert band.to_json()["sample_treads_in_band_at_every_setup"] == len(band.tolerance_seeds)
    # on the robust GA's 0.01 mm design grid the seeds are grid points, so the GA evaluates
    # the very designs rule 6 checked (MPGAConfig.resolution snaps every decoded design)
    step = 1e-5
    cfg_g, grid = case_band(replace(design_for(study, 1), tolerance_setups=setups), study,
                            99 * KMH, 0.01, resolution=step)
    assert grid.tolerance_seeds and grid.resolution == step
    for x in grid.seeds + grid.tolerance_seeds:
        k = (np.array(x) - np.asarray(cfg_g.lower)) / step
        np.testing.assert_allclose(k, np.round(k), atol=1e-6)


def test_no_cone_holding_the_band_keeps_the_rule_2_choice(cones, monkeypatch):
    # a band of the three lowest cones (0.032-0.075) that no checked tread holds at the
    # widest flangeway (found: no checked in-band tread of the 0.032 and 0.053 cones stays
    # in it there; the 0.075 cone's treads lie above 0.075 at nominal): the best cone's
    # points stay, and the note says so
    from dataclasses import replace

    monkeypatch.setattr(band_module, "TOLERANCE_CHECKS", 8)
    study = study_with(cones, [150, 145, 140, 85, 80, 75, 70])
    cfg, band = case_band(replace(design_for(study, 1), tolerance_setups=_widest_flangeway()),
                          study, 99 * KMH, 0.01)
    assert band.rule == "admissible"
    assert band.cone_conicity == pytest.approx(study.best_conicity)
    assert band.tolerance_seeds == () and "no studied cone's points" in band.note


def _check_result(unstable_at_kmh):
    """A stability-check result: unstable seeds at that speed (or none)."""
    speeds = [99.0] if unstable_at_kmh is None else [unstable_at_kmh]
    level = SpeedLevel(speeds[0] * KMH, (
        SeedRun(speeds[0] * KMH, 1, "stable" if unstable_at_kmh is None else "bogie_hunting",
                unstable_at_kmh is not None, "limit_cycle", 9e-3, 2.9),))
    return SeedCriticalSpeed((1,), (level,), 1 * KMH, complete=unstable_at_kmh is None)


def test_selection_goes_down_the_ranking():
    design = ProfileDesignConfig.from_best_conicity(1, 0.107)
    x = [np.array([0.09 + 0.005 * k, 0.65, -0.0252]) for k in range(4)]
    ranking = [(x[0], 0.80, {}), (x[1], 0.82, {}), (x[2], 0.85, {}), (x[3], 0.96, {})]
    verdicts = {0: 99.0, 1: 80.0, 2: None}
    seen = []

    def check(wheel, speed):
        k = len(seen)
        seen.append(speed)
        return _check_result(verdicts[k])

    sel = select_design(1, ranking, design, 0.95, check, 99 * KMH)
    assert sel.chosen.rank == 3 and sel.chosen.verdict == "chosen"
    assert [c.verdict for c in sel.tried] == ["unstable", "unstable", "chosen"]
    assert sel.tried[1].unstable_speed == pytest.approx(80 * KMH)
    assert seen == [99 * KMH] * 3
    assert "candidate #3" in sel.note and "#1 (unstable at 99 km/h)" in sel.note
    np.testing.assert_array_equal(design_profile(sel.chosen.x, design).height(0.0),
                                  design_profile(x[2], design).height(0.0))
    # every candidate better than LM fails: nothing is presented, and the GA's fourth
    # design (worse than LM) is not tried for stability
    seen.clear()
    verdicts.update({2: 70.0})
    none = select_design(1, ranking, design, 0.95, check, 99 * KMH)
    assert none.chosen is None and not none.presented and "not presented" in none.note
    assert none.tried[-1].verdict == "not better than LM" and len(seen) == 3
    # no check: the GA optimum
    assert select_design(1, ranking, design, 0.95, None, 99 * KMH).chosen.rank == 1
    # a re-evaluated ranking (selection seeds) records the GA's f of each candidate
    sel = select_design(1, ranking, design, 0.95, None, 99 * KMH, ga_f=[0.7, 0.9, 0.8, 1.0])
    assert sel.chosen.ga_f == 0.7 and sel.chosen.to_json()["ga_f"] == 0.7


def test_every_re_evaluated_candidate_is_recorded_with_its_ga_rank():
    # issue 23 item 6: on the selection seeds the GA's second design ranks first and is
    # chosen; the note does not call it the GA optimum, and all three re-evaluated
    # candidates are listed (also the one below the chosen and one that failed a run)
    design = ProfileDesignConfig.from_best_conicity(1, 0.107)
    x = [np.array([0.09 + 0.005 * k, 0.65, -0.0252]) for k in range(3)]
    ranking = [(x[1], 0.80, {}), (x[0], 0.84, {})]  # re-ranked: GA ranks 2 and 1
    sel = select_design(1, ranking, design, 0.95, lambda wheel, speed: _check_result(None),
                        99 * KMH, ga_f=[0.78, 0.77], ga_rank=[2, 1],
                        failed=[(x[2], 0.79, 3, "derailed")])
    assert sel.chosen.ga_rank == 2 and "GA optimum is" not in sel.note
    assert "GA rank 2" in sel.note
    data = sel.to_json()
    assert data["chosen_ga_rank"] == 2 and data["required_speed_kmh"] == 99.0
    assert [c["ga_rank"] for c in data["candidates"]] == [2, 1, 3]
    assert [c["verdict"] for c in data["candidates"]] == [
        "chosen", "ranked below the chosen design",
        "a run failed on the selection seeds (derailed)"]
    assert data["candidates"][0]["stability_check"]["verdict"] == "pass"
    assert data["candidates"][2]["f"] is None
