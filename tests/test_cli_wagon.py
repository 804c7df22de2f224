"""``--wagon NAME|FILE`` on every command that simulates the wagon."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest
from typer.testing import CliRunner

from treadopt.cli import app
from treadopt.commands import assess as assess_cmd
from treadopt.commands.optimize import _config
from treadopt.study import StudyConfig
from treadopt.study.scenarios import paper_scenarios
from treadopt.vehicle import WagonParameters
from treadopt.vehicle.wagons import K2_AXLE_LOAD, loaded_wagon

#: Every command that runs the wagon model, with the arguments it needs.
COMMANDS = {
    "simulate": [],
    "assess": [],
    "hunting": [],
    "conicity-study": [],
    "compare": ["--wheel", "LM"],
    "optimize": ["--quick"],
}


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_simulating_command_takes_wagon(command):
    res = CliRunner().invoke(app, [command, "--help"], terminal_width=200)
    assert res.exit_code == 0, res.output
    assert "--wagon" in res.output and "k2-loaded" in res.output


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_unknown_wagon_is_an_input_error_before_anything_is_written(command, tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, [command, *COMMANDS[command], "--wagon", "k3-nope",
                                   "--out", str(out)])
    assert res.exit_code == 2, res.output
    assert "--wagon" in res.output and "k3-nope" in res.output
    assert "k2-empty" in res.output and "k2-loaded" in res.output  # the valid choices
    assert not out.exists()


def test_simulate_runs_the_named_and_the_file_wagon(tmp_path):
    args = ["simulate", "--scenario", "paper-straight", "--distance-m", "20", "--json"]
    res = CliRunner().invoke(app, [*args, "--wagon", "k2-loaded", "--out", str(tmp_path / "a")])
    assert res.exit_code == 0, res.output
    # k2-loaded is defined by the 21 t design axle load of the bogie: 21 t g / 2 per wheel
    load = json.loads(res.stdout)["load_case"]
    assert load["static_wheel_load_kN"] == pytest.approx(21.0e3 * 9.81 / 2e3, abs=0.05)
    assert "k2-loaded" in load["wagon"]
    # a file of overrides: 10 t more on the car body = 10 t g / 8 more per wheel
    wagon_file = tmp_path / "heavier.toml"
    wagon_file.write_text(f"carbody_mass = {WagonParameters().carbody_mass + 10e3}\n")
    res = CliRunner().invoke(app, [*args, "--wagon", str(wagon_file), "--out",
                                   str(tmp_path / "b")])
    assert res.exit_code == 0, res.output
    heavier = json.loads(res.stdout)["load_case"]["static_wheel_load_kN"]
    # the paper's wagon (Table 2): 24 357 kg on 8 wheels gives 29.87 kN
    assert heavier == pytest.approx(29.87 + 10e3 * 9.81 / 8e3, abs=0.02)


def _capture(monkeypatch, name):
    seen = {}

    class Stop(Exception):
        pass

    def fake(*args, **kwargs):
        seen["args"], seen["kwargs"] = args, kwargs
        raise Stop

    monkeypatch.setattr(assess_cmd, name, fake)
    return seen, Stop


def test_assess_hunting_and_conicity_study_pass_the_wagon_on(monkeypatch, tmp_path):
    loaded = loaded_wagon()
    seen, stop = _capture(monkeypatch, "assess_profile")
    res = CliRunner().invoke(app, ["assess", "--wagon", "k2-loaded", "--out", str(tmp_path)])
    assert isinstance(res.exception, stop)
    assert seen["args"][2] == loaded
    seen, stop = _capture(monkeypatch, "critical_speed")
    res = CliRunner().invoke(app, ["hunting", "--method", "paper", "--wagon", "k2-loaded",
                                   "--out", str(tmp_path)])
    assert isinstance(res.exception, stop)
    assert seen["args"][2] == loaded
    seen, stop = _capture(monkeypatch, "run_conicity_study")
    res = CliRunner().invoke(app, ["conicity-study", "--wagon", "k2-loaded",
                                   "--out", str(tmp_path)])
    assert isinstance(res.exception, stop)
    assert seen["args"][0].wagon == loaded
    # the loaded wagon is what its definition says: four axles of 21 t
    assert loaded.total_mass == pytest.approx(4 * K2_AXLE_LOAD)


def test_study_wagon_names_files_and_the_option(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text('wagon = "k2-loaded"\n')
    assert StudyConfig.from_toml(study).wagon == "k2-loaded"  # a name, not a path
    study.write_text('wagon = "wagons/heavy.toml"\n')
    assert StudyConfig.from_toml(study).wagon == str(tmp_path / "wagons" / "heavy.toml")
    # --wagon overrides the study file
    cfg = _config(True, study, None, None, None, "k2-loaded")
    assert cfg.wagon == "k2-loaded"
    assert paper_scenarios(cfg).options[-1] == ("wagon", loaded_wagon())


def test_default_wagon_and_its_name_are_the_same_run():
    """A run started on the default wagon resumes with ``--wagon k2-empty``: the GA
    checkpoint key holds the scenario options, and these hold the wagon by value."""
    base = StudyConfig.quick()
    options = {w: paper_scenarios(replace(base, wagon=w)).options
               for w in (None, "k2-empty", "k2-loaded")}
    assert options[None] == options["k2-empty"]
    assert options["k2-loaded"] != options[None]


def test_compare_runs_and_names_the_wagon(tmp_path):
    res = CliRunner().invoke(app, ["compare", "--wheel", "LM", "--quick", "--wagon", "k2-loaded",
                                   "--out", str(tmp_path), "--json"])
    assert res.exit_code == 0, res.output
    summary = json.loads(res.stdout)
    assert "k2-loaded" in summary["wagon"]
    # the runs are of the loaded wagon: static wheel load 21 t g / 2 (not the empty 29.87 kN)
    from treadopt.vehicle.result import SimulationResult

    for tag in ("straight", "curve"):
        run = SimulationResult.load_npz(tmp_path / "sim" / f"LM_{tag}.npz")
        assert run.static_wheel_load.mean() == pytest.approx(21.0e3 * 9.81 / 2, rel=1e-3)
