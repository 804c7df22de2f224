"""What the CLI prints is what it was given: units in brackets survive help, errors, tables."""

from __future__ import annotations

import re

import click
import pytest
import typer
from typer.testing import CliRunner

from treadopt.cli import app

runner = CliRunner()
_BRACKETS = re.compile(r"\[[^\]]+\]")


def _flat(text: str) -> str:
    return " ".join(text.split())


def _commands() -> dict[str, click.Command]:
    return typer.main.get_command(app).commands


def test_geometry_help_shows_units_in_brackets():
    res = runner.invoke(app, ["geometry", "--help"])
    assert res.exit_code == 0
    text = _flat(res.output)
    assert "Track gauge [mm]," in text  # Rich markup would print "Track gauge ,"
    assert "Nominal rolling radius [mm]." in text


@pytest.mark.parametrize("name", sorted(_commands()))
def test_every_bracketed_help_text_is_shown(name):
    # every "[mm]", "[km/h]", "[kN]", "[m]" ... of every option's help reaches the screen
    command = _commands()[name]
    res = runner.invoke(app, [name, "--help"])
    assert res.exit_code == 0, res.output
    text = _flat(res.output)
    helps = [command.help or ""] + [getattr(p, "help", "") or "" for p in command.params]
    wanted = [b for h in helps for b in _BRACKETS.findall(h)]
    missing = [b for b in wanted if b not in text]
    assert missing == []


