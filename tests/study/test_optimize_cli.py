"""``treadopt optimize``: option plumbing, errors and Ctrl-C (the pipeline is replaced by a
recorder; the real ``--quick --json`` path is tested in test_pipeline.py on the quick run)."""

from __future__ import annotations

import json
import sys
from types import SimpleNamespace

import pytest
from typer.testing import CliRunner

from treadopt import study
from treadopt.cli import app
from treadopt.optimize.backends import DaskBackend, ProcessBackend, SerialBackend
from treadopt.study import StudyConfig

runner = CliRunner()


@pytest.fixture
def captured(monkeypatch):
    """Replace the pipeline by a recorder (these tests check the CLI layer only)."""
    calls = {}

    def fake_run_study(config, out_dir, *, backend=None, resume=False, progress=None,
                       workers=None):
        calls.update(config=config, out=out_dir, backend=backend, resume=resume,
                     workers=workers)
        progress(study.StudyProgress("optimise case1", "generation 1", 1, 3, 12, 2, 0.5, 0.25,
                                     10.0))
        if calls.get("interrupt"):
            raise KeyboardInterrupt
        summary = {"format": "treadopt.run/1", "rail": "CN60", "speed_kmh": 90.0,
                   "cases": {}, "profiles": []}
        return SimpleNamespace(summary=summary)

    monkeypatch.setattr(study, "run_study", fake_run_study)
    return calls


def test_help_lists_the_options():
    res = runner.invoke(app, ["optimize", "--help"])
    assert res.exit_code == 0
    for opt in ("--quick", "--out", "--config", "--resume", "--workers", "--scheduler",
                "--method", "--case", "--seed", "--json"):
        assert opt in res.output


def test_defaults_run_the_full_paper_study(captured):
    res = runner.invoke(app, ["optimize", "--workers", "1"])
    assert res.exit_code == 0, res.output
    assert captured["config"] == StudyConfig()  # no arguments: the paper's study
    assert str(captured["out"]).endswith("treadopt-out/optimize")
    assert isinstance(captured["backend"], SerialBackend) and not captured["resume"]


def test_options_reach_the_pipeline(captured, tmp_path):
    (tmp_path / "ga").mkdir()  # a run folder to --resume
    res = runner.invoke(app, ["optimize", "--quick", "--method", "nsga2", "--case", "1",
                              "--seed", "5", "--workers", "2", "--resume", "--out",
                              str(tmp_path), "--json"])
    assert res.exit_code == 0, res.output
    cfg = captured["config"]
    assert cfg == StudyConfig.quick(method="nsga2", cases=(1,), seed=5)
    assert isinstance(captured["backend"], ProcessBackend)
    assert captured["backend"].max_workers == 2 and captured["workers"] == 2
    assert captured["resume"] and str(captured["out"]) == str(tmp_path)
    assert json.loads(res.stdout)["format"] == "treadopt.run/1"


def test_scheduler_selects_dask(captured, monkeypatch):
    monkeypatch.setattr(DaskBackend, "connect", lambda self, timeout=None: None)  # no cluster
    res = runner.invoke(app, ["optimize", "--quick", "--scheduler", "tcp://127.0.0.1:8786"])
    assert res.exit_code == 0, res.output
    backend = captured["backend"]
    assert isinstance(backend, DaskBackend) and backend.scheduler == "tcp://127.0.0.1:8786"


@pytest.mark.parametrize(("args", "name"), [
    (["--case", "3"], "--case"),
    (["--scheduler", "localhost"], "--scheduler"),
    (["--workers", "0"], "--workers"),
])
def test_bad_options_give_a_clear_error(captured, args, name):
    res = runner.invoke(app, ["optimize", "--quick", *args])
    assert res.exit_code == 2 and name in res.output and "config" not in captured


def test_ctrl_c_exits_130_and_points_to_resume(captured):
    captured["interrupt"] = True
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    assert res.exit_code == 130 and "--resume" in res.output


# -- what the engineer sees: progress, the summary table, the exit status ------------------


def _progress(stage="optimise case1", message="generation 2 (stagnant 1/2)", done=2):
    return study.StudyProgress(stage, message, done, 3, 32, 5, 0.87631, 0.5, 7.0)


