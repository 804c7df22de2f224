"""``treadopt simulate`` command (registered on a fresh Typer app)."""

from __future__ import annotations

import json

import typer
from typer.testing import CliRunner

from treadopt.commands import simulate as cmd


def _app():
    app = typer.Typer()
    cmd.register(app)

    @app.command("noop")
    def _noop():  # a second command keeps Typer in sub-command mode
        pass

    return app


def test_simulate_json_and_files(tmp_path):
    out = tmp_path / "run"
    res = CliRunner().invoke(_app(), ["simulate", "--scenario", "paper-straight",
                                      "--distance-m", "30", "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    info = json.loads(res.stdout)
    assert info["status"] == "ok"
    assert info["speed_kmh"] == 90.0  # paper Table 1
    for key in ("max_Q_kN", "max_P_kN", "max_Q_over_P", "max_dP_over_P",
                "max_axle_lateral_force_kN", "max_wheelset_lateral_acceleration",
                "real_time_factor", "wall_time_s", "simulated_time_s"):
        assert key in info
    for name in ("simulation.npz", "wheels.csv", "bodies.csv", "wheel_forces.png",
                 "derailment.png", "motion.png"):
        assert (out / name).is_file()


def test_simulate_bad_speed_is_a_clean_error():
    res = CliRunner().invoke(_app(), ["simulate", "--speed-kmh", "-5"])
    assert res.exit_code == 2
    assert "speed" in res.output