def test_toml_table_name_in_an_error_is_shown(tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text("mpga = 1\n")
    res = runner.invoke(app, ["optimize", "--quick", "--config", str(cfg),
                              "--out", str(tmp_path / "run")])
    assert res.exit_code == 2
    assert "[mpga] must be a table" in _flat(res.output)
    assert not (tmp_path / "run").exists()  # nothing started


def test_units_in_table_headers_are_shown(tmp_path):
    res = runner.invoke(app, ["geometry", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "amplitude [mm]" in res.output


# -- errors in the unit the user typed; one speed range -------------------------------------


def test_speed_error_names_the_option_in_kmh():
    res = runner.invoke(app, ["assess", "--speed-kmh", "-5"])
    assert res.exit_code == 2
    assert "--speed-kmh = -5 km/h is invalid; valid: (0, 400] km/h" in _flat(res.output)
    assert "m/s" not in res.output


def test_gauge_error_names_the_option_in_mm(tmp_path):
    res = runner.invoke(app, ["geometry", "--gauge-mm", "0", "--out", str(tmp_path)])
    assert res.exit_code == 2
    assert "--gauge-mm = 0 mm is invalid; valid: [900, 1800] mm" in _flat(res.output)
    res = runner.invoke(app, ["geometry", "--b2b-mm", "1500", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "--b2b-mm = 1500 mm" in res.output
    assert "< --gauge-mm = 1435 mm" in _flat(res.output)


@pytest.mark.parametrize("args", [
    ["simulate", "--speed-kmh", "401"],
    ["assess", "--speed-kmh", "401"],
    ["compare", "--wheel", "LM", "--speed-kmh", "401"],
    ["hunting", "--speed-max-kmh", "401"],
    ["conicity-study", "--speed-max-kmh", "401"],
    ["creep", "--law", "polach2005", "--normal-force-kn", "50", "--creepage-x", "0",
     "--creepage-y", "0.001", "--spin-per-m", "0", "--speed-kmh", "401"],
])
def test_one_speed_range_for_every_command(args, tmp_path):
    from treadopt.limits import SPEED_RANGE_TEXT

    res = runner.invoke(app, [*args, "--out", str(tmp_path)] if args[0] in (
        "compare",) else args)
    assert res.exit_code == 2, res.output
    assert f"valid: {SPEED_RANGE_TEXT}" in _flat(res.output)
    assert SPEED_RANGE_TEXT == "(0, 400] km/h"


def test_study_settings_use_the_same_speed_range():
    from treadopt.errors import InputError
    from treadopt.study import ConicitySettings, StudyConfig

    for make in (lambda: StudyConfig(speed_kmh=401.0),
                 lambda: ConicitySettings(speed_max_kmh=401.0)):
        with pytest.raises(InputError, match=r"valid: \(0, 400\] km/h"):
            make()
    assert ConicitySettings(speed_max_kmh=400.0).speed_max_kmh == 400.0


def test_geometry_option_ranges_are_those_of_the_geometry():
    # the mm ranges of the CLI must be WheelsetGeometry's own (metres): both edges
    # accepted, a step beyond rejected by the geometry itself
    from treadopt.commands.geometry import GEOMETRY_MM
    from treadopt.contact.geometry import WheelsetGeometry
    from treadopt.errors import InputError

    base = {"gauge": 1.435, "back_to_back": 1.353}
    for _option, (name, low, high) in GEOMETRY_MM.items():
        for edge, beyond in ((low, low - 1.0), (high, high + 1.0)):
            kw = dict(base, **{name: edge * 1e-3})
            if name == "back_to_back":
                kw["gauge"] = 1.8
            if name == "gauge":
                kw["back_to_back"] = min(1.353, edge * 1e-3 - 0.01)
            WheelsetGeometry(**kw)
            with pytest.raises(InputError):
                WheelsetGeometry(**dict(kw, **{name: beyond * 1e-3}))


@pytest.mark.parametrize(("args", "needle"), [
    (["hunting", "--tolerance-kmh", "0"], "--tolerance-kmh = 0 km/h"),
    (["hunting", "--tolerance-kmh", "-1"], "--tolerance-kmh = -1 km/h"),
    (["hunting", "--step-kmh", "0"], "--step-kmh = 0 km/h"),
    (["conicity-study", "--tolerance-kmh", "0"], "--tolerance-kmh = 0 km/h"),
    (["conicity-study", "--n-treads", "2"], "--n-treads = 2"),
    (["hunting", "--speed-min-kmh", "200", "--speed-max-kmh", "100"], "--speed-max-kmh = 100"),
])
def test_search_options_are_checked_before_any_division(args, needle):
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    assert needle in _flat(res.output)
    assert res.exception is None or isinstance(res.exception, SystemExit)  # no traceback


def test_contact_tables_give_a_unit_for_every_quantity():
    res = runner.invoke(app, ["contact-patch", "--normal-force-kn", "50",
                              "--rolling-radius-mm", "420", "--wheel-transverse-radius-mm",
                              "inf", "--rail-transverse-radius-mm", "300"])
    assert res.exit_code == 0, res.output
    assert "unit" in res.output and "MPa" in res.output and "N/m" in res.output
    from treadopt.commands.contact import _UNITS

    for line in res.output.splitlines():
        cells = [c.strip() for c in line.split("│") if c.strip()]
        if len(cells) >= 2 and cells[0] in _UNITS and _UNITS[cells[0]]:
            assert cells[-1] == _UNITS[cells[0]], line


@pytest.mark.parametrize("args", [["--help"], ["simulate", "--help"], ["optimize", "--help"],
                                  ["geometry", "--help"]])
def test_help_documents_the_exit_status(args):
    res = runner.invoke(app, args)
    assert res.exit_code == 0
    text = _flat(res.output)
    for code in ("0 = finished", "1 = finished, but a result is not ok", "2 = bad input",
                 "130 = stopped by Ctrl-C", "143 = stopped by SIGTERM"):
        assert code in text


def test_a_run_that_is_not_ok_exits_1_bad_input_2():
    # the mapping of user_errors: RunNotOkError (valid input, a run did not end "ok") -> 1,
    # any other treadopt error -> 2, both one line
    from treadopt.commands._common import user_errors
    from treadopt.errors import InputError, RunNotOkError

    sub = typer.Typer()

    @sub.command()
    def boom(kind: str) -> None:
        with user_errors():
            if kind == "run":
                raise RunNotOkError("curve run: simulation status 'derailed'; cannot assess")
            raise InputError("--x", 1, "> 2")

    @sub.command()
    def other() -> None:  # a second command keeps Typer in sub-command mode
        pass

    run = runner.invoke(sub, ["boom", "run"])
    bad = runner.invoke(sub, ["boom", "input"])
    assert run.exit_code == 1 and "derailed" in run.output
    assert bad.exit_code == 2 and "--x = 1" in bad.output


# -- issue 23 item 16: --version, help of every option, the study keys documented ------------


def test_version_prints_the_package_version():
    import treadopt

    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0, res.output
    assert res.stdout.strip() == f"treadopt {treadopt.__version__}"


@pytest.mark.parametrize("name", sorted(_commands()))
def test_every_option_has_a_help_text(name):
    # (typer runs its own copy of click: options are told by their type name)
    options = [p for p in _commands()[name].params if p.param_type_name == "option"]
    assert options  # every command has options (at least --help's siblings)
    missing = [p.opts[0] for p in options if not (p.help or "").strip()]
    assert missing == []


def test_conicity_study_help_gives_descriptions_and_units():
    res = runner.invoke(app, ["conicity-study", "--help"], terminal_width=200)
    assert res.exit_code == 0
    text = _flat(res.output)
    for shown in ("Conical treads of the study, 3 to 100",
                  "Lowest target equivalent conicity at 3 mm [-]",
                  "Highest target equivalent conicity at 3 mm [-]",
                  "First irregularity seed of the ensemble",
                  "Speed grid of the ensemble scan [km/h]"):
        assert shown in text


def _doc_rows(section: str) -> dict[str, str]:
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "study-config.md").read_text()
    part = text.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in part.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and cells[0].startswith("`"):
            rows[cells[0].strip("`")] = cells[2]
    return rows


def _toml_value(cell: str):
    import tomllib

    if cell == "not set":
        return None
    if cell == "(table)":
        return "table"
    return tomllib.loads(f"v = {cell.strip('`')}")["v"]


@pytest.mark.parametrize(("section", "attr"), [
    ("Top-level keys", None), ("`[conicity_study]`", "conicity_study"), ("`[mpga]`", "mpga"),
    ("`[nsga2]`", "nsga2"), ("`[panel_wear_life]`", "panel_wear_life"),
])
def test_the_docs_list_every_study_key_with_its_default(section, attr):
    from dataclasses import fields, is_dataclass

    from treadopt.study import StudyConfig

    config = StudyConfig() if attr is None else getattr(StudyConfig(), attr)
    rows = _doc_rows(section)
    if attr == "mpga":  # the design resolution is given in mm at the config boundary
        rows["resolution"] = rows.pop("resolution_mm")
    assert sorted(rows) == sorted(f.name for f in fields(config))
    for f in fields(config):
        default = getattr(config, f.name)
        if is_dataclass(default):
            assert _toml_value(rows[f.name]) == "table"
            continue
        if isinstance(default, tuple):
            default = list(default)
        assert _toml_value(rows[f.name]) == default, f.name
