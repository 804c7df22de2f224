"""The wear life in the robustness panel (treadopt.study.wear_life, docs/robustness.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from treadopt.errors import InputError
from treadopt.profiles import library
from treadopt.report.html import render_html
from treadopt.report.robustness import robustness_section
from treadopt.study.robustness import (
    WEAR_LIFE_TOLERANCE,
    WORN_CONICITY_MARGIN,
    GeometryRobustness,
    RobustnessFigures,
    panel_lines,
    robustness_panel,
    robustness_rules,
    tolerance_setups,
)
from treadopt.study.wear_life import (
    PanelWearSettings,
    WearLifeFigures,
    panel_wear_life,
    wear_life_from_records,
)

MM = 1e-3
BAND = (0.05, 0.15)


def _geo() -> GeometryRobustness:
    amps = np.arange(1, 5) * MM
    curve = np.array([0.1, 0.1, 0.11, 0.12])
    con = np.array([0.1, 0.12])
    return GeometryRobustness(tuple(tolerance_setups()[:2]), con, np.full(2, 8 * MM), (), amps,
                              curve, 0.1, 8 * MM)


def _life(limit_km=81606.0, conicity=0.08, reached=100000.0, stopped=None):
    hit = limit_km is not None
    return WearLifeFigures(
        limit_km, "Sh_mm" if hit else None, "max" if hit else None, 36.0 if hit else None,
        "left" if hit else None, "EBO" if hit else None, reached, 100000.0, stopped,
        conicity, None if conicity is None else conicity - 0.05,
        None if conicity is None else conicity + 0.05, 0 if conicity is None else 5,
        20000.0, 37.5, 38.0, 14.1, 40)


def _fig(name, life, note=None):
    return RobustnessFigures(name, _geo(), wear_life=life, wear_life_note=note)


def _verdicts(design, reference):
    return {r.key: r.verdict for r in robustness_rules(design, reference, BAND)
            if r.key in ("wear_life", "worn_conicity")}


def test_wear_life_rules_pass_fail_and_na():
    # LM: Sh 36 mm at 81 606 km (docs/wear-evolution.md §7.2, USFD), worn conicity 0.08
    lm = _fig("LM", _life())
    need = (1 - WEAR_LIFE_TOLERANCE) * 81606.0
    assert _verdicts(_fig("Des1", _life(need, 0.08 + WORN_CONICITY_MARGIN - 1e-9)), lm) == {
        "wear_life": "pass", "worn_conicity": "pass"}
    assert _verdicts(_fig("Des1", _life(need - 1.0, 0.08 + WORN_CONICITY_MARGIN + 1e-3)),
                     lm) == {"wear_life": "fail", "worn_conicity": "fail"}
    # outlasts the 100 000 km run: longer than LM's 81 606 km
    assert _verdicts(_fig("Des1", _life(None)), lm)["wear_life"] == "pass"
    # derailed at 42 210 km before a limit: the worn wheel's life ends there; no conicity
    stopped = _fig("Des1", _life(None, None, 42210.0, "stopped at 42210 km: a run derailed"))
    assert _verdicts(stopped, lm) == {"wear_life": "fail", "worn_conicity": "n/a"}
    rules = {r.key: r for r in robustness_rules(stopped, lm, BAND)}
    assert rules["wear_life"].value == "stopped at 42210 km before a limit"
    assert rules["worn_conicity"].value.startswith("n/a (the run stopped at 42210 km")
    # LM outlasts its run: only a clearly shorter design life is known
    lm_long = _fig("LM", _life(None))
    assert _verdicts(_fig("Des1", _life(50000.0)), lm_long)["wear_life"] == "fail"
    assert _verdicts(_fig("Des1", _life(95000.0)), lm_long)["wear_life"] == "n/a"
    assert _verdicts(_fig("Des1", _life(None)), lm_long)["wear_life"] == "n/a"
    # not computed (the quick preset): n/a with the reason, never a value
    off = _fig("Des1", None, "not computed: panel_wear_life is off")
    got = {r.key: r for r in robustness_rules(off, _fig("LM", None), BAND)}
    assert got["wear_life"].verdict == got["worn_conicity"].verdict == "n/a"
    assert got["wear_life"].value == "n/a (not computed: panel_wear_life is off)"
    assert _verdicts(off, lm) == {"wear_life": "n/a", "worn_conicity": "n/a"}


def test_panel_terminal_and_report_show_the_wear_life_side_by_side():
    figs = {"LM": _fig("LM", _life()), "Des1": _fig("Des1", _life(60000.0, 0.2)),
            "Des2": _fig("Des2", _life(None, 0.1))}
    panel = robustness_panel(figs, "LM", BAND, wear_life=PanelWearSettings(), wear_life_s=12.0)
    assert panel["profiles"]["Des1"]["failed_rules"] == ["wear_life", "worn_conicity"]
    assert panel["profiles"]["Des2"]["passed"]
    assert panel["wear_life"]["law"] == "usfd"
    assert panel["profiles"]["LM"]["wear_life"]["life_km"] == 81606.0
    lines = panel_lines(panel)
    assert lines[1].startswith("robustness Des1: FAILS mileage to the first re-profiling limit")
    life = [x for x in lines if x.startswith("wear life ")]
    assert len(life) == 3
    assert "first re-profiling limit 60000 km (Sh_mm max 36 mm, left wheel): FAIL" in life[1]
    assert "not reached by 100000 km: pass" in life[2]
    html = render_html("t", [robustness_section(panel)])
    assert "Wear life" in html and "usfd law" in html
    assert "81606 km (Sh_mm max 36 mm, left wheel)" in html
    # no wear evolution: the rows say n/a and why
    off = {n: _fig(n, None, "not computed: panel_wear_life is off (always in --quick)")
           for n in ("LM", "Des1")}
    off_panel = robustness_panel(off, "LM", BAND)
    html = render_html("t", [robustness_section(off_panel)])
    assert "not computed: panel_wear_life is off" in html
    # the terminal says it once, not two n/a figures per profile
    lines = [x for x in panel_lines(off_panel) if x.startswith("wear life")]
    assert lines == ["wear life: not computed: panel_wear_life is off (always in --quick)"]


def test_figures_from_a_constructed_history():
    # Sh rising linearly 27 -> 37 mm over 100 000 km crosses the EBO 36 mm at 90 000 km
    # (linear interpolation, treadopt.wear.measures.first_limit); conicity alternating
    # 0.0 / 0.3 with 0.1 at 100 000 km: the median of the window is not the last value
    km = np.linspace(0.0, 100000.0, 11)
    con = [0.11, 0.3, 0.0, 0.3, 0.0, 0.3, 0.0, 0.3, 0.0, 0.3, 0.1]

    def side(k, dsd=0.0):
        return {"Sd_mm": 33.0 - dsd, "Sh_mm": 27.0 + 1e-4 * k, "qR_mm": 9.7, "hollow_mm": 0.0}

    records = [{"mileage_km": float(k), "conicity_3mm": c, "left": side(k),
                "right": side(k, 0.1)} for k, c in zip(km, con, strict=True)]
    got = wear_life_from_records(records, 100000.0, 20000.0)
    assert got.limit_km == pytest.approx(90000.0)
    assert (got.limit_measure, got.limit_kind, got.limit_bound_mm) == ("Sh_mm", "max", 36.0)
    assert got.stopped is None and got.life_km == pytest.approx(90000.0)
    # states at 80 000, 90 000, 100 000 km: 0.0, 0.3, 0.1
    assert got.conicity_states == 3
    assert got.conicity == pytest.approx(0.1)
    assert (got.conicity_min, got.conicity_max) == (pytest.approx(0.0), pytest.approx(0.3))
    assert got.end_sd_mm == pytest.approx(32.9) and got.end_sh_mm == pytest.approx(37.0)
    # stopped at 50 000 km: the limit is not reached, no worn conicity
    short = wear_life_from_records(records[:6], 100000.0, 20000.0, "a run derailed")
    assert short.limit_km is None and short.conicity is None
    assert short.stopped == "a run derailed" and short.life_km == pytest.approx(50000.0)
    with pytest.raises(InputError, match="window_km"):
        wear_life_from_records(records, 100000.0, 0.0)


def test_settings_are_validated_and_in_the_run_config():
    from treadopt.study.config import StudyConfig

    for kw, name in (({"law": "x"}, "law"), ({"mileage_km": 500.0}, "mileage_km"),
                     ({"window_km": 2e5}, "window_km"), ({"max_depth_step_mm": 3.0},
                                                         "max_depth_step_mm"),
                     ({"seeds": 1.5}, "seeds")):
        with pytest.raises(InputError, match=f"panel_wear_life.{name}"):
            PanelWearSettings(**kw)
    assert StudyConfig().panel_wear_life == PanelWearSettings()
    assert StudyConfig.quick().panel_wear_life is None
    assert StudyConfig.robust(quick=True).panel_wear_life is None
    c = StudyConfig.from_dict({"panel_wear_life": {"seeds": 2}})
    assert c.panel_wear_life == PanelWearSettings(seeds=2)
    assert StudyConfig.from_dict(c.to_dict()) == c
    assert c.to_dict()["panel_wear_life"]["max_depth_step_mm"] == 0.5
    assert StudyConfig.from_dict({"panel_wear_life": False}).panel_wear_life is None
    with pytest.raises(InputError, match="panel_wear_life"):
        StudyConfig.from_dict({"panel_wear_life": {"depth": 1.0}})


def test_panel_wear_life_agrees_with_run_wear_on_a_tiny_duty():
    from treadopt.wear.duty import Duty, RunningCase
    from treadopt.wear.evolution import run_wear

    # one loaded R600 curve, 1 seed, 0.3 mm steps, 3 000 km: 4 steps of one short run
    # (measured; about 2 s)
    duty = Duty((RunningCase("R600", 1.0, 600.0, 0.12, 20.0, 80 / 3.6, wagon="k2-loaded",
                             length=40.0),), seeds=(7,), lead=40.0, settle=10.0)
    settings = PanelWearSettings(mileage_km=3000.0, window_km=2500.0, max_depth_step_mm=0.3)
    lm, rail = library.get("LM"), library.get("CN60")
    got = panel_wear_life(lm, rail, settings, duty=duty)
    hist = run_wear(lm, rail, duty.with_seeds((1,)), settings.wear_settings(), 3000e3)
    assert got.steps == len(hist.records) - 1 >= 2
    assert got.stopped is None and got.reached_km == pytest.approx(3000.0)
    window = [r["conicity_3mm"] for r in hist.records if r["mileage_km"] >= 500.0 - 1e-6]
    assert got.conicity_states == len(window) >= 3
    assert got.conicity == pytest.approx(float(np.median(window)), abs=1e-12)
    last = hist.records[-1]
    assert got.end_sh_mm == pytest.approx(max(last["left"]["Sh_mm"], last["right"]["Sh_mm"]))
    # 3 000 km reaches no limit on LM (Sh 27 mm new, 36 mm limit; 27.7 mm here)
    assert got.limit_km is None and got.life_text() == "not reached by 3000 km"
    assert math.isfinite(got.wall_s)


def test_a_case_without_g3_band_has_no_tolerance_verdict_and_the_panel_still_runs():
    # a Des from a stability-check case (band.py rule 3c: g3 replaced by the direct
    # stability check, limits NO_BAND) used to stop the whole panel ("band invalid");
    # its conicity rule is n/a with the figures shown, the other rules still judged
    from treadopt.study.band import NO_BAND

    lm, des = _fig("LM", _life()), _fig("Des2", _life())
    rules = {r.key: r for r in robustness_rules(des, lm, NO_BAND)}
    assert rules["conicity_tolerance"].verdict == "n/a"
    assert rules["conicity_tolerance"].value == "0.100-0.120 over 2 set-ups"
    assert "no g3 band" in rules["conicity_tolerance"].limit
    assert rules["conicity_shape"].verdict == "pass" and rules["wear_life"].verdict == "pass"
    panel = robustness_panel({"LM": lm, "Des2": des}, "LM", {"LM": BAND, "Des2": NO_BAND})
    assert panel["profiles"]["Des2"]["passed"] and panel["profiles"]["Des2"]["band"] == [0.0,
                                                                                         0.999]
    assert "robustness Des2: passes every rule (not judged: conicity at 3 mm over the " \
        "tolerance set" in panel_lines(panel)[1]
    with pytest.raises(InputError, match="band"):
        robustness_rules(des, lm, (0.0, 0.5))