def test_progress_is_plain_lines_when_not_a_terminal(monkeypatch):
    # a log file gets one line per change: no box drawing, nothing glued to the next line
    import io

    from treadopt.commands import _common
    from treadopt.commands.optimize import _Display

    buf = io.StringIO()
    monkeypatch.setattr(_common.console, "_file", buf)  # restored to None (= stderr)
    assert not _common.console.is_terminal
    with _Display() as display:  # not a terminal: plain lines, chosen by itself
        display(_progress(done=1))
        display(_progress(done=1))  # unchanged: no second line
        display(_progress(done=2))
        display(study.StudyProgress("evaluate", "profiles LM, Des1", 0, 2))
    lines = buf.getvalue().splitlines()
    assert len(lines) == 3, lines
    assert all(line.startswith("[") for line in lines)
    assert "optimise case1: generation 2 (stagnant 1/2) | 2/3 done" in lines[1]
    assert "32 evaluations, 5 cache hits | best f 0.87631 | feasible 50 %" in lines[1]
    assert not any(c in buf.getvalue() for c in "┏┃━│")


def test_live_table_keeps_its_headers_at_80_columns():
    import io

    from rich.console import Console

    from treadopt.commands.optimize import _Display

    display = _Display(plain=True)
    display.last = _progress()
    con = Console(file=io.StringIO(), width=80, record=True)
    con.print(display._table())
    text = con.export_text()
    assert max(len(line) for line in text.splitlines()) <= 80
    for header in ("stage", "done", "best f", "feasible", "time"):
        assert header in text
    assert "0.87631" in text and "2/3" in text  # no cell cut to "…"
    assert "…" not in text


SUMMARY = {
    "format": "treadopt.run/1", "rail": "CN60", "speed_kmh": 90.0,
    "load_case": {"wagon": "paper wagon (Table 2), empty", "static_wheel_load_kN": 29.87,
                  "axle_load_kN": 59.74, "total_mass_kg": 24357.0},
    "criteria": {
        "f1": {"name": "wheelset lateral acceleration RMS (straight)", "unit": "m/s^2",
               "limit": 5.0, "statistic": "RMS", "source": "UIC 518"},
        "f2": {"name": "lateral ride index W (straight)", "unit": "-", "limit": 4.25,
               "statistic": "W", "source": "GB/T 5599-2019"},
        "f3": {"name": "derailment coefficient Q/P (curve)", "unit": "-", "limit": 0.8,
               "statistic": "99.85 % quantile of 2 m block means", "source": "GB/T 5599-2019"},
        "f4": {"name": "wheel unloading ratio dP/P (curve)", "unit": "-", "limit": 0.65,
               "statistic": "99.85 % quantile of 2 m block means", "source": "GB/T 5599-2019"},
        "f5": {"name": "axle lateral force H (curve)", "unit": "N", "limit": 34.91e3,
               "statistic": "99.85 % quantile of 2 m block means", "source": "GB/T 5599-2019"}},
    "cases": {"case2": {"design_names": ["R3", "x_C", "y_C"], "design_mm": [693.0, -9.2, 0.8],
                        "feasible": False, "stop_reason": "no_feasible_design",
                        "n_evaluations": 42, "cache_hits": 7,
                        "outcome": "no feasible design in 42 evaluations"}},
    "profiles": [{"name": "LM", "conicity_3mm": 0.164, "critical_speed_kmh": 100.0,
                  "objective": {"f": 0.838, "f1": 2.57, "f2": 4.08, "f3": 0.77, "f4": 0.78,
                                "f5": 24630.0, "status": "ok"},
                  "verdicts": {"f1": "pass", "f2": "pass", "f3": "pass", "f4": "fail",
                               "f5": "pass"}}],
    "warnings": [],
}


def test_summary_table_shows_units_limits_and_verdicts(monkeypatch):
    def fake_run_study(config, out_dir, **kw):
        return SimpleNamespace(summary=SUMMARY)

    monkeypatch.setattr(study, "run_study", fake_run_study)
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    text = " ".join(res.output.split())
    assert "0.78 fail" in text and "0.77 pass" in text  # verdicts in the table
    assert "34.91" in text and "24.63 pass" in text  # f5 and its limit both in kN
    assert "kN" in text and "m/s^2" in text
    assert "static wheel load 29.9 kN" in text  # the load case is stated
    assert "99.85 % quantile of 2 m block means" in text  # the statistic is named
    assert "no feasible design in 42 evaluations" in text
    # a finished study with a case that found nothing feasible did not end "ok"
    assert res.exit_code == 1 and isinstance(res.exception, SystemExit)
    assert "not ok: case2: no feasible design (exit status 1)" in text


def test_a_study_that_ended_ok_exits_0(captured):
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    assert res.exit_code == 0, res.output


# -- issue 23: what a new user is shown ------------------------------------------------------


def test_nsga2_without_pymoo_is_refused_before_anything_runs(captured, monkeypatch, tmp_path):
    # item 13: the optional [moo] extra is checked with the other inputs, not after the
    # conicity study; nothing is computed or written, the message says what to install
    monkeypatch.setitem(sys.modules, "pymoo", None)  # "import pymoo" raises ImportError
    out = tmp_path / "run"
    res = runner.invoke(app, ["optimize", "--quick", "--method", "nsga2", "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert "pip install 'treadopt[moo]'" in res.stderr and "pymoo" in res.stderr
    assert "config" not in captured and not out.exists()


PRESENTED = {
    **SUMMARY,
    "selection_seeds": [1, 2, 3, 4, 5, 6],
    "config": {"stability_margin": 1.1},
    # the GA optimum (cases) differs from the design chosen on the selection seeds (profiles)
    "cases": {"case1": {"design_names": ["R2", "R3", "x_O1"], "design_mm": [105.7, 517.6, -25.24],
                        "feasible": True, "stop_reason": "converged", "n_evaluations": 90,
                        "cache_hits": 11, "outcome": "best design at generation 3 of 5"}},
    "design_selection": {"case1": {"chosen_rank": 1, "chosen_ga_rank": 2, "note": "",
                                   "required_speed_kmh": 99.0, "candidates": []}},
    "profiles": [
        {**SUMMARY["profiles"][0], "critical_speed_kmh": 150.0,
         "stability": {"required_speed_kmh": 99.0, "conservative_kmh": 120.0,
                       "median_kmh": 150.0, "windows_kmh": [], "verdict": "pass"}},
        {**SUMMARY["profiles"][0], "name": "Des1", "case": "case1",
         "design_names": ["R2", "R3", "x_O1"], "design_mm": [108.214, 516.8, -25.2343],
         "critical_speed_kmh": 173.0,
         "stability": {"required_speed_kmh": 99.0, "conservative_kmh": 140.0,
                       "median_kmh": 173.0, "windows_kmh": [[140.0, 150.0]],
                       "verdict": "pass"}}],
}


def _fake_with_warning(monkeypatch, summary):
    """A pipeline that logs its summary warnings the way run_study does."""
    import logging

    from treadopt.study.pipeline import SUMMARY_WARNING

    def fake_run_study(config, out_dir, *, progress=None, **kw):
        progress(study.StudyProgress("optimise case1", "generation 1", 1, 3, 12, 2, 0.5, 0.25))
        for text in summary["warnings"]:
            logging.getLogger("treadopt.study").warning(text, extra={SUMMARY_WARNING: True})
        return SimpleNamespace(summary=summary)

    monkeypatch.setattr(study, "run_study", fake_run_study)


def test_the_case_line_shows_the_presented_design_and_the_stability_figures(monkeypatch):
    # items 6 and 7: the design of profiles/Des1.csv (chosen on the selection seeds), not
    # the GA optimum; the conservative and median critical speeds, the unstable window and
    # the required speed with the verdict the decision took
    _fake_with_warning(monkeypatch, PRESENTED)
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    out = " ".join(res.stdout.split())
    assert "case1: Des1 (R2 = 108.2, R3 = 516.8, x_O1 = -25.23 mm; GA rank 2" in out
    assert "105.7" not in out
    assert "6 selection seeds" in out
    assert "critical speed: conservative │ km/h │ >= 99 │ 120 pass │ 140 pass" in out
    assert "critical speed: median │ km/h │ │ 150 │ 173" in out
    assert "unstable speed windows │ km/h │ │ none │ 140-150" in out
    assert "stable up to 99 km/h (1.1 x 90 km/h" in out


def test_robust_stability_rule_is_named_with_its_three_parts(monkeypatch):
    # the robust preset's requirement is not 1.1 x 90 km/h alone (docs/robustness.md,
    # stability rule): the line under the table says which three figures it is the largest of
    robust = {**PRESENTED, "config": {"stability_margin": 1.1, "stability_rule": "lm"}}
    _fake_with_warning(monkeypatch, robust)
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    out = " ".join(res.stdout.split())
    assert ("stable up to 99 km/h (the largest of 1.1 x 90 km/h, 1.1 x 120 km/h and LM's "
            "conservative critical speed minus the search tolerance;") in out


def test_results_on_stdout_progress_and_warnings_once_on_stderr(monkeypatch):
    # items 8 and 10: `treadopt optimize > out.txt` keeps the results; a warning of the
    # summary is printed once (not by the log handler and again with the results)
    _fake_with_warning(monkeypatch, {**PRESENTED, "warnings": ["case1: something to know"]})
    res = runner.invoke(app, ["optimize", "--quick", "--workers", "1"])
    assert res.exit_code == 0, res.output
    assert "f, objective (paper Eq. 21)" in res.stdout and "report:" in res.stdout
    assert "f, objective" not in res.stderr
    assert "optimise case1: generation 1" in res.stderr  # progress (plain lines here)
    assert "generation 1" not in res.stdout
    assert res.output.count("case1: something to know") == 1
    assert res.stderr.count("case1: something to know") == 1
